//! Recovery of one superquadric from a point cloud: Solina–Bajcsy least squares, radial-distance
//! least squares, and the probabilistic EMS method (Liu et al., CVPR 2022).
//!
//! Every method works on a normalised copy of the cloud — centred on its centroid, turned into
//! its principal axes, scaled to unit RMS radius and rounded to 2⁻²⁶ of it — so defaults mean the
//! same at any units, and maps the result back; the fit of a cloud scaled by k or moved rigidly
//! is the fit of the original scaled or moved likewise, to the last bit in all but freak cases.

mod cpoint_outline;
mod deformed;
mod ems;
mod lm;
pub mod metrics;
mod model;
mod noise;
mod outline;
mod rose;
mod sdf;
mod spiral;
mod supertoroid;

pub use deformed::{fit_deformed, fit_deformed_from, DeformMode, DeformedFit};
pub use outline::{fit_outline, OutlineFit, OutlineOptions};
pub use rose::{MAX_K as ROSE_MAX_K, MAX_Q as ROSE_MAX_Q};
pub use sdf::{fit_sdf, SdfFit};
pub use spiral::Spiral;
pub use supertoroid::{fit_supertoroid, has_ring_hole, superellipsoid_bic, FitModel, ToroidFit};

use crate::math::principal::{principal_frame, round_normalised, PrincipalFrame};
use crate::solid::Superellipsoid;
use crate::{Error, Pose};
use model::{Bounds, Model};
use nalgebra::{Matrix3, Point3, Rotation3, SymmetricEigen, UnitQuaternion, Vector3};

/// Which objective to minimise.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FitMethod {
    /// EMS: a Gaussian–uniform mixture on the radial distance, fitted by EM with weighted
    /// Levenberg–Marquardt M-steps and switching between similar parameter sets.
    Ems,
    /// Least squares on the radial (Euclidean along the ray) distance.
    Radial,
    /// Solina & Bajcsy (1990): least squares on √(a1a2a3)(F^ε1 − 1).
    Lsq,
}

impl std::str::FromStr for FitMethod {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "ems" => Ok(FitMethod::Ems),
            "radial" => Ok(FitMethod::Radial),
            "lsq" => Ok(FitMethod::Lsq),
            _ => Err(Error::invalid("method", s, "expected ems, radial or lsq")),
        }
    }
}

impl FitMethod {
    /// The name used in the fit JSON.
    pub fn name(&self) -> &'static str {
        match self {
            FitMethod::Ems => "ems",
            FitMethod::Radial => "radial",
            FitMethod::Lsq => "lsq",
        }
    }
}

/// Options of [`fit`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions {
    /// The objective.
    pub method: FitMethod,
    /// EMS: the prior probability that a point is an outlier. `None` estimates it from the data
    /// (the EM update of the mixture weight), which is what makes 50 % outliers work.
    pub outlier_ratio: Option<f64>,
    /// Bounds on ε1, ε2.
    pub eps_bounds: [f64; 2],
    /// EMS: how far every start is taken before the starts are ranked.
    pub screening: Screening,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions { method: FitMethod::Ems, outlier_ratio: None, eps_bounds: [0.004, 2.0], screening: Screening::Converged }
    }
}

impl FitOptions {
    /// Checks the options a caller set: ε bounds with 0 < lower < upper ≤ 4, an outlier prior
    /// in [0, 0.99]. [`fit`] calls it; a batch calls it once before its first input.
    pub fn check(&self) -> Result<(), Error> {
        let [lo, hi] = self.eps_bounds;
        if !(lo > 0.0 && lo < hi && hi <= crate::solid::MAX_EPS) {
            return Err(Error::invalid("eps_bounds", format!("[{lo}, {hi}]"), "need 0 < lower < upper ≤ 4"));
        }
        if let Some(w) = self.outlier_ratio {
            crate::check_range("outlier_ratio", w, 0.0, 0.99, false)?;
        }
        Ok(())
    }
}

/// How EMS ranks its starts (each in three axis orders) before refining the likeliest.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Screening {
    /// After 15 EM rounds on 100 points, the best three refined further: one object seen in
    /// part or among many outliers (measured on 30 % views of 300 points: 94 % above IoU 0.9,
    /// against 86 % ranked after 4 rounds). A fit whose inliers span little of two or more of
    /// its axes — a patch explained as a sliver of a far larger solid — also runs every
    /// screened start that spans the patch to convergence, and keeps the likeliest. The default.
    Converged,
    /// After 4 rounds, the best two refined: regions of a larger object, as shape abstraction
    /// fits them, where a start taken far enough to explain the whole region as one fat solid
    /// outranks the tight fit of its main part (measured: 88 % against 80 % of synthetic
    /// multi-part objects above IoU 0.9), and ~2× cheaper. No second look at slivers: a region
    /// is often one (its cost judges the fat solid), and looking costs 11 % of an abstraction.
    Quick,
}

impl Screening {
    /// EM rounds per start, the starts kept for refinement, and whether a sliver is looked at
    /// again.
    fn search(self) -> ems::Search {
        match self {
            Screening::Converged => ems::Search { rounds: 15, survivors: 3, rescue: true },
            Screening::Quick => ems::Search { rounds: 4, survivors: 2, rescue: false },
        }
    }
}

/// A recovered superquadric.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The superquadric, world frame.
    pub superellipsoid: Superellipsoid,
    /// Per input point, the posterior probability that it is an inlier (1 for the
    /// least-squares methods).
    pub inlier_posteriors: Vec<f64>,
    /// Share of points with inlier posterior > 1/2.
    pub inlier_ratio: f64,
    /// RMS radial distance of the inliers (posterior > 1/2), world units.
    pub residual: f64,
    /// Passes over the cloud (residual and Jacobian evaluations).
    pub evaluations: usize,
    /// Per semi-axis a1, a2, a3: the share of the solid's extent along that axis that the
    /// inliers span, (max − min of their shape-frame coordinate)/(2·a_k), in [0, 1]. A partial
    /// view leaves an axis below ~0.6: its far side was not seen and the size along it rests on
    /// the superquadric's symmetry alone — [`Fit::unobserved_axes`] names them.
    pub observed_extent: [f64; 3],
}

impl Fit {
    /// Below this share of an axis spanned by the inliers, the extent along it is reported as
    /// unobserved.
    pub const OBSERVED_EXTENT_MIN: f64 = 0.6;

    /// The semi-axes (0 = a1, 1 = a2, 2 = a3) whose extent the inliers do not span (see
    /// [`Fit::observed_extent`]).
    pub fn unobserved_axes(&self) -> Vec<usize> {
        (0..3).filter(|&k| self.observed_extent[k] < Self::OBSERVED_EXTENT_MIN).collect()
    }
}

/// Per semi-axis of `model`, the share of its extent spanned by the `inliers` (see
/// [`Fit::observed_extent`]).
fn observed_extent(model: &Model, cloud: &[Point3<f64>], inliers: &[usize]) -> [f64; 3] {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for &i in inliers {
        let x = model.local(&cloud[i]);
        lo = lo.inf(&x);
        hi = hi.sup(&x);
    }
    [0, 1, 2].map(|k| if inliers.is_empty() { 0.0 } else { ((hi[k] - lo[k]) / (2.0 * model.scale[k])).clamp(0.0, 1.0) })
}

/// The normalisation applied before fitting: q = Rᵀ(p − centre)/scale, with R the cloud's
/// principal axes. Fitting in this frame makes every later step — starts, the dense-core grid,
/// the outliers' bounding box, subsamples — blind to the pose and units of the input.
#[derive(Clone, Copy, Debug)]
struct Frame {
    centre: Vector3<f64>,
    scale: f64,
    rotation: Rotation3<f64>,
}

/// Principal axes of a cloud (eigen-decomposition of its covariance).
type Axes = SymmetricEigen<f64, nalgebra::U3>;

/// Checks the cloud and returns its normalised copy with the frame and its principal axes (the
/// coordinate axes, variances in decreasing order).
fn normalise(points: &[Point3<f64>]) -> Result<(Vec<Point3<f64>>, Frame, Axes), Error> {
    const MIN_POINTS: usize = 10;
    if points.len() < MIN_POINTS {
        return Err(Error::InvalidInput(format!("{} points; a fit needs at least {MIN_POINTS}", points.len())));
    }
    if let Some((i, p)) = points.iter().enumerate().find(|(_, p)| !p.coords.iter().all(|c| c.is_finite())) {
        return Err(Error::InvalidInput(format!("point {i} is not finite: {p}")));
    }
    let Some(PrincipalFrame { centroid: centre, rms_radius: scale, rotation, variances }) = principal_frame(points) else {
        return Err(Error::InvalidInput("all points are identical".into()));
    };
    if variances[1] < 1e-12 * variances[0] {
        return Err(Error::InvalidInput("the points are collinear".into()));
    }
    // Rounded to 2⁻²⁶ of the RMS radius: a moved, turned or rescaled cloud gives the same bits.
    let normalised =
        points.iter().map(|p| Point3::from(round_normalised(rotation.inverse_transform_vector(&(p.coords - centre)) / scale))).collect();
    let axes = Axes { eigenvectors: Matrix3::identity(), eigenvalues: variances };
    Ok((normalised, Frame { centre, scale, rotation }, axes))
}

/// The denser half of the cloud — the points whose grid cell holds at least the median count
/// — which are surface points when outliers are scattered through the volume (uniform or
/// Gaussian clutter is far sparser than a sampled surface). The cells are three times the
/// spacing of points spread over a unit sphere's area (the cloud is normalised to unit RMS
/// radius), so a surface cell holds ~10 points; counting by sorted cell keys keeps this cheap
/// (a k-d tree's 9-nearest-neighbour queries cost ~15 % of a whole fit). The normalised cloud
/// is in its principal frame, so the grid is aligned with the principal axes and centred on the
/// centroid: a rotated or moved cloud has the same core.
fn dense_core(cloud: &[Point3<f64>]) -> Option<Vec<Point3<f64>>> {
    if cloud.len() < 40 {
        return None;
    }
    let cell = 3.0 * (4.0 * std::f64::consts::PI / cloud.len() as f64).sqrt();
    let key = |p: &Point3<f64>| -> u64 {
        // 21 bits per axis: the normalised cloud spans far fewer cells.
        let c = |v: f64| ((v / cell).floor() as i64 + (1 << 20)).clamp(0, (1 << 21) - 1) as u64;
        (c(p.x) << 42) | (c(p.y) << 21) | c(p.z)
    };
    let keys: Vec<u64> = cloud.iter().map(key).collect();
    let mut sorted = keys.clone();
    sorted.sort_unstable();
    let count = |k: u64| sorted.partition_point(|&s| s <= k) - sorted.partition_point(|&s| s < k);
    let counts: Vec<usize> = keys.iter().map(|&k| count(k)).collect();
    let mut ranked = counts.clone();
    ranked.sort_unstable();
    let median = ranked[ranked.len() / 2];
    let core: Vec<Point3<f64>> = cloud.iter().zip(&counts).filter(|(_, &c)| c >= median).map(|(p, _)| *p).collect();
    (core.len() >= 10).then_some(core)
}

/// Every k-th point, about `n` of them, or all the points when there are fewer than 2n.
fn every_kth(cloud: &[Point3<f64>], n: usize) -> std::borrow::Cow<'_, [Point3<f64>]> {
    if cloud.len() > 2 * n {
        cloud.iter().step_by(cloud.len().div_ceil(n)).copied().collect::<Vec<_>>().into()
    } else {
        cloud.into()
    }
}

/// Centroid and principal axes of points.
fn principal_axes(points: &[Point3<f64>]) -> (Vector3<f64>, Axes) {
    let n = points.len() as f64;
    let centre = points.iter().fold(Vector3::zeros(), |acc, p| acc + p.coords) / n;
    let cov = points.iter().fold(Matrix3::zeros(), |acc, p| {
        let d = p.coords - centre;
        acc + d * d.transpose()
    }) / n;
    (centre, SymmetricEigen::new(cov))
}

/// Initial model from the principal axes: semi-axis √(3λ) along each eigenvector (the
/// variance of a uniform distribution on [−a, a]), ε = (1, 1), centred on the centroid.
fn initial_model(eigen: &Axes) -> Model {
    let mut axes = eigen.eigenvectors;
    if axes.determinant() < 0.0 {
        axes.column_mut(2).neg_mut();
    }
    let rotation = Rotation3::from_matrix_unchecked(axes);
    let scale = [0, 1, 2].map(|k| (3.0 * eigen.eigenvalues[k].max(0.0)).sqrt().max(0.05));
    Model { eps: [1.0, 1.0], scale, rotation, translation: Vector3::zeros() }
}

/// The ellipsoid of the algebraic quadric fit to the points: the quadric xᵀAx + 2bᵀx + c = 0
/// whose coefficient vector (unit norm) minimises Σ(quadric value)², the smallest eigenvector of
/// the 10 × 10 scatter of the monomials. A patch of a smooth surface pins down its quadric far
/// better than its principal axes do — those describe the patch, not the solid it bounds — so this
/// is the start that reaches the object's centre from a partial view. `None` when the best quadric
/// is not an ellipsoid (a hyperboloid, a plane, a cylinder).
fn quadric_start(points: &[Point3<f64>]) -> Option<Model> {
    let monomials = |p: &Point3<f64>| {
        let (x, y, z) = (p.x, p.y, p.z);
        // √2 on the cross terms makes |coefficients|² = ‖A‖²_F + |b|² + c², so the fit of a
        // rotated cloud is the rotated fit.
        let r = std::f64::consts::SQRT_2;
        nalgebra::SVector::<f64, 10>::from([x * x, y * y, z * z, r * x * y, r * x * z, r * y * z, 2.0 * x, 2.0 * y, 2.0 * z, 1.0])
    };
    let scatter = points.iter().fold(nalgebra::SMatrix::<f64, 10, 10>::zeros(), |acc, p| {
        let m = monomials(p);
        acc + m * m.transpose()
    });
    let eigen = SymmetricEigen::new(scatter);
    let smallest = (0..10).min_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]))?;
    let v = eigen.eigenvectors.column(smallest);
    let (a12, a13, a23) =
        (v[3] * std::f64::consts::FRAC_1_SQRT_2, v[4] * std::f64::consts::FRAC_1_SQRT_2, v[5] * std::f64::consts::FRAC_1_SQRT_2);
    let a = Matrix3::new(v[0], a12, a13, a12, v[1], a23, a13, a23, v[2]);
    let b = Vector3::new(v[6], v[7], v[8]);
    let centre = -a.try_inverse()? * b;
    // (x − x₀)ᵀA(x − x₀) = bᵀA⁻¹b − c = k: an ellipsoid when A/k is positive definite.
    let k = -b.dot(&centre) - v[9];
    let shape = SymmetricEigen::new(a / k);
    if !shape.eigenvalues.iter().all(|&l| l > 0.0) || !centre.iter().all(|c| c.is_finite()) {
        return None;
    }
    let mut axes = shape.eigenvectors;
    if axes.determinant() < 0.0 {
        axes.column_mut(2).neg_mut();
    }
    Some(Model {
        eps: [1.0, 1.0],
        scale: [0, 1, 2].map(|i| (1.0 / shape.eigenvalues[i].sqrt()).clamp(0.05, 10.0)),
        rotation: Rotation3::from_matrix_unchecked(axes),
        translation: centre,
    })
}

/// The sphere of the algebraic fit |p|² = 2c·p + k (linear least squares): from a patch of a
/// convex surface, a centre behind the patch where the solid's centre is.
fn sphere_start(points: &[Point3<f64>], eigen: &Axes) -> Option<Model> {
    let mut normal = nalgebra::Matrix4::<f64>::zeros();
    let mut rhs = nalgebra::Vector4::<f64>::zeros();
    for p in points {
        let row = nalgebra::Vector4::new(2.0 * p.x, 2.0 * p.y, 2.0 * p.z, 1.0);
        normal += row * row.transpose();
        rhs += row * p.coords.norm_squared();
    }
    let sol = normal.cholesky()?.solve(&rhs);
    let centre = Vector3::new(sol[0], sol[1], sol[2]);
    let r2 = sol[3] + centre.norm_squared();
    if r2.is_nan() || r2 <= 0.0 || !centre.iter().all(|c| c.is_finite()) || centre.norm() > 10.0 {
        return None;
    }
    let r = r2.sqrt().clamp(0.05, 10.0);
    Some(Model { translation: centre, scale: [r; 3], ..initial_model(eigen) })
}

/// An inlier RMS radial distance (normalised cloud: unit RMS radius) below which a fit is never
/// looked at again.
const VISIBLE_RESIDUAL: f64 = 1e-4;
/// A fit whose inliers' RMS exceeds this many times the surface noise gets a second look.
const WRONG_OPTIMUM_NOISE: f64 = 3.0;
/// The exponents ε1, ε2 of the second look's sphere starts (each pair but the first start's).
const SECOND_LOOK_EPS: [f64; 3] = [0.3, 1.0, 1.7];

fn bounds(options: &FitOptions) -> Bounds {
    Bounds { eps: options.eps_bounds, scale: [1e-3, 20.0] }
}

/// Fits one superquadric to `points` (world frame) by `options.method`.
///
/// Errors on fewer than 10 points, non-finite coordinates, identical or collinear points.
/// Deterministic: the same input gives the same output bits.
pub fn fit(points: &[Point3<f64>], options: &FitOptions) -> Result<Fit, Error> {
    fit_with_start(points, options, None)
}

/// [`fit`] that also starts from `start` (e.g. the previous fit of a cloud that changed a
/// little), keeping whichever start converges to the likelier model (EMS) or lower cost.
pub fn fit_from(points: &[Point3<f64>], start: &Superellipsoid, options: &FitOptions) -> Result<Fit, Error> {
    fit_with_start(points, options, Some(start))
}

/// The model of a world-frame superellipsoid in the normalised frame.
fn normalised_model(s: &Superellipsoid, frame: &Frame) -> Model {
    let m = Model::of(s);
    Model {
        scale: m.scale.map(|a| a / frame.scale),
        rotation: frame.rotation.inverse() * m.rotation,
        translation: frame.rotation.inverse_transform_vector(&(m.translation - frame.centre)) / frame.scale,
        ..m
    }
}

fn fit_with_start(points: &[Point3<f64>], options: &FitOptions, warm: Option<&Superellipsoid>) -> Result<Fit, Error> {
    options.check()?;
    let (cloud, frame, eigen) = normalise(points)?;
    let start = initial_model(&eigen);
    // The starts are statistics of the cloud's shape, which 20 000 points fix as well as millions.
    const START_POINTS: usize = 20_000;
    let start_cloud = every_kth(&cloud, START_POINTS);
    let core = dense_core(&start_cloud);
    let dense_start = core.as_ref().map(|core| {
        let (centre, axes) = principal_axes(core);
        Model { translation: centre, ..initial_model(&axes) }
    });
    let bounds = bounds(options);
    let (model, posteriors, distances, evaluations) = match options.method {
        FitMethod::Ems => {
            // Outliers inflate the principal extents of the whole cloud: also start from the dense
            // core; a partial view's principal axes describe the patch, not the solid: also start
            // from the fitted quadric and sphere, whose centres lie behind the patch.
            let warm = warm.map(|s| normalised_model(s, &frame));
            let starts: Vec<Model> = [warm, Some(start), dense_start, quadric_start(&start_cloud), sphere_start(&start_cloud, &eigen)]
                .into_iter()
                .flatten()
                .collect();
            // A view whose fit misses the points by far more than the surface's own noise is
            // at a wrong optimum: clean 30 % views of flat-faced solids ended as solids 1.4–30×
            // their volume whose surface missed the patch by 1–10 % of its size, where the
            // sphere start with other exponents reaches the truth. Those starts are then searched
            // too. Only views (an axis not spanned): a whole object no superquadric fits (a
            // scanned animal) misses its points as much, and more starts only cost it time.
            let second_look = |model: &Model, distances: &[f64], inlier: &[f64]| -> Vec<Model> {
                let inliers: Vec<usize> = (0..inlier.len()).filter(|&i| inlier[i] > 0.5).collect();
                let rms = rms_of(distances, &inliers);
                let view = || observed_extent(model, &cloud, &inliers).iter().any(|&e| e < Fit::OBSERVED_EXTENT_MIN);
                if !(rms > VISIBLE_RESIDUAL && view()) || rms <= WRONG_OPTIMUM_NOISE * noise::surface_noise(&start_cloud) {
                    return Vec::new();
                }
                let Some(sphere) = sphere_start(&start_cloud, &eigen) else {
                    return Vec::new();
                };
                SECOND_LOOK_EPS
                    .iter()
                    .flat_map(|&e1| SECOND_LOOK_EPS.map(|e2| [e1, e2]))
                    .filter(|&eps| eps != sphere.eps)
                    .map(|eps| Model { eps, ..sphere })
                    .collect()
            };
            ems::ems(&cloud, core.as_deref(), &starts, options.outlier_ratio, options.screening.search(), &bounds, &second_look)
        }
        FitMethod::Radial | FitMethod::Lsq => {
            let normal = |m: &Model| match options.method {
                FitMethod::Lsq => lm::accumulate(m, &cloud, None, &|m: &Model, _, p: &Point3<f64>| m.implicit(p)),
                _ => lm::radial_normal(m, &cloud, None, |_, d| (d, true)),
            };
            let mut best = least_squares(start, normal, &bounds);
            if let Some(warm) = warm {
                let m = lm::minimise(normalised_model(warm, &frame), normal, &bounds, 60, 1e-10);
                if m.cost < best.cost {
                    best = lm::Minimum { evaluations: best.evaluations + m.evaluations, ..m };
                }
            }
            (best.model, vec![1.0; cloud.len()], ems::radial_distances(&best.model, &cloud), best.evaluations)
        }
    };
    let world = world_superellipsoid(&model, &frame)?;
    let inliers: Vec<usize> = (0..cloud.len()).filter(|&i| posteriors[i] > 0.5).collect();
    let residual = rms_of(&distances, &inliers) * frame.scale;
    Ok(Fit {
        superellipsoid: world,
        inlier_ratio: inliers.len() as f64 / cloud.len() as f64,
        inlier_posteriors: posteriors,
        residual,
        evaluations,
        observed_extent: observed_extent(&model, &cloud, &inliers),
    })
}

/// RMS of `distances` over `indices` (0 for none).
fn rms_of(distances: &[f64], indices: &[usize]) -> f64 {
    if indices.is_empty() {
        return 0.0;
    }
    (indices.iter().map(|&i| distances[i].powi(2)).sum::<f64>() / indices.len() as f64).sqrt()
}

/// The world-frame superellipsoid of a model fitted in the normalised `frame`.
fn world_superellipsoid(model: &Model, frame: &Frame) -> Result<Superellipsoid, Error> {
    Superellipsoid::new(
        model.eps[0].clamp(crate::solid::MIN_EPS, crate::solid::MAX_EPS),
        model.eps[1].clamp(crate::solid::MIN_EPS, crate::solid::MAX_EPS),
        model.scale.map(|a| a * frame.scale),
    )?
    .with_pose(Pose::from_parts(
        (frame.rotation * model.translation * frame.scale + frame.centre).into(),
        UnitQuaternion::from_rotation_matrix(&(frame.rotation * model.rotation)),
    ))
}

/// Plain least squares from the start and from its "similar" alternatives; the lowest cost wins.
fn least_squares(start: Model, normal: impl Fn(&Model) -> lm::Normal + Copy, bounds: &Bounds) -> lm::Minimum {
    let mut evaluations = 0;
    let mut best: Option<lm::Minimum> = None;
    for candidate in ems::axis_orders(&start) {
        let m = lm::minimise(candidate, normal, bounds, 60, 1e-10);
        evaluations += m.evaluations;
        if best.as_ref().is_none_or(|b| m.cost < b.cost) {
            best = Some(m);
        }
    }
    lm::Minimum { evaluations, ..best.expect("at least one candidate") }
}

/// The signed radial distance of a world point to `s`: |x|(1 − F(x)^(−ε1/2)) with x in the
/// shape frame, negative inside — the distance along the ray from the centre, which equals the
/// Euclidean distance on spheres and overestimates it elsewhere.
pub fn signed_radial_distance(s: &Superellipsoid, p: &Point3<f64>) -> f64 {
    Model::of(s).radial_distance(p)
}

/// The signed radial distance d = |x|(1 − F(x)^(−ε1/2)) of a world point to `s` (x in the
/// shape frame; negative inside) and its gradient with respect to (ε1, ε2, a1, a2, a3,
/// δ1, δ2, δ3, t1, t2, t3), where δ is a rotation vector applied on the right of the pose's
/// rotation (R·exp(\[δ\]×)) and t the translation: the kernel every fit evaluates, exposed for
/// custom optimisers.
pub fn radial_residual(s: &Superellipsoid, p: &Point3<f64>) -> (f64, [f64; 11]) {
    Model::of(s).radial(p)
}
