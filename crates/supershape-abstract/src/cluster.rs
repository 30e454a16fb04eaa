//! Euclidean clustering: connected components of the graph that links points closer than a
//! radius (DBSCAN with a minimum of one neighbour), by breadth-first search over k-d tree
//! range queries; and the sampling statistics abstraction sets its scales from.

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::Point3;

/// Clusters of `points[indices]`, two points linked when closer than the larger of their
/// `radius` (a function of the point's index in `points`, so that sparse regions of a scan link
/// at their own spacing), as lists of indices into `points`, largest first. Radii of neighbours
/// are taken to differ by less than 2×.
pub(crate) fn euclidean_clusters(points: &[Point3<f64>], indices: &[usize], radius: &dyn Fn(usize) -> f64) -> Vec<Vec<usize>> {
    if indices.is_empty() {
        return Vec::new();
    }
    let entries: Vec<[f64; 3]> = indices.iter().map(|&i| [points[i].x, points[i].y, points[i].z]).collect();
    let Ok(tree) = ImmutableKdTree::<f64, 3>::new_from_slice(&entries) else {
        return vec![indices.to_vec()];
    };
    let mut cluster_of = vec![usize::MAX; indices.len()];
    let mut clusters = Vec::new();
    for seed in 0..indices.len() {
        if cluster_of[seed] != usize::MAX {
            continue;
        }
        let id = clusters.len();
        cluster_of[seed] = id;
        let mut members = vec![seed];
        let mut next = 0;
        while next < members.len() {
            let m = members[next];
            let q = entries[m];
            next += 1;
            let r = radius(indices[m]);
            for neighbour in tree.query(&q).within::<SquaredEuclidean<f64>>(4.0 * r * r).unsorted().execute() {
                let j = neighbour.item as usize;
                if cluster_of[j] == usize::MAX && neighbour.distance < r.max(radius(indices[j])).powi(2) {
                    cluster_of[j] = id;
                    members.push(j);
                }
            }
        }
        clusters.push(members.into_iter().map(|k| indices[k]).collect::<Vec<usize>>());
    }
    clusters.sort_by_key(|c| std::cmp::Reverse(c.len()));
    clusters
}

/// The median distance from a point to its nearest neighbour (0 for fewer than two points).
pub(crate) fn median_spacing(points: &[Point3<f64>]) -> f64 {
    if points.len() < 2 {
        return 0.0;
    }
    let entries: Vec<[f64; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
    let Ok(tree) = ImmutableKdTree::<f64, 3>::new_from_slice(&entries) else {
        return 0.0;
    };
    let two = std::num::NonZeroUsize::new(2).expect("2 > 0");
    let mut d: Vec<f64> = entries
        .iter()
        .map(|q| tree.query(q).nearest_n::<SquaredEuclidean<f64>>(two).execute().into_iter().map(|n| n.distance).fold(0.0, f64::max).sqrt())
        .collect();
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

/// Per point, the local sample spacing: the distance r to its 6th nearest neighbour, scaled so
/// that the median over the cloud equals the median nearest-neighbour distance (for a uniform
/// sampling of δ points per unit area, 1/(2√δ)). Scans are denser near the scanner and along
/// scan lines: one global spacing calls the sparse regions unsupported and cuts them apart, and
/// r₆ varies far less from point to point than the nearest-neighbour distance itself.
pub(crate) fn local_spacing(points: &[Point3<f64>]) -> Vec<f64> {
    const K: usize = 6;
    if points.len() <= K {
        return vec![median_spacing(points); points.len()];
    }
    let entries: Vec<[f64; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
    let Ok(tree) = ImmutableKdTree::<f64, 3>::new_from_slice(&entries) else {
        return vec![0.0; points.len()];
    };
    use rayon::prelude::*;
    let distances = |q: &[f64; 3], k: usize| {
        let k = std::num::NonZeroUsize::new(k).expect("k > 0");
        tree.query(q).nearest_n::<SquaredEuclidean<f64>>(k).execute().into_iter().map(|n| n.distance).fold(0.0, f64::max).sqrt()
    };
    let r6: Vec<f64> = entries.par_iter().map(|q| distances(q, K + 1)).collect();
    let nearest: Vec<f64> = entries.par_iter().map(|q| distances(q, 2)).collect();
    let median = |v: &[f64]| {
        let mut v = v.to_vec();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let scale = median(&nearest) / median(&r6).max(f64::MIN_POSITIVE);
    r6.into_iter().map(|r| r * scale).collect()
}

/// The noise of a sampled surface: the median, over up to 1000 evenly chosen points, of the
/// RMS distance of its nearest neighbours to their least-squares plane (√ of the smallest
/// covariance eigenvalue) of the 16 nearest — or of the 8 nearest (times
/// [`SMALL_NEIGHBOURHOOD_BIAS`]) where the 16 read [`STRUCTURE_EXCESS`] times more. On Gaussian
/// noise σ on a plane both read 0.86–0.88σ (measured, the spacing of the points well above σ).
///
/// Anything else a neighbourhood holds inflates its reading, the more the wider it is: curvature
/// (r²/(2R)-ish with r its radius), and the second sheet of a thin wall once the wall is thinner
/// than the neighbourhood is wide. The wall of a mug sampled at 5 000 points read as noise 4×
/// its true noise at 16 neighbours, which widened the tolerance to the wall's thickness: one
/// part then explained both sheets and the hollow was lost (10 of 16 samplings); 8 neighbours
/// stay on one sheet.
pub(crate) fn surface_noise(points: &[Point3<f64>]) -> f64 {
    const NEIGHBOURS: usize = 16;
    if points.len() <= NEIGHBOURS {
        return 0.0;
    }
    let entries: Vec<[f64; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
    let Ok(tree) = ImmutableKdTree::<f64, 3>::new_from_slice(&entries) else {
        return 0.0;
    };
    let k = std::num::NonZeroUsize::new(NEIGHBOURS).expect("16 > 0");
    let stride = points.len().div_ceil(1000);
    let mut sigmas: Vec<f64> = entries
        .iter()
        .step_by(stride)
        .map(|q| {
            let near: Vec<nalgebra::Vector3<f64>> =
                tree.query(q).nearest_n::<SquaredEuclidean<f64>>(k).execute().into_iter().map(|n| points[n.item as usize].coords).collect();
            let (wide, narrow) = (plane_spread(&near), SMALL_NEIGHBOURHOOD_BIAS * plane_spread(&near[..NEIGHBOURS / 2]));
            if wide > STRUCTURE_EXCESS * narrow {
                narrow
            } else {
                wide
            }
        })
        .collect();
    sigmas.sort_by(f64::total_cmp);
    sigmas[sigmas.len() / 2]
}

/// How many times the 8-neighbour reading the 16-neighbour one must be to be taken for
/// structure rather than noise: on Gaussian noise alone the two readings scatter about each other
/// (the smaller of the two would read 10–25 % low), and this excess moves the median by under 3 %
/// (measured on the planes of [`SMALL_NEIGHBOURHOOD_BIAS`], σ up to the points' spacing).
const STRUCTURE_EXCESS: f64 = 2.0;

/// The ratio of the plane spreads of 16 and of 8 neighbours on Gaussian noise on a plane (0.87σ
/// and 0.72σ, measured on 5 000 points of the unit square, σ = 0.001 and 0.003): the 8-point
/// reading scaled to the 16-point one's convention.
const SMALL_NEIGHBOURHOOD_BIAS: f64 = 1.2;

/// The RMS distance of points to their least-squares plane: √ of the smallest eigenvalue of
/// their covariance.
fn plane_spread(near: &[nalgebra::Vector3<f64>]) -> f64 {
    let centre = near.iter().sum::<nalgebra::Vector3<f64>>() / near.len() as f64;
    let cov = near.iter().fold(nalgebra::Matrix3::zeros(), |a, p| a + (p - centre) * (p - centre).transpose()) / near.len() as f64;
    cov.symmetric_eigenvalues().min().max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separates_two_lines_and_keeps_each_whole() {
        let mut points: Vec<Point3<f64>> = (0..50).map(|i| Point3::new(i as f64 * 0.1, 0.0, 0.0)).collect();
        points.extend((0..30).map(|i| Point3::new(i as f64 * 0.1, 1.0, 0.0)));
        let all: Vec<usize> = (0..points.len()).collect();
        let clusters = euclidean_clusters(&points, &all, &|_| 0.15);
        assert_eq!(clusters.iter().map(Vec::len).collect::<Vec<_>>(), vec![50, 30]);
        assert!((median_spacing(&points) - 0.1).abs() < 1e-9);
        assert_eq!(euclidean_clusters(&points, &all, &|_| 2.0).len(), 1);
    }

    #[test]
    fn surface_noise_reads_the_noise_of_a_plane_and_not_the_width_of_a_thin_wall() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        // Uniform noise of half-width h has σ = h/√3.
        let (h, sigma) = (0.002 * 3f64.sqrt(), 0.002);
        let mut sheet = |z: f64, n: usize| -> Vec<Point3<f64>> {
            (0..n).map(|_| Point3::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0), z + rng.random_range(-h..h))).collect()
        };
        let plane = sheet(0.0, 5000);
        let read = surface_noise(&plane) / sigma;
        assert!((0.8..0.95).contains(&read), "one plane: {read} σ");
        // Two sheets 0.03 apart (the 16 nearest of 2 × 5000 points reach 0.03 from a point;
        // the 8 nearest, 0.02): the wall's width is not noise.
        let mut wall = sheet(0.0, 5000);
        wall.extend(sheet(0.03, 5000));
        let read = surface_noise(&wall) / sigma;
        assert!((0.7..1.2).contains(&read), "a thin wall: {read} σ");
    }
}
