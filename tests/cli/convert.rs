//! `choreo convert`: AMC or BVH in, BVH out, never onto an input.

use crate::info::choreo;
use choreo_motion::bvh::read_bvh;
use choreo_motion::load::{load_clip, LoadOptions};

#[test]
fn converts_a_cmu_ballet_take_to_bvh_with_the_same_motion() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = dir.join("cmu-ballet/05_06.amc");
    let out = work.path().join("nested/05_06.bvh");
    let output = choreo(&[
        "convert",
        take.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let original = load_clip(&take, &LoadOptions::default()).unwrap();
    let converted = read_bvh(&out).unwrap();
    assert_eq!(converted.frames(), original.frames());
    assert_eq!(converted.skeleton.len(), 31);
    assert_eq!(converted.frame_time, 1.0 / 120.0);
    let height = original.body_size();
    let worst = original
        .global_positions()
        .iter()
        .zip(converted.global_positions())
        .flat_map(|(a, b)| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (*x - y).length())
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max);
    assert!(worst < 1e-4 * height, "{worst} of height {height}");
    // No temporary file is left beside the output.
    let leftovers: Vec<_> = std::fs::read_dir(out.parent().unwrap()).unwrap().collect();
    assert_eq!(leftovers.len(), 1);
}

#[test]
fn converts_bvh_keeping_the_frame_time_text() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let input = dir.join("bandai-namco-1/data/dataset-1_dance-short_normal_001.bvh");
    let out = work.path().join("dance.bvh");
    let output = choreo(&[
        "convert",
        input.to_str().unwrap(),
        "--output",
        out.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("\nFrame Time: 0.0333333\n"));
    assert!(text.contains("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"));
}

#[test]
fn refuses_to_write_onto_its_input() {
    let work = tempfile::tempdir().unwrap();
    let input = work.path().join("a.bvh");
    let bvh = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n0 0 0\n";
    std::fs::write(&input, bvh).unwrap();
    let output = choreo(&[
        "convert",
        input.to_str().unwrap(),
        "-o",
        input.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert!(
        stderr.contains("refusing to write the output onto an input"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(&input).unwrap(), bvh);
    // A bad input writes nothing.
    let bad = work.path().join("bad.bvh");
    std::fs::write(&bad, "HIERARCHY\nROOT a\n{\n").unwrap();
    let out = work.path().join("out.bvh");
    let output = choreo(&[
        "convert",
        bad.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(2));
    assert!(!out.exists());
}
