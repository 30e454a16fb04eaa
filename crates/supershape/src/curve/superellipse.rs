//! The superellipse (Lamé curve) |x/a|^nx + |y/b|^ny = 1.

use super::Curve2;
use crate::math::{roots::brent_root, spow};
use crate::{check_range, Error};
use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

/// Largest exponent accepted: beyond it `|x|^n` underflows for |x| < 0.5 and the curve is a
/// rectangle to double precision anyway.
pub const MAX_EXPONENT: f64 = 1000.0;
/// Smallest exponent accepted.
pub const MIN_EXPONENT: f64 = 1e-3;

/// A superellipse |x/a|^nx + |y/b|^ny ≤ 1, with semi-axes `a`, `b` and exponents `nx`, `ny`
/// (usually equal: `n`). `n = 2` is an ellipse, `n = 1` a rhombus, `n < 1` a concave star
/// (`n = 2/3`: astroid), `n → ∞` a rectangle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Superellipse {
    a: f64,
    b: f64,
    nx: f64,
    ny: f64,
    /// Normalised coordinate d where dᴺˣ + dᴺʸ = 1: the octant split of the parametrisation.
    #[serde(skip)]
    split: f64,
}

/// A point of a curve with its outward normal, scaled so that `normal · point = 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveSample {
    /// The point on the curve.
    pub point: Point2<f64>,
    /// Outward normal with `normal · point = 1` (the support-normalised normal); may be
    /// infinite at a cusp.
    pub normal: Vector2<f64>,
}

impl Superellipse {
    /// The superellipse |x/a|^n + |y/b|^n = 1.
    pub fn new(a: f64, b: f64, n: f64) -> Result<Self, Error> {
        Self::with_exponents(a, b, n, n)
    }

    /// The superellipse |x/a|^nx + |y/b|^ny = 1 with separate exponents (Euzet).
    pub fn with_exponents(a: f64, b: f64, nx: f64, ny: f64) -> Result<Self, Error> {
        check_range("a", a, 0.0, f64::MAX, true)?;
        check_range("b", b, 0.0, f64::MAX, true)?;
        check_range("n", nx, MIN_EXPONENT, MAX_EXPONENT, false)?;
        check_range("n", ny, MIN_EXPONENT, MAX_EXPONENT, false)?;
        let split = if nx == ny { 0.5f64.powf(1.0 / nx) } else { brent_root(|d| d.powf(nx) + d.powf(ny) - 1.0, 0.0, 1.0, 1e-16)? };
        Ok(Superellipse { a, b, nx, ny, split })
    }

    /// The unit supercircle |x|^n + |y|^n = 1.
    pub fn supercircle(n: f64) -> Result<Self, Error> {
        Self::new(1.0, 1.0, n)
    }

    /// Semi-axis along x.
    pub fn a(&self) -> f64 {
        self.a
    }
    /// Semi-axis along y.
    pub fn b(&self) -> f64 {
        self.b
    }
    /// Exponent of the x term.
    pub fn nx(&self) -> f64 {
        self.nx
    }
    /// Exponent of the y term.
    pub fn ny(&self) -> f64 {
        self.ny
    }

    /// The normalised coordinate d with dⁿˣ + dⁿʸ = 1, where the curve crosses X = Y.
    pub(crate) fn split(&self) -> f64 {
        self.split
    }

    /// The implicit value |x/a|^nx + |y/b|^ny: < 1 inside, 1 on the curve, > 1 outside.
    pub fn inside_outside(&self, p: Point2<f64>) -> f64 {
        (p.x / self.a).abs().powf(self.nx) + (p.y / self.b).abs().powf(self.ny)
    }

    /// Polar radius r(φ): the distance from the centre to the curve in direction φ.
    ///
    /// Closed form `(|cos φ/a|^n + |sin φ/b|^n)^(−1/n)` for equal exponents; with separate
    /// exponents, the root of |r cos φ/a|^nx + |r sin φ/b|^ny = 1 (bisection, full precision).
    pub fn radius(&self, phi: f64) -> f64 {
        let (s, c) = phi.sin_cos();
        if self.nx == self.ny {
            return ((c / self.a).abs().powf(self.nx) + (s / self.b).abs().powf(self.ny)).powf(-1.0 / self.nx);
        }
        // g is increasing in r, negative at 0 and positive at 1.01·√(a² + b²), which lies outside
        // the box [−a, a] × [−b, b] holding the curve; bisection to the last bit cannot fail (the
        // sum is capped so a huge exponent cannot overflow it).
        let g = |r: f64| ((r * c / self.a).abs().powf(self.nx) + (r * s / self.b).abs().powf(self.ny)).min(2.0) - 1.0;
        let (mut lo, mut hi) = (0.0, 1.01 * self.a.hypot(self.b));
        for _ in 0..64 {
            let mid = 0.5 * (lo + hi);
            if g(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Barr's parametric point (a·C^(2/nx), b·S^(2/ny)) with C, S the signed powers of cos t,
    /// sin t — `t` is *not* the polar angle.
    pub fn parametric_point(&self, t: f64) -> Point2<f64> {
        let (s, c) = t.sin_cos();
        Point2::new(self.a * supercos(c, self.nx), self.b * supersin(s, self.ny))
    }

    /// The point and normal at the well-conditioned parameter `s` (period 8, one unit per
    /// octant, counter-clockwise from (a, 0)).
    ///
    /// In the first octant the normalised height Y = y/b runs linearly from 0 to the diagonal
    /// value d and X = (1 − Y^ny)^(1/nx); in the second X runs linearly back from d to 0. Both
    /// coordinates have bounded slope in their octant, unlike the angle parametrisation, whose
    /// flat faces collapse into a parameter interval of width ~2^(−n) for large n.
    pub fn sample(&self, s: f64) -> CurveSample {
        let (x, y) = self.normalised(s);
        self.sample_at_normalised(x, y)
    }

    /// The point alone at `s` (see [`Superellipse::sample`]): half its powers, for the
    /// arc-length tables that evaluate a curve thousands of times.
    pub fn point_at(&self, s: f64) -> Point2<f64> {
        let (x, y) = self.normalised(s);
        Point2::new(self.a * x, self.b * y)
    }

    /// Normalised (X, Y) on the curve at `s`.
    fn normalised(&self, s: f64) -> (f64, f64) {
        let s = s.rem_euclid(8.0);
        let octant = (s.floor() as i32).min(7);
        let f = s - octant as f64;
        let quadrant = octant / 2;
        // 0..2 through the quadrant; odd quadrants walk the first-quadrant arc backwards.
        let along = if octant % 2 == 0 { f } else { 1.0 + f };
        match quadrant {
            0 => self.first_quadrant(along),
            1 => {
                let (x, y) = self.first_quadrant(2.0 - along);
                (-x, y)
            }
            2 => {
                let (x, y) = self.first_quadrant(along);
                (-x, -y)
            }
            _ => {
                let (x, y) = self.first_quadrant(2.0 - along);
                (x, -y)
            }
        }
    }

    /// Point and support-normalised normal at normalised coordinates (X, Y) on the curve.
    fn sample_at_normalised(&self, x: f64, y: f64) -> CurveSample {
        let point = Point2::new(self.a * x, self.b * y);
        // ∇(X^nx + Y^ny) direction, scaled so that n·p = X^nx + Y^ny = 1 when nx = ny; in general
        // divide by n·p.
        let gx = spow(x, self.nx - 1.0) * self.nx / self.a;
        let gy = spow(y, self.ny - 1.0) * self.ny / self.b;
        let g = Vector2::new(gx, gy);
        let support = g.dot(&point.coords);
        CurveSample { point, normal: g / support }
    }

    /// Normalised (X, Y) in the first quadrant at `along ∈ [0, 2]` (0: (1, 0), 1: diagonal,
    /// 2: (0, 1)).
    fn first_quadrant(&self, along: f64) -> (f64, f64) {
        if along <= 1.0 {
            let y = along * self.split;
            let x = (1.0 - y.powf(self.ny)).max(0.0).powf(1.0 / self.nx);
            (x, y)
        } else {
            let x = (2.0 - along) * self.split;
            let y = (1.0 - x.powf(self.nx)).max(0.0).powf(1.0 / self.ny);
            (x, y)
        }
    }
}

/// The supercircle cosine spow(cos t, 2/n): x-coordinate of Barr's parametrisation of the
/// unit supercircle |x|^n + |y|^n = 1, given `cos t`.
#[inline]
pub fn supercos(cos_t: f64, n: f64) -> f64 {
    spow(cos_t, 2.0 / n)
}

/// The supercircle sine spow(sin t, 2/n), given `sin t`.
#[inline]
pub fn supersin(sin_t: f64, n: f64) -> f64 {
    spow(sin_t, 2.0 / n)
}

impl Curve2 for Superellipse {
    fn domain(&self) -> [f64; 2] {
        [0.0, 8.0]
    }
    fn is_closed(&self) -> bool {
        true
    }
    fn point(&self, t: f64) -> Point2<f64> {
        self.point_at(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_lie_on_the_curve_with_unit_support() {
        for &(a, b, nx, ny) in
            &[(1.0, 1.0, 2.0, 2.0), (2.0, 0.5, 5.0, 5.0), (1.0, 3.0, 0.6, 0.6), (1.5, 1.0, 3.0, 1.2), (1.0, 1.0, 200.0, 200.0)]
        {
            let e = Superellipse::with_exponents(a, b, nx, ny).unwrap();
            for i in 0..=800 {
                let s = i as f64 / 100.0;
                let q = e.sample(s);
                assert!((e.inside_outside(q.point) - 1.0).abs() < 1e-12, "{a} {b} {nx} {ny} s={s}");
                if q.normal.iter().all(|v| v.is_finite()) {
                    assert!((q.normal.dot(&q.point.coords) - 1.0).abs() < 1e-12);
                }
            }
            // continuity at octant boundaries
            for k in 0..8 {
                let p0 = e.sample(k as f64 - 1e-12).point;
                let p1 = e.sample(k as f64 + 1e-12).point;
                assert!((p0 - p1).norm() < 1e-9, "jump at octant {k} for {a} {b} {nx} {ny}");
            }
            // counter-clockwise
            let p = e.sample(1.5).point;
            assert!(p.x > 0.0 && p.y > 0.0);
            let p = e.sample(2.5).point;
            assert!(p.x < 0.0 && p.y > 0.0);
            let p = e.sample(6.5).point;
            assert!(p.x > 0.0 && p.y < 0.0);
        }
    }

    #[test]
    fn radius_agrees_with_implicit() {
        // includes a thin, large-exponent case whose polar root needs the full box bracket
        for e in [Superellipse::with_exponents(2.0, 1.0, 3.0, 1.5).unwrap(), Superellipse::with_exponents(1.0, 50.0, 40.0, 3.0).unwrap()] {
            for i in 0..50 {
                let phi = i as f64 * 0.13;
                let r = e.radius(phi);
                let p = Point2::new(r * phi.cos(), r * phi.sin());
                assert!((e.inside_outside(p) - 1.0).abs() < 1e-12);
            }
        }
        let c = Superellipse::new(2.0, 1.0, 2.5).unwrap();
        let p = c.parametric_point(0.7);
        assert!((c.inside_outside(p) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(Superellipse::new(0.0, 1.0, 2.0).is_err());
        assert!(Superellipse::new(1.0, f64::NAN, 2.0).is_err());
        assert!(Superellipse::new(1.0, 1.0, -1.0).is_err());
        assert!(Superellipse::new(1.0, 1.0, f64::INFINITY).is_err());
    }
}
