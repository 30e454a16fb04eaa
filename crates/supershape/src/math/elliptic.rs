//! Jacobi elliptic functions sn, cn, dn and the complete elliptic integral K, of modulus k.
//!
//! Written here because the Rust crates that have them bind C libraries (GSL, Boost) that CI and
//! users would have to install; the arithmetic–geometric mean gives both in a dozen lines and to
//! a few ulp (A&S 16.4.14 / DLMF 22.20.1 for the functions, DLMF 19.8.1 for K), checked against
//! mpmath in the tests.

use std::f64::consts::FRAC_PI_2;

/// The sequences (aₙ, cₙ) of the AGM of 1 and k′ = √(1 − k²), to convergence: cₙ = (aₙ₋₁ − bₙ₋₁)/2.
struct Agm {
    a: [f64; Agm::MAX],
    c: [f64; Agm::MAX],
    steps: usize,
}

impl Agm {
    // The AGM converges quadratically: k = 1 − 1e-16 needs 7 steps.
    const MAX: usize = 12;

    fn new(k: f64) -> Agm {
        let mut agm = Agm { a: [0.0; Agm::MAX], c: [0.0; Agm::MAX], steps: 0 };
        let (mut a, mut b) = (1.0, complementary_modulus(k));
        agm.a[0] = a;
        agm.c[0] = k;
        while agm.steps + 1 < Agm::MAX && (a - b).abs() > 1e-16 * a {
            let next = (a + b) / 2.0;
            agm.steps += 1;
            agm.c[agm.steps] = (a - b) / 2.0;
            b = (a * b).sqrt();
            a = next;
            agm.a[agm.steps] = a;
        }
        agm
    }

    /// The mean itself.
    fn mean(&self) -> f64 {
        self.a[self.steps]
    }
}

/// k′ = √(1 − k²), without the cancellation of 1 − k² near k = 1.
#[inline]
pub fn complementary_modulus(k: f64) -> f64 {
    ((1.0 - k) * (1.0 + k)).sqrt()
}

/// K(k) = ∫₀^{π/2} dθ / √(1 − k² sin² θ) = π / (2·AGM(1, k′)), for 0 ≤ k < 1.
pub fn elliptic_k(k: f64) -> f64 {
    FRAC_PI_2 / Agm::new(k).mean()
}

/// (sn, cn, dn)(u, k) for 0 ≤ k < 1, by descending Landen transformations: φ_N = 2^N a_N u, then
/// φₙ₋₁ = (φₙ + asin(cₙ/aₙ · sin φₙ))/2; sn = sin φ₀, cn = cos φ₀, and dn = √(cn² + k′² sn²), a
/// sum of squares (A&S's cos φ₀ / cos(φ₁ − φ₀) divides two small numbers where cn vanishes).
///
/// Accurate to a few ulp of 1 for |u| up to a few K; reduce larger arguments by the periods
/// (4K for sn and cn) first.
pub fn jacobi_sn_cn_dn(u: f64, k: f64) -> (f64, f64, f64) {
    let agm = Agm::new(k);
    landen(&agm, (1u64 << agm.steps) as f64 * agm.mean() * u, k)
}

/// (sn, cn, dn)(u, k) at u = 2K(k)·x/π, the argument that gives sn and cn the period 2π in x
/// and their zeros at those of sin and cos, and du/dx = 2K/π. One AGM serves both: with
/// K = π/(2a_N), φ_N = 2^N a_N u is 2^N x.
pub fn jacobi_of_angle(x: f64, k: f64) -> (f64, f64, f64, f64) {
    let agm = Agm::new(k);
    let (sn, cn, dn) = landen(&agm, (1u64 << agm.steps) as f64 * x, k);
    (sn, cn, dn, 1.0 / agm.mean())
}

fn landen(agm: &Agm, mut phi: f64, k: f64) -> (f64, f64, f64) {
    for i in (1..=agm.steps).rev() {
        phi = (phi + (agm.c[i] / agm.a[i] * phi.sin()).asin()) / 2.0;
    }
    let (s, c) = phi.sin_cos();
    (s, c, c.hypot(complementary_modulus(k) * s))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (u, k, sn, cn, dn) from mpmath 1.3.0 (`ellipfun` with m = k², 30 significant digits),
    /// written with the 17 digits mpmath printed.
    #[allow(clippy::excessive_precision)]
    const REFERENCE: [(f64, f64, f64, f64, f64); 8] = [
        (0.5, 0.5, 0.47508293602853651, 0.87994102296375834, 0.97137739883817884),
        (1.2, 0.3, 0.92483401715399229, 0.38037092517016741, 0.9607400187690387),
        (2.0, 0.9, 0.99237270397241774, 0.12327374582802353, 0.44978783586540266),
        (-0.7, 0.99, -0.60516398244220962, 0.79610084433737728, 0.80066497420770617),
        (3.7, 0.999, 0.99922252798311734, 0.039425113456124388, 0.059583827052529922),
        (0.01, 0.8, 0.0099997266753077166, 0.99995000148328373, 0.99996800123729372),
        (5.0, 0.1, -0.96258380889638413, 0.27098415239738549, 0.99535638045300403),
        (1.0, 0.0, 0.84147098480789651, 0.54030230586813972, 1.0),
    ];

    #[test]
    fn functions_match_mpmath() {
        for (u, k, sn, cn, dn) in REFERENCE {
            let (s, c, d) = jacobi_sn_cn_dn(u, k);
            for (got, want, name) in [(s, sn, "sn"), (c, cn, "cn"), (d, dn, "dn")] {
                assert!((got - want).abs() < 1e-14, "{name}({u}, {k}) = {got}, mpmath {want}");
            }
        }
    }

    #[test]
    fn quarter_period_matches_mpmath() {
        // mpmath.ellipk(k**2).
        for (k, kk) in [(0.0, FRAC_PI_2), (0.5, 1.685750354812596), (0.9, 2.2805491384227703), (0.999, 4.495596395842144)] {
            assert!((elliptic_k(k) - kk).abs() < 1e-14 * kk, "K({k}) = {}, mpmath {kk}", elliptic_k(k));
        }
    }

    #[test]
    fn the_angle_form_is_the_scaled_argument() {
        for (x, k) in [(0.3, 0.5), (-1.4, 0.9), (2.9, 0.999)] {
            let rate = 2.0 * elliptic_k(k) / std::f64::consts::PI;
            let (s, c, d, r) = jacobi_of_angle(x, k);
            let (s2, c2, d2) = jacobi_sn_cn_dn(rate * x, k);
            assert!((r - rate).abs() < 1e-15 * rate);
            assert!((s - s2).abs() < 1e-14 && (c - c2).abs() < 1e-14 && (d - d2).abs() < 1e-14);
        }
    }

    #[test]
    fn identities_hold() {
        for k in [0.2, 0.6, 0.95] {
            let quarter = elliptic_k(k);
            let kc = complementary_modulus(k);
            for i in 0..30 {
                let u = -4.0 + 0.27 * i as f64;
                let (s, c, d) = jacobi_sn_cn_dn(u, k);
                assert!((s * s + c * c - 1.0).abs() < 1e-14);
                assert!((d * d + k * k * s * s - 1.0).abs() < 1e-14, "k {k} u {u}: {}", d * d + k * k * s * s - 1.0);
                // cn(u + K) = −k′ sn u / dn u.
                let (_, shifted, _) = jacobi_sn_cn_dn(u + quarter, k);
                assert!((shifted + kc * s / d).abs() < 1e-13, "k {k}, u {u}");
            }
        }
    }
}
