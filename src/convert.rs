//! `choreo convert`: AMC or BVH in, BVH out, optionally reduced to fewer joints
//! (`--joints`) and resampled (`--fps`).

use crate::cli::ConvertArgs;
use crate::output::{check_output, write_atomically, BVH_FILE};
use anyhow::{Context, Result};
use choreo_motion::bvh::write_bvh;
use choreo_motion::load::{clip_format, find_asf, load_clip, ClipFormat};
use choreo_motion::resample::resample;

pub fn run(args: &ConvertArgs) -> Result<()> {
    let options = crate::load_options(&args.amc);
    let mut inputs = vec![args.input.clone()];
    if clip_format(&args.input) == Some(ClipFormat::Amc) {
        if let Ok(asf) = find_asf(&args.input, &options) {
            inputs.push(asf);
        }
    }
    check_output(&args.output, &BVH_FILE, &inputs)?;
    let clip = load_clip(&args.input, &options)?;
    let in_file = || args.input.display().to_string();
    let mut clip = args.joints.apply(&clip).with_context(in_file)?;
    if let Some(fps) = args.fps {
        clip = resample(&clip, fps).with_context(in_file)?;
    }
    write_atomically(&args.output, write_bvh(&clip).as_bytes())
}
