//! The feet of a tween: contacts held still by the leg's IK, travelling feet lifted.

use super::turns::blend_toward;
use super::{GraphTweenOptions, GraphTweener, JointBounds};
use crate::graph::MotionGraph;
use crate::model::clamp_joint;
use choreo_motion::ik::{
    knee_interior_for_reach, reach_for_knee_bend, solve_leg, solve_leg_within, ContactThresholds,
    Leg,
};
use choreo_motion::quat::{align_to, angle_between, slerp};
use choreo_motion::{forward_kinematics, GlobalTransform, Pose};
use glam::{DQuat, DVec3};
use std::f64::consts::PI;

/// One frame of a held foot ([`GraphTweener::hold_feet`]).
#[derive(Debug, Clone, Copy)]
pub(super) struct FootHold {
    /// The contact's blend weight at this frame.
    weight: f64,
    /// The joint held still: the ankle, or the toe of a foot standing on it.
    joint: usize,
    /// Where it is held.
    position: DVec3,
    /// The foot's (ankle's) global rotation held with it; None keeps the motion's own.
    rotation: Option<DQuat>,
}

/// How far a tween's holds take a foot ([`GraphTweener::hold_feet`]): `reach` of the
/// way to its anchor (the short-transition ramp), and its orientation `turn` of that
/// (one minus the travelling share where the foot turns with the path).
#[derive(Debug, Clone, Copy)]
pub(super) struct HoldStrength {
    pub(super) reach: f64,
    pub(super) turn: f64,
}

#[cfg(test)]
impl HoldStrength {
    /// The holds in full.
    pub(super) const FULL: HoldStrength = HoldStrength {
        reach: 1.0,
        turn: 1.0,
    };
}

/// Where a hold puts its joint and the foot's (ankle's) global rotation.
type Anchor = (DVec3, DQuat);

/// The frames over which one foot is held ([`GraphTweener::hold_feet`]): the runs of
/// frames held (`parts`, first and last; more than one where close holds were
/// joined, [`merge_close_spans`]), the joint held (the ankle, or the toe where the foot
/// stands on it, which keeps the foot's own orientation), and its placements keyed by
/// frame, the anchor eased from one key to the next.
#[derive(Debug, Clone)]
struct HeldSpan {
    parts: Vec<(usize, usize)>,
    held: usize,
    keys: Vec<(usize, Anchor)>,
}

impl HeldSpan {
    /// The anchor at `frame`: a key's, or eased (smoothstep) between the two keys
    /// either side of it; before the first key the first's, after the last the last's.
    fn anchor_at(&self, frame: usize) -> Anchor {
        let (first_frame, first) = self.keys[0];
        if frame <= first_frame {
            return first;
        }
        for pair in self.keys.windows(2) {
            let ((from_frame, from), (to_frame, to)) = (pair[0], pair[1]);
            if frame <= to_frame {
                let u = (frame - from_frame) as f64 / (to_frame - from_frame).max(1) as f64;
                let ease = smoothstep(u);
                return (from.0.lerp(to.0, ease), slerp(from.1, to.1, ease));
            }
        }
        self.keys[self.keys.len() - 1].1
    }

    /// Whether `next` (of the same foot, later) is held on the same joint at most
    /// `ramp` frames after this span ends, with placements that turn the foot by more
    /// than `turn` (radians) from this span's last to `next`'s first.
    fn joins(&self, next: &HeldSpan, ramp: usize, turn: f64) -> bool {
        let (Some(&(_, end)), Some(&(start, _))) = (self.parts.last(), next.parts.first()) else {
            return false;
        };
        let (Some((_, from)), Some((_, to))) = (self.keys.last(), next.keys.first()) else {
            return false;
        };
        self.held == next.held
            && (end + 1..=end + ramp + 1).contains(&start)
            && angle_between(from.1, to.1) > turn
    }
}

/// Joins each span to the next of the same foot on the same joint where at most
/// `ramp` frames (a contact blend) lie between them and their placements turn the foot
/// by more than `turn` (radians; the corpus's 99th percentile of a joint's per-frame
/// change): one hold whose anchor is eased from the first's last placement to the
/// second's first over the frames between (each part keeps its own blend, so the
/// hold's weight dips there as before), instead of two blends meeting at high weight
/// and the foot turning that far in the one frame where the anchor switches. A
/// smaller turn is a frame's ordinary change and stays a switch (easing it slid the
/// foot over more frames: more skating for no smoother step). `spans` are in the
/// order of their frames.
fn merge_close_spans(spans: Vec<HeldSpan>, ramp: usize, turn: f64) -> Vec<HeldSpan> {
    let mut merged: Vec<HeldSpan> = Vec::with_capacity(spans.len());
    for span in spans {
        match merged.last_mut() {
            Some(previous) if previous.joins(&span, ramp, turn) => {
                previous.parts.extend(span.parts);
                previous.keys.extend(span.keys);
            }
            _ => merged.push(span),
        }
    }
    merged
}

impl GraphTweener {
    /// Marks as planted every frame where a foot joint (ankle or toe) is within the
    /// contact height of the corpus's floor level for it and moves slower than the
    /// contact speed (a backward difference; the first frame's forward).
    pub(super) fn add_low_slow_feet(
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
    /// blended in and out ([`contact_blend`]), the hold scaled by `strength`; the first
    /// and last frames (A and B) are left as they are. A contact on the toe (the ankle
    /// above its floor level through most of it, [`GraphTweenOptions::toe_pivot`])
    /// holds the toe and keeps the foot's own orientation; any other holds the ankle
    /// and the foot's orientation at the contact. `world` is `motion`'s forward
    /// kinematics.
    pub(super) fn hold_feet(
        &self,
        motion: &mut [Pose],
        world: &[Vec<GlobalTransform>],
        contacts: &[Vec<bool>],
        strength: HoldStrength,
        bounds: &JointBounds,
        options: &GraphTweenOptions,
    ) {
        let m = motion.len() - 1;
        if m < 2 {
            return;
        }
        let HoldStrength {
            reach: weight,
            turn: rotation_share,
        } = strength;
        let skeleton = &self.graph.skeleton;
        let ramp = self.contact_blend_frames(options);
        let contact_height = self.graph.options.contact_height * self.graph.body_height;
        let reach = options.hold_reach * self.graph.body_height;
        for (l, leg) in self.legs.iter().enumerate() {
            let mut holds: Vec<Option<FootHold>> = vec![None; m + 1];
            let mut leg_spans: Vec<HeldSpan> = Vec::new();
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
                leg_spans.extend(spans.into_iter().map(|(first, last, from, to)| HeldSpan {
                    parts: vec![(first, last)],
                    held,
                    keys: vec![(first, from), (last, to)],
                }));
            }
            if options.merge_close_holds {
                leg_spans = merge_close_spans(leg_spans, ramp, self.graph.frame_change_p99);
            }
            for span in &leg_spans {
                let blends = span.parts.iter().flat_map(|&(first, last)| {
                    contact_blend(first, last, m, ramp, options.hold_fade_at_ends)
                });
                for (frame, weight) in blends {
                    let hold = &mut holds[frame];
                    if hold.is_none_or(|h| h.weight < weight) {
                        let (position, rotation) = span.anchor_at(frame);
                        *hold = Some(FootHold {
                            weight,
                            joint: span.held,
                            position,
                            rotation: (span.held == leg.ankle).then_some(rotation),
                        });
                    }
                }
            }
            // The foot's rotation and the ankle's target that put a hold's joint (the
            // ankle, or the toe of the foot as turned) `reach` of the way to its anchor.
            let aim = |frame: usize, hold: &FootHold, reach: f64| {
                let current_rotation = world[frame][leg.ankle].rotation;
                let ankle_now = world[frame][leg.ankle].position;
                let foot = match hold.rotation {
                    Some(r) => blend_toward(current_rotation, r, reach * rotation_share),
                    None => current_rotation,
                };
                // The point held: the hold's joint, or for a held ankle whose foot
                // turns with the path (`1 - turn` of it, where the dancer travels) a
                // point from the ankle towards the toe, as far as the motion's heel
                // is off the floor, at its place in the anchor's foot.
                let (held_now, anchor) = match (hold.rotation, leg.toe) {
                    (Some(anchored), Some(toe)) if options.heel_off_pivots_on_toe => {
                        let heel_off = (ankle_now.y - self.floors[l].0) / contact_height;
                        let share = smoothstep(heel_off.clamp(0.0, 1.0)) * (1.0 - rotation_share);
                        let ankle_to_toe = world[frame][toe].position - ankle_now;
                        let in_foot = current_rotation.inverse() * ankle_to_toe;
                        (
                            ankle_now + share * ankle_to_toe,
                            hold.position + share * (anchored * in_foot),
                        )
                    }
                    _ => (world[frame][hold.joint].position, hold.position),
                };
                let held_from_ankle = held_now - ankle_now;
                let target = held_now.lerp(anchor, reach)
                    - (foot * current_rotation.inverse()) * held_from_ankle;
                (foot, target)
            };
            // Each held frame's foot rotation and ankle target: the IK takes the foot
            // `weight` (the short-transition ramp) of the way to the anchor where the
            // hold is blended in the leg's joints, its blend weight times that where not.
            let mut targets: Vec<Option<(DQuat, DVec3)>> = holds
                .iter()
                .enumerate()
                .map(|(frame, hold)| {
                    hold.map(|hold| {
                        let reach = if options.blend_hold_in_joints {
                            weight
                        } else {
                            hold.weight * weight
                        };
                        aim(frame, &hold, reach)
                    })
                })
                .collect();
            if options.held_knee_step_limit {
                // Near full reach the knee's bend turns fast with the foot's distance: a
                // runner's hip leaving a held foot behind straightened the knee by 58
                // degrees in one frame. How much of the IK's leg each frame takes:
                let shares: Vec<f64> = holds
                    .iter()
                    .map(|hold| match hold {
                        Some(hold) if options.blend_hold_in_joints => hold.weight,
                        Some(_) => 1.0,
                        None => 0.0,
                    })
                    .collect();
                self.limit_held_knee_steps(leg, world, &shares, &mut targets);
            }
            for (frame, (hold, aimed)) in holds.into_iter().zip(targets).enumerate() {
                if let (Some(hold), Some((foot, target))) = (hold, aimed) {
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
                    // Blended in the leg's joints: the leg turns the contact's blend
                    // weight of the way from the motion's to the IK's.
                    if options.blend_hold_in_joints {
                        for (j, before) in joints.into_iter().zip(before) {
                            let held = motion[frame].rotations[j];
                            motion[frame].rotations[j] =
                                slerp(before, align_to(held, before), hold.weight);
                        }
                    }
                }
            }
        }
    }

    /// Moves each held frame's ankle target (`targets`, with the foot's rotation) along
    /// its line to the hip so that the knee's bend steps by at most the corpus's 99th
    /// percentile of a joint's per-frame change over each run of held frames and into
    /// the motion's own knee either side of it. A frame's knee is taken as `shares[f]`
    /// of the way from the motion's bend to the bend that reaches its target (the hold
    /// blended in the joints); the nearest such sequence within the step
    /// ([`step_limited`]), kept within the step of the unheld frames either side, gives
    /// each frame the bend its target is moved to. `world` is the motion's forward
    /// kinematics.
    fn limit_held_knee_steps(
        &self,
        leg: &Leg,
        world: &[Vec<GlobalTransform>],
        shares: &[f64],
        targets: &mut [Option<(DQuat, DVec3)>],
    ) {
        let step = self.graph.frame_change_p99;
        let own_bend = |f: usize| knee_bend_for(leg, &world[f], world[f][leg.ankle].position);
        let mut frame = 0;
        while frame < targets.len() {
            if targets[frame].is_none() {
                frame += 1;
                continue;
            }
            let first = frame;
            while frame < targets.len() && targets[frame].is_some() {
                frame += 1;
            }
            let run = first..frame;
            let own: Vec<f64> = run.clone().map(own_bend).collect();
            let reaching: Vec<f64> = run
                .clone()
                .map(|f| knee_bend_for(leg, &world[f], targets[f].map_or(DVec3::ZERO, |t| t.1)))
                .collect();
            let blended: Vec<f64> = run
                .clone()
                .zip(own.iter().zip(&reaching))
                .map(|(f, (&own, &reaching))| own + shares[f] * (reaching - own))
                .collect();
            // The unheld frames either side keep the motion's knee: within the step of
            // them, as near the run's own values as the step allows.
            let anchors: Vec<(usize, f64)> = [first.checked_sub(1), Some(frame)]
                .into_iter()
                .flatten()
                .filter(|&f| f < targets.len())
                .map(|f| (f, own_bend(f)))
                .collect();
            let limited = step_limited(&blended, step);
            for (i, f) in run.enumerate() {
                let band = |sign: f64| {
                    anchors
                        .iter()
                        .map(move |&(a, bend)| bend + sign * step * a.abs_diff(f) as f64)
                };
                let low = band(-1.0).fold(f64::NEG_INFINITY, f64::max);
                let high = band(1.0).fold(f64::INFINITY, f64::min);
                let wanted = if low <= high {
                    limited[i].clamp(low, high)
                } else {
                    0.5 * (low + high)
                };
                if (wanted - blended[i]).abs() < 1e-9 || shares[f] < 1e-9 {
                    continue;
                }
                let bend = (own[i] + (wanted - own[i]) / shares[f]).clamp(0.0, PI);
                let hip = world[f][leg.hip].position;
                let knee = world[f][leg.knee].position;
                let ankle = world[f][leg.ankle].position;
                if let Some((_, target)) = &mut targets[f] {
                    let direction = (*target - hip).normalize_or_zero();
                    let (thigh, shin) = (hip.distance(knee), knee.distance(ankle));
                    *target = hip + direction * reach_for_knee_bend(thigh, shin, bend);
                }
            }
        }
    }

    /// The contact blend in graph frames (at least one).
    pub(super) fn contact_blend_frames(&self, options: &GraphTweenOptions) -> usize {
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
    pub(super) fn lift_swinging_feet(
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
}

/// How high the corpus carries a foot for how fast it travels: over the corpus's
/// natural successors, per bin of the foot's horizontal speed (in body heights a
/// second; the slower of its ankle and its toe, [`SwingClearance::travel`]), the median
/// clearance of the foot above the floor (the lower of its
/// ankle's and its toe's heights above their floor levels, in body heights), both legs
/// pooled, made non-decreasing with the speed.
#[derive(Debug, Clone)]
pub(super) struct SwingClearance {
    /// The median clearance of speed bin `k`, speeds `k * SPEED_BIN` to `(k + 1) *
    /// SPEED_BIN`; the last bin also holds every faster frame.
    medians: Vec<f64>,
}

/// Width of a speed bin, body heights a second.
pub(super) const SPEED_BIN: f64 = 0.25;

/// Speed bins (up to 4 body heights a second).
pub(super) const SPEED_BINS: usize = 16;

/// Bins with fewer corpus frames than this take the slower bin's median.
pub(super) const MIN_BIN_FRAMES: usize = 20;

impl SwingClearance {
    /// From the corpus's foot points ([`corpus_feet`]) and floor levels.
    pub(super) fn learn(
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
    pub(super) fn height(
        points: &[DVec3; 2],
        &(ankle_floor, toe_floor): &(f64, Option<f64>),
    ) -> f64 {
        let ankle = points[0].y - ankle_floor;
        toe_floor.map_or(ankle, |floor| ankle.min(points[1].y - floor))
    }

    /// How far a foot travels horizontally between two placements: the lesser of its
    /// ankle's and its toe's travel, so that a foot turning on its toe (or its heel)
    /// stays planted.
    pub(super) fn travel(before: &[DVec3; 2], after: &[DVec3; 2]) -> f64 {
        (0..2)
            .map(|i| (after[i] - before[i]).with_y(0.0).length())
            .fold(f64::INFINITY, f64::min)
    }

    /// The median clearance at `speed` body heights a second, in body heights
    /// (linear between the bins' centres).
    pub(super) fn median_at(&self, speed: f64) -> f64 {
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
pub(super) fn foot_points(leg: &Leg, world: &[GlobalTransform]) -> [DVec3; 2] {
    let ankle = world[leg.ankle].position;
    [ankle, leg.toe.map_or(ankle, |toe| world[toe].position)]
}

/// The knee's bend (radians from straight) with which the leg of pose `world` puts its
/// ankle at `target`, or as near as its length allows (straight beyond its reach).
pub(super) fn knee_bend_for(leg: &Leg, world: &[GlobalTransform], target: DVec3) -> f64 {
    let (hip, knee, ankle) = (
        world[leg.hip].position,
        world[leg.knee].position,
        world[leg.ankle].position,
    );
    let (thigh, shin) = (hip.distance(knee), knee.distance(ankle));
    if thigh < 1e-9 || shin < 1e-9 {
        return 0.0;
    }
    PI - knee_interior_for_reach(thigh, shin, hip.distance(target))
}

/// The nearest sequence to `values` in the largest difference whose consecutive values
/// differ by at most `step`: the midpoint of the lowest such sequence above `values` and
/// the highest below them.
pub(super) fn step_limited(values: &[f64], step: f64) -> Vec<f64> {
    (0..values.len())
        .map(|f| {
            let distance = |g: usize| step * f.abs_diff(g) as f64;
            let above = (0..values.len())
                .map(|g| values[g] + distance(g))
                .fold(f64::INFINITY, f64::min);
            let below = (0..values.len())
                .map(|g| values[g] - distance(g))
                .fold(f64::NEG_INFINITY, f64::max);
            0.5 * (above + below)
        })
        .collect()
}

/// Per corpus frame and leg, the foot's points ([`foot_points`]): the one forward
/// kinematics pass over the corpus that its floor levels and its swing clearance share.
pub(super) fn corpus_feet(graph: &MotionGraph, legs: &[Leg]) -> Vec<Vec<[DVec3; 2]>> {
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
pub(super) fn corpus_floors(feet: &[Vec<[DVec3; 2]>], legs: &[Leg]) -> Vec<(f64, Option<f64>)> {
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

/// 0 at 0, 1 at 1, flat at both (`u` in 0..=1).
fn smoothstep(u: f64) -> f64 {
    u * u * (3.0 - 2.0 * u)
}

/// The weights of a foot hold for a contact over frames `s..=e` of a tween of frames
/// `0..=m`: 1 through the contact, a raised cosine over `ramp` frames either side, on
/// frames 1..m only (A and B are kept). A blend that A or B would cut short is fitted
/// into the frames left, so that it reaches 0 at A or B rather than snapping there
/// (the harness's end jumps were mostly such a held ankle's last step into B); with
/// `fade_at_ends` the weight is also kept under a raised cosine over `ramp` frames
/// from A (into B) where the contact starts after A (ends before B), so that one
/// ending on the frame before B is not held in full there.
pub(super) fn contact_blend(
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

#[cfg(test)]
mod tests {
    use super::*;

    fn span(first: usize, last: usize, x: f64, pitch_degrees: f64) -> HeldSpan {
        let anchor = (
            DVec3::new(x, 0.0, 0.0),
            DQuat::from_rotation_x(pitch_degrees.to_radians()),
        );
        HeldSpan {
            parts: vec![(first, last)],
            held: 7,
            keys: vec![(first, anchor), (last, anchor)],
        }
    }

    #[test]
    fn close_holds_that_turn_the_foot_far_are_one_eased_hold() {
        let turn = 15f64.to_radians();
        // A heel contact and, two frames later, the rolled foot 8.7 cm on, 45 degrees.
        let merged = merge_close_spans(
            vec![span(14, 21, 0.0, 0.0), span(24, 26, 8.7, 45.0)],
            4,
            turn,
        );
        assert_eq!(merged.len(), 1);
        assert_eq!(merged[0].parts, vec![(14, 21), (24, 26)]);
        // Held as each was through its own frames, eased between them: no frame of the
        // gap turns the foot by more than the whole turn's share of a smoothstep.
        let angle =
            |f: usize| angle_between(DQuat::IDENTITY, merged[0].anchor_at(f).1).to_degrees();
        assert!(angle(21).abs() < 1e-9 && (angle(24) - 45.0).abs() < 1e-9);
        let steps: Vec<f64> = (21..24).map(|f| angle(f + 1) - angle(f)).collect();
        assert!(steps.iter().all(|&s| s > 0.0 && s < 25.0), "{steps:?}");
        assert!((merged[0].anchor_at(25).0.x - 8.7).abs() < 1e-9);
        // A turn within a frame's ordinary change, a gap longer than the blend, or
        // another joint held: two holds, as before.
        assert_eq!(
            merge_close_spans(
                vec![span(14, 21, 0.0, 0.0), span(24, 26, 2.0, 10.0)],
                4,
                turn
            )
            .len(),
            2
        );
        assert_eq!(
            merge_close_spans(vec![span(2, 8, 0.0, 0.0), span(14, 20, 8.7, 45.0)], 4, turn).len(),
            2
        );
        let mut on_the_toe = span(24, 26, 8.7, 45.0);
        on_the_toe.held = 8;
        assert_eq!(
            merge_close_spans(vec![span(14, 21, 0.0, 0.0), on_the_toe], 4, turn).len(),
            2
        );
    }
}
