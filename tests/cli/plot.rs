//! `choreo plot`: each figure from real data, with the errors a user meets.

use std::path::{Path, PathBuf};
use std::process::Command;

fn choreo(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args(args)
        .output()
        .unwrap()
}

fn ballet(dir: &Path, name: &str) -> String {
    dir.join("cmu-ballet-bvh").join(name).display().to_string()
}

fn out(dir: &tempfile::TempDir, name: &str) -> PathBuf {
    dir.path().join(name)
}

/// A PNG that is not blank: decoded, many pixels differ from the white background.
fn assert_drawn_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    let decoder = png::Decoder::new(bytes.as_slice());
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut pixels).unwrap();
    let inked = pixels[..info.buffer_size()]
        .chunks_exact(3)
        .filter(|p| *p != [255, 255, 255])
        .count();
    let total = (info.width * info.height) as usize;
    assert!(
        inked > total / 100,
        "{}: {inked} of {total} pixels drawn",
        path.display()
    );
}

#[test]
fn plot_pose_filmstrip_angles_and_anim_from_a_real_clip() {
    let mocap = choreo_motion::require_mocap!();
    let clip = ballet(&mocap, "005_03.bvh");
    let dir = tempfile::tempdir().unwrap();
    let runs: Vec<(Vec<String>, PathBuf)> = vec![
        (
            vec![
                "pose".into(),
                format!("{clip}@100"),
                "--view".into(),
                "front".into(),
                "--view".into(),
                "30:15".into(),
            ],
            out(&dir, "pose.png"),
        ),
        (
            vec![
                "filmstrip".into(),
                clip.clone(),
                "--from".into(),
                "10".into(),
                "--to".into(),
                "40".into(),
            ],
            out(&dir, "film.png"),
        ),
        (
            vec![
                "filmstrip".into(),
                clip.clone(),
                "--boundary".into(),
                "100".into(),
                "--smoothed".into(),
                clip.clone(),
            ],
            out(&dir, "boundary.png"),
        ),
        (
            vec![
                "angles".into(),
                clip.clone(),
                "--joints".into(),
                "CC_Base_L_Thigh,CC_Base_R_Calf".into(),
                "--boundary".into(),
                "50".into(),
            ],
            out(&dir, "angles.png"),
        ),
        // Main-joint roles as docs/gallery.md names them, on the file's own joints.
        (
            vec![
                "angles".into(),
                clip.clone(),
                "--joints".into(),
                "r_knee,l_shoulder".into(),
            ],
            out(&dir, "angles_roles.png"),
        ),
        // One frame between start and end.
        (
            vec![
                "filmstrip".into(),
                clip.clone(),
                "--from".into(),
                "10".into(),
                "--to".into(),
                "40".into(),
                "--frames".into(),
                "1".into(),
            ],
            out(&dir, "film_one.png"),
        ),
    ];
    for (args, output) in &runs {
        let mut all: Vec<&str> = vec!["plot"];
        all.extend(args.iter().map(|s| s.as_str()));
        all.extend(["-o", output.to_str().unwrap()]);
        let result = choreo(&all);
        assert!(
            result.status.success(),
            "{all:?}: {}",
            String::from_utf8_lossy(&result.stderr)
        );
        assert!(String::from_utf8_lossy(&result.stdout).contains("wrote"));
        assert_drawn_png(output);
    }
    // SVG by the extension.
    let svg = out(&dir, "pose.svg");
    let result = choreo(&[
        "plot",
        "pose",
        &format!("{clip}@1"),
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert!(result.status.success());
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    // A GIF of two clips side by side.
    let gif = out(&dir, "anim.gif");
    let other = ballet(&mocap, "005_02.bvh");
    let result = choreo(&[
        "plot",
        "anim",
        &clip,
        &other,
        "--fps",
        "5",
        "-o",
        gif.to_str().unwrap(),
    ]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let bytes = std::fs::read(&gif).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
}

#[test]
fn plot_errors_name_the_problem_and_exit_2() {
    let mocap = choreo_motion::require_mocap!();
    let clip = ballet(&mocap, "005_03.bvh");
    let dir = tempfile::tempdir().unwrap();
    let png = out(&dir, "x.png");
    let png = png.to_str().unwrap();
    // A clip whose name ends in .png, to be refused as the output.
    let disguised = out(&dir, "clip.png");
    std::fs::copy(&clip, &disguised).unwrap();
    let disguised = disguised.display().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "pose".into(),
                format!("{clip}@216"),
                "-o".into(),
                png.into(),
            ],
            "outside the clip's frames 0 to 215 (both included)",
        ),
        (
            vec![
                "pose".into(),
                format!("{clip}@9999"),
                "-o".into(),
                png.into(),
            ],
            "frame 9999",
        ),
        (
            vec!["pose".into(), clip.clone(), "-o".into(), png.into()],
            "expected FILE@FRAME",
        ),
        (
            vec![
                "pose".into(),
                format!("{clip}@1"),
                "--view".into(),
                "diagonal".into(),
                "-o".into(),
                png.into(),
            ],
            "'diagonal' for '--view",
        ),
        (
            vec![
                "pose".into(),
                format!("{clip}@1"),
                "-o".into(),
                out(&dir, "x.jpg").display().to_string(),
            ],
            "x.jpg: expected an output ending in .png or .svg",
        ),
        (
            vec!["anim".into(), clip.clone(), "-o".into(), png.into()],
            "expected an output ending in .gif",
        ),
        (
            vec![
                "angles".into(),
                clip.clone(),
                "--joints".into(),
                "elbow_of_nobody".into(),
                "-o".into(),
                png.into(),
            ],
            "no joint named 'elbow_of_nobody'",
        ),
        (
            vec![
                "filmstrip".into(),
                clip.clone(),
                "--from".into(),
                "5".into(),
                "--to".into(),
                "6".into(),
                "-o".into(),
                png.into(),
            ],
            "at least two frames after",
        ),
        // A --smoothed clip that is not the clip smoothed: other frame count, or
        // another frame rate (an AMC at 120 fps against a BVH at 60).
        (
            vec![
                "filmstrip".into(),
                clip.clone(),
                "--boundary".into(),
                "100".into(),
                "--smoothed".into(),
                ballet(&mocap, "005_02.bvh"),
                "-o".into(),
                png.into(),
            ],
            "562 frames, expected the same frame rate and frame count as",
        ),
        (
            vec![
                "angles".into(),
                mocap.join("cmu-ballet/05_02.amc").display().to_string(),
                "--joints".into(),
                "rtibia".into(),
                "--smoothed".into(),
                ballet(&mocap, "005_02.bvh"),
                "-o".into(),
                png.into(),
            ],
            "fps and 562 frames, expected the same frame rate and frame count as",
        ),
        (
            vec![
                "filmstrip".into(),
                clip.clone(),
                "--from".into(),
                "5".into(),
                "--to".into(),
                "60".into(),
                "--frames".into(),
                "0".into(),
                "-o".into(),
                png.into(),
            ],
            "expected 1 to 64 frames between start and end",
        ),
        (
            vec![
                "filmstrip".into(),
                clip.clone(),
                "--boundary".into(),
                "100".into(),
                "--around".into(),
                "5000".into(),
                "-o".into(),
                png.into(),
            ],
            "expected 1 to 40 frames on each side of the boundary",
        ),
        (
            vec!["filmstrip".into(), clip.clone(), "-o".into(), png.into()],
            "--from F --to G (the frames between two postures) or --boundary K",
        ),
        (
            vec![
                "filmstrip".into(),
                clip.clone(),
                "--boundary".into(),
                "99s".into(),
                "-o".into(),
                png.into(),
            ],
            "99s (frame 5940) is outside the clip's frames 0 to 215",
        ),
        (
            vec![
                "angles".into(),
                clip.clone(),
                "--joints".into(),
                "r_knee".into(),
                "--boundary".into(),
                "0".into(),
                "-o".into(),
                png.into(),
            ],
            "--boundary 0: expected a frame after the first",
        ),
        (
            vec![
                "angles".into(),
                clip.clone(),
                "--joints".into(),
                "tail".into(),
                "-o".into(),
                png.into(),
            ],
            "; or the main-joint roles pelvis (CC_Base_",
        ),
        (
            vec![
                "anim".into(),
                clip.clone(),
                "-o".into(),
                out(&dir, "x.mp4").display().to_string(),
            ],
            "x.mp4: expected an output ending in .gif",
        ),
        (
            vec![
                "pose".into(),
                format!("{clip}@1"),
                "--dpi".into(),
                "NaN".into(),
                "-o".into(),
                png.into(),
            ],
            "expected a whole number of dots per inch, 1 to 10000",
        ),
        (
            vec![
                "pose".into(),
                format!("{disguised}@1"),
                "-o".into(),
                disguised.clone(),
            ],
            "refusing to write the output onto an input",
        ),
        (
            vec![
                "pose".into(),
                "/nonexistent/a.bvh@1".into(),
                "-o".into(),
                png.into(),
            ],
            "/nonexistent/a.bvh",
        ),
    ];
    for (args, expected) in cases {
        let mut all: Vec<&str> = vec!["plot"];
        all.extend(args.iter().map(|s| s.as_str()));
        let result = choreo(&all);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{all:?}: {stderr}");
        assert!(
            stderr.starts_with("choreo: error: ") && stderr.contains(expected),
            "{all:?}: {stderr}"
        );
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    }
    assert!(!Path::new(png).exists());
}

#[test]
fn anim_offers_no_png_options() {
    let result = choreo(&["plot", "anim", "--help"]);
    let help = String::from_utf8_lossy(&result.stdout);
    assert!(help.contains("--fps"), "{help}");
    assert!(
        !help.contains("--dpi") && !help.contains("--width"),
        "{help}"
    );
    let result = choreo(&["plot", "anim", "a.bvh", "--dpi", "300", "-o", "a.gif"]);
    assert_eq!(result.status.code(), Some(2));
}

#[test]
fn plot_help_lists_the_figures() {
    let result = choreo(&["plot", "--help"]);
    let help = String::from_utf8_lossy(&result.stdout);
    for figure in [
        "pose",
        "filmstrip",
        "angles",
        "anim",
        "map",
        "attractor",
        "graph",
    ] {
        assert!(help.contains(figure), "{help}");
    }
}

/// A variation map in the format `choreo vary --map` writes, made through choreo-chaos
/// with its defaults (Lorenz, Dabby's initial conditions, nearest state in 3-D).
fn write_variation_map(path: &Path, units: usize) -> Vec<usize> {
    use choreo_chaos::{default_variation_ic, Mapping, System, Varier, Wrapping};
    let system = System::default();
    let wrapping = Wrapping::new(system, units);
    let varier = Varier::new(wrapping, units, Mapping::Nearest).unwrap();
    let ic = default_variation_ic(wrapping.reference_ic);
    let variation = varier.vary(ic, units).unwrap();
    let map = serde_json::json!({
        "source": "piece.bvh",
        "system": "lorenz",
        "params": [10.0, 28.0, 8.0 / 3.0],
        "ref_ic": wrapping.reference_ic,
        "ic": ic,
        "mapping": Mapping::Nearest.name(),
        "unit": "frame",
        "units": (0..units).map(|i| [i, i + 1]).collect::<Vec<_>>(),
        "chosen": variation.chosen,
        "boundaries": variation.boundaries,
    });
    std::fs::write(path, map.to_string()).unwrap();
    variation.boundaries
}

#[test]
fn plot_map_and_attractor_from_a_variation_map() {
    let dir = tempfile::tempdir().unwrap();
    let map = out(&dir, "map.json");
    let boundaries = write_variation_map(&map, 400);
    assert!(!boundaries.is_empty());
    for (figure, name) in [("map", "map.png"), ("attractor", "attractor.png")] {
        let output = out(&dir, name);
        let result = choreo(&[
            "plot",
            figure,
            map.to_str().unwrap(),
            "-o",
            output.to_str().unwrap(),
        ]);
        assert!(
            result.status.success(),
            "{figure}: {}",
            String::from_utf8_lossy(&result.stderr)
        );
        assert_drawn_png(&output);
        if let Ok(keep) = std::env::var("CHOREO_FIGURE_DIR") {
            std::fs::copy(&output, Path::new(&keep).join(name)).unwrap();
        }
    }
    // A map whose chosen units name a unit it does not have.
    let bad = out(&dir, "bad.json");
    std::fs::write(
        &bad,
        r#"{"system":"lorenz","params":[10,28,2.6667],"ref_ic":[1,1,1],"ic":[0.999,1,1],"mapping":"nearest","unit":"frame","units":[[0,1]],"chosen":[0,5],"boundaries":[1]}"#,
    )
    .unwrap();
    let result = choreo(&[
        "plot",
        "map",
        bad.to_str().unwrap(),
        "-o",
        out(&dir, "x.png").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(2));
    assert!(
        stderr.contains("bad.json: chosen unit 5 is beyond the map's 1 units"),
        "{stderr}"
    );
    // Not JSON at all: the file and line are named.
    std::fs::write(&bad, "{\n  \"system\": lorenz\n}").unwrap();
    let result = choreo(&[
        "plot",
        "attractor",
        bad.to_str().unwrap(),
        "-o",
        out(&dir, "x.png").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(
        stderr.contains("bad.json:2: expected a variation map"),
        "{stderr}"
    );
}

#[test]
fn plot_graph_of_a_model_learned_from_the_authored_corpus() {
    let dir = tempfile::tempdir().unwrap();
    let corpus_dir = out(&dir, "ballet");
    let model = out(&dir, "model.json");
    let corpus = concat!(env!("CARGO_MANIFEST_DIR"), "/corpus/ballet");
    let built = choreo(&[
        "corpus",
        "build",
        corpus,
        "-o",
        corpus_dir.to_str().unwrap(),
    ]);
    assert!(
        built.status.success(),
        "{}",
        String::from_utf8_lossy(&built.stderr)
    );
    let learned = choreo(&[
        "corpus",
        "learn",
        corpus_dir.to_str().unwrap(),
        "-o",
        model.to_str().unwrap(),
        "--method",
        "hermite",
    ]);
    assert!(
        learned.status.success(),
        "{}",
        String::from_utf8_lossy(&learned.stderr)
    );
    for (layout, name) in [
        ("force", "graph.png"),
        ("projection", "graph_projection.svg"),
    ] {
        let output = out(&dir, name);
        let result = choreo(&[
            "plot",
            "graph",
            model.to_str().unwrap(),
            "--joint",
            "l_knee",
            "--layout",
            layout,
            "-o",
            output.to_str().unwrap(),
        ]);
        assert!(
            result.status.success(),
            "{}",
            String::from_utf8_lossy(&result.stderr)
        );
        if name.ends_with(".png") {
            assert_drawn_png(&output);
            if let Ok(keep) = std::env::var("CHOREO_FIGURE_DIR") {
                std::fs::copy(&output, Path::new(&keep).join(name)).unwrap();
            }
        } else {
            assert!(std::fs::read_to_string(&output).unwrap().contains("l_knee"));
        }
    }
    // A file's own name for a main joint (CMU's, Bandai Namco's) is read as its role.
    for own_name in ["ltibia", "LowerLeg_L"] {
        let output = out(&dir, "own_name.svg");
        let result = choreo(&[
            "plot",
            "graph",
            model.to_str().unwrap(),
            "--joint",
            own_name,
            "-o",
            output.to_str().unwrap(),
        ]);
        assert!(
            result.status.success(),
            "{own_name}: {}",
            String::from_utf8_lossy(&result.stderr)
        );
        assert!(std::fs::read_to_string(&output).unwrap().contains("l_knee"));
    }
    let result = choreo(&[
        "plot",
        "graph",
        model.to_str().unwrap(),
        "--joint",
        "tail",
        "-o",
        out(&dir, "x.png").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(2));
    assert!(
        stderr.contains("no joint named 'tail'")
            && stderr.contains("l_knee")
            && stderr.contains("a file's own name"),
        "{stderr}"
    );
    // The default method's model, a motion graph, has no joint graphs: said so.
    let graph = out(&dir, "graph_model.json");
    let learned = choreo(&[
        "corpus",
        "learn",
        corpus_dir.join("01_plies_first.bvh").to_str().unwrap(),
        "-o",
        graph.to_str().unwrap(),
    ]);
    assert!(learned.status.success());
    let result = choreo(&[
        "plot",
        "graph",
        graph.to_str().unwrap(),
        "--joint",
        "l_knee",
        "-o",
        out(&dir, "y.png").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(2));
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("graph_model.json") && stderr.contains("--method hermite"),
        "{stderr}"
    );
    assert!(!out(&dir, "y.png").exists());
}
