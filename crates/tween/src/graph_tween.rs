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

use crate::error::{Result, TweenError};
use crate::glitch::{context_rate, is_capture_glitch};
use crate::graph::{
    distances_to, features_of, FeatureJoints, MotionGraph, FEATURE_DIMS, POSE_DIMS,
};
use crate::graph_search::{distinct_paths, ExactLengthSearch, GraphPath, ReverseEdges};
use crate::learn::{duration_samples, fit_speed_duration_prior, pose_distance};
use crate::model::{clamp_joint, range_bounds, split_heading, DurationPrior, RecedingRange};
use crate::profile::{CubicProfile, FittedRotations};
use crate::tween::TweenRequest;
use choreo_motion::ik::{planted_feet, solve_leg, solve_leg_within, ContactThresholds, Leg};
use choreo_motion::quat::{align_to, angle_between, exp_map, log_map, slerp};
use choreo_motion::stats::nearest_rank;
use choreo_motion::{forward_kinematics, largest_step, GlobalTransform, Pose};
use glam::{DQuat, DVec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::borrow::Cow;
use std::collections::HashMap;
use std::f64::consts::{PI, TAU};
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

/// The most anchors the free length's duration prior is fitted on.
const PRIOR_ANCHORS: usize = 1500;

/// Learned cubic profiles a tweener keeps at most (one per transition length asked).
const PROFILE_CACHE_ENTRIES: usize = 256;

/// Per frame and joint: the lower and upper log-map bounds it is clamped into.
type JointBounds = Vec<Vec<(DVec3, DVec3)>>;

/// Parameters of the motion-graph tween. Defaults are discussed in `docs/algorithms.md`.
#[derive(Debug, Clone)]
pub struct GraphTweenOptions {
    /// Start nodes considered: those of lowest start cost (default 32).
    pub start_candidates: usize,
    /// Size of the heuristic's goal set (default 64).
    pub goal_candidates: usize,
    /// Weight of A's feature distance (pose and velocity) in the start cost (default 1).
    pub start_weight: f64,
    /// Weight of B's pose distance in the end cost (default 2).
    pub end_weight: f64,
    /// States A* may hold (default 200000), the memory bound.
    pub node_limit: usize,
    /// The free length's weight of the best path's cost against the duration prior's
    /// (default 0.05, `hermite`'s; chosen with it on held-out takes, see
    /// `docs/algorithms.md`; a negative weight is read as 0).
    pub duration_cost_weight: f64,
    /// The free length's cost per radian by which the context's spin about the vertical,
    /// carried on at its rate for the tween's duration, misses B's heading (whole turns
    /// aside): a dancer spinning into B keeps spinning (default 0.5, chosen on held-out
    /// takes, see `docs/algorithms.md`).
    pub duration_turn_weight: f64,
    /// Distinct best paths drawn from when sampling (default 8).
    pub sample_paths: usize,
    /// Distinct best paths averaged into the tween when not sampling (default 1: the
    /// single best path). Above 1 the tween plays the corpus's conditional mean: each
    /// path played and warped onto A and B, then averaged per frame (see
    /// [`mean_around`]), weighted by `exp(-(cost - best) / mean_temperature)`. The
    /// harness's `motion-graph-mean` is [`GraphTweenOptions::mean_of_paths`]; it is not
    /// the default because it lost on the CMU test split at n = 5 (`docs/algorithms.md`).
    pub mean_paths: usize,
    /// Temperature of the mean's weights, in the corpus's successor units (default 5,
    /// chosen by cross-validation; sampling draws at 1; `f64::INFINITY` weights the
    /// paths alike).
    pub mean_temperature: f64,
    /// Seconds over which a transition's jump is blended out (default 0.25 s).
    pub transition_blend_s: f64,
    /// Weight of the warped path (or the mean of paths) against the velocity-aware
    /// cubic from A to B (the `hermite` method's curve), per joint by slerp, before the
    /// short-transition ramp and the confidence scale (default 0.25; 1 is the path
    /// alone).
    pub path_weight: f64,
    /// Hold planted feet with two-bone IK (default true).
    pub foot_ik: bool,
    /// The foot IK keeps hips, knees and ankles inside the clamp's range while it
    /// solves, the leg reaching as far towards the held foot as the range allows
    /// (default true; false solves the leg freely, and the clamp after the IK then
    /// moves the foot).
    pub ik_within_range: bool,
    /// Seconds over which a held foot is blended in and out (default 0.15 s).
    pub contact_blend_s: f64,
    /// A contact that B does not share (it ends before B) fades out into B over the
    /// whole contact blend, however late it ends, and one that A does not share fades
    /// in from A so (default true): without it a contact ending on the frame before B
    /// was held in full there, and the leg snapped to B's in one step.
    pub hold_fade_at_ends: bool,
    /// A foot planted from A to B (within 0.02 body heights of the same place) is held
    /// from A's placement to B's, eased over the tween, rather than at A's until B
    /// (default true): a foot that settles by a centimetre while the dancer stands
    /// otherwise jumps that centimetre into B, and a straight knee bends 15 degrees
    /// for it in one step.
    pub hold_moves_to_b: bool,
    /// Also hold a foot wherever the tween's own frames have it low (near the corpus's
    /// floor level for that foot) and slow, not only where the path's corpus frames
    /// were planted (default true): the blend with the cubic moves the feet, so a
    /// path's contact and the output's low foot need not coincide.
    pub output_contacts: bool,
    /// Transitions shorter than this many seconds take the path and the foot holds in
    /// proportion to their duration (the swing's lift in full; default 0.5 s): over a
    /// few frames the context's velocity already is the motion, and a held foot or the
    /// path's detail bends the legs away from it (measured on a validation split inside
    /// the CMU corpus, `docs/algorithms.md`). 0 keeps full weights at every length.
    pub short_transition_s: f64,
    /// When positive, the path's weight is scaled by `min(1, this / cost per step)`,
    /// the best path's cost per step in the corpus's successor units: the search's own
    /// confidence (default 0: off).
    pub confident_step_cost: f64,
    /// The root position's cubic takes its time profile from the corpus for each
    /// transition length ([`CubicProfile::learn`]: how far the context's velocity
    /// carries and how the root eases into B, horizontally and in height) rather than
    /// the `hermite` curve's fixed `u (1 - u)^3` (default true; false is the
    /// `motion-graph-cubic-root` ablation).
    pub learned_root_profile: bool,
    /// The same for the pelvis's tilt (default false).
    pub learned_pelvis_profile: bool,
    /// The same for the pelvis's heading (default false).
    pub learned_heading_profile: bool,
    /// The same for the other joints' rotations, one profile shared by every joint
    /// (default false: cross-validation on the training takes rejected it,
    /// `docs/algorithms.md`).
    pub learned_joint_profile: bool,
    /// Each joint above the legs (spine, neck, head, arms) takes its rotation's profile
    /// from the corpus, left and right pooled ([`crate::profile::upper_body_joints`]);
    /// the legs keep the fixed shape (the foot IK holds them). Used in full for
    /// transitions up to `upper_body_profile_fade_s.0` seconds and faded to the fixed
    /// shape by `.1` (default true, (0.5, 1.0): the cross-validation's gain shrinks with
    /// the duration and is gone by 1 s, `docs/algorithms.md`; false is the
    /// `motion-graph-cubic-joints` ablation).
    pub learned_upper_body_profile: bool,
    pub upper_body_profile_fade_s: (f64, f64),
    /// The clamp into the corpus's joint ranges lets a joint outside them at A or B
    /// leave A, or reach B, no faster than the corpus's median per-frame change of a
    /// joint, and keeps it inside everywhere else; where A and B are both beyond the
    /// same bound (a held unusual pose) the bound moves linearly from A's excess to B's
    /// ([`RecedingRange`]). Default true; false
    /// widens the range to A's and B's values on every frame (the
    /// `motion-graph-wide-range` ablation, the default before).
    pub receding_range: bool,
    /// A contact in which the foot's ankle stays above the floor (the foot stands on
    /// its toe: a releve, a pivot on the ball of the foot) holds the toe where it is
    /// planted and lets the foot turn about it as the motion turns it, instead of
    /// holding the ankle and the foot's orientation (default true).
    pub toe_pivot: bool,
    /// A contact is held only over the frames in which the motion keeps the held joint
    /// within this many body heights of where it is held (default 0.3, chosen by
    /// cross-validation; `f64::INFINITY` holds every frame of the contact, the
    /// `motion-graph-hold-anywhere` ablation): a path's contact need not be where the
    /// blended motion has the foot, and holding it there dragged the foot up to 0.5
    /// body heights in one frame to its anchor at B.
    pub hold_reach: f64,
    /// A foot whose ankle and toe both travel faster than the contact speed is lifted,
    /// where it is lower, to the height at which the corpus carries a foot at that speed
    /// (its median, learned when the tweener is made), by the leg's IK (default true;
    /// false is the `motion-graph-no-swing` ablation): blending a path with a curve
    /// slides a foot along the floor where a dancer steps.
    pub swing_clearance: bool,
    /// A hold blends in and out in the leg's joints: the IK holds the foot in full and
    /// each of the hip, knee and ankle turns the hold's weight of the way from the
    /// motion's rotation to the IK's (default true). Moving the IK's target part of the
    /// way instead keeps a knee straight through most of the blend where the anchor is
    /// beyond the leg's reach, and bends it in one step at the end.
    pub blend_hold_in_joints: bool,
    /// The root makes the whole turns about the vertical on its way from A to B that
    /// both the best path's turn and the context's spin are nearer than the shortest
    /// rotation (default true; false is the `motion-graph-shortest-turn` ablation): a
    /// pirouette into B turns on rather than back. Every warped path is then given whole
    /// turns about the vertical to turn as far as the cubic does, with or without this.
    pub turn_as_path: bool,
    pub source: PathSource,
}

impl Default for GraphTweenOptions {
    fn default() -> Self {
        GraphTweenOptions {
            start_candidates: 32,
            goal_candidates: 64,
            start_weight: 1.0,
            end_weight: 2.0,
            node_limit: 200_000,
            duration_cost_weight: 0.05,
            duration_turn_weight: 0.5,
            sample_paths: 8,
            mean_paths: 1,
            mean_temperature: 5.0,
            transition_blend_s: 0.25,
            path_weight: 0.25,
            foot_ik: true,
            ik_within_range: true,
            contact_blend_s: 0.15,
            hold_fade_at_ends: true,
            hold_moves_to_b: true,
            output_contacts: true,
            short_transition_s: 0.5,
            confident_step_cost: 0.0,
            learned_root_profile: true,
            learned_pelvis_profile: false,
            learned_heading_profile: false,
            learned_joint_profile: false,
            learned_upper_body_profile: true,
            upper_body_profile_fade_s: (0.5, 1.0),
            receding_range: true,
            toe_pivot: true,
            hold_reach: 0.3,
            swing_clearance: true,
            blend_hold_in_joints: true,
            turn_as_path: true,
            source: PathSource::Graph,
        }
    }
}

impl GraphTweenOptions {
    /// The corpus's conditional mean, as chosen by cross-validation on the training
    /// corpora (`docs/algorithms.md`): the mean of the 8 best distinct paths
    /// (temperature 5), weighted 1 against the cubic where the best path costs at most
    /// 0.5 per step and in proportion below that.
    pub fn mean_of_paths() -> GraphTweenOptions {
        GraphTweenOptions {
            mean_paths: 8,
            mean_temperature: 5.0,
            path_weight: 1.0,
            confident_step_cost: 0.5,
            ..GraphTweenOptions::default()
        }
    }
}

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

/// One frame of a held foot ([`GraphTweener::hold_feet`]).
#[derive(Debug, Clone, Copy)]
struct FootHold {
    /// The contact's blend weight at this frame.
    weight: f64,
    /// The joint held still: the ankle, or the toe of a foot standing on it.
    joint: usize,
    /// Where it is held.
    position: DVec3,
    /// The foot's (ankle's) global rotation held with it; None keeps the motion's own.
    rotation: Option<DQuat>,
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
        let legs = Leg::main_legs(&graph.skeleton);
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
        if !request.skeleton.same_topology(skeleton) {
            return Err(TweenError::SkeletonMismatch(format!(
                "the poses have {} joints, the motion graph {} (or other names)",
                request.skeleton.len(),
                skeleton.len()
            )));
        }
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
                let weights = cost_weights(&paths, 1.0);
                let mut draw = rng.gen::<f64>() * weights.iter().sum::<f64>();
                let mut chosen = paths.len() - 1;
                for (i, w) in weights.iter().enumerate() {
                    if draw < *w {
                        chosen = i;
                        break;
                    }
                    draw -= w;
                }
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
        let w = options.path_weight.clamp(0.0, 1.0) * ramp * confidence;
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
            self.hold_feet(&mut motion, &world, &contacts, ramp, &bounds, options);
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

    /// Per frame and leg, planted where the paths that have the foot planted there
    /// weigh at least half the mean.
    fn mean_contacts(&self, paths: &[(GraphPath, f64)]) -> Vec<Vec<bool>> {
        let frames = paths[0].0.nodes.len();
        (0..frames)
            .map(|k| {
                (0..self.legs.len())
                    .map(|l| {
                        let planted: f64 = paths
                            .iter()
                            .filter(|(p, _)| self.graph.contacts[p.nodes[k]][l])
                            .map(|(_, w)| w)
                            .sum();
                        planted >= 0.5
                    })
                    .collect()
            })
            .collect()
    }

    /// The duration prior of the graph's clips, fitted on first use.
    fn duration_prior(&self) -> &DurationPrior {
        self.duration.get_or_init(|| {
            let graph = &self.graph;
            // Anchors every 50 ms as when learning, fewer where that would pass
            // `PRIOR_ANCHORS` (three fitted numbers need no more).
            let seconds = graph.poses.len() as f64 * graph.frame_time;
            let every = (seconds / PRIOR_ANCHORS as f64).max(0.05);
            let samples: Vec<(f64, f64, f64)> = graph
                .clips
                .iter()
                .flat_map(|c| {
                    let poses = &graph.poses[c.first..c.first + c.frames];
                    duration_samples(poses, graph.frame_time, every, heading_free_distance)
                })
                .collect();
            fit_speed_duration_prior(&samples, graph.frame_time)
        })
    }

    /// The free length, as `hermite` chooses it: for every whole number of graph steps
    /// from half to twice the duration the corpus's prior expects for A and B's pose
    /// distance, the prior's cost of that duration plus `duration_cost_weight` times the
    /// best path's cost, plus `duration_turn_weight` times how far the context's spin
    /// carried on for that long misses B's heading; the least wins (in frames strictly
    /// between A and B at `frame_time`).
    fn choose_frames(
        &self,
        starts: &[(usize, f64)],
        end_costs: &[f64],
        frame_time: f64,
        ends: FreeLengthEnds,
        options: &GraphTweenOptions,
    ) -> usize {
        let FreeLengthEnds {
            distance,
            speed,
            heading_chord,
            spin_per_step,
        } = ends;
        let graph_time = self.graph.frame_time;
        let prior = self.duration_prior().at_speed(speed);
        let expected = prior.expected_s(distance);
        let lowest = ((0.5 * expected / graph_time).floor() as usize).max(1);
        // No longer than the longest gap the prior was fitted on.
        let highest = ((2.0 * expected).min(prior.max_s) / graph_time)
            .ceil()
            .max((lowest + 1) as f64) as usize;
        let search = |steps| ExactLengthSearch {
            graph: &self.graph,
            reverse: &self.reverse,
            starts,
            end_costs,
            steps,
            goal_candidates: options.goal_candidates,
            node_limit: options.node_limit,
        };
        // Each length's score without the path's cost, which is never negative: a
        // bound below its score.
        let bounded: Vec<(f64, usize)> = (lowest..=highest)
            .map(|steps| {
                let duration = steps as f64 * graph_time;
                let carried = spin_per_step * steps as f64;
                let turn_miss = ((carried - heading_chord + PI).rem_euclid(TAU) - PI).abs();
                let bound =
                    prior.cost(distance, duration) + options.duration_turn_weight * turn_miss;
                (bound, steps)
            })
            .collect();
        // The heuristic does not depend on the length: one for every length tried.
        let heuristic = search(lowest).heuristic();
        let weight = options.duration_cost_weight.max(0.0);
        let steps = least_scored(bounded, |bound, steps| {
            bound + weight * search(steps).run_with(&heuristic).cost
        });
        ((steps as f64 * graph_time / frame_time).round() as usize)
            .saturating_sub(1)
            .max(1)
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

    /// Marks as planted every frame where a foot joint (ankle or toe) is within the
    /// contact height of the corpus's floor level for it and moves slower than the
    /// contact speed (a backward difference; the first frame's forward).
    fn add_low_slow_feet(
        &self,
        positions: &[Vec<DVec3>],
        thresholds: ContactThresholds,
        contacts: &mut [Vec<bool>],
    ) {
        let frames = positions.len();
        if frames < 2 {
            return;
        }
        let height = thresholds.height * self.graph.body_height;
        let speed = thresholds.speed * self.graph.body_height * self.graph.frame_time;
        for (l, (leg, &(ankle_floor, toe_floor))) in self.legs.iter().zip(&self.floors).enumerate()
        {
            let joints = std::iter::once((leg.ankle, ankle_floor))
                .chain(leg.toe.zip(toe_floor))
                .collect::<Vec<_>>();
            for t in 0..frames {
                let (p, q) = if t == 0 { (0, 1) } else { (t - 1, t) };
                let planted = joints.iter().any(|&(j, floor)| {
                    positions[t][j].y - floor < height
                        && (positions[q][j] - positions[p][j]).with_y(0.0).length() < speed
                });
                if planted {
                    contacts[t][l] = true;
                }
            }
        }
    }

    /// Holds each planted foot still through each of its contacts (two-bone IK),
    /// blended in and out ([`contact_blend`]), the hold scaled by `weight`; the first
    /// and last frames (A and B) are left as they are. A contact on the toe (the ankle
    /// above its floor level through most of it, [`GraphTweenOptions::toe_pivot`])
    /// holds the toe and keeps the foot's own orientation; any other holds the ankle
    /// and the foot's orientation at the contact. `world` is `motion`'s forward
    /// kinematics.
    fn hold_feet(
        &self,
        motion: &mut [Pose],
        world: &[Vec<GlobalTransform>],
        contacts: &[Vec<bool>],
        weight: f64,
        bounds: &JointBounds,
        options: &GraphTweenOptions,
    ) {
        let m = motion.len() - 1;
        if m < 2 {
            return;
        }
        let skeleton = &self.graph.skeleton;
        let ramp = self.contact_blend_frames(options);
        let contact_height = self.graph.options.contact_height * self.graph.body_height;
        let reach = options.hold_reach * self.graph.body_height;
        for (l, leg) in self.legs.iter().enumerate() {
            let mut holds: Vec<Option<FootHold>> = vec![None; m + 1];
            let mut k = 0;
            while k <= m {
                if !contacts[k][l] {
                    k += 1;
                    continue;
                }
                let s = k;
                while k < m && contacts[k + 1][l] {
                    k += 1;
                }
                let e = k;
                k += 1;
                let on_toe = options.toe_pivot
                    && leg.toe.is_some()
                    && 2 * (s..=e)
                        .filter(|&f| {
                            world[f][leg.ankle].position.y - self.floors[l].0 >= contact_height
                        })
                        .count()
                        > e - s + 1;
                let held = match leg.toe {
                    Some(toe) if on_toe => toe,
                    _ => leg.ankle,
                };
                let at = |frame: usize| {
                    (
                        world[frame][held].position,
                        world[frame][leg.ankle].rotation,
                    )
                };
                if s == 0 && e == m {
                    let (pa, _) = at(0);
                    let (pb, _) = at(m);
                    if (pa - pb).with_y(0.0).length() > 0.02 * self.graph.body_height {
                        continue; // A and B plant it in different places: nothing to hold.
                    }
                }
                let near = |anchor: DVec3, f: usize| at(f).0.distance(anchor) <= reach;
                // Each span held, with its anchor: a contact that reaches A (or B) is
                // held at A's (B's) placement over the frames the motion keeps the foot
                // within reach of it; one in between at the mean placement over the
                // longest run of frames within reach of the mean.
                // A span is (first, last, anchor at first, anchor at last); a contact
                // that A and B share is held from A's placement at A to B's at B.
                type Anchor = (DVec3, DQuat);
                let mut spans: Vec<(usize, usize, Anchor, Anchor)> = Vec::new();
                if s == 0 {
                    let anchor = at(0);
                    let last = (s..=e)
                        .take_while(|&f| near(anchor.0, f))
                        .last()
                        .unwrap_or(s);
                    spans.push((s, last, anchor, anchor));
                }
                if e == m {
                    let anchor = at(m);
                    let first = (s..=e)
                        .rev()
                        .take_while(|&f| near(anchor.0, f))
                        .last()
                        .unwrap_or(e);
                    match spans.first_mut() {
                        Some(front) if first <= front.1 + 1 => {
                            front.1 = e;
                            if options.hold_moves_to_b {
                                front.3 = anchor;
                            }
                        }
                        _ => spans.push((first, e, anchor, anchor)),
                    }
                }
                if s > 0 && e < m {
                    let mean = (s..=e).map(|f| at(f).0).sum::<DVec3>() / (e - s + 1) as f64;
                    let mut best: Option<(usize, usize)> = None;
                    let mut f = s;
                    while f <= e {
                        if !near(mean, f) {
                            f += 1;
                            continue;
                        }
                        let first = f;
                        while f < e && near(mean, f + 1) {
                            f += 1;
                        }
                        if best.is_none_or(|(a, b)| f - first > b - a) {
                            best = Some((first, f));
                        }
                        f += 1;
                    }
                    if let Some((first, last)) = best {
                        let mean = (first..=last).map(|f| at(f).0).sum::<DVec3>()
                            / (last - first + 1) as f64;
                        let anchor = (mean, at((first + last) / 2).1);
                        spans.push((first, last, anchor, anchor));
                    }
                }
                for (first, last, from, to) in spans {
                    for (frame, weight) in
                        contact_blend(first, last, m, ramp, options.hold_fade_at_ends)
                    {
                        // Eased from the first anchor to the last over the span.
                        let u = if last > first {
                            (frame.clamp(first, last) - first) as f64 / (last - first) as f64
                        } else {
                            0.0
                        };
                        let ease = u * u * (3.0 - 2.0 * u);
                        let hold = &mut holds[frame];
                        if hold.is_none_or(|h| h.weight < weight) {
                            *hold = Some(FootHold {
                                weight,
                                joint: held,
                                position: from.0.lerp(to.0, ease),
                                rotation: (!on_toe).then(|| slerp(from.1, to.1, ease)),
                            });
                        }
                    }
                }
            }
            for (frame, hold) in holds.into_iter().enumerate() {
                if let Some(FootHold {
                    weight: w,
                    joint: held,
                    position,
                    rotation,
                }) = hold
                {
                    // Blended in the leg's joints: the IK takes the foot `weight` (the
                    // short-transition ramp) of the way to the anchor, and the leg
                    // turns the contact's blend weight of the way to that.
                    let in_joints = options.blend_hold_in_joints;
                    let (reach, w) = if in_joints {
                        (weight, w)
                    } else {
                        (w * weight, w * weight)
                    };
                    let current_rotation = world[frame][leg.ankle].rotation;
                    let foot = match rotation {
                        Some(r) => blend_toward(current_rotation, r, reach),
                        None => current_rotation,
                    };
                    // The ankle's target puts the held joint (the ankle, or the toe of
                    // the foot as turned to `foot`) `reach` of the way to the anchor.
                    let held_now = world[frame][held].position;
                    let held_from_ankle = held_now - world[frame][leg.ankle].position;
                    let target = held_now.lerp(position, reach)
                        - (foot * current_rotation.inverse()) * held_from_ankle;
                    let joints = [leg.hip, leg.knee, leg.ankle];
                    let before = joints.map(|j| motion[frame].rotations[j]);
                    if options.ik_within_range {
                        let limit = |j: usize, q: DQuat| clamp_joint(j, q, bounds[frame][j]);
                        solve_leg_within(
                            skeleton,
                            &mut motion[frame],
                            *leg,
                            target,
                            Some(foot),
                            limit,
                        );
                    } else {
                        solve_leg(skeleton, &mut motion[frame], *leg, target, Some(foot));
                    }
                    if in_joints {
                        for (j, before) in joints.into_iter().zip(before) {
                            let held = motion[frame].rotations[j];
                            motion[frame].rotations[j] = slerp(before, align_to(held, before), w);
                        }
                    }
                }
            }
        }
    }

    /// The contact blend in graph frames (at least one).
    fn contact_blend_frames(&self, options: &GraphTweenOptions) -> usize {
        ((options.contact_blend_s / self.graph.frame_time).round() as usize).max(1)
    }

    /// Lifts each foot, on the frames between A and B, to the corpus's median
    /// clearance for the speed at which it travels there ([`SwingClearance`]) where it
    /// is lower, by the leg's IK (the foot keeps its orientation). A foot at the
    /// contact speed is planted and one at twice it swings, the lift in proportion
    /// between; the lift is eased in and out over the contact blend at A and B and
    /// smoothed over five frames. It is not scaled by the short-transition ramp, as the
    /// path and the holds are: a foot travelling fast along the floor slides whatever
    /// the transition's length (cross-validation on the training takes: less skating at
    /// 5 and 10 frames, `docs/algorithms.md`, session 17). The ease stays as long as the
    /// blend in a short transition, so its middle is lifted only part of the way: fitted
    /// into the transition, the lift made the knee step into B in walks.
    fn lift_swinging_feet(
        &self,
        motion: &mut [Pose],
        bounds: &JointBounds,
        options: &GraphTweenOptions,
    ) {
        let m = motion.len() - 1;
        if m < 2 {
            return;
        }
        let skeleton = &self.graph.skeleton;
        let ramp = self.contact_blend_frames(options);
        let world: Vec<_> = motion
            .iter()
            .map(|p| forward_kinematics(skeleton, p))
            .collect();
        let dt = self.graph.frame_time;
        for (l, leg) in self.legs.iter().enumerate() {
            let feet: Vec<[DVec3; 2]> = world.iter().map(|w| foot_points(leg, w)).collect();
            let lifts: Vec<f64> = (0..=m)
                .map(|f| {
                    if f == 0 || f == m {
                        return 0.0;
                    }
                    let clearance = SwingClearance::height(&feet[f], &self.floors[l]);
                    let speed = SwingClearance::travel(&feet[f - 1], &feet[f + 1])
                        / (2.0 * dt * self.graph.body_height);
                    // Planted up to the contact speed, swinging from twice it.
                    let contact_speed = self.graph.options.contact_speed;
                    let swinging = ((speed - contact_speed) / contact_speed).clamp(0.0, 1.0);
                    if swinging == 0.0 {
                        return 0.0;
                    }
                    let wanted =
                        swinging * self.clearance.median_at(speed) * self.graph.body_height;
                    let ease = ((f.min(m - f)) as f64 / (ramp + 1) as f64).min(1.0);
                    let ease = 0.5 * (1.0 - (std::f64::consts::PI * ease).cos());
                    (wanted - clearance).max(0.0) * ease
                })
                .collect();
            for f in 1..m {
                let near = |d: usize| lifts[f.saturating_sub(d)] + lifts[(f + d).min(m)];
                let lift = (3.0 * lifts[f] + 2.0 * near(1) + near(2)) / 9.0;
                if lift <= 0.0 {
                    continue;
                }
                let target = world[f][leg.ankle].position + DVec3::Y * lift;
                let rotation = Some(world[f][leg.ankle].rotation);
                if options.ik_within_range {
                    let limit = |j: usize, q: DQuat| clamp_joint(j, q, bounds[f][j]);
                    solve_leg_within(skeleton, &mut motion[f], *leg, target, rotation, limit);
                } else {
                    solve_leg(skeleton, &mut motion[f], *leg, target, rotation);
                }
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

/// How high the corpus carries a foot for how fast it travels: over the corpus's
/// natural successors, per bin of the foot's horizontal speed (in body heights a
/// second; the slower of its ankle and its toe, [`SwingClearance::travel`]), the median
/// clearance of the foot above the floor (the lower of its
/// ankle's and its toe's heights above their floor levels, in body heights), both legs
/// pooled, made non-decreasing with the speed.
#[derive(Debug, Clone)]
struct SwingClearance {
    /// The median clearance of speed bin `k`, speeds `k * SPEED_BIN` to `(k + 1) *
    /// SPEED_BIN`; the last bin also holds every faster frame.
    medians: Vec<f64>,
}

/// Width of a speed bin, body heights a second.
const SPEED_BIN: f64 = 0.25;

/// Speed bins (up to 4 body heights a second).
const SPEED_BINS: usize = 16;

/// Bins with fewer corpus frames than this take the slower bin's median.
const MIN_BIN_FRAMES: usize = 20;

impl SwingClearance {
    /// From the corpus's foot points ([`corpus_feet`]) and floor levels.
    fn learn(
        graph: &MotionGraph,
        feet: &[Vec<[DVec3; 2]>],
        floors: &[(f64, Option<f64>)],
    ) -> SwingClearance {
        let mut bins: Vec<Vec<f64>> = vec![Vec::new(); SPEED_BINS];
        for clip in &graph.clips {
            for pair in feet[clip.first..clip.first + clip.frames].windows(2) {
                for ((before, after), floor) in pair[0].iter().zip(&pair[1]).zip(floors) {
                    let height = SwingClearance::height(after, floor);
                    let speed = SwingClearance::travel(before, after)
                        / (graph.frame_time * graph.body_height);
                    let bin = ((speed / SPEED_BIN) as usize).min(SPEED_BINS - 1);
                    bins[bin].push(height / graph.body_height);
                }
            }
        }
        let mut medians = Vec::with_capacity(SPEED_BINS);
        let mut previous = 0.0f64;
        for mut heights in bins {
            let median = if heights.len() >= MIN_BIN_FRAMES {
                let index = heights.len() / 2;
                let (_, v, _) = heights.select_nth_unstable_by(index, f64::total_cmp);
                *v
            } else {
                previous
            };
            previous = previous.max(median);
            medians.push(previous);
        }
        SwingClearance { medians }
    }

    /// A foot's clearance above the floor in the skeleton's units: the lower of its
    /// ankle's and its toe's heights above their floor levels (the ankle's alone where
    /// the leg has no toe).
    fn height(points: &[DVec3; 2], &(ankle_floor, toe_floor): &(f64, Option<f64>)) -> f64 {
        let ankle = points[0].y - ankle_floor;
        toe_floor.map_or(ankle, |floor| ankle.min(points[1].y - floor))
    }

    /// How far a foot travels horizontally between two placements: the lesser of its
    /// ankle's and its toe's travel, so that a foot turning on its toe (or its heel)
    /// stays planted.
    fn travel(before: &[DVec3; 2], after: &[DVec3; 2]) -> f64 {
        (0..2)
            .map(|i| (after[i] - before[i]).with_y(0.0).length())
            .fold(f64::INFINITY, f64::min)
    }

    /// The median clearance at `speed` body heights a second, in body heights
    /// (linear between the bins' centres).
    fn median_at(&self, speed: f64) -> f64 {
        if self.medians.is_empty() {
            return 0.0;
        }
        let x = (speed / SPEED_BIN - 0.5).max(0.0);
        let k = (x as usize).min(self.medians.len() - 1);
        let next = (k + 1).min(self.medians.len() - 1);
        let t = (x - k as f64).clamp(0.0, 1.0);
        self.medians[k] * (1.0 - t) + self.medians[next] * t
    }
}

/// A foot's ankle and toe positions (the ankle twice where the leg has no toe).
fn foot_points(leg: &Leg, world: &[GlobalTransform]) -> [DVec3; 2] {
    let ankle = world[leg.ankle].position;
    [ankle, leg.toe.map_or(ankle, |toe| world[toe].position)]
}

/// Per corpus frame and leg, the foot's points ([`foot_points`]): the one forward
/// kinematics pass over the corpus that its floor levels and its swing clearance share.
fn corpus_feet(graph: &MotionGraph, legs: &[Leg]) -> Vec<Vec<[DVec3; 2]>> {
    graph
        .poses
        .iter()
        .map(|pose| {
            let world = forward_kinematics(&graph.skeleton, pose);
            legs.iter().map(|leg| foot_points(leg, &world)).collect()
        })
        .collect()
}

/// Per leg, the 5th percentile of its ankle's and its toe's height over the corpus.
fn corpus_floors(feet: &[Vec<[DVec3; 2]>], legs: &[Leg]) -> Vec<(f64, Option<f64>)> {
    let mut heights: Vec<(Vec<f64>, Vec<f64>)> = vec![(Vec::new(), Vec::new()); legs.len()];
    for frame in feet {
        for ((leg, points), (ankle, toe)) in legs.iter().zip(frame).zip(heights.iter_mut()) {
            ankle.push(points[0].y);
            if leg.toe.is_some() {
                toe.push(points[1].y);
            }
        }
    }
    let fifth = |mut values: Vec<f64>| -> Option<f64> {
        if values.is_empty() {
            return None;
        }
        let index = ((values.len() - 1) as f64 * 0.05).round() as usize;
        let (_, v, _) = values.select_nth_unstable_by(index, f64::total_cmp);
        Some(*v)
    };
    heights
        .into_iter()
        .map(|(ankle, toe)| (fifth(ankle).unwrap_or(0.0), fifth(toe)))
        .collect()
}

/// The rotation of log map `v` the other way round its axis: a full turn less (zero
/// for zero).
fn the_long_way(v: DVec3) -> DVec3 {
    let angle = v.length();
    if angle < 1e-9 {
        return v;
    }
    v * (1.0 - TAU / angle)
}

/// The mean joint angle between two poses' rotations, the root's heading about the
/// vertical left out (the free length's turn term reads it): [`pose_distance`] as
/// the graph's features see a pose.
fn heading_free_distance(a: &[DQuat], b: &[DQuat]) -> f64 {
    if a.is_empty() {
        return 0.0;
    }
    let tilt = |q: DQuat| split_heading(q).1;
    let root = angle_between(tilt(a[0]), tilt(b[0]));
    let others = a.len() - 1;
    (root + pose_distance(&a[1..], &b[1..]) * others as f64) / a.len() as f64
}

/// What the free length reads of A and B ([`GraphTweener::choose_frames`]).
struct FreeLengthEnds {
    /// A and B's [`heading_free_distance`] (the duration prior's distance).
    distance: f64,
    /// The same distance a second from the frame before A to A (its speed).
    speed: f64,
    /// The root's shortest turn about the vertical from A to B (radians).
    heading_chord: f64,
    /// The context's spin about the vertical into A, per graph step (radians).
    spin_per_step: f64,
}

impl FreeLengthEnds {
    /// From the context (its last frame A) and B, at `frame_time`: the speed over the
    /// graph's frame time before A (as the prior was fitted; at a high frame rate one
    /// frame's change is mostly capture noise), the spin per step of `graph_time`.
    fn of(context: &[Pose], b: &Pose, frame_time: f64, graph_time: f64) -> FreeLengthEnds {
        let a = context.last().unwrap_or(b);
        let before = |k: usize| &context[context.len().saturating_sub(1 + k)];
        let back = ((graph_time / frame_time).round() as usize)
            .clamp(1, context.len().saturating_sub(1).max(1));
        let (chord, spin) = vertical_chord_and_spin(before(1), a, b);
        let earlier = before(back);
        let elapsed = context.len().saturating_sub(1).min(back) as f64 * frame_time;
        FreeLengthEnds {
            distance: heading_free_distance(&a.rotations, &b.rotations),
            speed: if elapsed > 0.0 {
                heading_free_distance(&earlier.rotations, &a.rotations) / elapsed
            } else {
                0.0
            },
            heading_chord: chord,
            spin_per_step: spin * graph_time / frame_time,
        }
    }
}

/// Of `candidates` (each a length and a bound its score never falls below), the length
/// of least `score(bound, length)`, the shortest of equal ones: scored from the lowest
/// bound up, and the rest skipped once the bound passes the best score so far (the
/// free length's search, which skips most of the A* runs of far-off lengths). 0 when
/// there are none.
fn least_scored(
    mut candidates: Vec<(f64, usize)>,
    mut score: impl FnMut(f64, usize) -> f64,
) -> usize {
    candidates.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    let mut best = (f64::INFINITY, candidates.first().map_or(0, |c| c.1));
    for (bound, steps) in candidates {
        if bound > best.0 {
            break;
        }
        let scored = score(bound, steps);
        if scored < best.0 || (scored == best.0 && steps < best.1) {
            best = (scored, steps);
        }
    }
    best.1
}

/// The root's shortest turn about the vertical from A to B, and the context's spin about
/// it from the frame before A into A (radians a frame): what the turn rules read.
fn vertical_chord_and_spin(prev: &Pose, a: &Pose, b: &Pose) -> (f64, f64) {
    let qa = a.rotations[0];
    let chord = qa * log_map(qa.inverse() * align_to(b.rotations[0], qa));
    let spin = qa * context_rate(0, prev.rotations[0], qa);
    (chord.y, spin.y)
}

/// The root turned `angle` radians more about the vertical.
fn turn_root(pose: &mut Pose, angle: f64) {
    pose.rotations[0] = (DQuat::from_rotation_y(angle) * pose.rotations[0]).normalize();
}

/// How far (radians) the root turns about the vertical over `motion`, frame by frame,
/// whole turns included.
fn accumulated_turn(motion: &[Pose]) -> f64 {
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
fn agreement(path: DQuat, cubic: DQuat) -> f64 {
    let apart = angle_between(path, cubic);
    (2.0 * (1.0 - apart / PI)).clamp(0.0, 1.0)
}

/// `w` of the way from `from` towards `to` (either sign), faded by their [`agreement`]:
/// the path's pull on the cubic's joint, and a foot hold's on the motion's foot.
fn blend_toward(from: DQuat, to: DQuat, w: f64) -> DQuat {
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
fn whole_turns(chord: f64, turn: f64, momentum: f64) -> f64 {
    let nearest = |v: f64| ((v - chord) / TAU).round();
    let (by_path, by_context) = (nearest(turn), nearest(momentum));
    if by_path * by_context > 0.0 {
        by_path.signum() * by_path.abs().min(by_context.abs())
    } else {
        0.0
    }
}

/// The weights of a foot hold for a contact over frames `s..=e` of a tween of frames
/// `0..=m`: 1 through the contact, a raised cosine over `ramp` frames either side, on
/// frames 1..m only (A and B are kept). A blend that A or B would cut short is fitted
/// into the frames left, so that it reaches 0 at A or B rather than snapping there
/// (the harness's end jumps were mostly such a held ankle's last step into B); with
/// `fade_at_ends` the weight is also kept under a raised cosine over `ramp` frames
/// from A (into B) where the contact starts after A (ends before B), so that one
/// ending on the frame before B is not held in full there.
fn contact_blend(
    s: usize,
    e: usize,
    m: usize,
    ramp: usize,
    fade_at_ends: bool,
) -> Vec<(usize, f64)> {
    let ramp_in = if s > 0 { ramp.min(s - 1) } else { ramp };
    let ramp_out = if e < m { ramp.min(m - e - 1) } else { ramp };
    let first = s.saturating_sub(ramp_in).max(1);
    let last = (e + ramp_out).min(m - 1);
    let rise = |gap: usize, ramp: usize| {
        0.5 * (1.0 - (std::f64::consts::PI * gap as f64 / (ramp + 1) as f64).cos())
    };
    (first..=last)
        .map(|frame| {
            let (gap, ramp_here) = if frame < s {
                (s - frame, ramp_in)
            } else {
                (frame.saturating_sub(e), ramp_out)
            };
            let mut w = if gap == 0 {
                1.0
            } else {
                1.0 - rise(gap, ramp_here)
            };
            if fade_at_ends {
                // A contact that A (or B) does not share fades in from A (out into B)
                // over the whole ramp, however near A (B) it begins (ends).
                if s > 0 && frame <= ramp {
                    w = w.min(rise(frame, ramp));
                }
                if e < m && m - frame <= ramp {
                    w = w.min(rise(m - frame, ramp));
                }
            }
            (frame, w)
        })
        .collect()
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

/// Each path's weight against the best of `paths`: `exp(-(cost - least cost) /
/// temperature)`, costs in the corpus's successor units (1 for the best path). Sampling
/// draws by these at temperature 1; the mean averages by them, normalised.
fn cost_weights(paths: &[GraphPath], temperature: f64) -> Vec<f64> {
    let best = paths.iter().map(|p| p.cost).fold(f64::INFINITY, f64::min);
    paths
        .iter()
        .map(|p| (-(p.cost - best) / temperature).exp())
        .collect()
}

/// The weighted mean of `motions` (each as long as `base`, weights summing to 1) per
/// frame: each joint's rotation the mean of the motions' offsets from `base` in the
/// log map (`base * exp(sum w_i log(base^-1 q_i))`, each `q_i` on `base`'s hemisphere),
/// the root's position the weighted mean of positions, the translations the first
/// motion's. Around the cubic the offsets are small, so the log map's mean is close
/// to the quaternions' Karcher mean and keeps what the motions agree on.
pub fn mean_around(base: &[Pose], motions: &[Vec<Pose>], weights: &[f64]) -> Vec<Pose> {
    base.iter()
        .enumerate()
        .map(|(k, reference)| {
            let mut pose = motions[0][k].clone();
            pose.root_position = motions
                .iter()
                .zip(weights)
                .map(|(m, w)| m[k].root_position * *w)
                .sum();
            for (j, qb) in reference.rotations.iter().enumerate() {
                let offset: DVec3 = motions
                    .iter()
                    .zip(weights)
                    .map(|(m, w)| log_map(qb.inverse() * align_to(m[k].rotations[j], *qb)) * *w)
                    .sum();
                pose.rotations[j] = (*qb * exp_map(offset)).normalize();
            }
            pose
        })
        .collect()
}

/// `count` poses sampled evenly from `motion` (first and last kept), slerped between
/// neighbouring frames.
fn resample(motion: &[Pose], count: usize) -> Vec<Pose> {
    let m = motion.len() - 1;
    if count == motion.len() {
        return motion.to_vec();
    }
    (0..count)
        .map(|i| {
            let x = if count > 1 {
                i as f64 * m as f64 / (count - 1) as f64
            } else {
                0.0
            };
            let k = (x.floor() as usize).min(m.saturating_sub(1));
            let s = if m == 0 {
                0.0
            } else {
                (x - k as f64).clamp(0.0, 1.0)
            };
            let (p, q) = (&motion[k], &motion[(k + 1).min(m)]);
            Pose {
                root_position: p.root_position.lerp(q.root_position, s),
                rotations: p
                    .rotations
                    .iter()
                    .zip(&q.rotations)
                    .map(|(x, y)| slerp(*x, *y, s))
                    .collect(),
                translations: p
                    .translations
                    .iter()
                    .zip(&q.translations)
                    .map(|(x, y)| x.lerp(*y, s))
                    .collect(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::GraphOptions;
    use choreo_motion::synthetic::{skeleton, walking_clip};

    #[test]
    fn the_bounded_free_length_chooses_as_scoring_every_length_does_with_fewer_scores() {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        let (mut scored, mut candidates_seen) = (0usize, 0usize);
        for _ in 0..500 {
            let count = rng.gen_range(1..40);
            // Quarter units, so that equal scores and equal bounds happen.
            let quarter = |rng: &mut ChaCha8Rng, most: u32| rng.gen_range(0..=most) as f64 / 4.0;
            let candidates: Vec<(f64, usize)> =
                (0..count).map(|k| (quarter(&mut rng, 20), 5 + k)).collect();
            let extra: Vec<f64> = (0..count).map(|_| quarter(&mut rng, 8)).collect();
            let total = |bound: f64, steps: usize| bound + extra[steps - 5];
            let every = candidates
                .iter()
                .map(|&(bound, steps)| (total(bound, steps), steps))
                .min_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)))
                .unwrap()
                .1;
            let chosen = least_scored(candidates, |bound, steps| {
                scored += 1;
                total(bound, steps)
            });
            assert_eq!(chosen, every);
            candidates_seen += count;
        }
        assert!(
            scored * 2 < candidates_seen,
            "{scored} of {candidates_seen} scored"
        );
        assert_eq!(least_scored(Vec::new(), |_, _| 0.0), 0);
    }

    /// A leg raised onto its toe (the root 10 cm up, the ankle above its floor) that
    /// slides 1 cm a frame and turns the foot 0.05 rad a frame about the vertical, held
    /// by a contact over frames 5..=15 of 21: the held joint's positions and the foot's
    /// global rotations over the contact's full-weight frames.
    fn held_on_toe(toe_pivot: bool) -> (Vec<DVec3>, Vec<DVec3>, Vec<DQuat>) {
        let (tweener, _) = synthetic_tweener();
        let skeleton = skeleton();
        let joint = |name: &str| skeleton.index_of(name).unwrap();
        let (hip, knee, ankle, toe) = (
            joint("l_hip"),
            joint("l_knee"),
            joint("l_ankle"),
            joint("l_toe"),
        );
        let mut motion: Vec<Pose> = (0..21)
            .map(|f| {
                let mut pose = Pose::rest(&skeleton);
                pose.root_position += DVec3::new(f as f64, 10.0, 0.0);
                // The knee bent, so that the leg can reach the held toe.
                pose.rotations[hip] = DQuat::from_rotation_x(-0.3);
                pose.rotations[knee] = DQuat::from_rotation_x(0.6);
                pose.rotations[ankle] = DQuat::from_rotation_y(0.05 * f as f64);
                pose
            })
            .collect();
        let floor = tweener.floors[0].0;
        let contact_height = tweener.graph.options.contact_height * tweener.graph.body_height;
        for pose in &motion {
            let ankle_height = forward_kinematics(&skeleton, pose)[ankle].position.y;
            assert!(
                ankle_height - floor > contact_height,
                "the ankle is off the floor"
            );
        }
        let contacts: Vec<Vec<bool>> = (0..21)
            .map(|f| vec![(5..=15).contains(&f), false])
            .collect();
        let options = GraphTweenOptions {
            toe_pivot,
            hold_reach: f64::INFINITY,
            ..tweener.options.clone()
        };
        let world: Vec<_> = motion
            .iter()
            .map(|p| forward_kinematics(&skeleton, p))
            .collect();
        tweener.hold_feet(&mut motion, &world, &contacts, 1.0, &Vec::new(), &options);
        let world: Vec<_> = motion[8..=12]
            .iter()
            .map(|p| forward_kinematics(&skeleton, p))
            .collect();
        (
            world.iter().map(|w| w[toe].position).collect(),
            world.iter().map(|w| w[ankle].position).collect(),
            world.iter().map(|w| w[ankle].rotation).collect(),
        )
    }

    #[test]
    fn a_contact_on_the_toe_holds_the_toe_and_lets_the_foot_turn() {
        let (toes, _, feet) = held_on_toe(true);
        for t in &toes[1..] {
            assert!(
                t.distance(toes[0]) < 1e-6,
                "the toe stays put: {t} vs {}",
                toes[0]
            );
        }
        // The foot turns about the planted toe as the motion turns it: 0.05 rad a frame.
        for pair in feet.windows(2) {
            assert!((angle_between(pair[0], pair[1]) - 0.05).abs() < 1e-6);
        }
        // Without the pivot the ankle and the foot's orientation are held instead, so
        // the foot does not turn with the motion.
        let (toes, ankles, feet) = held_on_toe(false);
        for (a, f) in ankles.iter().zip(&feet).skip(1) {
            assert!(a.distance(ankles[0]) < 1e-6);
            assert!(angle_between(*f, feet[0]) < 1e-6);
        }
        assert!(
            toes[4].distance(toes[0]) < 1e-6,
            "frozen foot: the toe does not move either"
        );
    }

    /// A tweener on the synthetic walk, its IK free of the joint ranges, and the walk's
    /// first pose.
    fn synthetic_tweener() -> (GraphTweener, Pose) {
        let clip = walking_clip(120, 0.0);
        let graph = MotionGraph::learn(
            &[clip.clone(), walking_clip(120, 1.5)],
            &GraphOptions::default(),
        )
        .unwrap();
        let tweener = GraphTweener::new(
            graph,
            GraphTweenOptions {
                ik_within_range: false,
                ..GraphTweenOptions::default()
            },
        );
        (tweener, clip.poses[0].clone())
    }

    /// The pose with its root moved so that leg `l`'s foot rests on the corpus floor.
    fn foot_on_the_floor(tweener: &GraphTweener, pose: &Pose, l: usize) -> Pose {
        let world = forward_kinematics(&tweener.graph.skeleton, pose);
        let points = foot_points(&tweener.legs[l], &world);
        let clearance = SwingClearance::height(&points, &tweener.floors[l]);
        let mut pose = pose.clone();
        pose.root_position.y -= clearance;
        pose
    }

    #[test]
    fn a_foot_sliding_fast_along_the_floor_is_lifted_to_the_corpus_clearance() {
        let (tweener, pose) = synthetic_tweener();
        let (skeleton, bh) = (&tweener.graph.skeleton, tweener.graph.body_height);
        let pose = foot_on_the_floor(&tweener, &pose, 0);
        // The whole body slides at `speed` body heights a second over `frames` frames.
        let slide_over = |speed: f64, frames: usize| -> Vec<Pose> {
            let step = speed * bh * tweener.graph.frame_time;
            (0..frames)
                .map(|f| {
                    let mut p = pose.clone();
                    p.root_position.x += step * f as f64;
                    p
                })
                .collect()
        };
        let slide = |speed: f64| slide_over(speed, 21);
        let clearance = |p: &Pose| {
            let world = forward_kinematics(skeleton, p);
            let points = foot_points(&tweener.legs[0], &world);
            SwingClearance::height(&points, &tweener.floors[0])
        };
        let fast = 2.0;
        let wanted = tweener.clearance.median_at(fast) * bh;
        assert!(wanted > 0.02 * bh, "the corpus lifts a fast foot: {wanted}");
        let mut motion = slide(fast);
        tweener.lift_swinging_feet(&mut motion, &Vec::new(), &tweener.options);
        for (f, p) in motion.iter().enumerate().take(15).skip(6) {
            let c = clearance(p);
            assert!((c - wanted).abs() < 0.01 * bh, "frame {f}: {c} vs {wanted}");
        }
        for f in [0, 20] {
            assert_eq!(motion[f], slide(fast)[f], "A and B are kept");
        }
        // A foot slower than the contact speed is planted, not swinging: left alone.
        let slow = 0.5 * tweener.graph.options.contact_speed;
        let mut motion = slide(slow);
        tweener.lift_swinging_feet(&mut motion, &Vec::new(), &tweener.options);
        assert_eq!(motion, slide(slow));
        // A 5-frame transition (7 frames with A and B) lifts its middle frame 0.29 of
        // the way (the 0.15 s ease in and out leaves half of it at the middle, the
        // smoothing takes in the lower frames beside it); no ramp scales it (0.4 of
        // that at 5 frames when the ramp did).
        let mut motion = slide_over(fast, 7);
        tweener.lift_swinging_feet(&mut motion, &Vec::new(), &tweener.options);
        let middle = clearance(&motion[3]) - clearance(&slide_over(fast, 7)[3]);
        assert!(
            (middle / wanted - 0.293).abs() < 0.02,
            "{middle} of {wanted}"
        );
        assert_eq!(motion[0], slide_over(fast, 7)[0], "A is kept");
        assert_eq!(motion[6], slide_over(fast, 7)[6], "B is kept");
    }

    /// 21 frames of `pose` with the root carried `x(frame)` along x.
    fn carried(pose: &Pose, x: impl Fn(usize) -> f64) -> Vec<Pose> {
        (0..21)
            .map(|f| {
                let mut p = pose.clone();
                p.root_position.x += x(f);
                p
            })
            .collect()
    }

    /// `motion` with the feet held over `contacts` (the ramp's weight 1, no ranges).
    fn held_feet(
        tweener: &GraphTweener,
        motion: &[Pose],
        contacts: &[Vec<bool>],
        options: &GraphTweenOptions,
    ) -> Vec<Pose> {
        let skeleton = &tweener.graph.skeleton;
        let mut held = motion.to_vec();
        let world: Vec<_> = held
            .iter()
            .map(|p| forward_kinematics(skeleton, p))
            .collect();
        tweener.hold_feet(&mut held, &world, contacts, 1.0, &Vec::new(), options);
        held
    }

    #[test]
    fn a_contact_is_held_only_where_the_motion_keeps_the_foot_within_reach() {
        let (tweener, pose) = synthetic_tweener();
        let (skeleton, bh) = (&tweener.graph.skeleton, tweener.graph.body_height);
        let ankle = tweener.legs[0].ankle;
        // The body travels 0.03 body heights a frame until frame 10, then stands: a
        // contact over frames 3..=20 (to B) is anchored at B's ankle, 0.21 body heights
        // ahead of frame 3's.
        let travel = 0.03 * bh;
        let motion = carried(&pose, |f| travel * f.min(10) as f64);
        let contacts: Vec<Vec<bool>> = (0..21).map(|f| vec![f >= 3, false]).collect();
        let ankle_x =
            |motion: &[Pose], f: usize| forward_kinematics(skeleton, &motion[f])[ankle].position.x;
        let held = |reach: f64| {
            // (Without the fade from A, which would slow the hurry this measures.)
            let options = GraphTweenOptions {
                hold_reach: reach,
                hold_fade_at_ends: false,
                ..tweener.options.clone()
            };
            held_feet(&tweener, &motion, &contacts, &options)
        };
        let fastest = |motion: &[Pose]| {
            (1..=20)
                .map(|f| ankle_x(motion, f) - ankle_x(motion, f - 1))
                .fold(0.0, f64::max)
        };
        // Held on every frame, the foot hurries to B's place before the contact starts.
        let anywhere = held(f64::INFINITY);
        assert!(
            fastest(&anywhere) > 4.0 * travel,
            "{}",
            fastest(&anywhere) / travel
        );
        // Within reach 0.1, the hold starts where the motion comes within 0.1 body
        // heights of B's place (frame 7), blended in over the frames before it: frame 1
        // keeps the motion's foot, and the foot catches up at about twice the motion's
        // speed at most.
        let within = held(0.1);
        assert!((ankle_x(&within, 1) - ankle_x(&motion, 1)).abs() < 1e-9);
        assert!(
            fastest(&within) < 2.5 * travel,
            "{}",
            fastest(&within) / travel
        );
    }

    #[test]
    fn a_hold_beyond_the_legs_reach_lets_the_knee_bend_back_over_the_blend() {
        let (tweener, pose) = synthetic_tweener();
        let bh = tweener.graph.body_height;
        let knee = tweener.legs[0].knee;
        // The knee bent, the body carried 0.05 body heights a frame, the foot held at
        // A's placement to frame 8 (held anywhere): the leg is straightened towards an
        // anchor it cannot reach, then blended back to the motion's bent knee.
        let mut bent = pose.clone();
        bent.rotations[knee] = DQuat::from_rotation_x(0.8) * bent.rotations[knee];
        let motion = carried(&bent, |f| 0.05 * bh * f as f64);
        let contacts: Vec<Vec<bool>> = (0..21).map(|f| vec![f <= 8, false]).collect();
        let knee_steps = |in_joints: bool| -> (f64, f64) {
            let options = GraphTweenOptions {
                hold_reach: f64::INFINITY,
                blend_hold_in_joints: in_joints,
                ..tweener.options.clone()
            };
            let held = held_feet(&tweener, &motion, &contacts, &options);
            let angle =
                |f: usize| angle_between(held[f].rotations[knee], motion[f].rotations[knee]);
            let largest = (9..=16)
                .map(|f| angle_between(held[f].rotations[knee], held[f - 1].rotations[knee]))
                .fold(0.0, f64::max);
            (angle(8), largest)
        };
        // Moving the IK's target keeps the knee straight through most of the blend and
        // bends it back in one step; the blend in the joints spreads the bend.
        let (straightened, in_one_step) = knee_steps(false);
        assert!(
            straightened > 0.5,
            "the hold straightens the knee: {straightened}"
        );
        assert!(
            in_one_step > 0.45 * straightened,
            "{in_one_step} of {straightened}"
        );
        let (straightened, largest) = knee_steps(true);
        assert!(
            straightened > 0.5,
            "the hold straightens the knee: {straightened}"
        );
        assert!(largest < 0.3 * straightened, "{largest} of {straightened}");
    }

    #[test]
    fn a_foot_planted_from_a_to_b_moves_to_bs_placement_over_the_tween() {
        let (tweener, pose) = synthetic_tweener();
        let (skeleton, bh) = (&tweener.graph.skeleton, tweener.graph.body_height);
        let ankle = tweener.legs[0].ankle;
        // The dancer stands through the tween, the foot planted at A and at B, and
        // settles by 0.01 body heights (inside the 0.02 at which A's and B's placements
        // count as one).
        let settle = 0.01 * bh;
        let motion = carried(&pose, |f| settle * f as f64 / 20.0);
        let contacts: Vec<Vec<bool>> = (0..21).map(|_| vec![true, false]).collect();
        let held = |moves_to_b: bool| -> Vec<f64> {
            let options = GraphTweenOptions {
                hold_moves_to_b: moves_to_b,
                ..tweener.options.clone()
            };
            held_feet(&tweener, &motion, &contacts, &options)
                .iter()
                .map(|p| forward_kinematics(skeleton, p)[ankle].position.x)
                .collect()
        };
        // Held at A's placement until B, the foot steps the whole settling into B.
        let at_a = held(false);
        assert!(
            (at_a[20] - at_a[19] - settle).abs() < 0.05 * settle,
            "{at_a:?}"
        );
        // Moved to B's: from A's to B's, eased, no step above a tenth of the settling.
        let to_b = held(true);
        let steps: Vec<f64> = to_b.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(
            steps.iter().all(|&d| d > -1e-9 && d < 0.1 * settle),
            "{steps:?}"
        );
        assert!((to_b[20] - to_b[0] - settle).abs() < 1e-6);
    }

    #[test]
    fn a_path_holds_a_joint_through_a_capture_glitch_of_the_corpus() {
        // A walk whose left hip turns half a turn in one frame over frames 40..60 (a
        // capture flip), then back.
        let mut clip = walking_clip(120, 0.0);
        let hip = clip.skeleton.index_of("l_hip").unwrap();
        let flip = DQuat::from_rotation_y(std::f64::consts::PI);
        for pose in &mut clip.poses[40..60] {
            pose.rotations[hip] *= flip;
        }
        let clean = walking_clip(120, 0.0);
        let graph = MotionGraph::learn(&[clip], &GraphOptions::default()).unwrap();
        let tweener = GraphTweener::new(graph, GraphTweenOptions::default());
        let nodes: Vec<usize> = (30..70).collect();
        let played = tweener.play(&nodes, &clean.poses[30], &tweener.options);
        for k in 1..played.len() {
            let step = angle_between(played[k].rotations[hip], played[k - 1].rotations[hip]);
            let real = angle_between(
                clean.poses[30 + k].rotations[hip],
                clean.poses[29 + k].rotations[hip],
            );
            assert!(
                step < real + 1e-9,
                "frame {k}: {step} rad against the walk's {real}"
            );
        }
        // Every other joint plays the corpus as it is.
        let knee = tweener.graph.skeleton.index_of("l_knee").unwrap();
        for (k, pose) in played.iter().enumerate() {
            let corpus = &tweener.graph.poses[nodes[k]];
            assert!(angle_between(pose.rotations[knee], corpus.rotations[knee]) < 1e-9);
        }
    }

    #[test]
    fn a_capture_glitch_just_before_a_is_not_carried_on_as_speed() {
        let (tweener, pose) = synthetic_tweener();
        let knee = tweener.graph.skeleton.index_of("l_knee").unwrap();
        let about_x = |degrees: f64| DQuat::from_rotation_x(degrees.to_radians());
        // The frame before A has the knee half a turn round (a capture flip); B is 20
        // degrees on from A.
        let (mut previous, a, mut b) = (pose.clone(), pose.clone(), pose.clone());
        previous.rotations[knee] = a.rotations[knee] * about_x(170.0);
        b.rotations[knee] = a.rotations[knee] * about_x(20.0);
        let profile = CubicProfile::hermite(30);
        let cubic = velocity_cubic(&previous, &a, &b, 30, 1.0, &profile, 0.0);
        for (k, p) in cubic.iter().enumerate() {
            let from_a = angle_between(p.rotations[knee], a.rotations[knee]).to_degrees();
            assert!(
                from_a < 20.5,
                "frame {k}: {from_a:.1} degrees from A's knee"
            );
        }
        // A real step of 30 degrees is carried on: the knee overshoots B's 20.
        previous.rotations[knee] = a.rotations[knee] * about_x(-30.0);
        let cubic = velocity_cubic(&previous, &a, &b, 30, 1.0, &profile, 0.0);
        let furthest = cubic
            .iter()
            .map(|p| angle_between(p.rotations[knee], a.rotations[knee]).to_degrees())
            .fold(0.0, f64::max);
        assert!(furthest > 25.0, "{furthest}");
    }

    #[test]
    fn a_path_turned_half_a_turn_from_a_and_b_keeps_its_offset_through_the_warp() {
        let (tweener, pose) = synthetic_tweener();
        let skeleton = skeleton();
        let knee = skeleton.index_of("l_knee").unwrap();
        let about_x = |degrees: f64| DQuat::from_rotation_x(degrees.to_radians());
        // A's knee at 0 degrees and B's at -20; every path frame's at 170: 170 degrees
        // from A one way, and from B 190 one way or 170 the other.
        let (mut a, mut b) = (pose.clone(), pose.clone());
        a.rotations[knee] = about_x(0.0);
        b.rotations[knee] = about_x(-20.0);
        let mut frame = pose.clone();
        frame.rotations[knee] = about_x(170.0);
        let path = vec![frame; 7];
        let warped = tweener.warp(path, &a, &a, &b, 1.0, 0.0);
        for (k, p) in warped.iter().enumerate() {
            let from_a = angle_between(p.rotations[knee], a.rotations[knee]).to_degrees();
            assert!(
                from_a < 21.0,
                "frame {k}: {from_a:.1} degrees from A's knee"
            );
        }
        assert!(angle_between(warped[6].rotations[knee], b.rotations[knee]) < 1e-9);
    }

    #[test]
    fn a_path_moving_a_joint_the_other_way_is_warped_the_short_way_round() {
        let (tweener, pose) = synthetic_tweener();
        let elbow = skeleton().index_of("l_elbow").unwrap();
        let about_y = |radians: f64| DQuat::from_rotation_y(radians);
        // A bends the elbow by 0.4 rad and B by 2.2; the path unbends it from 1.9 to
        // 0.2. Its end offset (-2 rad) is nearer its start offset (+1.5) the long way
        // round, which swung the warped elbow the other way through a full turn.
        let (mut a, mut b) = (pose.clone(), pose.clone());
        a.rotations[elbow] = about_y(-0.4);
        b.rotations[elbow] = about_y(-2.2);
        let path: Vec<Pose> = (0..=16)
            .map(|k| {
                let mut frame = pose.clone();
                frame.rotations[elbow] = about_y(-1.9 + 1.7 * k as f64 / 16.0);
                frame
            })
            .collect();
        let warped = tweener.warp(path, &a, &a, &b, 1.0, 0.0);
        for (k, p) in warped.iter().enumerate() {
            let bend = log_map(p.rotations[elbow]).y;
            assert!(
                (-2.6..=0.0).contains(&bend),
                "frame {k}: the elbow at {bend:.2} rad"
            );
        }
    }

    #[test]
    fn a_path_half_a_turn_from_the_cubic_fades_out_of_the_blend() {
        assert_eq!(agreement(DQuat::IDENTITY, DQuat::from_rotation_x(1.5)), 1.0);
        assert_eq!(agreement(DQuat::IDENTITY, DQuat::from_rotation_x(PI)), 0.0);
        // A path joint sweeping through half a turn from the cubic's: blended at a
        // quarter, it never steps by more than the sweep does (the slerp alone snapped
        // 0.8 rad from one side to the other at half a turn).
        let cubic = DQuat::IDENTITY;
        let blended: Vec<DQuat> = (0..=40)
            .map(|k| {
                let path = DQuat::from_rotation_x(2.6 + 1.0 * k as f64 / 40.0);
                blend_toward(cubic, path, 0.25)
            })
            .collect();
        for pair in blended.windows(2) {
            assert!(angle_between(pair[0], pair[1]) < 0.03);
        }
    }

    #[test]
    fn the_root_turns_the_long_way_only_where_the_path_and_the_context_turn_that_way() {
        let degrees = |d: f64| d.to_radians();
        let (chord, spin) = (degrees(100.0), degrees(-250.0));
        assert_eq!(whole_turns(chord, spin, spin), -1.0);
        // The path or the context alone does not make it spin.
        assert_eq!(whole_turns(chord, spin, 0.5), 0.0);
        assert_eq!(whole_turns(chord, 0.5, spin), 0.0);
        assert_eq!(whole_turns(chord, 0.0, 0.0), 0.0);
        // A and B facing the same way, both spinning most of a turn: a full turn.
        assert_eq!(whole_turns(0.0, spin, spin), -1.0);
        // Two spins by the path, one by the context: one.
        assert_eq!(whole_turns(chord, degrees(-620.0), spin), -1.0);
        assert_eq!(whole_turns(chord, degrees(-620.0), degrees(-600.0)), -2.0);
        // The cubic from A to B, 200 degrees of a spin apart (the shortest rotation is
        // 160 degrees back): a turn more, it spins on through the half turn.
        let skeleton = skeleton();
        let mut previous = Pose::rest(&skeleton);
        previous.rotations[0] = DQuat::from_rotation_y((-10f64).to_radians());
        let a = Pose::rest(&skeleton);
        let mut b = Pose::rest(&skeleton);
        b.rotations[0] = DQuat::from_rotation_y(200f64.to_radians());
        let profile = CubicProfile::hermite(20);
        let heading = |poses: &[Pose], k: usize| {
            let q = poses[k].rotations[0];
            q.to_axis_angle().1 * q.to_axis_angle().0.y.signum()
        };
        let turning = velocity_cubic(&previous, &a, &b, 20, 1.0, &profile, TAU);
        let shortest = velocity_cubic(&previous, &a, &b, 20, 1.0, &profile, 0.0);
        assert!(
            heading(&turning, 10) > 60f64.to_radians(),
            "{}",
            heading(&turning, 10)
        );
        assert!(heading(&shortest, 10) < 0.0, "{}", heading(&shortest, 10));
        assert!(angle_between(turning[20].rotations[0], b.rotations[0]) < 1e-9);
        assert!((accumulated_turn(&turning) - 200f64.to_radians()).abs() < 1e-6);
    }

    #[test]
    fn a_whole_turn_is_about_the_vertical_and_leaves_the_tilt_alone() {
        // A stands upright; B is turned 60 degrees and leans 10 to the side. Spun a turn
        // more the long way round, the body leans no further than B (about the chord's
        // own axis, 9 degrees off the vertical, it would cone to twice that).
        let skeleton = skeleton();
        let a = Pose::rest(&skeleton);
        let mut b = a.clone();
        b.rotations[0] =
            DQuat::from_rotation_y(60f64.to_radians()) * DQuat::from_rotation_z(10f64.to_radians());
        let profile = CubicProfile::hermite(30);
        let spun = velocity_cubic(&a, &a, &b, 30, 1.0, &profile, -TAU);
        let tilt = |q: DQuat| (q * DVec3::Y).angle_between(DVec3::Y).to_degrees();
        let largest = spun
            .iter()
            .map(|p| tilt(p.rotations[0]))
            .fold(0.0, f64::max);
        assert!(largest < 10.5, "the body leans {largest:.1} degrees");
        let turned = accumulated_turn(&spun).to_degrees();
        assert!((turned + 300.0).abs() < 3.0, "turned {turned:.1} degrees");
        assert!(angle_between(spun[30].rotations[0], b.rotations[0]) < 1e-9);
    }

    #[test]
    fn a_path_spinning_a_turn_more_than_the_cubic_is_warped_to_the_cubics_turn() {
        let (tweener, pose) = synthetic_tweener();
        // The path spins a full turn on the spot; A and B face the same way.
        let path: Vec<Pose> = (0..=20)
            .map(|k| {
                let mut frame = pose.clone();
                frame.rotations[0] = DQuat::from_rotation_y(TAU * k as f64 / 20.0);
                frame
            })
            .collect();
        let warped = tweener.warp(path.clone(), &pose, &pose, &pose, 1.0, 0.0);
        assert!(accumulated_turn(&warped).abs() < 1e-6);
        // Every step of the blend with the cubic (here A held) is small: the path and
        // the cubic never come to differ by half a turn.
        for pair in warped.windows(2) {
            let step = angle_between(pair[0].rotations[0], pair[1].rotations[0]);
            assert!(step < 0.5, "a step of {:.1} degrees", step.to_degrees());
        }
        // Asked to turn as the path does, the warp keeps its spin.
        let kept = tweener.warp(path, &pose, &pose, &pose, 1.0, TAU);
        assert!((accumulated_turn(&kept) - TAU).abs() < 1e-6);
    }

    #[test]
    fn a_contact_blends_in_and_out_by_a_raised_cosine() {
        let weights = contact_blend(8, 10, 20, 3, false);
        let frames: Vec<usize> = weights.iter().map(|&(f, _)| f).collect();
        assert_eq!(frames, (5..=13).collect::<Vec<_>>());
        for &(frame, w) in &weights {
            let mirrored = weights.iter().find(|&&(f, _)| f == 18 - frame).unwrap().1;
            assert!((w - mirrored).abs() < 1e-12, "symmetric about the contact");
            assert_eq!(w == 1.0, (8..=10).contains(&frame));
        }
        assert!(weights.windows(2).take(3).all(|p| p[0].1 < p[1].1));
    }

    #[test]
    fn a_contact_that_b_does_not_share_fades_out_into_b_over_the_whole_ramp() {
        // Ends on the frame before B (20): without the fade it is held in full there.
        let unfaded = contact_blend(12, 19, 20, 4, false);
        assert_eq!(unfaded.last(), Some(&(19, 1.0)));
        let faded = contact_blend(12, 19, 20, 4, true);
        let at = |weights: &[(usize, f64)], frame: usize| {
            weights.iter().find(|&&(f, _)| f == frame).unwrap().1
        };
        // Full from 12 to 15, then down a raised cosine towards 0 at B.
        assert!((12..=15).all(|f| at(&faded, f) == 1.0), "{faded:?}");
        assert!(
            (15..19).all(|f| at(&faded, f + 1) < at(&faded, f)),
            "{faded:?}"
        );
        assert!(at(&faded, 19) < 0.1, "{faded:?}");
        // The same from A for a contact that starts a frame after it.
        let from_a = contact_blend(1, 10, 20, 4, true);
        assert_eq!(from_a.first().map(|&(f, _)| f), Some(1));
        assert!(at(&from_a, 1) < 0.1 && at(&from_a, 5) == 1.0, "{from_a:?}");
        // A contact that runs into A and B is held in full, as without the fade.
        assert!(contact_blend(0, 20, 20, 4, true)
            .iter()
            .all(|&(_, w)| w == 1.0));
        // Far from A and B the fade changes nothing.
        assert_eq!(
            contact_blend(8, 10, 20, 3, true),
            contact_blend(8, 10, 20, 3, false)
        );
    }

    #[test]
    fn a_blend_cut_short_by_b_reaches_zero_at_b() {
        // The contact ends two frames before B (frame 20): one frame left to blend out.
        let weights = contact_blend(12, 18, 20, 4, false);
        assert_eq!(weights.last(), Some(&(19, 0.5)));
        // And one a frame after A: its blend in starts at frame 1 and is fitted too.
        let weights = contact_blend(2, 5, 20, 4, false);
        assert_eq!(weights.first(), Some(&(1, 0.5)));
        // A contact that runs into A or B is held up to it, never on A or B themselves.
        let weights = contact_blend(0, 20, 20, 4, false);
        assert_eq!(weights.len(), 19);
        assert!(weights
            .iter()
            .all(|&(f, w)| (1..20).contains(&f) && w == 1.0));
    }
}
