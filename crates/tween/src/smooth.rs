//! Smoothing jarring boundaries: each is replaced by a tween between the frames on
//! either side of a window around it.

use crate::corpus::{counted, Tweening};
use crate::error::{Result, TweenError};
use crate::graph_tween::GraphTweener;
use crate::tween::{TweenRequest, Tweener};
use choreo_motion::inbetween::{Inbetween, InbetweenError, Window};
use choreo_motion::restore::OnSkeleton;
use choreo_motion::{largest_step, Clip, Pose};

/// The most frames a window grows to on each side when its size is free, at 30 fps: 1.5
/// s. At a higher rate the window grows to the same duration ([`free_half_windows`]).
pub const MAX_HALF_WINDOW: usize = 45;

/// The most frames a fixed window replaces on each side of a boundary: half of
/// [`crate::MAX_FRAMES_BETWEEN`], so that a window's tween is no longer than one
/// `choreo tween --frames` makes.
pub const MAX_FIXED_HALF_WINDOW: usize = crate::MAX_FRAMES_BETWEEN / 2;

/// The half-window sizes a free window tries, smallest first, at `frame_time` seconds a
/// frame: every size from 2 to [`MAX_HALF_WINDOW`] frames, and above a rate of 30 fps
/// the same durations as at 30 fps (so that a 120 fps clip's window can grow to 1.5 s,
/// not 0.375 s, where a large jump needs the time).
pub fn free_half_windows(frame_time: f64) -> Vec<usize> {
    let scale = (1.0 / (30.0 * frame_time)).max(1.0);
    let mut sizes: Vec<usize> = (2..=MAX_HALF_WINDOW)
        .chain((2..=MAX_HALF_WINDOW).map(|k| (k as f64 * scale).round() as usize))
        .collect();
    sizes.sort_unstable();
    sizes.dedup();
    sizes
}

/// A tweening method as smoothing uses it ([`crate::corpus::Tweening::smoothing_method`]):
/// a motion graph's tween, where its largest step would exceed the corpus's 99th
/// percentile of per-frame change, is the gentler of its fallbacks
/// ([`GraphTweener::tween_gentle`]), so that a window can come within the percentile;
/// a per-joint model tweens as it does elsewhere.
pub struct SmoothingMethod<'a> {
    pub tweening: &'a Tweening,
    /// A motion graph's path weight for these tweens (None: the tweener's own; see
    /// [`Tweening::smoothing_method_weighted`]).
    pub path_weight: Option<f64>,
}

impl Inbetween for SmoothingMethod<'_> {
    fn name(&self) -> &str {
        self.tweening.as_method().name()
    }

    fn inbetween(&self, window: &Window) -> std::result::Result<Vec<Pose>, InbetweenError> {
        match self.tweening {
            Tweening::Graph(t) => smoothing_tween(t, window, None, self.path_weight),
            Tweening::PerJoint(t) => t.inbetween(window),
        }
    }
}

/// A motion graph's in-between of `window` as smoothing makes it: its tween kept within
/// the corpus's 99th percentile of per-frame change (at the window's rate) where a
/// fallback allows ([`GraphTweener::tween_gentle`]), its path drawn with `sample_seed`
/// when there is one and weighted `path_weight` where given. `choreo smooth` and the
/// commands that smooth use it through [`SmoothingMethod`], `choreo eval variation`
/// through [`crate::method::learn_smoothing_method`].
pub fn smoothing_tween(
    tweener: &GraphTweener,
    window: &Window,
    sample_seed: Option<u64>,
    path_weight: Option<f64>,
) -> std::result::Result<Vec<Pose>, InbetweenError> {
    let graph = &tweener.graph;
    let largest_step = graph.frame_change_p99 * window.frame_time / graph.frame_time;
    let n = window.transition_frames;
    let options = tweener.options_with_path_weight(path_weight);
    let request = TweenRequest::for_window(window, sample_seed);
    let tween = tweener
        .tween_gentle_with(&request, largest_step, &options)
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

/// Boundaries in order, each once.
fn distinct(boundaries: &[usize]) -> Vec<usize> {
    let mut boundaries = boundaries.to_vec();
    boundaries.sort_unstable();
    boundaries.dedup();
    boundaries
}

/// What `choreo smooth` prints (and the studio shows): how many boundaries there were
/// (`considered`, in any order and each counted once; from a map when `from_map`, else
/// the seams found) and what became of each ([`BoundaryOutcomes`]), then one line per tween window with its jumps in
/// degrees against the corpus's p99 (`threshold`, radians a frame).
pub fn smoothing_summary(
    considered: &[usize],
    reports: &[BoundaryReport],
    threshold: f64,
    from_map: bool,
) -> String {
    let considered = distinct(considered);
    let BoundaryOutcomes {
        smoothed,
        merged,
        left: unchanged,
    } = BoundaryOutcomes::of(considered.len(), reports);
    let mut text = if from_map {
        format!(
            "{} in the map (as `choreo vary --report` counts them)",
            counted(considered.len(), "boundary", "boundaries")
        )
    } else {
        format!(
            "{} found (frames that put {} or more joints beyond the clip's own range of change at once, with a jump above the corpus p99)",
            counted(considered.len(), "seam", "seams"),
            crate::seams::MIN_JOINTS
        )
    };
    text.push_str(&format!(": {smoothed} smoothed by one tween each"));
    if merged > 0 {
        text.push_str(&format!(
            ", {merged} inside the window of an earlier one and smoothed by its tween"
        ));
    }
    if unchanged > 0 {
        text.push_str(&format!(
            ", {unchanged} with no jump above the corpus p99 that a tween would soften, left as they are"
        ));
    }
    text.push('\n');
    text.push_str(&format!(
        "jumps in degrees: the largest change between two frames of each window, before and after smoothing (corpus p99 {:.2})\n",
        threshold.to_degrees()
    ));
    for r in reports {
        let replaced = r.last + 1 - r.first;
        text.push_str(&format!(
            "frame {:>6}: before {:>7.2}  after {:>6.2}  ({}) frames {} to {} replaced ({})",
            r.frame,
            r.before.to_degrees(),
            r.after.to_degrees(),
            if r.after <= r.threshold {
                "within p99"
            } else {
                "above p99"
            },
            r.first,
            r.last,
            counted(replaced, "frame", "frames")
        ));
        if !r.merged.is_empty() {
            let list: Vec<String> = r.merged.iter().map(|b| b.to_string()).collect();
            text.push_str(&format!(
                "; also smooths the boundaries at {}",
                list.join(", ")
            ));
        }
        text.push('\n');
    }
    text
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
/// per-frame change is within the corpus's 99th percentile (or [`free_half_windows`]'s
/// largest), and re-tweens the previous window with it where that one leaves too
/// little room ([`smooth_with`]).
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

/// Refuses a clip too short to smooth (a tween needs a frame on either side of the
/// one it replaces), before any model is learned for it.
pub fn check_smoothable(clip: &Clip) -> Result<()> {
    if clip.frames() < 3 {
        return Err(TweenError::InvalidParameter(format!(
            "clip {} has {} frames; smoothing needs 3 or more",
            clip.name,
            clip.frames()
        )));
    }
    Ok(())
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
    check_smoothable(clip)?;
    if let Some(k) = half_window.filter(|k| !(1..=MAX_FIXED_HALF_WINDOW).contains(k)) {
        return Err(TweenError::InvalidParameter(format!(
            "window {k}: expected 1 to {MAX_FIXED_HALF_WINDOW} frames on each side of a boundary"
        )));
    }
    let boundaries = distinct(boundaries);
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
            Some(k) => vec![k],
            None => free_half_windows(clip.frame_time),
        };
        // The window's left end may not reach into the previous window (`floor`); where
        // that leaves no window within the percentile, the previous tween's frames are
        // re-tweened too, from its own kept left frame on.
        let settled = done_until.saturating_sub(1);
        let mut best = grow_window(
            method,
            &out,
            b,
            next,
            &sizes,
            settled,
            threshold,
            half_window.is_some(),
        )?;
        let previous_start = reports.last().map(|r| r.first.saturating_sub(1));
        if let (Some(floor), None, Some(squeezed)) = (previous_start, half_window, &best) {
            if squeezed.after > threshold && floor < settled {
                // Only the sizes whose left end passes `settled`: the others make the
                // windows already tried.
                let reaching: Vec<usize> = sizes
                    .iter()
                    .copied()
                    .filter(|&k| (b - 1).saturating_sub(k) < settled)
                    .collect();
                let reaching =
                    grow_window(method, &out, b, next, &reaching, floor, threshold, false)?;
                if let Some(wider) = reaching.filter(|w| w.after < squeezed.after) {
                    best = Some(wider);
                }
            }
        }
        if let Some(GrownWindow {
            after,
            left,
            right,
            poses,
        }) = best
        {
            let unsmoothed = largest_step(&out.poses[left..=right]);
            if jump <= threshold && after >= unsmoothed {
                continue; // no jump, and the tween would not move more gently
            }
            for (offset, pose) in poses.into_iter().enumerate() {
                out.poses[left + offset] = pose;
            }
            let mut report = BoundaryReport {
                frame: b,
                before: unsmoothed.max(jump),
                after,
                threshold,
                first: left + 1,
                last: right - 1,
                merged: Vec::new(),
            };
            match reports.last_mut() {
                // The tween replaced all of the previous window: one window for both.
                Some(previous) if left < previous.first => {
                    let previous = reports.pop().expect("a last report");
                    report.frame = previous.frame;
                    report.before = report.before.max(previous.before);
                    report.merged = previous.merged;
                    report.merged.push(b);
                }
                // It replaced the previous window's end: that window now ends at `left`.
                Some(previous) if left <= previous.last => previous.last = left,
                _ => {}
            }
            reports.push(report);
            done_until = right;
        }
    }
    Ok((out, reports))
}

/// What `choreo smooth` and the studio say of the skeleton a smoothed clip is written
/// on ([`on_original_skeleton`]); nothing when the input had only the main joints.
///
/// [`on_original_skeleton`]: choreo_motion::restore::on_original_skeleton
pub fn skeleton_note(original: &Clip, smoothed: &OnSkeleton) -> Option<String> {
    match smoothed {
        OnSkeleton::MainJointsOnly(_) => None,
        OnSkeleton::Original { restored, main_joints } => Some(format!(
            "kept the input's skeleton ({} joints): the {main_joints} main joints take the smoothed rotations, the others are interpolated across each replaced window",
            restored.skeleton.len()
        )),
        OnSkeleton::Unfaithful {
            edited,
            displacement,
        } => Some(format!(
            "written on the {} main joints: on the input's {} joints the smoothed joints would move by up to {:.3} of the body's size",
            edited.skeleton.len(),
            original.skeleton.len(),
            displacement / original.body_size()
        )),
    }
}

/// The frames each report's tween replaced, as [`choreo_motion::restore`] takes them.
pub fn replaced_frames(reports: &[BoundaryReport]) -> Vec<std::ops::Range<usize>> {
    reports.iter().map(|r| r.first..r.last + 1).collect()
}

/// A window's tween: the span from the kept left frame to the kept right frame.
struct GrownWindow {
    /// The span's largest per-frame change.
    after: f64,
    left: usize,
    right: usize,
    /// The span's poses, both kept ends included.
    poses: Vec<Pose>,
}

/// The gentlest window around boundary `b` of `out` that the sizes make (the first
/// within `threshold`, else the one of least largest step), its left end not before
/// frame `floor`.
#[allow(clippy::too_many_arguments)]
fn grow_window(
    method: &dyn Inbetween,
    out: &Clip,
    b: usize,
    next: Option<usize>,
    sizes: &[usize],
    floor: usize,
    threshold: f64,
    fixed: bool,
) -> Result<Option<GrownWindow>> {
    let last_frame = out.frames() - 1;
    let mut best: Option<GrownWindow> = None;
    for &k in sizes {
        // Keep frames ..=left and right.. ; the tween replaces those between.
        let left = (b - 1).saturating_sub(k).max(floor);
        let mut right = (b + k).min(last_frame);
        if let Some(n) = next {
            // Leave the next boundary's own window some room unless it merges.
            if n > b && n <= right && fixed {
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
        let mut poses = Vec::with_capacity(frames + 2);
        poses.push(out.poses[left].clone());
        poses.extend(between);
        poses.push(out.poses[right].clone());
        let after = largest_step(&poses);
        if best.as_ref().is_none_or(|w| after < w.after) {
            best = Some(GrownWindow {
                after,
                left,
                right,
                poses,
            });
        }
        if after <= threshold || (left == 0 && right == last_frame) {
            break;
        }
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A still two-joint clip whose second joint turns by `angle` at frames `turns`
    /// (alternately there and back).
    fn clip_turning_at(frames: usize, turns: &[usize], angle: f64) -> Clip {
        let skeleton = choreo_motion::synthetic::two_joint_skeleton();
        let poses = (0..frames)
            .map(|i| {
                let turned = turns.iter().filter(|&&t| i >= t).count() % 2 == 1;
                let q = glam::DQuat::from_rotation_x(if turned { angle } else { 0.0 });
                Pose {
                    root_position: glam::DVec3::ZERO,
                    rotations: vec![glam::DQuat::IDENTITY, q],
                    translations: Vec::new(),
                }
            })
            .collect();
        Clip {
            name: "turns".into(),
            skeleton,
            frame_time: 1.0 / 30.0,
            poses,
        }
    }

    #[test]
    fn a_boundary_squeezed_by_the_clip_end_retweens_the_window_before_it() {
        // Frame 40 turns the joint by 1.5 rad, frame 55 turns it back, 5 frames before
        // the clip ends; each jump needs about 16 frames at 0.1 rad a frame. The second
        // window cannot grow right, and left only into the first window's frames.
        let clip = clip_turning_at(60, &[40, 55], 1.5);
        let change_p99 = 0.1 / clip.frame_time;
        let (smoothed, reports) = smooth_with(
            &choreo_eval::Interpolation,
            change_p99,
            &clip,
            &[40, 55],
            None,
        )
        .unwrap();
        assert!(largest_step(&smoothed.poses) <= 0.1 + 1e-9);
        let outcomes = BoundaryOutcomes::of(2, &reports);
        assert_eq!(outcomes.left, 0);
        assert!(reports.iter().all(|r| r.after <= r.threshold + 1e-12));
        // The windows' frames do not overlap.
        assert!(reports.windows(2).all(|p| p[0].last < p[1].first));
        assert_eq!(smoothed.poses[0], clip.poses[0]);
        assert_eq!(smoothed.poses[59], clip.poses[59]);
    }

    #[test]
    fn a_free_window_grows_to_the_same_duration_at_any_rate() {
        let at_30 = free_half_windows(1.0 / 30.0);
        assert_eq!(at_30, (2..=MAX_HALF_WINDOW).collect::<Vec<_>>());
        let at_120 = free_half_windows(1.0 / 120.0);
        assert_eq!(
            at_120[..44],
            at_30[..],
            "the small sizes first, as at 30 fps"
        );
        assert_eq!(at_120.last(), Some(&180), "1.5 s");
        assert!(at_120.windows(2).all(|p| p[0] < p[1]));
        assert_eq!(
            free_half_windows(1.0 / 10.0),
            at_30,
            "never shorter than 45 frames"
        );
    }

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
