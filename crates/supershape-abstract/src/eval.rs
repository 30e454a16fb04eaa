//! Measures of an abstraction: Chamfer-L1 between the input surface and the primitives' union
//! surface, volumetric IoU against a solid, coverage.

use crate::surface::PartSurface;
use crate::Frame;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use supershape::fit::metrics::Solid3;
use supershape::implicit::{Field, Primitive};
use supershape::mesh::MeshOptions;
use supershape::mesh::TriMesh;
use supershape::sample::synth::carved_surface_samples;
use supershape::solid::{DeformedSuperellipsoid, Solid};
use supershape::Error;

fn tree(points: &[Point3<f64>]) -> Result<ImmutableKdTree<f64, 3>, Error> {
    let entries: Vec<[f64; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
    ImmutableKdTree::new_from_slice(&entries).map_err(|e| Error::InvalidInput(format!("k-d tree: {e:?}")))
}

fn mean_nearest(from: &[Point3<f64>], to: &ImmutableKdTree<f64, 3>) -> f64 {
    from.par_iter().map(|p| to.query(&[p.x, p.y, p.z]).nearest_one::<SquaredEuclidean<f64>>().execute().distance.sqrt()).sum::<f64>()
        / from.len() as f64
}

/// Symmetric Chamfer-L1 between a surface given by points (a cloud, or samples of a mesh) and the
/// union surface of `parts`, divided by the bounding-box diagonal of `surface`:
/// ½(mean over the surface points of the distance to the union + mean over union samples of
/// the distance to the surface points). The union is sampled about 4× as densely as the input,
/// so the estimate of two identical surfaces is a fraction of the input's point spacing. Parts
/// may be superellipsoids or tapered and bent ones.
pub fn chamfer_l1<P: Copy + Into<DeformedSuperellipsoid>>(surface: &[Point3<f64>], parts: &[P], seed: u64) -> Result<f64, Error> {
    carved_chamfer_l1(surface, parts, &[], seed)
}

/// [`chamfer_l1`] to the surface of the union of `parts` less the union of `subtracted`
/// ([`crate::Abstraction::subtracted`]).
pub fn carved_chamfer_l1<P: Copy + Into<DeformedSuperellipsoid>>(
    surface: &[Point3<f64>],
    parts: &[P],
    subtracted: &[DeformedSuperellipsoid],
    seed: u64,
) -> Result<f64, Error> {
    let frame = Frame::of(surface)?;
    if parts.is_empty() {
        return Err(Error::InvalidInput("no primitives".into()));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (union, _) = carved_surface_samples(parts, subtracted, (4 * surface.len()).clamp(20_000, 200_000), 0.0, &mut rng)?;
    let forward = mean_nearest(surface, &tree(&union)?);
    let backward = mean_nearest(&union, &tree(surface)?);
    Ok(0.5 * (forward + backward) / frame.scale)
}

/// [`chamfer_l1`] for parts of any kind ([`crate::Abstraction::solids`], supertoroids among
/// them): each part's mesh (128 segments) sampled area-uniformly, in proportion to its area,
/// the samples inside another part dropped.
pub fn solids_chamfer_l1(surface: &[Point3<f64>], solids: &[Solid], seed: u64) -> Result<f64, Error> {
    let frame = Frame::of(surface)?;
    if solids.is_empty() {
        return Err(Error::InvalidInput("no primitives".into()));
    }
    let fields = solids.iter().map(|s| Primitive::solid(s.clone())).collect::<Result<Vec<_>, _>>()?;
    let meshes = solids.iter().map(|s| s.mesh(&MeshOptions::with_resolution(128))).collect::<Result<Vec<TriMesh>, _>>()?;
    let total: f64 = meshes.iter().map(TriMesh::surface_area).sum();
    let count = (4 * surface.len()).clamp(20_000, 200_000) as f64;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut union = Vec::new();
    for (k, mesh) in meshes.iter().enumerate() {
        let n = (count * mesh.surface_area() / total).ceil() as usize;
        let samples = supershape::sample::mesh_surface_samples(mesh, n, &mut rng)?;
        union.extend(samples.into_iter().filter(|p| !fields.iter().enumerate().any(|(j, f)| j != k && f.value(p) > 0.0)));
    }
    let forward = mean_nearest(surface, &tree(&union)?);
    let backward = mean_nearest(&union, &tree(surface)?);
    Ok(0.5 * (forward + backward) / frame.scale)
}

/// A part of any kind as a [`Solid3`]: its R-function field (inside where f ≥ 0) and bounds.
struct FieldSolid(Primitive);

impl Solid3 for FieldSolid {
    fn contains(&self, p: &Point3<f64>) -> bool {
        self.0.value(p) >= 0.0
    }
    fn bounding_box(&self) -> (Point3<f64>, Point3<f64>) {
        let b = self.0.bounds();
        (b.min, b.max)
    }
}

/// [`iou`] for parts of any kind (as [`solids_chamfer_l1`]).
pub fn solids_iou(
    solids: &[Solid],
    inside: impl Fn(&Point3<f64>) -> bool + Sync,
    solid_box: (Point3<f64>, Point3<f64>),
    samples: usize,
    seed: u64,
) -> Result<f64, Error> {
    let parts = solids.iter().map(|s| Ok(FieldSolid(Primitive::solid(s.clone())?))).collect::<Result<Vec<_>, Error>>()?;
    Ok(iou(&parts, inside, solid_box, samples, seed))
}

/// Volumetric IoU of the union of `parts` and a solid given by its inside test, by Monte Carlo
/// over `samples` points uniform in the box around both (standard error ≈ √(IoU(1−IoU)/n_inside)).
pub fn iou<P: Solid3 + Sync>(
    parts: &[P],
    inside: impl Fn(&Point3<f64>) -> bool + Sync,
    solid_box: (Point3<f64>, Point3<f64>),
    samples: usize,
    seed: u64,
) -> f64 {
    carved_iou(parts, &[], inside, solid_box, samples, seed)
}

/// [`iou`] of the union of `parts` less the union of `subtracted`.
pub fn carved_iou<P: Solid3 + Sync>(
    parts: &[P],
    subtracted: &[DeformedSuperellipsoid],
    inside: impl Fn(&Point3<f64>) -> bool + Sync,
    solid_box: (Point3<f64>, Point3<f64>),
    samples: usize,
    seed: u64,
) -> f64 {
    let (mut lo, mut hi) = solid_box;
    for p in parts {
        let (part_lo, part_hi) = p.bounding_box();
        lo = lo.inf(&part_lo);
        hi = hi.sup(&part_hi);
    }
    let chunks = 64;
    let per = samples.div_ceil(chunks);
    let (both, either) = (0..chunks)
        .into_par_iter()
        .map(|c| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(7919).wrapping_add(c as u64));
            let (mut both, mut either) = (0usize, 0usize);
            for _ in 0..per {
                let p = Point3::from(Vector3::from_fn(|k, _| rng.random_range(lo[k]..=hi[k])));
                let a = parts.iter().any(|s| s.contains(&p)) && !subtracted.iter().any(|s| s.is_inside(&p));
                let b = inside(&p);
                both += usize::from(a && b);
                either += usize::from(a || b);
            }
            (both, either)
        })
        .reduce(|| (0, 0), |x, y| (x.0 + y.0, x.1 + y.1));
    if either == 0 {
        0.0
    } else {
        both as f64 / either as f64
    }
}

/// Share of `count` area-uniform samples of `mesh` within `tolerance` of a primitive's surface.
pub fn mesh_coverage<P: Copy + Into<DeformedSuperellipsoid>>(
    mesh: &TriMesh,
    parts: &[P],
    tolerance: f64,
    count: usize,
) -> Result<f64, Error> {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let samples = supershape::sample::mesh_surface_samples(mesh, count, &mut rng)?;
    let surfaces = parts.iter().enumerate().map(|(k, p)| PartSurface::new(*p, tolerance, k as u64)).collect::<Result<Vec<_>, _>>()?;
    let covered = samples.par_iter().filter(|p| surfaces.iter().any(|s| s.distance(p, 2.0 * tolerance) < tolerance)).count();
    Ok(covered as f64 / samples.len() as f64)
}
