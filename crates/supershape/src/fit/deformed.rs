//! Recovery of a tapered and/or bent superquadric (Solina & Bajcsy 1990): the rigid fit, then
//! the deformation and every other parameter together.
//!
//! The residual is the radial distance measured in the undeformed frame,
//! d = |q|(1 − F(q)^(−ε1/2)) at q = T⁻¹(B⁻¹(y)), y the point in the shape frame. Its gradient
//! is analytic in the shape parameters and, through the inverse function theorem
//! (∂q/∂y = J⁻¹, ∂q/∂θ = −J⁻¹·∂D/∂θ), in the pose and the deformation: the taper's Kx, Ky
//! (and a3, to which the taper is relative) and the bend, a vector b = k(cos α, sin α) smooth
//! through k = 0 — all in closed form, checked against central differences in the tests. Each
//! residual is weighted by the deformation's stretch along its ray (so the cost is about the
//! world distance: undoing a strong taper would otherwise magnify the residuals at the narrow
//! end and favour the rigid basin). With EMS each start's first round takes the M-step (this
//! weighted least squares) to convergence at the posteriors of its seeding, and the later
//! rounds are the rigid fit's own EM ([`super::ems::Mixture`]: one pass per round computes the
//! posteriors, σ², the outlier share and a damped Gauss–Newton step together); the
//! least-squares methods weigh every point alike.
//!
//! Tapering and bending act along the shape's z axis: the fit bends and tapers about the rigid
//! fit's longest axis (turned to z), the axis a banana, a horn or a tapered leg has.
//!
//! [`DeformMode::Auto`] keeps a deformation only when it pays by the Bayesian information
//! criterion on the inliers: n·ln(Σd²/n) + k·ln n with k = 11 rigid parameters, 15 deformed.

use super::ems::{inlier_posteriors, outlier_density, Distance, Mixture};
use super::lm::{descend, Normal};
use super::model::{Bounds, Model};
use super::{normalise, normalised_model, world_superellipsoid, Fit, FitMethod, FitOptions, Frame};
use crate::solid::{Bend, Deformation, DeformedSuperellipsoid, Solid, Superellipsoid};
use crate::Error;
use nalgebra::{Point3, Rotation3, Vector3};

/// Which deformations [`fit_deformed`] may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeformMode {
    /// Linear tapering only.
    Taper,
    /// Circular bending only.
    Bend,
    /// Both, tapering then bending.
    Both,
    /// Both where they pay by the information criterion, else the rigid fit.
    Auto,
}

impl std::str::FromStr for DeformMode {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "taper" => Ok(DeformMode::Taper),
            "bend" => Ok(DeformMode::Bend),
            "both" => Ok(DeformMode::Both),
            "auto" => Ok(DeformMode::Auto),
            _ => Err(Error::invalid("deform", s, "expected taper, bend, both or auto")),
        }
    }
}

impl DeformMode {
    /// Its name (`taper`, `bend`, `both`, `auto`).
    pub fn name(self) -> &'static str {
        match self {
            DeformMode::Taper => "taper",
            DeformMode::Bend => "bend",
            DeformMode::Both => "both",
            DeformMode::Auto => "auto",
        }
    }

    /// (taper free, bend free).
    fn free(self) -> (bool, bool) {
        match self {
            DeformMode::Taper => (true, false),
            DeformMode::Bend => (false, true),
            DeformMode::Both | DeformMode::Auto => (true, true),
        }
    }
}

/// A recovered deformed superquadric.
#[derive(Clone, Debug, PartialEq)]
pub struct DeformedFit {
    /// The rigid fit the deformation started from.
    pub rigid: Fit,
    /// The fitted solid, world frame: deformed, or — in [`DeformMode::Auto`] when no
    /// deformation pays — the rigid superellipsoid.
    pub solid: Solid,
    /// Per input point, the inlier posterior under the fitted solid.
    pub inlier_posteriors: Vec<f64>,
    /// Share of points with inlier posterior > 1/2.
    pub inlier_ratio: f64,
    /// RMS radial distance (undeformed frame) of the inliers, world units.
    pub residual: f64,
    /// The information criterion of the rigid and of the deformed model on the same inliers.
    pub bic: [f64; 2],
    /// Passes over the cloud, the rigid fit's included.
    pub evaluations: usize,
}

/// Deformation parameters (Kx, Ky, bx, by) in the normalised frame.
type Warp = [f64; 4];
/// Rigid parameters (the 11 of [`Model`]) then the warp.
const N: usize = 15;

/// A model and its deformation in the normalised frame.
#[derive(Clone, Copy, Debug)]
struct State {
    model: Model,
    warp: Warp,
}

impl State {
    /// The deformed solid of the state's shape, in the shape frame (identity pose).
    fn solid(&self, warp: &Warp) -> DeformedSuperellipsoid {
        let base = Superellipsoid::new(self.model.eps[0], self.model.eps[1], self.model.scale)
            .unwrap_or_else(|_| Superellipsoid::new(1.0, 1.0, [1.0; 3]).expect("a unit sphere"));
        DeformedSuperellipsoid::unchecked(base, deformation(warp))
    }

    /// The radial residual d of a normalised point, the deformation's stretch s along the ray
    /// ([`stretch`]) and — only if `want(d·s)`, and where it is finite — the gradient of d in
    /// the 15 parameters (EMS skips the gradients of the points it takes for outliers).
    fn residual(&self, solid: &DeformedSuperellipsoid, p: &Point3<f64>, want: impl FnOnce(f64) -> bool) -> (f64, Option<[f64; N]>, f64) {
        let y = self.model.local(p);
        let (q, angle) = solid.undeform_with_angle(&Point3::from(y));
        let unposed = Model { rotation: Rotation3::identity(), translation: Vector3::zeros(), ..self.model };
        let (bend, taper) = solid.jacobians_at(&q, angle);
        let jacobian = bend * taper;
        let stretch = stretch(&jacobian, &q);
        let (d, g) = unposed.radial_lazy(&q, |d| want(d * stretch));
        let row = g.and_then(|g| {
            // Unposed, the translation gradient is −∂d/∂q.
            let d_q = -Vector3::new(g[8], g[9], g[10]);
            // The 3×3 inverse in closed form (cofactors): a quarter of the cost of an LU.
            let d_y = jacobian.transpose().try_inverse()? * d_q;
            let mut row = [0.0; N];
            row[..5].copy_from_slice(&g[..5]);
            let d_rot = d_y.cross(&y);
            let d_t = -(self.model.rotation * d_y);
            row[5..8].copy_from_slice(d_rot.as_slice());
            row[8..11].copy_from_slice(d_t.as_slice());
            // ∂d/∂θ = −(∂d/∂y)ᵀ·∂D/∂θ at fixed q: the taper's through the bend's Jacobian, the
            // bend vector's from its own gradient.
            let a3 = self.model.scale[2];
            let pull = -(bend.transpose() * d_y);
            let (zx, zy) = (q.x * q.z / a3, q.y * q.z / a3);
            row[11] = pull.x * zx;
            row[12] = pull.y * zy;
            row[4] -= (pull.x * self.warp[0] * zx + pull.y * self.warp[1] * zy) / a3;
            let (sx, sy) = solid.taper_at(q.z);
            let d_bend = solid.bend_gradient_at(&Point3::new(sx * q.x, sy * q.y, q.z), angle).transpose() * d_y;
            row[13] = -d_bend.x;
            row[14] = -d_bend.y;
            (d.is_finite() && row.iter().all(|v| v.is_finite())).then_some(row)
        });
        (d, row, stretch)
    }
}

/// How much the deformation stretches the radial ray at the undeformed point q: |J·q/|q||, J
/// its Jacobian there. The radial distance is measured in the undeformed frame; times this it
/// is about the distance in the world, so a strongly tapered end (where undoing the taper
/// magnifies every residual) is not judged by inflated distances — which would favour the
/// rigid basin.
fn stretch(jacobian: &nalgebra::Matrix3<f64>, q: &Point3<f64>) -> f64 {
    let length = q.coords.norm();
    if length > 0.0 {
        (jacobian * q.coords).norm() / length
    } else {
        1.0
    }
}

/// The deformation of a warp (taper as is; the bend vector as curvature and angle).
fn deformation(warp: &Warp) -> Deformation {
    let curvature = warp[2].hypot(warp[3]);
    let angle_deg = if curvature > 0.0 { warp[3].atan2(warp[2]).to_degrees() } else { 0.0 };
    Deformation { taper: [warp[0], warp[1]], bend: Bend { curvature, angle_deg } }
}

/// The rigid model with its longest semi-axis as z: the axes cycled, ε1 and ε2 swapped when
/// they change roles (EMS's similar shape).
fn longest_axis_on_z(model: &Model) -> Model {
    let longest = (0..3).max_by(|&a, &b| model.scale[a].total_cmp(&model.scale[b])).expect("three axes");
    // One cycle makes x the new z, two make y the new z.
    super::ems::cycled(model, [1, 2, 0][longest], true)
}

/// Fits a tapered and/or bent superquadric to `points` (world frame); see the module
/// documentation. Errors as [`super::fit`].
pub fn fit_deformed(points: &[Point3<f64>], options: &FitOptions, mode: DeformMode) -> Result<DeformedFit, Error> {
    fit_deformed_with(points, options, mode, None)
}

/// [`fit_deformed`] from `warm` too — an earlier fit of about the same points, such as a part
/// an abstraction refits: the rigid fit starts from its superellipsoid and `warm` itself is one
/// more start (its deformation restricted to what `mode` frees), so the result is never a worse
/// basin than `warm`'s.
pub fn fit_deformed_from(
    points: &[Point3<f64>],
    warm: &DeformedSuperellipsoid,
    options: &FitOptions,
    mode: DeformMode,
) -> Result<DeformedFit, Error> {
    fit_deformed_with(points, options, mode, Some(warm))
}

fn fit_deformed_with(
    points: &[Point3<f64>],
    options: &FitOptions,
    mode: DeformMode,
    warm: Option<&DeformedSuperellipsoid>,
) -> Result<DeformedFit, Error> {
    let rigid = match warm {
        Some(w) => super::fit_from(points, w.base(), options)?,
        None => super::fit(points, options)?,
    };
    let (cloud, frame, _) = normalise(points)?;
    let rigid_model = normalised_model(&rigid.superellipsoid, &frame);
    let start = longest_axis_on_z(&rigid_model);
    let bounds = super::bounds(options);
    let free = mode.free();
    let robust = options.method == FitMethod::Ems;
    let p0 = outlier_density(&cloud);
    let prior = if robust { rigid.inlier_posteriors.clone() } else { vec![1.0; cloud.len()] };
    // Starts refined on a subsample: the rigid fit; the same axes with round ends and the taper
    // and bow read off the inliers — a strongly tapered solid's rigid fit has pointed ends
    // (large ε1) and a long a3, a basin the deformed fit does not leave; and, when bending is
    // free, an arc through the inliers.
    let stride = cloud.len().div_ceil(SUBSAMPLE).max(1);
    let sub: Vec<Point3<f64>> = cloud.iter().step_by(stride).copied().collect();
    let sub_prior: Vec<f64> = prior.iter().step_by(stride).copied().collect();
    let mut evaluations = rigid.evaluations;
    let mut starts = vec![State { model: start, warp: [0.0; 4] }, widths_start(&start, &cloud, &prior, free)];
    // The arc start is a long shot: after its first round it goes on only when its score is
    // within 10 % of the best of the others (on a straight solid the arc through the points is
    // a poor fit from the first round on; where the bend is strong the rigid axes lie across
    // it and the arc leads at once).
    let arc = if free.1 { arc_start(&cloud, &prior) } else { None };
    let arc_index = arc.is_some().then_some(starts.len());
    starts.extend(arc);
    if let Some(w) = warm {
        let Deformation { taper, bend } = *w.deformation();
        let (sin, cos) = bend.angle_deg.to_radians().sin_cos();
        let k = if free.1 { bend.curvature * frame.scale } else { 0.0 };
        let taper = if free.0 { taper } else { [0.0; 2] };
        starts.push(State { model: normalised_model(w.base(), &frame), warp: [taper[0], taper[1], k * cos, k * sin] });
    }
    let improve = |cloud| Improve { cloud, p0, outlier_ratio: options.outlier_ratio, bounds: &bounds, robust, whole: points.len() };
    let (sub_fit, full_fit) = (improve(&sub[..]), improve(&cloud[..]));
    let mut best: Option<EmState> = None;
    for (k, s) in starts.into_iter().enumerate() {
        // The rigid fit's posteriors suit its own start only: every other start begins from
        // its own E-step (EMS's seeding: σ² from the median) — the rigid posteriors of a
        // strongly tapered solid mark its tip as outliers and pull the start back.
        let model = Warped::new(s, free);
        let seeded =
            if k == 0 { mixture_of(model, &sub, &sub_prior, options.outlier_ratio) } else { seeded(model, &sub, options.outlier_ratio) };
        let screened = sub_fit.leap(seeded, &mut evaluations);
        if Some(k) == arc_index && best.as_ref().is_some_and(|b| screened.nll > b.nll + 0.1 * b.nll.abs()) {
            continue;
        }
        let refined = sub_fit.run(screened, START_ITERATIONS, &mut evaluations);
        if best.as_ref().is_none_or(|b| refined.nll < b.nll) {
            best = Some(refined);
        }
    }
    // The whole cloud from the best start's mixture (the rigid fit's posteriors would pull a
    // deformed start back towards the rigid basin).
    let fitted = full_fit.run(best.expect("at least one start"), FINAL_ITERATIONS, &mut evaluations);
    let state = fitted.model.state;
    let deformed_d: Vec<f64> = cloud.iter().map(|p| fitted.model.distance(p)).collect();
    let weights = if robust { inlier_posteriors(&deformed_d, fitted.sigma2, fitted.w, p0) } else { prior };
    // The information criterion of both models on the same inliers.
    let rigid_d = super::ems::radial_distances(&rigid_model, &cloud);
    let inliers: Vec<usize> = (0..cloud.len()).filter(|&i| weights[i] > 0.5).collect();
    let n = inliers.len().max(1) as f64;
    let bic = |d: &[f64], k: f64| n * (inliers.iter().map(|&i| d[i] * d[i]).sum::<f64>() / n).max(1e-300).ln() + k * n.ln();
    let (taper_free, bend_free) = free;
    let bic = [bic(&rigid_d, 11.0), bic(&deformed_d, 11.0 + 2.0 * (f64::from(u8::from(taper_free)) + f64::from(u8::from(bend_free))))];
    let keep_deformed = mode != DeformMode::Auto || bic[1] < bic[0];
    // The reported residual is the radial distance in the undeformed frame (the fit
    // documents' convention), world units.
    let (solid, used): (Solid, Vec<f64>) = if keep_deformed {
        let solid = world_solid(&state, &frame)?;
        (Solid::Deformed(solid), points.iter().map(|p| solid.radial_distance(p)).collect())
    } else {
        (Solid::Superellipsoid(rigid.superellipsoid), rigid_d.iter().map(|d| d * frame.scale).collect())
    };
    let posteriors = if keep_deformed { weights } else { rigid.inlier_posteriors.clone() };
    let kept: Vec<usize> = (0..cloud.len()).filter(|&i| posteriors[i] > 0.5).collect();
    let residual = if kept.is_empty() { 0.0 } else { (kept.iter().map(|&i| used[i].powi(2)).sum::<f64>() / kept.len() as f64).sqrt() };
    Ok(DeformedFit {
        inlier_ratio: kept.len() as f64 / cloud.len() as f64,
        rigid,
        solid,
        inlier_posteriors: posteriors,
        residual,
        bic,
        evaluations,
    })
}

/// Points of the subsample on which the starts are refined.
const SUBSAMPLE: usize = 400;
/// EM rounds (one Gauss–Newton step each) of a start after its first round, and of the best
/// start on the whole cloud; each run stops earlier when the likelihood settles to 1e-5.
const START_ITERATIONS: usize = 30;
const FINAL_ITERATIONS: usize = 20;

/// A state with its solid and the deformations it may use: what EM fits. Its distance is the
/// radial distance in the undeformed frame times the [`stretch`] (about the world distance),
/// its gradient the radial gradient times the stretch (whose own derivative is second order
/// at the noise level).
#[derive(Clone, Copy, Debug)]
struct Warped {
    state: State,
    solid: DeformedSuperellipsoid,
    free: (bool, bool),
}

impl Warped {
    fn new(state: State, free: (bool, bool)) -> Warped {
        Warped { solid: state.solid(&state.warp), state, free }
    }
}

impl Distance<N> for Warped {
    #[inline]
    fn distance_lazy(&self, p: &Point3<f64>, want: impl FnOnce(f64) -> bool) -> (f64, Option<[f64; N]>) {
        let (d, row, stretch) = self.state.residual(&self.solid, p, want);
        (d * stretch, row.map(|row| row.map(|g| g * stretch)))
    }

    fn distance(&self, p: &Point3<f64>) -> f64 {
        let (q, angle) = self.solid.undeform_with_angle(&Point3::from(self.state.model.local(p)));
        let (bend, taper) = self.solid.jacobians_at(&q, angle);
        let unposed = Model { rotation: Rotation3::identity(), translation: Vector3::zeros(), ..self.state.model };
        unposed.radial_distance(&q) * stretch(&(bend * taper), &q)
    }

    fn stepped(&self, step: &[f64; N], bounds: &Bounds) -> Warped {
        Warped::new(stepped(&self.state, step, bounds, self.free), self.free)
    }
}

type EmState = super::ems::State<Warped>;

/// The mixture of `model` with the posteriors `prior` of its points: σ² = Σz·d²/(3Σz), the
/// outlier share 1 − mean(z) (or the caller's).
fn mixture_of(model: Warped, cloud: &[Point3<f64>], prior: &[f64], outlier_ratio: Option<f64>) -> EmState {
    let total: f64 = prior.iter().sum();
    let weighted: f64 = cloud.iter().zip(prior).map(|(p, z)| z * model.distance(p).powi(2)).sum();
    let sigma2 = (weighted / (3.0 * total.max(1e-12))).max(1e-8);
    let w = outlier_ratio.unwrap_or((1.0 - total / prior.len() as f64).clamp(1e-3, 0.95));
    EmState { model, sigma2, w, nll: f64::INFINITY }
}

/// The mixture EMS seeds a start with: σ² a third of the median squared distance, the outlier
/// share the caller's or 0.3.
fn seeded(model: Warped, cloud: &[Point3<f64>], outlier_ratio: Option<f64>) -> EmState {
    let mut d2: Vec<f64> = cloud.iter().map(|p| model.distance(p).powi(2)).collect();
    d2.sort_by(f64::total_cmp);
    EmState { model, sigma2: (d2[d2.len() / 2] / 3.0).max(1e-4), w: outlier_ratio.unwrap_or(0.3), nll: f64::INFINITY }
}

/// Refinement of a state on one cloud: EMS's EM (one pass per round: posteriors, σ², w and a
/// damped Gauss–Newton step together), or, for the least-squares methods, Levenberg–Marquardt
/// on every point alike, its score the sum of squares.
struct Improve<'a> {
    cloud: &'a [Point3<f64>],
    p0: f64,
    outlier_ratio: Option<f64>,
    bounds: &'a Bounds,
    robust: bool,
    /// Points of the whole cloud, the unit of the passes counted.
    whole: usize,
}

impl Improve<'_> {
    /// EMS's mixture over this cloud.
    fn mixture(&self) -> Mixture<'_> {
        Mixture { cloud: self.cloud, p0: self.p0, fixed_w: self.outlier_ratio, bounds: self.bounds, evaluations: 0 }
    }

    /// Refines `state` for at most `iterations` rounds, adding the passes over the whole cloud
    /// to `passes`.
    fn run(&self, state: EmState, iterations: usize, passes: &mut usize) -> EmState {
        if !self.robust {
            return self.leap(state, passes);
        }
        let mut mixture = self.mixture();
        let out = mixture.run(EmState { nll: f64::INFINITY, ..state }, iterations);
        *passes += (mixture.evaluations * self.cloud.len()).div_ceil(self.whole);
        out
    }

    /// Levenberg–Marquardt to convergence with the points weighted by their posteriors under
    /// `state`'s mixture (EMS's own M-step) and held there, then the mixture of the new
    /// distances. A start's first round decides its basin, and this one carries it much further
    /// than one-step rounds, whose posteriors follow the model into the nearest basin: two
    /// clouds of seed 12 whose rigid fit is a fat shell (IoU 0.13 and 0.002 from one-step
    /// rounds) are recovered (0.97, 0.99), at the same count over the 960 clouds of seeds
    /// 11–26. Without the mixture (least squares) every point weighs alike and the score is
    /// the sum of squares.
    fn leap(&self, state: EmState, passes: &mut usize) -> EmState {
        let weights: Vec<f64> = if self.robust {
            let distances: Vec<f64> = self.cloud.iter().map(|p| state.model.distance(p)).collect();
            inlier_posteriors(&distances, state.sigma2, state.w, self.p0)
        } else {
            vec![1.0; self.cloud.len()]
        };
        let normal = |m: &Warped| {
            let mut normal = Normal::<N>::zero();
            for (p, &z) in self.cloud.iter().zip(&weights).filter(|(_, &z)| z > 1e-12) {
                match m.distance_lazy(p, |_| true) {
                    (d, Some(g)) if d.is_finite() && g.iter().all(|v| v.is_finite()) => normal.add(z, d, &g),
                    _ => normal.cost += z * 1e6,
                }
            }
            normal.mirror();
            normal
        };
        let (iterations, tolerance) = if self.robust { (15, 1e-3) } else { (60, 1e-4) };
        let (model, cost, evaluations) =
            descend(state.model, normal, |m: &Warped, step: &[f64; N]| m.stepped(step, self.bounds), iterations, tolerance);
        // With the mixture, three distance passes besides the descent's: the posteriors, σ² and
        // the likelihood.
        *passes += ((evaluations + if self.robust { 3 } else { 0 }) * self.cloud.len()).div_ceil(self.whole);
        if !self.robust {
            return EmState { model, sigma2: cost / (3.0 * self.cloud.len() as f64), w: 0.0, nll: cost };
        }
        let mut state = mixture_of(model, self.cloud, &weights, self.outlier_ratio);
        let mut mixture = self.mixture();
        state.nll = mixture.e_step(&state, &mut Vec::new());
        state
    }
}

/// A strongly bent solid (a horseshoe) whose rigid fit lays its axes across the bend: the arc
/// through the inliers in the cloud's plane of largest spread (the normalised frame's xy plane)
/// — a least-squares circle (Kåsa) of radius R — gives the bent axis: z along the arc's tangent
/// at its middle, bending towards the centre with k = 1/R, a3 = R × half the angle the points
/// span. `None` when the points do not follow an arc (residual over 0.6 R — a thick rod bent
/// tightly spreads its points by up to its half width, itself below R — less than 60° of it, or
/// R beyond ten times their spread).
fn arc_start(cloud: &[Point3<f64>], weights: &[f64]) -> Option<State> {
    let inliers: Vec<&Point3<f64>> = cloud.iter().zip(weights).filter(|(_, &w)| w > 0.5).map(|(p, _)| p).collect();
    if inliers.len() < 10 {
        return None;
    }
    let plane: Vec<nalgebra::Point2<f64>> = inliers.iter().map(|p| nalgebra::Point2::new(p.x, p.y)).collect();
    let centre = super::outline::circle_centre(&plane)?;
    let radii: Vec<f64> = plane.iter().map(|p| (p - centre).norm()).collect();
    let radius = radii.iter().sum::<f64>() / radii.len() as f64;
    let spread = plane.iter().map(|p| p.coords.norm()).fold(0.0, f64::max);
    let misfit = (radii.iter().map(|r| (r - radius).powi(2)).sum::<f64>() / radii.len() as f64).sqrt();
    if !(radius > 0.0 && radius < 10.0 * spread && misfit < 0.6 * radius) {
        return None;
    }
    let (sum_sin, sum_cos) = plane.iter().fold((0.0, 0.0), |(s, c), p| {
        let d = (p - centre) / radius;
        (s + d.y, c + d.x)
    });
    let middle = sum_sin.atan2(sum_cos);
    let half_span = plane
        .iter()
        .map(|p| {
            let d = p - centre;
            ((d.y.atan2(d.x) - middle + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI).abs()
        })
        .fold(0.0, f64::max);
    if half_span < std::f64::consts::FRAC_PI_6 {
        return None;
    }
    let (sm, cm) = middle.sin_cos();
    // x towards the centre of curvature, y out of the plane, z along the arc: right-handed.
    let axes = nalgebra::Matrix3::new(-cm, 0.0, -sm, -sm, 0.0, cm, 0.0, 1.0, 0.0);
    let mean_z = inliers.iter().map(|p| p.z).sum::<f64>() / inliers.len() as f64;
    // Half extents across the arc and out of its plane: the 90th percentiles (a few stray
    // points do not fatten the start).
    let percentile = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[(0.9 * (v.len() - 1) as f64) as usize].max(1e-3)
    };
    let thickness = percentile(radii.iter().map(|r| (r - radius).abs()).collect());
    let height = percentile(inliers.iter().map(|p| (p.z - mean_z).abs()).collect());
    let model = Model {
        eps: [1.0, 1.0],
        scale: [thickness, height, radius * half_span.min(0.95 * std::f64::consts::PI)],
        rotation: Rotation3::from_matrix_unchecked(axes),
        translation: Vector3::new(centre.x + radius * cm, centre.y + radius * sm, mean_z),
    };
    Some(State { model, warp: [0.0, 0.0, 0.9 / radius, 0.0] })
}

/// The rigid axes with ε1 = 1, re-centred on the inliers — along z at the middle of their
/// extent, a3 half of it (a strongly tapered solid's rigid fit sits off its middle), across z on
/// their axis (the intercept of x and y against the bow z²/2, or their mean without a bend) —
/// tapers from the slopes of |x| and |y| (off that bowed axis) against z over the inliers
/// (|x| ≈ c·(1 + Kx·z/a3)), the bend from how the inliers bow away from the axis, the widths at
/// the centre with the taper undone. The bend is clamped by the first step.
fn widths_start(model: &Model, cloud: &[Point3<f64>], weights: &[f64], (taper_free, bend_free): (bool, bool)) -> State {
    let mut local: Vec<Vector3<f64>> = cloud.iter().zip(weights).filter(|(_, &w)| w > 0.5).map(|(p, _)| model.local(p)).collect();
    if local.len() < 10 {
        return State { model: Model { eps: [1.0, model.eps[1]], ..*model }, warp: [0.0; 4] };
    }
    let n = local.len() as f64;
    // The least-squares line y ≈ intercept + slope·x over the inliers.
    let regress = |local: &[Vector3<f64>], x: &dyn Fn(&Vector3<f64>) -> f64, y: &dyn Fn(&Vector3<f64>) -> f64| -> (f64, f64) {
        let (mx, my) = local.iter().fold((0.0, 0.0), |(a, b), v| (a + x(v) / n, b + y(v) / n));
        let (cov, var) = local.iter().fold((0.0, 0.0), |(c, s), v| (c + (x(v) - mx) * (y(v) - my), s + (x(v) - mx).powi(2)));
        let slope = if var > 0.0 { cov / var } else { 0.0 };
        (my - slope * mx, slope)
    };
    // The extent between the 1st and 99th percentiles: a few outliers the rigid fit's
    // posteriors keep do not stretch it.
    let mut z: Vec<f64> = local.iter().map(|v| v.z).collect();
    z.sort_by(f64::total_cmp);
    let (lo, hi) = (z[(0.01 * (z.len() - 1) as f64) as usize], z[(0.99 * (z.len() - 1) as f64).ceil() as usize]);
    let a3 = if hi > lo { 0.5 * (hi - lo) } else { model.scale[2] };
    let mid = 0.5 * (lo + hi);
    local.iter_mut().for_each(|x| x.z -= mid);
    // A bend moves the axis by about b·z²/2 (b the bend vector): x and y against z²/2.
    let bow = |v: &Vector3<f64>| v.z * v.z / 2.0;
    type Coordinate = fn(&Vector3<f64>) -> f64;
    let (along_x, along_y): (Coordinate, Coordinate) = (|v| v.x, |v| v.y);
    let ((cx, bx), (cy, by)) = if bend_free {
        (regress(&local, &bow, &along_x), regress(&local, &bow, &along_y))
    } else {
        ((local.iter().map(|v| v.x).sum::<f64>() / n, 0.0), (local.iter().map(|v| v.y).sum::<f64>() / n, 0.0))
    };
    local.iter_mut().for_each(|x| (x.x, x.y) = (x.x - cx - bx * bow(x), x.y - cy - by * bow(x)));
    let taper = |coordinate: fn(&Vector3<f64>) -> f64| -> f64 {
        let (at_centre, slope) = regress(&local, &|v| v.z, &|v| coordinate(v).abs());
        if taper_free && at_centre > 0.0 {
            (slope * a3 / at_centre).clamp(-0.9, 0.9)
        } else {
            0.0
        }
    };
    let warp = [taper(along_x), taper(along_y), bx, by];
    // The semi-axes at the centre: the 95th percentile of each coordinate with the taper undone
    // (the rigid fit's widths average over the tapered extent).
    let untapered = |coordinate: fn(&Vector3<f64>) -> f64, k: f64| -> Option<f64> {
        let mut w: Vec<f64> =
            local.iter().map(|v| (1.0 + k * v.z / a3, v)).filter(|(f, _)| *f > 0.2).map(|(f, v)| coordinate(v).abs() / f).collect();
        (w.len() >= 10).then(|| {
            w.sort_by(f64::total_cmp);
            w[(0.95 * (w.len() - 1) as f64) as usize]
        })
    };
    let mut scale = model.scale;
    scale[2] = a3;
    for (axis, coordinate) in [(0, along_x), (1, along_y)] {
        if let Some(a) = untapered(coordinate, warp[axis]).filter(|a| *a > 0.0) {
            scale[axis] = a;
        }
    }
    let translation = model.translation + model.rotation * Vector3::new(cx, cy, mid);
    State { model: Model { eps: [1.0, model.eps[1]], scale, translation, ..*model }, warp }
}

/// A step of the 15 parameters: the rigid part as [`Model::stepped`], the taper within
/// [−0.99, 0.99] and the bend below 95 % of the curvature the shape allows.
fn stepped(state: &State, step: &[f64; N], bounds: &Bounds, (taper_free, bend_free): (bool, bool)) -> State {
    let rigid: [f64; 11] = std::array::from_fn(|k| step[k]);
    let model = state.model.stepped(&rigid, bounds);
    let mut warp = state.warp;
    if taper_free {
        warp[0] = (warp[0] + step[11]).clamp(-0.99, 0.99);
        warp[1] = (warp[1] + step[12]).clamp(-0.99, 0.99);
    }
    if bend_free {
        let (bx, by) = (warp[2] + step[13], warp[3] + step[14]);
        let angle = by.atan2(bx).to_degrees();
        let base = Superellipsoid::new(model.eps[0], model.eps[1], model.scale)
            .unwrap_or_else(|_| Superellipsoid::new(1.0, 1.0, [1.0; 3]).expect("a unit sphere"));
        let (pi_limit, fold_limit, _) = DeformedSuperellipsoid::curvature_limits(&base, [warp[0], warp[1]], angle);
        let limit = 0.95 * pi_limit.min(fold_limit);
        let k = bx.hypot(by);
        let shrink = if k > limit { limit / k } else { 1.0 };
        (warp[2], warp[3]) = (bx * shrink, by * shrink);
    }
    State { model, warp }
}

/// The world-frame deformed solid of a normalised state: curvature scales as 1/length, the
/// taper and the bending plane's angle are the same in every frame.
fn world_solid(state: &State, frame: &Frame) -> Result<DeformedSuperellipsoid, Error> {
    let base = world_superellipsoid(&state.model, frame)?;
    let mut deformation = deformation(&state.warp);
    deformation.bend.curvature /= frame.scale;
    // Rounding of the frame can push a bend a hair past its limit: take it back inside.
    let (pi_limit, fold_limit, _) = DeformedSuperellipsoid::curvature_limits(&base, deformation.taper, deformation.bend.angle_deg);
    deformation.bend.curvature = deformation.bend.curvature.min(0.999 * pi_limit.min(fold_limit));
    DeformedSuperellipsoid::new(base, deformation)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gradient_matches_differences() {
        let state = State {
            model: Model {
                eps: [0.7, 1.2],
                scale: [0.4, 0.5, 1.3],
                rotation: Rotation3::from_euler_angles(0.3, -0.4, 1.2),
                translation: Vector3::new(0.2, -0.1, 0.3),
            },
            warp: [0.3, -0.2, 0.25, -0.15],
        };
        let bounds = Bounds { eps: [1e-3, 4.0], scale: [1e-6, 1e6] };
        let residual = |s: &State, p: &Point3<f64>| {
            let (d, g, _) = s.residual(&s.solid(&s.warp), p, |_| true);
            (d, g.expect("a finite gradient"))
        };
        for p in [Point3::new(0.5, 0.4, -0.3), Point3::new(-0.8, 0.9, 0.5), Point3::new(0.1, 0.05, 1.0)] {
            let (_, g) = residual(&state, &p);
            for k in 0..N {
                let h = 1e-6;
                let mut step = [0.0; N];
                step[k] = h;
                let plus = residual(&stepped(&state, &step, &bounds, (true, true)), &p).0;
                step[k] = -h;
                let minus = residual(&stepped(&state, &step, &bounds, (true, true)), &p).0;
                let fd = (plus - minus) / (2.0 * h);
                assert!((fd - g[k]).abs() < 1e-5 * (1.0 + g[k].abs()), "parameter {k} at {p}: fd {fd} vs {}", g[k]);
            }
        }
    }
}
