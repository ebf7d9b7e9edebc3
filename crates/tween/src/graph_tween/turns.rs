//! Turns about the vertical and rotations near half a turn apart.

use crate::glitch::context_rate;
use choreo_motion::quat::{align_to, angle_between, log_map, slerp};
use choreo_motion::Pose;
use glam::{DQuat, DVec3};
use std::f64::consts::{PI, TAU};

/// The rotation of log map `v` the other way round its axis: a full turn less (zero
/// for zero).
pub(super) fn the_long_way(v: DVec3) -> DVec3 {
    let angle = v.length();
    if angle < 1e-9 {
        return v;
    }
    v * (1.0 - TAU / angle)
}

/// The root's shortest turn about the vertical from A to B, and the context's spin about
/// it from the frame before A into A (radians a frame): what the turn rules read.
pub(super) fn vertical_chord_and_spin(prev: &Pose, a: &Pose, b: &Pose) -> (f64, f64) {
    let qa = a.rotations[0];
    let chord = qa * log_map(qa.inverse() * align_to(b.rotations[0], qa));
    let spin = qa * context_rate(0, prev.rotations[0], qa);
    (chord.y, spin.y)
}

/// The root turned `angle` radians more about the vertical.
pub(super) fn turn_root(pose: &mut Pose, angle: f64) {
    pose.rotations[0] = (DQuat::from_rotation_y(angle) * pose.rotations[0]).normalize();
}

/// How far (radians) the root turns about the vertical over `motion`, frame by frame,
/// whole turns included.
pub(super) fn accumulated_turn(motion: &[Pose]) -> f64 {
    motion
        .windows(2)
        .map(|pair| {
            let (q0, q1) = (pair[0].rotations[0], pair[1].rotations[0]);
            log_map(align_to(q1, q0) * q0.inverse()).y
        })
        .sum()
}

/// How much of the path a joint takes where it is `angle_between(path, cubic)` from the
/// cubic: all of its weight up to a quarter turn, none at half a turn, linearly between.
/// Of two rotations about half a turn apart the shorter way between them flips from one
/// side to the other as they move, and a slerp by a fixed weight would snap the joint
/// through twice that weight of half a turn in one frame (a path's elbow twisted half a
/// turn from the cubic's did so three times in one Bandai tween).
pub(super) fn agreement(path: DQuat, cubic: DQuat) -> f64 {
    let apart = angle_between(path, cubic);
    (2.0 * (1.0 - apart / PI)).clamp(0.0, 1.0)
}

/// `w` of the way from `from` towards `to` (either sign), faded by their [`agreement`]:
/// the path's pull on the cubic's joint, and a foot hold's on the motion's foot.
pub(super) fn blend_toward(from: DQuat, to: DQuat, w: f64) -> DQuat {
    slerp(from, to, w * agreement(to, from))
}

/// The whole turns about the vertical (positive: anticlockwise seen from above) added to
/// the root's shortest heading change `chord` (radians, at most half a turn) from A to
/// B: as many as both `turn`, how far the corpus's path turns, and `momentum`, how far
/// the context's spin would turn over the transition, are nearer, the fewer where they
/// disagree, none where they turn opposite ways. A dancer in a pirouette turns on past
/// the half turn that the shortest rotation to B would take back the other way; a path
/// that merely wanders round, or a wind-up twisting the other way before a turn back,
/// does not make the tween spin.
pub(super) fn whole_turns(chord: f64, turn: f64, momentum: f64) -> f64 {
    let nearest = |v: f64| ((v - chord) / TAU).round();
    let (by_path, by_context) = (nearest(turn), nearest(momentum));
    if by_path * by_context > 0.0 {
        by_path.signum() * by_path.abs().min(by_context.abs())
    } else {
        0.0
    }
}
