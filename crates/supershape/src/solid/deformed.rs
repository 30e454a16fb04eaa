//! Globally deformed superellipsoids: linear tapering along z, then circular bending (Barr 1984;
//! Solina & Bajcsy 1990).
//!
//! In the shape frame a point q of the superellipsoid is tapered,
//! X = (1 + Kx·z/a3)·x, Y = (1 + Ky·z/a3)·y, Z = z,
//! then bent: with u = X cos α + Y sin α (the coordinate in the bending plane, at angle α about
//! z), v = −X sin α + Y cos α, γ = k·Z and R = 1/k, the z axis becomes an arc of radius R
//! about the centre of curvature at u = R:
//! U = R − (R − u) cos γ, W = (R − u) sin γ, and (U, v, W) rotated back by α.
//! Lengths along the axis are kept (an arc of length Z), a slice at height z is turned rigidly
//! about the centre of curvature and stretched by (1 − k·u) across it, which is the bend's
//! Jacobian. The pose places the deformed shape: p_world = pose · B(T(q)).

use super::{check_pose, Pose, Superellipsoid};
use crate::{check_range, Error};
use nalgebra::{Matrix3, Point3, Unit, Vector3};

/// Circular bending of the z axis with curvature `curvature` (1/length, ≥ 0) towards the
/// direction at `angle_deg` (degrees about z from x) in the xy plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bend {
    /// Curvature k = 1/R of the bent axis (0: no bend).
    pub curvature: f64,
    /// The bending plane's angle α about z, degrees (as descriptions and codes hold it).
    pub angle_deg: f64,
}

/// Tapering then bending; [`Deformation::NONE`] leaves the shape as it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deformation {
    /// Taper factors [Kx, Ky] ∈ [−1, 1]: the x (y) extent at height z is scaled by 1 + K·z/a3.
    pub taper: [f64; 2],
    /// The bend.
    pub bend: Bend,
}

impl Deformation {
    /// No deformation.
    pub const NONE: Deformation = Deformation { taper: [0.0, 0.0], bend: Bend { curvature: 0.0, angle_deg: 0.0 } };

    /// Whether this deforms nothing.
    pub fn is_none(&self) -> bool {
        self.taper == [0.0, 0.0] && self.bend.curvature == 0.0
    }
}

/// A superellipsoid tapered and bent (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeformedSuperellipsoid {
    base: Superellipsoid,
    deformation: Deformation,
    /// (cos α, sin α) of the bending plane.
    direction: (f64, f64),
}

/// The superellipsoid undeformed ([`Deformation::NONE`]).
impl From<Superellipsoid> for DeformedSuperellipsoid {
    fn from(base: Superellipsoid) -> Self {
        DeformedSuperellipsoid::unchecked(base, Deformation::NONE)
    }
}

impl DeformedSuperellipsoid {
    /// `base` (its pose places the deformed shape) tapered and bent by `deformation`. Valid:
    /// Kx, Ky ∈ [−1, 1]; k ≥ 0 with k·a3 < π (the bent axis turns by less than a full circle)
    /// and k·w < 1, w the largest extent in the bending plane after tapering (else the inner
    /// side would pass through the centre of curvature and fold). Without a bend (k = 0) the
    /// plane's angle means nothing and is set to 0, so equal shapes compare equal.
    pub fn new(base: Superellipsoid, mut deformation: Deformation) -> Result<Self, Error> {
        for k in deformation.taper {
            check_range("taper", k, -1.0, 1.0, false)?;
        }
        let Bend { curvature: k, angle_deg } = deformation.bend;
        check_range("bend", k, 0.0, 1e12, false)?;
        check_range("bend_angle", angle_deg, -1e6, 1e6, false)?;
        if k == 0.0 {
            deformation.bend = Bend { curvature: 0.0, angle_deg: 0.0 };
        }
        let (pi_limit, fold_limit, width) = Self::curvature_limits(&base, deformation.taper, angle_deg);
        if k >= pi_limit {
            return Err(Error::invalid(
                "bend",
                k,
                format!("bends the axis by more than a full circle: need bend·a3 < π (bend < {pi_limit:.6})"),
            ));
        }
        if k >= fold_limit {
            return Err(Error::invalid(
                "bend",
                k,
                format!("is tighter than the shape is wide ({width:.6} across the bending plane): need bend < {fold_limit:.6} so the inner side does not fold"),
            ));
        }
        Ok(Self::unchecked(base, deformation))
    }

    /// The curvatures a bend must stay below: (π/a3, so the axis turns by less than a full
    /// circle; 1/w, so the inner side does not fold — w the largest extent across the bending
    /// plane after tapering, a bound from the semi-axes), and w.
    pub(crate) fn curvature_limits(base: &Superellipsoid, taper: [f64; 2], angle_deg: f64) -> (f64, f64, f64) {
        let (s, c) = angle_deg.to_radians().sin_cos();
        let [a1, a2, a3] = base.scale();
        let width = a1 * c.abs() * (1.0 + taper[0].abs()) + a2 * s.abs() * (1.0 + taper[1].abs());
        (std::f64::consts::PI / a3, 1.0 / width, width)
    }

    /// Without the range checks, for an optimiser that keeps its own bounds and differentiates
    /// across them.
    pub(crate) fn unchecked(base: Superellipsoid, deformation: Deformation) -> Self {
        let (s, c) = deformation.bend.angle_deg.to_radians().sin_cos();
        DeformedSuperellipsoid { base, deformation, direction: (c, s) }
    }

    /// The same shape placed by `pose`.
    pub fn with_pose(mut self, pose: Pose) -> Result<Self, Error> {
        check_pose(&pose)?;
        self.base = self.base.with_pose(pose)?;
        Ok(self)
    }

    /// The undeformed superellipsoid (with the pose).
    pub fn base(&self) -> &Superellipsoid {
        &self.base
    }
    /// The deformation.
    pub fn deformation(&self) -> &Deformation {
        &self.deformation
    }
    /// World-from-shape pose.
    pub fn pose(&self) -> &Pose {
        self.base.pose()
    }

    /// (cos α, sin α) of the bending plane.
    pub(crate) fn deformation_direction(&self) -> (f64, f64) {
        self.direction
    }

    /// The taper factors (1 + Kx·z/a3, 1 + Ky·z/a3) at height z.
    #[inline]
    pub(crate) fn taper_at(&self, z: f64) -> (f64, f64) {
        let a3 = self.base.scale()[2];
        let [kx, ky] = self.deformation.taper;
        (1.0 + kx * z / a3, 1.0 + ky * z / a3)
    }

    /// B(T(q)): a shape-frame point of the superellipsoid to its deformed place (shape frame).
    pub fn deform(&self, q: &Point3<f64>) -> Point3<f64> {
        let (sx, sy) = self.taper_at(q.z);
        self.bend_tapered(&Point3::new(sx * q.x, sy * q.y, q.z))
    }

    /// B(p): the bend of a tapered point.
    pub(crate) fn bend_tapered(&self, p: &Point3<f64>) -> Point3<f64> {
        let (x, y, z) = (p.x, p.y, p.z);
        let k = self.deformation.bend.curvature;
        if k == 0.0 {
            return Point3::new(x, y, z);
        }
        let (c, s) = self.direction;
        let (u, v) = (c * x + s * y, -s * x + c * y);
        let gamma = k * z;
        let half = gamma / 2.0;
        // (1 − cos γ)/k and sin γ/k written so that k → 0 loses nothing.
        let (one_minus_cos_over_k, sin_over_k) = (z * half.sin() * sinc(half), z * sinc(gamma));
        let big_u = u * gamma.cos() + one_minus_cos_over_k;
        let w = sin_over_k - u * gamma.sin();
        Point3::new(c * big_u - s * v, s * big_u + c * v, w)
    }

    /// T⁻¹(B⁻¹(p)): a shape-frame point of the deformed shape back to the superellipsoid.
    /// Points past the taper's pinch (1 + K·z/a3 = 0) map to infinity.
    pub fn undeform(&self, p: &Point3<f64>) -> Point3<f64> {
        self.undeform_with_angle(p).0
    }

    /// [`Self::undeform`] and the bend angle γ = k·z there as (sin γ, cos γ) — (0, 1) without a
    /// bend: the inverse bend finds γ as an angle, so the Jacobians at the point need no
    /// further trigonometry ([`Self::jacobians_at`], [`Self::bend_gradient_at`]).
    pub(crate) fn undeform_with_angle(&self, p: &Point3<f64>) -> (Point3<f64>, (f64, f64)) {
        let k = self.deformation.bend.curvature;
        let (x, y, z, angle) = if k == 0.0 {
            (p.x, p.y, p.z, (0.0, 1.0))
        } else {
            let (c, s) = self.direction;
            let (big_u, v, w) = (c * p.x + s * p.y, -s * p.x + c * p.y, p.z);
            // u = R − √((R − U)² + W²) and γ = atan2(W, R − U), multiplied through by k.
            let (du, dw) = (1.0 - k * big_u, k * w);
            let hypot = du.hypot(dw);
            let u = (2.0 * big_u - k * (big_u * big_u + w * w)) / (1.0 + hypot);
            let z = dw.atan2(du) / k;
            // On the bend's axis (hypot = 0) γ is undefined; the atan2 above takes 0 there.
            let angle = if hypot > 0.0 { (dw / hypot, du / hypot) } else { (0.0, 1.0) };
            (c * u - s * v, s * u + c * v, z, angle)
        };
        let (sx, sy) = self.taper_at(z);
        (Point3::new(x / sx, y / sy, z), angle)
    }

    /// The Jacobian ∂(B∘T)/∂q at a shape-frame point q of the superellipsoid.
    pub fn jacobian(&self, q: &Point3<f64>) -> Matrix3<f64> {
        let (bend, taper) = self.jacobians_at(q, (self.deformation.bend.curvature * q.z).sin_cos());
        bend * taper
    }

    /// (∂B/∂p at p = T(q), ∂T/∂q): the bend's and the taper's Jacobians at q, whose bend angle
    /// γ = k·z has the sine and cosine given.
    pub(crate) fn jacobians_at(&self, q: &Point3<f64>, (sg, cg): (f64, f64)) -> (Matrix3<f64>, Matrix3<f64>) {
        let a3 = self.base.scale()[2];
        let [kx, ky] = self.deformation.taper;
        let (sx, sy) = self.taper_at(q.z);
        let taper = Matrix3::new(sx, 0.0, kx * q.x / a3, 0.0, sy, ky * q.y / a3, 0.0, 0.0, 1.0);
        let k = self.deformation.bend.curvature;
        if k == 0.0 {
            return (Matrix3::identity(), taper);
        }
        let (c, s) = self.direction;
        let u = c * sx * q.x + s * sy * q.y;
        let stretch = 1.0 - k * u;
        // In (u, v, z) coordinates the bend is [[cos γ, 0, (1 − ku) sin γ], [0, 1, 0],
        // [−sin γ, 0, (1 − ku) cos γ]]; R_α turns those coordinates back to (x, y, z).
        let in_plane = Matrix3::new(cg, 0.0, stretch * sg, 0.0, 1.0, 0.0, -sg, 0.0, stretch * cg);
        let turn = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        (turn * in_plane * turn.transpose(), taper)
    }

    /// ∂B/∂b at a tapered point p: how the bent point moves with the bend vector
    /// b = k(cos α, sin α) (columns ∂/∂bx, ∂/∂by). With ê = b/k, ê⊥ its normal, u = ê·p,
    /// v = ê⊥·p, ρ = 1/k − u, γ = kz: the bent point is p + ê·ρ(1 − cos γ) in the plane and
    /// ρ sin γ along z, and ∂k/∂b = ê, ∂ê/∂b = ê⊥ê⊥ᵀ/k, ∂u/∂b = (v/k)ê⊥, ∂γ/∂b = z·ê. At
    /// k → 0 the limit is (z²/2)·I in the plane and −z·p along z.
    ///
    /// The bend angle's (sin γ, cos γ) at p are given (see [`Self::undeform_with_angle`]).
    pub(crate) fn bend_gradient_at(&self, p: &Point3<f64>, (sg, cg): (f64, f64)) -> nalgebra::Matrix3x2<f64> {
        use nalgebra::{Matrix3x2, RowVector2, Vector2};
        let k = self.deformation.bend.curvature;
        let plane = Vector2::new(p.x, p.y);
        if k < 1e-9 {
            let z2 = p.z * p.z / 2.0;
            return Matrix3x2::new(z2, 0.0, 0.0, z2, -p.z * p.x, -p.z * p.y);
        }
        let (c, s) = self.direction;
        let (e, normal) = (Vector2::new(c, s), Vector2::new(-s, c));
        let (u, v) = (e.dot(&plane), normal.dot(&plane));
        // 1 − cos γ without cancellation: sin²γ / (1 + cos γ) while cos γ is not near −1.
        let one_minus_cos = if cg > -0.5 { sg * sg / (1.0 + cg) } else { 1.0 - cg };
        let rho = 1.0 / k - u;
        let d_rho = -e / (k * k) - normal * (v / k);
        let d_gamma = e * p.z;
        let d_shift = d_rho * one_minus_cos + d_gamma * (rho * sg);
        let d_height = d_rho * sg + d_gamma * (rho * cg);
        let shift = rho * one_minus_cos;
        let in_plane = e * d_shift.transpose() + normal * normal.transpose() * (shift / k);
        let mut out = Matrix3x2::zeros();
        out.fixed_view_mut::<2, 2>(0, 0).copy_from(&in_plane);
        out.set_row(2, &RowVector2::new(d_height.x, d_height.y));
        out
    }

    /// cof(J)·n = det(J)·J⁻ᵀ·n at q: how the deformation carries a normal (or an area
    /// vector) at the superellipsoid's point q; defined where the taper pinches too (det J = 0).
    pub fn carry_normal(&self, q: &Point3<f64>, n: &Vector3<f64>) -> Vector3<f64> {
        let j = self.jacobian(q);
        let (c1, c2, c3) = (j.column(0).into_owned(), j.column(1).into_owned(), j.column(2).into_owned());
        c2.cross(&c3) * n.x + c3.cross(&c1) * n.y + c1.cross(&c2) * n.z
    }

    /// F(T⁻¹(B⁻¹(p))) at a world point: < 1 inside, 1 on the surface, > 1 outside.
    pub fn inside_outside(&self, p: &Point3<f64>) -> f64 {
        if self.deformation.is_none() {
            return self.base.inside_outside(p);
        }
        self.base.inside_outside_local(&self.undeform(&self.pose().inverse_transform_point(p)))
    }

    /// Whether F(T⁻¹(B⁻¹(p))) < 1 (strictly inside), decided as `inside_outside(p) < 1.0`
    /// ([`Superellipsoid::is_inside_local`] at the undeformed point).
    pub fn is_inside(&self, p: &Point3<f64>) -> bool {
        if self.deformation.is_none() {
            return self.base.is_inside(p);
        }
        self.base.is_inside_local(&self.undeform(&self.pose().inverse_transform_point(p)))
    }

    /// ∇(F∘D⁻¹) at a world point, world coordinates: J⁻ᵀ∇F at the undeformed point.
    pub fn gradient(&self, p: &Point3<f64>) -> Vector3<f64> {
        if self.deformation.is_none() {
            return self.base.gradient(p);
        }
        let q = self.undeform(&self.pose().inverse_transform_point(p));
        // J⁻ᵀ∇F = cof(J)∇F / det J.
        let local = self.carry_normal(&q, &self.base.gradient_local(&q)) / self.jacobian(&q).determinant();
        self.pose().rotation * local
    }

    /// The radial distance of [`Superellipsoid::radial_distance`] measured in the undeformed
    /// frame (at T⁻¹(B⁻¹(p))): exact without deformation, and within the deformation's local
    /// stretch (between the extreme singular values of its Jacobian) of the distance otherwise.
    pub fn radial_distance(&self, p: &Point3<f64>) -> f64 {
        let q = self.undeform(&self.pose().inverse_transform_point(p));
        let f = self.base.inside_outside_local(&q);
        q.coords.norm() * (1.0 - f.powf(-self.base.eps1() / 2.0)).abs()
    }

    /// The surface point at latitude η and longitude ω (see [`Superellipsoid::point`]), world
    /// frame.
    pub fn point(&self, eta: f64, omega: f64) -> Point3<f64> {
        self.pose() * self.deform(&self.base.point_local(eta, omega))
    }

    /// The outward unit normal at (η, ω), world frame: along J⁻ᵀ times the superellipsoid's.
    pub fn normal(&self, eta: f64, omega: f64) -> Unit<Vector3<f64>> {
        let q = self.base.point_local(eta, omega);
        let n = self.base.normal_local(eta, omega);
        Unit::new_normalize(self.pose().rotation * self.carry_normal(&q, &n))
    }
}

/// sin x / x (1 at 0).
#[inline]
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    fn shape(taper: [f64; 2], curvature: f64, angle_deg: f64) -> DeformedSuperellipsoid {
        let pose = Pose::from_parts(Translation3::new(0.3, -1.0, 2.0), UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1));
        let base = Superellipsoid::new(0.6, 1.3, [0.8, 0.5, 2.0]).unwrap().with_pose(pose).unwrap();
        DeformedSuperellipsoid::new(base, Deformation { taper, bend: Bend { curvature, angle_deg } }).unwrap()
    }

    #[test]
    fn deform_and_undeform_are_inverse_and_the_jacobian_matches_differences() {
        for s in
            [shape([0.4, -0.7], 0.0, 0.0), shape([0.0, 0.0], 0.5, 30.0), shape([-0.5, 0.3], 0.7, -120.0), shape([0.2, 0.2], 1e-9, 10.0)]
        {
            for i in 0..40 {
                let t = i as f64 * 0.37;
                let q = Point3::new(0.7 * t.sin(), 0.4 * (1.3 * t).cos(), 1.9 * (0.7 * t).sin());
                let p = s.deform(&q);
                let (back, (sin, cos)) = s.undeform_with_angle(&p);
                assert!((back - q).norm() < 1e-12, "{:?}", s.deformation());
                // The angle the inverse bend reports is the bend's own, γ = k·z.
                let gamma = s.deformation().bend.curvature * q.z;
                assert!((sin - gamma.sin()).abs() < 1e-12 && (cos - gamma.cos()).abs() < 1e-12, "γ {gamma}: ({sin}, {cos})");
                let j = s.jacobian(&q);
                let h = 1e-6;
                for k in 0..3 {
                    let mut dq = Vector3::zeros();
                    dq[k] = h;
                    let fd = (s.deform(&(q + dq)) - s.deform(&(q - dq))) / (2.0 * h);
                    assert!((fd - j.column(k)).norm() < 1e-8, "column {k}: {fd} vs {}", j.column(k));
                }
            }
        }
    }

    #[test]
    fn the_bend_gradient_matches_differences() {
        let base = Superellipsoid::new(0.6, 1.3, [0.8, 0.5, 2.0]).unwrap();
        for b in [[0.3, -0.2], [0.0, 0.45], [1e-12, 0.0], [0.0, 0.0]] {
            let at = |b: [f64; 2]| {
                let curvature = b[0].hypot(b[1]);
                let angle_deg = if curvature > 0.0 { b[1].atan2(b[0]).to_degrees() } else { 0.0 };
                DeformedSuperellipsoid::unchecked(base, Deformation { taper: [0.0, 0.0], bend: Bend { curvature, angle_deg } })
            };
            for p in [Point3::new(0.4, -0.3, 1.2), Point3::new(-0.2, 0.1, -1.7)] {
                let g = at(b).bend_gradient_at(&p, (at(b).deformation.bend.curvature * p.z).sin_cos());
                for k in 0..2 {
                    let h = 1e-6;
                    let (mut plus, mut minus) = (b, b);
                    plus[k] += h;
                    minus[k] -= h;
                    let fd = (at(plus).bend_tapered(&p) - at(minus).bend_tapered(&p)) / (2.0 * h);
                    assert!((fd - g.column(k)).norm() < 1e-7, "b {b:?}, column {k}: {fd} vs {}", g.column(k));
                }
            }
        }
    }

    #[test]
    fn surface_points_are_on_the_surface_with_normals_along_the_gradient() {
        let s = shape([-0.5, 0.3], 0.7, -120.0);
        for i in 0..20 {
            for j in 0..20 {
                let (eta, omega) = (-1.45 + 0.15 * i as f64, -3.0 + 0.3 * j as f64);
                let p = s.point(eta, omega);
                assert!((s.inside_outside(&p) - 1.0).abs() < 1e-10);
                assert!(s.radial_distance(&p) < 1e-10);
                let g = s.gradient(&p);
                assert!(g.normalize().dot(&s.normal(eta, omega)) > 1.0 - 1e-9);
            }
        }
    }

    #[test]
    fn a_small_bend_is_almost_none_and_bad_deformations_are_refused() {
        let (plain, slight) = (shape([0.3, 0.1], 0.0, 0.0), shape([0.3, 0.1], 1e-12, 45.0));
        let q = Point3::new(0.3, -0.2, 1.5);
        assert!((plain.deform(&q) - slight.deform(&q)).norm() < 1e-11);
        let base = Superellipsoid::new(1.0, 1.0, [1.0, 1.0, 2.0]).unwrap();
        let with = |taper: [f64; 2], curvature: f64| {
            DeformedSuperellipsoid::new(base, Deformation { taper, bend: Bend { curvature, angle_deg: 0.0 } })
        };
        assert!(with([1.5, 0.0], 0.0).is_err());
        assert!(with([0.0, f64::NAN], 0.0).is_err());
        assert!(with([0.0, 0.0], -0.1).is_err());
        assert!(with([0.0, 0.0], 1.6).is_err()); // k·a3 > π
        assert!(with([0.5, 0.0], 0.7).unwrap_err().to_string().contains("fold")); // k·1.5 > 1
        assert!(with([0.0, 0.0], 0.9).is_ok());
    }
}
