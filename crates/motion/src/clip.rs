//! Poses, clips and forward kinematics.

use crate::quat;
use crate::skeleton::Skeleton;
use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// One frame of motion: the root's position and one local rotation per joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// The root joint's translation (in the skeleton's units).
    pub root_position: DVec3,
    /// Each joint's rotation relative to its parent (`parent_from_joint`).
    pub rotations: Vec<DQuat>,
    /// Local translations of joints other than the root that have position channels,
    /// indexed by joint (the root's entry is unused). Empty when no joint but the
    /// root is translated: then every joint sits at its skeleton offset.
    pub translations: Vec<DVec3>,
}

impl Pose {
    /// The rest pose: identity rotations, the root at its offset.
    pub fn rest(skeleton: &Skeleton) -> Pose {
        Pose {
            root_position: skeleton.joints()[0].offset,
            rotations: vec![DQuat::IDENTITY; skeleton.len()],
            translations: if skeleton.has_joint_translations() {
                skeleton.joints().iter().map(|j| j.offset).collect()
            } else {
                Vec::new()
            },
        }
    }

    /// The largest angular change of any joint's local rotation from this pose to
    /// `other` (radians).
    pub fn largest_joint_change(&self, other: &Pose) -> f64 {
        self.rotations
            .iter()
            .zip(&other.rotations)
            .map(|(&p, &q)| quat::angle_between(p, q))
            .fold(0.0, f64::max)
    }

    /// Joint `joint`'s translation from its parent in this pose.
    pub fn local_translation(&self, skeleton: &Skeleton, joint: usize) -> DVec3 {
        if joint == 0 {
            self.root_position
        } else if let Some(t) = self.translations.get(joint) {
            *t
        } else {
            skeleton.joints()[joint].offset
        }
    }

    /// Whether every number in the pose is finite.
    pub fn is_finite(&self) -> bool {
        self.root_position.is_finite()
            && self.rotations.iter().all(|q| q.is_finite())
            && self.translations.iter().all(|t| t.is_finite())
    }
}

/// The largest [`Pose::largest_joint_change`] between consecutive poses of `poses`
/// (radians; 0 for fewer than two poses).
pub fn largest_step(poses: &[Pose]) -> f64 {
    poses
        .windows(2)
        .map(|w| w[0].largest_joint_change(&w[1]))
        .fold(0.0, f64::max)
}

/// A joint's global transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlobalTransform {
    /// `world_from_joint` rotation.
    pub rotation: DQuat,
    /// The joint's position in world space.
    pub position: DVec3,
}

/// Forward kinematics: each joint's global rotation and position, in joint order.
/// `world_from_joint = world_from_parent * translate(local) * rotate(local)`.
pub fn forward_kinematics(skeleton: &Skeleton, pose: &Pose) -> Vec<GlobalTransform> {
    let mut out: Vec<GlobalTransform> = Vec::with_capacity(skeleton.len());
    for (index, joint) in skeleton.joints().iter().enumerate() {
        let local_rotation = pose.rotations[index];
        let local_translation = pose.local_translation(skeleton, index);
        let transform = match joint.parent {
            None => GlobalTransform {
                rotation: local_rotation,
                position: local_translation,
            },
            Some(parent) => {
                let world_from_parent = out[parent];
                GlobalTransform {
                    rotation: world_from_parent.rotation * local_rotation,
                    position: world_from_parent.position
                        + world_from_parent.rotation * local_translation,
                }
            }
        };
        out.push(transform);
    }
    out
}

/// Global joint positions of one pose.
pub fn global_positions(skeleton: &Skeleton, pose: &Pose) -> Vec<DVec3> {
    forward_kinematics(skeleton, pose)
        .into_iter()
        .map(|t| t.position)
        .collect()
}

/// A sequence of poses on one skeleton at a fixed frame time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Clip {
    pub name: String,
    pub skeleton: Skeleton,
    /// Seconds per frame, exactly as the file gave it.
    pub frame_time: f64,
    pub poses: Vec<Pose>,
}

impl Clip {
    pub fn frames(&self) -> usize {
        self.poses.len()
    }

    pub fn fps(&self) -> f64 {
        1.0 / self.frame_time
    }

    pub fn duration_s(&self) -> f64 {
        self.poses.len() as f64 * self.frame_time
    }

    /// Global joint positions of every frame.
    pub fn global_positions(&self) -> Vec<Vec<DVec3>> {
        self.poses
            .iter()
            .map(|pose| global_positions(&self.skeleton, pose))
            .collect()
    }

    /// The body's size in the skeleton's units: the largest vertical extent of the
    /// joints over the clip's frames (a standing figure's height, head to ankle), or
    /// the rest pose's largest extent when the clip has no frames. Tolerances scale by it.
    pub fn body_size(&self) -> f64 {
        let extent = |positions: &[DVec3]| -> f64 {
            let (lo, hi) = positions
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p.y), hi.max(p.y))
                });
            hi - lo
        };
        let from_frames = self
            .poses
            .iter()
            .map(|pose| extent(&global_positions(&self.skeleton, pose)))
            .fold(0.0, f64::max);
        if from_frames > 0.0 {
            return from_frames;
        }
        let rest = global_positions(&self.skeleton, &Pose::rest(&self.skeleton));
        let (lo, hi) = rest.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        (hi - lo).max_element()
    }

    /// The joints other than the root, ordered by how far each turns across the cuts
    /// `cuts` (the sum over the cuts of its rotation from frame `k - 1` to frame `k`),
    /// largest first and ties by index: the joints that the cuts disturb most. A cut
    /// outside `1..frames` is passed over.
    pub fn joints_by_jump_at(&self, cuts: impl IntoIterator<Item = usize>) -> Vec<usize> {
        let joints = self.skeleton.len();
        let mut jump = vec![0.0f64; joints];
        for k in cuts.into_iter().filter(|&k| k >= 1 && k < self.frames()) {
            let (a, b) = (&self.poses[k - 1], &self.poses[k]);
            for (j, total) in jump.iter_mut().enumerate() {
                *total += quat::angle_between(a.rotations[j], b.rotations[j]);
            }
        }
        let mut order: Vec<usize> = (1..joints).collect();
        order.sort_by(|&x, &y| jump[y].total_cmp(&jump[x]).then(x.cmp(&y)));
        order
    }

    /// A joint's Euler angles (degrees) over the clip in its channel order
    /// ([`Joint::euler_order`](crate::Joint::euler_order)), one trace per axis, unwrapped
    /// as [`quat::unwrapped_euler_angles`] does.
    pub fn euler_traces(&self, joint: usize) -> ([quat::Axis; 3], [Vec<f64>; 3]) {
        let order = self.skeleton.joints()[joint].euler_order();
        let mut traces: [Vec<f64>; 3] = Default::default();
        let rotations = self.poses.iter().map(|pose| pose.rotations[joint]);
        for angles in quat::unwrapped_euler_angles(order, rotations) {
            for (trace, angle) in traces.iter_mut().zip(angles) {
                trace.push(angle.to_degrees());
            }
        }
        (order, traces)
    }

    /// Makes each joint's rotations hemisphere-continuous over time.
    pub fn make_rotations_continuous(&mut self) {
        for joint in 0..self.skeleton.len() {
            let mut sequence: Vec<DQuat> = self.poses.iter().map(|p| p.rotations[joint]).collect();
            quat::make_hemisphere_continuous(&mut sequence);
            for (pose, q) in self.poses.iter_mut().zip(sequence) {
                pose.rotations[joint] = q;
            }
        }
    }
}

/// A frame of a clip, given as a frame number from 0 (`120`) or as a time in seconds
/// (`1.5s`, the frame nearest that time). Displayed as written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrameRef {
    Frame(usize),
    Seconds(f64),
}

impl FrameRef {
    /// The frame number at `frame_time` seconds per frame (a time is rounded to the
    /// nearest frame).
    pub fn frame(self, frame_time: f64) -> usize {
        match self {
            FrameRef::Frame(frame) => frame,
            FrameRef::Seconds(seconds) => {
                let frame = (seconds / frame_time).round();
                if frame.is_finite() && frame >= 0.0 {
                    frame.min(usize::MAX as f64) as usize
                } else {
                    usize::MAX
                }
            }
        }
    }

    /// The frame number in `clip`, or an error saying what the clip holds (frames
    /// `0..frames`, end exclusive).
    pub fn frame_in(self, clip: &Clip) -> crate::Result<usize> {
        let frame = self.frame(clip.frame_time);
        if frame < clip.frames() {
            return Ok(frame);
        }
        let what = match self {
            FrameRef::Frame(_) => format!("frame {frame}"),
            FrameRef::Seconds(_) => format!("{self} (frame {frame})"),
        };
        Err(crate::MotionError::Invalid(format!(
            "{what} is past the end of {}: it has {} frames (0..{} end exclusive, {:.3} s)",
            clip.name,
            clip.frames(),
            clip.frames(),
            clip.duration_s()
        )))
    }
}

impl std::fmt::Display for FrameRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FrameRef::Frame(frame) => write!(f, "{frame}"),
            FrameRef::Seconds(seconds) => write!(f, "{seconds}s"),
        }
    }
}

impl std::str::FromStr for FrameRef {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let text = text.trim();
        let expected = || {
            format!("{text:?}: expected a frame number from 0 (e.g. 120) or a time in seconds (e.g. 1.5s)")
        };
        if let Some(seconds) = text.strip_suffix('s') {
            return match seconds.trim().parse::<f64>() {
                Ok(s) if s.is_finite() && s >= 0.0 => Ok(FrameRef::Seconds(s)),
                _ => Err(expected()),
            };
        }
        text.parse::<usize>()
            .map(FrameRef::Frame)
            .map_err(|_| expected())
    }
}

#[cfg(test)]
mod frame_ref_tests {
    use super::FrameRef;

    #[test]
    fn frames_and_seconds_parse_and_resolve() {
        assert_eq!("120".parse(), Ok(FrameRef::Frame(120)));
        assert_eq!("1.5s".parse(), Ok(FrameRef::Seconds(1.5)));
        assert_eq!("1.5s".parse::<FrameRef>().unwrap().frame(1.0 / 120.0), 180);
        assert_eq!("0.04s".parse::<FrameRef>().unwrap().frame(1.0 / 30.0), 1);
        for bad in ["-1", "1.5", "s", "-2s", "NaNs", "infs", "x"] {
            let error = bad.parse::<FrameRef>().unwrap_err();
            assert!(error.contains("1.5s"), "{bad}: {error}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skeleton::{Channel, Joint};

    #[test]
    fn the_joints_a_cut_turns_most_come_first_and_the_root_is_left_aside() {
        let joint = |name: &str, parent| Joint {
            name: String::from(name),
            parent,
            offset: DVec3::Y,
            end_site: None,
            channels: vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation],
        };
        let skeleton = Skeleton::new(vec![
            joint("root", None),
            joint("a", Some(0)),
            joint("b", Some(1)),
            joint("c", Some(2)),
        ])
        .unwrap();
        let turned = |angles: [f64; 4]| Pose {
            rotations: angles.iter().map(|&a| DQuat::from_rotation_x(a)).collect(),
            ..Pose::rest(&skeleton)
        };
        let clip = Clip {
            name: "cut".into(),
            skeleton: skeleton.clone(),
            frame_time: 1.0 / 30.0,
            poses: vec![
                turned([0.0; 4]),
                turned([1.0, 0.2, 0.5, 0.0]),
                turned([1.0, 0.2, 0.5, 0.3]),
            ],
        };
        // Cut 1 turns b most, then a; cut 2 turns c; 0 and 9 are not cuts of 3 frames.
        assert_eq!(clip.joints_by_jump_at([1]), vec![2, 1, 3]);
        assert_eq!(clip.joints_by_jump_at([0, 2, 9]), vec![3, 1, 2]);
        assert_eq!(clip.joints_by_jump_at([1, 2]), vec![2, 3, 1]);
    }
}
