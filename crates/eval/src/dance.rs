//! The dance-generation measures, for whole clips: kinetic and geometric features of
//! fixed-length segments, the Frechet distance between their fitted Gaussians (FID_k,
//! FID_g), their diversity (Div_k, Div_g), EDGE's physical foot contact score (PFC) and
//! the longest held pose. Formulas and every constant: `docs/evaluation.md`, "Judging
//! whole variations".
//!
//! Everything is measured in the body's own scale: positions are divided by the figure's
//! height ([`Clip::body_size`]), so a centimetre and a metre skeleton give one answer.

use crate::protocol::facing;
use choreo_motion::{Clip, Pose, Skeleton};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// How clips are cut into segments for the features.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segmentation {
    /// Seconds a segment lasts (5). A clip shorter than this is one segment.
    pub length_s: f64,
    /// Seconds between segment starts (0.5).
    pub hop_s: f64,
}

impl Default for Segmentation {
    fn default() -> Self {
        Segmentation {
            length_s: 5.0,
            hop_s: 0.5,
        }
    }
}

impl Segmentation {
    /// The segments of a clip of `frames` frames at `frame_time`: `length_s` long every
    /// `hop_s`, or the whole clip when it is shorter (none for fewer than 3 frames).
    pub fn segments(&self, frames: usize, frame_time: f64) -> Vec<Range<usize>> {
        if frames < 3 {
            return Vec::new();
        }
        let length = ((self.length_s / frame_time).round() as usize).max(3);
        let hop = ((self.hop_s / frame_time).round() as usize).max(1);
        if frames <= length {
            return std::iter::once(0..frames).collect();
        }
        (0..=frames - length)
            .step_by(hop)
            .map(|start| start..start + length)
            .collect()
    }
}

/// Frames over which velocities and accelerations are averaged on each side (2, as in
/// the AIST++ kinetic features).
pub const KINETIC_WINDOW: usize = 2;

/// A clip's joint positions in body heights, with what the features need.
pub struct BodyMotion<'a> {
    pub skeleton: &'a Skeleton,
    /// Global positions per frame, divided by the body's height.
    pub positions: Vec<Vec<DVec3>>,
    /// Each frame's facing direction on the floor (unit, Y up).
    pub forward: Vec<DVec3>,
    pub frame_time: f64,
}

impl<'a> BodyMotion<'a> {
    /// The clip's motion scaled by `body_size` (the figure's height in the clip's units;
    /// pass the source's for its variations so that they share one scale).
    pub fn new(clip: &'a Clip, body_size: f64) -> BodyMotion<'a> {
        let scale = if body_size > 0.0 {
            1.0 / body_size
        } else {
            1.0
        };
        let positions = clip
            .global_positions()
            .into_iter()
            .map(|frame| frame.into_iter().map(|p| p * scale).collect())
            .collect();
        let forward = clip
            .poses
            .iter()
            .map(|pose| facing(&clip.skeleton, pose))
            .collect();
        BodyMotion {
            skeleton: &clip.skeleton,
            positions,
            forward,
            frame_time: clip.frame_time,
        }
    }

    fn joint(&self, role: &str) -> Option<usize> {
        self.skeleton.index_of(role)
    }
}

/// Velocity of `joint` at frame `t` averaged over the steps `t + j - 1 -> t + j` for
/// `|j| <= KINETIC_WINDOW` inside `range`.
fn mean_velocity(motion: &BodyMotion, range: &Range<usize>, joint: usize, t: usize) -> DVec3 {
    let mut sum = DVec3::ZERO;
    let mut count = 0usize;
    for step in t.saturating_sub(KINETIC_WINDOW)..=t + KINETIC_WINDOW {
        if step > range.start && step < range.end {
            sum += motion.positions[step][joint] - motion.positions[step - 1][joint];
            count += 1;
        }
    }
    if count == 0 {
        DVec3::ZERO
    } else {
        sum / (count as f64 * motion.frame_time)
    }
}

/// Acceleration of `joint` at frame `t` (second difference) averaged over the frames
/// `t + j`, `|j| <= KINETIC_WINDOW`, that have both neighbours inside `range`.
fn mean_acceleration(motion: &BodyMotion, range: &Range<usize>, joint: usize, t: usize) -> DVec3 {
    let mut sum = DVec3::ZERO;
    let mut count = 0usize;
    for centre in t.saturating_sub(KINETIC_WINDOW)..=t + KINETIC_WINDOW {
        if centre > range.start && centre + 1 < range.end {
            let p = &motion.positions;
            sum += p[centre + 1][joint] - 2.0 * p[centre][joint] + p[centre - 1][joint];
            count += 1;
        }
    }
    if count == 0 {
        DVec3::ZERO
    } else {
        sum / (count as f64 * motion.frame_time * motion.frame_time)
    }
}

/// The kinetic features of a segment (after Onuma et al. 2008, as AIST++ computes them):
/// for each joint in skeleton order, its mean horizontal kinetic energy `mean |v_xz|^2`,
/// mean vertical kinetic energy `mean v_y^2` (velocities averaged over
/// [`KINETIC_WINDOW`] frames each side, in body heights per second) and its energy
/// expenditure `mean |a|` (body heights per second squared). Three numbers a joint.
pub fn kinetic_features(motion: &BodyMotion, range: Range<usize>) -> Vec<f64> {
    let joints = motion.skeleton.len();
    let frames = (range.start + 1..range.end).count().max(1) as f64;
    let mut features = Vec::with_capacity(3 * joints);
    for joint in 0..joints {
        let (mut horizontal, mut vertical, mut expenditure) = (0.0, 0.0, 0.0);
        for t in range.start + 1..range.end {
            let v = mean_velocity(motion, &range, joint, t);
            horizontal += v.x * v.x + v.z * v.z;
            vertical += v.y * v.y;
            expenditure += mean_acceleration(motion, &range, joint, t).length();
        }
        features.extend([horizontal / frames, vertical / frames, expenditure / frames]);
    }
    features
}

/// The thresholds of the geometric relations, in body heights (and body heights per
/// second for speeds, degrees for angles).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GeometricThresholds {
    /// A hand is in front of the body when it is this far ahead of the chest (0.1).
    pub hand_forward: f64,
    /// An elbow is bent below this angle between upper arm and forearm (110 degrees).
    pub elbow_bent_deg: f64,
    /// A knee is bent below this angle between thigh and shin (150 degrees).
    pub knee_bent_deg: f64,
    /// A foot is in front of the other when its ankle is this far ahead (0.1).
    pub foot_forward: f64,
    /// A foot is raised when its ankle is this far above the other's (0.05).
    pub foot_raised: f64,
    /// A foot is out to the side when its ankle is this far sideways of the pelvis (0.15).
    pub foot_sideways: f64,
    /// The feet are apart beyond this distance between the ankles (0.25).
    pub feet_apart: f64,
    /// The hands are apart beyond this distance between the wrists (0.6).
    pub hands_apart: f64,
    /// A hand is out to the side when its wrist is this far sideways of the chest (0.3).
    pub hand_sideways: f64,
    /// The torso leans when pelvis-to-neck is this far from vertical (20 degrees).
    pub torso_lean_deg: f64,
    /// The body is low when the pelvis is less than this above the lower ankle (0.45).
    pub pelvis_low: f64,
    /// A hand moves fast above this speed (1.0 per second).
    pub hand_fast: f64,
    /// A foot moves fast above this speed (0.5 per second).
    pub foot_fast: f64,
    /// The body travels above this horizontal root speed (0.2 per second).
    pub root_travels: f64,
}

impl Default for GeometricThresholds {
    fn default() -> Self {
        GeometricThresholds {
            hand_forward: 0.1,
            elbow_bent_deg: 110.0,
            knee_bent_deg: 150.0,
            foot_forward: 0.1,
            foot_raised: 0.05,
            foot_sideways: 0.15,
            feet_apart: 0.25,
            hands_apart: 0.6,
            hand_sideways: 0.3,
            torso_lean_deg: 20.0,
            pelvis_low: 0.45,
            hand_fast: 1.0,
            foot_fast: 0.5,
            root_travels: 0.2,
        }
    }
}

/// The names of the geometric features, in the order [`geometric_features`] gives them.
pub const GEOMETRIC_FEATURES: [&str; 27] = [
    "l_hand_in_front",
    "r_hand_in_front",
    "l_hand_above_head",
    "r_hand_above_head",
    "l_hand_above_shoulder",
    "r_hand_above_shoulder",
    "l_elbow_bent",
    "r_elbow_bent",
    "l_knee_bent",
    "r_knee_bent",
    "l_foot_in_front",
    "r_foot_in_front",
    "l_foot_raised",
    "r_foot_raised",
    "l_foot_sideways",
    "r_foot_sideways",
    "feet_apart",
    "hands_apart",
    "l_hand_sideways",
    "r_hand_sideways",
    "torso_leaning",
    "body_low",
    "l_hand_fast",
    "r_hand_fast",
    "l_foot_fast",
    "r_foot_fast",
    "body_travels",
];

/// The angle at `b` between `a - b` and `c - b`, in degrees.
fn angle_at(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    (a - b).angle_between(c - b).to_degrees()
}

/// The boolean relations of one frame (after Mueller et al. 2005), in the order of
/// [`GEOMETRIC_FEATURES`]. A relation whose joints the skeleton lacks is false.
fn relations(
    motion: &BodyMotion,
    range: &Range<usize>,
    t: usize,
    limits: &GeometricThresholds,
) -> [bool; 27] {
    let p = &motion.positions[t];
    let at = |role: &str| motion.joint(role).map(|j| p[j]);
    let forward = motion.forward[t];
    let left = DVec3::Y.cross(forward);
    let speed = |role: &str| {
        motion
            .joint(role)
            .map(|j| mean_velocity(motion, range, j, t))
    };
    let both = |a: Option<DVec3>, b: Option<DVec3>, f: &dyn Fn(DVec3, DVec3) -> bool| match (a, b) {
        (Some(a), Some(b)) => f(a, b),
        _ => false,
    };
    let three = |a: &str, b: &str, c: &str, limit: f64| match (at(a), at(b), at(c)) {
        (Some(a), Some(b), Some(c)) => angle_at(a, b, c) < limit,
        _ => false,
    };
    let chest = at("chest").or_else(|| at("spine1")).or_else(|| at("spine"));
    let ankle_low = match (at("l_ankle"), at("r_ankle")) {
        (Some(l), Some(r)) => Some(l.y.min(r.y)),
        (one, other) => one.or(other).map(|a| a.y),
    };
    let mut out = [false; 27];
    let hand_in_front = |w: &str| {
        both(at(w), chest, &|w, c| {
            (w - c).dot(forward) > limits.hand_forward
        })
    };
    let above = |a: &str, b: &str| both(at(a), at(b), &|a, b| a.y > b.y);
    let foot_in_front = |a: &str, b: &str| {
        both(at(a), at(b), &|a, b| {
            (a - b).dot(forward) > limits.foot_forward
        })
    };
    let raised = |a: &str, b: &str| both(at(a), at(b), &|a, b| a.y - b.y > limits.foot_raised);
    let foot_side = |a: &str| {
        both(at(a), at("pelvis"), &|a, c| {
            (a - c).dot(left).abs() > limits.foot_sideways
        })
    };
    let hand_side = |w: &str| {
        both(at(w), chest, &|w, c| {
            (w - c).dot(left).abs() > limits.hand_sideways
        })
    };
    let fast = |role: &str, limit: f64| speed(role).is_some_and(|v| v.length() > limit);
    out[0] = hand_in_front("l_wrist");
    out[1] = hand_in_front("r_wrist");
    out[2] = above("l_wrist", "head");
    out[3] = above("r_wrist", "head");
    out[4] = above("l_wrist", "l_shoulder");
    out[5] = above("r_wrist", "r_shoulder");
    out[6] = three("l_shoulder", "l_elbow", "l_wrist", limits.elbow_bent_deg);
    out[7] = three("r_shoulder", "r_elbow", "r_wrist", limits.elbow_bent_deg);
    out[8] = three("l_hip", "l_knee", "l_ankle", limits.knee_bent_deg);
    out[9] = three("r_hip", "r_knee", "r_ankle", limits.knee_bent_deg);
    out[10] = foot_in_front("l_ankle", "r_ankle");
    out[11] = foot_in_front("r_ankle", "l_ankle");
    out[12] = raised("l_ankle", "r_ankle");
    out[13] = raised("r_ankle", "l_ankle");
    out[14] = foot_side("l_ankle");
    out[15] = foot_side("r_ankle");
    out[16] = both(at("l_ankle"), at("r_ankle"), &|a, b| {
        a.distance(b) > limits.feet_apart
    });
    out[17] = both(at("l_wrist"), at("r_wrist"), &|a, b| {
        a.distance(b) > limits.hands_apart
    });
    out[18] = hand_side("l_wrist");
    out[19] = hand_side("r_wrist");
    out[20] = both(at("neck"), at("pelvis"), &|n, c| {
        (n - c).angle_between(DVec3::Y).to_degrees() > limits.torso_lean_deg
    });
    out[21] = match (at("pelvis"), ankle_low) {
        (Some(pelvis), Some(ankle)) => pelvis.y - ankle < limits.pelvis_low,
        _ => false,
    };
    out[22] = fast("l_wrist", limits.hand_fast);
    out[23] = fast("r_wrist", limits.hand_fast);
    out[24] = fast("l_ankle", limits.foot_fast);
    out[25] = fast("r_ankle", limits.foot_fast);
    out[26] =
        speed("pelvis").is_some_and(|v| DVec3::new(v.x, 0.0, v.z).length() > limits.root_travels);
    out
}

/// The geometric features of a segment: the fraction of its frames in which each
/// relation of [`GEOMETRIC_FEATURES`] holds.
pub fn geometric_features(
    motion: &BodyMotion,
    range: Range<usize>,
    limits: &GeometricThresholds,
) -> Vec<f64> {
    let mut counts = [0usize; 27];
    for t in range.clone() {
        for (count, holds) in counts.iter_mut().zip(relations(motion, &range, t, limits)) {
            *count += usize::from(holds);
        }
    }
    let frames = range.len().max(1) as f64;
    counts.iter().map(|&c| c as f64 / frames).collect()
}

/// A root accelerating less than this (body heights per second squared) is not
/// accelerating: dividing by the largest acceleration would otherwise blow rounding up.
pub const STILL_ACCELERATION: f64 = 1e-6;

/// EDGE's physical foot contact score of a segment (Tseng et al. 2023, as its released
/// code computes it): the root's acceleration `a_t` from three consecutive frames, its
/// vertical part clamped at zero (only upward acceleration needs a push), its length
/// divided by the segment's largest; each foot's speed the slower of its ankle and toe
/// horizontal speeds in the step after (body heights per second); the mean over frames
/// of `a_t / max a * v_left,t * v_right,t`. Zero when the root never accelerates
/// (below [`STILL_ACCELERATION`]) or the
/// feet are missing; lower is more physical.
pub fn foot_contact_score(motion: &BodyMotion, range: Range<usize>) -> f64 {
    let Some(root) = motion.joint("pelvis").or(Some(0)) else {
        return 0.0;
    };
    let feet: Vec<Vec<usize>> = [["l_ankle", "l_toe"], ["r_ankle", "r_toe"]]
        .iter()
        .map(|roles| roles.iter().filter_map(|r| motion.joint(r)).collect())
        .collect();
    if range.len() < 3 || feet.iter().any(|f| f.is_empty()) {
        return 0.0;
    }
    let dt = motion.frame_time;
    let p = &motion.positions;
    let horizontal_speed = |joint: usize, t: usize| {
        let step = p[t + 1][joint] - p[t][joint];
        DVec3::new(step.x, 0.0, step.z).length() / dt
    };
    let mut accelerations = Vec::new();
    let mut products = Vec::new();
    for t in range.start..range.end - 2 {
        let mut a = (p[t + 2][root] - 2.0 * p[t + 1][root] + p[t][root]) / (dt * dt);
        a.y = a.y.max(0.0);
        accelerations.push(a.length());
        let slowest = |foot: &[usize]| {
            foot.iter()
                .map(|&j| horizontal_speed(j, t + 1))
                .fold(f64::INFINITY, f64::min)
        };
        products.push(slowest(&feet[0]) * slowest(&feet[1]));
    }
    let largest = accelerations.iter().copied().fold(0.0, f64::max);
    if largest <= STILL_ACCELERATION {
        return 0.0;
    }
    accelerations
        .iter()
        .zip(&products)
        .map(|(a, v)| a / largest * v)
        .sum::<f64>()
        / products.len() as f64
}

/// The longest run of consecutive frames over which no joint's local rotation turns
/// faster than `hold_speed` radians per second, in seconds (a single frame holds for
/// no time).
pub fn longest_hold_s(poses: &[Pose], frame_time: f64, hold_speed: f64) -> f64 {
    let limit = hold_speed * frame_time;
    let mut longest = 0usize;
    let mut current = 0usize;
    for pair in poses.windows(2) {
        if pair[0].largest_joint_change(&pair[1]) <= limit {
            current += 1;
            longest = longest.max(current);
        } else {
            current = 0;
        }
    }
    longest as f64 * frame_time
}

/// Mean and sample covariance (row-major, `n - 1` in the denominator; zero for one
/// sample) of feature vectors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Gaussian {
    pub mean: Vec<f64>,
    pub covariance: Vec<f64>,
}

impl Gaussian {
    /// None for no samples or samples of different lengths.
    pub fn fit(samples: &[Vec<f64>]) -> Option<Gaussian> {
        let dim = samples.first()?.len();
        if samples.iter().any(|s| s.len() != dim) {
            return None;
        }
        let n = samples.len() as f64;
        let mut mean = vec![0.0; dim];
        for s in samples {
            for (m, x) in mean.iter_mut().zip(s) {
                *m += x / n;
            }
        }
        let mut covariance = vec![0.0; dim * dim];
        if samples.len() > 1 {
            for s in samples {
                for i in 0..dim {
                    let di = s[i] - mean[i];
                    for j in 0..dim {
                        covariance[i * dim + j] += di * (s[j] - mean[j]) / (n - 1.0);
                    }
                }
            }
        }
        Some(Gaussian { mean, covariance })
    }

    pub fn dim(&self) -> usize {
        self.mean.len()
    }
}

/// Eigenvalues and eigenvectors (columns of the row-major `vectors`) of a symmetric
/// matrix by cyclic Jacobi rotations.
pub fn symmetric_eigen(matrix: &[f64], dim: usize) -> (Vec<f64>, Vec<f64>) {
    let mut a = matrix.to_vec();
    let mut v = vec![0.0; dim * dim];
    for i in 0..dim {
        v[i * dim + i] = 1.0;
    }
    let scale: f64 = a
        .iter()
        .map(|x| x * x)
        .sum::<f64>()
        .sqrt()
        .max(f64::MIN_POSITIVE);
    for _sweep in 0..100 {
        let off: f64 = (0..dim)
            .flat_map(|i| (0..dim).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i * dim + j] * a[i * dim + j])
            .sum();
        if off.sqrt() <= 1e-15 * scale {
            break;
        }
        for p in 0..dim {
            for q in p + 1..dim {
                let apq = a[p * dim + q];
                if apq.abs() <= f64::MIN_POSITIVE {
                    continue;
                }
                let theta = (a[q * dim + q] - a[p * dim + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..dim {
                    let akp = a[k * dim + p];
                    let akq = a[k * dim + q];
                    a[k * dim + p] = c * akp - s * akq;
                    a[k * dim + q] = s * akp + c * akq;
                }
                for k in 0..dim {
                    let apk = a[p * dim + k];
                    let aqk = a[q * dim + k];
                    a[p * dim + k] = c * apk - s * aqk;
                    a[q * dim + k] = s * apk + c * aqk;
                }
                for k in 0..dim {
                    let vkp = v[k * dim + p];
                    let vkq = v[k * dim + q];
                    v[k * dim + p] = c * vkp - s * vkq;
                    v[k * dim + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    ((0..dim).map(|i| a[i * dim + i]).collect(), v)
}

/// The square root of a symmetric positive semi-definite matrix (negative eigenvalues,
/// which only rounding makes, taken as zero).
pub fn symmetric_sqrt(matrix: &[f64], dim: usize) -> Vec<f64> {
    let (values, vectors) = symmetric_eigen(matrix, dim);
    let roots: Vec<f64> = values.iter().map(|&l| l.max(0.0).sqrt()).collect();
    let mut out = vec![0.0; dim * dim];
    for i in 0..dim {
        for j in 0..dim {
            out[i * dim + j] = (0..dim)
                .map(|k| vectors[i * dim + k] * roots[k] * vectors[j * dim + k])
                .sum();
        }
    }
    out
}

fn multiply(a: &[f64], b: &[f64], dim: usize) -> Vec<f64> {
    let mut out = vec![0.0; dim * dim];
    for i in 0..dim {
        for k in 0..dim {
            let aik = a[i * dim + k];
            if aik == 0.0 {
                continue;
            }
            for j in 0..dim {
                out[i * dim + j] += aik * b[k * dim + j];
            }
        }
    }
    out
}

/// The Frechet distance between two Gaussians:
/// `|mu1 - mu2|^2 + tr(S1) + tr(S2) - 2 tr((S1^1/2 S2 S1^1/2)^1/2)`, the last trace
/// being `tr((S1 S2)^1/2)` computed through symmetric square roots only. Never
/// negative (rounding is clamped). None when the dimensions differ.
pub fn frechet_distance(a: &Gaussian, b: &Gaussian) -> Option<f64> {
    let dim = a.dim();
    if b.dim() != dim {
        return None;
    }
    let mean: f64 = a
        .mean
        .iter()
        .zip(&b.mean)
        .map(|(x, y)| (x - y).powi(2))
        .sum();
    let trace = |m: &[f64]| (0..dim).map(|i| m[i * dim + i]).sum::<f64>();
    let root_a = symmetric_sqrt(&a.covariance, dim);
    let mut middle = multiply(&multiply(&root_a, &b.covariance, dim), &root_a, dim);
    // Symmetrise against rounding before the eigen-decomposition.
    for i in 0..dim {
        for j in i + 1..dim {
            let m = 0.5 * (middle[i * dim + j] + middle[j * dim + i]);
            middle[i * dim + j] = m;
            middle[j * dim + i] = m;
        }
    }
    let (values, _) = symmetric_eigen(&middle, dim);
    let cross: f64 = values.iter().map(|&l| l.max(0.0).sqrt()).sum();
    Some((mean + trace(&a.covariance) + trace(&b.covariance) - 2.0 * cross).max(0.0))
}

/// Per-feature z-scoring with a reference set's mean and standard deviation (as
/// Bailando normalises before FID); a feature that never varies in the reference is
/// only centred.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Standardiser {
    pub mean: Vec<f64>,
    pub deviation: Vec<f64>,
}

impl Standardiser {
    pub fn fit(reference: &[Vec<f64>]) -> Option<Standardiser> {
        let dim = reference.first()?.len();
        let n = reference.len() as f64;
        let mean: Vec<f64> = (0..dim)
            .map(|i| reference.iter().map(|r| r[i]).sum::<f64>() / n)
            .collect();
        let deviation = (0..dim)
            .map(|i| {
                let variance = reference
                    .iter()
                    .map(|r| (r[i] - mean[i]).powi(2))
                    .sum::<f64>()
                    / n;
                let sd = variance.sqrt();
                if sd > 1e-9 {
                    sd
                } else {
                    1.0
                }
            })
            .collect();
        Some(Standardiser { mean, deviation })
    }

    pub fn apply(&self, features: &[f64]) -> Vec<f64> {
        features
            .iter()
            .zip(self.mean.iter().zip(&self.deviation))
            .map(|(x, (m, s))| (x - m) / s)
            .collect()
    }
}

/// The mean Euclidean distance over all pairs of feature vectors (Div); None for fewer
/// than two.
pub fn diversity(features: &[Vec<f64>]) -> Option<f64> {
    if features.len() < 2 {
        return None;
    }
    let mut sum = 0.0;
    let mut pairs = 0usize;
    for (i, a) in features.iter().enumerate() {
        for b in &features[i + 1..] {
            sum += a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
                .sqrt();
            pairs += 1;
        }
    }
    Some(sum / pairs as f64)
}

/// The features of every segment of a clip.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SegmentFeatures {
    pub kinetic: Vec<Vec<f64>>,
    pub geometric: Vec<Vec<f64>>,
    /// PFC of each segment.
    pub foot_contact: Vec<f64>,
}

impl SegmentFeatures {
    /// Cuts `clip` by `segmentation` and measures each segment in the scale of
    /// `body_size`.
    pub fn of_clip(
        clip: &Clip,
        body_size: f64,
        segmentation: &Segmentation,
        limits: &GeometricThresholds,
    ) -> SegmentFeatures {
        let motion = BodyMotion::new(clip, body_size);
        let mut out = SegmentFeatures::default();
        for range in segmentation.segments(clip.frames(), clip.frame_time) {
            out.kinetic.push(kinetic_features(&motion, range.clone()));
            out.geometric
                .push(geometric_features(&motion, range.clone(), limits));
            out.foot_contact.push(foot_contact_score(&motion, range));
        }
        out
    }

    pub fn extend(&mut self, other: SegmentFeatures) {
        self.kinetic.extend(other.kinetic);
        self.geometric.extend(other.geometric);
        self.foot_contact.extend(other.foot_contact);
    }

    pub fn len(&self) -> usize {
        self.kinetic.len()
    }

    pub fn is_empty(&self) -> bool {
        self.kinetic.is_empty()
    }

    /// The mean PFC over segments (None for no segments).
    pub fn mean_foot_contact(&self) -> Option<f64> {
        if self.foot_contact.is_empty() {
            None
        } else {
            Some(self.foot_contact.iter().sum::<f64>() / self.foot_contact.len() as f64)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use choreo_motion::synthetic::{self, walking_clip};
    use glam::DQuat;

    fn close(a: f64, b: f64, tolerance: f64) -> bool {
        (a - b).abs() <= tolerance
    }

    #[test]
    fn segments_of_fixed_length_with_a_hop() {
        let s = Segmentation::default();
        let dt = 1.0 / 30.0;
        assert_eq!(
            s.segments(100, dt),
            std::iter::once(0..100).collect::<Vec<_>>()
        );
        assert_eq!(
            s.segments(150, dt),
            std::iter::once(0..150).collect::<Vec<_>>()
        );
        assert_eq!(s.segments(180, dt), vec![0..150, 15..165, 30..180]);
        assert!(s.segments(2, dt).is_empty());
    }

    #[test]
    fn frechet_distance_of_known_gaussians() {
        // One dimension: (m1 - m2)^2 + (s1 - s2)^2.
        let a = Gaussian {
            mean: vec![1.0],
            covariance: vec![4.0],
        };
        let b = Gaussian {
            mean: vec![-2.0],
            covariance: vec![9.0],
        };
        assert!(close(frechet_distance(&a, &b).unwrap(), 9.0 + 1.0, 1e-12));
        // Diagonal covariances: the sum over dimensions.
        let a = Gaussian {
            mean: vec![0.0, 0.0],
            covariance: vec![1.0, 0.0, 0.0, 4.0],
        };
        let b = Gaussian {
            mean: vec![3.0, 4.0],
            covariance: vec![9.0, 0.0, 0.0, 1.0],
        };
        assert!(close(
            frechet_distance(&a, &b).unwrap(),
            25.0 + 4.0 + 1.0,
            1e-9
        ));
        // A Gaussian against itself, with a full covariance: zero.
        let samples: Vec<Vec<f64>> = (0..40)
            .map(|i| {
                let t = i as f64;
                vec![t.sin(), (1.3 * t).cos() + 0.5 * t.sin(), 0.1 * t]
            })
            .collect();
        let g = Gaussian::fit(&samples).unwrap();
        assert!(frechet_distance(&g, &g).unwrap() < 1e-9);
        // Rotated covariances of the same spectrum, same mean: still the trace formula.
        // S1 = diag(4, 1), S2 = R S1 R^T with R a quarter turn = diag(1, 4):
        // tr(S1) + tr(S2) - 2 tr((S1 S2)^1/2) = 10 - 2 * (2 + 2) = 2.
        let a = Gaussian {
            mean: vec![0.0, 0.0],
            covariance: vec![4.0, 0.0, 0.0, 1.0],
        };
        let b = Gaussian {
            mean: vec![0.0, 0.0],
            covariance: vec![1.0, 0.0, 0.0, 4.0],
        };
        assert!(close(frechet_distance(&a, &b).unwrap(), 2.0, 1e-9));
    }

    #[test]
    fn matrix_square_root_squares_back() {
        let m = [4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0];
        let r = symmetric_sqrt(&m, 3);
        let back = multiply(&r, &r, 3);
        for (x, y) in back.iter().zip(&m) {
            assert!(close(*x, *y, 1e-10), "{back:?} != {m:?}");
        }
    }

    #[test]
    fn diversity_by_hand() {
        let features = vec![vec![0.0, 0.0], vec![3.0, 4.0], vec![0.0, 4.0]];
        // Pairs: 5, 4, 3.
        assert!(close(diversity(&features).unwrap(), 4.0, 1e-12));
        assert_eq!(diversity(&features[..1]), None);
        let standard = Standardiser::fit(&features).unwrap();
        let z: Vec<Vec<f64>> = features.iter().map(|f| standard.apply(f)).collect();
        let mean0: f64 = z.iter().map(|f| f[0]).sum::<f64>() / 3.0;
        assert!(mean0.abs() < 1e-12);
    }

    /// A clip whose every joint moves in a straight line at `velocity` (cm a frame).
    fn gliding_clip(velocity: DVec3, frames: usize) -> Clip {
        let mut clip = walking_clip(frames, 0.0);
        let rest = Pose::rest(&clip.skeleton);
        for (t, pose) in clip.poses.iter_mut().enumerate() {
            *pose = rest.clone();
            pose.root_position += velocity * t as f64;
        }
        clip
    }

    #[test]
    fn kinetic_features_of_a_glide() {
        // 1.7 cm a frame at 30 fps on a figure of height h: speed 51 / h per second.
        let clip = gliding_clip(DVec3::new(1.7, 0.0, 0.0), 60);
        let h = clip.body_size();
        let motion = BodyMotion::new(&clip, h);
        let features = kinetic_features(&motion, 0..60);
        let speed = 1.7 * 30.0 / h;
        assert_eq!(features.len(), 3 * clip.skeleton.len());
        for joint in features.chunks(3) {
            assert!(close(joint[0], speed * speed, 1e-9), "{joint:?}");
            assert!(joint[1].abs() < 1e-12 && joint[2].abs() < 1e-9);
        }
        // The same glide on a skeleton in metres: the same features.
        let mut metres = clip.clone();
        let mut joints = metres.skeleton.clone().into_joints();
        for joint in &mut joints {
            joint.offset *= 0.01;
        }
        metres.skeleton = Skeleton::new(joints).unwrap();
        for pose in &mut metres.poses {
            pose.root_position *= 0.01;
        }
        let in_metres = kinetic_features(&BodyMotion::new(&metres, metres.body_size()), 0..60);
        for (a, b) in features.iter().zip(&in_metres) {
            assert!(close(*a, *b, 1e-9));
        }
    }

    #[test]
    fn geometric_relations_of_known_poses() {
        let skeleton = synthetic::skeleton();
        let mut clip = walking_clip(10, 0.0);
        let mut pose = Pose::rest(&skeleton);
        // Right arm raised straight up (the shoulder turned by pi about Z), left knee bent.
        let joint = |name: &str| skeleton.index_of(name).unwrap();
        pose.rotations[joint("r_shoulder")] = DQuat::from_rotation_z(-std::f64::consts::PI);
        pose.rotations[joint("l_knee")] = DQuat::from_rotation_x(1.2);
        clip.poses = vec![pose; 10];
        let motion = BodyMotion::new(&clip, clip.body_size());
        let features = geometric_features(&motion, 0..10, &GeometricThresholds::default());
        let value =
            |name: &str| features[GEOMETRIC_FEATURES.iter().position(|n| *n == name).unwrap()];
        assert_eq!(value("r_hand_above_head"), 1.0);
        assert_eq!(value("l_hand_above_head"), 0.0);
        assert_eq!(value("r_hand_above_shoulder"), 1.0);
        assert_eq!(value("l_knee_bent"), 1.0);
        assert_eq!(value("r_knee_bent"), 0.0);
        assert_eq!(value("l_foot_raised"), 1.0);
        assert_eq!(value("body_travels"), 0.0);
        assert_eq!(value("l_hand_fast"), 0.0);
    }

    #[test]
    fn held_pose_by_hand() {
        let clip = walking_clip(60, 0.0);
        let mut poses = clip.poses.clone();
        // Frames 10..=40 hold frame 10: 30 steps of no change.
        for t in 11..=40 {
            poses[t] = poses[10].clone();
        }
        let held = longest_hold_s(&poses, 1.0 / 30.0, 0.1);
        assert!(close(held, 1.0, 1e-12), "{held}");
        assert_eq!(longest_hold_s(&clip.poses, 1.0 / 30.0, 0.1), 0.0);
    }

    #[test]
    fn sliding_feet_under_an_accelerating_root_score_worse() {
        // A plie: the root bobs up and down (accelerating upwards half the time) over
        // feet that stay where they are: every foot is planted, PFC 0.
        let walk = walking_clip(150, 0.0);
        let rest = Pose::rest(&walk.skeleton);
        let h = walk.body_size();
        let bobbing = |glide: f64| {
            let mut clip = walk.clone();
            for (t, pose) in clip.poses.iter_mut().enumerate() {
                *pose = rest.clone();
                pose.root_position.y += 5.0 * (t as f64 / 8.0).sin();
                pose.root_position.x += glide * t as f64;
            }
            clip
        };
        let planted = foot_contact_score(&BodyMotion::new(&bobbing(0.0), h), 0..150);
        assert_eq!(planted, 0.0);
        // The same bob while both feet slide at a constant 2 cm a frame (60 cm/s).
        let sliding = foot_contact_score(&BodyMotion::new(&bobbing(2.0), h), 0..150);
        // Speeds 60 / h per second on both feet; the mean of a / max a over the bob is
        // about 1/pi for the upward half only (a clamped |sin|), so PFC near
        // (60 / h)^2 / pi.
        let speed = 60.0 / h;
        assert!(
            sliding > 0.2 * speed * speed && sliding < 0.5 * speed * speed,
            "{sliding}"
        );
        // No acceleration at all: zero.
        let glide = gliding_clip(DVec3::new(2.0, 0.0, 0.0), 60);
        assert_eq!(foot_contact_score(&BodyMotion::new(&glide, h), 0..60), 0.0);
    }
}
