//! Putting a clip edited on the main joints back on its original skeleton.
//!
//! `choreo smooth` edits a clip reduced to the main joints ([`reduce_to_main_joints`]).
//! [`restore_main_joints`] writes the edited frames back onto the original skeleton:
//! every main joint takes the edited global rotation, every other joint's local
//! rotation is interpolated (slerp) across the edited frames between the original
//! frames on either side, and the root takes its edited position. Frames that were not
//! edited are copied from the original unchanged. Where an intermediate joint that the
//! reduction dropped both rotates and has length, its original rotation moves the main
//! joints below it a little; the largest such displacement is returned so that the
//! caller can decide whether the restored clip is faithful.
//!
//! [`reduce_to_main_joints`]: crate::reduce::reduce_to_main_joints
//!
//! ```
//! use choreo_motion::reduce::reduce_to_main_joints;
//! use choreo_motion::restore::{is_faithful, restore_main_joints};
//! use choreo_motion::{Channel, Clip, Joint, Pose, Skeleton};
//! use glam::{DQuat, DVec3};
//!
//! let joint = |name: &str, parent, y| Joint {
//!     name: String::from(name), parent, offset: DVec3::new(0.0, y, 0.0),
//!     channels: vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation], end_site: None,
//! };
//! let mut joints = vec![joint("Hips", None, 90.0)];
//! joints[0].channels.splice(0..0, [Channel::Xposition, Channel::Yposition, Channel::Zposition]);
//! joints.push(joint("RightUpLeg", Some(0), -10.0));
//! joints.push(joint("RightLeg", Some(1), -40.0));
//! joints.push(joint("RightFoot", Some(2), -40.0));
//! let skeleton = Skeleton::new(joints).unwrap();
//! let poses = vec![Pose::rest(&skeleton); 3];
//! let clip = Clip { name: "stand".into(), skeleton, frame_time: 1.0 / 30.0, poses };
//!
//! // Bend the knee on the middle frame of the reduced clip, then restore.
//! let mut edited = reduce_to_main_joints(&clip).unwrap();
//! let knee = edited.skeleton.index_of("r_knee").unwrap();
//! edited.poses[1].rotations[knee] = DQuat::from_rotation_x(0.5);
//! let (restored, displacement) = restore_main_joints(&clip, &edited, &[1..2]).unwrap();
//! assert_eq!(restored.skeleton, clip.skeleton);
//! assert!(restored.poses[1].rotations[2].angle_between(DQuat::from_rotation_x(0.5)) < 1e-9);
//! assert!(displacement < 1e-9);
//! // Faithful: within 1% of the body's size (here 90 units tall).
//! assert!(is_faithful(&clip, displacement) && !is_faithful(&clip, 0.02 * clip.body_size()));
//! ```

use crate::clip::{forward_kinematics, Clip};
use crate::error::{MotionError, Result};
use crate::main_joints::main_joint_map;
use crate::quat;
use glam::{DQuat, DVec3};
use std::ops::Range;

/// A restored clip whose main joints move by more than this fraction of the body's
/// size (1.7 cm on a 1.7 m dancer) from where the edit put them is not faithful (two
/// dropped joints in a row between main joints rotate and have length). CMU takes (two
/// neck joints) move by 0.004.
pub const RESTORE_TOLERANCE: f64 = 1e-2;

/// Whether a restoration of `original` whose main joints moved by `displacement` (as
/// [`restore_main_joints`] returns it) is faithful: within [`RESTORE_TOLERANCE`] of the
/// body's size.
pub fn is_faithful(original: &Clip, displacement: f64) -> bool {
    displacement <= RESTORE_TOLERANCE * original.body_size()
}

/// Writes the frames `edited_frames` of `edited` (the main-joint reduction of
/// `original`, edited) back onto `original`'s skeleton. Returns the restored clip and
/// the largest distance (in the skeleton's units) between a main joint's restored
/// position and its position in `edited` over those frames.
pub fn restore_main_joints(
    original: &Clip,
    edited: &Clip,
    edited_frames: &[Range<usize>],
) -> Result<(Clip, f64)> {
    if edited.frames() != original.frames() {
        return Err(MotionError::Invalid(format!(
            "clip '{}': the edited clip has {} frames, the original {}",
            original.name,
            edited.frames(),
            original.frames()
        )));
    }
    let skeleton = &original.skeleton;
    // The edited joint (by role name) that each original joint is, if any.
    let mut edited_joint: Vec<Option<usize>> = vec![None; skeleton.len()];
    for (role, source) in main_joint_map(skeleton)? {
        let index = edited.skeleton.index_of(role).ok_or_else(|| {
            MotionError::Invalid(format!(
                "clip '{}': the edited clip has no joint '{role}'",
                original.name
            ))
        })?;
        edited_joint[source] = Some(index);
    }
    // Each dropped joint's first child that is a main joint, with its edited index.
    let mut aimed_child: Vec<Option<(usize, usize)>> = vec![None; skeleton.len()];
    for (child, spec) in skeleton.joints().iter().enumerate().rev() {
        if let (Some(parent), Some(e)) = (spec.parent, edited_joint[child]) {
            if edited_joint[parent].is_none() {
                aimed_child[parent] = Some((child, e));
            }
        }
    }
    let mut restored = original.clone();
    let mut displacement: f64 = 0.0;
    let last = original.frames().saturating_sub(1);
    let frames = edited_frames.iter().flat_map(|range| {
        // The original frames on either side of the edited run.
        let before = range.start.saturating_sub(1);
        let after = range.end.min(last);
        range.clone().map(move |frame| (frame, before, after))
    });
    for (frame, before, after) in frames {
        let Some(edited_pose) = edited.poses.get(frame) else {
            continue;
        };
        let t = if after > before {
            (frame as f64 - before as f64) / (after - before) as f64
        } else {
            0.0
        };
        let edited_world = forward_kinematics(&edited.skeleton, edited_pose);
        let pose = &mut restored.poses[frame];
        if let Some(root) = edited_joint[0] {
            pose.root_position = edited_world[root].position;
        }
        let mut world_rotation: Vec<DQuat> = Vec::with_capacity(skeleton.len());
        let mut world_position: Vec<DVec3> = Vec::with_capacity(skeleton.len());
        for (joint, spec) in skeleton.joints().iter().enumerate() {
            let (parent_rotation, parent_position) =
                spec.parent.map_or((DQuat::IDENTITY, DVec3::ZERO), |p| {
                    (world_rotation[p], world_position[p])
                });
            let mut position =
                parent_position + parent_rotation * pose.local_translation(skeleton, joint);
            // The edit's root below a rig's node (Bandai Namco's `Hips` under
            // `joint_Root`, both translated): its own translation takes the edited place.
            if joint != 0 && edited_joint[joint] == Some(0) && joint < pose.translations.len() {
                let edited_position = edited_world[0].position;
                pose.translations[joint] =
                    parent_rotation.inverse() * (edited_position - parent_position);
                position = edited_position;
            }
            let global = match edited_joint[joint] {
                Some(e) => edited_world[e].rotation,
                None => {
                    let from = original.poses[before].rotations[joint];
                    let to = original.poses[after].rotations[joint];
                    let interpolated = parent_rotation * quat::slerp(from, to, t.clamp(0.0, 1.0));
                    // A dropped joint between two main joints turns, least, so that
                    // the main joint below it lands where the edit put it.
                    match aimed_child[joint] {
                        Some((child, e)) => {
                            let have = interpolated * pose.local_translation(skeleton, child);
                            let want = edited_world[e].position - position;
                            if have.length() > 0.0 && want.length() > 0.0 {
                                DQuat::from_rotation_arc(have.normalize(), want.normalize())
                                    * interpolated
                            } else {
                                interpolated
                            }
                        }
                        None => interpolated,
                    }
                }
            };
            pose.rotations[joint] = (parent_rotation.inverse() * global).normalize();
            world_rotation.push(global);
            world_position.push(position);
        }
        let world = forward_kinematics(skeleton, pose);
        for (joint, e) in edited_joint.iter().enumerate() {
            if let Some(e) = e {
                displacement =
                    displacement.max((world[joint].position - edited_world[*e].position).length());
            }
        }
    }
    Ok((restored, displacement))
}

/// An edit of a clip's main joints on the skeleton it is written on
/// ([`on_original_skeleton`]).
#[derive(Debug, Clone)]
pub enum OnSkeleton {
    /// The original had only the main joints: the edit as it is.
    MainJointsOnly(Clip),
    /// Restored onto the original's skeleton ([`restore_main_joints`], faithful);
    /// `main_joints` of its joints took the edit.
    Original { restored: Clip, main_joints: usize },
    /// Left on the main joints: restored, they would move by `displacement` (the
    /// skeleton's units) from where the edit put them, beyond [`RESTORE_TOLERANCE`].
    Unfaithful { edited: Clip, displacement: f64 },
}

impl OnSkeleton {
    pub fn into_clip(self) -> Clip {
        match self {
            OnSkeleton::MainJointsOnly(clip) | OnSkeleton::Original { restored: clip, .. } => clip,
            OnSkeleton::Unfaithful { edited, .. } => edited,
        }
    }
}

/// `edited` (the main-joint reduction of `original`, edited on the frames
/// `edited_frames`) on `original`'s skeleton where that is faithful ([`is_faithful`]),
/// else left on the main joints; as it is when `original` has only the main joints.
pub fn on_original_skeleton(
    original: &Clip,
    edited: Clip,
    edited_frames: &[Range<usize>],
) -> Result<OnSkeleton> {
    if edited.skeleton.same_topology(&original.skeleton) {
        return Ok(OnSkeleton::MainJointsOnly(edited));
    }
    let (restored, displacement) = restore_main_joints(original, &edited, edited_frames)?;
    Ok(if is_faithful(original, displacement) {
        OnSkeleton::Original {
            restored,
            main_joints: edited.skeleton.len(),
        }
    } else {
        OnSkeleton::Unfaithful {
            edited,
            displacement,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reduce::reduce_to_main_joints;
    use crate::{global_positions, synthetic, Channel, Joint, Pose, Skeleton};

    /// The synthetic walk under a rig's node on the floor, every joint translated, as
    /// Bandai Namco's clips are (`joint_Root` above `Hips`).
    fn under_a_rig_node() -> Clip {
        let walk = synthetic::walking_clip(12, 0.3);
        let position = [Channel::Xposition, Channel::Yposition, Channel::Zposition];
        let mut joints = vec![Joint {
            name: "joint_Root".into(),
            parent: None,
            offset: DVec3::ZERO,
            channels: position
                .iter()
                .copied()
                .chain(walk.skeleton.joints()[0].channels[3..].iter().copied())
                .collect(),
            end_site: None,
        }];
        for joint in walk.skeleton.joints() {
            let mut joint = joint.clone();
            joint.parent = Some(joint.parent.map_or(0, |p| p + 1));
            if joint.channels.len() == 3 {
                joint.channels.splice(0..0, position);
            }
            joints.push(joint);
        }
        let skeleton = Skeleton::new(joints).unwrap();
        let poses = walk
            .poses
            .iter()
            .map(|pose| {
                let mut translations = vec![DVec3::ZERO];
                translations.push(pose.root_position);
                translations.extend(walk.skeleton.joints()[1..].iter().map(|j| j.offset));
                Pose {
                    root_position: DVec3::ZERO,
                    rotations: std::iter::once(DQuat::IDENTITY)
                        .chain(pose.rotations.iter().copied())
                        .collect(),
                    translations,
                }
            })
            .collect();
        Clip {
            name: "rig".into(),
            skeleton,
            frame_time: walk.frame_time,
            poses,
        }
    }

    #[test]
    fn a_pelvis_moved_under_a_rig_node_is_restored_to_where_the_edit_put_it() {
        let clip = under_a_rig_node();
        let mut edited = reduce_to_main_joints(&clip).unwrap();
        assert_eq!(edited.skeleton.len(), 22);
        // The edit carries the pelvis 30 units aside and turns the left knee over frames 4..8.
        let knee = edited.skeleton.index_of("l_knee").unwrap();
        for pose in &mut edited.poses[4..8] {
            pose.root_position += DVec3::new(30.0, 0.0, 0.0);
            pose.rotations[knee] = DQuat::from_rotation_x(0.6) * pose.rotations[knee];
        }
        let edited_frames = std::slice::from_ref(&(4..8));
        let (restored, displacement) = restore_main_joints(&clip, &edited, edited_frames).unwrap();
        assert!(
            displacement < 1e-9,
            "the main joints land where the edit put them: {displacement}"
        );
        assert!(is_faithful(&clip, displacement));
        let hips = clip.skeleton.index_of("pelvis").unwrap();
        for frame in 4..8 {
            let want = global_positions(&edited.skeleton, &edited.poses[frame])[0];
            let got = global_positions(&restored.skeleton, &restored.poses[frame])[hips];
            assert!(
                (want - got).length() < 1e-9,
                "frame {frame}: {got} against {want}"
            );
        }
        // The frames outside the edit are the clip's own.
        assert_eq!(restored.poses[2], clip.poses[2]);
    }
}
