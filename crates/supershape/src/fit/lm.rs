//! A bounded, weighted Levenberg–Marquardt for the 11 superquadric parameters.
//!
//! Written here rather than taken from the `levenberg-marquardt` crate because that crate has
//! no bounds (ε and the semi-axes must stay in range, which here is a projection of each step)
//! and no per-point weights (EMS weights every residual by its inlier posterior), and because
//! it stores the N×11 Jacobian: here JᵀWJ and JᵀWr are accumulated point by point in one pass
//! that also yields the residuals, so a trial step costs exactly one sweep over the cloud.
//! Damping follows Marquardt (1963): (JᵀWJ + λ·diag(JᵀWJ))Δ = −JᵀWr, λ ÷ 3 on success, × 4 on
//! failure.

use super::model::{Bounds, Model, RadialChunk, Row, CHUNK, N_PARAMS};
use crate::math::elementary;
use nalgebra::{Point3, SMatrix, SVector};

/// The normal equations at one model of `N` parameters (the superquadric's 11 by default).
pub(crate) struct Normal<const N: usize = N_PARAMS> {
    pub cost: f64,
    pub jtj: SMatrix<f64, N, N>,
    pub jtr: SVector<f64, N>,
}

impl<const N: usize> Normal<N> {
    pub fn zero() -> Self {
        Normal { cost: 0.0, jtj: SMatrix::zeros(), jtr: SVector::zeros() }
    }

    /// Adds one weighted residual row (lower triangle of JᵀWJ only, whose columns are
    /// contiguous in nalgebra's column-major storage, so the inner loop vectorises; see
    /// [`Normal::mirror`]).
    #[inline]
    pub fn add(&mut self, w: f64, r: f64, g: &[f64; N]) {
        self.cost += w * r * r;
        for a in 0..N {
            let wa = w * g[a];
            self.jtr[a] += wa * r;
            let mut column = self.jtj.column_mut(a);
            for (b, gb) in g.iter().enumerate().skip(a) {
                column[b] += wa * gb;
            }
        }
    }

    /// Completes JᵀWJ from its lower triangle.
    pub fn mirror(&mut self) {
        for a in 0..N {
            for b in 0..a {
                self.jtj[(b, a)] = self.jtj[(a, b)];
            }
        }
    }

    /// The damped Gauss–Newton step (JᵀWJ + λ·diag)Δ = −JᵀWr, if the system is solvable.
    pub fn step(&self, lambda: f64) -> Option<[f64; N]> {
        let mut damped = self.jtj;
        for k in 0..N {
            damped[(k, k)] += lambda * self.jtj[(k, k)].max(1e-12) + 1e-15;
        }
        damped.cholesky().map(|c| (-c.solve(&self.jtr)).into())
    }
}

/// A residual of the model at point number `i`.
pub(crate) trait Residual: Fn(&Model, usize, &Point3<f64>) -> Row {}
impl<F: Fn(&Model, usize, &Point3<f64>) -> Row> Residual for F {}

/// The normal equations of Σ wᵢrᵢ² at `model` for a residual computed point by point.
pub(crate) fn accumulate(model: &Model, points: &[Point3<f64>], weights: Option<&[f64]>, residual: &impl Residual) -> Normal {
    let mut normal = Normal::<N_PARAMS>::zero();
    for (i, p) in points.iter().enumerate() {
        let w = weights.map_or(1.0, |w| w[i]);
        if w <= 1e-12 {
            continue;
        }
        let (r, g) = residual(model, i, p);
        if r.is_finite() && g.iter().all(|v| v.is_finite()) {
            normal.add(w, r, &g);
        }
    }
    normal.mirror();
    normal
}

/// The normal equations of Σ wᵢrᵢ² at `model` for a residual of the radial distance dᵢ:
/// `residual(i, dᵢ)` is rᵢ and whether it moves with dᵢ (∂rᵢ = ∂dᵢ) or not (clipped: ∂rᵢ = 0).
/// [`CHUNK`] points at a time, the distances in loops that vectorise and the gradients of the
/// points that need one from the distances' terms; points of weight ≤ 1e-12 are skipped.
pub(crate) fn radial_normal(
    model: &Model,
    points: &[Point3<f64>],
    weights: Option<&[f64]>,
    residual: impl Fn(usize, f64) -> (f64, bool),
) -> Normal {
    let mut normal = Normal::<N_PARAMS>::zero();
    let mut chunk = RadialChunk::default();
    elementary::vectorised(
        #[inline(always)]
        || {
            for (c, chunk_points) in points.chunks(CHUNK).enumerate() {
                model.radial_chunk(chunk_points, &mut chunk);
                for j in 0..chunk_points.len() {
                    let i = c * CHUNK + j;
                    let w = weights.map_or(1.0, |w| w[i]);
                    if w <= 1e-12 {
                        continue;
                    }
                    match residual(i, chunk.d[j]) {
                        (r, true) => {
                            let g = model.chunk_gradient(&chunk, j);
                            if r.is_finite() && g.iter().all(|v| v.is_finite()) {
                                normal.add(w, r, &g);
                            }
                        }
                        (r, false) if r.is_finite() => normal.cost += w * r * r,
                        _ => {}
                    }
                }
            }
        },
    );
    normal.mirror();
    normal
}

/// Result of a minimisation.
pub(crate) struct Minimum {
    pub model: Model,
    pub cost: f64,
    pub evaluations: usize,
}

/// Minimises the cost whose normal equations `normal` accumulates at a model, from `start`, for
/// at most `max_iterations` accepted or rejected steps, stopping when a step lowers the cost by
/// less than `rel_tol` of it.
pub(crate) fn minimise(start: Model, normal: impl Fn(&Model) -> Normal, bounds: &Bounds, max_iterations: usize, rel_tol: f64) -> Minimum {
    let (model, cost, evaluations) =
        descend(start, normal, |m: &Model, step: &[f64; N_PARAMS]| m.stepped(step, bounds), max_iterations, rel_tol);
    Minimum { model, cost, evaluations }
}

/// Levenberg–Marquardt over any parameter set `M` of `N` parameters: `normal` accumulates the
/// normal equations at a parameter set, `stepped` applies (and bounds) a step. Returns the
/// parameters, their cost and the number of `normal` evaluations.
pub(crate) fn descend<M: Copy, const N: usize>(
    start: M,
    normal: impl Fn(&M) -> Normal<N>,
    stepped: impl Fn(&M, &[f64; N]) -> M,
    max_iterations: usize,
    rel_tol: f64,
) -> (M, f64, usize) {
    let mut model = start;
    let mut current = normal(&model);
    let mut evaluations = 1;
    let mut lambda = 1e-3;
    for _ in 0..max_iterations {
        let Some(step) = current.step(lambda) else {
            lambda *= 4.0;
            continue;
        };
        let candidate = stepped(&model, &step);
        let trial = normal(&candidate);
        evaluations += 1;
        if trial.cost.is_finite() && trial.cost < current.cost {
            let gain = (current.cost - trial.cost) / current.cost.max(f64::MIN_POSITIVE);
            model = candidate;
            current = trial;
            lambda = (lambda / 3.0).max(1e-9);
            if gain < rel_tol {
                break;
            }
        } else {
            lambda *= 4.0;
            if lambda > 1e8 {
                break;
            }
        }
    }
    (model, current.cost, evaluations)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Vector3};
    use proptest::prelude::*;

    proptest! {
        /// The vectorised normal equations are the point-by-point ones (the platform's libm
        /// against this crate's vectorised exp and ln: within rounding), clipped residuals and
        /// zero weights included.
        #[test]
        fn radial_normal_equations_match_the_point_by_point_ones(
            eps in (0.1f64..1.9, 0.1f64..1.9),
            scale in (0.3f64..2.0, 0.3f64..2.0, 0.3f64..2.0),
            angles in (-3.0f64..3.0, -1.5f64..1.5, -3.0f64..3.0),
            coords in prop::collection::vec((-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0, 0.0f64..1.0), 1..70),
            clip in 0.05f64..2.0,
        ) {
            let model = Model {
                eps: [eps.0, eps.1],
                scale: [scale.0, scale.1, scale.2],
                rotation: Rotation3::from_euler_angles(angles.0, angles.1, angles.2),
                translation: Vector3::new(0.1, -0.2, 0.3),
            };
            let points: Vec<Point3<f64>> = coords.iter().map(|c| Point3::new(c.0, c.1, c.2)).collect();
            // Every fourth point weighs nothing.
            let weights: Vec<f64> = coords.iter().enumerate().map(|(i, c)| if i % 4 == 3 { 0.0 } else { c.3 }).collect();
            let target = |i: usize| 0.3 * coords[i].3 - 0.1;
            let vectorised = radial_normal(&model, &points, Some(&weights), |i, d| {
                if d.abs() >= clip { (d.signum() * clip - target(i), false) } else { (d - target(i), true) }
            });
            let by_point = accumulate(&model, &points, Some(&weights), &|m: &Model, i, p: &Point3<f64>| {
                let (d, g) = m.radial(p);
                if d.abs() >= clip { (d.signum() * clip - target(i), [0.0; N_PARAMS]) } else { (d - target(i), g) }
            });
            let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-9 * (scale + 1e-12);
            prop_assert!(close(vectorised.cost, by_point.cost, by_point.cost), "{} vs {}", vectorised.cost, by_point.cost);
            let jtj_scale = by_point.jtj.amax();
            for (a, b) in vectorised.jtj.iter().zip(by_point.jtj.iter()) {
                prop_assert!(close(*a, *b, jtj_scale), "JᵀWJ {a} vs {b}");
            }
            let jtr_scale = by_point.jtr.amax();
            for (a, b) in vectorised.jtr.iter().zip(by_point.jtr.iter()) {
                prop_assert!(close(*a, *b, jtr_scale), "JᵀWr {a} vs {b}");
            }
        }
    }
}
