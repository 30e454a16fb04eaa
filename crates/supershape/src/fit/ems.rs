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

use super::lm::minimise;
use super::model::{Bounds, Model};
use nalgebra::{Point3, Rotation3, Vector3};

const MAX_EM_ITERATIONS: usize = 40;
const CANDIDATE_EM_ITERATIONS: usize = 12;
const MAX_SWITCHES: usize = 3;
const LM_ITERATIONS_PER_M_STEP: usize = 3;

/// EM state.
#[derive(Clone, Copy, Debug)]
struct State {
    model: Model,
    sigma2: f64,
    w: f64,
    nll: f64,
}

struct Mixture<'a> {
    cloud: &'a [Point3<f64>],
    /// Uniform outlier density.
    p0: f64,
    /// The caller's fixed outlier prior, if any.
    fixed_w: Option<f64>,
    bounds: &'a Bounds,
    evaluations: usize,
}

impl Mixture<'_> {
    /// Posteriors and the negative log-likelihood at `state`.
    fn e_step(&mut self, state: &State, z: &mut Vec<f64>, d2: &mut Vec<f64>) -> f64 {
        self.evaluations += 1;
        z.clear();
        d2.clear();
        let norm = (std::f64::consts::TAU * state.sigma2).powf(-1.5);
        let outlier = state.w * self.p0;
        let mut nll = 0.0;
        for p in self.cloud {
            let d = state.model.radial_distance(p);
            let d_sq = if d.is_finite() { d * d } else { f64::INFINITY };
            let inlier = (1.0 - state.w) * norm * (-0.5 * d_sq / state.sigma2).exp();
            let total = inlier + outlier;
            z.push(if total > 0.0 { inlier / total } else { 0.0 });
            d2.push(d_sq);
            nll -= total.max(f64::MIN_POSITIVE).ln();
        }
        nll
    }

    /// Runs EM from `state` for at most `iterations` rounds.
    fn run(&mut self, mut state: State, iterations: usize) -> State {
        let (mut z, mut d2) = (
            Vec::with_capacity(self.cloud.len()),
            Vec::with_capacity(self.cloud.len()),
        );
        state.nll = self.e_step(&state, &mut z, &mut d2);
        for _ in 0..iterations {
            let m = minimise(
                state.model,
                self.cloud,
                Some(&z),
                Model::radial,
                self.bounds,
                LM_ITERATIONS_PER_M_STEP,
                1e-6,
            );
            self.evaluations += m.evaluations;
            let moved = change(&state.model, &m.model);
            state.model = m.model;
            // σ² and w from the posteriors at the new model.
            let zsum: f64 = z.iter().sum();
            let weighted: f64 = z
                .iter()
                .zip(&d2)
                .map(|(zi, di)| if zi > &0.0 { zi * di } else { 0.0 })
                .sum();
            let sigma2 = if zsum > 0.0 {
                (m.cost.min(weighted)) / (3.0 * zsum)
            } else {
                state.sigma2
            };
            state.sigma2 = sigma2.max(1e-10);
            if self.fixed_w.is_none() {
                state.w = (1.0 - zsum / self.cloud.len() as f64).clamp(1e-3, 0.95);
            }
            let previous = state.nll;
            state.nll = self.e_step(&state, &mut z, &mut d2);
            if moved < 1e-5 && (previous - state.nll).abs() <= 1e-7 * previous.abs().max(1.0) {
                break;
            }
        }
        state
    }
}

/// Largest relative change of the shape and translation parameters.
fn change(a: &Model, b: &Model) -> f64 {
    let mut c = (a.translation - b.translation).norm();
    for k in 0..2 {
        c = c.max((a.eps[k] - b.eps[k]).abs());
    }
    for k in 0..3 {
        c = c.max((a.scale[k] - b.scale[k]).abs() / a.scale[k]);
    }
    c.max(a.rotation.angle_to(&b.rotation))
}

/// The model with its axes cycled so that x, y or z of the start becomes z (ε unchanged).
pub(crate) fn axis_orders(m: &Model) -> Vec<Model> {
    (0..3).map(|k| cycled(m, k, false)).collect()
}

/// Cycles the axes k times (x → y → z), optionally swapping ε1 and ε2 (the similar shape when
/// the roles of the axes change).
fn cycled(m: &Model, k: usize, swap_eps: bool) -> Model {
    let mut rotation = m.rotation;
    let mut scale = m.scale;
    for _ in 0..k {
        let r = rotation.matrix();
        // new columns (x', y', z') = (y, z, x) keeps a right-handed frame
        let columns: [Vector3<f64>; 3] = [
            r.column(1).into_owned(),
            r.column(2).into_owned(),
            r.column(0).into_owned(),
        ];
        rotation = Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&columns));
        scale = [scale[1], scale[2], scale[0]];
    }
    let eps = if swap_eps && k > 0 {
        [m.eps[1], m.eps[0]]
    } else {
        m.eps
    };
    Model {
        eps,
        scale,
        rotation,
        ..*m
    }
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
        out.push(Model {
            eps: [m.eps[0], eps2],
            scale: [a, a, m.scale[2]],
            rotation: m.rotation * turn,
            ..*m
        });
    }
    out
}

/// EMS from `start`. Returns the model, the inlier posteriors and the number of passes.
pub(crate) fn ems(
    cloud: &[Point3<f64>],
    start: Model,
    outlier_ratio: Option<f64>,
    bounds: &Bounds,
) -> (Model, Vec<f64>, usize) {
    let (lo, hi) = cloud
        .iter()
        .fold((cloud[0], cloud[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let extent = hi - lo;
    let volume = extent.x.max(1e-3) * extent.y.max(1e-3) * extent.z.max(1e-3);
    let mut mixture = Mixture {
        cloud,
        p0: 1.0 / volume,
        fixed_w: outlier_ratio,
        bounds,
        evaluations: 0,
    };
    let initial_d2 = cloud
        .iter()
        .map(|p| start.radial_distance(p).powi(2))
        .sum::<f64>()
        / cloud.len() as f64;
    let seed = State {
        model: start,
        sigma2: (initial_d2 / 3.0).max(1e-4),
        w: outlier_ratio.unwrap_or(0.2),
        nll: f64::INFINITY,
    };
    // Start from each axis order; keep the likeliest.
    let mut best = axis_orders(&start)
        .into_iter()
        .map(|m| mixture.run(State { model: m, ..seed }, MAX_EM_ITERATIONS))
        .min_by(|a, b| a.nll.total_cmp(&b.nll))
        .expect("three starts");
    for _ in 0..MAX_SWITCHES {
        let candidate = similar(&best.model, bounds)
            .into_iter()
            .map(|m| mixture.run(State { model: m, ..best }, CANDIDATE_EM_ITERATIONS))
            .min_by(|a, b| a.nll.total_cmp(&b.nll));
        match candidate {
            Some(c) if c.nll < best.nll - 1e-6 * best.nll.abs().max(1.0) => {
                best = mixture.run(c, MAX_EM_ITERATIONS)
            }
            _ => break,
        }
    }
    let (mut z, mut d2) = (Vec::new(), Vec::new());
    mixture.e_step(&best, &mut z, &mut d2);
    (best.model, z, mixture.evaluations)
}
