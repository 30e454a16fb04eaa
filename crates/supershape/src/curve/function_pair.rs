//! Generalised Gielis transformations (Gielis seed §3.1): the pair of functions (c, s) that
//! takes the place of (cos, sin) in Eq. (4),
//! r(φ) = (|c(ψ1)/a|^n2 + |s(ψ2)/b|^n3)^(−1/n1), ψ1 = m1·φ/4 + α, ψ2 = m2·φ/4 + β.
//!
//! The periodic pairs keep the meaning of m: |c| and |s| repeat after ψ = π, so the closing
//! period is the superformula's (ARCHITECTURE.md §3). Where the pair also satisfies
//! |c(ψ + π/2)| = |s(ψ)| (cos/sin, cot/tan, the supercircle pair; not Jacobi's for k > 0), the
//! shorter period of the symmetric case (a = b, n2 = n3, m1 = m2, α = β) holds too. A polynomial
//! pair repeats nowhere: its curve never closes and needs `turns`.

use crate::math::elliptic::{complementary_modulus, jacobi_of_angle};
use crate::{check_range, Error};
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// A polynomial c₀ + c₁ψ + … + c₅ψ⁵ of degree at most [`Polynomial::MAX_LEN`] − 1, kept without
/// trailing zero coefficients (so equal polynomials compare equal).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<f64>", into = "Vec<f64>")]
pub struct Polynomial {
    coefficients: [f64; Polynomial::MAX_LEN],
    len: usize,
}

impl Polynomial {
    /// Most coefficients (degree 5).
    pub const MAX_LEN: usize = 6;

    /// From coefficients, lowest degree first: finite, at most six, not all zero.
    pub fn new(coefficients: &[f64]) -> Result<Polynomial, Error> {
        let text = || format!("{coefficients:?}");
        if coefficients.len() > Self::MAX_LEN {
            return Err(Error::invalid("polynomial", text(), "has more than six coefficients (degree ≤ 5)"));
        }
        if let Some(c) = coefficients.iter().find(|c| !c.is_finite() || c.abs() > 1e12) {
            return Err(Error::invalid("polynomial", c, "coefficients must be finite numbers in [-1e12, 1e12]"));
        }
        let len = coefficients.iter().rposition(|c| *c != 0.0).map_or(0, |i| i + 1);
        if len == 0 {
            return Err(Error::invalid("polynomial", text(), "is zero everywhere"));
        }
        let mut all = [0.0; Self::MAX_LEN];
        all[..len].copy_from_slice(&coefficients[..len]);
        Ok(Polynomial { coefficients: all, len })
    }

    /// The coefficients, lowest degree first, without trailing zeros.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients[..self.len]
    }

    /// (P(x), P′(x)) by Horner's rule.
    #[inline]
    pub fn eval(&self, x: f64) -> (f64, f64) {
        let (mut p, mut dp) = (0.0, 0.0);
        for &c in self.coefficients().iter().rev() {
            dp = dp * x + p;
            p = p * x + c;
        }
        (p, dp)
    }

    /// The real roots in [lo, hi], sorted: eigenvalues of the companion matrix with a small
    /// imaginary part, polished by Newton steps and kept where |P| vanishes to rounding.
    pub fn real_roots(&self, lo: f64, hi: f64) -> Vec<f64> {
        let c = self.coefficients();
        let degree = c.len() - 1;
        if degree == 0 {
            return Vec::new();
        }
        let lead = c[degree];
        let companion = nalgebra::DMatrix::from_fn(degree, degree, |i, j| match (i, j) {
            (i, j) if i == degree - 1 => -c[j] / lead,
            (i, j) if j == i + 1 => 1.0,
            _ => 0.0,
        });
        let size = c.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let mut roots: Vec<f64> = companion
            .complex_eigenvalues()
            .iter()
            .filter(|z| z.im.abs() <= 1e-6 * (1.0 + z.re.abs()))
            .map(|z| {
                let mut x = z.re;
                for _ in 0..4 {
                    let (p, dp) = self.eval(x);
                    if dp == 0.0 {
                        break;
                    }
                    x -= p / dp;
                }
                x
            })
            .filter(|&x| {
                let scale: f64 = c.iter().enumerate().map(|(i, ci)| (ci * x.powi(i as i32)).abs()).sum();
                self.eval(x).0.abs() <= 1e-9 * scale.max(size * 1e-300) && x >= lo && x <= hi
            })
            .collect();
        roots.sort_by(f64::total_cmp);
        roots.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * (1.0 + b.abs()));
        roots
    }
}

impl TryFrom<Vec<f64>> for Polynomial {
    type Error = Error;
    fn try_from(v: Vec<f64>) -> Result<Self, Error> {
        Polynomial::new(&v)
    }
}

impl From<Polynomial> for Vec<f64> {
    fn from(p: Polynomial) -> Vec<f64> {
        p.coefficients().to_vec()
    }
}

/// The functions (c, s) of Eq. (4).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum FunctionPair {
    /// (cos, sin): Gielis' superformula.
    #[default]
    CosSin,
    /// (cot, tan), as in the seed's Fig. 3: both have poles, where r goes to 0 for n1 > 0 (the
    /// curve passes through the origin); n1 < 0 would make r infinite there and is refused.
    CotTan,
    /// Jacobi's (cn, sn) of modulus k ∈ [0, 1), on the argument u = 2Kψ/π so that the period
    /// stays 2π in ψ (4K in u) and the zeros stay where cos and sin have theirs; k = 0 is (cos, sin).
    Jacobi {
        /// The modulus k (not the parameter m = k²).
        modulus: f64,
    },
    /// The cosine and sine of the supercircle |x|^n + |y|^n = 1 (the seed's Fig. 2): the
    /// coordinates of its point at polar angle ψ, c = cos ψ·ρ(ψ), s = sin ψ·ρ(ψ),
    /// ρ = (|cos ψ|^n + |sin ψ|^n)^(−1/n); n = 2 is (cos, sin).
    Supercircle {
        /// The supercircle's exponent n (> 0).
        n: f64,
    },
    /// Two polynomials in ψ, (P(ψ1), Q(ψ2)): not periodic, so the curve never closes.
    Polynomial {
        /// P, in place of cos.
        first: Polynomial,
        /// Q, in place of sin.
        second: Polynomial,
    },
}

/// c and s at one argument ψ with their derivatives d/dψ, and the logarithmic derivatives
/// c′/c and s′/s (what r′ is made of; computed so they stay finite next to a pole, where c′ itself
/// overflows).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairTerms {
    /// c(ψ).
    pub c: f64,
    /// c′(ψ).
    pub dc: f64,
    /// s(ψ).
    pub s: f64,
    /// s′(ψ).
    pub ds: f64,
    /// c′/c.
    pub log_dc: f64,
    /// s′/s.
    pub log_ds: f64,
}

impl PairTerms {
    fn new(c: f64, dc: f64, s: f64, ds: f64) -> PairTerms {
        PairTerms { c, dc, s, ds, log_dc: dc / c, log_ds: ds / s }
    }
}

/// A point where a term of the pair is not smooth, as ψ ≡ `quadrant`·π/2 (mod π): where it
/// vanishes (r has a kink, or a cusp for exponents below 1), has a pole (cot, tan), or has an
/// infinite slope (the supercircle pair with n < 1, where the other term vanishes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PairBreak {
    /// 0 or 1: the break is at ψ ≡ 0 or π/2 (mod π).
    pub quadrant: u8,
    /// The term vanishes here (rather than having a pole or a kink of its own).
    pub zero: bool,
}

const ZERO_AT_0: PairBreak = PairBreak { quadrant: 0, zero: true };
const ZERO_AT_HALF_PI: PairBreak = PairBreak { quadrant: 1, zero: true };
const SINGULAR_AT_0: PairBreak = PairBreak { quadrant: 0, zero: false };
const SINGULAR_AT_HALF_PI: PairBreak = PairBreak { quadrant: 1, zero: false };

impl FunctionPair {
    /// Every pair's name, as the description's `functions` takes it.
    pub const NAMES: [&'static str; 5] = ["cos_sin", "cot_tan", "jacobi", "supercircle", "polynomial"];

    /// The name of this pair (one of [`FunctionPair::NAMES`]).
    pub fn name(&self) -> &'static str {
        Self::NAMES[self.index()]
    }

    /// The position of this pair in [`FunctionPair::NAMES`] (the code format's tag).
    pub fn index(&self) -> usize {
        match self {
            FunctionPair::CosSin => 0,
            FunctionPair::CotTan => 1,
            FunctionPair::Jacobi { .. } => 2,
            FunctionPair::Supercircle { .. } => 3,
            FunctionPair::Polynomial { .. } => 4,
        }
    }

    /// Checks the pair's own parameters.
    pub fn validate(&self) -> Result<(), Error> {
        match *self {
            FunctionPair::Jacobi { modulus } => {
                check_range("modulus", modulus, 0.0, 0.999_999, false)?;
            }
            FunctionPair::Supercircle { n } => {
                check_range("pair_n", n, 0.01, 1000.0, false)?;
            }
            _ => {}
        }
        Ok(())
    }

    /// Whether |c| and |s| repeat after ψ = π (every pair but the polynomials, unless both
    /// are constants).
    pub fn is_periodic(&self) -> bool {
        match self {
            FunctionPair::Polynomial { first, second } => first.len == 1 && second.len == 1,
            _ => true,
        }
    }

    /// Whether |c(ψ + π/2)| = |s(ψ)| and |s(ψ + π/2)| = |c(ψ)|, which halves the closing
    /// period of a symmetric superformula.
    pub fn swaps_at_quarter(&self) -> bool {
        match *self {
            FunctionPair::CosSin | FunctionPair::CotTan | FunctionPair::Supercircle { .. } => true,
            FunctionPair::Jacobi { modulus } => modulus == 0.0,
            FunctionPair::Polynomial { .. } => false,
        }
    }

    /// Whether c or s is infinite somewhere (cot/tan).
    pub fn has_poles(&self) -> bool {
        matches!(self, FunctionPair::CotTan)
    }

    /// The breaks of c (`first`) or s within one period π of ψ; none for polynomials (their
    /// roots are found by [`Polynomial::real_roots`]).
    pub fn breaks(&self, first: bool) -> &'static [PairBreak] {
        match (self, first) {
            (FunctionPair::Polynomial { .. }, _) => &[],
            (FunctionPair::CotTan | FunctionPair::Supercircle { .. }, true) => &[ZERO_AT_HALF_PI, SINGULAR_AT_0],
            (FunctionPair::CotTan | FunctionPair::Supercircle { .. }, false) => &[ZERO_AT_0, SINGULAR_AT_HALF_PI],
            (_, true) => &[ZERO_AT_HALF_PI],
            (_, false) => &[ZERO_AT_0],
        }
    }

    /// c, s and their derivatives at ψ.
    #[inline]
    pub fn at(&self, psi: f64) -> PairTerms {
        match self {
            FunctionPair::CosSin => {
                let (s, c) = psi.sin_cos();
                PairTerms::new(c, -s, s, c)
            }
            FunctionPair::Polynomial { first, second } => {
                let ((c, dc), (s, ds)) = (first.eval(psi), second.eval(psi));
                PairTerms::new(c, dc, s, ds)
            }
            _ => {
                // ψ = jπ/2 + x with |x| ≤ π/4: the quadrant forms are exact near every break.
                let j = (psi / FRAC_PI_2).round();
                self.at_quadrant(j.rem_euclid(4.0) as u8, psi - j * FRAC_PI_2)
            }
        }
    }

    /// c, s and their derivatives at ψ = q·π/2 + x (q mod 4), computed from x itself: the way
    /// to evaluate next to a break at a known small distance x. Polynomials take ψ = x.
    pub fn at_quadrant(&self, q: u8, x: f64) -> PairTerms {
        let q = q % 4;
        match *self {
            FunctionPair::CosSin => {
                let (s, c) = x.sin_cos();
                let (c, s) = rotate_quarters(q, c, s);
                PairTerms::new(c, -s, s, c)
            }
            FunctionPair::CotTan => {
                let t = x.tan();
                let (c, s) = if q % 2 == 0 { (1.0 / t, t) } else { (-t, -1.0 / t) };
                // cot′ = −(1 + cot²), tan′ = 1 + tan²: c′/c = −(c + 1/c), s′/s = s + 1/s.
                PairTerms { c, dc: -(1.0 + c * c), s, ds: 1.0 + s * s, log_dc: -(c + 1.0 / c), log_ds: s + 1.0 / s }
            }
            FunctionPair::Jacobi { modulus: k } => {
                let (sn, cn, dn, rate) = jacobi_of_angle(x, k);
                let kc = complementary_modulus(k);
                // cn(u + K) = −k′ sn/dn, sn(u + K) = cn/dn, dn(u + K) = k′/dn; +2K negates sn, cn.
                let (c, s, d) = match q {
                    0 => (cn, sn, dn),
                    1 => (-kc * sn / dn, cn / dn, kc / dn),
                    2 => (-cn, -sn, dn),
                    _ => (kc * sn / dn, -cn / dn, kc / dn),
                };
                PairTerms::new(c, -s * d * rate, s, c * d * rate)
            }
            FunctionPair::Supercircle { n } => {
                let (s, c) = x.sin_cos();
                let (cos, sin) = rotate_quarters(q, c, s);
                let (ac, as_) = (cos.abs(), sin.abs());
                let sum = ac.powf(n) + as_.powf(n);
                let rho = sum.powf(-1.0 / n);
                // dΣ/dψ = n(|cos|^(n−1) sgn(cos)(−sin) + |sin|^(n−1) sgn(sin) cos).
                let dsum = n * (ac.powf(n - 1.0) * cos.signum() * -sin + as_.powf(n - 1.0) * sin.signum() * cos);
                let drho = -rho / (n * sum) * dsum;
                PairTerms::new(cos * rho, -sin * rho + cos * drho, sin * rho, cos * rho + sin * drho)
            }
            FunctionPair::Polynomial { .. } => self.at(x),
        }
    }
}

/// (cos, sin) of q·π/2 + x from (cos x, sin x).
#[inline]
fn rotate_quarters(q: u8, c: f64, s: f64) -> (f64, f64) {
    match q {
        0 => (c, s),
        1 => (-s, c),
        2 => (-c, -s),
        _ => (s, -c),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::elliptic::jacobi_sn_cn_dn;
    use std::f64::consts::PI;

    fn pairs() -> Vec<FunctionPair> {
        vec![
            FunctionPair::CosSin,
            FunctionPair::CotTan,
            FunctionPair::Jacobi { modulus: 0.0 },
            FunctionPair::Jacobi { modulus: 0.8 },
            FunctionPair::Supercircle { n: 0.7 },
            FunctionPair::Supercircle { n: 5.0 },
        ]
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let poly = FunctionPair::Polynomial {
            first: Polynomial::new(&[1.0, 0.0, -0.5]).unwrap(),
            second: Polynomial::new(&[0.0, 1.0, 0.0, -1.0 / 6.0]).unwrap(),
        };
        for pair in pairs().into_iter().chain([poly]) {
            for i in 0..50 {
                let psi = -3.0 + 0.1237 * i as f64;
                let t = pair.at(psi);
                let h = 1e-6;
                let (plus, minus) = (pair.at(psi + h), pair.at(psi - h));
                let fd_c = (plus.c - minus.c) / (2.0 * h);
                let fd_s = (plus.s - minus.s) / (2.0 * h);
                let tol = |d: f64| 1e-6 * (1.0 + d.abs() * d.abs());
                assert!((fd_c - t.dc).abs() < tol(t.dc), "{pair:?} at {psi}: c′ {} vs {fd_c}", t.dc);
                assert!((fd_s - t.ds).abs() < tol(t.ds), "{pair:?} at {psi}: s′ {} vs {fd_s}", t.ds);
            }
        }
    }

    #[test]
    fn periods_zeros_and_the_quarter_swap() {
        for pair in pairs() {
            for i in 0..40 {
                let psi = -2.0 + 0.173 * i as f64;
                let (t, half) = (pair.at(psi), pair.at(psi + PI));
                assert!((t.c.abs() - half.c.abs()).abs() < 1e-12 * (1.0 + t.c.abs()), "{pair:?}: |c| repeats after π");
                assert!((t.s.abs() - half.s.abs()).abs() < 1e-12 * (1.0 + t.s.abs()), "{pair:?}: |s| repeats after π");
                let quarter = pair.at(psi + FRAC_PI_2);
                let swapped = (quarter.c.abs() - t.s.abs()).abs() < 1e-12 * (1.0 + t.s.abs());
                assert_eq!(swapped, pair.swaps_at_quarter(), "{pair:?} at {psi}");
            }
            // c vanishes at π/2, s at 0 (cot/tan: their zeros; the poles are the other term's zeros).
            assert!(pair.at_quadrant(1, 0.0).c.abs() < 1e-15, "{pair:?}");
            assert!(pair.at_quadrant(0, 0.0).s.abs() < 1e-15, "{pair:?}");
        }
        // k = 0 is cos and sin; the supercircle with n = 2 too.
        for pair in [FunctionPair::Jacobi { modulus: 0.0 }, FunctionPair::Supercircle { n: 2.0 }] {
            for psi in [0.3, 1.9, -2.5] {
                let t = pair.at(psi);
                assert!((t.c - psi.cos()).abs() < 1e-15 && (t.s - psi.sin()).abs() < 1e-15, "{pair:?}");
            }
        }
        // The supercircle pair lies on its supercircle.
        let t = FunctionPair::Supercircle { n: 5.0 }.at(0.4);
        assert!((t.c.abs().powf(5.0) + t.s.abs().powf(5.0) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn jacobi_pair_is_cn_and_sn() {
        // mpmath: ellipfun('cn', 2K/π·1.1, m = 0.64) with K = ellipk(0.64).
        let k = 0.8;
        let t = FunctionPair::Jacobi { modulus: k }.at(1.1);
        let u = 2.0 * crate::math::elliptic::elliptic_k(k) / PI * 1.1;
        let (sn, cn, _) = jacobi_sn_cn_dn(u, k);
        assert!((t.c - cn).abs() < 1e-14 && (t.s - sn).abs() < 1e-14);
    }

    #[test]
    fn polynomial_roots_and_validation() {
        let p = Polynomial::new(&[-2.0, 0.0, 1.0, 0.0]).unwrap(); // ψ² − 2
        assert_eq!(p.coefficients(), &[-2.0, 0.0, 1.0]);
        let roots = p.real_roots(-10.0, 10.0);
        assert_eq!(roots.len(), 2);
        assert!((roots[1] - 2f64.sqrt()).abs() < 1e-15 && (roots[0] + 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(p.real_roots(0.0, 1.0), Vec::<f64>::new());
        let cubic = Polynomial::new(&[0.0, 1.0, 0.0, -1.0 / 6.0]).unwrap();
        let r = cubic.real_roots(-5.0, 5.0);
        assert_eq!(r.len(), 3, "{r:?}");
        assert!(r[1].abs() < 1e-15 && (r[2] - 6f64.sqrt()).abs() < 1e-14);
        assert!(Polynomial::new(&[0.0, 0.0]).is_err());
        assert!(Polynomial::new(&[1.0; 7]).is_err());
        assert!(Polynomial::new(&[f64::NAN]).is_err());
        assert!(FunctionPair::Jacobi { modulus: 1.0 }.validate().is_err());
        assert!(FunctionPair::Supercircle { n: 0.0 }.validate().is_err());
    }
}
