//! `choreo demo`: the main flow on the authored corpus writes every figure kind.

use std::process::Command;

#[test]
fn demo_writes_the_clips_the_map_and_every_figure_and_a_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("demo");
    let result = Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args(["demo", "--out", out.to_str().unwrap(), "--corpus"])
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/corpus/ballet"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    for name in [
        "varied.bvh",
        "smoothed.bvh",
        "map.json",
        "model.json",
        "pose.png",
        "filmstrip.png",
        "filmstrip_boundary.png",
        "angles.png",
        "map.png",
        "attractor.png",
        "graph.png",
        "anim.gif",
    ] {
        let file = out.join(name);
        assert!(
            file.is_file() && std::fs::metadata(&file).unwrap().len() > 1000,
            "{name}"
        );
        assert!(
            stdout.contains(&file.display().to_string()),
            "{name} not reported: {stdout}"
        );
    }
    let summary = stdout
        .lines()
        .find(|l| l.starts_with("summary: "))
        .expect("a summary line");
    // "summary: N boundaries; the largest joint jump at a boundary: X degrees before smoothing, Y after"
    let numbers: Vec<f64> = summary
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .filter_map(|w| w.parse().ok())
        .collect();
    assert!(numbers[0] >= 1.0, "{summary}");
    assert!(
        numbers[2] < numbers[1],
        "smoothing should shrink the largest jump: {summary}"
    );

    // Without the corpus: a clear error.
    let result = Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args([
            "demo",
            "--out",
            out.to_str().unwrap(),
            "--corpus",
            "/nonexistent/ballet",
        ])
        .output()
        .unwrap();
    assert_eq!(result.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&result.stderr)
        .contains("/nonexistent/ballet: expected the authored corpus folder"));
}
