//! The LAFAN1 protocol adapted to our data: which windows, and how each is normalised.
//!
//! Clips are first reduced to the main joints and resampled to the protocol's rate
//! ([`prepare_clip`]). A window is `window_frames` frames (65) starting every
//! `offset` frames (40) of a clip; for a transition of n frames its frames 0..context
//! (0-9) are the context, the next n are to be generated and frame context + n is the
//! target, so every length is measured on the same windows. Each window is centred
//! and turned at its last context frame A ([`normalise_window`]).

use crate::error::{EvalError, Result};
use choreo_motion::inbetween::Window;
use choreo_motion::{global_positions, Clip, Pose, Skeleton};
use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// The protocol's parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Protocol {
    /// Frames per second that clips are resampled to (30).
    pub fps: f64,
    /// Context frames before the transition (10); the last is A.
    pub context: usize,
    /// Frames between window starts (40).
    pub offset: usize,
    /// Frames in a window (65); the longest transition is window_frames - context - 1.
    pub window_frames: usize,
    /// Transition lengths n to measure (5, 15, 30).
    pub lengths: Vec<usize>,
}

impl Default for Protocol {
    fn default() -> Self {
        Protocol {
            fps: 30.0,
            context: 10,
            offset: 40,
            window_frames: 65,
            lengths: vec![5, 15, 30],
        }
    }
}

impl Protocol {
    /// Checks that the parameters describe at least one measurable transition.
    pub fn validate(&self) -> Result<()> {
        if !(self.fps.is_finite() && self.fps > 0.0) {
            return Err(EvalError::Invalid(format!(
                "the protocol's fps must be positive, not {}",
                self.fps
            )));
        }
        if self.context == 0 || self.offset == 0 {
            return Err(EvalError::Invalid(
                "the protocol needs at least one context frame and a positive window offset".into(),
            ));
        }
        if self.lengths.is_empty() {
            return Err(EvalError::Invalid(
                "expected at least one transition length".into(),
            ));
        }
        let longest = self.longest_transition();
        for &n in &self.lengths {
            if n == 0 || n > longest {
                return Err(EvalError::Invalid(format!(
                    "transition length {n} is outside 1..={longest} (windows of {} frames with {} context frames and a target)",
                    self.window_frames, self.context
                )));
            }
        }
        Ok(())
    }

    /// Whether a clip at `fps` is at the protocol's rate: within 0.01%, since files
    /// round their frame time (BVH's `0.033333` is 30.00003 fps).
    pub fn same_rate(&self, fps: f64) -> bool {
        (fps - self.fps).abs() <= 1e-4 * self.fps
    }

    /// The longest transition a window holds.
    pub fn longest_transition(&self) -> usize {
        self.window_frames.saturating_sub(self.context + 1)
    }

    /// The first frames of the windows of a clip with `frames` frames.
    pub fn window_starts(&self, frames: usize) -> Vec<usize> {
        if frames < self.window_frames || self.offset == 0 {
            return Vec::new();
        }
        (0..=frames - self.window_frames)
            .step_by(self.offset)
            .collect()
    }
}

/// Reduces a clip to the main joints, resamples it to the protocol's rate (unless it
/// is already within 0.01% of it) and makes its rotations hemisphere-continuous: the
/// form every clip is evaluated in.
pub fn prepare_clip(clip: &Clip, protocol: &Protocol) -> Result<Clip> {
    let reduced = choreo_motion::reduce::reduce_to_main_joints(clip)?;
    let mut prepared = if protocol.same_rate(reduced.fps()) {
        reduced
    } else {
        choreo_motion::resample::resample(&reduced, protocol.fps)?
    };
    prepared.make_rotations_continuous();
    Ok(prepared)
}

/// Horizontal facing of a pose: the unit forward direction on the floor (Y up).
///
/// Forward is perpendicular to the body's left-right axis: the sum of the unit
/// vectors from the right hip to the left hip and from the right shoulder to the left
/// shoulder (whichever of the pairs exist), flattened onto the floor, crossed with
/// up (a figure facing +Z has its left on +X). Hips and shoulders together keep the
/// direction stable through a twist of the torso. Where neither pair exists or both
/// are vertical, the root's rotation applied to +Z is used, and where that too is
/// vertical, +Z.
pub fn facing(skeleton: &Skeleton, pose: &Pose) -> DVec3 {
    let positions = global_positions(skeleton, pose);
    let mut across = DVec3::ZERO;
    for (left, right) in [("l_hip", "r_hip"), ("l_shoulder", "r_shoulder")] {
        if let (Some(l), Some(r)) = (skeleton.index_of(left), skeleton.index_of(right)) {
            let v = positions[l] - positions[r];
            let flat = DVec3::new(v.x, 0.0, v.z);
            if flat.length() > 1e-9 * v.length().max(1e-300) {
                across += flat.normalize_or_zero();
            }
        }
    }
    let forward = DVec3::new(-across.z, 0.0, across.x);
    if forward.length() > 1e-6 {
        return forward.normalize();
    }
    let root_forward = pose.rotations.first().copied().unwrap_or(DQuat::IDENTITY) * DVec3::Z;
    let flat = DVec3::new(root_forward.x, 0.0, root_forward.z);
    if flat.length() > 1e-6 {
        flat.normalize()
    } else {
        DVec3::Z
    }
}

/// The rigid motion that normalises a window at its pose A: the root's floor point to
/// the origin, then a turn about Y so that A faces +Z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Normalisation {
    pub floor_origin: DVec3,
    pub turn: DQuat,
}

impl Normalisation {
    pub fn at(skeleton: &Skeleton, pose_a: &Pose) -> Normalisation {
        let forward = facing(skeleton, pose_a);
        let yaw = forward.x.atan2(forward.z);
        Normalisation {
            floor_origin: DVec3::new(pose_a.root_position.x, 0.0, pose_a.root_position.z),
            turn: DQuat::from_rotation_y(-yaw),
        }
    }

    /// The pose moved rigidly: only the root's position and rotation change.
    pub fn apply(&self, pose: &Pose) -> Pose {
        let mut out = pose.clone();
        out.root_position = self.turn * (pose.root_position - self.floor_origin);
        if let Some(root) = out.rotations.first_mut() {
            *root = (self.turn * *root).normalize();
        }
        out
    }

    /// The inverse of [`Normalisation::apply`]: a normalised pose moved back.
    pub fn undo(&self, pose: &Pose) -> Pose {
        let mut out = pose.clone();
        let back = self.turn.conjugate();
        out.root_position = back * pose.root_position + self.floor_origin;
        if let Some(root) = out.rotations.first_mut() {
            *root = (back * *root).normalize();
        }
        out
    }
}

/// A window's frames, normalised at its last context frame.
pub fn normalise_window(skeleton: &Skeleton, frames: &[Pose], context: usize) -> Vec<Pose> {
    let Some(pose_a) = frames.get(context.saturating_sub(1)) else {
        return frames.to_vec();
    };
    let normalisation = Normalisation::at(skeleton, pose_a);
    frames.iter().map(|p| normalisation.apply(p)).collect()
}

/// One extracted window: where it came from and its normalised frames.
#[derive(Debug, Clone)]
pub struct ExtractedWindow {
    /// Index of the clip in the list it was taken from.
    pub clip: usize,
    /// First frame in the clip.
    pub start: usize,
    pub frames: Vec<Pose>,
}

impl ExtractedWindow {
    /// The in-betweening problem this window poses at `n` frames: its first `context`
    /// frames lead in, frame `context + n` is the target (`clip` is the one it came from).
    pub fn in_between<'a>(&'a self, clip: &'a Clip, context: usize, n: usize) -> Window<'a> {
        Window {
            skeleton: &clip.skeleton,
            frame_time: clip.frame_time,
            context: &self.frames[..context],
            target: &self.frames[context + n],
            transition_frames: n,
        }
    }
}

/// Every window of every clip, normalised.
pub fn extract_windows(clips: &[Clip], protocol: &Protocol) -> Vec<ExtractedWindow> {
    let mut windows = Vec::new();
    for (index, clip) in clips.iter().enumerate() {
        for start in protocol.window_starts(clip.frames()) {
            let frames = &clip.poses[start..start + protocol.window_frames];
            windows.push(ExtractedWindow {
                clip: index,
                start,
                frames: normalise_window(&clip.skeleton, frames, protocol.context),
            });
        }
    }
    windows
}

#[cfg(test)]
mod tests {
    use super::*;
    use choreo_motion::synthetic::{self, walking_clip};

    #[test]
    fn windows_every_offset() {
        let protocol = Protocol::default();
        assert_eq!(protocol.window_starts(64), Vec::<usize>::new());
        assert_eq!(protocol.window_starts(65), vec![0]);
        assert_eq!(protocol.window_starts(145), vec![0, 40, 80]);
        assert_eq!(protocol.longest_transition(), 54);
        assert!(protocol.validate().is_ok());
        let too_long = Protocol {
            lengths: vec![55],
            ..Protocol::default()
        };
        assert!(too_long.validate().is_err());
    }

    #[test]
    fn facing_of_a_turned_figure() {
        let skeleton = synthetic::skeleton();
        let mut pose = Pose::rest(&skeleton);
        // At rest the figure's left hip is on +X, so it faces +Z.
        assert!((facing(&skeleton, &pose) - DVec3::Z).length() < 1e-12);
        pose.rotations[0] = DQuat::from_rotation_y(0.7);
        let expected = DVec3::new(0.7f64.sin(), 0.0, 0.7f64.cos());
        assert!((facing(&skeleton, &pose) - expected).length() < 1e-12);
    }

    #[test]
    fn normalised_window_starts_at_the_origin_facing_z() {
        let clip = walking_clip(120, 1.3);
        let normalised = normalise_window(&clip.skeleton, &clip.poses[30..95], 10);
        let a = &normalised[9];
        assert!(a.root_position.x.abs() < 1e-9 && a.root_position.z.abs() < 1e-9);
        assert!((a.root_position.y - clip.poses[39].root_position.y).abs() < 1e-12);
        assert!((facing(&clip.skeleton, a) - DVec3::Z).length() < 1e-9);
        // A rigid motion: distances between joints of one frame are kept.
        let before = global_positions(&clip.skeleton, &clip.poses[50]);
        let after = global_positions(&clip.skeleton, &normalised[20]);
        for j in 1..before.len() {
            let d0 = (before[j] - before[0]).length();
            let d1 = (after[j] - after[0]).length();
            assert!((d0 - d1).abs() < 1e-9);
        }
    }
}
