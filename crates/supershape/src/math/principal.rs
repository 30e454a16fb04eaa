//! The principal frame of a point set: a frame that moves and turns with the points.
//!
//! nalgebra gives the eigenvectors; what is here is their order, signs and handedness, which
//! make the frame of a moved point set the moved frame.

use nalgebra::{Matrix3, Point3, Rotation3, SymmetricEigen, Vector3};

/// The principal axes of a point set, oriented so that they turn with it.
#[derive(Clone, Copy, Debug)]
pub struct PrincipalFrame {
    /// The centroid.
    pub centroid: Vector3<f64>,
    /// √(trace of the covariance): the RMS distance of the points from their centroid.
    pub rms_radius: f64,
    /// Columns: the eigenvectors of the covariance, variances in decreasing order. The first two
    /// each point to the side of the larger third moment along them; the third is their cross
    /// product (a right-handed frame). Where two variances are equal the axes in their plane,
    /// and where a third moment vanishes the sign of an axis, are not fixed by the points.
    pub rotation: Rotation3<f64>,
    /// The variances along the axes as shares of the total (they sum to 1), decreasing.
    pub variances: Vector3<f64>,
}

/// The principal frame of `points`; `None` when there are none, when a coordinate is not
/// finite or when all the points are the same.
pub fn principal_frame(points: &[Point3<f64>]) -> Option<PrincipalFrame> {
    if points.is_empty() {
        return None;
    }
    let n = points.len() as f64;
    let centroid = points.iter().fold(Vector3::zeros(), |acc, p| acc + p.coords) / n;
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p.coords - centroid;
        cov += d * d.transpose();
    }
    cov /= n;
    let rms_radius = cov.trace().sqrt();
    if !(rms_radius > 1e-300 && rms_radius.is_finite()) {
        return None;
    }
    // Of the covariance over its trace: the same bits at any units.
    let eigen = SymmetricEigen::new(cov / (rms_radius * rms_radius));
    let mut order = [0, 1, 2];
    order.sort_by(|&i, &j| eigen.eigenvalues[j].total_cmp(&eigen.eigenvalues[i]));
    let mut columns = order.map(|k| eigen.eigenvectors.column(k).into_owned());
    for axis in &mut columns[..2] {
        let skew: f64 = points.iter().map(|p| (p.coords - centroid).dot(axis).powi(3)).sum();
        if skew < 0.0 {
            axis.neg_mut();
        }
    }
    columns[2] = columns[0].cross(&columns[1]);
    Some(PrincipalFrame {
        centroid,
        rms_radius,
        rotation: Rotation3::from_matrix_unchecked(Matrix3::from_columns(&columns)),
        variances: Vector3::from(order.map(|k| eigen.eigenvalues[k])),
    })
}

/// `v`, a coordinate in a normalised frame (unit size), rounded to a multiple of 2⁻²⁶ — far
/// below any scanner's noise. The same cloud moved, turned or rescaled then normalises to the
/// same bits, where 1e-16 differences would otherwise flip one of EM's accept/reject decisions
/// and, now and then, the basin a fit ends in.
pub fn round_normalised(v: Vector3<f64>) -> Vector3<f64> {
    const GRID: f64 = (1u64 << 26) as f64;
    (v * GRID).map(f64::round) / GRID
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    /// An uneven box of points (distinct variances and third moments on every axis).
    fn lopsided() -> Vec<Point3<f64>> {
        (0..400)
            .map(|i| {
                let t = i as f64 * 0.618_034;
                let (u, v, w) = (t.fract(), (t * 1.7).fract(), (t * 2.9).fract());
                Point3::new(3.0 * u * u, 1.5 * v.powi(3), 0.4 * w)
            })
            .collect()
    }

    #[test]
    fn the_frame_turns_and_moves_with_the_points() {
        let points = lopsided();
        let frame = principal_frame(&points).unwrap();
        assert!((frame.variances.sum() - 1.0).abs() < 1e-12);
        assert!(frame.variances[0] > frame.variances[1] && frame.variances[1] > frame.variances[2]);
        assert!((frame.rotation.matrix().determinant() - 1.0).abs() < 1e-12);
        let turn = UnitQuaternion::from_euler_angles(2.1, -0.7, 0.4);
        let shift = Vector3::new(5.0, -3.0, 12.0);
        let moved: Vec<Point3<f64>> = points.iter().map(|p| turn * p + shift).collect();
        let other = principal_frame(&moved).unwrap();
        let expected = turn.to_rotation_matrix() * frame.rotation;
        assert!((other.rotation.matrix() - expected.matrix()).abs().max() < 1e-9, "{} vs {}", other.rotation, expected);
        assert!((other.centroid - (turn * frame.centroid + shift)).norm() < 1e-9);
        assert!((other.rms_radius - frame.rms_radius).abs() < 1e-12);
    }

    #[test]
    fn no_frame_without_spread() {
        assert!(principal_frame(&[]).is_none());
        assert!(principal_frame(&[Point3::new(1.0, 2.0, 3.0); 5]).is_none());
        assert!(principal_frame(&[Point3::new(f64::NAN, 0.0, 0.0), Point3::origin()]).is_none());
    }
}
