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
//! assert!(reduced.skeleton.joints[1].has_position_channels());
//! ```

use crate::clip::{forward_kinematics, Clip, Pose};
use crate::error::{MotionError, Result};
use crate::main_joints::{Side, MAIN_JOINTS};
use crate::skeleton::{Channel, Joint, Skeleton};
use glam::{DQuat, DVec3};

/// A kept joint's translation that deviates from one constant by at most this
/// fraction of the body's size on every frame is written as a constant offset.
/// Errors add up along a chain of at most a dozen joints, far inside 1e-4 of height.
pub const CONSTANT_OFFSET_TOLERANCE: f64 = 1e-6;

/// Reduces `clip` to the main joints ([`MAIN_JOINTS`]), named by their roles.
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
                let all: Vec<&str> = skeleton.joints.iter().map(|j| j.name.as_str()).collect();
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
        .map(|j| (j, skeleton.joints[j].name.clone()))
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
        let mut ancestor = skeleton.joints[joint].parent;
        while let Some(a) = ancestor {
            if let Some(p) = position(a) {
                return p < order;
            }
            ancestor = skeleton.joints[a].parent;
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
        let mut ancestor = source.joints[*joint].parent;
        while let Some(a) = ancestor {
            if new_index[a].is_some() {
                break;
            }
            ancestor = source.joints[a].parent;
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
        |order: usize| -> DVec3 { offset_from(source, kept_parent[order], kept[order].0) };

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
        let source_joint = &source.joints[*joint];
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
                            skeleton.joints[order].offset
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
        .filter(|&d| is_ancestor(source, joint, d))
        .collect();
    if descendants.iter().any(|&d| new_index[d].is_some()) {
        return None;
    }
    let own = source.joints[joint].end_site;
    let farthest = descendants
        .iter()
        .flat_map(|&d| {
            let at = offset_from(source, Some(joint), d);
            [Some(at), source.joints[d].end_site.map(|e| at + e)]
        })
        .flatten()
        .chain(own)
        .max_by(|a, b| a.length().total_cmp(&b.length()));
    match farthest {
        Some(site) if site.length() > tolerance => Some(site),
        _ => own,
    }
}

/// The rest-pose translation from `ancestor` (a proper ancestor, or `None` for the
/// world) to `joint`: the sum of the offsets along the path.
fn offset_from(skeleton: &Skeleton, ancestor: Option<usize>, joint: usize) -> DVec3 {
    let mut sum = DVec3::ZERO;
    let mut current = Some(joint);
    while let Some(c) = current {
        if Some(c) == ancestor {
            break;
        }
        sum += skeleton.joints[c].offset;
        current = skeleton.joints[c].parent;
    }
    sum
}

/// Whether `ancestor` is a proper ancestor of `joint`.
fn is_ancestor(skeleton: &Skeleton, ancestor: usize, joint: usize) -> bool {
    let mut current = skeleton.joints[joint].parent;
    while let Some(c) = current {
        if c == ancestor {
            return true;
        }
        current = skeleton.joints[c].parent;
    }
    false
}

fn is_ancestor_or_self(skeleton: &Skeleton, ancestor: usize, joint: usize) -> bool {
    ancestor == joint || is_ancestor(skeleton, ancestor, joint)
}

/// The lowest common ancestor (or self) of the joints.
fn common_ancestor(skeleton: &Skeleton, joints: &[usize]) -> Option<usize> {
    let (&first, rest) = joints.split_first()?;
    let mut candidate = first;
    for &joint in rest {
        while !is_ancestor_or_self(skeleton, candidate, joint) {
            candidate = skeleton.joints[candidate].parent?;
        }
    }
    Some(candidate)
}

/// The joints strictly between `top` and `bottom` (`top` an ancestor of `bottom`),
/// top first.
fn path_between(skeleton: &Skeleton, top: usize, bottom: usize) -> Vec<usize> {
    let mut path = Vec::new();
    let mut current = skeleton.joints[bottom].parent;
    while let Some(c) = current {
        if c == top {
            break;
        }
        path.push(c);
        current = skeleton.joints[c].parent;
    }
    path.reverse();
    path
}

// ---------------------------------------------------------------------------
// Finding the main joints

/// How a joint name reads once normalised: its side and its body-part word (rig
/// prefixes like `CC_Base_`, `mixamorig:`, `Bip01`, side markers and trailing
/// numbers removed; camelCase split; lowercase): `CC_Base_L_Thigh` is (left,
/// `thigh`), `mixamorig:LeftUpLeg` (left, `upleg`), `UpperLeg_L` (left, `upperleg`),
/// `lfemur` (left, `femur`), `CC_Base_Spine01` (centre, `spine`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NormalisedName {
    pub side: Side,
    pub part: String,
}

/// Words of rig conventions that say nothing about the body part.
const RIG_WORDS: [&str; 11] = [
    "cc",
    "base",
    "bip",
    "biped",
    "mixamorig",
    "def",
    "jnt",
    "joint",
    "bone",
    "bn",
    "sk",
];

/// Words that may end a name without saying anything about the body part.
const TRAILING_RIG_WORDS: [&str; 4] = ["jnt", "joint", "bone", "bn"];

/// Body-part words that CMU's ASF prefixes with a bare `l` or `r` (`lfemur`).
const BARE_SIDE_PARTS: [&str; 22] = [
    "hip", "hipjoint", "femur", "tibia", "foot", "toes", "toe", "clavicle", "humerus", "radius",
    "wrist", "hand", "fingers", "thumb", "shoulder", "knee", "ankle", "elbow", "arm", "leg",
    "upleg", "forearm",
];

/// Splits a name into lowercase words at separators, camelCase humps and
/// letter-digit boundaries; namespaces (`mixamorig:`) and paths (`a|b`) are cut off.
fn words(name: &str) -> Vec<String> {
    let last = name.rsplit([':', '|']).next().unwrap_or(name);
    let chars: Vec<char> = last.chars().collect();
    let mut out = Vec::new();
    let mut current = String::new();
    for (index, &c) in chars.iter().enumerate() {
        if !c.is_ascii_alphanumeric() {
            if !current.is_empty() {
                out.push(std::mem::take(&mut current));
            }
            continue;
        }
        // The previous character as written (`current` holds it lowercased).
        let previous = (!current.is_empty()).then(|| chars[index - 1]);
        if let Some(previous) = previous {
            let next_is_lower = chars.get(index + 1).is_some_and(|n| n.is_ascii_lowercase());
            let boundary = (previous.is_ascii_lowercase() && c.is_ascii_uppercase())
                || (previous.is_ascii_alphabetic() && c.is_ascii_digit())
                || (previous.is_ascii_digit() && c.is_ascii_alphabetic())
                || (previous.is_ascii_uppercase() && c.is_ascii_uppercase() && next_is_lower);
            if boundary {
                out.push(std::mem::take(&mut current));
            }
        }
        current.push(c.to_ascii_lowercase());
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// Normalises a joint name: see [`NormalisedName`].
pub fn normalise_name(name: &str) -> NormalisedName {
    let mut words = words(name);
    // Rig prefixes (and their numbers, `Bip01`) lead; `joint`/`bone` may trail.
    let leading = words
        .iter()
        .scan(false, |after_rig_word, word| {
            let is_number = word.chars().all(|c| c.is_ascii_digit());
            let is_rig = RIG_WORDS.contains(&word.as_str()) || (is_number && *after_rig_word);
            *after_rig_word = is_rig;
            is_rig.then_some(())
        })
        .count();
    words.drain(..leading);
    while words
        .last()
        .is_some_and(|w| TRAILING_RIG_WORDS.contains(&w.as_str()))
    {
        words.pop();
    }
    let mut side = Side::Centre;
    let mut kept: Vec<String> = Vec::new();
    for word in words {
        match word.as_str() {
            "l" | "left" => side = Side::Left,
            "r" | "right" => side = Side::Right,
            _ => kept.push(word),
        }
    }
    while kept
        .last()
        .is_some_and(|w| w.chars().all(|c| c.is_ascii_digit()))
    {
        kept.pop();
    }
    let mut part = kept.concat();
    if side == Side::Centre && part.len() > 1 && BARE_SIDE_PARTS.contains(&&part[1..]) {
        match part.as_bytes()[0] {
            b'l' => side = Side::Left,
            b'r' => side = Side::Right,
            _ => {}
        }
        if side != Side::Centre {
            part.remove(0);
        }
    }
    NormalisedName { side, part }
}

/// Part words of each limb role, with a preference (0 best): a name that could be
/// two roles (`shoulder`: a clavicle in Mixamo and Bandai Namco, an upper arm in
/// some rigs) is settled by the chain it sits in.
const LEG: [(&str, &[(&str, u32)]); 4] = [
    (
        "hip",
        &[
            ("thigh", 0),
            ("upleg", 0),
            ("upperleg", 0),
            ("femur", 0),
            ("hip", 1),
            ("leg", 2),
        ],
    ),
    (
        "knee",
        &[
            ("knee", 0),
            ("calf", 0),
            ("shin", 0),
            ("lowerleg", 0),
            ("lowleg", 0),
            ("loleg", 0),
            ("tibia", 0),
            ("leg", 1),
        ],
    ),
    ("ankle", &[("foot", 0), ("ankle", 0)]),
    (
        "toe",
        &[
            ("toebase", 0),
            ("toe", 0),
            ("toes", 0),
            ("ball", 0),
            ("forefoot", 1),
        ],
    ),
];

const ARM: [(&str, &[(&str, u32)]); 4] = [
    (
        "clavicle",
        &[
            ("clavicle", 0),
            ("collar", 0),
            ("collarbone", 0),
            ("shoulder", 1),
        ],
    ),
    (
        "shoulder",
        &[
            ("upperarm", 0),
            ("uparm", 0),
            ("humerus", 0),
            ("arm", 1),
            ("shoulder", 2),
        ],
    ),
    (
        "elbow",
        &[
            ("forearm", 0),
            ("lowerarm", 0),
            ("lowarm", 0),
            ("loarm", 0),
            ("elbow", 0),
            ("radius", 0),
            ("ulna", 1),
        ],
    ),
    ("wrist", &[("wrist", 0), ("hand", 1)]),
];

const HEAD: &[(&str, u32)] = &[("head", 0), ("skull", 1)];

/// Finds the main joints of a skeleton: each role of [`MAIN_JOINTS`] the skeleton
/// has, with the joint that plays it, in role order.
///
/// - Limbs by name: on each side, the chains hip-knee-ankle-toe and
///   clavicle-shoulder-elbow-wrist are the assignment of candidate joints (by their
///   [`normalise_name`] part word) that fills the most roles, each an ancestor of
///   the next, then prefers the better synonyms. The head is the topmost `head`.
/// - The trunk by structure: the pelvis is the lowest common ancestor of the hips,
///   the head and the arms; the chest is that of the arms and the head; the joints
///   between pelvis and chest are the spine and spine1, those between chest and head
///   the neck. Where there are more joints than roles, zero-length or rotation-free
///   joints are dropped first (their drop costs nothing), then the keeping order is
///   first, last, second, ...
pub fn main_joint_map(skeleton: &Skeleton) -> Result<Vec<(&'static str, usize)>> {
    let names: Vec<NormalisedName> = skeleton
        .joints
        .iter()
        .map(|j| normalise_name(&j.name))
        .collect();
    let depth = depths(skeleton);
    let mut found: Vec<(&'static str, usize)> = Vec::new();

    let head = (0..skeleton.len())
        .filter_map(|j| {
            let preference = preference_of(&names[j], Side::Centre, HEAD)?;
            Some((preference, depth[j], j))
        })
        .min()
        .map(|(_, _, j)| j);

    let mut limbs = Vec::new();
    for (side, prefix) in [(Side::Left, "l_"), (Side::Right, "r_")] {
        let leg = assign_chain(skeleton, &names, side, &LEG);
        let arm = assign_chain(skeleton, &names, side, &ARM);
        limbs.push((prefix, leg, arm));
    }
    let arm_tops: Vec<usize> = limbs
        .iter()
        .filter_map(|(_, _, arm)| arm.iter().flatten().next().copied())
        .collect();
    let leg_tops: Vec<usize> = limbs
        .iter()
        .filter_map(|(_, leg, _)| leg.iter().flatten().next().copied())
        .collect();
    let mut anchors: Vec<usize> = leg_tops.iter().chain(&arm_tops).copied().collect();
    anchors.extend(head);
    if anchors.is_empty() {
        return Err(MotionError::Invalid(
            "no main joint recognised by name (expected names like Hips, Head, LeftUpLeg, \
             lfemur, UpperArm_L)"
                .into(),
        ));
    }
    let pelvis = if anchors.len() >= 2 {
        common_ancestor(skeleton, &anchors).unwrap_or(0)
    } else {
        0
    };
    if anchors.contains(&pelvis) && anchors.len() >= 2 {
        return Err(MotionError::Invalid(format!(
            "joint '{}' is both a limb or head joint and the common ancestor of the others; \
             the skeleton's structure is not a body's",
            skeleton.joints[pelvis].name
        )));
    }
    let mut chest_anchors = arm_tops.clone();
    chest_anchors.extend(head);
    let chest = if !arm_tops.is_empty() {
        common_ancestor(skeleton, &chest_anchors).filter(|&c| {
            c != pelvis && is_ancestor(skeleton, pelvis, c) && !chest_anchors.contains(&c)
        })
    } else {
        None
    };

    found.push(("pelvis", pelvis));
    let trunk_top = chest.or(head);
    if let Some(top) = trunk_top {
        let between = path_between(skeleton, pelvis, top);
        let (spine_path, neck_path) = match (chest, head) {
            (Some(chest), Some(head)) => (between, path_between(skeleton, chest, head)),
            (Some(_), None) => (between, Vec::new()),
            // No arms: the last joint below the head is the neck.
            (None, _) => {
                let mut spine = between;
                let neck: Vec<usize> = spine.pop().into_iter().collect();
                (spine, neck)
            }
        };
        let spine = select_kept(skeleton, &spine_path, 2);
        for (role, joint) in ["spine", "spine1"].into_iter().zip(spine) {
            found.push((role, joint));
        }
        if let Some(chest) = chest {
            found.push(("chest", chest));
        }
        if let Some(&neck) = select_kept(skeleton, &neck_path, 1).first() {
            found.push(("neck", neck));
        }
    }
    if let Some(head) = head {
        found.push(("head", head));
    }
    for (prefix, leg, arm) in &limbs {
        let arm_roles = ARM.iter().map(|(role, _)| *role).zip(arm);
        let leg_roles = LEG.iter().map(|(role, _)| *role).zip(leg);
        for (role, joint) in arm_roles.chain(leg_roles) {
            if let (Some(joint), Some(role)) = (joint, role_name(prefix, role)) {
                found.push((role, *joint));
            }
        }
    }
    // Role order, and a joint plays one role at most (the first).
    let mut ordered: Vec<(&'static str, usize)> = Vec::new();
    for role in MAIN_JOINTS.iter() {
        if let Some(&(name, joint)) = found.iter().find(|(name, _)| *name == role.name) {
            if ordered.iter().all(|&(_, j)| j != joint) {
                ordered.push((name, joint));
            }
        }
    }
    Ok(ordered)
}

/// The canonical role `l_knee` for prefix `l_` and limb role `knee`.
fn role_name(prefix: &str, role: &str) -> Option<&'static str> {
    let full = format!("{prefix}{role}");
    MAIN_JOINTS
        .iter()
        .map(|r| r.name)
        .find(|name| *name == full)
}

fn depths(skeleton: &Skeleton) -> Vec<usize> {
    let mut depth = vec![0; skeleton.len()];
    for (index, joint) in skeleton.joints.iter().enumerate() {
        if let Some(parent) = joint.parent {
            depth[index] = depth[parent] + 1;
        }
    }
    depth
}

fn preference_of(name: &NormalisedName, side: Side, synonyms: &[(&str, u32)]) -> Option<u32> {
    if name.side != side {
        return None;
    }
    synonyms
        .iter()
        .find(|(word, _)| *word == name.part)
        .map(|&(_, preference)| preference)
}

/// The best assignment of one limb's roles (proximal first) to joints on `side`:
/// each assigned joint an ancestor of the next; most roles filled, then the best
/// preferences, then the joints nearest the root.
fn assign_chain(
    skeleton: &Skeleton,
    names: &[NormalisedName],
    side: Side,
    roles: &[(&str, &[(&str, u32)])],
) -> Vec<Option<usize>> {
    let candidates: Vec<Vec<(usize, u32)>> = roles
        .iter()
        .map(|(_, synonyms)| {
            (0..skeleton.len())
                .filter_map(|j| preference_of(&names[j], side, synonyms).map(|p| (j, p)))
                .collect()
        })
        .collect();
    // Score: (roles filled, -(sum of preferences), -(sum of indices)); larger is better.
    type Score = (usize, i64, i64);
    fn search(
        skeleton: &Skeleton,
        candidates: &[Vec<(usize, u32)>],
        role: usize,
        above: Option<usize>,
        chosen: &mut Vec<Option<usize>>,
        best: &mut Option<(Score, Vec<Option<usize>>)>,
        score: Score,
    ) {
        if role == candidates.len() {
            if best.as_ref().is_none_or(|(b, _)| score > *b) {
                *best = Some((score, chosen.clone()));
            }
            return;
        }
        chosen.push(None);
        search(skeleton, candidates, role + 1, above, chosen, best, score);
        chosen.pop();
        for &(joint, preference) in &candidates[role] {
            if above.is_some_and(|a| !is_ancestor(skeleton, a, joint)) {
                continue;
            }
            chosen.push(Some(joint));
            let next = (
                score.0 + 1,
                score.1 - i64::from(preference),
                score.2 - joint as i64,
            );
            search(
                skeleton,
                candidates,
                role + 1,
                Some(joint),
                chosen,
                best,
                next,
            );
            chosen.pop();
        }
    }
    let mut best = None;
    search(
        skeleton,
        &candidates,
        0,
        None,
        &mut Vec::new(),
        &mut best,
        (0, 0, 0),
    );
    best.map_or_else(|| vec![None; roles.len()], |(_, chosen)| chosen)
}

/// Picks at most `slots` joints of a trunk path to keep, in path order. Joints whose
/// drop costs nothing (no rotation channels, or the next joint on the path sits at
/// their position) go first; then the keeping order is first, last, second, ...
fn select_kept(skeleton: &Skeleton, path: &[usize], slots: usize) -> Vec<usize> {
    if path.len() <= slots {
        return path.to_vec();
    }
    let rest = forward_kinematics(skeleton, &Pose::rest(skeleton));
    let extent = rest
        .iter()
        .map(|t| (t.position - rest[0].position).length())
        .fold(0.0, f64::max);
    let children = skeleton.children();
    let is_free = |joint: usize| {
        let no_rotation = !skeleton.joints[joint]
            .channels
            .iter()
            .any(|c| c.is_rotation());
        let next_at_same_place = children[joint]
            .iter()
            .all(|&c| skeleton.joints[c].offset.length() <= 1e-6 * extent);
        no_rotation || next_at_same_place
    };
    let mut keeping_order: Vec<usize> = Vec::with_capacity(path.len());
    let (mut low, mut high) = (0, path.len() - 1);
    while low <= high {
        keeping_order.push(low);
        if high != low {
            keeping_order.push(high);
        }
        low += 1;
        if high == 0 {
            break;
        }
        high -= 1;
    }
    let mut chosen: Vec<usize> = keeping_order
        .iter()
        .copied()
        .filter(|&i| !is_free(path[i]))
        .chain(keeping_order.iter().copied().filter(|&i| is_free(path[i])))
        .take(slots)
        .collect();
    chosen.sort_unstable();
    chosen.into_iter().map(|i| path[i]).collect()
}

#[cfg(test)]
mod tests;
