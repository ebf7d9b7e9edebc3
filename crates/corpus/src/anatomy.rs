//! Joint angles as a dancer reads them, and the ranges every frame must keep.
//!
//! Each joint's posture is three angles in degrees, `[x, z, y]`: the rotation about the
//! joint's lateral X axis (flexion), then about its forward Z axis (abduction or side
//! bend), then about its long Y axis (rotation), composed intrinsically:
//! `q = Rx(sx * x) * Rz(sz * z) * Ry(sy * y)`. The signs `s` make the angles anatomical
//! on both sides: positive hip or shoulder flexion lifts the limb forward, positive
//! abduction moves it away from the midline, positive rotation turns it outward
//! (turn-out); positive knee flexion bends the knee, positive ankle flexion points the
//! foot, positive toe flexion curls the toes; positive spine, neck and head flexion
//! bends forward, side bend leans to the figure's left, rotation turns to its left.
//! For the clavicle the three are axial roll, elevation and protraction.
//!
//! The middle (Z) angle never reaches 90 degrees in the table below, so a rotation
//! decomposes back into its three angles uniquely ([`angles_from_quat`]).

use choreo_motion::quat::{euler_from_quat, quat_from_euler, Axis};
use glam::DQuat;

/// The composition order: X, then Z, then Y.
pub const ORDER: [Axis; 3] = [Axis::X, Axis::Z, Axis::Y];

/// How one joint's angles map to rotations, and the range each angle keeps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointRange {
    pub name: &'static str,
    /// Names of the three angles, in `[x, z, y]` order.
    pub angles: [&'static str; 3],
    /// Signs turning anatomical angles into rotations about +X, +Z, +Y.
    pub signs: [f64; 3],
    /// `[min, max]` of each angle, degrees.
    pub limits: [[f64; 2]; 3],
}

const CENTRE: [f64; 3] = [1.0, -1.0, 1.0];
const LEFT_LIMB: [f64; 3] = [-1.0, 1.0, 1.0];
const RIGHT_LIMB: [f64; 3] = [-1.0, -1.0, -1.0];
const LEFT_HINGE: [f64; 3] = [1.0, 1.0, 1.0];
const RIGHT_HINGE: [f64; 3] = [1.0, -1.0, -1.0];
const LEFT_ELBOW: [f64; 3] = [-1.0, 1.0, 1.0];
const RIGHT_ELBOW: [f64; 3] = [-1.0, -1.0, -1.0];
const LEFT_CLAVICLE: [f64; 3] = [1.0, 1.0, -1.0];
const RIGHT_CLAVICLE: [f64; 3] = [1.0, -1.0, 1.0];

const TRUNK: [&str; 3] = ["flexion", "side bend", "rotation"];
const LIMB: [&str; 3] = ["flexion", "abduction", "rotation"];
const CLAVICLE: [&str; 3] = ["roll", "elevation", "protraction"];
const KNEE: [&str; 3] = ["flexion", "varus", "rotation"];
const ANKLE: [&str; 3] = ["plantarflexion", "eversion", "rotation"];
const ELBOW: [&str; 3] = ["flexion", "carrying", "pronation"];
const WRIST: [&str; 3] = ["flexion", "deviation", "twist"];

const fn range(
    name: &'static str,
    angles: [&'static str; 3],
    signs: [f64; 3],
    limits: [[f64; 2]; 3],
) -> JointRange {
    JointRange {
        name,
        angles,
        signs,
        limits,
    }
}

const PELVIS_LIMITS: [[f64; 2]; 3] = [[-20.0, 35.0], [-20.0, 20.0], [-180.0, 180.0]];
const SPINE_LIMITS: [[f64; 2]; 3] = [[-25.0, 40.0], [-20.0, 20.0], [-25.0, 25.0]];
const CHEST_LIMITS: [[f64; 2]; 3] = [[-25.0, 30.0], [-20.0, 20.0], [-25.0, 25.0]];
const NECK_LIMITS: [[f64; 2]; 3] = [[-40.0, 45.0], [-30.0, 30.0], [-50.0, 50.0]];
const HEAD_LIMITS: [[f64; 2]; 3] = [[-30.0, 30.0], [-20.0, 20.0], [-40.0, 40.0]];
const CLAVICLE_LIMITS: [[f64; 2]; 3] = [[-10.0, 10.0], [-10.0, 35.0], [-20.0, 25.0]];
const SHOULDER_LIMITS: [[f64; 2]; 3] = [[-50.0, 180.0], [-30.0, 88.0], [-90.0, 90.0]];
const ELBOW_LIMITS: [[f64; 2]; 3] = [[-5.0, 150.0], [-10.0, 10.0], [-90.0, 90.0]];
const WRIST_LIMITS: [[f64; 2]; 3] = [[-70.0, 70.0], [-30.0, 30.0], [-10.0, 10.0]];
const HIP_LIMITS: [[f64; 2]; 3] = [[-50.0, 135.0], [-30.0, 88.0], [-40.0, 70.0]];
const KNEE_LIMITS: [[f64; 2]; 3] = [[-5.0, 150.0], [-5.0, 5.0], [-25.0, 25.0]];
const ANKLE_LIMITS: [[f64; 2]; 3] = [[-45.0, 85.0], [-25.0, 25.0], [-30.0, 30.0]];
const TOE_LIMITS: [[f64; 2]; 3] = [[-75.0, 45.0], [-5.0, 5.0], [-5.0, 5.0]];

/// One entry per main joint, in role order. The pelvis entry is the root's tilt: its
/// rotation (about Y) is the dancer's facing and is not limited.
pub const RANGES: [JointRange; 22] = [
    range("pelvis", TRUNK, CENTRE, PELVIS_LIMITS),
    range("spine", TRUNK, CENTRE, SPINE_LIMITS),
    range("spine1", TRUNK, CENTRE, SPINE_LIMITS),
    range("chest", TRUNK, CENTRE, CHEST_LIMITS),
    range("neck", TRUNK, CENTRE, NECK_LIMITS),
    range("head", TRUNK, CENTRE, HEAD_LIMITS),
    range("l_clavicle", CLAVICLE, LEFT_CLAVICLE, CLAVICLE_LIMITS),
    range("l_shoulder", LIMB, LEFT_LIMB, SHOULDER_LIMITS),
    range("l_elbow", ELBOW, LEFT_ELBOW, ELBOW_LIMITS),
    range("l_wrist", WRIST, LEFT_HINGE, WRIST_LIMITS),
    range("r_clavicle", CLAVICLE, RIGHT_CLAVICLE, CLAVICLE_LIMITS),
    range("r_shoulder", LIMB, RIGHT_LIMB, SHOULDER_LIMITS),
    range("r_elbow", ELBOW, RIGHT_ELBOW, ELBOW_LIMITS),
    range("r_wrist", WRIST, RIGHT_HINGE, WRIST_LIMITS),
    range("l_hip", LIMB, LEFT_LIMB, HIP_LIMITS),
    range("l_knee", KNEE, LEFT_HINGE, KNEE_LIMITS),
    range("l_ankle", ANKLE, LEFT_HINGE, ANKLE_LIMITS),
    range("l_toe", LIMB, LEFT_HINGE, TOE_LIMITS),
    range("r_hip", LIMB, RIGHT_LIMB, HIP_LIMITS),
    range("r_knee", KNEE, RIGHT_HINGE, KNEE_LIMITS),
    range("r_ankle", ANKLE, RIGHT_HINGE, ANKLE_LIMITS),
    range("r_toe", LIMB, RIGHT_HINGE, TOE_LIMITS),
];

/// Degrees per joint, `[x, z, y]`.
pub type Angles = [f64; 3];

/// The rotation of joint `joint` (role index) for anatomical angles in degrees.
pub fn quat_from_angles(joint: usize, angles: Angles) -> DQuat {
    let s = RANGES[joint].signs;
    quat_from_euler(
        &ORDER,
        &[
            (s[0] * angles[0]).to_radians(),
            (s[1] * angles[1]).to_radians(),
            (s[2] * angles[2]).to_radians(),
        ],
    )
}

/// The anatomical angles (degrees) of joint `joint`'s rotation `q`.
pub fn angles_from_quat(joint: usize, q: DQuat) -> Angles {
    let s = RANGES[joint].signs;
    let e = euler_from_quat(ORDER, q, Some([0.0; 3]));
    [
        s[0] * e[0].to_degrees(),
        s[1] * e[1].to_degrees(),
        s[2] * e[2].to_degrees(),
    ]
}

/// The root's rotation: the facing (degrees about Y, 0 = facing +Z, positive turns to
/// the dancer's left) then the pelvis tilt (flexion forward, side bend).
pub fn root_quat(facing: f64, pelvis: Angles) -> DQuat {
    DQuat::from_rotation_y((facing + pelvis[2]).to_radians())
        * quat_from_angles(0, [pelvis[0], pelvis[1], 0.0])
}

/// The root rotation's facing and tilt: `[flexion, side bend, facing]` (degrees).
pub fn root_angles(q: DQuat) -> Angles {
    let e = euler_from_quat([Axis::Y, Axis::X, Axis::Z], q, Some([0.0; 3]));
    [e[1].to_degrees(), -e[2].to_degrees(), e[0].to_degrees()]
}

/// How far each angle of a pose lies inside its range (degrees, negative when outside):
/// the smallest margin over the pose's joints and angles, with the joint and angle
/// where it occurs. `rotations` are the pose's local rotations in role order.
pub fn range_margin(rotations: &[DQuat]) -> (f64, usize, usize) {
    let mut worst = (f64::INFINITY, 0, 0);
    for (joint, q) in rotations.iter().enumerate().take(RANGES.len()) {
        let (angles, checked) = if joint == 0 {
            (root_angles(*q), 2)
        } else {
            (angles_from_quat(joint, *q), 3)
        };
        for (axis, angle) in angles.iter().enumerate().take(checked) {
            let [lo, hi] = RANGES[joint].limits[axis];
            let margin = (angle - lo).min(hi - angle);
            if margin < worst.0 {
                worst = (margin, joint, axis);
            }
        }
    }
    worst
}

/// Clamps angles into a joint's range, `margin` degrees inside its ends.
pub fn clamp_to_range(joint: usize, angles: Angles, margin: f64) -> Angles {
    let limits = RANGES[joint].limits;
    let mut out = angles;
    for (value, [lo, hi]) in out.iter_mut().zip(limits) {
        *value = value.clamp(lo + margin, hi - margin);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_round_trip_on_every_joint() {
        for (joint, range) in RANGES.iter().enumerate().skip(1) {
            let angles = [
                0.7 * range.limits[0][1] + 0.3 * range.limits[0][0],
                0.8 * range.limits[1][1],
                0.6 * range.limits[2][0],
            ];
            let back = angles_from_quat(joint, quat_from_angles(joint, angles));
            for (a, b) in angles.iter().zip(back) {
                assert!(
                    (a - b).abs() < 1e-9,
                    "{}: {angles:?} -> {back:?}",
                    range.name
                );
            }
        }
        let q = root_quat(130.0, [20.0, -7.0, 0.0]);
        let back = root_angles(q);
        assert!(
            (back[0] - 20.0).abs() < 1e-9
                && (back[1] + 7.0).abs() < 1e-9
                && (back[2] - 130.0).abs() < 1e-9
        );
    }

    #[test]
    fn signs_are_anatomical() {
        use glam::DVec3;
        let down = DVec3::NEG_Y;
        // Hip flexion lifts either leg forward; abduction takes each leg outward.
        for joint in [14, 18] {
            assert!((quat_from_angles(joint, [30.0, 0.0, 0.0]) * down).z > 0.4);
        }
        assert!((quat_from_angles(14, [0.0, 30.0, 0.0]) * down).x > 0.4);
        assert!((quat_from_angles(18, [0.0, 30.0, 0.0]) * down).x < -0.4);
        // Turn-out turns each knee's front outward.
        assert!((quat_from_angles(14, [0.0, 0.0, 45.0]) * DVec3::Z).x > 0.5);
        assert!((quat_from_angles(18, [0.0, 0.0, 45.0]) * DVec3::Z).x < -0.5);
        // Knee flexion takes the shin back; ankle flexion points the foot down.
        assert!((quat_from_angles(15, [60.0, 0.0, 0.0]) * down).z < -0.5);
        assert!((quat_from_angles(16, [60.0, 0.0, 0.0]) * DVec3::Z).y < -0.5);
        // Spine flexion bends forward; side bend to the left tips the top toward +X.
        assert!((quat_from_angles(1, [30.0, 0.0, 0.0]) * DVec3::Y).z > 0.4);
        assert!((quat_from_angles(1, [0.0, 30.0, 0.0]) * DVec3::Y).x > 0.4);
    }

    #[test]
    fn margins_see_an_angle_outside() {
        let mut rotations = vec![DQuat::IDENTITY; 22];
        assert!(range_margin(&rotations).0 >= 0.0);
        rotations[19] = quat_from_angles(19, [170.0, 0.0, 0.0]);
        let (margin, joint, axis) = range_margin(&rotations);
        assert!((margin + 20.0).abs() < 1e-6 && joint == 19 && axis == 0);
    }
}
