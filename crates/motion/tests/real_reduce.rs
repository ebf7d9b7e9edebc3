//! Reduction and resampling on the shared real motion capture: the kept joints'
//! global positions equal the source joints' on every frame, within 1e-4 of height.

use choreo_motion::asf::{read_amc, read_asf, DEFAULT_AMC_FPS};
use choreo_motion::bvh::{parse_bvh, read_bvh, write_bvh};
use choreo_motion::main_joint_map;
use choreo_motion::reduce::{reduce_to_joints, reduce_to_main_joints};
use choreo_motion::resample::resample;
use choreo_motion::{global_positions, Clip, MAIN_JOINTS};
use std::path::{Path, PathBuf};

fn files(dir: &Path, extension: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == extension))
        .collect();
    files.sort();
    files
}

/// The largest distance over frames between each reduced joint and the source
/// joint it stands for, as a fraction of the source's body size.
fn max_error(source: &Clip, reduced: &Clip, source_joints: &[usize]) -> f64 {
    let size = source.body_size();
    let mut worst = 0.0f64;
    for (a, b) in source.poses.iter().zip(&reduced.poses) {
        let pa = global_positions(&source.skeleton, a);
        let pb = global_positions(&reduced.skeleton, b);
        for (order, &joint) in source_joints.iter().enumerate() {
            worst = worst.max((pa[joint] - pb[order]).length() / size);
        }
    }
    worst
}

/// Reduces to the main joints, checks positions, and returns (error, reduced clip,
/// role -> source joint name).
fn check_main(clip: &Clip) -> (f64, Clip, Vec<(String, String)>) {
    let map = main_joint_map(&clip.skeleton).unwrap();
    let reduced = reduce_to_main_joints(clip).unwrap();
    assert_eq!(reduced.frames(), clip.frames());
    assert_eq!(reduced.frame_time, clip.frame_time);
    let source_joints: Vec<usize> = reduced
        .skeleton
        .joints()
        .iter()
        .map(|j| map.iter().find(|(role, _)| *role == j.name).unwrap().1)
        .collect();
    let error = max_error(clip, &reduced, &source_joints);
    assert!(error < 1e-4, "{}: error {error} of height", clip.name);
    let names = map
        .iter()
        .map(|&(role, j)| (role.to_string(), clip.skeleton.joints()[j].name.clone()))
        .collect();
    (error, reduced, names)
}

fn carrying(clip: &Clip) -> Vec<String> {
    clip.skeleton
        .joints()
        .iter()
        .skip(1)
        .filter(|j| j.has_position_channels())
        .map(|j| j.name.clone())
        .collect()
}

#[test]
fn cmu_100_joint_export_reduces_exactly() {
    let dir = choreo_motion::require_mocap!();
    let bvhs = files(&dir.join("cmu-ballet-bvh"), "bvh");
    assert_eq!(bvhs.len(), 3);
    for path in bvhs {
        let clip = read_bvh(&path).unwrap();
        assert_eq!(clip.skeleton.len(), 100);
        let (error, reduced, names) = check_main(&clip);
        eprintln!("{}: max error {error:.2e} of height", path.display());
        let name_of = |role: &str| names.iter().find(|(r, _)| r == role).unwrap().1.clone();
        assert_eq!(reduced.skeleton.len(), 22, "every role found");
        assert_eq!(name_of("pelvis"), "CC_Base_Hip");
        assert_eq!(name_of("spine"), "CC_Base_Waist");
        assert_eq!(name_of("chest"), "CC_Base_Spine02");
        assert_eq!(name_of("neck"), "CC_Base_NeckTwist01");
        assert_eq!(name_of("l_hip"), "CC_Base_L_Thigh");
        assert_eq!(name_of("r_knee"), "CC_Base_R_Calf");
        assert_eq!(name_of("l_toe"), "CC_Base_L_ToeBase");
        assert_eq!(name_of("r_shoulder"), "CC_Base_R_Upperarm");
        assert_eq!(name_of("l_wrist"), "CC_Base_L_Hand");
        // The constant pelvis tilt folds into constant hip offsets; only the head
        // carries a translation (the dropped CC_Base_NeckTwist02 turns).
        assert_eq!(carrying(&reduced), ["head"], "{}", path.display());
        // Hands and head keep their length as end sites.
        for role in ["l_wrist", "r_wrist", "head", "l_toe"] {
            let joint = &reduced.skeleton.joints()[reduced.skeleton.index_of(role).unwrap()];
            assert!(joint.end_site.is_some_and(|e| e.length() > 1.0), "{role}");
        }
        // Written and read back, the reduced clip still has the source's positions.
        let text = write_bvh(&reduced);
        let back = parse_bvh(&text, Path::new("reduced.bvh")).unwrap();
        let all: Vec<usize> = (0..reduced.skeleton.len()).collect();
        let round_trip = max_error(&reduced, &back, &all);
        assert!(round_trip < 1e-4, "round trip {round_trip}");
    }
}

#[test]
fn cmu_100_joint_export_user_list() {
    let dir = choreo_motion::require_mocap!();
    let clip = read_bvh(&dir.join("cmu-ballet-bvh/005_03.bvh")).unwrap();
    let names = [
        "CC_Base_L_Foot",
        "CC_Base_R_Foot",
        "CC_Base_Head",
        "CC_Base_L_Hand",
        "CC_Base_R_Forearm",
    ];
    let reduced = reduce_to_joints(&clip, &names).unwrap();
    assert_eq!(reduced.skeleton.len(), 6, "the root and five");
    let source: Vec<usize> = reduced
        .skeleton
        .joints()
        .iter()
        .map(|j| clip.skeleton.index_of(&j.name).unwrap())
        .collect();
    let error = max_error(&clip, &reduced, &source);
    eprintln!("005_03 user list: max error {error:.2e} of height");
    assert!(error < 1e-4);
    let error = reduce_to_joints(&clip, &["CC_Base_Tail"])
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("'CC_Base_Tail'") && error.contains("CC_Base_Pelvis"),
        "{error}"
    );
}

#[test]
fn bandai_namco_reduces_exactly() {
    let dir = choreo_motion::require_mocap!();
    let bvhs = files(&dir.join("bandai-namco-1/data"), "bvh");
    assert!(bvhs.len() >= 174);
    let mut worst = 0.0f64;
    for path in &bvhs {
        let clip = read_bvh(path).unwrap();
        let (error, reduced, names) = check_main(&clip);
        worst = worst.max(error);
        assert_eq!(reduced.skeleton.len(), 21, "no spine1: {}", path.display());
        assert!(names.contains(&("pelvis".into(), "Hips".into())));
        assert!(names.contains(&("l_clavicle".into(), "Shoulder_L".into())));
        assert!(names.contains(&("l_shoulder".into(), "UpperArm_L".into())));
        // The position channels only repeat the offsets: none is needed.
        assert!(carrying(&reduced).is_empty(), "{}", path.display());
    }
    eprintln!(
        "Bandai Namco ({} files): max error {worst:.2e} of height",
        bvhs.len()
    );
}

#[test]
fn cmu_amc_takes_reduce_exactly() {
    let dir = choreo_motion::require_mocap!();
    let asf = read_asf(&dir.join("cmu-ballet/05.asf")).unwrap();
    let amcs = files(&dir.join("cmu-ballet"), "amc");
    assert_eq!(amcs.len(), 14);
    let mut worst = 0.0f64;
    for path in &amcs {
        let amc = read_amc(path, &asf).unwrap();
        let clip = asf.clip(&amc, DEFAULT_AMC_FPS, "take").unwrap();
        let (error, reduced, names) = check_main(&clip);
        worst = worst.max(error);
        assert_eq!(reduced.skeleton.len(), MAIN_JOINTS.len());
        let name_of = |role: &str| names.iter().find(|(r, _)| r == role).unwrap().1.clone();
        assert_eq!(name_of("pelvis"), "root");
        assert_eq!(name_of("l_hip"), "lfemur");
        assert_eq!(name_of("chest"), "thorax");
        assert_eq!(name_of("neck"), "lowerneck");
        assert_eq!(name_of("r_wrist"), "rwrist");
        // upperneck, the one trunk joint too many, turns: the head carries it.
        assert_eq!(carrying(&reduced), ["head"]);
    }
    eprintln!(
        "CMU AMC ({} takes): max error {worst:.2e} of height",
        amcs.len()
    );
}

#[test]
fn resampling_real_takes_keeps_duration_and_stays_between_frames() {
    let dir = choreo_motion::require_mocap!();
    let clip = read_bvh(&dir.join("cmu-ballet-bvh/005_03.bvh")).unwrap();
    let reduced = reduce_to_main_joints(&clip).unwrap();
    for fps in [30.0, 24.0, 120.0] {
        let out = resample(&reduced, fps).unwrap();
        assert_eq!(out.frame_time, 1.0 / fps);
        assert!((out.duration_s() - reduced.duration_s()).abs() <= 0.5 / fps + 1e-12);
        // Each resampled frame's joints lie near the source frames around its time:
        // no farther from the earlier one than the two source frames are apart.
        let source = reduced.global_positions();
        for (i, pose) in out.poses.iter().enumerate() {
            let at = i as f64 * out.frame_time / reduced.frame_time;
            let below = (at.floor() as usize).min(source.len() - 1);
            let above = (below + 1).min(source.len() - 1);
            let positions = global_positions(&out.skeleton, pose);
            for (joint, p) in positions.iter().enumerate() {
                let span = (source[above][joint] - source[below][joint]).length();
                let off = (*p - source[below][joint]).length();
                assert!(
                    off <= span + 1e-6 * reduced.body_size(),
                    "{fps} fps frame {i}"
                );
            }
        }
    }
}
