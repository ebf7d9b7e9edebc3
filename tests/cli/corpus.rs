//! `choreo corpus build` on the default corpus, and its errors on bad sources.

use crate::info::choreo;
use std::path::PathBuf;

fn ballet() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet")
}

#[test]
fn corpus_build_writes_the_committed_bvh_files_and_info_lists_them() {
    let out = tempfile::tempdir().unwrap();
    let output = choreo(&[
        "corpus",
        "build",
        ballet().to_str().unwrap(),
        "-o",
        out.path().to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let committed = ballet().join("bvh");
    let mut count = 0;
    for entry in std::fs::read_dir(&committed).unwrap() {
        let path = entry.unwrap().path();
        let built = std::fs::read(out.path().join(path.file_name().unwrap())).unwrap();
        assert!(
            built == std::fs::read(&path).unwrap(),
            "{} differs",
            path.display()
        );
        count += 1;
    }
    assert!(count >= 38);
    let info = choreo(&["info", "--json", committed.to_str().unwrap()]);
    assert!(
        info.status.success(),
        "{}",
        String::from_utf8_lossy(&info.stderr)
    );
    let clips: Vec<serde_json::Value> = serde_json::from_slice(&info.stdout).unwrap();
    let seconds: f64 = clips
        .iter()
        .map(|c| c["duration_s"].as_f64().unwrap())
        .sum();
    assert!(clips.len() >= 38, "{} clips", clips.len());
    assert!(seconds >= 180.0, "{seconds} s");
    assert!(clips
        .iter()
        .all(|c| c["joints"] == 22 && c["fps"].as_f64().unwrap() == 30.0));
}

#[test]
fn corpus_build_names_the_file_and_line_of_a_bad_source() {
    let folder = tempfile::tempdir().unwrap();
    std::fs::copy(
        ballet().join("vocabulary.toml"),
        folder.path().join("vocabulary.toml"),
    )
    .unwrap();
    std::fs::write(
        folder.path().join("pieces.toml"),
        "[[piece]]\nname = \"x\"\ntempo = 60\nlegs = \"first\"\narms = \"bras_bas\"\nsteps = [ { do = \"tendu_devant\", counts = } ]\n",
    )
    .unwrap();
    let out = tempfile::tempdir().unwrap();
    let output = choreo(&[
        "corpus",
        "build",
        folder.path().to_str().unwrap(),
        "-o",
        out.path().to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("pieces.toml:6"), "{stderr}");

    std::fs::write(
        folder.path().join("pieces.toml"),
        "[[piece]]\nname = \"x\"\ntempo = 60\nlegs = \"first\"\narms = \"bras_bas\"\nsteps = [ { do = \"tendu_sideways\", counts = 8 } ]\n",
    )
    .unwrap();
    let output = choreo(&[
        "corpus",
        "build",
        folder.path().to_str().unwrap(),
        "-o",
        out.path().to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("pieces.toml") && stderr.contains("tendu_sideways"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_dir(out.path()).unwrap().count(),
        0,
        "nothing written on error"
    );
}

#[test]
fn corpus_build_on_a_folder_without_the_sources_says_what_it_must_hold() {
    let out = tempfile::tempdir().unwrap();
    let only_vocabulary = tempfile::tempdir().unwrap();
    std::fs::copy(
        ballet().join("vocabulary.toml"),
        only_vocabulary.path().join("vocabulary.toml"),
    )
    .unwrap();
    // The expanded BVH folder, a folder lacking pieces.toml, and one that is not there.
    for (folder, why) in [
        (ballet().join("bvh"), "it has no vocabulary.toml"),
        (
            only_vocabulary.path().to_path_buf(),
            "it has no pieces.toml",
        ),
        (out.path().join("nowhere"), "no such folder"),
    ] {
        let output = choreo(&[
            "corpus",
            "build",
            folder.to_str().unwrap(),
            "-o",
            out.path().to_str().unwrap(),
        ]);
        assert_eq!(output.status.code(), Some(2));
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(
            stderr.starts_with(&format!("choreo: error: {}: ", folder.display()))
                && stderr.contains("vocabulary.toml and pieces.toml (such as corpus/ballet)")
                && stderr.contains(why)
                && !stderr.contains("os error"),
            "{stderr}"
        );
    }
    assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 0);
}

#[test]
fn corpus_learn_and_stats_describe_both_kinds_of_model() {
    let output = choreo(&["corpus", "--help"]);
    assert!(output.status.success());
    let help = String::from_utf8_lossy(&output.stdout);
    let line = |command: &str| -> String {
        help.lines()
            .find(|l| l.trim_start().starts_with(command))
            .unwrap_or_else(|| panic!("no {command} in {help}"))
            .to_string()
    };
    let learn = line("learn");
    assert!(
        learn.contains("motion graph (the default)") && learn.contains("per-joint"),
        "{learn}"
    );
    let stats = line("stats");
    assert!(
        stats.contains("motion graph") && stats.contains("per-joint"),
        "{stats}"
    );
}

#[test]
fn both_kinds_of_model_give_the_p99_change_per_frame_as_the_smoothing_summary_does() {
    let work = tempfile::tempdir().unwrap();
    let ballet = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh");
    let pieces: Vec<String> = [
        "01_plies_first",
        "20_arabesque_left",
        "41_enchainement_croise",
    ]
    .iter()
    .map(|p| {
        ballet
            .join(format!("{p}.bvh"))
            .to_str()
            .unwrap()
            .to_string()
    })
    .collect();
    let run = |args: &[&str]| -> String {
        let output = crate::info::choreo(args);
        assert!(
            output.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        String::from_utf8(output.stdout).unwrap()
    };
    // The number after `marker`, up to the next space or ')'.
    let number_after = |text: &str, marker: &str| -> f64 {
        let rest = text
            .split(marker)
            .nth(1)
            .unwrap_or_else(|| panic!("no '{marker}' in {text}"));
        rest.split([' ', ')']).next().unwrap().parse().unwrap()
    };
    // A variation of a 30 fps piece, with its map, to smooth.
    let var = work.path().join("var.bvh");
    let map = work.path().join("var.json");
    run(&[
        "vary",
        &pieces[2],
        "--unit",
        "move",
        "-o",
        var.to_str().unwrap(),
        "--map",
        map.to_str().unwrap(),
    ]);
    let mut per_frame = Vec::new();
    for method in ["motion-graph", "hermite"] {
        let model = work.path().join(format!("{method}.json"));
        let model = model.to_str().unwrap();
        let mut learn = vec!["corpus", "learn"];
        learn.extend(pieces.iter().map(String::as_str));
        learn.extend(["-o", model, "--method", method]);
        run(&learn);
        let stats = run(&["corpus", "stats", model]);
        let first = stats.lines().next().unwrap();
        assert!(first.contains(" degrees at 30 fps"), "{first}");
        assert!(!first.contains("deg/s"), "{first}");
        let stated = number_after(first, "corpus p99 per-frame change ");
        // --json says the same number, and the rate it is per frame at.
        let json: serde_json::Value =
            serde_json::from_str(&run(&["corpus", "stats", model, "--json"])).unwrap();
        assert_eq!(json["fps"], 30.0, "{method}: {json}");
        let in_json = json["frame_change_p99_deg"].as_f64().unwrap();
        assert!(
            (in_json - stated).abs() < 0.006,
            "{method}: {in_json} against {stated}"
        );
        // The smoothing summary's p99 of the same model at the same rate.
        let out = work.path().join(format!("smooth_{method}.bvh"));
        let summary = run(&[
            "smooth",
            var.to_str().unwrap(),
            "--corpus",
            model,
            "--method",
            method,
            "--map",
            map.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        let smoothing = number_after(&summary, "(corpus p99 ");
        assert!(
            (stated - smoothing).abs() < 0.006,
            "{method}: stats say {stated}, the smoothing summary {smoothing}"
        );
        per_frame.push(stated);
    }
    // One unit: the two models of one corpus are within a few percent of each other.
    let ratio = per_frame[0] / per_frame[1];
    assert!((0.9..1.1).contains(&ratio), "{per_frame:?}");
}
