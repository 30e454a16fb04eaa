//! C-point curve measures by adaptive quadrature, split at every C-point and at every zero of
//! the curve's trig terms (where the radius has kinks or cusps).

use super::superformula::polar_moments;
use super::SuperformulaMoments;
use crate::curve::{CPointCurve, PairBreak, PolarSample};
use crate::math::dual::Dual;
use crate::math::quadrature::{integrate_pieces, Integral};
use crate::Error;
use std::f64::consts::TAU;

impl CPointCurve {
    /// ∫ g(r, r′, φ) dφ over [lo, hi], to relative tolerance `rel_tol`, split at every break
    /// (for a closed curve, the breaks of every turn [lo, hi] meets; an open curve's interval
    /// must lie within its domain).
    pub fn integrate(&self, lo: f64, hi: f64, rel_tol: f64, g: impl Fn(&PolarSample) -> f64) -> Result<Integral, Error> {
        let [d0, d1] = self.angle_domain();
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(Error::invalid("interval", format!("[{lo}, {hi}]"), "must be finite with lo ≤ hi"));
        }
        let kinds = self.break_kinds();
        let mut pieces: Vec<(f64, [Option<PairBreak>; 2])> = vec![(lo, [None; 2]), (hi, [None; 2])];
        if self.closed() {
            let first = ((lo - d0) / TAU).floor() as i64;
            let last = ((hi - d0) / TAU).ceil() as i64;
            for turn in first..=last {
                let shift = TAU * turn as f64;
                pieces.extend(kinds.iter().map(|&(phi, kind)| (phi + shift, kind)).filter(|&(phi, _)| phi > lo && phi < hi));
            }
        } else if lo < d0 || hi > d1 {
            return Err(Error::invalid("interval", format!("[{lo}, {hi}]"), format!("lies outside the open curve's angles [{d0}, {d1}]")));
        } else {
            pieces.extend(kinds.iter().copied().filter(|&(phi, _)| phi > lo && phi < hi));
        }
        pieces.sort_by(|a, b| a.0.total_cmp(&b.0));
        pieces.dedup_by(|b, a| {
            let same = b.0 - a.0 <= 1e-13 * a.0.abs().max(1.0);
            if same {
                a.1 = [a.1[0].or(b.1[0]), a.1[1].or(b.1[1])];
            }
            same
        });
        let breaks: Vec<f64> = pieces.iter().map(|(phi, _)| *phi).collect();
        let integrand = |piece: usize, phi: f64, left: f64, right: f64| {
            let r = self.polar_near_breaks(phi, left, right, (pieces[piece].1, pieces[piece + 1].1));
            g(&PolarSample { phi, r: r.v, dr: r.d })
        };
        integrate_pieces(integrand, &breaks, rel_tol)
    }

    /// ∫ g(r, r′, φ) dφ over the domain, to relative tolerance `rel_tol`.
    fn integrate_polar(&self, rel_tol: f64, g: impl Fn(Dual, f64) -> f64) -> Result<f64, Error> {
        let [lo, hi] = self.angle_domain();
        Ok(self.integrate(lo, hi, rel_tol, |q| g(Dual { v: q.r, d: q.dr }, q.phi))?.value)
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
