//! Smoothing jarring boundaries: each is replaced by a tween between the frames on
//! either side of a window around it.

use crate::corpus::Tweening;
use crate::error::{Result, TweenError};
use crate::graph_tween::GraphTweener;
use crate::tween::{TweenRequest, Tweener};
use choreo_motion::inbetween::{Inbetween, InbetweenError, Window};
use choreo_motion::{largest_step, Clip, Pose};

/// The most frames a window grows to on each side when its size is free.
pub const MAX_HALF_WINDOW: usize = 45;

/// A tweening method as smoothing uses it ([`crate::corpus::Tweening::smoothing_method`]):
/// a motion graph's tween, where its largest step would exceed the corpus's 99th
/// percentile of per-frame change, is the gentler of its fallbacks
/// ([`GraphTweener::tween_gentle`]), so that a window can come within the percentile;
/// a per-joint model tweens as it does elsewhere.
pub struct SmoothingMethod<'a>(pub &'a Tweening);

impl Inbetween for SmoothingMethod<'_> {
    fn name(&self) -> &str {
        self.0.as_method().name()
    }

    fn inbetween(&self, window: &Window) -> std::result::Result<Vec<Pose>, InbetweenError> {
        match self.0 {
            Tweening::Graph(t) => smoothing_tween(t, window, None),
            Tweening::PerJoint(t) => t.inbetween(window),
        }
    }
}

/// A motion graph's in-between of `window` as smoothing makes it: its tween kept within
/// the corpus's 99th percentile of per-frame change (at the window's rate) where a
/// fallback allows ([`GraphTweener::tween_gentle`]), its path drawn with `sample_seed`
/// when there is one. `choreo smooth` and the commands that smooth use it through
/// [`SmoothingMethod`], `choreo eval variation` through
/// [`crate::method::learn_smoothing_method`].
pub fn smoothing_tween(
    tweener: &GraphTweener,
    window: &Window,
    sample_seed: Option<u64>,
) -> std::result::Result<Vec<Pose>, InbetweenError> {
    let graph = &tweener.graph;
    let largest_step = graph.frame_change_p99 * window.frame_time / graph.frame_time;
    let n = window.transition_frames;
    let tween = tweener
        .tween_gentle(&TweenRequest::for_window(window, sample_seed), largest_step)
        .map_err(|error| InbetweenError::Method(Box::new(error)))?;
    Ok(tween.poses[1..=n].to_vec())
}

/// One boundary's jump before and after.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BoundaryReport {
    /// The frame whose change from the one before is the jump.
    pub frame: usize,
    /// Largest joint angle change (radians) between two frames of the replaced window
    /// before smoothing (the boundary's jump, or a larger one nearby).
    pub before: f64,
    /// Largest joint angle change over the replaced window after smoothing.
    pub after: f64,
    /// The corpus's 99th percentile of per-frame change at the clip's frame time.
    pub threshold: f64,
    /// Frames replaced: `first..=last` (never empty).
    pub first: usize,
    pub last: usize,
    /// Later boundaries that fell inside this window (or at its end, where the tween
    /// joins the clip), smoothed by the same tween.
    pub merged: Vec<usize>,
}

/// What became of the boundaries a smoothing considered: smoothed by a tween of their
/// own (one report each), merged into an earlier boundary's tween, or left as they were
/// (no jump a tween would soften).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BoundaryOutcomes {
    pub smoothed: usize,
    pub merged: usize,
    pub left: usize,
}

impl BoundaryOutcomes {
    /// The outcomes of `considered` boundaries smoothed with `reports`.
    pub fn of(considered: usize, reports: &[BoundaryReport]) -> BoundaryOutcomes {
        let merged: usize = reports.iter().map(|r| r.merged.len()).sum();
        BoundaryOutcomes {
            smoothed: reports.len(),
            merged,
            left: considered.saturating_sub(reports.len() + merged),
        }
    }
}

/// The root's horizontal speed from frame `i - 1` to frame `i` (units a second).
pub fn root_speed(clip: &Clip, i: usize) -> f64 {
    let step = clip.poses[i].root_position - clip.poses[i - 1].root_position;
    step.with_y(0.0).length() / clip.frame_time
}

/// The `q` quantile of the root's horizontal speed over every step of `clips` (units a
/// second; 0 for clips of one frame).
pub fn root_speed_quantile(clips: &[Clip], q: f64) -> f64 {
    let mut speeds: Vec<f64> = clips
        .iter()
        .flat_map(|c| (1..c.frames()).map(move |i| root_speed(c, i)))
        .collect();
    if speeds.is_empty() {
        return 0.0;
    }
    speeds.sort_by(f64::total_cmp);
    speeds[((speeds.len() - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize]
}

/// The root's fastest horizontal speed over the steps into, across and out of a
/// boundary's replaced frames (units a second).
pub fn fastest_root_speed(clip: &Clip, report: &BoundaryReport) -> f64 {
    (report.first.max(1)..=(report.last + 1).min(clip.frames() - 1))
        .map(|i| root_speed(clip, i))
        .fold(0.0, f64::max)
}

/// The boundaries of a clip without a map: its seams ([`crate::seams`]) against the
/// model's corpus.
pub fn detect_boundaries(tweener: &Tweener, clip: &Clip) -> Vec<usize> {
    detect_boundaries_at(tweener.model.frame_change_p99, clip)
}

/// The boundaries of a clip without a map against a corpus whose 99th percentile of
/// per-frame joint change is `change_p99` (radians per second), for any method: the
/// clip's seams, never its own quick moves ([`crate::seams::find_seams`]).
pub fn detect_boundaries_at(change_p99: f64, clip: &Clip) -> Vec<usize> {
    crate::seams::find_seams(change_p99, clip)
        .into_iter()
        .map(|seam| seam.frame)
        .collect()
}

/// Smooths `clip` at `boundaries` (frame indices; `None` detects them). `half_window`
/// fixes the frames replaced on each side; `None` grows it until the window's largest
/// per-frame change is within the corpus's 99th percentile (or [`MAX_HALF_WINDOW`]).
/// A boundary inside an earlier window is listed in that window's
/// [`BoundaryReport::merged`]; one whose jump is already within the 99th percentile and
/// whose tween would change no more gently than the frames it replaces (a new run that
/// continues smoothly) is left as it is and has no report.
pub fn smooth(
    tweener: &Tweener,
    clip: &Clip,
    boundaries: Option<&[usize]>,
    half_window: Option<usize>,
) -> Result<(Clip, Vec<BoundaryReport>)> {
    let boundaries = match boundaries {
        Some(b) => b.to_vec(),
        None => detect_boundaries(tweener, clip),
    };
    smooth_with(
        tweener,
        tweener.model.frame_change_p99,
        clip,
        &boundaries,
        half_window,
    )
}

/// As [`smooth`], with any in-betweening `method` making the replaced frames, at the
/// given `boundaries`. `change_p99` is the corpus's 99th percentile of per-frame joint
/// change in radians per second: a free window grows until it is within it.
pub fn smooth_with(
    method: &dyn Inbetween,
    change_p99: f64,
    clip: &Clip,
    boundaries: &[usize],
    half_window: Option<usize>,
) -> Result<(Clip, Vec<BoundaryReport>)> {
    if clip.frames() < 3 {
        return Err(TweenError::InvalidParameter(format!(
            "clip {} has {} frames; smoothing needs 3 or more",
            clip.name,
            clip.frames()
        )));
    }
    let mut boundaries = boundaries.to_vec();
    boundaries.sort_unstable();
    boundaries.dedup();
    if let Some(&bad) = boundaries.iter().find(|&&b| b == 0 || b >= clip.frames()) {
        return Err(TweenError::InvalidParameter(format!(
            "boundary {bad} is not between two frames of {} (expected 1 to {}, both included)",
            clip.name,
            clip.frames() - 1
        )));
    }
    let threshold = change_p99 * clip.frame_time;
    let mut out = clip.clone();
    let mut reports: Vec<BoundaryReport> = Vec::new();
    let mut done_until = 0usize; // frames before this are settled
    let last_frame = clip.frames() - 1;
    for (i, &b) in boundaries.iter().enumerate() {
        if b <= done_until {
            // Inside an earlier window, or the frame its tween ends on.
            if let Some(report) = reports.last_mut() {
                report.merged.push(b);
            }
            continue;
        }
        let jump = clip.poses[b - 1].largest_joint_change(&clip.poses[b]);
        let next = boundaries.get(i + 1).copied();
        let sizes: Vec<usize> = match half_window {
            Some(k) => vec![k.max(1)],
            None => (2..=MAX_HALF_WINDOW).collect(),
        };
        let mut best: Option<(f64, usize, usize, Vec<Pose>)> = None;
        for k in sizes {
            // Keep frames ..=left and right.. ; the tween replaces those between.
            let left = (b - 1).saturating_sub(k).max(done_until.saturating_sub(1));
            let mut right = (b + k).min(last_frame);
            if let Some(n) = next {
                // Leave the next boundary's own window some room unless it merges.
                if n > b && n <= right && half_window.is_some() {
                    right = right.max(n.min(last_frame));
                }
            }

            let frames = right - left - 1;
            let between = method.inbetween(&Window {
                skeleton: &out.skeleton,
                frame_time: out.frame_time,
                context: crate::context_before(&out.poses, left),
                target: &out.poses[right],
                transition_frames: frames,
            })?;
            if between.len() != frames {
                return Err(TweenError::InvalidParameter(format!(
                    "{} made {} frames where {frames} were asked",
                    method.name(),
                    between.len()
                )));
            }
            // The replaced span, both kept ends included.
            let mut poses = Vec::with_capacity(frames + 2);
            poses.push(out.poses[left].clone());
            poses.extend(between);
            poses.push(out.poses[right].clone());
            let after = largest_step(&poses);
            let better = best.as_ref().is_none_or(|(a, ..)| after < *a);
            if better {
                best = Some((after, left, right, poses));
            }
            if after <= threshold || (left == 0 && right == last_frame) {
                break;
            }
        }
        if let Some((after, left, right, poses)) = best {
            let unsmoothed = largest_step(&out.poses[left..=right]);
            if jump <= threshold && after >= unsmoothed {
                continue; // no jump, and the tween would not move more gently
            }
            for (offset, pose) in poses.into_iter().enumerate() {
                out.poses[left + offset] = pose;
            }
            reports.push(BoundaryReport {
                frame: b,
                before: unsmoothed.max(jump),
                after,
                threshold,
                first: left + 1,
                last: right - 1,
                merged: Vec::new(),
            });
            done_until = right;
        }
    }
    Ok((out, reports))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_considered_boundary_has_one_outcome() {
        let report = |frame, merged: Vec<usize>| BoundaryReport {
            frame,
            before: 0.5,
            after: 0.1,
            threshold: 0.2,
            first: frame - 2,
            last: frame + 2,
            merged,
        };
        let reports = [report(10, vec![12]), report(40, vec![])];
        let outcomes = BoundaryOutcomes::of(5, &reports);
        assert_eq!(
            outcomes,
            BoundaryOutcomes {
                smoothed: 2,
                merged: 1,
                left: 2
            }
        );
        assert_eq!(BoundaryOutcomes::of(0, &[]).left, 0);
    }
}
