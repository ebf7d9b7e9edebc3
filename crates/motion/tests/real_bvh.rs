//! Every BVH in the shared motion capture reads, and survives write-then-read.

use choreo_motion::bvh::{parse_bvh, read_bvh, write_bvh};
use choreo_motion::Clip;
use std::path::{Path, PathBuf};

fn bvh_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for folder in ["bandai-namco-1/data", "cmu-ballet-bvh"] {
        for entry in std::fs::read_dir(dir.join(folder)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "bvh") {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

/// The largest distance between the two clips' global joint positions, over all frames.
fn max_position_difference(a: &Clip, b: &Clip) -> f64 {
    assert_eq!(a.frames(), b.frames());
    a.global_positions()
        .iter()
        .zip(b.global_positions())
        .flat_map(|(pa, pb)| {
            pa.iter()
                .zip(pb)
                .map(|(x, y)| (*x - y).length())
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

#[test]
fn every_shared_bvh_reads_with_its_declared_frames_and_round_trips() {
    let dir = choreo_motion::require_mocap!();
    let files = bvh_files(&dir);
    assert_eq!(files.len(), 177, "174 Bandai Namco + 3 CMU BVH files");
    let mut worst = (0.0f64, String::new());
    for path in &files {
        let clip = read_bvh(path).unwrap_or_else(|e| panic!("{e}"));
        let text = std::fs::read_to_string(path).unwrap();
        let declared: usize = text
            .lines()
            .find_map(|l| l.trim().strip_prefix("Frames:"))
            .unwrap()
            .trim()
            .parse()
            .unwrap();
        assert_eq!(clip.frames(), declared, "{}", path.display());
        let written = write_bvh(&clip);
        let back = parse_bvh(&written, path)
            .unwrap_or_else(|e| panic!("rereading {}: {e}", path.display()));
        assert_eq!(back.skeleton, clip.skeleton, "{}", path.display());
        assert_eq!(back.frame_time, clip.frame_time);
        let relative = max_position_difference(&clip, &back) / clip.body_size();
        assert!(relative < 1e-4, "{}: {relative}", path.display());
        if relative > worst.0 {
            worst = (relative, path.display().to_string());
        }
    }
    eprintln!(
        "worst BVH round trip: {:.3e} of body size, {}",
        worst.0, worst.1
    );
}

#[test]
fn shared_bvh_skeletons_and_rates() {
    let dir = choreo_motion::require_mocap!();
    let bandai = read_bvh(&dir.join("bandai-namco-1/data/dataset-1_bow_active_001.bvh")).unwrap();
    assert_eq!(bandai.skeleton.len(), 22);
    assert_eq!(bandai.frame_time, 0.0333333);
    assert!(write_bvh(&bandai).contains("Frame Time: 0.0333333\n"));
    // Every joint has 6 channels, so the non-root translations are kept.
    assert!(bandai.skeleton.has_joint_translations());
    let height = bandai.body_size();
    assert!((140.0..200.0).contains(&height), "height {height} cm");

    let cmu = read_bvh(&dir.join("cmu-ballet-bvh/005_02.bvh")).unwrap();
    assert_eq!(cmu.skeleton.len(), 100);
    assert_eq!(cmu.frames(), 562);
    assert_eq!(cmu.frame_time, 0.016667);
    assert_eq!(cmu.skeleton.joints()[1].name, "CC_Base_Pelvis");
}
