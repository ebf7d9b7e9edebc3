//! Leg inverse kinematics and foot contacts, shared by the corpus expander and the
//! tweener: the local rotation that gives a joint a wanted world rotation, the swing
//! of a limb towards a point, two-bone IK on any skeleton's hip, knee and ankle, and
//! planted-foot detection on a clip's frames.

use crate::clip::{forward_kinematics, Pose};
use crate::skeleton::Skeleton;
use glam::{DQuat, DVec3};
use std::f64::consts::{PI, TAU};

/// The local rotation of a joint whose parent's world rotation is `parent_world`, so
/// that the joint's world rotation is `wanted_world`.
pub fn local_for_world(parent_world: DQuat, wanted_world: DQuat) -> DQuat {
    (parent_world.inverse() * wanted_world).normalize()
}

/// A joint's local rotation after turning it in the world by the shortest rotation
/// that takes the direction `current` to `wanted`: `parent_world^-1 * swing * world`.
pub fn swing_local(parent_world: DQuat, world: DQuat, current: DVec3, wanted: DVec3) -> DQuat {
    let swing = DQuat::from_rotation_arc(current.normalize(), wanted.normalize());
    (parent_world.inverse() * swing * world).normalize()
}

/// The three joints of a leg, the toe below the ankle where there is one, and the
/// knee's flexion axis where it is known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    pub hip: usize,
    pub knee: usize,
    pub ankle: usize,
    pub toe: Option<usize>,
    /// The knee's flexion axis in the thigh's frame, where known ([`Leg::flexing_as`]):
    /// [`solve_leg`] bends a straight or backward-bent knee that way.
    pub flexion: Option<DVec3>,
}

/// Knee rotations [`Leg::flexing_as`] reads at most.
const FLEXION_SAMPLES: usize = 20_000;

/// The least bend (radians) of a knee rotation that [`Leg::flexing_as`] counts.
const FLEXION_MIN_BEND: f64 = 0.35;

impl Leg {
    /// This leg with the flexion axis its knee bends about in `poses` (a corpus): the
    /// mean direction of the knee's rotation axis, in the thigh's frame, over the poses
    /// (at most 20 000, evenly spaced) whose knee bends at least 20 degrees;
    /// none where fewer than 10 do.
    pub fn flexing_as(self, poses: &[Pose]) -> Leg {
        let stride = poses.len().div_ceil(FLEXION_SAMPLES).max(1);
        let (mut sum, mut count) = (DVec3::ZERO, 0usize);
        for pose in poses.iter().step_by(stride) {
            let q = pose.rotations[self.knee];
            let (axis, angle) = q.to_axis_angle();
            let angle = if angle > PI { angle - TAU } else { angle };
            if angle.abs() >= FLEXION_MIN_BEND {
                sum += axis * angle.signum();
                count += 1;
            }
        }
        let flexion = (count >= 10 && sum.length() > 1e-9).then(|| sum.normalize());
        Leg { flexion, ..self }
    }

    /// The legs of a main-joint skeleton (`l_hip`, `l_knee`, `l_ankle`, `l_toe` and the
    /// right side), each present only if its hip, knee and ankle are a parent chain.
    pub fn main_legs(skeleton: &Skeleton) -> Vec<Leg> {
        ["l_", "r_"]
            .iter()
            .filter_map(|side| {
                let find = |name: &str| skeleton.index_of(&format!("{side}{name}"));
                let (hip, knee, ankle) = (find("hip")?, find("knee")?, find("ankle")?);
                let chain =
                    skeleton.parent(knee) == Some(hip) && skeleton.parent(ankle) == Some(knee);
                let toe = find("toe").filter(|&t| skeleton.parent(t) == Some(ankle));
                chain.then_some(Leg {
                    flexion: None,
                    hip,
                    knee,
                    ankle,
                    toe,
                })
            })
            .collect()
    }
}

/// Two-bone IK: turns the knee (about the leg's own bending axis) and then the hip so
/// that the ankle reaches `target` as nearly as the leg's length allows, and, if
/// `foot_world` is given, sets the ankle's local rotation so that the foot has that
/// world rotation. The rest of the pose is unchanged. A straight knee, or one bent
/// backwards that must bend more, flexes about [`Leg::flexion`] where it is known.
pub fn solve_leg(
    skeleton: &Skeleton,
    pose: &mut Pose,
    leg: Leg,
    target: DVec3,
    foot_world: Option<DQuat>,
) {
    let world = forward_kinematics(skeleton, pose);
    let parent_world = skeleton
        .parent(leg.hip)
        .map_or(DQuat::IDENTITY, |p| world[p].rotation);
    let (hip, knee, ankle) = (
        world[leg.hip].position,
        world[leg.knee].position,
        world[leg.ankle].position,
    );
    let thigh = (knee - hip).length();
    let shin = (ankle - knee).length();
    if thigh < 1e-9 || shin < 1e-9 {
        return;
    }
    let reach = (target - hip).length().clamp(
        (thigh - shin).abs() + 1e-6 * (thigh + shin),
        (thigh + shin) * (1.0 - 1e-6),
    );
    // The knee's interior angle now and the one that puts the ankle at `reach`.
    let to_hip = (hip - knee) / thigh;
    let to_ankle = (ankle - knee) / shin;
    let current = to_hip.dot(to_ankle).clamp(-1.0, 1.0).acos();
    let wanted = knee_interior_for_reach(thigh, shin, reach);
    // A positive turn about `to_hip x to_ankle` takes the shin away from the thigh.
    let own = to_hip.cross(to_ankle);
    let flexion = leg
        .flexion
        .map(|f| world[leg.hip].rotation * f)
        .map(|f| f - to_hip * f.dot(to_hip))
        .filter(|f| f.length() > 1e-6)
        .map(DVec3::normalize);
    let bend = match flexion {
        Some(flexion) => {
            // Straightened in its own plane, then bent by the wanted angle about an axis
            // that is the knee's own where it is clearly bent forwards and turns to its
            // flexion axis as it nears straight or bends backwards: a straight leg's
            // plane is noise, and a knee asked to bend flexes forwards (joint limits
            // would stop one folding the wrong way, leaving the foot short of its target
            // until the knee happened to bend forwards). The result moves continuously
            // with the pose and the target; exact where the knee bends in its flexion
            // plane.
            let forwards = -own;
            let backwards = (-forwards.dot(flexion)).max(0.0);
            let mixed = forwards + flexion * (STRAIGHT_KNEE_SINE + 2.0 * backwards);
            let axis = (mixed - to_hip * mixed.dot(to_hip)).normalize();
            let straighten = if own.length() > 1e-12 {
                DQuat::from_axis_angle(own.normalize(), PI - current)
            } else {
                DQuat::IDENTITY
            };
            DQuat::from_axis_angle(axis, PI - wanted) * straighten
        }
        None => {
            // Without a flexion axis: in the knee's own plane, turning by `wanted -
            // current`; a straight leg about the hip's sideways axis.
            let axis = if own.length() < 1e-9 {
                world[leg.hip].rotation * DVec3::X
            } else {
                own
            };
            DQuat::from_axis_angle(axis.normalize(), wanted - current)
        }
    };
    let knee_world = bend * world[leg.knee].rotation;
    pose.rotations[leg.knee] = local_for_world(world[leg.hip].rotation, knee_world);
    let bent_ankle = knee + bend * (ankle - knee);
    let hip_local = swing_local(
        parent_world,
        world[leg.hip].rotation,
        bent_ankle - hip,
        target - hip,
    );
    pose.rotations[leg.hip] = hip_local;
    if let Some(foot) = foot_world {
        let hip_world = parent_world * hip_local;
        let knee_world = hip_world * pose.rotations[leg.knee];
        pose.rotations[leg.ankle] = local_for_world(knee_world, foot);
    }
}

/// The knee's interior angle (between thigh and shin; pi is straight) that puts the
/// ankle `reach` from the hip, for a thigh and shin of these lengths (reach clamped to
/// what they can span): the law of cosines.
pub fn knee_interior_for_reach(thigh: f64, shin: f64, reach: f64) -> f64 {
    let reach = reach.clamp((thigh - shin).abs(), thigh + shin);
    ((thigh * thigh + shin * shin - reach * reach) / (2.0 * thigh * shin))
        .clamp(-1.0, 1.0)
        .acos()
}

/// The hip's distance to the ankle whose knee is bent by `bend` (radians from
/// straight, pi minus the interior angle): the inverse of [`knee_interior_for_reach`].
pub fn reach_for_knee_bend(thigh: f64, shin: f64, bend: f64) -> f64 {
    (thigh * thigh + shin * shin + 2.0 * thigh * shin * bend.cos())
        .max(0.0)
        .sqrt()
}

/// The bend (as its sine, about 6 degrees) below which [`solve_leg`] turns a knee of
/// known flexion mostly about its flexion axis rather than its own plane's.
const STRAIGHT_KNEE_SINE: f64 = 0.1;

/// Passes of the hip's swing and limit in [`solve_leg_within`].
const LIMITED_HIP_PASSES: usize = 3;

/// As [`solve_leg`], keeping the leg inside joint limits while it solves: `limit(joint,
/// local)` returns the nearest allowed local rotation of the hip, knee or ankle (for
/// instance a clamp into a corpus's range). The knee is bent for the reach and limited;
/// then the hip is swung towards `target` and limited, a few times, each swing from where
/// the limit left it; then the foot is turned to `foot_world` and limited. Where the
/// limits allow it the ankle reaches `target` as [`solve_leg`] puts it; elsewhere the
/// leg reaches as far towards it as they allow, instead of a limit applied afterwards
/// moving the solved foot.
pub fn solve_leg_within(
    skeleton: &Skeleton,
    pose: &mut Pose,
    leg: Leg,
    target: DVec3,
    foot_world: Option<DQuat>,
    limit: impl Fn(usize, DQuat) -> DQuat,
) {
    solve_leg(skeleton, pose, leg, target, None);
    pose.rotations[leg.knee] = limit(leg.knee, pose.rotations[leg.knee]);
    // The rest of the pose is fixed: the hip's parent and position once, the leg's
    // chain from its local rotations after each change.
    let world = forward_kinematics(skeleton, pose);
    let parent_world = skeleton
        .parent(leg.hip)
        .map_or(DQuat::IDENTITY, |p| world[p].rotation);
    let hip = world[leg.hip].position;
    let (to_knee, to_ankle) = (
        pose.local_translation(skeleton, leg.knee),
        pose.local_translation(skeleton, leg.ankle),
    );
    let chain = |pose: &Pose| {
        let hip_world = parent_world * pose.rotations[leg.hip];
        let knee_world = hip_world * pose.rotations[leg.knee];
        let ankle = hip + hip_world * to_knee + knee_world * to_ankle;
        (hip_world, knee_world, ankle)
    };
    for _ in 0..LIMITED_HIP_PASSES {
        let (hip_world, _, ankle) = chain(pose);
        if (ankle - hip).length() < 1e-9 || (target - hip).length() < 1e-9 {
            break;
        }
        let swung = swing_local(parent_world, hip_world, ankle - hip, target - hip);
        pose.rotations[leg.hip] = limit(leg.hip, swung);
    }
    if let Some(foot) = foot_world {
        let (_, knee_world, _) = chain(pose);
        let local = local_for_world(knee_world, foot);
        pose.rotations[leg.ankle] = limit(leg.ankle, local);
    }
}

/// Planted-foot thresholds, as fractions of the body's height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactThresholds {
    /// Highest a foot joint may be above its floor level (default 0.03 body heights).
    pub height: f64,
    /// Fastest a planted foot joint may move horizontally (default 0.25 body heights/s).
    pub speed: f64,
}

impl Default for ContactThresholds {
    fn default() -> Self {
        ContactThresholds {
            height: 0.03,
            speed: 0.25,
        }
    }
}

/// Per frame and leg: whether the foot is planted (its ankle or toe near its floor level,
/// the 5th percentile of its height over the frames, and slow). `positions` are the
/// frames' global joint positions; speeds are backward differences (the first frame's
/// forward).
pub fn planted_feet(
    positions: &[Vec<DVec3>],
    legs: &[Leg],
    frame_time: f64,
    body_height: f64,
    thresholds: ContactThresholds,
) -> Vec<Vec<bool>> {
    let frames = positions.len();
    let mut planted = vec![vec![false; legs.len()]; frames];
    if frames < 2 || frame_time <= 0.0 {
        return planted;
    }
    for (l, leg) in legs.iter().enumerate() {
        let joints: Vec<usize> = std::iter::once(leg.ankle).chain(leg.toe).collect();
        for &joint in &joints {
            let mut heights: Vec<f64> = positions.iter().map(|p| p[joint].y).collect();
            heights.sort_by(f64::total_cmp);
            let floor = heights[((frames - 1) as f64 * 0.05).round() as usize];
            for t in 0..frames {
                let (a, b) = if t == 0 { (0, 1) } else { (t - 1, t) };
                let step = positions[b][joint] - positions[a][joint];
                let speed = step.with_y(0.0).length() / frame_time;
                let low = positions[t][joint].y - floor < thresholds.height * body_height;
                if low && speed < thresholds.speed * body_height {
                    planted[t][l] = true;
                }
            }
        }
    }
    planted
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skeleton::{Channel, Joint};

    fn leg_skeleton() -> Skeleton {
        let joint = |name: &str, parent, offset| Joint {
            name: String::from(name),
            parent,
            offset,
            end_site: None,
            channels: vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation],
        };
        Skeleton::new(vec![
            joint("pelvis", None, DVec3::new(0.0, 90.0, 0.0)),
            joint("l_hip", Some(0), DVec3::new(10.0, 0.0, 0.0)),
            joint("l_knee", Some(1), DVec3::new(0.0, -45.0, 0.0)),
            joint("l_ankle", Some(2), DVec3::new(0.0, -42.0, 0.0)),
            joint("l_toe", Some(3), DVec3::new(0.0, -3.0, 12.0)),
        ])
        .unwrap()
    }

    #[test]
    fn the_ankle_reaches_a_reachable_target_and_the_foot_keeps_its_rotation() {
        let skeleton = leg_skeleton();
        let legs = Leg::main_legs(&skeleton);
        assert_eq!(legs.len(), 1);
        let mut pose = Pose::rest(&skeleton);
        pose.rotations[0] = DQuat::from_rotation_y(0.4) * DQuat::from_rotation_x(0.2);
        pose.rotations[2] = DQuat::from_rotation_x(0.3);
        for target in [
            DVec3::new(15.0, 20.0, 10.0),
            DVec3::new(0.0, 10.0, -20.0),
            DVec3::new(25.0, 30.0, 30.0),
        ] {
            let foot = DQuat::from_rotation_y(0.7);
            let mut solved = pose.clone();
            solve_leg(&skeleton, &mut solved, legs[0], target, Some(foot));
            let world = forward_kinematics(&skeleton, &solved);
            assert!((world[3].position - target).length() < 1e-6, "{target}");
            assert!(world[3].rotation.angle_between(foot) < 1e-6);
            assert_eq!(solved.rotations[0], pose.rotations[0]);
        }
    }

    /// How far the knee stands in front of the hip-ankle line, towards the toes.
    fn knee_in_front(skeleton: &Skeleton, pose: &Pose) -> f64 {
        let world = forward_kinematics(skeleton, pose);
        let (hip, knee, ankle) = (world[1].position, world[2].position, world[3].position);
        let line = (ankle - hip).normalize();
        let off_line = (knee - hip) - line * (knee - hip).dot(line);
        off_line.dot((world[4].position - ankle).with_y(0.0).normalize())
    }

    #[test]
    fn a_straight_or_slightly_hyperextended_knee_asked_to_bend_flexes_the_way_the_corpus_does() {
        let skeleton = leg_skeleton();
        // Forward bending is +x for this leg (the toes point +z), as a corpus of its
        // knee bent 0.4 to 1.2 radians (and a few straight) teaches.
        let corpus: Vec<Pose> = (0..40)
            .map(|k| {
                let mut pose = Pose::rest(&skeleton);
                pose.rotations[2] = DQuat::from_rotation_x(if k < 30 {
                    0.4 + 0.8 * k as f64 / 29.0
                } else {
                    -0.02
                });
                pose
            })
            .collect();
        let leg = Leg::main_legs(&skeleton)[0].flexing_as(&corpus);
        let flexion = leg.flexion.expect("a flexion axis");
        assert!(flexion.x > 0.999, "{flexion}");
        // The limit allows only that, as a corpus's range of the knee would.
        let forward_only = |j: usize, q: DQuat| {
            if j != leg.knee {
                return q;
            }
            let (axis, angle) = q.to_axis_angle();
            DQuat::from_rotation_x((axis.x * angle).clamp(0.0, 2.5))
        };
        for knee in [0.0, -0.03, -0.1] {
            let mut pose = Pose::rest(&skeleton);
            pose.rotations[2] = DQuat::from_rotation_x(knee);
            let world = forward_kinematics(&skeleton, &pose);
            // The ankle raised 20 units: the leg must fold.
            let target = world[3].position + DVec3::Y * 20.0;
            let mut free = pose.clone();
            solve_leg(&skeleton, &mut free, leg, target, None);
            let mut limited = pose.clone();
            solve_leg_within(&skeleton, &mut limited, leg, target, None, forward_only);
            for solved in [&free, &limited] {
                let reached = forward_kinematics(&skeleton, solved)[3].position;
                assert!((reached - target).length() < 1e-6, "knee {knee}: {reached}");
                assert!(knee_in_front(&skeleton, solved) > 5.0, "knee {knee}");
            }
        }
        // The solve moves continuously with the pose: from a knee bent back 0.1 rad to
        // one bent forwards 0.1, the solved knee moves by little at each step.
        let mut last: Option<DVec3> = None;
        for step in 0..=40 {
            let mut pose = Pose::rest(&skeleton);
            pose.rotations[2] = DQuat::from_rotation_x(-0.1 + 0.005 * step as f64);
            let target = forward_kinematics(&skeleton, &Pose::rest(&skeleton))[3].position
                + DVec3::new(0.0, 20.0, 3.0);
            solve_leg(&skeleton, &mut pose, leg, target, None);
            let knee = forward_kinematics(&skeleton, &pose)[2].position;
            if let Some(last) = last {
                assert!(knee.distance(last) < 0.5, "step {step}: {last} -> {knee}");
            }
            last = Some(knee);
        }
        // Without a flexion axis (a corpus whose knee never bends) there is none.
        assert_eq!(
            Leg::main_legs(&skeleton)[0]
                .flexing_as(&corpus[30..])
                .flexion,
            None
        );
    }

    #[test]
    fn an_unreachable_target_stretches_the_leg_towards_it() {
        let skeleton = leg_skeleton();
        let leg = Leg::main_legs(&skeleton)[0];
        let mut pose = Pose::rest(&skeleton);
        let target = DVec3::new(10.0, -200.0, 0.0);
        solve_leg(&skeleton, &mut pose, leg, target, None);
        let world = forward_kinematics(&skeleton, &pose);
        let direction = (world[3].position - world[1].position).normalize();
        assert!(direction.dot((target - world[1].position).normalize()) > 0.9999);
    }

    #[test]
    fn a_limited_leg_stays_within_its_limits_and_matches_the_free_solve_inside_them() {
        let skeleton = leg_skeleton();
        let leg = Leg::main_legs(&skeleton)[0];
        let mut pose = Pose::rest(&skeleton);
        pose.rotations[2] = DQuat::from_rotation_x(0.3);
        let target = DVec3::new(15.0, 20.0, 10.0);
        let foot = DQuat::from_rotation_y(0.7);
        // Limits that allow everything: the free solve.
        let mut free = pose.clone();
        solve_leg(&skeleton, &mut free, leg, target, Some(foot));
        let mut open = pose.clone();
        solve_leg_within(&skeleton, &mut open, leg, target, Some(foot), |_, q| q);
        let world = forward_kinematics(&skeleton, &open);
        assert!((world[3].position - target).length() < 1e-6);
        assert!(world[3].rotation.angle_between(foot) < 1e-6);
        // The knee may bend at most 0.2 radians about x: the leg cannot fold to the
        // target, so it stays at the limit and its ankle comes as near as it allows.
        let knee_limit = 0.2;
        let limit = |joint: usize, q: DQuat| {
            let v = crate::quat::log_map(q);
            if joint != leg.knee || v.length() <= knee_limit {
                return q;
            }
            crate::quat::exp_map(v * (knee_limit / v.length()))
        };
        let mut limited = pose.clone();
        solve_leg_within(&skeleton, &mut limited, leg, target, None, limit);
        let bend = crate::quat::log_map(limited.rotations[leg.knee]).length();
        assert!(bend <= knee_limit + 1e-9, "knee bent {bend}");
        let world = forward_kinematics(&skeleton, &limited);
        let miss = (world[3].position - target).length();
        // The nearest any knee within the limit can come: its reach, 0.2 radians from
        // straight, is longer than the distance to the target.
        let (thigh, shin) = (45.0_f64, 42.0_f64);
        let reach = (thigh * thigh + shin * shin + 2.0 * thigh * shin * knee_limit.cos()).sqrt();
        let nearest = reach - (target - world[1].position).length();
        assert!(
            nearest > 1.0,
            "the target should be inside the limited reach"
        );
        assert!(
            (miss - nearest).abs() < 1e-6,
            "missed by {miss}, the limit allows {nearest}"
        );
        assert!(free.rotations[leg.knee].angle_between(DQuat::IDENTITY) > knee_limit);
    }

    #[test]
    fn a_still_low_foot_is_planted_and_a_moving_one_is_not() {
        let skeleton = leg_skeleton();
        let leg = Leg::main_legs(&skeleton)[0];
        let positions: Vec<Vec<DVec3>> = (0..40)
            .map(|t| {
                let x = if t < 20 { 0.0 } else { 3.0 * (t - 20) as f64 };
                let mut frame = vec![DVec3::ZERO; 5];
                frame[3] = DVec3::new(x, 8.0, 0.0);
                frame[4] = DVec3::new(x, 2.0, 12.0);
                frame
            })
            .collect();
        let planted = planted_feet(&positions, &[leg], 1.0 / 30.0, 170.0, Default::default());
        assert!(planted[..20].iter().all(|p| p[0]));
        assert!(planted[21..].iter().all(|p| !p[0]));
    }
}
