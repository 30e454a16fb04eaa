//! Adaptive tanh-sinh (double-exponential) quadrature with endpoint offsets.
//!
//! Written here because the `quadrature` crate caps its double-exponential rule at ~350
//! evaluations with an absolute tolerance only and never subdivides, and because integrands with
//! power singularities at the ends (cusps of the superformula, edges of a superellipsoid with
//! small ε) must be evaluated from the *distance* to the endpoint: `b − x` computed as a
//! difference of nearby doubles has no correct digits within 1e-16 of `b`, which costs ~1e-8 of
//! a `(b−x)^(−1/2)` integral. Each node here is handed to the integrand as `(x, x − a, b − x)`
//! with the offset to the nearer end computed exactly from the rule.
//!
//! The rule (Takahasi & Mori 1974): x = c + h·tanh(π/2·sinh t), weight
//! (π/2)·cosh t / cosh²(π/2·sinh t). Each level halves the step in t, reusing earlier nodes.
//! Convergence: two successive levels differ by at most `rel_tol` times the current estimate of
//! ∫|f| (for a positive integrand that is a relative tolerance on the result). The error of
//! tanh-sinh roughly squares with each level, so the returned `error` estimate (the last
//! difference) is conservative.

use crate::Error;
use std::sync::OnceLock;

/// The result of a quadrature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Integral {
    /// The estimate of ∫ f.
    pub value: f64,
    /// An estimate of ∫ |f| (the scale the tolerance refers to).
    pub l1: f64,
    /// A conservative estimate of the absolute error.
    pub error: f64,
    /// Number of integrand evaluations.
    pub evaluations: usize,
}

impl Integral {
    const ZERO: Integral = Integral { value: 0.0, l1: 0.0, error: 0.0, evaluations: 0 };

    fn add(self, other: Integral) -> Integral {
        Integral {
            value: self.value + other.value,
            l1: self.l1 + other.l1,
            error: self.error + other.error,
            evaluations: self.evaluations + other.evaluations,
        }
    }
}

const MAX_LEVEL: usize = 10;
const T_MAX: f64 = 6.2;
const MAX_BISECTIONS: u32 = 14;
/// A term w·f below this share of the level-0 estimate of ∫|f| (times 1/h) is negligible: the
/// terms past it, falling doubly exponentially, add less than one rounding of the sum.
const NEGLIGIBLE: f64 = f64::EPSILON * f64::EPSILON;

/// One node of the rule on [−1, 1]: its distance to the nearer end, and its weight.
#[derive(Clone, Copy)]
struct Node {
    t: f64,
    /// 1 − tanh(π/2·sinh t) = 2 / (exp(π sinh t) + 1), exact for large t.
    offset: f64,
    weight: f64,
}

/// Nodes for t > 0 at each level: level 0 holds t = 1, 2, …; level ℓ ≥ 1 the odd multiples of
/// 2^−ℓ. The t = 0 node (offset 1, weight π/2) is handled apart.
fn nodes() -> &'static [Vec<Node>] {
    static NODES: OnceLock<Vec<Vec<Node>>> = OnceLock::new();
    NODES.get_or_init(|| {
        let half_pi = std::f64::consts::FRAC_PI_2;
        (0..=MAX_LEVEL)
            .map(|level| {
                let h = 0.5f64.powi(level as i32);
                let (start, step) = if level == 0 { (1.0, 1.0) } else { (h, 2.0 * h) };
                let mut out = Vec::new();
                let mut t: f64 = start;
                while t <= T_MAX {
                    let u = half_pi * t.sinh();
                    let offset = 2.0 / ((2.0 * u).exp() + 1.0);
                    let cosh_u = u.cosh();
                    let weight = half_pi * t.cosh() / (cosh_u * cosh_u);
                    if weight > 0.0 && offset > 0.0 {
                        out.push(Node { t, offset, weight });
                    }
                    t += step;
                }
                out
            })
            .collect()
    })
}

/// ∫ₐᵇ f to relative tolerance `rel_tol` (relative to ∫|f|), subdividing where the rule alone
/// does not converge.
///
/// `f` is called as `f(x, x − a, b − x)`; the offset to the nearer endpoint is exact, the other
/// is a plain difference. Returns [`Error::Quadrature`] if `f` returns a non-finite value or
/// the tolerance is not reached after 14 levels of bisection.
pub fn integrate<F>(mut f: F, a: f64, b: f64, rel_tol: f64) -> Result<Integral, Error>
where
    F: FnMut(f64, f64, f64) -> f64,
{
    if !(a.is_finite() && b.is_finite()) {
        return Err(Error::Quadrature(format!("interval [{a}, {b}] is not finite")));
    }
    if a == b {
        return Ok(Integral::ZERO);
    }
    let rel_tol = rel_tol.max(4.0 * f64::EPSILON);
    if b < a {
        let mut reversed = |x: f64, da: f64, db: f64| f(x, db, da);
        let r = adaptive(&mut reversed, b, a, b, a, rel_tol, 0, None)?;
        return Ok(Integral { value: -r.value, ..r });
    }
    adaptive(&mut f, a, b, a, b, rel_tol, 0, None)
}

/// Bisects until each piece converges relative to its own ∫|f| or meets its share of the
/// absolute error budget `rel_tol·∫|f|` (split evenly at each bisection), so that a kink inside
/// the interval costs a few bisections rather than an endless search.
#[allow(clippy::too_many_arguments)]
fn adaptive<F>(f: &mut F, a: f64, b: f64, lo: f64, hi: f64, rel_tol: f64, depth: u32, budget: Option<f64>) -> Result<Integral, Error>
where
    F: FnMut(f64, f64, f64) -> f64,
{
    let (r, converged) = tanh_sinh(f, a, b, lo, hi, rel_tol)?;
    if converged || budget.is_some_and(|b| r.error <= b) {
        return Ok(r);
    }
    if depth >= MAX_BISECTIONS {
        return Err(Error::Quadrature(format!("no convergence to {rel_tol:e} on [{lo}, {hi}] after {MAX_BISECTIONS} bisections")));
    }
    let half_budget = 0.5 * budget.unwrap_or(rel_tol * r.l1);
    let mid = 0.5 * (lo + hi);
    let left = adaptive(f, a, b, lo, mid, rel_tol, depth + 1, Some(half_budget))?;
    let right = adaptive(f, a, b, mid, hi, rel_tol, depth + 1, Some(half_budget))?;
    Ok(left.add(right))
}

/// One tanh-sinh pass over [lo, hi] ⊂ [a, b]: the last estimate and whether the levels met
/// the relative tolerance.
fn tanh_sinh<F>(f: &mut F, a: f64, b: f64, lo: f64, hi: f64, rel_tol: f64) -> Result<(Integral, bool), Error>
where
    F: FnMut(f64, f64, f64) -> f64,
{
    let half = 0.5 * (hi - lo);
    let width = hi - lo;
    let mut evaluations = 1usize;
    let mut eval = |x: f64, da: f64, db: f64| -> Result<f64, Error> {
        let y = f(x, da, db);
        if y.is_finite() {
            Ok(y)
        } else {
            Err(Error::Quadrature(format!("integrand is {y} at x = {x}")))
        }
    };
    // Offsets to the original ends a, b: exact when lo == a (resp. hi == b).
    let left_node = |d: f64| (lo + d, (lo - a) + d, (b - hi) + (width - d));
    let right_node = |d: f64| (hi - d, (lo - a) + (width - d), (b - hi) + d);

    let (x0, da0, db0) = left_node(half);
    let f0 = eval(x0, da0, db0)?;
    let mut sum = std::f64::consts::FRAC_PI_2 * f0;
    let mut abs_sum = sum.abs();
    let mut previous = f64::NAN;
    let mut h = 1.0;
    // Per side, the t past which level 0 found every term negligible: finer levels stop there
    // (about a third of the nodes, which only a singular end needs, costing ~nothing to skip).
    let mut cut = [f64::INFINITY; 2];
    let mut coarse_terms: Vec<(f64, [f64; 2])> = Vec::new();
    for (level, level_nodes) in nodes().iter().enumerate() {
        if level > 0 {
            h *= 0.5;
        }
        for node in level_nodes {
            if node.t > cut[0] && node.t > cut[1] {
                break;
            }
            let d = half * node.offset;
            if d <= 0.0 || d >= width {
                continue;
            }
            let mut terms = [0.0; 2];
            for (side, (x, da, db)) in [left_node(d), right_node(d)].into_iter().enumerate() {
                if node.t <= cut[side] {
                    let y = eval(x, da, db)?;
                    evaluations += 1;
                    sum += node.weight * y;
                    abs_sum += node.weight * y.abs();
                    terms[side] = node.weight * y.abs();
                }
            }
            if level == 0 {
                coarse_terms.push((node.t, terms));
            }
        }
        if level == 0 {
            for (side, end) in cut.iter_mut().enumerate() {
                for &(t, terms) in coarse_terms.iter().rev() {
                    if terms[side] >= NEGLIGIBLE * abs_sum {
                        break;
                    }
                    *end = t;
                }
            }
        }
        let estimate = half * h * sum;
        let l1 = half * h * abs_sum;
        let diff = (estimate - previous).abs();
        let result = Integral { value: estimate, l1, error: diff, evaluations };
        if level >= 3 && (diff <= rel_tol * l1 || l1 == 0.0) {
            return Ok((result, true));
        }
        if level == MAX_LEVEL {
            return Ok((result, false));
        }
        previous = estimate;
    }
    unreachable!("the level loop returns at MAX_LEVEL")
}

/// Sum of [`integrate`] over consecutive pieces `breaks[i]..breaks[i+1]` (sorted), for an
/// integrand whose kinks or singularities sit at the breaks.
pub fn integrate_pieces<F>(mut f: F, breaks: &[f64], rel_tol: f64) -> Result<Integral, Error>
where
    F: FnMut(usize, f64, f64, f64) -> f64,
{
    let mut total = Integral::ZERO;
    for (i, w) in breaks.windows(2).enumerate() {
        total = total.add(integrate(|x, da, db| f(i, x, da, db), w[0], w[1], rel_tol)?);
    }
    Ok(total)
}

/// ∫ₐᵇ ∫꜀ᵈ f(x)(y) dy dx by nested [`integrate`] (the inner integrals to a tenth of
/// `rel_tol`); an inner integral that fails is the error. `f(x)` is the inner integrand at x,
/// so what depends on x alone is computed once per outer node, not once per inner one.
pub fn integrate_2d<G: Fn(f64) -> f64>(
    f: impl Fn(f64) -> G,
    (a, b): (f64, f64),
    (c, d): (f64, f64),
    rel_tol: f64,
) -> Result<Integral, Error> {
    let failure = std::cell::Cell::new(None);
    let outer = integrate(
        |x, _, _| {
            let inner = f(x);
            match integrate(|y, _, _| inner(y), c, d, rel_tol * 0.1) {
                Ok(r) => r.value,
                Err(e) => {
                    failure.set(Some(e));
                    f64::NAN
                }
            }
        },
        a,
        b,
        rel_tol,
    );
    match failure.take() {
        Some(e) => Err(e),
        None => outer,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(f: impl Fn(f64) -> f64, a: f64, b: f64, exact: f64, tol: f64) {
        let r = integrate(|x, _, _| f(x), a, b, 1e-13).unwrap();
        assert!((r.value - exact).abs() <= tol * exact.abs(), "{} vs {exact}", r.value);
    }

    #[test]
    fn smooth_and_polynomial() {
        check(|x| x * x, 0.0, 3.0, 9.0, 1e-14);
        check(|x| x.sin(), 0.0, std::f64::consts::PI, 2.0, 1e-14);
        check(|x| (-x * x).exp(), -10.0, 10.0, std::f64::consts::PI.sqrt(), 1e-14);
    }

    #[test]
    fn endpoint_singularities_use_offsets() {
        // ∫₀¹ (1−x)^(−1/2) dx = 2 needs the exact right offset.
        let r = integrate(|_, _, db| db.powf(-0.5), 0.0, 1.0, 1e-14).unwrap();
        assert!((r.value - 2.0).abs() < 1e-13, "{}", r.value);
        // ∫₁² ((x−1)(2−x))^(−0.9) dx = B(0.1, 0.1)
        let r = integrate(|_, da, db| (da * db).powf(-0.9), 1.0, 2.0, 1e-12).unwrap();
        let exact = crate::math::special::beta(0.1, 0.1);
        assert!((r.value / exact - 1.0).abs() < 1e-10, "{} vs {exact}", r.value);
        check(|x| x.ln(), 0.0, 1.0, -1.0, 1e-14);
    }

    #[test]
    fn negligible_tails_are_evaluated_only_at_level_0() {
        // A bounded integrand's terms past t ≈ 4.2 (offsets below 1e-40) are below 1e-32 of the
        // sum: only level 0's nodes there (t = 5, 6 on each side) are evaluated, not the finer
        // levels' ~30, and the value keeps every digit.
        let deep = std::cell::Cell::new(0);
        let r = integrate(
            |x, da, db| {
                deep.set(deep.get() + usize::from(da.min(db) < 1e-40));
                x.exp()
            },
            0.0,
            1.0,
            1e-14,
        )
        .unwrap();
        assert!((r.value - (std::f64::consts::E - 1.0)).abs() <= 2.0 * f64::EPSILON, "{}", r.value);
        assert!(deep.get() <= 4, "{} evaluations at offsets below 1e-40", deep.get());
    }

    #[test]
    fn interior_kink_needs_bisection_or_breaks() {
        let r = integrate_pieces(|_, x, _, _| (x - 0.3).abs(), &[0.0, 0.3, 1.0], 1e-14).unwrap();
        assert!((r.value - (0.045 + 0.245)).abs() < 1e-15);
        let r = integrate(|x, _, _| (x - 0.3).abs(), 0.0, 1.0, 1e-10).unwrap();
        assert!((r.value - 0.29).abs() < 1e-9);
    }

    #[test]
    fn non_finite_integrand_is_an_error() {
        assert!(integrate(|x, _, _| if x > 0.5 { f64::NAN } else { 1.0 }, 0.0, 1.0, 1e-10).is_err());
        assert!(integrate(|x, _, _| x, 0.0, f64::INFINITY, 1e-10).is_err());
        let r = integrate(|x, _, _| x, 1.0, 0.0, 1e-12).unwrap();
        assert!((r.value + 0.5).abs() < 1e-15);
    }
}
