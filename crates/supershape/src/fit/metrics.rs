//! Accuracy measures of a fit against ground truth.

use crate::sample::random_surface_samples;
use crate::solid::Superellipsoid;
use crate::Error;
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

/// Symmetric Chamfer distance between the surfaces, ½(mean over A of the distance to B + mean
/// over B of the distance to A), each surface sampled area-uniformly with `samples` points.
pub fn chamfer_distance(
    a: &Superellipsoid,
    b: &Superellipsoid,
    samples: usize,
    seed: u64,
) -> Result<f64, Error> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pa = random_surface_samples(a, samples, &mut rng)?;
    let pb = random_surface_samples(b, samples, &mut rng)?;
    let one_way = |from: &[Point3<f64>], to: &[Point3<f64>]| -> f64 {
        from.iter()
            .map(|p| {
                to.iter()
                    .map(|q| (p - q).norm_squared())
                    .fold(f64::INFINITY, f64::min)
                    .sqrt()
            })
            .sum::<f64>()
            / from.len() as f64
    };
    Ok(0.5 * (one_way(&pa, &pb) + one_way(&pb, &pa)))
}
