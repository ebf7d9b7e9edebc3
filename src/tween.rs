//! `choreo tween`: corpus-based in-betweening from FILE@FRAME to FILE@FRAME.

use crate::cli::TweenArgs;
use crate::counted::counted;
use crate::output::{check_output, write_atomically, BVH_FILE};
use anyhow::{bail, Context, Result};
use choreo_motion::bvh::write_bvh;
use choreo_motion::load::{load_clip, LoadOptions};
use choreo_motion::reduce::reduce_to_main_joints;
use choreo_motion::{Clip, FrameRef};
use choreo_tween::TweenRequest;
use std::path::PathBuf;

/// Splits `FILE@FRAME` (FRAME a frame number from 0 or a time such as `1.5s`).
pub fn parse_posture(text: &str) -> Result<(PathBuf, FrameRef)> {
    let Some((file, frame)) = text.rsplit_once('@') else {
        bail!(
            "{text}: expected FILE@FRAME (a frame number counted from 0, or a time such as 1.5s)"
        );
    };
    let frame: FrameRef = frame
        .parse()
        .map_err(|e: String| anyhow::anyhow!("{text}: expected FILE@FRAME: {e}"))?;
    Ok((PathBuf::from(file), frame))
}

fn load_posture(text: &str, options: &LoadOptions) -> Result<(Clip, usize, PathBuf)> {
    let (path, frame) = parse_posture(text)?;
    let clip = reduce_to_main_joints(&load_clip(&path, options)?)
        .with_context(|| format!("{}: cannot reduce to the main joints", path.display()))?;
    let frame = frame
        .frame_in(&clip)
        .with_context(|| format!("{}: no posture there", path.display()))?;
    Ok((clip, frame, path))
}

pub fn run(args: &TweenArgs) -> Result<()> {
    let options = crate::load_options(&args.amc);
    let (from, a, from_path) = load_posture(&args.from, &options)?;
    let (to, b, to_path) = load_posture(&args.to, &options)?;
    TweenRequest::check_target_body((&args.from, &from), (&args.to, &to))?;
    let mut inputs = args.corpus.clone();
    inputs.extend([from_path, to_path]);
    check_output(&args.output, &BVH_FILE, &inputs)?;
    let tweening = crate::corpus::tweening_from(
        &args.corpus,
        &options,
        args.tweening,
        from.fps(),
        &from.skeleton,
    )?;
    let request = TweenRequest {
        sample_seed: if args.sample { args.seed } else { None },
        ..TweenRequest::from_frame(&from, a, &to.poses[b], args.frames)
    };
    let (poses, explained) = tweening.tween_explained(&request).with_context(|| {
        format!(
            "cannot tween from {} to {} with the corpus {}",
            args.from,
            args.to,
            crate::corpus::shown_paths(&args.corpus)
        )
    })?;
    if let Some(note) = request.from_rest_note() {
        eprintln!(
            "choreo: note: --from {} is the clip's first frame, {note}",
            args.from
        );
    }
    if args.explain {
        say_text!("{explained}");
    }
    if args.frames.is_none() {
        let between = poses.len().saturating_sub(2);
        say!(
            "free length: {} between A and B ({:.2} s at {:.3} fps), as long as the corpus takes between such postures; --frames N sets it",
            counted(between, "frame", "frames"),
            (between + 1) as f64 * from.frame_time,
            from.fps()
        );
    }
    let clip = Clip {
        name: "tween".into(),
        skeleton: from.skeleton.clone(),
        frame_time: from.frame_time,
        poses,
    };
    write_atomically(&args.output, write_bvh(&clip).as_bytes())
}
