//! The BVH reader on arbitrary bytes: it must return a clip or an error, never panic
//! or hang; and whatever it accepts, the writer must turn into BVH it reads back.
#![no_main]

use choreo_motion::bvh::{parse_bvh, write_bvh};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.bvh");
    let Ok(clip) = parse_bvh(text, path) else {
        return;
    };
    assert!(clip.frames() > 0);
    assert!(clip.poses.iter().all(|pose| pose.is_finite()));
    let written = write_bvh(&clip);
    let again = match parse_bvh(&written, path) {
        Ok(again) => again,
        Err(error) => panic!("the writer's output does not read back: {error}\n{written}"),
    };
    assert_eq!(again.frames(), clip.frames());
    assert!(again.skeleton.same_topology(&clip.skeleton));
});
