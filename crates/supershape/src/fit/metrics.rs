//! Accuracy measures of a fit against ground truth.

use crate::sample::random_surface_samples;
use crate::solid::{DeformedSuperellipsoid, Superellipsoid};
use crate::Error;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A solid with an inside test and a world-frame box around it, for [`volumetric_iou`].
pub trait Solid3 {
    /// Whether a world point is inside (or on) the solid.
    fn contains(&self, p: &Point3<f64>) -> bool;
    /// A world-frame box containing the solid.
    fn bounding_box(&self) -> (Point3<f64>, Point3<f64>);
}

impl Solid3 for Superellipsoid {
    fn contains(&self, p: &Point3<f64>) -> bool {
        self.inside_outside(p) <= 1.0
    }
    /// The box of its oriented bounding box.
    fn bounding_box(&self) -> (Point3<f64>, Point3<f64>) {
        let r = self.pose().rotation.to_rotation_matrix();
        let a = Vector3::from(self.scale());
        let half = Vector3::from_fn(|i, _| (0..3).map(|j| r[(i, j)].abs() * a[j]).sum::<f64>());
        let c = Point3::from(self.pose().translation.vector);
        (c - half, c + half)
    }
}

impl Solid3 for DeformedSuperellipsoid {
    fn contains(&self, p: &Point3<f64>) -> bool {
        self.inside_outside(p) <= 1.0
    }
    /// The box of 96 × 49 surface points, widened by 5 % for what the grid misses.
    fn bounding_box(&self) -> (Point3<f64>, Point3<f64>) {
        let mut lo = Point3::from(Vector3::repeat(f64::INFINITY));
        let mut hi = Point3::from(Vector3::repeat(f64::NEG_INFINITY));
        for i in 0..=48 {
            for j in 0..96 {
                let eta = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / 48.0;
                let p = self.point(eta, std::f64::consts::TAU * j as f64 / 96.0);
                (lo, hi) = (lo.inf(&p), hi.sup(&p));
            }
        }
        let margin = (hi - lo) * 0.05;
        (lo - margin, hi + margin)
    }
}

/// Volumetric intersection over union of two solids by Monte Carlo: `samples` points uniform in
/// the box around both (standard error ≈ √(IoU(1−IoU)/(samples·share of the box covered))).
pub fn volumetric_iou(a: &impl Solid3, b: &impl Solid3, samples: usize, seed: u64) -> f64 {
    let (alo, ahi) = a.bounding_box();
    let (blo, bhi) = b.bounding_box();
    let (lo, hi) = (alo.inf(&blo), ahi.sup(&bhi));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    overlap((0..samples).map(|_| {
        let p = Point3::from(Vector3::from_fn(|k, _| rng.random_range(lo[k]..=hi[k])));
        (a.contains(&p), b.contains(&p))
    }))
}

/// |A ∩ B| / |A ∪ B| counted over samples of (in A, in B); 0 when no sample is in either.
fn overlap(samples: impl Iterator<Item = (bool, bool)>) -> f64 {
    let (both, either) =
        samples.fold((0usize, 0usize), |(both, either), (x, y)| (both + usize::from(x && y), either + usize::from(x || y)));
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

/// The median of the values that are not NaN (`None` if there are none).
pub fn median(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    let mut v: Vec<f64> = values.into_iter().filter(|x| !x.is_nan()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) })
}

/// How well a fit's outlier flags match the truth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutlierScore {
    /// Share of the flagged points that are outliers; `None` when nothing is flagged.
    pub precision: Option<f64>,
    /// Share of the outliers that are flagged; `None` when there are no outliers.
    pub recall: Option<f64>,
}

/// Precision and recall of `flagged` (a fit's outliers, e.g. inlier posterior < 0.5) against
/// `is_outlier` (the truth), point by point; the shorter slice bounds the comparison.
pub fn outlier_score(flagged: &[bool], is_outlier: &[bool]) -> OutlierScore {
    let pairs = || flagged.iter().zip(is_outlier);
    let hits = pairs().filter(|(f, o)| **f && **o).count() as f64;
    let share = |count: usize| (count > 0).then(|| hits / count as f64);
    OutlierScore { precision: share(pairs().filter(|(f, _)| **f).count()), recall: share(pairs().filter(|(_, o)| **o).count()) }
}

/// Area intersection over union of two closed polygons (crossing-number containment), counted
/// on a `cells` × `cells` grid over their joint bounding box: accurate to about one cell's area
/// along the boundaries.
pub fn polygon_iou(a: &[nalgebra::Point2<f64>], b: &[nalgebra::Point2<f64>], cells: usize) -> f64 {
    use crate::measure::polygon_contains as contains;
    let Some(first) = a.first().or(b.first()) else { return 0.0 };
    let (lo, hi) = a.iter().chain(b).fold((*first, *first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    overlap((0..cells * cells).map(|k| {
        let (i, j) = (k / cells, k % cells);
        let p = nalgebra::Point2::new(
            lo.x + (hi.x - lo.x) * (i as f64 + 0.5) / cells as f64,
            lo.y + (hi.y - lo.y) * (j as f64 + 0.5) / cells as f64,
        );
        (contains(a, &p), contains(b, &p))
    }))
}

#[cfg(test)]
mod scoring_tests {
    use super::*;

    #[test]
    fn median_and_outlier_scores() {
        assert_eq!(median([3.0, f64::NAN, 1.0, 2.0]), Some(2.0));
        assert_eq!(median([4.0, 1.0]), Some(2.5));
        assert_eq!(median([f64::NAN]), None);
        let s = outlier_score(&[true, true, false, false], &[true, false, true, false]);
        assert_eq!((s.precision, s.recall), (Some(0.5), Some(0.5)));
        let none = outlier_score(&[false, false], &[false, false]);
        assert_eq!((none.precision, none.recall), (None, None));
    }
}
