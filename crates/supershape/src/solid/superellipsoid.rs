//! Barr's superellipsoid.

use super::{check_eps, check_pose, check_scale, Pose};
use crate::math::spow;
use crate::Error;
use nalgebra::{Point3, Unit, Vector3};

/// A superellipsoid with shape exponents `eps1` (north–south, along z) and `eps2` (east–west),
/// semi-axes `scale = [a1, a2, a3]` and a pose (ARCHITECTURE.md §3):
///
/// F(x, y, z) = (|x/a1|^(2/ε2) + |y/a2|^(2/ε2))^(ε2/ε1) + |z/a3|^(2/ε1),
///
/// F < 1 inside, 1 on the surface, > 1 outside, in the shape frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Superellipsoid {
    eps1: f64,
    eps2: f64,
    scale: [f64; 3],
    pose: Pose,
}

impl Superellipsoid {
    /// A superellipsoid at the origin; exponents in [1e-3, 4], semi-axes > 0.
    pub fn new(eps1: f64, eps2: f64, scale: [f64; 3]) -> Result<Self, Error> {
        Ok(Superellipsoid {
            eps1: check_eps("eps1", eps1)?,
            eps2: check_eps("eps2", eps2)?,
            scale: check_scale(scale)?,
            pose: Pose::identity(),
        })
    }

    /// The same shape placed by `pose` (world-from-shape); a non-finite pose is an error.
    pub fn with_pose(mut self, pose: Pose) -> Result<Self, Error> {
        check_pose(&pose)?;
        self.pose = pose;
        Ok(self)
    }

    /// North–south exponent ε1.
    pub fn eps1(&self) -> f64 {
        self.eps1
    }
    /// East–west exponent ε2.
    pub fn eps2(&self) -> f64 {
        self.eps2
    }
    /// Semi-axes [a1, a2, a3].
    pub fn scale(&self) -> [f64; 3] {
        self.scale
    }
    /// World-from-shape pose.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// F at a point given in the shape frame.
    #[inline]
    pub fn inside_outside_local(&self, p: &Point3<f64>) -> f64 {
        let [a1, a2, a3] = self.scale;
        let xy = (p.x / a1).abs().powf(2.0 / self.eps2) + (p.y / a2).abs().powf(2.0 / self.eps2);
        xy.powf(self.eps2 / self.eps1) + (p.z / a3).abs().powf(2.0 / self.eps1)
    }

    /// F at a world point (may be +∞ far outside a shape with tiny ε).
    pub fn inside_outside(&self, p: &Point3<f64>) -> f64 {
        self.inside_outside_local(&self.pose.inverse_transform_point(p))
    }

    /// Whether F < 1 at a world point (strictly inside), decided as `inside_outside(p) < 1.0`.
    pub fn is_inside(&self, p: &Point3<f64>) -> bool {
        self.is_inside_local(&self.pose.inverse_transform_point(p))
    }

    /// [`Superellipsoid::is_inside`] at a point given in the shape frame. A point outside the
    /// box of the semi-axes is outside without a power: |x| ≥ a1 makes (x/a1)^(2/ε2) ≥ 1 in
    /// floating point too, and so F ≥ 1 (likewise y, z) — most points of a scene are far from
    /// most of its parts.
    #[inline]
    pub fn is_inside_local(&self, q: &Point3<f64>) -> bool {
        let [a1, a2, a3] = self.scale;
        q.x.abs() < a1 && q.y.abs() < a2 && q.z.abs() < a3 && self.inside_outside_local(q) < 1.0
    }

    /// ∇F at a world point, in world coordinates.
    ///
    /// ∂F/∂x = (2/ε1)·G^(ε2/ε1 − 1)·spow(x/a1, 2/ε2 − 1)/a1 with G = |x/a1|^(2/ε2) + |y/a2|^(2/ε2)
    /// (likewise y), ∂F/∂z = (2/ε1)·spow(z/a3, 2/ε1 − 1)/a3. On the z axis (G = 0) the x and y
    /// components are 0.
    pub fn gradient(&self, p: &Point3<f64>) -> Vector3<f64> {
        self.pose.rotation * self.gradient_local(&self.pose.inverse_transform_point(p))
    }

    /// ∇F at a point given in the shape frame, shape axes (see [`Superellipsoid::gradient`]).
    pub fn gradient_local(&self, q: &Point3<f64>) -> Vector3<f64> {
        let [a1, a2, a3] = self.scale;
        let (e1, e2) = (self.eps1, self.eps2);
        let (x, y, z) = (q.x / a1, q.y / a2, q.z / a3);
        let g = x.abs().powf(2.0 / e2) + y.abs().powf(2.0 / e2);
        let gfac = if g > 0.0 { (2.0 / e1) * g.powf(e2 / e1 - 1.0) } else { 0.0 };
        Vector3::new(gfac * spow(x, 2.0 / e2 - 1.0) / a1, gfac * spow(y, 2.0 / e2 - 1.0) / a2, (2.0 / e1) * spow(z, 2.0 / e1 - 1.0) / a3)
    }

    /// Radial (Euclidean along the ray) distance of a world point to the surface (Gross &
    /// Boult 1988): d = |p| · |1 − F(p)^(−ε1/2)| in the shape frame.
    pub fn radial_distance(&self, p: &Point3<f64>) -> f64 {
        let q = self.pose.inverse_transform_point(p);
        let f = self.inside_outside_local(&q);
        q.coords.norm() * (1.0 - f.powf(-self.eps1 / 2.0)).abs()
    }

    /// The surface point at latitude η ∈ [−π/2, π/2] and longitude ω ∈ [−π, π), world frame:
    /// (a1·C_η^ε1·C_ω^ε2, a2·C_η^ε1·S_ω^ε2, a3·S_η^ε1), C, S signed powers of cos, sin.
    pub fn point(&self, eta: f64, omega: f64) -> Point3<f64> {
        self.pose * self.point_local(eta, omega)
    }

    /// [`Superellipsoid::point`] in the shape frame.
    pub fn point_local(&self, eta: f64, omega: f64) -> Point3<f64> {
        let [a1, a2, a3] = self.scale;
        let (se, ce) = eta.sin_cos();
        let (so, co) = omega.sin_cos();
        let ring = spow(ce, self.eps1);
        Point3::new(a1 * ring * spow(co, self.eps2), a2 * ring * spow(so, self.eps2), a3 * spow(se, self.eps1))
    }

    /// The outward unit normal at (η, ω), world frame:
    /// ∝ (C_η^(2−ε1)·C_ω^(2−ε2)/a1, C_η^(2−ε1)·S_ω^(2−ε2)/a2, S_η^(2−ε1)/a3).
    pub fn normal(&self, eta: f64, omega: f64) -> Unit<Vector3<f64>> {
        Unit::new_normalize(self.pose.rotation * self.normal_local(eta, omega))
    }

    /// [`Superellipsoid::normal`] in shape axes, not normalised.
    pub fn normal_local(&self, eta: f64, omega: f64) -> Vector3<f64> {
        let [a1, a2, a3] = self.scale;
        let (se, ce) = eta.sin_cos();
        let (so, co) = omega.sin_cos();
        let ring = spow(ce, 2.0 - self.eps1);
        Vector3::new(ring * spow(co, 2.0 - self.eps2) / a1, ring * spow(so, 2.0 - self.eps2) / a2, spow(se, 2.0 - self.eps1) / a3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    fn posed() -> Superellipsoid {
        let pose = Pose::from_parts(Translation3::new(0.3, -1.0, 2.0), UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1));
        Superellipsoid::new(0.4, 1.3, [1.0, 2.0, 0.7]).unwrap().with_pose(pose).unwrap()
    }

    #[test]
    fn surface_points_have_unit_f() {
        let s = posed();
        for i in 0..30 {
            for j in 0..30 {
                let eta = -1.5 + 0.1 * i as f64;
                let omega = -3.1 + 0.21 * j as f64;
                let p = s.point(eta, omega);
                assert!((s.inside_outside(&p) - 1.0).abs() < 1e-12);
                assert!(s.radial_distance(&p) < 1e-12);
            }
        }
    }

    #[test]
    fn normal_is_parallel_to_gradient_and_gradient_matches_differences() {
        let s = posed();
        for &(eta, omega) in &[(0.3, 0.4), (-1.0, 2.0), (1.2, -2.5), (0.0, 0.1)] {
            let p = s.point(eta, omega);
            let g = s.gradient(&p);
            let n = s.normal(eta, omega);
            assert!(g.normalize().dot(&n) > 1.0 - 1e-12);
            let h = 1e-6;
            for k in 0..3 {
                let mut dp = Vector3::zeros();
                dp[k] = h;
                let fd = (s.inside_outside(&(p + dp)) - s.inside_outside(&(p - dp))) / (2.0 * h);
                assert!((fd - g[k]).abs() < 1e-5 * (1.0 + g.norm()));
            }
        }
    }

    #[test]
    fn radial_distance_of_sphere_is_euclidean() {
        let s = Superellipsoid::new(1.0, 1.0, [2.0, 2.0, 2.0]).unwrap();
        let d = s.radial_distance(&Point3::new(3.0, 4.0, 0.0));
        assert!((d - 3.0).abs() < 1e-14);
        let d = s.radial_distance(&Point3::new(0.0, 0.0, 0.5));
        assert!((d - 1.5).abs() < 1e-14);
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(Superellipsoid::new(0.0, 1.0, [1.0; 3]).is_err());
        assert!(Superellipsoid::new(1.0, 5.0, [1.0; 3]).is_err());
        assert!(Superellipsoid::new(1.0, 1.0, [1.0, -1.0, 1.0]).is_err());
        assert!(Superellipsoid::new(f64::NAN, 1.0, [1.0; 3]).is_err());
        let bad = Pose::translation(f64::NAN, 0.0, 0.0);
        assert!(Superellipsoid::new(1.0, 1.0, [1.0; 3]).unwrap().with_pose(bad).is_err());
    }
}
