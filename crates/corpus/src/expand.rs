//! Expanding a piece into a clip at 30 frames a second.
//!
//! 1. The steps become keyframes (the `keyframes` module): each beat's postures, its
//!    time, facing, contacts and weight, a little perturbed by a seeded generator.
//! 2. The frames between two keyframes ease in and out (a half cosine) from the pose
//!    actually reached at the first to the keyframe's angles at the second.
//! 3. Each frame is placed on the floor. A foot planted at both ends of an interval
//!    keeps its ball (the toe joint) where it was put down and its sole's heading; the
//!    foot and leg solver (the `legs` module) sets its ankle and toe so the sole stays
//!    flat (or on demi-pointe: the heel lifts about the ball), and its hip and knee by
//!    two-bone inverse kinematics so the ankle reaches the planted foot. The root goes
//!    where the planted feet put it (weighted by the weight), lowered if a leg could not
//!    reach; jumps between contacts follow a ballistic arc (height g T^2 / 8 for a
//!    flight of T seconds); jumps between one root estimate and another when the feet
//!    change decay away in 0.12 s. A turn on one planted foot pivots the body about its
//!    ball. Free feet are kept above the floor, and pointed feet (tendu) touch it.

// Legs are indexed 0 (left) and 1 (right) across several parallel arrays.
#![allow(clippy::needless_range_loop)]

use crate::anatomy::{angles_from_quat, quat_from_angles, root_quat, Angles};
use crate::error::CorpusError;
use crate::keyframes::{keyframes, Keyframe};
use crate::legs::{foot_rotation, yaw_of, Solver, FLOOR_ANKLE, FLOOR_BALL, FLOOR_TIP};
use crate::skeleton::{ballet_skeleton, BALL_HEIGHT, FOOT, LEGS, SHIN, THIGH};
use crate::vocabulary::{Contact, Corpus, Piece};
use choreo_motion::{forward_kinematics, Clip};
use glam::{DQuat, DVec3};

/// Frames per second of the expanded clips.
pub const FPS: f64 = 30.0;
/// The corpus's keyframe rate: one posture every third frame.
pub const POSTURE_RATE: f64 = 10.0;
/// Gravity, cm/s^2.
const GRAVITY: f64 = 981.0;
/// How fast a jump in the root's estimate decays, seconds.
const ROOT_SETTLE: f64 = 0.12;

/// The default seed of the corpus build.
pub const DEFAULT_SEED: u64 = 1998;

/// A piece's clip, with what the expansion knows about it.
#[derive(Debug, Clone)]
pub struct ExpandedPiece {
    pub clip: Clip,
    /// For each frame, whether the left and the right foot are planted.
    pub planted: Vec<[bool; 2]>,
    /// The piece's length in counts.
    pub counts: f64,
    /// Keyframe times, seconds.
    pub keyframe_times: Vec<f64>,
}

/// Postures sampled at [`POSTURE_RATE`]: the clip's frames every `FPS / POSTURE_RATE`.
pub fn posture_count(clip: &Clip) -> usize {
    let stride = (FPS / POSTURE_RATE).round() as usize;
    clip.frames().div_ceil(stride)
}

fn ease(u: f64) -> f64 {
    0.5 - 0.5 * (std::f64::consts::PI * u.clamp(0.0, 1.0)).cos()
}

fn lerp_angles(a: &[Angles; 22], b: &[Angles; 22], s: f64) -> [Angles; 22] {
    let mut out = *a;
    for (o, (x, y)) in out.iter_mut().zip(a.iter().zip(b)) {
        for axis in 0..3 {
            o[axis] = x[axis] + (y[axis] - x[axis]) * s;
        }
    }
    out
}

/// Where a planted foot is: its ball (toe joint) and its sole's heading.
#[derive(Debug, Clone, Copy)]
struct Spot {
    ball: DVec3,
    yaw: f64,
    facing: f64,
}

#[derive(Debug, Clone, Copy)]
struct Flight {
    start: f64,
    end: f64,
    from: DVec3,
    to: DVec3,
}

/// One solved frame.
#[derive(Debug, Clone)]
struct Solved {
    root: DVec3,
    rotations: Vec<DQuat>,
}

impl Solver {
    /// Local rotations from angles. Hip angles are taken relative to a level pelvis:
    /// the pelvis's tilt is taken out of them, so that tipping the pelvis (a forward
    /// bend, an arabesque) leaves the legs where the legs posture puts them.
    fn rotations(&self, angles: &[Angles; 22], facing: f64) -> Vec<DQuat> {
        let untilt = pelvis_tilt(angles[0]).inverse();
        (0..22)
            .map(|j| match j {
                0 => root_quat(facing, angles[0]),
                14 | 18 => untilt * quat_from_angles(j, angles[j]),
                _ => quat_from_angles(j, angles[j]),
            })
            .collect()
    }
}

struct Interval<'a> {
    start: &'a Keyframe,
    end: &'a Keyframe,
    start_angles: [Angles; 22],
    spots: [Option<Spot>; 2],
    flight: Option<Flight>,
    offset: DVec3,
}

impl Solver {
    /// The pose at time `t` within an interval, and the root before settling.
    fn solve(&self, interval: &Interval, t: f64) -> (Solved, DVec3) {
        let (a, b) = (interval.start, interval.end);
        let u = if b.time > a.time {
            ((t - a.time) / (b.time - a.time)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let s = ease(u);
        let angles = lerp_angles(&interval.start_angles, &b.angles, s);
        let facing = a.facing + (b.facing - a.facing) * s;
        let mut rotations = self.rotations(&angles, facing);
        let planted_count = interval.spots.iter().flatten().count();
        let mut targets = [None; 2];
        for leg in 0..2 {
            if let Some(spot) = interval.spots[leg] {
                let heel = a.contact[leg].heel_lift()
                    + (b.contact[leg].heel_lift() - a.contact[leg].heel_lift()) * s;
                let yaw = if planted_count == 1 {
                    spot.yaw + facing - spot.facing
                } else {
                    spot.yaw
                };
                self.set_foot(&mut rotations, leg, yaw, heel);
                targets[leg] = Some((spot.ball, foot_rotation(yaw, heel), yaw, heel));
            }
        }
        let weight_right = a.weight_right + (b.weight_right - a.weight_right) * s;
        let raw = if let Some(flight) = interval.flight {
            let span = (flight.end - flight.start).max(1e-9);
            let f = ((t - flight.start) / span).clamp(0.0, 1.0);
            let height = GRAVITY * span * span / 8.0;
            flight.from + (flight.to - flight.from) * f + DVec3::Y * (4.0 * height * f * (1.0 - f))
        } else {
            let at_origin = forward_kinematics(&self.skeleton, &self.pose(DVec3::ZERO, &rotations));
            let mut sum = DVec3::ZERO;
            let mut total = 0.0;
            for leg in 0..2 {
                if let Some((ball, ..)) = targets[leg] {
                    let w = if leg == 1 {
                        weight_right
                    } else {
                        1.0 - weight_right
                    }
                    .max(1e-3);
                    sum += (ball - at_origin[LEGS[leg].toe].position) * w;
                    total += w;
                }
            }
            sum / total
        };
        // A jump in the root's estimate decays; in the air it is gone by the interval's
        // end, so that a landing comes down where the flight put it.
        let settle = if interval.flight.is_some() {
            1.0 - u
        } else {
            (-(t - a.time) / ROOT_SETTLE).exp()
        };
        let mut root = raw + interval.offset * settle;
        // Lower the body where a planted leg could not reach its foot.
        let reach = THIGH + SHIN - 0.002;
        for leg in 0..2 {
            if let Some((ball, foot, ..)) = targets[leg] {
                let ankle = ball - foot * FOOT;
                let v =
                    ankle - (root + rotations[0] * self.skeleton.joints()[LEGS[leg].hip].offset);
                let horizontal = v.x * v.x + v.z * v.z;
                if v.length() > reach && horizontal < reach * reach {
                    root.y -= -v.y - (reach * reach - horizontal).sqrt();
                }
            }
        }
        for leg in 0..2 {
            if let Some((ball, foot, yaw, heel)) = targets[leg] {
                self.reach(root, &mut rotations, leg, ball - foot * FOOT);
                self.set_foot(&mut rotations, leg, yaw, heel);
            }
        }
        // Free feet stay above the floor; pointed feet touch it.
        for leg in 0..2 {
            if targets[leg].is_some() {
                continue;
            }
            // Landing feet come down where the flight puts them, flexing so that a
            // pointed foot does not dig into the floor before it is flat.
            let landing = interval.flight.is_some() && b.contact[leg].is_planted();
            let touching = interval.flight.is_none()
                && a.contact[leg] == Contact::Point
                && b.contact[leg] == Contact::Point;
            let mut flexed = false;
            for _ in 0..3 {
                let points = self.foot_points(root, &rotations, leg);
                let (deficit, which) = self.floor_deficit(root, &rotations, leg);
                if touching && which == 2 {
                    if deficit.abs() < 1e-3 {
                        break;
                    }
                    self.lift_leg(root, &mut rotations, leg, points[2], FLOOR_TIP);
                } else if deficit > 1e-3 {
                    let limit = [FLOOR_ANKLE, FLOOR_BALL, FLOOR_TIP][which];
                    if landing {
                        if which > 0 && !flexed {
                            flexed = true;
                            self.flex_foot(&mut rotations, leg, points[0], points[which], limit);
                        } else {
                            break;
                        }
                    } else if which > 0 && points[0].y > FLOOR_ANKLE && !flexed {
                        flexed = true;
                        // A foot passing under the body (through first position) flexes
                        // at the ankle rather than swinging the leg aside.
                        self.flex_foot(&mut rotations, leg, points[0], points[which], limit);
                    } else {
                        self.lift_leg(root, &mut rotations, leg, points[which], limit);
                    }
                } else {
                    break;
                }
            }
        }
        (Solved { root, rotations }, raw)
    }
}

/// The pelvis's tilt without the facing.
fn pelvis_tilt(pelvis: Angles) -> DQuat {
    quat_from_angles(0, [pelvis[0], pelvis[1], 0.0])
}

/// The angles of solved local rotations (hips relative to a level pelvis).
fn angles_of(rotations: &[DQuat], facing: f64) -> [Angles; 22] {
    let mut out = [[0.0; 3]; 22];
    let tilt = crate::anatomy::root_angles(rotations[0]);
    // The root's yaw less the facing, wrapped: the pelvis's own small rotation.
    out[0] = [
        tilt[0],
        tilt[1],
        (tilt[2] - facing + 540.0).rem_euclid(360.0) - 180.0,
    ];
    let level = pelvis_tilt(out[0]);
    for (joint, value) in out.iter_mut().enumerate().skip(1) {
        *value = match joint {
            14 | 18 => angles_from_quat(joint, level * rotations[joint]),
            _ => angles_from_quat(joint, rotations[joint]),
        };
    }
    out
}

/// Expands one piece of a corpus into a clip at 30 fps.
pub fn expand_piece(
    corpus: &Corpus,
    piece: &Piece,
    seed: u64,
) -> Result<ExpandedPiece, CorpusError> {
    let (mut keys, counts) = keyframes(corpus, piece, seed)?;
    let skeleton = ballet_skeleton();
    let solver = Solver {
        skeleton: skeleton.clone(),
    };
    let invalid = |label: &str, message: String| CorpusError::Invalid {
        path: corpus.folder.join(crate::vocabulary::PIECES_FILE),
        context: format!("piece '{}', {label}", piece.name),
        message,
    };
    // Planted feet at each keyframe get the ankle and toe that keep the sole on the
    // floor, so that the frames ease towards the pose they will reach.
    for key in keys.iter_mut() {
        let mut rotations = solver.rotations(&key.angles, key.facing);
        for leg in 0..2 {
            if key.contact[leg].is_planted() {
                let l = LEGS[leg];
                // The sole's heading follows the shin and the ankle's own rotation,
                // not the pointed foot's (which may point straight down).
                let ankle_turn = quat_from_angles(l.ankle, [0.0, 0.0, key.angles[l.ankle][2]]);
                let heading = rotations[0] * rotations[l.hip] * rotations[l.knee] * ankle_turn;
                solver.set_foot(
                    &mut rotations,
                    leg,
                    yaw_of(heading),
                    key.contact[leg].heel_lift(),
                );
                for joint in [l.ankle, l.toe] {
                    key.angles[joint] = angles_from_quat(joint, rotations[joint]);
                }
            }
        }
    }
    let planted_through = |k: usize, leg: usize| {
        keys[k].contact[leg].is_planted() && keys[k + 1].contact[leg].is_planted()
    };
    let total_time = keys.last().map_or(0.0, |k| k.time);
    let frame_count = (total_time * FPS).round() as usize + 1;
    let mut poses = Vec::with_capacity(frame_count);
    let mut planted_frames = Vec::with_capacity(frame_count);

    // The start: planted feet on the floor at the origin.
    let first = &keys[0];
    let mut start_root = {
        let rotations = solver.rotations(&first.angles, first.facing);
        let world = forward_kinematics(&skeleton, &solver.pose(DVec3::ZERO, &rotations));
        let lowest = (0..2)
            .filter(|&leg| first.contact[leg].is_planted())
            .map(|leg| world[LEGS[leg].toe].position.y)
            .fold(f64::INFINITY, f64::min);
        if !lowest.is_finite() {
            return Err(invalid(
                "the start",
                "a piece starts standing on at least one foot".into(),
            ));
        }
        DVec3::new(0.0, BALL_HEIGHT - lowest, 0.0)
    };
    let mut start_angles = first.angles;
    let mut start_rotations = solver.rotations(&first.angles, first.facing);
    let mut spots: [Option<Spot>; 2] = [None; 2];
    let mut flight: Option<Flight> = None;
    let mut next_frame = 0usize;
    for k in 0..keys.len() - 1 {
        let (a, b) = (&keys[k], &keys[k + 1]);
        let world = forward_kinematics(&skeleton, &solver.pose(start_root, &start_rotations));
        let mut new_spots = [None; 2];
        for (leg, new_spot) in new_spots.iter_mut().enumerate() {
            if planted_through(k, leg) {
                *new_spot = Some(match spots[leg] {
                    Some(spot) => spot,
                    None => {
                        let ball = world[LEGS[leg].toe].position;
                        if (ball.y - BALL_HEIGHT).abs() > 3.0 {
                            return Err(invalid(
                                &a.label,
                                format!("a foot is put down {:.0} cm off the floor; the legs postures disagree", ball.y - BALL_HEIGHT),
                            ));
                        }
                        Spot {
                            ball: DVec3::new(ball.x, BALL_HEIGHT, ball.z),
                            yaw: yaw_of(world[LEGS[leg].toe].rotation),
                            facing: a.facing,
                        }
                    }
                });
            }
        }
        spots = new_spots;
        let planted_count = spots.iter().flatten().count();
        if planted_count == 2 && (b.facing - a.facing).abs() > 1e-9 {
            return Err(invalid(
                &b.label,
                "turns on both feet would slide a foot; turn on one foot or in the air".into(),
            ));
        }
        if planted_count > 0 {
            flight = None;
        } else if flight.is_none() {
            // A new flight: find the landing and its root.
            let landing =
                (k + 1..keys.len() - 1).find(|&j| (0..2).any(|leg| planted_through(j, leg)));
            let Some(landing) = landing else {
                return Err(invalid(
                    &b.label,
                    "expected the piece to end standing on a foot".into(),
                ));
            };
            let span = keys[landing].time - a.time;
            if span > 0.7 {
                return Err(invalid(
                    &b.label,
                    format!("a flight of {span:.2} s is longer than a dancer's jump (0.7 s)"),
                ));
            }
            let land = &keys[landing];
            let rotations = solver.rotations(&land.angles, land.facing);
            let world = forward_kinematics(&skeleton, &solver.pose(DVec3::ZERO, &rotations));
            let lowest = (0..2)
                .filter(|&leg| planted_through(landing, leg))
                .map(|leg| world[LEGS[leg].toe].position.y)
                .fold(f64::INFINITY, f64::min);
            let heading = DQuat::from_rotation_y(land.facing.to_radians());
            let travel = heading * DVec3::new(land.travel.x, 0.0, land.travel.y);
            // The landing feet's centre lands `travel` from the take-off feet's centre.
            let centre = |world: &[choreo_motion::GlobalTransform], legs: Vec<usize>| {
                let count = legs.len() as f64;
                let sum: DVec3 = legs.iter().map(|&leg| world[LEGS[leg].toe].position).sum();
                (count > 0.0).then(|| sum / count)
            };
            let take_off_world =
                forward_kinematics(&skeleton, &solver.pose(start_root, &start_rotations));
            let take_off = centre(
                &take_off_world,
                (0..2).filter(|&leg| a.contact[leg].is_planted()).collect(),
            );
            let landing_feet = centre(
                &world,
                (0..2)
                    .filter(|&leg| planted_through(landing, leg))
                    .collect(),
            );
            let to = match (take_off, landing_feet) {
                (Some(from_feet), Some(to_feet)) => from_feet + travel - to_feet,
                _ => start_root + travel,
            };
            flight = Some(Flight {
                start: a.time,
                end: land.time,
                from: start_root,
                to: DVec3::new(to.x, BALL_HEIGHT - lowest, to.z),
            });
        }
        let mut interval = Interval {
            start: a,
            end: b,
            start_angles,
            spots,
            flight,
            offset: DVec3::ZERO,
        };
        let (_, raw_start) = solver.solve(&interval, a.time);
        interval.offset = start_root - raw_start;
        let end_time = b.time;
        let last = k + 2 == keys.len();
        while next_frame < frame_count {
            let t = next_frame as f64 / FPS;
            if t >= end_time && !last {
                break;
            }
            let (solved, _) = solver.solve(&interval, t.min(end_time));
            poses.push(solver.pose(solved.root, &solved.rotations));
            planted_frames.push([spots[0].is_some(), spots[1].is_some()]);
            next_frame += 1;
        }
        let (end, _) = solver.solve(&interval, end_time);
        // The authored pose must not ask a planted foot to move.
        for leg in 0..2 {
            if let Some(spot) = spots[leg] {
                let authored = solver.rotations(&b.angles, b.facing);
                let free = forward_kinematics(&skeleton, &solver.pose(end.root, &authored));
                let drift = (free[LEGS[leg].toe].position - spot.ball).length();
                if drift > 12.0 {
                    return Err(invalid(
                        &b.label,
                        format!("the postures move a planted foot by {drift:.0} cm; lift or point it first"),
                    ));
                }
            }
        }
        start_root = end.root;
        start_angles = angles_of(&end.rotations, b.facing);
        start_rotations = end.rotations;
    }
    let mut clip = Clip {
        name: piece.name.clone(),
        skeleton,
        frame_time: 1.0 / FPS,
        poses,
    };
    clip.make_rotations_continuous();
    Ok(ExpandedPiece {
        clip,
        planted: planted_frames,
        counts,
        keyframe_times: keys.iter().map(|k| k.time).collect(),
    })
}

/// Expands every piece of a corpus, in the order of its pieces file.
pub fn expand_corpus(corpus: &Corpus, seed: u64) -> Result<Vec<ExpandedPiece>, CorpusError> {
    corpus
        .pieces
        .iter()
        .map(|piece| expand_piece(corpus, piece, seed))
        .collect()
}

/// One piece's BVH file, ready to write.
#[derive(Debug, Clone, PartialEq)]
pub struct BvhFile {
    /// `NAME.bvh`, from the piece's name.
    pub file_name: String,
    pub text: String,
    pub duration_s: f64,
    pub postures: usize,
}

/// Every piece of a corpus as BVH text (through `choreo_motion::bvh::write_bvh`).
pub fn bvh_files(corpus: &Corpus, seed: u64) -> Result<Vec<BvhFile>, CorpusError> {
    Ok(expand_corpus(corpus, seed)?
        .into_iter()
        .map(|piece| BvhFile {
            file_name: format!("{}.bvh", piece.clip.name),
            text: choreo_motion::bvh::write_bvh(&piece.clip),
            duration_s: piece.clip.duration_s(),
            postures: posture_count(&piece.clip),
        })
        .collect())
}
