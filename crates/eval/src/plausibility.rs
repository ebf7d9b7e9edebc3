//! Physical plausibility beside accuracy: foot skating, joint-range violations
//! against the training corpus, and the jumps at a transition's two ends.
//!
//! Every threshold scales with the figure's size ([`Clip::body_size`], its height in
//! the skeleton's units), so centimetre and metre skeletons are judged alike.

use choreo_motion::{quat, Clip, Pose, Skeleton};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The foot joints, found by their main-joint role names.
pub const FOOT_ROLES: [&str; 4] = ["l_ankle", "l_toe", "r_ankle", "r_toe"];

/// Thresholds for foot skating, as fractions of the body's height.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SkatingThresholds {
    /// A foot joint is in contact when it is less than this above its floor level
    /// (0.02 of height: 3.4 cm on a 1.7 m figure).
    pub contact_height: f64,
    /// A contact step skates when the joint moves horizontally faster than this, in
    /// heights per second (0.1: 17 cm/s, 5.7 mm a frame at 30 fps, on a 1.7 m figure).
    pub skating_speed: f64,
    /// A foot joint's floor level is this quantile of its height over the whole clip
    /// (0.05), so that ankles and toes each have their own floor.
    pub floor_quantile: f64,
}

impl Default for SkatingThresholds {
    fn default() -> Self {
        SkatingThresholds {
            contact_height: 0.02,
            skating_speed: 0.1,
            floor_quantile: 0.05,
        }
    }
}

/// What foot skating needs to know about one clip: its feet, their floor levels and
/// the thresholds in the clip's units.
#[derive(Debug, Clone, PartialEq)]
pub struct FootContact {
    pub joints: Vec<usize>,
    pub floor: Vec<f64>,
    pub body_size: f64,
    /// Height above the floor level, in the clip's units.
    pub contact_height: f64,
    /// Horizontal distance per frame, in the clip's units.
    pub skating_step: f64,
}

impl FootContact {
    /// Finds the feet by role name; None when the skeleton has none of them.
    pub fn of_clip(clip: &Clip, thresholds: &SkatingThresholds) -> Option<FootContact> {
        let joints: Vec<usize> = FOOT_ROLES
            .iter()
            .filter_map(|name| clip.skeleton.index_of(name))
            .collect();
        if joints.is_empty() || clip.poses.is_empty() {
            return None;
        }
        let positions = clip.global_positions();
        let floor = joints
            .iter()
            .map(|&j| {
                let heights: Vec<f64> = positions.iter().map(|frame| frame[j].y).collect();
                quantile(heights, thresholds.floor_quantile)
            })
            .collect();
        let body_size = clip.body_size();
        Some(FootContact {
            joints,
            floor,
            body_size,
            contact_height: thresholds.contact_height * body_size,
            skating_step: thresholds.skating_speed * body_size * clip.frame_time,
        })
    }
}

/// Foot skating over a run of frames.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Skating {
    /// Frames judged.
    pub frames: usize,
    /// Frames in which at least one foot joint skated.
    pub skating_frames: usize,
    /// The horizontal distance skating foot joints slid, summed, in body heights.
    pub slide: f64,
}

impl Skating {
    pub fn add(&mut self, other: Skating) {
        self.frames += other.frames;
        self.skating_frames += other.skating_frames;
        self.slide += other.slide;
    }

    /// The fraction of frames that skate.
    pub fn fraction(&self) -> f64 {
        ratio(self.skating_frames as f64, self.frames as f64)
    }

    /// Mean slide per frame, in percent of the body's height.
    pub fn slide_percent_per_frame(&self) -> f64 {
        100.0 * ratio(self.slide, self.frames as f64)
    }
}

/// Judges frames 1.. of `positions` (global positions per frame; frame 0 is the one
/// before, A for a transition). A foot joint is in contact at a step when it is below
/// its floor level plus the contact height in both frames of the step; it skates when
/// it then moves horizontally more than the skating step. A frame skates when any
/// foot joint does.
pub fn foot_skating(positions: &[Vec<DVec3>], feet: &FootContact) -> Skating {
    let mut skating = Skating::default();
    for pair in positions.windows(2) {
        let (before, now) = (&pair[0], &pair[1]);
        let mut frame_skates = false;
        for (&joint, &floor) in feet.joints.iter().zip(&feet.floor) {
            let limit = floor + feet.contact_height;
            if before[joint].y < limit && now[joint].y < limit {
                let step = now[joint] - before[joint];
                let horizontal = DVec3::new(step.x, 0.0, step.z).length();
                if horizontal > feet.skating_step {
                    frame_skates = true;
                    skating.slide += horizontal / feet.body_size;
                }
            }
        }
        skating.frames += 1;
        skating.skating_frames += usize::from(frame_skates);
    }
    skating
}

/// The range of each joint's local rotation in the training corpus: per joint, the
/// smallest and largest value of each log-map component (the rotation vector, axis
/// times angle, in the joint's parent frame). The root is not judged: its rotation
/// holds the figure's heading, which has no range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointRanges {
    pub lower: Vec<DVec3>,
    pub upper: Vec<DVec3>,
}

impl JointRanges {
    pub fn from_clips(clips: &[Clip]) -> Option<JointRanges> {
        let joints = clips.first()?.skeleton.len();
        let mut lower = vec![DVec3::splat(f64::INFINITY); joints];
        let mut upper = vec![DVec3::splat(f64::NEG_INFINITY); joints];
        for pose in clips.iter().flat_map(|c| &c.poses) {
            for (j, q) in pose.rotations.iter().enumerate().take(joints) {
                let v = quat::log_map(*q);
                lower[j] = lower[j].min(v);
                upper[j] = upper[j].max(v);
            }
        }
        Some(JointRanges { lower, upper })
    }

    /// How many non-root joints of `pose` lie outside their range, and how many
    /// were judged.
    pub fn violations(&self, pose: &Pose) -> (usize, usize) {
        let mut outside = 0;
        let mut judged = 0;
        for (j, q) in pose.rotations.iter().enumerate().skip(1) {
            let (Some(lo), Some(hi)) = (self.lower.get(j), self.upper.get(j)) else {
                continue;
            };
            let v = quat::log_map(*q);
            judged += 1;
            if v.cmplt(*lo).any() || v.cmpgt(*hi).any() {
                outside += 1;
            }
        }
        (outside, judged)
    }
}

/// Every per-frame angular change of every joint's local rotation, in radians.
pub fn per_frame_changes(clip: &Clip) -> Vec<f64> {
    clip.poses
        .windows(2)
        .flat_map(|pair| {
            pair[0]
                .rotations
                .iter()
                .zip(&pair[1].rotations)
                .map(|(&a, &b)| quat::angle_between(a, b))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The larger of the two jumps at a transition's ends: from A to the first generated
/// frame, and from the last generated frame to B (A to B when n is 0).
pub fn end_jump(start: &Pose, transition: &[Pose], target: &Pose) -> f64 {
    match (transition.first(), transition.last()) {
        (Some(first), Some(last)) => start
            .largest_joint_change(first)
            .max(last.largest_joint_change(target)),
        _ => start.largest_joint_change(target),
    }
}

/// The `q`-quantile (0..=1) of `values` by linear interpolation between order
/// statistics; NaN for no values.
pub fn quantile(mut values: Vec<f64>, q: f64) -> f64 {
    values.retain(|v| v.is_finite());
    choreo_motion::stats::quantile(values, q).unwrap_or(f64::NAN)
}

/// Checks that a method's frames fit the skeleton: the right count, one rotation per
/// joint, translations as the skeleton has them, all finite.
pub fn frames_fit(skeleton: &Skeleton, frames: &[Pose], expected: usize) -> bool {
    let translations = if skeleton.has_joint_translations() {
        skeleton.len()
    } else {
        0
    };
    frames.len() == expected
        && frames.iter().all(|p| {
            p.rotations.len() == skeleton.len()
                && (p.translations.len() == translations || p.translations.is_empty())
                && p.is_finite()
        })
}

fn ratio(numerator: f64, denominator: f64) -> f64 {
    if denominator > 0.0 {
        numerator / denominator
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use choreo_motion::synthetic::{self, walking_clip};
    use glam::DQuat;

    fn feet() -> FootContact {
        FootContact {
            joints: vec![0, 1],
            floor: vec![0.0, 5.0],
            body_size: 100.0,
            contact_height: 2.0,
            skating_step: 0.5,
        }
    }

    #[test]
    fn skating_by_hand() {
        let f = feet();
        // Joint 0 on the floor, joint 1 high in the air (ignored while it moves).
        let frame =
            |x0: f64, x1: f64, y0: f64| vec![DVec3::new(x0, y0, 0.0), DVec3::new(x1, 40.0, 0.0)];
        let still = vec![frame(0.0, 0.0, 1.0); 4];
        assert_eq!(
            foot_skating(&still, &f),
            Skating {
                frames: 3,
                skating_frames: 0,
                slide: 0.0
            }
        );
        // Planted joint 0 slides 1 unit a frame for two of three steps (faster than
        // 0.5): 2/3 of frames skate, slid 2 units = 0.02 heights.
        let sliding = vec![
            frame(0.0, 0.0, 1.0),
            frame(1.0, 9.0, 1.0),
            frame(2.0, 30.0, 1.0),
            frame(2.3, 50.0, 1.0),
        ];
        let s = foot_skating(&sliding, &f);
        assert_eq!((s.frames, s.skating_frames), (3, 2));
        assert!((s.fraction() - 2.0 / 3.0).abs() < 1e-12);
        assert!((s.slide - 0.02).abs() < 1e-12);
        assert!((s.slide_percent_per_frame() - 2.0 / 3.0).abs() < 1e-12);
        // Lifted above floor + 2 in either frame of the step: no contact, no skating.
        let lifted = vec![
            frame(0.0, 0.0, 1.0),
            frame(1.0, 0.0, 2.5),
            frame(2.0, 0.0, 2.5),
        ];
        assert_eq!(foot_skating(&lifted, &f).skating_frames, 0);
    }

    #[test]
    fn feet_found_by_role_and_scaled_by_height() {
        let mut clip = walking_clip(60, 0.0);
        let contact = FootContact::of_clip(&clip, &SkatingThresholds::default()).unwrap();
        assert_eq!(contact.joints.len(), 4);
        // The same motion in metres instead of centimetres gives the same verdicts.
        let positions = clip.global_positions();
        let in_cm = foot_skating(&positions, &contact);
        let mut joints = clip.skeleton.clone().into_joints();
        for joint in &mut joints {
            joint.offset *= 0.01;
        }
        clip.skeleton = Skeleton::new(joints).unwrap();
        for pose in &mut clip.poses {
            pose.root_position *= 0.01;
        }
        let metres = FootContact::of_clip(&clip, &SkatingThresholds::default()).unwrap();
        assert!((metres.contact_height - contact.contact_height * 0.01).abs() < 1e-12);
        let in_m = foot_skating(&clip.global_positions(), &metres);
        assert!(
            in_cm.skating_frames > 0,
            "the synthetic walk has no foot locking: its feet slide"
        );
        assert_eq!(in_cm.skating_frames, in_m.skating_frames);
        assert!((in_cm.slide - in_m.slide).abs() < 1e-9);
    }

    #[test]
    fn ranges_from_the_corpus() {
        let clip = walking_clip(60, 0.3);
        let ranges = JointRanges::from_clips(std::slice::from_ref(&clip)).unwrap();
        for pose in &clip.poses {
            assert_eq!(ranges.violations(pose), (0, 21));
        }
        let mut bent = clip.poses[0].clone();
        let joint = |name: &str| clip.skeleton.index_of(name).unwrap();
        bent.rotations[joint("l_knee")] = DQuat::from_rotation_x(-1.0); // bent backwards
        bent.rotations[joint("l_shoulder")] = DQuat::from_rotation_z(2.0); // raised sideways
        bent.rotations[0] = DQuat::from_rotation_y(3.0); // the heading is never judged
        assert_eq!(ranges.violations(&bent), (2, 21));
    }

    #[test]
    fn end_jumps_by_hand() {
        let skeleton = synthetic::skeleton();
        let a = Pose::rest(&skeleton);
        let mut b = a.clone();
        let (l_elbow, r_elbow) = (
            skeleton.index_of("l_elbow").unwrap(),
            skeleton.index_of("r_elbow").unwrap(),
        );
        b.rotations[l_elbow] = DQuat::from_rotation_x(0.9);
        let mut middle = a.clone();
        middle.rotations[l_elbow] = DQuat::from_rotation_x(0.3);
        middle.rotations[r_elbow] = DQuat::from_rotation_z(-0.2);
        // Start jump 0.3 (elbow), end jump 0.6 (elbow 0.3 -> 0.9; the other elbow 0.2).
        assert!((end_jump(&a, std::slice::from_ref(&middle), &b) - 0.6).abs() < 1e-12);
        // Holding A: no start jump, the whole 0.9 at the end.
        assert!((end_jump(&a, &[a.clone(), a.clone()], &b) - 0.9).abs() < 1e-12);
    }

    #[test]
    fn quantiles_by_hand() {
        assert_eq!(quantile(vec![3.0, 1.0, 2.0, 4.0, 5.0], 0.5), 3.0);
        assert!((quantile(vec![0.0, 10.0], 0.99) - 9.9).abs() < 1e-12);
        assert!(quantile(Vec::new(), 0.5).is_nan());
    }
}
