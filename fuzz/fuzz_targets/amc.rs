//! The AMC reader on arbitrary bytes, against a fixed hand-made skeleton
//! (`seeds/asf/small.asf`): motion or an error, never a panic or hang. Whatever it
//! accepts converts to a finite clip whose BVH reads back.
#![no_main]

use choreo_motion::asf::{max_conversion_error, parse_amc, parse_asf};
use choreo_motion::bvh::{parse_bvh, write_bvh};
use libfuzzer_sys::fuzz_target;
use std::path::Path;
use std::sync::OnceLock;

static SKELETON: &str = include_str!("../seeds/asf/small.asf");

fuzz_target!(|data: &[u8]| {
    static ASF: OnceLock<choreo_motion::asf::Asf> = OnceLock::new();
    let asf =
        ASF.get_or_init(|| parse_asf(SKELETON, Path::new("small.asf")).expect("the seed ASF"));
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(amc) = parse_amc(text, Path::new("fuzz.amc"), asf) else {
        return;
    };
    let clip = asf.clip(&amc, 120.0, "fuzz").expect("a clip at 120 fps");
    assert_eq!(clip.frames(), amc.frames.len());
    assert!(clip.poses.iter().all(|pose| pose.is_finite()));
    assert!(max_conversion_error(asf, &amc, &clip).is_finite());
    let written = write_bvh(&clip);
    if let Err(error) = parse_bvh(&written, Path::new("fuzz.bvh")) {
        panic!("the BVH of an AMC motion does not read back: {error}\n{written}");
    }
});
