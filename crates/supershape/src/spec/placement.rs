//! [`Placement`]: a pose as people write it, and the only conversion between poses and ZYX Euler
//! angles in the project (`docs/ARCHITECTURE.md`, "Poses").

use crate::{Error, Pose};
use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// A pose given as a translation plus a rotation, either as a matrix or as ZYX Euler angles in
/// degrees; every part may be left out (identity). Maps shape to world: `p_world = R·p + t`.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Placement {
    /// t = [x, y, z].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub translation: Option<[f64; 3]>,
    /// R as the rows of a proper rotation matrix.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<[[f64; 3]; 3]>,
    /// R as [z, y, x] in degrees: R = Rz(z)·Ry(y)·Rx(x) (intrinsic ZYX, yaw–pitch–roll).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub euler_zyx_deg: Option<[f64; 3]>,
}

impl Placement {
    /// The pose (identity when empty). A rotation matrix that is not proper (orthonormal to
    /// 1e-6, det +1), both rotation forms at once, or a non-finite value are errors.
    pub fn pose(&self) -> Result<Pose, Error> {
        let t = self.translation.unwrap_or([0.0; 3]);
        let rotation = match (&self.rotation, &self.euler_zyx_deg) {
            (Some(_), Some(_)) => return Err(Error::invalid("rotation", "rotation and euler_zyx_deg", "give one, not both")),
            (Some(rows), None) => rotation_from_rows(rows)?,
            (None, Some(zyx)) => rotation_from_euler_zyx_deg(*zyx),
            (None, None) => UnitQuaternion::identity(),
        };
        let pose = Pose::from_parts(Translation3::new(t[0], t[1], t[2]), rotation);
        crate::solid::check_pose(&pose)?;
        Ok(pose)
    }

    /// The canonical placement of a pose: the translation unless it is zero, the rotation as
    /// [`euler_zyx_deg`] unless it is the identity.
    pub fn from_pose(pose: &Pose) -> Placement {
        let t = pose.translation.vector;
        Placement {
            translation: (t != Vector3::zeros()).then(|| [t.x, t.y, t.z]),
            rotation: None,
            euler_zyx_deg: (pose.rotation.angle() != 0.0).then(|| euler_zyx_deg(&pose.rotation)),
        }
    }

    /// Whether nothing is given.
    pub fn is_identity(&self) -> bool {
        self.translation.is_none() && self.rotation.is_none() && self.euler_zyx_deg.is_none()
    }
}

/// R = Rz(z)·Ry(y)·Rx(x) for `[z, y, x]` in degrees.
pub fn rotation_from_euler_zyx_deg([z, y, x]: [f64; 3]) -> UnitQuaternion<f64> {
    // nalgebra's from_euler_angles(roll, pitch, yaw) is Rz(yaw)·Ry(pitch)·Rx(roll).
    UnitQuaternion::from_euler_angles(x.to_radians(), y.to_radians(), z.to_radians())
}

/// The ZYX Euler angles `[z, y, x]` in degrees of a rotation, each in (−180°, 180°] (y in
/// [−90°, 90°]), with no negative zero.
///
/// An angle that rounds to nine decimals without moving the rotation by more than the
/// unrounded one does (1e-15 rad at least) is given rounded, so 90° reads 90 rather than
/// 89.99999999999999 after a trip through a quaternion; every other angle is given to full
/// precision, so `rotation_from_euler_zyx_deg(euler_zyx_deg(q))` is `q` to rounding (≤ 1e-15 rad).
pub fn euler_zyx_deg(rotation: &UnitQuaternion<f64>) -> [f64; 3] {
    let (x, y, z) = rotation.euler_angles();
    let wrap = |d: f64| if d <= -180.0 { d + 360.0 } else { d + 0.0 };
    let raw = [z, y, x].map(|a| wrap(a.to_degrees()));
    let rounded = raw.map(|d| wrap((d * 1e9).round() / 1e9));
    let error = |zyx: [f64; 3]| rotation_from_euler_zyx_deg(zyx).angle_to(rotation);
    if error(rounded) <= error(raw).max(1e-15) {
        rounded
    } else {
        raw
    }
}

/// The rotation of a matrix given by rows: checked proper (orthonormal to 1e-6, det +1) and
/// re-orthonormalised.
pub fn rotation_from_rows(rows: &[[f64; 3]; 3]) -> Result<UnitQuaternion<f64>, Error> {
    let m = Matrix3::from_fn(|i, j| rows[i][j]);
    let orthonormal = m.iter().all(|v| v.is_finite()) && (m.transpose() * m - Matrix3::identity()).norm() < 1e-6 && m.determinant() > 0.0;
    if !orthonormal {
        return Err(Error::invalid("rotation", "the matrix given", "must be a proper rotation matrix (orthonormal, det +1)"));
    }
    // Re-orthonormalised: rows read back from decimal text can be 1e-16 off.
    Ok(UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&m)))
}

/// The rows of a rotation's matrix.
pub fn rotation_rows(rotation: &UnitQuaternion<f64>) -> [[f64; 3]; 3] {
    let r = rotation.to_rotation_matrix();
    std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_round_trip_is_exact_for_typed_angles_and_close_for_any() {
        for zyx in [[90.0, 0.0, 0.0], [30.0, -45.0, 12.5], [180.0, 0.0, 0.0], [-179.5, 89.0, 180.0]] {
            let q = rotation_from_euler_zyx_deg(zyx);
            let back = euler_zyx_deg(&q);
            assert!(rotation_from_euler_zyx_deg(back).angle_to(&q) < 1e-15, "{zyx:?} → {back:?}");
        }
        assert_eq!(euler_zyx_deg(&rotation_from_euler_zyx_deg([90.0, 0.0, 0.0])), [90.0, 0.0, 0.0]);
        assert_eq!(euler_zyx_deg(&rotation_from_euler_zyx_deg([-180.0, 0.0, 0.0])), [180.0, 0.0, 0.0]);
        let q = UnitQuaternion::from_euler_angles(0.123456789012345, -0.5, 2.9);
        assert!(rotation_from_euler_zyx_deg(euler_zyx_deg(&q)).angle_to(&q) < 1e-15);
    }

    #[test]
    fn bad_rotations_are_errors() {
        let skew = Placement { rotation: Some([[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), ..Placement::default() };
        assert!(skew.pose().is_err());
        let both =
            Placement { rotation: Some(rotation_rows(&UnitQuaternion::identity())), euler_zyx_deg: Some([0.0; 3]), ..Placement::default() };
        assert!(both.pose().is_err());
        let nan = Placement { euler_zyx_deg: Some([f64::NAN, 0.0, 0.0]), ..Placement::default() };
        assert!(nan.pose().is_err());
    }
}
