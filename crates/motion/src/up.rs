//! Which way is up: choreo works with Y up, as BVH and ASF/AMC files usually are, and
//! turns a clip recorded with Z up (some Blender and Max exports) onto Y up when it
//! is read ([`crate::load::LoadOptions::up`]).
//!
//! A clip is Z up when its figure stands along +Z in most of its frames: from its feet
//! (or pelvis) to its head (or the topmost trunk joint it has), the body points within
//! 37 degrees of +Z ([`stands_along_z`]). Turning it ([`turn_z_up_to_y_up`]) is a change of basis by
//! the quarter turn about X that takes +Z to +Y: every offset, root position and joint
//! translation is turned, every local rotation conjugated, so that every joint's world
//! position is the original's turned and the channels keep their order.
//!
//! ```
//! use choreo_motion::up::{stands_along_z, turn_z_up_to_y_up};
//! use choreo_motion::{global_positions, Channel, Clip, Joint, Pose, Skeleton};
//! use glam::DVec3;
//!
//! let joint = |name: &str, parent, offset| Joint {
//!     name: String::from(name), parent, offset,
//!     channels: vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation], end_site: None,
//! };
//! // A figure standing along +Z: pelvis, a head above it, a leg down to the ankle.
//! let skeleton = Skeleton::new(vec![
//!     joint("Hips", None, DVec3::new(0.0, 0.0, 90.0)),
//!     joint("Head", Some(0), DVec3::new(0.0, 0.0, 70.0)),
//!     joint("LeftUpLeg", Some(0), DVec3::new(10.0, 0.0, 0.0)),
//!     joint("LeftLeg", Some(2), DVec3::new(0.0, 0.0, -45.0)),
//!     joint("LeftFoot", Some(3), DVec3::new(0.0, 0.0, -45.0)),
//! ]).unwrap();
//! let poses = vec![Pose::rest(&skeleton)];
//! let mut clip = Clip { name: "z-up".into(), skeleton, frame_time: 1.0 / 30.0, poses };
//! assert!(stands_along_z(&clip));
//! turn_z_up_to_y_up(&mut clip);
//! assert!(!stands_along_z(&clip));
//! let head = global_positions(&clip.skeleton, &clip.poses[0])[1];
//! assert!((head - DVec3::new(0.0, 160.0, 0.0)).length() < 1e-9);
//! ```

use crate::clip::{global_positions, Clip, Pose};
use crate::main_joints::main_joint_map;
use crate::skeleton::Skeleton;
use glam::{DQuat, DVec3};

/// How a file's vertical axis is read (`--up`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UpAxis {
    /// Y up, unless the figure stands along +Z ([`stands_along_z`]): then Z.
    #[default]
    Auto,
    /// Y up, as the file is.
    Y,
    /// Z up: turned onto Y up.
    Z,
}

impl UpAxis {
    /// The names `--up` takes.
    pub const NAMES: [&'static str; 3] = ["auto", "y", "z"];
}

impl std::str::FromStr for UpAxis {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        match text.to_ascii_lowercase().as_str() {
            "auto" => Ok(UpAxis::Auto),
            "y" => Ok(UpAxis::Y),
            "z" => Ok(UpAxis::Z),
            _ => Err(format!("{text:?}: expected {}", UpAxis::NAMES.join(", "))),
        }
    }
}

/// The cosine of the largest angle between the body's axis and +Z for a figure to
/// stand along Z (37 degrees).
const STANDING_COSINE: f64 = 0.8;

/// Frames looked at, evenly spaced, to tell which way the figure stands.
const FRAMES_LOOKED_AT: usize = 64;

/// Whether the clip's figure stands along +Z: in most of its frames (the median over
/// up to 64 evenly spaced ones, the rest pose where there are none),
/// from the ankles (or the pelvis) up to the head (or the neck, or the chest), by the
/// main joints' roles. A Z-up export may stand its rest pose along +Z, or along +Y and
/// turn every frame's root by a quarter turn; both are found. A skeleton whose roles
/// cannot be found is taken to be Y up.
pub fn stands_along_z(clip: &Clip) -> bool {
    let Some((top, bottom)) = ends_of_the_body(&clip.skeleton) else {
        return false;
    };
    let axis_z = |pose: &Pose| {
        let world = global_positions(&clip.skeleton, pose);
        let bottom = bottom.iter().map(|&j| world[j]).sum::<DVec3>() / bottom.len() as f64;
        (world[top] - bottom)
            .try_normalize()
            .map_or(0.0, |axis| axis.z)
    };
    let mut along_z: Vec<f64> = if clip.poses.is_empty() {
        vec![axis_z(&Pose::rest(&clip.skeleton))]
    } else {
        let step = clip.poses.len().div_ceil(FRAMES_LOOKED_AT);
        clip.poses.iter().step_by(step).map(axis_z).collect()
    };
    along_z.sort_by(f64::total_cmp);
    along_z[along_z.len() / 2] >= STANDING_COSINE
}

/// The top of the body (head, else neck, else chest) and its bottom (the ankles, else
/// the pelvis), by the main joints' roles.
fn ends_of_the_body(skeleton: &Skeleton) -> Option<(usize, Vec<usize>)> {
    let roles = main_joint_map(skeleton).ok()?;
    let joint = |role: &str| roles.iter().find(|(r, _)| *r == role).map(|&(_, j)| j);
    let top = ["head", "neck", "chest"].into_iter().find_map(joint)?;
    let ankles: Vec<usize> = ["l_ankle", "r_ankle"]
        .into_iter()
        .filter_map(joint)
        .collect();
    let bottom = if ankles.is_empty() {
        vec![joint("pelvis")?]
    } else {
        ankles
    };
    Some((top, bottom))
}

/// Turns a Z-up clip onto Y up (the quarter turn about X taking +Z to +Y), in place.
pub fn turn_z_up_to_y_up(clip: &mut Clip) {
    let turn = DQuat::from_rotation_x(-std::f64::consts::FRAC_PI_2);
    let joints = clip
        .skeleton
        .joints()
        .iter()
        .cloned()
        .map(|mut joint| {
            joint.offset = turn * joint.offset;
            joint.end_site = joint.end_site.map(|end| turn * end);
            joint
        })
        .collect();
    clip.skeleton = Skeleton::new(joints).expect("the same tree, its offsets turned");
    for pose in &mut clip.poses {
        pose.root_position = turn * pose.root_position;
        for rotation in &mut pose.rotations {
            *rotation = (turn * *rotation * turn.inverse()).normalize();
        }
        for translation in &mut pose.translations {
            *translation = turn * *translation;
        }
    }
}

/// Applies `up` to a clip as read: turned onto Y up where it is (or, for
/// [`UpAxis::Auto`], looks) Z up. Returns whether it was turned.
pub fn settle_up(clip: &mut Clip, up: UpAxis) -> bool {
    let turn = match up {
        UpAxis::Y => false,
        UpAxis::Z => true,
        UpAxis::Auto => stands_along_z(clip),
    };
    if turn {
        turn_z_up_to_y_up(clip);
    }
    turn
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Channel, Joint};

    fn figure(up: DVec3, forward: DVec3) -> Clip {
        let side = up.cross(forward);
        let joint = |name: &str, parent, offset| Joint {
            name: String::from(name),
            parent,
            offset,
            channels: vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation],
            end_site: None,
        };
        let mut root = joint("Hips", None, up * 90.0);
        root.channels.splice(
            0..0,
            [Channel::Xposition, Channel::Yposition, Channel::Zposition],
        );
        let skeleton = Skeleton::new(vec![
            root,
            joint("Spine", Some(0), up * 20.0),
            joint("Neck", Some(1), up * 30.0),
            joint("Head", Some(2), up * 15.0),
            joint("LeftUpLeg", Some(0), side * 10.0),
            joint("LeftLeg", Some(4), -up * 45.0),
            joint("LeftFoot", Some(5), -up * 45.0),
            joint("RightUpLeg", Some(0), -side * 10.0),
            joint("RightLeg", Some(7), -up * 45.0),
            joint("RightFoot", Some(8), -up * 45.0 + forward * 3.0),
        ])
        .unwrap();
        let mut pose = Pose::rest(&skeleton);
        pose.root_position = up * 90.0 + forward * 25.0;
        pose.rotations[5] = DQuat::from_axis_angle(side, 0.4);
        pose.rotations[0] = DQuat::from_axis_angle(up, 0.7);
        Clip {
            name: "figure".into(),
            skeleton,
            frame_time: 1.0 / 30.0,
            poses: vec![pose],
        }
    }

    #[test]
    fn a_figure_standing_along_z_is_found_and_turned_so_that_every_joint_is_its_turned_self() {
        let mut clip = figure(DVec3::Z, DVec3::NEG_Y);
        assert!(stands_along_z(&clip));
        let before = global_positions(&clip.skeleton, &clip.poses[0]);
        assert!(settle_up(&mut clip, UpAxis::Auto));
        let after = global_positions(&clip.skeleton, &clip.poses[0]);
        for (b, a) in before.iter().zip(&after) {
            let turned = DVec3::new(b.x, b.z, -b.y);
            assert!((turned - *a).length() < 1e-9, "{b} -> {a}");
        }
        assert!(!stands_along_z(&clip), "now Y up");
        // The head is above the feet along +Y by the figure's height.
        assert!(after[3].y - after[6].y > 150.0);
    }

    #[test]
    fn a_y_up_figure_is_left_as_it_is_unless_z_is_asked_for() {
        let clip = figure(DVec3::Y, DVec3::Z);
        assert!(!stands_along_z(&clip));
        let mut auto = clip.clone();
        assert!(!settle_up(&mut auto, UpAxis::Auto));
        assert_eq!(auto.poses, clip.poses);
        let mut asked = clip.clone();
        assert!(settle_up(&mut asked, UpAxis::Z));
        assert_ne!(asked.poses, clip.poses);
        // Lying on its back along -Z is not standing along +Z either.
        assert!(!stands_along_z(&figure(DVec3::NEG_Z, DVec3::Y)));
    }

    #[test]
    fn a_rest_pose_along_y_whose_every_frame_turns_the_root_onto_z_is_z_up() {
        let mut clip = figure(DVec3::Y, DVec3::Z);
        let quarter = DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2);
        for pose in &mut clip.poses {
            pose.rotations[0] = quarter * pose.rotations[0];
        }
        assert!(stands_along_z(&clip));
        assert!(settle_up(&mut clip, UpAxis::Auto));
        assert!(!stands_along_z(&clip));
    }

    #[test]
    fn up_is_parsed_by_name() {
        assert_eq!("Z".parse::<UpAxis>(), Ok(UpAxis::Z));
        assert_eq!("auto".parse::<UpAxis>(), Ok(UpAxis::Auto));
        assert!("x"
            .parse::<UpAxis>()
            .unwrap_err()
            .contains("expected auto, y, z"));
    }
}
