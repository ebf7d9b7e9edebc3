//! The 14 CMU ballet takes (ASF/AMC) load, convert faithfully, and survive BVH.

use choreo_motion::asf::{max_conversion_error, read_amc, read_asf, DEFAULT_AMC_FPS};
use choreo_motion::bvh::{parse_bvh, write_bvh};
use std::path::PathBuf;

fn amc_files(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir.join("cmu-ballet"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "amc"))
        .collect();
    files.sort();
    files
}

#[test]
fn cmu_skeleton_units_and_structure() {
    let dir = choreo_motion::require_mocap!();
    let asf = read_asf(&dir.join("cmu-ballet/05.asf")).unwrap();
    assert_eq!(asf.bones.len(), 30);
    assert_eq!(asf.units.length, 0.45);
    assert!((asf.meters_per_unit() - 0.056444).abs() < 1e-6);
    let dofs: usize = asf.bones.iter().map(|b| b.dofs.len()).sum::<usize>() + asf.root.order.len();
    assert_eq!(dofs, 62, "root + 30 bones, 62 DOF");
    let femur = &asf.bones[asf.bone_index("lfemur").unwrap()];
    assert_eq!(femur.limits.len(), 3);
    assert!((femur.limits[0].0 - (-160f64).to_radians()).abs() < 1e-12);
    assert!((femur.axis.z - 20f64.to_radians()).abs() < 1e-12);
    let (skeleton, _) = asf.skeleton();
    assert_eq!(skeleton.len(), 31);
    // Every joint with dofs gets rotation channels; the root six.
    assert_eq!(skeleton.joints()[0].channels.len(), 6);
    for bone in &asf.bones {
        let joint = &skeleton.joints()[skeleton.index_of(&bone.name).unwrap()];
        assert_eq!(
            joint.channels.len(),
            if bone.dofs.is_empty() { 0 } else { 3 },
            "{}",
            bone.name
        );
    }
}

#[test]
fn all_cmu_takes_load_keep_bone_lengths_and_round_trip_through_bvh() {
    let dir = choreo_motion::require_mocap!();
    let asf = read_asf(&dir.join("cmu-ballet/05.asf")).unwrap();
    let files = amc_files(&dir);
    assert_eq!(files.len(), 14);
    let (mut worst_conversion, mut worst_length, mut worst_round_trip) = (0.0f64, 0.0f64, 0.0f64);
    for path in &files {
        let amc = read_amc(path, &asf).unwrap_or_else(|e| panic!("{e}"));
        let text = std::fs::read_to_string(path).unwrap();
        let frame_lines = text
            .lines()
            .filter(|l| !l.trim().is_empty() && l.trim().chars().all(|c| c.is_ascii_digit()))
            .count();
        assert_eq!(amc.frames.len(), frame_lines, "{}", path.display());
        let clip = asf.clip(&amc, DEFAULT_AMC_FPS, "take").unwrap();
        assert_eq!(clip.frames(), frame_lines);
        assert_eq!(clip.fps(), 120.0);
        let height = clip.body_size();

        // The clip's joints are where the Acclaim bone-frame formulation puts the bones.
        worst_conversion = worst_conversion.max(max_conversion_error(&asf, &amc, &clip) / height);

        // Bone lengths in global space stay constant over time.
        let positions = clip.global_positions();
        for (joint_index, joint) in clip.skeleton.joints().iter().enumerate().skip(1) {
            let parent = joint.parent.unwrap();
            let rest = joint.offset.length();
            for frame in &positions {
                let length = (frame[joint_index] - frame[parent]).length();
                worst_length = worst_length.max((length - rest).abs() / height);
            }
        }
        for frame in &amc.frames {
            let (_, ends) = asf.bone_ends(frame);
            for (index, bone) in asf.bones.iter().enumerate() {
                let start = match bone.parent {
                    Some(p) => ends[p],
                    None => asf.bone_ends(frame).0,
                };
                worst_length = worst_length
                    .max(((ends[index] - start).length() - bone.vector().length()).abs() / height);
            }
        }

        // AMC -> BVH -> read: the same global positions.
        let back = parse_bvh(&write_bvh(&clip), path).unwrap();
        assert_eq!(back.frames(), clip.frames());
        assert_eq!(back.frame_time, clip.frame_time);
        for (a, b) in positions.iter().zip(back.global_positions()) {
            for (x, y) in a.iter().zip(&b) {
                worst_round_trip = worst_round_trip.max((*x - *y).length() / height);
            }
        }
    }
    eprintln!("AMC conversion {worst_conversion:.3e}, bone length drift {worst_length:.3e}, BVH round trip {worst_round_trip:.3e} (fractions of height)");
    assert!(worst_conversion < 1e-9, "{worst_conversion}");
    assert!(worst_length < 1e-9, "{worst_length}");
    assert!(worst_round_trip < 1e-4, "{worst_round_trip}");
}

/// The shared cmu-ballet-bvh takes 02-04 are the same recordings, retargeted by a
/// third party to another skeleton (other proportions) at 60 fps. The limbs' vertical
/// directions (heading- and proportion-free) agree closely, not exactly, and much
/// better than with left and right swapped: the conversion's conventions are right.
#[test]
fn cmu_takes_agree_with_the_third_party_bvh_export() {
    let dir = choreo_motion::require_mocap!();
    let asf = read_asf(&dir.join("cmu-ballet/05.asf")).unwrap();
    // (our bone start, our bone end, their start, their end), left side; right by swapping.
    let limbs = [
        ("femur", "tibia", "Thigh", "Calf"),
        ("tibia", "foot", "Calf", "Foot"),
        ("humerus", "radius", "Upperarm", "Forearm"),
        ("radius", "wrist", "Forearm", "Hand"),
    ];
    for take in ["02", "03", "04"] {
        let amc = read_amc(&dir.join(format!("cmu-ballet/05_{take}.amc")), &asf).unwrap();
        let ours = asf.clip(&amc, DEFAULT_AMC_FPS, take).unwrap();
        let theirs =
            choreo_motion::bvh::read_bvh(&dir.join(format!("cmu-ballet-bvh/005_{take}.bvh")))
                .unwrap();
        let (p_ours, p_theirs) = (ours.global_positions(), theirs.global_positions());
        let vertical =
            |clip: &choreo_motion::Clip, frame: &[glam::DVec3], a: &str, b: &str| -> f64 {
                let (a, b) = (
                    clip.skeleton.index_of(a).unwrap(),
                    clip.skeleton.index_of(b).unwrap(),
                );
                (frame[b] - frame[a]).normalize().y
            };
        let (mut same, mut swapped, mut count) = (0.0, 0.0, 0usize);
        for (k, theirs_frame) in p_theirs.iter().enumerate() {
            let Some(ours_frame) = p_ours.get(2 * k) else {
                break;
            };
            for (our_start, our_end, their_start, their_end) in limbs {
                for (side, other) in [("l", "r"), ("r", "l")] {
                    let up = side.to_uppercase();
                    let theirs_y = vertical(
                        &theirs,
                        theirs_frame,
                        &format!("CC_Base_{up}_{their_start}"),
                        &format!("CC_Base_{up}_{their_end}"),
                    );
                    let ours_y = vertical(
                        &ours,
                        ours_frame,
                        &format!("{side}{our_start}"),
                        &format!("{side}{our_end}"),
                    );
                    let mirrored_y = vertical(
                        &ours,
                        ours_frame,
                        &format!("{other}{our_start}"),
                        &format!("{other}{our_end}"),
                    );
                    same += (ours_y - theirs_y).abs();
                    swapped += (mirrored_y - theirs_y).abs();
                    count += 1;
                }
            }
        }
        let (same, swapped) = (same / count as f64, swapped / count as f64);
        eprintln!("take {take}: mean |difference| of limb vertical direction {same:.4} (left/right swapped: {swapped:.4})");
        assert!(
            same < 0.05 && same < 0.2 * swapped,
            "take {take}: {same} vs swapped {swapped}"
        );
    }
}
