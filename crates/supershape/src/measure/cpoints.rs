//! C-point curve measures by adaptive quadrature, split at every C-point and at every zero of
//! the curve's trig terms (where the radius has kinks or cusps).

use super::superformula::polar_moments;
use super::SuperformulaMoments;
use crate::curve::CPointCurve;
use crate::math::dual::Dual;
use crate::math::quadrature::integrate_pieces;
use crate::Error;

impl CPointCurve {
    /// ∫ g(r, r′, φ) dφ over the domain, to relative tolerance `rel_tol`.
    fn integrate_polar(&self, rel_tol: f64, g: impl Fn(Dual, f64) -> f64) -> Result<f64, Error> {
        let kinds = self.break_kinds();
        let breaks: Vec<f64> = kinds.iter().map(|(phi, _)| *phi).collect();
        let integrand = |piece: usize, phi: f64, left: f64, right: f64| {
            g(self.polar_near_breaks(phi, left, right, (kinds[piece].1, kinds[piece + 1].1)), phi)
        };
        Ok(integrate_pieces(integrand, &breaks, rel_tol)?.value)
    }

    /// Area ½∮r² dφ (the enclosed area of a closed curve; for an open one, the area the radius
    /// sweeps), to relative tolerance `rel_tol`.
    pub fn area(&self, rel_tol: f64) -> Result<f64, Error> {
        Ok(0.5 * self.integrate_polar(rel_tol, |r, _| r.v * r.v)?)
    }

    /// Arc length ∫√(r² + r′²) dφ plus the radial segments that join the radii where a step
    /// transition jumps, to relative tolerance `rel_tol`.
    pub fn perimeter(&self, rel_tol: f64) -> Result<f64, Error> {
        Ok(self.integrate_polar(rel_tol, |r, _| r.v.hypot(r.d))? + self.jumps().iter().sum::<f64>())
    }

    /// Area, centroid and centroidal second moments, as [`crate::Superformula::moments`].
    pub fn moments(&self, rel_tol: f64) -> Result<SuperformulaMoments, Error> {
        polar_moments(|g| {
            self.integrate_polar(rel_tol, |r, phi| {
                let (s, c) = phi.sin_cos();
                g(r.v, c, s)
            })
        })
    }
}
