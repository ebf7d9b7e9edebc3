//! The main joints: the body reduced to about two dozen joints, as in the source
//! paper's 23 quaternions (fingers, toes' knuckles, face and twist bones omitted).
//!
//! Every reduced clip names its joints by these canonical roles, whatever the file
//! called them, so that corpora, models and figures agree across skeleton families.
//! A skeleton that lacks a role (two spine segments instead of three, no clavicles)
//! simply has fewer main joints; a role's child then hangs from its nearest kept
//! ancestor.

mod map;

#[cfg(test)]
pub(crate) use map::role_name;
pub use map::{main_joint_map, normalise_name, role_of_name, NormalisedName};

/// One canonical role: its name and the role it hangs from in the full set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MainJoint {
    pub name: &'static str,
    pub parent: Option<&'static str>,
}

const fn role(name: &'static str, parent: Option<&'static str>) -> MainJoint {
    MainJoint { name, parent }
}

/// The default main-joint set, parents first (22 roles).
pub const MAIN_JOINTS: [MainJoint; 22] = [
    role("pelvis", None),
    role("spine", Some("pelvis")),
    role("spine1", Some("spine")),
    role("chest", Some("spine1")),
    role("neck", Some("chest")),
    role("head", Some("neck")),
    role("l_clavicle", Some("chest")),
    role("l_shoulder", Some("l_clavicle")),
    role("l_elbow", Some("l_shoulder")),
    role("l_wrist", Some("l_elbow")),
    role("r_clavicle", Some("chest")),
    role("r_shoulder", Some("r_clavicle")),
    role("r_elbow", Some("r_shoulder")),
    role("r_wrist", Some("r_elbow")),
    role("l_hip", Some("pelvis")),
    role("l_knee", Some("l_hip")),
    role("l_ankle", Some("l_knee")),
    role("l_toe", Some("l_ankle")),
    role("r_hip", Some("pelvis")),
    role("r_knee", Some("r_hip")),
    role("r_ankle", Some("r_knee")),
    role("r_toe", Some("r_ankle")),
];

/// Which side of the body a joint is on, judged from its name (`l_`/`r_` prefixes,
/// `Left`/`Right`, `_L`/`_R` suffixes and the like).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Left,
    Right,
    Centre,
}

/// The side `name` is on, as [`normalise_name`] reads it: `l_knee`, `lfemur`,
/// `UpperLeg_L`, `LowerLeg_L`, `CC_Base_L_Thigh` and `LeftArm` are on the left.
pub fn side_of(name: &str) -> Side {
    normalise_name(name).side
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sides_across_families() {
        for name in [
            "l_knee",
            "lfemur",
            "lhipjoint",
            "UpperLeg_L",
            "CC_Base_L_Thigh",
            "LeftArm",
            "LowerLeg_L",
            "LowerArm_L",
            "thigh.L",
            "lcollar",
            "lbuttock",
            "leftfoot",
            "lShldr",
        ] {
            assert_eq!(side_of(name), Side::Left, "{name}");
        }
        for name in [
            "r_knee",
            "rradius",
            "Hand_R",
            "CC_Base_R_Clavicle",
            "RightFoot",
            "LowerLeg_R",
            "mixamorig:RightForeArm",
            "rcollar",
            "rShin",
        ] {
            assert_eq!(side_of(name), Side::Right, "{name}");
        }
        for name in [
            "pelvis",
            "lowerback",
            "Spine",
            "CC_Base_Hip",
            "head",
            "root",
            "thorax",
            "hip",
            "abdomen",
            "lowerarm",
        ] {
            assert_eq!(side_of(name), Side::Centre, "{name}");
        }
    }

    #[test]
    fn roles_are_parents_first() {
        for (index, joint) in MAIN_JOINTS.iter().enumerate() {
            if let Some(parent) = joint.parent {
                let parent_index = MAIN_JOINTS.iter().position(|j| j.name == parent).unwrap();
                assert!(parent_index < index);
            }
        }
    }

    #[test]
    fn a_files_own_name_reads_as_the_role_it_plays() {
        let roles = crate::synthetic::skeleton();
        for (name, role) in [
            ("rtibia", "r_knee"),
            ("RightLeg", "r_knee"),
            ("lfemur", "l_hip"),
            ("mixamorig:LeftForeArm", "l_elbow"),
            ("Head", "head"),
            ("CC_Base_R_Clavicle", "r_clavicle"),
        ] {
            assert_eq!(role_of_name(&roles, name), Some(role), "{name}");
        }
        // Trunk roles are found by structure, so no name singles one out; an unknown
        // word, or a limb word on the wrong side's chain, reads as nothing.
        for name in ["Spine1", "lowerback", "tail", "xyzzy"] {
            assert_eq!(role_of_name(&roles, name), None, "{name}");
        }
    }
}
