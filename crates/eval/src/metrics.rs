//! The LAFAN1 accuracy metrics, over the transition frames in global space:
//! L2Q (global quaternions), L2P (z-scored global positions) and NPSS (normalised
//! power spectrum similarity).
//!
//! Each function takes the ground truth and the prediction frame by frame
//! (`frames[t][joint]`). L2Q and L2P are the per-frame L2 norm over all joints'
//! components, averaged over frames; averaged again over windows by the caller (all
//! windows of one length have the same number of frames, so that is the mean over
//! all frames). NPSS is a power-weighted average over every (window, dimension)
//! pair, so it is accumulated with [`NpssAccumulator`].

use glam::{DQuat, DVec3, DVec4};

/// Per-frame L2 norm over all joints' global quaternion components, averaged over
/// frames. Each predicted quaternion is first put in the ground truth's hemisphere
/// (`q` and `-q` are one rotation); the official LAFAN1 code does not do this, later
/// work does, and so do we.
pub fn l2q(truth: &[Vec<DQuat>], predicted: &[Vec<DQuat>]) -> f64 {
    mean(truth.iter().zip(predicted).map(|(gt, pr)| {
        gt.iter()
            .zip(pr)
            .map(|(&g, &p)| {
                let p = choreo_motion::quat::align_to(p, g);
                (DVec4::from(p) - DVec4::from(g)).length_squared()
            })
            .sum::<f64>()
            .sqrt()
    }))
}

/// Per-coordinate statistics of global positions (one mean and one standard deviation
/// per joint and axis), learned from the training windows.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PositionStatistics {
    pub mean: Vec<DVec3>,
    pub std: Vec<DVec3>,
}

impl PositionStatistics {
    /// Mean and standard deviation per coordinate over `frames[t][joint]`. A
    /// deviation below `floor` (a coordinate that never moves) is raised to `floor`
    /// so that z-scores stay finite.
    pub fn from_frames<'a>(
        frames: impl IntoIterator<Item = &'a Vec<DVec3>>,
        floor: f64,
    ) -> Option<Self> {
        let mut count = 0usize;
        let mut sum: Vec<DVec3> = Vec::new();
        let mut sum_squares: Vec<DVec3> = Vec::new();
        for frame in frames {
            if sum.is_empty() {
                sum = vec![DVec3::ZERO; frame.len()];
                sum_squares = vec![DVec3::ZERO; frame.len()];
            }
            if frame.len() != sum.len() {
                return None;
            }
            for ((s, s2), p) in sum.iter_mut().zip(&mut sum_squares).zip(frame) {
                *s += *p;
                *s2 += *p * *p;
            }
            count += 1;
        }
        if count == 0 {
            return None;
        }
        let n = count as f64;
        let mean: Vec<DVec3> = sum.iter().map(|s| *s / n).collect();
        let std = sum_squares
            .iter()
            .zip(&mean)
            .map(|(s2, m)| {
                let variance = (*s2 / n - *m * *m).max(DVec3::ZERO);
                DVec3::new(variance.x.sqrt(), variance.y.sqrt(), variance.z.sqrt())
                    .max(DVec3::splat(floor))
            })
            .collect();
        Some(PositionStatistics { mean, std })
    }
}

/// Per-frame L2 norm over all joints' global position coordinates, each coordinate
/// z-scored with the training statistics, averaged over frames.
pub fn l2p(truth: &[Vec<DVec3>], predicted: &[Vec<DVec3>], statistics: &PositionStatistics) -> f64 {
    mean(truth.iter().zip(predicted).map(|(gt, pr)| {
        gt.iter()
            .zip(pr)
            .zip(statistics.mean.iter().zip(&statistics.std))
            .map(|((&g, &p), (&m, &s))| (((p - m) - (g - m)) / s).length_squared())
            .sum::<f64>()
            .sqrt()
    }))
}

/// The power spectrum of a real sequence: |X_k|^2 for k = 0..N-1, by a direct DFT
/// (N is a transition's length, a few dozen frames at most).
pub fn power_spectrum(signal: &[f64]) -> Vec<f64> {
    let n = signal.len();
    // The n twiddle factors once; k*t is reduced mod n to index them.
    let twiddles: Vec<(f64, f64)> = (0..n)
        .map(|m| {
            let phase = -2.0 * std::f64::consts::PI * m as f64 / n as f64;
            (phase.cos(), phase.sin())
        })
        .collect();
    (0..n)
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for (t, &x) in signal.iter().enumerate() {
                let (cos, sin) = twiddles[(k * t) % n];
                re += x * cos;
                im += x * sin;
            }
            re * re + im * im
        })
        .collect()
}

/// Accumulates NPSS over windows: per dimension, the power spectrum over time,
/// normalised to sum 1, accumulated, and the L1 distance between the ground truth's
/// and the prediction's cumulative curves; averaged over all (window, dimension)
/// pairs with weights equal to the ground truth's total power.
#[derive(Debug, Clone, Copy, Default)]
pub struct NpssAccumulator {
    weighted_distance: f64,
    total_weight: f64,
}

impl NpssAccumulator {
    /// Adds one window: `truth[t][d]` and `predicted[t][d]`, frames by dimensions.
    /// A dimension whose ground truth has no power carries no weight. A predicted
    /// dimension with no power has an all-zero cumulative curve.
    pub fn add(&mut self, truth: &[Vec<f64>], predicted: &[Vec<f64>]) {
        self.add_grouped(truth, predicted, 1, &mut []);
    }

    /// As [`NpssAccumulator::add`], also adding each dimension `d` to `groups[d /
    /// group_size]` (each joint's NPSS: its quaternion's four dimensions), every
    /// dimension's spectra computed once for both.
    pub fn add_grouped(
        &mut self,
        truth: &[Vec<f64>],
        predicted: &[Vec<f64>],
        group_size: usize,
        groups: &mut [NpssAccumulator],
    ) {
        let dimensions = truth.first().map_or(0, Vec::len);
        for d in 0..dimensions {
            let gt: Vec<f64> = truth.iter().map(|frame| frame[d]).collect();
            let pr: Vec<f64> = predicted.iter().map(|frame| frame[d]).collect();
            let gt_power = power_spectrum(&gt);
            let pr_power = power_spectrum(&pr);
            let gt_total: f64 = gt_power.iter().sum();
            let pr_total: f64 = pr_power.iter().sum();
            if gt_total <= 0.0 {
                continue;
            }
            let (mut gt_cumulative, mut pr_cumulative, mut distance) = (0.0, 0.0, 0.0);
            for (g, p) in gt_power.iter().zip(&pr_power) {
                gt_cumulative += g / gt_total;
                if pr_total > 0.0 {
                    pr_cumulative += p / pr_total;
                }
                distance += (gt_cumulative - pr_cumulative).abs();
            }
            self.weighted_distance += gt_total * distance;
            self.total_weight += gt_total;
            if let Some(group) = groups.get_mut(d / group_size.max(1)) {
                group.weighted_distance += gt_total * distance;
                group.total_weight += gt_total;
            }
        }
    }

    /// Adds what `other` accumulated (a window measured on its own, then pooled).
    pub fn merge(&mut self, other: &NpssAccumulator) {
        self.weighted_distance += other.weighted_distance;
        self.total_weight += other.total_weight;
    }

    /// The power-weighted mean distance (0 when nothing was added).
    pub fn value(&self) -> f64 {
        if self.total_weight > 0.0 {
            self.weighted_distance / self.total_weight
        } else {
            0.0
        }
    }
}

/// NPSS of one window (frames by dimensions).
pub fn npss(truth: &[Vec<f64>], predicted: &[Vec<f64>]) -> f64 {
    let mut accumulator = NpssAccumulator::default();
    accumulator.add(truth, predicted);
    accumulator.value()
}

/// Flattens global quaternions to NPSS dimensions (4 per joint), each predicted
/// quaternion in the ground truth's hemisphere and the ground truth made
/// hemisphere-continuous over time first, so that sign flips are not read as motion.
pub fn quaternion_dimensions(
    truth: &[Vec<DQuat>],
    predicted: &[Vec<DQuat>],
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let joints = truth.first().map_or(0, Vec::len);
    let mut continuous: Vec<Vec<DQuat>> = truth.to_vec();
    for joint in 0..joints {
        for t in 1..continuous.len() {
            let previous = continuous[t - 1][joint];
            continuous[t][joint] = choreo_motion::quat::align_to(continuous[t][joint], previous);
        }
    }
    let flatten =
        |frame: &[DQuat]| -> Vec<f64> { frame.iter().flat_map(|q| q.to_array()).collect() };
    let gt: Vec<Vec<f64>> = continuous.iter().map(|f| flatten(f)).collect();
    let pr: Vec<Vec<f64>> = continuous
        .iter()
        .zip(predicted)
        .map(|(g, p)| {
            let aligned: Vec<DQuat> = g
                .iter()
                .zip(p)
                .map(|(&gq, &pq)| choreo_motion::quat::align_to(pq, gq))
                .collect();
            flatten(&aligned)
        })
        .collect();
    (gt, pr)
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, count) = values.fold((0.0, 0usize), |(s, c), v| (s + v, c + 1));
    if count == 0 {
        0.0
    } else {
        sum / count as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn column(values: &[f64]) -> Vec<Vec<f64>> {
        values.iter().map(|&v| vec![v]).collect()
    }

    #[test]
    fn l2q_identical_is_zero_and_sign_blind() {
        let frames = vec![vec![DQuat::from_rotation_y(0.4), DQuat::from_rotation_x(-1.0)]; 5];
        assert_eq!(l2q(&frames, &frames), 0.0);
        let negated: Vec<Vec<DQuat>> = frames
            .iter()
            .map(|f| f.iter().map(|&q| -q).collect())
            .collect();
        assert!(l2q(&frames, &negated) < 1e-15);
    }

    #[test]
    fn l2q_known_rotation_offset() {
        // Two joints, both turned by theta about Y against identity: each joint's
        // difference is (0, sin(theta/2), 0, cos(theta/2) - 1), of squared length
        // 2 - 2 cos(theta/2); the frame's norm is sqrt(2 (2 - 2 cos(theta/2))).
        // For theta = pi/2 that is sqrt(4 - 2 sqrt 2) = 1.0823922...
        let theta = std::f64::consts::FRAC_PI_2;
        let truth = vec![vec![DQuat::IDENTITY; 2]; 3];
        let predicted = vec![vec![DQuat::from_rotation_y(theta); 2]; 3];
        let expected = (4.0 - 2.0 * 2f64.sqrt()).sqrt();
        assert!((l2q(&truth, &predicted) - expected).abs() < 1e-12);
        assert!((expected - 1.082_392_2).abs() < 1e-7);
    }

    #[test]
    fn l2p_identical_is_zero_and_offset_is_known() {
        let statistics = PositionStatistics {
            mean: vec![DVec3::new(5.0, 90.0, 0.0); 4],
            std: vec![DVec3::new(2.0, 10.0, 4.0); 4],
        };
        let truth: Vec<Vec<DVec3>> = (0..6)
            .map(|t| {
                (0..4)
                    .map(|j| DVec3::new(t as f64, j as f64 * 20.0, 1.0))
                    .collect()
            })
            .collect();
        assert_eq!(l2p(&truth, &truth, &statistics), 0.0);
        // Every joint 3 units off in x (std 2): each contributes (3/2)^2 = 2.25, four
        // joints give sqrt(9) = 3 per frame.
        let shifted: Vec<Vec<DVec3>> = truth
            .iter()
            .map(|f| f.iter().map(|p| *p + DVec3::new(3.0, 0.0, 0.0)).collect())
            .collect();
        assert!((l2p(&truth, &shifted, &statistics) - 3.0).abs() < 1e-12);
        // Half the frames 8 off in z (std 4): frames give 4 or 0, the mean is 2.
        let half: Vec<Vec<DVec3>> = truth
            .iter()
            .enumerate()
            .map(|(t, f)| {
                f.iter()
                    .map(|p| *p + DVec3::new(0.0, 0.0, if t < 3 { 8.0 } else { 0.0 }))
                    .collect()
            })
            .collect();
        assert!((l2p(&truth, &half, &statistics) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn position_statistics_by_hand() {
        let frames = vec![
            vec![DVec3::new(1.0, 0.0, 2.0)],
            vec![DVec3::new(3.0, 0.0, 2.0)],
        ];
        let s = PositionStatistics::from_frames(&frames, 0.5).unwrap();
        assert_eq!(s.mean, vec![DVec3::new(2.0, 0.0, 2.0)]);
        // x varies by +-1 (std 1); y and z never move and take the floor.
        assert_eq!(s.std, vec![DVec3::new(1.0, 0.5, 0.5)]);
    }

    #[test]
    fn power_spectrum_by_hand() {
        // [0, 1, 0, -1] = sin(pi t / 2): X = [0, -2i, 0, 2i], power [0, 4, 0, 4].
        let p = power_spectrum(&[0.0, 1.0, 0.0, -1.0]);
        for (got, want) in p.iter().zip([0.0, 4.0, 0.0, 4.0]) {
            assert!((got - want).abs() < 1e-12, "{p:?}");
        }
    }

    #[test]
    fn npss_identical_is_zero() {
        let truth = vec![
            vec![0.3, 1.0],
            vec![0.5, -2.0],
            vec![0.1, 0.0],
            vec![0.9, 4.0],
        ];
        assert_eq!(npss(&truth, &truth), 0.0);
    }

    #[test]
    fn npss_tells_a_shift_in_time_from_one_in_amplitude() {
        let truth = column(&[0.0, 1.0, 0.0, -1.0]);
        // Shifted one frame in time (circularly): the same power spectrum, NPSS 0.
        let later = column(&[-1.0, 0.0, 1.0, 0.0]);
        assert!(npss(&truth, &later) < 1e-12);
        // Scaled in amplitude: the normalised spectrum is unchanged too.
        let louder = column(&[0.0, 3.0, 0.0, -3.0]);
        assert!(npss(&truth, &louder) < 1e-12);
        // Shifted in amplitude by +1: power [16, 4, 0, 4], normalised [2/3, 1/6, 0, 1/6],
        // cumulative [2/3, 5/6, 5/6, 1] against the truth's [0, 1/2, 1/2, 1]:
        // L1 = 2/3 + 1/3 + 1/3 + 0 = 4/3.
        let raised = column(&[1.0, 2.0, 1.0, 0.0]);
        assert!((npss(&truth, &raised) - 4.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn npss_frequency_change_and_power_weights() {
        // Over 8 frames, sin at bin 1 against sin at bin 2: normalised power
        // [0, .5, 0, 0, 0, 0, 0, .5] against [0, 0, .5, 0, 0, 0, .5, 0]; the
        // cumulative curves differ by .5 at bins 1 and 6: L1 = 1.
        let wave = |bin: f64, amplitude: f64| -> Vec<f64> {
            (0..8)
                .map(|t| amplitude * (2.0 * std::f64::consts::PI * bin * t as f64 / 8.0).sin())
                .collect()
        };
        let slow = wave(1.0, 1.0);
        let fast = wave(2.0, 1.0);
        assert!((npss(&column(&slow), &column(&fast)) - 1.0).abs() < 1e-12);
        // A second dimension, predicted exactly, with twice the amplitude (four times
        // the power): the weighted mean is (1 * 1 + 4 * 0) / 5 = 0.2.
        let big = wave(1.0, 2.0);
        let truth: Vec<Vec<f64>> = slow.iter().zip(&big).map(|(&a, &b)| vec![a, b]).collect();
        let predicted: Vec<Vec<f64>> = fast.iter().zip(&big).map(|(&a, &b)| vec![a, b]).collect();
        assert!((npss(&truth, &predicted) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn quaternion_dimensions_ignore_sign_flips() {
        let truth = vec![
            vec![DQuat::from_rotation_y(0.1)],
            vec![-DQuat::from_rotation_y(0.2)],
            vec![DQuat::from_rotation_y(0.3)],
        ];
        let predicted = vec![
            vec![-DQuat::from_rotation_y(0.1)],
            vec![DQuat::from_rotation_y(0.2)],
            vec![-DQuat::from_rotation_y(0.3)],
        ];
        let (gt, pr) = quaternion_dimensions(&truth, &predicted);
        assert_eq!(npss(&gt, &pr), 0.0);
        // The truth's w component stays positive after continuity.
        assert!(gt.iter().all(|f| f[3] > 0.0));
    }
}
