//! `choreo corpus learn`, `choreo corpus stats`, `choreo tween`, `choreo smooth`.

use crate::info::choreo;
use choreo_motion::bvh::read_bvh;
use choreo_motion::load::{load_clip, LoadOptions};
use choreo_motion::reduce::reduce_to_main_joints;

fn ok(output: &std::process::Output) -> String {
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn one_line_error(output: &std::process::Output) -> String {
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("choreo: error: "), "{stderr}");
    stderr
}

/// Checks the smoothing report against the written clip rather than trusting its
/// verdict: over each reported window `first..=last`, every step into, across and out
/// of it is within the corpus p99 the report gives (both printed to 0.01 degrees).
/// Returns how many windows were judged.
fn assert_windows_within_p99(report: &str, smoothed: &choreo_motion::Clip) -> usize {
    let p99: f64 = report
        .split("corpus p99 ")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|value| {
            value
                .trim_end_matches(|c: char| !c.is_ascii_digit())
                .parse()
                .ok()
        })
        .unwrap_or_else(|| panic!("no corpus p99 in the report: {report}"));
    let mut windows = 0;
    for line in report.lines().filter(|l| l.starts_with("frame ")) {
        // "... frames FIRST to LAST replaced (N frames)"
        let words: Vec<&str> = line.split_whitespace().collect();
        let Some((first, last)) = words.windows(4).find_map(|w| match w {
            ["frames", first, "to", last] => {
                Some((first.parse::<usize>().ok()?, last.parse::<usize>().ok()?))
            }
            _ => None,
        }) else {
            continue;
        };
        let steps = first.max(1)..=(last + 1).min(smoothed.frames() - 1);
        let largest = steps
            .map(|i| smoothed.poses[i - 1].largest_joint_change(&smoothed.poses[i]))
            .fold(0.0, f64::max)
            .to_degrees();
        assert!(
            largest <= p99 + 0.01,
            "{line}: the written clip steps {largest:.3} degrees there, above the corpus p99 {p99}"
        );
        windows += 1;
    }
    windows
}

#[test]
fn learns_prints_stats_and_tweens_on_cmu_ballet() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let model = work.path().join("cmu.json");
    let m = model.to_str().unwrap();
    let corpus = dir.join("cmu-ballet");
    let learned = ok(&choreo(&[
        "corpus",
        "learn",
        corpus.to_str().unwrap(),
        "-o",
        m,
        "--method",
        "hermite",
        "--rate",
        "10",
        "--cell",
        "10",
    ]));
    assert!(learned.contains("14 clips"), "{learned}");
    let stats = ok(&choreo(&["corpus", "stats", m]));
    for joint in ["pelvis", "l_knee", "r_wrist"] {
        assert!(stats.lines().any(|l| l.starts_with(joint)), "{stats}");
    }
    assert!(
        stats.contains("sccs") && stats.contains("out-deg"),
        "{stats}"
    );

    let from = format!("{}@300", dir.join("cmu-ballet/05_11.amc").display());
    let to = format!("{}@500", dir.join("cmu-ballet/05_13.amc").display());
    let out = work.path().join("tween.bvh");
    let explained = ok(&choreo(&[
        "tween",
        "--corpus",
        m,
        "--method",
        "hermite",
        "--from",
        &from,
        "--to",
        &to,
        "--frames",
        "24",
        "--explain",
        "-o",
        out.to_str().unwrap(),
    ]));
    assert!(explained.starts_with("T = "), "{explained}");
    assert!(explained.contains("l_knee"), "{explained}");
    let tween = read_bvh(&out).unwrap();
    assert_eq!(tween.frames(), 26);
    let options = LoadOptions::default();
    let a = reduce_to_main_joints(&load_clip(&dir.join("cmu-ballet/05_11.amc"), &options).unwrap())
        .unwrap();
    let b = reduce_to_main_joints(&load_clip(&dir.join("cmu-ballet/05_13.amc"), &options).unwrap())
        .unwrap();
    let height = a.body_size();
    let pa = choreo_motion::global_positions(&a.skeleton, &a.poses[300]);
    let pb = choreo_motion::global_positions(&b.skeleton, &b.poses[500]);
    let first = choreo_motion::global_positions(&tween.skeleton, &tween.poses[0]);
    let last = choreo_motion::global_positions(&tween.skeleton, &tween.poses[25]);
    for (x, y) in pa.iter().zip(&first).chain(pb.iter().zip(&last)) {
        assert!((*x - *y).length() < 1e-4 * height, "ends are A and B");
    }

    // Sampling: same seed, same bytes; another seed, another tween.
    let s1 = work.path().join("s1.bvh");
    let s2 = work.path().join("s2.bvh");
    let s3 = work.path().join("s3.bvh");
    for (path, seed) in [(&s1, "1"), (&s2, "1"), (&s3, "2")] {
        ok(&choreo(&[
            "tween",
            "--corpus",
            m,
            "--method",
            "hermite",
            "--from",
            &from,
            "--to",
            &to,
            "--sample",
            "--seed",
            seed,
            "-o",
            path.to_str().unwrap(),
        ]));
    }
    assert_eq!(std::fs::read(&s1).unwrap(), std::fs::read(&s2).unwrap());
    assert_ne!(std::fs::read(&s1).unwrap(), std::fs::read(&s3).unwrap());

    // Without --frames the default method's length chosen is said, and is the written
    // tween's.
    let free = work.path().join("free.bvh");
    let said = ok(&choreo(&[
        "tween",
        "--corpus",
        corpus.to_str().unwrap(),
        "--from",
        &from,
        "--to",
        &to,
        "-o",
        free.to_str().unwrap(),
    ]));
    let between = read_bvh(&free).unwrap().frames() - 2;
    assert!(
        said.contains(&format!("free length: {between} frames between A and B (")),
        "{said}"
    );
}

#[test]
fn smooth_reports_boundaries_within_the_corpus_p99() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    // A jarring clip: take 05_06 with its second half played first.
    let take = reduce_to_main_joints(
        &load_clip(&dir.join("cmu-ballet/05_06.amc"), &LoadOptions::default()).unwrap(),
    )
    .unwrap();
    let half = take.frames() / 2;
    let mut jarring = take.clone();
    jarring.poses = take.poses[half..]
        .iter()
        .chain(&take.poses[..half])
        .cloned()
        .collect();
    let input = work.path().join("jarring.bvh");
    std::fs::write(&input, choreo_motion::bvh::write_bvh(&jarring)).unwrap();
    let map = work.path().join("map.json");
    // Its map: two units, the second played first.
    let variation_map = serde_json::json!({
        "version": 1,
        "system": "lorenz",
        "params": [10.0, 28.0, 8.0 / 3.0],
        "ref_ic": [1.0, 1.0, 1.0],
        "ic": [0.999, 1.0, 1.0],
        "mapping": "nearest",
        "unit": "half",
        "units": [[0, half], [half, take.frames()]],
        "chosen": [1, 0],
        "boundaries": [take.frames() - half],
    });
    std::fs::write(&map, variation_map.to_string()).unwrap();
    let out = work.path().join("smooth.bvh");
    let report = ok(&choreo(&[
        "smooth",
        input.to_str().unwrap(),
        "--corpus",
        dir.join("cmu-ballet").to_str().unwrap(),
        "--map",
        map.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]));
    assert!(report.contains("1 boundary in the map"), "{report}");
    assert!(report.contains("within p99"), "{report}");
    let smoothed = read_bvh(&out).unwrap();
    assert_eq!(smoothed.frames(), jarring.frames());
    assert_eq!(assert_windows_within_p99(&report, &smoothed), 1, "{report}");
}

#[test]
fn bad_inputs_give_one_line_errors() {
    let work = tempfile::tempdir().unwrap();
    let truncated = work.path().join("model.json");
    std::fs::write(
        &truncated,
        "{\"format_version\":1,\"skeleton\":{\"joints\":[",
    )
    .unwrap();
    let out = work.path().join("o.bvh");
    let o = out.to_str().unwrap();
    let error = one_line_error(&choreo(&["corpus", "stats", truncated.to_str().unwrap()]));
    assert!(
        error.contains("model.json") && error.contains("truncated"),
        "{error}"
    );
    let other = work.path().join("other.json");
    std::fs::write(&other, "{\"format_version\":99}").unwrap();
    let error = one_line_error(&choreo(&["corpus", "stats", other.to_str().unwrap()]));
    assert!(error.contains("version 99"), "{error}");
    let error = one_line_error(&choreo(&[
        "tween",
        "--corpus",
        other.to_str().unwrap(),
        "--from",
        "nofile",
        "--to",
        "x@1",
        "-o",
        o,
    ]));
    assert!(error.contains("FILE@FRAME"), "{error}");
    let error = one_line_error(&choreo(&[
        "smooth",
        "missing.bvh",
        "--corpus",
        other.to_str().unwrap(),
        "-o",
        o,
    ]));
    assert!(error.contains("missing.bvh"), "{error}");
    // A seed without --sample would do nothing: refused, as --sample without a seed is.
    let error = one_line_error(&choreo(&[
        "tween", "--corpus", "c.json", "--from", "a@1", "--to", "b@2", "--seed", "3", "-o", o,
    ]));
    assert!(
        error.contains("required arguments were not provided: --sample"),
        "{error}"
    );
    let error = one_line_error(&choreo(&[
        "tween", "--corpus", "c.json", "--from", "a@1", "--to", "b@2", "--sample", "-o", o,
    ]));
    assert!(
        error.contains("required arguments were not provided: --seed"),
        "{error}"
    );
    assert!(!out.exists());
}

#[test]
fn path_weight_moves_a_tween_from_the_curve_towards_the_corpus_path() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let model = work.path().join("graph.json");
    let m = model.to_str().unwrap();
    let corpus: Vec<String> = (2..=10)
        .map(|t| {
            dir.join(format!("cmu-ballet/05_{t:02}.amc"))
                .display()
                .to_string()
        })
        .collect();
    let mut learn = vec!["corpus", "learn", "-o", m];
    learn.extend(corpus.iter().map(String::as_str));
    ok(&choreo(&learn));
    let take = dir.join("cmu-ballet/05_11.amc");
    let from = format!("{}@300", take.display());
    let to = format!("{}@420", take.display());
    let tween = |weight: Option<&str>| -> choreo_motion::Clip {
        let out = work
            .path()
            .join(format!("w{}.bvh", weight.unwrap_or("default")));
        let mut args = vec![
            "tween", "--corpus", m, "--from", &from, "--to", &to, "--frames", "30", "-o",
        ];
        let o = out.to_str().unwrap().to_string();
        args.push(&o);
        if let Some(w) = weight {
            args.extend(["--path-weight", w]);
        }
        ok(&choreo(&args));
        read_bvh(&out).unwrap()
    };
    // The mean distance of the joints from the curve's (weight 0), in body heights.
    let curve = tween(Some("0"));
    let height = curve.body_size();
    let from_curve = |clip: &choreo_motion::Clip| -> f64 {
        let mut total = 0.0;
        let mut count = 0;
        for (p, q) in clip.poses.iter().zip(&curve.poses) {
            let a = choreo_motion::global_positions(&clip.skeleton, p);
            let b = choreo_motion::global_positions(&curve.skeleton, q);
            total += a
                .iter()
                .zip(&b)
                .map(|(x, y)| (*x - *y).length())
                .sum::<f64>();
            count += a.len();
        }
        total / count as f64 / height
    };
    let default = tween(None);
    assert_eq!(
        choreo_motion::bvh::write_bvh(&default),
        choreo_motion::bvh::write_bvh(&tween(Some("0.25"))),
        "the default is 0.25"
    );
    let (quarter, half, whole) = (
        from_curve(&default),
        from_curve(&tween(Some("0.5"))),
        from_curve(&tween(Some("1"))),
    );
    assert!(
        0.0 < quarter && quarter < half && half < whole,
        "{quarter} {half} {whole}"
    );

    // A weight outside 0..=1, a method without the path, and vary without --smooth.
    let o = work.path().join("o.bvh");
    let o = o.to_str().unwrap();
    for (weight, method, wanted) in [
        ("1.5", "motion-graph", "expected a weight from 0 to 1"),
        (
            "0.5",
            "hermite",
            "--path-weight is a setting of --method motion-graph",
        ),
    ] {
        let error = one_line_error(&choreo(&[
            "tween",
            "--corpus",
            m,
            "--from",
            &from,
            "--to",
            &to,
            "--method",
            method,
            "--path-weight",
            weight,
            "-o",
            o,
        ]));
        assert!(error.contains(wanted), "{error}");
    }
    let error = one_line_error(&choreo(&[
        "vary",
        take.to_str().unwrap(),
        "--path-weight",
        "0.5",
        "-o",
        o,
    ]));
    assert!(error.contains("without --smooth"), "{error}");
}

#[test]
fn vary_smooth_brings_every_boundary_within_the_corpus_p99() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let out = work.path().join("v.bvh");
    let map = work.path().join("v.json");
    let report = ok(&choreo(&[
        "vary",
        dir.join("cmu-ballet/05_06.amc").to_str().unwrap(),
        "--unit",
        "chunk:40",
        "-o",
        out.to_str().unwrap(),
        "--map",
        map.to_str().unwrap(),
        "--smooth",
        "--corpus",
        dir.join("cmu-ballet").to_str().unwrap(),
    ]));
    let boundaries: Vec<&str> = report.lines().filter(|l| l.starts_with("frame ")).collect();
    assert!(!boundaries.is_empty(), "{report}");
    assert!(
        boundaries.iter().all(|l| l.contains("within p99")),
        "{report}"
    );
    // The CMU take's own skeleton (31 joints), kept.
    let smoothed = read_bvh(&out).unwrap();
    assert_eq!(smoothed.skeleton.len(), 31, "the input's joints");
    let smoothed = choreo_motion::reduce::reduce_to_main_joints(&smoothed).unwrap();
    assert_eq!(
        assert_windows_within_p99(&report, &smoothed),
        boundaries.len(),
        "{report}"
    );
}

#[test]
fn smooth_without_a_map_leaves_every_authored_piece_unchanged() {
    let work = tempfile::tempdir().unwrap();
    let corpus = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh");
    let model = work.path().join("model.json");
    ok(&choreo(&[
        "corpus",
        "learn",
        corpus.to_str().unwrap(),
        "-o",
        model.to_str().unwrap(),
    ]));
    let mut pieces: Vec<_> = std::fs::read_dir(&corpus)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "bvh"))
        .collect();
    pieces.sort();
    assert!(pieces.len() >= 40, "{pieces:?}");
    let out = work.path().join("smoothed.bvh");
    for piece in &pieces {
        let report = ok(&choreo(&[
            "smooth",
            piece.to_str().unwrap(),
            "--corpus",
            model.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]));
        assert!(
            report.starts_with("0 seams found"),
            "{}: {report}",
            piece.display()
        );
        let (before, after) = (read_bvh(piece).unwrap(), read_bvh(&out).unwrap());
        assert_eq!(before.frames(), after.frames());
        for (a, b) in before.poses.iter().zip(&after.poses) {
            assert!((a.root_position - b.root_position).length() < 1e-6);
            for (p, q) in a.rotations.iter().zip(&b.rotations) {
                assert!(
                    choreo_motion::quat::angle_between(*p, *q) < 1e-6,
                    "{}: a frame changed",
                    piece.display()
                );
            }
        }
    }
}

#[test]
fn smooth_without_a_map_finds_the_seam_of_a_splice_of_two_cmu_takes() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let spliced = work.path().join("spliced.bvh");
    let first = format!("{}@200..400", dir.join("cmu-ballet/05_02.amc").display());
    let second = format!("{}@300..500", dir.join("cmu-ballet/05_09.amc").display());
    ok(&choreo(&[
        "splice",
        &first,
        &second,
        "-o",
        spliced.to_str().unwrap(),
    ]));
    let out = work.path().join("smoothed.bvh");
    let report = ok(&choreo(&[
        "smooth",
        spliced.to_str().unwrap(),
        "--corpus",
        dir.join("cmu-ballet").to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]));
    // The one seam is where the second segment starts, frame 200.
    assert!(report.starts_with("1 seam found"), "{report}");
    assert!(report.contains("frame    200:"), "{report}");
    let smoothed = reduce_to_main_joints(&read_bvh(&out).unwrap()).unwrap();
    assert_eq!(assert_windows_within_p99(&report, &smoothed), 1, "{report}");
}

#[test]
fn a_tween_from_a_clips_first_frame_says_it_starts_from_rest() {
    let work = tempfile::tempdir().unwrap();
    let piece = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("corpus/ballet/bvh/41_enchainement_croise.bvh");
    // The piece with its first frame held once more: A at frame 1, at rest before it.
    let mut held = read_bvh(&piece).unwrap();
    held.poses.insert(0, held.poses[0].clone());
    let held_path = work.path().join("held.bvh");
    std::fs::write(&held_path, choreo_motion::bvh::write_bvh(&held)).unwrap();
    let piece = piece.to_str().unwrap();
    let to = format!("{piece}@60");
    for method in ["motion-graph", "hermite"] {
        let tween = |from: &str, name: &str| {
            let out = work.path().join(format!("{method}_{name}.bvh"));
            let output = choreo(&[
                "tween",
                "--corpus",
                piece,
                "--method",
                method,
                "--from",
                from,
                "--to",
                &to,
                "--frames",
                "20",
                "-o",
                out.to_str().unwrap(),
            ]);
            ok(&output);
            (
                String::from_utf8_lossy(&output.stderr).into_owned(),
                std::fs::read(&out).unwrap(),
            )
        };
        let from_first = format!("{piece}@0");
        let (note, first) = tween(&from_first, "first");
        assert_eq!(
            note,
            format!(
                "choreo: note: --from {from_first} is the clip's first frame, with no frame before it to give the motion's velocity: the tween starts from rest at A\n"
            ),
            "{method}"
        );
        // From rest indeed: as from the same posture held still the frame before.
        let (said, at_rest) = tween(&format!("{}@1", held_path.display()), "held");
        assert_eq!(said, "", "{method}");
        assert_eq!(first, at_rest, "{method}");
        // A frame with one before it carries on the motion, without a note.
        let (said, moving) = tween(&format!("{piece}@1"), "second");
        assert_eq!(said, "", "{method}");
        assert_ne!(first, moving, "{method}");
    }
}
