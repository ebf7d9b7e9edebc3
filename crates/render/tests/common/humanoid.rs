//! A synthetic humanoid on the main-joint roles, and a clip of it walking in place,
//! for figure tests (positions in centimetres, Y up, facing +Z).

use choreo_motion::{Channel, Clip, Joint, Pose, Skeleton, MAIN_JOINTS};
use glam::{DQuat, DVec3};

pub fn offset_of(name: &str) -> DVec3 {
    match name {
        "pelvis" => DVec3::new(0.0, 95.0, 0.0),
        "spine" => DVec3::new(0.0, 10.0, 0.0),
        "spine1" => DVec3::new(0.0, 12.0, 0.0),
        "chest" => DVec3::new(0.0, 14.0, 0.0),
        "neck" => DVec3::new(0.0, 18.0, 0.0),
        "head" => DVec3::new(0.0, 10.0, 0.0),
        "l_clavicle" => DVec3::new(4.0, 14.0, 0.0),
        "r_clavicle" => DVec3::new(-4.0, 14.0, 0.0),
        "l_shoulder" => DVec3::new(14.0, 0.0, 0.0),
        "r_shoulder" => DVec3::new(-14.0, 0.0, 0.0),
        "l_elbow" | "r_elbow" => DVec3::new(0.0, -28.0, 0.0),
        "l_wrist" | "r_wrist" => DVec3::new(0.0, -25.0, 0.0),
        "l_hip" => DVec3::new(9.0, -4.0, 0.0),
        "r_hip" => DVec3::new(-9.0, -4.0, 0.0),
        "l_knee" | "r_knee" => DVec3::new(0.0, -42.0, 0.0),
        "l_ankle" | "r_ankle" => DVec3::new(0.0, -41.0, 0.0),
        "l_toe" | "r_toe" => DVec3::new(0.0, -8.0, 13.0),
        _ => DVec3::ZERO,
    }
}

pub fn skeleton() -> Skeleton {
    let rotations = vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation];
    let joints = MAIN_JOINTS
        .iter()
        .map(|role| {
            let mut channels = rotations.clone();
            if role.parent.is_none() {
                channels = [Channel::Xposition, Channel::Yposition, Channel::Zposition]
                    .into_iter()
                    .chain(rotations.clone())
                    .collect();
            }
            Joint {
                name: role.name.into(),
                parent: role
                    .parent
                    .map(|p| MAIN_JOINTS.iter().position(|r| r.name == p).unwrap()),
                offset: offset_of(role.name),
                channels,
                end_site: (role.name == "head").then_some(DVec3::new(0.0, 14.0, 0.0)),
            }
        })
        .collect();
    Skeleton::new(joints).unwrap()
}

/// A posture at phase `t` (radians) of a walk in place, drifting forward slowly.
pub fn walking_pose(skeleton: &Skeleton, t: f64) -> Pose {
    let mut pose = Pose::rest(skeleton);
    let set = |pose: &mut Pose, name: &str, q: DQuat| {
        pose.rotations[skeleton.index_of(name).unwrap()] = q;
    };
    let swing = 0.5 * t.sin();
    set(&mut pose, "l_hip", DQuat::from_rotation_x(-swing));
    set(&mut pose, "r_hip", DQuat::from_rotation_x(swing));
    set(
        &mut pose,
        "l_knee",
        DQuat::from_rotation_x(0.6 * (0.5 + 0.5 * (t + 1.0).sin())),
    );
    set(
        &mut pose,
        "r_knee",
        DQuat::from_rotation_x(0.6 * (0.5 - 0.5 * (t + 1.0).sin())),
    );
    set(
        &mut pose,
        "l_shoulder",
        DQuat::from_rotation_x(swing * 0.8) * DQuat::from_rotation_z(0.25),
    );
    set(
        &mut pose,
        "r_shoulder",
        DQuat::from_rotation_x(-swing * 0.8) * DQuat::from_rotation_z(-0.25),
    );
    set(&mut pose, "l_elbow", DQuat::from_rotation_x(-0.4));
    set(&mut pose, "r_elbow", DQuat::from_rotation_x(-0.4));
    set(&mut pose, "chest", DQuat::from_rotation_y(0.15 * t.sin()));
    pose.root_position = DVec3::new(0.0, 95.0 + 2.0 * (2.0 * t).cos(), 6.0 * t);
    pose
}

pub fn walking_clip(frames: usize) -> Clip {
    let skeleton = skeleton();
    let poses = (0..frames)
        .map(|i| walking_pose(&skeleton, i as f64 * 0.2))
        .collect();
    Clip {
        name: "walk".into(),
        skeleton,
        frame_time: 1.0 / 30.0,
        poses,
    }
}
