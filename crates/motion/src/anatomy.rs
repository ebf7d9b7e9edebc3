//! Anatomical joint angles: a hinge joint's flexion, the angle between its two bones
//! (0 = straight), read from the joints' positions, so it is one trace in [0°, 180°]
//! that never wraps, whatever the skeleton's channel order or rest pose.

use crate::main_joints::main_joint_map;
use crate::{global_positions, Clip, Skeleton};

/// A hinge joint (a knee or an elbow) and the joints at the far ends of its two bones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Hinge {
    /// The main-joint role it plays: `l_knee`, `r_knee`, `l_elbow` or `r_elbow`.
    pub role: &'static str,
    /// The joint at the hinge (the knee).
    pub joint: usize,
    /// The joint at the top of the upper bone (the hip).
    pub proximal: usize,
    /// The joint at the end of the lower bone (the ankle).
    pub distal: usize,
}

/// The hinge roles and their upper and lower neighbours among the main joints.
const HINGES: [(&str, &str, &str); 4] = [
    ("l_knee", "l_hip", "l_ankle"),
    ("r_knee", "r_hip", "r_ankle"),
    ("l_elbow", "l_shoulder", "l_wrist"),
    ("r_elbow", "r_shoulder", "r_wrist"),
];

impl Hinge {
    /// The hinge that `joint` of `skeleton` is, when it plays a knee or elbow role
    /// ([`main_joint_map`]) and the joints above and below it are found; None for
    /// any other joint.
    pub fn of(skeleton: &Skeleton, joint: usize) -> Option<Hinge> {
        let roles = main_joint_map(skeleton).ok()?;
        let role_of = |j: usize| roles.iter().find(|(_, i)| *i == j).map(|(r, _)| *r);
        let joint_of = |role: &str| roles.iter().find(|(r, _)| *r == role).map(|(_, i)| *i);
        let role = role_of(joint)?;
        let (_, upper, lower) = HINGES.iter().find(|(hinge, _, _)| *hinge == role)?;
        Some(Hinge {
            role,
            joint,
            proximal: joint_of(upper)?,
            distal: joint_of(lower)?,
        })
    }

    /// The flexion (degrees) at each frame of `clip`: the angle between the upper
    /// bone's direction (proximal to hinge) and the lower bone's (hinge to distal),
    /// 0 for a straight limb, approaching 180 for a fully folded one.
    pub fn flexion_degrees(&self, clip: &Clip) -> Vec<f64> {
        clip.poses
            .iter()
            .map(|pose| {
                let at = global_positions(&clip.skeleton, pose);
                let upper = at[self.joint] - at[self.proximal];
                let lower = at[self.distal] - at[self.joint];
                // atan2 of |a x b| and a . b: exact near 0 and 180, where acos is not.
                upper
                    .cross(lower)
                    .length()
                    .atan2(upper.dot(lower))
                    .to_degrees()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Channel, Joint, Pose};
    use glam::{DQuat, DVec3};

    fn leg() -> Skeleton {
        let joint = |name: &str, parent, offset| Joint {
            name: name.into(),
            parent,
            offset,
            channels: vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation],
            end_site: None,
        };
        Skeleton::new(vec![
            joint("pelvis", None, DVec3::new(0.0, 90.0, 0.0)),
            joint("l_hip", Some(0), DVec3::new(10.0, 0.0, 0.0)),
            joint("l_knee", Some(1), DVec3::new(0.0, -45.0, 0.0)),
            joint("l_ankle", Some(2), DVec3::new(0.0, -45.0, 0.0)),
            joint("r_hip", Some(0), DVec3::new(-10.0, 0.0, 0.0)),
            joint("r_knee", Some(4), DVec3::new(0.0, -45.0, 0.0)),
            joint("r_ankle", Some(5), DVec3::new(0.0, -45.0, 0.0)),
        ])
        .unwrap()
    }

    #[test]
    fn a_knee_bent_by_a_turn_past_a_half_reads_as_its_bend_not_a_wrap() {
        let skeleton = leg();
        let knee = skeleton.index_of("l_knee").unwrap();
        let hinge = Hinge::of(&skeleton, knee).expect("the knee is a hinge");
        assert_eq!(hinge.proximal, skeleton.index_of("l_hip").unwrap());
        assert_eq!(hinge.distal, skeleton.index_of("l_ankle").unwrap());
        assert!(Hinge::of(&skeleton, skeleton.index_of("l_hip").unwrap()).is_none());
        let poses = [0.0f64, 30.0, 90.0, 179.0, -90.0]
            .iter()
            .map(|degrees| {
                let mut pose = Pose::rest(&skeleton);
                pose.rotations[knee] = DQuat::from_rotation_x(degrees.to_radians());
                pose
            })
            .collect();
        let clip = Clip {
            name: "leg".into(),
            skeleton,
            frame_time: 0.1,
            poses,
        };
        let flexion = hinge.flexion_degrees(&clip);
        for (got, expected) in flexion.iter().zip([0.0, 30.0, 90.0, 179.0, 90.0]) {
            assert!((got - expected).abs() < 1e-9, "{got} against {expected}");
        }
    }
}
