//! `choreo smooth`: replace a clip's jarring boundaries by corpus-based tweens.

use crate::cli::SmoothArgs;
use crate::output::{refuse_overwriting_inputs, write_atomically};
use anyhow::{Context, Result};
use choreo_chaos::map::VariationMap;
use choreo_motion::bvh::write_bvh;
use choreo_motion::load::{load_clip, LoadOptions};
use choreo_motion::reduce::reduce_to_main_joints;
use choreo_motion::Clip;
use choreo_tween::smooth::{detect_boundaries_at, smooth_with};
use std::path::PathBuf;

pub fn run(args: &SmoothArgs) -> Result<()> {
    let options = crate::load_options(&args.amc);
    let mut inputs = args.corpus.clone();
    inputs.push(args.input.clone());
    inputs.extend(args.map.clone());
    refuse_overwriting_inputs(&args.output, &inputs)?;
    let mut clip = load_clip(&args.input, &options)?;
    let boundaries = args
        .map
        .as_deref()
        .map(|path| VariationMap::read(path).map(|map| map.boundaries))
        .transpose()?;
    if let Some(boundaries) = &boundaries {
        // The rule vary applies: a clip it already continued is left as it is.
        args.root.apply(&clip.skeleton, &mut clip.poses, boundaries);
    }
    let smoothed = smooth_with_corpus(
        &clip,
        &args.corpus,
        &options,
        boundaries.as_deref(),
        args.window,
        args.method,
    )
    .with_context(|| format!("{}: cannot smooth", args.input.display()))?;
    write_atomically(&args.output, write_bvh(&smoothed).as_bytes())
}

/// Reduces `clip` to the main joints, smooths it at `boundaries` (or the detected ones)
/// with a model from `corpus`, and prints each boundary's jump before and after.
pub fn smooth_with_corpus(
    clip: &Clip,
    corpus: &[PathBuf],
    options: &LoadOptions,
    boundaries: Option<&[usize]>,
    window: Option<usize>,
    method: crate::cli::TweenMethodName,
) -> Result<Clip> {
    let clip = reduce_to_main_joints(clip)
        .with_context(|| format!("{}: cannot reduce to the main joints", clip.name))?;
    let tweening = crate::corpus::tweening_from(corpus, options, method, clip.fps())?;
    let change_p99 = tweening.change_p99();
    let boundaries = match boundaries {
        Some(b) => b.to_vec(),
        None => detect_boundaries_at(change_p99, &clip),
    };
    let (smoothed, reports) =
        smooth_with(tweening.as_method(), change_p99, &clip, &boundaries, window)?;
    let threshold = change_p99 * clip.frame_time;
    println!(
        "{} boundaries; jumps in degrees (largest joint change per frame), corpus p99 {:.2}",
        reports.len(),
        threshold.to_degrees()
    );
    for r in &reports {
        println!(
            "frame {:>6}: before {:>7.2}  after {:>6.2}  ({}) frames {}..={}",
            r.frame,
            r.before.to_degrees(),
            r.after.to_degrees(),
            if r.after <= r.threshold {
                "within p99"
            } else {
                "above p99"
            },
            r.first,
            r.last
        );
    }
    Ok(smoothed)
}
