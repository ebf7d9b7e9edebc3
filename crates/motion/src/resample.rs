//! Resampling a clip to another frame rate: slerp for rotations, linear for the
//! root's position and joint translations.

use crate::clip::{Clip, Pose};
use crate::error::{MotionError, Result};
use crate::quat;

/// The most frames a resampled clip may have (a guard against absurd rates).
pub const MAX_RESAMPLED_FRAMES: usize = 50_000_000;

/// Resamples `clip` to `fps` frames per second.
///
/// The duration (frames times frame time) is kept: the result has
/// `round(duration * fps)` frames (at least one if the clip has any), frame `i` at
/// time `i / fps`, and `frame_time` exactly `1 / fps`. Between two source frames,
/// rotations are slerped the short way and positions interpolated linearly; times
/// past the last source frame hold it. A rate that is not a finite positive number
/// is an error.
pub fn resample(clip: &Clip, fps: f64) -> Result<Clip> {
    if !(fps.is_finite() && fps > 0.0) {
        return Err(MotionError::Invalid(format!(
            "cannot resample clip '{}' to {fps} fps: the frame rate must be a positive number",
            clip.name
        )));
    }
    let frame_time = 1.0 / fps;
    let source_frames = clip.frames();
    let wanted = (clip.duration_s() * fps).round();
    if wanted > MAX_RESAMPLED_FRAMES as f64 {
        return Err(MotionError::Invalid(format!(
            "resampling clip '{}' to {fps} fps would give {wanted} frames (at most {MAX_RESAMPLED_FRAMES})",
            clip.name
        )));
    }
    let frames = if source_frames == 0 {
        0
    } else {
        (wanted as usize).max(1)
    };
    // Source frames per output frame.
    let step = frame_time / clip.frame_time;
    let last = source_frames.saturating_sub(1);
    let poses = (0..frames)
        .map(|i| {
            let at = i as f64 * step;
            let below = (at.floor() as usize).min(last);
            let fraction = (at - below as f64).clamp(0.0, 1.0);
            if below == last || fraction < 1e-12 {
                clip.poses[below].clone()
            } else {
                interpolate(&clip.poses[below], &clip.poses[below + 1], fraction)
            }
        })
        .collect();
    let mut resampled = Clip {
        name: clip.name.clone(),
        skeleton: clip.skeleton.clone(),
        frame_time,
        poses,
    };
    resampled.make_rotations_continuous();
    Ok(resampled)
}

/// The pose a fraction `t` of the way from `a` to `b`.
pub fn interpolate(a: &Pose, b: &Pose, t: f64) -> Pose {
    Pose {
        root_position: a.root_position.lerp(b.root_position, t),
        rotations: a
            .rotations
            .iter()
            .zip(&b.rotations)
            .map(|(&qa, &qb)| quat::slerp(qa, qb, t))
            .collect(),
        translations: a
            .translations
            .iter()
            .zip(&b.translations)
            .map(|(&ta, &tb)| ta.lerp(tb, t))
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skeleton::{Channel, Joint, Skeleton};
    use glam::{DQuat, DVec3};

    fn two_joint_clip(frames: usize, frame_time: f64) -> Clip {
        let channels = vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation];
        let skeleton = Skeleton::new(vec![
            Joint {
                name: "hip".into(),
                parent: None,
                offset: DVec3::ZERO,
                channels: channels.clone(),
                end_site: None,
            },
            Joint {
                name: "knee".into(),
                parent: Some(0),
                offset: DVec3::new(0.0, -40.0, 0.0),
                channels,
                end_site: Some(DVec3::new(0.0, -40.0, 0.0)),
            },
        ])
        .unwrap();
        let poses = (0..frames)
            .map(|f| {
                let t = f as f64 * frame_time;
                Pose {
                    root_position: DVec3::new(10.0 * t, 90.0, 0.0),
                    rotations: vec![DQuat::from_rotation_y(0.5 * t), DQuat::from_rotation_x(t)],
                    translations: Vec::new(),
                }
            })
            .collect();
        Clip {
            name: "swing".into(),
            skeleton,
            frame_time,
            poses,
        }
    }

    #[test]
    fn keeps_duration_and_sets_exact_frame_time() {
        let clip = two_joint_clip(120, 1.0 / 120.0);
        let out = resample(&clip, 30.0).unwrap();
        assert_eq!(out.frame_time, 1.0 / 30.0);
        assert_eq!(out.frames(), 30);
        assert!((out.duration_s() - clip.duration_s()).abs() < 1e-12);
        let up = resample(&clip, 200.0).unwrap();
        assert_eq!(up.frames(), 200);
        assert_eq!(up.frame_time, 1.0 / 200.0);
    }

    #[test]
    fn interpolates_rotations_and_root_in_time() {
        // Rotations and the root are linear in time in the source, so the resampled
        // frame at time t matches the source's formula at t.
        let clip = two_joint_clip(60, 1.0 / 60.0);
        let out = resample(&clip, 45.0).unwrap();
        for (i, pose) in out.poses.iter().enumerate().take(44) {
            let t = i as f64 / 45.0;
            assert!((pose.root_position.x - 10.0 * t).abs() < 1e-9, "frame {i}");
            let expected = DQuat::from_rotation_x(t);
            assert!(
                quat::angle_between(pose.rotations[1], expected) < 1e-9,
                "frame {i}"
            );
            let expected = DQuat::from_rotation_y(0.5 * t);
            assert!(
                quat::angle_between(pose.rotations[0], expected) < 1e-9,
                "frame {i}"
            );
        }
    }

    #[test]
    fn same_rate_is_the_same_clip() {
        let clip = two_joint_clip(50, 0.016667);
        let out = resample(&clip, 1.0 / 0.016667).unwrap();
        assert_eq!(out.frames(), 50);
        for (a, b) in out.poses.iter().zip(&clip.poses) {
            assert!((a.root_position - b.root_position).length() < 1e-9);
            for (qa, qb) in a.rotations.iter().zip(&b.rotations) {
                assert!(quat::angle_between(*qa, *qb) < 1e-9);
            }
        }
    }

    #[test]
    fn slerps_the_short_way() {
        let mut clip = two_joint_clip(2, 1.0);
        clip.poses[0].rotations[1] = DQuat::from_rotation_x(0.1);
        // The same kind of small step, stored with the opposite sign.
        clip.poses[1].rotations[1] = -DQuat::from_rotation_x(0.3);
        let out = resample(&clip, 2.0).unwrap();
        assert_eq!(out.frames(), 4);
        let middle = out.poses[1].rotations[1];
        assert!(quat::angle_between(middle, DQuat::from_rotation_x(0.2)) < 1e-9);
    }

    #[test]
    fn bad_rates_are_errors() {
        let clip = two_joint_clip(10, 0.1);
        for fps in [0.0, -30.0, f64::NAN, f64::INFINITY, 1e300] {
            let error = resample(&clip, fps).unwrap_err().to_string();
            assert!(error.contains("swing"), "{error}");
        }
    }

    #[test]
    fn empty_clip_stays_empty() {
        let clip = two_joint_clip(0, 0.1);
        let out = resample(&clip, 24.0).unwrap();
        assert_eq!(out.frames(), 0);
        assert_eq!(out.frame_time, 1.0 / 24.0);
    }

    #[test]
    fn interpolates_joint_translations() {
        let mut clip = two_joint_clip(2, 1.0);
        clip.poses[0].translations = vec![DVec3::ZERO, DVec3::new(0.0, -40.0, 0.0)];
        clip.poses[1].translations = vec![DVec3::ZERO, DVec3::new(0.0, -20.0, 0.0)];
        let out = resample(&clip, 4.0).unwrap();
        assert!((out.poses[2].translations[1].y + 30.0).abs() < 1e-12);
    }
}
