//! Gamma, log-Gamma, Beta and digamma.
//!
//! Gamma and log-Gamma come from `libm` (musl's implementations, a few ulp). Digamma is not in
//! `libm`; the crates that have it (statrs, puruspe) pull in far more than one function, so it is
//! written here from DLMF 5.5.2 (recurrence) and 5.11.2 (asymptotic series).

/// Γ(x) for real `x` (`libm::tgamma`).
#[inline]
pub fn gamma(x: f64) -> f64 {
    libm::tgamma(x)
}

/// ln Γ(x) for `x > 0` (`libm::lgamma`).
#[inline]
pub fn ln_gamma(x: f64) -> f64 {
    libm::lgamma(x)
}

/// Euler's Beta function B(a, b) = Γ(a)Γ(b)/Γ(a+b) for `a, b > 0`.
///
/// Direct Gamma ratios while they stay well inside f64 range, log-Gamma beyond (arguments ≥ 100).
pub fn beta(a: f64, b: f64) -> f64 {
    if a + b < 100.0 {
        gamma(a) * gamma(b) / gamma(a + b)
    } else {
        (ln_gamma(a) + ln_gamma(b) - ln_gamma(a + b)).exp()
    }
}

/// Digamma ψ(x) = Γ′(x)/Γ(x) for `x > 0`, to about 1e-15 relative.
///
/// Shifts `x` up to ≥ 12 with ψ(x) = ψ(x+1) − 1/x (DLMF 5.5.2), then sums the asymptotic
/// series ψ(x) ~ ln x − 1/(2x) − Σ B₂ₖ/(2k x²ᵏ) (DLMF 5.11.2) to k = 7; the first omitted term
/// is below 3617/(8160·12¹⁶) ≈ 1.5e-18.
pub fn digamma(mut x: f64) -> f64 {
    let mut shift = 0.0;
    while x < 12.0 {
        shift -= 1.0 / x;
        x += 1.0;
    }
    let inv2 = 1.0 / (x * x);
    // B2k/(2k) for k = 1..7
    const C: [f64; 7] = [1.0 / 12.0, -1.0 / 120.0, 1.0 / 252.0, -1.0 / 240.0, 1.0 / 132.0, -691.0 / 32760.0, 1.0 / 12.0];
    let mut series = 0.0;
    for c in C.iter().rev() {
        series = (series + c) * inv2;
    }
    shift + x.ln() - 0.5 / x - series
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        // DLMF 5.4.12: ψ(1) = −γ; 5.4.13: ψ(1/2) = −γ − 2 ln 2
        let euler_gamma = 0.577_215_664_901_532_9;
        assert!((digamma(1.0) + euler_gamma).abs() < 1e-15);
        assert!((digamma(0.5) + euler_gamma + 2.0 * 2f64.ln()).abs() < 1e-14);
        assert!((digamma(100.0) - 4.600_161_852_738_087).abs() < 1e-14);
        assert!((beta(0.5, 0.5) - std::f64::consts::PI).abs() < 1e-14);
        assert!((beta(200.0, 300.0).ln() - (ln_gamma(200.0) + ln_gamma(300.0) - ln_gamma(500.0))).abs() < 1e-9);
        assert!((gamma(0.5) - std::f64::consts::PI.sqrt()).abs() < 1e-15);
    }
}
