//! EMS (Liu, Wu, Wang, Lin & Fang, "Robust and Accurate Superquadric Recovery: a Probabilistic
//! Approach", CVPR 2022).
//!
//! Each point is an inlier with prior 1 − w, Gaussian in its radial distance d with variance
//! σ² (density (2πσ²)^(−3/2)·exp(−d²/2σ²)), or an outlier uniform over the cloud's bounding box
//! (density p0 = 1/volume). EM alternates: E — posterior zᵢ of each point being an inlier;
//! M — Levenberg–Marquardt on Σ zᵢ dᵢ², then σ² = Σ zᵢdᵢ² / (3 Σ zᵢ) and, unless the caller
//! fixed it, the mixture weight w = 1 − mean(z) (the standard EM update; the reference code keeps
//! w fixed, which is why it fails at 50 % outliers with its default). S — when EM has converged,
//! the "similar" parameter sets that describe nearly the same surface (another axis as z with
//! ε1 ↔ ε2; ε2 → 2 − ε2 with a 45° turn about z when a1 ≈ a2) are each refined by EM, and the one
//! with the highest likelihood is kept; this escapes the local minima of the axis-order and
//! squareness ambiguities.

use super::lm::Normal;
use super::model::{Bounds, Model, RadialChunk, CHUNK, N_PARAMS};
use crate::math::elementary::{self, Elementary, Lanes, Libm};
use nalgebra::{Point3, Rotation3, Vector3};
use rayon::prelude::*;

const MAX_EM_ITERATIONS: usize = 40;
/// Smallest σ² (the cloud is normalised to unit RMS radius): a noise-free cloud would otherwise
/// shrink σ² geometrically and never meet the likelihood's convergence test.
const SIGMA2_FLOOR: f64 = 1e-8;
const MAX_SWITCHES: usize = 3;

/// What EM fits: a model of `N` parameters with a signed distance to a point and its gradient.
pub(crate) trait Distance<const N: usize>: Copy {
    /// The distance of `p`, and its gradient only if `want(distance)`.
    fn distance_lazy(&self, p: &Point3<f64>, want: impl FnOnce(f64) -> bool) -> (f64, Option<[f64; N]>);
    /// The distance alone.
    fn distance(&self, p: &Point3<f64>) -> f64;
    /// The model after a parameter step, within `bounds`.
    fn stepped(&self, step: &[f64; N], bounds: &Bounds) -> Self;

    /// The distance of every point of `cloud`, in order, into `out`.
    fn distances(&self, cloud: &[Point3<f64>], out: &mut Vec<f64>) {
        out.clear();
        out.extend(cloud.iter().map(|p| self.distance(p)));
    }

    /// One pass of EM over `cloud`: for every point in order, `visit(d, posterior, gradient)`
    /// with its distance d, its [`Weighing::posterior`], and the gradient of d if the point
    /// is wanted ([`Weighing::wants`]).
    fn weigh(&self, cloud: &[Point3<f64>], weighing: &Weighing, mut visit: impl FnMut(f64, (f64, f64), Option<[f64; N]>)) {
        for p in cloud {
            let mut posterior = (0.0, 0.0);
            let (d, g) = self.distance_lazy(p, |d| {
                posterior = weighing.posterior::<Libm>(d);
                Weighing::wants(posterior.0)
            });
            visit(d, posterior, g);
        }
    }
}

impl Distance<N_PARAMS> for Model {
    #[inline]
    fn distance_lazy(&self, p: &Point3<f64>, want: impl FnOnce(f64) -> bool) -> (f64, Option<[f64; N_PARAMS]>) {
        self.radial_lazy(p, want)
    }
    #[inline]
    fn distance(&self, p: &Point3<f64>) -> f64 {
        self.radial_distance(p)
    }
    fn stepped(&self, step: &[f64; N_PARAMS], bounds: &Bounds) -> Self {
        Model::stepped(self, step, bounds)
    }

    /// [`CHUNK`] points at a time, each step a loop that vectorises.
    fn distances(&self, cloud: &[Point3<f64>], out: &mut Vec<f64>) {
        out.clear();
        let mut chunk = RadialChunk::default();
        elementary::vectorised(
            #[inline(always)]
            || {
                for points in cloud.chunks(CHUNK) {
                    self.radial_chunk(points, &mut chunk);
                    out.extend_from_slice(&chunk.d[..points.len()]);
                }
            },
        )
    }

    /// [`CHUNK`] points at a time: their distances and posteriors in loops that vectorise, then
    /// the gradients of the wanted points from the distances' terms.
    fn weigh(&self, cloud: &[Point3<f64>], weighing: &Weighing, mut visit: impl FnMut(f64, (f64, f64), Option<[f64; N_PARAMS]>)) {
        let mut chunk = RadialChunk::default();
        let mut posteriors = [(0.0, 0.0); CHUNK];
        elementary::vectorised(
            #[inline(always)]
            || {
                for points in cloud.chunks(CHUNK) {
                    self.radial_chunk(points, &mut chunk);
                    for (posterior, &d) in posteriors.iter_mut().zip(&chunk.d) {
                        *posterior = weighing.posterior::<Lanes>(d);
                    }
                    for (j, &posterior) in posteriors.iter().enumerate().take(points.len()) {
                        let g = Weighing::wants(posterior.0).then(|| self.chunk_gradient(&chunk, j));
                        visit(chunk.d[j], posterior, g);
                    }
                }
            },
        )
    }
}

/// The mixture's densities at one state: a Gaussian of variance σ² in the distance (weight
/// 1 − w) and the uniform outlier density p0 (weight w).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Weighing {
    sigma2: f64,
    /// (1 − w)·(2πσ²)^(−3/2).
    inlier_norm: f64,
    /// w·p0.
    outlier: f64,
}

impl Weighing {
    fn new(sigma2: f64, w: f64, p0: f64) -> Weighing {
        Weighing { sigma2, inlier_norm: (1.0 - w) * (std::f64::consts::TAU * sigma2).powf(-1.5), outlier: w * p0 }
    }

    /// The inlier posterior of a point at distance `d` and the log of its mixture density
    /// (of at least the smallest normal float; a non-finite distance is an outlier), with the
    /// exp and ln of `E` ([`Lanes`] in loops over a chunk).
    #[inline(always)]
    pub fn posterior<E: Elementary>(&self, d: f64) -> (f64, f64) {
        let d_sq = if d.is_finite() { d * d } else { f64::INFINITY };
        let inlier = self.inlier_norm * E::exp(-0.5 * d_sq / self.sigma2);
        let total = inlier + self.outlier;
        (if total > 0.0 { inlier / total } else { 0.0 }, E::ln_normal(total.max(f64::MIN_POSITIVE)))
    }

    /// Whether a point of inlier posterior `z` takes part in the M-step (its gradient is
    /// computed): the others weigh nothing in Σ zᵢdᵢ².
    #[inline(always)]
    pub fn wants(z: f64) -> bool {
        z > 1e-12
    }
}

/// EM state: the model, the mixture's σ² and outlier share w, and its negative log-likelihood.
#[derive(Clone, Copy, Debug)]
pub(crate) struct State<M = Model> {
    pub model: M,
    pub sigma2: f64,
    pub w: f64,
    pub nll: f64,
}

/// The EMS mixture over one cloud.
pub(crate) struct Mixture<'a> {
    pub cloud: &'a [Point3<f64>],
    /// Uniform outlier density.
    pub p0: f64,
    /// The caller's fixed outlier prior, if any.
    pub fixed_w: Option<f64>,
    pub bounds: &'a Bounds,
    /// Passes over `cloud` so far.
    pub evaluations: usize,
}

impl Mixture<'_> {
    fn weighing<M>(&self, state: &State<M>) -> Weighing {
        Weighing::new(state.sigma2, state.w, self.p0)
    }

    /// Posteriors and the negative log-likelihood at `state` (distances only).
    pub fn e_step<M: Distance<N>, const N: usize>(&mut self, state: &State<M>, z: &mut Vec<f64>) -> f64 {
        self.evaluations += 1;
        let weighing = self.weighing(state);
        state.model.distances(self.cloud, z);
        let mut nll = 0.0;
        for zi in z.iter_mut() {
            let (posterior, ln_density) = weighing.posterior::<Lanes>(*zi);
            *zi = posterior;
            nll -= ln_density;
        }
        nll
    }

    /// Runs EM from `state` for at most `iterations` rounds. Each round makes one pass that
    /// computes the residuals, the posteriors (E) and the weighted normal equations together,
    /// updates σ² and w, and takes one damped Gauss–Newton step on Σ zᵢdᵢ² (M), checked by a
    /// distance-only pass and retried with more damping if it does not lower the cost.
    pub fn run<M: Distance<N>, const N: usize>(&mut self, mut state: State<M>, iterations: usize) -> State<M> {
        let mut z = Vec::with_capacity(self.cloud.len());
        let mut lambda: f64 = 1e-3;
        // σ² may shrink but not grow past where the run started: growing σ² is how EM drifts
        // into the degenerate optimum where one fat shell explains inliers and outliers alike.
        let sigma2_cap = state.sigma2;
        // The last state whose pass lowered the likelihood's negative, with its normal equations.
        let mut accepted: Option<(State<M>, Normal<N>)> = None;
        for _ in 0..iterations {
            self.evaluations += 1;
            let weighing = self.weighing(&state);
            let mut normal = Normal::zero();
            let (mut nll, mut zsum, mut zd2) = (0.0, 0.0, 0.0);
            z.clear();
            state.model.weigh(self.cloud, &weighing, |d, (zi, ln_density), g| {
                z.push(zi);
                nll -= ln_density;
                if let Some(g) = g.filter(|g| d.is_finite() && g.iter().all(|v| v.is_finite())) {
                    zsum += zi;
                    zd2 += zi * d * d;
                    normal.add(zi, d, &g);
                }
            });
            normal.mirror();
            state.nll = nll;
            // The step is taken unchecked and judged by the next pass, which computes the new
            // likelihood anyway: a worse one reverts to the last accepted state with more damping.
            let (base, base_normal) = match accepted.take() {
                Some((previous, previous_normal)) if nll.is_nan() || nll >= previous.nll => {
                    lambda *= 4.0;
                    if lambda > 1e6 {
                        state = previous;
                        break;
                    }
                    (previous, previous_normal)
                }
                previous => {
                    let converged = previous.is_some_and(|(p, _)| (p.nll - nll).abs() <= 1e-5 * nll.abs().max(1.0));
                    if zsum > 0.0 {
                        state.sigma2 = (zd2 / (3.0 * zsum)).clamp(SIGMA2_FLOOR, sigma2_cap);
                    }
                    if self.fixed_w.is_none() {
                        state.w = (1.0 - zsum / self.cloud.len() as f64).clamp(1e-3, 0.95);
                    }
                    if converged {
                        break;
                    }
                    lambda = (lambda / 3.0).max(1e-9);
                    (state, normal)
                }
            };
            let Some(step) = base_normal.step(lambda) else {
                state = base;
                break;
            };
            state = State { model: base.model.stepped(&step, self.bounds), ..base };
            accepted = Some((base, base_normal));
            if step.iter().all(|v| v.abs() < 1e-6) {
                break;
            }
        }
        // The likelihood of the final model with its final σ² and w.
        state.nll = self.e_step(&state, &mut z);
        state
    }
}

/// The model with its axes cycled so that x, y or z of the start becomes z (ε unchanged).
pub(crate) fn axis_orders(m: &Model) -> Vec<Model> {
    (0..3).map(|k| cycled(m, k, false)).collect()
}

/// Cycles the axes k times (x → y → z), optionally swapping ε1 and ε2 (the similar shape when
/// the roles of the axes change).
pub(crate) fn cycled(m: &Model, k: usize, swap_eps: bool) -> Model {
    let mut rotation = m.rotation;
    let mut scale = m.scale;
    for _ in 0..k {
        let r = rotation.matrix();
        // new columns (x', y', z') = (y, z, x) keeps a right-handed frame
        let columns: [Vector3<f64>; 3] = [r.column(1).into_owned(), r.column(2).into_owned(), r.column(0).into_owned()];
        rotation = Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&columns));
        scale = [scale[1], scale[2], scale[0]];
    }
    let eps = if swap_eps && k > 0 { [m.eps[1], m.eps[0]] } else { m.eps };
    Model { eps, scale, rotation, ..*m }
}

/// Parameter sets describing nearly the same surface as `m` (the S-step candidates).
fn similar(m: &Model, bounds: &Bounds) -> Vec<Model> {
    let mut out = vec![cycled(m, 1, true), cycled(m, 2, true)];
    let [a1, a2, _] = m.scale;
    if a1.min(a2) / a1.max(a2) > 0.7 {
        // The superellipse with exponent ε2 and the one with 2 − ε2 turned by 45° nearly coincide
        // when a1 ≈ a2; the semi-axis scales by 2^((1−ε2)/2) (exact at ε2 = 0, 1, 2).
        let eps2 = (2.0 - m.eps[1]).clamp(bounds.eps[0], bounds.eps[1]);
        let a = 0.5 * (a1 + a2) * 2f64.powf((1.0 - m.eps[1]) / 2.0);
        let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4);
        out.push(Model { eps: [m.eps[0], eps2], scale: [a, a, m.scale[2]], rotation: m.rotation * turn, ..*m });
    }
    out
}

/// Points used for the coarse search over starts and switching candidates.
const COARSE_POINTS: usize = 200;
const COARSE_EM_ITERATIONS: usize = 8;
/// Subsample on which a large cloud converges before the polishing rounds.
const MEDIUM_POINTS: usize = 2000;
/// Subsample of the polishing rounds.
const POLISH_POINTS: usize = 50_000;
const POLISH_EM_ITERATIONS: usize = 6;
/// Points of the screening of all starts (`Screening` says how many rounds).
const SCREEN_POINTS: usize = 100;
/// The screened second-look starts refined further (see [`ems`]): the rare fit that gets a
/// second look is a wrong optimum the screening's ranking already favoured once.
const SECOND_LOOK_SURVIVORS: usize = 6;
/// How many starts EMS screens and refines (see [`super::Screening`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Search {
    /// EM rounds of every start on the screening points.
    pub rounds: usize,
    /// The likeliest screened starts refined further.
    pub survivors: usize,
    /// Whether a fit that may be a wrong optimum is looked at again: the screened starts that
    /// span the patch when the fit spans little of two or more of its axes, and the starts of
    /// `second_look` (see [`ems`]).
    pub rescue: bool,
}

/// Given a final fit, its radial distances and inlier posteriors over the cloud: more starts
/// if the fit looks like a wrong optimum, none otherwise.
pub(crate) type SecondLook<'a> = dyn Fn(&Model, &[f64], &[f64]) -> Vec<Model> + 'a;

/// EMS from `starts`. Returns the model, the inlier posteriors, the points' radial distances and
/// the number of passes.
///
/// The search is coarse-to-fine: every start (each of `starts` in its three axis orders) and
/// every switching candidate is first refined by EM on a regular subsample of `screen_points`
/// (the dense core when there is one: outliers are sparser than the surface); the likeliest
/// few are refined on a coarse subsample of the cloud, and only the best on all points.
///
/// `second_look`, given the final fit, its radial distances and inlier posteriors over the cloud,
/// returns more starts when the fit looks like a wrong optimum (see `fit_with_start`); they are
/// searched the same way and the likelier fit kept (`Screening::Converged` only).
#[allow(clippy::too_many_arguments)]
pub(crate) fn ems(
    cloud: &[Point3<f64>],
    screen_points: Option<&[Point3<f64>]>,
    starts: &[Model],
    outlier_ratio: Option<f64>,
    search: Search,
    bounds: &Bounds,
    second_look: &SecondLook,
) -> (Model, Vec<f64>, Vec<f64>, usize) {
    let p0 = outlier_density(cloud);
    let stride = cloud.len().div_ceil(COARSE_POINTS);
    let coarse_cloud: Vec<Point3<f64>> = cloud.iter().step_by(stride).copied().collect();
    let mut coarse = Mixture { cloud: &coarse_cloud, p0, fixed_w: outlier_ratio, bounds, evaluations: 0 };
    let seed_state = |m: Model| {
        // A robust initial σ²: the median squared radial distance, not the mean, which
        // outliers dominate.
        let mut d2 = Vec::new();
        m.distances(&coarse_cloud, &mut d2);
        d2.iter_mut().for_each(|d| *d *= *d);
        d2.sort_by(f64::total_cmp);
        State { model: m, sigma2: (d2[d2.len() / 2] / 3.0).max(1e-4), w: outlier_ratio.unwrap_or(0.3), nll: f64::INFINITY }
    };
    let screen_source = screen_points.unwrap_or(cloud);
    let screen_cloud: Vec<Point3<f64>> = screen_source.iter().step_by(screen_source.len().div_ceil(SCREEN_POINTS)).copied().collect();
    let mut screen = Mixture { cloud: &screen_cloud, p0, fixed_w: outlier_ratio, bounds, evaluations: 0 };
    // Every start screened, the likeliest first, and the best of the survivors refined coarsely.
    let search_from = |starts: &[Model], survivors: usize, screen: &mut Mixture, coarse: &mut Mixture| -> (Vec<State>, Option<State>) {
        // An ellipsoid start is one surface in all three axis orders: its σ² is computed once.
        let seeded = starts.iter().flat_map(|m| {
            let orders = axis_orders(m);
            let shared = (m.eps == [1.0, 1.0]).then(|| seed_state(*m));
            orders.into_iter().map(move |o| shared.map_or_else(|| seed_state(o), |s| State { model: o, ..s }))
        });
        let mut screened: Vec<State> = seeded.map(|s| screen.run(s, search.rounds)).collect();
        screened.sort_by(|a, b| a.nll.total_cmp(&b.nll));
        let best = screened
            .iter()
            .take(survivors)
            .map(|s| coarse.run(State { nll: f64::INFINITY, ..*s }, COARSE_EM_ITERATIONS))
            .min_by(|a, b| a.nll.total_cmp(&b.nll));
        (screened, best)
    };
    let (screened, best_start) = search_from(starts, search.survivors, &mut screen, &mut coarse);
    let best_start = best_start.expect("at least one start");
    // A large cloud converges and switches on a subsample of MEDIUM_POINTS, is polished on one of
    // at most POLISH_POINTS, and only the final posteriors are computed for every point: past
    // ~50 000 points the parameters' statistical error is far below any model error, while the
    // passes would cost ~0.1 s per million points each.
    let medium_cloud = super::every_kth(cloud, MEDIUM_POINTS);
    let mut medium = Mixture { cloud: &medium_cloud, p0, fixed_w: outlier_ratio, bounds, evaluations: 0 };
    // EM to convergence on the medium subsample, then the switches to similar parameter sets.
    let converge = |start: State, screen: &mut Mixture, medium: &mut Mixture| -> State {
        let mut best = medium.run(start, MAX_EM_ITERATIONS);
        for _ in 0..MAX_SWITCHES {
            let current = screen.e_step(&best, &mut Vec::new());
            let candidate = similar(&best.model, bounds)
                .into_iter()
                .map(|m| screen.run(State { model: m, ..best }, COARSE_EM_ITERATIONS))
                .min_by(|a, b| a.nll.total_cmp(&b.nll));
            match candidate {
                Some(c) if c.nll < current - 1e-6 * current.abs().max(1.0) => {
                    let refined = medium.run(c, MAX_EM_ITERATIONS);
                    if refined.nll < best.nll {
                        best = refined;
                    } else {
                        break;
                    }
                }
                _ => break,
            }
        }
        best
    };
    let mut best = converge(best_start, &mut screen, &mut medium);
    let polish_cloud = (medium_cloud.len() < cloud.len()).then(|| super::every_kth(cloud, POLISH_POINTS));
    let mut polish = polish_cloud.as_deref().map(|c| Mixture { cloud: c, p0, fixed_w: outlier_ratio, bounds, evaluations: 0 });
    best = polished(&mut polish, best);
    let mut distances = radial_distances(&best.model, cloud);
    let mut inlier = posteriors(&distances, &best, p0);
    // A patch explained as a sliver of a far larger solid — its inliers spanning little of two
    // or more axes — is where the likeliest start can lead to a wrong optimum that fits the patch
    // closely (a 30 % view of a flat-faced solid, 21× its volume). Every screened start that
    // spans the patch is then run to convergence too, and the likeliest kept if it is likelier.
    // (Judged on the medium subsample, which is the cloud itself unless it was polished.)
    let unobserved = |s: &State| unobserved_axes(&s.model, &medium_cloud, &posteriors(&radial_distances(&s.model, &medium_cloud), s, p0));
    let sliver = || if polish.is_none() { unobserved_axes(&best.model, cloud, &inlier) } else { unobserved(&best) } >= 2;
    if search.rescue && sliver() {
        let current = medium.e_step(&best, &mut Vec::new());
        let rescued = screened
            .iter()
            .filter(|s| unobserved(s) <= 1)
            .map(|s| medium.run(State { nll: f64::INFINITY, ..*s }, MAX_EM_ITERATIONS))
            .min_by(|a, b| a.nll.total_cmp(&b.nll));
        if let Some(rescued) = rescued.filter(|r| r.nll < current) {
            best = polished(&mut polish, rescued);
            distances = radial_distances(&best.model, cloud);
            inlier = posteriors(&distances, &best, p0);
        }
    }
    let more = if search.rescue { second_look(&best.model, &distances, &inlier) } else { Vec::new() };
    if let (_, Some(start)) = search_from(&more, SECOND_LOOK_SURVIVORS, &mut screen, &mut coarse) {
        let current = medium.e_step(&best, &mut Vec::new());
        let looked = converge(start, &mut screen, &mut medium);
        if looked.nll < current {
            best = polished(&mut polish, looked);
            distances = radial_distances(&best.model, cloud);
            inlier = posteriors(&distances, &best, p0);
        }
    }
    let passes = [(&screen, screen_cloud.len()), (&coarse, coarse_cloud.len()), (&medium, medium_cloud.len())]
        .iter()
        .map(|(m, n)| m.evaluations * n)
        .sum::<usize>()
        + polish.map_or(0, |m| m.evaluations * m.cloud.len());
    (best.model, inlier, distances, passes.div_ceil(cloud.len()) + 1)
}

/// `state` after the polishing rounds on `polish`'s cloud, if there is one.
fn polished(polish: &mut Option<Mixture<'_>>, state: State) -> State {
    match polish {
        Some(mixture) => mixture.run(State { nll: f64::INFINITY, ..state }, POLISH_EM_ITERATIONS),
        None => state,
    }
}

/// How many semi-axes of `model` its inliers (posterior above ½) span less than
/// [`super::Fit::OBSERVED_EXTENT_MIN`] of.
fn unobserved_axes(model: &Model, cloud: &[Point3<f64>], posteriors: &[f64]) -> usize {
    let inliers: Vec<usize> = (0..cloud.len()).filter(|&i| posteriors[i] > 0.5).collect();
    super::observed_extent(model, cloud, &inliers).iter().filter(|&&e| e < super::Fit::OBSERVED_EXTENT_MIN).count()
}

/// The uniform outlier density: one over the volume of the cloud's bounding box.
pub(crate) fn outlier_density(cloud: &[Point3<f64>]) -> f64 {
    let (lo, hi) = cloud.iter().fold((cloud[0], cloud[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let extent = hi - lo;
    1.0 / (extent.x.max(1e-3) * extent.y.max(1e-3) * extent.z.max(1e-3))
}

/// The inlier posterior of every point at `distances` from the model of `state`.
fn posteriors(distances: &[f64], state: &State, p0: f64) -> Vec<f64> {
    inlier_posteriors(distances, state.sigma2, state.w, p0)
}

/// The inlier posterior of every point at `distances` from a model, for the mixture of a
/// Gaussian of variance `sigma2` (weight 1 − w) and the uniform density `p0` (weight w).
pub(crate) fn inlier_posteriors(distances: &[f64], sigma2: f64, w: f64, p0: f64) -> Vec<f64> {
    let weighing = Weighing::new(sigma2, w, p0);
    distances.iter().map(|&d| weighing.posterior::<Lanes>(d).0).collect()
}

/// The signed radial distance of every point to `model` (in parallel for large clouds; the same
/// bits either way).
pub(crate) fn radial_distances(model: &Model, cloud: &[Point3<f64>]) -> Vec<f64> {
    const PARALLEL_POINTS: usize = 50_000;
    let mut out = Vec::with_capacity(cloud.len());
    if cloud.len() > PARALLEL_POINTS {
        out.par_extend(cloud.par_chunks(PARALLEL_POINTS / 8).flat_map_iter(|part| {
            let mut d = Vec::new();
            model.distances(part, &mut d);
            d
        }));
    } else {
        model.distances(cloud, &mut out);
    }
    out
}
