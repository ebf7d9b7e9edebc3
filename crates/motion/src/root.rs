//! The root's path on the floor across a cut: where a run of motion recorded
//! elsewhere on the stage continues from.
//!
//! Y is up and the floor is the XZ plane. The body's place and facing are those of its
//! centre: the first joint from the root where the skeleton branches (the root itself in
//! most files; the hips under a static root joint in Bandai Namco's). A run that starts at a cut is moved rigidly on
//! the floor, turned about the vertical and translated, as motion graphs align clips
//! (Kovar, Gleicher and Pighin 2002): its first frame is placed one step on from the
//! last frame before the cut, facing the way that frame faced turned by one step of
//! heading. A step (of position and of heading) is the mean of the steps just before
//! the cut and just after it, each averaged over up to [`STEP_FRAMES`] frames, so the
//! body travels and turns across the cut as fast as it did on either side. Heights,
//! leans and every other joint are kept: only the floor placement changes.
//!
//! The rule is idempotent: a clip already continued at its cuts is left as it is, so
//! `choreo vary` then `choreo smooth --map` do not move a run twice.
//!
//! ```
//! use choreo_motion::root::{continue_runs, BodyCentre};
//! use choreo_motion::{Clip, Joint, Pose, Skeleton};
//! use glam::DVec3;
//!
//! let skeleton = Skeleton::new(vec![Joint {
//!     name: "hips".into(), parent: None, offset: DVec3::ZERO, channels: Vec::new(), end_site: None,
//! }]).unwrap();
//! // Walking along +x one unit a frame; the second run was recorded 100 units away.
//! let mut poses: Vec<Pose> = (0..6).map(|f| {
//!     let mut pose = Pose::rest(&skeleton);
//!     pose.root_position = DVec3::new(f as f64 + if f >= 3 { 100.0 } else { 0.0 }, 90.0, 0.0);
//!     pose
//! }).collect();
//! continue_runs(&skeleton, &mut poses, &[3]);
//! let x: Vec<f64> = poses.iter().map(|p| p.root_position.x).collect();
//! assert!(x.iter().zip(0..).all(|(x, f)| (x - f as f64).abs() < 1e-9), "{x:?}");
//! assert_eq!(BodyCentre::of(&skeleton).placement(&poses[5]).position.x, 5.0);
//! ```

use crate::clip::Pose;
use crate::skeleton::Skeleton;
use glam::{DQuat, DVec2, DVec3};
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};
use std::fmt;
use std::str::FromStr;

/// The most frames on each side of a cut that a step is averaged over.
pub const STEP_FRAMES: usize = 4;

/// Where the root of a run goes after a cut.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RootPath {
    /// Each run continues on the floor from where the previous one ended (the module
    /// documentation gives the rule).
    #[default]
    Continue,
    /// The source's stage positions and facings, as recorded (a run may jump).
    Recorded,
}

impl RootPath {
    pub const ALL: [RootPath; 2] = [RootPath::Continue, RootPath::Recorded];

    pub fn name(self) -> &'static str {
        match self {
            RootPath::Continue => "continue",
            RootPath::Recorded => "recorded",
        }
    }

    /// Applies the rule to `poses` on `skeleton` cut at `cuts` (frames where a run starts).
    pub fn apply(self, skeleton: &Skeleton, poses: &mut [Pose], cuts: &[usize]) {
        if self == RootPath::Continue {
            continue_runs(skeleton, poses, cuts);
        }
    }
}

impl fmt::Display for RootPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for RootPath {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        RootPath::ALL
            .into_iter()
            .find(|path| path.name() == text)
            .ok_or_else(|| format!("{text:?}: expected continue or recorded"))
    }
}

/// Where a figure stands on the floor (the root's x and z) and which way it faces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorPlacement {
    pub position: DVec2,
    /// Radians about +Y (see [`heading`]).
    pub heading: f64,
}

/// The joints from the root down to the body's centre (see the module documentation).
#[derive(Debug, Clone)]
pub struct BodyCentre<'a> {
    skeleton: &'a Skeleton,
    chain: Vec<usize>,
}

impl<'a> BodyCentre<'a> {
    pub fn of(skeleton: &'a Skeleton) -> BodyCentre<'a> {
        let children = skeleton.children();
        let mut chain = vec![0];
        while let [only] = children[chain[chain.len() - 1]][..] {
            chain.push(only);
        }
        if chain.len() > 1 && children[chain[chain.len() - 1]].is_empty() {
            chain.truncate(1); // a plain chain of joints: its root is the centre
        }
        BodyCentre { skeleton, chain }
    }

    /// The centre joint's index.
    pub fn joint(&self) -> usize {
        self.chain[self.chain.len() - 1]
    }

    /// The joints above the centre that are a rig's nodes, not the body: all of them
    /// where the centre has position channels of its own, so that it moves freely under
    /// them (Bandai Namco's `joint_Root`, which stays on the floor at the origin while
    /// the hips travel); none otherwise. A figure leaves them out: a bone drawn from
    /// such a node to the hips would stretch across the stage.
    pub fn rig_nodes(&self) -> &[usize] {
        let centre = self.joint();
        if self.skeleton.joints()[centre].has_position_channels() {
            &self.chain[..self.chain.len() - 1]
        } else {
            &[]
        }
    }

    /// Where the body stands and faces in `pose`.
    pub fn placement(&self, pose: &Pose) -> FloorPlacement {
        let mut position = pose.root_position;
        let mut rotation = pose.rotations[0];
        for &joint in &self.chain[1..] {
            position += rotation * pose.local_translation(self.skeleton, joint);
            rotation *= pose.rotations[joint];
        }
        FloorPlacement {
            position: on_floor(position),
            heading: heading(rotation),
        }
    }

    /// The mean step of position and of heading over `poses` (consecutive frames), or
    /// `None` for fewer than two.
    fn mean_step(&self, poses: &[Pose]) -> Option<(DVec2, f64)> {
        if poses.len() < 2 {
            return None;
        }
        let placements: Vec<FloorPlacement> = poses.iter().map(|p| self.placement(p)).collect();
        let steps = (poses.len() - 1) as f64;
        let turning: f64 = placements
            .windows(2)
            .map(|pair| wrap(pair[1].heading - pair[0].heading))
            .sum();
        Some((
            (placements[placements.len() - 1].position - placements[0].position) / steps,
            turning / steps,
        ))
    }

    /// Moves `poses` rigidly on the floor so that the first stands at `placement`: the
    /// whole body turned about the vertical through its first centre by the
    /// difference of headings, and translated; heights and every joint's own rotation
    /// below the root kept.
    pub fn place_on_floor(&self, poses: &mut [Pose], placement: FloorPlacement) {
        let Some(first) = poses.first().map(|p| self.placement(p)) else {
            return;
        };
        let angle = wrap(placement.heading - first.heading);
        let yaw = DQuat::from_rotation_y(angle);
        for pose in poses {
            let moved =
                placement.position + turn(on_floor(pose.root_position) - first.position, angle);
            pose.root_position = DVec3::new(moved.x, pose.root_position.y, moved.y);
            pose.rotations[0] = (yaw * pose.rotations[0]).normalize();
        }
    }
}

/// The facing of a root rotation about the vertical: the angle about +Y of the root's
/// local +Z projected on the floor (its local +X turned a quarter, when +Z is nearly
/// vertical). Turning a rotation by `a` about +Y adds `a` to its heading.
pub fn heading(rotation: DQuat) -> f64 {
    let forward = rotation * DVec3::Z;
    if forward.x.hypot(forward.z) > 0.3 {
        return forward.x.atan2(forward.z);
    }
    let side = rotation * DVec3::X;
    wrap(side.x.atan2(side.z) - PI / 2.0)
}

/// An angle in (-pi, pi].
fn wrap(angle: f64) -> f64 {
    let wrapped = angle.rem_euclid(TAU);
    if wrapped > PI {
        wrapped - TAU
    } else {
        wrapped
    }
}

fn on_floor(position: DVec3) -> DVec2 {
    DVec2::new(position.x, position.z)
}

/// `v` turned by `angle` about +Y, on the floor's (x, z).
fn turn(v: DVec2, angle: f64) -> DVec2 {
    let (sin, cos) = angle.sin_cos();
    DVec2::new(v.x * cos + v.y * sin, -v.x * sin + v.y * cos)
}

/// Continues each run of `poses` that starts at a frame of `cuts` from where the
/// previous run ended (see the module documentation). Cuts at frame 0 or past the end
/// are ignored; the first run stays where it was recorded.
pub fn continue_runs(skeleton: &Skeleton, poses: &mut [Pose], cuts: &[usize]) {
    let body = BodyCentre::of(skeleton);
    let mut cuts: Vec<usize> = cuts
        .iter()
        .copied()
        .filter(|&c| c > 0 && c < poses.len())
        .collect();
    cuts.sort_unstable();
    cuts.dedup();
    for (i, &start) in cuts.iter().enumerate() {
        let end = cuts.get(i + 1).copied().unwrap_or(poses.len());
        let before = body.mean_step(&poses[start.saturating_sub(STEP_FRAMES + 1)..start]);
        let after = body.mean_step(&poses[start..end.min(start + STEP_FRAMES + 1)]);
        let last = body.placement(&poses[start - 1]);
        let first = body.placement(&poses[start]);
        let turning = match (before, after) {
            (Some((_, b)), Some((_, a))) => 0.5 * (b + a),
            (Some((_, t)), None) | (None, Some((_, t))) => t,
            (None, None) => 0.0,
        };
        let heading = wrap(last.heading + turning);
        // The run's own first step, turned the way the run is about to be turned.
        let angle = heading - first.heading;
        let step = match (before, after) {
            (Some((b, _)), Some((a, _))) => 0.5 * (b + turn(a, angle)),
            (Some((b, _)), None) => b,
            (None, Some((a, _))) => turn(a, angle),
            (None, None) => DVec2::ZERO,
        };
        body.place_on_floor(
            &mut poses[start..end],
            FloorPlacement {
                position: last.position + step,
                heading,
            },
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skeleton::{Joint, Skeleton};

    fn skeleton() -> Skeleton {
        Skeleton::new(vec![Joint {
            name: "hips".into(),
            parent: None,
            offset: DVec3::ZERO,
            channels: Vec::new(),
            end_site: None,
        }])
        .unwrap()
    }

    /// A root walking a circle of `radius`, facing along it, `turn` radians a frame.
    fn circle(frames: usize, radius: f64, turn_per_frame: f64, phase: f64) -> Vec<Pose> {
        let skeleton = skeleton();
        (0..frames)
            .map(|f| {
                let a = phase + f as f64 * turn_per_frame;
                let mut pose = Pose::rest(&skeleton);
                pose.root_position = DVec3::new(radius * a.sin(), 95.0, radius * a.cos());
                pose.rotations[0] =
                    DQuat::from_rotation_y(a + PI / 2.0) * DQuat::from_rotation_x(0.2);
                pose
            })
            .collect()
    }

    #[test]
    fn headings_add_under_a_turn_about_the_vertical() {
        for q in [
            DQuat::IDENTITY,
            DQuat::from_rotation_x(0.4) * DQuat::from_rotation_z(-0.3),
            DQuat::from_rotation_x(1.5),
        ] {
            for a in [-2.5, 0.3, 3.0] {
                let turned = heading(DQuat::from_rotation_y(a) * q);
                assert!(wrap(turned - heading(q) - a).abs() < 1e-9, "{q} {a}");
            }
        }
    }

    #[test]
    fn a_run_recorded_elsewhere_continues_the_path_it_cuts_into() {
        // One circle, cut at 20; the second run is the same circle turned and moved.
        let truth = circle(40, 200.0, 0.02, 0.0);
        let mut cut = truth.clone();
        let skeleton = skeleton();
        BodyCentre::of(&skeleton).place_on_floor(
            &mut cut[20..],
            FloorPlacement {
                position: DVec2::new(-500.0, 300.0),
                heading: 1.0,
            },
        );
        continue_runs(&skeleton, &mut cut, &[20]);
        // Exact but for the chord of a step averaged over frames of a curve.
        for (a, b) in cut.iter().zip(&truth) {
            assert!((a.root_position - b.root_position).length() < 0.05);
            assert!(a.rotations[0].angle_between(b.rotations[0]) < 1e-6);
        }
    }

    #[test]
    fn continuing_twice_is_continuing_once_and_heights_are_kept() {
        let mut poses = circle(30, 150.0, 0.03, 0.0);
        for (k, pose) in poses.iter_mut().enumerate().skip(10) {
            pose.root_position += DVec3::new(80.0 * (k / 10) as f64, 0.0, -40.0);
            pose.root_position.y += k as f64;
        }
        let heights: Vec<f64> = poses.iter().map(|p| p.root_position.y).collect();
        let skeleton = skeleton();
        let mut once = poses.clone();
        continue_runs(&skeleton, &mut once, &[10, 20, 0, 99]);
        let mut twice = once.clone();
        continue_runs(&skeleton, &mut twice, &[10, 20]);
        for (a, b) in once.iter().zip(&twice) {
            assert!((a.root_position - b.root_position).length() < 1e-6);
        }
        assert!(once
            .iter()
            .zip(&heights)
            .all(|(p, h)| p.root_position.y == *h));
        assert_ne!(once, poses);
        let mut recorded = poses.clone();
        RootPath::Recorded.apply(&skeleton, &mut recorded, &[10, 20]);
        assert_eq!(recorded, poses);
    }

    #[test]
    fn one_frame_runs_and_a_cut_after_the_first_frame() {
        let mut poses = circle(6, 100.0, 0.05, 0.0);
        poses[1].root_position.x += 1000.0;
        poses[2].root_position.z -= 1000.0;
        continue_runs(&skeleton(), &mut poses, &[1, 2, 3]);
        for pair in poses.windows(2) {
            assert!((pair[1].root_position - pair[0].root_position).length() < 10.0);
        }
    }

    #[test]
    fn a_root_above_hips_that_move_freely_is_a_rig_node() {
        use crate::skeleton::Channel::*;
        let joint = |name: &str, parent: Option<usize>, free: bool| Joint {
            name: name.into(),
            parent,
            offset: DVec3::ZERO,
            channels: if free {
                vec![
                    Xposition, Yposition, Zposition, Zrotation, Xrotation, Yrotation,
                ]
            } else {
                vec![Zrotation, Xrotation, Yrotation]
            },
            end_site: None,
        };
        let layout = |hips_free: bool| {
            Skeleton::new(vec![
                joint("joint_Root", None, true),
                joint("Hips", Some(0), hips_free),
                joint("LeftUpLeg", Some(1), false),
                joint("RightUpLeg", Some(1), false),
            ])
            .unwrap()
        };
        // Bandai Namco's: the hips translated under a root on the floor.
        assert_eq!(BodyCentre::of(&layout(true)).rig_nodes(), &[0]);
        // A pelvis under the root that only turns is part of the body.
        assert!(BodyCentre::of(&layout(false)).rig_nodes().is_empty());
        // A root that branches is the centre: nothing above it.
        let branching = Skeleton::new(vec![
            joint("Hips", None, true),
            joint("LeftUpLeg", Some(0), false),
            joint("RightUpLeg", Some(0), false),
        ])
        .unwrap();
        assert!(BodyCentre::of(&branching).rig_nodes().is_empty());
    }

    #[test]
    fn a_static_root_joint_carries_the_hips_that_travel() {
        // Bandai Namco's layout: joint_Root at the origin, the hips translated under it.
        let joint = |name: &str, parent: Option<usize>| Joint {
            name: name.into(),
            parent,
            offset: DVec3::ZERO,
            channels: Vec::new(),
            end_site: None,
        };
        let skeleton = Skeleton::new(vec![
            joint("joint_Root", None),
            joint("Hips", Some(0)),
            joint("LeftUpLeg", Some(1)),
            joint("RightUpLeg", Some(1)),
        ])
        .unwrap();
        let body = BodyCentre::of(&skeleton);
        assert_eq!(body.joint(), 1);
        let mut poses: Vec<Pose> = (0..8)
            .map(|f| {
                let mut pose = Pose::rest(&skeleton);
                pose.translations = vec![DVec3::ZERO; 4];
                let jump = if f >= 4 { 300.0 } else { 0.0 };
                pose.translations[1] = DVec3::new(2.0 * f as f64 + jump, 90.0, jump);
                pose
            })
            .collect();
        continue_runs(&skeleton, &mut poses, &[4]);
        let x: Vec<f64> = poses.iter().map(|p| body.placement(p).position.x).collect();
        for (f, x) in x.iter().enumerate() {
            assert!((x - 2.0 * f as f64).abs() < 1e-9, "{x:?}");
        }
        assert!(poses
            .iter()
            .all(|p| body.placement(p).position.y.abs() < 1e-9));
    }

    #[test]
    fn names_read_back() {
        for path in RootPath::ALL {
            assert_eq!(path.name().parse::<RootPath>(), Ok(path));
        }
        assert!("teleport".parse::<RootPath>().is_err());
    }
}
