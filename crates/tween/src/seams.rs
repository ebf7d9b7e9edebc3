//! Seams in a clip without a map: frames where the pose jumps, told apart from the
//! clip's own quick moves.
//!
//! A seam (two runs of motion played one after the other) is a jump in *position*: the
//! joints' change into the frame is much larger than their changes in the frames
//! around it, which keep the speed of the dance on either side. A quick move (a
//! glissade, a beat, a foot pointed in a jump) moves one limb fast, perhaps in a single
//! frame, while the rest of the body carries on. So each joint's change into a frame
//! is compared with the clip's own changes of that joint: it is *out of range* when it
//! is above [`CLIP_FACTOR`] times the clip's own [`CLIP_QUANTILE`] quantile (seams are
//! rare, so this quantile is the clip's own motion, not its seams) and at least
//! [`RATIO`] times the joint's local speed (the median of its changes in the frames
//! around, which a fast sustained turn keeps high). A frame is a seam when it puts at
//! least [`MIN_JOINTS`] joints out of range at once and its largest joint change is
//! above the corpus's 99th percentile of per-frame change: an outlier against the clip
//! itself and against the corpus.
//!
//! On the authored corpus (`corpus/ballet`) no piece has a seam by this rule; on
//! variations of its pieces and of the CMU takes, the seams it finds and misses are
//! measured in `docs/evaluation.md`.

use choreo_motion::quat::angle_between;
use choreo_motion::stats::quantile;
use choreo_motion::Clip;

/// The seconds on each side of a frame whose changes give its local speed (at least two
/// frames on each side).
pub const LOCAL_SECONDS: f64 = 0.1;
/// The quantile of a joint's per-frame change that is the clip's own range for it
/// (seams are rarer than one frame in twenty).
pub const CLIP_QUANTILE: f64 = 0.95;
/// A joint is out of the clip's own range when its change is above this many times
/// that quantile.
pub const CLIP_FACTOR: f64 = 2.0;
/// The least change that can put a joint out of its range, as a fraction of the
/// corpus's 99th percentile of per-frame change (for joints the clip barely moves).
pub const CORPUS_FLOOR: f64 = 0.2;
/// A joint out of its range at a seam also changes at least this many times its local
/// speed (the median of its changes in the frames around).
pub const RATIO: f64 = 2.0;
/// A seam puts at least this many joints out of their range at once: a whole-pose
/// discontinuity, where the clip's own quick moves (a leg's beat, a foot's point) move
/// one limb.
pub const MIN_JOINTS: usize = 6;

/// A seam and its evidence.
#[derive(Debug, Clone, PartialEq)]
pub struct Seam {
    /// The frame whose change from the one before is the jump.
    pub frame: usize,
    /// The largest joint change into the frame (radians).
    pub jump: f64,
    /// The joints out of the clip's own range there.
    pub joints: Vec<usize>,
}

/// The seams of `clip` against a corpus whose 99th percentile of per-frame joint change
/// is `change_p99` radians per second, in frame order: frames whose largest joint change
/// is above the corpus's 99th percentile and that put at least [`MIN_JOINTS`] joints
/// out of the clip's own range.
pub fn find_seams(change_p99: f64, clip: &Clip) -> Vec<Seam> {
    candidates(change_p99, clip)
        .into_iter()
        .filter(|seam| seam.joints.len() >= MIN_JOINTS)
        .collect()
}

/// Every frame with a jump above the corpus's 99th percentile and a joint out of its
/// own range.
fn candidates(change_p99: f64, clip: &Clip) -> Vec<Seam> {
    let frames = clip.frames();
    if frames < 3 {
        return Vec::new();
    }
    let reach = ((LOCAL_SECONDS / clip.frame_time).round() as usize).max(2);
    let corpus_change = change_p99 * clip.frame_time;
    let steps = frames - 1;
    // out[i]: the joints out of their range on the step from frame i to i + 1.
    let mut out: Vec<Vec<usize>> = vec![Vec::new(); steps];
    for j in 0..clip.skeleton.len() {
        let changes: Vec<f64> = clip
            .poses
            .windows(2)
            .map(|w| angle_between(w[0].rotations[j], w[1].rotations[j]))
            .collect();
        let range = CLIP_FACTOR
            * quantile(changes.clone(), CLIP_QUANTILE)
                .unwrap_or(0.0)
                .max(CORPUS_FLOOR * corpus_change);
        for (i, &change) in changes.iter().enumerate() {
            if change <= range {
                continue;
            }
            let around: Vec<f64> = (i.saturating_sub(reach)..(i + reach + 1).min(steps))
                .filter(|&k| k != i)
                .map(|k| changes[k])
                .collect();
            if change >= RATIO * quantile(around, 0.5).unwrap_or(0.0) {
                out[i].push(j);
            }
        }
    }
    out.into_iter()
        .enumerate()
        .filter(|(_, joints)| !joints.is_empty())
        .map(|(i, joints)| Seam {
            frame: i + 1,
            jump: clip.poses[i].largest_joint_change(&clip.poses[i + 1]),
            joints,
        })
        .filter(|seam| seam.jump > corpus_change)
        .collect()
}
