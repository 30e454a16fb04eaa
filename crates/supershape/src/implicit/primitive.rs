//! The implicit field of each shape.
//!
//! Every primitive is written through a gauge `G` (G < 1 inside, 1 on the surface) with an
//! exact gradient, normalised to `f = (1 − G)/|∇G|`: the first-order signed distance, exact on
//! the surface and close to the Euclidean distance near it. The gauges are nested p-norms and
//! star-shaped radii, evaluated so that no power can overflow (ε down to 1e-3 gives exponents
//! of 2000).

use super::{Aabb, Field};
use crate::curve::{Superellipse, Superformula};
use crate::solid::{Solid, Supershape3dKind};
use crate::{check_range, Error, Pose};
use nalgebra::{Point3, Vector2, Vector3};
use std::f64::consts::TAU;

/// A 2D profile for extrusions and revolutions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile {
    /// A superellipse.
    Superellipse(Superellipse),
    /// A single-turn superformula (star-shaped about the origin).
    Superformula(Superformula),
}

/// One leaf of a CSG tree: a solid, or a 2D profile made solid.
#[derive(Clone, Debug, PartialEq)]
pub struct Primitive {
    shape: Shape,
    pose: Pose,
    /// Half-extents of the local box holding the solid.
    half: Vector3<f64>,
    /// Beyond this distance from the local box the field is replaced by minus that distance:
    /// the sign is kept and no blend reaches that far (the CSG widens it for large blends).
    margin: f64,
}

#[derive(Clone, Debug, PartialEq)]
enum Shape {
    Solid(Solid),
    Extrusion { profile: Profile, half_height: f64 },
    Revolution { profile: Profile },
}

impl Primitive {
    /// The field of a superellipsoid, supertoroid or 3D supershape (with its pose). Sweeps and
    /// twisted spherical 3D supershapes have no closed-form inside test and are refused.
    pub fn solid(solid: Solid) -> Result<Self, Error> {
        let half = match &solid {
            Solid::Superellipsoid(s) => Vector3::from(s.scale()),
            Solid::Supertoroid(t) => {
                let [a1, a2, a3] = t.scale();
                Vector3::new(a1 * (t.a4() + 1.0), a2 * (t.a4() + 1.0), a3)
            }
            Solid::Supershape3d(s) => {
                let r1 = 1.02 * crate::solid::supershape3d_extent(s.r1()).1;
                let r2 = 1.02 * crate::solid::supershape3d_extent(s.r2()).1;
                match s.kind() {
                    Supershape3dKind::Spherical if s.twist() != 0.0 => {
                        return Err(Error::invalid(
                            "twist",
                            s.twist(),
                            "a twisted spherical 3D supershape has no closed-form inside test; mesh it parametrically",
                        ))
                    }
                    Supershape3dKind::Spherical => Vector3::new(r1 * r2, r1 * r2, r2),
                    Supershape3dKind::Toroidal { radius } => Vector3::new(r1 * (radius + r2), r1 * (radius + r2), r2),
                }
            }
            Solid::Sweep(_) => {
                return Err(Error::invalid("kind", "sweep", "sweeps have no implicit field; mesh them parametrically"));
            }
        };
        let pose = match &solid {
            Solid::Superellipsoid(s) => *s.pose(),
            Solid::Supertoroid(t) => *t.pose(),
            Solid::Supershape3d(s) => *s.pose(),
            Solid::Sweep(s) => *s.pose(),
        };
        Ok(Primitive::build(Shape::Solid(solid), pose, half))
    }

    /// A profile in the xy plane extruded over z ∈ [−height/2, height/2], then placed by `pose`.
    pub fn extrusion(profile: Profile, height: f64, pose: Pose) -> Result<Self, Error> {
        let height = check_range("height", height, 0.0, 1e12, true)?;
        let [hx, hy] = profile_half(&profile)?;
        Ok(Primitive::build(Shape::Extrusion { profile, half_height: height / 2.0 }, pose, Vector3::new(hx, hy, height / 2.0)))
    }

    /// A profile revolved about the z axis: the profile's x becomes the distance from the axis
    /// and its y becomes z (the half x ≥ 0 of the profile sweeps the solid), placed by `pose`.
    pub fn revolution(profile: Profile, pose: Pose) -> Result<Self, Error> {
        let [hx, hy] = profile_half(&profile)?;
        Ok(Primitive::build(Shape::Revolution { profile }, pose, Vector3::new(hx, hx, hy)))
    }

    fn build(shape: Shape, pose: Pose, half: Vector3<f64>) -> Self {
        Primitive { shape, pose, half, margin: 0.25 * half.norm() }
    }

    /// The DESIGN §2 kind of the underlying shape.
    pub fn kind(&self) -> &'static str {
        match &self.shape {
            Shape::Solid(s) => s.kind(),
            Shape::Extrusion { profile, .. } | Shape::Revolution { profile } => match profile {
                Profile::Superellipse(_) => "superellipse",
                Profile::Superformula(_) => "superformula",
            },
        }
    }

    pub(crate) fn widen_margin(&mut self, reach: f64) {
        self.margin = self.margin.max(2.0 * reach);
    }

    /// The field in the primitive's frame.
    fn local_value(&self, q: &Point3<f64>) -> f64 {
        let outside = Aabb::centered(self.half).distance(q);
        if outside > self.margin {
            return -outside;
        }
        let deep = self.half.min();
        match &self.shape {
            Shape::Solid(Solid::Superellipsoid(s)) => {
                let [a1, a2, a3] = s.scale();
                let (ring, d_ring) = pnorm2(q.x / a1, q.y / a2, 2.0 / s.eps2());
                let (g, dg) = pnorm2(ring, q.z / a3, 2.0 / s.eps1());
                normalised(g, Vector3::new(dg.x * d_ring.x / a1, dg.x * d_ring.y / a2, dg.y / a3), deep)
            }
            Shape::Solid(Solid::Supertoroid(t)) => {
                let [a1, a2, a3] = t.scale();
                let (ring, d_ring) = pnorm2(q.x / a1, q.y / a2, 2.0 / t.eps2());
                let (g, dg) = pnorm2(ring - t.a4(), q.z / a3, 2.0 / t.eps1());
                normalised(g, Vector3::new(dg.x * d_ring.x / a1, dg.x * d_ring.y / a2, dg.y / a3), deep)
            }
            Shape::Solid(Solid::Supershape3d(s)) => {
                // ρ = |(x, y)|/r1(θ) is the distance in the profile plane; r2 is a star gauge there.
                let (rho, d_rho) = star_gauge(|phi| polar(s.r1(), phi), q.x, q.y);
                let grad_rho = Vector3::new(d_rho.x, d_rho.y, 0.0);
                match s.kind() {
                    Supershape3dKind::Spherical => {
                        let (g, dg) = star_gauge(|phi| polar(s.r2(), phi), rho, q.z);
                        normalised(g, grad_rho * dg.x + Vector3::z() * dg.y, deep)
                    }
                    Supershape3dKind::Toroidal { radius } => {
                        // Undo the twist: the profile point was turned by τθ about the tube centre.
                        let theta = q.y.atan2(q.x);
                        let (sn, cs) = (s.twist() * theta).sin_cos();
                        let (u, w) = (rho - radius, q.z);
                        let (a, b) = (cs * u + sn * w, -sn * u + cs * w);
                        let (g, dg) = star_gauge(|phi| polar(s.r2(), phi), a, b);
                        let rr = q.x * q.x + q.y * q.y;
                        let grad_theta = if rr > 0.0 { Vector3::new(-q.y / rr, q.x / rr, 0.0) } else { Vector3::zeros() };
                        let tau = s.twist();
                        let grad_a = grad_rho * cs + Vector3::z() * sn + grad_theta * (tau * b);
                        let grad_b = -grad_rho * sn + Vector3::z() * cs - grad_theta * (tau * a);
                        normalised(g, grad_a * dg.x + grad_b * dg.y, deep)
                    }
                }
            }
            Shape::Solid(Solid::Sweep(_)) => unreachable!("refused by Primitive::solid"),
            Shape::Extrusion { profile, half_height } => {
                let across = profile_value(profile, q.x, q.y, deep);
                across.min(half_height - q.z.abs())
            }
            Shape::Revolution { profile } => profile_value(profile, q.x.hypot(q.y), q.z, deep),
        }
    }
}

impl Field for Primitive {
    fn value(&self, p: &Point3<f64>) -> f64 {
        self.local_value(&self.pose.inverse_transform_point(p))
    }

    fn bounds(&self) -> Aabb {
        Aabb::centered(self.half).transformed(&self.pose, &Vector3::repeat(1.0))
    }
}

/// Half-extents of a profile's box; the profile must be a closed star-shaped curve.
fn profile_half(profile: &Profile) -> Result<[f64; 2], Error> {
    match profile {
        Profile::Superellipse(e) => Ok([e.a(), e.b()]),
        Profile::Superformula(f) => {
            if !f.is_single_turn() {
                return Err(Error::invalid("m", f.params().m1, "a profile must close after one turn (a star-shaped superformula)"));
            }
            let (lo, hi) = crate::solid::supershape3d_extent(f);
            if !(lo > 0.0 && hi.is_finite()) {
                return Err(Error::invalid("superformula", format!("radius in [{lo}, {hi}]"), "the radius must stay positive and finite"));
            }
            Ok([1.02 * hi, 1.02 * hi])
        }
    }
}

/// The normalised 2D field of a profile at (x, y).
fn profile_value(profile: &Profile, x: f64, y: f64, deep: f64) -> f64 {
    let (g, dg) = match profile {
        Profile::Superellipse(e) if e.nx() == e.ny() => {
            let (g, dg) = pnorm2(x / e.a(), y / e.b(), e.nx());
            (g, Vector2::new(dg.x / e.a(), dg.y / e.b()))
        }
        Profile::Superellipse(e) => star_gauge(
            |phi| {
                // The polar radius of unequal exponents has no closed form; its slope comes from
                // a central difference (error ~1e-10 relative).
                let h = 1e-5;
                (e.radius(phi), (e.radius(phi + h) - e.radius(phi - h)) / (2.0 * h))
            },
            x,
            y,
        ),
        Profile::Superformula(f) => star_gauge(|phi| polar(f, phi), x, y),
    };
    let n = dg.norm();
    if n > 0.0 && n.is_finite() {
        (1.0 - g) / n
    } else {
        deep * (1.0 - g)
    }
}

fn polar(f: &Superformula, phi: f64) -> (f64, f64) {
    let s = f.polar(phi);
    (s.r, s.dr)
}

/// (1 − G)/|∇G|, or a depth of `deep` where the gauge has no gradient (its centre).
#[inline]
fn normalised(g: f64, grad: Vector3<f64>, deep: f64) -> f64 {
    let n = grad.norm();
    if n > 0.0 && n.is_finite() {
        (1.0 - g) / n
    } else {
        deep * (1.0 - g)
    }
}

/// The p-norm N = (|u|^p + |v|^p)^(1/p) and its gradient ((|u|/N)^(p−1)·sign u, …), scaled by
/// the larger component so that no power overflows.
#[inline]
fn pnorm2(u: f64, v: f64, p: f64) -> (f64, Vector2<f64>) {
    let m = u.abs().max(v.abs());
    if m == 0.0 {
        return (0.0, Vector2::zeros());
    }
    let (su, sv) = (u.abs() / m, v.abs() / m);
    let n = m * (su.powf(p) + sv.powf(p)).powf(1.0 / p);
    let (ru, rv) = (u.abs() / n, v.abs() / n);
    (n, Vector2::new(ru.powf(p - 1.0).copysign(u), rv.powf(p - 1.0).copysign(v)))
}

/// The star gauge G = |(x, y)|/r(φ), φ = atan2(y, x), of a polar curve r with slope r′, and
/// ∇G = p̂/r − (r′/r²)·(−y, x)/|p|.
#[inline]
fn star_gauge(radius: impl Fn(f64) -> (f64, f64), x: f64, y: f64) -> (f64, Vector2<f64>) {
    let s = x.hypot(y);
    if s == 0.0 {
        return (0.0, Vector2::zeros());
    }
    let phi = y.atan2(x);
    let (r, dr) = radius(phi.rem_euclid(TAU));
    let g = s / r;
    let grad = Vector2::new(x / s, y / s) / r - Vector2::new(-y / s, x / s) * (dr / (r * r));
    (g, grad)
}
