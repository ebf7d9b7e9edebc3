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

/// Runs `choreo convert` and returns the written clip, failing with stderr if it fails.
fn convert_ok(args: &[&str], out: &std::path::Path) -> choreo_motion::Clip {
    let mut full = vec!["convert"];
    full.extend_from_slice(args);
    full.extend_from_slice(&["-o", out.to_str().unwrap()]);
    let output = choreo(&full);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    read_bvh(out).unwrap()
}

/// The largest distance over frames between each written joint and the source
/// joint `source_of` names for it, as a fraction of the source's height.
fn max_error(
    source: &choreo_motion::Clip,
    written: &choreo_motion::Clip,
    source_of: impl Fn(&str) -> usize,
) -> f64 {
    let joints: Vec<usize> = written
        .skeleton
        .joints()
        .iter()
        .map(|j| source_of(&j.name))
        .collect();
    let height = source.body_size();
    source
        .global_positions()
        .iter()
        .zip(written.global_positions())
        .flat_map(|(a, b)| {
            joints
                .iter()
                .zip(b)
                .map(|(&j, p)| (a[j] - p).length() / height)
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

#[test]
fn joints_main_reduces_the_100_joint_export_keeping_positions() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let input = dir.join("cmu-ballet-bvh/005_03.bvh");
    let out = work.path().join("main.bvh");
    let written = convert_ok(&[input.to_str().unwrap(), "--joints", "main"], &out);
    let source = read_bvh(&input).unwrap();
    let roles: Vec<&str> = choreo_motion::MAIN_JOINTS.iter().map(|r| r.name).collect();
    let names: Vec<&str> = written.skeleton.joint_names();
    assert_eq!(names, roles);
    assert_eq!(written.frames(), source.frames());
    assert_eq!(written.frame_time, source.frame_time);
    let map = choreo_motion::main_joint_map(&source.skeleton).unwrap();
    let error = max_error(&source, &written, |role| {
        map.iter().find(|(r, _)| *r == role).unwrap().1
    });
    assert!(error < 1e-4, "{error} of height");
}

#[test]
fn joints_main_and_fps_on_an_amc_take() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = dir.join("cmu-ballet/05_02.amc");
    let out = work.path().join("05_02_main_30.bvh");
    let written = convert_ok(
        &[take.to_str().unwrap(), "--joints", "main", "--fps", "30"],
        &out,
    );
    let source = load_clip(&take, &LoadOptions::default()).unwrap();
    assert_eq!(written.skeleton.len(), 22);
    assert_eq!(written.frame_time, 1.0 / 30.0);
    let expected = (source.duration_s() * 30.0).round() as usize;
    assert_eq!(written.frames(), expected);
    // 120 fps to 30: every fourth source frame, so positions match those frames.
    let map = choreo_motion::main_joint_map(&source.skeleton).unwrap();
    let every_fourth = choreo_motion::Clip {
        poses: source.poses.iter().step_by(4).cloned().collect(),
        ..source.clone()
    };
    let error = max_error(&every_fourth, &written, |role| {
        map.iter().find(|(r, _)| *r == role).unwrap().1
    });
    assert!(error < 1e-4, "{error} of height");
}

#[test]
fn joints_list_keeps_the_named_joints() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let input = dir.join("bandai-namco-1/data/dataset-1_dance-short_normal_001.bvh");
    let out = work.path().join("three.bvh");
    let written = convert_ok(
        &[input.to_str().unwrap(), "--joints", "Head,Hand_L,Foot_R"],
        &out,
    );
    let names: Vec<&str> = written.skeleton.joint_names();
    assert_eq!(names, ["joint_Root", "Head", "Hand_L", "Foot_R"]);
    let source = read_bvh(&input).unwrap();
    let error = max_error(&source, &written, |name| {
        source.skeleton.index_of(name).unwrap()
    });
    assert!(error < 1e-4, "{error} of height");
}

#[test]
fn bad_joints_and_rates_exit_2_with_one_line() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let input = dir.join("bandai-namco-1/data/dataset-1_dance-short_normal_001.bvh");
    let out = work.path().join("never.bvh");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "convert",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let output = choreo(&args);
        assert_eq!(output.status.code(), Some(2), "{extra:?}");
        String::from_utf8(output.stderr).unwrap()
    };
    let stderr = run(&["--joints", "Head,Tail"]);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("choreo: error: "), "{stderr}");
    assert!(
        stderr.contains("dataset-1_dance-short_normal_001.bvh"),
        "{stderr}"
    );
    assert!(
        stderr.contains("'Tail'") && stderr.contains("Hand_L"),
        "{stderr}"
    );
    for fps in ["--fps=0", "--fps=-24", "--fps=nan", "--fps=inf"] {
        let stderr = run(&[fps]);
        assert!(
            stderr.contains("frame rate must be a positive number"),
            "{fps}: {stderr}"
        );
        assert!(
            stderr.contains("dataset-1_dance-short_normal_001.bvh"),
            "{stderr}"
        );
    }
    // Not a number, or an empty name: refused before anything is read.
    assert!(run(&["--fps", "fast"]).contains("--fps"));
    assert!(run(&["--joints", "Head,,Hand_L"]).contains("--joints"));
    assert!(!out.exists());
}
