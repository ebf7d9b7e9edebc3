//! Quaternion helpers: hemisphere continuity, log and exp maps, angles between
//! rotations, and Euler angles in any of the six Tait-Bryan orders with continuity.

use glam::{DMat3, DQuat, DVec3};

/// One of space's three axes: the axis of a rotation, of an Euler angle or of a
/// channel, and a vector's component.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    /// The three, in a vector's order.
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    /// The axis's component in a vector: 0 = X, 1 = Y, 2 = Z.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    /// `"X"`, `"Y"` or `"Z"`.
    pub fn name(self) -> &'static str {
        ["X", "Y", "Z"][self.index()]
    }
}

/// The BVH convention's Euler order: Z, then X, then Y.
pub const ZXY: [Axis; 3] = [Axis::Z, Axis::X, Axis::Y];

/// Flips signs along a sequence so that each quaternion lies in the hemisphere of the
/// one before it (`q` and `-q` are the same rotation; interpolation needs one sign).
pub fn make_hemisphere_continuous(sequence: &mut [DQuat]) {
    for index in 1..sequence.len() {
        if sequence[index].dot(sequence[index - 1]) < 0.0 {
            sequence[index] = -sequence[index];
        }
    }
}

/// `q` or `-q`, whichever is nearer `reference`.
pub fn align_to(q: DQuat, reference: DQuat) -> DQuat {
    if q.dot(reference) < 0.0 {
        -q
    } else {
        q
    }
}

/// The log map: the rotation vector (unit axis times angle in radians, angle in [0, pi]).
pub fn log_map(q: DQuat) -> DVec3 {
    let q = if q.w < 0.0 { -q } else { q };
    let v = DVec3::new(q.x, q.y, q.z);
    let sin_half = v.length();
    if sin_half < 1e-12 {
        return v * 2.0;
    }
    let half_angle = sin_half.atan2(q.w);
    v * (2.0 * half_angle / sin_half)
}

/// The exp map, inverse of [`log_map`].
pub fn exp_map(v: DVec3) -> DQuat {
    let angle = v.length();
    if angle < 1e-12 {
        return DQuat::from_xyzw(v.x * 0.5, v.y * 0.5, v.z * 0.5, 1.0).normalize();
    }
    DQuat::from_axis_angle(v / angle, angle)
}

/// The angle in radians of the rotation that takes `a` to `b`, in [0, pi].
pub fn angle_between(a: DQuat, b: DQuat) -> f64 {
    // 4 atan2(|a - b|, |a + b|) is twice the 4-D angle between the aligned
    // quaternions, well conditioned near zero where 2 acos(dot) is not.
    let b = align_to(b, a);
    let (a, b) = (glam::DVec4::from(a), glam::DVec4::from(b));
    4.0 * (a - b).length().atan2((a + b).length())
}

/// The rotation about `axis` by `angle` radians.
pub fn axis_rotation(axis: Axis, angle: f64) -> DQuat {
    match axis {
        Axis::X => DQuat::from_rotation_x(angle),
        Axis::Y => DQuat::from_rotation_y(angle),
        Axis::Z => DQuat::from_rotation_z(angle),
    }
}

/// Composes rotations about the given axes in order (intrinsic): [`ZXY`] with
/// angles `[a, b, c]` is `Rz(a) * Rx(b) * Ry(c)`. Any number of axes, repeats allowed.
pub fn quat_from_euler(order: &[Axis], angles: &[f64]) -> DQuat {
    order
        .iter()
        .zip(angles)
        .fold(DQuat::IDENTITY, |q, (&axis, &angle)| {
            q * axis_rotation(axis, angle)
        })
}

/// Decomposes `q` into angles (radians) about three distinct axes in order, such
/// that [`quat_from_euler`] gives `q` back. Where there are several answers, the one
/// nearest `previous` (angle by angle, with 2 pi unwrapping) is returned, so that a
/// sequence of rotations gives continuous angles with no 360-degree flips.
pub fn euler_from_quat(order: [Axis; 3], q: DQuat, previous: Option<[f64; 3]>) -> [f64; 3] {
    let [i, j, k] = order.map(Axis::index);
    let m = DMat3::from_quat(q.normalize());
    // Row-major access: element (row, column).
    let at = |row: usize, col: usize| m.col(col)[row];
    let cyclic = (j + 3 - i) % 3 == 1;
    let sign = if cyclic { 1.0 } else { -1.0 };
    let sin_b = (sign * at(i, k)).clamp(-1.0, 1.0);
    let b = sin_b.asin();
    let (a, c);
    if sin_b.abs() < 1.0 - 1e-12 {
        a = (-sign * at(j, k)).atan2(at(k, k));
        c = (-sign * at(i, j)).atan2(at(i, i));
    } else {
        // Gimbal lock: only a combination of a and c is defined; keep c as before.
        c = previous.map_or(0.0, |p| p[2]);
        let rest = DMat3::from_quat(q * axis_rotation(order[2], -c) * axis_rotation(order[1], -b));
        let rest_at = |row: usize, col: usize| rest.col(col)[row];
        a = (sign * rest_at(k, j)).atan2(rest_at(j, j));
    }
    let first = [a, b, c];
    let Some(previous) = previous else {
        return first;
    };
    let pi = std::f64::consts::PI;
    let second = [a + pi, pi - b, c + pi];
    let unwrap = |angles: [f64; 3]| -> [f64; 3] {
        let mut out = angles;
        for (value, prev) in out.iter_mut().zip(previous) {
            *value += ((prev - *value) / (2.0 * pi)).round() * 2.0 * pi;
        }
        out
    };
    let distance = |angles: &[f64; 3]| -> f64 {
        angles
            .iter()
            .zip(previous)
            .map(|(a, p)| (a - p).abs())
            .sum()
    };
    let first = unwrap(first);
    let second = unwrap(second);
    if distance(&second) < distance(&first) {
        second
    } else {
        first
    }
}

/// Euler angles (radians, in `order`) of a sequence of rotations, for plotting: each
/// on the principal branch (middle angle within +-90 degrees), unwrapped by whole turns
/// only through small steps. After a jump (a boundary, or a pass near gimbal lock) an
/// angle returns to its principal value in (-180, 180], so a trace never stays on a
/// mirrored branch or winds up through a run of jumps.
pub fn unwrapped_euler_angles(
    order: [Axis; 3],
    rotations: impl IntoIterator<Item = DQuat>,
) -> Vec<[f64; 3]> {
    let mut previous: Option<[f64; 3]> = None;
    rotations
        .into_iter()
        .map(|q| {
            let mut angles = euler_from_quat(order, q, None);
            if let Some(previous) = previous {
                for (angle, before) in angles.iter_mut().zip(previous) {
                    let turns = ((before - *angle) / std::f64::consts::TAU).round();
                    let unwrapped = *angle + turns * std::f64::consts::TAU;
                    if (unwrapped - before).abs() < std::f64::consts::FRAC_PI_2 {
                        *angle = unwrapped;
                    }
                }
            }
            previous = Some(angles);
            angles
        })
        .collect()
}

/// Spherical interpolation the short way.
pub fn slerp(a: DQuat, b: DQuat, t: f64) -> DQuat {
    a.slerp(align_to(b, a), t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn a_steady_turn_unwraps_and_a_jump_returns_to_the_principal_angles() {
        // Y turns steadily past 180 degrees: the trace keeps growing.
        let turn = (0..40).map(|i| DQuat::from_rotation_y((150.0 + i as f64).to_radians()));
        let angles = unwrapped_euler_angles(ZXY, turn);
        assert!((angles[39][2].to_degrees() - 189.0).abs() < 1e-6);

        // A jump to a rotation near the mirrored branch: the trace reads its principal
        // angles (Z 10, X 20, Y 30), not an equivalent triple beyond a half turn.
        let degrees = |z: f64, x: f64, y: f64| {
            DQuat::from_euler(
                glam::EulerRot::ZXY,
                z.to_radians(),
                x.to_radians(),
                y.to_radians(),
            )
        };
        // Before it, Z 170, X 10, Y 170: the closest triple to that is the mirrored one.
        let target = degrees(10.0, 20.0, 30.0);
        let angles = unwrapped_euler_angles(ZXY, [degrees(170.0, 10.0, 170.0), target, target]);
        for (angle, expected) in angles[2].iter().zip([10.0, 20.0, 30.0]) {
            assert!((angle.to_degrees() - expected).abs() < 1e-6, "{angles:?}");
        }
    }

    const ORDERS: [[Axis; 3]; 6] = [
        [Axis::X, Axis::Y, Axis::Z],
        [Axis::X, Axis::Z, Axis::Y],
        [Axis::Y, Axis::X, Axis::Z],
        [Axis::Y, Axis::Z, Axis::X],
        ZXY,
        [Axis::Z, Axis::Y, Axis::X],
    ];

    #[test]
    fn log_and_exp_are_inverse() {
        let v = DVec3::new(0.3, -1.2, 0.7);
        let back = log_map(exp_map(v));
        assert!((back - v).length() < 1e-12);
        assert!(log_map(DQuat::IDENTITY).length() < 1e-15);
    }

    #[test]
    fn angle_between_known_rotation() {
        let a = DQuat::from_rotation_y(0.2);
        let b = DQuat::from_rotation_y(1.0);
        assert!((angle_between(a, b) - 0.8).abs() < 1e-12);
        assert!((angle_between(a, -b) - 0.8).abs() < 1e-12);
    }

    #[test]
    fn zxy_matches_glam_intrinsic() {
        let q = quat_from_euler(&ZXY, &[0.1, 0.2, 0.3]);
        let g = DQuat::from_euler(glam::EulerRot::ZXY, 0.1, 0.2, 0.3);
        assert!(angle_between(q, g) < 1e-12);
    }

    #[test]
    fn gimbal_lock_still_recomposes() {
        for order in ORDERS {
            let q = quat_from_euler(&order, &[0.4, std::f64::consts::FRAC_PI_2, -0.3]);
            let angles = euler_from_quat(order, q, Some([0.0, 1.5, -0.3]));
            assert!(angle_between(quat_from_euler(&order, &angles), q) < 1e-6);
        }
    }

    #[test]
    fn continuity_avoids_flips() {
        // A rotation about Y sweeping past 180 degrees gives angles that keep growing.
        let order = ZXY;
        let mut previous = None;
        for step in 0..100 {
            let angle = step as f64 * 0.05;
            let q = quat_from_euler(&order, &[0.1, 0.05, angle]);
            let angles = euler_from_quat(order, q, previous);
            if let Some(p) = previous {
                for (a, b) in angles.iter().zip(p) {
                    assert!(
                        (a - b).abs() < 0.2,
                        "jump at step {step}: {angles:?} after {p:?}"
                    );
                }
            }
            previous = Some(angles);
        }
        assert!((previous.unwrap()[2] - 4.95).abs() < 1e-9);
    }

    proptest! {
        #[test]
        fn euler_round_trip(a in -3.1f64..3.1, b in -1.5f64..1.5, c in -3.1f64..3.1, order in 0usize..6) {
            let order = ORDERS[order];
            let q = quat_from_euler(&order, &[a, b, c]);
            let angles = euler_from_quat(order, q, None);
            prop_assert!(angle_between(quat_from_euler(&order, &angles), q) < 1e-9);
            let near = euler_from_quat(order, q, Some([a + 0.01, b, c - 0.01]));
            prop_assert!((near[0] - a).abs() < 1e-6 && (near[1] - b).abs() < 1e-6 && (near[2] - c).abs() < 1e-6);
        }
    }
}
