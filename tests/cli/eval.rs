//! `choreo eval inbetween` on a small real split of the CMU ballet takes.

use std::process::Command;

fn choreo() -> Command {
    Command::new(env!("CARGO_BIN_EXE_choreo"))
}

/// `choreo eval inbetween` on clips that do not exist, with `args`: for the requests it
/// refuses before reading any file.
fn eval_refused_before_loading(args: &[&str]) -> std::process::Output {
    choreo()
        .args([
            "eval",
            "inbetween",
            "--corpus",
            "nowhere",
            "--test",
            "nowhere",
        ])
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn baselines_on_real_ballet_rank_as_on_lafan1() {
    let dir = choreo_motion::require_mocap!();
    let ballet = dir.join("cmu-ballet");
    let out = tempfile::tempdir().unwrap();
    let json = out.path().join("report.json");
    let output = choreo()
        .args(["eval", "inbetween", "--corpus"])
        .args(["05_02.amc", "05_03.amc"].map(|f| ballet.join(f)))
        .arg("--test")
        .args(["05_11.amc", "05_12.amc"].map(|f| ballet.join(f)))
        .args(["--asf"])
        .arg(ballet.join("05.asf"))
        .arg("--json")
        .arg(&json)
        .arg("--npss-by-joint")
        .args(["--worst-windows", "2"])
        .args(["--bootstrap", "500"])
        .arg("--by-clip")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(
        stdout.contains("| method | n | L2Q | L2P | NPSS |"),
        "{stdout}"
    );
    assert!(stdout.contains("L2P LAFAN1"), "{stdout}");
    // Each joint's NPSS, with zero's ratio to interp's beside it.
    assert!(stdout.contains("NPSS by joint at n = 30"), "{stdout}");
    assert!(stdout.contains("| joint | zero | interp |"), "{stdout}");
    assert!(stdout.contains("| l_wrist | "), "{stdout}");
    // The windows zero's NPSS comes from, two per length.
    let at_30 = stdout
        .find("zero at n = 30: the 2 windows of ")
        .unwrap_or_else(|| panic!("no worst windows at 30: {stdout}"));
    let worst = &stdout[at_30..];
    let rows: Vec<&str> = worst
        .lines()
        .skip_while(|l| !l.starts_with("| clip |"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .collect();
    assert_eq!(rows.len(), 2, "{worst}");
    assert!(rows.iter().all(|r| r.starts_with("| 05_1")), "{worst}");
    // Both orders: where zero's NPSS comes from, and where it loses to interp.
    assert!(worst.contains("of highest NPSS:"), "{worst}");
    assert!(
        worst.contains("on which its NPSS most exceeds interp's:"),
        "{worst}"
    );

    // zero's ratios to interp with their 95% intervals: around the ratio, and above 1
    // for L2P at 30, where holding the last pose is far worse on every window.
    let intervals = stdout
        .find("Ratios to interp on the same windows, with 95% intervals")
        .map(|at| &stdout[at..])
        .unwrap_or_else(|| panic!("no intervals: {stdout}"));
    let at_30 = intervals
        .lines()
        .find(|l| l.starts_with("| zero | 30 | "))
        .unwrap_or_else(|| panic!("no zero row at 30: {intervals}"));
    let cells: Vec<&str> = at_30.split('|').map(str::trim).collect();
    for cell in &cells[4..7] {
        let numbers: Vec<f64> = cell
            .split(|c: char| !(c.is_ascii_digit() || c == '.'))
            .filter(|s| !s.is_empty())
            .map(|s| s.parse().unwrap())
            .collect();
        let [ratio, low, high] = numbers[..] else {
            panic!("{cell}");
        };
        assert!(low <= ratio && ratio <= high, "{at_30}");
    }
    let low_l2p: f64 = cells[5]
        .split('[')
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(low_l2p > 1.0, "{at_30}");
    // Take by take: both test takes, each with its windows and its share of interp's.
    let by_clip = stdout
        .find("NPSS by test clip at n = 30")
        .map(|at| &stdout[at..])
        .unwrap_or_else(|| panic!("no table by clip: {stdout}"));
    let takes: Vec<&str> = by_clip
        .lines()
        .filter(|l| l.starts_with("| 05_1"))
        .take(2)
        .collect();
    assert_eq!(takes.len(), 2, "{by_clip}");
    let share = |line: &str| -> f64 {
        line.split('|')
            .nth(3)
            .unwrap()
            .trim()
            .trim_end_matches('%')
            .parse()
            .unwrap()
    };
    assert!(
        (share(takes[0]) + share(takes[1]) - 100.0).abs() < 0.2,
        "{by_clip}"
    );
    // Foot skating against the truth's on the same windows, with its interval.
    assert!(
        stdout.contains("Foot skating over the ground truth's on the same windows"),
        "{stdout}"
    );
    assert!(
        stdout
            .lines()
            .any(|l| l.starts_with("| interp | 30 | ") && l.contains(" [")),
        "{stdout}"
    );

    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let protocol = &report["protocol"];
    assert_eq!(protocol["fps"], 30.0);
    assert_eq!(protocol["context"], 10);
    assert_eq!(protocol["offset"], 40);
    let windows = protocol["windows"].as_u64().unwrap();
    assert!(windows >= 8, "{windows} windows");
    assert_eq!(protocol["corpus"].as_array().unwrap().len(), 2);
    assert!(protocol["test"][1].as_str().unwrap().ends_with("05_12.amc"));

    let results = report["results"].as_array().unwrap();
    assert_eq!(results.len(), 6, "two methods times three lengths");
    let row = |method: &str, length: u64| {
        results
            .iter()
            .find(|r| r["method"] == method && r["length"] == length)
            .unwrap_or_else(|| panic!("no row for {method} at {length}"))
    };
    for length in [5, 15, 30] {
        let (zero, interp) = (row("zero", length), row("interp", length));
        // Every window's scores, averaging to the NPSS.
        for r in [zero, interp] {
            let scores = r["windows"].as_array().unwrap();
            assert_eq!(scores.len() as u64, windows, "at {length}");
            let mean = scores
                .iter()
                .map(|w| w["npss"].as_f64().unwrap())
                .sum::<f64>()
                / windows as f64;
            let npss = r["npss"].as_f64().unwrap();
            assert!((mean - npss).abs() <= 1e-9 * npss, "{mean} vs {npss}");
        }
        for key in [
            "l2q",
            "l2p",
            "npss",
            "foot_skate",
            "range_violations",
            "end_jump_ratio",
            "success",
            "ms_per_transition",
        ] {
            assert!(
                zero[key].is_number() && interp[key].is_number(),
                "{key} at {length}"
            );
        }
        assert_eq!(zero["success"], 1.0);
        // The per-joint breakdown: one value per named joint, averaging to the NPSS.
        let joints = protocol["joints"].as_array().unwrap().len();
        assert!(joints >= 15, "{joints} joints");
        for r in [zero, interp] {
            let by_joint: Vec<f64> = r["npss_by_joint"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            assert_eq!(by_joint.len(), joints);
            let mean = by_joint.iter().sum::<f64>() / joints as f64;
            let npss = r["npss"].as_f64().unwrap();
            assert!(
                (mean - npss).abs() <= 1e-9 * npss,
                "{mean} vs {npss} at {length}"
            );
        }
        for key in ["l2p", "npss"] {
            let (z, i) = (zero[key].as_f64().unwrap(), interp[key].as_f64().unwrap());
            assert!(
                z > i,
                "{key} at {length}: zero {z} is not worse than interp {i}"
            );
        }
    }
    // What each number measures, and the intervals printed above, are in the file too.
    let units = report["units"].as_object().unwrap();
    for key in [
        "start",
        "l2q",
        "l2p",
        "npss",
        "foot_skate",
        "foot_slide",
        "ms_per_transition",
    ] {
        assert!(units[key].as_str().is_some_and(|u| !u.is_empty()), "{key}");
    }
    assert!(units["foot_slide"]
        .as_str()
        .unwrap()
        .contains("percent of the body's height"));
    let bootstrap = &report["bootstrap"];
    assert_eq!(bootstrap["resamples"], 500);
    let ratio = bootstrap["ratios"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["method"] == "zero" && r["reference"] == "interp" && r["length"] == 30)
        .expect("zero's ratios to interp at 30");
    let printed_low = format!("{:.3}", ratio["l2p"]["low"].as_f64().unwrap());
    assert_eq!(
        printed_low,
        format!("{low_l2p:.3}"),
        "the JSON's interval is the printed one"
    );
    let skating = bootstrap["skating"].as_array().unwrap();
    assert!(skating
        .iter()
        .any(|r| r["method"] == "interp" && r["length"] == 30));
}

#[test]
fn unknown_method_lists_the_known_ones() {
    let output = eval_refused_before_loading(&["--methods", "zero,magic"]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(
        stderr.trim(),
        "choreo: error: unknown method 'magic'; known methods: zero, interp, motion-graph, motion-graph-cubic-root, motion-graph-cubic-joints, motion-graph-wide-range, motion-graph-ankle-hold, motion-graph-hold-anywhere, motion-graph-no-swing, motion-graph-shortest-turn, motion-graph-no-travel, motion-graph-no-ik, motion-graph-ik-only, motion-graph-mean, motion-graph-sampled, hermite, motionmind-literal"
    );
}

#[test]
fn bootstrap_ratios_must_be_to_a_measured_method() {
    let output = eval_refused_before_loading(&[
        "--methods",
        "zero,interp",
        "--bootstrap",
        "100",
        "--relative-to",
        "interp,hermite",
    ]);
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&output.stderr).trim(),
        "choreo: error: --relative-to hermite: not among the measured methods (--methods \
         zero,interp); the bootstrap's ratios are to a method measured on the same windows"
    );
    // Naming a reference without asking for intervals is a mistake, not a no-op.
    let output = eval_refused_before_loading(&["--relative-to", "hermite"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("--bootstrap <RESAMPLES>"));
}

#[test]
fn refuses_to_write_the_report_onto_an_input() {
    let dir = choreo_motion::require_mocap!();
    let take = dir.join("cmu-ballet-bvh/005_03.bvh");
    let out = tempfile::tempdir().unwrap();
    let copy = out.path().join("take.bvh");
    std::fs::copy(&take, &copy).unwrap();
    let before = std::fs::read(&copy).unwrap();
    let output = choreo()
        .args(["eval", "inbetween", "--corpus"])
        .arg(&copy)
        .arg("--test")
        .arg(&copy)
        .arg("--json")
        .arg(&copy)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr)
        .contains("refusing to write the output onto an input file"));
    assert_eq!(std::fs::read(&copy).unwrap(), before);
}

#[test]
fn a_test_take_in_the_corpus_or_a_take_given_twice_is_refused() {
    let dir = choreo_motion::require_mocap!();
    let ballet = dir.join("cmu-ballet");
    let out = tempfile::tempdir().unwrap();
    let copy = out.path().join("05_02_copy.amc");
    std::fs::copy(ballet.join("05_02.amc"), &copy).unwrap();
    let take = |name: &str| ballet.join(name).display().to_string();
    let copy_name = copy.display().to_string();
    let folder = ballet.display().to_string();
    let respelled = ballet.join("../cmu-ballet/05_11.amc").display().to_string();
    let asf = take("05.asf");
    let cases: [(Vec<String>, Vec<String>, String); 4] = [
        // The corpus folder holds the test take.
        (
            vec![folder.clone()],
            vec![take("05_11.amc")],
            format!("--test {} is also in --corpus", take("05_11.amc")),
        ),
        // A copy of a corpus take under another name.
        (
            vec![take("05_02.amc")],
            vec![copy_name.clone()],
            format!("--test {copy_name} has the same content as --corpus"),
        ),
        // The same test take by two spellings of its path.
        (
            vec![take("05_02.amc")],
            vec![take("05_11.amc"), respelled.clone()],
            format!("--test names {respelled} twice"),
        ),
        // A corpus take given as a file and inside its folder.
        (
            vec![take("05_02.amc"), folder.clone()],
            vec![take("05_11.amc")],
            "--corpus names".to_string(),
        ),
    ];
    for (corpus, test, says) in cases {
        let output = choreo()
            .args([
                "eval",
                "inbetween",
                "--lengths",
                "30",
                "--asf",
                &asf,
                "--corpus",
            ])
            .args(&corpus)
            .arg("--test")
            .args(&test)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(
            output.status.code(),
            Some(2),
            "{corpus:?} {test:?}: {stderr}"
        );
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains(&says), "{says:?}: {stderr}");
        assert!(output.stdout.is_empty(), "no table is printed");
    }
}
