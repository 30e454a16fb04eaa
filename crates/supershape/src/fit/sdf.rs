//! Fitting a superquadric to samples of a signed distance field, as Marching-Primitives does
//! (Liu, Wu, Lin, Wang & Fang, "Marching-Primitives: Shape Abstraction from Signed Distance
//! Function", CVPR 2023).
//!
//! The model's distance at a sample is its signed radial distance d(x) (negative inside),
//! truncated like the field to [−t, t]; the residual is rᵢ = clamp(d(xᵢ)) − sᵢ. Samples that
//! another part of the object explains do not fit any one primitive, so each is an inlier,
//! Gaussian in rᵢ with variance σ², or an outlier uniform on the truncated range (density 1/2t);
//! EM alternates the posteriors zᵢ with a few weighted Levenberg–Marquardt steps on Σ zᵢrᵢ²
//! and the updates of σ² and of the outlier share.

use super::ems::Distance;
use super::lm;
use super::model::Model;
use super::{bounds, normalise, normalised_model, world_superellipsoid, FitOptions};
use crate::solid::Superellipsoid;
use crate::Error;
use nalgebra::Point3;

/// A superquadric fitted to distance samples.
#[derive(Clone, Debug, PartialEq)]
pub struct SdfFit {
    /// The superquadric, world frame.
    pub superellipsoid: Superellipsoid,
    /// Per sample, the posterior probability that the superquadric explains it.
    pub inlier_posteriors: Vec<f64>,
    /// RMS residual of the inliers (posterior > 1/2), world units.
    pub residual: f64,
}

const EM_ITERATIONS: usize = 12;
const LM_STEPS: usize = 8;

/// Fits a superquadric to the field values `sdf` (signed, negative inside, truncated to
/// ±`truncation`) at `points`, starting from `start`. `options.eps_bounds` bound ε1, ε2;
/// `options.outlier_ratio`, if set, fixes the outlier prior.
///
/// Errors on fewer than 10 samples, non-finite values, a length mismatch or a truncation ≤ 0.
pub fn fit_sdf(
    points: &[Point3<f64>],
    sdf: &[f64],
    truncation: f64,
    start: &Superellipsoid,
    options: &FitOptions,
) -> Result<SdfFit, Error> {
    if points.len() != sdf.len() {
        return Err(Error::InvalidInput(format!("{} samples but {} field values", points.len(), sdf.len())));
    }
    crate::check_range("truncation", truncation, 0.0, f64::MAX, true)?;
    if let Some(i) = sdf.iter().position(|v| !v.is_finite()) {
        return Err(Error::InvalidInput(format!("field value {i} is not finite")));
    }
    let (cloud, frame, _) = normalise(points)?;
    let t = truncation / frame.scale;
    let target: Vec<f64> = sdf.iter().map(|v| (v / frame.scale).clamp(-t, t)).collect();
    let bounds = bounds(options);
    let mut model = normalised_model(start, &frame);
    let outlier_density = 1.0 / (2.0 * t);
    let mut w = options.outlier_ratio.unwrap_or(0.2);
    let mut r = Vec::with_capacity(cloud.len());
    residuals(&model, &cloud, &target, t, &mut r);
    let mut sigma2 = (r.iter().map(|v| v * v).sum::<f64>() / r.len() as f64).max(1e-10);
    let mut z = vec![1.0; cloud.len()];
    let mut previous_cost = f64::INFINITY;
    for _ in 0..EM_ITERATIONS {
        let norm = (std::f64::consts::TAU * sigma2).sqrt().recip();
        for (zi, ri) in z.iter_mut().zip(&r) {
            let inlier = (1.0 - w) * norm * (-0.5 * ri * ri / sigma2).exp();
            *zi = inlier / (inlier + w * outlier_density);
        }
        // Clipped, the model's distance no longer depends on the parameters.
        let clipped = |i: usize, d: f64| if d.abs() >= t { (d.signum() * t - target[i], false) } else { (d - target[i], true) };
        let minimum = lm::minimise(model, |m: &Model| lm::radial_normal(m, &cloud, Some(&z), clipped), &bounds, LM_STEPS, 1e-8);
        model = minimum.model;
        residuals(&model, &cloud, &target, t, &mut r);
        let zsum: f64 = z.iter().sum();
        if zsum <= 0.0 {
            break;
        }
        sigma2 = (z.iter().zip(&r).map(|(zi, ri)| zi * ri * ri).sum::<f64>() / zsum).max(1e-10 * t * t);
        if options.outlier_ratio.is_none() {
            w = (1.0 - zsum / cloud.len() as f64).clamp(1e-3, 0.9);
        }
        if (previous_cost - minimum.cost).abs() <= 1e-6 * minimum.cost.max(1e-300) {
            break;
        }
        previous_cost = minimum.cost;
    }
    let inliers: Vec<f64> = r.iter().zip(&z).filter(|(_, &zi)| zi > 0.5).map(|(ri, _)| ri * ri).collect();
    let residual = if inliers.is_empty() { 0.0 } else { (inliers.iter().sum::<f64>() / inliers.len() as f64).sqrt() * frame.scale };
    Ok(SdfFit { superellipsoid: world_superellipsoid(&model, &frame)?, inlier_posteriors: z, residual })
}

/// The residuals rᵢ = clamp(d(xᵢ), −t, t) − sᵢ of `model` at every point of `cloud` into `out`.
fn residuals(model: &Model, cloud: &[Point3<f64>], target: &[f64], t: f64, out: &mut Vec<f64>) {
    model.distances(cloud, out);
    for (r, s) in out.iter_mut().zip(target) {
        *r = r.clamp(-t, t) - s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Pose;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    /// Samples of a box-like superquadric's own radial distance on a grid, fitted from a sphere.
    #[test]
    fn recovers_a_superquadric_from_its_distance_samples() {
        let truth = Superellipsoid::new(0.4, 0.8, [1.2, 0.7, 0.5])
            .unwrap()
            .with_pose(Pose::from_parts(Translation3::new(0.3, -0.2, 0.1), UnitQuaternion::from_euler_angles(0.2, 0.1, 0.4)))
            .unwrap();
        let t = 0.3;
        let (mut points, mut values) = (Vec::new(), Vec::new());
        for i in 0..24 {
            for j in 0..24 {
                for k in 0..24 {
                    let p = Point3::new(-1.5 + 3.0 * i as f64 / 23.0, -1.5 + 3.0 * j as f64 / 23.0, -1.5 + 3.0 * k as f64 / 23.0);
                    let d = super::super::signed_radial_distance(&truth, &p);
                    if d.abs() < t {
                        points.push(p);
                        values.push(d);
                    }
                }
            }
        }
        let start = Superellipsoid::new(1.0, 1.0, [0.8, 0.8, 0.8])
            .unwrap()
            .with_pose(Pose::from_parts(Translation3::new(0.2, 0.0, 0.0), UnitQuaternion::identity()))
            .unwrap();
        let fit = fit_sdf(&points, &values, t, &start, &FitOptions::default()).unwrap();
        let iou = crate::fit::metrics::volumetric_iou(&fit.superellipsoid, &truth, 100_000, 1);
        assert!(iou > 0.97, "IoU {iou}, fit {:?}", fit.superellipsoid);
        assert!(fit.residual < 1e-3, "residual {}", fit.residual);
        let centre: Vector3<f64> = fit.superellipsoid.pose().translation.vector;
        assert!((centre - Vector3::new(0.3, -0.2, 0.1)).norm() < 1e-2);
    }

    #[test]
    fn refuses_mismatched_or_non_finite_input() {
        let s = Superellipsoid::new(1.0, 1.0, [1.0; 3]).unwrap();
        let points: Vec<Point3<f64>> = (0..20).map(|i| Point3::new(i as f64, (i * i) as f64, 1.0)).collect();
        assert!(fit_sdf(&points, &[0.0; 19], 0.1, &s, &FitOptions::default()).is_err());
        let mut values = vec![0.0; 20];
        values[3] = f64::NAN;
        assert!(fit_sdf(&points, &values, 0.1, &s, &FitOptions::default()).is_err());
        assert!(fit_sdf(&points, &[0.0; 20], 0.0, &s, &FitOptions::default()).is_err());
    }
}
