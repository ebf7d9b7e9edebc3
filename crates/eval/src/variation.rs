//! Judging whole variations: every source varied over offsets x systems x mappings x
//! units x seeds (as `choreo vary` makes them), each variation raw and smoothed by
//! every method handed in, beside the baselines (the source itself; a seeded random
//! shuffle of the same units with the same number of boundaries, raw and smoothed),
//! measured with the dance-generation measures of [`crate::dance`] and the
//! plausibility measures of [`crate::plausibility`].
//!
//! The methods come from the caller (the binary registers them); this crate names none.

use crate::dance::{
    diversity, frechet_distance, longest_hold_s, Gaussian, GeometricThresholds, SegmentFeatures,
    Segmentation, Standardiser,
};
use crate::error::{EvalError, Result};
use crate::plausibility::{
    foot_skating, per_frame_changes, quantile, FootContact, JointRanges, Skating, SkatingThresholds,
};
use crate::protocol::Normalisation;
use choreo_chaos::{
    assemble, units_of, DynamicalSystem, Mapping, System, UnitKind, Variation, Varier, Wrapping,
};
use choreo_motion::inbetween::{Inbetween, Window};
use choreo_motion::{Clip, Pose};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// Context frames handed to a smoothing method before each replaced span (10, as the
/// in-betweening protocol).
pub const SMOOTHING_CONTEXT: usize = 10;

/// What is varied and how it is measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariationProtocol {
    /// Distances of the variation's initial condition from the reference's.
    pub offsets: Vec<f64>,
    pub systems: Vec<System>,
    pub mappings: Vec<Mapping>,
    pub units: Vec<UnitKind>,
    /// Variations per setting: seed 0 moves the initial condition along -x (as `choreo
    /// vary`'s default), seed k >= 1 along a direction drawn from a ChaCha8 generator
    /// seeded with k. The shuffle baseline draws its cuts and order from the same seed.
    pub seeds: usize,
    /// Frames per second every clip is resampled to (30).
    pub fps: f64,
    pub segmentation: Segmentation,
    pub geometric: GeometricThresholds,
    pub skating: SkatingThresholds,
    /// Frames replaced on each side of a boundary when smoothing (8); a boundary's jump
    /// is the largest per-frame change over the same frames.
    pub half_window: usize,
    /// A pose is held while no joint turns faster than this, radians per second (0.25).
    pub hold_speed: f64,
}

impl Default for VariationProtocol {
    fn default() -> Self {
        VariationProtocol {
            offsets: vec![1e-4, 1e-3, 1e-2, 1e-1, 1.0],
            systems: vec![System::from_name("lorenz", None).expect("a known system")],
            mappings: vec![Mapping::Nearest],
            units: vec![UnitKind::Frame],
            seeds: 1,
            fps: 30.0,
            segmentation: Segmentation::default(),
            geometric: GeometricThresholds::default(),
            skating: SkatingThresholds::default(),
            half_window: 8,
            hold_speed: 0.25,
        }
    }
}

impl VariationProtocol {
    pub fn validate(&self) -> Result<()> {
        let invalid = |text: &str| Err(EvalError::Invalid(text.to_string()));
        if self.offsets.is_empty() {
            return invalid("expected at least one initial-condition offset");
        }
        if let Some(bad) = self.offsets.iter().find(|o| !o.is_finite()) {
            return Err(EvalError::Invalid(format!(
                "offset {bad} is not a finite number"
            )));
        }
        if self.systems.is_empty() || self.mappings.is_empty() || self.units.is_empty() {
            return invalid("expected at least one system, mapping and unit");
        }
        if self.seeds == 0 {
            return invalid("expected at least one seed");
        }
        if !(self.fps.is_finite() && self.fps > 0.0) {
            return invalid("the frame rate must be positive");
        }
        let s = &self.segmentation;
        if !(s.length_s.is_finite() && s.length_s > 0.0 && s.hop_s.is_finite() && s.hop_s > 0.0) {
            return invalid("segments need a positive length and hop");
        }
        if self.half_window == 0 {
            return invalid("smoothing needs a half window of at least one frame");
        }
        if !(self.hold_speed.is_finite() && self.hold_speed >= 0.0) {
            return invalid("the hold speed must be a non-negative number");
        }
        Ok(())
    }

    /// The settings in the order rows are reported.
    pub fn settings(&self) -> Vec<Setting> {
        let mut out = Vec::new();
        for &system in &self.systems {
            for &mapping in &self.mappings {
                for &unit in &self.units {
                    for &offset in &self.offsets {
                        out.push(Setting {
                            system,
                            mapping,
                            unit,
                            offset,
                        });
                    }
                }
            }
        }
        out
    }
}

/// One setting of the chaotic variation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setting {
    pub system: System,
    pub mapping: Mapping,
    pub unit: UnitKind,
    pub offset: f64,
}

/// The direction seed `seed` moves the initial condition along (unit length).
pub fn seed_direction(seed: usize) -> [f64; 3] {
    if seed == 0 {
        return [-1.0, 0.0, 0.0];
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed as u64);
    loop {
        let v: [f64; 3] = [
            rng.gen_range(-1.0..=1.0),
            rng.gen_range(-1.0..=1.0),
            rng.gen_range(-1.0..=1.0),
        ];
        let length = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if length > 0.1 && length <= 1.0 {
            return [v[0] / length, v[1] / length, v[2] / length];
        }
    }
}

/// A seeded random shuffle of `units` source units with `boundaries` boundaries: the
/// source cut at `boundaries` random places into runs, and the runs played in a random
/// order in which no run is followed by the one that follows it in the source (so every
/// cut stays a boundary). Zero boundaries give the source itself.
pub fn random_shuffle(units: usize, boundaries: usize, seed: u64) -> Variation {
    let boundaries = boundaries.min(units.saturating_sub(1));
    if boundaries == 0 {
        return Variation::from_chosen((0..units).collect());
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut cuts: Vec<usize> = (1..units).collect();
    cuts.shuffle(&mut rng);
    cuts.truncate(boundaries);
    cuts.sort_unstable();
    let mut starts = vec![0];
    starts.extend(&cuts);
    let mut ends = cuts.clone();
    ends.push(units);
    let runs: Vec<(usize, usize)> = starts.into_iter().zip(ends).collect();
    let mut order: Vec<usize> = (0..runs.len()).collect();
    let mut best: Option<Variation> = None;
    for _attempt in 0..200 {
        order.shuffle(&mut rng);
        let chosen: Vec<usize> = order.iter().flat_map(|&r| runs[r].0..runs[r].1).collect();
        let variation = Variation::from_chosen(chosen);
        if variation.boundaries.len() == boundaries {
            return variation;
        }
        if best
            .as_ref()
            .is_none_or(|b| b.boundaries.len() < variation.boundaries.len())
        {
            best = Some(variation);
        }
    }
    best.expect("at least one attempt")
}

/// Replaces `half_window` frames on each side of every boundary (spans that touch are
/// merged) by `method`'s in-between from the frame before the span to the frame after
/// it, given up to [`SMOOTHING_CONTEXT`] frames of context. Each window is normalised
/// at its start A as under the in-betweening protocol, and moved back after. Returns
/// the clip and how many spans the method failed on (those keep their frames).
pub fn smooth_boundaries(
    clip: &Clip,
    boundaries: &[usize],
    method: &dyn Inbetween,
    half_window: usize,
) -> (Clip, usize) {
    let frames = clip.frames();
    let mut out = clip.clone();
    if frames < 3 {
        return (out, 0);
    }
    let mut spans: Vec<(usize, usize)> = Vec::new(); // replaced frames first..=last
    let mut sorted = boundaries.to_vec();
    sorted.sort_unstable();
    for b in sorted.into_iter().filter(|&b| b > 0 && b < frames) {
        let first = b.saturating_sub(half_window).max(1);
        let last = (b + half_window - 1).min(frames - 2);
        if first > last {
            continue;
        }
        match spans.last_mut() {
            Some(span) if first <= span.1 + 1 => span.1 = span.1.max(last),
            _ => spans.push((first, last)),
        }
    }
    let mut failed = 0;
    for (first, last) in spans {
        let a = first - 1;
        let context_start = (a + 1).saturating_sub(SMOOTHING_CONTEXT);
        let normalisation = Normalisation::at(&out.skeleton, &out.poses[a]);
        let context: Vec<Pose> = out.poses[context_start..=a]
            .iter()
            .map(|p| normalisation.apply(p))
            .collect();
        let target = normalisation.apply(&out.poses[last + 1]);
        let n = last - first + 1;
        let window = Window {
            skeleton: &out.skeleton,
            frame_time: out.frame_time,
            context: &context,
            target: &target,
            transition_frames: n,
        };
        match method.inbetween(&window) {
            Ok(poses) if crate::plausibility::frames_fit(&out.skeleton, &poses, n) => {
                for (slot, pose) in out.poses[first..=last].iter_mut().zip(poses) {
                    *slot = normalisation.undo(&pose);
                }
            }
            _ => failed += 1,
        }
    }
    (out, failed)
}

/// One clip to measure and what is known of how it was made.
struct Take {
    clip: Clip,
    /// Output frames where a new run starts.
    boundaries: Vec<usize>,
    fraction_kept: f64,
    opening_s: f64,
}

/// What one take measured.
struct TakeMeasures {
    features: SegmentFeatures,
    skating: Skating,
    outside: usize,
    judged: usize,
    jumps: Vec<f64>,
    boundaries: usize,
    fraction_kept: f64,
    opening_s: f64,
    hold_s: f64,
    failed_spans: usize,
}

/// What the runner learns from the corpus.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CorpusReference {
    pub clips: usize,
    pub segments: usize,
    /// The 99th percentile of per-frame change of a joint's local rotation, pooled over
    /// joints and frames (radians a frame at the protocol's rate), as the harness.
    pub change_p99: f64,
    /// The corpus's own diversity and physical scores (its reference values).
    pub div_k: Option<f64>,
    pub div_g: Option<f64>,
    pub pfc: Option<f64>,
    pub foot_skate: f64,
    /// The kinetic and geometric features' dimensions (0 in older reports): with fewer
    /// corpus segments than features the corpus's covariance is singular.
    #[serde(default)]
    pub kinetic_features: usize,
    #[serde(default)]
    pub geometric_features: usize,
}

struct Corpus {
    kinetic: Standardiser,
    geometric: Standardiser,
    kinetic_gaussian: Gaussian,
    geometric_gaussian: Gaussian,
    ranges: JointRanges,
    reference: CorpusReference,
}

/// One row of the report: a kind of clip, its setting, its smoothing, and the measures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariationRow {
    /// `source`, `chaos` or `shuffle`.
    pub kind: String,
    pub system: Option<String>,
    pub mapping: Option<String>,
    pub unit: Option<String>,
    pub offset: Option<f64>,
    /// `raw` or the smoothing method's name.
    pub method: String,
    pub takes: usize,
    pub segments: usize,
    pub fid_k: Option<f64>,
    pub fid_g: Option<f64>,
    /// Mean over sources of the diversity among one source's takes' segments.
    pub div_k: Option<f64>,
    pub div_g: Option<f64>,
    pub pfc: Option<f64>,
    /// Fraction of frames in which a foot skates.
    pub foot_skate: f64,
    /// Fraction of (frame, non-root joint) pairs outside the corpus's range.
    pub range_violations: f64,
    /// The largest boundary jump over the corpus's per-frame p99.
    pub jump_max_ratio: Option<f64>,
    /// The 99th percentile of boundary jumps over the corpus's per-frame p99.
    pub jump_p99_ratio: Option<f64>,
    /// Mean boundaries per take.
    pub boundaries: f64,
    /// Mean fraction of output units that are the source's unit at that position.
    pub fraction_kept: f64,
    /// Mean seconds of the opening that plays the source unchanged.
    pub opening_s: f64,
    /// Mean over takes of the longest held pose, seconds.
    pub longest_hold_s: f64,
    /// The same for the takes' sources.
    pub source_hold_s: f64,
    /// Smoothing spans the method failed on (kept raw).
    pub failed_spans: usize,
}

/// Everything a run measured, with its protocol and inputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariationReport {
    pub protocol: VariationProtocol,
    pub sources: Vec<String>,
    pub corpus_files: Vec<String>,
    pub methods: Vec<String>,
    pub corpus: CorpusReference,
    pub rows: Vec<VariationRow>,
}

/// What each number of a variation report's JSON measures, and in which unit, by key
/// (written beside the numbers: [`crate::ReportFile`]; docs/evaluation.md defines each).
pub const VARIATION_UNITS: [(&str, &str); 14] = [
    ("offset", "the variation's initial condition minus the reference's, along the seed's direction (seed 0's is -x)"),
    ("segments", "feature segments of protocol.segmentation's length_s seconds every hop_s seconds, pooled over the row's takes"),
    ("fid_k", "Frechet distance between Gaussians fitted to the row's and the corpus's kinetic segment features (66: each joint's mean horizontal and vertical kinetic energy and energy expenditure, in body heights per second), each z-scored with the corpus's mean and deviation; z-score squared; null with fewer than two segments"),
    ("fid_g", "the same over the 27 geometric relations (the fraction of a segment's frames each holds)"),
    ("div_k", "mean Euclidean distance over pairs of one source's takes' z-scored kinetic features, averaged over sources; z-score"),
    ("div_g", "the same over the geometric features"),
    ("pfc", "EDGE's physical foot contact score: mean over frames of (|root acceleration| / its largest) x left foot speed x right foot speed, feet in body heights per second, so (body heights per second) squared; lower is more physical"),
    ("foot_skate", "fraction (0 to 1) of frames in which a foot joint skates (the in-betweening harness's thresholds)"),
    ("range_violations", "fraction (0 to 1) of (frame, non-root joint) pairs whose local rotation is outside the corpus's range"),
    ("jump_max_ratio", "the largest per-frame change of any joint's local rotation around a boundary (half_window frames each side), over the corpus's change_p99; 1 is the p99"),
    ("jump_p99_ratio", "the 99th percentile of those boundary jumps over the corpus's change_p99"),
    ("change_p99", "the corpus's 99th percentile of per-frame change of a joint's local rotation, pooled over joints, in radians a frame at the protocol's fps (the printed table shows degrees)"),
    ("opening_s", "seconds of the variation's opening that play the source unchanged"),
    ("longest_hold_s", "the longest run in which no joint's local rotation turns faster than protocol.hold_speed radians per second, in seconds"),
];

impl crate::report::DescribedReport for VariationReport {
    const UNITS: &'static [(&'static str, &'static str)] = &VARIATION_UNITS;
}

/// How far a run has got, for a progress bar: takes made and measured of all.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VariationProgress {
    pub done: usize,
    pub total: usize,
}

fn learn_corpus(corpus: &[Clip], protocol: &VariationProtocol) -> Result<Corpus> {
    let mut features = SegmentFeatures::default();
    let mut skating = Skating::default();
    let mut divs_k = Vec::new();
    let mut divs_g = Vec::new();
    for clip in corpus {
        let f = SegmentFeatures::of_clip(
            clip,
            clip.body_size(),
            &protocol.segmentation,
            &protocol.geometric,
        );
        if let Some(feet) = FootContact::of_clip(clip, &protocol.skating) {
            skating.add(foot_skating(&clip.global_positions(), &feet));
        }
        features.extend(f);
    }
    if features.len() < 2 {
        return Err(EvalError::Invalid(format!(
            "the corpus gives {} segment(s) of {} s (a clip shorter than that is one segment); expected at least two to fit its Gaussians: more or longer corpus clips, or a shorter --segment",
            features.len(),
            protocol.segmentation.length_s
        )));
    }
    let kinetic = Standardiser::fit(&features.kinetic).expect("segments");
    let geometric = Standardiser::fit(&features.geometric).expect("segments");
    let zk: Vec<Vec<f64>> = features.kinetic.iter().map(|f| kinetic.apply(f)).collect();
    let zg: Vec<Vec<f64>> = features
        .geometric
        .iter()
        .map(|f| geometric.apply(f))
        .collect();
    divs_k.extend(diversity(&zk));
    divs_g.extend(diversity(&zg));
    let changes: Vec<f64> = corpus.iter().flat_map(per_frame_changes).collect();
    let change_p99 = quantile(changes, 0.99);
    if !(change_p99.is_finite() && change_p99 > 0.0) {
        return Err(EvalError::Invalid(
            "the corpus never moves: no per-frame change to compare jumps with".into(),
        ));
    }
    let ranges = JointRanges::from_clips(corpus)
        .ok_or_else(|| EvalError::Invalid("expected at least one corpus clip".into()))?;
    Ok(Corpus {
        kinetic_gaussian: Gaussian::fit(&zk).expect("segments"),
        geometric_gaussian: Gaussian::fit(&zg).expect("segments"),
        kinetic,
        geometric,
        ranges,
        reference: CorpusReference {
            clips: corpus.len(),
            segments: features.len(),
            change_p99,
            div_k: divs_k.first().copied(),
            div_g: divs_g.first().copied(),
            pfc: features.mean_foot_contact(),
            foot_skate: skating.fraction(),
            kinetic_features: zk[0].len(),
            geometric_features: zg[0].len(),
        },
    })
}

fn measure(
    take: &Take,
    body_size: f64,
    corpus: &Corpus,
    protocol: &VariationProtocol,
) -> TakeMeasures {
    let clip = &take.clip;
    let features =
        SegmentFeatures::of_clip(clip, body_size, &protocol.segmentation, &protocol.geometric);
    let skating = FootContact::of_clip(clip, &protocol.skating)
        .map(|feet| foot_skating(&clip.global_positions(), &feet))
        .unwrap_or_default();
    let (mut outside, mut judged) = (0, 0);
    for pose in &clip.poses {
        let (o, j) = corpus.ranges.violations(pose);
        outside += o;
        judged += j;
    }
    let h = protocol.half_window;
    let jumps = take
        .boundaries
        .iter()
        .map(|&b| {
            let first = b.saturating_sub(h).max(1);
            let last = (b + h).min(clip.frames().saturating_sub(1));
            (first..=last)
                .map(|f| clip.poses[f - 1].largest_joint_change(&clip.poses[f]))
                .fold(0.0, f64::max)
        })
        .collect();
    TakeMeasures {
        features,
        skating,
        outside,
        judged,
        jumps,
        boundaries: take.boundaries.len(),
        fraction_kept: take.fraction_kept,
        opening_s: take.opening_s,
        hold_s: longest_hold_s(&clip.poses, clip.frame_time, protocol.hold_speed),
        failed_spans: 0,
    }
}

/// Rows of measures accumulated over sources and seeds.
struct RowTally {
    /// Per source: its takes' measures.
    per_source: Vec<Vec<TakeMeasures>>,
}

fn summarise(
    kind: &str,
    setting: Option<&Setting>,
    method: &str,
    tally: &RowTally,
    corpus: &Corpus,
    source_holds: &[f64],
) -> VariationRow {
    let takes: Vec<&TakeMeasures> = tally.per_source.iter().flatten().collect();
    let zk = |m: &TakeMeasures| -> Vec<Vec<f64>> {
        m.features
            .kinetic
            .iter()
            .map(|f| corpus.kinetic.apply(f))
            .collect()
    };
    let zg = |m: &TakeMeasures| -> Vec<Vec<f64>> {
        m.features
            .geometric
            .iter()
            .map(|f| corpus.geometric.apply(f))
            .collect()
    };
    let all_k: Vec<Vec<f64>> = takes.iter().flat_map(|m| zk(m)).collect();
    let all_g: Vec<Vec<f64>> = takes.iter().flat_map(|m| zg(m)).collect();
    // One segment has no spread: no Gaussian to compare (as Div needs two).
    let fid = |features: &[Vec<f64>], reference: &Gaussian| {
        (features.len() >= 2)
            .then(|| Gaussian::fit(features).and_then(|g| frechet_distance(&g, reference)))
            .flatten()
    };
    let mean_of = |values: Vec<f64>| {
        if values.is_empty() {
            None
        } else {
            Some(values.iter().sum::<f64>() / values.len() as f64)
        }
    };
    let div = |per: &dyn Fn(&TakeMeasures) -> Vec<Vec<f64>>| {
        mean_of(
            tally
                .per_source
                .iter()
                .filter_map(|source| {
                    let pooled: Vec<Vec<f64>> = source.iter().flat_map(per).collect();
                    diversity(&pooled)
                })
                .collect(),
        )
    };
    let pfc = mean_of(
        takes
            .iter()
            .flat_map(|m| m.features.foot_contact.iter().copied())
            .collect(),
    );
    let mut skating = Skating::default();
    for m in &takes {
        skating.add(m.skating);
    }
    let outside: usize = takes.iter().map(|m| m.outside).sum();
    let judged: usize = takes.iter().map(|m| m.judged).sum();
    let jumps: Vec<f64> = takes.iter().flat_map(|m| m.jumps.iter().copied()).collect();
    let p99 = corpus.reference.change_p99;
    let n = takes.len().max(1) as f64;
    VariationRow {
        kind: kind.to_string(),
        system: setting.map(|s| s.system.name().to_string()),
        mapping: setting.map(|s| s.mapping.name().to_string()),
        unit: setting.map(|s| s.unit.name()),
        offset: setting.map(|s| s.offset),
        method: method.to_string(),
        takes: takes.len(),
        segments: all_k.len(),
        fid_k: fid(&all_k, &corpus.kinetic_gaussian),
        fid_g: fid(&all_g, &corpus.geometric_gaussian),
        div_k: div(&zk),
        div_g: div(&zg),
        pfc,
        foot_skate: skating.fraction(),
        range_violations: if judged == 0 {
            0.0
        } else {
            outside as f64 / judged as f64
        },
        jump_max_ratio: (!jumps.is_empty())
            .then(|| jumps.iter().copied().fold(0.0, f64::max) / p99),
        jump_p99_ratio: (!jumps.is_empty()).then(|| quantile(jumps.clone(), 0.99) / p99),
        boundaries: takes.iter().map(|m| m.boundaries as f64).sum::<f64>() / n,
        fraction_kept: takes.iter().map(|m| m.fraction_kept).sum::<f64>() / n,
        opening_s: takes.iter().map(|m| m.opening_s).sum::<f64>() / n,
        longest_hold_s: takes.iter().map(|m| m.hold_s).sum::<f64>() / n,
        source_hold_s: mean_of(source_holds.to_vec()).unwrap_or(0.0),
        failed_spans: takes.iter().map(|m| m.failed_spans).sum(),
    }
}

/// Checks that every source is on the corpus's skeleton (the same joints in the same
/// tree); `names` label the sources in the error.
fn check_skeletons(sources: &[Clip], names: &[String], corpus: &[Clip]) -> Result<()> {
    let reference = &corpus
        .first()
        .ok_or_else(|| EvalError::Invalid("expected at least one corpus clip".into()))?
        .skeleton;
    let joint_names = |s: &choreo_motion::Skeleton| -> Vec<String> {
        s.joints().iter().map(|j| j.name.clone()).collect()
    };
    for (index, clip) in corpus.iter().enumerate() {
        if !clip.skeleton.same_topology(reference)
            || joint_names(&clip.skeleton) != joint_names(reference)
        {
            return Err(EvalError::Invalid(format!(
                "corpus clip {} ({}) has {} main joints in another tree than the first corpus clip's {}; expected one skeleton",
                index + 1,
                clip.name,
                clip.skeleton.len(),
                reference.len()
            )));
        }
    }
    for (index, clip) in sources.iter().enumerate() {
        if !clip.skeleton.same_topology(reference)
            || joint_names(&clip.skeleton) != joint_names(reference)
        {
            let name = names
                .get(index)
                .cloned()
                .unwrap_or_else(|| clip.name.clone());
            return Err(EvalError::Invalid(format!(
                "{name}: its skeleton ({} main joints) is not the corpus's ({} main joints: {}); expected a source on the corpus's skeleton",
                clip.skeleton.len(),
                reference.len(),
                joint_names(reference).join(" ")
            )));
        }
    }
    Ok(())
}

/// Varies every source under `protocol` and measures the raw and smoothed variations
/// and the baselines against `corpus`. Clips must be prepared
/// ([`crate::prepare_clip`] at the protocol's rate); `source_names` label errors and
/// the report. `progress` is called after every take.
pub fn evaluate_variations(
    sources: &[Clip],
    source_names: &[String],
    corpus: &[Clip],
    methods: &[&dyn Inbetween],
    protocol: &VariationProtocol,
    progress: &mut dyn FnMut(VariationProgress),
) -> Result<VariationReport> {
    protocol.validate()?;
    if sources.is_empty() {
        return Err(EvalError::Invalid(
            "expected at least one source clip".into(),
        ));
    }
    check_skeletons(sources, source_names, corpus)?;
    let corpus_model = learn_corpus(corpus, protocol)?;
    let settings = protocol.settings();
    let per_setting = 2 * protocol.seeds * (1 + methods.len());
    let total = sources.len() * (1 + settings.len() * per_setting);
    let mut done = 0usize;
    let mut tick = |done: &mut usize| {
        *done += 1;
        progress(VariationProgress { done: *done, total });
    };

    let sizes: Vec<f64> = sources.iter().map(Clip::body_size).collect();
    let source_holds: Vec<f64> = sources
        .iter()
        .map(|c| longest_hold_s(&c.poses, c.frame_time, protocol.hold_speed))
        .collect();
    let mut rows = Vec::new();

    // The source itself.
    let mut tally = RowTally {
        per_source: Vec::new(),
    };
    for (clip, &size) in sources.iter().zip(&sizes) {
        let take = Take {
            clip: clip.clone(),
            boundaries: Vec::new(),
            fraction_kept: 1.0,
            opening_s: clip.duration_s(),
        };
        tally
            .per_source
            .push(vec![measure(&take, size, &corpus_model, protocol)]);
        tick(&mut done);
    }
    rows.push(summarise(
        "source",
        None,
        "raw",
        &tally,
        &corpus_model,
        &source_holds,
    ));

    let method_names: Vec<String> = methods.iter().map(|m| m.name().to_string()).collect();
    for setting in &settings {
        // [kind][method] -> per source -> takes
        let versions = 1 + methods.len();
        let mut tallies: Vec<Vec<RowTally>> = (0..2)
            .map(|_| {
                (0..versions)
                    .map(|_| RowTally {
                        per_source: (0..sources.len()).map(|_| Vec::new()).collect(),
                    })
                    .collect()
            })
            .collect();
        for (s, (clip, &size)) in sources.iter().zip(&sizes).enumerate() {
            let units = units_of(clip, &setting.unit).map_err(|e| {
                EvalError::Invalid(format!("{}: {e}", source_label(source_names, s, clip)))
            })?;
            let wrapping = Wrapping::new(setting.system, units.len());
            let varier = Varier::new(wrapping, units.len(), setting.mapping)
                .map_err(|e| EvalError::Invalid(e.to_string()))?;
            for seed in 0..protocol.seeds {
                let direction = seed_direction(seed);
                let reference = wrapping.reference_ic;
                let ic = [
                    reference[0] + setting.offset * direction[0],
                    reference[1] + setting.offset * direction[1],
                    reference[2] + setting.offset * direction[2],
                ];
                let chaotic = varier
                    .vary(ic, units.len())
                    .map_err(|e| EvalError::Invalid(e.to_string()))?;
                let shuffle_seed = (seed as u64) << 32 | s as u64;
                let shuffled = random_shuffle(units.len(), chaotic.boundaries.len(), shuffle_seed);
                for (k, variation) in [chaotic, shuffled].iter().enumerate() {
                    let assembled = assemble(clip, &units, variation)
                        .map_err(|e| EvalError::Invalid(e.to_string()))?;
                    let analysis = variation.analyse(units.len());
                    let opening_frame = assembled
                        .unit_start_frames
                        .get(analysis.opening)
                        .copied()
                        .unwrap_or(assembled.clip.frames());
                    let raw = Take {
                        clip: assembled.clip,
                        boundaries: assembled.boundary_frames,
                        fraction_kept: analysis.fraction_kept,
                        opening_s: opening_frame as f64 * clip.frame_time,
                    };
                    tallies[k][0].per_source[s].push(measure(&raw, size, &corpus_model, protocol));
                    tick(&mut done);
                    for (m, method) in methods.iter().enumerate() {
                        let (smoothed, failed) = smooth_boundaries(
                            &raw.clip,
                            &raw.boundaries,
                            *method,
                            protocol.half_window,
                        );
                        let take = Take {
                            clip: smoothed,
                            boundaries: raw.boundaries.clone(),
                            fraction_kept: raw.fraction_kept,
                            opening_s: raw.opening_s,
                        };
                        let mut measured = measure(&take, size, &corpus_model, protocol);
                        measured.failed_spans = failed;
                        tallies[k][m + 1].per_source[s].push(measured);
                        tick(&mut done);
                    }
                }
            }
        }
        for (k, kind) in ["chaos", "shuffle"].iter().enumerate() {
            for (v, tally) in tallies[k].iter().enumerate() {
                let method = if v == 0 { "raw" } else { &method_names[v - 1] };
                rows.push(summarise(
                    kind,
                    Some(setting),
                    method,
                    tally,
                    &corpus_model,
                    &source_holds,
                ));
            }
        }
    }
    Ok(VariationReport {
        protocol: protocol.clone(),
        sources: source_names.to_vec(),
        corpus_files: Vec::new(),
        methods: method_names,
        corpus: corpus_model.reference,
        rows,
    })
}

fn source_label(names: &[String], index: usize, clip: &Clip) -> String {
    names
        .get(index)
        .cloned()
        .unwrap_or_else(|| clip.name.clone())
}

fn cell(value: Option<f64>, digits: usize) -> String {
    match value {
        Some(v) if v.is_finite() => format!("{v:.digits$}"),
        _ => "-".into(),
    }
}

impl VariationReport {
    /// The table of every row, and the corpus's reference values, as markdown.
    pub fn markdown(&self) -> String {
        let mut text = String::new();
        let c = &self.corpus;
        let _ = writeln!(
            text,
            "corpus: {} clips, {} segments; Div_k {}, Div_g {}, PFC {}, foot skate {:.3}; per-frame change p99 {:.2} deg\n",
            c.clips,
            c.segments,
            cell(c.div_k, 2),
            cell(c.div_g, 2),
            cell(c.pfc, 3),
            c.foot_skate,
            c.change_p99.to_degrees()
        );
        if c.segments <= c.kinetic_features.max(c.geometric_features) {
            let _ = writeln!(
                text,
                "note: the corpus's {} segments are no more than its {} kinetic and {} geometric features: its covariances are singular, and FID weighs directions the corpus barely varies; compare FID between rows, not with other corpora (more corpus, or a shorter --hop, gives more segments)\n",
                c.segments, c.kinetic_features, c.geometric_features
            );
        }
        text.push_str("| kind | system | mapping | unit | offset | method | FID_k | FID_g | Div_k | Div_g | PFC | foot skate | range viol. | jump max/p99 | jump p99/p99 | boundaries | kept | opening s | hold s (source) |\n");
        text.push_str(
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for r in &self.rows {
            let _ = writeln!(
                text,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3} | {:.4} | {} | {} | {:.1} | {:.3} | {:.2} | {:.2} ({:.2}) |",
                r.kind,
                r.system.as_deref().unwrap_or("-"),
                r.mapping.as_deref().unwrap_or("-"),
                r.unit.as_deref().unwrap_or("-"),
                r.offset.map_or("-".into(), |o| format!("{o:e}")),
                r.method,
                cell(r.fid_k, 2),
                cell(r.fid_g, 2),
                cell(r.div_k, 2),
                cell(r.div_g, 2),
                cell(r.pfc, 3),
                r.foot_skate,
                r.range_violations,
                cell(r.jump_max_ratio, 1),
                cell(r.jump_p99_ratio, 1),
                r.boundaries,
                r.fraction_kept,
                r.opening_s,
                r.longest_hold_s,
                r.source_hold_s
            );
        }
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::method::Interpolation;
    use choreo_motion::synthetic::walking_clip;

    fn protocol(offsets: Vec<f64>) -> VariationProtocol {
        VariationProtocol {
            offsets,
            ..VariationProtocol::default()
        }
    }

    fn row<'a>(
        report: &'a VariationReport,
        kind: &str,
        offset: Option<f64>,
        method: &str,
    ) -> &'a VariationRow {
        report
            .rows
            .iter()
            .find(|r| r.kind == kind && r.offset == offset && r.method == method)
            .expect("the row")
    }

    #[test]
    fn the_source_against_itself_is_at_distance_zero_and_kept_whole() {
        let source = walking_clip(300, 0.4);
        let names = vec!["walk".to_string()];
        let methods: [&dyn Inbetween; 1] = [&Interpolation];
        let report = evaluate_variations(
            std::slice::from_ref(&source),
            &names,
            std::slice::from_ref(&source),
            &methods,
            &protocol(vec![0.0, 1.0]),
            &mut |_| {},
        )
        .unwrap();
        let itself = row(&report, "source", None, "raw");
        assert!(
            itself.fid_k.unwrap() < 1e-6 && itself.fid_g.unwrap() < 1e-6,
            "{itself:?}"
        );
        assert_eq!(itself.fraction_kept, 1.0);
        // Offset 0 replays the source exactly: no boundaries, all kept, FID 0, and
        // smoothing changes nothing.
        for method in ["raw", "interp"] {
            let replay = row(&report, "chaos", Some(0.0), method);
            assert_eq!(replay.fraction_kept, 1.0);
            assert_eq!(replay.boundaries, 0.0);
            assert!(replay.fid_k.unwrap() < 1e-6, "{replay:?}");
        }
        // A real offset departs: boundaries, fewer units kept, and a shuffle with the
        // same number of boundaries.
        let varied = row(&report, "chaos", Some(1.0), "raw");
        let shuffled = row(&report, "shuffle", Some(1.0), "raw");
        assert!(
            varied.boundaries > 0.0 && varied.fraction_kept < 1.0,
            "{varied:?}"
        );
        assert_eq!(shuffled.boundaries, varied.boundaries);
        assert!(varied.fid_k.unwrap() > 1e-3);
        // Interpolating the boundaries lowers the jumps there.
        let smoothed = row(&report, "chaos", Some(1.0), "interp");
        assert!(smoothed.jump_max_ratio.unwrap() < varied.jump_max_ratio.unwrap());
    }

    #[test]
    fn a_frozen_clip_has_the_worst_diversity_and_a_long_held_pose() {
        let corpus = walking_clip(300, 0.0);
        let mut frozen = corpus.clone();
        let pose = frozen.poses[17].clone();
        frozen.poses = vec![pose; 300];
        let moving = walking_clip(300, 1.1);
        let names = vec!["frozen".to_string(), "moving".to_string()];
        let report = |source: &Clip| {
            evaluate_variations(
                std::slice::from_ref(source),
                &names,
                std::slice::from_ref(&corpus),
                &[],
                &protocol(vec![1e-2]),
                &mut |_| {},
            )
            .unwrap()
        };
        let frozen_report = report(&frozen);
        let moving_report = report(&moving);
        let still = row(&frozen_report, "source", None, "raw");
        let alive = row(&moving_report, "source", None, "raw");
        assert_eq!(still.div_k.unwrap(), 0.0);
        assert_eq!(still.div_g.unwrap(), 0.0);
        assert!(alive.div_k.unwrap() > 0.0 && alive.div_g.unwrap() >= 0.0);
        // Held for the whole clip: 299 steps.
        assert!((still.longest_hold_s - 299.0 / 30.0).abs() < 1e-9);
        assert!(alive.longest_hold_s < 0.5, "{alive:?}");
        // Its variations too: every one of them is the same pose.
        let varied = row(&frozen_report, "chaos", Some(1e-2), "raw");
        assert_eq!(varied.div_k.unwrap(), 0.0);
    }

    #[test]
    fn shuffles_keep_the_boundary_count_and_are_seeded() {
        for (units, boundaries) in [(10, 1), (50, 7), (30, 29), (200, 120)] {
            let a = random_shuffle(units, boundaries, 3);
            assert_eq!(a.boundaries.len(), boundaries, "{units} {boundaries}");
            let mut sorted = a.chosen.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, (0..units).collect::<Vec<_>>());
            assert_eq!(a, random_shuffle(units, boundaries, 3));
        }
        assert_ne!(random_shuffle(100, 10, 1), random_shuffle(100, 10, 2));
        assert_eq!(random_shuffle(5, 0, 1).chosen, vec![0, 1, 2, 3, 4]);
    }

    #[test]
    fn smoothing_replaces_the_frames_around_each_boundary() {
        let clip = walking_clip(120, 0.0);
        // Jump from frame 39 to frame 80 at output frame 40.
        let mut jumped = clip.clone();
        jumped.poses = clip.poses[..40]
            .iter()
            .chain(&clip.poses[80..])
            .cloned()
            .collect();
        let (smoothed, failed) = smooth_boundaries(&jumped, &[40], &Interpolation, 4);
        assert_eq!(failed, 0);
        assert_eq!(smoothed.frames(), jumped.frames());
        // Frames 36..=43 are replaced; 35 and 44 are kept.
        assert_eq!(smoothed.poses[35], jumped.poses[35]);
        assert_eq!(smoothed.poses[44], jumped.poses[44]);
        assert_ne!(smoothed.poses[40], jumped.poses[40]);
        let jump = |c: &Clip| {
            (36..=44)
                .map(|f| c.poses[f - 1].largest_joint_change(&c.poses[f]))
                .fold(0.0, f64::max)
        };
        assert!(jump(&smoothed) < 0.5 * jump(&jumped));
        // Halfway between A (frame 35) and B (frame 44) in root position too.
        let mid = smoothed.poses[39].root_position.x;
        let (a, b) = (
            jumped.poses[35].root_position.x,
            jumped.poses[44].root_position.x,
        );
        assert!((mid - (a + 4.0 / 9.0 * (b - a))).abs() < 1e-6);
    }

    #[test]
    fn bad_requests_are_refused() {
        let clip = walking_clip(300, 0.0);
        let names = vec!["walk".to_string()];
        let run = |protocol: &VariationProtocol, corpus: &[Clip]| {
            evaluate_variations(
                std::slice::from_ref(&clip),
                &names,
                corpus,
                &[],
                protocol,
                &mut |_| {},
            )
        };
        let error = run(&protocol(Vec::new()), std::slice::from_ref(&clip)).unwrap_err();
        assert!(error.to_string().contains("offset"), "{error}");
        assert!(run(&protocol(vec![1.0]), &[]).is_err());
        let mut joints = choreo_motion::synthetic::two_joint_skeleton().into_joints();
        joints[1].name = "l_hip".into();
        let other = choreo_motion::Skeleton::new(joints).unwrap();
        let mut elsewhere = clip.clone();
        elsewhere.skeleton = other;
        for pose in &mut elsewhere.poses {
            pose.rotations.truncate(2);
        }
        let error = run(&protocol(vec![1.0]), std::slice::from_ref(&elsewhere)).unwrap_err();
        assert!(
            error.to_string().starts_with("walk: its skeleton"),
            "{error}"
        );
    }
}
