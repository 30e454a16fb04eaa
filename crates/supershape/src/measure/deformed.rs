//! Measures of tapered and bent superellipsoids.
//!
//! Volume in closed form: the taper's Jacobian is (1 + Kx·z/a3)(1 + Ky·z/a3), whose odd part
//! integrates to zero, so V = V0 + Kx·Ky·∫z² dV / a3²; the bend's Jacobian 1 − k·u integrates
//! to V too, since every tapered slice is centred on the axis (∫u = 0 over it).
//!
//! Moments (centroid, inertia) by one quadrature along z: the slice at height z is a
//! superellipse with semi-axes a·(1 − |z/a3|^(2/ε1))^(ε1/2), scaled by the taper, which the bend
//! turns rigidly about the centre of curvature while stretching it by 1 − k·u. Every integrand
//! (1, the coordinates, their products, each times 1 − k·u) is a polynomial of degree ≤ 3 in the
//! slice coordinates, so the four-point rule (±√(2Mxx/A), 0), (0, ±√(2Myy/A)) with weights A/4
//! — which reproduces the slice's area A, its zero odd moments and its second moments Mxx, Myy —
//! integrates it exactly over the slice.
//!
//! Surface area by nested tanh-sinh quadrature of |cof(J)·(∂P/∂η × ∂P/∂ω)| over the eight
//! octants of (η, ω), each angle range split at π/4 and integrated in w = sinᵉ or cosᵉ of the
//! angle (as [`crate::solid::Superellipsoid::surface_area`] does), which removes the parametrisation's power
//! singularities; the deformation's cofactor matrix is smooth.

use super::dirichlet;
use crate::math::quadrature::{integrate, integrate_2d};
use crate::solid::DeformedSuperellipsoid;
use crate::Error;
use nalgebra::{Matrix3, Point3, Vector3};
use std::f64::consts::FRAC_1_SQRT_2;

/// Volume, first and second moments of a solid (unit density, shape frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassMoments {
    /// ∫ dV.
    pub volume: f64,
    /// ∫ p dV.
    pub first: Vector3<f64>,
    /// ∫ p pᵀ dV.
    pub second: Matrix3<f64>,
}

impl DeformedSuperellipsoid {
    /// Volume, exact (see the module documentation).
    pub fn volume(&self) -> f64 {
        let [kx, ky] = self.deformation().taper;
        let a3 = self.base().scale()[2];
        self.base().volume() + kx * ky * self.base().moment(0, 0, 2) / (a3 * a3)
    }

    /// Volume and first and second moments in the shape frame, by quadrature along z to
    /// relative tolerance `rel_tol` (exact in each slice).
    pub fn moments_local(&self, rel_tol: f64) -> Result<MassMoments, Error> {
        let base = self.base();
        let [a1, a2, a3] = base.scale();
        let (e1, e2) = (base.eps1(), base.eps2());
        let h = e2 / 2.0; // 1/n of the slice's superellipse |x|^n + |y|^n = 1
                          // Area, ∫x², ∫y² of the unit slice (semi-axes 1) times a1a2, a1³a2, a1a2³.
        let unit = |p: f64, q: f64| 4.0 * h * h * dirichlet((p + 1.0) * h, (q + 1.0) * h);
        let (area0, xx0, yy0) = (a1 * a2 * unit(0.0, 0.0), a1.powi(3) * a2 * unit(2.0, 0.0), a1 * a2.powi(3) * unit(0.0, 2.0));
        let k = self.deformation().bend.curvature;
        let (c, s) = self.deformation_direction();
        // The ten moments' integrands at height z, from the slice's four points.
        let slice = |z: f64| -> [f64; 10] {
            let radius = (1.0 - (z / a3).abs().powf(2.0 / e1)).max(0.0).powf(e1 / 2.0);
            let (sx, sy) = self.taper_at(z);
            let area = area0 * radius * radius * sx * sy;
            let mut out = [0.0; 10];
            if area <= 0.0 {
                return out;
            }
            let hx = (2.0 * xx0 * radius.powi(4) * sx.powi(3) * sy / area).sqrt();
            let hy = (2.0 * yy0 * radius.powi(4) * sx * sy.powi(3) / area).sqrt();
            for (x, y) in [(hx, 0.0), (-hx, 0.0), (0.0, hy), (0.0, -hy)] {
                let w = area / 4.0 * (1.0 - k * (c * x + s * y));
                let p = self.bend_tapered(&Point3::new(x, y, z));
                let f = [1.0, p.x, p.y, p.z, p.x * p.x, p.y * p.y, p.z * p.z, p.x * p.y, p.x * p.z, p.y * p.z];
                for (o, v) in out.iter_mut().zip(f) {
                    *o += w * v;
                }
            }
            out
        };
        // A moment may vanish by symmetry, leaving an integrand of rounding noise that no
        // relative tolerance can meet: each is integrated as f + Lᵈ·1 (L bounds |p|, d the
        // moment's degree), a positive integrand, and Lᵈ·V taken off again — so the tolerance
        // is relative to Lᵈ·V, the size the moment is measured against.
        let reach = a3 + 2.0 * a1.max(a2);
        let along = |g: &dyn Fn(f64) -> f64| -> Result<f64, Error> {
            Ok(integrate(|z, _, _| g(z), -a3, 0.0, rel_tol)?.value + integrate(|z, _, _| g(z), 0.0, a3, rel_tol)?.value)
        };
        let volume = along(&|z| slice(z)[0])?;
        let mut totals = [volume; 10];
        for (i, total) in totals.iter_mut().enumerate().skip(1) {
            let lift = reach.powi(if i < 4 { 1 } else { 2 });
            *total = along(&|z| {
                let f = slice(z);
                f[i] + lift * f[0]
            })? - lift * volume;
        }
        let [v, x, y, z, xx, yy, zz, xy, xz, yz] = totals;
        Ok(MassMoments { volume: v, first: Vector3::new(x, y, z), second: Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz) })
    }

    /// The centroid, world frame.
    pub fn centroid(&self, rel_tol: f64) -> Result<Point3<f64>, Error> {
        let m = self.moments_local(rel_tol)?;
        Ok(self.pose() * Point3::from(m.first / m.volume))
    }

    /// Unit-density inertia tensor about the centroid, world axes.
    pub fn inertia(&self, rel_tol: f64) -> Result<Matrix3<f64>, Error> {
        let m = self.moments_local(rel_tol)?;
        let centroid = m.first / m.volume;
        let spread = m.second - m.volume * centroid * centroid.transpose();
        let local = Matrix3::identity() * spread.trace() - spread;
        let r = self.pose().rotation.to_rotation_matrix();
        Ok(r.matrix() * local * r.matrix().transpose())
    }

    /// Surface area to relative tolerance `rel_tol` (see the module documentation).
    pub fn surface_area(&self, rel_tol: f64) -> Result<f64, Error> {
        let base = self.base();
        if self.deformation().is_none() {
            return base.surface_area(rel_tol);
        }
        let [a1, a2, a3] = base.scale();
        let (e1, e2) = (base.eps1(), base.eps2());
        let (top_eta, top_omega) = (FRAC_1_SQRT_2.powf(e1), FRAC_1_SQRT_2.powf(e2));
        let mut total = 0.0;
        for octant in 0..8u8 {
            let sign = |bit: u8| if octant >> bit & 1 == 1 { -1.0 } else { 1.0 };
            let (sx, sy, sz) = (sign(0), sign(1), sign(2));
            for (near_equator, near_x_axis) in [(true, true), (true, false), (false, true), (false, false)] {
                // |cof(J)·(∂P/∂w_η × ∂P/∂w_ω)| at the substituted angles (w_η, w_ω).
                let element = |w_omega: f64| {
                    let [(cx, d_cx), (cy, d_cy)] = trig_powers(w_omega, e2, near_x_axis);
                    move |w_eta: f64| -> f64 {
                        let [(ring, d_ring), (height, d_height)] = trig_powers(w_eta, e1, near_equator);
                        let p = Point3::new(sx * a1 * ring * cx, sy * a2 * ring * cy, sz * a3 * height);
                        let d_eta = Vector3::new(sx * a1 * d_ring * cx, sy * a2 * d_ring * cy, sz * a3 * d_height);
                        let d_omega = Vector3::new(sx * a1 * ring * d_cx, sy * a2 * ring * d_cy, 0.0);
                        let normal = d_eta.cross(&d_omega);
                        let scale = normal.amax();
                        if scale == 0.0 {
                            return 0.0;
                        }
                        // Scaled first: next to an edge the factors are large enough to overflow.
                        self.carry_normal(&p, &(normal / scale)).norm() * scale
                    }
                };
                total += integrate_2d(element, (0.0, top_omega), (0.0, top_eta), rel_tol)?.value;
            }
        }
        Ok(total)
    }
}

/// [(cosᵉ t, d/dw), (sinᵉ t, d/dw)] of an angle t ∈ [0, π/2] in the variable that removes the
/// parametrisation's power singularity next to it: w = sinᵉ t on [0, π/4] (`near_zero`), else
/// w = cosᵉ t; w runs over [0, 2^(−e/2)]. The other power is (1 − w^(2/e))^(e/2).
fn trig_powers(w: f64, e: f64, near_zero: bool) -> [(f64, f64); 2] {
    let rest = (1.0 - w.powf(2.0 / e)).max(0.0);
    let other = (rest.powf(e / 2.0), -w.powf(2.0 / e - 1.0) * rest.powf(e / 2.0 - 1.0));
    if near_zero {
        [other, (w, 1.0)]
    } else {
        [(w, 1.0), other]
    }
}

#[cfg(test)]
mod tests {
    use crate::solid::{Bend, Deformation, DeformedSuperellipsoid, Superellipsoid};

    fn deformed(e: [f64; 2], taper: [f64; 2], curvature: f64) -> DeformedSuperellipsoid {
        let base = Superellipsoid::new(e[0], e[1], [0.8, 0.6, 1.5]).unwrap();
        DeformedSuperellipsoid::new(base, Deformation { taper, bend: Bend { curvature, angle_deg: 35.0 } }).unwrap()
    }

    #[test]
    fn no_deformation_gives_the_superellipsoid_measures() {
        for e in [[1.0, 1.0], [0.3, 0.7], [1.6, 0.5]] {
            let d = deformed(e, [0.0, 0.0], 0.0);
            let base = d.base();
            let m = d.moments_local(1e-12).unwrap();
            assert!((m.volume / base.volume() - 1.0).abs() < 1e-10, "{e:?}");
            assert!((d.volume() / base.volume() - 1.0).abs() < 1e-14);
            for (k, exact) in [base.moment(2, 0, 0), base.moment(0, 2, 0), base.moment(0, 0, 2)].into_iter().enumerate() {
                assert!((m.second[(k, k)] / exact - 1.0).abs() < 1e-10, "{e:?} axis {k}");
            }
            assert!((d.surface_area(1e-9).unwrap() / base.surface_area(1e-10).unwrap() - 1.0).abs() < 1e-7, "{e:?}");
        }
    }

    #[test]
    fn the_closed_form_volume_matches_the_slice_quadrature() {
        for (taper, k) in [([0.6, -0.4], 0.0), ([0.0, 0.0], 0.9), ([-0.8, 0.5], 0.5)] {
            let d = deformed([0.5, 1.2], taper, k);
            let m = d.moments_local(1e-12).unwrap();
            assert!((m.volume / d.volume() - 1.0).abs() < 1e-10, "{taper:?} {k}: {} vs {}", m.volume, d.volume());
        }
    }
}
