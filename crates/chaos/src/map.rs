//! The variation map: what a variation was made from and what it chose, as JSON.
//!
//! `choreo vary --map` and the demo write it; `choreo smooth --map` and `choreo plot map|attractor`
//! read it. One type for both sides, with a format [`version`](VariationMap::version).
//! Maps written before the version field existed (version 0, without `sampling`) still
//! read: their trajectories were sampled with the defaults. Version 2 adds the clip the
//! map describes (`output`, `frames`: [`VariationMap::check_clip`] refuses another
//! clip) and splice maps (`choreo splice --map`: `sources` names each unit's clip, and
//! there is no system).

use crate::integrate::Sampling;
use crate::mapping::Mapping;
use crate::splice::Segment;
use crate::units::UnitKind;
use crate::variation::{Variation, Varier, Wrapping};
use crate::DynamicalSystem;
use crate::System;
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// The format version this crate writes. Version 0 is a map without the field.
pub const MAP_VERSION: u32 = 2;

/// A variation map, as `choreo vary --map` writes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariationMap {
    /// The format version ([`MAP_VERSION`] when written; 0 for maps that predate it).
    #[serde(default)]
    pub version: u32,
    /// The source clip's path, as given on the command line.
    #[serde(default)]
    pub source: String,
    /// The dynamical system's name (empty in a splice map).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub system: String,
    /// Its three parameters.
    #[serde(default, skip_serializing_if = "is_splice_default")]
    pub params: [f64; 3],
    /// The reference trajectory's initial condition (the one wrapped around the source).
    #[serde(default, skip_serializing_if = "is_splice_default")]
    pub ref_ic: [f64; 3],
    /// The variation trajectory's initial condition.
    #[serde(default, skip_serializing_if = "is_splice_default")]
    pub ic: [f64; 3],
    /// The mapping's name (empty in a splice map).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub mapping: String,
    /// The unit kind's name.
    pub unit: String,
    /// Each source unit as `[start_frame, end_frame)` of the source.
    pub units: Vec<[usize; 2]>,
    /// The source unit at each output position.
    pub chosen: Vec<usize>,
    /// Output frames where a new run starts.
    pub boundaries: Vec<usize>,
    /// How both trajectories were sampled (absent before version 1: the defaults).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sampling: Option<Sampling>,
    /// The file name of the clip the map describes, as written (from version 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output: Option<String>,
    /// That clip's frames (from version 2; before, the chosen units' frames add up to it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frames: Option<usize>,
    /// A splice map's clip of each unit, as given on the command line (empty for a
    /// variation, whose units are all the source's).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sources: Vec<String>,
}

/// Zero triples are left out of a splice map, which has no system.
fn is_splice_default(values: &[f64; 3]) -> bool {
    *values == [0.0; 3]
}

/// Why a map could not be read or written. Each names the file.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    /// Reading or writing the file failed.
    #[error("{path}: cannot {action} the variation map: {source}")]
    Io {
        path: PathBuf,
        action: &'static str,
        #[source]
        source: std::io::Error,
    },
    /// Not JSON, or JSON that is not a map.
    #[error(
        "{path}:{line}: expected a variation map as `choreo vary --map` writes it ({message})"
    )]
    Malformed {
        path: PathBuf,
        line: usize,
        message: String,
    },
    /// A map from a newer choreo.
    #[error("{path}: variation map format version {found}; this choreo reads versions up to {MAP_VERSION}")]
    Version { path: PathBuf, found: u32 },
    /// A map given with a clip it does not describe.
    #[error("{path}: {message}")]
    OtherClip { path: PathBuf, message: String },
    /// A map that parses but contradicts itself.
    #[error("{path}: {message}")]
    Invalid { path: PathBuf, message: String },
}

impl VariationMap {
    /// The map of `variation`, made from `source` (its `units`, of kind `unit`) wrapped
    /// by `wrapping`, started at `ic`, with `mapping`; `boundaries` are the assembled
    /// clip's output frames where a new run starts.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        source: &Path,
        wrapping: &Wrapping,
        ic: [f64; 3],
        mapping: Mapping,
        unit: &UnitKind,
        units: &[Range<usize>],
        variation: &Variation,
        boundaries: &[usize],
    ) -> VariationMap {
        VariationMap {
            version: MAP_VERSION,
            source: source.display().to_string(),
            system: wrapping.system.name().to_string(),
            params: wrapping.system.params(),
            ref_ic: wrapping.reference_ic,
            ic,
            mapping: mapping.name().to_string(),
            unit: unit.name(),
            units: units.iter().map(|r| [r.start, r.end]).collect(),
            chosen: variation.chosen.clone(),
            boundaries: boundaries.to_vec(),
            sampling: Some(wrapping.sampling),
            output: None,
            frames: None,
            sources: Vec::new(),
        }
    }

    /// The map of a hand-shuffled sequence: `units[i]` frames of clip `sources[i]`,
    /// played in the order `chosen`; `boundaries` are the output frames where a
    /// segment does not carry on from the one before.
    pub fn of_splice(
        sources: Vec<String>,
        units: &[Range<usize>],
        chosen: Vec<usize>,
        boundaries: &[usize],
    ) -> VariationMap {
        VariationMap {
            version: MAP_VERSION,
            source: sources.first().cloned().unwrap_or_default(),
            system: String::new(),
            params: [0.0; 3],
            ref_ic: [0.0; 3],
            ic: [0.0; 3],
            mapping: String::new(),
            unit: "segment".into(),
            units: units.iter().map(|r| [r.start, r.end]).collect(),
            chosen,
            boundaries: boundaries.to_vec(),
            sampling: None,
            output: None,
            frames: None,
            sources,
        }
    }

    /// The map of `segments` played in turn (`choreo splice`, the studio's timeline),
    /// `clips[i]` naming the clip a segment's `clip` index points at. The units are the
    /// distinct segments ordered by clip then frames, so that the map shows the order
    /// played against the clips' own.
    pub fn of_segments(
        clips: &[String],
        segments: &[Segment],
        boundaries: &[usize],
    ) -> VariationMap {
        let mut units: Vec<&Segment> = Vec::new();
        for segment in segments {
            if !units.contains(&segment) {
                units.push(segment);
            }
        }
        units.sort_by_key(|s| (s.clip, s.frames.start, s.frames.end));
        let chosen = segments
            .iter()
            .map(|s| units.iter().position(|u| *u == s).unwrap_or(0))
            .collect();
        VariationMap::of_splice(
            units
                .iter()
                .map(|u| clips.get(u.clip).cloned().unwrap_or_default())
                .collect(),
            &units.iter().map(|u| u.frames.clone()).collect::<Vec<_>>(),
            chosen,
            boundaries,
        )
    }

    /// The map with the clip it describes recorded: its file and frame count.
    pub fn describing(mut self, clip: &Path, frames: usize) -> VariationMap {
        self.output = clip.file_name().map(|n| n.to_string_lossy().into_owned());
        self.frames = Some(frames);
        self
    }

    /// Whether `choreo splice` wrote it (no system: units from the clips of `sources`).
    pub fn is_splice(&self) -> bool {
        !self.sources.is_empty()
    }

    /// The varier the map's variation was made with: its system and parameters,
    /// reference initial condition, sampling (the defaults for a map that predates its
    /// record) and mapping. Its `vary(ic, chosen.len())` gives `chosen` again for a map
    /// written by this crate; a splice's map has no system and is refused.
    pub fn varier(&self) -> crate::Result<Varier> {
        let system = System::from_name(&self.system, Some(self.params))?;
        let mapping = Mapping::from_name(&self.mapping)?;
        let units = self.units.len();
        let mut wrapping = Wrapping::new(system, units);
        wrapping.reference_ic = self.ref_ic;
        wrapping.sampling = self.sampling_or(wrapping.sampling);
        Varier::new(wrapping, units, mapping)
    }

    /// For a splice's map: the output positions `i` (from 1) whose segment does not
    /// carry on from segment `i - 1`, being from another clip or not starting where
    /// that one ended.
    pub fn splice_breaks(&self) -> Vec<usize> {
        let carries_on = |a: usize, b: usize| {
            self.sources.get(a) == self.sources.get(b)
                && self.units.get(a).map(|u| u[1]) == self.units.get(b).map(|u| u[0])
        };
        (1..self.chosen.len())
            .filter(|&i| !carries_on(self.chosen[i - 1], self.chosen[i]))
            .collect()
    }

    /// The frames of the clip the map describes: recorded, or the chosen units' frames.
    pub fn clip_frames(&self) -> usize {
        self.frames.unwrap_or_else(|| {
            self.chosen
                .iter()
                .filter_map(|&c| self.units.get(c))
                .map(|[start, end]| end.saturating_sub(*start))
                .sum()
        })
    }

    /// Refuses the map (read from `map_path`) for `clip` of `frames` frames when it
    /// describes another clip: another frame count, or another file name where the map
    /// records one.
    pub fn check_clip(&self, map_path: &Path, clip: &Path, frames: usize) -> Result<(), MapError> {
        let clip_name = clip.file_name().map(|n| n.to_string_lossy().into_owned());
        let described = self.output.clone().unwrap_or_else(|| "its clip".into());
        let other = |why: String| {
            MapError::OtherClip {
            path: map_path.to_path_buf(),
            message: format!(
                "this map describes {described} ({} frames), not {} ({frames} frames): {why}; give the map written with this clip",
                self.clip_frames(),
                clip.display()
            ),
        }
        };
        if self.clip_frames() != frames {
            return Err(other("the frame counts differ".into()));
        }
        if let (Some(output), Some(name)) = (&self.output, &clip_name) {
            if output != name {
                return Err(other("the file names differ".into()));
            }
        }
        Ok(())
    }

    /// The map as one line of JSON (with a final newline), as it is written.
    pub fn to_json(&self) -> String {
        let mut json = serde_json::to_string(self).expect("a map of numbers and strings");
        json.push('\n');
        json
    }

    /// Parses and checks a map's text; `path` names it in errors.
    pub fn from_json(text: &str, path: &Path) -> Result<VariationMap, MapError> {
        let map: VariationMap = serde_json::from_str(text).map_err(|e| MapError::Malformed {
            path: path.to_path_buf(),
            line: e.line(),
            message: e.to_string(),
        })?;
        map.check(path)?;
        Ok(map)
    }

    /// Reads and checks the map at `path`.
    pub fn read(path: &Path) -> Result<VariationMap, MapError> {
        let text = std::fs::read_to_string(path).map_err(|source| MapError::Io {
            path: path.to_path_buf(),
            action: "read",
            source: choreo_motion::plain_io_error(source),
        })?;
        Self::from_json(&text, path)
    }

    /// Writes the map to `path` (directly; the binary writes through a temporary file
    /// with [`to_json`](Self::to_json)).
    pub fn write(&self, path: &Path) -> Result<(), MapError> {
        std::fs::write(path, self.to_json()).map_err(|source| MapError::Io {
            path: path.to_path_buf(),
            action: "write",
            source: choreo_motion::plain_io_error(source),
        })
    }

    /// The sampling the map's trajectories used: recorded, or the defaults for a map
    /// that predates the record.
    pub fn sampling_or(&self, defaults: Sampling) -> Sampling {
        self.sampling.unwrap_or(defaults)
    }

    fn check(&self, path: &Path) -> Result<(), MapError> {
        let invalid = |message: String| MapError::Invalid {
            path: path.to_path_buf(),
            message,
        };
        if self.version > MAP_VERSION {
            return Err(MapError::Version {
                path: path.to_path_buf(),
                found: self.version,
            });
        }
        if self.units.is_empty() || self.chosen.is_empty() {
            return Err(invalid(
                "expected a variation map with units and chosen units".into(),
            ));
        }
        if self.is_splice() && self.sources.len() != self.units.len() {
            return Err(invalid(format!(
                "expected a clip in \"sources\" for each of the {} units, found {}",
                self.units.len(),
                self.sources.len()
            )));
        }
        if !self.is_splice() && self.system.is_empty() {
            return Err(invalid(
                "expected a \"system\" (a variation map) or \"sources\" (a splice map)".into(),
            ));
        }
        if let Some(bad) = self.chosen.iter().find(|&&c| c >= self.units.len()) {
            return Err(invalid(format!(
                "chosen unit {bad} is beyond the map's {} units",
                self.units.len()
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{default_variation_ic, Integrator, System, Varier};

    fn made() -> VariationMap {
        let wrapping = Wrapping::new(System::default(), 40);
        let varier = Varier::new(wrapping, 40, Mapping::Nearest).unwrap();
        let ic = default_variation_ic(wrapping.reference_ic);
        let variation = varier.vary(ic, 40).unwrap();
        let units: Vec<Range<usize>> = (0..40).map(|i| i..i + 1).collect();
        VariationMap::new(
            Path::new("piece.bvh"),
            &wrapping,
            ic,
            Mapping::Nearest,
            &UnitKind::Frame,
            &units,
            &variation,
            &variation.boundaries,
        )
    }

    #[test]
    fn named_choices_read_back_what_they_display() {
        for mapping in Mapping::ALL {
            assert_eq!(mapping.to_string().parse::<Mapping>().unwrap(), mapping);
        }
        for name in ["rk4", "dopri5"] {
            assert_eq!(name.parse::<Integrator>().unwrap().to_string(), name);
        }
        for name in ["frame", "move", "move:1.25", "chunk:4"] {
            assert_eq!(name.parse::<UnitKind>().unwrap().to_string(), name);
        }
        assert!("sideways".parse::<Mapping>().is_err());
        assert!("chunk:0".parse::<UnitKind>().is_err());
    }

    #[test]
    fn a_map_gives_its_varier_and_a_splice_its_breaks() {
        let map = made();
        let varier = map.varier().unwrap();
        assert_eq!(
            varier.vary(map.ic, map.chosen.len()).unwrap().chosen,
            map.chosen
        );
        // a 0..10, a 10..20 (carries on), b 0..5, a 10..20 (another clip before it).
        let segment = |clip, frames| Segment { clip, frames };
        let segments = [
            segment(0, 0..10),
            segment(0, 10..20),
            segment(1, 0..5),
            segment(0, 10..20),
        ];
        let clips = ["a.bvh".to_string(), "b.bvh".to_string()];
        let splice = VariationMap::of_segments(&clips, &segments, &[20, 25]);
        assert_eq!(splice.splice_breaks(), [2, 3]);
        assert!(splice.varier().is_err());
    }

    #[test]
    fn a_written_map_reads_back_the_same() {
        let dir = std::env::temp_dir().join(format!("choreo-map-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("map.json");
        let map = made();
        map.write(&path).unwrap();
        let read = VariationMap::read(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(read, map);
        assert_eq!(read.version, MAP_VERSION);
        assert!(read.sampling.is_some());
    }

    #[test]
    fn a_map_without_version_or_sampling_reads_with_the_defaults() {
        let old = r#"{"source":"piece.bvh","system":"lorenz","params":[10.0,28.0,2.6666666666666665],"ref_ic":[1.0,1.0,1.0],"ic":[0.999,1.0,1.0],"mapping":"nearest","unit":"frame","units":[[0,1],[1,2]],"chosen":[1,0],"boundaries":[1]}"#;
        let map = VariationMap::from_json(old, Path::new("old.json")).unwrap();
        assert_eq!(map.version, 0);
        assert_eq!(map.chosen, [1, 0]);
        assert_eq!(map.sampling_or(Sampling::default()), Sampling::default());
    }

    #[test]
    fn a_map_refuses_a_clip_it_does_not_describe() {
        let map = made().describing(Path::new("out/piece_var.bvh"), 40);
        let read = VariationMap::from_json(&map.to_json(), Path::new("m.json")).unwrap();
        assert_eq!(read, map);
        let at = Path::new("m.json");
        read.check_clip(at, Path::new("elsewhere/piece_var.bvh"), 40)
            .unwrap();
        let error = read
            .check_clip(at, Path::new("piece_var.bvh"), 41)
            .unwrap_err()
            .to_string();
        assert!(error.starts_with("m.json: this map describes piece_var.bvh (40 frames), not piece_var.bvh (41 frames)"), "{error}");
        let error = read
            .check_clip(at, Path::new("other.bvh"), 40)
            .unwrap_err()
            .to_string();
        assert!(error.contains("the file names differ"), "{error}");
        // A map without the record: the chosen units' frames.
        made().check_clip(at, Path::new("any.bvh"), 40).unwrap();
        assert!(made().check_clip(at, Path::new("any.bvh"), 39).is_err());
    }

    #[test]
    fn a_splice_map_has_sources_and_no_system() {
        let map = VariationMap::of_splice(
            vec!["a.bvh".into(), "b.bvh".into()],
            &[0..10, 5..25],
            vec![1, 0],
            &[20],
        )
        .describing(Path::new("s.bvh"), 30);
        let json = map.to_json();
        assert!(
            !json.contains("system") && !json.contains("ref_ic"),
            "{json}"
        );
        let read = VariationMap::from_json(&json, Path::new("s.json")).unwrap();
        assert!(read.is_splice());
        assert_eq!(read, map);
        let mut broken = map.clone();
        broken.sources.pop();
        assert!(VariationMap::from_json(&broken.to_json(), Path::new("s.json")).is_err());
    }

    #[test]
    fn bad_maps_name_the_file_and_what_is_wrong() {
        let path = Path::new("bad.json");
        let error = |text: &str| VariationMap::from_json(text, path).unwrap_err().to_string();
        let mut map = made();
        map.chosen[3] = 99;
        assert_eq!(
            error(&map.to_json()),
            "bad.json: chosen unit 99 is beyond the map's 40 units"
        );
        map.version = MAP_VERSION + 1;
        assert!(error(&map.to_json()).starts_with(&format!(
            "bad.json: variation map format version {}",
            MAP_VERSION + 1
        )));
        assert!(error("{\n  \"system\": lorenz\n}")
            .starts_with("bad.json:2: expected a variation map as `choreo vary --map` writes it"));
        assert!(VariationMap::read(Path::new("/nonexistent/map.json"))
            .unwrap_err()
            .to_string()
            .starts_with("/nonexistent/map.json: cannot read the variation map"));
    }
}
