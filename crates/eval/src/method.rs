//! The two baselines of the LAFAN1 protocol, and the registry that turns method names
//! into methods.
//!
//! The interface every method implements ([`Inbetween`], [`Window`]) lives in
//! `choreo_motion::inbetween`, so that this harness depends on no method: the binary
//! registers the learned ones (choreo-tween's) by name in a [`MethodRegistry`].

use crate::error::{EvalError, Result};
use choreo_motion::inbetween::{Inbetween, InbetweenError, Window};
use choreo_motion::{quat, Clip, Pose};

/// Zero-velocity: every transition frame holds the last context frame A.
#[derive(Debug, Clone, Copy, Default)]
pub struct ZeroVelocity;

impl Inbetween for ZeroVelocity {
    fn name(&self) -> &str {
        "zero"
    }

    fn inbetween(&self, window: &Window) -> std::result::Result<Vec<Pose>, InbetweenError> {
        let start = window.start().ok_or(InbetweenError::NoStart)?;
        Ok(vec![start.clone(); window.transition_frames])
    }
}

/// Interpolation: the root position moved linearly and every local rotation slerped
/// (the short way) from A to B; frame i of n (0-based) is at t = (i + 1) / (n + 1).
/// Translations of non-root joints, where a skeleton has them, are moved linearly too.
#[derive(Debug, Clone, Copy, Default)]
pub struct Interpolation;

impl Inbetween for Interpolation {
    fn name(&self) -> &str {
        "interp"
    }

    fn inbetween(&self, window: &Window) -> std::result::Result<Vec<Pose>, InbetweenError> {
        let start = window.start().ok_or(InbetweenError::NoStart)?;
        let target = window.target;
        if start.rotations.len() != target.rotations.len()
            || start.translations.len() != target.translations.len()
        {
            return Err(InbetweenError::MismatchedPoses);
        }
        let n = window.transition_frames;
        let frames = (0..n)
            .map(|i| {
                let t = (i + 1) as f64 / (n + 1) as f64;
                Pose {
                    root_position: start.root_position.lerp(target.root_position, t),
                    rotations: start
                        .rotations
                        .iter()
                        .zip(&target.rotations)
                        .map(|(&a, &b)| quat::slerp(a, b, t))
                        .collect(),
                    translations: start
                        .translations
                        .iter()
                        .zip(&target.translations)
                        .map(|(&a, &b)| a.lerp(b, t))
                        .collect(),
                }
            })
            .collect();
        Ok(frames)
    }
}

/// Learns a method from the prepared training clips (the baselines learn nothing).
pub type Learner =
    Box<dyn Fn(&[Clip]) -> std::result::Result<Box<dyn Inbetween>, InbetweenError> + Send + Sync>;

/// Method names and how to make each, in the order reports list them.
pub struct MethodRegistry {
    entries: Vec<(String, Learner)>,
}

impl MethodRegistry {
    /// The two baselines, `zero` and `interp`.
    pub fn with_baselines() -> MethodRegistry {
        let mut registry = MethodRegistry {
            entries: Vec::new(),
        };
        registry.register(
            "zero",
            Box::new(|_: &[Clip]| Ok(Box::new(ZeroVelocity) as _)),
        );
        registry.register(
            "interp",
            Box::new(|_: &[Clip]| Ok(Box::new(Interpolation) as _)),
        );
        registry
    }

    /// Adds (or replaces) the method called `name`.
    pub fn register(&mut self, name: &str, learner: Learner) {
        match self.entries.iter_mut().find(|(known, _)| known == name) {
            Some(entry) => entry.1 = learner,
            None => self.entries.push((name.to_string(), learner)),
        }
    }

    /// The registered names, in registration order.
    pub fn names(&self) -> Vec<&str> {
        self.entries.iter().map(|(name, _)| name.as_str()).collect()
    }

    /// Checks names before any data is loaded, so that a typo fails at once.
    pub fn check(&self, names: &[String]) -> Result<()> {
        match names.iter().find(|name| self.find(name).is_none()) {
            Some(unknown) => Err(self.unknown(unknown)),
            None => Ok(()),
        }
    }

    /// Makes the method called `name`, learning it from `corpus` where it learns.
    pub fn learn(&self, name: &str, corpus: &[Clip]) -> Result<Box<dyn Inbetween>> {
        let learner = self.find(name).ok_or_else(|| self.unknown(name))?;
        learner(corpus).map_err(|source| EvalError::Learn {
            method: name.to_string(),
            source,
        })
    }

    /// Makes each method of `names`, in order (see [`learn`](Self::learn)).
    pub fn learn_all(&self, names: &[String], corpus: &[Clip]) -> Result<Vec<Box<dyn Inbetween>>> {
        names.iter().map(|name| self.learn(name, corpus)).collect()
    }

    fn find(&self, name: &str) -> Option<&Learner> {
        self.entries
            .iter()
            .find(|(known, _)| known == name)
            .map(|(_, learner)| learner)
    }

    fn unknown(&self, name: &str) -> EvalError {
        EvalError::UnknownMethod {
            name: name.to_string(),
            known: self.names().iter().map(|s| s.to_string()).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use choreo_motion::synthetic::two_joint_skeleton;
    use glam::{DQuat, DVec3};

    fn pose(x: f64, angle: f64) -> Pose {
        Pose {
            root_position: DVec3::new(x, 1.0, 0.0),
            rotations: vec![DQuat::IDENTITY, DQuat::from_rotation_z(angle)],
            translations: Vec::new(),
        }
    }

    #[test]
    fn baselines_follow_the_protocol() {
        let skeleton = two_joint_skeleton();
        let context: Vec<Pose> = (0..10).map(|i| pose(i as f64, 0.0)).collect();
        let target = pose(13.0, 1.2);
        let window = Window {
            skeleton: &skeleton,
            frame_time: 1.0 / 30.0,
            context: &context,
            target: &target,
            transition_frames: 3,
        };
        let held = ZeroVelocity.inbetween(&window).unwrap();
        assert_eq!(held.len(), 3);
        assert!(held.iter().all(|p| *p == context[9]));

        let between = Interpolation.inbetween(&window).unwrap();
        assert_eq!(between.len(), 3);
        // A is at x = 9, B at x = 13, four steps of 1; the angle goes 0 -> 1.2 in steps of 0.3.
        for (i, p) in between.iter().enumerate() {
            assert!((p.root_position.x - (10.0 + i as f64)).abs() < 1e-12);
            let expected = DQuat::from_rotation_z(0.3 * (i + 1) as f64);
            assert!(quat::angle_between(p.rotations[1], expected) < 1e-9);
        }
    }

    #[test]
    fn unknown_names_list_the_known_ones() {
        let mut registry = MethodRegistry::with_baselines();
        registry.register(
            "held",
            Box::new(|_: &[Clip]| Ok(Box::new(ZeroVelocity) as _)),
        );
        let error = registry.learn("magic", &[]).err().unwrap().to_string();
        assert_eq!(
            error,
            "unknown method 'magic'; known methods: zero, interp, held"
        );
        assert!(registry.check(&["interp".into(), "held".into()]).is_ok());
        assert!(registry.check(&["interp".into(), "zer".into()]).is_err());
        assert_eq!(registry.learn("interp", &[]).unwrap().name(), "interp");
        let both = registry
            .learn_all(&["held".into(), "zero".into()], &[])
            .unwrap();
        assert_eq!(both.len(), 2);
        assert!(registry
            .learn_all(&["zero".into(), "magic".into()], &[])
            .is_err());
    }

    #[test]
    fn a_learner_that_fails_keeps_its_error() {
        let mut registry = MethodRegistry::with_baselines();
        registry.register(
            "broken",
            Box::new(|_: &[Clip]| Err(InbetweenError::Method("empty corpus".into()))),
        );
        let error = registry.learn("broken", &[]).err().unwrap();
        assert_eq!(error.to_string(), "broken: empty corpus");
        assert!(std::error::Error::source(&error).is_some());
    }
}
