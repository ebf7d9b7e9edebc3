//! The units a variation reorders: single frames, moves (segments cut at the slow
//! moments of the body), or fixed chunks of k frames; and assembling the chosen
//! units back into a clip.
//!
//! ## Moves
//! The body's angular speed at a frame is the sum over every joint (the root's
//! orientation included) of the angle between its local rotations in consecutive
//! frames ([`choreo_motion::quat::angle_between`]), divided by the frame time: radians
//! per second. A frame takes the mean of its two neighbouring intervals, and the curve
//! is smoothed by a centred moving average of `smoothing_s` seconds (mocap noise makes
//! minima at nearly every frame otherwise). Each strict local minimum of the smoothed
//! curve is a candidate cut; candidates are taken from the slowest up, each kept only if
//! it is at least `min_length_s` from the clip's ends and from every cut kept so far.
//! So every move lasts at least `min_length_s` (a clip shorter than twice that is one
//! move), and the cuts fall where the body is stillest.

use crate::error::{ChaosError, Result};
use crate::variation::Variation;
use choreo_motion::root::RootPath;
use choreo_motion::{quat, Clip};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::ops::Range;

/// How moves are cut.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MoveSegmentation {
    /// The shortest move, in seconds.
    pub min_length_s: f64,
    /// The width of the moving average over the angular speed, in seconds.
    pub smoothing_s: f64,
}

impl Default for MoveSegmentation {
    /// Moves of at least 0.5 s; speed smoothed over 0.2 s.
    fn default() -> Self {
        MoveSegmentation {
            min_length_s: 0.5,
            smoothing_s: 0.2,
        }
    }
}

/// What one unit of the source is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub enum UnitKind {
    /// One frame.
    #[default]
    Frame,
    /// One move (see the module documentation).
    Move(MoveSegmentation),
    /// `k` consecutive frames (the last chunk may be shorter).
    Chunk(usize),
}

impl UnitKind {
    /// `frame`, `move` (default segmentation), `move:S` (moves of at least S seconds)
    /// or `chunk:K`.
    pub fn parse(text: &str) -> Result<UnitKind> {
        let unknown = || ChaosError::UnknownName {
            what: "unit",
            got: text.to_string(),
            expected: "frame, move, move:SECONDS, chunk:K (K >= 1 frames)",
        };
        match text.split_once(':') {
            None if text == "frame" => Ok(UnitKind::Frame),
            None if text == "move" => Ok(UnitKind::Move(MoveSegmentation::default())),
            Some(("chunk", k)) => match k.trim().parse::<usize>() {
                Ok(k) if k >= 1 => Ok(UnitKind::Chunk(k)),
                _ => Err(unknown()),
            },
            Some(("move", seconds)) => match seconds.trim().parse::<f64>() {
                Ok(s) if s.is_finite() && s > 0.0 => Ok(UnitKind::Move(MoveSegmentation {
                    min_length_s: s,
                    ..MoveSegmentation::default()
                })),
                _ => Err(unknown()),
            },
            _ => Err(unknown()),
        }
    }

    /// The name [`UnitKind::parse`] reads back.
    pub fn name(&self) -> String {
        match self {
            UnitKind::Frame => "frame".into(),
            UnitKind::Move(segmentation) if *segmentation == MoveSegmentation::default() => {
                "move".into()
            }
            UnitKind::Move(segmentation) => format!("move:{}", segmentation.min_length_s),
            UnitKind::Chunk(k) => format!("chunk:{k}"),
        }
    }
}

impl std::str::FromStr for UnitKind {
    type Err = ChaosError;
    fn from_str(text: &str) -> Result<UnitKind> {
        UnitKind::parse(text)
    }
}

impl std::fmt::Display for UnitKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name())
    }
}

/// The source's units as `[start, end)` frame ranges, in order, covering every frame.
pub fn units_of(clip: &Clip, kind: &UnitKind) -> Result<Vec<Range<usize>>> {
    let frames = clip.frames();
    if frames == 0 {
        return Err(ChaosError::EmptySource(format!(
            "the clip {:?} has no frames",
            clip.name
        )));
    }
    Ok(match kind {
        UnitKind::Frame => (0..frames).map(|f| f..f + 1).collect(),
        UnitKind::Chunk(k) => {
            let k = (*k).max(1);
            (0..frames.div_ceil(k))
                .map(|c| c * k..((c + 1) * k).min(frames))
                .collect()
        }
        UnitKind::Move(segmentation) => segment_moves(clip, segmentation),
    })
}

/// The body's angular speed at each frame (radians per second, summed over joints).
pub fn angular_speed(clip: &Clip) -> Vec<f64> {
    let frames = clip.frames();
    if frames < 2 {
        return vec![0.0; frames];
    }
    let interval: Vec<f64> = clip
        .poses
        .windows(2)
        .map(|pair| {
            pair[0]
                .rotations
                .iter()
                .zip(&pair[1].rotations)
                .map(|(a, b)| quat::angle_between(*a, *b))
                .sum::<f64>()
                / clip.frame_time
        })
        .collect();
    (0..frames)
        .map(|f| match (f.checked_sub(1), interval.get(f)) {
            (Some(before), Some(after)) => 0.5 * (interval[before] + after),
            (Some(before), None) => interval[before],
            (None, Some(after)) => *after,
            (None, None) => 0.0,
        })
        .collect()
}

/// A centred moving average of `width` samples (odd; truncated at the ends).
fn moving_average(values: &[f64], width: usize) -> Vec<f64> {
    let half = width / 2;
    let mut prefix = vec![0.0; values.len() + 1];
    for (i, v) in values.iter().enumerate() {
        prefix[i + 1] = prefix[i] + v;
    }
    (0..values.len())
        .map(|i| {
            let lo = i.saturating_sub(half);
            let hi = (i + half + 1).min(values.len());
            (prefix[hi] - prefix[lo]) / (hi - lo) as f64
        })
        .collect()
}

/// Frames from seconds, at least 1.
fn frames_of(seconds: f64, frame_time: f64) -> usize {
    let frames = (seconds / frame_time).round();
    if frames.is_finite() && frames >= 1.0 {
        frames as usize
    } else {
        1
    }
}

/// The clip cut into moves (see the module documentation).
pub fn segment_moves(clip: &Clip, segmentation: &MoveSegmentation) -> Vec<Range<usize>> {
    let frames = clip.frames();
    let min_frames = frames_of(segmentation.min_length_s, clip.frame_time);
    let width = frames_of(segmentation.smoothing_s, clip.frame_time) | 1;
    let speed = moving_average(&angular_speed(clip), width);
    let mut candidates: Vec<usize> = (1..frames.saturating_sub(1))
        .filter(|&f| speed[f] < speed[f - 1] && speed[f] <= speed[f + 1])
        .collect();
    candidates.sort_by(|&a, &b| speed[a].total_cmp(&speed[b]).then(a.cmp(&b)));
    let mut cuts: BTreeSet<usize> = BTreeSet::new();
    for cut in candidates {
        if cut < min_frames || frames - cut < min_frames {
            continue;
        }
        let before = cuts.range(..cut).next_back();
        let after = cuts.range(cut..).next();
        let clear_before = before.is_none_or(|&b| cut - b >= min_frames);
        let clear_after = after.is_none_or(|&a| a - cut >= min_frames);
        if clear_before && clear_after {
            cuts.insert(cut);
        }
    }
    let mut starts = vec![0];
    starts.extend(cuts);
    let mut ends: Vec<usize> = starts[1..].to_vec();
    ends.push(frames);
    starts.into_iter().zip(ends).map(|(s, e)| s..e).collect()
}

/// A variation played out as frames.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembled {
    /// The variation's clip: the source's frames of each chosen unit in turn, on the
    /// source's skeleton and frame time, each run's root placed by a [`RootPath`].
    pub clip: Clip,
    /// The output frames where a new run starts (each of the variation's boundaries).
    pub boundary_frames: Vec<usize>,
    /// The output frame where each output position's unit starts.
    pub unit_start_frames: Vec<usize>,
}

/// Plays `variation` over `source`, whose units are `units`, each run continuing on
/// the floor from where the previous one ended ([`RootPath::Continue`]).
pub fn assemble(source: &Clip, units: &[Range<usize>], variation: &Variation) -> Result<Assembled> {
    assemble_with_root(source, units, variation, RootPath::default())
}

/// [`assemble`] with the root's path across each boundary chosen.
pub fn assemble_with_root(
    source: &Clip,
    units: &[Range<usize>],
    variation: &Variation,
    root: RootPath,
) -> Result<Assembled> {
    let mut poses = Vec::new();
    let mut unit_start_frames = Vec::with_capacity(variation.len());
    for &unit in &variation.chosen {
        let range = units.get(unit).ok_or_else(|| ChaosError::OutOfRange {
            what: "a chosen unit".into(),
            expected: format!("below {}", units.len()),
            got: unit.to_string(),
        })?;
        let frames = source
            .poses
            .get(range.clone())
            .ok_or_else(|| ChaosError::OutOfRange {
                what: "a unit's frames".into(),
                expected: format!("within the source's {} frames", source.frames()),
                got: format!("{range:?}"),
            })?;
        unit_start_frames.push(poses.len());
        poses.extend_from_slice(frames);
    }
    let boundary_frames = variation
        .boundaries
        .iter()
        .map(|&j| unit_start_frames[j])
        .collect::<Vec<usize>>();
    root.apply(&source.skeleton, &mut poses, &boundary_frames);
    Ok(Assembled {
        clip: Clip {
            name: source.name.clone(),
            skeleton: source.skeleton.clone(),
            frame_time: source.frame_time,
            poses,
        },
        boundary_frames,
        unit_start_frames,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use choreo_motion::{Channel, Joint, Pose, Skeleton};
    use glam::{DQuat, DVec3};

    /// A two-joint clip whose arm swings with speed |sin|: still at multiples of `period`.
    fn swinging_clip(frames: usize, period: usize) -> Clip {
        let channels = vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation];
        let skeleton = Skeleton::new(vec![
            Joint {
                name: "root".into(),
                parent: None,
                offset: DVec3::ZERO,
                channels: channels.clone(),
                end_site: None,
            },
            Joint {
                name: "arm".into(),
                parent: Some(0),
                offset: DVec3::Y,
                channels,
                end_site: Some(DVec3::Y),
            },
        ])
        .unwrap();
        let poses = (0..frames)
            .map(|f| {
                let phase = std::f64::consts::PI * f as f64 / period as f64;
                let mut pose = Pose::rest(&skeleton);
                // The angle's derivative is |sin(phase)|-like: still at each multiple of period.
                let angle = phase - phase.sin() * phase.cos();
                pose.rotations[1] = DQuat::from_rotation_z(angle * 0.5);
                pose
            })
            .collect();
        Clip {
            name: "swing".into(),
            skeleton,
            frame_time: 1.0 / 120.0,
            poses,
        }
    }

    #[test]
    fn parse_names() {
        assert_eq!(UnitKind::parse("frame").unwrap(), UnitKind::Frame);
        assert_eq!(UnitKind::parse("chunk:8").unwrap(), UnitKind::Chunk(8));
        assert_eq!(UnitKind::parse("move").unwrap().name(), "move");
        assert_eq!(UnitKind::parse("move:0.75").unwrap().name(), "move:0.75");
        for bad in ["chunk:0", "chunk:x", "moves", "move:-1", "move:NaN", ""] {
            assert!(UnitKind::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn chunks_and_frames_cover_the_clip() {
        let clip = swinging_clip(10, 5);
        assert_eq!(
            units_of(&clip, &UnitKind::Chunk(4)).unwrap(),
            vec![0..4, 4..8, 8..10]
        );
        assert_eq!(units_of(&clip, &UnitKind::Frame).unwrap().len(), 10);
        let empty = Clip {
            poses: Vec::new(),
            ..clip
        };
        assert!(matches!(
            units_of(&empty, &UnitKind::Frame),
            Err(ChaosError::EmptySource(_))
        ));
    }

    #[test]
    fn moves_are_cut_where_the_body_is_still() {
        // Still every 120 frames (1 s): cuts near 120, 240, 360.
        let clip = swinging_clip(480, 120);
        let moves = units_of(&clip, &UnitKind::Move(MoveSegmentation::default())).unwrap();
        assert_eq!(moves.len(), 4, "{moves:?}");
        for (m, expected) in moves.iter().skip(1).zip([120, 240, 360]) {
            assert!(m.start.abs_diff(expected) <= 2, "{moves:?}");
        }
        assert!(moves.iter().all(|m| m.len() >= 60));
        // A minimum length above the period merges moves.
        let long = MoveSegmentation {
            min_length_s: 1.5,
            ..MoveSegmentation::default()
        };
        let merged = segment_moves(&clip, &long);
        assert!(
            merged.len() < 4 && merged.iter().all(|m| m.len() >= 180),
            "{merged:?}"
        );
    }

    #[test]
    fn assembly_maps_positions_to_frames() {
        let clip = swinging_clip(10, 5);
        let units = units_of(&clip, &UnitKind::Chunk(4)).unwrap();
        let variation = Variation::from_chosen(vec![0, 2, 1, 2]);
        let assembled = assemble(&clip, &units, &variation).unwrap();
        assert_eq!(assembled.clip.frames(), 4 + 2 + 4 + 2);
        assert_eq!(assembled.unit_start_frames, vec![0, 4, 6, 10]);
        assert_eq!(assembled.boundary_frames, vec![4, 6]);
        assert_eq!(assembled.clip.poses[4], clip.poses[8]);
        assert_eq!(assembled.clip.poses[6], clip.poses[4]);
    }
}
