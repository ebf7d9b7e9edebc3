//! Skeletons: a tree of joints, each with an offset from its parent and the BVH
//! channels that animate it.

use crate::quat::{self, Axis};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The most a bone's rest direction may differ between two skeletons of one topology
/// for one's rotations to be played on the other, in degrees.
pub const MAX_REST_DIFFERENCE_DEG: f64 = 15.0;

/// One animated degree of freedom of a joint, as BVH names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Channel {
    Xposition,
    Yposition,
    Zposition,
    Xrotation,
    Yrotation,
    Zrotation,
}

impl Channel {
    /// The BVH spelling, `Xposition` ... `Zrotation`.
    pub fn bvh_name(self) -> &'static str {
        match self {
            Channel::Xposition => "Xposition",
            Channel::Yposition => "Yposition",
            Channel::Zposition => "Zposition",
            Channel::Xrotation => "Xrotation",
            Channel::Yrotation => "Yrotation",
            Channel::Zrotation => "Zrotation",
        }
    }

    /// Parses a BVH channel name (case-insensitive).
    pub fn from_bvh_name(name: &str) -> Option<Channel> {
        match name.to_ascii_lowercase().as_str() {
            "xposition" => Some(Channel::Xposition),
            "yposition" => Some(Channel::Yposition),
            "zposition" => Some(Channel::Zposition),
            "xrotation" => Some(Channel::Xrotation),
            "yrotation" => Some(Channel::Yrotation),
            "zrotation" => Some(Channel::Zrotation),
            _ => None,
        }
    }

    pub fn is_rotation(self) -> bool {
        matches!(
            self,
            Channel::Xrotation | Channel::Yrotation | Channel::Zrotation
        )
    }

    pub fn is_position(self) -> bool {
        !self.is_rotation()
    }

    /// The axis the channel moves or turns along.
    pub fn axis(self) -> Axis {
        match self {
            Channel::Xposition | Channel::Xrotation => Axis::X,
            Channel::Yposition | Channel::Yrotation => Axis::Y,
            Channel::Zposition | Channel::Zrotation => Axis::Z,
        }
    }
}

/// A joint of a skeleton.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    pub name: String,
    /// Index of the parent joint; `None` for the root. Parents come before children.
    pub parent: Option<usize>,
    /// Translation from the parent joint in the parent's frame, at rest.
    pub offset: DVec3,
    /// The BVH channels in file order. Rotation channels compose in this order
    /// (intrinsic): `Zrotation Xrotation Yrotation` is `Rz * Rx * Ry`.
    pub channels: Vec<Channel>,
    /// The `End Site` offset of a leaf, if the file gave one.
    pub end_site: Option<DVec3>,
}

impl Joint {
    pub fn has_position_channels(&self) -> bool {
        self.channels.iter().any(|c| c.is_position())
    }

    /// The axes of the rotation channels, in order.
    pub fn rotation_order(&self) -> Vec<Axis> {
        self.channels
            .iter()
            .filter(|c| c.is_rotation())
            .map(|c| c.axis())
            .collect()
    }

    /// The axes of the joint's three rotation channels in order, or Z, X, Y (the BVH
    /// convention, [`quat::ZXY`](crate::quat::ZXY)) when it has not three distinct ones.
    pub fn euler_order(&self) -> [Axis; 3] {
        match self.rotation_order()[..] {
            [a, b, c] if a != b && b != c && a != c => [a, b, c],
            _ => quat::ZXY,
        }
    }
}

/// Why a list of joints is not a skeleton.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SkeletonError {
    #[error("a skeleton needs at least one joint")]
    NoJoints,
    #[error("joint 0 '{0}' must be the root")]
    FirstIsNotRoot(String),
    #[error("joint '{0}' has no parent; a skeleton has one root")]
    SecondRoot(String),
    #[error("joint '{0}' comes before its parent")]
    ChildBeforeParent(String),
    #[error("joint '{0}' has a non-finite offset")]
    NonFiniteOffset(String),
}

/// A tree of joints stored parents-first: `joints()[j].parent < j` for every non-root
/// `j`, one root at index 0, finite offsets. Built by [`Skeleton::new`], which checks
/// this; deserialising checks it the same way.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SkeletonFile")]
pub struct Skeleton {
    joints: Vec<Joint>,
}

/// A skeleton as it is written, before [`Skeleton::new`]'s checks.
#[derive(Deserialize)]
struct SkeletonFile {
    joints: Vec<Joint>,
}

/// A deserialised skeleton that fails [`Skeleton::new`]'s checks.
#[derive(Debug, thiserror::Error)]
#[error("a skeleton with parents first: {0}")]
pub struct SkeletonFileError(#[from] SkeletonError);

impl TryFrom<SkeletonFile> for Skeleton {
    type Error = SkeletonFileError;

    fn try_from(file: SkeletonFile) -> Result<Self, Self::Error> {
        Ok(Skeleton::new(file.joints)?)
    }
}

impl Skeleton {
    /// Builds a skeleton, checking that there is exactly one root at index 0, that
    /// every parent precedes its child and that every offset is finite.
    pub fn new(joints: Vec<Joint>) -> Result<Skeleton, SkeletonError> {
        if joints.is_empty() {
            return Err(SkeletonError::NoJoints);
        }
        for (index, joint) in joints.iter().enumerate() {
            let name = || joint.name.clone();
            match (index, joint.parent) {
                (0, None) => {}
                (0, Some(_)) => return Err(SkeletonError::FirstIsNotRoot(name())),
                (_, None) => return Err(SkeletonError::SecondRoot(name())),
                (_, Some(parent)) if parent >= index => {
                    return Err(SkeletonError::ChildBeforeParent(name()))
                }
                _ => {}
            }
            if !joint.offset.is_finite() {
                return Err(SkeletonError::NonFiniteOffset(name()));
            }
        }
        Ok(Skeleton { joints })
    }

    /// A skeleton that a reader of this crate built parents-first, one root, finite
    /// offsets (the ASF reader, which orders its bones depth first).
    pub(crate) fn from_parents_first(joints: Vec<Joint>) -> Skeleton {
        Skeleton { joints }
    }

    /// The joints, parents first.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The joints, to edit and build a new skeleton from with [`Skeleton::new`].
    pub fn into_joints(self) -> Vec<Joint> {
        self.joints
    }

    pub fn len(&self) -> usize {
        self.joints.len()
    }

    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    /// The joints' names, in order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    pub fn parent(&self, joint: usize) -> Option<usize> {
        self.joints[joint].parent
    }

    /// The children of each joint, in index order.
    pub fn children(&self) -> Vec<Vec<usize>> {
        let mut children = vec![Vec::new(); self.joints.len()];
        for (index, joint) in self.joints.iter().enumerate() {
            if let Some(parent) = joint.parent {
                children[parent].push(index);
            }
        }
        children
    }

    /// The rest-pose translation from `ancestor` (a proper ancestor, or `None` for the
    /// world) to `joint`: the sum of the offsets along the path.
    pub fn offset_from(&self, ancestor: Option<usize>, joint: usize) -> DVec3 {
        let mut sum = DVec3::ZERO;
        let mut current = Some(joint);
        while let Some(c) = current {
            if Some(c) == ancestor {
                break;
            }
            sum += self.joints[c].offset;
            current = self.joints[c].parent;
        }
        sum
    }

    /// Whether `ancestor` is a proper ancestor of `joint`.
    pub fn is_ancestor(&self, ancestor: usize, joint: usize) -> bool {
        let mut current = self.joints[joint].parent;
        while let Some(c) = current {
            if c == ancestor {
                return true;
            }
            current = self.joints[c].parent;
        }
        false
    }

    pub fn is_ancestor_or_self(&self, ancestor: usize, joint: usize) -> bool {
        ancestor == joint || self.is_ancestor(ancestor, joint)
    }

    /// The lowest common ancestor (or self) of the joints; `None` for no joints.
    pub fn common_ancestor(&self, joints: &[usize]) -> Option<usize> {
        let (&first, rest) = joints.split_first()?;
        let mut candidate = first;
        for &joint in rest {
            while !self.is_ancestor_or_self(candidate, joint) {
                candidate = self.joints[candidate].parent?;
            }
        }
        Some(candidate)
    }

    /// The joints strictly between `top` and `bottom` (`top` an ancestor of `bottom`),
    /// top first.
    pub fn path_between(&self, top: usize, bottom: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut current = self.joints[bottom].parent;
        while let Some(c) = current {
            if c == top {
                break;
            }
            path.push(c);
            current = self.joints[c].parent;
        }
        path.reverse();
        path
    }

    /// Each joint's number of ancestors (0 for the root).
    pub fn depths(&self) -> Vec<usize> {
        let mut depth = vec![0; self.joints.len()];
        for (index, joint) in self.joints.iter().enumerate() {
            if let Some(parent) = joint.parent {
                depth[index] = depth[parent] + 1;
            }
        }
        depth
    }

    /// Whether any joint other than the root carries position channels.
    pub fn has_joint_translations(&self) -> bool {
        self.joints
            .iter()
            .skip(1)
            .any(|j| j.has_position_channels())
    }

    /// Same joint names and parents (offsets and channels may differ).
    pub fn same_topology(&self, other: &Skeleton) -> bool {
        self.joints.len() == other.joints.len()
            && self
                .joints
                .iter()
                .zip(&other.joints)
                .all(|(a, b)| a.name == b.name && a.parent == b.parent)
    }

    /// On a skeleton of the same topology, the first bone (joint name and degrees)
    /// whose rest direction differs from this one's by more than
    /// [`MAX_REST_DIFFERENCE_DEG`]: one's rotations would pose the other differently.
    pub fn rest_direction_mismatch(&self, other: &Skeleton) -> Option<(String, f64)> {
        self.joints
            .iter()
            .zip(&other.joints)
            .skip(1)
            .find_map(|(a, b)| {
                let (a_dir, b_dir) = (a.offset.try_normalize()?, b.offset.try_normalize()?);
                let degrees = a_dir.dot(b_dir).clamp(-1.0, 1.0).acos().to_degrees();
                (degrees > MAX_REST_DIFFERENCE_DEG).then(|| (a.name.clone(), degrees))
            })
    }
}
