//! Synthetic dance clips on the main-joint skeleton, for examples, tests and benchmarks
//! before (or without) real motion capture.

use choreo_motion::{Channel, Clip, Joint, Pose, Skeleton, MAIN_JOINTS};
use glam::{DQuat, DVec3};

/// The 22 main joints with plausible offsets (centimetres, Y up).
pub fn main_joint_skeleton() -> Skeleton {
    let offset = |name: &str| -> DVec3 {
        let side = if name.starts_with("l_") { 1.0 } else { -1.0 };
        match name.trim_start_matches("l_").trim_start_matches("r_") {
            "pelvis" => DVec3::new(0.0, 95.0, 0.0),
            "spine" | "spine1" | "chest" => DVec3::new(0.0, 10.0, 0.0),
            "neck" => DVec3::new(0.0, 15.0, 0.0),
            "head" => DVec3::new(0.0, 10.0, 0.0),
            "clavicle" => DVec3::new(side * 5.0, 12.0, 0.0),
            "shoulder" => DVec3::new(side * 12.0, 0.0, 0.0),
            "elbow" => DVec3::new(side * 28.0, 0.0, 0.0),
            "wrist" => DVec3::new(side * 25.0, 0.0, 0.0),
            "hip" => DVec3::new(side * 9.0, 0.0, 0.0),
            "knee" => DVec3::new(0.0, -42.0, 0.0),
            "ankle" => DVec3::new(0.0, -40.0, 0.0),
            _ => DVec3::new(0.0, -8.0, 12.0),
        }
    };
    let rotation = vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation];
    let joints = MAIN_JOINTS
        .iter()
        .map(|role| Joint {
            name: role.name.to_string(),
            parent: role
                .parent
                .and_then(|p| MAIN_JOINTS.iter().position(|j| j.name == p)),
            offset: offset(role.name),
            channels: if role.parent.is_none() {
                let mut c = vec![Channel::Xposition, Channel::Yposition, Channel::Zposition];
                c.extend(rotation.clone());
                c
            } else {
                rotation.clone()
            },
            end_site: None,
        })
        .collect();
    Skeleton::new(joints).expect("the main joints are listed parents first")
}

/// A take of `frames` frames at `fps`: every joint swings on its own sines (phases and
/// tempo from `variant`), the pelvis turns slowly and the root travels.
pub fn dance_clip(variant: u64, frames: usize, fps: f64) -> Clip {
    let skeleton = main_joint_skeleton();
    let tempo = 0.6 + 0.15 * (variant % 5) as f64;
    let poses = (0..frames)
        .map(|i| {
            let t = i as f64 / fps;
            let rotations = (0..skeleton.len())
                .map(|j| {
                    let phase = (j as f64 * 0.7 + variant as f64 * 1.3) % std::f64::consts::TAU;
                    let amplitude = if j == 0 { 0.25 } else { 0.6 };
                    let w = std::f64::consts::TAU * tempo * (1.0 + 0.1 * (j % 3) as f64);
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
