//! The corpus's skeleton: the 22 main-joint roles with an adult dancer's limb lengths.
//!
//! Centimetres, Y up, the figure facing +Z at rest (its left is +X), standing with the
//! legs straight and the arms hanging at the sides. The root (`pelvis`) has six
//! channels, `Xposition Yposition Zposition Zrotation Xrotation Yrotation`; every other
//! joint three, `Zrotation Xrotation Yrotation`. The root's offset is zero: its position
//! channels carry the whole root position, so every BVH reader places it alike.

use choreo_motion::{Channel, Joint, Skeleton, MAIN_JOINTS};
use glam::DVec3;

/// Height of the pelvis (the root) above the floor in the rest pose, in cm.
pub const PELVIS_HEIGHT: f64 = 100.0;
/// Thigh length (hip to knee), cm.
pub const THIGH: f64 = 44.0;
/// Shin length (knee to ankle), cm.
pub const SHIN: f64 = 42.0;
/// The ankle-to-ball offset of the foot at rest.
pub const FOOT: DVec3 = DVec3::new(0.0, -6.0, 13.0);
/// Height of the toe joint (the ball of the foot) when the foot is on the floor.
pub const BALL_HEIGHT: f64 = 2.0;

/// Offsets from the parent, by role name (cm), and the end sites of the leaves.
pub const OFFSETS: [(&str, [f64; 3]); 22] = [
    ("pelvis", [0.0, 0.0, 0.0]),
    ("spine", [0.0, 8.0, -2.0]),
    ("spine1", [0.0, 10.0, 0.0]),
    ("chest", [0.0, 10.0, 1.0]),
    ("neck", [0.0, 19.0, -1.0]),
    ("head", [0.0, 10.0, 2.0]),
    ("l_clavicle", [3.0, 16.0, 0.0]),
    ("l_shoulder", [14.0, 0.0, -1.0]),
    ("l_elbow", [0.0, -28.0, 0.0]),
    ("l_wrist", [0.0, -25.0, 0.0]),
    ("r_clavicle", [-3.0, 16.0, 0.0]),
    ("r_shoulder", [-14.0, 0.0, -1.0]),
    ("r_elbow", [0.0, -28.0, 0.0]),
    ("r_wrist", [0.0, -25.0, 0.0]),
    ("l_hip", [9.0, -6.0, 0.0]),
    ("l_knee", [0.0, -THIGH, 0.0]),
    ("l_ankle", [0.0, -SHIN, 0.0]),
    ("l_toe", [FOOT.x, FOOT.y, FOOT.z]),
    ("r_hip", [-9.0, -6.0, 0.0]),
    ("r_knee", [0.0, -THIGH, 0.0]),
    ("r_ankle", [0.0, -SHIN, 0.0]),
    ("r_toe", [FOOT.x, FOOT.y, FOOT.z]),
];

/// End sites of the leaves: the top of the head, the hands' fingertips, the toes' tips.
pub const END_SITES: [(&str, [f64; 3]); 5] = [
    ("head", [0.0, 15.0, 0.0]),
    ("l_wrist", [0.0, -18.0, 0.0]),
    ("r_wrist", [0.0, -18.0, 0.0]),
    ("l_toe", [0.0, -2.0, 6.0]),
    ("r_toe", [0.0, -2.0, 6.0]),
];

/// The corpus skeleton (see the module documentation).
pub fn ballet_skeleton() -> Skeleton {
    let joints = MAIN_JOINTS
        .iter()
        .zip(OFFSETS)
        .map(|(role, (name, offset))| {
            debug_assert_eq!(role.name, name);
            let parent = role
                .parent
                .and_then(|p| MAIN_JOINTS.iter().position(|j| j.name == p));
            let mut channels = Vec::new();
            if parent.is_none() {
                channels.extend([Channel::Xposition, Channel::Yposition, Channel::Zposition]);
            }
            channels.extend([Channel::Zrotation, Channel::Xrotation, Channel::Yrotation]);
            let end_site = END_SITES
                .iter()
                .find(|(leaf, _)| *leaf == name)
                .map(|(_, e)| DVec3::from_array(*e));
            Joint {
                name: name.to_string(),
                parent,
                offset: DVec3::from_array(offset),
                channels,
                end_site,
            }
        })
        .collect();
    Skeleton::new(joints).expect("the corpus skeleton is parents-first by construction")
}

/// Joint indices of one leg, hip to toe.
#[derive(Debug, Clone, Copy)]
pub struct Leg {
    pub hip: usize,
    pub knee: usize,
    pub ankle: usize,
    pub toe: usize,
}

/// The left leg (index 0) and the right leg (index 1), by role order in [`MAIN_JOINTS`].
pub const LEGS: [Leg; 2] = [
    Leg {
        hip: 14,
        knee: 15,
        ankle: 16,
        toe: 17,
    },
    Leg {
        hip: 18,
        knee: 19,
        ankle: 20,
        toe: 21,
    },
];

#[cfg(test)]
mod tests {
    use super::*;
    use choreo_motion::{global_positions, Pose};

    #[test]
    fn rest_pose_stands_on_the_floor() {
        let skeleton = ballet_skeleton();
        assert_eq!(skeleton.len(), 22);
        for (joint, role) in skeleton.joints().iter().zip(MAIN_JOINTS) {
            assert_eq!(joint.name, role.name);
        }
        let mut pose = Pose::rest(&skeleton);
        pose.root_position = DVec3::new(0.0, PELVIS_HEIGHT, 0.0);
        let positions = global_positions(&skeleton, &pose);
        for leg in LEGS {
            assert!((positions[leg.toe].y - BALL_HEIGHT).abs() < 1e-9);
        }
        // Left is +X when facing +Z.
        assert!(positions[LEGS[0].hip].x > 0.0 && positions[7].x > 0.0);
        let top = positions[5].y + 15.0;
        assert!((165.0..180.0).contains(&top), "height {top}");
    }
}
