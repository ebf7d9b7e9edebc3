//! The motion-graph tween's parameters.

use super::PathSource;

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
    /// [`mean_around`](super::mean_around)), weighted by `exp(-(cost - best) / mean_temperature)`. The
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
    /// Two holds of a foot on the same joint at most a contact blend apart, whose
    /// placements turn the foot by more than the corpus's 99th percentile of a joint's
    /// per-frame change, are one hold, its anchor eased from the first's placement to
    /// the second's over the frames between them (default true): otherwise their
    /// blends meet at high weight and the foot turns from one placement to the other
    /// in one frame (a run's heel contact and, two frames later, the rolled foot 8.7
    /// cm on: the ankle 45 degrees in that frame where the dancer's turns 4.5).
    pub merge_close_holds: bool,
    /// Where the dancer travels (the path's share rising towards 1, [`travel_speed`](
    /// Self::travel_speed)) a held ankle keeps its placement but turns as the motion
    /// turns it, by the same share, instead of keeping the contact's orientation
    /// (default true): a walk's foot held flat until its contact ends and then let go
    /// over the blend caught up with the path's own heel-off and toe-off in one or two
    /// frames (a toe 58 degrees in a frame where the dancer's turns 29).
    pub foot_turns_where_travelling: bool,
    /// A held ankle whose foot turns with the path where the dancer travels
    /// ([`foot_turns_where_travelling`](Self::foot_turns_where_travelling)) turns it
    /// about the end on the floor: the point held moves from the ankle towards the toe
    /// as the motion's ankle rises above its floor level, all the way at the contact
    /// height, by the travelling share (default true). Turning about the ankle, a
    /// heel-off swung the toe along the floor.
    pub heel_off_pivots_on_toe: bool,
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
    /// Where the dancer travels, the path plays in full: its weight rises from
    /// `path_weight` to 1 as the travelling speed (the slower of the context's root and
    /// the path's root, on the floor, in body heights per second) rises from
    /// `travel_speed.0` to `.1` (default (0.3, 0.9), chosen by cross-validation,
    /// `docs/algorithms.md`): a corpus's walks and runs repeat, and a path that travels
    /// as the context does moves as the dancer will, where ballet's slower, uneven
    /// travel is not reliably the corpus's. (0, 0) turns it off (the
    /// `motion-graph-no-travel` ablation); a path weight of 0 (the cubic) stays 0.
    pub travel_speed: (f64, f64),
    /// The root position's cubic takes its time profile from the corpus for each
    /// transition length ([`CubicProfile::learn`](crate::profile::CubicProfile::learn): how far the context's velocity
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
    /// ([`RecedingRange`](crate::model::RecedingRange)). Default true; false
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
    /// A held leg's knee bends no faster than the corpus moves a joint (its 99th
    /// percentile of a joint's per-frame change): the foot is held as nearly as that
    /// allows (default true). Near full reach the knee's bend turns fast with the
    /// foot's distance from the hip, and a runner's held foot left behind straightened
    /// the knee by up to 58 degrees in one frame.
    pub held_knee_step_limit: bool,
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
            merge_close_holds: true,
            foot_turns_where_travelling: true,
            heel_off_pivots_on_toe: true,
            output_contacts: true,
            short_transition_s: 0.5,
            confident_step_cost: 0.0,
            travel_speed: (0.3, 0.9),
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
            held_knee_step_limit: true,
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
