//! Superellipse measures; `pi_n` and compactness of supercircles.

use crate::curve::Superellipse;
use crate::math::quadrature::integrate;
use crate::math::roots::brent_root;
use crate::math::special::digamma;
use crate::Error;

impl Superellipse {
    /// ∫∫ x^p y^q dA over the region |x/a|^nx + |y/b|^ny ≤ 1, in closed form:
    /// 4 a^(p+1) b^(q+1) Γ((p+1)/nx) Γ((q+1)/ny) / (nx·ny·Γ(1 + (p+1)/nx + (q+1)/ny)) for even
    /// p, q (ARCHITECTURE.md §3, the Dirichlet integral after u = Xⁿˣ, v = Yⁿʸ), 0 if either is odd.
    pub fn moment(&self, p: u32, q: u32) -> f64 {
        if p % 2 == 1 || q % 2 == 1 {
            return 0.0;
        }
        let (alpha, beta) = ((p + 1) as f64 / self.nx(), (q + 1) as f64 / self.ny());
        4.0 * self.a().powi(p as i32 + 1) * self.b().powi(q as i32 + 1) * super::dirichlet(alpha, beta) / (self.nx() * self.ny())
    }

    /// Area 4ab·Γ(1 + 1/nx)Γ(1 + 1/ny)/Γ(1 + 1/nx + 1/ny) (= 4ab Γ(1+1/n)²/Γ(1+2/n)).
    pub fn area(&self) -> f64 {
        self.moment(0, 0)
    }

    /// Second moments of area about the centroid (the origin): (I_x = ∫∫y² dA, I_y = ∫∫x² dA,
    /// J = I_x + I_y), closed form.
    pub fn second_moments(&self) -> (f64, f64, f64) {
        let (ix, iy) = (self.moment(0, 2), self.moment(2, 0));
        (ix, iy, ix + iy)
    }

    /// Perimeter by quadrature to relative tolerance `rel_tol`.
    ///
    /// Each quadrant is split at the point where X = Y (normalised coordinates) and each half
    /// integrated in the coordinate that runs across it — Y on the half next to the x axis when
    /// ny ≥ 1, else u = Y^ny — so the integrand stays bounded for every exponent. This avoids the
    /// trap of the parametrisation (cos t)^(2/n), which loses digits fast for large n.
    pub fn perimeter(&self, rel_tol: f64) -> Result<f64, Error> {
        let d = self.split();
        let half_a = octant_arc(self.a(), self.b(), self.nx(), self.ny(), d, rel_tol)?;
        let half_b = octant_arc(self.b(), self.a(), self.ny(), self.nx(), d, rel_tol)?;
        Ok(4.0 * (half_a + half_b))
    }
}

/// Arc length of |x/a|^nx + |y/b|^ny = 1 from (a, 0) to the point where x/a = y/b = d.
fn octant_arc(a: f64, b: f64, nx: f64, ny: f64, d: f64, rel_tol: f64) -> Result<f64, Error> {
    let r = if ny >= 1.0 {
        // x = a(1 − Yⁿʸ)^(1/nx), y = bY
        integrate(
            |y, _, _| {
                let dx = (ny / nx) * y.powf(ny - 1.0) * (1.0 - y.powf(ny)).powf(1.0 / nx - 1.0);
                b.hypot(a * dx)
            },
            0.0,
            d,
            rel_tol,
        )?
    } else {
        // u = Yⁿʸ: x = a(1 − u)^(1/nx), y = b·u^(1/ny)
        integrate(
            |u, _, _| {
                let dy = u.powf(1.0 / ny - 1.0) / ny;
                let dx = (1.0 - u).powf(1.0 / nx - 1.0) / nx;
                (b * dy).hypot(a * dx)
            },
            0.0,
            d.powf(ny),
            rel_tol,
        )?
    };
    Ok(r.value)
}

/// π_n: half the perimeter of the unit supercircle |x|ⁿ + |y|ⁿ = 1 (Gielis), to about 1e-15
/// relative. π_1 = 2√2, π_2 = π, π_(2/3) = 3, π_n → 4 as n → 0⁺ or ∞.
pub fn pi_n(n: f64) -> Result<f64, Error> {
    let c = Superellipse::supercircle(n)?;
    Ok(4.0 * octant_arc(1.0, 1.0, n, n, c.split(), 1e-15)?)
}

/// dπ_n/dn for n ≥ 1, differentiating under the integral of [`pi_n`]: with X(Y) = (1 − Yⁿ)^(1/n)
/// and g = √(1 + X′²) on [0, d], d = 2^(−1/n),
/// dπ_n/dn = 4·(√2·d·ln 2/n² + ∫₀ᵈ X′²·L/g dY),
/// L = ∂ ln|X′|/∂n = ln Y − ln(1 − Yⁿ)/n² − (1/n − 1)·Yⁿ ln Y/(1 − Yⁿ).
pub fn pi_n_derivative(n: f64) -> Result<f64, Error> {
    crate::check_range("n", n, 1.0, crate::curve::superellipse::MAX_EXPONENT, false)?;
    let d = 0.5f64.powf(1.0 / n);
    let r = integrate(
        |y, _, _| {
            if y == 0.0 {
                return 0.0;
            }
            let yn = y.powf(n);
            let dx = y.powf(n - 1.0) * (1.0 - yn).powf(1.0 / n - 1.0);
            let ln_y = y.ln();
            let l = ln_y - (-yn).ln_1p() / (n * n) - (1.0 / n - 1.0) * yn * ln_y / (1.0 - yn);
            dx * dx * l / (1.0 + dx * dx).sqrt()
        },
        0.0,
        d,
        1e-14,
    )?;
    Ok(4.0 * (std::f64::consts::SQRT_2 * d * std::f64::consts::LN_2 / (n * n) + r.value))
}

/// The exponent n < 2 at which π_n = π (Gielis: ≈ 0.561494), to 1e-14.
pub fn pi_n_equals_pi() -> Result<f64, Error> {
    brent_root(|n| pi_n(n).map_or(f64::NAN, |p| p - std::f64::consts::PI), 0.4, 0.9, 1e-15)
}

/// Compactness of the unit supercircle: area / perimeter = 2Γ(1+1/n)²/(Γ(1+2/n)·π_n).
/// Circle and square both give 0.5.
pub fn compactness(n: f64) -> Result<f64, Error> {
    let c = Superellipse::supercircle(n)?;
    Ok(c.area() / (2.0 * pi_n(n)?))
}

/// The exponent that maximises [`compactness`] (Gielis: n ≈ 4.394), to ~1e-13: the root of
/// d ln(area)/dn − d ln(π_n)/dn, with d ln(area)/dn = (2/n²)(ψ(1 + 2/n) − ψ(1 + 1/n)).
pub fn most_compact_supercircle() -> Result<f64, Error> {
    let slope = |n: f64| -> f64 {
        let d_area = 2.0 / (n * n) * (digamma(1.0 + 2.0 / n) - digamma(1.0 + 1.0 / n));
        match (pi_n(n), pi_n_derivative(n)) {
            (Ok(p), Ok(dp)) => d_area - dp / p,
            _ => f64::NAN,
        }
    };
    brent_root(slope, 3.0, 6.0, 1e-14)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn pi_n_anchor_values() {
        // Gielis (seed 002): π_1 = 2√2, π_2 = π; astroid n = 2/3 has perimeter 6.
        assert!((pi_n(1.0).unwrap() - 2.0 * 2f64.sqrt()).abs() < 1e-14);
        assert!((pi_n(2.0).unwrap() - PI).abs() < 1e-14);
        assert!((pi_n(2.0 / 3.0).unwrap() - 3.0).abs() < 1e-14);
        // Large n, the trap of the (cos t)^(2/n) parametrisation. Reference: mpmath 1.3, 30
        // digits, tanh-sinh in Y on 40 pieces.
        assert!((pi_n(100.0).unwrap() / 3.977_968_827_915_262_6 - 1.0).abs() < 1e-14);
        assert!((pi_n(1000.0).unwrap() / 3.997_787_797_188_946 - 1.0).abs() < 1e-14);
        assert!((pi_n(4.394).unwrap() / 3.547_862_806_437_449_6 - 1.0).abs() < 1e-14);
    }

    #[test]
    fn derivative_matches_differences() {
        for n in [1.5, 2.0, 4.4, 10.0] {
            let h = 1e-4;
            let fd = (-pi_n(n + 2.0 * h).unwrap() + 8.0 * pi_n(n + h).unwrap() - 8.0 * pi_n(n - h).unwrap() + pi_n(n - 2.0 * h).unwrap())
                / (12.0 * h);
            let an = pi_n_derivative(n).unwrap();
            assert!((fd - an).abs() < 1e-9, "n = {n}: {fd} vs {an}");
        }
    }

    #[test]
    fn special_exponents() {
        let n = pi_n_equals_pi().unwrap();
        assert!((n - 0.561494).abs() < 1e-6, "{n}");
        assert!((pi_n(n).unwrap() - PI).abs() < 1e-14);
        let peak = most_compact_supercircle().unwrap();
        assert!((peak - 4.394).abs() < 1e-3, "{peak}");
        let c = compactness(peak).unwrap();
        for dn in [-1e-3, 1e-3] {
            assert!(compactness(peak + dn).unwrap() < c);
        }
        assert!((compactness(2.0).unwrap() - 0.5).abs() < 1e-15);
    }
}
