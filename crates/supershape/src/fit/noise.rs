//! The noise of a sampled surface, free of its curvature: what a fit's residual is judged by.

use nalgebra::{Matrix3, Point3, SMatrix, SVector, SymmetricEigen, Vector3};

/// Neighbours of each probed point.
const NEIGHBOURS: usize = 16;
/// Points probed, evenly spread through the cloud.
const PROBES: usize = 40;

/// The surface noise σ of `points`: at up to 40 evenly chosen points, the RMS residual of the
/// quadric height field z = ax² + bxy + cy² + dx + ey + f least-squares fitted to its 16 nearest
/// neighbours in their principal frame (normal = least-variance axis; residual sum over 16 − 6
/// degrees of freedom), and of those the 30th percentile. A quadric, unlike a plane, leaves no
/// curvature in the residual (a plane's grows as r²/2R with the neighbourhood radius r — at 300
/// points on a solid, as large as a bad fit's error); the low percentile ignores neighbourhoods
/// of outliers, which are not surfaces. 0 for fewer than 17 points.
pub(crate) fn surface_noise(points: &[Point3<f64>]) -> f64 {
    if points.len() <= NEIGHBOURS {
        return 0.0;
    }
    // A brute-force neighbour search: for this few probes it is several times faster than
    // building a k-d tree and querying it.
    let mut squared: Vec<(f64, usize)> = Vec::with_capacity(points.len());
    let mut sigmas: Vec<f64> = points
        .iter()
        .step_by(points.len().div_ceil(PROBES))
        .filter_map(|q| {
            squared.clear();
            squared.extend(points.iter().enumerate().map(|(i, p)| ((p - q).norm_squared(), i)));
            squared.select_nth_unstable_by(NEIGHBOURS - 1, |a, b| a.0.total_cmp(&b.0));
            let near: Vec<Vector3<f64>> = squared[..NEIGHBOURS].iter().map(|&(_, i)| points[i].coords).collect();
            quadric_residual(&near)
        })
        .collect();
    if sigmas.is_empty() {
        return 0.0;
    }
    sigmas.sort_by(f64::total_cmp);
    sigmas[sigmas.len() * 3 / 10]
}

/// The RMS residual (over n − 6 degrees of freedom) of the quadric height field fitted to
/// `near` in its principal frame; `None` if the fit is singular.
fn quadric_residual(near: &[Vector3<f64>]) -> Option<f64> {
    let centre = near.iter().sum::<Vector3<f64>>() / near.len() as f64;
    let cov = near.iter().fold(Matrix3::zeros(), |a, p| a + (p - centre) * (p - centre).transpose());
    let eigen = SymmetricEigen::new(cov);
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
    let [normal, u, v] = order.map(|i| eigen.eigenvectors.column(i).into_owned());
    let rows: Vec<(SVector<f64, 6>, f64)> = near
        .iter()
        .map(|p| {
            let d = p - centre;
            let (x, y) = (d.dot(&u), d.dot(&v));
            (SVector::from([x * x, x * y, y * y, x, y, 1.0]), d.dot(&normal))
        })
        .collect();
    let (gram, rhs) = rows
        .iter()
        .fold((SMatrix::<f64, 6, 6>::zeros(), SVector::<f64, 6>::zeros()), |(g, r), (row, z)| (g + row * row.transpose(), r + row * *z));
    let coefficients = gram.cholesky()?.solve(&rhs);
    let squares: f64 = rows.iter().map(|(row, z)| (row.dot(&coefficients) - z).powi(2)).sum();
    Some((squares / (near.len() - 6) as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    #[test]
    fn measures_gaussian_noise_on_a_curved_surface_and_none_on_a_clean_one() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let sphere = crate::Superellipsoid::new(1.0, 1.0, [1.0, 1.0, 1.0]).unwrap();
        let clean = crate::sample::random_surface_samples(&sphere, 300, &mut rng).unwrap();
        // 300 points on a unit sphere: neighbourhoods of radius ~0.45, where a plane would leave
        // ~0.05 of curvature; the quadric leaves rounding.
        assert!(surface_noise(&clean) < 1e-3, "{}", surface_noise(&clean));
        let normal = Normal::new(0.0, 0.01).unwrap();
        let noisy: Vec<Point3<f64>> = clean.iter().map(|p| p + p.coords.normalize() * normal.sample(&mut rng)).collect();
        let sigma = surface_noise(&noisy);
        assert!((0.005..0.015).contains(&sigma), "{sigma}");
        assert_eq!(surface_noise(&clean[..10]), 0.0);
    }
}
