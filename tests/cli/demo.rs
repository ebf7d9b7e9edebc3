//! `choreo demo`: the main job on the authored corpus writes every file, its figures
//! are drawn, smoothing shrinks the boundary jumps, and a second run is byte-identical.

use crate::info::choreo;
use choreo_motion::bvh::read_bvh;
use std::path::{Path, PathBuf};

const FILES: [&str; 13] = [
    "source.bvh",
    "variation.bvh",
    "smoothed.bvh",
    "map.json",
    "model.json",
    "filmstrip_tween.png",
    "filmstrip_boundary.png",
    "pose.png",
    "attractor.png",
    "map.png",
    "angles.png",
    "graph.png",
    "anim.gif",
];

fn run_demo(out: &Path) -> String {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh");
    let output = choreo(&[
        "demo",
        "--out",
        out.to_str().unwrap(),
        "--corpus",
        corpus.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "choreo demo: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap()
}

/// Decoded RGB(A) pixels: at least 1% differ from the background (the first pixel).
fn assert_drawn_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    let mut reader = png::Decoder::new(bytes.as_slice()).read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut pixels).unwrap();
    let channels = info.color_type.samples();
    let pixels: Vec<&[u8]> = pixels[..info.buffer_size()]
        .chunks_exact(channels)
        .collect();
    let background = pixels[0];
    let inked = pixels.iter().filter(|p| **p != background).count();
    assert!(
        inked > pixels.len() / 100,
        "{}: {inked} of {} pixels drawn",
        path.display(),
        pixels.len()
    );
}

/// The GIF has many frames, each drawn.
fn assert_animated_gif(path: &Path) {
    let file = std::fs::File::open(path).unwrap();
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(file).unwrap();
    let mut frames = 0;
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        let background = &frame.buffer[..4];
        let inked = frame
            .buffer
            .chunks_exact(4)
            .filter(|p| *p != background)
            .count();
        assert!(inked > 500, "{}: frame {frames} is blank", path.display());
        frames += 1;
    }
    assert!(frames >= 20, "{}: {frames} frames", path.display());
}

#[test]
fn demo_writes_every_file_smooths_the_boundaries_and_repeats_byte_for_byte() {
    let first = tempfile::tempdir().unwrap();
    let stdout = run_demo(first.path());
    let path = |name: &str| -> PathBuf { first.path().join(name) };
    for name in FILES {
        let bytes = std::fs::read(path(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!bytes.is_empty(), "{name} is empty");
        assert!(
            stdout.contains(name),
            "the demo does not say it wrote {name}"
        );
        if name.ends_with(".png") {
            assert_drawn_png(&path(name));
        }
    }
    assert_animated_gif(&path("anim.gif"));
    assert!(stdout.contains("boundaries"), "no summary: {stdout}");

    // The map's boundaries: every jump is smaller after smoothing.
    let map: serde_json::Value =
        serde_json::from_slice(&std::fs::read(path("map.json")).unwrap()).unwrap();
    for field in [
        "source", "system", "params", "ref_ic", "ic", "mapping", "unit", "units", "chosen",
    ] {
        assert!(map.get(field).is_some(), "map.json has no {field}");
    }
    let boundaries: Vec<usize> = map["boundaries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap() as usize)
        .collect();
    assert!(
        !boundaries.is_empty(),
        "the default variation has boundaries"
    );
    // The summary counts the map's boundaries, as `choreo vary --report` does, and
    // says what became of each; it reports the root's speed and the held pose.
    let counted = format!(
        "with {} boundaries (as `choreo vary --report` counts them): ",
        boundaries.len()
    );
    let line = stdout
        .lines()
        .find(|l| l.contains(&counted))
        .unwrap_or_else(|| panic!("no count of {} boundaries: {stdout}", boundaries.len()));
    let outcomes: usize = line
        .split(&counted)
        .nth(1)
        .unwrap()
        .split(", ")
        .map(|part| {
            part.split_whitespace()
                .next()
                .unwrap()
                .parse::<usize>()
                .unwrap()
        })
        .sum();
    assert_eq!(outcomes, boundaries.len(), "{line}");
    for label in [
        "root's horizontal speed across the boundaries",
        "longest held pose",
    ] {
        assert!(stdout.contains(label), "no {label}: {stdout}");
    }
    let raw = read_bvh(&path("variation.bvh")).unwrap();
    let smoothed = read_bvh(&path("smoothed.bvh")).unwrap();
    assert_eq!(raw.frames(), smoothed.frames());
    let jump = |clip: &choreo_motion::Clip, k: usize| {
        clip.poses[k - 1].largest_joint_change(&clip.poses[k])
    };
    // The corpus's 99th percentile of per-frame change (from the model, the default
    // method's, as `choreo smooth --corpus model.json` opens it).
    let model = choreo_tween::corpus::tweening_from(
        &[path("model.json")],
        &choreo_motion::load::LoadOptions::default(),
        choreo_tween::method::DEFAULT_METHOD,
        raw.fps(),
        &mut |_| {},
    )
    .unwrap();
    let p99 = model.change_p99() * raw.frame_time;
    // Each boundary's replaced window: the frames around it that smoothing changed. As
    // the smoother's own test does, every step into, across and out of the window is
    // judged, not only the step at the boundary. A boundary left as it is (the summary
    // counts them) already steps within the p99.
    let replaced = |i: usize| raw.poses[i].largest_joint_change(&smoothed.poses[i]) > 1e-6;
    let mut largest_after = 0.0f64;
    let mut left = 0;
    for &k in &boundaries {
        let before = jump(&raw, k);
        if !(replaced(k) || replaced(k - 1)) {
            assert!(
                before <= p99,
                "boundary {k} was not smoothed and jumps {:.2} degrees, above the p99 {:.2}",
                before.to_degrees(),
                p99.to_degrees()
            );
            left += 1;
            continue;
        }
        let mut first = k;
        while first > 1 && replaced(first - 1) {
            first -= 1;
        }
        let mut last = k;
        while last + 2 < raw.frames() && replaced(last + 1) {
            last += 1;
        }
        let after = (first..=last + 1)
            .map(|i| jump(&smoothed, i))
            .fold(0.0, f64::max);
        assert!(
            after < before,
            "boundary {k}: {:.2} degrees over frames {first}..={last} after smoothing, {:.2} at the boundary before",
            after.to_degrees(),
            before.to_degrees()
        );
        largest_after = largest_after.max(after);
    }
    assert!(
        line.contains(&format!("{left} left as they are")),
        "{left} boundaries left: {line}"
    );
    assert!(
        largest_after <= p99,
        "largest step over a replaced window after smoothing {:.2} degrees, corpus p99 {:.2}",
        largest_after.to_degrees(),
        p99.to_degrees()
    );

    // Determinism: a second run into another folder writes the same bytes.
    let second = tempfile::tempdir().unwrap();
    run_demo(second.path());
    for name in FILES {
        let a = std::fs::read(path(name)).unwrap();
        let b = std::fs::read(second.path().join(name)).unwrap();
        assert!(a == b, "{name} differs between two runs");
    }
}

#[test]
fn demo_names_an_unknown_piece_and_a_missing_corpus() {
    let out = tempfile::tempdir().unwrap();
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh");
    let output = choreo(&[
        "demo",
        "--out",
        out.path().to_str().unwrap(),
        "--corpus",
        corpus.to_str().unwrap(),
        "--piece",
        "no_such_piece",
    ]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("no_such_piece"), "{stderr}");
    assert!(std::fs::read_dir(out.path()).unwrap().next().is_none());

    // Without the corpus folder: a clear error naming it.
    let output = choreo(&[
        "demo",
        "--out",
        out.path().to_str().unwrap(),
        "--corpus",
        "/nonexistent/ballet/bvh",
    ]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("/nonexistent/ballet/bvh"), "{stderr}");
}

#[test]
fn demo_takes_a_piece_named_with_its_extension_from_a_corpus_of_amc_files() {
    let mocap = choreo_motion::require_mocap!();
    // A CMU corpus: AMC takes with their ASF, read as every other command reads them.
    let corpus = tempfile::tempdir().unwrap();
    for name in ["05.asf", "05_02.amc", "05_03.amc"] {
        std::fs::copy(
            mocap.join("cmu-ballet").join(name),
            corpus.path().join(name),
        )
        .unwrap();
    }
    let out = tempfile::tempdir().unwrap();
    let demo_of = |piece: &str| {
        choreo(&[
            "demo",
            "--out",
            out.path().to_str().unwrap(),
            "--corpus",
            corpus.path().to_str().unwrap(),
            "--piece",
            piece,
        ])
    };
    let output = demo_of("05_02.amc");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.starts_with("wrote "), "{stdout}");
    assert!(
        stdout.contains("\n05_02: "),
        "the summary names the piece: {stdout}"
    );
    let source = read_bvh(&out.path().join("source.bvh")).unwrap();
    let take = choreo_motion::load::load_clip(
        &corpus.path().join("05_02.amc"),
        &choreo_motion::load::LoadOptions::default(),
    )
    .unwrap();
    assert_eq!(source.frames(), take.frames());
    for name in FILES {
        assert!(out.path().join(name).is_file(), "{name} not written");
    }
    // An unknown piece: both extensions are named as what was looked for.
    let output = demo_of("05_99.bvh");
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("no piece named '05_99' (expected a file 05_99.bvh or 05_99.amc there)"),
        "{stderr}"
    );
}
