//! The mean of the K best paths.

use super::GraphTweener;
use crate::graph_search::GraphPath;
use choreo_motion::quat::{align_to, exp_map, log_map, slerp};
use choreo_motion::Pose;
use glam::DVec3;

impl GraphTweener {
    /// Per frame and leg, planted where the paths that have the foot planted there
    /// weigh at least half the mean.
    pub(super) fn mean_contacts(&self, paths: &[(GraphPath, f64)]) -> Vec<Vec<bool>> {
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
}

/// Each path's weight against the best of `paths`: `exp(-(cost - least cost) /
/// temperature)`, costs in the corpus's successor units (1 for the best path). Sampling
/// draws by these at temperature 1; the mean averages by them, normalised.
pub(super) fn cost_weights(paths: &[GraphPath], temperature: f64) -> Vec<f64> {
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
pub(super) fn resample(motion: &[Pose], count: usize) -> Vec<Pose> {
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
