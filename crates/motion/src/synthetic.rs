//! The synthetic humanoid every crate's tests, benchmarks and doc examples share, for
//! use before (or without) real motion capture: one 173 cm figure on the 22 main-joint
//! roles, and the motions it is given (a walk and a dance of sines).
//!
//! The figure is in centimetres, Y up, facing +Z at rest with its left on +X, arms
//! hanging down, the pelvis 95 cm up, ankles 8 cm and toes 0 cm above the floor, and an
//! end site 14 cm above the head joint.
//!
//! ```
//! use choreo_motion::{global_positions, synthetic, Pose};
//!
//! let skeleton = synthetic::skeleton();
//! let rest = global_positions(&skeleton, &Pose::rest(&skeleton));
//! let height = |name: &str| rest[skeleton.index_of(name).unwrap()].y;
//! assert_eq!((height("l_toe"), height("l_ankle"), height("head")), (0.0, 8.0, 159.0));
//! let walk = synthetic::walking_clip(60, 0.0);
//! assert_eq!((walk.skeleton.len(), walk.frames()), (22, 60));
//! ```

use crate::{Channel, Clip, Joint, Pose, Skeleton, MAIN_JOINTS};
use glam::{DQuat, DVec3};
use std::f64::consts::TAU;

/// Frames in one stride of [`walking_clip`].
pub const STRIDE_FRAMES: usize = 30;

/// Centimetres the walk's root advances a frame.
pub const WALK_STEP_CM: f64 = 2.0;

/// A joint's offset from its parent in the humanoid at rest.
fn offset_of(name: &str) -> DVec3 {
    let side = if name.starts_with("r_") { -1.0 } else { 1.0 };
    match name.trim_start_matches("l_").trim_start_matches("r_") {
        "pelvis" => DVec3::new(0.0, 95.0, 0.0),
        "spine" => DVec3::new(0.0, 10.0, 0.0),
        "spine1" => DVec3::new(0.0, 12.0, 0.0),
        "chest" => DVec3::new(0.0, 14.0, 0.0),
        "neck" => DVec3::new(0.0, 18.0, 0.0),
        "head" => DVec3::new(0.0, 10.0, 0.0),
        "clavicle" => DVec3::new(side * 4.0, 14.0, 0.0),
        "shoulder" => DVec3::new(side * 14.0, 0.0, 0.0),
        "elbow" => DVec3::new(0.0, -28.0, 0.0),
        "wrist" => DVec3::new(0.0, -25.0, 0.0),
        "hip" => DVec3::new(side * 9.0, -4.0, 0.0),
        "knee" => DVec3::new(0.0, -42.0, 0.0),
        "ankle" => DVec3::new(0.0, -41.0, 0.0),
        "toe" => DVec3::new(0.0, -8.0, 13.0),
        other => unreachable!("{other} is not a main joint"),
    }
}

/// Rotation channels ZXY on every joint, positions too on the root.
fn joint(name: &str, parent: Option<usize>, offset: DVec3, end_site: Option<DVec3>) -> Joint {
    let mut channels = vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation];
    if parent.is_none() {
        channels.splice(
            0..0,
            [Channel::Xposition, Channel::Yposition, Channel::Zposition],
        );
    }
    Joint {
        name: name.into(),
        parent,
        offset,
        channels,
        end_site,
    }
}

/// The humanoid: the 22 main joints in [`MAIN_JOINTS`]' order, named by their roles.
pub fn skeleton() -> Skeleton {
    let joints = MAIN_JOINTS
        .iter()
        .map(|role| {
            joint(
                role.name,
                role.parent
                    .and_then(|p| MAIN_JOINTS.iter().position(|r| r.name == p)),
                offset_of(role.name),
                (role.name == "head").then_some(DVec3::new(0.0, 14.0, 0.0)),
            )
        })
        .collect();
    Skeleton::new(joints).expect("the main joints are listed parents first")
}

/// The smallest skeleton: a root and one child 10 units along X.
pub fn two_joint_skeleton() -> Skeleton {
    Skeleton::new(vec![
        joint("pelvis", None, DVec3::new(0.0, 1.0, 0.0), None),
        joint("spine", Some(0), DVec3::new(10.0, 0.0, 0.0), None),
    ])
    .expect("a valid skeleton")
}

/// The walk's posture at `frame` along `heading` (radians about Y from +Z): legs and
/// arms swing about X in antiphase with a stride of [`STRIDE_FRAMES`], the knees bend,
/// the neck turns, the root bobs and advances [`WALK_STEP_CM`] a frame.
pub fn walking_pose(skeleton: &Skeleton, frame: f64, heading: f64) -> Pose {
    let turn = DQuat::from_rotation_y(heading);
    let phase = TAU * frame / STRIDE_FRAMES as f64;
    let swing = 0.4 * phase.sin();
    let mut pose = Pose::rest(skeleton);
    pose.root_position = DVec3::new(0.0, 95.0 + 1.5 * (2.0 * phase).cos(), 0.0)
        + turn * DVec3::Z * (WALK_STEP_CM * frame);
    let mut set = |name: &str, rotation: DQuat| {
        let joint = skeleton.index_of(name).expect("a main-joint skeleton");
        pose.rotations[joint] = rotation;
    };
    set("pelvis", turn * DQuat::from_rotation_z(0.05 * phase.sin()));
    set("l_hip", DQuat::from_rotation_x(-swing));
    set("l_knee", DQuat::from_rotation_x(0.3 + 0.3 * phase.cos()));
    set("r_hip", DQuat::from_rotation_x(swing));
    set("r_knee", DQuat::from_rotation_x(0.3 - 0.3 * phase.cos()));
    set("l_shoulder", DQuat::from_rotation_x(swing));
    set("r_shoulder", DQuat::from_rotation_x(-swing));
    set("neck", DQuat::from_rotation_y(0.2 * (0.5 * phase).sin()));
    pose
}

/// `frames` frames at 30 fps of the humanoid walking along `heading` ([`walking_pose`]).
pub fn walking_clip(frames: usize, heading: f64) -> Clip {
    let skeleton = skeleton();
    let poses = (0..frames)
        .map(|t| walking_pose(&skeleton, t as f64, heading))
        .collect();
    Clip {
        name: format!("walk-{heading}"),
        skeleton,
        frame_time: 1.0 / 30.0,
        poses,
    }
}

/// A take of `frames` frames at `fps`: every joint swings on its own sines (phases and
/// tempo from `variant`), the pelvis turns slowly and the root travels.
pub fn dance_clip(variant: u64, frames: usize, fps: f64) -> Clip {
    let skeleton = skeleton();
    let tempo = 0.6 + 0.15 * (variant % 5) as f64;
    let poses = (0..frames)
        .map(|i| {
            let t = i as f64 / fps;
            let rotations = (0..skeleton.len())
                .map(|j| {
                    let phase = (j as f64 * 0.7 + variant as f64 * 1.3) % TAU;
                    let amplitude = if j == 0 { 0.25 } else { 0.6 };
                    let w = TAU * tempo * (1.0 + 0.1 * (j % 3) as f64);
                    let x = amplitude * (w * t + phase).sin();
                    let y = 0.5 * amplitude * (0.5 * w * t + 2.0 * phase).cos();
                    let z = 0.3 * amplitude * (w * t).sin();
                    let heading = if j == 0 {
                        DQuat::from_rotation_y(0.3 * t)
                    } else {
                        DQuat::IDENTITY
                    };
                    heading * DQuat::from_euler(glam::EulerRot::ZXY, z, x, y)
                })
                .collect();
            Pose {
                root_position: DVec3::new(
                    20.0 * t,
                    95.0 + 3.0 * (4.0 * t).sin(),
                    5.0 * (t + variant as f64).sin(),
                ),
                rotations,
                translations: Vec::new(),
            }
        })
        .collect();
    Clip {
        name: format!("synthetic-{variant}"),
        skeleton,
        frame_time: 1.0 / fps,
        poses,
    }
}
