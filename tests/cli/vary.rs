//! `choreo vary`: chaotic variations of real takes, their maps, and bad parameters.

use crate::info::choreo;
use std::path::Path;

fn run_ok(args: &[&str]) -> String {
    let output = choreo(args);
    assert!(
        output.status.success(),
        "choreo {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap()
}

fn read_map(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

fn numbers(value: &serde_json::Value) -> Vec<u64> {
    value
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect()
}

#[test]
fn the_reference_initial_condition_reproduces_the_source_for_every_mapping_and_unit() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = dir.join("cmu-ballet/05_02.amc");
    let take = take.to_str().unwrap();
    let converted = work.path().join("converted.bvh");
    run_ok(&["convert", take, "-o", converted.to_str().unwrap()]);
    let expected = std::fs::read(&converted).unwrap();
    for unit in ["frame", "move", "chunk:10"] {
        for mapping in ["nearest", "dabby", "nearest-x"] {
            let out = work.path().join(format!("{unit}-{mapping}.bvh"));
            let map = work.path().join(format!("{unit}-{mapping}.json"));
            run_ok(&[
                "vary",
                take,
                "-o",
                out.to_str().unwrap(),
                "--map",
                map.to_str().unwrap(),
                "--ref-ic",
                "1,1,1",
                "--ic",
                "1,1,1",
                "--mapping",
                mapping,
                "--unit",
                unit,
            ]);
            assert!(
                std::fs::read(&out).unwrap() == expected,
                "{unit} {mapping}: not the source"
            );
            let map = read_map(&map);
            let units = map["units"].as_array().unwrap().len() as u64;
            assert_eq!(
                numbers(&map["chosen"]),
                (0..units).collect::<Vec<_>>(),
                "{unit} {mapping}"
            );
            assert!(
                map["boundaries"].as_array().unwrap().is_empty(),
                "{unit} {mapping}"
            );
            assert_eq!(map["unit"], unit);
            assert_eq!(map["mapping"], mapping);
        }
    }
}

#[test]
fn rossler_dopri5_and_a_bvh_source_also_reproduce_the_source() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = dir.join("bandai-namco-1/data/dataset-1_walk_normal_001.bvh");
    let take = take.to_str().unwrap();
    let converted = work.path().join("converted.bvh");
    run_ok(&["convert", take, "-o", converted.to_str().unwrap()]);
    let out = work.path().join("out.bvh");
    run_ok(&[
        "vary",
        take,
        "-o",
        out.to_str().unwrap(),
        "--system",
        "rossler",
        "--integrator",
        "dopri5",
        "--ref-ic",
        "-1,0.5,0",
        "--ic",
        "-1,0.5,0",
        "--unit",
        "move",
    ]);
    assert!(std::fs::read(&out).unwrap() == std::fs::read(&converted).unwrap());
}

#[test]
fn the_same_inputs_give_byte_identical_outputs() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = dir.join("cmu-ballet/05_02.amc");
    let mut outputs = Vec::new();
    for run in 0..2 {
        // Same names in two folders: the map records its clip's file name.
        let folder = work.path().join(run.to_string());
        let (out, map) = (folder.join("v.bvh"), folder.join("v.json"));
        run_ok(&[
            "vary",
            take.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--map",
            map.to_str().unwrap(),
            "--unit",
            "move",
        ]);
        outputs.push((std::fs::read(&out).unwrap(), std::fs::read(&map).unwrap()));
    }
    assert!(outputs[0] == outputs[1]);
    // And the variation is not the source: the default offset departs from it.
    let map: serde_json::Value = serde_json::from_slice(&outputs[0].1).unwrap();
    assert!(!map["boundaries"].as_array().unwrap().is_empty());
    for field in [
        "version",
        "source",
        "system",
        "params",
        "ref_ic",
        "ic",
        "mapping",
        "unit",
        "units",
        "chosen",
        "boundaries",
        "sampling",
        "output",
        "frames",
    ] {
        assert!(map.get(field).is_some(), "the map lacks {field}");
    }
    assert_eq!(map.as_object().unwrap().len(), 14);
    assert_eq!(map["output"], "v.bvh");
}

#[test]
fn a_small_offset_on_a_ballet_take_opens_like_it_then_departs() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = dir.join("cmu-ballet/05_02.amc");
    let out = work.path().join("v.bvh");
    let map_path = work.path().join("v.json");
    let report = run_ok(&[
        "vary",
        take.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--map",
        map_path.to_str().unwrap(),
        "--ic",
        "10.001,10,10",
        "--report",
    ]);
    assert!(report.contains("fraction kept:"), "{report}");
    let map = read_map(&map_path);
    let chosen = numbers(&map["chosen"]);
    let opening = chosen
        .iter()
        .enumerate()
        .take_while(|(j, &u)| *j as u64 == u)
        .count();
    // At least a second (120 frames) as the source, then something else.
    assert!(
        opening >= 120 && opening < chosen.len(),
        "opening {opening}"
    );
    let boundaries = numbers(&map["boundaries"]);
    assert_eq!(
        boundaries[0], opening as u64,
        "the first boundary ends the opening"
    );
    // The output frames equal the source's over the opening and differ after it.
    let source = choreo_motion::load::load_clip(&take, &Default::default()).unwrap();
    let varied = choreo_motion::bvh::read_bvh(&out).unwrap();
    assert_eq!(varied.frames(), source.frames());
    let height = source.body_size();
    let (a, b) = (source.global_positions(), varied.global_positions());
    let gap = |f: usize| {
        a[f].iter()
            .zip(&b[f])
            .map(|(p, q)| (*p - *q).length())
            .fold(0.0, f64::max)
    };
    assert!((0..opening).all(|f| gap(f) < 1e-4 * height));
    assert!((opening..source.frames()).any(|f| gap(f) > 0.05 * height));
}

#[test]
fn the_fraction_kept_falls_as_the_offset_grows() {
    let dir = choreo_motion::require_mocap!();
    let take = dir.join("cmu-ballet/05_02.amc");
    let table = run_ok(&["vary", take.to_str().unwrap(), "--sweep", "1e-4,1e-2,1"]);
    let rows: Vec<Vec<f64>> = table
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| x offset"))
        .map(|l| {
            l.split('|')
                .filter_map(|c| c.trim().parse::<f64>().ok())
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 3, "{table}");
    let kept: Vec<f64> = rows.iter().map(|r| r[1]).collect();
    let opening: Vec<f64> = rows.iter().map(|r| r[2]).collect();
    assert!(kept[0] >= kept[1] && kept[1] > kept[2] + 0.1, "{table}");
    assert!(
        opening[0] >= opening[1] && opening[1] > opening[2],
        "{table}"
    );
}

#[test]
fn the_sweep_prints_instead_of_writing_a_variation() {
    let work = tempfile::tempdir().unwrap();
    let take = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh/01_plies_first.bvh");
    let take = take.to_str().unwrap();
    let out = work.path().join("z2.bvh");
    let map = work.path().join("z2.json");
    let (out, map) = (out.to_str().unwrap(), map.to_str().unwrap());
    let table = run_ok(&["vary", take, "--sweep", "1e-3"]);
    assert!(table.contains("| x offset |"), "{table}");
    // Whatever would write or report a variation is refused with it, naming both flags.
    for extra in [
        &["-o", out][..],
        &["--map", map],
        &["--report"],
        &["--ic", "1,2,3"],
        &["--smooth", "--corpus", take],
    ] {
        let mut args = vec!["vary", take, "--sweep", "1e-3"];
        args.extend_from_slice(extra);
        let output = choreo(&args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{extra:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
        assert!(
            stderr.starts_with("choreo: error: ")
                && stderr.contains("--sweep")
                && stderr.contains(extra[0]),
            "{extra:?}: {stderr}"
        );
    }
    assert_eq!(std::fs::read_dir(work.path()).unwrap().count(), 0);
}

#[test]
fn bad_parameters_exit_2_with_a_clear_error() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = dir.join("cmu-ballet/05_03.amc");
    let take = take.to_str().unwrap();
    let out = work.path().join("out.bvh");
    let out = out.to_str().unwrap();
    let empty = work.path().join("empty.bvh");
    std::fs::write(
        &empty,
        "HIERARCHY\nROOT hip\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 0\nFrame Time: 0.01\n",
    )
    .unwrap();
    let cases: [(&[&str], &str); 10] = [
        (&["--params", "nan,28,2.5"], "must be finite"),
        (&["--ic", "NaN,1,1"], "must be finite"),
        (&["--ref-ic", "1,inf,1"], "must be finite"),
        (&["--params", "10,28,-1"], "diverges"),
        // A huge start is shown as typed, not as 301 digits.
        (
            &["--ic", "1e300,10,10"],
            "trajectory from (1e300, 10, 10) diverges",
        ),
        (&["--length", "0"], "expected 1 to 200000 units"),
        (&["--mapping", "farthest"], "unknown mapping"),
        (&["--unit", "chunk:0"], "unknown unit"),
        (&["--step", "0"], "positive"),
        (&["--ic", "1,2"], "three comma-separated numbers"),
    ];
    for (extra, message) in cases {
        let mut args = vec!["vary", take, "-o", out];
        args.extend_from_slice(extra);
        let output = choreo(&args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{extra:?}: {stderr}");
        assert!(
            stderr.starts_with("choreo: error: ") && stderr.contains(message),
            "{extra:?}: {stderr}"
        );
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
        assert!(!Path::new(out).exists());
    }
    let output = choreo(&["vary", take, "--sweep", "1e-3,x"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("comma-separated numbers"));
    let output = choreo(&["vary", empty.to_str().unwrap(), "-o", out]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("empty.bvh"));
    let output = choreo(&["vary", take, "-o", take]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("refusing"));
}

#[test]
fn length_sets_the_number_of_output_units() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = dir.join("cmu-ballet/05_03.amc");
    let (out, map) = (work.path().join("v.bvh"), work.path().join("v.json"));
    run_ok(&[
        "vary",
        take.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--map",
        map.to_str().unwrap(),
        "--unit",
        "chunk:8",
        "--length",
        "100",
    ]);
    let map = read_map(&map);
    let chosen = numbers(&map["chosen"]);
    assert_eq!(chosen.len(), 100);
    let units = map["units"].as_array().unwrap();
    let frames: u64 = chosen
        .iter()
        .map(|&u| {
            let range = numbers(&units[u as usize]);
            range[1] - range[0]
        })
        .sum();
    let varied = choreo_motion::bvh::read_bvh(&out).unwrap();
    assert_eq!(varied.frames() as u64, frames);
    // Boundaries are output frames: each starts a unit.
    for b in numbers(&map["boundaries"]) {
        assert!(b > 0 && b < frames);
    }
}

#[test]
fn a_map_records_its_sampling_so_plot_redraws_a_variation_made_with_another_stride() {
    let dir = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = dir.join("cmu-ballet/05_02.amc");
    let map = work.path().join("v.json");
    let figure = work.path().join("attractor.png");
    run_ok(&[
        "vary",
        take.to_str().unwrap(),
        "--stride",
        "7",
        "-o",
        work.path().join("v.bvh").to_str().unwrap(),
        "--map",
        map.to_str().unwrap(),
    ]);
    let written: serde_json::Value = serde_json::from_slice(&std::fs::read(&map).unwrap()).unwrap();
    assert_eq!(written["sampling"]["stride"], 7);
    run_ok(&[
        "plot",
        "attractor",
        map.to_str().unwrap(),
        "-o",
        figure.to_str().unwrap(),
    ]);
    assert!(figure.exists());
}
