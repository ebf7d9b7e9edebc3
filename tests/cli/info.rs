//! `choreo info` on the shared motion capture, and its errors on bad files.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn choreo(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args(args)
        .output()
        .expect("the choreo binary runs")
}

/// The frame count a file declares: BVH `Frames:`, or the number of AMC frame lines.
fn declared_frames(path: &Path) -> usize {
    let text = std::fs::read_to_string(path).unwrap();
    if path.extension().is_some_and(|e| e == "amc") {
        text.lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && l.chars().all(|c| c.is_ascii_digit()))
            .count()
    } else {
        text.lines()
            .find_map(|l| l.trim().strip_prefix("Frames:"))
            .unwrap()
            .trim()
            .parse()
            .unwrap()
    }
}

#[test]
fn info_json_lists_every_shared_clip_with_true_frames_and_rates() {
    let dir = choreo_motion::require_mocap!();
    let folders = ["bandai-namco-1", "cmu-ballet", "cmu-ballet-bvh"].map(|f| dir.join(f));
    let args: Vec<&str> = std::iter::once("info")
        .chain(folders.iter().map(|f| f.to_str().unwrap()))
        .chain(["--json"])
        .collect();
    let output = choreo(&args);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let clips: Vec<serde_json::Value> = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(clips.len(), 191);
    let mut by_family = [0usize; 3];
    for clip in &clips {
        let path = PathBuf::from(clip["path"].as_str().unwrap());
        let frames = clip["frames"].as_u64().unwrap() as usize;
        let fps = clip["fps"].as_f64().unwrap();
        let joints = clip["joints"].as_u64().unwrap();
        assert_eq!(frames, declared_frames(&path), "{}", path.display());
        assert_eq!(
            clip["name"].as_str().unwrap(),
            path.file_stem().unwrap().to_str().unwrap()
        );
        let duration = clip["duration_s"].as_f64().unwrap();
        assert!((duration - frames as f64 / fps).abs() < 1e-9);
        let folder = path.parent().unwrap().to_string_lossy().into_owned();
        let (family, rate, joint_count) = if folder.ends_with("cmu-ballet") {
            (1, 120.0, 31)
        } else if folder.ends_with("cmu-ballet-bvh") {
            (2, 60.0, 100)
        } else {
            (0, 30.0, 22)
        };
        by_family[family] += 1;
        assert!((fps - rate).abs() < 0.01, "{}: {fps}", path.display());
        assert_eq!(joints, joint_count, "{}", path.display());
    }
    assert_eq!(by_family, [174, 14, 3]);
    // --amc-fps changes the rate AMC takes are read at.
    let take = dir.join("cmu-ballet/05_03.amc");
    let output = choreo(&["info", "--json", "--amc-fps", "60", take.to_str().unwrap()]);
    let clips: Vec<serde_json::Value> = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(clips[0]["fps"].as_f64(), Some(60.0));
}

#[test]
fn info_prints_a_line_per_clip() {
    let dir = choreo_motion::require_mocap!();
    let output = choreo(&["info", dir.join("cmu-ballet-bvh").to_str().unwrap()]);
    assert!(output.status.success());
    let text = String::from_utf8(output.stdout).unwrap();
    assert_eq!(text.lines().count(), 3);
    assert!(
        text.contains("005_02.bvh: 100 joints, 562 frames at 59.999 fps, 9.367 s"),
        "{text}"
    );
}

/// Runs `choreo info` on a bad file: exit code 2 and one line naming it.
fn assert_one_line_error(path: &Path, expected: &str) {
    let output = choreo(&["info", path.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("choreo: error: "), "{stderr}");
    assert!(stderr.contains(&path.display().to_string()), "{stderr}");
    assert!(
        stderr.contains(expected),
        "expected '{expected}' in {stderr}"
    );
    assert!(output.stdout.is_empty());
}

#[test]
fn bad_files_exit_2_with_one_line_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let empty = dir.path().join("empty.bvh");
    std::fs::write(&empty, "").unwrap();
    assert_one_line_error(
        &empty,
        "empty.bvh:1: a BVH file starting with HIERARCHY (the file is empty)",
    );
    let empty_amc = dir.path().join("empty.amc");
    std::fs::write(dir.path().join("skeleton.asf"), SMALL_ASF).unwrap();
    std::fs::write(&empty_amc, "").unwrap();
    assert_one_line_error(
        &empty_amc,
        "empty.amc:1: AMC motion frames (the file is empty)",
    );
    let empty_folder = dir.path().join("nothing");
    std::fs::create_dir(&empty_folder).unwrap();
    assert_one_line_error(&empty_folder, "no clips");
    let unknown = dir.path().join("notes.txt");
    std::fs::write(&unknown, "x").unwrap();
    assert_one_line_error(&unknown, "a motion file ending in .bvh or .amc");
}

const SMALL_ASF: &str = ":units\n  length 1\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n:bonedata\n  begin\n    name leg\n    direction 0 -1 0\n    length 5\n    axis 0 0 0 XYZ\n    dof rx\n  end\n:hierarchy\n  begin\n    root leg\n  end\n";

#[test]
fn truncated_bvh_and_unknown_amc_bone_on_real_files() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    // A real BVH cut in the middle of its motion.
    let text = std::fs::read_to_string(dir.join("cmu-ballet-bvh/005_03.bvh")).unwrap();
    let cut = work.path().join("cut.bvh");
    let half = text[..text.len() / 2].rfind('\n').unwrap() + 1;
    std::fs::write(&cut, &text[..half]).unwrap();
    let last_line = text[..half].lines().count();
    assert_one_line_error(
        &cut,
        &format!("cut.bvh:{last_line}: 216 frames as 'Frames:' declares, found"),
    );
    // ... or in the middle of a line.
    std::fs::write(&cut, &text[..half + 1000]).unwrap();
    assert_one_line_error(
        &cut,
        &format!("cut.bvh:{}: 303 values in frame", last_line + 1),
    );
    // ... and cut inside the hierarchy.
    let in_hierarchy = work.path().join("hierarchy.bvh");
    std::fs::write(&in_hierarchy, &text[..text.find("CC_Base_Head").unwrap()]).unwrap();
    assert_one_line_error(&in_hierarchy, "the file ends early");
    // A real AMC naming a bone its ASF lacks.
    std::fs::copy(dir.join("cmu-ballet/05.asf"), work.path().join("05.asf")).unwrap();
    let amc = std::fs::read_to_string(dir.join("cmu-ballet/05_05.amc")).unwrap();
    let renamed = work.path().join("05_05.amc");
    std::fs::write(&renamed, amc.replacen("\nlradius ", "\nlforearm ", 1)).unwrap();
    let line = amc[..amc.find("\nlradius ").unwrap()].lines().count() + 1;
    assert_one_line_error(
        &renamed,
        &format!(
            "05_05.amc:{line}: a bone that {} defines, found 'lforearm'",
            work.path().join("05.asf").display()
        ),
    );
}

#[test]
fn real_bvh_variants_that_other_readers_accept_read_as_the_original() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let original = dir.join("cmu-ballet-bvh/005_03.bvh");
    let text = std::fs::read_to_string(&original).unwrap();
    assert!(text.contains("\nFrames: 216\n"));
    let variants = [
        ("bom.bvh", format!("\u{feff}{text}")),
        (
            "named_end_sites.bvh",
            text.replace("End Site", "End Site Tip"),
        ),
        // A count one short, as in assimp's Boxing_Toes.bvh: every frame line is read.
        (
            "one_short.bvh",
            text.replace("\nFrames: 216\n", "\nFrames: 215\n"),
        ),
    ];
    let describe = |path: &Path| {
        let output = choreo(&["info", "--json", path.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
        assert!(output.status.success(), "{}: {stderr}", path.display());
        let clips: Vec<serde_json::Value> = serde_json::from_slice(&output.stdout).unwrap();
        (
            clips[0]["joints"].clone(),
            clips[0]["frames"].clone(),
            clips[0]["fps"].clone(),
        )
    };
    let expected = describe(&original);
    assert_eq!(expected.1, 216);
    for (name, variant) in variants {
        let path = work.path().join(name);
        std::fs::write(&path, variant).unwrap();
        assert_eq!(describe(&path), expected, "{name}");
    }
}

#[test]
fn a_reader_that_stops_early_ends_the_command_quietly() {
    use std::io::{BufRead, BufReader};
    let dir = choreo_motion::require_mocap!();
    let bandai = dir.join("bandai-namco-1/data");
    // Five times the folder: more output than a pipe holds, so writes meet a closed pipe.
    let bandai = bandai.to_str().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args(["info", bandai, bandai, bandai, bandai, bandai])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first_line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first_line)
        .unwrap();
    assert!(first_line.contains("22 joints"), "{first_line}");
    // The reader is gone: the pipe is closed.
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(output.status.code(), Some(0), "{stderr}");
}

#[test]
fn a_folder_with_bad_files_is_still_described_and_each_bad_file_named() {
    let dir = tempfile::tempdir().unwrap();
    let ballet = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh");
    for name in ["01_plies_first.bvh", "41_enchainement_croise.bvh"] {
        std::fs::copy(ballet.join(name), dir.path().join(name)).unwrap();
    }
    // Sorted among the good ones: the first bad file comes before any good one.
    std::fs::write(dir.path().join("00_empty.bvh"), "").unwrap();
    let cut = std::fs::read_to_string(ballet.join("02_plies_second.bvh")).unwrap();
    std::fs::write(dir.path().join("10_cut.bvh"), &cut[..cut.len() / 2]).unwrap();
    let folder = dir.path().to_str().unwrap();
    let missing = dir.path().join("gone.bvh");
    let missing = missing.to_str().unwrap();
    let bad = ["00_empty.bvh:1: ", "10_cut.bvh:", "gone.bvh"];
    for json in [false, true] {
        let mut args = vec!["info", folder, missing];
        if json {
            args.push("--json");
        }
        let output = choreo(&args);
        let stderr = String::from_utf8(output.stderr).unwrap();
        assert_eq!(output.status.code(), Some(2), "{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        // One line for each bad file, in order, naming it.
        let lines: Vec<&str> = stderr.lines().collect();
        assert_eq!(lines.len(), bad.len(), "{stderr}");
        for (line, names) in lines.iter().zip(bad) {
            assert!(line.starts_with("choreo: error: "), "{line}");
            assert!(line.contains(names), "{names} in {line}");
        }
        // Every readable file is described.
        let stdout = String::from_utf8(output.stdout).unwrap();
        if json {
            let clips: Vec<serde_json::Value> = serde_json::from_str(&stdout).unwrap();
            let names: Vec<&str> = clips.iter().map(|c| c["name"].as_str().unwrap()).collect();
            assert_eq!(names, ["01_plies_first", "41_enchainement_croise"]);
        } else {
            let lines: Vec<&str> = stdout.lines().collect();
            assert_eq!(lines.len(), 2, "{stdout}");
            assert!(lines[0].contains("01_plies_first.bvh: 22 joints, 551 frames"));
            assert!(lines[1].contains("41_enchainement_croise.bvh: 22 joints, 301 frames"));
        }
    }
    // Nothing readable: the errors alone, and with --json still a JSON array.
    let empty = dir.path().join("00_empty.bvh");
    let output = choreo(&["info", "--json", empty.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(2));
    let clips: Vec<serde_json::Value> = serde_json::from_slice(&output.stdout).unwrap();
    assert!(clips.is_empty());
    assert_eq!(String::from_utf8(output.stderr).unwrap().lines().count(), 1);
}

#[test]
fn a_take_exported_with_z_up_is_read_turned_onto_y_up_and_said_so() {
    use choreo_motion::bvh::{read_bvh, write_bvh};
    use choreo_motion::global_positions;
    use choreo_motion::up::turn_z_up_to_y_up;
    let dir = choreo_motion::require_mocap!();
    let take = read_bvh(&dir.join("cmu-ballet-bvh/005_03.bvh")).unwrap();
    // The take as a Z-up exporter writes it: three quarter turns about X are the
    // turn from Y up to Z up.
    let mut z_up = take.clone();
    for _ in 0..3 {
        turn_z_up_to_y_up(&mut z_up);
    }
    let work = tempfile::tempdir().unwrap();
    let (file, back) = (work.path().join("z_up.bvh"), work.path().join("back.bvh"));
    std::fs::write(&file, write_bvh(&z_up)).unwrap();
    let file_text = file.to_str().unwrap();
    let said = String::from_utf8_lossy(&choreo(&["info", file_text]).stdout).into_owned();
    assert!(
        said.contains("Z up in the file (read turned onto Y up; --up y keeps it)"),
        "{said}"
    );
    let kept = choreo(&["info", file_text, "--up", "y"]);
    assert!(!String::from_utf8_lossy(&kept.stdout).contains("Z up"));
    // Read turned: the take's own figure again, joint by joint.
    let output = choreo(&["convert", file_text, "-o", back.to_str().unwrap()]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let turned = read_bvh(&back).unwrap();
    let tolerance = 1e-6 * take.body_size();
    for frame in [0, take.frames() / 2, take.frames() - 1] {
        let (want, got) = (
            global_positions(&take.skeleton, &take.poses[frame]),
            global_positions(&turned.skeleton, &turned.poses[frame]),
        );
        for (w, g) in want.iter().zip(&got) {
            assert!(
                (*w - *g).length() < tolerance,
                "frame {frame}: {w} against {g}"
            );
        }
    }
    // The shared takes themselves are Y up: none is turned.
    for set in ["cmu-ballet", "cmu-ballet-bvh", "bandai-namco-1"] {
        let said = choreo(&["info", dir.join(set).to_str().unwrap()]);
        assert!(
            !String::from_utf8_lossy(&said.stdout).contains("Z up"),
            "{set}"
        );
    }
}
