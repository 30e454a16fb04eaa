//! Barr's supertoroid.

use super::{check_eps, check_pose, check_scale, Pose};
use crate::math::spow;
use crate::{check_range, Error};
use nalgebra::Point3;

/// A supertoroid (Barr 1981): semi-axes `scale = [a1, a2, a3]`, ring offset `a4 > 1` (the
/// major radius in units of a1, a2), exponents ε1 (tube cross-section) and ε2 (ring):
///
/// x = a1 (a4 + C_η^ε1) C_ω^ε2, y = a2 (a4 + C_η^ε1) S_ω^ε2, z = a3 S_η^ε1, η, ω ∈ [−π, π);
///
/// F = ((|x/a1|^(2/ε2) + |y/a2|^(2/ε2))^(ε2/2) − a4)^(2/ε1) + |z/a3|^(2/ε1), < 1 inside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Supertoroid {
    eps1: f64,
    eps2: f64,
    scale: [f64; 3],
    a4: f64,
    pose: Pose,
}

impl Supertoroid {
    /// A supertoroid at the origin; exponents in [1e-3, 4], semi-axes > 0, `a4 > 1`.
    pub fn new(eps1: f64, eps2: f64, scale: [f64; 3], a4: f64) -> Result<Self, Error> {
        Ok(Supertoroid {
            eps1: check_eps("eps1", eps1)?,
            eps2: check_eps("eps2", eps2)?,
            scale: check_scale(scale)?,
            a4: check_range("a4", a4, 1.0, 1e6, true)?,
            pose: Pose::identity(),
        })
    }

    /// The same shape placed by `pose`.
    pub fn with_pose(mut self, pose: Pose) -> Result<Self, Error> {
        check_pose(&pose)?;
        self.pose = pose;
        Ok(self)
    }

    /// Tube exponent ε1.
    pub fn eps1(&self) -> f64 {
        self.eps1
    }
    /// Ring exponent ε2.
    pub fn eps2(&self) -> f64 {
        self.eps2
    }
    /// Semi-axes [a1, a2, a3].
    pub fn scale(&self) -> [f64; 3] {
        self.scale
    }
    /// Ring offset a4.
    pub fn a4(&self) -> f64 {
        self.a4
    }
    /// World-from-shape pose.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// F at a world point.
    pub fn inside_outside(&self, p: &Point3<f64>) -> f64 {
        let q = self.pose.inverse_transform_point(p);
        let [a1, a2, a3] = self.scale;
        let ring = ((q.x / a1).abs().powf(2.0 / self.eps2) + (q.y / a2).abs().powf(2.0 / self.eps2)).powf(self.eps2 / 2.0);
        (ring - self.a4).abs().powf(2.0 / self.eps1) + (q.z / a3).abs().powf(2.0 / self.eps1)
    }

    /// Signed radial distance from a world point to the surface, outside positive: with the
    /// ring coordinate ρ = (|x/a1|^(2/ε2) + |y/a2|^(2/ε2))^(ε2/2), the point q (shape frame) lies
    /// in the cross-section through c = (x·a4/ρ, y·a4/ρ, 0) on the tube's centre line
    /// (ρ(c) = a4); F scales as t^(2/ε1) along the ray c + t(q − c), so the surface is at
    /// t = F^(−ε1/2) and d = |q − c|·(1 − F^(−ε1/2)) — Jaklič et al.'s radial Euclidean
    /// distance of superquadrics with the centre line for the centre. Exact for a torus
    /// (ε1 = ε2 = 1, a1 = a2 = a3).
    pub fn radial_distance(&self, p: &Point3<f64>) -> f64 {
        radial_distance_local(&self.pose.inverse_transform_point(p), self.scale, self.a4, [self.eps1, self.eps2])
    }

    /// The surface point at (η, ω) ∈ [−π, π)², world frame.
    pub fn point(&self, eta: f64, omega: f64) -> Point3<f64> {
        let [a1, a2, a3] = self.scale;
        let (se, ce) = eta.sin_cos();
        let (so, co) = omega.sin_cos();
        let ring = self.a4 + spow(ce, self.eps1);
        self.pose * Point3::new(a1 * ring * spow(co, self.eps2), a2 * ring * spow(so, self.eps2), a3 * spow(se, self.eps1))
    }
}

/// [`Supertoroid::radial_distance`] of a shape-frame point, from the shape's parameters (the
/// fit evaluates it without building a checked solid).
pub(crate) fn radial_distance_local(q: &Point3<f64>, [a1, a2, a3]: [f64; 3], a4: f64, [e1, e2]: [f64; 2]) -> f64 {
    let rho = ((q.x / a1).abs().powf(2.0 / e2) + (q.y / a2).abs().powf(2.0 / e2)).powf(e2 / 2.0);
    let f = (rho - a4).abs().powf(2.0 / e1) + (q.z / a3).abs().powf(2.0 / e1);
    let towards = if rho > 1e-12 { 1.0 - a4 / rho } else { 1.0 };
    let offset = nalgebra::Vector3::new(q.x * towards, q.y * towards, q.z).norm();
    let d = offset * (1.0 - f.powf(-e1 / 2.0));
    // At the centre line itself (F = 0) the ray has no direction: the tube's half-width.
    if d.is_finite() {
        d
    } else {
        -offset
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn surface_points_have_unit_f() {
        let t = Supertoroid::new(0.5, 1.4, [1.0, 1.5, 0.8], 2.5).unwrap().with_pose(Pose::translation(1.0, 2.0, 3.0)).unwrap();
        for i in 0..25 {
            for j in 0..25 {
                let p = t.point(-3.1 + 0.25 * i as f64, -3.0 + 0.24 * j as f64);
                assert!((t.inside_outside(&p) - 1.0).abs() < 1e-12);
            }
        }
        assert!(Supertoroid::new(1.0, 1.0, [1.0; 3], 0.5).is_err());
    }
}
