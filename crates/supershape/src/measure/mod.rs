//! Measures of shapes, as functions over them (like parry's `mass_properties`): closed forms
//! where they exist, adaptive quadrature otherwise.
//!
//! Every quadrature-based measure takes `rel_tol`, the requested error relative to the
//! integral of the absolute integrand (for the positive integrands of areas, lengths and
//! volumes, simply the relative error of the result); [`DEFAULT_TOLERANCE`] is 1e-10. They
//! return an error rather than a wrong number when the tolerance cannot be met.

mod cpoints;
mod deformed;
mod polygon;
mod report;
mod superellipse;
mod superellipsoid;
mod superformula;
mod supershape3d;
mod supertoroid;

pub use deformed::MassMoments;
pub use polygon::{polygon_contains, polygon_measures, signed_area, PolygonMeasures};
pub use report::{cpoints_report, report, solid_report, superellipse_report, superformula_report, MeasureReport, MeasureValue};
pub use superellipse::{compactness, most_compact_supercircle, pi_n, pi_n_derivative, pi_n_equals_pi};
pub use superformula::SuperformulaMoments;

/// Default relative tolerance of quadrature-based measures.
pub const DEFAULT_TOLERANCE: f64 = 1e-10;

/// Γ(α)Γ(β)/Γ(α + β + 1), the Dirichlet integral ∫∫_{u+v≤1} u^(α−1) v^(β−1) du dv, computed
/// in logarithms when the arguments would overflow Γ.
pub(crate) fn dirichlet(alpha: f64, beta: f64) -> f64 {
    use crate::math::special::{gamma, ln_gamma};
    if alpha + beta + 1.0 < 150.0 {
        gamma(alpha) * gamma(beta) / gamma(alpha + beta + 1.0)
    } else {
        (ln_gamma(alpha) + ln_gamma(beta) - ln_gamma(alpha + beta + 1.0)).exp()
    }
}
