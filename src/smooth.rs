//! `choreo smooth`: replace a clip's jarring boundaries by corpus-based tweens.

use crate::cli::SmoothArgs;
use crate::output::{check_output, refuse_overwriting_inputs, write_atomically, BVH_FILE};
use anyhow::{bail, Context, Result};
use choreo_chaos::map::VariationMap;
use choreo_motion::bvh::write_bvh;
use choreo_motion::load::{load_clip, LoadOptions};
use choreo_motion::reduce::reduce_to_main_joints;
use choreo_motion::restore::{on_original_skeleton, OnSkeleton};
use choreo_motion::Clip;
use choreo_tween::smooth::{
    check_smoothable, detect_boundaries_at, replaced_frames, skeleton_note, smooth_with,
    smoothing_summary,
};
use std::path::{Path, PathBuf};

pub fn run(args: &SmoothArgs) -> Result<()> {
    let options = crate::load_options(&args.amc);
    let mut inputs = args.corpus.clone();
    inputs.push(args.input.clone());
    inputs.extend(args.map.clone());
    check_output(&args.output, &BVH_FILE, &inputs)?;
    let beside = raw_beside(&args.output);
    refuse_overwriting_inputs(&beside, &inputs)?;
    let mut clip = load_clip(&args.input, &options)?;
    let boundaries = match args.map.as_deref() {
        Some(path) => {
            let map = VariationMap::read(path)?;
            map.check_clip(path, &args.input, clip.frames())?;
            Some(map.boundaries)
        }
        None => None,
    };
    if let Some(boundaries) = &boundaries {
        // The rule vary applies: a clip it already continued is left as it is.
        args.root
            .path
            .apply(&clip.skeleton, &mut clip.poses, boundaries);
    }
    let smoothed = Smoother::new(&args.corpus, &options, args.tweening)
        .smooth(&clip, boundaries.as_deref(), args.window)
        .with_context(|| format!("{}: cannot smooth", args.input.display()))?;
    write_atomically(&args.output, write_bvh(&smoothed.clip).as_bytes())?;
    if let Some(raw) = &smoothed.raw_on_main_joints {
        write_atomically(&beside, write_bvh(raw).as_bytes())?;
        say!(
            "({} is the input on the same {} main joints, to compare with)",
            beside.display(),
            raw.skeleton.len()
        );
    }
    Ok(())
}

/// Where the input reduced to the main joints is written when the smoothed clip
/// cannot keep the input's skeleton: `OUT.raw.bvh` beside `OUT.bvh`.
fn raw_beside(output: &Path) -> PathBuf {
    let stem = output
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    output.with_file_name(format!("{stem}.raw.bvh"))
}

/// A smoothed clip, on the input's skeleton where that is faithful.
pub struct Smoothed {
    pub clip: Clip,
    /// When `clip` is on the main joints instead of the input's skeleton: the input
    /// reduced to the same joints, so that the two can be compared frame by frame.
    pub raw_on_main_joints: Option<Clip>,
}

/// What `--smooth` of vary and splice asks for: `None` without it (where a
/// `--path-weight` has nothing to weigh), else a [`Smoother`] of its corpus.
pub fn smoother_if_asked<'a>(
    smoothing: &'a crate::cli::SmoothingArgs,
    options: &'a LoadOptions,
) -> Result<Option<Smoother<'a>>> {
    if !smoothing.smooth {
        if smoothing.tweening.path_weight.is_some() {
            bail!("--path-weight weights the tweens of --smooth; without --smooth there are none");
        }
        return Ok(None);
    }
    Ok(Some(Smoother::new(
        &smoothing.corpus,
        options,
        smoothing.tweening,
    )))
}

/// Smooths a command's clips with one model of `corpus`, learned at the first clip's
/// rate when it is smoothed (a command's clips share their skeleton and rate) and
/// checked against its skeleton.
pub struct Smoother<'a> {
    corpus: &'a [PathBuf],
    options: &'a LoadOptions,
    method: crate::cli::TweenMethodArgs,
    tweening: Option<choreo_tween::corpus::Tweening>,
}

impl<'a> Smoother<'a> {
    pub fn new(
        corpus: &'a [PathBuf],
        options: &'a LoadOptions,
        method: crate::cli::TweenMethodArgs,
    ) -> Smoother<'a> {
        Smoother {
            corpus,
            options,
            method,
            tweening: None,
        }
    }

    /// The model, learned on first use at the rate of `reduced` (a clip on the main
    /// joints), refusing a corpus on another skeleton.
    fn model(&mut self, reduced: &Clip) -> Result<&choreo_tween::corpus::Tweening> {
        if self.tweening.is_none() {
            let tweening = crate::corpus::tweening_from(
                self.corpus,
                self.options,
                self.method,
                reduced.fps(),
                &reduced.skeleton,
            )?;
            tweening.check_skeleton(&reduced.skeleton).with_context(|| {
                format!(
                    "the corpus {} is on another skeleton; pass --corpus with clips on this one's (or a model learned from them)",
                    crate::corpus::shown_paths(self.corpus)
                )
            })?;
            self.tweening = Some(tweening);
        }
        Ok(self.tweening.as_ref().expect("learned above"))
    }

    /// `clip` smoothed at `boundaries` (a variation's, `source` naming its files in
    /// errors), on the input's skeleton where that is faithful.
    pub fn smooth_at(&mut self, source: &str, clip: &Clip, boundaries: &[usize]) -> Result<Clip> {
        let smoothed = self
            .smooth(clip, Some(boundaries), None)
            .with_context(|| format!("{source}: cannot smooth"))?;
        Ok(smoothed.clip)
    }

    /// Reduces `clip` to the main joints, smooths it at `boundaries` (or the detected
    /// ones), prints the summary, and puts the result back on the input's skeleton
    /// where the main joints then stay where the smoothing put them.
    pub fn smooth(
        &mut self,
        clip: &Clip,
        boundaries: Option<&[usize]>,
        window: Option<usize>,
    ) -> Result<Smoothed> {
        let reduced = reduce_to_main_joints(clip)
            .with_context(|| format!("{}: cannot reduce to the main joints", clip.name))?;
        check_smoothable(&reduced)?;
        let tweening = self.model(&reduced)?;
        let change_p99 = tweening.change_p99();
        let considered = match boundaries {
            Some(given) => given.to_vec(),
            None => detect_boundaries_at(change_p99, &reduced),
        };
        let (smoothed, reports) = smooth_with(
            &tweening.smoothing_method(),
            change_p99,
            &reduced,
            &considered,
            window,
        )?;
        let threshold = change_p99 * reduced.frame_time;
        say_text!(
            "{}",
            smoothing_summary(&considered, &reports, threshold, boundaries.is_some())
        );
        let on_skeleton = on_original_skeleton(clip, smoothed, &replaced_frames(&reports))?;
        if let Some(note) = skeleton_note(clip, &on_skeleton) {
            say!("{note}");
        }
        // Where the input's skeleton is not faithful, the input on the main joints is
        // written beside it, to compare with.
        let raw_on_main_joints =
            matches!(on_skeleton, OnSkeleton::Unfaithful { .. }).then_some(reduced);
        Ok(Smoothed {
            clip: on_skeleton.into_clip(),
            raw_on_main_joints,
        })
    }
}
