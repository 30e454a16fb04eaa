//! Numerical building blocks: signed powers, Gamma-family functions, quadrature, root finding.
//!
//! These are written here rather than taken from a crate because each needs a property the
//! available crates lack; the reason is given in each module.

pub mod dual;
pub(crate) mod elementary;
pub mod elliptic;
pub mod principal;
pub mod quadrature;
pub mod roots;
pub mod special;

/// Signed power `sign(c)·|c|^e`, the building block of Barr's superquadrics.
///
/// `spow(0, e) = 0` for every `e > 0`.
#[inline]
pub fn spow(c: f64, e: f64) -> f64 {
    c.abs().powf(e).copysign(c)
}

/// Continued-fraction approximation of `x` by `p/q` with `q ≤ max_den`, returned only when
/// `|x − p/q| ≤ tol·max(1, |x|)`.
///
/// Used to recognise decimal input such as `2.5` as the rational `5/2`.
pub fn rational_approximation(x: f64, max_den: u64, tol: f64) -> Option<(i64, u64)> {
    if !x.is_finite() {
        return None;
    }
    let (mut h0, mut h1) = (0i128, 1i128);
    let (mut k0, mut k1) = (1i128, 0i128);
    let mut r = x;
    for _ in 0..64 {
        let a = r.floor();
        if a.abs() > 1e15 {
            return None;
        }
        let ai = a as i128;
        let h2 = ai * h1 + h0;
        let k2 = ai * k1 + k0;
        if k2 > max_den as i128 {
            return None;
        }
        (h0, h1, k0, k1) = (h1, h2, k1, k2);
        if (x - h1 as f64 / k1 as f64).abs() <= tol * x.abs().max(1.0) {
            return Some((h1 as i64, k1 as u64));
        }
        let frac = r - a;
        if frac == 0.0 {
            return None;
        }
        r = 1.0 / frac;
    }
    None
}

/// Greatest common divisor.
pub fn gcd(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// Least common multiple (`lcm(0, x) = x`).
pub fn lcm(a: u64, b: u64) -> u64 {
    if a == 0 || b == 0 {
        a.max(b)
    } else {
        a / gcd(a, b) * b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_power() {
        assert_eq!(spow(-8.0, 1.0 / 3.0), -2.0);
        assert_eq!(spow(0.0, 0.3), 0.0);
        assert_eq!(spow(4.0, 0.5), 2.0);
    }

    #[test]
    fn rationals() {
        assert_eq!(rational_approximation(2.5, 1000, 1e-12), Some((5, 2)));
        assert_eq!(rational_approximation(7.0 / 6.0, 1000, 1e-12), Some((7, 6)));
        assert_eq!(rational_approximation(0.1, 1000, 1e-12), Some((1, 10)));
        assert_eq!(rational_approximation(std::f64::consts::PI, 1000, 1e-12), None);
        assert_eq!(lcm(4, 6), 12);
        assert_eq!(gcd(7, 2), 1);
    }
}
