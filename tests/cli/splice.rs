//! `choreo splice`, `vary --count`, times as `@1.5s`, `wrote FILE`, and the root's
//! path across boundaries, on real CMU takes.

use crate::info::choreo;
use choreo_motion::bvh::read_bvh;
use choreo_motion::load::load_clip;
use choreo_motion::root::BodyCentre;
use choreo_motion::Clip;
use std::path::Path;

fn ok(args: &[&str]) -> String {
    let output = choreo(args);
    assert!(
        output.status.success(),
        "choreo {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap()
}

fn one_line_error(args: &[&str]) -> String {
    let output = choreo(args);
    assert_eq!(output.status.code(), Some(2), "choreo {args:?}");
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("choreo: error: "), "{stderr}");
    stderr
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// The body centre's travel on the floor from each frame to the next.
fn floor_steps(clip: &Clip) -> Vec<f64> {
    let body = BodyCentre::of(&clip.skeleton);
    clip.poses
        .windows(2)
        .map(|w| (body.placement(&w[1]).position - body.placement(&w[0]).position).length())
        .collect()
}

fn p99(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[((values.len() - 1) as f64 * 0.99).round() as usize]
}

#[test]
fn splice_two_takes_a_move_of_each_continues_on_the_floor_and_smooth_finds_the_boundary() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let (a, b) = (
        dir.join("cmu-ballet/05_02.amc"),
        dir.join("cmu-ballet/05_03.amc"),
    );
    let options = Default::default();
    let (take_a, take_b) = (
        load_clip(&a, &options).unwrap(),
        load_clip(&b, &options).unwrap(),
    );
    let moves_a = choreo_chaos::segment_moves(&take_a, &Default::default());
    let moves_b = choreo_chaos::segment_moves(&take_b, &Default::default());
    let out = work.path().join("spliced.bvh");
    let recorded = work.path().join("recorded.bvh");
    let seg_a = format!("{}@move:1", a.display());
    let seg_b = format!("{}@move:2", b.display());
    let said = ok(&["splice", &seg_a, &seg_b, "-o", text(&out)]);
    assert!(said.contains(&format!("wrote {}", out.display())), "{said}");
    ok(&[
        "splice",
        &seg_a,
        &seg_b,
        "-o",
        text(&recorded),
        "--root",
        "recorded",
    ]);

    let spliced = read_bvh(&out).unwrap();
    let boundary = moves_a[1].len();
    assert_eq!(spliced.frames(), boundary + moves_b[2].len());
    // The frames are the moves' own below the root (a BVH round trip's precision);
    // the root is turned about the vertical.
    let close = |x: &Clip, f: usize, y: &Clip, g: usize| {
        x.poses[f].rotations[1..]
            .iter()
            .zip(&y.poses[g].rotations[1..])
            .all(|(p, q)| choreo_motion::quat::angle_between(*p, *q) < 1e-3)
    };
    assert!(close(&spliced, 0, &take_a, moves_a[1].start));
    assert!(close(&spliced, boundary, &take_b, moves_b[2].start));
    // The root carries on across the boundary; as recorded it jumps.
    let limit = p99(floor_steps(&take_a)
        .into_iter()
        .chain(floor_steps(&take_b))
        .collect());
    let step = floor_steps(&spliced)[boundary - 1];
    assert!(step <= limit, "{step} above the takes' p99 {limit}");
    let jump = floor_steps(&read_bvh(&recorded).unwrap())[boundary - 1];
    assert!(
        jump > limit,
        "recorded: {jump} within {limit}: the test shows nothing"
    );

    // smooth without a map finds the boundary: the largest jump it reports.
    let smoothed = work.path().join("smoothed.bvh");
    let corpus = [
        dir.join("cmu-ballet/05_04.amc"),
        dir.join("cmu-ballet/05_05.amc"),
    ];
    let report = ok(&[
        "smooth",
        text(&out),
        "--corpus",
        text(&corpus[0]),
        text(&corpus[1]),
        "-o",
        text(&smoothed),
    ]);
    let largest = report
        .lines()
        .filter_map(|line| {
            let frame: usize = line
                .strip_prefix("frame")?
                .split(':')
                .next()?
                .trim()
                .parse()
                .ok()?;
            let before: f64 = line
                .split("before")
                .nth(1)?
                .split_whitespace()
                .next()?
                .parse()
                .ok()?;
            Some((frame, before))
        })
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .expect("smooth reports boundaries");
    assert_eq!(largest.0, boundary, "{report}");
    assert!(
        report.contains(&format!("wrote {}", smoothed.display())),
        "{report}"
    );
}

#[test]
fn splice_takes_seconds_and_refuses_bad_segments_in_one_line() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = dir.join("cmu-ballet/05_02.amc");
    let out = work.path().join("s.bvh");
    let seg = |spec: &str| format!("{}@{spec}", take.display());
    // 120 fps: 1s..1.5s is frames 120..180, then 0..30 of the same take.
    ok(&["splice", &seg("1s..1.5s"), &seg("0..30"), "-o", text(&out)]);
    assert_eq!(read_bvh(&out).unwrap().frames(), 90);
    for (bad, says) in [
        ("50..20", "must come after the start"),
        ("0..99999", "past the clip's end"),
        ("move:99", "no move 99"),
        ("12", "expected FILE@START..END"),
        ("0..1x", "1.5s"),
    ] {
        let error = one_line_error(&["splice", &seg(bad), "-o", text(&out)]);
        assert!(
            error.contains(&seg(bad)) && error.contains(says),
            "{bad}: {error}"
        );
    }
    let error = one_line_error(&["splice", "missing.bvh@0..10", "-o", text(&out)]);
    assert!(error.contains("missing.bvh"), "{error}");
}

#[test]
fn a_clip_with_fewer_main_joints_smooths_with_a_fuller_corpus_and_a_model_of_it_names_both() {
    let mocap = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    // A Bandai Namco walk has 21 of the 22 roles (no spine1); the authored ballet
    // corpus has all 22.
    let walk = mocap.join("bandai-namco-1/data/dataset-1_walk_normal_001.bvh");
    let ballet = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh");
    let model = work.path().join("ballet.json");
    let out = work.path().join("out.bvh");
    let (first, second) = (
        format!("{}@0..60", text(&walk)),
        format!("{}@100..160", text(&walk)),
    );
    let spliced = |corpus: &Path| {
        [
            "splice",
            &first,
            &second,
            "--smooth",
            "--corpus",
            text(corpus),
            "-o",
            text(&out),
        ]
        .map(String::from)
    };
    let varied = |corpus: &Path| {
        [
            "vary",
            text(&walk),
            "--smooth",
            "--corpus",
            text(corpus),
            "-o",
            text(&out),
        ]
        .map(String::from)
    };
    // The clips: the corpus is learned on the walk's 21 roles, and the smoothed walk
    // keeps its own 22 joints (the tweens carry the corpus's rotations, not its bone
    // lengths, so restoring them is faithful).
    for args in [spliced(&ballet).to_vec(), varied(&ballet).to_vec()] {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let said = ok(&args);
        assert!(
            said.contains("smoothed by one tween each"),
            "{args:?}: {said}"
        );
        assert!(
            said.contains("kept the input's skeleton (22 joints)"),
            "{args:?}: {said}"
        );
        assert_eq!(
            read_bvh(&out).unwrap().skeleton,
            read_bvh(&walk).unwrap().skeleton
        );
        std::fs::remove_file(&out).unwrap();
    }
    // A model learned on the 22 roles cannot drop one: the error names the clip, the
    // model and what differs.
    ok(&["corpus", "learn", text(&ballet), "-o", text(&model)]);
    for args in [spliced(&model).to_vec(), varied(&model).to_vec()] {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let stderr = one_line_error(&args);
        assert!(
            stderr.contains("dataset-1_walk_normal_001.bvh: cannot smooth: ")
                && stderr.contains(&format!(
                    "the corpus {} is on another skeleton",
                    model.display()
                ))
                && stderr.contains("pass --corpus with clips on this one's")
                && stderr.contains("the clip's 21 joints are not the model's 22"),
            "{args:?}: {stderr}"
        );
    }
    assert!(!out.exists());
}

#[test]
fn vary_count_writes_numbered_variations_and_maps_from_spread_offsets() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = dir.join("cmu-ballet/05_02.amc");
    let (out, map) = (work.path().join("v.bvh"), work.path().join("v.json"));
    let said = ok(&[
        "vary",
        text(&take),
        "--unit",
        "move",
        "--count",
        "3",
        "-o",
        text(&out),
        "--map",
        text(&map),
    ]);
    let mut ics = Vec::new();
    for k in 1..=3 {
        let (bvh, json) = (
            work.path().join(format!("v_{k}.bvh")),
            work.path().join(format!("v_{k}.json")),
        );
        assert!(said.contains(&format!("wrote {}", bvh.display())), "{said}");
        assert!(
            said.contains(&format!("wrote {}", json.display())),
            "{said}"
        );
        assert!(read_bvh(&bvh).unwrap().frames() > 0);
        let value: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
        ics.push(value["ic"][0].as_f64().unwrap());
    }
    assert!(!out.exists() && !map.exists());
    // Log-spread offsets from the reference's x = 10: -1e-4, -1e-2.5, -1e-1.
    for (ic, offset) in ics.iter().zip([-1e-4, -10f64.powf(-2.5), -1e-1]) {
        assert!((ic - (10.0 + offset)).abs() < 1e-12, "{ics:?}");
    }
    // Each file's line says which offset made it, to choose among them.
    let lines: Vec<&str> = said.lines().collect();
    for (k, offset) in [(1, "-0.0001"), (3, "-0.1")] {
        let wrote = format!("wrote {}", work.path().join(format!("v_{k}.bvh")).display());
        let at = lines.iter().position(|l| *l == wrote).unwrap();
        assert!(
            lines[at + 1].starts_with(&format!("  x offset {offset}: ")),
            "{said}"
        );
    }
    // Given offsets.
    ok(&[
        "vary",
        text(&take),
        "--count",
        "2",
        "--offsets",
        "0.5,-0.25",
        "--map",
        text(&work.path().join("g.json")),
        "-o",
        text(&work.path().join("g.bvh")),
    ]);
    let second: serde_json::Value =
        serde_json::from_slice(&std::fs::read(work.path().join("g_2.json")).unwrap()).unwrap();
    assert_eq!(second["ic"][0].as_f64(), Some(9.75));
    let error = one_line_error(&[
        "vary",
        text(&take),
        "--count",
        "2",
        "--offsets",
        "0.5",
        "-o",
        text(&out),
    ]);
    assert!(error.contains("expected 2 offsets"), "{error}");
}

#[test]
fn every_writing_command_says_what_it_wrote() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = dir.join("cmu-ballet/05_02.amc");
    let path = |name: &str| work.path().join(name);
    let converted = path("c.bvh");
    let said = ok(&["convert", text(&take), "-o", text(&converted)]);
    assert_eq!(said.trim(), format!("wrote {}", converted.display()));
    let said = ok(&["vary", text(&take), "-o", text(&path("v.bvh"))]);
    assert_eq!(said.trim(), format!("wrote {}", path("v.bvh").display()));
    let model = path("m.json");
    let said = ok(&[
        "corpus",
        "learn",
        text(&dir.join("cmu-ballet/05_04.amc")),
        "-o",
        text(&model),
    ]);
    assert!(
        said.contains(&format!("wrote {}", model.display())),
        "{said}"
    );
    let tween = path("t.bvh");
    let said = ok(&[
        "tween",
        "--corpus",
        text(&model),
        "--from",
        &format!("{}@1s", take.display()),
        "--to",
        &format!("{}@2.5s", take.display()),
        "--frames",
        "10",
        "-o",
        text(&tween),
    ]);
    assert!(
        said.contains(&format!("wrote {}", tween.display())),
        "{said}"
    );
    assert_eq!(read_bvh(&tween).unwrap().frames(), 12);
    // Once each: a command that prints its own summary does not say it twice.
    let smoothed = path("s.bvh");
    let said = ok(&[
        "smooth",
        text(&path("v.bvh")),
        "--corpus",
        text(&model),
        "-o",
        text(&smoothed),
    ]);
    for written in [&smoothed, &work.path().join("s.raw.bvh")] {
        let line = format!("wrote {}", written.display());
        assert_eq!(
            said.lines().filter(|said| said.starts_with(&line)).count(),
            usize::from(written.exists()),
            "{said}"
        );
    }
    assert!(smoothed.exists(), "{said}");
}

#[test]
fn times_in_seconds_pick_the_nearest_frame_wherever_a_frame_is_taken() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = dir.join("cmu-ballet/05_02.amc");
    let by_frame = work.path().join("frame.svg");
    let by_time = work.path().join("time.svg");
    ok(&[
        "plot",
        "pose",
        &format!("{}@180", take.display()),
        "-o",
        text(&by_frame),
    ]);
    ok(&[
        "plot",
        "pose",
        &format!("{}@1.5s", take.display()),
        "-o",
        text(&by_time),
    ]);
    assert_eq!(
        std::fs::read(&by_frame).unwrap(),
        std::fs::read(&by_time).unwrap()
    );
    let strip = work.path().join("strip.svg");
    ok(&[
        "plot",
        "filmstrip",
        text(&take),
        "--from",
        "1s",
        "--to",
        "2s",
        "--frames",
        "4",
        "-o",
        text(&strip),
    ]);
    let svg = std::fs::read_to_string(&strip).unwrap();
    assert!(
        svg.contains("frame 120") && svg.contains("frame 240"),
        "captions"
    );
    let error = one_line_error(&[
        "plot",
        "pose",
        &format!("{}@99s", take.display()),
        "-o",
        text(&by_time),
    ]);
    assert!(error.contains("outside"), "{error}");
}

#[test]
fn a_splice_map_is_read_by_smooth_and_plot_map_and_a_map_refuses_another_clip() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let path = |name: &str| work.path().join(name);
    let (a, b) = (
        dir.join("cmu-ballet/05_02.amc"),
        dir.join("cmu-ballet/05_03.amc"),
    );
    let segments = [
        format!("{}@move:3", a.display()),
        format!("{}@move:1", b.display()),
        format!("{}@move:0", a.display()),
    ];
    let (out, map) = (path("s.bvh"), path("s.json"));
    let said = ok(&[
        "splice",
        &segments[0],
        &segments[1],
        &segments[2],
        "-o",
        text(&out),
        "--map",
        text(&map),
    ]);
    assert!(said.contains(&format!("wrote {}", map.display())), "{said}");
    let value: serde_json::Value = serde_json::from_slice(&std::fs::read(&map).unwrap()).unwrap();
    let boundaries: Vec<u64> = value["boundaries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(boundaries.len(), 2);
    // Units by clip then frames: a's move 0, a's move 3, b's move 1; played 1, 2, 0.
    assert_eq!(value["chosen"], serde_json::json!([1, 2, 0]));
    assert_eq!(
        value["frames"].as_u64(),
        Some(read_bvh(&out).unwrap().frames() as u64)
    );

    let corpus = dir.join("cmu-ballet/05_04.amc");
    let smoothed = path("smoothed.bvh");
    let report = ok(&[
        "smooth",
        text(&out),
        "--corpus",
        text(&corpus),
        "--map",
        text(&map),
        "-o",
        text(&smoothed),
    ]);
    assert!(report.starts_with("2 boundaries"), "{report}");
    for b in &boundaries {
        assert!(report.contains(&format!("frame {b:>6}:")), "{b}: {report}");
    }
    let figure = path("map.svg");
    ok(&["plot", "map", text(&map), "-o", text(&figure)]);
    assert!(std::fs::read_to_string(&figure)
        .unwrap()
        .contains("Splice map"));
    let error = one_line_error(&["plot", "attractor", text(&map), "-o", text(&path("a.svg"))]);
    assert!(error.contains("no attractor"), "{error}");

    // Another clip's map: refused, by frame count and by name.
    let (v, v_map) = (path("v.bvh"), path("v.json"));
    ok(&["vary", text(&a), "-o", text(&v), "--map", text(&v_map)]);
    let error = one_line_error(&[
        "smooth",
        text(&out),
        "--corpus",
        text(&corpus),
        "--map",
        text(&v_map),
        "-o",
        text(&path("x.bvh")),
    ]);
    assert!(
        error.contains("v.json: this map describes v.bvh"),
        "{error}"
    );
    let error = one_line_error(&[
        "plot",
        "angles",
        text(&out),
        "--joints",
        "lfemur",
        "--map",
        text(&v_map),
        "-o",
        text(&path("angles.svg")),
    ]);
    assert!(error.contains("frame counts differ"), "{error}");
    std::fs::copy(&v, path("w.bvh")).unwrap();
    let error = one_line_error(&[
        "smooth",
        text(&path("w.bvh")),
        "--corpus",
        text(&corpus),
        "--map",
        text(&v_map),
        "-o",
        text(&path("x.bvh")),
    ]);
    assert!(error.contains("the file names differ"), "{error}");
}

#[test]
fn counts_of_one_are_printed_in_the_singular() {
    let work = tempfile::tempdir().unwrap();
    let piece = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh/01_plies_first.bvh");
    let (a, b) = (
        format!("{}@0..30", text(&piece)),
        format!("{}@60..90", text(&piece)),
    );
    let out = work.path().join("s.bvh");
    let said = ok(&["splice", &a, &b, "-o", text(&out)]);
    assert!(
        said.starts_with("2 segments, 60 frames (")
            && said.contains("), 1 boundary at frames [30]"),
        "{said}"
    );
    let said = ok(&["splice", &a, "-o", text(&out)]);
    assert!(
        said.starts_with("1 segment, 30 frames (") && said.contains("), 0 boundaries at"),
        "{said}"
    );
    let model = work.path().join("m.json");
    let said = ok(&["corpus", "learn", text(&piece), "-o", text(&model)]);
    assert!(said.contains(": motion graph of 1 clip, "), "{said}");
    let said = ok(&["corpus", "stats", text(&model)]);
    assert!(said.contains("): 1 clip, "), "{said}");
}
