//! `choreo convert`: AMC or BVH in, BVH out.

use crate::cli::ConvertArgs;
use crate::output::{refuse_overwriting_inputs, write_atomically};
use anyhow::Result;
use choreo_motion::bvh::write_bvh;
use choreo_motion::load::{clip_format, find_asf, load_clip, ClipFormat};

pub fn run(args: &ConvertArgs) -> Result<()> {
    let options = crate::load_options(&args.amc);
    let mut inputs = vec![args.input.clone()];
    if clip_format(&args.input) == Some(ClipFormat::Amc) {
        if let Ok(asf) = find_asf(&args.input, &options) {
            inputs.push(asf);
        }
    }
    refuse_overwriting_inputs(&args.output, &inputs)?;
    let clip = load_clip(&args.input, &options)?;
    // Transformations of the loaded clip (joint reduction, resampling) go here,
    // between loading and writing.
    write_atomically(&args.output, write_bvh(&clip).as_bytes())
}
