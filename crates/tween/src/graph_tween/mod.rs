//! The `motion-graph` tween: an exact-length A* path on the whole-pose
//! [`MotionGraph`] (see [`crate::graph_search`]), played as motion (the root carried
//! on from A, each transition blended out over a few frames), warped onto A and B by a
//! displacement map (Witkin and Popovic 1995: a cubic offset per joint that makes the
//! first frame A with A's velocity from the context, and the last frame B, keeping the
//! path's own detail; the root making the whole turns about the vertical that the path
//! and the context both spin, and the path's turn matched to the cubic's), then its
//! planted feet held still (Kovar, Schreiner and Gleicher 2002: each foot's contacts from the path's corpus frames, the foot held where
//! A or B has it or where the path puts it, by its toe where it stands on the toe, only
//! over the frames the motion keeps it within reach, the leg solved by two-bone IK,
//! blended in and out) and its travelling feet lifted to the corpus's clearance for
//! their speed.
//!
//! Its parts: [`GraphTweenOptions`] (`options`), the free length when a request gives
//! none (`free_length`), the feet held and lifted (`feet`), turns about the vertical
//! and rotations near half a turn apart (`turns`), and the mean of the K best paths
//! (`mean`).

mod feet;
mod free_length;
mod mean;
mod options;
#[cfg(test)]
mod tests;
mod turns;

use feet::{corpus_feet, corpus_floors, HoldStrength, SwingClearance};
use free_length::FreeLengthEnds;
pub use mean::mean_around;
use mean::{cost_weights, resample};
pub use options::GraphTweenOptions;
use turns::{
    accumulated_turn, blend_toward, the_long_way, turn_root, vertical_chord_and_spin, whole_turns,
};

use crate::error::{Result, TweenError};
use crate::glitch::{context_rate, is_capture_glitch};
use crate::graph::{
    distances_to, features_of, FeatureJoints, MotionGraph, FEATURE_DIMS, POSE_DIMS,
};
use crate::graph_search::{distinct_paths, ExactLengthSearch, GraphPath, ReverseEdges};
use crate::model::{clamp_joint, range_bounds, split_heading, DurationPrior, RecedingRange};
use crate::profile::{CubicProfile, FittedRotations};
use crate::tween::TweenRequest;
use choreo_motion::ik::{planted_feet, ContactThresholds, Leg};
use choreo_motion::quat::{align_to, angle_between, exp_map, log_map, slerp};
use choreo_motion::stats::nearest_rank;
use choreo_motion::{forward_kinematics, largest_step, GlobalTransform, Pose};
use glam::{DQuat, DVec3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::borrow::Cow;
use std::collections::HashMap;
use std::f64::consts::TAU;
use std::sync::{Arc, Mutex, OnceLock};

/// Where the motion before the warp comes from (the ablations' switch).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathSource {
    /// The searched corpus path (the method).
    Graph,
    /// No path: the velocity-aware cubic from A to B alone, its contacts found on its
    /// own frames (the "foot IK without the path" ablation).
    HeldStart,
}

/// Learned cubic profiles a tweener keeps at most (one per transition length asked).
const PROFILE_CACHE_ENTRIES: usize = 256;

/// Per frame and joint: the lower and upper log-map bounds it is clamped into.
type JointBounds = Vec<Vec<(DVec3, DVec3)>>;

/// A run of consecutive frames of one corpus clip that a tween borrowed.
#[derive(Debug, Clone, PartialEq)]
pub struct Borrowed {
    pub clip: String,
    /// Frames of the clip, inclusive.
    pub first: usize,
    pub last: usize,
    /// Tween frames (0 = A) that play it.
    pub from_frame: usize,
    pub to_frame: usize,
}

/// One of the paths a tween averaged: its weight in the mean (the weights sum to 1),
/// its cost and what it borrowed.
#[derive(Debug, Clone, PartialEq)]
pub struct AveragedPath {
    pub weight: f64,
    pub cost: f64,
    pub borrowed: Vec<Borrowed>,
}

/// A motion-graph tween: A, the in-between frames, B; and what it borrowed.
#[derive(Debug, Clone)]
pub struct GraphTween {
    pub poses: Vec<Pose>,
    /// The best (or, sampling, the drawn) path.
    pub path: GraphPath,
    /// The runs `path` borrowed.
    pub borrowed: Vec<Borrowed>,
    /// Every path of the mean, `path` first, when more than one was averaged
    /// ([`GraphTweenOptions::mean_paths`]); otherwise empty.
    pub averaged: Vec<AveragedPath>,
}

/// What a tween's search found ([`GraphTweener::search`]).
struct Searched {
    a: Pose,
    prev: Pose,
    frames: usize,
    steps: usize,
    path: GraphPath,
    /// The paths of a mean and their weights (empty for one path).
    averaged: Vec<(GraphPath, f64)>,
}

/// A motion graph prepared for tweening.
pub struct GraphTweener {
    pub graph: MotionGraph,
    pub options: GraphTweenOptions,
    features: Vec<f64>,
    reverse: ReverseEdges,
    joints: FeatureJoints,
    legs: Vec<Leg>,
    /// Per leg: the corpus's floor level of its ankle and of its toe (the 5th
    /// percentile of the joint's height over every corpus frame).
    floors: Vec<(f64, Option<f64>)>,
    /// How high the corpus carries a foot for how fast it travels ([`SwingClearance`]).
    clearance: SwingClearance,
    /// The median per-frame change of a joint's local rotation over the corpus's
    /// natural successors (radians a graph step; all joints but the root pooled).
    frame_change_median: f64,
    /// The free length's prior: how long the corpus takes between two poses so far
    /// apart (`hermite`'s, fitted on the graph's frames on first use: smoothing, which
    /// asks for lengths, does not pay for it).
    duration: OnceLock<DurationPrior>,
    /// Learned cubic profiles by transition length in graph steps and the rotations
    /// fitted, each fitted on first use.
    profiles: Mutex<HashMap<(usize, FittedRotations), Arc<CubicProfile>>>,
}

/// A cubic from `p0` (slope `m0`) to `p1` (slope 0); the slope's term decays as
/// `u (1 - u)^3`, as the `hermite` method's velocity term does, so that the context's
/// velocity carries on briefly rather than overshooting.
fn hermite(p0: DVec3, m0: DVec3, p1: DVec3, u: f64) -> DVec3 {
    let u2 = u * u;
    let u3 = u2 * u;
    p0 * (2.0 * u3 - 3.0 * u2 + 1.0) + m0 * (u * (1.0 - u).powi(3)) + p1 * ease_in(u)
}

/// The share of [`hermite`]'s end value at `u`: 0 at 0, 1 at 1, flat at both ends.
fn ease_in(u: f64) -> f64 {
    let u2 = u * u;
    let u3 = u2 * u;
    -2.0 * u3 + 3.0 * u2
}

impl GraphTweener {
    pub fn new(graph: MotionGraph, options: GraphTweenOptions) -> GraphTweener {
        let features = graph.features();
        let reverse = ReverseEdges::of(&graph);
        let joints = FeatureJoints::of(&graph.skeleton);
        let legs: Vec<Leg> = Leg::main_legs(&graph.skeleton)
            .into_iter()
            .map(|leg| leg.flexing_as(&graph.poses))
            .collect();
        let feet = corpus_feet(&graph, &legs);
        let floors = corpus_floors(&feet, &legs);
        let clearance = SwingClearance::learn(&graph, &feet, &floors);
        let frame_change_median = median_frame_change(&graph);
        GraphTweener {
            duration: OnceLock::new(),
            graph,
            options,
            features,
            reverse,
            joints,
            legs,
            floors,
            clearance,
            frame_change_median,
            profiles: Mutex::new(HashMap::new()),
        }
    }

    /// The cubic's profile for `steps` graph steps under `options`.
    fn profile(&self, steps: usize, options: &GraphTweenOptions) -> CubicProfile {
        let mut profile = CubicProfile::hermite(steps);
        let upper_body_share = if options.learned_upper_body_profile {
            let (full, none) = options.upper_body_profile_fade_s;
            let duration = steps as f64 * self.graph.frame_time;
            if duration <= full {
                1.0
            } else if duration >= none {
                0.0
            } else {
                (none - duration) / (none - full)
            }
        } else {
            0.0
        };
        let rotations = FittedRotations {
            pelvis: options.learned_pelvis_profile || options.learned_heading_profile,
            shared_joints: options.learned_joint_profile,
            upper_body: upper_body_share > 0.0,
        };
        if !options.learned_root_profile && rotations == FittedRotations::NONE {
            return profile;
        }
        let learned = {
            let mut cache = self.profiles.lock().unwrap_or_else(|e| e.into_inner());
            if cache.len() >= PROFILE_CACHE_ENTRIES {
                cache.clear(); // a bound on memory whatever lengths are asked for
            }
            cache
                .entry((steps, rotations))
                .or_insert_with(|| Arc::new(CubicProfile::learn(&self.graph, steps, rotations)))
                .clone()
        };
        if options.learned_root_profile {
            profile.root_horizontal = learned.root_horizontal.clone();
            profile.root_height = learned.root_height.clone();
        }
        if options.learned_pelvis_profile {
            profile.pelvis = learned.pelvis.clone();
        }
        if options.learned_heading_profile {
            profile.heading = learned.heading.clone();
        }
        if options.learned_joint_profile {
            profile.joint = learned.joint.clone();
        }
        if rotations.upper_body {
            let fixed = &profile.joint;
            profile.per_joint = learned
                .per_joint
                .iter()
                .map(|own| {
                    own.iter()
                        .zip(fixed)
                        .map(|(l, f)| {
                            (
                                f.0 + (l.0 - f.0) * upper_body_share,
                                f.1 + (l.1 - f.1) * upper_body_share,
                            )
                        })
                        .collect()
                })
                .collect();
        }
        profile
    }

    fn check(&self, request: &TweenRequest) -> Result<()> {
        let skeleton = &self.graph.skeleton;
        crate::tween::check_same_skeleton(request.skeleton, skeleton)?;
        if request.context.is_empty() {
            return Err(TweenError::InvalidParameter(
                "the context needs at least A".into(),
            ));
        }
        for pose in request.context.iter().chain([request.target]) {
            if pose.rotations.len() != skeleton.len() || !pose.is_finite() {
                return Err(TweenError::SkeletonMismatch(
                    "a pose has missing or non-finite values".into(),
                ));
            }
        }
        if !(request.frame_time > 0.0 && request.frame_time.is_finite()) {
            return Err(TweenError::InvalidParameter(
                "frame time must be positive".into(),
            ));
        }
        Ok(())
    }

    /// Tweens from the context's last frame A to the target B.
    pub fn tween(&self, request: &TweenRequest) -> Result<GraphTween> {
        self.tween_with(request, &self.options)
    }

    /// The tweener's options with the path weighted `path_weight` where given (a
    /// request's own weight, served by one shared tweener); borrowed where not.
    pub fn options_with_path_weight(&self, path_weight: Option<f64>) -> Cow<'_, GraphTweenOptions> {
        match path_weight {
            Some(path_weight) => Cow::Owned(GraphTweenOptions {
                path_weight,
                ..self.options.clone()
            }),
            None => Cow::Borrowed(&self.options),
        }
    }

    /// As [`GraphTweener::tween`], under `options` instead of the tweener's own (a
    /// server's request weighting the path otherwise, with one shared tweener).
    pub fn tween_with(
        &self,
        request: &TweenRequest,
        options: &GraphTweenOptions,
    ) -> Result<GraphTween> {
        let searched = self.search(request, options)?;
        Ok(self.reconstruct(request, options, &searched))
    }

    /// As [`GraphTweener::tween`], for smoothing, where no step may exceed
    /// `step_limit` (radians, any joint between two frames A..=B): when the tween's
    /// largest step does (the path replays one of the corpus's own single-frame flips,
    /// or a held foot snaps), the velocity-aware cubic with the foot IK and without it
    /// are tried, and, where the upper body's profile is learned, the same three on the
    /// fixed profile; the gentlest of them (the least largest step) is returned.
    /// The gentlest, not the first within the limit: the cubic with held feet can keep
    /// the body still and snap the legs to B in the last step, a hold the source never
    /// had, where the cubic alone moves evenly.
    pub fn tween_gentle(&self, request: &TweenRequest, step_limit: f64) -> Result<GraphTween> {
        self.tween_gentle_with(request, step_limit, &self.options)
    }

    /// As [`GraphTweener::tween_gentle`], under `options` instead of the tweener's own.
    pub fn tween_gentle_with(
        &self,
        request: &TweenRequest,
        step_limit: f64,
        options: &GraphTweenOptions,
    ) -> Result<GraphTween> {
        // Every candidate differs from the tween only in how its frames are made: one
        // search serves them all.
        let searched = self.search(request, options)?;
        let tween = self.reconstruct(request, options, &searched);
        let step = largest_step(&tween.poses);
        if step <= step_limit || options.source != PathSource::Graph {
            return Ok(tween);
        }
        let mut best = (step, tween);
        let feet: &[bool] = if options.foot_ik {
            &[true, false]
        } else {
            &[false]
        };
        // The cubic (the path's weight 0) with and without the IK; and where the upper
        // body's profile is learned, the tween and the same two on the fixed profile: the
        // learned profile eases natural chords, a boundary's chord is far larger, and the
        // fixed shape spreads it evenly.
        let learned = options.learned_upper_body_profile;
        let mut candidates: Vec<(f64, bool, bool)> =
            feet.iter().map(|&ik| (0.0, ik, learned)).collect();
        if learned {
            candidates.push((options.path_weight, options.foot_ik, false));
            candidates.extend(feet.iter().map(|&ik| (0.0, ik, false)));
        }
        for (path_weight, foot_ik, learned_upper_body_profile) in candidates {
            let fallback = GraphTweenOptions {
                path_weight,
                foot_ik,
                learned_upper_body_profile,
                ..options.clone()
            };
            let other = self.reconstruct(request, &fallback, &searched);
            let step = largest_step(&other.poses);
            if step < best.0 {
                best = (step, other);
            }
        }
        Ok(best.1)
    }

    /// The search half of a tween: A, the frame before it, the length, and the path
    /// (or the paths of a mean).
    fn search(&self, request: &TweenRequest, options: &GraphTweenOptions) -> Result<Searched> {
        self.check(request)?;
        let a = request
            .context
            .last()
            .cloned()
            .unwrap_or_else(|| request.target.clone());
        let previous = request
            .context
            .len()
            .checked_sub(2)
            .map(|i| request.context[i].clone());
        let b = request.target;
        let graph_time = self.graph.frame_time;
        // A's feature, its velocity at the graph's rate.
        let prev = previous.clone().unwrap_or_else(|| a.clone());
        let context_feature = {
            let pair = [prev.clone(), a.clone()];
            let f = features_of(
                &self.joints,
                &self.graph.skeleton,
                &pair,
                request.frame_time,
                self.graph.body_height,
                self.graph.options.velocity_seconds,
            );
            f[FEATURE_DIMS..].to_vec()
        };
        let target_feature = features_of(
            &self.joints,
            &self.graph.skeleton,
            std::slice::from_ref(b),
            graph_time,
            self.graph.body_height,
            self.graph.options.velocity_seconds,
        );
        let unit = 1.0 / self.graph.successor_step;
        let nodes = self.graph.nodes();
        let start_costs: Vec<f64> = distances_to(&self.features, &context_feature)
            .into_iter()
            .map(|d| options.start_weight * d * unit)
            .collect();
        let end_costs: Vec<f64> = distances_to(&self.features, &target_feature[..POSE_DIMS])
            .into_iter()
            .map(|d| options.end_weight * d * unit)
            .collect();
        let mut order: Vec<usize> = (0..nodes).collect();
        let keep = options.start_candidates.clamp(1, nodes);
        if keep < nodes {
            order.select_nth_unstable_by(keep, |&x, &y| start_costs[x].total_cmp(&start_costs[y]));
        }
        let starts: Vec<(usize, f64)> =
            order[..keep].iter().map(|&s| (s, start_costs[s])).collect();

        let frames = match request.frames {
            Some(n) => n,
            None => self.choose_frames(
                &starts,
                &end_costs,
                request.frame_time,
                FreeLengthEnds::of(request.context, b, request.frame_time, graph_time),
                options,
            ),
        };
        let steps =
            (((frames + 1) as f64 * request.frame_time / graph_time).round() as usize).max(1);
        let search = ExactLengthSearch {
            graph: &self.graph,
            reverse: &self.reverse,
            starts: &starts,
            end_costs: &end_costs,
            steps,
            goal_candidates: options.goal_candidates,
            node_limit: options.node_limit,
        };
        let mut averaged: Vec<(GraphPath, f64)> = Vec::new();
        let path = match (options.source, request.sample_seed) {
            (PathSource::HeldStart, _) => search.run(),
            (PathSource::Graph, None) if options.mean_paths > 1 => {
                let paths = distinct_paths(&search, options.mean_paths, 15);
                let weights = cost_weights(&paths, options.mean_temperature.max(f64::MIN_POSITIVE));
                let total: f64 = weights.iter().sum();
                let first = paths[0].clone();
                if paths.len() > 1 {
                    averaged = paths
                        .into_iter()
                        .zip(weights.iter().map(|w| w / total))
                        .collect();
                }
                first
            }
            (PathSource::Graph, None) => search.run(),
            (PathSource::Graph, Some(seed)) => {
                let paths = distinct_paths(&search, options.sample_paths.max(1), 15);
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let chosen = crate::tween::draw_weighted(&mut rng, &cost_weights(&paths, 1.0));
                paths[chosen].clone()
            }
        };
        Ok(Searched {
            a,
            prev,
            frames,
            steps,
            path,
            averaged,
        })
    }

    /// How much of the way from the path's weight to 1 a tween that travels goes
    /// ([`GraphTweenOptions::travel_speed`]): 0 below its lower speed, 1 from its upper,
    /// linear between. The speed is the slower of the context's (its root's travel on
    /// the floor over its last 0.3 s) and the path's (over the path), in body heights
    /// per second; a context of A alone does not travel, and a path weight of 0 (the
    /// cubic) stays 0.
    fn travelling_share(
        &self,
        request: &TweenRequest,
        played: &[Pose],
        options: &GraphTweenOptions,
    ) -> f64 {
        let (slow, fast) = options.travel_speed;
        if fast <= 0.0 || options.path_weight <= 0.0 {
            return 0.0;
        }
        let body_height = self.graph.body_height;
        let floor = |from: &Pose, to: &Pose| (to.root_position - from.root_position).with_y(0.0);
        // The context's over its span (capture noise does not add up), the path's step
        // by step (a walk that curves travels as far as it walks).
        let context = request.context;
        let back =
            ((0.3 / request.frame_time).round() as usize).min(context.len().saturating_sub(1));
        let context_speed = match back {
            0 => 0.0,
            _ => {
                let last = context.len() - 1;
                floor(&context[last - back], &context[last]).length()
                    / (back as f64 * request.frame_time)
            }
        };
        let steps = played.len().saturating_sub(1).max(1);
        let path_travel: f64 = played
            .windows(2)
            .map(|w| floor(&w[0], &w[1]).length())
            .sum();
        let path_speed = path_travel / (steps as f64 * self.graph.frame_time);
        let speed = context_speed.min(path_speed) / body_height;
        ((speed - slow) / (fast - slow).max(1e-9)).clamp(0.0, 1.0)
    }

    /// The reconstruction half of a tween from what [`GraphTweener::search`] found:
    /// the options that shape the frames (the path's weight, the profiles, the foot IK)
    /// may differ from the search's.
    fn reconstruct(
        &self,
        request: &TweenRequest,
        options: &GraphTweenOptions,
        searched: &Searched,
    ) -> GraphTween {
        let Searched {
            a,
            prev,
            frames,
            steps,
            path,
            averaged,
        } = searched;
        let (frames, steps) = (*frames, *steps);
        let b = request.target;
        let graph_time = self.graph.frame_time;
        let velocity_scale = graph_time / request.frame_time;
        let profile = self.profile(steps, options);
        let played = self.play(&path.nodes, a, options);
        let travelling = self.travelling_share(request, &played, options);
        // Whole turns about the vertical the root makes on its shortest way from A to B
        // ([`whole_turns`]), decided by how far the best path turns (a full spin and more
        // included) and the context's spin; the cubic and every warped path take them.
        let extra_turn = if options.turn_as_path {
            let (chord, spin) = vertical_chord_and_spin(prev, a, b);
            let momentum = spin * velocity_scale * steps as f64;
            TAU * whole_turns(chord, accumulated_turn(&played), momentum)
        } else {
            0.0
        };
        let base = velocity_cubic(prev, a, b, steps, velocity_scale, &profile, extra_turn);
        let cubic_turn = accumulated_turn(&base);
        let mut motion = if averaged.len() > 1 {
            let motions: Vec<Vec<Pose>> = averaged
                .iter()
                .map(|(p, _)| {
                    self.warp(
                        self.play(&p.nodes, a, options),
                        prev,
                        a,
                        b,
                        velocity_scale,
                        cubic_turn,
                    )
                })
                .collect();
            let weights: Vec<f64> = averaged.iter().map(|(_, w)| *w).collect();
            mean_around(&base, &motions, &weights)
        } else {
            let motion = match options.source {
                PathSource::Graph => played,
                PathSource::HeldStart => base.clone(),
            };
            self.warp(motion, prev, a, b, velocity_scale, cubic_turn)
        };
        let duration = (frames + 1) as f64 * request.frame_time;
        let short = options.short_transition_s;
        let ramp = if short > 0.0 {
            (duration / short).min(1.0)
        } else {
            1.0
        };
        let confidence = if options.confident_step_cost > 0.0 {
            (options.confident_step_cost * steps as f64 / path.cost.max(1e-9)).min(1.0)
        } else {
            1.0
        };
        // Where the dancer travels, towards the path in full.
        let path_weight = options.path_weight.clamp(0.0, 1.0);
        let w = (path_weight + (1.0 - path_weight) * travelling) * ramp * confidence;
        for (pose, base) in motion.iter_mut().zip(&base) {
            pose.root_position = base.root_position.lerp(pose.root_position, w);
            for (q, qb) in pose.rotations.iter_mut().zip(&base.rotations) {
                *q = blend_toward(*qb, *q, w);
            }
        }
        let bounds = self.range_bounds(a, b, motion.len(), options.receding_range);
        self.clamp_motion(&mut motion, &bounds);
        if options.foot_ik {
            let world: Vec<Vec<GlobalTransform>> = motion
                .iter()
                .map(|p| forward_kinematics(&self.graph.skeleton, p))
                .collect();
            let positions: Vec<Vec<DVec3>> = world
                .iter()
                .map(|w| w.iter().map(|t| t.position).collect())
                .collect();
            let thresholds = ContactThresholds {
                height: self.graph.options.contact_height,
                speed: self.graph.options.contact_speed,
            };
            let mut contacts: Vec<Vec<bool>> = match options.source {
                PathSource::Graph if averaged.len() > 1 => self.mean_contacts(averaged),
                PathSource::Graph => path
                    .nodes
                    .iter()
                    .map(|&n| self.graph.contacts[n].clone())
                    .collect(),
                PathSource::HeldStart => planted_feet(
                    &positions,
                    &self.legs,
                    graph_time,
                    self.graph.body_height,
                    thresholds,
                ),
            };
            if options.output_contacts {
                self.add_low_slow_feet(&positions, thresholds, &mut contacts);
            }
            // Where the dancer travels, a held foot turns as the path turns it.
            let rotation_share = if options.foot_turns_where_travelling {
                1.0 - travelling
            } else {
                1.0
            };
            self.hold_feet(
                &mut motion,
                &world,
                &contacts,
                HoldStrength {
                    reach: ramp,
                    turn: rotation_share,
                },
                &bounds,
                options,
            );
            if options.swing_clearance {
                self.lift_swinging_feet(&mut motion, &bounds, options);
            }
            // The IK bends hips and knees: back into the range (the feet move by
            // what the clamp takes off, where the IK left a joint outside it).
            self.clamp_motion(&mut motion, &bounds);
        }
        let mut poses = resample(&motion, frames + 2);
        poses[0] = a.clone();
        let last = poses.len() - 1;
        poses[last] = b.clone();
        let borrowed = match options.source {
            PathSource::Graph => self.borrowed(&path.nodes),
            PathSource::HeldStart => Vec::new(),
        };
        let averaged = averaged
            .iter()
            .map(|(p, weight)| AveragedPath {
                weight: *weight,
                cost: p.cost,
                borrowed: self.borrowed(&p.nodes),
            })
            .collect();
        GraphTween {
            poses,
            path: path.clone(),
            borrowed,
            averaged,
        }
    }

    /// The path's corpus frames played as motion: the root carried on from A by each
    /// frame's own step in the corpus, each transition's jump blended out (the offset
    /// from what the frame before leads to, faded over `transition_blend_s`), and each
    /// joint held through a capture glitch of the corpus ([`crate::glitch`]): where a
    /// joint turns further than that from one corpus frame to its successor, it keeps
    /// its rotation and goes on from there turned by the difference, until a
    /// transition.
    fn play(&self, nodes: &[usize], a: &Pose, options: &GraphTweenOptions) -> Vec<Pose> {
        let graph = &self.graph;
        let (mut heading, _) = split_heading(a.rotations[0]);
        let mut floor = a.root_position.with_y(0.0);
        let mut motion: Vec<Pose> = Vec::with_capacity(nodes.len());
        let arrival = |node: usize| -> (DQuat, DVec3) {
            match graph.predecessor(node) {
                Some(p) => {
                    let (hp, _) = split_heading(graph.poses[p].rotations[0]);
                    let (hn, _) = split_heading(graph.poses[node].rotations[0]);
                    let step = graph.poses[node].root_position - graph.poses[p].root_position;
                    (
                        (hp.inverse() * hn).normalize(),
                        hp.inverse() * step.with_y(0.0),
                    )
                }
                None => (DQuat::IDENTITY, DVec3::ZERO),
            }
        };
        let blend = ((options.transition_blend_s / graph.frame_time).round() as usize).max(1);
        // Per frame, per joint: the blended-out offsets of the transitions before it.
        let joints = graph.skeleton.len();
        let mut offsets = vec![vec![DVec3::ZERO; joints]; nodes.len()];
        let mut height_offsets = vec![0.0; nodes.len()];
        // Per joint, the turn that holds it through the corpus's capture glitches so far.
        let mut carry = vec![DQuat::IDENTITY; joints];
        for (k, &node) in nodes.iter().enumerate() {
            if k > 0 {
                let before = nodes[k - 1];
                let natural = graph.successor(before);
                let steps: Vec<(DQuat, DVec3)> = if node == before {
                    vec![]
                } else if Some(node) == natural {
                    vec![arrival(node)]
                } else if natural.and_then(|s| graph.successor(s)) == Some(node) {
                    vec![arrival(node - 1), arrival(node)]
                } else {
                    vec![arrival(node)]
                };
                for (turn, step) in steps {
                    floor += heading * step;
                    heading = (heading * turn).normalize();
                }
                let jumped = node != before
                    && Some(node) != natural
                    && natural.and_then(|s| graph.successor(s)) != Some(node);
                if jumped {
                    let expected = &graph.poses[natural.unwrap_or(before)];
                    let landed = &graph.poses[node];
                    for j in 0..joints {
                        let (e, l) = if j == 0 {
                            (
                                split_heading(expected.rotations[0]).1,
                                split_heading(landed.rotations[0]).1,
                            )
                        } else {
                            (expected.rotations[j], landed.rotations[j])
                        };
                        let e = if j == 0 { e } else { e * carry[j] };
                        let delta = log_map(l.inverse() * align_to(e, l));
                        let dy = expected.root_position.y - landed.root_position.y;
                        for (d, offset) in offsets.iter_mut().skip(k).take(blend).enumerate() {
                            let w = 0.5
                                * (1.0 + (std::f64::consts::PI * d as f64 / blend as f64).cos());
                            offset[j] += delta * w;
                            if j == 0 {
                                height_offsets[k + d] += dy * w;
                            }
                        }
                    }
                    carry.fill(DQuat::IDENTITY);
                } else {
                    for (j, c) in carry.iter_mut().enumerate().skip(1) {
                        let raw = graph.poses[node].rotations[j];
                        let previous = graph.poses[before].rotations[j];
                        if is_capture_glitch(previous, raw) {
                            *c = (raw.inverse() * previous * *c).normalize();
                        }
                    }
                }
            }
            let source = &graph.poses[node];
            let mut pose = source.clone();
            for (q, c) in pose.rotations.iter_mut().zip(&carry).skip(1) {
                *q = (*q * *c).normalize();
            }
            let (_, tilt) = split_heading(source.rotations[0]);
            pose.rotations[0] = (heading * tilt).normalize();
            pose.root_position = floor + DVec3::Y * source.root_position.y;
            motion.push(pose);
        }
        for (k, pose) in motion.iter_mut().enumerate() {
            pose.root_position.y += height_offsets[k];
            for j in 0..joints {
                if offsets[k][j] != DVec3::ZERO {
                    if j == 0 {
                        let (h, tilt) = split_heading(pose.rotations[0]);
                        pose.rotations[0] = (h * tilt * exp_map(offsets[k][0])).normalize();
                    } else {
                        pose.rotations[j] =
                            (pose.rotations[j] * exp_map(offsets[k][j])).normalize();
                    }
                }
            }
        }
        motion
    }

    /// The displacement map: per joint a cubic offset, in the joint's own frame, that
    /// is A's offset with the context's velocity at the start and B's offset with zero
    /// rate at the end (the path's own velocity arrives at B); the root's position the
    /// same way. `velocity_scale` turns the context's per-frame change into the graph's.
    /// B's offset is taken whichever way round keeps the warped joint nearer the slerp
    /// from A to B: a path whose joint is turned half a turn from A's and B's (a leg
    /// twisted about its bone, which the positions the search matches hardly show)
    /// keeps that offset throughout instead of swinging the joint a full turn between
    /// them, and a path moving a joint the other way is not warped round through a full
    /// turn. The root is then given the whole turns about the vertical that make its
    /// turn `cubic_turn` (radians, the cubic's, [`accumulated_turn`]).
    fn warp(
        &self,
        mut motion: Vec<Pose>,
        previous: &Pose,
        a: &Pose,
        b: &Pose,
        velocity_scale: f64,
        cubic_turn: f64,
    ) -> Vec<Pose> {
        let m = motion.len() - 1;
        if m == 0 {
            return motion;
        }
        let joints = a.rotations.len();
        let mut ends = Vec::with_capacity(joints);
        for j in 0..joints {
            let first = motion[0].rotations[j];
            let second = motion[1].rotations[j];
            let last = motion[m].rotations[j];
            let d0 = log_map(first.inverse() * align_to(a.rotations[j], first));
            let d1 = log_map(last.inverse() * align_to(b.rotations[j], last));
            let context = context_rate(j, previous.rotations[j], a.rotations[j]) * velocity_scale;
            let own = log_map(first.inverse() * align_to(second, first));
            let m0 = (context - own) * m as f64;
            // A joint's end offset is taken whichever way round keeps the warped joint
            // nearer the way from A to B (the root's turn is matched to the cubic's
            // below): the long way where the path's joint is half a turn from A's and
            // B's throughout (a capture flip), the short way where it merely moves the
            // other way (an elbow unbending where A and B bend it, taken the long way,
            // went round through a full turn).
            let d1 = if j > 0 {
                let miss = |d1: DVec3| -> f64 {
                    [m / 4, m / 2, 3 * m / 4]
                        .iter()
                        .map(|&k| {
                            let u = k as f64 / m as f64;
                            let warped = motion[k].rotations[j] * exp_map(hermite(d0, m0, d1, u));
                            angle_between(warped, slerp(a.rotations[j], b.rotations[j], u))
                        })
                        .sum()
                };
                let long = the_long_way(d1);
                if miss(long) < miss(d1) {
                    long
                } else {
                    d1
                }
            } else {
                d1
            };
            ends.push((d0, m0, d1));
        }
        let p0 = a.root_position - motion[0].root_position;
        let p1 = b.root_position - motion[m].root_position;
        let context = (a.root_position - previous.root_position) * velocity_scale;
        let own = motion[1].root_position - motion[0].root_position;
        let pm = (context - own) * m as f64;
        for (k, pose) in motion.iter_mut().enumerate() {
            let u = k as f64 / m as f64;
            for (j, &(d0, m0, d1)) in ends.iter().enumerate() {
                let offset = hermite(d0, m0, d1, u);
                pose.rotations[j] = (pose.rotations[j] * exp_map(offset)).normalize();
            }
            pose.root_position += hermite(p0, pm, p1, u);
            for (t, (ta, tb)) in pose
                .translations
                .iter_mut()
                .zip(a.translations.iter().zip(&b.translations))
            {
                *t = ta.lerp(*tb, u);
            }
        }
        // The root turns as far about the vertical as the cubic does, whole turns added
        // or taken off (eased in as the end offset is): a path that turns a spin more or
        // less than the cubic, blended with it, would swing the body half a turn in one
        // frame where the two come to differ by more than half a turn.
        let turns = ((cubic_turn - accumulated_turn(&motion)) / TAU).round();
        if turns != 0.0 {
            for (k, pose) in motion.iter_mut().enumerate() {
                let u = k as f64 / m as f64;
                turn_root(pose, turns * TAU * ease_in(u));
            }
        }
        motion
    }

    /// Each frame's and joint's bounds for `frames` frames from A to B: the range
    /// widened to A's and B's on every frame ([`range_bounds`]), or receding from them
    /// ([`RecedingRange`]).
    fn range_bounds(&self, a: &Pose, b: &Pose, frames: usize, receding: bool) -> JointBounds {
        let joints = 0..a.rotations.len();
        let range = |j: usize| (self.graph.range_min[j], self.graph.range_max[j]);
        if !receding {
            let widened: Vec<(DVec3, DVec3)> = joints
                .map(|j| {
                    let (lo, hi) = range(j);
                    range_bounds(j, lo, hi, a.rotations[j], b.rotations[j])
                })
                .collect();
            return vec![widened; frames];
        }
        let ranges: Vec<RecedingRange> = joints
            .map(|j| RecedingRange::new(j, range(j), (a.rotations[j], b.rotations[j])))
            .collect();
        let last = frames.saturating_sub(1);
        (0..frames)
            .map(|k| {
                ranges
                    .iter()
                    .map(|r| r.at((k, last), self.frame_change_median))
                    .collect()
            })
            .collect()
    }

    /// Clamps every frame's joints into their bounds.
    fn clamp_motion(&self, motion: &mut [Pose], bounds: &JointBounds) {
        for (pose, frame_bounds) in motion.iter_mut().zip(bounds) {
            for (j, &limits) in frame_bounds.iter().enumerate() {
                pose.rotations[j] = clamp_joint(j, pose.rotations[j], limits);
            }
        }
    }

    /// The runs of consecutive corpus frames the path plays.
    fn borrowed(&self, nodes: &[usize]) -> Vec<Borrowed> {
        let mut runs: Vec<Borrowed> = Vec::new();
        for (k, &node) in nodes.iter().enumerate() {
            let (clip, frame) = self.graph.locate(node);
            let name = &self.graph.clips[clip].name;
            if let Some(run) = runs.last_mut() {
                if &run.clip == name && frame >= run.last && frame <= run.last + 2 {
                    run.last = frame;
                    run.to_frame = k;
                    continue;
                }
            }
            runs.push(Borrowed {
                clip: name.clone(),
                first: frame,
                last: frame,
                from_frame: k,
                to_frame: k,
            });
        }
        runs
    }
}

/// Per-frame changes [`median_frame_change`] reads at most (about 4 760 frames of 21
/// joints), so that preparing a large corpus's graph stays cheap.
const MEDIAN_CHANGE_SAMPLES: usize = 100_000;

/// The median angle between a joint's local rotations in successive corpus frames,
/// pooled over every joint but the root and the natural successors of every k-th frame
/// (k the smallest that reads at most [`MEDIAN_CHANGE_SAMPLES`] changes; 0 for a corpus
/// that never moves).
fn median_frame_change(graph: &MotionGraph) -> f64 {
    let joints = graph.skeleton.len().saturating_sub(1).max(1);
    let stride = (graph.nodes() * joints)
        .div_ceil(MEDIAN_CHANGE_SAMPLES)
        .max(1);
    let mut changes: Vec<f64> = (0..graph.nodes())
        .step_by(stride)
        .filter_map(|i| graph.successor(i).map(|s| (i, s)))
        .flat_map(|(i, s)| {
            let (from, to) = (&graph.poses[i].rotations, &graph.poses[s].rotations);
            from.iter()
                .zip(to)
                .skip(1)
                .map(|(a, b)| angle_between(*a, *b))
        })
        .collect();
    nearest_rank(&mut changes, 0.5).unwrap_or(0.0)
}

/// The `hermite` method's curve from A to B over `steps` steps: per joint (and the
/// root's position) the chord from A to B plus A's velocity from the context minus the
/// chord, weighted by `u (1 - u)^3`, so that it leaves A at the context's velocity and
/// arrives at B along the chord. The root turns `extra_turn` radians more about the
/// vertical on the way (whole turns, [`whole_turns`]), in step with its chord's heading.
fn velocity_cubic(
    previous: &Pose,
    a: &Pose,
    b: &Pose,
    steps: usize,
    velocity_scale: f64,
    profile: &CubicProfile,
    extra_turn: f64,
) -> Vec<Pose> {
    let m = steps as f64;
    let joints: Vec<(DQuat, DVec3, DVec3)> = (0..a.rotations.len())
        .map(|j| {
            let qa = a.rotations[j];
            let chord = log_map(qa.inverse() * align_to(b.rotations[j], qa));
            let omega = context_rate(j, previous.rotations[j], qa) * velocity_scale * m;
            (qa, chord, omega)
        })
        .collect();
    let root_chord = b.root_position - a.root_position;
    let root_velocity = (a.root_position - previous.root_position) * velocity_scale * m;
    (0..=steps)
        .map(|k| {
            let u = k as f64 / m;
            let mut pose = a.clone();
            pose.root_position = a.root_position
                + root_chord * u
                + profile.root_offset(k, root_velocity, root_chord);
            for (j, &(qa, chord, omega)) in joints.iter().enumerate() {
                let tangent = profile.rotation_tangent(j, k, u, omega, chord);
                pose.rotations[j] = (qa * exp_map(tangent)).normalize();
            }
            if extra_turn != 0.0 {
                // About the vertical, not about the chord's own axis: a chord with some
                // tilt in it, taken a full turn round its axis, would cone the body's axis
                // about it (a pirouette leaning 20 degrees off the truth's). In step with
                // the share of the chord's heading the profile has turned by step k.
                let share = profile.rotation_tangent(0, k, u, DVec3::ZERO, DVec3::Y).y;
                turn_root(&mut pose, extra_turn * share);
            }
            for (t, (ta, tb)) in pose
                .translations
                .iter_mut()
                .zip(a.translations.iter().zip(&b.translations))
            {
                *t = ta.lerp(*tb, u);
            }
            pose
        })
        .collect()
}
