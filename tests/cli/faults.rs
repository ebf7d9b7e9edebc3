//! Faults and limits: a command killed midway leaves the old output or none; outputs
//! never land on inputs; long clips are handled; outputs do not depend on the run or
//! the number of threads.

use std::ffi::OsStr;
use std::fmt::Write as _;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::Instant;

fn choreo_command<S: AsRef<OsStr>>(args: &[S], threads: usize) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_choreo"));
    command
        .args(args)
        .env("RAYON_NUM_THREADS", threads.to_string());
    command
}

fn choreo<S: AsRef<OsStr>>(args: &[S]) -> Output {
    choreo_command(args, 1)
        .output()
        .expect("the choreo binary runs")
}

/// A BVH of a chain of `joints` joints (root with 6 channels, the rest 3) and `frames`
/// frames of smooth, varied motion.
fn chain_bvh(joints: usize, frames: usize) -> String {
    let mut text = String::from("HIERARCHY\nROOT j0\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n");
    for joint in 1..joints {
        let _ = write!(
            text,
            "JOINT j{joint}\n{{\n  OFFSET 0 10 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
        );
    }
    text.push_str("End Site\n{\n  OFFSET 0 10 0\n}\n");
    for _ in 0..joints {
        text.push_str("}\n");
    }
    let _ = write!(text, "MOTION\nFrames: {frames}\nFrame Time: 0.008333333\n");
    for frame in 0..frames {
        let t = frame as f64 * 0.01;
        let _ = write!(text, "{:.4} 90 {:.4}", t.sin(), t.cos());
        for joint in 0..joints {
            let phase = t + joint as f64;
            let _ = write!(
                text,
                " {:.4} {:.4} {:.4}",
                30.0 * phase.sin(),
                20.0 * (1.3 * phase).cos(),
                10.0 * (0.7 * phase).sin()
            );
        }
        text.push('\n');
    }
    text
}

/// Files in `dir` other than `keep`: what a killed command may have left behind.
fn strays(dir: &Path, keep: &[&str]) -> Vec<String> {
    std::fs::read_dir(dir)
        .expect("reading the test folder")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|name| !keep.contains(&name.as_str()))
        .collect()
}

/// Runs `args` whole once, then kills it (SIGKILL) at ten moments from 2 % to 99 % of
/// that run, alternately over an old `output` and over none. After every kill the
/// output must be the old file, absent, or the complete new one; anything else left in
/// `output`'s folder must be a hidden temporary.
#[track_caller]
fn assert_kills_leave_the_old_output_or_none(args: &[&OsStr], output: &Path) {
    let folder = output.parent().expect("an output folder");
    let name = output.file_name().unwrap().to_string_lossy().into_owned();
    let old = "the old output, which a killed command must leave whole\n";
    let started = Instant::now();
    let complete = choreo(args);
    let full_run = started.elapsed();
    assert!(
        complete.status.success(),
        "{}",
        String::from_utf8_lossy(&complete.stderr)
    );
    let new = std::fs::read(output).expect("the complete output");
    let before: Vec<String> = strays(folder, &[]);

    let mut outcomes = [0usize; 3]; // old kept, none, new complete
    for (attempt, fraction) in [0.02, 0.1, 0.25, 0.4, 0.55, 0.7, 0.8, 0.9, 0.95, 0.99]
        .into_iter()
        .enumerate()
    {
        let with_old = attempt % 2 == 0;
        if with_old {
            std::fs::write(output, old).expect("writing the old output");
        } else {
            let _ = std::fs::remove_file(output);
        }
        let mut child = choreo_command(args, 1)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("starting choreo");
        std::thread::sleep(full_run.mul_f64(fraction));
        child.kill().expect("SIGKILL"); // Child::kill sends SIGKILL on Unix.
        child.wait().expect("reaping choreo");
        match std::fs::read(output) {
            Ok(bytes) if bytes == old.as_bytes() && with_old => outcomes[0] += 1,
            Ok(bytes) if bytes == new => outcomes[2] += 1,
            Ok(bytes) => panic!(
                "killed at {fraction} of a run: a partial output of {} of {} bytes",
                bytes.len(),
                new.len()
            ),
            Err(_) if !with_old => outcomes[1] += 1,
            Err(error) => panic!("killed at {fraction}: the old output is gone ({error})"),
        }
        let keep: Vec<&str> = before.iter().map(String::as_str).collect();
        for stray in strays(folder, &keep) {
            assert!(
                stray.starts_with(&format!(".{name}.")) && stray.ends_with(".tmp"),
                "{stray}"
            );
        }
    }
    // The kill times span the run: some kills must land before the rename.
    assert!(
        outcomes[0] + outcomes[1] > 0,
        "no kill landed before the output was complete ({outcomes:?})"
    );
}

#[test]
fn a_convert_killed_midway_leaves_the_old_output_or_none() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let input = dir.path().join("long.bvh");
    std::fs::write(&input, chain_bvh(30, 20_000)).expect("writing the input");
    let output = dir.path().join("out.bvh");
    let args = [
        OsStr::new("convert"),
        input.as_os_str(),
        OsStr::new("-o"),
        output.as_os_str(),
    ];
    assert_kills_leave_the_old_output_or_none(&args, &output);
}

#[test]
fn a_corpus_learn_killed_midway_leaves_the_old_model_or_none() {
    let mocap = choreo_motion::require_mocap!();
    let data = mocap.join("bandai-namco-1/data");
    let dir = tempfile::tempdir().expect("a temporary folder");
    let output = dir.path().join("model.json");
    let clips: Vec<_> = [
        "dance-short_normal_001",
        "walk_normal_001",
        "run_normal_001",
    ]
    .iter()
    .map(|name| data.join(format!("dataset-1_{name}.bvh")))
    .collect();
    let mut args: Vec<&OsStr> = vec![OsStr::new("corpus"), OsStr::new("learn")];
    args.extend(clips.iter().map(|c| c.as_os_str()));
    args.extend([OsStr::new("-o"), output.as_os_str()]);
    assert_kills_leave_the_old_output_or_none(&args, &output);
}

#[test]
fn writing_onto_an_input_is_refused() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let input = dir.path().join("clip.bvh");
    let text = chain_bvh(3, 10);
    std::fs::write(&input, &text).expect("writing the input");
    // The same file by another spelling of its path, and through a symbolic link.
    let dotted = dir.path().join(".").join("clip.bvh");
    let link = dir.path().join("link.bvh");
    std::os::unix::fs::symlink(&input, &link).expect("a symbolic link");
    for output in [&input, &dotted, &link] {
        let result = choreo(&[
            OsStr::new("convert"),
            input.as_os_str(),
            OsStr::new("-o"),
            output.as_os_str(),
        ]);
        assert_eq!(result.status.code(), Some(2));
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert!(stderr.starts_with("choreo: error: "), "{stderr}");
        assert!(stderr.contains("onto an input"), "{stderr}");
        assert_eq!(std::fs::read_to_string(&input).unwrap(), text);
    }
}

#[test]
fn a_clip_of_a_million_frames_is_handled() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let input = dir.path().join("million.bvh");
    std::fs::write(&input, chain_bvh(2, 1_000_000)).expect("writing the input");
    let info = choreo(&[OsStr::new("info"), OsStr::new("--json"), input.as_os_str()]);
    assert!(
        info.status.success(),
        "{}",
        String::from_utf8_lossy(&info.stderr)
    );
    let report: serde_json::Value =
        serde_json::from_slice(&info.stdout).expect("info --json prints JSON");
    assert_eq!(report[0]["frames"], 1_000_000);
    let output = dir.path().join("out.bvh");
    let convert = choreo(&[
        OsStr::new("convert"),
        input.as_os_str(),
        OsStr::new("-o"),
        output.as_os_str(),
    ]);
    assert!(
        convert.status.success(),
        "{}",
        String::from_utf8_lossy(&convert.stderr)
    );
    let written = std::fs::read_to_string(&output).expect("the converted clip");
    assert!(written.contains("\nFrames: 1000000\n"));
    let frame_lines = written
        .lines()
        .skip_while(|line| !line.starts_with("Frame Time:"))
        .skip(1)
        .count();
    assert_eq!(frame_lines, 1_000_000);
}

/// Runs `args` with 1 and 2 threads, twice each, and returns the output files' bytes,
/// asserting all four are identical.
#[track_caller]
fn assert_deterministic(
    extension: &str,
    args_with_output: impl Fn(&Path) -> Vec<std::ffi::OsString>,
) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let mut outputs = Vec::new();
    for (run, threads) in [1, 2, 1, 2].into_iter().enumerate() {
        let output = dir.path().join(format!("run{run}.{extension}"));
        let result = choreo_command(&args_with_output(&output), threads)
            .output()
            .expect("the choreo binary runs");
        assert!(
            result.status.success(),
            "{}",
            String::from_utf8_lossy(&result.stderr)
        );
        // What is printed may name the output file; the rest must be the same.
        let stdout = String::from_utf8_lossy(&result.stdout)
            .replace(&output.display().to_string(), "OUTPUT");
        outputs.push((std::fs::read(&output).expect("the output"), stdout));
    }
    for (run, output) in outputs.iter().enumerate().skip(1) {
        assert!(
            output.0 == outputs[0].0,
            "run {run}'s output differs from run 0's"
        );
        assert_eq!(
            output.1, outputs[0].1,
            "run {run} printed otherwise than run 0"
        );
    }
}

#[test]
fn convert_is_deterministic_across_runs_and_threads() {
    let dir = choreo_motion::require_mocap!();
    let bvh = dir.join("bandai-namco-1/data/dataset-1_dance-short_normal_001.bvh");
    let amc = dir.join("cmu-ballet/05_02.amc");
    for input in [bvh, amc] {
        assert_deterministic("bvh", |output| {
            vec![
                "convert".into(),
                input.clone().into_os_string(),
                "-o".into(),
                output.to_path_buf().into_os_string(),
            ]
        });
    }
}

#[test]
fn learning_varying_and_tweening_are_deterministic_across_runs_and_threads() {
    let mocap = choreo_motion::require_mocap!();
    let data = mocap.join("bandai-namco-1/data");
    let walk = data.join("dataset-1_walk_normal_001.bvh");
    let dance = data.join("dataset-1_dance-short_normal_001.bvh");
    let os = |p: &Path| p.as_os_str().to_os_string();
    // A model learned with 1 and 2 threads, the same bytes.
    assert_deterministic("json", |output| {
        vec![
            "corpus".into(),
            "learn".into(),
            os(&walk),
            os(&dance),
            "-o".into(),
            os(output),
        ]
    });
    assert_deterministic("bvh", |output| {
        vec![
            "vary".into(),
            os(&dance),
            "--unit".into(),
            "move".into(),
            "-o".into(),
            os(output),
        ]
    });
    // A tween, searched and sampled with a seed.
    let dir = tempfile::tempdir().expect("a temporary folder");
    let model = dir.path().join("model.json");
    let learned = choreo(&[
        OsStr::new("corpus"),
        OsStr::new("learn"),
        walk.as_os_str(),
        dance.as_os_str(),
        OsStr::new("-o"),
        model.as_os_str(),
    ]);
    assert!(learned.status.success());
    for sample in [false, true] {
        assert_deterministic("bvh", |output| {
            let mut args: Vec<std::ffi::OsString> = vec![
                "tween".into(),
                "--corpus".into(),
                os(&model),
                "--from".into(),
                format!("{}@40", dance.display()).into(),
                "--to".into(),
                format!("{}@200", dance.display()).into(),
                "-o".into(),
                os(output),
            ];
            if sample {
                args.extend(["--sample".into(), "--seed".into(), "7".into()]);
            }
            args
        });
    }
}

#[test]
fn an_output_is_written_when_standard_output_is_closed_or_full() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let piece = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/corpus/ballet/bvh/01_plies_first.bvh"
    );
    let figure = dir.path().join("pose.png");
    let posture = format!("{piece}@10");
    let args = [
        OsStr::new("plot"),
        OsStr::new("pose"),
        OsStr::new(&posture),
        OsStr::new("-o"),
        figure.as_os_str(),
    ];
    // The reader went away (`choreo plot ... | head -0`): the figure is still written,
    // and that is not an error.
    let mut child = choreo_command(&args, 1)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the choreo binary runs");
    drop(child.stdout.take());
    let closed = child.wait_with_output().expect("choreo ends");
    let stderr = String::from_utf8_lossy(&closed.stderr);
    assert_eq!(closed.status.code(), Some(0), "{stderr}");
    assert!(stderr.is_empty(), "{stderr}");
    assert!(figure.is_file(), "the figure is written");
    std::fs::remove_file(&figure).unwrap();
    // A full disk under standard output: the figure is written, and the lines that
    // could not be said are an error, one line, exit 2, not a panic.
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .expect("/dev/full");
    let result = choreo_command(&args, 1)
        .stdout(full)
        .output()
        .expect("the choreo binary runs");
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(2), "{stderr}");
    assert_eq!(
        stderr.trim_end(),
        "choreo: error: cannot write to standard output: No space left on device (os error 28)"
    );
    assert!(figure.is_file(), "the figure is written");
}
