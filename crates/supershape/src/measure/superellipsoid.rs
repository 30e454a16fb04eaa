//! Superellipsoid volume, moments and inertia in closed form; surface area by quadrature.

use crate::math::quadrature::integrate_2d;
use crate::math::special::{beta, gamma, ln_gamma};
use crate::solid::Superellipsoid;
use crate::Error;
use nalgebra::Matrix3;

impl Superellipsoid {
    /// Volume V = 2 a1 a2 a3 ε1 ε2 B(ε1/2 + 1, ε1) B(ε2/2, ε2/2) (Jaklič, Leonardis & Solina,
    /// "Segmentation and Recovery of Superquadrics", 2000, eq. 2.60).
    pub fn volume(&self) -> f64 {
        let [a1, a2, a3] = self.scale();
        let (e1, e2) = (self.eps1(), self.eps2());
        2.0 * a1 * a2 * a3 * e1 * e2 * beta(e1 / 2.0 + 1.0, e1) * beta(e2 / 2.0, e2 / 2.0)
    }

    /// ∫ xᵖ y^q zʳ dV in the shape frame (0 unless p, q, r are all even):
    /// 8 a1^(p+1) a2^(q+1) a3^(r+1) · (ε2²/4) Γ((p+1)ε2/2) Γ((q+1)ε2/2) / Γ(1 + (p+q+2)ε2/2)
    /// · (ε1/2) B((r+1)ε1/2, (p+q+2)ε1/2 + 1) (Jaklič & Solina 2003).
    pub fn moment(&self, p: u32, q: u32, r: u32) -> f64 {
        if p % 2 == 1 || q % 2 == 1 || r % 2 == 1 {
            return 0.0;
        }
        let [a1, a2, a3] = self.scale();
        let (e1, e2) = (self.eps1(), self.eps2());
        let (p, q, r) = (p as f64, q as f64, r as f64);
        let (x, y, s) = ((p + 1.0) * e2 / 2.0, (q + 1.0) * e2 / 2.0, 1.0 + (p + q + 2.0) * e2 / 2.0);
        let ring = if s < 150.0 { gamma(x) * gamma(y) / gamma(s) } else { (ln_gamma(x) + ln_gamma(y) - ln_gamma(s)).exp() };
        8.0 * a1.powf(p + 1.0)
            * a2.powf(q + 1.0)
            * a3.powf(r + 1.0)
            * (e2 * e2 / 4.0)
            * ring
            * (e1 / 2.0)
            * beta((r + 1.0) * e1 / 2.0, (p + q + 2.0) * e1 / 2.0 + 1.0)
    }

    /// Unit-density inertia tensor about the centroid in the shape frame (diagonal):
    /// I_xx = ∫(y² + z²)dV etc. Multiply by a density for a physical body.
    pub fn inertia_local(&self) -> Matrix3<f64> {
        let (xx, yy, zz) = (self.moment(2, 0, 0), self.moment(0, 2, 0), self.moment(0, 0, 2));
        Matrix3::from_diagonal(&nalgebra::Vector3::new(yy + zz, xx + zz, xx + yy))
    }

    /// Unit-density inertia tensor about the centroid (the pose's translation), in world axes:
    /// R·I_local·Rᵀ.
    pub fn inertia(&self) -> Matrix3<f64> {
        let r = self.pose().rotation.to_rotation_matrix();
        r.matrix() * self.inertia_local() * r.matrix().transpose()
    }

    /// Surface area by nested tanh-sinh quadrature to relative tolerance `rel_tol`.
    ///
    /// 8 × one octant of |r_η × r_ω|. The integrand has power singularities at η, ω ∈ {0, π/2}
    /// for small ε (the edges of the near-box); each angle range is split at π/4 and integrated
    /// in u = sin^ε η on [0, π/4] and v = cos^ε η on [π/4, π/2] (likewise ω), which turns every
    /// singular factor into a bounded one, so ε down to 0.01 converges. With C = cos ω, S = sin ω,
    /// T1 = a1²a2² C^(2ε2−2) S^(2ε2−2), T2 = a3²(a2² S^(2ε2−2) C² + a1² C^(2ε2−2) S²),
    /// |r_η × r_ω| = ε1ε2 c^ε1 √(s² c^(2ε1−2) T1 + c² s^(2ε1−2) T2) (c = cos η, s = sin η); the
    /// substitutions divide out the Jacobians in closed form below.
    pub fn surface_area(&self, rel_tol: f64) -> Result<f64, Error> {
        let [a1, a2, a3] = self.scale();
        let (e1, e2) = (self.eps1(), self.eps2());
        let half = std::f64::consts::FRAC_1_SQRT_2;
        // (t1, t2) = (T1, T2) divided by the squared ω-Jacobian, at w = S^ε2 (near the x axis)
        // or w = C^ε2. Powers of the small trig value are taken of w itself (w^(k/ε)), since
        // the value w^(1/ε) underflows for small ε long before its powers stop mattering.
        let omega_terms = |w: f64, near_x_axis: bool| -> (f64, f64) {
            let small_pow = w.powf((4.0 - 2.0 * e2) / e2);
            let large = (1.0 - w.powf(2.0 / e2)).sqrt();
            let large_pow = large.powf(2.0 * e2 - 4.0);
            if near_x_axis {
                (a1 * a1 * a2 * a2 * large_pow, a3 * a3 * (a2 * a2 + a1 * a1 * large_pow * small_pow))
            } else {
                (a1 * a1 * a2 * a2 * large_pow, a3 * a3 * (a2 * a2 * large_pow * small_pow + a1 * a1))
            }
        };
        // The η integrand at w = s^ε1 (near the equator) or w = c^ε1 (near the pole).
        let eta_value = |w: f64, near_equator: bool, t1: f64, t2: f64| -> f64 {
            let large = (1.0 - w.powf(2.0 / e1)).sqrt();
            if near_equator {
                large.powf(e1) * (w.powf((4.0 - 2.0 * e1) / e1) * large.powf(2.0 * e1 - 4.0) * t1 + t2).sqrt()
            } else {
                (w * w * t1 + w.powf(4.0 / e1) * large.powf(2.0 * e1 - 4.0) * t2).sqrt()
            }
        };
        let (w_eta, w_omega) = (half.powf(e1), half.powf(e2));
        let mut total = 0.0;
        for near_equator in [true, false] {
            for near_x_axis in [true, false] {
                let element = |w: f64| {
                    let (t1, t2) = omega_terms(w, near_x_axis);
                    move |v: f64| eta_value(v, near_equator, t1, t2)
                };
                total += integrate_2d(element, (0.0, w_omega), (0.0, w_eta), rel_tol)?.value;
            }
        }
        Ok(8.0 * total)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn volume_anchors() {
        let v = |e1, e2| Superellipsoid::new(e1, e2, [1.0; 3]).unwrap().volume();
        assert!((v(1.0, 1.0) - 4.0 * PI / 3.0).abs() < 1e-14);
        assert!((v(2.0, 2.0) - 4.0 / 3.0).abs() < 1e-14); // octahedron
        assert!((v(1e-3, 1e-3) - 8.0).abs() < 0.03); // → cube
                                                     // cylinder-like ε1 → 0, ε2 = 1: 2π
        assert!((v(1e-3, 1.0) - 2.0 * PI).abs() < 0.02);
    }

    #[test]
    fn moments_of_sphere_and_box() {
        let s = Superellipsoid::new(1.0, 1.0, [1.0, 2.0, 3.0]).unwrap();
        let v = s.volume();
        // ellipsoid: ∫x² dV = V a²/5
        assert!((s.moment(2, 0, 0) - v / 5.0).abs() < 1e-13);
        assert!((s.moment(0, 2, 0) - v * 4.0 / 5.0).abs() < 1e-12);
        assert!((s.moment(0, 0, 2) - v * 9.0 / 5.0).abs() < 1e-12);
        assert!((s.moment(0, 0, 0) - v).abs() < 1e-13);
        assert_eq!(s.moment(1, 0, 0), 0.0);
    }

    #[test]
    fn surface_area_anchors() {
        let area = |e1, e2, a: [f64; 3]| Superellipsoid::new(e1, e2, a).unwrap().surface_area(1e-12).unwrap();
        assert!((area(1.0, 1.0, [1.0; 3]) - 4.0 * PI).abs() < 1e-11);
        assert!((area(2.0, 2.0, [1.0; 3]) - 4.0 * 3f64.sqrt()).abs() < 1e-11); // octahedron
        assert!((area(1.0, 1.0, [1.0, 2.0, 3.0]) - 48.88214630258206).abs() < 1e-10);
        // ε → 0 approaches the cube's 24
        let cube = area(0.01, 0.01, [1.0; 3]);
        assert!(cube < 24.0 && cube > 23.5, "{cube}");
    }
}
