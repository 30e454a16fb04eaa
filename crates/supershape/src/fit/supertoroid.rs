//! Recovering a supertoroid (a ring, a torus, a tyre) from points: bounded Levenberg–Marquardt
//! on a radial distance measured in the tube's cross-section, from principal-axis starts, with
//! one trimmed refit against outliers.
//!
//! The distance is [`Supertoroid::radial_distance`]'s: along the ray from the
//! tube's centre line in the point's cross-section.
//!
//! Gradients by forward differences of the 12 parameters: the closed forms would add a page of
//! exponent derivatives for a fit that runs on a subsample of 2 000 points.

use super::lm::{descend, Normal};
use crate::math::principal::principal_frame;
use crate::solid::supertoroid::radial_distance_local;
use crate::solid::{Pose, Supertoroid};
use crate::Error;
use nalgebra::{Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// A recovered supertoroid.
#[derive(Clone, Debug, PartialEq)]
pub struct ToroidFit {
    /// The supertoroid, world frame.
    pub supertoroid: Supertoroid,
    /// Share of the points kept by the trimmed refit (within 3 RMS of the first fit).
    pub inlier_ratio: f64,
    /// RMS distance of those points to the surface, world units.
    pub residual: f64,
    /// The information criterion n·ln(Σd²/n) + 12·ln n on the kept points (as
    /// [`super::fit_deformed`] ranks its models).
    pub bic: f64,
}

/// Which family a single fit recovers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FitModel {
    /// A superellipsoid ([`super::fit`]).
    #[default]
    Superellipsoid,
    /// A supertoroid ([`fit_supertoroid`]).
    Supertoroid,
    /// Both, the one of lower information criterion kept ([`superellipsoid_bic`] against
    /// [`ToroidFit::bic`]).
    Auto,
}

impl FitModel {
    /// The name `--model` takes.
    pub fn name(&self) -> &'static str {
        match self {
            FitModel::Superellipsoid => "superellipsoid",
            FitModel::Supertoroid => "supertoroid",
            FitModel::Auto => "auto",
        }
    }
}

impl std::str::FromStr for FitModel {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "superellipsoid" => Ok(FitModel::Superellipsoid),
            "supertoroid" => Ok(FitModel::Supertoroid),
            "auto" => Ok(FitModel::Auto),
            _ => Err(Error::invalid("model", s, "expected superellipsoid, supertoroid or auto")),
        }
    }
}

/// The information criterion n·ln(Σd²/n) + 11·ln n of a superellipsoid fit on its n inliers
/// (posterior > 1/2), d their radial distances, world units — comparable with
/// [`ToroidFit::bic`] (12 parameters).
pub fn superellipsoid_bic(fit: &super::Fit) -> f64 {
    let n = (fit.inlier_ratio * fit.inlier_posteriors.len() as f64).round().max(1.0);
    n * (fit.residual * fit.residual).max(f64::MIN_POSITIVE).ln() + 11.0 * n.ln()
}

/// Parameters in the normalised frame: ln a1, ln a2, ln a3, ln R (R = a1·a4, the ring's radius
/// along x: the tube's width and the ring's size move apart, not through a4 together), ε1, ε2,
/// a rotation vector applied after `turn`, and the translation.
#[derive(Clone, Copy, Debug)]
struct Params {
    x: [f64; 12],
    /// The rotation so far; x[6..9] turns it further (zero after every step).
    turn: Rotation3<f64>,
}

const EPS_RANGE: [f64; 2] = [0.1, 1.9];
/// a4 − 1 at least this: a ring with a hole (a4 = 1 closes it).
const MIN_HOLE: f64 = 0.02;
/// Points the fit works on (an even subsample of larger clouds).
const WORKING: usize = 2000;
/// Points the starts are ranked on.
const COARSE: usize = 400;
/// Directions tried as the ring's axis.
const AXES: usize = 64;

impl Params {
    fn rotation(&self) -> Rotation3<f64> {
        self.turn * Rotation3::new(Vector3::new(self.x[6], self.x[7], self.x[8]))
    }

    fn shape(&self) -> ([f64; 3], f64, [f64; 2]) {
        let x = &self.x;
        let a1 = x[0].exp();
        ([a1, x[1].exp(), x[2].exp()], (x[3].exp() / a1).max(1.0 + MIN_HOLE), [x[4], x[5]])
    }

    /// The signed distance of `p` (normalised frame) to the surface, outside positive.
    fn distance(&self, p: &Point3<f64>) -> f64 {
        let (scale, a4, eps) = self.shape();
        let q = self.rotation().inverse_transform_vector(&(p.coords - Vector3::new(self.x[9], self.x[10], self.x[11])));
        radial_distance_local(&Point3::from(q), scale, a4, eps)
    }

    /// The parameters moved by `step`, kept in range.
    fn stepped(&self, step: &[f64; 12]) -> Params {
        let mut x = self.x;
        for (v, s) in x.iter_mut().zip(step) {
            *v += s;
        }
        for v in &mut x[..3] {
            *v = v.clamp(-12.0, 6.0);
        }
        x[3] = x[3].clamp(x[0] + MIN_HOLE.ln_1p(), x[0] + 12.0);
        x[4] = x[4].clamp(EPS_RANGE[0], EPS_RANGE[1]);
        x[5] = x[5].clamp(EPS_RANGE[0], EPS_RANGE[1]);
        // The rotation step folded into `turn`: every step's rotation vector starts at zero,
        // where its three components act independently (far from zero they couple, and a round
        // ring's free spin about its axis would carry them there).
        let turn = self.rotation() * Rotation3::new(Vector3::new(step[6], step[7], step[8]));
        (x[6], x[7], x[8]) = (0.0, 0.0, 0.0);
        Params { x, turn }
    }

    fn normal(&self, points: &[Point3<f64>]) -> Normal<12> {
        let mut normal = Normal::<12>::zero();
        let shifted: [Params; 12] = std::array::from_fn(|k| {
            let mut step = [0.0; 12];
            step[k] = 1e-7 * (1.0 + self.x[k].abs());
            Params { x: std::array::from_fn(|j| self.x[j] + step[j]), turn: self.turn }
        });
        for p in points {
            let r = self.distance(p);
            let g: [f64; 12] = std::array::from_fn(|k| (shifted[k].distance(p) - r) / (shifted[k].x[k] - self.x[k]));
            if r.is_finite() && g.iter().all(|v| v.is_finite()) {
                normal.add(1.0, r, &g);
            }
        }
        normal.mirror();
        normal
    }

    fn cost(&self, points: &[Point3<f64>]) -> f64 {
        points.iter().map(|p| self.distance(p).powi(2)).sum()
    }
}

/// Fits one supertoroid to `points` (world frame). Errors on fewer than 12 points, non-finite
/// coordinates or points that are all the same.
pub fn fit_supertoroid(points: &[Point3<f64>]) -> Result<ToroidFit, Error> {
    if points.len() < 12 {
        return Err(Error::InvalidInput(format!("{} points; a supertoroid fit needs at least 12", points.len())));
    }
    if let Some(i) = points.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
        return Err(Error::InvalidInput(format!("point {i} is not finite")));
    }
    let frame =
        principal_frame(points).filter(|f| f.rms_radius > 0.0).ok_or_else(|| Error::InvalidInput("all points are identical".into()))?;
    let scale = frame.rms_radius;
    let normalised: Vec<Point3<f64>> =
        points.iter().map(|p| Point3::from(frame.rotation.inverse_transform_vector(&(p.coords - frame.centroid)) / scale)).collect();
    let working: Vec<Point3<f64>> = normalised.iter().step_by(normalised.len().div_ceil(WORKING)).copied().collect();
    // Starts: the ring's axis along each of 64 directions spread over the half sphere (the
    // principal axes alone fail where two variances are near equal, as a squarish tube's are),
    // with the ring's radius midway between the 2 % and 98 % quantiles of the points' distances
    // from the axis, the tube's half-width and half-height the 95 % quantiles of the distance
    // from that circle in its plane and along the axis, and ε1 of 1, 0.5 or 0.2; the four of
    // least cost are refined.
    let mut starts: Vec<(f64, Params)> = half_sphere(AXES)
        .flat_map(|axis| {
            let turn = Rotation3::rotation_between(&Vector3::z(), &axis).unwrap_or_else(Rotation3::identity);
            let local: Vec<Vector3<f64>> = working.iter().map(|p| turn.inverse_transform_vector(&p.coords)).collect();
            let radii: Vec<f64> = local.iter().map(|q| q.x.hypot(q.y)).collect();
            let ring = (quantile(radii.iter().copied(), 0.02) + quantile(radii.iter().copied(), 0.98)) / 2.0;
            let width = quantile(radii.iter().map(|r| (r - ring).abs()), 0.95).max(1e-3);
            let height = quantile(local.iter().map(|q| q.z.abs()), 0.95).max(1e-3);
            let radius = ring.max(width * (1.0 + 2.0 * MIN_HOLE));
            [1.0, 0.5, 0.2]
                .map(|e1| Params { x: [width.ln(), width.ln(), height.ln(), radius.ln(), e1, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], turn })
        })
        .map(|s| (s.cost(&working), s))
        .collect();
    starts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let refine = |start: Params, cloud: &[Point3<f64>], iterations: usize, rel_tol: f64| {
        descend(start, |m: &Params| m.normal(cloud), |m, s| m.stepped(s), iterations, rel_tol)
    };
    // Ranked on 400 points, the best polished on all the working ones.
    let coarse: Vec<Point3<f64>> = working.iter().step_by(working.len().div_ceil(COARSE)).copied().collect();
    let (ranked, _, _) = starts.iter().take(4).map(|s| refine(s.1, &coarse, 50, 1e-6)).min_by(|a, b| a.1.total_cmp(&b.1)).expect("starts");
    let (best, _, _) = refine(ranked, &working, 100, 1e-9);
    // One trimmed refit on every point: those within 3 RMS of the first fit.
    let rms = (best.cost(&working) / working.len() as f64).sqrt();
    let kept: Vec<Point3<f64>> = normalised.iter().filter(|p| best.distance(p).abs() <= 3.0 * rms.max(1e-9)).copied().collect();
    let kept_working: Vec<Point3<f64>> = kept.iter().step_by(kept.len().div_ceil(WORKING).max(1)).copied().collect();
    let (best, _, _) = if kept_working.len() >= 12 { refine(best, &kept_working, 50, 1e-9) } else { (best, 0.0, 0) };
    let n = kept.len().max(1) as f64;
    let sum: f64 = kept.iter().map(|p| best.distance(p).powi(2)).sum();
    let residual = (sum / n).sqrt() * scale;
    let ([a1, a2, a3], a4, [e1, e2]) = best.shape();
    let rotation = frame.rotation * best.rotation();
    let centre = frame.centroid + frame.rotation * Vector3::new(best.x[9], best.x[10], best.x[11]) * scale;
    let pose = Pose::from_parts(Translation3::from(centre), UnitQuaternion::from_rotation_matrix(&rotation));
    let supertoroid = Supertoroid::new(e1, e2, [a1 * scale, a2 * scale, a3 * scale], a4)?.with_pose(pose)?;
    let bic = n * ((sum * scale * scale / n).max(f64::MIN_POSITIVE)).ln() + 12.0 * n.ln();
    Ok(ToroidFit { supertoroid, inlier_ratio: kept.len() as f64 / points.len() as f64, residual, bic })
}

/// `count` directions spread evenly over the half sphere z > 0 (a Fibonacci lattice).
fn half_sphere(count: usize) -> impl Iterator<Item = Vector3<f64>> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..count).map(move |k| {
        let z = 1.0 - (k as f64 + 0.5) / count as f64;
        let r = (1.0 - z * z).sqrt();
        Vector3::new(r * (golden * k as f64).cos(), r * (golden * k as f64).sin(), z)
    })
}

/// Whether the points leave a hole along some axis through their centroid — fewer than 1 % of
/// them nearer that axis than half their median distance from it (of 64 axes spread over the
/// half sphere; an even subsample of 2 000 points) — as a ring, a torus or a tyre seen whole
/// does and a solid, seen from any side, does not. A screen before [`fit_supertoroid`] that
/// costs a few hundred thousand multiplications.
pub fn has_ring_hole(points: &[Point3<f64>]) -> bool {
    let Some(frame) = principal_frame(points) else { return false };
    let sample: Vec<Vector3<f64>> =
        points.iter().step_by(points.len().div_ceil(WORKING).max(1)).map(|p| p.coords - frame.centroid).collect();
    half_sphere(AXES).any(|axis| {
        let radii: Vec<f64> = sample.iter().map(|q| (q - axis * q.dot(&axis)).norm()).collect();
        let inner = 0.5 * quantile(radii.iter().copied(), 0.5);
        inner > 0.0 && (radii.iter().filter(|&&r| r < inner).count() as f64) < 0.01 * radii.len() as f64
    })
}

/// The `q` quantile of the finite values (0 when there are none).
fn quantile(values: impl Iterator<Item = f64>, q: f64) -> f64 {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return 0.0;
    }
    let at = ((v.len() - 1) as f64 * q).round() as usize;
    *v.select_nth_unstable_by(at, f64::total_cmp).1
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn surface(t: &Supertoroid, n: usize, noise: f64, seed: u64) -> Vec<Point3<f64>> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let pi = std::f64::consts::PI;
                let p = t.point(rng.random_range(-pi..pi), rng.random_range(-pi..pi));
                p + Vector3::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5) * noise
            })
            .collect()
    }

    #[test]
    fn a_posed_supertoroid_is_recovered_from_its_surface() {
        let pose = Pose::from_parts(Translation3::new(1.0, -2.0, 0.5), UnitQuaternion::from_euler_angles(0.4, -0.3, 1.1));
        for (eps1, eps2, scale, a4) in
            [(1.0, 1.0, [0.5, 0.5, 0.5], 4.0), (0.4, 1.0, [0.3, 0.3, 0.8], 3.0), (1.0, 0.3, [0.4, 0.6, 0.4], 2.5)]
        {
            let truth = Supertoroid::new(eps1, eps2, scale, a4).unwrap().with_pose(pose).unwrap();
            let cloud = surface(&truth, 3000, 0.002, 5);
            let fit = fit_supertoroid(&cloud).unwrap();
            let t = fit.supertoroid;
            // The major radius along x and y, the tube's half-height: the same to 2 %.
            let got = [t.scale()[0] * t.a4(), t.scale()[1] * t.a4(), t.scale()[2]];
            let want = [scale[0] * a4, scale[1] * a4, scale[2]];
            let (got, want) =
                if (got[0] - want[0]).abs() > (got[1] - want[0]).abs() { ([got[1], got[0], got[2]], want) } else { (got, want) };
            for k in 0..3 {
                assert!((got[k] - want[k]).abs() < 0.02 * want[k], "{eps1} {eps2}: {got:?} against {want:?}");
            }
            assert!((t.pose().translation.vector - pose.translation.vector).norm() < 0.02, "{eps1} {eps2}");
            assert!(fit.residual < 0.01, "{eps1} {eps2}: residual {}", fit.residual);
        }
    }

    #[test]
    fn a_ring_has_a_hole_and_a_solid_has_none() {
        let pose = Pose::from_parts(Translation3::new(1.0, -2.0, 0.5), UnitQuaternion::from_euler_angles(0.4, -0.3, 1.1));
        let ring = Supertoroid::new(1.0, 1.0, [0.5, 0.5, 0.5], 3.0).unwrap().with_pose(pose).unwrap();
        assert!(has_ring_hole(&surface(&ring, 3000, 0.002, 1)));
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        for s in
            [crate::Superellipsoid::new(1.0, 1.0, [1.0, 1.0, 1.0]).unwrap(), crate::Superellipsoid::new(0.1, 0.1, [2.0, 1.0, 0.3]).unwrap()]
        {
            let points = crate::sample::random_surface_samples(&s, 3000, &mut rng).unwrap();
            assert!(!has_ring_hole(&points), "{s:?}");
        }
    }

    #[test]
    fn bad_input_is_refused() {
        assert!(fit_supertoroid(&[Point3::origin(); 5]).is_err());
        assert!(fit_supertoroid(&[Point3::origin(); 50]).is_err());
        let mut nan = vec![Point3::new(1.0, 2.0, 3.0); 40];
        nan[3].x = f64::NAN;
        assert!(fit_supertoroid(&nan).is_err());
    }
}
