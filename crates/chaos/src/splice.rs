//! Hand-shuffled sequences: segments of one or several clips played in the order a
//! choreographer chose, each continuing on the floor from where the previous one ended
//! by the same rule as a variation's runs ([`RootPath`]).
//!
//! A segment is written `FILE@START..END` (frames from 0, END excluded; either may be
//! a time, `FILE@1.5s..3s`; `FILE@START..` runs to the clip's end), `FILE@move:K`
//! (the K-th move from 0, as `--unit move` cuts the clip) or `FILE` (the whole clip).
//!
//! ```
//! use choreo_chaos::splice::{SegmentFrames, SegmentSpec};
//! use choreo_motion::FrameRef;
//!
//! let spec: SegmentSpec = "take.bvh@1.5s..240".parse()?;
//! assert_eq!(spec.file.to_str(), Some("take.bvh"));
//! assert_eq!(
//!     spec.frames,
//!     SegmentFrames::Range { start: FrameRef::Seconds(1.5), end: Some(FrameRef::Frame(240)) }
//! );
//! assert_eq!("take.bvh@move:3".parse::<SegmentSpec>()?.frames, SegmentFrames::Move(3));
//! # Ok::<(), choreo_chaos::ChaosError>(())
//! ```

use crate::error::{ChaosError, Result};
use crate::units::{segment_moves, MoveSegmentation};
use choreo_motion::reduce::reduce_to_main_joints;
use choreo_motion::resample::resample;
use choreo_motion::root::RootPath;
use choreo_motion::{Clip, FrameRef};
use std::fmt;
use std::ops::Range;
use std::path::PathBuf;
use std::str::FromStr;

/// Which frames of its clip a segment plays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SegmentFrames {
    /// `START..END`, END excluded; no END runs to the clip's end.
    Range {
        start: FrameRef,
        end: Option<FrameRef>,
    },
    /// The K-th move (from 0) as [`segment_moves`] cuts the clip with the default
    /// segmentation (`--unit move`).
    Move(usize),
    /// Every frame.
    Whole,
}

/// A segment as written on the command line: a file and its frames.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentSpec {
    pub file: PathBuf,
    pub frames: SegmentFrames,
}

impl fmt::Display for SegmentSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        match &self.frames {
            SegmentFrames::Range { start, end } => {
                write!(f, "@{start}..")?;
                match end {
                    Some(end) => write!(f, "{end}"),
                    None => Ok(()),
                }
            }
            SegmentFrames::Move(k) => write!(f, "@move:{k}"),
            SegmentFrames::Whole => Ok(()),
        }
    }
}

impl FromStr for SegmentSpec {
    type Err = ChaosError;

    fn from_str(text: &str) -> Result<Self> {
        let bad = |problem: String| ChaosError::Segment {
            segment: text.to_string(),
            problem,
        };
        let expected = "expected FILE@START..END (frames from 0, END excluded, or times such as 1.5s), FILE@move:K or FILE";
        let Some((file, frames)) = text.rsplit_once('@') else {
            if text.is_empty() {
                return Err(bad(expected.into()));
            }
            return Ok(SegmentSpec {
                file: PathBuf::from(text),
                frames: SegmentFrames::Whole,
            });
        };
        if file.is_empty() {
            return Err(bad(format!("no file before '@': {expected}")));
        }
        let frames = if let Some(k) = frames.strip_prefix("move:") {
            let k = k.trim().parse::<usize>().map_err(|_| {
                bad(format!(
                    "expected move:K with K a move number from 0, not {k:?}"
                ))
            })?;
            SegmentFrames::Move(k)
        } else if let Some((start, end)) = frames.split_once("..") {
            let frame = |part: &str| part.parse::<FrameRef>().map_err(|e| bad(e.to_string()));
            let start = frame(start)?;
            let end = match end.trim() {
                "" => None,
                end => Some(frame(end)?),
            };
            SegmentFrames::Range { start, end }
        } else {
            return Err(bad(expected.into()));
        };
        Ok(SegmentSpec {
            file: PathBuf::from(file),
            frames,
        })
    }
}

impl SegmentSpec {
    /// The frames of `clip` this segment plays, checked against it.
    pub fn frames_in(&self, clip: &Clip) -> Result<Range<usize>> {
        let bad = |problem: String| ChaosError::Segment {
            segment: self.to_string(),
            problem,
        };
        let frames = clip.frames();
        let range = match self.frames {
            SegmentFrames::Whole => 0..frames,
            SegmentFrames::Move(k) => {
                let moves = segment_moves(clip, &MoveSegmentation::default());
                moves.get(k).cloned().ok_or_else(|| {
                    bad(format!(
                        "the clip has {} moves (move:0 to move:{}), no move {k}",
                        moves.len(),
                        moves.len().saturating_sub(1)
                    ))
                })?
            }
            SegmentFrames::Range { start, end } => {
                let start_frame = start.frame(clip.frame_time);
                let end_frame = end.map_or(frames, |end| end.frame(clip.frame_time));
                if end_frame > frames {
                    return Err(bad(format!(
                        "the end (frame {end_frame}) is past the clip's end: it has {frames} frames (0..{frames}, end excluded, {:.3} s)",
                        clip.duration_s()
                    )));
                }
                if start_frame >= end_frame {
                    return Err(bad(format!(
                        "the end (frame {end_frame}, excluded) must come after the start (frame {start_frame})"
                    )));
                }
                start_frame..end_frame
            }
        };
        if range.is_empty() {
            return Err(bad("the clip has no frames".into()));
        }
        Ok(range)
    }
}

/// One segment resolved: the index of its clip and the frames it plays.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Segment {
    pub clip: usize,
    pub frames: Range<usize>,
}

/// A spliced sequence played out as frames.
#[derive(Debug, Clone, PartialEq)]
pub struct Spliced {
    /// The segments' frames in turn, on the first segment's skeleton and frame time.
    pub clip: Clip,
    /// The output frames where a segment starts that does not carry straight on from
    /// the previous one (a segment that starts where the previous one ended, in the
    /// same clip, makes no boundary).
    pub boundary_frames: Vec<usize>,
    /// The output frame where each segment starts.
    pub segment_start_frames: Vec<usize>,
}

/// The clips on one skeleton and frame time: as they are when every skeleton is the
/// first's, else each reduced to the main joints (named by role), and each resampled
/// to the first clip's frame rate where it differs. Reduced clips must share the
/// joints and, bone by bone, the rest direction (within [`MAX_REST_DIFFERENCE_DEG`]);
/// bone lengths may differ (the first's are played). An error names the clips.
pub fn on_one_skeleton(clips: Vec<Clip>) -> Result<Vec<Clip>> {
    let Some(first) = clips.first() else {
        return Ok(clips);
    };
    let clips = if clips.iter().all(|c| c.skeleton == first.skeleton) {
        clips
    } else {
        let reduced = clips
            .iter()
            .map(|clip| {
                reduce_to_main_joints(clip).map_err(|e| ChaosError::Skeletons(format!(
                    "the clips are on different skeletons, and {} cannot be reduced to the main joints: {e}",
                    clip.name
                )))
            })
            .collect::<Result<Vec<Clip>>>()?;
        if let Some(other) = reduced
            .iter()
            .find(|c| !c.skeleton.same_topology(&reduced[0].skeleton))
        {
            return Err(ChaosError::Skeletons(format!(
                "{} and {} have different main joints ({} and {})",
                reduced[0].name,
                other.name,
                reduced[0].skeleton.len(),
                other.skeleton.len()
            )));
        }
        if let Some(problem) = reduced[1..]
            .iter()
            .find_map(|clip| rest_pose_difference(&reduced[0], clip))
        {
            return Err(ChaosError::Skeletons(problem));
        }
        reduced
    };
    let frame_time = clips[0].frame_time;
    clips
        .into_iter()
        .map(|clip| {
            if (clip.frame_time - frame_time).abs() <= 1e-9 * frame_time {
                Ok(clip)
            } else {
                resample(&clip, 1.0 / frame_time).map_err(|e| ChaosError::Skeletons(e.to_string()))
            }
        })
        .collect()
}

pub use choreo_motion::MAX_REST_DIFFERENCE_DEG;

/// Why `other`'s rotations cannot be played on `first`'s skeleton (same joints after
/// reduction): a bone whose rest direction differs by more than
/// [`MAX_REST_DIFFERENCE_DEG`].
fn rest_pose_difference(first: &Clip, other: &Clip) -> Option<String> {
    let (bone, degrees) = first.skeleton.rest_direction_mismatch(&other.skeleton)?;
    Some(format!(
        "{} and {} are on different skeletons whose rest poses differ even after reduction to the main joints ({bone}'s bone points {degrees:.0} degrees apart; at most {MAX_REST_DIFFERENCE_DEG}): splice clips of one skeleton family",
        first.name, other.name
    ))
}

/// Plays `segments` of `clips` (on one skeleton and frame time, see
/// [`on_one_skeleton`]) in turn, the root placed across each boundary by `root`.
pub fn splice(clips: &[Clip], segments: &[Segment], root: RootPath) -> Result<Spliced> {
    let Some(first) = segments.first() else {
        return Err(ChaosError::EmptySource("no segments to splice".into()));
    };
    let base = clips
        .get(first.clip)
        .ok_or_else(|| out_of_range(first, clips.len()))?;
    let mut poses = Vec::new();
    let mut segment_start_frames = Vec::with_capacity(segments.len());
    let mut boundary_frames = Vec::new();
    let mut previous: Option<&Segment> = None;
    for segment in segments {
        let clip = clips
            .get(segment.clip)
            .ok_or_else(|| out_of_range(segment, clips.len()))?;
        if !clip.skeleton.same_topology(&base.skeleton) || clip.frame_time != base.frame_time {
            return Err(ChaosError::Skeletons(format!(
                "{} is not on {}'s joints and frame time (bring them there with on_one_skeleton)",
                clip.name, base.name
            )));
        }
        let frames =
            clip.poses
                .get(segment.frames.clone())
                .ok_or_else(|| ChaosError::OutOfRange {
                    what: format!("the frames of a segment of {}", clip.name),
                    expected: format!("within its {} frames", clip.frames()),
                    got: format!("{:?}", segment.frames),
                })?;
        let carries_on = previous
            .is_some_and(|p| p.clip == segment.clip && p.frames.end == segment.frames.start);
        if previous.is_some() && !carries_on {
            boundary_frames.push(poses.len());
        }
        segment_start_frames.push(poses.len());
        poses.extend_from_slice(frames);
        previous = Some(segment);
    }
    root.apply(&base.skeleton, &mut poses, &boundary_frames);
    Ok(Spliced {
        clip: Clip {
            name: "splice".into(),
            skeleton: base.skeleton.clone(),
            frame_time: base.frame_time,
            poses,
        },
        boundary_frames,
        segment_start_frames,
    })
}

fn out_of_range(segment: &Segment, clips: usize) -> ChaosError {
    ChaosError::OutOfRange {
        what: "a segment's clip".into(),
        expected: format!("below {clips}"),
        got: segment.clip.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use choreo_motion::{Joint, Pose, Skeleton};
    use glam::DVec3;

    fn walk(frames: usize, from_x: f64) -> Clip {
        let skeleton = Skeleton::new(vec![Joint {
            name: "hips".into(),
            parent: None,
            offset: DVec3::ZERO,
            channels: Vec::new(),
            end_site: None,
        }])
        .unwrap();
        let poses = (0..frames)
            .map(|f| {
                let mut pose = Pose::rest(&skeleton);
                pose.root_position = DVec3::new(from_x + f as f64, 90.0, 0.0);
                pose
            })
            .collect();
        Clip {
            name: "walk".into(),
            skeleton,
            frame_time: 0.1,
            poses,
        }
    }

    #[test]
    fn segments_parse_and_print_back() {
        for text in [
            "a.bvh@10..20",
            "a.bvh@1.5s..3s",
            "a.bvh@4..",
            "dir/a@b.bvh@move:2",
            "a.bvh",
        ] {
            let spec: SegmentSpec = text.parse().unwrap();
            assert_eq!(spec.to_string(), text);
        }
        assert_eq!(
            "dir/a@b.bvh@move:2"
                .parse::<SegmentSpec>()
                .unwrap()
                .file
                .to_str(),
            Some("dir/a@b.bvh")
        );
        for bad in [
            "",
            "@1..2",
            "a.bvh@12",
            "a.bvh@move:x",
            "a.bvh@1..x",
            "a.bvh@-1..4",
        ] {
            let error = bad.parse::<SegmentSpec>().unwrap_err().to_string();
            assert!(error.starts_with(bad), "{bad}: {error}");
        }
    }

    #[test]
    fn segments_are_checked_against_their_clip() {
        let clip = walk(50, 0.0);
        let frames = |text: &str| text.parse::<SegmentSpec>().unwrap().frames_in(&clip);
        assert_eq!(frames("w@10..20").unwrap(), 10..20);
        assert_eq!(frames("w@1s..2s").unwrap(), 10..20);
        assert_eq!(frames("w@40..").unwrap(), 40..50);
        assert_eq!(frames("w").unwrap(), 0..50);
        assert_eq!(frames("w@move:0").unwrap(), 0..50);
        for (bad, says) in [
            ("w@20..10", "after the start"),
            ("w@10..10", "after the start"),
            ("w@10..51", "past the clip's end"),
            ("w@move:1", "1 moves"),
        ] {
            let error = frames(bad).unwrap_err().to_string();
            assert!(error.starts_with(bad) && error.contains(says), "{error}");
        }
    }

    #[test]
    fn boundaries_fall_between_segments_that_do_not_carry_on() {
        let clips = vec![walk(30, 0.0), walk(30, 500.0)];
        let segments = [
            Segment {
                clip: 0,
                frames: 0..10,
            },
            Segment {
                clip: 0,
                frames: 10..15,
            },
            Segment {
                clip: 1,
                frames: 20..30,
            },
            Segment {
                clip: 0,
                frames: 0..5,
            },
        ];
        let spliced = splice(&clips, &segments, RootPath::Continue).unwrap();
        assert_eq!(spliced.segment_start_frames, vec![0, 10, 15, 25]);
        assert_eq!(spliced.boundary_frames, vec![15, 25]);
        assert_eq!(spliced.clip.frames(), 30);
        // One unit a frame all the way: no jump to frame 520 nor back to 0.
        for (f, pose) in spliced.clip.poses.iter().enumerate() {
            assert!((pose.root_position.x - f as f64).abs() < 1e-9, "{f}");
        }
        let recorded = splice(&clips, &segments, RootPath::Recorded).unwrap();
        assert_eq!(recorded.clip.poses[15].root_position.x, 520.0);
        assert!(splice(&clips, &[], RootPath::Continue).is_err());
    }
}
