//! Roses: an outline fitted with the rhodonea factor (Gielis seed Eq. 4 with f = cos(kφ + δ)),
//! ρ(t) = s·cos(k(t − θ))·R(t − θ_R) at the points ρ(t)·(cos t, sin t), k = p/q, R the
//! superformula of symmetry m about the same centre (m = 0: R = 1, the classical rose).
//!
//! A rose passes through its centre and ρ changes sign: a point at polar angle φ and radius ρ
//! about the centre lies on the curve at t = φ + πj for one of the 2q half-turns j of the
//! curve's q turns (j odd on the negative branch, where ρ(t) = −ρ). Neither the closed fit's
//! log-radius (no meaning where ρ → 0) nor a radial residual (near the centre the petals are
//! almost radial, so a point just beside one is far from it along its ray) will do: the
//! residual is the signed distance from the point's foot point on the curve, found by
//! Gauss–Newton on t from the likeliest rays' t — afresh every fourth LM evaluation, else from
//! the last foot point (so a point may move to another petal as the curve moves).
//!
//! One-sided, a rose of many petals (k = 10/3 has twenty) passes near any point; candidates are
//! therefore ranked by a two-sided score (see [`two_sided_cost`]) with BIC and a penalty on
//! p + q + m. Method, in coordinates about the centroid scaled to unit RMS radius (so every
//! figure is relative): (1) every k = p/q with q ≤ 3 and k ≤ [`MAX_K`] whose rose has at least
//! two-fold symmetry (k = 1 is a circle through its centre) is screened with R = 1 — its
//! rotation by a radial grid, then scored both ways on a sampled curve — about the centroid and
//! about where the points crowd (the petals meet at the centre; a gap moves the centroid);
//! (2) the best five are fitted (centre, θ, s) on a subsample, the best two on every point (the
//! second only when close); (3) for each, the symmetry m of R is sought in the harmonics of
//! ln R = ln(ρ/(s·cos k(t − θ))) along t (as the closed fit finds m in ln ρ), each candidate m
//! from four starts on the subsample, the best two on every point; (4) every (k, m) is ranked,
//! and the best refined on every point with the closed fit's robust weights.

use super::lm::{descend, Normal};
use super::outline::{
    bound_shape, finite_row, isolated_points, library_curve, reweighted, shape_of, summarise, Model, Shape, EXPONENT_BOUNDS,
};
use super::{OutlineFit, OutlineOptions};
use crate::curve::{FunctionPair, Modulation, Symmetry};
use crate::math::gcd;
use crate::Error;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{Point2, Vector2};
use std::f64::consts::{PI, TAU};

/// Parameters [cx, cy, θ, ln s, ln b, ln n1, ln n2, ln n3, θ_R]: the rose's rotation θ, R's θ_R.
const P: usize = 9;
type Params = [f64; P];

/// The largest petal number k searched.
pub const MAX_K: u64 = 12;

/// The largest denominator q of k = p/q searched: a rose of k = p/q takes q turns to close.
pub const MAX_Q: u64 = 3;

/// A rose's petal number k = p/q and R's symmetry (m = 0: R = 1).
#[derive(Clone, Copy, Debug)]
struct Rose {
    p: u64,
    q: u64,
    model: Model,
}

impl Rose {
    fn k(&self) -> f64 {
        self.p as f64 / self.q as f64
    }

    /// The rose's rotational symmetry: p petals when p·q is odd, else 2p.
    fn fold(&self) -> u64 {
        if self.p * self.q % 2 == 1 {
            self.p
        } else {
            2 * self.p
        }
    }

    /// Free parameters: centre, θ and s; with R also θ_R and its shape (two tied for odd m).
    fn free(&self) -> f64 {
        match self.model.m as u32 {
            0 => 4.0,
            m if m % 2 == 1 => 7.0,
            _ => 9.0,
        }
    }

    /// The BIC complexity besides the free parameters: the penalty per unit of p + q + m.
    fn complexity(&self) -> f64 {
        (self.p + self.q) as f64 + self.model.m
    }
}

/// The factors of ρ(t) = s·cos k(t − θ)·R(t − θ_R): sin and cos of k(t − θ), R, and R's
/// derivatives as [`Model::log_radius`] gives them (R = 1 for m = 0).
struct Factors {
    sin_k: f64,
    cos_k: f64,
    r: f64,
    g: [f64; 5],
}

#[inline]
fn factors(rose: &Rose, x: &Params, shape: &Shape, t: f64) -> Factors {
    let (sin_k, cos_k) = (rose.k() * (t - x[2])).sin_cos();
    let (r, g) = if rose.model.m == 0.0 {
        (1.0, [0.0; 5])
    } else {
        let (ln_r, g) = rose.model.log_radius(t - x[8], shape.b, shape.n);
        (ln_r.exp(), g)
    };
    Factors { sin_k, cos_k, r, g }
}

/// The ray's parameter t = φ + πj nearest in radius a point at polar (ρ, φ) about the centre,
/// and the rose's factor cos k(t − θ) there, signed for the branch ((−1)^j).
fn nearest_branch(rose: &Rose, x: &Params, shape: &Shape, rho: f64, phi: f64) -> (f64, f64) {
    let s = x[3].exp();
    let mut best = (f64::INFINITY, (phi, 0.0));
    for j in 0..2 * rose.q {
        let t = phi + PI * j as f64;
        let f = factors(rose, x, shape, t);
        let signed = if j % 2 == 0 { f.cos_k } else { -f.cos_k };
        let e = (rho - s * signed * f.r).abs();
        if e < best.0 {
            best = (e, (t, signed));
        }
    }
    best.1
}

/// ρ(t) and ∂ρ/∂t.
#[inline]
fn value_at(rose: &Rose, x: &Params, shape: &Shape, t: f64) -> (f64, f64) {
    let (k, s) = (rose.k(), x[3].exp());
    let f = factors(rose, x, shape, t);
    let value = s * f.cos_k * f.r;
    (value, -k * s * f.sin_k * f.r + value * f.g[0])
}

/// ∂ρ(t)/∂x at fixed t (0 for the centre's two), tied for odd m.
fn value_gradient(rose: &Rose, x: &Params, shape: &Shape, t: f64) -> Params {
    let (k, s) = (rose.k(), x[3].exp());
    let Factors { sin_k, cos_k, r, g } = factors(rose, x, shape, t);
    let value = s * cos_k * r;
    let mut d_x = [0.0; P];
    d_x[2] = k * s * sin_k * r;
    d_x[3] = value;
    for (slot, dg) in d_x[4..8].iter_mut().zip(&g[1..]) {
        *slot = value * dg;
    }
    d_x[8] = -value * g[0];
    if rose.model.tied {
        d_x[6] += d_x[7];
        d_x[7] = 0.0;
        d_x[4] = 0.0;
    }
    d_x
}

/// The curve's parameter t nearest the point `d` (about the centre): from the two likeliest of
/// the 2q rays' parameters t = φ + πj — the least radial error, and the least distance from
/// the curve's tangent there — Gauss–Newton steps on (C(t) − d)·C′(t) = 0 (at most eight, to 1e-12) each, the
/// closer kept. (t, C(t) − d's signed distance along the curve's normal, the unit normal.)
fn foot_point(rose: &Rose, x: &Params, shape: &Shape, d: &Vector2<f64>, start: Option<f64>) -> (f64, f64, Vector2<f64>) {
    let step = 0.25 / rose.k().max(1.0);
    if let Some(t) = start {
        return descend_to_foot(rose, x, shape, d, t, step);
    }
    let (rho, phi) = (d.norm(), d.y.atan2(d.x));
    let (mut radial, mut tangent) = ((f64::INFINITY, phi), (f64::INFINITY, phi));
    for j in 0..2 * rose.q {
        let t = phi + PI * j as f64;
        let (value, d_t) = value_at(rose, x, shape, t);
        let e = rho - if j % 2 == 0 { value } else { -value };
        let to_tangent = e.abs() * value.abs() / value.hypot(d_t).max(f64::MIN_POSITIVE);
        if e.abs() < radial.0 {
            radial = (e.abs(), t);
        }
        if to_tangent < tangent.0 {
            tangent = (to_tangent, t);
        }
    }
    let first = descend_to_foot(rose, x, shape, d, radial.1, step);
    if tangent.1 == radial.1 {
        return first;
    }
    let second = descend_to_foot(rose, x, shape, d, tangent.1, step);
    if second.1.abs() < first.1.abs() {
        second
    } else {
        first
    }
}

/// Gauss–Newton on (C(t) − d)·C′(t) = 0 from `t`, steps of at most `step` (see [`foot_point`]).
fn descend_to_foot(rose: &Rose, x: &Params, shape: &Shape, d: &Vector2<f64>, mut t: f64, step: f64) -> (f64, f64, Vector2<f64>) {
    // C(t) and C′(t) about the centre.
    let curve = |t: f64| {
        let (value, d_t) = value_at(rose, x, shape, t);
        let ray = Vector2::new(t.cos(), t.sin());
        (ray * value, ray * d_t + Vector2::new(-ray.y, ray.x) * value)
    };
    for _ in 0..8 {
        let (c, dc) = curve(t);
        let delta = ((c - d).dot(&dc) / dc.norm_squared().max(f64::MIN_POSITIVE)).clamp(-step, step);
        t -= delta;
        if delta.abs() < 1e-12 {
            break;
        }
    }
    let (c, dc) = curve(t);
    let normal = Vector2::new(dc.y, -dc.x) / dc.norm();
    (t, (d - c).dot(&normal), normal)
}

/// The residual of point `p` — its signed distance from the curve at its foot point t — and
/// the residual's gradient in the parameters: at the foot point ∂/∂t vanishes (the distance is
/// least there), so ∂r/∂x = −n·∂C/∂x at fixed t, n the unit normal.
fn residual(rose: &Rose, x: &Params, shape: &Shape, p: &Point2<f64>) -> Option<(f64, Params)> {
    residual_from(rose, x, shape, p, None).map(|r| (r.0, r.1))
}

/// [`residual`] with the foot point sought from `start` only (when given), and the foot
/// point's t.
fn residual_from(rose: &Rose, x: &Params, shape: &Shape, p: &Point2<f64>, start: Option<f64>) -> Option<(f64, Params, f64)> {
    let d = p - Point2::new(x[0], x[1]);
    if d.norm_squared() == 0.0 {
        // The curve passes through its centre: a point there is on it.
        return Some((0.0, [0.0; P], 0.0));
    }
    let (t, r, normal) = foot_point(rose, x, shape, &d, start);
    let along_ray = normal.dot(&Vector2::new(t.cos(), t.sin()));
    let mut grad = value_gradient(rose, x, shape, t).map(|g| -along_ray * g);
    grad[0] = -normal.x;
    grad[1] = -normal.y;
    finite_row(r, grad).map(|(r, g)| (r, g, t))
}

/// Weighted Levenberg–Marquardt on the rose residuals; (parameters, weighted cost).
///
/// Between steps a point's foot point moves little: every fourth evaluation seeks it afresh
/// (from the 2q rays), the others from where it was (a third of the time), so a point that
/// changes petal as the curve moves is reassigned within four evaluations.
fn minimise(rose: &Rose, start: Params, points: &[Point2<f64>], weights: &[f64], iterations: usize) -> (Params, f64) {
    let feet = std::cell::RefCell::new(vec![None; points.len()]);
    let evaluations = std::cell::Cell::new(0usize);
    let normal = |x: &Params| {
        let mut normal = Normal::<P>::zero();
        let shape = shape_of(x);
        let afresh = evaluations.get() % 4 == 0;
        evaluations.set(evaluations.get() + 1);
        let mut feet = feet.borrow_mut();
        for ((p, &w), foot) in points.iter().zip(weights).zip(feet.iter_mut()).filter(|s| *s.0 .1 > 0.0) {
            match residual_from(rose, x, &shape, p, if afresh { None } else { *foot }) {
                Some((r, g, t)) => {
                    normal.add(w, r, &g);
                    *foot = Some(t);
                }
                None => normal.cost += w * 1e6,
            }
        }
        normal.mirror();
        normal
    };
    let stepped = |x: &Params, step: &Params| {
        let mut x: Params = std::array::from_fn(|k| x[k] + step[k]);
        bound_shape(&mut x, rose.model.tied);
        x
    };
    let (x, cost, _) = descend(start, normal, stepped, iterations, 1e-10);
    (x, cost)
}

/// BIC of a fit of cost `cost` (squared residuals relative to the outline's RMS radius) to
/// `n` points, costs per point below `floor` counted as equal (the penalty then decides).
fn bic(rose: &Rose, cost: f64, n: f64, penalty: f64, floor: f64) -> f64 {
    n * (cost / n).max(floor).ln() + (rose.free() + penalty * rose.complexity()) * n.ln()
}

/// The cost per point below which fits count as equal: a 0.1 % RMS residual, or twice what
/// the curve's distance to the nearest point costs on a perfect fit — between points h apart
/// its mean square is h²/12, so by arc length Σh³ / (12·Σh), h each point's distance to its
/// nearest neighbour (points dense where the curve is fast, as at a rose's centre, count
/// alike).
fn cost_floor(points: &[Point2<f64>], tree: &ImmutableKdTree<f64, 2>) -> f64 {
    let two = std::num::NonZero::new(2).expect("2 > 0");
    let (mut cubes, mut lengths) = (0.0, 0.0);
    for p in points {
        let h = tree.query(&[p.x, p.y]).nearest_n::<SquaredEuclidean<f64>>(two).execute().last().map_or(0.0, |n| n.distance.sqrt());
        cubes += h * h * h;
        lengths += h;
    }
    if lengths > 0.0 {
        (2.0 * cubes / (12.0 * lengths)).max(1e-6)
    } else {
        1e-6
    }
}

/// Every k = p/q searched, p and q coprime, whose rose has at least two-fold symmetry.
fn petal_numbers() -> Vec<(u64, u64)> {
    (1..=MAX_Q).flat_map(|q| (1..=MAX_K * q).map(move |p| (p, q))).filter(|&(p, q)| gcd(p, q) == 1 && !(p == 1 && q % 2 == 1)).collect()
}

/// The rotation θ of the pure rose (R = 1, size `s`) that fits the points best, and its cost:
/// a grid of 24 over a period of the rose's symmetry, then three rounds of a finer grid about
/// the best (a grid step turns the petals' flanks by k·step, many times the noise), each point's
/// squared residual capped at [`CAP`] (outliers).
fn screen(rose: &Rose, polar: &[(f64, f64)], s: f64) -> (f64, f64) {
    let k = rose.k();
    let cost = |theta: f64| -> f64 {
        polar
            .iter()
            .map(|&(rho, phi)| {
                (0..2 * rose.q)
                    .map(|j| {
                        let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
                        (rho - sign * s * (k * (phi + PI * j as f64 - theta)).cos()).powi(2)
                    })
                    .fold(CAP, f64::min)
            })
            .sum()
    };
    let step = TAU / rose.fold() as f64 / 24.0;
    let mut best = (0..24).map(|g| (step * g as f64, cost(step * g as f64))).min_by(|a, b| a.1.total_cmp(&b.1)).expect("a grid");
    for round in 1..=3 {
        let h = step / 2f64.powi(2 * round - 1);
        for offset in [-2.0, -1.0, 1.0, 2.0] {
            let theta = best.0 + offset * h / 2.0;
            let c = cost(theta);
            if c < best.1 {
                best = (theta, c);
            }
        }
    }
    best
}

/// The strongest harmonics h ≥ 2 of ln R along t (mod 2π) after a pure rose fit `x`: where the
/// rose's factor is at least 0.4 of its peak, ln(ρ / (s·cos k(t − θ))) in 90 bins (medians), and
/// the harmonics of the filled bins; (h, the phase of its peak / h), strongest first.
fn harmonics(rose: &Rose, x: &Params, points: &[Point2<f64>], max_m: u32) -> Vec<(u32, f64)> {
    const BINS: usize = 90;
    let shape = shape_of(x);
    let mut binned: Vec<Vec<f64>> = vec![Vec::new(); BINS];
    let s = x[3].exp();
    for p in points {
        let d = p - Point2::new(x[0], x[1]);
        let rho = d.norm();
        let (t, cos_k) = nearest_branch(rose, x, &shape, rho, d.y.atan2(d.x));
        if cos_k > 0.4 {
            let bin = ((t.rem_euclid(TAU) / TAU * BINS as f64) as usize).min(BINS - 1);
            binned[bin].push((rho / (s * cos_k)).ln());
        }
    }
    let filled: Vec<(f64, f64)> = binned
        .iter_mut()
        .enumerate()
        .filter(|(_, b)| !b.is_empty())
        .map(|(i, b)| {
            b.sort_by(f64::total_cmp);
            (TAU * (i as f64 + 0.5) / BINS as f64, b[b.len() / 2])
        })
        .collect();
    if filled.len() < BINS / 4 {
        return Vec::new();
    }
    let mean = filled.iter().map(|f| f.1).sum::<f64>() / filled.len() as f64;
    let mut strengths: Vec<(u32, f64, f64)> = (2..=max_m)
        .map(|h| {
            let (mut a, mut b) = (0.0, 0.0);
            for &(t, v) in &filled {
                let (sin, cos) = (h as f64 * t).sin_cos();
                a += (v - mean) * cos;
                b += (v - mean) * sin;
            }
            (h, a.hypot(b), b.atan2(a) / h as f64)
        })
        .collect();
    strengths.sort_by(|a, b| b.1.total_cmp(&a.1));
    strengths.into_iter().map(|(h, _, phase)| (h, phase)).collect()
}

/// The screen's score of a pure rose (R = 1) `start`: both ways between the
/// points and 64·p samples of the curve, each squared distance capped at [`CAP`] and the
/// curve's weighted by arc length to as many points (see [`two_sided_cost`]) — nearest
/// samples, not foot points, which is what makes it cheap enough for every k.
fn chamfer(rose: &Rose, start: &Params, points: &[Point2<f64>], tree: &ImmutableKdTree<f64, 2>) -> Result<f64, Error> {
    let x = *start;
    let curve = curve_samples(rose, &x, &shape_of(&x), 32);
    let entries: Vec<[f64; 2]> = curve.iter().map(|p| [p.x, p.y]).collect();
    let curve_tree = ImmutableKdTree::new_from_slice(&entries).map_err(|e| Error::InvalidInput(format!("k-d tree: {e:?}")))?;
    let to_curve: f64 =
        points.iter().map(|p| curve_tree.query(&[p.x, p.y]).nearest_one::<SquaredEuclidean<f64>>().execute().distance.min(CAP)).sum();
    Ok(to_curve + points.len() as f64 * from_curve(&curve, tree))
}

/// Points of the curve evenly in t over its q turns, the last the first again: `per_pass` for
/// each of its 2p passes through a petal and 32 for each lobe of R a turn — the same density
/// along every candidate's curve, so none is scored closer for being sampled finer.
fn curve_samples(rose: &Rose, x: &Params, shape: &Shape, per_pass: usize) -> Vec<Point2<f64>> {
    let samples = per_pass * 2 * rose.p as usize + 32 * rose.model.m as usize * rose.q as usize;
    (0..=samples)
        .map(|j| {
            let t = TAU * rose.q as f64 * j as f64 / samples as f64;
            let rho = value_at(rose, x, shape, t).0;
            Point2::new(x[0] + rho * t.cos(), x[1] + rho * t.sin())
        })
        .collect()
}

/// The mean over the curve `curve`, by arc length, of min(d², CAP), d the distance to the
/// nearest point of `tree`.
fn from_curve(curve: &[Point2<f64>], tree: &ImmutableKdTree<f64, 2>) -> f64 {
    by_arc_length(curve, tree, |d2| d2.min(CAP)).unwrap_or(CAP)
}

/// The mean over the curve through the samples `curve`, by arc length (the trapezoid rule), of
/// `f` of each sample's squared distance to the nearest point of `tree` (`None` for a curve of
/// no length). The samples lie on the curve — chords' midpoints would not, and would score a
/// curve sampled finer closer.
fn by_arc_length(curve: &[Point2<f64>], tree: &ImmutableKdTree<f64, 2>, f: impl Fn(f64) -> f64) -> Option<f64> {
    let (mut length, mut weighted) = (0.0, 0.0);
    let at = |p: &Point2<f64>| f(tree.query(&[p.x, p.y]).nearest_one::<SquaredEuclidean<f64>>().execute().distance);
    let mut previous = at(&curve[0]);
    for pair in curve.windows(2) {
        let next = at(&pair[1]);
        let piece = (pair[1] - pair[0]).norm();
        length += piece;
        weighted += piece * (previous + next) / 2.0;
        previous = next;
    }
    (length > 0.0 && length.is_finite()).then(|| weighted / length)
}

/// Where the points crowd most — a rose's petals all meet at its centre — as the mean of the
/// points within 0.15 (of the RMS radius) of the point with the most such neighbours: the
/// centre when a gap has moved the centroid off it.
fn densest(points: &[Point2<f64>], tree: &ImmutableKdTree<f64, 2>) -> Point2<f64> {
    let near = |p: &Point2<f64>| tree.query(&[p.x, p.y]).within::<SquaredEuclidean<f64>>(0.15 * 0.15).unsorted().execute();
    let crowded = points.iter().max_by_key(|p| near(p).len()).copied().unwrap_or_else(Point2::origin);
    let neighbours = near(&crowded);
    let sum = neighbours.iter().fold(Vector2::zeros(), |acc, n| acc + points[n.item as usize].coords);
    Point2::from(sum / neighbours.len().max(1) as f64)
}

/// Each squared distance in [`two_sided_cost`] counts at most this much (relative to the RMS
/// radius, 0.2²): outliers and a gap's unseen curve weigh alike for every candidate.
const CAP: f64 = 0.04;

/// The candidates' score: Σ min(e², CAP) over the points plus, weighted by arc length to as
/// many points, Σ min(d², CAP) over the curve of each sample's distance d to the nearest point.
/// One-sided, a rose of many petals (k = 10/3 has twenty) passes near any point: the second
/// sum makes a petal where there are no points cost what a point far from the curve does.
fn two_sided_cost(rose: &Rose, x: &Params, points: &[Point2<f64>], tree: &ImmutableKdTree<f64, 2>) -> f64 {
    let shape = shape_of(x);
    let to_curve: f64 = points.iter().map(|p| residual(rose, x, &shape, p).map_or(CAP, |r| (r.0 * r.0).min(CAP))).sum();
    to_curve + points.len() as f64 * from_curve(&curve_samples(rose, x, &shape, 64), tree)
}

/// The share of a fitted rose's length that may lie away from the points (a gap in the outline).
const UNSEEN: f64 = 0.4;

/// A centre the screen tries: itself, the points' (ρ, φ) about it, and the rose's size there.
type ScreenCentre = (Point2<f64>, Vec<(f64, f64)>, f64);

/// Fits a rose (see the module's notes) to outline points, in order or not.
pub(super) fn fit_rose(points: &[Point2<f64>], options: &OutlineOptions) -> Result<OutlineFit, Error> {
    if options.functions != FunctionPair::CosSin {
        return Err(Error::InvalidInput("a rose is fitted with the (cos, sin) pair only".into()));
    }
    let centroid = Point2::from(points.iter().map(|p| p.coords).sum::<Vector2<f64>>() / points.len() as f64);
    let size = (points.iter().map(|p| (p - centroid).norm_squared()).sum::<f64>() / points.len() as f64).sqrt();
    let unit: Vec<Point2<f64>> = points.iter().map(|p| Point2::from((p - centroid) / size)).collect();
    let stride = (unit.len() / 240).max(1);
    let subsample: Vec<Point2<f64>> = unit.iter().step_by(stride).copied().collect();
    let penalty = options.m_penalty;
    let pure = |(p, q): (u64, u64)| Rose { p, q, model: Model::new(0, FunctionPair::CosSin) };
    let ones = vec![1.0; unit.len()];
    let tree_of = |points: &[Point2<f64>]| {
        let entries: Vec<[f64; 2]> = points.iter().map(|p| [p.x, p.y]).collect();
        ImmutableKdTree::new_from_slice(&entries).map_err(|e| Error::InvalidInput(format!("k-d tree: {e:?}")))
    };
    let (sub_tree, tree) = (tree_of(&subsample)?, tree_of(&unit)?);
    let (sub_floor, floor) = (cost_floor(&subsample, &sub_tree), cost_floor(&unit, &tree));
    // The screen's centres: the centroid, and where the points crowd when that is elsewhere;
    // about each the points' polar coordinates and the rose's size, their 97th percentile radius.
    let peak = densest(&subsample, &sub_tree);
    let centres: Vec<ScreenCentre> = [Point2::origin(), peak]
        .into_iter()
        .take(if peak.coords.norm() > 0.05 { 2 } else { 1 })
        .map(|c| {
            let polar: Vec<(f64, f64)> = subsample.iter().map(|p| ((p - c).norm(), (p.y - c.y).atan2(p.x - c.x))).collect();
            let mut radii: Vec<f64> = polar.iter().map(|p| p.0).collect();
            radii.sort_by(f64::total_cmp);
            let outer = radii[(0.97 * (radii.len() - 1) as f64) as usize];
            (c, polar, outer)
        })
        .collect();
    let scored = |rose: &Rose, x: &Params, points: &[Point2<f64>], tree: &ImmutableKdTree<f64, 2>| {
        let floor = if points.len() == unit.len() { floor } else { sub_floor };
        bic(rose, two_sided_cost(rose, x, points, tree), points.len() as f64, penalty, floor)
    };
    let pure_start = |c: &Point2<f64>, theta: f64, s: f64| [c.x, c.y, theta, s.ln(), 0.0, 2f64.ln(), 2f64.ln(), 2f64.ln(), 0.0];
    // (1), (2): the petal number: every k's rotation by the cheap radial screen, then every k
    // scored both ways there.
    let mut screened: Vec<(Rose, Params, f64)> = Vec::new();
    for rose in petal_numbers().into_iter().map(pure) {
        let mut best: Option<(Params, f64)> = None;
        for (c, polar, outer) in &centres {
            let start = pure_start(c, screen(&rose, polar, *outer).0, *outer);
            let score = bic(&rose, chamfer(&rose, &start, &subsample, &sub_tree)?, subsample.len() as f64, penalty, sub_floor);
            if best.is_none_or(|b| score < b.1) {
                best = Some((start, score));
            }
        }
        let (start, score) = best.expect("a centre");
        screened.push((rose, start, score));
    }
    screened.sort_by(|a, b| a.2.total_cmp(&b.2));
    let mut fitted: Vec<(Rose, Params, f64)> = screened
        .iter()
        .take(5)
        .map(|&(rose, start, _)| {
            let (x, _) = minimise(&rose, start, &subsample, &ones[..subsample.len()], 20);
            (rose, x, scored(&rose, &x, &subsample, &sub_tree))
        })
        .collect();
    fitted.sort_by(|a, b| a.2.total_cmp(&b.2));
    let mut ranked: Vec<(Rose, Params, f64)> = Vec::new();
    for &(rose, x, _) in fitted.iter().take(2) {
        let (x, _) = minimise(&rose, x, &unit, &ones, 40);
        let pure_bic = scored(&rose, &x, &unit, &tree);
        // The runner-up k only while its pure rose is within a factor 4 in cost of the best:
        // R reshapes the petals, it does not move them.
        if ranked.first().is_some_and(|best: &(Rose, Params, f64)| pure_bic > best.2 + unit.len() as f64 * 4f64.ln()) {
            break;
        }
        ranked.push((rose, x, pure_bic));
        // (3): R's symmetry, from the harmonics of ln R along the rose.
        let mut ms: Vec<(u32, f64)> = Vec::new();
        for (h, phase) in harmonics(&rose, &x, &unit, options.max_m).into_iter().take(3) {
            for m in [h, 2 * h] {
                if m <= options.max_m && !ms.iter().any(|c| c.0 == m) {
                    ms.push((m, phase));
                }
            }
        }
        if options.max_m >= 4 && !ms.iter().any(|c| c.0 == 4) {
            ms.push((4, 0.0));
        }
        // Each m from four starts on the subsample; the best two by BIC there converged on
        // every point.
        let mut started: Vec<(Rose, Params, f64)> = ms
            .into_iter()
            .map(|(m, phase)| {
                let with_r = Rose { model: Model::new(m, FunctionPair::CosSin), ..rose };
                let mut best: Option<(Params, f64)> = None;
                for rotation in [phase, phase + PI / m as f64] {
                    for n in [[2.0f64, 2.0, 2.0], [1.0, 4.0, 4.0]] {
                        let start = [x[0], x[1], x[2], x[3], 0.0, n[0].ln(), n[1].ln(), n[2].ln(), rotation];
                        let (y, cost) = minimise(&with_r, start, &subsample, &ones[..subsample.len()], 14);
                        if best.as_ref().is_none_or(|b| cost < b.1) {
                            best = Some((y, cost));
                        }
                    }
                }
                let (y, _) = best.expect("four starts");
                (with_r, y, scored(&with_r, &y, &subsample, &sub_tree))
            })
            .collect();
        started.sort_by(|a, b| a.2.total_cmp(&b.2));
        for &(with_r, y, _) in started.iter().take(2) {
            let (y, _) = minimise(&with_r, y, &unit, &ones, 40);
            ranked.push((with_r, y, scored(&with_r, &y, &unit, &tree)));
        }
    }
    // (4): the best rose refined with robust weights.
    // As in the closed fit: a fit pinned at an exponent's bound is a limit shape (spikes of R
    // reaching for stray points), ranked after every fit that is not.
    // (Within 0.1 of a bound in the logarithm: the spikes are then narrower than any sampling.)
    let pinned = |rose: &Rose, x: &Params| {
        rose.model.m > 0.0 && x[5..8].iter().any(|v| *v <= EXPONENT_BOUNDS.0 + 0.1 || *v >= EXPONENT_BOUNDS.1 - 0.1)
    };
    ranked.sort_by(|a, b| pinned(&a.0, &a.1).cmp(&pinned(&b.0, &b.1)).then(a.2.total_cmp(&b.2)));
    let (rose, coarse, _) = ranked[0];
    let (x, weights) = reweighted(
        coarse,
        &isolated_points(points)?,
        |x, weights, iterations| minimise(&rose, x, &unit, weights, iterations).0,
        |x| {
            let shape = shape_of(x);
            unit.iter().map(|p| residual(&rose, x, &shape, p).map_or(f64::INFINITY, |r| r.0.abs())).collect()
        },
    );
    let shape = shape_of(&x);
    let radial: Vec<(f64, f64, bool)> = unit
        .iter()
        .zip(&weights)
        .map(|(p, &w)| {
            let d = p - Point2::new(x[0], x[1]);
            let e = residual(&rose, &x, &shape, p).map_or(f64::INFINITY, |r| r.0);
            (size * d.norm(), size * e, w >= 0.5)
        })
        .collect();
    let figures = summarise(&radial, |percent| {
        format!("the outline does not follow a rose ρ = s·cos(kφ)·r(φ) about any centre found (residual {percent:.0} % of its radius)")
    })?;
    // Every point near the curve is not enough: a rose of many turns passes near any outline
    // (a circle). Refused when more of the curve than `UNSEEN` lies away from every point —
    // farther than 5 % of the RMS radius and three times the residual.
    let away = (0.05f64.max(3.0 * figures.relative_residual)).powi(2);
    let unseen = by_arc_length(&curve_samples(&rose, &x, &shape, 64), &tree, |d2| f64::from(u8::from(d2 > away))).unwrap_or(1.0);
    if unseen > UNSEEN {
        return Err(Error::InvalidInput(format!(
            "{:.0} % of the best rose found (k = {}/{}) lies away from the outline's points: the outline is not a rose, or too little of it is seen",
            100.0 * unseen,
            rose.p,
            rose.q
        )));
    }
    let centre = centroid + size * Vector2::new(x[0], x[1]);
    let m = rose.model.m as u32;
    let scale = size * x[3].exp();
    let (n, b, rotation_r) = if m == 0 { ([2.0; 3], 1.0, 0.0) } else { ([x[5].exp(), x[6].exp(), x[7].exp()], x[4].exp(), x[8]) };
    let k = Symmetry::rational(rose.p, rose.q)?;
    let period = TAU / rose.fold() as f64;
    // (A rotation a rounding short of the period is 0.)
    let rotation = Some(x[2].rem_euclid(period)).filter(|r| period - r > 1e-9 * period).unwrap_or(0.0);
    let modulation = Modulation::Rhodonea { k, phase: (-rose.k() * rotation).rem_euclid(TAU) };
    let superformula = library_curve(m, n, b, scale, rotation_r, FunctionPair::CosSin, modulation, None).map_err(|e| {
        Error::InvalidInput(format!("the fitted rose is beyond what the library's curve holds ({e}); rescale the outline's units"))
    })?;
    let equal_terms = rose.model.tied || (b.ln().abs() < 1e-3 && (n[1] / n[2] - 1.0).abs() < 1e-3);
    let r_fold = if equal_terms { m } else { m / 2 };
    let fold = if m == 0 { rose.fold() } else { gcd(rose.fold(), r_fold.max(1) as u64) };
    Ok(OutlineFit {
        angles: [0.0, TAU * superformula.turns()],
        superformula,
        m,
        fold: fold as u32,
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
        rose: Some(k),
        candidates: ranked.iter().map(|(rose, _, bic)| (rose.model.m as u32, *bic)).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The residual's gradient against central differences, for a pure rose and with R of odd
    /// (tied) and even m, on both branches and over roses of two and three turns.
    #[test]
    fn the_residual_gradient_matches_differences() {
        for (p, q, m) in [(3, 1, 0), (5, 2, 3), (4, 1, 6), (7, 3, 4)] {
            let rose = Rose { p, q, model: Model::new(m, FunctionPair::CosSin) };
            let mut x = [0.05, -0.1, 0.3, 0.1, 0.2, 0.9, 1.2, 1.5, -0.4];
            bound_shape(&mut x, rose.model.tied);
            let shape = shape_of(&x);
            for i in 0..40 {
                // Points near the curve (0.01 off it along its normal), where the fit's are.
                let t = TAU * rose.q as f64 * (i as f64 + 0.37) / 40.0;
                let (value, d_t) = value_at(&rose, &x, &shape, t);
                let (sin, cos) = t.sin_cos();
                let tangent = Vector2::new(cos, sin) * d_t + Vector2::new(-sin, cos) * value;
                let offset = Vector2::new(tangent.y, -tangent.x) / tangent.norm() * if i % 2 == 0 { 0.01 } else { -0.01 };
                let point = Point2::new(x[0], x[1]) + Vector2::new(cos, sin) * value + offset;
                let phi = t;
                let (_, grad) = residual(&rose, &x, &shape_of(&x), &point).unwrap();
                for j in 0..P {
                    let at = |h: f64| {
                        let mut y = x;
                        y[j] += h;
                        if rose.model.tied && j == 6 {
                            y[7] = y[6];
                        }
                        residual(&rose, &y, &shape_of(&y), &point).unwrap().0
                    };
                    let h = 1e-7;
                    let (lo, hi) = (at(-h), at(h));
                    // A branch switch between the two points: no derivative there.
                    if (hi - lo).abs() > 1e-3 {
                        continue;
                    }
                    let numeric = (hi - lo) / (2.0 * h);
                    if rose.model.tied && (j == 4 || j == 7) {
                        assert_eq!(grad[j], 0.0);
                        continue;
                    }
                    assert!(
                        (grad[j] - numeric).abs() < 1e-5 * (1.0 + numeric.abs()),
                        "k {p}/{q} m {m} φ {phi:.3} ∂/∂x{j}: {} vs {numeric}",
                        grad[j]
                    );
                }
            }
        }
    }

    #[test]
    fn petal_numbers_are_coprime_and_at_least_two_fold() {
        let all = petal_numbers();
        assert!(all.contains(&(5, 1)) && all.contains(&(5, 2)) && all.contains(&(2, 3)) && all.contains(&(1, 2)));
        assert!(!all.contains(&(1, 1)) && !all.contains(&(1, 3)) && !all.contains(&(4, 2)));
        assert!(all.iter().all(|&(p, q)| Rose { p, q, model: Model::new(0, FunctionPair::CosSin) }.fold() >= 2));
    }
}
