//! The superquadric being fitted, its residuals and their analytic Jacobians.
//!
//! Everything is evaluated in the log domain: with X = |x/a1| etc., u = (2/ε2) ln X,
//! v = (2/ε2) ln Y, ln G = lse(u, v), p = (ε2/ε1) ln G, q = (2/ε1) ln Z, ln F = lse(p, q), where
//! lse is log-sum-exp. The shares w_x = e^(u − ln G), s_G = e^(p − ln F), s_Z = 1 − s_G then give
//! every derivative of ln F in closed form without division by a vanishing coordinate (except the
//! ∂/∂x terms, which are zero on the axes), and nothing overflows for far outliers and ε → 0,
//! where F itself is 1e300 or infinite.

use crate::math::elementary::{Elementary, Lanes, Libm};
use nalgebra::{Point3, Rotation3, Vector3};

/// Number of free parameters: ε1, ε2, a1, a2, a3, rotation (3, a local rotation vector),
/// translation (3).
pub(crate) const N_PARAMS: usize = 11;

/// Superquadric parameters in the working (normalised) frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Model {
    pub eps: [f64; 2],
    pub scale: [f64; 3],
    pub rotation: Rotation3<f64>,
    pub translation: Vector3<f64>,
}

/// A residual and its gradient with respect to the 11 parameters.
pub(crate) type Row = (f64, [f64; N_PARAMS]);

/// (ln(eᵃ + eᵇ), eᵃ/(eᵃ + eᵇ), eᵇ/(eᵃ + eᵇ)); all shares 0 when both are −∞.
#[inline(always)]
fn lse_shares<E: Elementary>(a: f64, b: f64) -> (f64, f64, f64) {
    let m = a.max(b);
    let e = E::exp(-(a - b).abs());
    let (big, small) = (1.0 / (1.0 + e), e / (1.0 + e));
    let (sa, sb) = if a >= b { (big, small) } else { (small, big) };
    if m == f64::NEG_INFINITY {
        (m, 0.0, 0.0)
    } else {
        (m + E::ln_1p(e), sa, sb)
    }
}

/// The terms of the radial distance at one shape-frame point, from which its gradient follows
/// without another transcendental function.
#[derive(Clone, Copy, Debug)]
struct RadialTerms {
    /// ln|x/a1|, ln|y/a2|, ln|z/a3|.
    logs: [f64; 3],
    ln_g: f64,
    ln_f: f64,
    /// w_x, w_y, s_G, s_Z.
    shares: [f64; 4],
    /// |x|.
    norm: f64,
    /// F^(−ε1/2).
    k: f64,
    /// The signed radial distance.
    d: f64,
}

/// Points whose radial distances [`Model::radial_chunk`] computes together.
pub(crate) const CHUNK: usize = 16;

/// The radial distances of up to [`CHUNK`] points and their terms, one array per quantity (the
/// entries past the caller's points are stale): the loop that fills it runs the same
/// branch-free arithmetic on every entry (see [`crate::math::elementary`]), which the compiler
/// turns into vector instructions.
#[derive(Clone, Debug)]
pub(crate) struct RadialChunk {
    local: [[f64; CHUNK]; 3],
    logs: [[f64; CHUNK]; 3],
    ln_g: [f64; CHUNK],
    ln_f: [f64; CHUNK],
    shares: [[f64; CHUNK]; 4],
    norm: [f64; CHUNK],
    k: [f64; CHUNK],
    /// The signed radial distances.
    pub d: [f64; CHUNK],
}

impl Default for RadialChunk {
    fn default() -> Self {
        let zero = [0.0; CHUNK];
        RadialChunk { local: [zero; 3], logs: [zero; 3], ln_g: zero, ln_f: zero, shares: [zero; 4], norm: zero, k: zero, d: zero }
    }
}

/// ln F and its derivatives at a local point.
struct LogF {
    ln_f: f64,
    /// ∂ln F/∂(ε1, ε2, a1, a2, a3)
    d_shape: [f64; 5],
    /// ∂ln F/∂x_local
    d_x: Vector3<f64>,
}

impl Model {
    /// The model of a world-frame superellipsoid.
    pub fn of(s: &crate::Superellipsoid) -> Model {
        Model {
            eps: [s.eps1(), s.eps2()],
            scale: s.scale(),
            rotation: s.pose().rotation.to_rotation_matrix(),
            translation: s.pose().translation.vector,
        }
    }

    /// The point in the shape frame.
    #[inline]
    pub fn local(&self, p: &Point3<f64>) -> Vector3<f64> {
        self.rotation.inverse_transform_vector(&(p.coords - self.translation))
    }

    /// ln G, ln F and the shares (w_x, w_y, s_G, s_Z) of their terms, from one exp and one
    /// ln_1p per log-sum-exp: with e = exp(−|a − b|), lse = max + ln(1 + e) and the shares are
    /// 1/(1+e) and e/(1+e).
    #[inline(always)]
    fn log_terms<E: Elementary>(&self, x: &Vector3<f64>) -> ([f64; 3], f64, f64, [f64; 4]) {
        let [e1, e2] = self.eps;
        let [a1, a2, a3] = self.scale;
        let logs = [E::ln(x.x.abs() / a1), E::ln(x.y.abs() / a2), E::ln(x.z.abs() / a3)];
        let (u, v) = (2.0 / e2 * logs[0], 2.0 / e2 * logs[1]);
        let (ln_g, wx, wy) = lse_shares::<E>(u, v);
        let p = e2 / e1 * ln_g;
        let q = 2.0 / e1 * logs[2];
        let (ln_f, sg, sz) = lse_shares::<E>(p, q);
        (logs, ln_g, ln_f, [wx, wy, sg, sz])
    }

    fn log_f(&self, x: &Vector3<f64>) -> LogF {
        self.log_f_from(x, self.log_terms::<Libm>(x))
    }

    /// ln F and its derivatives from the terms of [`Model::log_terms`].
    #[inline(always)]
    fn log_f_from(&self, x: &Vector3<f64>, terms: ([f64; 3], f64, f64, [f64; 4])) -> LogF {
        let [e1, e2] = self.eps;
        let [a1, a2, a3] = self.scale;
        let (logs, ln_g, ln_f, [wx, wy, sg, sz]) = terms;
        let (u, v) = (2.0 / e2 * logs[0], 2.0 / e2 * logs[1]);
        let (p, q) = (e2 / e1 * ln_g, 2.0 / e1 * logs[2]);
        // s·(log-term) with the convention 0·(−∞) = 0
        let times = |s: f64, l: f64| if s == 0.0 { 0.0 } else { s * l };
        let d_e1 = -(times(sg, p) + times(sz, q)) / e1;
        let d_e2 = if sg == 0.0 { 0.0 } else { sg / e1 * (ln_g - times(wx, u) - times(wy, v)) };
        let k = 2.0 / e1;
        let d_shape = [d_e1, d_e2, -k * sg * wx / a1, -k * sg * wy / a2, -k * sz / a3];
        let over = |s: f64, c: f64| if c == 0.0 { 0.0 } else { s / c };
        let d_x = Vector3::new(k * over(sg * wx, x.x), k * over(sg * wy, x.y), k * over(sz, x.z));
        LogF { ln_f, d_shape, d_x }
    }

    /// Chains ∂r/∂shape and ∂r/∂x_local into the full parameter gradient.
    #[inline(always)]
    fn row(&self, r: f64, d_shape: [f64; 5], g: Vector3<f64>, x: &Vector3<f64>) -> Row {
        let d_rot = g.cross(x);
        let d_t = -(self.rotation * g);
        (r, [d_shape[0], d_shape[1], d_shape[2], d_shape[3], d_shape[4], d_rot.x, d_rot.y, d_rot.z, d_t.x, d_t.y, d_t.z])
    }

    /// Signed radial distance d = |x|(1 − F^(−ε1/2)) (Gross & Boult 1988), negative inside,
    /// and its gradient.
    pub fn radial(&self, p: &Point3<f64>) -> Row {
        let (d, g) = self.radial_lazy(p, |_| true);
        (d, g.unwrap_or([0.0; N_PARAMS]))
    }

    /// The radial distance, and its gradient only if `want(d)` — EMS skips the gradient of
    /// points whose posterior makes them outliers.
    #[inline]
    pub fn radial_lazy(&self, p: &Point3<f64>, want: impl FnOnce(f64) -> bool) -> (f64, Option<[f64; N_PARAMS]>) {
        let x = self.local(p);
        let terms = self.radial_terms::<Libm>(&x);
        (terms.d, want(terms.d).then(|| self.radial_gradient(&x, &terms)))
    }

    /// Radial distance only (no gradient).
    pub fn radial_distance(&self, p: &Point3<f64>) -> f64 {
        self.radial_terms::<Libm>(&self.local(p)).d
    }

    /// The terms of the signed radial distance d = |x|(1 − F^(−ε1/2)) at a shape-frame point;
    /// at the centre, where the ray is undefined, d = −(smallest semi-axis). Branch-free, so
    /// that [`Model::radial_chunk`] vectorises.
    #[inline(always)]
    fn radial_terms<E: Elementary>(&self, x: &Vector3<f64>) -> RadialTerms {
        let (logs, ln_g, ln_f, shares) = self.log_terms::<E>(x);
        let norm = x.norm();
        let k = E::exp(-0.5 * self.eps[0] * ln_f);
        let smallest = self.scale[0].min(self.scale[1]).min(self.scale[2]);
        let d = if norm == 0.0 { -smallest } else { norm * (1.0 - k) };
        RadialTerms { logs, ln_g, ln_f, shares, norm, k, d }
    }

    /// The gradient of the radial distance at shape-frame point `x` from its terms.
    #[inline(always)]
    fn radial_gradient(&self, x: &Vector3<f64>, terms: &RadialTerms) -> [f64; N_PARAMS] {
        let RadialTerms { norm: n, k, d, .. } = *terms;
        if n == 0.0 {
            return [0.0; N_PARAMS];
        }
        let lf = self.log_f_from(x, (terms.logs, terms.ln_g, terms.ln_f, terms.shares));
        let half = 0.5 * self.eps[0];
        // ∂k/∂θ = −k·(ε1/2)·∂lnF/∂θ, plus −k·lnF/2 for ε1
        let mut d_shape = lf.d_shape.map(|v| n * k * half * v);
        d_shape[0] += n * k * 0.5 * lf.ln_f;
        let g = x * ((1.0 - k) / n) + lf.d_x * (n * k * half);
        self.row(d, d_shape, g, x).1
    }

    /// The radial distances of `points` (at most [`CHUNK`]) and their terms into `chunk`
    /// (inlined, to be compiled for the caller's vector instructions: see
    /// [`crate::math::elementary::vectorised`]).
    #[inline(always)]
    pub fn radial_chunk(&self, points: &[Point3<f64>], chunk: &mut RadialChunk) {
        debug_assert!(points.len() <= CHUNK);
        for (j, p) in points.iter().enumerate() {
            let x = self.local(p);
            [chunk.local[0][j], chunk.local[1][j], chunk.local[2][j]] = [x.x, x.y, x.z];
        }
        // Every entry, points or not, so that the loop has a fixed length.
        for j in 0..CHUNK {
            let t = self.radial_terms::<Lanes>(&Vector3::new(chunk.local[0][j], chunk.local[1][j], chunk.local[2][j]));
            for a in 0..3 {
                chunk.logs[a][j] = t.logs[a];
            }
            for a in 0..4 {
                chunk.shares[a][j] = t.shares[a];
            }
            (chunk.ln_g[j], chunk.ln_f[j], chunk.norm[j], chunk.k[j], chunk.d[j]) = (t.ln_g, t.ln_f, t.norm, t.k, t.d);
        }
    }

    /// The gradient of the radial distance of point `j` of `chunk` (filled by
    /// [`Model::radial_chunk`] for this model).
    #[inline(always)]
    pub fn chunk_gradient(&self, chunk: &RadialChunk, j: usize) -> [f64; N_PARAMS] {
        let x = Vector3::new(chunk.local[0][j], chunk.local[1][j], chunk.local[2][j]);
        let terms = RadialTerms {
            logs: [0, 1, 2].map(|a| chunk.logs[a][j]),
            ln_g: chunk.ln_g[j],
            ln_f: chunk.ln_f[j],
            shares: [0, 1, 2, 3].map(|a| chunk.shares[a][j]),
            norm: chunk.norm[j],
            k: chunk.k[j],
            d: chunk.d[j],
        };
        self.radial_gradient(&x, &terms)
    }

    /// Solina & Bajcsy (1990): √(a1a2a3)·(F^ε1 − 1), and its gradient.
    pub fn implicit(&self, p: &Point3<f64>) -> Row {
        let x = self.local(p);
        let lf = self.log_f(&x);
        let e1 = self.eps[0];
        let root = (self.scale[0] * self.scale[1] * self.scale[2]).sqrt();
        let f_e = if lf.ln_f == f64::NEG_INFINITY { 0.0 } else { (e1 * lf.ln_f).exp() };
        let r = root * (f_e - 1.0);
        let mut d_shape = lf.d_shape.map(|v| root * f_e * e1 * v);
        if f_e > 0.0 {
            d_shape[0] += root * f_e * lf.ln_f;
        }
        for k in 0..3 {
            d_shape[2 + k] += r / (2.0 * self.scale[k]);
        }
        let g = lf.d_x * (root * f_e * e1);
        self.row(r, d_shape, g, &x)
    }

    /// Applies a parameter step (rotation by a local rotation vector), clamped to `bounds`.
    pub fn stepped(&self, step: &[f64; N_PARAMS], bounds: &Bounds) -> Model {
        let clamp = |v: f64, lo: f64, hi: f64| v.clamp(lo, hi);
        Model {
            eps: [clamp(self.eps[0] + step[0], bounds.eps[0], bounds.eps[1]), clamp(self.eps[1] + step[1], bounds.eps[0], bounds.eps[1])],
            scale: [0, 1, 2].map(|k| clamp(self.scale[k] + step[2 + k], bounds.scale[0], bounds.scale[1])),
            rotation: self.rotation * Rotation3::new(Vector3::new(step[5], step[6], step[7])),
            translation: self.translation + Vector3::new(step[8], step[9], step[10]),
        }
    }
}

/// Box bounds on the shape parameters.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds {
    pub eps: [f64; 2],
    pub scale: [f64; 2],
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> Model {
        Model {
            eps: [0.6, 1.3],
            scale: [1.0, 1.5, 0.7],
            rotation: Rotation3::from_euler_angles(0.3, -0.4, 1.2),
            translation: Vector3::new(0.2, -0.1, 0.3),
        }
    }

    fn check_gradient(f: impl Fn(&Model, &Point3<f64>) -> Row) {
        let m = model();
        let bounds = Bounds { eps: [1e-3, 4.0], scale: [1e-6, 1e6] };
        for p in [Point3::new(0.9, 0.4, -0.3), Point3::new(-2.0, 1.0, 0.5), Point3::new(0.1, 0.05, 0.02), Point3::new(0.0, 3.0, 0.0)] {
            let (r, grad) = f(&m, &p);
            for k in 0..N_PARAMS {
                let h = 1e-6;
                let mut step = [0.0; N_PARAMS];
                step[k] = h;
                let plus = f(&m.stepped(&step, &bounds), &p).0;
                step[k] = -h;
                let minus = f(&m.stepped(&step, &bounds), &p).0;
                let fd = (plus - minus) / (2.0 * h);
                assert!((fd - grad[k]).abs() < 1e-5 * (1.0 + grad[k].abs()), "param {k} at {p}: fd {fd} vs {} (r = {r})", grad[k]);
            }
        }
    }

    #[test]
    fn radial_gradient_matches_differences() {
        check_gradient(|m, p| m.radial(p));
    }

    #[test]
    fn implicit_gradient_matches_differences() {
        check_gradient(|m, p| m.implicit(p));
    }

    #[test]
    fn radial_distance_agrees_with_the_shape() {
        let m = model();
        let s = crate::Superellipsoid::new(m.eps[0], m.eps[1], m.scale)
            .unwrap()
            .with_pose(crate::Pose::from_parts(m.translation.into(), nalgebra::UnitQuaternion::from_rotation_matrix(&m.rotation)))
            .unwrap();
        for p in [Point3::new(0.9, 0.4, -0.3), Point3::new(-2.0, 1.0, 0.5), Point3::new(50.0, -20.0, 10.0)] {
            let d = m.radial(&p).0;
            assert!((d.abs() - s.radial_distance(&p)).abs() < 1e-12 * (1.0 + d.abs()));
            assert!((m.radial_distance(&p) - d).abs() < 1e-15 * (1.0 + d.abs()));
        }
        // Far outlier with tiny ε: finite residual and gradient.
        let sharp = Model { eps: [0.01, 0.01], ..m };
        let (d, g) = sharp.radial(&Point3::new(100.0, 80.0, -60.0));
        assert!(d.is_finite() && g.iter().all(|v| v.is_finite()));
    }
}
