//! # supershape-abstract
//!
//! Shape abstraction: a whole object — a point cloud, a triangle mesh or a signed distance
//! field — as a handful of superquadrics, for grasping, collision checking and planning.
//!
//! Two methods, both working on a copy of the input normalised to its bounding box (centre at
//! the origin, diagonal 1), so every default means the same at any units. A point cloud is also
//! turned into its principal axes and rounded to 2⁻²⁶ of the diagonal, so the result of a scaled
//! or rigidly moved cloud is the original result scaled or moved likewise (up to the axes its
//! covariance leaves undetermined); a mesh's grid stays aligned with the mesh's axes:
//! - [`Method::Hierarchical`] (point clouds; the default for them): hierarchical EMS followed
//!   by a joint refinement with split, merge and prune moves on one cost, the carving of hollows
//!   and bores into subtracted parts, and — when there are none — a refinement that charges
//!   bulges past the data more (see `cloud.rs`, `carve.rs`).
//! - [`Method::Marching`] (closed meshes; the default for them): Marching-Primitives on a signed
//!   distance grid of the mesh (see `marching.rs`).
//!
//! ```
//! use supershape::sample::synth::synthesize_multi;
//! use supershape_abstract::{abstract_points, AbstractOptions};
//!
//! let object = synthesize_multi(1, 0, 3000, 0.002)?;
//! let result = abstract_points(&object.points, &AbstractOptions::default(), &|_| {})?;
//! assert!(!result.primitives.is_empty() && result.primitives.len() <= 20);
//! # Ok::<(), supershape::Error>(())
//! ```

mod carve;
mod cloud;
mod cluster;
pub mod eval;
mod grid;
mod marching;
mod surface;

pub use grid::{MeshSolid, SdfGrid};

use nalgebra::{Point3, Rotation3, UnitQuaternion, Vector3};
use supershape::implicit::{Blend, Csg, Primitive};
use supershape::math::principal::{principal_frame, round_normalised};
use supershape::mesh::TriMesh;
use supershape::solid::{Bend, Deformation, DeformedSuperellipsoid, Solid, Supertoroid};
use supershape::{Error, Pose, Superellipsoid};

/// How to abstract.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Hierarchical EMS with split/merge/prune refinement (point clouds).
    Hierarchical,
    /// Marching-Primitives on a signed distance grid (closed meshes, SDFs).
    Marching,
    /// No method ran: one superquadric or supertoroid explains the input (see
    /// [`abstract_mesh`]); never asked for, only reported.
    OnePart,
}

impl Method {
    /// The name used on the command line and in JSON.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Hierarchical => "hierarchical",
            Method::Marching => "marching",
            Method::OnePart => "one-part",
        }
    }
}

impl std::str::FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "hierarchical" | "ems" => Ok(Method::Hierarchical),
            "marching" | "mp" => Ok(Method::Marching),
            _ => Err(Error::invalid("method", s, "expected hierarchical or marching")),
        }
    }
}

/// Options of the abstraction. Lengths are fractions of the diagonal of the input's bounding
/// box along its principal axes (rotation-invariant; the axis-aligned box's for boxy objects
/// aligned with the axes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AbstractOptions {
    /// The method; `None` picks by input (hierarchical for clouds and open meshes, marching
    /// for closed meshes).
    pub method: Option<Method>,
    /// Most primitives returned.
    pub max_primitives: usize,
    /// Distance within which a primitive explains a point (raised to 3σ of the noise when the
    /// noise is larger).
    pub tolerance: f64,
    /// Least share of the points a primitive must explain (hierarchical).
    pub min_share: f64,
    /// Cells of the signed distance grid along the longest side (marching).
    pub resolution: usize,
    /// Whether parts may be tapered and bent (hierarchical): refits and merges also try the
    /// deformed fit, kept where it lowers the cost — one bent part for a curved limb that rigid
    /// parts explain only as a chain.
    pub deform: bool,
}

impl Default for AbstractOptions {
    fn default() -> Self {
        AbstractOptions { method: None, max_primitives: 20, tolerance: 0.01, min_share: 0.005, resolution: 100, deform: false }
    }
}

impl AbstractOptions {
    /// Checks every option's range (the abstraction calls it; a batch calls it once first).
    pub fn check(&self) -> Result<(), Error> {
        if self.method == Some(Method::OnePart) {
            return Err(Error::invalid("method", "one-part", "a result, not a method: leave the method unset to allow it"));
        }
        if !(1..=200).contains(&self.max_primitives) {
            return Err(Error::invalid("max_primitives", self.max_primitives, "expected 1 to 200"));
        }
        supershape::check_range("tolerance", self.tolerance, 1e-4, 0.2, false)?;
        supershape::check_range("min_share", self.min_share, 1e-4, 0.5, false)?;
        if !(16..=256).contains(&self.resolution) {
            return Err(Error::invalid("resolution", self.resolution, "expected 16 to 256 cells"));
        }
        Ok(())
    }
}

/// The result of an abstraction.
#[derive(Clone, Debug, PartialEq)]
pub struct Abstraction {
    /// The primitives, world frame — each before its deformation (so exactly the part when
    /// `deformations` holds none for it, always the case unless [`AbstractOptions::deform`]; the
    /// exact parts are [`Abstraction::parts`]).
    pub primitives: Vec<Superellipsoid>,
    /// Per primitive, its taper and bend in its own frame ([`Deformation::NONE`] for a rigid one).
    pub deformations: Vec<Deformation>,
    /// Parts that are supertoroids, world frame — a ring, a tyre: the one-part answer when one
    /// supertoroid explains the input (the hierarchical and marching methods use none yet).
    /// The object is ⋃ primitives ∪ ⋃ toroids − ⋃ subtracted.
    pub toroids: Vec<Supertoroid>,
    /// Parts subtracted from the union of the primitives, world frame: the object is
    /// ⋃ primitives − ⋃ subtracted. Cavities — the inside of a mug, a bore — whose walls the
    /// points show (hierarchical method); empty when there are none.
    pub subtracted: Vec<DeformedSuperellipsoid>,
    /// Per input point (clouds) the part that explains it — an index into `primitives`,
    /// `primitives.len() + t` for `toroids[t]`, then `primitives.len() + toroids.len() + j` for
    /// `subtracted[j]` — `None` for points farther than twice the
    /// tolerance from every part's exposed surface (outliers); empty for mesh input.
    pub labels: Vec<Option<usize>>,
    /// The method used.
    pub method: Method,
    /// Share of the input points (for meshes, of surface samples) within the tolerance.
    pub coverage: f64,
    /// The tolerance used, world units.
    pub tolerance: f64,
}

impl Abstraction {
    /// The parts as they are: each primitive with its deformation.
    pub fn parts(&self) -> Result<Vec<DeformedSuperellipsoid>, Error> {
        self.primitives.iter().zip(&self.deformations).map(|(&s, &d)| DeformedSuperellipsoid::new(s, d)).collect()
    }

    /// Every part as a solid, in the labels' order: the primitives (deformed ones as they are),
    /// then the toroids.
    pub fn solids(&self) -> Result<Vec<Solid>, Error> {
        let parts =
            self.parts()?
                .into_iter()
                .map(|p| if p.deformation().is_none() { Solid::Superellipsoid(*p.base()) } else { Solid::Deformed(p) });
        Ok(parts.chain(self.toroids.iter().map(|&t| Solid::Supertoroid(t))).collect())
    }

    /// The object as one solid: the union of the parts less the union of the subtracted parts,
    /// an R-function field with min/max blends (exact zero set), to mesh with
    /// [`supershape::mesh::isosurface::mesh_field`] or query inside/outside.
    pub fn csg(&self) -> Result<Csg, Error> {
        let field = |parts: Vec<Solid>| -> Result<Vec<Csg>, Error> {
            parts.into_iter().map(|p| Ok(Csg::primitive(Primitive::solid(p)?))).collect()
        };
        let union = Csg::union(field(self.solids()?)?, Blend::MinMax)?;
        if self.subtracted.is_empty() {
            return Ok(union);
        }
        Csg::difference(union, field(self.subtracted.iter().map(|&p| Solid::Deformed(p)).collect())?, Blend::MinMax)
    }

    /// How many parts are tapered or bent.
    pub fn deformed_count(&self) -> usize {
        self.deformations.iter().filter(|d| !d.is_none()).count()
    }
}

/// The normalisation q = Rᵀ(p − centre)/scale: R the principal axes (oriented as
/// [`supershape::math::principal`] does, so that they turn with the points), centre and diagonal
/// of the bounding box along them.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frame {
    pub centre: Vector3<f64>,
    pub scale: f64,
    pub rotation: Rotation3<f64>,
}

impl Frame {
    pub fn of(points: &[Point3<f64>]) -> Result<Frame, Error> {
        if let Some(i) = points.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
            return Err(Error::InvalidInput(format!("point {i} is not finite")));
        }
        let Some(principal) = principal_frame(points) else {
            return Err(Error::InvalidInput(if points.is_empty() { "no points" } else { "all points are identical" }.into()));
        };
        let rotation = principal.rotation;
        let local = |p: &Point3<f64>| rotation.inverse_transform_vector(&(p.coords - principal.centroid));
        let start = local(&points[0]);
        let (lo, hi) = points.iter().fold((start, start), |(lo, hi), p| {
            let q = local(p);
            (lo.inf(&q), hi.sup(&q))
        });
        Ok(Frame { centre: principal.centroid + rotation * (lo + hi) / 2.0, scale: (hi - lo).norm(), rotation })
    }

    /// The box from `lo` to `hi` (a grid's, kept axis-aligned): its centre and diagonal.
    pub fn of_box(lo: Point3<f64>, hi: Point3<f64>) -> Result<Frame, Error> {
        let scale = (hi - lo).norm();
        if !(scale > 1e-300 && scale.is_finite()) {
            return Err(Error::InvalidInput(format!("a degenerate box from {lo} to {hi}")));
        }
        Ok(Frame { centre: nalgebra::center(&lo, &hi).coords, scale, rotation: Rotation3::identity() })
    }

    pub fn apply(&self, p: &Point3<f64>) -> Point3<f64> {
        Point3::from(self.rotation.inverse_transform_vector(&(p.coords - self.centre)) / self.scale)
    }

    pub fn world(&self, s: &Superellipsoid) -> Result<Superellipsoid, Error> {
        let pose = s.pose();
        let turn = UnitQuaternion::from_rotation_matrix(&self.rotation);
        Superellipsoid::new(s.eps1(), s.eps2(), s.scale().map(|a| a * self.scale))?
            .with_pose(Pose::from_parts((self.rotation * pose.translation.vector * self.scale + self.centre).into(), turn * pose.rotation))
    }

    /// A supertoroid back to world units (a4 is a ratio and stays).
    pub fn world_toroid(&self, t: &Supertoroid) -> Result<Supertoroid, Error> {
        let pose = t.pose();
        let turn = UnitQuaternion::from_rotation_matrix(&self.rotation);
        Supertoroid::new(t.eps1(), t.eps2(), t.scale().map(|a| a * self.scale), t.a4())?
            .with_pose(Pose::from_parts((self.rotation * pose.translation.vector * self.scale + self.centre).into(), turn * pose.rotation))
    }

    /// A deformed part back to world units: tapers are ratios and stay; the curvature scales as
    /// 1/length.
    pub fn world_deformation(&self, d: &Deformation) -> Deformation {
        Deformation { taper: d.taper, bend: Bend { curvature: d.bend.curvature / self.scale, angle_deg: d.bend.angle_deg } }
    }
}

/// Least points of an input.
const MIN_POINTS: usize = 30;
/// Most points the hierarchical method works on.
const WORKING_POINTS: usize = 20_000;

/// Abstracts a point cloud (world frame) by the hierarchical method. `progress` receives a
/// line per stage. Clouds of more than 20 000 points are abstracted from an even subsample of
/// 20 000 and then labelled in full.
///
/// Errors on fewer than 30 points, non-finite coordinates, identical points or bad options.
pub fn abstract_points(points: &[Point3<f64>], options: &AbstractOptions, progress: &(dyn Fn(&str) + Sync)) -> Result<Abstraction, Error> {
    options.check()?;
    if options.method == Some(Method::Marching) {
        return Err(Error::InvalidInput("the marching method needs a closed mesh or a distance grid, not a point cloud".into()));
    }
    if points.len() < MIN_POINTS {
        return Err(Error::InvalidInput(format!("{} points; an abstraction needs at least {MIN_POINTS}", points.len())));
    }
    let frame = Frame::of(points)?;
    // Rounded to 2⁻²⁶ of the diagonal: the abstraction of a moved cloud is the moved abstraction.
    let all: Vec<Point3<f64>> = points.iter().map(|p| Point3::from(round_normalised(frame.apply(p).coords))).collect();
    // Beyond WORKING_POINTS the surface is oversampled for the parts abstraction resolves: work
    // on an even subsample, label every point at the end.
    let normalised: Vec<Point3<f64>> = all.iter().step_by(all.len().div_ceil(WORKING_POINTS)).copied().collect();
    // Merged scans repeat points exactly: a repeat is no evidence, and zero spacing between
    // copies would make every scale of the method zero. The first of each is kept, in order.
    let mut seen = std::collections::HashSet::with_capacity(normalised.len());
    let normalised: Vec<Point3<f64>> = normalised.into_iter().filter(|p| seen.insert([p.x, p.y, p.z].map(f64::to_bits))).collect();
    if normalised.len() < MIN_POINTS {
        return Err(Error::InvalidInput(format!("{} distinct points; an abstraction needs at least {MIN_POINTS}", normalised.len())));
    }
    let spacing = cluster::local_spacing(&normalised);
    let min_points = ((options.min_share * normalised.len() as f64).ceil() as usize).max(15);
    let link = 0.5 * options.tolerance;
    // Noisier than the tolerance: widen it to 3σ.
    let tau = options.tolerance.max(3.0 * cluster::surface_noise(&normalised)).min(0.05);
    let median = supershape::fit::metrics::median(spacing.iter().copied()).unwrap_or(0.0);
    let mut run = cloud::Cloud::new(&normalised, tau, min_points, link, spacing, options.max_primitives, progress);
    run.deform = options.deform;
    let single = single_part(&normalised, tau).and_then(|s| run.part(&s.into()));
    if single.is_none() {
        if let Some((toroid, samples)) = single_toroid(&normalised, tau) {
            progress("one supertoroid explains the points");
            use rayon::prelude::*;
            let distances: Vec<f64> = all.par_iter().map(|p| samples.distance(p, 2.0 * tau)).collect();
            return Ok(Abstraction {
                primitives: vec![],
                deformations: vec![],
                toroids: vec![frame.world_toroid(&toroid)?],
                subtracted: vec![],
                labels: distances.iter().map(|&d| (d < 2.0 * tau).then_some(0)).collect(),
                method: Method::OnePart,
                coverage: distances.iter().filter(|&&d| d < tau).count() as f64 / points.len() as f64,
                tolerance: tau * frame.scale,
            });
        }
    }
    let method = if single.is_some() { Method::OnePart } else { Method::Hierarchical };
    let carved = match single {
        Some(part) => {
            progress("one superquadric explains the points");
            carve::Carved { nearest: run.nearest(std::slice::from_ref(&part)), kept: vec![part], subtracted: vec![] }
        }
        None => {
            let hierarchy = run.hierarchy();
            if hierarchy.is_empty() {
                return Err(Error::InvalidInput("no superquadric explains enough of the points".into()));
            }
            let parts = run.refine(hierarchy);
            progress("cavities");
            let mut carved = run.carve(parts);
            if carved.subtracted.is_empty() {
                // No hollow to keep: bulges past the data cost up to 2τ (the `cloud` module's stage 3).
                run.exposure_cap = cloud::BULGE_CAP * tau;
                progress("refinement against bulges");
                let parts = run.refine(carved.kept);
                carved = run.carve(parts);
            }
            carved
        }
    };
    let carve::Carved { mut kept, mut subtracted, mut nearest } = carved;
    if normalised.len() < all.len() {
        progress("labelling every point");
        let shapes = |parts: &[cloud::Part]| parts.iter().map(|p| p.surface.shape).collect::<Vec<DeformedSuperellipsoid>>();
        let (kept_shapes, subtracted_shapes) = (shapes(&kept), shapes(&subtracted));
        // Labelling needs only distances to the parts, not the data's spacing.
        run = cloud::Cloud::new(&all, run.tau, min_points, link, vec![median; all.len()], options.max_primitives, progress);
        kept = kept_shapes.iter().filter_map(|s| run.part(s)).collect();
        subtracted = subtracted_shapes.iter().filter_map(|s| run.part(s)).collect();
        nearest = if subtracted.is_empty() {
            run.nearest(&kept)
        } else {
            run.exposed_cost(&kept.iter().collect::<Vec<_>>(), &subtracted.iter().collect::<Vec<_>>(), &mut Default::default()).1
        };
    }
    let parts = kept;
    let labels = nearest.iter().map(|&(k, d)| (d < 2.0 * run.tau).then_some(k)).collect();
    let coverage = nearest.iter().filter(|n| n.1 < run.tau).count() as f64 / points.len() as f64;
    let primitives = parts.iter().map(|p| frame.world(p.surface.shape.base())).collect::<Result<Vec<_>, _>>()?;
    let deformations = parts.iter().map(|p| frame.world_deformation(p.surface.shape.deformation())).collect();
    let subtracted = subtracted
        .iter()
        .map(|p| DeformedSuperellipsoid::new(frame.world(p.surface.shape.base())?, frame.world_deformation(p.surface.shape.deformation())))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Abstraction { primitives, deformations, toroids: vec![], subtracted, labels, method, coverage, tolerance: run.tau * frame.scale })
}

/// One superquadric is the whole abstraction when the points' mean distance to its surface is
/// at most this share of τ (the Chamfer term of the data, as the tolerance reads it) ...
const ONE_PART_MEAN: f64 = 0.5;
/// ... and no feature is left out: at least this share of the points lies within 3τ of it. A
/// cylinder, a box, a sphere, a capsule (the best superquadric strays 2.7 % of the diagonal at
/// its seams, 0.35 % on average) are one part, not a chain of seven; a table's legs, a mug's
/// inside or handle, a boss of 1 % of the area standing 3τ out are not explained.
const ONE_PART_SHARE: f64 = 0.99;

/// Whether one surface, given by its distance function `distance(p, cap)`, explains `points`
/// as the whole abstraction ([`ONE_PART_MEAN`], [`ONE_PART_SHARE`]).
fn explains(points: &[Point3<f64>], tau: f64, distance: impl Fn(&Point3<f64>, f64) -> f64 + Sync) -> bool {
    use rayon::prelude::*;
    let cap = 3.0 * tau;
    let (sum, within) = points
        .par_iter()
        .map(|p| {
            let d = distance(p, cap);
            (d, usize::from(d < cap))
        })
        .reduce(|| (0.0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
    let n = points.len() as f64;
    sum / n <= ONE_PART_MEAN * tau && within as f64 >= ONE_PART_SHARE * n
}

/// The superquadric of one EMS fit of `points` when it explains them as one part (distances to
/// its surface, not the fit's radial ones).
fn single_part(points: &[Point3<f64>], tau: f64) -> Option<Superellipsoid> {
    let fit = supershape::fit::fit(points, &supershape::fit::FitOptions::default()).ok()?;
    let surface = surface::PartSurface::new(fit.superellipsoid, tau, 1).ok()?;
    explains(points, tau, |p, cap| surface.distance(p, cap)).then_some(fit.superellipsoid)
}

/// Points a supertoroid is first tried on: a ring is told from the rest on a few hundred.
const TOROID_TRIAL: usize = 400;

/// The supertoroid fitted to `points` when it explains them as one part — a ring, a tyre, a
/// torus — with its sampled surface (distances as [`single_part`]'s, to 20 000 samples of its
/// mesh). Screened by [`supershape::fit::has_ring_hole`], then on 400 of the points, so an
/// object that is no ring costs a fraction of a fit.
fn single_toroid(points: &[Point3<f64>], tau: f64) -> Option<(Supertoroid, surface::Samples)> {
    let check = |cloud: &[Point3<f64>], tau: f64| -> Option<(Supertoroid, surface::Samples)> {
        let fit = supershape::fit::fit_supertoroid(cloud).ok()?;
        let mesh = Solid::Supertoroid(fit.supertoroid).mesh(&supershape::mesh::MeshOptions::with_resolution(128)).ok()?;
        let samples = surface::Samples::of_mesh(&mesh, 20_000, 1)?;
        explains(cloud, tau, |p, cap| samples.distance(p, cap)).then_some((fit.supertoroid, samples))
    };
    // The trial only screens (at twice the tolerance: a fit of 400 points is rougher); the
    // answer is the fit of every point, held to the tolerance itself.
    if !supershape::fit::has_ring_hole(points) {
        return None;
    }
    let trial: Vec<Point3<f64>> = points.iter().step_by(points.len().div_ceil(TOROID_TRIAL).max(1)).copied().collect();
    check(&trial, 2.0 * tau)?;
    check(points, tau)
}

/// Most a one-part answer for a closed mesh may differ from the mesh's volume: surface points
/// alone cannot tell a solid from a shell thinner than the tolerance (a thin-walled cup).
const ONE_PART_VOLUME: f64 = 0.05;

/// Abstracts a triangle mesh. First, when no method is asked for, one superquadric fitted to
/// 10 000 area-uniform surface samples is the answer if it explains 99 % of them within the
/// tolerance (and, for a closed mesh, its volume is within 5 % of the mesh's). Otherwise:
/// Marching-Primitives on its signed distance grid when it is a
/// closed manifold (or when `options.method` asks for it), otherwise the hierarchical method
/// on 10 000 area-uniform surface samples (labels are then left empty). When the method is
/// chosen here and the marching result agrees with the mesh's volume on less than 90 % of the
/// grid (IoU) or uses every part allowed — hollow and holed objects — the hierarchical one,
/// which subtracts cavities, is computed too and the one of higher IoU returned.
pub fn abstract_mesh(mesh: &TriMesh, options: &AbstractOptions, progress: &(dyn Fn(&str) + Sync)) -> Result<Abstraction, Error> {
    options.check()?;
    let closed = mesh.is_closed_manifold();
    if options.method.is_none() {
        let samples = surface_samples(mesh)?;
        let first = *samples.first().ok_or_else(|| Error::InvalidInput("the mesh has no surface".into()))?;
        let (lo, hi) = samples.iter().fold((first, first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let tau = options.tolerance * (hi - lo).norm();
        let volume = mesh.volume().abs();
        let agrees = |v: f64| !closed || (v - volume).abs() <= ONE_PART_VOLUME * volume;
        if let Some(part) = single_part(&samples, tau).filter(|p| agrees(p.volume())) {
            progress("one superquadric explains the surface");
            return Ok(Abstraction {
                primitives: vec![part],
                deformations: vec![Deformation::NONE],
                toroids: vec![],
                subtracted: vec![],
                labels: vec![],
                method: Method::OnePart,
                coverage: eval::mesh_coverage(mesh, &[part], tau, 20_000)?,
                tolerance: tau,
            });
        }
        if let Some((toroid, surface)) = single_toroid(&samples, tau).filter(|(t, _)| agrees(t.volume())) {
            progress("one supertoroid explains the surface");
            let covered = samples.iter().filter(|p| surface.distance(p, 2.0 * tau) < tau).count();
            return Ok(Abstraction {
                primitives: vec![],
                deformations: vec![],
                toroids: vec![toroid],
                subtracted: vec![],
                labels: vec![],
                method: Method::OnePart,
                coverage: covered as f64 / samples.len() as f64,
                tolerance: tau,
            });
        }
    }
    // Deformed parts come from the hierarchical method's refits: asking for them picks it.
    let method = options.method.unwrap_or(if closed && !options.deform { Method::Marching } else { Method::Hierarchical });
    match method {
        Method::Marching => {
            if options.deform {
                return Err(Error::InvalidInput(
                    "the marching method fits rigid parts only; deformed parts need the hierarchical method".into(),
                ));
            }
            if !closed {
                return Err(Error::InvalidInput(
                    "the marching method needs a closed, consistently oriented mesh (this one has boundary or non-manifold edges)".into(),
                ));
            }
            progress("signed distance grid");
            // Outside, the fit sees the field truncated: past a cell beyond that it is capped.
            let grid = SdfGrid::from_mesh_capped(mesh, options.resolution, marching::TRUNCATION_CELLS + 1.0)?;
            let mut result = marching::abstract_grid(&grid, options, progress)?;
            result.coverage = eval::mesh_coverage(mesh, &result.primitives, result.tolerance, 20_000)?;
            if options.method.is_none() {
                // Marching-Primitives fills hollows and bores with chains of parts (a mug: 20
                // parts, IoU 0.40): where it fits poorly, or needs every part it may use, the
                // surface is abstracted as points too — with cavities — and the better kept.
                let marched = grid_iou(&grid, &result)?;
                if marched < MARCHING_IOU || result.primitives.len() >= options.max_primitives {
                    progress("the marching fit is poor: hierarchical abstraction of the surface");
                    // A surface the hierarchical method cannot abstract leaves the marching result.
                    if let Ok(surface) = abstract_surface(mesh, options, progress) {
                        if grid_iou(&grid, &surface)? > marched {
                            result = surface;
                        }
                    }
                }
            }
            Ok(result)
        }
        // `check` refuses a one-part method asked for.
        Method::Hierarchical | Method::OnePart => abstract_surface(mesh, options, progress),
    }
}

/// A marching abstraction whose volume agrees with the mesh's less than this (IoU over the
/// grid's nodes) is compared with the hierarchical one.
const MARCHING_IOU: f64 = 0.9;

/// The hierarchical method on 10 000 area-uniform samples of `mesh` (no labels).
fn abstract_surface(mesh: &TriMesh, options: &AbstractOptions, progress: &(dyn Fn(&str) + Sync)) -> Result<Abstraction, Error> {
    let points = surface_samples(mesh)?;
    let mut result = abstract_points(&points, &AbstractOptions { method: Some(Method::Hierarchical), ..*options }, progress)?;
    result.labels.clear();
    Ok(result)
}

/// 10 000 area-uniform samples of a mesh's surface (seeded).
fn surface_samples(mesh: &TriMesh) -> Result<Vec<Point3<f64>>, Error> {
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(7);
    supershape::sample::mesh_surface_samples(mesh, 10_000, &mut rng)
}

/// IoU of an abstraction's solid and the grid's interior (d < 0), counted over the nodes.
fn grid_iou(grid: &SdfGrid, abstraction: &Abstraction) -> Result<f64, Error> {
    use rayon::prelude::*;
    let parts = abstraction.parts()?;
    let inside = |p: &Point3<f64>| parts.iter().any(|s| s.is_inside(p)) && !abstraction.subtracted.iter().any(|s| s.is_inside(p));
    let (both, either) = (0..grid.values.len())
        .into_par_iter()
        .map(|n| {
            let (a, b) = (inside(&grid.node(n)), grid.values[n] < 0.0);
            (usize::from(a && b), usize::from(a || b))
        })
        .reduce(|| (0, 0), |x, y| (x.0 + y.0, x.1 + y.1));
    Ok(if either == 0 { 0.0 } else { both as f64 / either as f64 })
}
