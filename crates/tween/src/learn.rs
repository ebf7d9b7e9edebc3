//! Learning a [`Model`] from corpus clips.

use crate::error::{Result, TweenError};
use crate::model::{
    ConditionalTable, DurationPrior, Edge, JointModel, Model, State, FORMAT_VERSION,
    MIN_PRIOR_SPEED,
};
use choreo_motion::quat::{align_to, angle_between, log_map, slerp};
use choreo_motion::stats::nearest_rank;
use choreo_motion::{Clip, Pose};
use glam::{DQuat, DVec3, DVec4};
use std::collections::BTreeMap;
use std::ops::Range;

/// The rate (frames per second) at which the corpus's per-frame change is measured:
/// the evaluation protocol's 30 fps.
pub const CHANGE_RATE: f64 = 30.0;

/// Learning parameters. See `docs/algorithms.md` for where each default comes from.
#[derive(Debug, Clone)]
pub struct LearnOptions {
    /// Postures per second sampled from the clips (default 10 Hz).
    pub posture_rate: f64,
    /// Grid cell size on each joint's log map, in degrees (default 10).
    pub cell_degrees: f64,
    /// Additive smoothing of transition counts (default 0.5).
    pub transition_smoothing: f64,
    /// Additive smoothing of the network's co-occurrence counts (default 0.1).
    pub network_smoothing: f64,
}

impl Default for LearnOptions {
    fn default() -> Self {
        LearnOptions {
            posture_rate: 10.0,
            cell_degrees: 10.0,
            transition_smoothing: 0.5,
            network_smoothing: 0.1,
        }
    }
}

/// Mean of unit quaternions, each aligned to the first's hemisphere.
pub(crate) fn mean_rotation(rotations: impl IntoIterator<Item = DQuat>) -> DQuat {
    let mut sum = DVec4::ZERO;
    let mut first: Option<DQuat> = None;
    for q in rotations {
        let reference = *first.get_or_insert(q);
        sum += DVec4::from(align_to(q, reference));
    }
    if sum.length() < 1e-12 {
        return first.unwrap_or(DQuat::IDENTITY);
    }
    DQuat::from_vec4(sum.normalize())
}

/// The mean joint angle between two poses' rotations (radians).
pub fn pose_distance(a: &[DQuat], b: &[DQuat]) -> f64 {
    if a.is_empty() {
        return 0.0;
    }
    a.iter()
        .zip(b)
        .map(|(x, y)| angle_between(*x, *y))
        .sum::<f64>()
        / a.len() as f64
}

/// The frame in `within` whose pose is most unlike frame `from`'s by [`pose_distance`],
/// the earliest of equals: the far end of a tween to show. `None` when `within` holds
/// no frame of `poses`.
pub fn most_unlike(poses: &[Pose], from: usize, within: Range<usize>) -> Option<usize> {
    let within = within.start..within.end.min(poses.len());
    let distance = |i: usize| pose_distance(&poses[from].rotations, &poses[i].rotations);
    within.max_by(|&x, &y| distance(x).total_cmp(&distance(y)).then(y.cmp(&x)))
}

/// The rotations of `clip` at time `t` seconds (slerp between frames).
fn rotations_at(clip: &Clip, t: f64) -> Vec<DQuat> {
    let position = (t / clip.frame_time).max(0.0);
    let last = clip.frames() - 1;
    let i = (position.floor() as usize).min(last);
    let j = (i + 1).min(last);
    let f = (position - i as f64).clamp(0.0, 1.0);
    clip.poses[i]
        .rotations
        .iter()
        .zip(&clip.poses[j].rotations)
        .map(|(a, b)| slerp(*a, *b, f))
        .collect()
}

/// Learns a model from clips reduced to the main joints (all on one skeleton
/// topology). Clips shorter than two frames are skipped.
pub fn learn(clips: &[Clip], options: &LearnOptions) -> Result<Model> {
    learn_with_progress(clips, options, &mut |_| {})
}

/// How far learning has got: `done` of `total` steps (two per clip: its postures, then
/// its share of the joints' states and graphs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LearnProgress {
    pub done: usize,
    pub total: usize,
}

/// As [`learn`], calling `progress` as the work advances (the binary draws a bar).
pub fn learn_with_progress(
    clips: &[Clip],
    options: &LearnOptions,
    progress: &mut dyn FnMut(LearnProgress),
) -> Result<Model> {
    if !(options.posture_rate > 0.0 && options.posture_rate.is_finite()) {
        return Err(TweenError::InvalidParameter(format!(
            "posture rate {} Hz must be positive",
            options.posture_rate
        )));
    }
    if !(options.cell_degrees > 0.0 && options.cell_degrees <= 180.0) {
        return Err(TweenError::InvalidParameter(format!(
            "cell size {} degrees must be in (0, 180]",
            options.cell_degrees
        )));
    }
    let clips: Vec<&Clip> = clips
        .iter()
        .filter(|c| c.frames() >= 2 && c.frame_time > 0.0)
        .collect();
    let Some(first) = clips.first() else {
        return Err(TweenError::EmptyCorpus(
            "no clip with two frames or more".into(),
        ));
    };
    let skeleton = first.skeleton.clone();
    let joint_count = skeleton.len();
    for clip in &clips {
        if !clip.skeleton.same_topology(&skeleton) {
            return Err(TweenError::SkeletonMismatch(format!(
                "clip {} has other joints than clip {}",
                clip.name, first.name
            )));
        }
        if clip
            .poses
            .iter()
            .any(|p| !p.is_finite() || p.rotations.len() != joint_count)
        {
            return Err(TweenError::SkeletonMismatch(format!(
                "clip {} has a pose with missing or non-finite rotations",
                clip.name
            )));
        }
    }
    let total = clips.len() * 2;
    let mut done = 0;
    let searched = |joint: usize, q: DQuat| Model::searched_rotation(joint, q);

    // Postures at the posture rate, and per-frame speeds at the clips' own rate.
    let mut postures: Vec<Vec<Vec<DQuat>>> = Vec::with_capacity(clips.len());
    let mut joint_speeds: Vec<Vec<f64>> = vec![Vec::new(); joint_count];
    let mut frame_speeds: Vec<f64> = Vec::new();
    let mut prior_samples: Vec<(f64, f64)> = Vec::new();
    for clip in &clips {
        let count = (clip.duration_s() - clip.frame_time).max(0.0) * options.posture_rate;
        let sequence: Vec<Vec<DQuat>> = (0..=count.floor() as usize)
            .map(|k| {
                rotations_at(clip, k as f64 / options.posture_rate)
                    .into_iter()
                    .enumerate()
                    .map(|(j, q)| searched(j, q))
                    .collect()
            })
            .collect();
        postures.push(sequence);
        // Per-frame change measured at one common rate, so that capture noise at high
        // frame rates does not inflate it.
        let change_step = 1.0 / CHANGE_RATE;
        let samples = ((clip.duration_s() - clip.frame_time) / change_step).floor() as usize + 1;
        let sampled: Vec<Vec<DQuat>> = (0..samples)
            .map(|k| rotations_at(clip, k as f64 * change_step))
            .collect();
        for pair in sampled.windows(2) {
            for (joint, speeds) in joint_speeds.iter_mut().enumerate() {
                let speed = angle_between(pair[0][joint], pair[1][joint]) / change_step;
                speeds.push(speed);
                frame_speeds.push(speed);
            }
        }
        prior_samples.extend(
            duration_samples(&clip.poses, clip.frame_time, PRIOR_ANCHOR_S, pose_distance)
                .into_iter()
                .map(|(distance, duration, _)| (distance, duration)),
        );
        done += 1;
        progress(LearnProgress { done, total });
    }

    let cell = options.cell_degrees.to_radians();
    let mut joints = Vec::with_capacity(joint_count);
    let mut state_sequences: Vec<Vec<Vec<u32>>> = vec![Vec::new(); joint_count];
    for joint in 0..joint_count {
        let reference = mean_rotation(postures.iter().flatten().map(|p| p[joint]));
        let coordinates = |q: DQuat| log_map(reference.inverse() * align_to(q, reference));
        let cell_of = |v: DVec3| {
            [
                (v.x / cell).floor() as i32,
                (v.y / cell).floor() as i32,
                (v.z / cell).floor() as i32,
            ]
        };
        let mut cells: BTreeMap<[i32; 3], (DVec4, u32)> = BTreeMap::new();
        for q in postures.iter().flatten().map(|p| p[joint]) {
            let entry = cells
                .entry(cell_of(coordinates(q)))
                .or_insert((DVec4::ZERO, 0));
            entry.0 += DVec4::from(align_to(q, reference));
            entry.1 += 1;
        }
        let index: BTreeMap<[i32; 3], u32> = cells
            .keys()
            .enumerate()
            .map(|(i, c)| (*c, i as u32))
            .collect();
        let states: Vec<State> = cells
            .iter()
            .map(|(c, (sum, count))| {
                let representative = DQuat::from_vec4(sum.normalize());
                State {
                    cell: *c,
                    representative,
                    coordinates: coordinates(representative),
                    count: *count,
                }
            })
            .collect();
        let mut counts: BTreeMap<(u32, u32), u32> = BTreeMap::new();
        for sequence in &postures {
            let ids: Vec<u32> = sequence
                .iter()
                .map(|p| index[&cell_of(coordinates(p[joint]))])
                .collect();
            for pair in ids.windows(2) {
                *counts.entry((pair[0], pair[1])).or_insert(0) += 1;
            }
            state_sequences[joint].push(ids);
        }
        let mut out: Vec<BTreeMap<u32, u32>> = vec![BTreeMap::new(); states.len()];
        for ((from, to), count) in counts {
            out[from as usize].insert(to, count);
        }
        let alpha = options.transition_smoothing;
        let mut unseen_cost = Vec::with_capacity(states.len());
        let edges: Vec<Vec<Edge>> = out
            .into_iter()
            .enumerate()
            .map(|(from, mut targets)| {
                targets.entry(from as u32).or_insert(0);
                let total: u32 = targets.values().sum();
                let denominator = total as f64 + alpha * (targets.len() as f64 + 1.0);
                unseen_cost.push(-(alpha / denominator).ln());
                targets
                    .into_iter()
                    .map(|(to, count)| Edge {
                        to,
                        count,
                        cost: -((count as f64 + alpha) / denominator).ln(),
                    })
                    .collect()
            })
            .collect();
        let (mut range_min, mut range_max) =
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for clip in &clips {
            for pose in &clip.poses {
                let v = log_map(searched(joint, pose.rotations[joint]));
                range_min = range_min.min(v);
                range_max = range_max.max(v);
            }
        }
        joints.push(JointModel {
            name: skeleton.joints()[joint].name.clone(),
            parent: skeleton.joints()[joint].parent,
            reference,
            states,
            edges,
            unseen_cost,
            range_min,
            range_max,
            speed_p99: nearest_rank(&mut joint_speeds[joint], 0.99).unwrap_or(0.0),
        });
        done = clips.len() + (joint + 1) * clips.len() / joint_count;
        progress(LearnProgress { done, total });
    }

    let network = (0..joint_count)
        .map(|child| {
            let parent = joints[child].parent?;
            let parent_states = joints[parent].states.len();
            let mut rows: Vec<BTreeMap<u32, u32>> = vec![BTreeMap::new(); parent_states];
            for (p_seq, c_seq) in state_sequences[parent].iter().zip(&state_sequences[child]) {
                for (p, c) in p_seq.iter().zip(c_seq) {
                    *rows[*p as usize].entry(*c).or_insert(0) += 1;
                }
            }
            let totals = rows.iter().map(|r| r.values().sum()).collect();
            Some(ConditionalTable {
                parent,
                child,
                rows: rows.into_iter().map(|r| r.into_iter().collect()).collect(),
                totals,
                smoothing: options.network_smoothing,
                child_states: joints[child].states.len(),
            })
        })
        .collect();

    let duration = fit_duration_prior(&prior_samples, 1.0 / options.posture_rate);
    Ok(Model {
        format_version: FORMAT_VERSION,
        skeleton,
        posture_rate: options.posture_rate,
        cell_degrees: options.cell_degrees,
        transition_smoothing: options.transition_smoothing,
        joints,
        network,
        duration,
        frame_change_p99: nearest_rank(&mut frame_speeds, 0.99).unwrap_or(0.0),
        postures: postures.iter().map(Vec::len).sum(),
        clips: clips.len(),
    })
}

/// The spacing of the duration prior's anchors when learning (seconds).
const PRIOR_ANCHOR_S: f64 = 0.05;

/// The duration prior's samples of one clip, `(ln distance, ln duration, ln speed)`:
/// anchors every `anchor_every_s` (50 ms when learning), gaps on a geometric ladder (1.5
/// times) up to 2 s, distance by `distance` (of two poses' rotations), speed the same
/// distance a second into the anchor (out of it for the first frame).
pub(crate) fn duration_samples(
    poses: &[Pose],
    frame_time: f64,
    anchor_every_s: f64,
    distance: impl Fn(&[DQuat], &[DQuat]) -> f64,
) -> Vec<(f64, f64, f64)> {
    let anchor_stride = ((anchor_every_s / frame_time).round() as usize).max(1);
    let max_gap = ((2.0 / frame_time).round() as usize).max(1);
    let mut gaps = vec![];
    let mut gap = 1usize;
    while gap <= max_gap {
        gaps.push(gap);
        gap = (gap + 1).max((gap as f64 * 1.5) as usize);
    }
    let mut samples = Vec::new();
    for start in (0..poses.len()).step_by(anchor_stride) {
        let (from, to) = if start == 0 {
            (0, 1)
        } else {
            (start - 1, start)
        };
        let speed = poses.get(to).map_or(0.0, |next| {
            distance(&poses[from].rotations, &next.rotations) / frame_time
        });
        for &gap in &gaps {
            let Some(end) = poses.get(start + gap) else {
                break;
            };
            let apart = distance(&poses[start].rotations, &end.rotations);
            if apart > 1e-4 {
                samples.push((
                    apart.ln(),
                    (gap as f64 * frame_time).ln(),
                    speed.max(MIN_PRIOR_SPEED).ln(),
                ));
            }
        }
    }
    samples
}

/// Least squares of ln(duration) on ln(distance) and ln(speed into A): the prior of
/// `motion-graph`'s free length ([`DurationPrior::speed_slope`]).
pub(crate) fn fit_speed_duration_prior(
    samples: &[(f64, f64, f64)],
    posture_step_s: f64,
) -> DurationPrior {
    let pairs: Vec<(f64, f64)> = samples.iter().map(|s| (s.0, s.1)).collect();
    let on_distance = fit_duration_prior(&pairs, posture_step_s);
    let n = samples.len() as f64;
    // Centred normal equations of the two slopes.
    let sum = |f: &dyn Fn(&(f64, f64, f64)) -> f64| samples.iter().map(f).sum::<f64>();
    let (mx, my, ms) = (sum(&|s| s.0) / n, sum(&|s| s.1) / n, sum(&|s| s.2) / n);
    let sxx = sum(&|s| (s.0 - mx).powi(2));
    let sss = sum(&|s| (s.2 - ms).powi(2));
    let sxs = sum(&|s| (s.0 - mx) * (s.2 - ms));
    let sxy = sum(&|s| (s.0 - mx) * (s.1 - my));
    let ssy = sum(&|s| (s.2 - ms) * (s.1 - my));
    let det = sxx * sss - sxs * sxs;
    if samples.len() < 4 || det.abs() <= 1e-9 * sxx * sss {
        return on_distance;
    }
    let slope = (sxy * sss - ssy * sxs) / det;
    let speed_slope = (ssy * sxx - sxy * sxs) / det;
    let intercept = my - slope * mx - speed_slope * ms;
    let residual = sum(&|s| (s.1 - intercept - slope * s.0 - speed_slope * s.2).powi(2)) / n;
    DurationPrior {
        intercept,
        slope,
        sigma: residual.sqrt().max(0.05),
        speed_slope,
        ..on_distance
    }
}

/// Least squares of ln(duration) on ln(distance).
pub(crate) fn fit_duration_prior(samples: &[(f64, f64)], posture_step_s: f64) -> DurationPrior {
    let n = samples.len() as f64;
    if samples.len() < 3 {
        return DurationPrior {
            intercept: 0.0,
            slope: 1.0,
            sigma: 1.0,
            min_s: posture_step_s,
            max_s: 2.0,
            speed_slope: 0.0,
        };
    }
    let mean_x = samples.iter().map(|s| s.0).sum::<f64>() / n;
    let mean_y = samples.iter().map(|s| s.1).sum::<f64>() / n;
    let sxx: f64 = samples.iter().map(|s| (s.0 - mean_x).powi(2)).sum();
    let sxy: f64 = samples
        .iter()
        .map(|s| (s.0 - mean_x) * (s.1 - mean_y))
        .sum();
    let slope = if sxx > 1e-12 { sxy / sxx } else { 0.0 };
    let intercept = mean_y - slope * mean_x;
    let residual: f64 = samples
        .iter()
        .map(|s| (s.1 - intercept - slope * s.0).powi(2))
        .sum::<f64>()
        / n;
    let durations = samples.iter().map(|s| s.1.exp());
    let min_s = durations.clone().fold(f64::INFINITY, f64::min);
    let max_s = durations.fold(0.0, f64::max);
    DurationPrior {
        intercept,
        slope,
        sigma: residual.sqrt().max(0.05),
        min_s,
        max_s,
        speed_slope: 0.0,
    }
}
