//! Reduction of a clip to fewer joints: the main joints (found by name and by the
//! tree's structure) or a list the user gives.
//!
//! Dropped joints fold their rotation into their kept descendants: a kept joint's new
//! local rotation is `global(kept parent)^-1 * global(joint)`, so every kept joint
//! keeps its global rotation and position. A kept joint's offset is its rest-pose
//! translation from its kept parent (the sum of the dropped offsets between them).
//! Where a dropped joint in between rotates and has length after it, no constant
//! offset can hold the kept joint in place; then the kept joint gets position
//! channels and its exact per-frame translation is carried in [`Pose::translations`].
//! A dropped joint held at one constant rotation on every frame (the 100-joint CMU
//! export's `CC_Base_Pelvis` tilt) gives a constant offset, measured from the frames.
//! The main-joint mapping avoids carried translations where the structure allows it
//! (it drops zero-length and rotation-free joints first); `docs/formats.md`, section
//! "Main joints", lists the mapping of each skeleton family.
//!
//! ```
//! use choreo_motion::reduce::reduce_to_joints;
//! use choreo_motion::{global_positions, Channel, Clip, Joint, Pose, Skeleton};
//! use glam::{DQuat, DVec3};
//!
//! let joint = |name: &str, parent, y| Joint {
//!     name: String::from(name), parent, offset: DVec3::new(0.0, y, 0.0),
//!     channels: vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation], end_site: None,
//! };
//! let skeleton = Skeleton::new(vec![
//!     joint("hip", None, 90.0), joint("knee", Some(0), -45.0), joint("ankle", Some(1), -45.0),
//! ]).unwrap();
//! let straight = Pose::rest(&skeleton);
//! let mut bent = straight.clone();
//! bent.rotations[1] = DQuat::from_rotation_x(1.0); // the knee bends
//! let poses = vec![straight, bent];
//! let clip = Clip { name: "step".into(), skeleton, frame_time: 1.0 / 30.0, poses };
//!
//! // Drop the knee: its bend cannot be a constant offset, so the ankle carries it.
//! let reduced = reduce_to_joints(&clip, &["ankle"]).unwrap();
//! assert_eq!(reduced.skeleton.len(), 2);
//! let before = global_positions(&clip.skeleton, &clip.poses[1])[2];
//! let after = global_positions(&reduced.skeleton, &reduced.poses[1])[1];
//! assert!((before - after).length() < 1e-9);
//! assert!(reduced.skeleton.joints()[1].has_position_channels());
//! ```

use crate::clip::{forward_kinematics, Clip, Pose};
use crate::error::{MotionError, Result};
use crate::main_joints::main_joint_map;
use crate::skeleton::{Channel, Joint, Skeleton};
use glam::{DQuat, DVec3};

/// A kept joint's translation that deviates from one constant by at most this
/// fraction of the body's size on every frame is written as a constant offset.
/// Errors add up along a chain of at most a dozen joints, far inside 1e-4 of height.
pub const CONSTANT_OFFSET_TOLERANCE: f64 = 1e-6;

/// Reduces `clip` to the main joints ([`MAIN_JOINTS`](crate::MAIN_JOINTS)), named by their roles.
/// A role the skeleton lacks is omitted; its children hang from the nearest kept
/// ancestor. See [`main_joint_map`] for how the roles are found.
pub fn reduce_to_main_joints(clip: &Clip) -> Result<Clip> {
    let map = main_joint_map(&clip.skeleton).map_err(|e| in_clip(clip, e))?;
    let in_role_order: Vec<(usize, String)> = map
        .iter()
        .map(|&(role, joint)| (joint, role.to_string()))
        .collect();
    let kept = if is_parents_first(&clip.skeleton, &in_role_order) {
        in_role_order
    } else {
        let mut by_source = in_role_order;
        by_source.sort_by_key(|&(joint, _)| joint);
        by_source
    };
    reduce(clip, &kept)
}

/// Keeps the joints of `clip` named in `names` (the file's own names), and the root
/// always. An unknown name is an error that names it and lists the skeleton's joints.
pub fn reduce_to_joints(clip: &Clip, names: &[&str]) -> Result<Clip> {
    let skeleton = &clip.skeleton;
    let mut keep = vec![false; skeleton.len()];
    keep[0] = true;
    for name in names {
        match skeleton.index_of(name) {
            Some(index) => keep[index] = true,
            None => {
                let all: Vec<&str> = skeleton.joint_names();
                return Err(MotionError::Invalid(format!(
                    "clip '{}' has no joint named '{}'; its joints are: {}",
                    clip.name,
                    name,
                    all.join(", ")
                )));
            }
        }
    }
    let kept: Vec<(usize, String)> = (0..skeleton.len())
        .filter(|&j| keep[j])
        .map(|j| (j, skeleton.joints()[j].name.clone()))
        .collect();
    reduce(clip, &kept)
}

/// Which joints to keep, as `choreo convert --joints` takes it: `main`, `all`, or a
/// comma-separated list of the file's joint names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum JointSelection {
    All,
    Main,
    Names(Vec<String>),
}

impl std::str::FromStr for JointSelection {
    type Err = String;

    fn from_str(text: &str) -> std::result::Result<Self, String> {
        match text.trim() {
            "all" => Ok(JointSelection::All),
            "main" => Ok(JointSelection::Main),
            list => {
                let names: Vec<String> = list.split(',').map(|n| n.trim().to_string()).collect();
                if names.iter().any(|n| n.is_empty()) {
                    return Err(format!(
                        "expected 'main', 'all' or joint names separated by commas, got '{text}'"
                    ));
                }
                Ok(JointSelection::Names(names))
            }
        }
    }
}

/// As `--joints` takes it: `all`, `main`, or the names joined by commas.
impl std::fmt::Display for JointSelection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            JointSelection::All => f.write_str("all"),
            JointSelection::Main => f.write_str("main"),
            JointSelection::Names(names) => f.write_str(&names.join(",")),
        }
    }
}

impl JointSelection {
    /// The clip reduced to the selection (`All` gives the clip unchanged).
    pub fn apply(&self, clip: &Clip) -> Result<Clip> {
        match self {
            JointSelection::All => Ok(clip.clone()),
            JointSelection::Main => reduce_to_main_joints(clip),
            JointSelection::Names(names) => {
                let names: Vec<&str> = names.iter().map(String::as_str).collect();
                reduce_to_joints(clip, &names)
            }
        }
    }
}

fn in_clip(clip: &Clip, error: MotionError) -> MotionError {
    match error {
        MotionError::Invalid(message) => {
            MotionError::Invalid(format!("clip '{}': {}", clip.name, message))
        }
        other => other,
    }
}

/// Whether every kept joint's nearest kept ancestor comes before it in `kept`.
fn is_parents_first(skeleton: &Skeleton, kept: &[(usize, String)]) -> bool {
    let position = |joint: usize| kept.iter().position(|&(j, _)| j == joint);
    kept.iter().enumerate().all(|(order, &(joint, _))| {
        let mut ancestor = skeleton.joints()[joint].parent;
        while let Some(a) = ancestor {
            if let Some(p) = position(a) {
                return p < order;
            }
            ancestor = skeleton.joints()[a].parent;
        }
        order == 0
    })
}

/// The per-frame local transform of a kept joint relative to its kept parent.
#[derive(Clone, Copy)]
struct Local {
    rotation: DQuat,
    translation: DVec3,
}

/// Reduces `clip` to the joints `kept` (source index, output name), in that output
/// order, which must be parents-first; the first must be an ancestor of all others.
fn reduce(clip: &Clip, kept: &[(usize, String)]) -> Result<Clip> {
    let source = &clip.skeleton;
    let mut new_index: Vec<Option<usize>> = vec![None; source.len()];
    for (order, &(joint, _)) in kept.iter().enumerate() {
        new_index[joint] = Some(order);
    }
    // Each kept joint's nearest kept ancestor, as a source index.
    let mut kept_parent: Vec<Option<usize>> = Vec::with_capacity(kept.len());
    for (order, (joint, name)) in kept.iter().enumerate() {
        let mut ancestor = source.joints()[*joint].parent;
        while let Some(a) = ancestor {
            if new_index[a].is_some() {
                break;
            }
            ancestor = source.joints()[a].parent;
        }
        match (order, ancestor) {
            (0, None) => {}
            (0, Some(_)) => {
                return Err(MotionError::Invalid(format!(
                    "clip '{}': the first kept joint '{name}' is not the top of the kept joints",
                    clip.name
                )))
            }
            (_, None) => {
                return Err(MotionError::Invalid(format!(
                    "clip '{}': kept joint '{name}' does not descend from '{}'",
                    clip.name, kept[0].1
                )))
            }
            (_, Some(a)) if new_index[a].is_some_and(|p| p >= order) => {
                return Err(MotionError::Invalid(format!(
                    "clip '{}': kept joint '{name}' comes before its parent",
                    clip.name
                )))
            }
            _ => {}
        }
        kept_parent.push(ancestor);
    }

    // Rest offsets as sums of the source offsets along the path (at rest every
    // rotation is the identity), summed from the joint up so that a kept joint whose
    // parent is kept gets its source offset exactly.
    let rest_offset =
        |order: usize| -> DVec3 { source.offset_from(kept_parent[order], kept[order].0) };

    // Local transforms of the kept joints on every frame, from the source's globals.
    let locals: Vec<Vec<Local>> = clip
        .poses
        .iter()
        .map(|pose| {
            let world = forward_kinematics(source, pose);
            kept.iter()
                .zip(&kept_parent)
                .map(|(&(joint, _), parent)| match parent {
                    None => Local {
                        rotation: world[joint].rotation.normalize(),
                        translation: world[joint].position,
                    },
                    Some(parent) => {
                        let parent_from_world = world[*parent].rotation.inverse();
                        Local {
                            rotation: (parent_from_world * world[joint].rotation).normalize(),
                            translation: parent_from_world
                                * (world[joint].position - world[*parent].position),
                        }
                    }
                })
                .collect()
        })
        .collect();

    let tolerance = CONSTANT_OFFSET_TOLERANCE * clip.body_size().max(f64::MIN_POSITIVE);
    let mut joints = Vec::with_capacity(kept.len());
    let mut carries_translation = vec![false; kept.len()];
    for (order, (joint, name)) in kept.iter().enumerate() {
        let source_joint = &source.joints()[*joint];
        let folded = kept_parent[order] != source_joint.parent;
        let rotation_channels = if folded {
            three_rotation_channels(source_joint)
        } else {
            source_joint
                .channels
                .iter()
                .copied()
                .filter(|c| c.is_rotation())
                .collect()
        };
        let (offset, channels) = if order == 0 {
            let channels = if *joint == 0 {
                source_joint.channels.clone()
            } else {
                with_position_channels(three_rotation_channels(source_joint))
            };
            (rest_offset(0), channels)
        } else {
            let translations: Vec<DVec3> = locals.iter().map(|l| l[order].translation).collect();
            match constant_offset(&translations, rest_offset(order), tolerance) {
                Some(offset) => (offset, rotation_channels),
                None => {
                    carries_translation[order] = true;
                    (
                        rest_offset(order),
                        with_position_channels(rotation_channels),
                    )
                }
            }
        };
        joints.push(Joint {
            name: name.clone(),
            parent: kept_parent[order].and_then(|p| new_index[p]),
            offset,
            channels,
            end_site: end_site(source, &new_index, *joint, tolerance),
        });
    }
    let skeleton = Skeleton::new(joints)
        .map_err(|e| MotionError::Invalid(format!("clip '{}': {e}", clip.name)))?;

    let any_translation = carries_translation.iter().any(|&c| c);
    let poses = locals
        .iter()
        .map(|frame| Pose {
            root_position: frame[0].translation,
            rotations: frame.iter().map(|l| l.rotation).collect(),
            translations: if any_translation {
                frame
                    .iter()
                    .enumerate()
                    .map(|(order, l)| {
                        if carries_translation[order] {
                            l.translation
                        } else {
                            skeleton.joints()[order].offset
                        }
                    })
                    .collect()
            } else {
                Vec::new()
            },
        })
        .collect();
    let mut reduced = Clip {
        name: clip.name.clone(),
        skeleton,
        frame_time: clip.frame_time,
        poses,
    };
    reduced.make_rotations_continuous();
    Ok(reduced)
}

/// The rest offset if every frame's translation is within `tolerance` of it, else
/// the frames' mean if every frame is within `tolerance` of that, else `None`.
/// A clip without frames keeps the rest offset.
fn constant_offset(translations: &[DVec3], rest: DVec3, tolerance: f64) -> Option<DVec3> {
    let within = |reference: DVec3| {
        translations
            .iter()
            .all(|t| (*t - reference).length() <= tolerance)
    };
    if within(rest) {
        return Some(rest);
    }
    let mean = translations.iter().copied().sum::<DVec3>() / translations.len() as f64;
    within(mean).then_some(mean)
}

/// The joint's rotation channels if they are three distinct axes, else Z X Y: a
/// folded rotation can be any rotation and needs all three.
fn three_rotation_channels(joint: &Joint) -> Vec<Channel> {
    let rotations: Vec<Channel> = joint
        .channels
        .iter()
        .copied()
        .filter(|c| c.is_rotation())
        .collect();
    let distinct = rotations.len() == 3
        && rotations[0] != rotations[1]
        && rotations[1] != rotations[2]
        && rotations[0] != rotations[2];
    if distinct {
        rotations
    } else {
        vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation]
    }
}

fn with_position_channels(rotations: Vec<Channel>) -> Vec<Channel> {
    let mut channels = vec![Channel::Xposition, Channel::Yposition, Channel::Zposition];
    channels.extend(rotations);
    channels
}

/// A kept joint with no kept descendant keeps an `End Site`: its own, or the rest
/// position of the farthest point (joint or end site) of its dropped descendants,
/// whichever is farther, so that hands, feet and heads keep their length.
fn end_site(
    source: &Skeleton,
    new_index: &[Option<usize>],
    joint: usize,
    tolerance: f64,
) -> Option<DVec3> {
    let descendants: Vec<usize> = (joint + 1..source.len())
        .filter(|&d| source.is_ancestor(joint, d))
        .collect();
    if descendants.iter().any(|&d| new_index[d].is_some()) {
        return None;
    }
    let own = source.joints()[joint].end_site;
    let farthest = descendants
        .iter()
        .flat_map(|&d| {
            let at = source.offset_from(Some(joint), d);
            [Some(at), source.joints()[d].end_site.map(|e| at + e)]
        })
        .flatten()
        .chain(own)
        .max_by(|a, b| a.length().total_cmp(&b.length()));
    match farthest {
        Some(site) if site.length() > tolerance => Some(site),
        _ => own,
    }
}

#[cfg(test)]
mod tests;
