//! Fitting a spiral superformula to an outline traced in order: a shell's whorl, a horn, a
//! coiled tendril — the spirals the Gielis seed names among the factors f(φ) of Eq. (4),
//! "based on observations in botany".
//!
//! Model: about its pole c, the outline's polar angle unwrapped along the trace (it keeps
//! growing through the turns) is φ, and a point lies on ρ = s·f(φ)·R(φ − θ), with f = e^(gφ/2π)
//! (logarithmic: ×e^g per turn) or 1 + gφ/2π (Archimedean: +g·s per turn), and R the closed
//! fit's superformula (integer m, b, n1, n2, n3, the pair of the options) for a section that is
//! not round. The residual is the closed fit's, ln ρ − ln(s·f·R). φ is measured so that the
//! trace runs counter-clockwise from φ₀ ∈ [0, 2π): the library's curve over [0, φ_end] is then
//! this one, of which the outline spans [φ₀, φ_end] ([`OutlineFit::angles`]).
//!
//! Method: the pole by a grid search over the outline's bounding box — about its own pole a
//! spiral is a straight line in (φ, ln ρ) (in (φ, ρ) for the Archimedean), about any other point
//! it wobbles once a turn — refined on finer grids; the symmetry candidates from the harmonics
//! per turn of what that line leaves, each fitted by Levenberg–Marquardt from several starts and
//! ranked by BIC with the closed fit's penalty on m; the best refined on every point with the
//! closed fit's robust weights. Deterministic.

use super::lm::{descend, Normal};
use super::outline::{bound_shape, converge_and_rank, finite_row, library_curve, reweighted, shape_of, summarise, Model, Shape};
use super::{OutlineFit, OutlineOptions};
use crate::curve::{FunctionPair, Modulation};
use crate::Error;
use nalgebra::{Point2, Vector2};
use std::f64::consts::{PI, TAU};

/// Parameters [cx, cy, θ, ln s, ln b, ln n1, ln n2, ln n3, g].
const N: usize = 9;
type Params = [f64; N];

/// The spiral factor f(φ) of a spiral outline fit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spiral {
    /// f = e^(gφ/2π): the radius grows by the factor e^g a turn (shells, horns, cochleae).
    Logarithmic,
    /// f = 1 + gφ/2π: the radius grows by g·s a turn (a coiled tendril, a rolled sheet).
    Archimedean,
}

impl Spiral {
    /// (ln f, ∂ln f/∂φ, ∂ln f/∂g) at φ, or `None` where f ≤ 0.
    #[inline]
    fn log_factor(self, g: f64, phi: f64) -> Option<(f64, f64, f64)> {
        let turns = phi / TAU;
        match self {
            Spiral::Logarithmic => Some((g * turns, g / TAU, turns)),
            Spiral::Archimedean => {
                let f = 1.0 + g * turns;
                (f > 0.0).then(|| (f.ln(), g / TAU / f, turns / f))
            }
        }
    }

    fn modulation(self, growth: f64) -> Modulation {
        match self {
            Spiral::Logarithmic => Modulation::Logarithmic { growth },
            Spiral::Archimedean => Modulation::Archimedean { growth },
        }
    }
}

/// (a + π) mod 2π − π.
fn wrapped(a: f64) -> f64 {
    (a + PI).rem_euclid(TAU) - PI
}

/// The polar angles of the points (in order) about `centre`, unwrapped along the trace, the
/// first taken within π of `base` (so they move continuously with the centre). Each is
/// unwrapped from the last point not `off` the trace (`off` may be empty: none): a stray point
/// half a turn away from its neighbours would otherwise add or drop a whole turn after it.
fn unwrapped_angles(points: &[Point2<f64>], centre: &Point2<f64>, base: f64, off: &[bool]) -> Vec<f64> {
    let mut angles = Vec::with_capacity(points.len());
    let (mut previous, mut phi) = (base, base);
    for (i, p) in points.iter().enumerate() {
        let d = p - centre;
        let a = d.y.atan2(d.x);
        let here = phi + wrapped(a - previous);
        if !off.get(i).copied().unwrap_or(false) {
            (previous, phi) = (a, here);
        }
        angles.push(here);
    }
    angles
}

/// Residual ln ρ − ln s − ln f(φ) − ln R(φ − θ) of point `p` at unwrapped angle `phi`, and its
/// gradient.
#[inline]
fn residual(model: &Model, spiral: Spiral, x: &Params, shape: &Shape, p: &Point2<f64>, phi: f64) -> Option<(f64, Params)> {
    let d = p - Point2::new(x[0], x[1]);
    let rho2 = d.norm_squared();
    if rho2 == 0.0 {
        return None;
    }
    let (ln_r, g) = model.log_radius(phi - x[2], shape.b, shape.n);
    let (ln_f, df_dphi, df_dg) = spiral.log_factor(x[8], phi)?;
    let mut grad = [0.0, 0.0, g[0], -1.0, -g[1], -g[2], -g[3], -g[4], -df_dg];
    if model.tied {
        grad[6] += grad[7];
        grad[7] = 0.0;
        grad[4] = 0.0;
    }
    // ∂φ/∂c = (dy, −dx)/ρ², ∂ln ρ/∂c = −d/ρ²; φ moves both R and f.
    let d_phi = g[0] + df_dphi;
    grad[0] = (-d.x - d_phi * d.y) / rho2;
    grad[1] = (-d.y + d_phi * d.x) / rho2;
    finite_row(0.5 * rho2.ln() - x[3] - ln_f - ln_r, grad)
}

/// What a spiral descent fits: the kind, the points in order, the angle the first one's is
/// taken near (see [`unwrapped_angles`]) and the box the pole must stay in.
struct Trace<'a> {
    spiral: Spiral,
    points: &'a [Point2<f64>],
    /// The points off the trace (see [`off_the_trace`]).
    off: &'a [bool],
    base: f64,
    bounds: (Point2<f64>, Point2<f64>),
}

/// Weighted Levenberg–Marquardt on the spiral residuals; (parameters, weighted cost).
fn minimise(model: &Model, trace: &Trace, start: Params, weights: &[f64], iterations: usize) -> (Params, f64) {
    let Trace { spiral, points, off, base, bounds: (lo, hi) } = *trace;
    let normal = |x: &Params| {
        let mut normal = Normal::<N>::zero();
        let shape = shape_of(x);
        let angles = unwrapped_angles(points, &Point2::new(x[0], x[1]), base, off);
        for ((p, &w), &phi) in points.iter().zip(weights).zip(&angles).filter(|s| *s.0 .1 > 0.0) {
            match residual(model, spiral, x, &shape, p, phi) {
                Some((r, g)) => normal.add(w, r, &g),
                None => normal.cost += w * 1e6,
            }
        }
        normal.mirror();
        normal
    };
    let stepped = |x: &Params, step: &Params| {
        let mut x: Params = std::array::from_fn(|k| x[k] + step[k]);
        bound_shape(&mut x, model.tied);
        x[8] = x[8].clamp(-GROWTH_BOUND, GROWTH_BOUND);
        // The pole lies within the trace's box (it is inside the first whorl): a pole that left
        // it would explain the trace as a flat arc seen from afar.
        x[0] = x[0].clamp(lo.x, hi.x);
        x[1] = x[1].clamp(lo.y, hi.y);
        x
    };
    let (x, cost, _) = descend(start, normal, stepped, iterations, 1e-10);
    (x, cost)
}

/// Largest |g|: e^50 a turn (logarithmic), 50 radii a turn (Archimedean) — past any shell.
const GROWTH_BOUND: f64 = 50.0;

/// The straight line y = a + b·φ through (φ, y) by least squares, and the RMS of what it leaves.
fn line(phi: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let n = phi.len() as f64;
    let (mp, my) = (phi.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut spp, mut spy) = (0.0, 0.0);
    for (p, v) in phi.iter().zip(y) {
        spp += (p - mp) * (p - mp);
        spy += (p - mp) * (v - my);
    }
    let b = if spp > 0.0 { spy / spp } else { 0.0 };
    let a = my - b * mp;
    let rms = (phi.iter().zip(y).map(|(p, v)| (v - a - b * p).powi(2)).sum::<f64>() / n).sqrt();
    (a, b, rms)
}

/// What the spiral's line is fitted to: ln ρ (logarithmic) or ρ over the mean ρ (Archimedean,
/// so scores compare across poles).
fn line_ordinates(spiral: Spiral, rho: &[f64]) -> Vec<f64> {
    match spiral {
        Spiral::Logarithmic => rho.iter().map(|r| r.ln()).collect(),
        Spiral::Archimedean => {
            let mean = rho.iter().sum::<f64>() / rho.len() as f64;
            rho.iter().map(|r| r / mean).collect()
        }
    }
}

/// How closely the points are a spiral about `pole`: the RMS of what is left of ln ρ after a
/// parabola in φ (the line of a logarithmic spiral, near enough the logarithm of an
/// Archimedean's) and the harmonics 2 to 8 per turn (a section's lobes: about its own pole that
/// is all there is; about any other point the trace wobbles once a turn, which nothing here
/// absorbs). Infinite when the trace does not turn a half turn about the pole.
fn pole_score(points: &[Point2<f64>], pole: &Point2<f64>) -> f64 {
    const TERMS: usize = 17;
    let d0 = points[0] - pole;
    let angles = unwrapped_angles(points, pole, d0.y.atan2(d0.x), &[]);
    let (first, last) = (angles[0], angles[angles.len() - 1]);
    if (last - first).abs() < PI {
        return f64::INFINITY;
    }
    let ordinates: Vec<f64> = points.iter().map(|p| (p - pole).norm().max(f64::MIN_POSITIVE).ln()).collect();
    let mean = ordinates.iter().sum::<f64>() / ordinates.len() as f64;
    let mut normal = Normal::<TERMS>::zero();
    for (&phi, y) in angles.iter().zip(&ordinates) {
        let mut basis = [0.0; TERMS];
        basis[0] = 1.0;
        let t = (phi - first) / (last - first);
        basis[1] = t;
        basis[2] = t * t;
        for k in 2..=8 {
            let (s, c) = (k as f64 * phi).sin_cos();
            basis[2 * k - 1] = c;
            basis[2 * k] = s;
        }
        normal.add(1.0, y - mean, &basis);
    }
    normal.mirror();
    match normal.step(0.0) {
        // Σ y² − cᵀJᵀy with the least-squares coefficients c = −step.
        Some(step) => {
            ((normal.cost + step.iter().zip(normal.jtr.iter()).map(|(a, b)| a * b).sum::<f64>()).max(0.0) / angles.len() as f64).sqrt()
        }
        None => f64::INFINITY,
    }
}

/// The pole, scored by [`pole_score`] on at most 256 points spread along the trace: the best
/// point of two 16 × 16 grids — over the trace's box, and over the box of the tenth of the trace
/// at its tighter end (a fast-growing spiral's inner whorl, around its pole, can be smaller than
/// a cell of the first) — refined twice on 9 × 9 grids a cell and a half across.
fn find_pole(points: &[Point2<f64>]) -> Option<Point2<f64>> {
    let step = points.len().div_ceil(256);
    let sample: Vec<Point2<f64>> = points.iter().step_by(step).copied().collect();
    let bounds = |p: &[Point2<f64>]| p.iter().fold((p[0], p[0]), |(lo, hi), q| (lo.inf(q), hi.sup(q)));
    let best_of = |centre: Point2<f64>, half: Vector2<f64>, cells: usize| {
        let mut best: Option<(f64, Point2<f64>)> = None;
        for i in 0..cells {
            for j in 0..cells {
                let t = |k: usize| 2.0 * (k as f64 + 0.5) / cells as f64 - 1.0;
                let pole = centre + Vector2::new(half.x * t(i), half.y * t(j));
                let score = pole_score(&sample, &pole);
                if score.is_finite() && best.is_none_or(|b| score < b.0) {
                    best = Some((score, pole));
                }
            }
        }
        best
    };
    let tenth = (points.len() / 10).max(2);
    let ends = [bounds(&points[..tenth]), bounds(&points[points.len() - tenth..])];
    let (inner_lo, inner_hi) = if (ends[0].1 - ends[0].0).norm() < (ends[1].1 - ends[1].0).norm() { ends[0] } else { ends[1] };
    let (lo, hi) = bounds(&sample);
    let boxes =
        [((lo.coords + hi.coords) / 2.0, (hi - lo) / 2.0), ((inner_lo.coords + inner_hi.coords) / 2.0, (inner_hi - inner_lo) * 1.5)];
    let (_, mut pole, mut half) = boxes
        .iter()
        .filter_map(|&(centre, half)| best_of(Point2::from(centre), half, 16).map(|(score, pole)| (score, pole, half / 16.0)))
        .min_by(|a, b| a.0.total_cmp(&b.0))?;
    for _ in 0..2 {
        pole = best_of(pole, half * 1.5, 9).map_or(pole, |b| b.1);
        half /= 6.0;
    }
    Some(pole)
}

/// Which points step off the trace: both their steps, from the point before and to the point
/// after, are longer than four times the median step of the 16 about them (an end point's one
/// step). Only these can be outliers — the closed fit's test of nearness to the other points
/// would keep a stray that lands on another whorl, where it is near points of the outline but a
/// turn away along it. (Two strays in a row are both off: each is far from its other neighbour.)
fn off_the_trace(points: &[Point2<f64>]) -> Vec<bool> {
    let steps: Vec<f64> = points.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let local_median = |i: usize| {
        let mut near: Vec<f64> = steps[i.saturating_sub(8)..(i + 8).min(steps.len())].to_vec();
        near.sort_by(f64::total_cmp);
        near[near.len() / 2]
    };
    (0..points.len())
        .map(|i| {
            let before = i.checked_sub(1).map(|j| steps[j]);
            let after = steps.get(i).copied();
            let shortest = before.into_iter().chain(after).fold(f64::INFINITY, f64::min);
            shortest > 4.0 * local_median(i.min(steps.len() - 1))
        })
        .collect()
}

/// Fits a spiral to outline points in order along it (called by [`super::fit_outline`] with
/// [`OutlineOptions::spiral`] set, after its checks of the points).
pub(super) fn fit_spiral(points: &[Point2<f64>], options: &OutlineOptions, spiral: Spiral) -> Result<OutlineFit, Error> {
    let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let size = (hi - lo).norm();
    let mut steps: Vec<f64> = points.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    steps.sort_by(f64::total_cmp);
    if steps[steps.len() / 2] > 0.05 * size {
        return Err(Error::InvalidInput(
            "a spiral fit needs the points in order along the outline (consecutive points are far apart here)".into(),
        ));
    }
    // Points off the trace (candidate outliers) sit out the pole search and the starts.
    let off = off_the_trace(points);
    let on_trace = |points: &[Point2<f64>], off: &[bool]| -> Vec<Point2<f64>> {
        points.iter().zip(off).filter(|(_, &o)| !o).map(|(p, _)| *p).collect()
    };
    let trace = on_trace(points, &off);
    if trace.len() < 8 {
        return Err(not_a_spiral());
    }
    let pole = find_pole(&trace).ok_or_else(not_a_spiral)?;
    // Counter-clockwise from φ₀ ∈ [0, 2π).
    let d0 = trace[0] - pole;
    let angles = unwrapped_angles(&trace, &pole, d0.y.atan2(d0.x), &[]);
    let (mut ordered, mut off) = (points.to_vec(), off);
    if angles[angles.len() - 1] < angles[0] {
        ordered.reverse();
        off.reverse();
    }
    let points = &ordered[..];
    let d0 = points[0] - pole;
    let base = d0.y.atan2(d0.x).rem_euclid(TAU);
    let all_angles = unwrapped_angles(points, &pole, base, &off);
    let angles: Vec<f64> = all_angles.iter().zip(&off).filter(|(_, &o)| !o).map(|(a, _)| *a).collect();
    let rho: Vec<f64> = on_trace(points, &off).iter().map(|p| (p - pole).norm().max(f64::MIN_POSITIVE)).collect();
    let mean_rho = rho.iter().sum::<f64>() / rho.len() as f64;
    let (a, b, _) = line(&angles, &line_ordinates(spiral, &rho));
    let (ln_scale, growth) = match spiral {
        Spiral::Logarithmic => (a, TAU * b),
        // ρ/ρ̄ = a + bφ: s = a·ρ̄, g = 2πb/a (an a near 0 — a spiral from its pole — kept off 0).
        Spiral::Archimedean => {
            let a = a.max(0.05);
            ((a * mean_rho).ln(), TAU * b / a)
        }
    };
    let growth = growth.clamp(-GROWTH_BOUND, GROWTH_BOUND);
    // Harmonics per turn of what the spiral leaves (trapezoid weights: the points need not be
    // evenly spread in angle).
    let left: Vec<f64> =
        angles.iter().zip(&rho).map(|(&phi, r)| r.ln() - ln_scale - spiral.log_factor(growth, phi).map_or(0.0, |f| f.0)).collect();
    let harmonic = |k: u32| {
        let (mut re, mut im) = (0.0, 0.0);
        for i in 0..angles.len() {
            let w = (angles[(i + 1).min(angles.len() - 1)] - angles[i.saturating_sub(1)]) / 2.0;
            let (s, c) = (k as f64 * angles[i]).sin_cos();
            re += w * left[i] * c;
            im += w * left[i] * s;
        }
        (re.hypot(im), im.atan2(re))
    };
    let mut strengths: Vec<(u32, f64, f64)> = (2..=options.max_m.max(2))
        .map(|k| {
            let (magnitude, phase) = harmonic(k);
            (k, magnitude, phase)
        })
        .collect();
    strengths.sort_by(|x, y| y.1.total_cmp(&x.1));
    let mut candidates: Vec<(u32, f64)> = vec![(4, 0.0)];
    for &(k, _, phase) in strengths.iter().take(3) {
        for m in [k, 2 * k] {
            let closes = m % 2 == 0 || options.functions.swaps_at_quarter();
            if closes && m <= options.max_m && !candidates.iter().any(|c| c.0 == m) {
                candidates.push((m, phase / k as f64));
            }
        }
    }
    let descent = Trace { spiral, points, off: &off, base, bounds: (lo, hi) };
    let unit: Vec<f64> = off.iter().map(|&o| if o { 0.0 } else { 1.0 }).collect();
    let started: Vec<(u32, Params, f64)> = candidates
        .iter()
        .map(|&(m, theta)| {
            let model = Model::new(m, options.functions);
            let rotations = if options.functions.swaps_at_quarter() { 2 } else { 4 };
            let mut best: Option<(Params, f64)> = None;
            for rotation in (0..rotations).map(|k| theta + k as f64 * PI / model.m) {
                for n in [[2.0f64, 2.0, 2.0], [1.0, 4.0, 4.0], [4.0, 10.0, 10.0]] {
                    let start = [pole.x, pole.y, rotation, ln_scale, 0.0, n[0].ln(), n[1].ln(), n[2].ln(), growth];
                    let (x, cost) = minimise(&model, &descent, start, &unit, 14);
                    if best.as_ref().is_none_or(|b| cost < b.1) {
                        best = Some((x, cost));
                    }
                }
            }
            let (x, cost) = best.expect("starts");
            (m, x, cost)
        })
        .collect();
    let ranked = converge_and_rank(started, points.len() as f64, options.m_penalty, |m, x| {
        minimise(&Model::new(m, options.functions), &descent, x, &unit, 40)
    });
    let candidates: Vec<(u32, f64)> = ranked.iter().map(|(m, bic, _)| (*m, *bic)).collect();
    // The best candidate refined; when it cannot be (its residual too large, its curve beyond
    // what the library's numbers hold — a near-circle section whose m is any, fitted with
    // exponents in the thousands), the next, up to three.
    let mut first_error = None;
    for &(m, _, coarse) in ranked.iter().take(3) {
        match refine(&descent, options.functions, m, coarse) {
            Ok(fit) => return Ok(OutlineFit { candidates, ..fit }),
            Err(e) => {
                first_error.get_or_insert(e);
            }
        }
    }
    Err(first_error.expect("at least one candidate"))
}

/// The robust refinement of candidate `m` from its converged `coarse` parameters, and the fit.
fn refine(descent: &Trace, functions: FunctionPair, m: u32, coarse: Params) -> Result<OutlineFit, Error> {
    let Trace { spiral, points, off, base, .. } = *descent;
    let model = Model::new(m, functions);
    let (x, weights) = reweighted(
        coarse,
        off,
        |x, weights, iterations| minimise(&model, descent, x, weights, iterations).0,
        |x| {
            let shape = shape_of(x);
            let angles = unwrapped_angles(points, &Point2::new(x[0], x[1]), base, off);
            points
                .iter()
                .zip(&angles)
                .map(|(p, &phi)| residual(&model, spiral, x, &shape, p, phi).map_or(f64::INFINITY, |r| r.0.abs()))
                .collect()
        },
    );
    let centre = Point2::new(x[0], x[1]);
    let angles = unwrapped_angles(points, &centre, base, off);
    let period = if model.tied { TAU / model.m } else { 2.0 * TAU / model.m };
    let (rotation, scale, b, growth) = (x[2].rem_euclid(period), x[3].exp(), x[4].exp(), x[8]);
    let n = [x[5].exp(), x[6].exp(), x[7].exp()];
    let radius = |phi: f64| spiral.log_factor(growth, phi).map_or(0.0, |f| scale * (f.0 + model.log_radius(phi - rotation, b, n).0).exp());
    let radial: Vec<(f64, f64, bool)> = points
        .iter()
        .zip(&angles)
        .zip(&weights)
        .map(|((p, &phi), &w)| {
            let rho = (p - centre).norm();
            (rho, rho - radius(phi), w >= 0.5)
        })
        .collect();
    let kind = if spiral == Spiral::Logarithmic { "a logarithmic" } else { "an Archimedean" };
    let figures =
        summarise(&radial, |percent| format!("the outline does not follow {kind} spiral (residual {percent:.0} % of its radius)"))?;
    // The ends of the trace: its first and last inliers (a stray between two points can lie
    // beyond where the trace ends).
    let mut inlier_angles = angles.iter().zip(&weights).filter(|(_, &w)| w >= 0.5).map(|(a, _)| *a);
    let first = inlier_angles.next().ok_or_else(not_a_spiral)?;
    let mut span = [first, inlier_angles.next_back().unwrap_or(first)];
    if span[1] - span[0] < PI {
        return Err(not_a_spiral());
    }
    // The pole moved during the fit: the first angle may have left [0, 2π). Whole turns j added
    // to φ leave R, and f(φ − 2πj) is f(φ) with another s and g.
    // (A start at −1e-9 rad is taken as 0, not as a whole turn on.)
    let turns = -((span[0] + 1e-9) / TAU).floor();
    let (scale, growth) = match spiral {
        Spiral::Logarithmic => (scale * (-growth * turns).exp(), growth),
        Spiral::Archimedean => {
            let at_zero = 1.0 - growth * turns;
            if at_zero <= 0.0 {
                return Err(Error::InvalidInput(
                    "the fitted Archimedean spiral passes its pole before the outline starts: the library's curve cannot begin there"
                        .into(),
                ));
            }
            (scale * at_zero, growth / at_zero)
        }
    };
    span = span.map(|a| (a + TAU * turns).max(0.0));
    Ok(OutlineFit {
        superformula: library_curve(m, n, b, scale, rotation, functions, spiral.modulation(growth), Some(span[1] / TAU)).map_err(|e| {
            Error::InvalidInput(format!(
                "the fitted spiral is beyond what the library's curve holds ({e}): its size goes into a = s^(n1/n2) and b, which must lie in (0, 1e12]; rescale the outline's units"
            ))
        })?,
        m,
        fold: m,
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
        spiral: Some((spiral, growth)),
        cpoints: None,
        rose: None,
        angles: span,
        candidates: Vec::new(),
    })
}

/// The refusal of an outline that does not wind about any point.
fn not_a_spiral() -> Error {
    Error::InvalidInput("the outline does not turn half a turn about any point: it is not a spiral".into())
}
