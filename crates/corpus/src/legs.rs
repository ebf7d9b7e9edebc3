//! The expansion's foot and leg solver, on the ballet skeleton's joint-angle
//! conventions: a planted foot's ankle and toe so that its sole has a heading and a
//! heel lift (flat, or on demi-pointe about the ball); the hip and knee by two-bone
//! inverse kinematics so that the ankle reaches the planted foot, the knee's twist kept
//! from the posture; and a free foot kept above the floor (the leg turned about the
//! hip, or the foot flexed at the ankle).
//!
//! Why not `choreo_motion::ik::solve_leg` (the tweens' foot IK): that solver bends the
//! knee about the plane its thigh and shin make, keeping the pose's other knee
//! rotation, on any skeleton; this one makes the knee a hinge in the corpus's joint
//! angles (flexion, the posture's twist kept, no abduction) and stops the reach 1 cm
//! short of a folded leg. Expanded through choreo-motion's solver, the 42 authored
//! pieces change on 16918 of their 17278 frames: knees by up to 41 degrees (hips 20,
//! ankles 23), knee positions by up to 15 cm, the root by up to 1.4 cm; the committed
//! BVH files, the demo and every model learned from them would change with it.

use crate::anatomy::{angles_from_quat, clamp_to_range, quat_from_angles};
use crate::skeleton::{LEGS, SHIN, THIGH};
use choreo_motion::{forward_kinematics, Pose, Skeleton};
use glam::{DQuat, DVec3};

/// The lowest a free foot's tip, ball and ankle may go, cm above the floor.
pub(crate) const FLOOR_TIP: f64 = 0.0;
pub(crate) const FLOOR_BALL: f64 = 1.0;
pub(crate) const FLOOR_ANKLE: f64 = 5.0;

/// The solver of one skeleton (the ballet skeleton of the expansion).
pub(crate) struct Solver {
    pub(crate) skeleton: Skeleton,
}

/// The heading of a rotation's forward (+Z) axis, degrees about +Y.
pub(crate) fn yaw_of(rotation: DQuat) -> f64 {
    let forward = rotation * DVec3::Z;
    forward.x.atan2(forward.z).to_degrees()
}

/// A foot's world rotation from its heading and heel lift, degrees.
pub(crate) fn foot_rotation(yaw: f64, heel: f64) -> DQuat {
    DQuat::from_rotation_y(yaw.to_radians()) * DQuat::from_rotation_x(heel.to_radians())
}

impl Solver {
    pub(crate) fn pose(&self, root: DVec3, rotations: &[DQuat]) -> Pose {
        Pose {
            root_position: root,
            rotations: rotations.to_vec(),
            translations: Vec::new(),
        }
    }
    /// Sets a planted leg's ankle and toe so the foot has the world rotation of `yaw`
    /// and `heel`, given the hip and knee already in `rotations`.
    pub(crate) fn set_foot(&self, rotations: &mut [DQuat], leg: usize, yaw: f64, heel: f64) {
        let l = LEGS[leg];
        let shin_world = rotations[0] * rotations[l.hip] * rotations[l.knee];
        let foot = foot_rotation(yaw, heel);
        rotations[l.ankle] = (shin_world.inverse() * foot).normalize();
        rotations[l.toe] = DQuat::from_rotation_x((-heel).to_radians());
    }

    /// Two-bone IK: hip and knee so that the ankle reaches `ankle_target`, keeping the
    /// knee's direction as near the given posture as the reach allows.
    pub(crate) fn reach(
        &self,
        root: DVec3,
        rotations: &mut [DQuat],
        leg: usize,
        ankle_target: DVec3,
    ) {
        let l = LEGS[leg];
        let hip = root + rotations[0] * self.skeleton.joints()[l.hip].offset;
        let distance = (ankle_target - hip)
            .length()
            .clamp((THIGH - SHIN).abs() + 1.0, THIGH + SHIN - 1e-9);
        let cos_knee = ((distance * distance - THIGH * THIGH - SHIN * SHIN) / (2.0 * THIGH * SHIN))
            .clamp(-1.0, 1.0);
        let knee_angle = cos_knee.acos();
        let authored = angles_from_quat(l.knee, rotations[l.knee]);
        rotations[l.knee] = quat_from_angles(l.knee, [knee_angle.to_degrees(), 0.0, authored[2]]);
        let hip_world = rotations[0] * rotations[l.hip];
        let ankle_local =
            DVec3::new(0.0, -THIGH, 0.0) + rotations[l.knee] * DVec3::new(0.0, -SHIN, 0.0);
        let current = hip_world * ankle_local;
        let wanted = ankle_target - hip;
        let swing = DQuat::from_rotation_arc(current.normalize(), wanted.normalize());
        rotations[l.hip] = (rotations[0].inverse() * swing * hip_world).normalize();
    }

    /// Turns a free leg about its hip so that `point`'s height becomes `height`.
    pub(crate) fn lift_leg(
        &self,
        root: DVec3,
        rotations: &mut [DQuat],
        leg: usize,
        point: DVec3,
        height: f64,
    ) {
        let l = LEGS[leg];
        let hip = root + rotations[0] * self.skeleton.joints()[l.hip].offset;
        let v = point - hip;
        let length = v.length();
        let drop = hip.y - height;
        if length < 1e-6 || drop.abs() > length {
            return;
        }
        let current = (-v.y / length).clamp(-1.0, 1.0).acos();
        let wanted = (drop / length).acos();
        let mut axis = DVec3::NEG_Y.cross(v);
        if axis.length() < 1e-6 {
            axis = rotations[0] * DVec3::X;
        }
        let turn = DQuat::from_axis_angle(axis.normalize(), wanted - current);
        let hip_world = rotations[0] * rotations[l.hip];
        rotations[l.hip] = (rotations[0].inverse() * turn * hip_world).normalize();
    }

    /// Turns a free foot up about its ankle so that `point` rises to `height`.
    pub(crate) fn flex_foot(
        &self,
        rotations: &mut [DQuat],
        leg: usize,
        ankle: DVec3,
        point: DVec3,
        height: f64,
    ) {
        let l = LEGS[leg];
        let u = point - ankle;
        let length = u.length();
        let axis = u.cross(DVec3::Y);
        if length < 1e-6 || axis.length() < 1e-6 {
            return;
        }
        let current = (u.y / length).clamp(-1.0, 1.0).asin();
        let wanted = ((height - ankle.y) / length).clamp(-1.0, 1.0).asin();
        if wanted <= current {
            return;
        }
        let turn = DQuat::from_axis_angle(axis.normalize(), wanted - current);
        let shin = rotations[0] * rotations[l.hip] * rotations[l.knee];
        let foot = shin * rotations[l.ankle];
        let flexed = angles_from_quat(l.ankle, shin.inverse() * turn * foot);
        rotations[l.ankle] = quat_from_angles(l.ankle, clamp_to_range(l.ankle, flexed, 1.0));
    }

    /// The ankle, ball and tip of a foot, world positions.
    pub(crate) fn foot_points(&self, root: DVec3, rotations: &[DQuat], leg: usize) -> [DVec3; 3] {
        let world = forward_kinematics(&self.skeleton, &self.pose(root, rotations));
        let l = LEGS[leg];
        let tip = self.skeleton.joints()[l.toe]
            .end_site
            .unwrap_or(DVec3::ZERO);
        [
            world[l.ankle].position,
            world[l.toe].position,
            world[l.toe].position + world[l.toe].rotation * tip,
        ]
    }

    /// How far below its floor limit a free foot's lowest point is (positive = below).
    pub(crate) fn floor_deficit(
        &self,
        root: DVec3,
        rotations: &[DQuat],
        leg: usize,
    ) -> (f64, usize) {
        let points = self.foot_points(root, rotations, leg);
        let limits = [FLOOR_ANKLE, FLOOR_BALL, FLOOR_TIP];
        (0..3)
            .map(|i| (limits[i] - points[i].y, i))
            .fold((f64::NEG_INFINITY, 0), |a, b| if b.0 > a.0 { b } else { a })
    }
}
