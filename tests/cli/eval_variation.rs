//! `choreo eval variation` on real ballet takes, and its refusals.

use std::process::{Command, Output};

fn choreo(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args(["eval", "variation"])
        .args(args)
        .output()
        .unwrap()
}

fn os<S: AsRef<std::ffi::OsStr> + ?Sized>(s: &S) -> &std::ffi::OsStr {
    s.as_ref()
}

#[test]
fn a_real_take_varied_measured_and_drawn() {
    let dir = choreo_motion::require_mocap!();
    let ballet = dir.join("cmu-ballet");
    let source = ballet.join("05_02.amc");
    let out = tempfile::tempdir().unwrap();
    let json = out.path().join("variation.json");
    let plot = out.path().join("variation.png");
    let run = |json: &std::path::Path| {
        choreo(&[
            os(&source),
            os("--corpus"),
            os(&ballet),
            os("--offsets"),
            os("1e-3,1"),
            os("--units"),
            os("move"),
            os("--seeds"),
            os("2"),
            os("--quiet"),
            os("--json"),
            os(json),
            os("--plot"),
            os(&plot),
        ])
    };
    let output = run(&json);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.is_empty(), "--quiet wrote {stderr}");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        stdout.contains("| kind | system | mapping | unit | offset | method | FID_k |"),
        "{stdout}"
    );
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(
        report["protocol"]["offsets"],
        serde_json::json!([1e-3, 1.0])
    );
    assert_eq!(report["corpus"]["clips"], 14);
    // What each number measures is in the file: change_p99 in radians, as written.
    let units = report["units"].as_object().unwrap();
    for key in [
        "offset",
        "fid_k",
        "div_k",
        "pfc",
        "jump_max_ratio",
        "change_p99",
    ] {
        assert!(units[key].as_str().is_some_and(|u| !u.is_empty()), "{key}");
    }
    assert!(units["change_p99"]
        .as_str()
        .unwrap()
        .contains("radians a frame"));
    let rows = report["rows"].as_array().unwrap();
    // The source, then per offset chaos and shuffle, each raw and interpolated.
    assert_eq!(rows.len(), 1 + 2 * 2 * 2);
    let source = &rows[0];
    assert_eq!(source["kind"], "source");
    assert_eq!(source["fraction_kept"], 1.0);
    for row in &rows[1..] {
        assert_eq!(row["takes"], 2, "two seeds: {row}");
        assert!(
            row["fid_k"].as_f64().unwrap() >= 0.0 && row["pfc"].is_number(),
            "{row}"
        );
    }
    let png = std::fs::read(&plot).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let take = ballet.join("05_02.amc");
    let png_width = |png: &[u8]| u32::from_be_bytes(png[16..20].try_into().unwrap());
    let drawn_width = png_width(&png);
    // --width resamples the plot; an SVG plot refuses it in one line.
    let narrow = out.path().join("narrow.png");
    let output = choreo(&[
        os(&take),
        os("--corpus"),
        os(&ballet),
        os("--offsets"),
        os("1"),
        os("--units"),
        os("move"),
        os("--quiet"),
        os("--plot"),
        os(&narrow),
        os("--width"),
        os("640"),
    ]);
    assert!(output.status.success(), "{output:?}");
    assert_eq!(png_width(&std::fs::read(&narrow).unwrap()), 640);
    assert_ne!(drawn_width, 640);
    one_line_exit_2(
        &choreo(&[
            os(&take),
            os("--corpus"),
            os(&ballet),
            os("--plot"),
            os(&out.path().join("v.svg")),
            os("--width"),
            os("640"),
        ]),
        "--width 640: expected a .png --plot",
    );
    // Deterministic for the same seeds.
    let again = out.path().join("again.json");
    assert!(run(&again).status.success());
    assert_eq!(
        std::fs::read(&json).unwrap(),
        std::fs::read(&again).unwrap()
    );
}

fn one_line_exit_2(output: &Output, expected: &str) {
    assert_eq!(output.status.code(), Some(2), "{output:?}");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("choreo: error: "), "{stderr}");
    assert!(stderr.contains(expected), "{stderr} lacks {expected:?}");
}

#[test]
fn bad_requests_are_one_line_and_exit_2() {
    let dir = choreo_motion::require_mocap!();
    let ballet = dir.join("cmu-ballet");
    let source = ballet.join("05_02.amc");
    let empty = tempfile::tempdir().unwrap();
    // No corpus: a folder with no motion in it.
    one_line_exit_2(
        &choreo(&[os(&source), os("--corpus"), os(empty.path())]),
        "found no clips",
    );
    // An empty list of offsets.
    one_line_exit_2(
        &choreo(&[
            os(&source),
            os("--corpus"),
            os(&ballet),
            os("--offsets"),
            os(""),
        ]),
        "--offsets",
    );
    // A source on another skeleton (Bandai Namco's 21 main joints against CMU's 22).
    let namco = dir.join("bandai-namco-1/data/dataset-1_bow_active_001.bvh");
    one_line_exit_2(
        &choreo(&[
            os(&namco),
            os("--corpus"),
            os(&ballet),
            os("--offsets"),
            os("1"),
        ]),
        "its skeleton",
    );
    // An unknown smoothing method, before anything is loaded.
    one_line_exit_2(
        &choreo(&[
            os(&source),
            os("--corpus"),
            os(&ballet),
            os("--smooth-methods"),
            os("magic"),
        ]),
        "unknown method 'magic'",
    );
}

#[test]
fn too_few_segments_give_no_fid_and_a_note_says_when_the_corpus_is_thin() {
    let pieces = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh");
    let out = tempfile::tempdir().unwrap();
    // A 1.5 s source: one 5 s segment, so no spread to fit a Gaussian to.
    let text = std::fs::read_to_string(pieces.join("01_plies_first.bvh")).unwrap();
    let clip = choreo_motion::bvh::parse_bvh(&text, &pieces.join("01_plies_first.bvh")).unwrap();
    let frames = (1.5 * clip.fps()).round() as usize;
    let short = choreo_motion::Clip {
        name: "short".into(),
        poses: clip.poses[..frames].to_vec(),
        ..clip
    };
    let source = out.path().join("short.bvh");
    std::fs::write(&source, choreo_motion::bvh::write_bvh(&short)).unwrap();
    let run = |corpus: &[std::path::PathBuf]| {
        let mut args = vec![os(&source), os("--corpus")];
        args.extend(corpus.iter().map(os));
        args.extend([os("--offsets"), os("-1e-3"), os("--quiet")]);
        let output = choreo(&args);
        assert!(output.status.success(), "{output:?}");
        String::from_utf8_lossy(&output.stdout).into_owned()
    };
    let thin = run(&[pieces.join("02_plies_second.bvh")]);
    let source_row = thin.lines().find(|l| l.starts_with("| source |")).unwrap();
    let cells: Vec<&str> = source_row.split('|').map(str::trim).collect();
    assert_eq!(&cells[7..11], ["-", "-", "-", "-"], "{source_row}");
    assert!(
        thin.contains("note: the corpus's 31 segments are no more than its 66 kinetic"),
        "{thin}"
    );
    // A negative offset is read as a number, not as a flag.
    assert!(thin.lines().any(|l| l.contains("| -1e-3 |")), "{thin}");
    let ample: Vec<_> = (1..=9)
        .map(|k| {
            std::fs::read_dir(&pieces)
                .unwrap()
                .map(|e| e.unwrap().path())
                .find(|p| {
                    p.file_name()
                        .unwrap()
                        .to_string_lossy()
                        .starts_with(&format!("0{k}_"))
                })
                .unwrap()
        })
        .collect();
    assert!(!run(&ample).contains("note:"), "153 segments, no note");
}
