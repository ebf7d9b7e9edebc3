//! The free length: how many frames a tween takes when the request does not say.

use super::turns::vertical_chord_and_spin;
use super::{GraphTweenOptions, GraphTweener};
use crate::graph_search::ExactLengthSearch;
use crate::learn::{duration_samples, fit_speed_duration_prior, pose_distance};
use crate::model::{split_heading, DurationPrior};
use choreo_motion::quat::angle_between;
use choreo_motion::Pose;
use glam::DQuat;
use std::f64::consts::{PI, TAU};

/// The most anchors the free length's duration prior is fitted on.
pub(super) const PRIOR_ANCHORS: usize = 1500;

impl GraphTweener {
    /// The duration prior of the graph's clips, fitted on first use.
    pub(super) fn duration_prior(&self) -> &DurationPrior {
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
    pub(super) fn choose_frames(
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
}

/// The mean joint angle between two poses' rotations, the root's heading about the
/// vertical left out (the free length's turn term reads it): [`pose_distance`] as
/// the graph's features see a pose.
pub(super) fn heading_free_distance(a: &[DQuat], b: &[DQuat]) -> f64 {
    if a.is_empty() {
        return 0.0;
    }
    let tilt = |q: DQuat| split_heading(q).1;
    let root = angle_between(tilt(a[0]), tilt(b[0]));
    let others = a.len() - 1;
    (root + pose_distance(&a[1..], &b[1..]) * others as f64) / a.len() as f64
}

/// What the free length reads of A and B ([`GraphTweener::choose_frames`]).
pub(super) struct FreeLengthEnds {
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
    pub(super) fn of(
        context: &[Pose],
        b: &Pose,
        frame_time: f64,
        graph_time: f64,
    ) -> FreeLengthEnds {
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
pub(super) fn least_scored(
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
