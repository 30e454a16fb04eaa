//! Superformula measures by adaptive quadrature.

use crate::curve::Superformula;
use crate::Error;
use nalgebra::Point2;

/// Area, centroid and second moments of the region swept by a superformula curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuperformulaMoments {
    /// Area ½∮ρ² dφ.
    pub area: f64,
    /// Centroid ((1/3)∮ρ³cos φ, (1/3)∮ρ³sin φ)/area.
    pub centroid: Point2<f64>,
    /// I_x = ∫∫(y − ȳ)² dA, about the horizontal axis through the centroid.
    pub ix: f64,
    /// I_y = ∫∫(x − x̄)² dA.
    pub iy: f64,
    /// Product of area ∫∫(x − x̄)(y − ȳ) dA.
    pub ixy: f64,
    /// Polar moment J = I_x + I_y about the centroid.
    pub j: f64,
}

impl Superformula {
    /// Area ½∫ρ² dφ over the domain, to relative tolerance `rel_tol`.
    ///
    /// For a simple closed curve this is the enclosed area; for a self-overlapping one
    /// (several turns, a rhodonea) each region counts as often as the curve winds around it, and
    /// for an open spiral it is the area swept by the radius.
    pub fn area(&self, rel_tol: f64) -> Result<f64, Error> {
        let [lo, hi] = self.angle_domain();
        Ok(0.5 * self.integrate(lo, hi, rel_tol, |q| q.r * q.r)?.value)
    }

    /// Arc length ∫√(ρ² + ρ′²) dφ over the domain, to relative tolerance `rel_tol`, exact
    /// at cusps (see [`Superformula::integrate`]).
    pub fn perimeter(&self, rel_tol: f64) -> Result<f64, Error> {
        let [lo, hi] = self.angle_domain();
        Ok(self.integrate(lo, hi, rel_tol, |q| q.r.hypot(q.dr))?.value)
    }

    /// Area, centroid and centroidal second moments (each to `rel_tol` relative to the
    /// integral of its absolute integrand), with the winding-number convention of
    /// [`Superformula::area`]: ∫∫x^i y^j dA = (1/(i+j+2))∮ρ^(i+j+2) cosⁱφ sinʲφ dφ.
    pub fn moments(&self, rel_tol: f64) -> Result<SuperformulaMoments, Error> {
        let [lo, hi] = self.angle_domain();
        polar_moments(|g| {
            Ok(self
                .integrate(lo, hi, rel_tol, |q| {
                    let (s, c) = q.phi.sin_cos();
                    g(q.r, c, s)
                })?
                .value)
        })
    }
}

/// Area, centroid and centroidal second moments of a region bounded by a polar curve, from a
/// quadrature `int(g)` = ∮ g(ρ, cos φ, sin φ) dφ: ∫∫x^i y^j dA = (1/(i+j+2))∮ρ^(i+j+2) cosⁱφ sinʲφ dφ.
pub(crate) fn polar_moments(int: impl Fn(&dyn Fn(f64, f64, f64) -> f64) -> Result<f64, Error>) -> Result<SuperformulaMoments, Error> {
    let area = 0.5 * int(&|r, _, _| r * r)?;
    let mx = int(&|r, c, _| r * r * r * c)? / 3.0;
    let my = int(&|r, _, s| r * r * r * s)? / 3.0;
    let yy = int(&|r, _, s| (r * s).powi(2) * r * r)? / 4.0;
    let xx = int(&|r, c, _| (r * c).powi(2) * r * r)? / 4.0;
    let xy = int(&|r, c, s| r * r * r * r * c * s)? / 4.0;
    let centroid = Point2::new(mx / area, my / area);
    let ix = yy - area * centroid.y * centroid.y;
    let iy = xx - area * centroid.x * centroid.x;
    let ixy = xy - area * centroid.x * centroid.y;
    Ok(SuperformulaMoments { area, centroid, ix, iy, ixy, j: ix + iy })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::{Modulation, Superellipse, SuperformulaParams, Symmetry};
    use std::f64::consts::PI;

    fn ellipse() -> Superformula {
        let mut p = SuperformulaParams::new(Symmetry::integer(4), 2.0, 2.0, 2.0);
        p.a = 2.0;
        Superformula::new(p).unwrap()
    }

    #[test]
    fn ellipse_anchor() {
        // ARCHITECTURE.md §3: m = 4, n = 2, a = 2, b = 1 is the ellipse with semi-axes 2 and 1.
        let e = ellipse();
        assert!((e.area(1e-12).unwrap() - 2.0 * PI).abs() < 1e-12);
        assert!((e.perimeter(1e-12).unwrap() - 9.688448220547676).abs() < 1e-12);
        let m = e.moments(1e-12).unwrap();
        // ellipse: I_x = πab³/4, I_y = πa³b/4
        assert!((m.ix - PI * 2.0 / 4.0).abs() < 1e-11);
        assert!((m.iy - PI * 8.0 / 4.0).abs() < 1e-11);
        assert!(m.centroid.coords.norm() < 1e-12 && m.ixy.abs() < 1e-12);
    }

    #[test]
    fn superellipse_as_superformula_matches_closed_forms() {
        // m = 4, n1 = n2 = n3 = n, a = b is the supercircle |x|ⁿ + |y|ⁿ = 1.
        for n in [0.5, 1.0, 3.0, 7.5] {
            let s = Superformula::simple(4.0, n, n, n).unwrap();
            let c = Superellipse::supercircle(n).unwrap();
            assert!((s.area(1e-13).unwrap() / c.area() - 1.0).abs() < 1e-12, "area n = {n}");
            let p = c.perimeter(1e-13).unwrap();
            assert!((s.perimeter(1e-13).unwrap() / p - 1.0).abs() < 1e-11, "perimeter n = {n}");
            let m = s.moments(1e-13).unwrap();
            let (ix, iy, _) = c.second_moments();
            assert!((m.ix / ix - 1.0).abs() < 1e-11 && (m.iy / iy - 1.0).abs() < 1e-11);
        }
    }

    #[test]
    fn cusps_converge_to_full_precision() {
        // n2 = n3 = 0.3 < 1: r′ is infinite at every lobe end. Compare against a much finer
        // independent sum: the tolerance is honoured.
        let s = Superformula::simple(5.0, 1.0, 0.3, 0.3).unwrap();
        let coarse = s.perimeter(1e-10).unwrap();
        let fine = s.perimeter(1e-14).unwrap();
        assert!((coarse / fine - 1.0).abs() < 1e-10);
        // Reference: mpmath 1.3 at 40 digits, tanh-sinh on the same ten pieces with the
        // analytic r′ (6.944268246691077588…).
        assert!((fine / 6.944_268_246_691_078 - 1.0).abs() < 1e-12, "{fine}");
    }

    #[test]
    fn rational_m_area_counts_windings_and_spirals_sweep() {
        // m = 7/6 closes after 6 turns; its area functional is 6× the one-turn integral's mean.
        let s = Superformula::new(SuperformulaParams::new(Symmetry::parse("7/6").unwrap(), 1.0, 1.0, 1.0)).unwrap();
        assert_eq!(s.turns(), 6.0);
        assert!(s.area(1e-10).unwrap() > 0.0);
        // Archimedean spiral ρ = 1 + φ/2π over one turn: ½∫(1 + φ/2π)² dφ = π(1 + 1 + 1/3).
        let mut p = SuperformulaParams::new(Symmetry::integer(0), 1.0, 1.0, 1.0);
        p.modulation = Modulation::Archimedean { growth: 1.0 };
        p.turns = Some(1.0);
        // m = 0: |cos 0|ⁿ + |sin 0|ⁿ = 1, so r = 1 and ρ = f.
        let sp = Superformula::new(p).unwrap();
        assert!((sp.area(1e-13).unwrap() - PI * (7.0 / 3.0)).abs() < 1e-12);
    }
}
