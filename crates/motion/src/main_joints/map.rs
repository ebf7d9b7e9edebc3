//! Finding the main joints of a skeleton by name and by the tree's structure, and the
//! names those joints go by.

use super::{Side, MAIN_JOINTS};
use crate::clip::{forward_kinematics, Pose};
use crate::error::{MotionError, Result};
use crate::skeleton::Skeleton;

/// How a joint name reads once normalised: its side and its body-part word (rig
/// prefixes like `CC_Base_`, `mixamorig:`, `Bip01`, side markers and trailing
/// numbers removed; camelCase split; lowercase): `CC_Base_L_Thigh` is (left,
/// `thigh`), `mixamorig:LeftUpLeg` (left, `upleg`), `UpperLeg_L` (left, `upperleg`),
/// `lfemur` (left, `femur`), `lcollar` (left, `collar`), `lShldr` (left, `shldr`),
/// `CC_Base_Spine01` (centre, `spine`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NormalisedName {
    pub side: Side,
    pub part: String,
}

/// Words of rig conventions that say nothing about the body part.
const RIG_WORDS: [&str; 11] = [
    "cc",
    "base",
    "bip",
    "biped",
    "mixamorig",
    "def",
    "jnt",
    "joint",
    "bone",
    "bn",
    "sk",
];

/// Words that may end a name without saying anything about the body part.
const TRAILING_RIG_WORDS: [&str; 4] = ["jnt", "joint", "bone", "bn"];

/// Paired body-part words that name no limb role. With the limb roles' synonyms
/// ([`LEG`], [`ARM`]) they are the words a side may be glued to without a separator:
/// CMU's ASF `lfemur`, MakeHuman's `lcollar` and `rbuttock`, all-lowercase `leftfoot`.
const OTHER_PAIRED_PARTS: [&str; 4] = ["hipjoint", "buttock", "fingers", "thumb"];

fn is_paired_part(word: &str) -> bool {
    OTHER_PAIRED_PARTS.contains(&word)
        || LEG
            .iter()
            .chain(&ARM)
            .any(|(_, synonyms)| synonyms.iter().any(|&(synonym, _)| synonym == word))
}

/// Splits a name into lowercase words at separators, camelCase humps and
/// letter-digit boundaries; namespaces (`mixamorig:`) and paths (`a|b`) are cut off.
fn words(name: &str) -> Vec<String> {
    let last = name.rsplit([':', '|']).next().unwrap_or(name);
    let chars: Vec<char> = last.chars().collect();
    let mut out = Vec::new();
    let mut current = String::new();
    for (index, &c) in chars.iter().enumerate() {
        if !c.is_ascii_alphanumeric() {
            if !current.is_empty() {
                out.push(std::mem::take(&mut current));
            }
            continue;
        }
        // The previous character as written (`current` holds it lowercased).
        let previous = (!current.is_empty()).then(|| chars[index - 1]);
        if let Some(previous) = previous {
            let next_is_lower = chars.get(index + 1).is_some_and(|n| n.is_ascii_lowercase());
            let boundary = (previous.is_ascii_lowercase() && c.is_ascii_uppercase())
                || (previous.is_ascii_alphabetic() && c.is_ascii_digit())
                || (previous.is_ascii_digit() && c.is_ascii_alphabetic())
                || (previous.is_ascii_uppercase() && c.is_ascii_uppercase() && next_is_lower);
            if boundary {
                out.push(std::mem::take(&mut current));
            }
        }
        current.push(c.to_ascii_lowercase());
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// Normalises a joint name: see [`NormalisedName`].
pub fn normalise_name(name: &str) -> NormalisedName {
    let mut words = words(name);
    // Rig prefixes (and their numbers, `Bip01`) lead; `joint`/`bone` may trail.
    let leading = words
        .iter()
        .scan(false, |after_rig_word, word| {
            let is_number = word.chars().all(|c| c.is_ascii_digit());
            let is_rig = RIG_WORDS.contains(&word.as_str()) || (is_number && *after_rig_word);
            *after_rig_word = is_rig;
            is_rig.then_some(())
        })
        .count();
    words.drain(..leading);
    while words
        .last()
        .is_some_and(|w| TRAILING_RIG_WORDS.contains(&w.as_str()))
    {
        words.pop();
    }
    let mut side = Side::Centre;
    let mut kept: Vec<String> = Vec::new();
    for word in words {
        match word.as_str() {
            "l" | "left" => side = Side::Left,
            "r" | "right" => side = Side::Right,
            _ => kept.push(word),
        }
    }
    while kept
        .last()
        .is_some_and(|w| w.chars().all(|c| c.is_ascii_digit()))
    {
        kept.pop();
    }
    let mut part = kept.concat();
    if side == Side::Centre {
        // A side glued to a paired body-part word: `lfemur`, `lcollar`, `leftfoot`;
        // not `lowerback` or `leg`, whose rest is no such word.
        let glued = [
            ("left", Side::Left),
            ("right", Side::Right),
            ("l", Side::Left),
            ("r", Side::Right),
        ];
        if let Some((rest, glued_side)) = glued.iter().find_map(|&(prefix, glued_side)| {
            let rest = part.strip_prefix(prefix)?;
            is_paired_part(rest).then(|| (rest.to_string(), glued_side))
        }) {
            side = glued_side;
            part = rest;
        }
    }
    NormalisedName { side, part }
}

/// Part words of each limb role, with a preference (0 best): a name that could be
/// two roles (`shoulder`: a clavicle in Mixamo and Bandai Namco, an upper arm in
/// some rigs, MakeHuman's `lshoulder` below `lcollar`) is settled by the chain it sits
/// in. DAZ and Poser call the upper arm `Shldr`; DAZ Genesis splits upper arm, forearm
/// and thigh into a `Bend` bone and a `Twist` bone below it (the bend plays the role).
const LEG: [(&str, &[(&str, u32)]); 4] = [
    (
        "hip",
        &[
            ("thigh", 0),
            ("thighbend", 0),
            ("upleg", 0),
            ("upperleg", 0),
            ("femur", 0),
            ("hip", 1),
            ("leg", 2),
        ],
    ),
    (
        "knee",
        &[
            ("knee", 0),
            ("calf", 0),
            ("shin", 0),
            ("lowerleg", 0),
            ("lowleg", 0),
            ("loleg", 0),
            ("tibia", 0),
            ("leg", 1),
        ],
    ),
    ("ankle", &[("foot", 0), ("ankle", 0)]),
    (
        "toe",
        &[
            ("toebase", 0),
            ("toe", 0),
            ("toes", 0),
            ("ball", 0),
            ("forefoot", 1),
            // Kinect's `FootLeft` below `AnkleLeft`; a foot with no ankle above it
            // stays the ankle (a toe role fills no more than an ankle role would).
            ("foot", 2),
        ],
    ),
];

const ARM: [(&str, &[(&str, u32)]); 4] = [
    (
        "clavicle",
        &[
            ("clavicle", 0),
            ("collar", 0),
            ("collarbone", 0),
            ("shoulder", 1),
        ],
    ),
    (
        "shoulder",
        &[
            ("upperarm", 0),
            ("uparm", 0),
            ("shldr", 0),
            ("shldrbend", 0),
            ("humerus", 0),
            ("arm", 1),
            ("shoulder", 2),
        ],
    ),
    (
        "elbow",
        &[
            ("forearm", 0),
            ("forearmbend", 0),
            ("lowerarm", 0),
            ("lowarm", 0),
            ("loarm", 0),
            ("elbow", 0),
            ("radius", 0),
            ("ulna", 1),
        ],
    ),
    ("wrist", &[("wrist", 0), ("hand", 1)]),
];

/// The role of each limb that not every body has (the toe; the clavicle): a chain
/// that leaves it empty but fills the others beats one that fills it instead of one
/// of them. So Kinect's `ShoulderLeft` directly above `ElbowLeft` is the upper arm,
/// not a clavicle.
const LEG_EXTRA: usize = 3;
const ARM_EXTRA: usize = 0;

const HEAD: &[(&str, u32)] = &[("head", 0), ("skull", 1)];

/// Finds the main joints of a skeleton: each role of [`MAIN_JOINTS`] the skeleton
/// has, with the joint that plays it, in role order.
///
/// - Limbs by name: on each side, the chains hip-knee-ankle-toe and
///   clavicle-shoulder-elbow-wrist are the assignment of candidate joints (by their
///   [`normalise_name`] part word) that fills the most roles, each an ancestor of
///   the next, then prefers the better synonyms. The head is the topmost `head`.
/// - The trunk by structure: the pelvis is the lowest common ancestor of the hips,
///   the head and the arms; the chest is that of the arms and the head; the joints
///   between pelvis and chest are the spine and spine1, those between chest and head
///   the neck (without a head, the topmost centre `neck` below the chest). Where
///   there are more joints than roles, zero-length or rotation-free joints are
///   dropped first (their drop costs nothing), then the keeping order is first, last,
///   second, ...
pub fn main_joint_map(skeleton: &Skeleton) -> Result<Vec<(&'static str, usize)>> {
    let names: Vec<NormalisedName> = skeleton
        .joints()
        .iter()
        .map(|j| normalise_name(&j.name))
        .collect();
    let depth = skeleton.depths();
    let mut found: Vec<(&'static str, usize)> = Vec::new();

    let head = (0..skeleton.len())
        .filter_map(|j| {
            let preference = preference_of(&names[j], Side::Centre, HEAD)?;
            Some((preference, depth[j], j))
        })
        .min()
        .map(|(_, _, j)| j);

    let mut limbs = Vec::new();
    for (side, prefix) in [(Side::Left, "l_"), (Side::Right, "r_")] {
        let leg = assign_chain(skeleton, &names, side, &LEG, LEG_EXTRA);
        let arm = assign_chain(skeleton, &names, side, &ARM, ARM_EXTRA);
        limbs.push((prefix, leg, arm));
    }
    let arm_tops: Vec<usize> = limbs
        .iter()
        .filter_map(|(_, _, arm)| arm.iter().flatten().next().copied())
        .collect();
    let leg_tops: Vec<usize> = limbs
        .iter()
        .filter_map(|(_, leg, _)| leg.iter().flatten().next().copied())
        .collect();
    let mut anchors: Vec<usize> = leg_tops.iter().chain(&arm_tops).copied().collect();
    anchors.extend(head);
    if anchors.is_empty() {
        return Err(MotionError::Invalid(
            "no main joint recognised by name (expected names like Hips, Head, LeftUpLeg, \
             lfemur, UpperArm_L)"
                .into(),
        ));
    }
    let pelvis = if anchors.len() >= 2 {
        skeleton.common_ancestor(&anchors).unwrap_or(0)
    } else {
        0
    };
    if anchors.contains(&pelvis) && anchors.len() >= 2 {
        return Err(MotionError::Invalid(format!(
            "joint '{}' is both a limb or head joint and the common ancestor of the others; \
             the skeleton's structure is not a body's",
            skeleton.joints()[pelvis].name
        )));
    }
    let mut chest_anchors = arm_tops.clone();
    chest_anchors.extend(head);
    let chest = if !arm_tops.is_empty() {
        skeleton.common_ancestor(&chest_anchors).filter(|&c| {
            c != pelvis && skeleton.is_ancestor(pelvis, c) && !chest_anchors.contains(&c)
        })
    } else {
        None
    };

    found.push(("pelvis", pelvis));
    let trunk_top = chest.or(head);
    if let Some(top) = trunk_top {
        let between = skeleton.path_between(pelvis, top);
        let (spine_path, neck_path) = match (chest, head) {
            (Some(chest), Some(head)) => (between, skeleton.path_between(chest, head)),
            // No head (a neck ending in an End Site, as in three.js's pirouette.bvh):
            // the topmost centre `neck` below the chest is the neck.
            (Some(chest), None) => {
                let neck = (0..skeleton.len())
                    .filter(|&j| {
                        names[j].side == Side::Centre
                            && names[j].part == "neck"
                            && skeleton.is_ancestor(chest, j)
                    })
                    .min_by_key(|&j| (depth[j], j));
                (between, neck.into_iter().collect())
            }
            // No arms: the last joint below the head is the neck.
            (None, _) => {
                let mut spine = between;
                let neck: Vec<usize> = spine.pop().into_iter().collect();
                (spine, neck)
            }
        };
        let spine = select_kept(skeleton, &spine_path, 2);
        for (role, joint) in ["spine", "spine1"].into_iter().zip(spine) {
            found.push((role, joint));
        }
        if let Some(chest) = chest {
            found.push(("chest", chest));
        }
        if let Some(&neck) = select_kept(skeleton, &neck_path, 1).first() {
            found.push(("neck", neck));
        }
    }
    if let Some(head) = head {
        found.push(("head", head));
    }
    for (prefix, leg, arm) in &limbs {
        let arm_roles = ARM.iter().map(|(role, _)| *role).zip(arm);
        let leg_roles = LEG.iter().map(|(role, _)| *role).zip(leg);
        for (role, joint) in arm_roles.chain(leg_roles) {
            if let (Some(joint), Some(role)) = (joint, role_name(prefix, role)) {
                found.push((role, *joint));
            }
        }
    }
    // Role order, and a joint plays one role at most (the first).
    let mut ordered: Vec<(&'static str, usize)> = Vec::new();
    for role in MAIN_JOINTS.iter() {
        if let Some(&(name, joint)) = found.iter().find(|(name, _)| *name == role.name) {
            if ordered.iter().all(|&(_, j)| j != joint) {
                ordered.push((name, joint));
            }
        }
    }
    Ok(ordered)
}

/// The main-joint role a joint named `name` would play in `skeleton`, a skeleton
/// whose joints go by their roles (as a model keeps them): CMU's `rtibia` and
/// Mixamo's `RightLeg` read as `r_knee`. It is the role whose joint, renamed `name`,
/// [`main_joint_map`] still finds in that role, among the roles it finds by name (a
/// trunk role, found by the tree's structure, would take any name); of several (a
/// bare `RightLeg` fits the thigh or the shin), the one whose synonym list ranks the
/// name best (Mixamo's `RightLeg` is the shin). `None` when no role reads so, or
/// when `skeleton` has no main joints.
pub fn role_of_name(skeleton: &Skeleton, name: &str) -> Option<&'static str> {
    let renamed = |joint: usize, to: &str| {
        let mut joints = skeleton.joints().to_vec();
        joints[joint].name = to.to_string();
        Skeleton::new(joints).ok()
    };
    let plays = |skeleton: Option<Skeleton>, joint: usize, role: &str| {
        skeleton
            .and_then(|s| main_joint_map(&s).ok())
            .is_some_and(|map| map.iter().any(|&(r, j)| r == role && j == joint))
    };
    // A name no rule reads: the roles that keep their joint under it are found by
    // structure, not by name.
    const NAMELESS: &str = "zzzz";
    main_joint_map(skeleton)
        .ok()?
        .into_iter()
        .filter(|&(role, joint)| !plays(renamed(joint, NAMELESS), joint, role))
        .filter(|&(role, joint)| plays(renamed(joint, name), joint, role))
        .min_by_key(|&(role, _)| synonym_rank(role, name))
        .map(|(role, _)| role)
}

/// How well `name` reads as `role` (`l_knee`): its part word's preference among the
/// role's synonyms (0 best), `u32::MAX` for a word the role does not list.
fn synonym_rank(role: &str, name: &str) -> u32 {
    let part = normalise_name(name).part;
    let limb_role = role.strip_prefix("l_").or(role.strip_prefix("r_"));
    let synonyms: &[(&str, u32)] = match limb_role {
        Some(limb_role) => LEG
            .iter()
            .chain(&ARM)
            .find(|(r, _)| *r == limb_role)
            .map_or(&[], |(_, synonyms)| *synonyms),
        None if role == "head" => HEAD,
        None => &[],
    };
    synonyms
        .iter()
        .find(|(word, _)| *word == part)
        .map_or(u32::MAX, |&(_, preference)| preference)
}

/// The canonical role `l_knee` for prefix `l_` and limb role `knee`.
pub(crate) fn role_name(prefix: &str, role: &str) -> Option<&'static str> {
    let full = format!("{prefix}{role}");
    MAIN_JOINTS
        .iter()
        .map(|r| r.name)
        .find(|name| *name == full)
}

fn preference_of(name: &NormalisedName, side: Side, synonyms: &[(&str, u32)]) -> Option<u32> {
    if name.side != side {
        return None;
    }
    synonyms
        .iter()
        .find(|(word, _)| *word == name.part)
        .map(|&(_, preference)| preference)
}

/// The best assignment of one limb's roles (proximal first) to joints on `side`:
/// each assigned joint an ancestor of the next; most roles filled, then most roles
/// filled other than `extra` (the toe, the clavicle), then the best preferences,
/// then the joints nearest the root.
fn assign_chain(
    skeleton: &Skeleton,
    names: &[NormalisedName],
    side: Side,
    roles: &[(&str, &[(&str, u32)])],
    extra: usize,
) -> Vec<Option<usize>> {
    let candidates: Vec<Vec<(usize, u32)>> = roles
        .iter()
        .map(|(_, synonyms)| {
            (0..skeleton.len())
                .filter_map(|j| preference_of(&names[j], side, synonyms).map(|p| (j, p)))
                .collect()
        })
        .collect();
    // Score: (roles filled, roles other than `extra` filled, -(sum of preferences),
    // -(sum of indices)); larger is better.
    type Score = (usize, usize, i64, i64);
    #[allow(clippy::too_many_arguments)]
    fn search(
        skeleton: &Skeleton,
        candidates: &[Vec<(usize, u32)>],
        extra: usize,
        role: usize,
        above: Option<usize>,
        chosen: &mut Vec<Option<usize>>,
        best: &mut Option<(Score, Vec<Option<usize>>)>,
        score: Score,
    ) {
        if role == candidates.len() {
            if best.as_ref().is_none_or(|(b, _)| score > *b) {
                *best = Some((score, chosen.clone()));
            }
            return;
        }
        chosen.push(None);
        search(
            skeleton,
            candidates,
            extra,
            role + 1,
            above,
            chosen,
            best,
            score,
        );
        chosen.pop();
        for &(joint, preference) in &candidates[role] {
            if above.is_some_and(|a| !skeleton.is_ancestor(a, joint)) {
                continue;
            }
            chosen.push(Some(joint));
            let next = (
                score.0 + 1,
                score.1 + usize::from(role != extra),
                score.2 - i64::from(preference),
                score.3 - joint as i64,
            );
            search(
                skeleton,
                candidates,
                extra,
                role + 1,
                Some(joint),
                chosen,
                best,
                next,
            );
            chosen.pop();
        }
    }
    let mut best = None;
    search(
        skeleton,
        &candidates,
        extra,
        0,
        None,
        &mut Vec::new(),
        &mut best,
        (0, 0, 0, 0),
    );
    best.map_or_else(|| vec![None; roles.len()], |(_, chosen)| chosen)
}

/// Picks at most `slots` joints of a trunk path to keep, in path order. Joints whose
/// drop costs nothing (no rotation channels, or the next joint on the path sits at
/// their position) go first; then the keeping order is first, last, second, ...
fn select_kept(skeleton: &Skeleton, path: &[usize], slots: usize) -> Vec<usize> {
    if path.len() <= slots {
        return path.to_vec();
    }
    let rest = forward_kinematics(skeleton, &Pose::rest(skeleton));
    let extent = rest
        .iter()
        .map(|t| (t.position - rest[0].position).length())
        .fold(0.0, f64::max);
    let children = skeleton.children();
    let is_free = |joint: usize| {
        let no_rotation = !skeleton.joints()[joint]
            .channels
            .iter()
            .any(|c| c.is_rotation());
        let next_at_same_place = children[joint]
            .iter()
            .all(|&c| skeleton.joints()[c].offset.length() <= 1e-6 * extent);
        no_rotation || next_at_same_place
    };
    let mut keeping_order: Vec<usize> = Vec::with_capacity(path.len());
    let (mut low, mut high) = (0, path.len() - 1);
    while low <= high {
        keeping_order.push(low);
        if high != low {
            keeping_order.push(high);
        }
        low += 1;
        if high == 0 {
            break;
        }
        high -= 1;
    }
    let mut chosen: Vec<usize> = keeping_order
        .iter()
        .copied()
        .filter(|&i| !is_free(path[i]))
        .chain(keeping_order.iter().copied().filter(|&i| is_free(path[i])))
        .take(slots)
        .collect();
    chosen.sort_unstable();
    chosen.into_iter().map(|i| path[i]).collect()
}
