//! The in-betweening method trait, and the two baselines of the LAFAN1 protocol.

use crate::error::{EvalError, Result};
use choreo_motion::{quat, Clip, Pose, Skeleton};

/// One in-betweening problem, as a method sees it: the context frames (the last one is
/// the transition's start A), the target frame B, and how many frames to make between
/// them. The poses are already centred and turned to face +Z at A (see
/// [`crate::protocol`]).
pub struct Window<'a> {
    pub skeleton: &'a Skeleton,
    /// Seconds per frame (1/30 under the default protocol).
    pub frame_time: f64,
    /// The context frames, oldest first; `context.last()` is A. Ten under the protocol.
    pub context: &'a [Pose],
    /// The target frame B, which follows the last transition frame.
    pub target: &'a Pose,
    /// n: the number of frames to generate strictly between A and B.
    pub transition_frames: usize,
}

impl Window<'_> {
    /// The transition's start pose A (the last context frame).
    pub fn start(&self) -> Option<&Pose> {
        self.context.last()
    }
}

/// An in-betweening method run under the harness.
pub trait InbetweenMethod: Send + Sync {
    /// The name the command line and reports use.
    fn name(&self) -> &str;
    /// The n transition frames between `context.last()` and `target`, or None if it failed.
    fn inbetween(&self, window: &Window) -> Option<Vec<Pose>>;
}

/// Zero-velocity: every transition frame holds the last context frame A.
#[derive(Debug, Clone, Copy, Default)]
pub struct ZeroVelocity;

impl InbetweenMethod for ZeroVelocity {
    fn name(&self) -> &str {
        "zero"
    }

    fn inbetween(&self, window: &Window) -> Option<Vec<Pose>> {
        let start = window.start()?;
        Some(vec![start.clone(); window.transition_frames])
    }
}

/// Interpolation: the root position moved linearly and every local rotation slerped
/// (the short way) from A to B; frame i of n (0-based) is at t = (i + 1) / (n + 1).
/// Translations of non-root joints, where a skeleton has them, are moved linearly too.
#[derive(Debug, Clone, Copy, Default)]
pub struct Interpolation;

impl InbetweenMethod for Interpolation {
    fn name(&self) -> &str {
        "interp"
    }

    fn inbetween(&self, window: &Window) -> Option<Vec<Pose>> {
        let start = window.start()?;
        let target = window.target;
        if start.rotations.len() != target.rotations.len()
            || start.translations.len() != target.translations.len()
        {
            return None;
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
        Some(frames)
    }
}

/// The names [`method_by_name`] knows, in the order reports list them: the baselines,
/// the motion-graph tween (the default) and its ablations (`-no-ik`: the path without
/// foot IK; `-ik-only`: foot IK without the path; `-sampled`: one of the K = 8 best
/// distinct paths drawn with a fixed seed instead of the best), the Hermite tween with
/// the per-joint search (`hermite`, the former `motionmind`) and the seed's per-joint
/// graphs read literally (`motionmind-literal`: the searched paths' offsets weighted 1,
/// no context velocity).
pub const KNOWN_METHODS: [&str; 8] = [
    "zero",
    "interp",
    "motion-graph",
    "motion-graph-no-ik",
    "motion-graph-ik-only",
    "motion-graph-sampled",
    "hermite",
    "motionmind-literal",
];

/// Builds a method by its command-line name. `corpus` holds the prepared training
/// clips, for methods that learn from them (the baselines learn nothing).
pub fn method_by_name(name: &str, corpus: &[Clip]) -> Result<Box<dyn InbetweenMethod>> {
    use crate::motion_graph::MotionGraphMethod;
    use choreo_tween::graph::GraphOptions;
    use choreo_tween::graph_tween::{GraphTweenOptions, PathSource};
    let failed = |e: choreo_tween::TweenError| EvalError::Invalid(format!("{name}: {e}"));
    let graph =
        |options: GraphTweenOptions, seed: Option<u64>| -> Result<Box<dyn InbetweenMethod>> {
            Ok(Box::new(
                MotionGraphMethod::learn_with(name, corpus, &GraphOptions::default(), options)
                    .map_err(failed)?
                    .with_sample_seed(seed),
            ))
        };
    match name {
        "zero" => Ok(Box::new(ZeroVelocity)),
        "interp" => Ok(Box::new(Interpolation)),
        "motion-graph" => graph(GraphTweenOptions::default(), None),
        "motion-graph-no-ik" => graph(
            GraphTweenOptions {
                foot_ik: false,
                ..GraphTweenOptions::default()
            },
            None,
        ),
        "motion-graph-ik-only" => graph(
            GraphTweenOptions {
                source: PathSource::HeldStart,
                ..GraphTweenOptions::default()
            },
            None,
        ),
        "motion-graph-sampled" => graph(GraphTweenOptions::default(), Some(1998)),
        "hermite" => Ok(Box::new(
            crate::motionmind::MotionMind::learn(corpus).map_err(failed)?,
        )),
        "motionmind-literal" => Ok(Box::new(
            crate::motionmind::MotionMind::learn_named(
                "motionmind-literal",
                corpus,
                &choreo_tween::learn::LearnOptions::default(),
                choreo_tween::TweenOptions {
                    residual_weight: 1.0,
                    velocity_gain: 0.0,
                    ..choreo_tween::TweenOptions::default()
                },
            )
            .map_err(failed)?,
        )),
        _ => Err(EvalError::UnknownMethod {
            name: name.to_string(),
            known: KNOWN_METHODS.iter().map(|s| s.to_string()).collect(),
        }),
    }
}

/// Checks names before any data is loaded, so that a typo fails at once.
pub fn check_method_names(names: &[String]) -> Result<()> {
    for name in names {
        if !KNOWN_METHODS.contains(&name.as_str()) {
            return Err(EvalError::UnknownMethod {
                name: name.clone(),
                known: KNOWN_METHODS.iter().map(|s| s.to_string()).collect(),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::two_joint_skeleton;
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
        let error = method_by_name("magic", &[]).err().unwrap().to_string();
        assert_eq!(
            error,
            "unknown method 'magic'; known methods: zero, interp, motion-graph, motion-graph-no-ik, motion-graph-ik-only, motion-graph-sampled, hermite, motionmind-literal"
        );
        assert!(check_method_names(&["interp".into(), "zero".into()]).is_ok());
        assert!(check_method_names(&["interp".into(), "zer".into()]).is_err());
    }
}
