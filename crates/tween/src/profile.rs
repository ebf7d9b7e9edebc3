//! The velocity cubic's time profile learned from the corpus.
//!
//! The `hermite` curve from A to B is, per joint (in the log map around A) and for the
//! root's position, `chord u + (v T - chord) u (1 - u)^3`: the chord from A to B, and
//! the context's velocity `v` (times the transition's duration `T`) decaying by a fixed
//! shape. A [`CubicProfile`] keeps the form, `chord u + v T α_k + chord γ_k` at each
//! step `k`, and sets `α_k` and `γ_k` by least squares over every corpus window of the
//! same length: the best estimate linear in the context's velocity and the chord, of
//! what the corpus does between two frames that far apart. It has two numbers per step
//! for each of the root's horizontal position, its height, the pelvis's tilt, its
//! heading and the other joints (one shared by all of them, or one for each joint above
//! the legs, left and right pooled), so a small corpus sets it as well as a large one:
//! it learns how long the corpus's velocity persists and how its motion eases into a
//! target, not poses. The root's and the upper body's are the default's
//! (`GraphTweenOptions::learned_root_profile`, `learned_upper_body_profile`); the
//! others were cross-validated and not kept. Rotations are fitted only when asked
//! ([`FittedRotations`]).

use crate::graph::MotionGraph;
use choreo_motion::ik::Leg;
use choreo_motion::quat::{align_to, log_map};
use choreo_motion::Skeleton;
use glam::DVec3;

/// Which rotations [`CubicProfile::learn`] fits besides the root's position (the others
/// keep the `hermite` profile).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct FittedRotations {
    /// The pelvis's tilt and heading.
    pub pelvis: bool,
    /// One profile shared by every joint but the pelvis ([`CubicProfile::joint`]).
    pub shared_joints: bool,
    /// One for each joint above the legs ([`CubicProfile::per_joint`]).
    pub upper_body: bool,
}

impl FittedRotations {
    /// The root's position only.
    pub const NONE: FittedRotations = FittedRotations {
        pelvis: false,
        shared_joints: false,
        upper_body: false,
    };
}

/// The joints of `skeleton` above the legs (not the pelvis, hips, knees, ankles or
/// toes), each with the joint whose profile it pools with: its mirror (`l_` and `r_`
/// names), or itself.
pub fn upper_body_joints(skeleton: &Skeleton) -> Vec<(usize, usize)> {
    let legs: Vec<usize> = Leg::main_legs(skeleton)
        .iter()
        .flat_map(|l| [l.hip, l.knee, l.ankle].into_iter().chain(l.toe))
        .collect();
    (1..skeleton.len())
        .filter(|j| !legs.contains(j))
        .map(|j| {
            let name = &skeleton.joints()[j].name;
            let mirror = name
                .strip_prefix("l_")
                .map(|rest| format!("r_{rest}"))
                .or_else(|| name.strip_prefix("r_").map(|rest| format!("l_{rest}")))
                .and_then(|other| skeleton.index_of(&other))
                .filter(|o| !legs.contains(o));
            (j, mirror.unwrap_or(j))
        })
        .collect()
}

/// At most this many windows are fitted (evenly spaced over the corpus).
const MAX_WINDOWS: usize = 3000;

/// The upper body's joints are fitted on at most this many (window, step) samples each
/// (every so many of the windows): the fit's cost stays the same at any length and
/// rate, and two numbers per step and joint need far fewer.
const MAX_UPPER_BODY_SAMPLES: usize = 15_000;

/// The ridge towards the `hermite` profile, a fraction of the normal equations' mean
/// diagonal: it only decides where the corpus says nothing (a root that never moves).
const RIDGE: f64 = 1e-3;

/// Per step 0..=steps of a transition: the weights of the context's velocity (times
/// the duration) and of the chord in the offset from the chord's straight line, for
/// the joints' rotations, the root's horizontal position and its height.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicProfile {
    /// Every joint's but the pelvis's (where `per_joint` has none).
    pub joint: Vec<(f64, f64)>,
    /// Per joint index, that joint's own profile, or empty for `joint`'s.
    pub per_joint: Vec<Vec<(f64, f64)>>,
    /// The pelvis's tilt (joint 0's rotation about A's own X and Z axes).
    pub pelvis: Vec<(f64, f64)>,
    /// The pelvis's turn about A's own Y axis (up, for an upright body: the heading).
    pub heading: Vec<(f64, f64)>,
    pub root_horizontal: Vec<(f64, f64)>,
    pub root_height: Vec<(f64, f64)>,
}

impl CubicProfile {
    /// Joint `joint`'s tangent in the log map around A at step `k` (`u = k / steps`):
    /// `chord (u + c_k) + velocity a_k`, the pelvis's tilt and heading apart.
    pub fn rotation_tangent(
        &self,
        joint: usize,
        k: usize,
        u: f64,
        velocity: DVec3,
        chord: DVec3,
    ) -> DVec3 {
        if joint == 0 {
            let (tv, tc) = self.pelvis[k];
            let (hv, hc) = self.heading[k];
            DVec3::new(
                chord.x * (u + tc) + velocity.x * tv,
                chord.y * (u + hc) + velocity.y * hv,
                chord.z * (u + tc) + velocity.z * tv,
            )
        } else {
            let (v, c) = match self.per_joint.get(joint) {
                Some(own) if !own.is_empty() => own[k],
                _ => self.joint[k],
            };
            chord * (u + c) + velocity * v
        }
    }

    /// The root's offset from its chord's straight line at step `k`.
    pub fn root_offset(&self, k: usize, velocity: DVec3, chord: DVec3) -> DVec3 {
        let (hv, hc) = self.root_horizontal[k];
        let (yv, yc) = self.root_height[k];
        DVec3::new(
            velocity.x * hv + chord.x * hc,
            velocity.y * yv + chord.y * yc,
            velocity.z * hv + chord.z * hc,
        )
    }
}

/// Sums of the 2x2 normal equations of one step.
#[derive(Debug, Clone, Copy, Default)]
struct Normal {
    vv: f64,
    vc: f64,
    cc: f64,
    rv: f64,
    rc: f64,
}

impl Normal {
    fn add(&mut self, velocity: DVec3, chord: DVec3, residual: DVec3) {
        self.vv += velocity.dot(velocity);
        self.vc += velocity.dot(chord);
        self.cc += chord.dot(chord);
        self.rv += residual.dot(velocity);
        self.rc += residual.dot(chord);
    }

    /// The sums of two sets of samples.
    fn plus(&self, other: &Normal) -> Normal {
        Normal {
            vv: self.vv + other.vv,
            vc: self.vc + other.vc,
            cc: self.cc + other.cc,
            rv: self.rv + other.rv,
            rc: self.rc + other.rc,
        }
    }

    /// The least-squares weights, pulled towards `prior` by a ridge of `ridge` times
    /// the mean diagonal (so a degenerate corpus gives the prior).
    fn solve(&self, prior: (f64, f64), ridge: f64) -> (f64, f64) {
        let lambda = ridge * 0.5 * (self.vv + self.cc) + 1e-12;
        let (a11, a12, a22) = (self.vv + lambda, self.vc, self.cc + lambda);
        let (b1, b2) = (self.rv + lambda * prior.0, self.rc + lambda * prior.1);
        let det = a11 * a22 - a12 * a12;
        if !det.is_finite() || det.abs() <= 1e-18 {
            return prior;
        }
        ((b1 * a22 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det)
    }
}

/// The fixed shape of the `hermite` cubic, `u (1 - u)^3`.
pub fn hermite_shape(u: f64) -> f64 {
    u * (1.0 - u).powi(3)
}

impl CubicProfile {
    /// The `hermite` cubic's own profile over `steps` steps.
    pub fn hermite(steps: usize) -> CubicProfile {
        let m = steps.max(1) as f64;
        let shape: Vec<(f64, f64)> = (0..=steps)
            .map(|k| {
                let s = hermite_shape(k as f64 / m);
                (s, -s)
            })
            .collect();
        CubicProfile {
            joint: shape.clone(),
            per_joint: Vec::new(),
            pelvis: shape.clone(),
            heading: shape.clone(),
            root_horizontal: shape.clone(),
            root_height: shape,
        }
    }

    /// The profile fitted on the graph's corpus for transitions of `steps` steps at the
    /// graph's rate: the root's position always, the rotations that `rotations` names
    /// (the `hermite` profile where no clip is long enough, and for the rotations not
    /// fitted).
    pub fn learn(graph: &MotionGraph, steps: usize, rotations: FittedRotations) -> CubicProfile {
        let steps = steps.max(1);
        let hermite = CubicProfile::hermite(steps);
        let m = steps as f64;
        let starts: Vec<usize> = graph
            .clips
            .iter()
            .flat_map(|clip| clip.first + 1..(clip.first + clip.frames).saturating_sub(steps))
            .collect();
        if starts.is_empty() {
            return hermite;
        }
        let stride = starts.len().div_ceil(MAX_WINDOWS);
        let mut joints = vec![Normal::default(); steps + 1];
        let joint_count = graph.skeleton.len();
        let upper_body = if rotations.upper_body {
            upper_body_joints(&graph.skeleton)
        } else {
            Vec::new()
        };
        let mut is_upper_body = vec![false; joint_count];
        for &(j, _) in &upper_body {
            is_upper_body[j] = true;
        }
        let mut own = vec![vec![Normal::default(); steps + 1]; joint_count];
        let mut pelvis = vec![Normal::default(); steps + 1];
        let mut heading = vec![Normal::default(); steps + 1];
        let mut horizontal = vec![Normal::default(); steps + 1];
        let mut height = vec![Normal::default(); steps + 1];
        let flat = DVec3::new(1.0, 0.0, 1.0);
        let poses = &graph.poses;
        // A joint whose context step is above the corpus's 99th percentile is a glitch
        // (CMU's single-frame flips) or a snap, and its square would rule the sums.
        let step_limit = graph.frame_change_p99 * m;
        let windows = starts.len().div_ceil(stride);
        let upper_body_every = windows.div_ceil((MAX_UPPER_BODY_SAMPLES / steps).max(1));
        for (window, &s) in starts.iter().step_by(stride).enumerate() {
            let upper_body_sampled = window % upper_body_every == 0;
            let (prev, a, b) = (&poses[s - 1], &poses[s], &poses[s + steps]);
            let root_chord = b.root_position - a.root_position;
            let root_velocity = (a.root_position - prev.root_position) * m;
            for k in 1..steps {
                let residual =
                    poses[s + k].root_position - a.root_position - root_chord * (k as f64 / m);
                horizontal[k].add(root_velocity * flat, root_chord * flat, residual * flat);
                height[k].add(
                    DVec3::Y * root_velocity.y,
                    DVec3::Y * root_chord.y,
                    DVec3::Y * residual.y,
                );
            }
            let fitted = (0..a.rotations.len()).filter(|&j| {
                (j == 0 && rotations.pelvis)
                    || (j > 0 && rotations.shared_joints)
                    || (upper_body_sampled && is_upper_body[j])
            });
            for j in fitted {
                let qa = a.rotations[j];
                let velocity = log_map(align_to(prev.rotations[j], qa).inverse() * qa) * m;
                if velocity.length() > step_limit {
                    continue;
                }
                let chord = log_map(qa.inverse() * align_to(b.rotations[j], qa));
                for k in 1..steps {
                    let q = poses[s + k].rotations[j];
                    let offset = log_map(qa.inverse() * align_to(q, qa));
                    let residual = offset - chord * (k as f64 / m);
                    if j == 0 {
                        let tilt = DVec3::new(1.0, 0.0, 1.0);
                        pelvis[k].add(velocity * tilt, chord * tilt, residual * tilt);
                        heading[k].add(
                            DVec3::Y * velocity.y,
                            DVec3::Y * chord.y,
                            DVec3::Y * residual.y,
                        );
                    } else {
                        if rotations.shared_joints {
                            joints[k].add(velocity, chord, residual);
                        }
                        if rotations.upper_body && upper_body_sampled {
                            own[j][k].add(velocity, chord, residual);
                        }
                    }
                }
            }
        }
        let mut profile = hermite.clone();
        for k in 1..steps {
            profile.root_horizontal[k] = horizontal[k].solve(hermite.root_horizontal[k], RIDGE);
            profile.root_height[k] = height[k].solve(hermite.root_height[k], RIDGE);
            if rotations.pelvis {
                profile.pelvis[k] = pelvis[k].solve(hermite.pelvis[k], RIDGE);
                profile.heading[k] = heading[k].solve(hermite.heading[k], RIDGE);
            }
            if rotations.shared_joints {
                profile.joint[k] = joints[k].solve(hermite.joint[k], RIDGE);
            }
        }
        if !upper_body.is_empty() {
            profile.per_joint = vec![Vec::new(); joint_count];
            for &(j, mirror) in &upper_body {
                profile.per_joint[j] = (0..=steps)
                    .map(|k| {
                        if k == 0 || k == steps {
                            hermite.joint[k]
                        } else {
                            let pooled = if mirror == j {
                                own[j][k]
                            } else {
                                own[j][k].plus(&own[mirror][k])
                            };
                            pooled.solve(hermite.joint[k], RIDGE)
                        }
                    })
                    .collect();
            }
        }
        profile
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::GraphOptions;
    use choreo_motion::synthetic::dance_clip;

    /// The squared error of a profile's root over every window of the graph's clips.
    fn root_error(graph: &MotionGraph, steps: usize, profile: &CubicProfile) -> f64 {
        let m = steps as f64;
        let mut error = 0.0;
        for clip in &graph.clips {
            for s in clip.first + 1..clip.first + clip.frames - steps {
                let p = &graph.poses;
                let chord = p[s + steps].root_position - p[s].root_position;
                let velocity = (p[s].root_position - p[s - 1].root_position) * m;
                for k in 1..steps {
                    let predicted = p[s].root_position
                        + chord * (k as f64 / m)
                        + profile.root_offset(k, velocity, chord);
                    error += (p[s + k].root_position - predicted).length_squared();
                }
            }
        }
        error
    }

    #[test]
    fn the_hermite_profile_is_the_hermite_cubic() {
        let profile = CubicProfile::hermite(10);
        let (velocity, chord) = (DVec3::new(1.0, 2.0, -3.0), DVec3::new(-0.5, 4.0, 2.0));
        for k in 0..=10 {
            let shape = hermite_shape(k as f64 / 10.0);
            let expected = (velocity - chord) * shape;
            assert!((profile.root_offset(k, velocity, chord) - expected).length() < 1e-12);
            assert_eq!(profile.joint[k], (shape, -shape));
        }
    }

    #[test]
    fn the_learned_root_profile_predicts_the_corpus_better_than_the_fixed_shape() {
        let corpus: Vec<_> = (0..3).map(|v| dance_clip(v, 240, 30.0)).collect();
        let graph = MotionGraph::learn(&corpus, &GraphOptions::default()).unwrap();
        for steps in [6, 16, 31] {
            let learned = CubicProfile::learn(&graph, steps, FittedRotations::NONE);
            let hermite = CubicProfile::hermite(steps);
            let (fitted, fixed) = (
                root_error(&graph, steps, &learned),
                root_error(&graph, steps, &hermite),
            );
            assert!(
                fitted < 0.9 * fixed,
                "{steps} steps: {fitted} against {fixed}"
            );
            assert_eq!(
                learned.joint, hermite.joint,
                "the joints' stays the cubic's"
            );
            assert_eq!(learned.root_horizontal[0], (0.0, 0.0));
            assert_eq!(learned.root_height[steps], hermite.root_height[steps]);
            assert_eq!(
                learned.pelvis, hermite.pelvis,
                "the rotations are not fitted"
            );
            assert_eq!(learned.heading, hermite.heading);
            let pelvis = CubicProfile::learn(
                &graph,
                steps,
                FittedRotations {
                    pelvis: true,
                    ..FittedRotations::NONE
                },
            );
            assert_eq!(pelvis.root_horizontal, learned.root_horizontal);
            assert_ne!(pelvis.pelvis, hermite.pelvis);
            assert_ne!(pelvis.heading, hermite.heading);
            assert_eq!(pelvis.joint, hermite.joint);
        }
        let all = FittedRotations {
            pelvis: true,
            shared_joints: true,
            upper_body: false,
        };
        let with_joints = CubicProfile::learn(&graph, 16, all);
        assert_ne!(with_joints.joint, CubicProfile::hermite(16).joint);
    }

    /// The squared error, over every window of the graph's clips, of a profile's
    /// prediction of joint `joint`'s rotation (in the log map around A).
    fn rotation_error(
        graph: &MotionGraph,
        steps: usize,
        profile: &CubicProfile,
        joint: usize,
    ) -> f64 {
        let m = steps as f64;
        let mut error = 0.0;
        for clip in &graph.clips {
            for s in clip.first + 1..clip.first + clip.frames - steps {
                let p = &graph.poses;
                let qa = p[s].rotations[joint];
                let velocity = log_map(align_to(p[s - 1].rotations[joint], qa).inverse() * qa) * m;
                let chord = log_map(qa.inverse() * align_to(p[s + steps].rotations[joint], qa));
                for k in 1..steps {
                    let u = k as f64 / m;
                    let predicted = profile.rotation_tangent(joint, k, u, velocity, chord);
                    let actual = log_map(qa.inverse() * align_to(p[s + k].rotations[joint], qa));
                    error += (actual - predicted).length_squared();
                }
            }
        }
        error
    }

    #[test]
    fn each_upper_body_joint_learns_its_own_profile_and_the_legs_keep_the_fixed_shape() {
        let corpus: Vec<_> = (0..3).map(|v| dance_clip(v, 240, 30.0)).collect();
        let graph = MotionGraph::learn(&corpus, &GraphOptions::default()).unwrap();
        let skeleton = &graph.skeleton;
        let index = |name: &str| skeleton.index_of(name).unwrap();
        let upper = upper_body_joints(skeleton);
        let fitted: Vec<usize> = upper.iter().map(|&(j, _)| j).collect();
        for leg_joint in ["pelvis", "l_hip", "r_knee", "l_ankle", "r_toe"] {
            assert!(!fitted.contains(&index(leg_joint)), "{leg_joint}");
        }
        assert!(upper.contains(&(index("l_elbow"), index("r_elbow"))));
        assert!(upper.contains(&(index("head"), index("head"))));
        let fit = FittedRotations {
            upper_body: true,
            ..FittedRotations::NONE
        };
        for steps in [6, 16] {
            let learned = CubicProfile::learn(&graph, steps, fit);
            let hermite = CubicProfile::hermite(steps);
            assert!(learned.per_joint[index("l_knee")].is_empty());
            assert!(learned.per_joint[0].is_empty());
            assert_eq!(
                learned.joint, hermite.joint,
                "the shared profile is not fitted"
            );
            assert_eq!(
                learned.per_joint[index("l_wrist")],
                learned.per_joint[index("r_wrist")],
                "left and right are pooled"
            );
            let mut better = 0;
            for &j in &fitted {
                let own = &learned.per_joint[j];
                assert_eq!(
                    (own[0], own[steps]),
                    (hermite.joint[0], hermite.joint[steps])
                );
                let (with, without) = (
                    rotation_error(&graph, steps, &learned, j),
                    rotation_error(&graph, steps, &hermite, j),
                );
                assert!(
                    with <= without * 1.05,
                    "joint {j}, {steps} steps: {with} against {without}"
                );
                better += usize::from(with < 0.95 * without);
            }
            assert!(
                better * 2 >= fitted.len(),
                "{steps} steps: {better} of {}",
                fitted.len()
            );
        }
    }

    #[test]
    fn a_corpus_too_short_for_the_transition_gives_the_hermite_profile() {
        let corpus = vec![dance_clip(0, 20, 30.0)];
        let graph = MotionGraph::learn(&corpus, &GraphOptions::default()).unwrap();
        assert_eq!(
            CubicProfile::learn(
                &graph,
                40,
                FittedRotations {
                    pelvis: true,
                    shared_joints: true,
                    upper_body: true,
                }
            ),
            CubicProfile::hermite(40)
        );
    }
}
