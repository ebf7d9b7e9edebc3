//! The numbers of the docs are what the code gives: `scripts/reproduce-docs.sh` (its
//! fast tables, run with this build of choreo) and the generated benchmark input of
//! `docs/benchmarks.md` (`scripts/make-long-clip.sh`).

use std::path::Path;
use std::process::{Command, Output};

const REPO: &str = env!("CARGO_MANIFEST_DIR");

fn run_script(script: &Path, args: &[&str], mocap: &Path) -> Output {
    Command::new("bash")
        .arg(script)
        .args(args)
        .env("CHOREO_MOCAP", mocap)
        .env("CHOREO_BIN", env!("CARGO_BIN_EXE_choreo"))
        .output()
        .expect("bash runs the script")
}

#[test]
fn the_committed_evaluation_tables_are_what_the_harness_measures() {
    let mocap = choreo_motion::require_mocap!();
    let script = Path::new(REPO).join("scripts/reproduce-docs.sh");
    let output = run_script(&script, &["--check", "--fast"], &mocap);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    // Both baseline tables were run, not skipped.
    let runs = stderr
        .lines()
        .filter(|line| line.starts_with("reproduce-docs.sh: docs/evaluation.md: choreo eval"))
        .count();
    assert!(runs >= 2, "{stderr}");
}

/// A scratch copy of the script beside a docs folder holding `markdown` as `t.md`.
fn scratch_docs(markdown: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::create_dir_all(dir.path().join("scripts")).unwrap();
    std::fs::create_dir_all(dir.path().join("docs")).unwrap();
    let script = dir.path().join("scripts/reproduce-docs.sh");
    std::fs::copy(Path::new(REPO).join("scripts/reproduce-docs.sh"), &script).unwrap();
    std::fs::write(dir.path().join("docs/t.md"), markdown).unwrap();
    (dir, script)
}

/// A folder that passes for the shared data (the script checks its data sets exist).
fn fake_mocap(dir: &Path) -> std::path::PathBuf {
    let mocap = dir.join("mocap");
    for set in choreo_motion::mocap::DATA_SETS {
        std::fs::create_dir_all(mocap.join(set)).unwrap();
    }
    mocap
}

/// A table command for the scratch docs (its values are not in its own text).
const TABLE: &str = "v=1.204 t=0.004; printf '| method | L2P | ms/transition |\\n|---|---|---|\\n| interp | %s | %s |\\n' $v $t";

#[test]
fn the_reproduce_script_fills_a_new_table_and_checks_all_but_timings() {
    let (dir, script) = scratch_docs(&format!("# T\n\n<!-- reproduce: {TABLE} -->\n\nAfter.\n"));
    let mocap = fake_mocap(dir.path());
    let doc = dir.path().join("docs/t.md");
    // Adding a table is adding its first line: the script fills in the rest.
    let output = run_script(&script, &["--fast"], &mocap);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let filled = std::fs::read_to_string(&doc).unwrap();
    assert_eq!(
        filled,
        format!(
            "# T\n\n<!-- reproduce: {TABLE} -->\n| method | L2P | ms/transition |\n|---|---|---|\n| interp | 1.204 | 0.004 |\n<!-- /reproduce -->\n\nAfter.\n"
        )
    );
    assert!(run_script(&script, &["--check", "--fast"], &mocap)
        .status
        .success());
    // Another timing passes the check; another measured value fails it, with a diff.
    std::fs::write(&doc, filled.replace("| 0.004 |", "| 9.999 |")).unwrap();
    assert!(run_script(&script, &["--check", "--fast"], &mocap)
        .status
        .success());
    std::fs::write(&doc, filled.replace("| 1.204 |", "| 1.205 |")).unwrap();
    let output = run_script(&script, &["--check", "--fast"], &mocap);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("-| interp | 1.205 | (timing) |"),
        "{stderr}"
    );
    assert!(
        stderr.contains("+| interp | 1.204 | (timing) |"),
        "{stderr}"
    );
    // --check changed nothing; a run without it restores the table.
    assert!(std::fs::read_to_string(&doc).unwrap().contains("| 1.205 |"));
    assert!(run_script(&script, &["--fast"], &mocap).status.success());
    assert_eq!(std::fs::read_to_string(&doc).unwrap(), filled);
}

#[test]
fn a_figure_drawn_by_a_table_command_is_kept_in_docs_figures_and_checked() {
    let command =
        r#"printf 'drawing %s' $((6 * 7)) > "$FIGURES/f.png"; echo "wrote $FIGURES/f.png""#;
    let (dir, script) = scratch_docs(&format!("<!-- reproduce: {command} -->\n"));
    let mocap = fake_mocap(dir.path());
    let output = run_script(&script, &["--fast"], &mocap);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let figure = dir.path().join("docs/figures/f.png");
    assert_eq!(std::fs::read_to_string(&figure).unwrap(), "drawing 42");
    // The scratch folder's path is not in the table: it reads `$FIGURES`.
    let doc = std::fs::read_to_string(dir.path().join("docs/t.md")).unwrap();
    assert!(
        doc.contains("\nwrote $FIGURES/f.png\n<!-- /reproduce -->"),
        "{doc}"
    );
    assert!(run_script(&script, &["--check", "--fast"], &mocap)
        .status
        .success());
    // A committed figure that is not what the command draws fails the check, unchanged.
    std::fs::write(&figure, "drawing 41").unwrap();
    let output = run_script(&script, &["--check", "--fast"], &mocap);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("docs/figures/f.png differs from what its block's command draws"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(&figure).unwrap(), "drawing 41");
}

#[test]
fn a_failing_table_command_fails_the_script_and_keeps_the_table() {
    let text =
        "<!-- reproduce: choreo no-such-command -->\n| a |\n|---|\n| 1 |\n<!-- /reproduce -->\n";
    let (dir, script) = scratch_docs(text);
    let mocap = fake_mocap(dir.path());
    let output = run_script(&script, &["--fast"], &mocap);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("the command failed: choreo no-such-command"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("docs/t.md")).unwrap(),
        text
    );
}

#[test]
fn the_long_benchmark_clip_is_made_by_the_script_as_documented() {
    let mocap = choreo_motion::require_mocap!();
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = dir.path().join("long.bvh");
    let script = Path::new(REPO).join("scripts/make-long-clip.sh");
    let frames = 2 * 1901 + 7;
    let output = run_script(
        &script,
        &[out.to_str().unwrap(), &frames.to_string()],
        &mocap,
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let clip = choreo_motion::bvh::read_bvh(&out).expect("the long clip reads");
    let source = mocap.join("bandai-namco-1/data/dataset-1_dance-short_normal_001.bvh");
    let original = choreo_motion::bvh::read_bvh(&source).unwrap();
    assert_eq!(clip.poses.len(), frames);
    assert_eq!(clip.skeleton.len(), 22);
    assert_eq!(clip.frame_time, original.frame_time);
    // The source's frames, repeated in order.
    assert!(clip.poses[1901 + 5] == original.poses[5]);
    assert!(clip.poses[frames - 1] == original.poses[6]);

    // docs/benchmarks.md gives the 10^6-frame file's size: the header plus each
    // frame's line, repeated.
    let written = std::fs::read_to_string(&out).unwrap();
    let header = written.find(&format!("Frames: {frames}\n")).unwrap();
    let header_bytes = written[..header].len() + "Frames: 1000000\n".len();
    let text = std::fs::read_to_string(&source).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let first_frame = lines
        .iter()
        .position(|l| l.starts_with("Frame Time:"))
        .unwrap();
    let frame_time_line = lines[first_frame].len() + 1;
    let frame_lines: Vec<usize> = lines[first_frame + 1..]
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.len() + 1)
        .collect();
    let million: usize = (0..1_000_000)
        .map(|i| frame_lines[i % frame_lines.len()])
        .sum();
    let gigabytes = (header_bytes + frame_time_line + million) as f64 / 1e9;
    let benchmarks = std::fs::read_to_string(Path::new(REPO).join("docs/benchmarks.md")).unwrap();
    let claim = format!("({gigabytes:.2} GB, `scripts/make-long-clip.sh million22.bvh`");
    assert!(
        benchmarks.contains(&claim),
        "docs/benchmarks.md should say {claim}"
    );
}
