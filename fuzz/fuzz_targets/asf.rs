//! The ASF reader on arbitrary bytes: a skeleton or an error, never a panic or hang.
//! Whatever it accepts must give a valid skeleton, a rest clip and BVH that reads back.
#![no_main]

use choreo_motion::asf::{parse_amc, parse_asf};
use choreo_motion::bvh::{parse_bvh, write_bvh};
use choreo_motion::Skeleton;
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(asf) = parse_asf(text, Path::new("fuzz.asf")) else {
        return;
    };
    let (skeleton, _) = asf.skeleton();
    if let Err(problem) = Skeleton::new(skeleton.joints().to_vec()) {
        panic!("the ASF gives an invalid skeleton: {problem}");
    }
    // One frame at rest: every AMC of this skeleton reduces to this shape.
    let amc = parse_amc("1\n", Path::new("fuzz.amc"), &asf).expect("a one-frame AMC");
    let clip = asf.clip(&amc, 120.0, "fuzz").expect("a clip at 120 fps");
    assert!(clip.poses.iter().all(|pose| pose.is_finite()));
    let written = write_bvh(&clip);
    if let Err(error) = parse_bvh(&written, Path::new("fuzz.bvh")) {
        panic!("the BVH of an ASF skeleton does not read back: {error}\n{written}");
    }
});
