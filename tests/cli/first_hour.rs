//! A choreographer's first hour (issue 15): commands that hand off to each other
//! cleanly, summaries that add up, figures ready for a paper, errors that say where.

use choreo_motion::bvh::read_bvh;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn choreo<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args(args)
        .output()
        .unwrap()
}

fn ok<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> String {
    let output = choreo(args);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// The one-line error of a refused command (exit code 2).
fn refused<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> String {
    let output = choreo(args);
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    stderr
}

fn path(dir: &Path, name: &str) -> String {
    dir.join(name).display().to_string()
}

/// The authored corpus, read by the tests from the repository.
fn ballet_corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus/ballet/bvh")
}

/// A model learned from the authored corpus (fast: 42 small clips).
fn ballet_model(dir: &Path) -> String {
    let model = path(dir, "model.json");
    ok(&[
        "corpus",
        "learn",
        ballet_corpus().to_str().unwrap(),
        "-o",
        &model,
    ]);
    model
}

/// The number after `label` on the line of `text` that starts with it.
fn number_after(text: &str, label: &str) -> usize {
    let line = text
        .lines()
        .find(|l| l.starts_with(label))
        .unwrap_or_else(|| panic!("no line '{label}' in {text}"));
    line[label.len()..].trim().parse().unwrap()
}

/// The count before `what` in the first line of a smoothing summary, 0 if absent.
fn count_before(summary: &str, what: &str) -> usize {
    let first = summary.lines().next().unwrap();
    match first.find(what) {
        Some(end) => first[..end]
            .split(|c: char| !c.is_ascii_digit())
            .rfind(|w| !w.is_empty())
            .unwrap()
            .parse()
            .unwrap(),
        None => 0,
    }
}

#[test]
fn smooth_keeps_a_cmu_takes_skeleton_and_its_summary_adds_up_to_vary_report() {
    let mocap = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let dir = work.path();
    let take = mocap.join("cmu-ballet/05_02.amc");
    let (var, map, smoothed) = (
        path(dir, "var.bvh"),
        path(dir, "var.json"),
        path(dir, "smooth.bvh"),
    );
    let report = ok(&[
        "vary",
        take.to_str().unwrap(),
        "-o",
        &var,
        "--map",
        &map,
        "--report",
    ]);
    let boundaries = number_after(&report, "boundaries:");
    let model = ballet_model(dir);
    let summary = ok(&[
        "smooth", &var, "--corpus", &model, "--map", &map, "-o", &smoothed,
    ]);
    // The counts: every boundary of the map is smoothed, merged or left (no jump).
    assert!(
        summary.starts_with(&format!("{boundaries} boundaries in the map")),
        "{summary}"
    );
    let windows = summary.lines().filter(|l| l.starts_with("frame ")).count();
    let (tweens, merged, left) = (
        count_before(&summary, "smoothed by one tween each"),
        count_before(&summary, "inside the window"),
        count_before(&summary, "with no jump"),
    );
    assert_eq!(tweens, windows, "{summary}");
    assert_eq!(tweens + merged + left, boundaries, "{summary}");
    let listed_merged: usize = summary
        .lines()
        .filter_map(|l| l.split("also smooths the boundaries at ").nth(1))
        .map(|list| list.split(", ").count())
        .sum();
    assert_eq!(listed_merged, merged, "{summary}");
    for line in summary.lines().filter(|l| l.starts_with("frame ")) {
        // No empty range, and every window had a jump to smooth.
        let range = line.split(") frames ").nth(1).unwrap();
        let words: Vec<&str> = range.split_whitespace().collect();
        let (first, last): (usize, usize) = (words[0].parse().unwrap(), words[2].parse().unwrap());
        assert!(first <= last, "{line}");
        let before: f64 = line
            .split("before")
            .nth(1)
            .unwrap()
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(before > 1.0, "{line}");
    }
    // The smoothed take keeps the input's 31-joint skeleton and its frames.
    assert!(summary.contains("kept the input's skeleton"), "{summary}");
    let (raw, out) = (
        read_bvh(Path::new(&var)).unwrap(),
        read_bvh(Path::new(&smoothed)).unwrap(),
    );
    assert!(out.skeleton.same_topology(&raw.skeleton));
    assert_eq!(out.frames(), raw.frames());
    // ... so the two draw together, with the input's joint names.
    let figure = path(dir, "angles.png");
    ok(&[
        "plot",
        "angles",
        &var,
        "--smoothed",
        &smoothed,
        "--joints",
        "rtibia,lfemur",
        "--map",
        &map,
        "-o",
        &figure,
    ]);
}

#[test]
fn plot_angles_reduces_to_the_main_joints_when_the_smoothed_clip_has_only_those() {
    let mocap = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let dir = work.path();
    let take = mocap.join("cmu-ballet-bvh/005_02.bvh");
    let main = path(dir, "main.bvh");
    ok(&[
        "convert",
        take.to_str().unwrap(),
        "--joints",
        "main",
        "-o",
        &main,
    ]);
    let figure = path(dir, "angles.png");
    let said = ok(&[
        "plot",
        "angles",
        take.to_str().unwrap(),
        "--smoothed",
        &main,
        "--joints",
        "CC_Base_R_Calf",
        "-o",
        &figure,
    ]);
    assert!(said.contains("drawn on the 22 main joints"), "{said}");
    assert!(Path::new(&figure).exists());
    // A joint the main joints lack is named with the joints there are.
    let error = refused(&[
        "plot",
        "angles",
        take.to_str().unwrap(),
        "--smoothed",
        &main,
        "--joints",
        "CC_Base_R_Index1",
        "-o",
        &figure,
    ]);
    assert!(error.contains("r_knee"), "{error}");
}

#[test]
fn demo_runs_from_any_folder_on_its_built_in_corpus() {
    let work = tempfile::tempdir().unwrap();
    let out = work.path().join("demo");
    // From a folder with no corpus/ in it, without --corpus.
    let output = Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args(["demo", "--out", out.to_str().unwrap()])
        .current_dir(work.path())
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    // The built-in piece is the committed one: its main joints as convert writes them.
    let piece = ballet_corpus().join("41_enchainement_croise.bvh");
    let converted = path(work.path(), "converted.bvh");
    ok(&[
        "convert",
        piece.to_str().unwrap(),
        "--joints",
        "main",
        "-o",
        &converted,
    ]);
    assert_eq!(
        std::fs::read(out.join("source.bvh")).unwrap(),
        std::fs::read(&converted).unwrap()
    );
    for name in ["variation.bvh", "smoothed.bvh", "map.json", "anim.gif"] {
        assert!(out.join(name).is_file(), "{name}");
    }
}

/// A small valid BVH, indented as exporters write it, for hierarchy faults.
const TWO_LEGS: &str = "HIERARCHY
ROOT Hips
{
  OFFSET 0 90 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LeftUpLeg
  {
    OFFSET 10 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 -40 0
    }
  }
  JOINT RightUpLeg
  {
    OFFSET -10 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 -40 0
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.033333
0 90 0 0 0 0 0 0 0 0 0 0
";

#[test]
fn errors_name_where_the_fault_is_and_what_was_looked_for() {
    let work = tempfile::tempdir().unwrap();
    let dir = work.path();
    let out = path(dir, "out.bvh");
    // A missing '}' (the left leg's, line 14): reported at the line it is missing
    // before (the right leg's JOINT, now line 14), not at MOTION.
    let lines: Vec<&str> = TWO_LEGS.lines().collect();
    assert_eq!(lines[13], "  }");
    let broken: Vec<&str> = lines
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != 13)
        .map(|(_, l)| *l)
        .collect();
    let bad = path(dir, "missing_brace.bvh");
    std::fs::write(&bad, broken.join("\n") + "\n").unwrap();
    let good = path(dir, "good.bvh");
    std::fs::write(&good, TWO_LEGS).unwrap();
    ok(&["info", &good]);
    let error = refused(&["info", &bad]);
    assert!(error.contains("missing_brace.bvh:14:"), "{error}");
    assert!(error.contains("'LeftUpLeg'"), "{error}");

    // --ic with spaces: the advice to join them by commas.
    let error = refused(&["vary", &good, "--ic", "9.99", "10", "10", "-o", &out]);
    assert!(error.contains("9.99,10,10"), "{error}");

    // A frame beyond the clip: the range says its end is included.
    let error = refused(&[
        "plot",
        "pose",
        &format!("{good}@5"),
        "-o",
        &path(dir, "p.png"),
    ]);
    assert!(error.contains("0 to 0 (both included)"), "{error}");
}

#[test]
fn amc_errors_name_the_asf_looked_for_and_an_amc_given_as_asf() {
    let mocap = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let dir = work.path();
    let take = mocap.join("cmu-ballet/05_02.amc");
    // An AMC alone in a folder: the message names the 05.asf it looked for.
    let alone = dir.join("05_02.amc");
    std::fs::copy(&take, &alone).unwrap();
    let error = refused(&["info", alone.to_str().unwrap()]);
    assert!(error.contains("05.asf"), "{error}");
    // --asf given the AMC itself: said so, not a parse error deep in the file.
    let error = refused(&[
        "info",
        alone.to_str().unwrap(),
        "--asf",
        take.to_str().unwrap(),
    ]);
    assert!(error.contains("not an AMC motion file"), "{error}");
    assert!(!error.contains(":33693:"), "{error}");
}

#[test]
fn smoothing_with_a_model_of_other_main_joints_does_not_suggest_reducing() {
    let mocap = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let dir = work.path();
    // The Bandai Namco takes have main joints the authored corpus's model lacks, or the
    // other way round; both are on the main joints already.
    let model = ballet_model(dir);
    let bandai = mocap.join("bandai-namco-1/data/dataset-1_bow_active_001.bvh");
    let main = path(dir, "bandai_main.bvh");
    ok(&[
        "convert",
        bandai.to_str().unwrap(),
        "--joints",
        "main",
        "-o",
        &main,
    ]);
    let clip = read_bvh(Path::new(&main)).unwrap();
    let joints = clip.skeleton.len();
    assert_ne!(
        joints, 22,
        "the take has other main joints than the ballet model"
    );
    // A variation of it, with its map: boundaries to smooth.
    let (var, map) = (path(dir, "var.bvh"), path(dir, "var.json"));
    ok(&[
        "vary", &main, "--unit", "chunk:20", "-o", &var, "--map", &map,
    ]);
    let output = choreo(&[
        "smooth",
        &var,
        "--corpus",
        &model,
        "--map",
        &map,
        "-o",
        &path(dir, "s.bvh"),
    ]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(
        output.status.code(),
        Some(2),
        "{stderr}{}",
        String::from_utf8_lossy(&output.stdout)
    );
    assert!(stderr.contains(&format!("{joints} joints")), "{stderr}");
    assert!(!stderr.contains("reduce both"), "{stderr}");
}

/// Each frame's delay (centiseconds) of a GIF, and its first frame's RGBA pixels.
fn gif_delays(path: &Path) -> Vec<u16> {
    let file = std::fs::File::open(path).unwrap();
    let mut decoder = gif::DecodeOptions::new().read_info(file).unwrap();
    let mut delays = Vec::new();
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        delays.push(frame.delay);
    }
    delays
}

#[test]
fn a_gif_of_a_30_fps_take_plays_at_the_takes_speed() {
    let mocap = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = mocap.join("bandai-namco-1/data/dataset-1_bow_active_001.bvh");
    let clip = read_bvh(&take).unwrap();
    assert!((clip.fps() - 30.0).abs() < 1e-2);
    let gif = path(work.path(), "take.gif");
    ok(&["plot", "anim", take.to_str().unwrap(), "-o", &gif]);
    let delays = gif_delays(Path::new(&gif));
    // 25 frames a second at most: every second frame, 1/15 s each; the delays add up
    // to the take's time to within one centisecond instead of drifting by 5 %.
    assert_eq!(delays.len(), clip.frames().div_ceil(2));
    let played: u32 = delays.iter().map(|&d| d as u32).sum();
    let expected = delays.len() as f64 * 2.0 * clip.frame_time * 100.0;
    assert!(
        (played as f64 - expected).abs() <= 1.0,
        "{played} cs against {expected:.1}"
    );
}

/// The share of pixels of `path` (a PNG) close to `colour`.
fn share_of_colour(path: &Path, colour: [u8; 3]) -> f64 {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut pixels).unwrap();
    let near = pixels[..info.buffer_size()]
        .chunks_exact(info.color_type.samples())
        .filter(|p| (0..3).all(|c| (p[c] as i32 - colour[c] as i32).abs() <= 24))
        .count();
    near as f64 / (info.width * info.height) as f64
}

#[test]
fn many_boundaries_are_ticks_in_a_grey_of_their_own_and_can_be_lines_or_none() {
    let mocap = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let dir = work.path();
    let take = mocap.join("cmu-ballet/05_02.amc");
    let (var, map) = (path(dir, "var.bvh"), path(dir, "var.json"));
    ok(&["vary", take.to_str().unwrap(), "-o", &var, "--map", &map]);
    let figure = |marks: Option<&str>| -> PathBuf {
        let out = dir.join(format!("angles_{}.png", marks.unwrap_or("default")));
        let mut args = vec![
            "plot",
            "angles",
            &var,
            "--joints",
            "rtibia",
            "--map",
            &map,
            "-o",
            out.to_str().unwrap(),
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
        if let Some(marks) = marks {
            args.extend(["--boundaries".to_string(), marks.to_string()]);
        }
        ok(&args);
        out
    };
    let grey = [96, 96, 96];
    let (default, lines, ticks, none) = (
        share_of_colour(&figure(None), grey),
        share_of_colour(&figure(Some("lines")), [164, 164, 164]),
        share_of_colour(&figure(Some("ticks")), grey),
        share_of_colour(&figure(Some("none")), grey),
    );
    // A map of 100+ boundaries: ticks by default, not a barcode of lines.
    assert_eq!(default, ticks);
    assert!(ticks > none, "ticks {ticks} none {none}");
    let lines_none = share_of_colour(&figure(Some("none")), [164, 164, 164]);
    assert!(lines > 5.0 * lines_none, "lines {lines} none {lines_none}");
}

#[test]
fn a_png_records_the_dpi_asked_for() {
    let mocap = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = mocap.join("cmu-ballet-bvh/005_02.bvh");
    let png_path = path(work.path(), "pose.png");
    let pose = format!("{}@100", take.display());
    ok(&["plot", "pose", &pose, "--dpi", "300", "-o", &png_path]);
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&png_path).unwrap(),
    ));
    let reader = decoder.read_info().unwrap();
    let dims = reader.info().pixel_dims.expect("a pHYs chunk");
    assert_eq!(dims.unit, png::Unit::Meter);
    assert_eq!(dims.xppu, 11811); // 300 dots per inch
                                  // Where there are no pixels to count, --dpi is refused, not ignored.
    let error = refused(&[
        "plot",
        "pose",
        &pose,
        "--dpi",
        "300",
        "-o",
        &path(work.path(), "pose.svg"),
    ]);
    assert!(error.contains("--dpi"), "{error}");
}

#[test]
fn a_plain_clips_filmstrip_says_times_not_in_betweening() {
    let mocap = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = mocap.join("cmu-ballet-bvh/005_02.bvh");
    let strip = path(work.path(), "strip.svg");
    ok(&[
        "plot",
        "filmstrip",
        take.to_str().unwrap(),
        "--from",
        "180",
        "--to",
        "240",
        "--frames",
        "4",
        "-o",
        &strip,
    ]);
    let svg = std::fs::read_to_string(&strip).unwrap();
    assert!(
        !svg.contains("in-betweening"),
        "a plain clip is not a tween"
    );
    let fps = read_bvh(&take).unwrap().fps();
    let seconds = format!("{:.2} s later", 60.0 / fps);
    assert!(svg.contains(&seconds), "no '{seconds}' in the figure");
    assert!(svg.contains(&format!("start: frame 180 · {:.2} s", 180.0 / fps)));
}

/// The texts of an SVG figure with their anchors: (x, y, text); rotated texts (axis
/// descriptions, placed by a transform) at (0, 0).
fn svg_texts(svg: &str) -> Vec<(i32, i32, String)> {
    let number = |tag: &str, name: &str| -> i32 {
        let Some(start) = tag.find(&format!(" {name}=\"")).map(|s| s + name.len() + 3) else {
            return 0;
        };
        let end = start + tag[start..].find('"').unwrap();
        tag[start..end]
            .parse::<f64>()
            .map_or(0, |v| v.round() as i32)
    };
    svg.split("<text")
        .skip(1)
        .filter_map(|rest| {
            let (tag, body) = rest.split_once('>')?;
            let text = body.split("</text>").next()?.trim().to_string();
            Some((number(tag, "x"), number(tag, "y"), text))
        })
        .collect()
}

fn png_size(path: &str) -> (u32, u32) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let reader = decoder.read_info().unwrap();
    (reader.info().width, reader.info().height)
}

#[test]
fn knee_flexion_of_a_cmu_take_is_one_trace_within_0_to_180_that_never_wraps() {
    use choreo_motion::anatomy::Hinge;
    use choreo_motion::load::{load_clip, LoadOptions};
    let mocap = choreo_motion::require_mocap!();
    let take = mocap.join("cmu-ballet/05_02.amc");
    let clip = load_clip(&take, &LoadOptions::default()).unwrap();
    for (joint, role) in [
        ("ltibia", "l_knee"),
        ("rtibia", "r_knee"),
        ("lradius", "l_elbow"),
        ("rradius", "r_elbow"),
    ] {
        let index = clip.skeleton.index_of(joint).unwrap();
        let hinge = Hinge::of(&clip.skeleton, index).unwrap_or_else(|| panic!("{joint}"));
        assert_eq!(hinge.role, role);
        let flexion = hinge.flexion_degrees(&clip);
        assert_eq!(flexion.len(), clip.frames());
        assert!(
            flexion.iter().all(|f| (0.0..180.0).contains(f)),
            "{joint} outside [0, 180)"
        );
        // At 120 fps a knee bends a few degrees a frame: no +-180 or 360 swings.
        let largest_step = flexion
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        assert!(largest_step < 20.0, "{joint}: a step of {largest_step:.1}°");
        let (lo, hi) = flexion
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), f| {
                (lo.min(*f), hi.max(*f))
            });
        assert!(hi - lo > 20.0, "{joint} barely bends: {lo:.1} to {hi:.1}");
    }
    assert!(Hinge::of(&clip.skeleton, clip.skeleton.index_of("lfemur").unwrap()).is_none());

    // The figure: the knee as one flexion trace, the hip as Euler angles; or every
    // joint as Euler angles when asked.
    let work = tempfile::tempdir().unwrap();
    let figure = |angles: &str| {
        let out = path(work.path(), &format!("angles_{angles}.svg"));
        ok(&[
            "plot",
            "angles",
            take.to_str().unwrap(),
            "--joints",
            "rtibia,lfemur",
            "--angles",
            angles,
            "-o",
            &out,
        ]);
        let texts = svg_texts(&std::fs::read_to_string(&out).unwrap());
        let count = |label: &str| texts.iter().filter(|t| t.2.contains(label)).count();
        (
            count("rtibia (r_knee) flexion, 0 = straight"),
            count("flexion"),
            count("rotation"),
        )
    };
    // One flexion trace (its legend entry and the panel's heading naming it, with the
    // knee's main-joint role), three Euler angles.
    assert_eq!(figure("flexion"), (1, 2, 3));
    assert_eq!(figure("euler"), (0, 0, 6));
}

#[test]
fn every_png_figure_takes_a_width_beside_its_dpi() {
    let mocap = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = mocap.join("cmu-ballet-bvh/005_02.bvh");
    let take = take.to_str().unwrap();
    let pose = format!("{take}@100");
    let still = |args: &[&str], name: &str, width: Option<&str>| -> (u32, u32) {
        let out = path(work.path(), name);
        let mut all: Vec<&str> = args.to_vec();
        all.extend(["-o", &out, "--dpi", "300"]);
        if let Some(width) = width {
            all.extend(["--width", width]);
        }
        ok(&all);
        png_size(&out)
    };
    let figures: [(&[&str], &str); 3] = [
        (&["plot", "pose", &pose], "pose"),
        (
            &["plot", "filmstrip", take, "--from", "180", "--to", "240"],
            "strip",
        ),
        (
            &["plot", "angles", take, "--joints", "CC_Base_R_Calf"],
            "angles",
        ),
    ];
    for (args, name) in figures {
        let own = still(args, &format!("{name}.png"), None);
        for width in [600u32, 2400] {
            let text = width.to_string();
            let sized = still(args, &format!("{name}_{width}.png"), Some(&text));
            let height = (own.1 as f64 * width as f64 / own.0 as f64).round() as u32;
            assert_eq!(
                sized,
                (width, height),
                "{name} at --width {width} (own {own:?})"
            );
        }
    }
    let error = refused(&[
        "plot",
        "pose",
        &pose,
        "--width",
        "600",
        "-o",
        &path(work.path(), "p.svg"),
    ]);
    assert!(
        error.contains("--width 600") && error.contains(".png"),
        "{error}"
    );
    let error = refused(&[
        "plot",
        "anim",
        take,
        "--width",
        "600",
        "-o",
        &path(work.path(), "a.gif"),
    ]);
    // A GIF is drawn at its own size: anim has no --width to give.
    assert!(error.contains("unexpected argument '--width'"), "{error}");
}

#[test]
fn a_boundary_filmstrip_of_six_each_side_fills_its_lines_and_has_a_scale_bar() {
    let mocap = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let take = mocap.join("cmu-ballet/05_02.amc");
    let out = path(work.path(), "strip.svg");
    ok(&[
        "plot",
        "filmstrip",
        take.to_str().unwrap(),
        "--boundary",
        "300",
        "--around",
        "6",
        "-o",
        &out,
    ]);
    let texts = svg_texts(&std::fs::read_to_string(&out).unwrap());
    // The captions 294 to 305: two lines of six, not ten and an orphaned two.
    let mut lines: Vec<(i32, usize)> = Vec::new();
    for (_, y, text) in &texts {
        if text
            .parse::<usize>()
            .is_ok_and(|f| (294..=305).contains(&f))
        {
            match lines.iter_mut().find(|(line, _)| line == y) {
                Some((_, count)) => *count += 1,
                None => lines.push((*y, 1)),
            }
        }
    }
    let counts: Vec<usize> = lines.iter().map(|(_, count)| *count).collect();
    assert_eq!(counts, vec![6, 6], "{lines:?}");
    // The scale bar speaks the ASF's unit (1/0.45 inch) in centimetres.
    assert!(texts.iter().any(|t| t.2 == "50 cm"), "no 50 cm scale bar");
    // The boundary falls where the first line ends: it is marked at both ends.
    assert_eq!(texts.iter().filter(|t| t.2 == "boundary").count(), 2);
}

#[test]
fn a_pose_figures_scale_bar_is_in_the_skeletons_own_units() {
    let mocap = choreo_motion::require_mocap!();
    let work = tempfile::tempdir().unwrap();
    let bar = |input: &str, extra: &[&str]| -> (String, String) {
        let out = path(work.path(), "pose.svg");
        let mut args = vec!["plot", "pose", input, "-o", &out];
        args.extend(extra);
        let said = ok(&args);
        let texts = svg_texts(&std::fs::read_to_string(&out).unwrap());
        let label = texts
            .iter()
            .map(|t| t.2.clone())
            .find(|t| {
                t.ends_with(" cm")
                    || t.ends_with(" m")
                    || t.ends_with("units")
                    || t.ends_with("hands")
            })
            .unwrap_or_default();
        (label, said)
    };
    // CMU ASF: its length unit is known (inches / 0.45).
    let amc = format!("{}@100", mocap.join("cmu-ballet/05_02.amc").display());
    assert_eq!(bar(&amc, &[]).0, "50 cm");
    // BVH: centimetres, read from the figure's height (and said).
    // (The Bandai Namco figure, 141 cm tall, is drawn without the root joint its file
    // keeps on the floor at the origin: a bar about a quarter of its size.)
    for (bvh, expected) in [
        ("cmu-ballet-bvh/005_02.bvh", "50 cm"),
        ("bandai-namco-1/data/dataset-1_bow_active_001.bvh", "20 cm"),
    ] {
        let input = format!("{}@10", mocap.join(bvh).display());
        let (label, said) = bar(&input, &[]);
        assert_eq!(label, expected, "{bvh}");
        assert!(said.contains("scale bar in centimetres"), "{said}");
    }
    // The CMU take in millimetres (as Kinect and video exporters write): the same bar,
    // and the terminal says millimetres.
    let mut clip = choreo_motion::bvh::read_bvh(&mocap.join("cmu-ballet-bvh/005_02.bvh")).unwrap();
    let mut joints = clip.skeleton.joints().to_vec();
    for joint in &mut joints {
        joint.offset *= 10.0;
        joint.end_site = joint.end_site.map(|site| site * 10.0);
    }
    clip.skeleton = choreo_motion::Skeleton::new(joints).unwrap();
    for pose in &mut clip.poses {
        pose.root_position *= 10.0;
        for translation in &mut pose.translations {
            *translation *= 10.0;
        }
    }
    let millimetres = work.path().join("take_mm.bvh");
    std::fs::write(&millimetres, choreo_motion::bvh::write_bvh(&clip)).unwrap();
    let (label, said) = bar(&format!("{}@10", millimetres.display()), &[]);
    assert_eq!(label, "50 cm");
    assert!(said.contains("scale bar in millimetres"), "{said}");
    // --units still names a unit of its own.
    let (label, _) = bar(&amc, &["--units", "hands"]);
    assert!(label.ends_with(" hands"), "{label}");
}
