//! `choreo splice`: a hand-shuffled sequence from segments of one or several clips.

use crate::cli::SpliceArgs;
use crate::counted::counted;
use crate::output::{
    check_output, refuse_overwriting_inputs, write_atomically, BVH_FILE, JSON_MAP,
};
use anyhow::{Context, Result};
use choreo_chaos::map::VariationMap;
use choreo_chaos::splice::{on_one_skeleton, splice, Segment, SegmentSpec};
use choreo_motion::bvh::write_bvh;
use choreo_motion::load::{clip_format, find_asf, load_clip, ClipFormat};
use std::path::PathBuf;

pub fn run(args: &SpliceArgs) -> Result<()> {
    let options = crate::load_options(&args.amc);
    let specs = args
        .segments
        .iter()
        .map(|text| text.parse::<SegmentSpec>())
        .collect::<Result<Vec<_>, _>>()?;

    // Each file once, in the order first named.
    let mut files: Vec<PathBuf> = Vec::new();
    for spec in &specs {
        if !files.contains(&spec.file) {
            files.push(spec.file.clone());
        }
    }
    let mut inputs = files.clone();
    for file in &files {
        if clip_format(file) == Some(ClipFormat::Amc) {
            inputs.extend(find_asf(file, &options).ok());
        }
    }
    inputs.extend(args.smoothing.corpus.iter().cloned());
    check_output(&args.output, &BVH_FILE, &inputs)?;
    if let Some(map) = &args.map {
        check_output(map, &JSON_MAP, &inputs)?;
        refuse_overwriting_inputs(map, std::slice::from_ref(&args.output))
            .context("--map and -o name the same file")?;
    }

    let clips = files
        .iter()
        .map(|file| load_clip(file, &options))
        .collect::<Result<Vec<_>, _>>()?;
    let clips = on_one_skeleton(clips)?;
    let segments = specs
        .iter()
        .map(|spec| {
            let clip = files.iter().position(|f| *f == spec.file).unwrap_or(0);
            Ok(Segment {
                clip,
                frames: spec.frames_in(&clips[clip])?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let spliced = splice(&clips, &segments, args.root.path)?;
    let boundary_frames = spliced.boundary_frames.clone();

    say!(
        "{}, {} ({:.3} s), {} at frames {:?}",
        counted(segments.len(), "segment", "segments"),
        counted(spliced.clip.frames(), "frame", "frames"),
        spliced.clip.duration_s(),
        counted(spliced.boundary_frames.len(), "boundary", "boundaries"),
        spliced.boundary_frames
    );
    let sources: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    let smoother = crate::smooth::smoother_if_asked(&args.smoothing, &options)?;
    let output_clip = match smoother {
        Some(mut smoother) => {
            smoother.smooth_at(&sources.join(", "), &spliced.clip, &spliced.boundary_frames)?
        }
        None => spliced.clip,
    };
    write_atomically(&args.output, write_bvh(&output_clip).as_bytes())?;
    if let Some(path) = &args.map {
        let map = VariationMap::of_segments(&sources, &segments, &boundary_frames)
            .describing(&args.output, output_clip.frames());
        write_atomically(path, map.to_json().as_bytes())?;
    }
    Ok(())
}
