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
            vec!["pose".into(), format!("{clip}@0"), "-o".into(), png.into()],
            "outside the clip's frames 1..216",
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
            "--view diagonal",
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
fn plot_help_lists_the_figures() {
    let result = choreo(&["plot", "--help"]);
    let help = String::from_utf8_lossy(&result.stdout);
    for figure in ["pose", "filmstrip", "angles", "anim"] {
        assert!(help.contains(figure), "{help}");
    }
}
