//! Volumes of 3D supershapes and sweeps by products of 1D quadratures.
//!
//! For P(θ, q) = (U(θ)·q1, q2) with U the cross-section curve and q a point of the profile
//! region S (q1 the distance from the axis), the Jacobian is q1·(U × U′) = q1·r1², so
//! V = ∫ r1(θ)² [∫∫_S q1 dA] dθ. For the spherical product S is the half-plane part of r2
//! (∫∫_S q1 dA = ⅓∫r2³cos φ dφ, φ ∈ [−π/2, π/2]); for the toroidal one it is r2's region moved
//! out by R and turned by τθ (∫∫_S q1 dA = R·A2 + M_x cos τθ − M_y sin τθ).

use crate::math::quadrature::integrate;
use crate::solid::{Supershape3d, Supershape3dKind, Sweep, SweepPath};
use crate::Error;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

impl Supershape3d {
    /// Volume to relative tolerance `rel_tol` (the twist does not change it for the spherical
    /// product: each slice is turned rigidly).
    pub fn volume(&self, rel_tol: f64) -> Result<f64, Error> {
        let (r1, r2) = (self.r1(), self.r2());
        match self.kind() {
            Supershape3dKind::Spherical => {
                let cross = r1.integrate(-PI, PI, rel_tol, |q| q.r * q.r)?.value;
                let profile = r2.integrate(-FRAC_PI_2, FRAC_PI_2, rel_tol, |q| q.r.powi(3) * q.phi.cos())?.value / 3.0;
                Ok(cross * profile)
            }
            Supershape3dKind::Toroidal { radius } => {
                let tau = self.twist();
                let area2 = 0.5 * r2.integrate(-PI, PI, rel_tol, |q| q.r * q.r)?.value;
                let mx = r2.integrate(-PI, PI, rel_tol, |q| q.r.powi(3) * q.phi.cos())?.value / 3.0;
                let my = r2.integrate(-PI, PI, rel_tol, |q| q.r.powi(3) * q.phi.sin())?.value / 3.0;
                let plain = r1.integrate(-PI, PI, rel_tol, |q| q.r * q.r)?.value;
                let (with_cos, with_sin) = if tau == 0.0 {
                    (plain, 0.0)
                } else {
                    (
                        r1.integrate(-PI, PI, rel_tol, |q| q.r * q.r * (tau * q.phi).cos())?.value,
                        r1.integrate(-PI, PI, rel_tol, |q| q.r * q.r * (tau * q.phi).sin())?.value,
                    )
                };
                Ok(radius * area2 * plain + mx * with_cos - my * with_sin)
            }
        }
    }
}

impl Sweep {
    /// Volume to relative tolerance `rel_tol`: ∫ s²A(t) along a line, and
    /// 2πT∫ (R(t)·s²A(t) + s³M_x(t)) dt along a helix (the meridian-plane map has Jacobian
    /// equal to the distance from the axis, whatever the pitch), with A and M_x the area and
    /// first moment of the cross-section at path fraction t.
    pub fn volume(&self, rel_tol: f64) -> Result<f64, Error> {
        let failure = std::cell::Cell::new(None);
        let inner_tol = rel_tol * 0.1;
        let slice = |t: f64| -> Result<f64, Error> {
            let (section, s) = self.cross_section(t)?;
            let area = section.area(inner_tol)? * s * s;
            Ok(match self.path() {
                SweepPath::Line { length } => length * area,
                SweepPath::Helix { radius, turns, growth, .. } => {
                    let mx = section.integrate(0.0, TAU, inner_tol, |q| q.r.powi(3) * q.phi.cos())?.value / 3.0 * s.powi(3);
                    TAU * turns * ((radius + growth * turns * t) * area + mx)
                }
            })
        };
        let r = integrate(
            |t, _, _| {
                slice(t).unwrap_or_else(|e| {
                    failure.set(Some(e));
                    f64::NAN
                })
            },
            0.0,
            1.0,
            rel_tol,
        );
        if let Some(e) = failure.take() {
            return Err(e);
        }
        Ok(r?.value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::Superformula;

    #[test]
    fn sphere_and_torus() {
        let c = Superformula::simple(4.0, 2.0, 2.0, 2.0).unwrap();
        let s = Supershape3d::spherical(c, c).unwrap();
        assert!((s.volume(1e-12).unwrap() - 4.0 * PI / 3.0).abs() < 1e-12);
        let t = Supershape3d::toroidal(c, c, 3.0).unwrap();
        assert!((t.volume(1e-12).unwrap() - 2.0 * PI * PI * 3.0).abs() < 1e-11);
    }

    #[test]
    fn cylinder_and_cone_sweeps() {
        let c = Superformula::simple(4.0, 2.0, 2.0, 2.0).unwrap();
        let cyl = Sweep::new(c, c, [1.0, 1.0], SweepPath::Line { length: 2.0 }).unwrap();
        assert!((cyl.volume(1e-12).unwrap() - 2.0 * PI).abs() < 1e-11);
        let cone = Sweep::new(c, c, [1.0, 0.5], SweepPath::Line { length: 3.0 }).unwrap();
        // frustum πh(R² + Rr + r²)/3
        assert!((cone.volume(1e-12).unwrap() - PI * 3.0 * (1.0 + 0.5 + 0.25) / 3.0).abs() < 1e-11);
        let coil = Sweep::new(c, c, [0.2, 0.2], SweepPath::Helix { radius: 1.0, pitch: 0.5, turns: 2.0, growth: 0.0 }).unwrap();
        // Pappus: 2π R · πr² per turn
        assert!((coil.volume(1e-12).unwrap() - 2.0 * TAU * PI * 0.04).abs() < 1e-11);
    }
}
