//! Reduction tests on skeletons built in code, one per naming family. The real
//! files are tested in `tests/reduce_real.rs`.

use super::*;
use crate::clip::global_positions;
use crate::main_joints::{main_joint_map, normalise_name, role_name, Side, MAIN_JOINTS};
use crate::quat;

const ZXY: [Channel; 3] = [Channel::Zrotation, Channel::Xrotation, Channel::Yrotation];

/// A joint list from (name, parent name, offset); every joint rotates (Z X Y), the
/// root also translates. A name ending in `!` has no rotation channels.
fn skeleton(spec: &[(&str, Option<&str>, [f64; 3])]) -> Skeleton {
    let mut joints: Vec<Joint> = Vec::new();
    for &(name, parent, offset) in spec {
        let (name, rotates) = match name.strip_suffix('!') {
            Some(stripped) => (stripped, false),
            None => (name, true),
        };
        let parent = parent.map(|p| joints.iter().position(|j| j.name == p).unwrap());
        let mut channels = if rotates { ZXY.to_vec() } else { Vec::new() };
        if parent.is_none() {
            channels = with_position_channels(channels);
        }
        joints.push(Joint {
            name: name.into(),
            parent,
            offset: DVec3::from_array(offset),
            channels,
            end_site: None,
        });
    }
    // Leaves get a short end site, as files give them.
    let children = Skeleton::new(joints.clone()).unwrap().children();
    for (joint, kids) in joints.iter_mut().zip(children) {
        if kids.is_empty() {
            joint.end_site = Some(DVec3::new(0.0, 3.0, 0.0));
        }
    }
    Skeleton::new(joints).unwrap()
}

/// A small deterministic generator (no dependency): xorshift64*.
struct Random(u64);
impl Random {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn signed(&mut self, scale: f64) -> f64 {
        (self.next() * 2.0 - 1.0) * scale
    }
}

/// `frames` random poses: every rotating joint turns by up to ~70 degrees per axis,
/// smoothly over time; joints named in `constant` hold one fixed rotation.
fn random_clip(skeleton: Skeleton, frames: usize, constant: &[&str], seed: u64) -> Clip {
    let mut random = Random(seed);
    let phases: Vec<[f64; 6]> = (0..skeleton.len())
        .map(|_| std::array::from_fn(|_| random.signed(3.0)))
        .collect();
    let poses = (0..frames)
        .map(|f| {
            let t = f as f64 * 0.1;
            let rotations = skeleton
                .joints()
                .iter()
                .zip(&phases)
                .map(|(joint, p)| {
                    if !joint.channels.iter().any(|c| c.is_rotation()) {
                        return DQuat::IDENTITY;
                    }
                    let t = if constant.contains(&joint.name.as_str()) {
                        0.0
                    } else {
                        t
                    };
                    let angles = [
                        1.2 * (p[0] + t * p[3]).sin(),
                        1.2 * (p[1] + t * p[4]).sin(),
                        1.2 * (p[2] + t * p[5]).sin(),
                    ];
                    quat::quat_from_euler(&quat::ZXY, &angles)
                })
                .collect();
            Pose {
                root_position: DVec3::new(t.sin() * 50.0, 90.0 + t.cos(), t * 3.0),
                rotations,
                translations: Vec::new(),
            }
        })
        .collect();
    Clip {
        name: "test".into(),
        skeleton,
        frame_time: 1.0 / 30.0,
        poses,
    }
}

/// The largest distance, over frames and kept joints, between a reduced joint and
/// the source joint it stands for, as a fraction of the body's size.
fn max_position_error(source: &Clip, reduced: &Clip, source_names: &[&str]) -> f64 {
    let size = source.body_size();
    let mut worst = 0.0f64;
    for (a, b) in source.poses.iter().zip(&reduced.poses) {
        let pa = global_positions(&source.skeleton, a);
        let pb = global_positions(&reduced.skeleton, b);
        for (order, name) in source_names.iter().enumerate() {
            let j = source.skeleton.index_of(name).unwrap();
            worst = worst.max((pa[j] - pb[order]).length() / size);
        }
    }
    worst
}

fn mapped(map: &[(&'static str, usize)], skeleton: &Skeleton) -> Vec<(String, String)> {
    map.iter()
        .map(|&(role, j)| (role.to_string(), skeleton.joints()[j].name.clone()))
        .collect()
}

fn assert_map(skeleton: &Skeleton, expected: &[(&str, &str)]) {
    let map = main_joint_map(skeleton).unwrap();
    let got = mapped(&map, skeleton);
    let expected: Vec<(String, String)> = expected
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    assert_eq!(got, expected);
}

/// Reduces to the main joints and checks every kept joint against its source joint.
fn assert_main_reduction_exact(clip: &Clip) -> Clip {
    let map = main_joint_map(&clip.skeleton).unwrap();
    let reduced = reduce_to_main_joints(clip).unwrap();
    assert_eq!(reduced.frames(), clip.frames());
    assert_eq!(reduced.frame_time, clip.frame_time);
    let names: Vec<&str> = reduced.skeleton.joint_names();
    let source_names: Vec<&str> = names
        .iter()
        .map(|role| {
            let j = map.iter().find(|(r, _)| r == role).unwrap().1;
            clip.skeleton.joints()[j].name.as_str()
        })
        .collect();
    let error = max_position_error(clip, &reduced, &source_names);
    assert!(error < 1e-4, "position error {error} of body size");
    reduced
}

fn bandai() -> Skeleton {
    skeleton(&[
        ("joint_Root", None, [0.0, 0.0, 0.0]),
        ("Hips", Some("joint_Root"), [0.8, 94.0, -4.0]),
        ("Spine", Some("Hips"), [15.7, 0.0, 0.0]),
        ("Chest", Some("Spine"), [9.0, -0.4, 0.0]),
        ("Neck", Some("Chest"), [16.4, 0.0, 0.0]),
        ("Head", Some("Neck"), [6.5, 0.0, 0.0]),
        ("Shoulder_L", Some("Chest"), [13.0, -0.2, 5.0]),
        ("UpperArm_L", Some("Shoulder_L"), [5.3, 0.0, 0.0]),
        ("LowerArm_L", Some("UpperArm_L"), [24.3, 0.0, 0.0]),
        ("Hand_L", Some("LowerArm_L"), [22.3, 0.0, 0.0]),
        ("Shoulder_R", Some("Chest"), [13.0, -0.2, -5.0]),
        ("UpperArm_R", Some("Shoulder_R"), [-5.3, 0.0, 0.0]),
        ("LowerArm_R", Some("UpperArm_R"), [-24.3, 0.0, 0.0]),
        ("Hand_R", Some("LowerArm_R"), [-22.3, 0.0, 0.0]),
        ("UpperLeg_L", Some("Hips"), [-2.2, -6.5, 0.0]),
        ("LowerLeg_L", Some("UpperLeg_L"), [39.1, 0.0, 0.0]),
        ("Foot_L", Some("LowerLeg_L"), [41.0, 0.0, 0.0]),
        ("Toes_L", Some("Foot_L"), [11.8, 0.0, 0.0]),
        ("UpperLeg_R", Some("Hips"), [-2.2, 6.5, 0.0]),
        ("LowerLeg_R", Some("UpperLeg_R"), [-39.1, 0.0, 0.0]),
        ("Foot_R", Some("LowerLeg_R"), [-41.0, 0.0, 0.0]),
        ("Toes_R", Some("Foot_R"), [-11.8, 0.0, 0.0]),
    ])
}

/// The 100-joint CMU export's layout, abridged: the spine hangs from the root
/// `CC_Base_Hip`, the legs from `CC_Base_Pelvis` at the same place; twist and
/// share bones of zero length; fingers and face below hand and head.
fn character_creator() -> Skeleton {
    let mut spec: Vec<(String, Option<String>, [f64; 3])> = vec![
        ("CC_Base_Hip".into(), None, [0.0, 105.2, 0.0]),
        (
            "CC_Base_Pelvis".into(),
            Some("CC_Base_Hip".into()),
            [0.0, -0.00007, 0.0],
        ),
        (
            "CC_Base_Waist".into(),
            Some("CC_Base_Hip".into()),
            [0.0, 7.9, 1.4],
        ),
        (
            "CC_Base_Spine01".into(),
            Some("CC_Base_Waist".into()),
            [0.0, 4.65, 1.66],
        ),
        (
            "CC_Base_Spine02".into(),
            Some("CC_Base_Spine01".into()),
            [0.0, 14.7, -1.9],
        ),
        (
            "CC_Base_NeckTwist01".into(),
            Some("CC_Base_Spine02".into()),
            [0.0, 27.4, -0.13],
        ),
        (
            "CC_Base_NeckTwist02".into(),
            Some("CC_Base_NeckTwist01".into()),
            [0.0, 3.8, 0.26],
        ),
        (
            "CC_Base_Head".into(),
            Some("CC_Base_NeckTwist02".into()),
            [0.0, 4.1, 0.37],
        ),
        (
            "CC_Base_FacialBone".into(),
            Some("CC_Base_Head".into()),
            [0.0, 0.0, 0.0],
        ),
        (
            "CC_Base_R_Eye".into(),
            Some("CC_Base_FacialBone".into()),
            [8.2, 8.2, -3.3],
        ),
        (
            "CC_Base_L_Eye".into(),
            Some("CC_Base_FacialBone".into()),
            [8.2, 8.2, 3.3],
        ),
    ];
    for (s, x) in [("L", 1.0), ("R", -1.0)] {
        let j = |n: &str| format!("CC_Base_{s}_{n}");
        let add = |spec: &mut Vec<_>, name: String, parent: String, o: [f64; 3]| {
            spec.push((name, Some(parent), o))
        };
        add(
            &mut spec,
            j("Thigh"),
            "CC_Base_Pelvis".into(),
            [9.7 * x, -2.2, 0.16],
        );
        add(
            &mut spec,
            j("ThighTwist01"),
            j("Thigh"),
            [0.0, 0.00002, 0.0],
        );
        add(
            &mut spec,
            j("ThighTwist02"),
            j("ThighTwist01"),
            [-0.1 * x, 23.8, -0.17],
        );
        add(&mut spec, j("Calf"), j("Thigh"), [-0.2 * x, 47.7, -0.3]);
        add(
            &mut spec,
            j("KneeShareBone"),
            j("Calf"),
            [0.0, 0.00004, 0.0],
        );
        add(&mut spec, j("Foot"), j("Calf"), [-0.3 * x, 49.8, 0.33]);
        add(
            &mut spec,
            j("ToeBaseShareBone"),
            j("Foot"),
            [-0.16 * x, 13.4, 0.6],
        );
        add(&mut spec, j("ToeBase"), j("Foot"), [-0.16 * x, 13.3, 0.55]);
        add(&mut spec, j("BigToe1"), j("ToeBase"), [3.8 * x, 2.3, 0.0]);
        add(
            &mut spec,
            j("Clavicle"),
            "CC_Base_Spine02".into(),
            [5.6 * x, 21.0, 0.02],
        );
        add(
            &mut spec,
            j("Upperarm"),
            j("Clavicle"),
            [0.4 * x, 13.0, 0.77],
        );
        add(
            &mut spec,
            j("UpperarmTwist01"),
            j("Upperarm"),
            [0.00006, 0.0, 0.0],
        );
        add(
            &mut spec,
            j("Forearm"),
            j("Upperarm"),
            [-0.8 * x, 25.2, -0.24],
        );
        add(
            &mut spec,
            j("ForearmTwist01"),
            j("Forearm"),
            [0.0, -0.00006, 0.0],
        );
        add(
            &mut spec,
            j("ElbowShareBone"),
            j("Forearm"),
            [0.0, 0.0, 0.0],
        );
        add(&mut spec, j("Hand"), j("Forearm"), [-0.7 * x, 25.7, -0.3]);
        add(&mut spec, j("Mid1"), j("Hand"), [-0.9 * x, 11.3, 2.3]);
        add(&mut spec, j("Mid2"), j("Mid1"), [-0.3 * x, 4.2, 0.04]);
    }
    let spec: Vec<(&str, Option<&str>, [f64; 3])> = spec
        .iter()
        .map(|(n, p, o)| (n.as_str(), p.as_deref(), *o))
        .collect();
    skeleton(&spec)
}

/// A skeleton built from CMU's ASF as the reader builds it: a joint at each bone's
/// start, named as the bone; `lhipjoint` has no degrees of freedom.
fn cmu_asf() -> Skeleton {
    let mut spec: Vec<(String, Option<String>, [f64; 3])> = vec![
        ("root".into(), None, [0.0, 17.0, 0.0]),
        ("lowerback".into(), Some("root".into()), [0.0, 0.0, 0.0]),
        (
            "upperback".into(),
            Some("lowerback".into()),
            [0.0, 2.0, 0.0],
        ),
        ("thorax".into(), Some("upperback".into()), [0.0, 2.0, 0.0]),
        ("lowerneck".into(), Some("thorax".into()), [0.0, 2.0, 0.0]),
        (
            "upperneck".into(),
            Some("lowerneck".into()),
            [0.0, 1.5, 0.0],
        ),
        ("head".into(), Some("upperneck".into()), [0.0, 1.5, 0.0]),
    ];
    for (s, x) in [("l", 1.0), ("r", -1.0)] {
        let j = |n: &str| format!("{s}{n}");
        let mut add =
            |name: String, parent: String, o: [f64; 3]| spec.push((name, Some(parent), o));
        add(format!("{s}hipjoint!"), "root".into(), [0.0, 0.0, 0.0]);
        add(j("femur"), j("hipjoint"), [1.6 * x, -1.7, 0.8]);
        add(j("tibia"), j("femur"), [2.2 * x, -6.2, 0.0]);
        add(j("foot"), j("tibia"), [2.7 * x, -7.5, 0.0]);
        add(j("toes"), j("foot"), [0.0, -0.4, 2.2]);
        add(j("clavicle"), "thorax".into(), [0.0, 2.0, 0.0]);
        add(j("humerus"), j("clavicle"), [3.4 * x, 0.8, -0.3]);
        add(j("radius"), j("humerus"), [5.0 * x, 0.0, 0.0]);
        add(j("wrist"), j("radius"), [3.3 * x, 0.0, 0.0]);
        add(j("hand"), j("wrist"), [1.7 * x, 0.0, 0.0]);
        add(j("fingers"), j("hand"), [0.7 * x, 0.0, 0.0]);
        add(j("thumb"), j("wrist"), [0.5 * x, 0.0, 0.5]);
    }
    // `lhipjoint!` marks a joint without rotation; children name it plainly.
    let spec: Vec<(&str, Option<&str>, [f64; 3])> = spec
        .iter()
        .map(|(n, p, o)| (n.as_str(), p.as_deref(), *o))
        .collect();
    skeleton(&spec)
}

fn mixamo() -> Skeleton {
    let mut spec: Vec<(String, Option<String>, [f64; 3])> = vec![
        ("mixamorig:Hips".into(), None, [0.0, 100.0, 0.0]),
        (
            "mixamorig:Spine".into(),
            Some("mixamorig:Hips".into()),
            [0.0, 10.0, 0.0],
        ),
        (
            "mixamorig:Spine1".into(),
            Some("mixamorig:Spine".into()),
            [0.0, 12.0, 0.0],
        ),
        (
            "mixamorig:Spine2".into(),
            Some("mixamorig:Spine1".into()),
            [0.0, 13.0, 0.0],
        ),
        (
            "mixamorig:Neck".into(),
            Some("mixamorig:Spine2".into()),
            [0.0, 15.0, 0.0],
        ),
        (
            "mixamorig:Head".into(),
            Some("mixamorig:Neck".into()),
            [0.0, 10.0, 0.0],
        ),
        (
            "mixamorig:HeadTop_End".into(),
            Some("mixamorig:Head".into()),
            [0.0, 18.0, 0.0],
        ),
    ];
    for (s, x) in [("Left", 1.0), ("Right", -1.0)] {
        let j = |n: &str| format!("mixamorig:{s}{n}");
        let mut add =
            |name: String, parent: String, o: [f64; 3]| spec.push((name, Some(parent), o));
        add(j("UpLeg"), "mixamorig:Hips".into(), [9.0 * x, -6.0, 0.0]);
        add(j("Leg"), j("UpLeg"), [0.0, -42.0, 0.0]);
        add(j("Foot"), j("Leg"), [0.0, -42.0, 0.0]);
        add(j("ToeBase"), j("Foot"), [0.0, -6.0, 12.0]);
        add(j("Toe_End"), j("ToeBase"), [0.0, 0.0, 8.0]);
        add(
            j("Shoulder"),
            "mixamorig:Spine2".into(),
            [6.0 * x, 12.0, 0.0],
        );
        add(j("Arm"), j("Shoulder"), [12.0 * x, 0.0, 0.0]);
        add(j("ForeArm"), j("Arm"), [27.0 * x, 0.0, 0.0]);
        add(j("Hand"), j("ForeArm"), [26.0 * x, 0.0, 0.0]);
        add(j("HandIndex1"), j("Hand"), [9.0 * x, 0.0, 2.0]);
        add(j("HandIndex2"), j("HandIndex1"), [4.0 * x, 0.0, 0.0]);
    }
    let spec: Vec<(&str, Option<&str>, [f64; 3])> = spec
        .iter()
        .map(|(n, p, o)| (n.as_str(), p.as_deref(), *o))
        .collect();
    skeleton(&spec)
}

#[test]
fn names_normalise_across_families() {
    let cases = [
        ("CC_Base_L_Thigh", Side::Left, "thigh"),
        ("CC_Base_R_Upperarm", Side::Right, "upperarm"),
        ("CC_Base_Spine01", Side::Centre, "spine"),
        ("CC_Base_NeckTwist02", Side::Centre, "necktwist"),
        ("CC_Base_L_ToeBaseShareBone", Side::Left, "toebaseshare"),
        ("CC_Base_R_ToeBase", Side::Right, "toebase"),
        ("Left_Hip_Joint", Side::Left, "hip"),
        ("mixamorig:LeftUpLeg", Side::Left, "upleg"),
        ("mixamorig:RightForeArm", Side::Right, "forearm"),
        ("mixamorig:LeftHandIndex1", Side::Left, "handindex"),
        ("UpperLeg_L", Side::Left, "upperleg"),
        ("Hand_R", Side::Right, "hand"),
        ("joint_Root", Side::Centre, "root"),
        ("lfemur", Side::Left, "femur"),
        ("rhipjoint", Side::Right, "hipjoint"),
        ("lowerback", Side::Centre, "lowerback"),
        ("root", Side::Centre, "root"),
        ("Bip01 L Thigh", Side::Left, "thigh"),
        ("Bip01 R Toe0", Side::Right, "toe"),
        ("LHipJoint", Side::Left, "hip"),
        ("l_knee", Side::Left, "knee"),
        ("spine1", Side::Centre, "spine"),
        ("thigh.R", Side::Right, "thigh"),
        // A bare side glued to a paired part word (MakeHuman, MocapNET, lowercase).
        ("lcollar", Side::Left, "collar"),
        ("lshoulder", Side::Left, "shoulder"),
        ("relbow", Side::Right, "elbow"),
        ("rbuttock", Side::Right, "buttock"),
        ("lhip", Side::Left, "hip"),
        ("__lthumb", Side::Left, "thumb"),
        ("toe1-1.l", Side::Left, "toe"),
        ("finger2-1.r", Side::Right, "finger"),
        ("leftfoot", Side::Left, "foot"),
        ("rightupleg", Side::Right, "upleg"),
        // Not a side and a part word.
        ("lowerback", Side::Centre, "lowerback"),
        ("lowerarm", Side::Centre, "lowerarm"),
        ("leg", Side::Centre, "leg"),
        ("hip", Side::Centre, "hip"),
        ("abdomen", Side::Centre, "abdomen"),
        ("Hips", Side::Centre, "hips"),
        ("Spine", Side::Centre, "spine"),
        ("LeftLeg", Side::Left, "leg"),
        ("RightHand", Side::Right, "hand"),
        ("lHand", Side::Left, "hand"),
        ("l_hand", Side::Left, "hand"),
        // DAZ and Poser.
        ("lShldr", Side::Left, "shldr"),
        ("rForeArm", Side::Right, "forearm"),
        ("lShldrBend", Side::Left, "shldrbend"),
        ("leftEye", Side::Left, "eye"),
        ("lshldr", Side::Left, "shldr"),
        ("rforearm", Side::Right, "forearm"),
        ("lthigh", Side::Left, "thigh"),
        ("rshin", Side::Right, "shin"),
    ];
    for (name, side, part) in cases {
        let normalised = normalise_name(name);
        assert_eq!(
            (normalised.side, normalised.part.as_str()),
            (side, part),
            "{name}"
        );
    }
}

#[test]
fn maps_bandai_namco_by_name_and_structure() {
    assert_map(
        &bandai(),
        &[
            ("pelvis", "Hips"),
            ("spine", "Spine"),
            ("chest", "Chest"),
            ("neck", "Neck"),
            ("head", "Head"),
            ("l_clavicle", "Shoulder_L"),
            ("l_shoulder", "UpperArm_L"),
            ("l_elbow", "LowerArm_L"),
            ("l_wrist", "Hand_L"),
            ("r_clavicle", "Shoulder_R"),
            ("r_shoulder", "UpperArm_R"),
            ("r_elbow", "LowerArm_R"),
            ("r_wrist", "Hand_R"),
            ("l_hip", "UpperLeg_L"),
            ("l_knee", "LowerLeg_L"),
            ("l_ankle", "Foot_L"),
            ("l_toe", "Toes_L"),
            ("r_hip", "UpperLeg_R"),
            ("r_knee", "LowerLeg_R"),
            ("r_ankle", "Foot_R"),
            ("r_toe", "Toes_R"),
        ],
    );
}

#[test]
fn maps_the_100_joint_cmu_export() {
    let mut expected = vec![
        ("pelvis", "CC_Base_Hip".to_string()),
        ("spine", "CC_Base_Waist".into()),
        ("spine1", "CC_Base_Spine01".into()),
        ("chest", "CC_Base_Spine02".into()),
        ("neck", "CC_Base_NeckTwist01".into()),
        ("head", "CC_Base_Head".into()),
    ];
    for s in ["L", "R"] {
        let side = s.to_lowercase();
        for (role, part) in [
            ("clavicle", "Clavicle"),
            ("shoulder", "Upperarm"),
            ("elbow", "Forearm"),
            ("wrist", "Hand"),
        ] {
            expected.push((
                role_name(&format!("{side}_"), role).unwrap(),
                format!("CC_Base_{s}_{part}"),
            ));
        }
    }
    for s in ["L", "R"] {
        let side = s.to_lowercase();
        for (role, part) in [
            ("hip", "Thigh"),
            ("knee", "Calf"),
            ("ankle", "Foot"),
            ("toe", "ToeBase"),
        ] {
            expected.push((
                role_name(&format!("{side}_"), role).unwrap(),
                format!("CC_Base_{s}_{part}"),
            ));
        }
    }
    let expected: Vec<(&str, &str)> = expected.iter().map(|(r, n)| (*r, n.as_str())).collect();
    assert_map(&character_creator(), &expected);
}

#[test]
fn maps_a_cmu_asf_skeleton() {
    let skeleton = cmu_asf();
    let map = mapped(&main_joint_map(&skeleton).unwrap(), &skeleton);
    let get = |role: &str| map.iter().find(|(r, _)| r == role).map(|(_, n)| n.as_str());
    assert_eq!(get("pelvis"), Some("root"));
    assert_eq!(get("spine"), Some("lowerback"));
    assert_eq!(get("spine1"), Some("upperback"));
    assert_eq!(get("chest"), Some("thorax"));
    assert_eq!(get("neck"), Some("lowerneck"));
    assert_eq!(get("head"), Some("head"));
    assert_eq!(get("l_hip"), Some("lfemur"));
    assert_eq!(get("r_knee"), Some("rtibia"));
    assert_eq!(get("l_ankle"), Some("lfoot"));
    assert_eq!(get("r_toe"), Some("rtoes"));
    assert_eq!(get("l_clavicle"), Some("lclavicle"));
    assert_eq!(get("r_shoulder"), Some("rhumerus"));
    assert_eq!(get("l_elbow"), Some("lradius"));
    assert_eq!(get("r_wrist"), Some("rwrist"));
    assert_eq!(map.len(), 22);
}

#[test]
fn maps_mixamo() {
    let skeleton = mixamo();
    let map = mapped(&main_joint_map(&skeleton).unwrap(), &skeleton);
    let get = |role: &str| map.iter().find(|(r, _)| r == role).map(|(_, n)| n.as_str());
    assert_eq!(get("pelvis"), Some("mixamorig:Hips"));
    assert_eq!(get("spine"), Some("mixamorig:Spine"));
    assert_eq!(get("spine1"), Some("mixamorig:Spine1"));
    assert_eq!(get("chest"), Some("mixamorig:Spine2"));
    assert_eq!(get("head"), Some("mixamorig:Head"));
    assert_eq!(get("l_clavicle"), Some("mixamorig:LeftShoulder"));
    assert_eq!(get("l_shoulder"), Some("mixamorig:LeftArm"));
    assert_eq!(get("l_elbow"), Some("mixamorig:LeftForeArm"));
    assert_eq!(get("r_wrist"), Some("mixamorig:RightHand"));
    assert_eq!(get("l_hip"), Some("mixamorig:LeftUpLeg"));
    assert_eq!(get("l_knee"), Some("mixamorig:LeftLeg"));
    assert_eq!(get("r_toe"), Some("mixamorig:RightToeBase"));
    assert_eq!(map.len(), 22);
}

#[test]
fn shoulder_means_upper_arm_below_a_collar() {
    // An older convention: Collar, Shoulder (upper arm), Elbow, Wrist.
    let skeleton = skeleton(&[
        ("Hips", None, [0.0, 90.0, 0.0]),
        ("Chest", Some("Hips"), [0.0, 30.0, 0.0]),
        ("Head", Some("Chest"), [0.0, 25.0, 0.0]),
        ("LeftCollar", Some("Chest"), [5.0, 20.0, 0.0]),
        ("LeftShoulder", Some("LeftCollar"), [10.0, 0.0, 0.0]),
        ("LeftElbow", Some("LeftShoulder"), [25.0, 0.0, 0.0]),
        ("LeftWrist", Some("LeftElbow"), [25.0, 0.0, 0.0]),
        ("RightCollar", Some("Chest"), [-5.0, 20.0, 0.0]),
        ("RightShoulder", Some("RightCollar"), [-10.0, 0.0, 0.0]),
        ("LeftHip", Some("Hips"), [8.0, 0.0, 0.0]),
        ("LeftKnee", Some("LeftHip"), [0.0, -40.0, 0.0]),
        ("LeftAnkle", Some("LeftKnee"), [0.0, -40.0, 0.0]),
    ]);
    let map = mapped(&main_joint_map(&skeleton).unwrap(), &skeleton);
    let get = |role: &str| map.iter().find(|(r, _)| r == role).map(|(_, n)| n.as_str());
    assert_eq!(get("l_clavicle"), Some("LeftCollar"));
    assert_eq!(get("l_shoulder"), Some("LeftShoulder"));
    assert_eq!(get("l_elbow"), Some("LeftElbow"));
    assert_eq!(get("l_wrist"), Some("LeftWrist"));
    assert_eq!(get("r_shoulder"), Some("RightShoulder"));
    assert_eq!(get("l_hip"), Some("LeftHip"));
    assert_eq!(get("chest"), Some("Chest"));
    assert_eq!(get("spine"), None);
    assert_eq!(get("neck"), None);
}

/// Kinect v2's joints, as Kinect-to-BVH exporters name them: no clavicle
/// (`ShoulderLeft` is the upper arm, right below `SpineShoulder`), and `FootLeft`, the
/// front of the foot, below `AnkleLeft`.
fn kinect() -> Skeleton {
    let mut spec: Vec<(String, Option<String>, [f64; 3])> = vec![
        ("SpineBase".into(), None, [0.0, 90.0, 0.0]),
        (
            "SpineMid".into(),
            Some("SpineBase".into()),
            [0.0, 25.0, 0.0],
        ),
        (
            "SpineShoulder".into(),
            Some("SpineMid".into()),
            [0.0, 25.0, 0.0],
        ),
        ("Neck".into(), Some("SpineShoulder".into()), [0.0, 5.0, 0.0]),
        ("Head".into(), Some("Neck".into()), [0.0, 10.0, 0.0]),
    ];
    for (side, x) in [("Left", 1.0), ("Right", -1.0)] {
        let limbs: [(&str, &str, [f64; 3]); 9] = [
            ("Shoulder", "SpineShoulder", [18.0 * x, -3.0, 0.0]),
            ("Elbow", "Shoulder", [0.0, -28.0, 0.0]),
            ("Wrist", "Elbow", [0.0, -25.0, 0.0]),
            ("Hand", "Wrist", [0.0, -8.0, 0.0]),
            ("HandTip", "Hand", [0.0, -8.0, 0.0]),
            ("Hip", "SpineBase", [8.0 * x, -5.0, 0.0]),
            ("Knee", "Hip", [0.0, -40.0, 0.0]),
            ("Ankle", "Knee", [0.0, -40.0, 0.0]),
            ("Foot", "Ankle", [0.0, -5.0, 10.0]),
        ];
        for (part, parent, offset) in limbs {
            let parent = if parent == "SpineShoulder" || parent == "SpineBase" {
                parent.to_string()
            } else {
                format!("{parent}{side}")
            };
            spec.push((format!("{part}{side}"), Some(parent), offset));
        }
    }
    owned_skeleton(&spec)
}

#[test]
fn maps_kinect_names_a_shoulder_above_the_elbow_and_a_foot_below_the_ankle() {
    let mut expected: Vec<(&'static str, String)> = [
        ("pelvis", "SpineBase"),
        ("spine", "SpineMid"),
        ("chest", "SpineShoulder"),
        ("neck", "Neck"),
        ("head", "Head"),
    ]
    .iter()
    .map(|&(role, name)| (role, name.to_string()))
    .collect();
    let roles = [
        ("shoulder", "Shoulder"),
        ("elbow", "Elbow"),
        ("wrist", "Wrist"),
        ("hip", "Hip"),
        ("knee", "Knee"),
        ("ankle", "Ankle"),
        ("toe", "Foot"),
    ];
    expected.extend(both_sides(&roles, |side, part| {
        let side = if side == "l" { "Left" } else { "Right" };
        format!("{part}{side}")
    }));
    assert_map_unordered(&kinect(), &expected);
}

#[test]
fn unrecognised_skeleton_is_a_clear_error() {
    let skeleton = skeleton(&[("a", None, [0.0; 3]), ("b", Some("a"), [1.0, 0.0, 0.0])]);
    let clip = random_clip(skeleton, 3, &[], 1);
    let error = reduce_to_main_joints(&clip).unwrap_err().to_string();
    assert!(error.contains("no main joint recognised"), "{error}");
    assert!(error.contains("'test'"), "{error}");
}

#[test]
fn bandai_namco_reduction_is_a_relabelling() {
    // The file root `joint_Root` is dropped (it rotates too); every other joint is a
    // main joint, so the reduced figure is the source figure with role names.
    let clip = random_clip(bandai(), 40, &[], 7);
    let reduced = assert_main_reduction_exact(&clip);
    assert_eq!(reduced.skeleton.len(), 21);
    assert_eq!(reduced.skeleton.joints()[0].name, "pelvis");
    assert!(!reduced.skeleton.has_joint_translations());
    assert!(reduced.poses.iter().all(|p| p.translations.is_empty()));
}

#[test]
fn bandai_namco_translation_noise_becomes_offsets() {
    // Bandai Namco files give every joint position channels that repeat its offset
    // to within 1e-5; the reduced figure drops them.
    let mut clip = random_clip(bandai(), 20, &[], 3);
    let mut joints = clip.skeleton.clone().into_joints();
    for joint in &mut joints {
        joint.channels = with_position_channels(ZXY.to_vec());
    }
    clip.skeleton = Skeleton::new(joints).unwrap();
    let mut random = Random(5);
    for pose in clip.poses.iter_mut() {
        pose.translations = clip
            .skeleton
            .joints()
            .iter()
            .map(|j| j.offset + DVec3::new(random.signed(1e-5), random.signed(1e-5), 0.0))
            .collect();
    }
    let reduced = assert_main_reduction_exact(&clip);
    assert!(!reduced.skeleton.has_joint_translations());
}

#[test]
fn cmu_export_reduction_keeps_positions_despite_pelvis_tilt() {
    // `CC_Base_Pelvis` holds one rotation on every frame (an 11.8 degree tilt in the
    // real files): the hips get constant offsets measured from the frames.
    // `CC_Base_NeckTwist02` turns and has length after it: the head's translation
    // is carried exactly.
    let clip = random_clip(character_creator(), 50, &["CC_Base_Pelvis"], 11);
    let reduced = assert_main_reduction_exact(&clip);
    assert_eq!(reduced.skeleton.len(), 22);
    let carrying: Vec<&str> = reduced
        .skeleton
        .joints()
        .iter()
        .skip(1)
        .filter(|j| j.has_position_channels())
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(carrying, ["head"]);
    // The hips' offsets are not the rest sums (the tilt is in them).
    let l_hip = reduced.skeleton.index_of("l_hip").unwrap();
    let rest_sum = DVec3::new(9.7, -2.2 - 0.00007, 0.16);
    assert!((reduced.skeleton.joints()[l_hip].offset - rest_sum).length() > 0.1);
    // Leaves keep their length: the hand reaches to its fingers, the head to its eyes.
    let wrist = &reduced.skeleton.joints()[reduced.skeleton.index_of("l_wrist").unwrap()];
    let site = wrist.end_site.unwrap();
    assert!(
        (site - DVec3::new(-1.2, 15.5 + 3.0, 2.34)).length() < 1e-9,
        "{site}"
    );
    let head = &reduced.skeleton.joints()[reduced.skeleton.index_of("head").unwrap()];
    assert!(head.end_site.unwrap().length() > 11.0);
}

#[test]
fn cmu_asf_reduction_keeps_positions() {
    // `lhipjoint` has no rotation; `upperneck` is the one joint too many on the
    // trunk (it turns, so the head carries its translation); hands and thumbs fold
    // into the wrists.
    let clip = random_clip(cmu_asf(), 50, &[], 13);
    let reduced = assert_main_reduction_exact(&clip);
    assert_eq!(reduced.skeleton.len(), 22);
    let head = &reduced.skeleton.joints()[reduced.skeleton.index_of("head").unwrap()];
    assert!(head.has_position_channels());
    let wrist = &reduced.skeleton.joints()[reduced.skeleton.index_of("r_wrist").unwrap()];
    assert!((wrist.end_site.unwrap() - DVec3::new(-2.4, 3.0, 0.0)).length() < 1e-9);
}

#[test]
fn mixamo_reduction_keeps_positions() {
    let clip = random_clip(mixamo(), 30, &[], 17);
    let reduced = assert_main_reduction_exact(&clip);
    assert!(!reduced.skeleton.has_joint_translations());
    let head = &reduced.skeleton.joints()[reduced.skeleton.index_of("head").unwrap()];
    // HeadTop_End and its own end site.
    assert_eq!(head.end_site, Some(DVec3::new(0.0, 21.0, 0.0)));
}

#[test]
fn reducing_twice_changes_nothing() {
    for skeleton in [bandai(), character_creator(), cmu_asf(), mixamo()] {
        let clip = random_clip(skeleton, 20, &["CC_Base_Pelvis"], 19);
        let once = reduce_to_main_joints(&clip).unwrap();
        let twice = reduce_to_main_joints(&once).unwrap();
        assert!(twice.skeleton.same_topology(&once.skeleton));
        let names: Vec<&str> = once.skeleton.joint_names();
        assert!(max_position_error(&once, &twice, &names) < 1e-9);
    }
}

#[test]
fn reduced_joints_follow_the_role_order() {
    let reduced = reduce_to_main_joints(&random_clip(cmu_asf(), 2, &[], 1)).unwrap();
    let names: Vec<&str> = reduced.skeleton.joint_names();
    let roles: Vec<&str> = MAIN_JOINTS.iter().map(|r| r.name).collect();
    assert_eq!(names, roles);
}

#[test]
fn user_list_keeps_the_named_joints_and_the_root() {
    let clip = random_clip(character_creator(), 30, &[], 23);
    let names = [
        "CC_Base_L_Foot",
        "CC_Base_Head",
        "CC_Base_R_Hand",
        "CC_Base_Spine02",
    ];
    let reduced = reduce_to_joints(&clip, &names).unwrap();
    let kept: Vec<&str> = reduced.skeleton.joint_names();
    assert_eq!(
        kept,
        [
            "CC_Base_Hip",
            "CC_Base_Spine02",
            "CC_Base_Head",
            "CC_Base_L_Foot",
            "CC_Base_R_Hand"
        ]
    );
    assert!(max_position_error(&clip, &reduced, &kept) < 1e-4);
    // Joints whose dropped ancestors turn with length after them carry translations.
    assert!(reduced.skeleton.joints()[3].has_position_channels());
}

#[test]
fn user_list_of_every_joint_is_the_same_figure() {
    let clip = random_clip(cmu_asf(), 10, &[], 29);
    let names: Vec<&str> = clip.skeleton.joint_names();
    let reduced = reduce_to_joints(&clip, &names).unwrap();
    assert!(reduced.skeleton.same_topology(&clip.skeleton));
    assert!(!reduced.skeleton.has_joint_translations());
    for (a, b) in reduced.skeleton.joints().iter().zip(clip.skeleton.joints()) {
        assert_eq!(a.channels, b.channels, "{}", a.name);
        assert!((a.offset - b.offset).length() < 1e-12);
    }
    assert!(max_position_error(&clip, &reduced, &names) < 1e-9);
}

#[test]
fn unknown_joint_names_it_and_lists_the_joints() {
    let clip = random_clip(bandai(), 2, &[], 1);
    let error = reduce_to_joints(&clip, &["Hips", "Tail"])
        .unwrap_err()
        .to_string();
    assert!(error.contains("'Tail'"), "{error}");
    assert!(error.contains("joint_Root, Hips, Spine"), "{error}");
}

#[test]
fn empty_list_keeps_the_root_only() {
    let clip = random_clip(mixamo(), 5, &[], 31);
    let reduced = reduce_to_joints(&clip, &[]).unwrap();
    assert_eq!(reduced.skeleton.len(), 1);
    assert!(max_position_error(&clip, &reduced, &["mixamorig:Hips"]) < 1e-12);
    // The whole body hangs below as the root's end site.
    assert!(reduced.skeleton.joints()[0].end_site.unwrap().length() > 50.0);
}

#[test]
fn clip_without_frames_reduces_to_rest_offsets() {
    let clip = random_clip(character_creator(), 0, &[], 1);
    let reduced = reduce_to_main_joints(&clip).unwrap();
    assert_eq!(reduced.frames(), 0);
    let l_hip = reduced.skeleton.index_of("l_hip").unwrap();
    let rest_sum = DVec3::new(9.7, -2.2 - 0.00007, 0.16);
    assert!((reduced.skeleton.joints()[l_hip].offset - rest_sum).length() < 1e-9);
}

#[test]
fn one_axis_joint_gets_three_channels_when_rotation_folds_into_it() {
    let mut clip = random_clip(cmu_asf(), 10, &[], 37);
    let radius = clip.skeleton.index_of("lradius").unwrap();
    let mut joints = clip.skeleton.clone().into_joints();
    joints[radius].channels = vec![Channel::Xrotation];
    clip.skeleton = Skeleton::new(joints).unwrap();
    // Unfolded, it keeps its one channel.
    let reduced = reduce_to_main_joints(&clip).unwrap();
    let elbow = reduced.skeleton.index_of("l_elbow").unwrap();
    assert_eq!(
        reduced.skeleton.joints()[elbow].channels,
        [Channel::Xrotation]
    );
    // With the upper arm dropped, the elbow's rotation is any rotation.
    let names = ["lclavicle", "lradius"];
    let reduced = reduce_to_joints(&clip, &names).unwrap();
    let elbow = reduced.skeleton.index_of("lradius").unwrap();
    assert_eq!(
        reduced.skeleton.joints()[elbow].channels,
        [
            Channel::Xposition,
            Channel::Yposition,
            Channel::Zposition,
            Channel::Zrotation,
            Channel::Xrotation,
            Channel::Yrotation
        ]
    );
}

#[test]
fn joint_selection_parses_and_applies() {
    use std::str::FromStr;
    assert_eq!(JointSelection::from_str("main"), Ok(JointSelection::Main));
    assert_eq!(JointSelection::from_str("all"), Ok(JointSelection::All));
    assert_eq!(
        JointSelection::from_str("Hips, Head,Hand_L"),
        Ok(JointSelection::Names(vec![
            "Hips".into(),
            "Head".into(),
            "Hand_L".into()
        ]))
    );
    let error = JointSelection::from_str("Hips,,Head").unwrap_err();
    assert!(error.contains("'Hips,,Head'"), "{error}");
    assert!(JointSelection::from_str("").is_err());

    let clip = random_clip(bandai(), 5, &[], 41);
    assert_eq!(JointSelection::All.apply(&clip).unwrap(), clip);
    assert_eq!(
        JointSelection::Main.apply(&clip).unwrap().skeleton.len(),
        21
    );
    let names = JointSelection::Names(vec!["Head".into()]);
    let kept = names.apply(&clip).unwrap();
    assert_eq!(kept.skeleton.joints()[1].name, "Head");
    assert_eq!(kept.skeleton.len(), 2);
}

/// The widely used BVH conversion of the CMU database: LHipJoint at the pelvis,
/// LowerBack/Spine/Spine1, Neck/Neck1, LeftShoulder as the clavicle.
fn cmu_bvh() -> Skeleton {
    let mut spec: Vec<(String, Option<String>, [f64; 3])> = vec![
        ("Hips".into(), None, [0.0, 17.0, 0.0]),
        ("LowerBack".into(), Some("Hips".into()), [0.0, 0.0, 0.0]),
        ("Spine".into(), Some("LowerBack".into()), [0.0, 2.0, 0.0]),
        ("Spine1".into(), Some("Spine".into()), [0.0, 2.0, 0.0]),
        ("Neck".into(), Some("Spine1".into()), [0.0, 2.0, 0.0]),
        ("Neck1".into(), Some("Neck".into()), [0.0, 1.5, 0.0]),
        ("Head".into(), Some("Neck1".into()), [0.0, 1.5, 0.0]),
    ];
    for (s, x) in [("Left", 1.0), ("Right", -1.0)] {
        let j = |n: &str| format!("{s}{n}");
        let short = &s[..1];
        let mut add =
            |name: String, parent: String, o: [f64; 3]| spec.push((name, Some(parent), o));
        add(format!("{short}HipJoint"), "Hips".into(), [0.0, 0.0, 0.0]);
        add(j("UpLeg"), format!("{short}HipJoint"), [1.6 * x, -1.7, 0.8]);
        add(j("Leg"), j("UpLeg"), [2.2 * x, -6.2, 0.0]);
        add(j("Foot"), j("Leg"), [2.7 * x, -7.5, 0.0]);
        add(j("ToeBase"), j("Foot"), [0.0, -0.4, 2.2]);
        add(j("Shoulder"), "Spine1".into(), [0.0, 2.0, 0.0]);
        add(j("Arm"), j("Shoulder"), [3.4 * x, 0.8, -0.3]);
        add(j("ForeArm"), j("Arm"), [5.0 * x, 0.0, 0.0]);
        add(j("Hand"), j("ForeArm"), [3.3 * x, 0.0, 0.0]);
        add(j("FingerBase"), j("Hand"), [1.7 * x, 0.0, 0.0]);
        add(format!("{short}Thumb"), j("Hand"), [0.5 * x, 0.0, 0.5]);
    }
    owned_skeleton(&spec)
}

#[test]
fn maps_the_cmu_bvh_conversion_convention() {
    let skeleton = cmu_bvh();
    let map = mapped(&main_joint_map(&skeleton).unwrap(), &skeleton);
    let get = |role: &str| map.iter().find(|(r, _)| r == role).map(|(_, n)| n.as_str());
    assert_eq!(get("pelvis"), Some("Hips"));
    assert_eq!(get("spine"), Some("LowerBack"));
    assert_eq!(get("spine1"), Some("Spine"));
    assert_eq!(get("chest"), Some("Spine1"));
    assert_eq!(get("neck"), Some("Neck"));
    assert_eq!(get("l_hip"), Some("LeftUpLeg"));
    assert_eq!(get("r_knee"), Some("RightLeg"));
    assert_eq!(get("l_clavicle"), Some("LeftShoulder"));
    assert_eq!(get("r_shoulder"), Some("RightArm"));
    assert_eq!(get("l_wrist"), Some("LeftHand"));
    assert_eq!(map.len(), 22);
    let clip = random_clip(skeleton, 20, &[], 43);
    assert_main_reduction_exact(&clip);
}

/// A skeleton from owned (name, parent, offset) triples, as the builders below make.
fn owned_skeleton(spec: &[(String, Option<String>, [f64; 3])]) -> Skeleton {
    let spec: Vec<(&str, Option<&str>, [f64; 3])> = spec
        .iter()
        .map(|(n, p, o)| (n.as_str(), p.as_deref(), *o))
        .collect();
    skeleton(&spec)
}

/// The `(role, joint)` pairs of both sides, left first: each limb role of `roles` with
/// the joint `name(side, part)`, `side` being `l` or `r`.
fn both_sides(
    roles: &[(&str, &str)],
    name: impl Fn(&str, &str) -> String,
) -> Vec<(&'static str, String)> {
    let mut out = Vec::new();
    for side in ["l", "r"] {
        for &(role, part) in roles {
            let role = role_name(&format!("{side}_"), role).unwrap();
            out.push((role, name(side, part)));
        }
    }
    out
}

/// `expected` in role order, as [`main_joint_map`] returns it.
fn assert_map_unordered(skeleton: &Skeleton, expected: &[(&'static str, String)]) {
    let mut expected: Vec<(&str, &str)> = expected.iter().map(|(r, n)| (*r, n.as_str())).collect();
    let order = |role: &str| MAIN_JOINTS.iter().position(|r| r.name == role).unwrap();
    expected.sort_by_key(|(role, _)| order(role));
    assert_map(skeleton, &expected);
}

/// MakeHuman's default BVH rig, as MocapNET writes it: lowercase names with a bare
/// side letter (`lcollar > lshoulder > lelbow > lhand`, `lbuttock > lhip > lknee >
/// lfoot`), `.l`/`.r` suffixes on fingers, toes and face, `__` helper joints.
fn makehuman() -> Skeleton {
    let mut spec: Vec<(String, Option<String>, [f64; 3])> = vec![
        ("hip".into(), None, [0.0, 100.0, 0.0]),
        ("abdomen".into(), Some("hip".into()), [0.0, 10.0, 0.0]),
        ("chest".into(), Some("abdomen".into()), [0.0, 15.0, 0.0]),
        ("neck".into(), Some("chest".into()), [0.0, 20.0, 0.0]),
        ("neck1".into(), Some("neck".into()), [0.0, 4.0, 0.0]),
        ("head".into(), Some("neck1".into()), [0.0, 6.0, 0.0]),
        ("__jaw".into(), Some("head".into()), [0.0, -1.0, 2.0]),
        ("jaw".into(), Some("__jaw".into()), [0.0, -2.0, 3.0]),
        ("eye.l".into(), Some("head".into()), [3.0, 5.0, 8.0]),
        ("eye.r".into(), Some("head".into()), [-3.0, 5.0, 8.0]),
    ];
    for (s, x) in [("l", 1.0), ("r", -1.0)] {
        let j = |n: &str| format!("{s}{n}");
        let d = |n: &str| format!("{n}.{s}");
        let mut add =
            |name: String, parent: String, o: [f64; 3]| spec.push((name, Some(parent), o));
        add(j("collar"), "chest".into(), [2.0 * x, 18.0, 0.0]);
        add(j("shoulder"), j("collar"), [12.0 * x, 0.0, 0.0]);
        add(j("elbow"), j("shoulder"), [27.0 * x, 0.0, 0.0]);
        add(j("hand"), j("elbow"), [25.0 * x, 0.0, 0.0]);
        add(d("metacarpal1"), j("hand"), [3.0 * x, 0.0, 1.0]);
        add(d("finger2-1"), d("metacarpal1"), [6.0 * x, 0.0, 1.0]);
        add(format!("__{s}thumb"), j("hand"), [1.0 * x, 0.0, 2.0]);
        add(j("thumb"), format!("__{s}thumb"), [2.0 * x, 0.0, 1.0]);
        add(j("buttock"), "hip".into(), [8.0 * x, -2.0, 0.0]);
        add(j("hip"), j("buttock"), [1.0 * x, -6.0, 0.0]);
        add(j("knee"), j("hip"), [0.0, -42.0, 0.0]);
        add(j("foot"), j("knee"), [0.0, -42.0, 0.0]);
        add(d("toe1-1"), j("foot"), [0.0, -6.0, 12.0]);
        add(d("toe1-2"), d("toe1-1"), [0.0, 0.0, 3.0]);
        add(d("toe2-1"), j("foot"), [1.0 * x, -6.0, 12.0]);
    }
    owned_skeleton(&spec)
}

#[test]
fn maps_makehuman_lowercase_bare_side_names() {
    let mut expected: Vec<(&'static str, String)> = vec![
        ("pelvis", "hip".into()),
        ("spine", "abdomen".into()),
        ("chest", "chest".into()),
        ("neck", "neck".into()),
        ("head", "head".into()),
    ];
    expected.extend(both_sides(
        &[
            ("clavicle", "collar"),
            ("shoulder", "shoulder"),
            ("elbow", "elbow"),
            ("wrist", "hand"),
            ("hip", "hip"),
            ("knee", "knee"),
            ("ankle", "foot"),
        ],
        |side, part| format!("{side}{part}"),
    ));
    expected.extend(both_sides(&[("toe", "toe1-1")], |side, part| {
        format!("{part}.{side}")
    }));
    let skeleton = makehuman();
    assert_map_unordered(&skeleton, &expected);
    let clip = random_clip(skeleton, 10, &[], 47);
    assert_main_reduction_exact(&clip);
}

/// DAZ and Poser names, as in cgspeed's DAZ-friendly CMU release (`lButtock` above
/// `lThigh`) and, all lowercase, three.js's `pirouette.bvh`: `lShldr` is the upper
/// arm, `lThigh` and `lShin` the leg; no toes.
fn daz(with_buttocks: bool, lowercase: bool) -> Skeleton {
    owned_skeleton(&daz_spec(with_buttocks, lowercase))
}

fn daz_spec(with_buttocks: bool, lowercase: bool) -> Vec<(String, Option<String>, [f64; 3])> {
    let mut spec: Vec<(String, Option<String>, [f64; 3])> = vec![
        ("hip".into(), None, [0.0, 100.0, 0.0]),
        ("abdomen".into(), Some("hip".into()), [0.0, 8.0, 0.0]),
        ("chest".into(), Some("abdomen".into()), [0.0, 18.0, 0.0]),
        ("neck".into(), Some("chest".into()), [0.0, 22.0, 0.0]),
        ("head".into(), Some("neck".into()), [0.0, 8.0, 0.0]),
        ("leftEye".into(), Some("head".into()), [3.0, 6.0, 8.0]),
        ("rightEye".into(), Some("head".into()), [-3.0, 6.0, 8.0]),
    ];
    for (s, x) in [("l", 1.0), ("r", -1.0)] {
        let j = |n: &str| format!("{s}{n}");
        let mut add =
            |name: String, parent: String, o: [f64; 3]| spec.push((name, Some(parent), o));
        add(j("Collar"), "chest".into(), [3.0 * x, 18.0, 0.0]);
        add(j("Shldr"), j("Collar"), [12.0 * x, 0.0, 0.0]);
        add(j("ForeArm"), j("Shldr"), [27.0 * x, 0.0, 0.0]);
        add(j("Hand"), j("ForeArm"), [25.0 * x, 0.0, 0.0]);
        add(j("Thumb1"), j("Hand"), [2.0 * x, 0.0, 3.0]);
        add(j("Index1"), j("Hand"), [9.0 * x, 0.0, 2.0]);
        if with_buttocks {
            add(j("Buttock"), "hip".into(), [8.0 * x, 0.0, 0.0]);
            add(j("Thigh"), j("Buttock"), [0.0, -6.0, 0.0]);
        } else {
            add(j("Thigh"), "hip".into(), [8.0 * x, -6.0, 0.0]);
        }
        add(j("Shin"), j("Thigh"), [0.0, -42.0, 0.0]);
        add(j("Foot"), j("Shin"), [0.0, -42.0, 0.0]);
    }
    if lowercase {
        for (name, parent, _) in &mut spec {
            *name = name.to_lowercase();
            *parent = parent.as_deref().map(str::to_lowercase);
        }
    }
    spec
}

#[test]
fn maps_daz_and_poser_names() {
    let mut expected: Vec<(&'static str, String)> = vec![
        ("pelvis", "hip".into()),
        ("spine", "abdomen".into()),
        ("chest", "chest".into()),
        ("neck", "neck".into()),
        ("head", "head".into()),
    ];
    expected.extend(both_sides(
        &[
            ("clavicle", "Collar"),
            ("shoulder", "Shldr"),
            ("elbow", "ForeArm"),
            ("wrist", "Hand"),
            ("hip", "Thigh"),
            ("knee", "Shin"),
            ("ankle", "Foot"),
        ],
        |side, part| format!("{side}{part}"),
    ));
    for (with_buttocks, lowercase) in [(false, false), (true, false), (true, true)] {
        let skeleton = daz(with_buttocks, lowercase);
        let expected: Vec<(&'static str, String)> = expected
            .iter()
            .map(|(role, name)| {
                let name = if lowercase {
                    name.to_lowercase()
                } else {
                    name.clone()
                };
                (*role, name)
            })
            .collect();
        assert_map_unordered(&skeleton, &expected);
        let clip = random_clip(skeleton, 10, &[], 53);
        assert_main_reduction_exact(&clip);
    }
}

#[test]
fn a_neck_without_a_head_is_found_by_name() {
    // three.js's pirouette.bvh: the neck ends in an End Site; there is no head.
    let mut spec = daz_spec(true, true);
    spec.retain(|(name, _, _)| !["head", "lefteye", "righteye"].contains(&name.as_str()));
    let skeleton = owned_skeleton(&spec);
    let map = mapped(&main_joint_map(&skeleton).unwrap(), &skeleton);
    let get = |role: &str| map.iter().find(|(r, _)| r == role).map(|(_, n)| n.as_str());
    assert_eq!(get("chest"), Some("chest"));
    assert_eq!(get("neck"), Some("neck"));
    assert_eq!(get("head"), None);
    assert_eq!(get("l_shoulder"), Some("lshldr"));
    assert_eq!(map.len(), 18);
    let reduced = assert_main_reduction_exact(&random_clip(skeleton, 10, &[], 59));
    let neck = reduced.skeleton.index_of("neck").unwrap();
    assert!(reduced.skeleton.joints()[neck].end_site.is_some());
}

#[test]
fn maps_daz_genesis_bend_and_twist_bones() {
    // Genesis 3 and 8: the legs hang from `pelvis` below `hip`; upper arm, forearm and
    // thigh are a Bend bone with a Twist bone below it.
    let mut spec: Vec<(String, Option<String>, [f64; 3])> = Vec::new();
    let mut chain = |names: &[&str], parent: Option<&str>, offsets: &[[f64; 3]]| {
        let mut parent = parent.map(String::from);
        for (name, offset) in names.iter().zip(offsets) {
            spec.push((name.to_string(), parent.clone(), *offset));
            parent = Some(name.to_string());
        }
    };
    let up = |y: f64| [0.0, y, 0.0];
    chain(
        &[
            "hip",
            "abdomenLower",
            "abdomenUpper",
            "chestLower",
            "chestUpper",
            "neckLower",
            "neckUpper",
            "head",
        ],
        None,
        &[
            up(105.0),
            up(4.0),
            up(8.0),
            up(10.0),
            up(10.0),
            up(12.0),
            up(4.0),
            up(5.0),
        ],
    );
    chain(&["pelvis"], Some("hip"), &[up(-2.0)]);
    for (s, x) in [("l", 1.0), ("r", -1.0)] {
        let arm = [
            "Collar",
            "ShldrBend",
            "ShldrTwist",
            "ForearmBend",
            "ForearmTwist",
            "Hand",
        ]
        .map(|n| format!("{s}{n}"));
        let arm: Vec<&str> = arm.iter().map(String::as_str).collect();
        let along = |length: f64| [length * x, 0.0, 0.0];
        chain(
            &arm,
            Some("chestUpper"),
            &[
                [3.0 * x, 10.0, 0.0],
                along(12.0),
                along(13.0),
                along(14.0),
                along(12.0),
                along(13.0),
            ],
        );
        let leg = [
            "ThighBend",
            "ThighTwist",
            "Shin",
            "Foot",
            "Metatarsals",
            "Toe",
        ]
        .map(|n| format!("{s}{n}"));
        let leg: Vec<&str> = leg.iter().map(String::as_str).collect();
        chain(
            &leg,
            Some("pelvis"),
            &[
                [8.0 * x, -6.0, 0.0],
                up(-20.0),
                up(-22.0),
                up(-42.0),
                [0.0, -4.0, 5.0],
                [0.0, -2.0, 8.0],
            ],
        );
    }
    let mut expected: Vec<(&'static str, String)> = vec![
        ("pelvis", "hip".into()),
        ("spine", "abdomenLower".into()),
        ("spine1", "chestLower".into()),
        ("chest", "chestUpper".into()),
        ("neck", "neckLower".into()),
        ("head", "head".into()),
    ];
    expected.extend(both_sides(
        &[
            ("clavicle", "Collar"),
            ("shoulder", "ShldrBend"),
            ("elbow", "ForearmBend"),
            ("wrist", "Hand"),
            ("hip", "ThighBend"),
            ("knee", "Shin"),
            ("ankle", "Foot"),
            ("toe", "Toe"),
        ],
        |side, part| format!("{side}{part}"),
    ));
    assert_map_unordered(&owned_skeleton(&spec), &expected);
}

/// Blender's metarig names: `.L`/`.R` suffixes, `upper_arm`, numbered `spine.001`.
fn blender() -> Skeleton {
    let mut spec: Vec<(String, Option<String>, [f64; 3])> = vec![
        ("hips".into(), None, [0.0, 100.0, 0.0]),
        ("spine".into(), Some("hips".into()), [0.0, 10.0, 0.0]),
        ("spine.001".into(), Some("spine".into()), [0.0, 12.0, 0.0]),
        ("chest".into(), Some("spine.001".into()), [0.0, 13.0, 0.0]),
        ("neck".into(), Some("chest".into()), [0.0, 15.0, 0.0]),
        ("head".into(), Some("neck".into()), [0.0, 10.0, 0.0]),
    ];
    for (s, x) in [("L", 1.0), ("R", -1.0)] {
        let j = |n: &str| format!("{n}.{s}");
        let mut add =
            |name: String, parent: String, o: [f64; 3]| spec.push((name, Some(parent), o));
        add(j("shoulder"), "chest".into(), [6.0 * x, 12.0, 0.0]);
        add(j("upper_arm"), j("shoulder"), [12.0 * x, 0.0, 0.0]);
        add(j("forearm"), j("upper_arm"), [27.0 * x, 0.0, 0.0]);
        add(j("hand"), j("forearm"), [26.0 * x, 0.0, 0.0]);
        add(j("thigh"), "hips".into(), [9.0 * x, -6.0, 0.0]);
        add(j("shin"), j("thigh"), [0.0, -42.0, 0.0]);
        add(j("foot"), j("shin"), [0.0, -42.0, 0.0]);
        add(j("toe"), j("foot"), [0.0, -6.0, 12.0]);
    }
    owned_skeleton(&spec)
}

/// The limb roles, proximal first: clavicle to wrist, then hip to toe.
const LIMB_ROLES: [&str; 8] = [
    "clavicle", "shoulder", "elbow", "wrist", "hip", "knee", "ankle", "toe",
];

/// Every role of a 22-role skeleton: the trunk's six joints in role order, then each
/// limb role of [`LIMB_ROLES`] with the joint `limb(side, index)`.
fn every_role(
    trunk: [String; 6],
    limb: impl Fn(&str, usize) -> String,
) -> Vec<(&'static str, String)> {
    let mut expected: Vec<(&'static str, String)> =
        ["pelvis", "spine", "spine1", "chest", "neck", "head"]
            .into_iter()
            .zip(trunk)
            .collect();
    let parts: Vec<(&str, &str)> = LIMB_ROLES.iter().map(|&role| (role, role)).collect();
    expected.extend(both_sides(&parts, |side, role| {
        limb(side, LIMB_ROLES.iter().position(|r| *r == role).unwrap())
    }));
    expected
}

#[test]
fn the_earlier_conventions_map_every_role_as_before() {
    // Bandai Namco's full map is `maps_bandai_namco_by_name_and_structure`.
    let cmu_asf_parts = [
        "clavicle", "humerus", "radius", "wrist", "femur", "tibia", "foot", "toes",
    ];
    assert_map_unordered(
        &cmu_asf(),
        &every_role(
            [
                "root",
                "lowerback",
                "upperback",
                "thorax",
                "lowerneck",
                "head",
            ]
            .map(String::from),
            |side, i| format!("{side}{}", cmu_asf_parts[i]),
        ),
    );
    let cmu_bvh_parts = [
        "Shoulder", "Arm", "ForeArm", "Hand", "UpLeg", "Leg", "Foot", "ToeBase",
    ];
    let long_side = |side: &str| if side == "l" { "Left" } else { "Right" };
    assert_map_unordered(
        &cmu_bvh(),
        &every_role(
            ["Hips", "LowerBack", "Spine", "Spine1", "Neck", "Head"].map(String::from),
            |side, i| format!("{}{}", long_side(side), cmu_bvh_parts[i]),
        ),
    );
    assert_map_unordered(
        &mixamo(),
        &every_role(
            ["Hips", "Spine", "Spine1", "Spine2", "Neck", "Head"]
                .map(|name| format!("mixamorig:{name}")),
            |side, i| format!("mixamorig:{}{}", long_side(side), cmu_bvh_parts[i]),
        ),
    );
    let blender_parts = [
        "shoulder",
        "upper_arm",
        "forearm",
        "hand",
        "thigh",
        "shin",
        "foot",
        "toe",
    ];
    assert_map_unordered(
        &blender(),
        &every_role(
            ["hips", "spine", "spine.001", "chest", "neck", "head"].map(String::from),
            |side, i| format!("{}.{}", blender_parts[i], side.to_uppercase()),
        ),
    );
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    /// A random tree: each joint's parent an earlier joint, offsets of which some are
    /// zero, some joints without rotation channels.
    fn random_skeleton(parents: &[usize], seed: u64) -> Skeleton {
        let mut random = Random(seed | 1);
        let mut joints = vec![Joint {
            name: "j0".into(),
            parent: None,
            offset: DVec3::new(0.0, 50.0, 0.0),
            channels: with_position_channels(ZXY.to_vec()),
            end_site: None,
        }];
        for (index, &parent) in parents.iter().enumerate() {
            let zero_length = random.next() < 0.25;
            let offset = if zero_length {
                DVec3::ZERO
            } else {
                DVec3::new(
                    random.signed(20.0),
                    random.signed(20.0),
                    random.signed(20.0),
                )
            };
            let rotates = random.next() > 0.2;
            joints.push(Joint {
                name: format!("j{}", index + 1),
                parent: Some(parent % (index + 1)),
                offset,
                channels: if rotates { ZXY.to_vec() } else { Vec::new() },
                end_site: None,
            });
        }
        Skeleton::new(joints).unwrap()
    }

    proptest! {
        #[test]
        fn any_kept_subset_keeps_global_positions(
            parents in proptest::collection::vec(0usize..1000, 1..30),
            keep in proptest::collection::vec(any::<bool>(), 30),
            seed in any::<u64>(),
        ) {
            let skeleton = random_skeleton(&parents, seed);
            let clip = random_clip(skeleton, 12, &[], seed ^ 0x9e37);
            let names: Vec<&str> = clip
                .skeleton
                .joints()
                .iter()
                .zip(&keep)
                .filter(|(_, k)| **k)
                .map(|(j, _)| j.name.as_str())
                .collect();
            let reduced = reduce_to_joints(&clip, &names).unwrap();
            let kept: Vec<&str> = reduced.skeleton.joint_names();
            prop_assert!(max_position_error(&clip, &reduced, &kept) < 1e-9);
            // And through the global rotations: every kept joint keeps its own.
            for (a, b) in clip.poses.iter().zip(&reduced.poses) {
                let ga = forward_kinematics(&clip.skeleton, a);
                let gb = forward_kinematics(&reduced.skeleton, b);
                for (order, name) in kept.iter().enumerate() {
                    let j = clip.skeleton.index_of(name).unwrap();
                    prop_assert!(quat::angle_between(ga[j].rotation, gb[order].rotation) < 1e-9);
                }
            }
        }
    }
}

#[test]
fn a_joint_selection_reads_back_as_it_is_written() {
    for text in ["all", "main", "lfemur,rfemur,head"] {
        let selection: JointSelection = text.parse().unwrap();
        assert_eq!(selection.to_string(), text);
        assert_eq!(
            selection.to_string().parse::<JointSelection>(),
            Ok(selection)
        );
    }
}
