//! Gielis' 3D supershape: the spherical (or toroidal) product of two superformulas.

use super::{check_pose, Pose};
use crate::curve::PolarCurve;
use crate::{check_range, Error};
use nalgebra::{Point2, Point3, Rotation2};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Spherical or toroidal product.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Supershape3dKind {
    /// x = r1(θ)cos θ·r2(φ)cos φ, y = r1(θ)sin θ·r2(φ)cos φ, z = r2(φ)sin φ,
    /// θ ∈ [−π, π), φ ∈ [−π/2, π/2] (Gielis 2003, Eq. 5).
    Spherical,
    /// r2(φ)cos φ replaced by R + r2(φ)cos φ, φ ∈ [−π, π): a ring of major radius R.
    Toroidal {
        /// Major radius R (> the largest r2, so the tube never crosses the axis).
        radius: f64,
    },
}

/// A 3D supershape: `r1` is the cross-section in the xy plane, `r2` the profile; each a
/// superformula or a C-point curve ([`PolarCurve`]).
///
/// `twist` τ turns the cross-section rigidly as it moves along the profile: for the spherical
/// product the xy cross-section at latitude φ is rotated by τ·φ about z; for the toroidal
/// product the tube's cross-section at longitude θ is rotated by τ·θ in its meridian plane
/// (this needs r2 to be invariant under a rotation by 2πτ, else the ring would not close).
/// A twist is a rigid rotation of each slice, so it leaves the volume unchanged.
#[derive(Clone, Debug, PartialEq)]
pub struct Supershape3d {
    r1: PolarCurve,
    r2: PolarCurve,
    kind: Supershape3dKind,
    twist: f64,
    pose: Pose,
}

impl Supershape3d {
    /// The spherical product of `r1` (cross-section) and `r2` (profile), superformulas or
    /// closed C-point curves. Both must close after one turn with no spiral or rhodonea factor,
    /// and be positive and finite.
    pub fn spherical(r1: impl Into<PolarCurve>, r2: impl Into<PolarCurve>) -> Result<Self, Error> {
        Self::build(r1.into(), r2.into(), Supershape3dKind::Spherical, 0.0)
    }

    /// The toroidal product with major radius `radius`.
    pub fn toroidal(r1: impl Into<PolarCurve>, r2: impl Into<PolarCurve>, radius: f64) -> Result<Self, Error> {
        Self::build(r1.into(), r2.into(), Supershape3dKind::Toroidal { radius }, 0.0)
    }

    /// The same shape with twist τ (radians of rotation per radian of φ, resp. θ).
    pub fn with_twist(self, twist: f64) -> Result<Self, Error> {
        Self::build(self.r1, self.r2, self.kind, twist).map(|s| Supershape3d { pose: self.pose, ..s })
    }

    /// The same shape placed by `pose`.
    pub fn with_pose(mut self, pose: Pose) -> Result<Self, Error> {
        check_pose(&pose)?;
        self.pose = pose;
        Ok(self)
    }

    fn build(r1: PolarCurve, r2: PolarCurve, kind: Supershape3dKind, twist: f64) -> Result<Self, Error> {
        r1.check_factor("r1")?;
        r2.check_factor("r2")?;
        let twist = check_range("twist", twist, -1e3, 1e3, false)?;
        if let Supershape3dKind::Toroidal { radius } = kind {
            let (_, r2_max) = r2.extent();
            check_range("radius", radius, r2_max, 1e12, true).map_err(|_| {
                Error::invalid("radius", radius, format!("must exceed the largest r2 ({r2_max:.6}) so the tube does not cross the axis"))
            })?;
            if twist != 0.0 {
                // The cross-section at θ = π must equal the one at θ = −π: r2(φ − 2πτ) = r2(φ).
                let shift = TAU * twist;
                let closes = (0..256).all(|i| {
                    let phi = -PI + TAU * (i as f64 + 0.5) / 256.0;
                    let (a, b) = (r2.radius(phi), r2.radius(phi - shift));
                    (a - b).abs() <= 1e-9 * a.abs().max(1.0)
                });
                if !closes {
                    return Err(Error::invalid(
                        "twist",
                        twist,
                        "r2 is not symmetric under a rotation by 2π·twist, so the twisted ring would not close",
                    ));
                }
            }
        }
        Ok(Supershape3d { r1, r2, kind, twist, pose: Pose::identity() })
    }

    /// The cross-section curve.
    pub fn r1(&self) -> &PolarCurve {
        &self.r1
    }
    /// The profile curve.
    pub fn r2(&self) -> &PolarCurve {
        &self.r2
    }
    /// Spherical or toroidal.
    pub fn kind(&self) -> Supershape3dKind {
        self.kind
    }
    /// The twist τ.
    pub fn twist(&self) -> f64 {
        self.twist
    }
    /// World-from-shape pose.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// Range of φ: [−π/2, π/2] for the spherical product, [−π, π] for the toroidal one.
    pub fn profile_domain(&self) -> [f64; 2] {
        match self.kind {
            Supershape3dKind::Spherical => [-FRAC_PI_2, FRAC_PI_2],
            Supershape3dKind::Toroidal { .. } => [-PI, PI],
        }
    }

    /// The surface point at (θ, φ), world frame.
    pub fn point(&self, theta: f64, phi: f64) -> Point3<f64> {
        let q = self.r2.point_at_angle(phi);
        let u = self.r1.point_at_angle(theta);
        self.pose * self.product(u, q, theta, phi)
    }

    /// Combines a cross-section point `u` (at angle θ) and a profile point `q` (at angle φ).
    #[inline]
    pub(crate) fn product(&self, u: Point2<f64>, q: Point2<f64>, theta: f64, phi: f64) -> Point3<f64> {
        match self.kind {
            Supershape3dKind::Spherical => {
                let u = if self.twist == 0.0 { u } else { Rotation2::new(self.twist * phi) * u };
                Point3::new(u.x * q.x, u.y * q.x, q.y)
            }
            Supershape3dKind::Toroidal { radius } => {
                let q = if self.twist == 0.0 { q } else { Rotation2::new(self.twist * theta) * q };
                let ring = radius + q.x;
                Point3::new(u.x * ring, u.y * ring, q.y)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::Superformula;

    #[test]
    fn sphere_from_circles() {
        let c = Superformula::simple(4.0, 2.0, 2.0, 2.0).unwrap();
        let s = Supershape3d::spherical(c, c).unwrap();
        for i in 0..20 {
            let p = s.point(-3.0 + 0.3 * i as f64, -1.5 + 0.15 * i as f64);
            assert!((p.coords.norm() - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn validation() {
        let c = Superformula::simple(4.0, 2.0, 2.0, 2.0).unwrap();
        let odd = Superformula::simple(7.0 / 6.0, 1.0, 1.0, 1.0).unwrap();
        assert!(Supershape3d::spherical(odd, c).is_err());
        assert!(Supershape3d::toroidal(c, c, 0.5).is_err());
        // a square cross-section closes under a quarter-turn twist per revolution, not under 0.1
        let square = Superformula::simple(4.0, 10.0, 10.0, 10.0).unwrap();
        assert!(Supershape3d::toroidal(c, square, 3.0).unwrap().with_twist(0.25).is_ok());
        assert!(Supershape3d::toroidal(c, square, 3.0).unwrap().with_twist(0.1).is_err());
    }
}
