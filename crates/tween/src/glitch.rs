//! Capture glitches: a joint's rotation stepping more than [`CAPTURE_GLITCH`] from one
//! frame to the next is a glitch of the capture, not motion. CMU's ballet takes swing
//! the right leg half a turn about the line from hip to ankle in one frame (steps of
//! 160-180 degrees at 30 fps), while the largest step in the 174 Bandai Namco clips is
//! 67 degrees. The motion-graph tween holds a joint through such a step of the corpus
//! when a path plays it, and neither tween carries such a step into A on as the
//! context's speed ([`context_rate`]). At a very low rate (5 Hz) a fast real turn can
//! pass a quarter turn a frame and is treated the same way; the tween still reaches B.

use choreo_motion::quat::{align_to, angle_between, log_map};
use glam::{DQuat, DVec3};

/// A quarter turn (radians) in one frame.
pub(crate) const CAPTURE_GLITCH: f64 = std::f64::consts::FRAC_PI_2;

/// Whether a joint's step from `previous` to `next` (successive frames) is a glitch.
pub(crate) fn is_capture_glitch(previous: DQuat, next: DQuat) -> bool {
    angle_between(previous, next) > CAPTURE_GLITCH
}

/// Joint `j`'s rotation from `previous` to `a` (a log map): the context's rate per
/// frame, or none where that step is a capture glitch (the root's own turn is always
/// its rate), which carried on would swing the joint round.
pub(crate) fn context_rate(j: usize, previous: DQuat, a: DQuat) -> DVec3 {
    if j > 0 && is_capture_glitch(previous, a) {
        return DVec3::ZERO;
    }
    log_map(align_to(previous, a).inverse() * a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_past_a_quarter_turn_has_no_rate_but_the_roots_keeps_it() {
        let q = |degrees: f64| DQuat::from_rotation_x(degrees.to_radians());
        let rate = context_rate(3, q(0.0), q(30.0));
        assert!((rate.length() - 30f64.to_radians()).abs() < 1e-9);
        assert_eq!(context_rate(3, q(0.0), q(170.0)), DVec3::ZERO);
        assert!(context_rate(0, q(0.0), q(170.0)).length() > 2.9);
    }
}
