//! An outline fitted with C-points (Gielis seed §2: "for every C-point, another set of
//! parameter values in Eq. (4) could be assigned and between these C-points appropriate
//! transition functions can be defined"): the two ends of a leaf or a wing, or the four sides of
//! a seed, each with its own exponents.
//!
//! Model: the library's C-point curve ([`CPointCurve`]) with K C-points evenly spaced from the
//! rotation θ, one symmetry m for all (so the phases are the closed fit's, ψ = m(φ − θ)/4, and
//! the curve closes), each C-point k with its own a, b, n1, n2, n3, and the cosine transition
//! between them (every parameter p(φ) = (1 − w)·pₖ + w·pₖ₊₁, w = (1 − cos πt)/2 across the span):
//! r(φ) = ((|cos ψ|/a(φ))^n2(φ) + (|sin ψ|/b(φ))^n3(φ))^(−1/n1(φ)). The size is in a and b (the
//! library's C-points hold no modulation), and the residual is the closed fit's, ln ρ − ln r.
//!
//! Method: the closed fit first (its m, centre, rotation, and every C-point started from its
//! exponents, a = s^(n1/n2), b = b·s^(n1/n3)), then Levenberg–Marquardt over all C-points with the
//! closed fit's robust weights.

use super::lm::{descend, Normal};
use super::outline::{finite_row, isolated_points, reweighted, summarise, Model, EXPONENT_BOUNDS};
use super::OutlineFit;
use crate::curve::{CPoint, CPointCurve, SuperformulaParams, Symmetry, Transition};
use crate::Error;
use nalgebra::Point2;
use std::f64::consts::{PI, TAU};

/// The transition between C-points: C¹, so the radius is smooth where the C-points' curves are.
const TRANSITION: Transition = Transition::Cosine;

/// First parameter of the C-points in x = [cx, cy, θ, χ, then per C-point ln a, ln b, ln n1,
/// ln n2, ln n3]: θ turns the lobes, χ the C-points from θ.
const FIRST: usize = 4;

/// The number of C-points of a parameter vector of length `n`.
const fn cpoint_count(n: usize) -> usize {
    (n - FIRST) / 5
}

/// The residual ln ρ − ln r of the C-point model at `p` and its gradient in x (see [`FIRST`]).
fn residual<const N: usize>(model: &Model, x: &[f64; N], p: &Point2<f64>) -> Option<(f64, [f64; N])> {
    let k_count = cpoint_count(N);
    let d = p - Point2::new(x[0], x[1]);
    let rho2 = d.norm_squared();
    if rho2 == 0.0 {
        return None;
    }
    let psi = d.y.atan2(d.x) - x[2];
    // Span k from C-point k at θ + χ + 2πk/K to the next, t across it.
    let width = TAU / k_count as f64;
    let along = (psi - x[3]).rem_euclid(TAU) / width;
    let k = (along as usize).min(k_count - 1);
    let next = (k + 1) % k_count;
    let t = along - k as f64;
    let (w, dw) = ((1.0 - (PI * t).cos()) / 2.0, PI / 2.0 * (PI * t).sin() / width);
    let value = |c: usize, i: usize| x[FIRST + 5 * c + i].exp();
    let mixed = |i: usize| (1.0 - w) * value(k, i) + w * value(next, i);
    let (a, b, n1, n2, n3) = (mixed(0), mixed(1), mixed(2), mixed(3), mixed(4));
    let m = model.m;
    let (sin, cos) = (m * psi / 4.0).sin_cos();
    let (c, s) = ((cos.abs() / a).max(1e-300), (sin.abs() / b).max(1e-300));
    let (ln_c, ln_s) = (c.ln(), s.ln());
    let (cn, sn) = ((n2 * ln_c).exp(), (n3 * ln_s).exp());
    let total = cn + sn;
    let n1t = n1 * total;
    let ln_r = -total.ln() / n1;
    // ∂ln r/∂(a, b, n1, n2, n3) at the mixed values.
    let partial = [n2 * cn / (n1t * a), n3 * sn / (n1t * b), total.ln() / (n1 * n1), -cn * ln_c / n1t, -sn * ln_s / n1t];
    // ∂ln r/∂ψ: through the terms, and through the parameters moving across the span.
    let through_terms = -(n2 * cn * (-sin / cos) + n3 * sn * (cos / sin)) / n1t * m / 4.0;
    let through_params: f64 = (0..5).map(|i| partial[i] * (value(next, i) - value(k, i)) * dw).sum();
    let d_psi = if through_terms.is_finite() { through_terms } else { 0.0 } + through_params;
    let mut grad = [0.0; N];
    grad[0] = (-d.x - d_psi * d.y) / rho2;
    grad[1] = (-d.y + d_psi * d.x) / rho2;
    grad[2] = d_psi;
    grad[3] = through_params;
    for i in 0..5 {
        grad[FIRST + 5 * k + i] -= partial[i] * (1.0 - w) * value(k, i);
        grad[FIRST + 5 * next + i] -= partial[i] * w * value(next, i);
    }
    if model.tied {
        // Odd m: b = a and n3 = n2 at every C-point (the curve closes only so).
        for c in 0..k_count {
            let o = FIRST + 5 * c;
            grad[o] += grad[o + 1];
            grad[o + 1] = 0.0;
            grad[o + 3] += grad[o + 4];
            grad[o + 4] = 0.0;
        }
    }
    finite_row(0.5 * rho2.ln() - ln_r, grad)
}

/// Bound of ln a and ln b: the library's C-points hold a, b in (1e-12, 1e12).
const SCALE_BOUND: f64 = 27.0;

/// Weighted Levenberg–Marquardt on the C-point residuals; (parameters, weighted cost).
fn minimise<const N: usize>(model: &Model, start: [f64; N], points: &[Point2<f64>], weights: &[f64], iterations: usize) -> ([f64; N], f64) {
    let normal = |x: &[f64; N]| {
        let mut normal = Normal::<N>::zero();
        for (p, &w) in points.iter().zip(weights).filter(|s| *s.1 > 0.0) {
            match residual(model, x, p) {
                Some((r, g)) => normal.add(w, r, &g),
                None => normal.cost += w * 1e6,
            }
        }
        normal.mirror();
        normal
    };
    let stepped = |x: &[f64; N], step: &[f64; N]| {
        let mut x: [f64; N] = std::array::from_fn(|i| x[i] + step[i]);
        for c in 0..cpoint_count(N) {
            let o = FIRST + 5 * c;
            if model.tied {
                x[o + 1] = x[o];
                x[o + 4] = x[o + 3];
            }
            // a and b within the library's range (1e-12, 1e12).
            x[o] = x[o].clamp(-SCALE_BOUND, SCALE_BOUND);
            x[o + 1] = x[o + 1].clamp(-SCALE_BOUND, SCALE_BOUND);
            for v in &mut x[o + 2..o + 5] {
                *v = v.clamp(EXPONENT_BOUNDS.0, EXPONENT_BOUNDS.1);
            }
        }
        x
    };
    let (x, cost, _) = descend(start, normal, stepped, iterations, 1e-10);
    (x, cost)
}

/// Refits the closed fit `plain` of `points` with `cpoints` C-points (2 to 4).
pub(super) fn fit_cpoints(points: &[Point2<f64>], plain: OutlineFit, cpoints: usize) -> Result<OutlineFit, Error> {
    match cpoints {
        2 => refit::<14>(points, plain),
        3 => refit::<19>(points, plain),
        4 => refit::<24>(points, plain),
        _ => Err(Error::InvalidInput(format!("an outline fit takes 2 to 4 C-points, got {cpoints}"))),
    }
}

fn refit<const N: usize>(points: &[Point2<f64>], plain: OutlineFit) -> Result<OutlineFit, Error> {
    let k_count = cpoint_count(N);
    if points.len() < 3 * N {
        return Err(Error::InvalidInput(format!(
            "{k_count} C-points have {N} parameters: give at least {} outline points, got {}",
            3 * N,
            points.len()
        )));
    }
    let functions = plain.superformula.params().functions;
    if functions != crate::curve::FunctionPair::CosSin {
        return Err(Error::InvalidInput("C-points are fitted with the (cos, sin) pair only".into()));
    }
    let model = Model::new(plain.m, functions);
    let [n1, n2, n3] = plain.n;
    let ln_s = plain.scale.ln();
    let mut start = [0.0; N];
    start[..FIRST].copy_from_slice(&[plain.centre.x, plain.centre.y, plain.rotation, 0.0]);
    for c in 0..k_count {
        start[FIRST + 5 * c..FIRST + 5 + 5 * c].copy_from_slice(&[
            n1 / n2 * ln_s,
            plain.b.ln() + n1 / n3 * ln_s,
            n1.ln(),
            n2.ln(),
            n3.ln(),
        ]);
    }
    if start.iter().any(|v| !v.is_finite() || v.abs() > SCALE_BOUND) {
        return Err(Error::InvalidInput("the closed fit's size cannot be carried by C-points (a = s^(n1/n2) out of range)".into()));
    }
    // Where the C-points sit relative to the lobes is not known: four offsets χ across a
    // span, briefly, the best one on.
    let unit = vec![1.0; points.len()];
    let start = (0..4)
        .map(|j| {
            let mut x = start;
            x[3] = TAU / k_count as f64 * j as f64 / 4.0;
            minimise(&model, x, points, &unit, 20)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("four offsets")
        .0;
    let (x, weights) = reweighted(
        start,
        &isolated_points(points)?,
        |x, weights, iterations| minimise(&model, x, points, weights, if iterations < 15 { iterations } else { 60 }).0,
        |x| points.iter().map(|p| residual(&model, x, p).map_or(f64::INFINITY, |r| r.0.abs())).collect(),
    );
    let centre = Point2::new(x[0], x[1]);
    let rotation = x[2].rem_euclid(TAU);
    let anchor = rotation + x[3].rem_euclid(TAU / k_count as f64);
    // The model's C-point j sits at θ + χ + 2πj/K; with χ reduced into one span by `shift`
    // spans, the library's C-point c is the model's c − shift.
    let shift = (x[3].div_euclid(TAU / k_count as f64) as i64).rem_euclid(k_count as i64) as usize;
    let cpoint_list: Vec<CPoint> = (0..k_count)
        .map(|c| {
            let o = FIRST + 5 * ((c + k_count - shift) % k_count);
            let mut params = SuperformulaParams::new(Symmetry::integer(plain.m as u64), x[o + 2].exp(), x[o + 3].exp(), x[o + 4].exp());
            params.a = x[o].exp();
            params.b = x[o + 1].exp();
            params.alpha = -model.m * rotation / 4.0;
            params.beta = params.alpha;
            CPoint { angle_deg: (anchor + TAU * c as f64 / k_count as f64).to_degrees(), params }
        })
        .collect();
    let curve = CPointCurve::new(cpoint_list, TRANSITION, true)?;
    let radial: Vec<(f64, f64, bool)> = points
        .iter()
        .zip(&weights)
        .map(|(p, &w)| {
            let d = p - centre;
            let r = curve.polar(d.y.atan2(d.x)).v;
            (d.norm(), d.norm() - r, w >= 0.5)
        })
        .collect();
    let figures =
        summarise(&radial, |percent| format!("the C-point fit does not follow the outline (residual {percent:.0} % of its radius)"))?;
    Ok(OutlineFit {
        centre,
        rotation,
        rms_residual: figures.rms_residual,
        relative_residual: figures.relative_residual,
        relative_residual_all: figures.relative_residual_all,
        r_squared: figures.r_squared,
        outliers: points.len() - figures.inliers,
        cpoints: Some(curve),
        ..plain
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::FunctionPair;

    /// Every column of the C-point residual's gradient against central differences, for an
    /// even and an odd (tied) m with two and three C-points, at points all around the centre —
    /// across spans, where the parameters move.
    #[test]
    fn the_cpoint_gradient_matches_differences() {
        fn check<const N: usize>(m: u32, x: [f64; N]) {
            let model = Model::new(m, FunctionPair::CosSin);
            for k in 0..36 {
                let phi = TAU * (k as f64 + 0.37) / 36.0;
                let p = Point2::new(x[0] + 1.3 * phi.cos(), x[1] + 0.8 * phi.sin());
                let (_, grad) = residual(&model, &x, &p).unwrap();
                for j in 0..N {
                    let o = (j as isize - FIRST as isize).rem_euclid(5);
                    if model.tied && j >= FIRST && (o == 1 || o == 4) {
                        assert_eq!(grad[j], 0.0);
                        continue;
                    }
                    let at = |h: f64| {
                        let mut y = x;
                        y[j] += h;
                        if model.tied && j >= FIRST && (o == 0 || o == 3) {
                            y[j + 1] = y[j];
                        }
                        residual(&model, &y, &p).unwrap().0
                    };
                    let h = 1e-6;
                    let numeric = (at(h) - at(-h)) / (2.0 * h);
                    assert!((grad[j] - numeric).abs() < 1e-5 * (1.0 + numeric.abs()), "m {m} φ {phi:.3} ∂/∂x{j}: {} vs {numeric}", grad[j]);
                }
            }
        }
        check::<14>(2, [0.1, -0.2, 0.3, 0.5, 0.2, -0.1, 0.7, 1.9, 1.5, -0.3, 0.4, 1.2, 1.1, 2.3]);
        check::<19>(3, [0.0, 0.1, -0.4, -0.9, 0.3, 0.3, 0.5, 1.4, 1.4, 0.1, 0.1, 1.0, 2.0, 2.0, -0.2, -0.2, 1.6, 0.9, 0.9]);
    }
}
