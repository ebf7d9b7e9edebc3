//! Model files that made the loader panic, found while fuzzing `fuzz/` target `model`
//! and by hand: each must now be an error naming the file.

use choreo_motion::synthetic::dance_clip;
use choreo_tween::learn::{learn, LearnOptions};
use choreo_tween::model::Model;
use std::path::Path;

fn learned_model_json() -> serde_json::Value {
    let corpus: Vec<_> = (0..2).map(|v| dance_clip(v, 120, 30.0)).collect();
    let model = learn(&corpus, &LearnOptions::default()).expect("a model");
    serde_json::from_str(&model.to_json().expect("the model writes")).expect("the model JSON")
}

#[test]
fn a_parent_beyond_the_skeleton_is_an_error_not_a_panic() {
    let mut json = learned_model_json();
    // Joint 1's parent made 99 consistently in the skeleton, the joint and its table:
    // every cross-check agrees, and the parent indexes past the joints.
    json["skeleton"]["joints"][1]["parent"] = 99.into();
    json["joints"][1]["parent"] = 99.into();
    json["network"][1]["parent"] = 99.into();
    let error = Model::from_json(&json.to_string(), Path::new("bad.json"))
        .expect_err("a parent beyond the skeleton")
        .to_string();
    assert!(
        error.starts_with(
            "bad.json:1: expected a choreo-tween model (a skeleton with parents first"
        ),
        "{error}"
    );
}

#[test]
fn a_parent_after_its_child_is_an_error_not_a_panic() {
    let mut json = learned_model_json();
    json["skeleton"]["joints"][1]["parent"] = 3.into();
    json["joints"][1]["parent"] = 3.into();
    json["network"][1]["parent"] = 3.into();
    let error = Model::from_json(&json.to_string(), Path::new("bad.json"))
        .expect_err("a parent after its child")
        .to_string();
    assert!(error.contains("comes before its parent"), "{error}");
    // The unmodified model still loads.
    let json = learned_model_json();
    assert!(Model::from_json(&json.to_string(), Path::new("good.json")).is_ok());
}
