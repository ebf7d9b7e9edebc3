//! Synthetic figures and motions for the unit tests (centimetre units, Y up, 30 fps).

use choreo_motion::{Channel, Clip, Joint, Pose, Skeleton};
use glam::{DQuat, DVec3};

fn joint(name: &str, parent: Option<usize>, offset: [f64; 3]) -> Joint {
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
        offset: DVec3::from_array(offset),
        channels,
        end_site: None,
    }
}

/// A root and one child 10 units along X.
pub fn two_joint_skeleton() -> Skeleton {
    Skeleton::new(vec![
        joint("pelvis", None, [0.0, 1.0, 0.0]),
        joint("spine", Some(0), [10.0, 0.0, 0.0]),
    ])
    .expect("a valid skeleton")
}

/// A 170 cm figure named by the main-joint roles, facing +Z at rest (its left on +X),
/// ankles 6 cm and toes 0 cm above the floor.
pub fn figure_skeleton() -> Skeleton {
    let joints = vec![
        joint("pelvis", None, [0.0, 90.0, 0.0]),          // 0
        joint("spine", Some(0), [0.0, 10.0, 0.0]),        // 1
        joint("chest", Some(1), [0.0, 20.0, 0.0]),        // 2
        joint("neck", Some(2), [0.0, 25.0, 0.0]),         // 3
        joint("head", Some(3), [0.0, 15.0, 0.0]),         // 4
        joint("l_shoulder", Some(2), [18.0, 20.0, 0.0]),  // 5
        joint("l_elbow", Some(5), [0.0, -28.0, 0.0]),     // 6
        joint("l_wrist", Some(6), [0.0, -25.0, 0.0]),     // 7
        joint("r_shoulder", Some(2), [-18.0, 20.0, 0.0]), // 8
        joint("r_elbow", Some(8), [0.0, -28.0, 0.0]),     // 9
        joint("r_wrist", Some(9), [0.0, -25.0, 0.0]),     // 10
        joint("l_hip", Some(0), [10.0, 0.0, 0.0]),        // 11
        joint("l_knee", Some(11), [0.0, -42.0, 0.0]),     // 12
        joint("l_ankle", Some(12), [0.0, -42.0, 0.0]),    // 13
        joint("l_toe", Some(13), [0.0, -6.0, 12.0]),      // 14
        joint("r_hip", Some(0), [-10.0, 0.0, 0.0]),       // 15
        joint("r_knee", Some(15), [0.0, -42.0, 0.0]),     // 16
        joint("r_ankle", Some(16), [0.0, -42.0, 0.0]),    // 17
        joint("r_toe", Some(17), [0.0, -6.0, 12.0]),      // 18
    ];
    Skeleton::new(joints).expect("a valid skeleton")
}

/// A figure stepping along `heading` (radians about Y from +Z): legs and arms swing
/// about X in antiphase with a period of 30 frames, the root advances 2 cm a frame.
pub fn walking_clip(frames: usize, heading: f64) -> Clip {
    let skeleton = figure_skeleton();
    let turn = DQuat::from_rotation_y(heading);
    let direction = turn * DVec3::Z;
    let poses = (0..frames)
        .map(|t| {
            let phase = 2.0 * std::f64::consts::PI * t as f64 / 30.0;
            let swing = 0.4 * phase.sin();
            let mut pose = Pose::rest(&skeleton);
            pose.root_position = DVec3::new(0.0, 90.0 + 1.5 * (2.0 * phase).cos(), 0.0)
                + direction * (2.0 * t as f64);
            pose.rotations[0] = turn * DQuat::from_rotation_z(0.05 * phase.sin());
            pose.rotations[11] = DQuat::from_rotation_x(-swing);
            pose.rotations[12] = DQuat::from_rotation_x(0.3 + 0.3 * phase.cos());
            pose.rotations[15] = DQuat::from_rotation_x(swing);
            pose.rotations[16] = DQuat::from_rotation_x(0.3 - 0.3 * phase.cos());
            pose.rotations[5] = DQuat::from_rotation_x(swing);
            pose.rotations[8] = DQuat::from_rotation_x(-swing);
            pose.rotations[3] = DQuat::from_rotation_y(0.2 * (0.5 * phase).sin());
            pose
        })
        .collect();
    Clip {
        name: format!("walk-{heading}"),
        skeleton,
        frame_time: 1.0 / 30.0,
        poses,
    }
}
