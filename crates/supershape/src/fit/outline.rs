//! Fitting Gielis' superformula (seed Eq. 4) to a measured 2D outline: a leaf, a seed, a
//! cross-section.
//!
//! Model: a point at polar angle φ and radius ρ about the centre c lies on
//! ρ = s·R(φ − θ), R(ψ) = (|cos(mψ/4)|^n2 + |sin(mψ/4)/b|^n3)^(−1/n1),
//! with the symmetry m an integer (a simple outline is traced in one turn, which a non-integer m
//! cannot close), and c, θ, s, b, n1, n2, n3 free (b, n2, n3 let the two halves of each lobe
//! differ). The residual is relative and radial, ln ρ − ln(s·R), so large and small lobes weigh
//! alike and a scale change does not change the fit.
//!
//! The polar form needs an outline that is star-shaped from its centre (every ray from c meets
//! it once): leaves with deep sinuses, C-shapes and spirals are not, and are refused with a
//! message rather than fitted badly.
//!
//! Method: the outline's radial profile about its centroid in 180 angular bins (medians, so
//! outliers drop out and gaps are empty bins) gives the symmetry candidates — its strongest
//! harmonics k, as m = k (equal halves) or m = 2k — each fitted to the profile by
//! Levenberg–Marquardt from four starts (two rotations, round and pointed lobes); the candidates
//! are ranked by BIC with a penalty growing with m (a 5-fold starfish is not fitted with
//! m = 35). The best is refined on all points, with Cauchy weights (iteratively reweighted) on
//! the points that stand apart from the rest of the outline, so a few outliers do not pull it
//! while every point on the outline counts. Deterministic.
//!
//! Options: a generalised function pair (Gielis seed §3.1; [`OutlineOptions::functions`], its
//! own parameter fitted too on request) in place of (cos, sin); a spiral instead of a closed
//! outline ([`OutlineOptions::spiral`], fitted by the `spiral` module).

use super::cpoint_outline::fit_cpoints;
use super::lm::Normal;
use super::rose::fit_rose;
use super::spiral::{fit_spiral, Spiral};
use crate::curve::{CPointCurve, FunctionPair, Modulation, Superformula, SuperformulaParams, Symmetry};
use crate::Error;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{Point2, Vector2};
use std::f64::consts::{PI, TAU};

/// Parameters [cx, cy, θ, ln s, ln b, ln n1, ln n2, ln n3].
const P: usize = 8;
type Params = [f64; P];

/// Options of an outline fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutlineOptions {
    /// Largest symmetry m considered.
    pub max_m: u32,
    /// BIC penalty per unit of m, in units of ln(samples).
    pub m_penalty: f64,
    /// The functions (c, s) in place of (cos, sin) (Gielis seed §3.1), their own parameter
    /// (Jacobi's modulus, the supercircle's n) as given: the periodic pairs that close about an
    /// inner centre — (cos, sin), Jacobi's, the supercircle's. With Jacobi's (modulus > 0) only
    /// even m close.
    pub functions: FunctionPair,
    /// Choose the pair's own parameter too (Jacobi's modulus in [0, 0.995], the supercircle's n
    /// in [0.2, 20]) by the smallest residual: a scan of nine values, then golden-section
    /// search about the best — some 20 fits, so 20× the time of one. Both ranges hold the
    /// (cos, sin) pair (modulus 0, n = 2), so the result is never worse than it by more than
    /// the search's resolution.
    pub fit_pair_parameter: bool,
    /// Fit a spiral instead of a closed outline: the points must then be in order along it
    /// (see [`Spiral`]).
    pub spiral: Option<Spiral>,
    /// Refit the closed outline with this many C-points (2 to 4; 0: none), each with its own
    /// a, b, n1, n2, n3 — the two ends of a wing or a leaf (see the `cpoint_outline` module).
    pub cpoints: usize,
    /// Fit a rose instead: the rhodonea factor cos(k(φ − θ)) times the superformula, k = p/q
    /// searched (q ≤ [`ROSE_MAX_Q`](crate::fit::ROSE_MAX_Q), k ≤ [`ROSE_MAX_K`](crate::fit::ROSE_MAX_K)),
    /// the curve through its centre (see the `rose` module).
    pub rose: bool,
}

impl Default for OutlineOptions {
    fn default() -> Self {
        OutlineOptions {
            max_m: 24,
            m_penalty: 0.5,
            functions: FunctionPair::CosSin,
            fit_pair_parameter: false,
            spiral: None,
            cpoints: 0,
            rose: false,
        }
    }
}

/// A fitted outline.
#[derive(Clone, Debug)]
pub struct OutlineFit {
    /// The superformula about the origin, rotation and size included (phases α = β = −mθ/4,
    /// a constant modulation s): place it at `centre`.
    pub superformula: Superformula,
    /// Symmetry m.
    pub m: u32,
    /// The fitted curve's rotational symmetry: m for odd m or equal terms (b = 1, n2 = n3, to
    /// 1e-3), else m/2 (R then repeats every 4π/m). A 5-fold starfish is m = 5, or m = 10 with
    /// unequal halves of its lobes: both are 5-fold.
    pub fold: u32,
    /// Exponents n1, n2, n3.
    pub n: [f64; 3],
    /// Scale b of the sine term (a = 1).
    pub b: f64,
    /// Size s.
    pub scale: f64,
    /// Rotation θ, radians.
    pub rotation: f64,
    /// Centre c.
    pub centre: Point2<f64>,
    /// RMS radial distance of the inlier points from the fit (data units).
    pub rms_residual: f64,
    /// `rms_residual` over the outline's RMS radius.
    pub relative_residual: f64,
    /// The same over every point, the outliers included: on a real outline where the model
    /// cannot follow a detail (a wing's tip), the points there are outliers to the robust fit,
    /// and this is the honest figure of how far the curve is from the whole outline.
    pub relative_residual_all: f64,
    /// 1 − Σ residual² / Σ (ρ − mean ρ)² over the inlier points.
    pub r_squared: f64,
    /// Points set aside: away from the rest of the outline (see `isolated_points`) and with a
    /// Cauchy weight below ½ (more than ~3 robust deviations off).
    pub outliers: usize,
    /// The spiral and its growth g per turn, for a spiral fit (see [`OutlineOptions::spiral`]).
    pub spiral: Option<(Spiral, f64)>,
    /// With [`OutlineOptions::cpoints`], the C-point curve fitted (about `centre`); the
    /// superformula and exponents above are then the closed fit it started from, and the
    /// centre, rotation and figures are the C-point fit's.
    pub cpoints: Option<CPointCurve>,
    /// With [`OutlineOptions::rose`], the fitted petal number k (the phase is the superformula's
    /// rhodonea factor's, δ = −k·`rotation`; m = 0 is the classical rose, R = 1).
    pub rose: Option<Symmetry>,
    /// The polar angles about `centre` that the fit spans: [0, 2π] for a closed outline; for a
    /// spiral those of its ends, unwrapped (the first in [0, 2π), the span over 2π its turns).
    pub angles: [f64; 2],
    /// The candidates ranked: (m, BIC), best first (those far behind after the brief starts,
    /// `FINISH_WITHIN`, are not converged and not listed).
    pub candidates: Vec<(u32, f64)>,
}

impl OutlineFit {
    /// The fitted curve's point at polar angle φ about its centre.
    pub fn point(&self, phi: f64) -> Point2<f64> {
        let p = match &self.cpoints {
            Some(curve) => curve.point_at_angle(phi),
            None => self.superformula.point_at_angle(phi),
        };
        self.centre + p.coords
    }

    /// `count` points of the fitted curve, evenly in angle over [`OutlineFit::angles`] (a
    /// closed curve's last point is not its first again; a spiral's run from end to end).
    pub fn curve_points(&self, count: usize) -> Vec<Point2<f64>> {
        let [lo, hi] = self.angles;
        let steps = if self.spiral.is_some() { count.saturating_sub(1).max(1) } else { count };
        (0..count).map(|k| self.point(lo + (hi - lo) * k as f64 / steps as f64)).collect()
    }
}

/// The family fitted: the symmetry m and the function pair (c, s) in place of (cos, sin).
#[derive(Clone, Copy, Debug)]
pub(super) struct Model {
    pub m: f64,
    /// For odd m the two terms must be equal (n2 = n3, b = 1): otherwise R has period 4π/m,
    /// which does not divide 2π, and the curve would not close in one turn.
    pub tied: bool,
    pub functions: FunctionPair,
}

impl Model {
    pub fn new(m: u32, functions: FunctionPair) -> Model {
        Model { m: m as f64, tied: m % 2 == 1, functions }
    }

    /// ln R(ψ) and its derivatives with respect to ψ, ln b, ln n1, ln n2, ln n3.
    #[inline]
    pub fn log_radius(&self, psi: f64, b: f64, n: [f64; 3]) -> (f64, [f64; 5]) {
        let m = self.m;
        // C = |c|, S = |s|/b (kept off 0) and d|c|/dψ', d|s|/dψ' at ψ' = mψ/4.
        let (c, s, dc, ds) = match self.functions {
            FunctionPair::CosSin => {
                let (sin, cos) = (m * psi / 4.0).sin_cos();
                (cos.abs().max(1e-12), (sin.abs() / b).max(1e-12), -cos.signum() * sin, sin.signum() * cos)
            }
            pair => pair_terms(&pair, m * psi / 4.0, b),
        };
        // Cⁿ² = exp(n2 ln C): the logarithms serve the derivatives too.
        let (ln_c, ln_s) = (c.ln(), s.ln());
        let (cn, sn) = ((n[1] * ln_c).exp(), (n[2] * ln_s).exp());
        let t = cn + sn;
        let ln_t = t.ln();
        let n1t = n[0] * t;
        let d_psi = -(n[1] * cn / c * dc + n[2] * sn / s * ds / b) * m / 4.0 / n1t;
        // ∂lnR/∂b = n3·Sⁿ³/(b·n1·T), times b for ln b.
        let d_ln_b = n[2] * sn / n1t;
        (-ln_t / n[0], [d_psi, d_ln_b, ln_t / n[0], -n[1] * cn * ln_c / n1t, -n[2] * sn * ln_s / n1t])
    }
}

/// C = |c(ψ')|, S = |s(ψ')|/b (kept off 0) and d|c|/dψ', d|s|/dψ' of a pair other than
/// (cos, sin), out of line so that the (cos, sin) path of [`Model::log_radius`] stays small.
#[inline(never)]
fn pair_terms(pair: &FunctionPair, psi: f64, b: f64) -> (f64, f64, f64, f64) {
    let t = pair.at(psi);
    // Where a term vanishes its logarithmic derivative is infinite and its weight in T zero:
    // it contributes nothing.
    let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
    let (c, s) = (t.c.abs().max(1e-12), t.s.abs().max(1e-12));
    (c, s / b, finite(t.log_dc) * c, finite(t.log_ds) * s)
}

/// The parameters' values that every residual uses, computed once per parameter vector.
pub(super) struct Shape {
    pub b: f64,
    pub n: [f64; 3],
}

pub(super) fn shape_of(x: &[f64]) -> Shape {
    Shape { b: x[4].exp(), n: [x[5].exp(), x[6].exp(), x[7].exp()] }
}

/// Residual ln ρ − ln s − ln R(φ − θ) of point `p` and its gradient in the parameters.
fn residual(model: &Model, x: &Params, shape: &Shape, p: &Point2<f64>) -> Option<(f64, [f64; P])> {
    let d = p - Point2::new(x[0], x[1]);
    let rho2 = d.norm_squared();
    if rho2 == 0.0 {
        return None;
    }
    let (r, mut grad, d_psi) = polar_residual(model, x, shape, 0.5 * rho2.ln(), d.y.atan2(d.x));
    // ∂φ/∂c = (dy, −dx)/ρ², ∂ln ρ/∂c = −d/ρ².
    grad[0] = (-d.x - d_psi * d.y) / rho2;
    grad[1] = (-d.y + d_psi * d.x) / rho2;
    finite_row(r, grad)
}

/// The residual and its gradient, when all are finite.
pub(super) fn finite_row<const N: usize>(r: f64, grad: [f64; N]) -> Option<(f64, [f64; N])> {
    (r.is_finite() && grad.iter().all(|v| v.is_finite())).then_some((r, grad))
}

/// The residual of a point at log-radius `ln_rho` and angle `phi` about the centre, its gradient
/// in every parameter but the centre's (left 0), and ∂ln R/∂ψ, from which the caller makes the
/// centre's.
#[inline(always)]
fn polar_residual(model: &Model, x: &Params, shape: &Shape, ln_rho: f64, phi: f64) -> (f64, [f64; P], f64) {
    let (ln_r, g) = model.log_radius(phi - x[2], shape.b, shape.n);
    let mut grad = [0.0, 0.0, g[0], -1.0, -g[1], -g[2], -g[3], -g[4]];
    if model.tied {
        // One n for both terms and b = 1: the parameters move together (see `tied`).
        grad[6] += grad[7];
        grad[7] = 0.0;
        grad[4] = 0.0;
    }
    (ln_rho - x[3] - ln_r, grad, g[0])
}

/// What a descent fits: points, with the centre free, or the (ln ρ, φ) of points about a fixed
/// centre — the brief starts of the m search, where a point's logarithm and angle are then
/// computed once instead of in every iteration (a third of a residual's cost).
enum Samples<'a> {
    Points(&'a [Point2<f64>]),
    Polar(&'a [(f64, f64)]),
}

/// Bounds of ln n1, ln n2, ln n3 (b stays within [0.05, 20]): the exponents within [0.02, 200];
/// beyond, the shape no longer changes.
pub(super) const EXPONENT_BOUNDS: (f64, f64) = (-3.9, 5.3);

/// Weighted Levenberg–Marquardt on the outline residuals; (parameters, weighted cost).
fn minimise(model: &Model, start: Params, samples: &Samples, weights: &[f64], iterations: usize) -> (Params, f64) {
    let normal = |x: &Params| {
        let mut normal = Normal::<P>::zero();
        let shape = shape_of(x);
        let mut add = |w: f64, row: Option<(f64, [f64; P])>| match row {
            Some((r, g)) => normal.add(w, r, &g),
            None => normal.cost += w * 1e6,
        };
        match samples {
            Samples::Points(points) => {
                for (p, &w) in points.iter().zip(weights).filter(|s| *s.1 > 0.0) {
                    add(w, residual(model, x, &shape, p));
                }
            }
            Samples::Polar(polar) => {
                for (&(ln_rho, phi), &w) in polar.iter().zip(weights).filter(|s| *s.1 > 0.0) {
                    let (r, g, _) = polar_residual(model, x, &shape, ln_rho, phi);
                    add(w, finite_row(r, g));
                }
            }
        }
        normal.mirror();
        normal
    };
    let stepped = |x: &Params, step: &Params| {
        let mut x = std::array::from_fn(|k| x[k] + step[k]);
        bound_shape(&mut x, model.tied);
        x
    };
    let (x, cost, _) = super::lm::descend(start, normal, stepped, iterations, 1e-10);
    (x, cost)
}

/// Keeps the shape parameters x[4..8] (ln b, ln n1, ln n2, ln n3) in range, tied for odd m.
pub(super) fn bound_shape(x: &mut [f64], tied: bool) {
    if tied {
        x[4] = 0.0;
        x[7] = x[6];
    }
    x[4] = x[4].clamp(-3.0, 3.0);
    for v in &mut x[5..8] {
        *v = v.clamp(EXPONENT_BOUNDS.0, EXPONENT_BOUNDS.1);
    }
}

/// The radial profile about `centre`: per angular bin (of `bins`) the point of median radius
/// and that radius — an actual outline point, so a clean outline's profile lies on it — or
/// `None` for a bin with (almost) no points.
fn profile(points: &[Point2<f64>], centre: &Point2<f64>, bins: usize) -> Vec<Option<(Point2<f64>, f64)>> {
    let mut binned: Vec<Vec<(f64, Point2<f64>)>> = vec![Vec::new(); bins];
    for p in points {
        let d = p - centre;
        let k = (((d.y.atan2(d.x) + PI) / TAU * bins as f64) as usize).min(bins - 1);
        binned[k].push((d.norm(), *p));
    }
    // A bin with far fewer points than the average holds stray points (outliers in a gap).
    let least = ((points.len() as f64 / bins as f64 / 3.0).round() as usize).max(1);
    binned
        .iter_mut()
        .map(|bin| {
            if bin.len() < least {
                return None;
            }
            bin.sort_by(|a, b| a.0.total_cmp(&b.0));
            let (radius, point) = bin[bin.len() / 2];
            Some((point, radius))
        })
        .collect()
}

/// The centre of the least-squares circle through the points (Kåsa: x² + y² + Dx + Ey + F = 0
/// in the least-squares sense), which a gap in the outline does not move as it moves the
/// centroid.
pub(crate) fn circle_centre(points: &[Point2<f64>]) -> Option<Point2<f64>> {
    let mean = points.iter().map(|p| p.coords).sum::<Vector2<f64>>() / points.len() as f64;
    let mut normal = nalgebra::Matrix3::zeros();
    let mut rhs = nalgebra::Vector3::zeros();
    for p in points {
        let d = p.coords - mean;
        let row = nalgebra::Vector3::new(d.x, d.y, 1.0);
        normal += row * row.transpose();
        rhs -= row * d.norm_squared();
    }
    let solution = normal.lu().solve(&rhs)?;
    let centre = Point2::from(mean - Vector2::new(solution.x, solution.y) / 2.0);
    (centre.x.is_finite() && centre.y.is_finite()).then_some(centre)
}

/// For (inlier) points given in order along the outline (consecutive points close together): refuses
/// an outline whose polar angle about `centre` goes back and forth — the sum of |Δφ| between
/// 64 consecutive runs of points (coarse enough that noise does not count) exceeds 1.5 turns — as
/// rays from the centre then meet it more than once.
fn star_shaped(points: &[Point2<f64>], centre: &Point2<f64>, size: f64) -> Result<(), Error> {
    let mut steps: Vec<f64> = points.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    steps.sort_by(f64::total_cmp);
    if points.len() < 64 || steps[steps.len() / 2] > 0.1 * size {
        return Ok(());
    }
    // The mean direction of each of 64 consecutive runs of points: a stray point cannot turn it.
    let picked: Vec<f64> = (0..64)
        .map(|k| {
            let run = &points[k * points.len() / 64..(k + 1) * points.len() / 64];
            let sum: Vector2<f64> = run.iter().map(|p| (p - centre).try_normalize(0.0).unwrap_or_else(Vector2::zeros)).sum();
            sum.y.atan2(sum.x)
        })
        .collect();
    let steps: Vec<f64> = (0..64).map(|k| (picked[(k + 1) % 64] - picked[k] + PI).rem_euclid(TAU) - PI).collect();
    let (travel, winding) = (steps.iter().map(|s| s.abs()).sum::<f64>(), steps.iter().sum::<f64>() / TAU);
    // Around the centre once (winding ±1), never back: otherwise the centre is outside, or rays
    // from it meet the outline more than once.
    if travel > 1.5 * TAU || winding.abs() < 0.5 {
        return Err(Error::InvalidInput(format!(
            "the outline is not star-shaped from its centre (its angle about it travels {:.1} turns, winding {:.0}): the superformula's polar form r(φ) cannot represent it",
            travel / TAU,
            winding
        )));
    }
    Ok(())
}

/// Profile bins.
const BINS: usize = 180;

/// A candidate symmetry's fit to the radial profile about `centre`: (m, BIC, parameters).
type Candidate = (u32, f64, Params);

/// The symmetry candidates fitted to the profile about `centre`, best (lowest BIC) first;
fn rank(points: &[Point2<f64>], centre: &Point2<f64>, options: &OutlineOptions) -> Result<Vec<Candidate>, Error> {
    let profiled = profile(points, centre, BINS);
    let radii: Vec<Option<f64>> = profiled.iter().map(|p| p.map(|(_, r)| r)).collect();
    let filled = radii.iter().filter(|r| r.is_some()).count();
    if filled < BINS / 4 {
        return Err(Error::InvalidInput(format!(
            "the outline covers only {filled} of {BINS} directions from its centre: too little to fit"
        )));
    }
    let angle = |k: usize| -PI + TAU * (k as f64 + 0.5) / BINS as f64;
    let samples: Vec<Point2<f64>> = profiled.iter().flatten().map(|(p, _)| *p).collect();
    let unit = vec![1.0; samples.len()];
    // The samples about the centre, for the brief starts (which keep the centre fixed). Every
    // bin: starts that see every other one (a third of the search's time) lose the 5-fold basin
    // of a pixel-traced starfish to its 10-fold twin.
    let polar: Vec<(f64, f64)> = samples
        .iter()
        .filter_map(|p| {
            let d = p - centre;
            (d.norm_squared() > 0.0).then(|| (d.norm().ln(), d.y.atan2(d.x)))
        })
        .collect();
    // Harmonics of ln ρ(φ) over the filled bins.
    // ln ρ with empty bins (gaps) filled linearly around the circle, so a gap does not leak
    // into every harmonic.
    let known: Vec<(usize, f64)> = radii.iter().enumerate().filter_map(|(k, r)| r.map(|r| (k, r.ln()))).collect();
    let filled_profile: Vec<f64> = (0..BINS)
        .map(|k| {
            // Nearest known bins before and after k, around the circle (positions as reals).
            let after = known.iter().position(|&(j, _)| j >= k);
            let (next, prev) = match after {
                Some(0) => ((known[0].0 as f64, known[0].1), (known[known.len() - 1].0 as f64 - BINS as f64, known[known.len() - 1].1)),
                Some(a) => ((known[a].0 as f64, known[a].1), (known[a - 1].0 as f64, known[a - 1].1)),
                None => (((known[0].0 + BINS) as f64, known[0].1), (known[known.len() - 1].0 as f64, known[known.len() - 1].1)),
            };
            if next.0 == prev.0 || next.0 == k as f64 {
                next.1
            } else {
                prev.1 + (next.1 - prev.1) * (k as f64 - prev.0) / (next.0 - prev.0)
            }
        })
        .collect();
    let log_mean = filled_profile.iter().sum::<f64>() / BINS as f64;
    let harmonic = |k: u32| -> (f64, f64) {
        let (mut a, mut b) = (0.0, 0.0);
        for (j, v) in filled_profile.iter().enumerate() {
            let (s, c) = (k as f64 * angle(j)).sin_cos();
            a += (v - log_mean) * c;
            b += (v - log_mean) * s;
        }
        (a.hypot(b), b.atan2(a))
    };
    let mut strengths: Vec<(u32, f64, f64)> = (1..=options.max_m)
        .map(|k| {
            let (magnitude, phase) = harmonic(k);
            (k, magnitude, phase)
        })
        .collect();
    strengths.sort_by(|x, y| y.1.total_cmp(&x.1));
    let mut candidates: Vec<(u32, f64)> = Vec::new();
    // k = 1 is mostly the centre's offset; the strongest five others.
    for &(k, _, phase) in strengths.iter().filter(|s| s.0 >= 2).take(5) {
        for m in [k, 2 * k] {
            // With a pair whose terms do not swap at a quarter period (Jacobi's), an odd m
            // does not close in one turn, tied or not.
            let closes = m % 2 == 0 || options.functions.swaps_at_quarter();
            if closes && m <= options.max_m && !candidates.iter().any(|c| c.0 == m) {
                candidates.push((m, phase / k as f64));
            }
        }
    }
    if !candidates.iter().any(|c| c.0 == 4) {
        candidates.push((4, 0.0));
    }
    let ln_scale = radii.iter().flatten().map(|r| r.ln()).sum::<f64>() / filled as f64;
    // ln(r_max / r_min) of the lobes, from the 95th and 5th percentiles of the profile.
    let depth = {
        let mut sorted: Vec<f64> = radii.iter().flatten().copied().collect();
        sorted.sort_by(f64::total_cmp);
        (sorted[(0.95 * (sorted.len() - 1) as f64) as usize] / sorted[(0.05 * (sorted.len() - 1) as f64) as usize]).ln().max(1e-3)
    };
    let n_samples = samples.len() as f64;
    // Every candidate's six starts briefly; then the best start of each candidate whose cost
    // is within `FINISH_WITHIN` of the best candidate's to convergence — one far behind after
    // the starts (a harmonic that is not the symmetry) does not win, and converging it was most
    // of the search's time.
    let started: Vec<(u32, Params, f64)> = candidates
        .iter()
        .map(|&(m, theta)| {
            let model = Model::new(m, options.functions);
            let mf = model.m;
            let mut best: Option<(Params, f64)> = None;
            // R repeats every 4π/m, and with a pair whose terms swap at a quarter period its
            // lobes alternate every π/m: two rotations cover it, else four.
            let rotations = if options.functions.swaps_at_quarter() { 2 } else { 4 };
            for rotation in (0..rotations).map(|k| theta + k as f64 * PI / mf) {
                // Round and pointed lobes, and sharp ones with n1 from the lobes' depth (with
                // equal terms r(π/m)/r(0) = 2^((n2/2 − 1)/n1)).
                let deep = (std::f64::consts::LN_2 * 4.0 / depth).clamp(0.2, 40.0);
                for n in [[2.0f64, 2.0, 2.0], [1.0, 4.0, 4.0], [deep, 10.0, 10.0]] {
                    let start = [centre.x, centre.y, rotation, ln_scale, 0.0, n[0].ln(), n[1].ln(), n[2].ln()];
                    let (x, cost) = minimise(&model, start, &Samples::Polar(&polar), &unit, 14);
                    if best.as_ref().is_none_or(|b| cost < b.1) {
                        best = Some((x, cost));
                    }
                }
            }
            let (x, cost) = best.expect("six starts");
            (m, x, cost)
        })
        .collect();
    // Costs below the BIC's floor (0.1 % RMS) are all equally good: compared at the floor, so a
    // clean outline's m is not dropped because 2m fits its rounding a little closer.
    Ok(converge_and_rank(started, n_samples, options.m_penalty, |m, x| {
        minimise(&Model::new(m, options.functions), x, &Samples::Points(&samples), &unit, 40)
    }))
}

/// The candidates after their brief starts, (m, parameters, cost): those within
/// [`FINISH_WITHIN`] of the leading cost converged by `converge` and ranked by BIC, best first.
/// Parameters 4..8 are the shape's (ln b, ln n1, ln n2, ln n3); odd m tie two of them.
pub(super) fn converge_and_rank<const N: usize>(
    started: Vec<(u32, [f64; N], f64)>,
    n_samples: f64,
    m_penalty: f64,
    converge: impl Fn(u32, [f64; N]) -> ([f64; N], f64),
) -> Vec<(u32, f64, [f64; N])> {
    // Costs below the BIC's floor (0.1 % RMS) are all equally good: compared at the floor, so a
    // clean outline's m is not dropped because 2m fits its rounding a little closer.
    let floored = |cost: f64| cost.max(EQUAL_FIT * n_samples);
    let leading = started.iter().map(|s| floored(s.2)).fold(f64::INFINITY, f64::min);
    let mut ranked: Vec<(u32, f64, [f64; N])> = started
        .into_iter()
        .filter(|s| floored(s.2) <= FINISH_WITHIN * leading)
        .map(|(m, x, _)| {
            let (x, cost) = converge(m, x);
            // Below 0.1 % RMS (relative) fits are equally good: the m penalty decides (m and 2m
            // with unequal terms can both reach rounding on a clean outline).
            let free = if m % 2 == 1 { N - 2 } else { N } as f64;
            let bic = n_samples * (cost / n_samples).max(EQUAL_FIT).ln() + (free + m_penalty * m as f64) * n_samples.ln();
            (m, bic, x)
        })
        .collect();
    // A fit pinned at an exponent's bound is a limit shape, not a superformula the data asks
    // for: most often m = 2 as a circle (n2 → 0.02) with a spike where a gap leaves the outline
    // unseen, which fits the seen part of a round outline as closely as its true symmetry. Such
    // fits rank after every fit that is not pinned (held-out gap + outlier outlines, seeds 21–23:
    // IoU > 0.95 on 149 of 150 instead of 141).
    let pinned = |x: &[f64; N]| x[5..8].iter().any(|v| *v <= EXPONENT_BOUNDS.0 + 1e-9 || *v >= EXPONENT_BOUNDS.1 - 1e-9);
    ranked.sort_by(|a, b| pinned(&a.2).cmp(&pinned(&b.2)).then(a.1.total_cmp(&b.1)));
    ranked
}

/// The mean squared log-radius residual below which fits count as equally good (0.1 % RMS):
/// the BIC's floor, where the m penalty decides.
const EQUAL_FIT: f64 = 1e-6;

/// How far behind the leading m candidate's cost, after the brief starts, a candidate may be and
/// still be converged and ranked. The symmetry's own m can trail by 20× there (a clean 5-fold
/// starfish with equal terms, whose m = 10 twin converges faster); a harmonic that is not the
/// symmetry trails by 10⁴ and more. Measured on 1 000 synthetic outlines (seeds 31–32, the four
/// recipes): the same or better recovery than converging every candidate, a sixth fewer
/// instructions.
const FINISH_WITHIN: f64 = 100.0;

/// Which points stand apart from the rest of the outline: their second-nearest neighbour is
/// farther than [`ISOLATED`] times the median such distance. Only these can be outliers. A point
/// the curve cannot follow but that lies among others on the outline (the narrow tip of a wing,
/// a notch) is part of the shape, and the fit must answer for it: set aside as an outlier, it
/// would leave a fit that looks close only because it ignores what it misses.
pub(super) fn isolated_points(points: &[Point2<f64>]) -> Result<Vec<bool>, Error> {
    let entries: Vec<[f64; 2]> = points.iter().map(|p| [p.x, p.y]).collect();
    let tree = ImmutableKdTree::new_from_slice(&entries).map_err(|e| Error::InvalidInput(format!("k-d tree: {e:?}")))?;
    let three = std::num::NonZero::new(3).expect("3 > 0");
    // The point itself is its own nearest neighbour (distance 0).
    let second: Vec<f64> = entries
        .iter()
        .map(|e| tree.query(e).nearest_n::<SquaredEuclidean<f64>>(three).execute().last().map_or(0.0, |n| n.distance.sqrt()))
        .collect();
    let mut sorted = second.clone();
    sorted.sort_by(f64::total_cmp);
    let typical = sorted[sorted.len() / 2];
    Ok(second.iter().map(|&d| d > ISOLATED * typical).collect())
}

/// How many typical neighbour distances away from the outline's other points a point must be
/// to be a candidate outlier (see [`isolated_points`]).
const ISOLATED: f64 = 4.0;

/// Fits the superformula to outline points (in order or not; at least 8, finite, not all on a
/// line). Errors name what is wrong: too few points, collinear, not star-shaped.
pub fn fit_outline(points: &[Point2<f64>], options: &OutlineOptions) -> Result<OutlineFit, Error> {
    match (options.cpoints, options.spiral) {
        (0, Some(_)) if options.rose => Err(Error::InvalidInput("a rose is a closed curve, not a spiral: choose one".into())),
        (0, _) => fit_searching_pair(points, options),
        (_, Some(_)) => Err(Error::InvalidInput("C-points are fitted to closed outlines, not spirals".into())),
        _ if options.rose => Err(Error::InvalidInput("C-points are fitted to outlines about an inner centre, not roses".into())),
        (cpoints, None) => fit_cpoints(points, fit_searching_pair(points, options)?, cpoints),
    }
}

/// [`fit_outline`] without C-points: with the pair's parameter searched when asked.
fn fit_searching_pair(points: &[Point2<f64>], options: &OutlineOptions) -> Result<OutlineFit, Error> {
    // The pair's parameter t and the pair it makes; the scan's range.
    let (range, pair): ((f64, f64), fn(f64) -> FunctionPair) = match options.functions {
        FunctionPair::Jacobi { .. } if options.fit_pair_parameter => ((0.0, 0.995), |k| FunctionPair::Jacobi { modulus: k }),
        // ln n, so that n = 0.5 and n = 2 are as far from 1 as each other.
        FunctionPair::Supercircle { .. } if options.fit_pair_parameter => {
            ((0.2f64.ln(), 20f64.ln()), |t| FunctionPair::Supercircle { n: t.exp() })
        }
        _ => return fit_with_pair(points, options),
    };
    let fit_at = |t: f64| fit_with_pair(points, &OutlineOptions { functions: pair(t), fit_pair_parameter: false, ..*options });
    let score = |fit: &Result<OutlineFit, Error>| fit.as_ref().map_or(f64::INFINITY, |f| f.relative_residual);
    let grid: Vec<f64> = (0..9).map(|k| range.0 + (range.1 - range.0) * k as f64 / 8.0).collect();
    let mut fits: Vec<Result<OutlineFit, Error>> = grid.iter().map(|&t| fit_at(t)).collect();
    let best = (0..fits.len()).min_by(|&a, &b| score(&fits[a]).total_cmp(&score(&fits[b]))).expect("nine values");
    if score(&fits[best]).is_finite() {
        // Golden-section search on the bracket about the best value of the scan.
        let (mut lo, mut hi) = (grid[best.saturating_sub(1)], grid[(best + 1).min(8)]);
        let golden = (5f64.sqrt() - 1.0) / 2.0;
        let (mut a, mut b) = (hi - golden * (hi - lo), lo + golden * (hi - lo));
        let (mut fa, mut fb) = (fit_at(a), fit_at(b));
        for _ in 0..10 {
            if score(&fa) < score(&fb) {
                (hi, b) = (b, a);
                a = hi - golden * (hi - lo);
                fits.push(std::mem::replace(&mut fb, std::mem::replace(&mut fa, fit_at(a))));
            } else {
                (lo, a) = (a, b);
                b = lo + golden * (hi - lo);
                fits.push(std::mem::replace(&mut fa, std::mem::replace(&mut fb, fit_at(b))));
            }
        }
        fits.push(fa);
        fits.push(fb);
    }
    let best = (0..fits.len()).min_by(|&a, &b| score(&fits[a]).total_cmp(&score(&fits[b]))).expect("nine values");
    fits.swap_remove(best)
}

/// [`fit_outline`] with the pair of `options` as given.
fn fit_with_pair(points: &[Point2<f64>], options: &OutlineOptions) -> Result<OutlineFit, Error> {
    if points.len() < 8 {
        return Err(Error::InvalidInput(format!("an outline needs at least 8 points, got {}", points.len())));
    }
    if let Some(i) = points.iter().position(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Err(Error::InvalidInput(format!("outline point {i} is not finite")));
    }
    if !(1..=200).contains(&options.max_m) {
        return Err(Error::InvalidInput(format!("max_m must be in 1..=200, got {}", options.max_m)));
    }
    options.functions.validate()?;
    match options.functions {
        FunctionPair::CotTan => {
            return Err(Error::InvalidInput(
                "the (cot, tan) pair's curves pass through their centre (r = 0 at the poles): no outline about an inner centre is one"
                    .into(),
            ))
        }
        FunctionPair::Polynomial { .. } => {
            return Err(Error::InvalidInput("a polynomial pair's curve never closes: it cannot be fitted to a closed outline".into()))
        }
        _ => {}
    }
    let mean = Point2::from(points.iter().map(|p| p.coords).sum::<Vector2<f64>>() / points.len() as f64);
    let covariance =
        points.iter().fold(nalgebra::Matrix2::zeros(), |acc, p| acc + (p - mean) * (p - mean).transpose()) / points.len() as f64;
    let eigen = covariance.symmetric_eigenvalues();
    let (small, large) = (eigen.min(), eigen.max());
    if large.is_nan() || large <= 0.0 || small <= 1e-10 * large {
        return Err(Error::InvalidInput("the outline's points are all on one line (or one point)".into()));
    }
    if let Some(spiral) = options.spiral {
        return fit_spiral(points, options, spiral);
    }
    if options.rose {
        return fit_rose(points, options);
    }
    // Candidates about the centroid, then again about the best fit's centre (a gap or outliers
    // move the centroid, which blurs the profile's harmonics).
    let start = circle_centre(points).filter(|c| (c - mean).norm() < 3.0 * large.sqrt()).unwrap_or(mean);
    let first = rank(points, &start, options)?;
    let centre = Point2::new(first[0].2[0], first[0].2[1]);
    let moved = (centre - start).norm() > 0.02 * large.sqrt();
    let ranked = match moved.then(|| rank(points, &centre, options)) {
        Some(Ok(second)) => second,
        _ => first,
    };
    let (m, _, coarse) = ranked[0];
    let model = Model::new(m, options.functions);
    let mf = model.m;
    let (x, weights) = reweighted(
        coarse,
        &isolated_points(points)?,
        |x, weights, iterations| minimise(&model, x, &Samples::Points(points), weights, iterations).0,
        |x| {
            let shape = shape_of(x);
            points.iter().map(|p| residual(&model, x, &shape, p).map_or(f64::INFINITY, |r| r.0.abs())).collect()
        },
    );
    let centre = Point2::new(x[0], x[1]);
    let inliers: Vec<Point2<f64>> = points.iter().zip(&weights).filter(|(_, &w)| w >= 0.5).map(|(p, _)| *p).collect();
    let Some(&first) = inliers.first() else {
        return Err(Error::InvalidInput("every point of the outline was set aside as an outlier".into()));
    };
    let (lo, hi) = inliers.iter().fold((first, first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    if !(lo.x..=hi.x).contains(&centre.x) || !(lo.y..=hi.y).contains(&centre.y) {
        return Err(Error::InvalidInput(
            "the fit diverged (its centre left the outline's bounding box): the outline is probably not star-shaped from any centre, or not a superformula".into(),
        ));
    }
    star_shaped(&inliers, &centre, large.sqrt())?;
    // R is periodic in θ with period 4π/m (|cos| and |sin| of mθ/4 have period π), 2π/m with
    // equal terms.
    let period = if model.tied { TAU / mf } else { 2.0 * TAU / mf };
    let (rotation, scale, b) = (x[2].rem_euclid(period), x[3].exp(), x[4].exp());
    let n = [x[5].exp(), x[6].exp(), x[7].exp()];
    let mut params = SuperformulaParams::new(Symmetry::integer(m as u64), n[0], n[1], n[2]);
    params.b = b;
    params.alpha = -mf * rotation / 4.0;
    params.beta = params.alpha;
    params.modulation = Modulation::Constant { scale };
    params.functions = options.functions;
    let superformula = Superformula::new(params)?;
    let radial: Vec<(f64, f64, bool)> = points
        .iter()
        .zip(&weights)
        .map(|(p, &w)| {
            let d = p - centre;
            (d.norm(), d.norm() - scale * model.log_radius(d.y.atan2(d.x) - rotation, b, n).0.exp(), w >= 0.5)
        })
        .collect();
    let figures = summarise(&radial, |percent| {
        format!("the outline does not follow r(φ) about any centre found (residual {percent:.0} % of its radius): it is not star-shaped, or not a superformula")
    })?;
    let equal_terms = model.tied || (options.functions.swaps_at_quarter() && b.ln().abs() < 1e-3 && (n[1] / n[2] - 1.0).abs() < 1e-3);
    Ok(OutlineFit {
        superformula,
        m,
        fold: if equal_terms { m } else { m / 2 },
        n,
        b,
        scale,
        rotation,
        centre,
        rms_residual: figures.rms_residual,
        relative_residual: figures.relative_residual,
        relative_residual_all: figures.relative_residual_all,
        r_squared: figures.r_squared,
        outliers: points.len() - figures.inliers,
        spiral: None,
        cpoints: None,
        rose: None,
        angles: [0.0, TAU],
        candidates: ranked.iter().map(|(m, bic, _)| (*m, *bic)).collect(),
    })
}

/// The robust refinement on every point: four rounds of `fit` (parameters, weights,
/// iterations), after each the weights from the |residuals| of every point — Cauchy,
/// w = 1 / (1 + (r / 2.385σ)²) with σ from the MAD, for the `isolated` points; the others keep
/// weight 1. Returns the parameters and the final weights.
pub(super) fn reweighted<const N: usize>(
    start: [f64; N],
    isolated: &[bool],
    fit: impl Fn([f64; N], &[f64], usize) -> [f64; N],
    residuals: impl Fn(&[f64; N]) -> Vec<f64>,
) -> ([f64; N], Vec<f64>) {
    let mut weights = vec![1.0; isolated.len()];
    let mut x = start;
    for round in 0..4 {
        // The first weights come from the coarse fit, so outliers never pull unweighted.
        if round > 0 {
            // The weights change after every round but the last: those rounds need not converge.
            x = fit(x, &weights, if round < 3 { 5 } else { 15 });
        }
        let residuals = residuals(&x);
        let mut absolute = residuals.clone();
        absolute.sort_by(f64::total_cmp);
        let sigma = (1.4826 * absolute[absolute.len() / 2]).max(1e-9);
        for ((w, r), &isolated) in weights.iter_mut().zip(&residuals).zip(isolated) {
            if isolated {
                *w = 1.0 / (1.0 + (r / (2.385 * sigma)).powi(2));
            }
        }
    }
    (x, weights)
}

/// A fit's figures (see [`OutlineFit`]).
pub(super) struct Figures {
    pub rms_residual: f64,
    pub relative_residual: f64,
    pub relative_residual_all: f64,
    pub r_squared: f64,
    pub inliers: usize,
}

/// The figures from every point's (radius about the centre, radial residual in data units,
/// inlier); a fit whose residual exceeds [`WORST_RESIDUAL`] of the radius is refused with the
/// message `refusal` makes of the residual in percent.
pub(super) fn summarise(radial: &[(f64, f64, bool)], refusal: impl FnOnce(f64) -> String) -> Result<Figures, Error> {
    let inliers = radial.iter().filter(|r| r.2).count();
    let count = inliers.max(1) as f64;
    let mean_rho = radial.iter().filter(|r| r.2).map(|r| r.0).sum::<f64>() / count;
    let (mut ss_res, mut ss_tot, mut rms_radius, mut ss_all, mut rms_radius_all) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(rho, e, inlier) in radial {
        ss_all += e * e;
        rms_radius_all += rho * rho;
        if inlier {
            ss_res += e * e;
            ss_tot += (rho - mean_rho).powi(2);
            rms_radius += rho * rho;
        }
    }
    let rms_residual = (ss_res / count).sqrt();
    let relative_residual = rms_residual / (rms_radius / count).sqrt();
    if relative_residual > WORST_RESIDUAL {
        return Err(Error::InvalidInput(refusal(100.0 * relative_residual)));
    }
    Ok(Figures {
        rms_residual,
        relative_residual,
        relative_residual_all: (ss_all / rms_radius_all).sqrt(),
        r_squared: if ss_tot > 0.0 { 1.0 - ss_res / ss_tot } else { 1.0 },
        inliers,
    })
}

/// A fit whose residual exceeds this share of the radius is refused: the outline does not
/// follow the model.
const WORST_RESIDUAL: f64 = 0.2;

/// The library's curve ρ = f(φ)·s·R(φ − θ) over φ ∈ [0, 2π·turns] (`None`: its closing period):
/// the phases carry θ, and a and b the size s (the modulation holds a spiral's or a rose's
/// factor), as R(a, b) = s·R(1, b) for a = s^(n1/n2), b' = b·s^(n1/n3).
#[allow(clippy::too_many_arguments)]
pub(super) fn library_curve(
    m: u32,
    n: [f64; 3],
    b: f64,
    scale: f64,
    rotation: f64,
    functions: FunctionPair,
    modulation: Modulation,
    turns: Option<f64>,
) -> Result<Superformula, Error> {
    let mut params = SuperformulaParams::new(Symmetry::integer(m as u64), n[0], n[1], n[2]);
    params.a = scale.powf(n[0] / n[1]);
    params.b = b * scale.powf(n[0] / n[2]);
    params.alpha = -(m as f64) * rotation / 4.0;
    params.beta = params.alpha;
    params.functions = functions;
    params.modulation = modulation;
    params.turns = turns;
    Superformula::new(params)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The residual's gradient against central differences in every parameter, for an odd
    /// (tied) and an even m, at points all around the centre. A gradient wrong by a factor in
    /// one column still converges, slowly: this is what catches it.
    #[test]
    fn the_residual_gradient_matches_differences() {
        let pairs = [FunctionPair::CosSin, FunctionPair::Jacobi { modulus: 0.8 }, FunctionPair::Supercircle { n: 0.7 }];
        for ((m, x), functions) in [
            (5, [0.1, -0.2, 0.3, 0.2, 0.0, 0.7, 1.9, 1.9]),
            (4, [-0.3, 0.1, -0.4, -0.1, 0.4, 0.2, 1.1, 2.3]),
            (2, [0.0, 0.05, 1.3, 0.5, -0.2, 1.6, 2.5, 2.2]),
        ]
        .into_iter()
        .flat_map(|c| pairs.map(|f| (c, f)))
        {
            let model = Model::new(m, functions);
            for k in 0..24 {
                let phi = TAU * (k as f64 + 0.37) / 24.0;
                let p = Point2::new(x[0] + 1.3 * phi.cos(), x[1] + 0.8 * phi.sin());
                let (_, grad) = residual(&model, &x, &shape_of(&x), &p).unwrap();
                for j in 0..P {
                    if model.tied && (j == 4 || j == 7) {
                        assert_eq!(grad[j], 0.0);
                        continue;
                    }
                    let at = |h: f64| {
                        let mut y = x;
                        y[j] += h;
                        if model.tied && j == 6 {
                            y[7] = y[6];
                        }
                        residual(&model, &y, &shape_of(&y), &p).unwrap().0
                    };
                    let h = 1e-6;
                    let numeric = (at(h) - at(-h)) / (2.0 * h);
                    assert!(
                        (grad[j] - numeric).abs() < 1e-6 * (1.0 + numeric.abs()),
                        "m {m} {functions:?} φ {phi:.3} ∂/∂x{j}: {} vs {numeric}",
                        grad[j]
                    );
                }
            }
        }
    }
}
