//! What the measuring examples share (`mod common;` in each).

use choreo_eval::{prepare_clip, Protocol};
use choreo_motion::load::{load_clip, LoadOptions};
use choreo_motion::Clip;
use std::path::PathBuf;

/// The comma-separated clip files of `list`, loaded (AMC at 120 fps) and prepared for
/// `protocol` as the harness prepares them.
pub fn prepared(list: &str, protocol: &Protocol) -> Vec<Clip> {
    let options = LoadOptions {
        asf: None,
        amc_fps: 120.0,
        up: Default::default(),
    };
    list.split(',')
        .map(|path| {
            let clip = load_clip(&PathBuf::from(path), &options).expect("the clip loads");
            prepare_clip(&clip, protocol).expect("the clip prepares")
        })
        .collect()
}
