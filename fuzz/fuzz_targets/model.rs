//! The tween model loader on arbitrary bytes: a model or an error, never a panic or
//! hang. Whatever it accepts must survive what the commands do with a model: its
//! statistics, writing and reading it back, and a short tween between rest postures.
#![no_main]

use choreo_motion::Pose;
use choreo_tween::stats::joint_stats;
use choreo_tween::model::Model;
use choreo_tween::{TweenOptions, TweenRequest, Tweener};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.json");
    let Ok(model) = Model::from_json(text, path) else {
        return;
    };
    let _ = joint_stats(&model);
    let written = match model.to_json() {
        Ok(written) => written,
        Err(error) => panic!("a loaded model cannot be written: {error}"),
    };
    if let Err(error) = Model::from_json(&written, path) {
        panic!("a loaded model does not read back after writing: {error}");
    }
    let skeleton = model.skeleton.clone();
    let rest = Pose::rest(&skeleton);
    let context = vec![rest.clone(); 10];
    let tweener = Tweener::new(model, TweenOptions::default());
    let _ = tweener.tween(&TweenRequest {
        skeleton: &skeleton,
        frame_time: 1.0 / 30.0,
        context: &context,
        target: &rest,
        frames: Some(3),
        sample_seed: None,
    });
});
