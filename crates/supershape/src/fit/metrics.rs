//! Accuracy measures of a fit against ground truth.

use crate::sample::random_surface_samples;
use crate::solid::Superellipsoid;
use crate::Error;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// World-frame bounding box of a posed superellipsoid (the box of its oriented bounding box).
fn bounding_box(s: &Superellipsoid) -> (Point3<f64>, Point3<f64>) {
    let r = s.pose().rotation.to_rotation_matrix();
    let a = Vector3::from(s.scale());
    let half = Vector3::from_fn(|i, _| (0..3).map(|j| r[(i, j)].abs() * a[j]).sum::<f64>());
    let c = Point3::from(s.pose().translation.vector);
    (c - half, c + half)
}

/// Volumetric intersection over union of two solids by Monte Carlo: `samples` points uniform in
/// the box around both (standard error ≈ √(IoU(1−IoU)/(samples·share of the box covered))).
pub fn volumetric_iou(a: &Superellipsoid, b: &Superellipsoid, samples: usize, seed: u64) -> f64 {
    let (alo, ahi) = bounding_box(a);
    let (blo, bhi) = bounding_box(b);
    let (lo, hi) = (alo.inf(&blo), ahi.sup(&bhi));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut both, mut either) = (0usize, 0usize);
    for _ in 0..samples {
        let p = Point3::from(Vector3::from_fn(|k, _| rng.random_range(lo[k]..=hi[k])));
        let (ia, ib) = (a.inside_outside(&p) <= 1.0, b.inside_outside(&p) <= 1.0);
        both += usize::from(ia && ib);
        either += usize::from(ia || ib);
    }
    if either == 0 {
        0.0
    } else {
        both as f64 / either as f64
    }
}

/// Symmetric Chamfer distance between the surfaces: ½(mean over A of the distance to B + mean
/// over B of the distance to A), each mean over `samples` area-uniform points.
///
/// The distance from a point to the other surface is taken to a 10× denser area-uniform sample
/// of it (nearest neighbour by k-d tree), corrected to the tangent plane at that neighbour
/// (|(p − q)·n̂(q)|, n̂ the unit gradient) when the neighbour lies within three sample spacings:
/// without the correction the estimate of two identical surfaces is the sampling spacing
/// itself, ~4 % of the size at 20k points, instead of ~1e-5.
pub fn chamfer_distance(a: &Superellipsoid, b: &Superellipsoid, samples: usize, seed: u64) -> Result<f64, Error> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let one_way = |from: &Superellipsoid, to: &Superellipsoid, rng: &mut ChaCha8Rng| -> Result<f64, Error> {
        let queries = random_surface_samples(from, samples, rng)?;
        let dense_count = 10 * samples;
        let dense = random_surface_samples(to, dense_count, rng)?;
        let area = to.surface_area(1e-6)?;
        let spacing = (area / dense_count as f64).sqrt();
        let entries: Vec<[f64; 3]> = dense.iter().map(|p| [p.x, p.y, p.z]).collect();
        let tree = ImmutableKdTree::new_from_slice(&entries).map_err(|e| Error::InvalidInput(format!("k-d tree: {e:?}")))?;
        let total: f64 = queries
            .iter()
            .map(|p| {
                let nearest = tree.query(&[p.x, p.y, p.z]).nearest_one::<SquaredEuclidean<f64>>().execute();
                let q = dense[nearest.item as usize];
                let offset = p - q;
                let d = offset.norm();
                if d < 3.0 * spacing {
                    offset.dot(&to.gradient(&q).normalize()).abs()
                } else {
                    d
                }
            })
            .sum();
        Ok(total / queries.len() as f64)
    };
    Ok(0.5 * (one_way(a, b, &mut rng)? + one_way(b, a, &mut rng)?))
}
