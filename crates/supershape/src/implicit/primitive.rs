//! The implicit field of each shape.
//!
//! Every primitive is written through a gauge `G` (G < 1 inside, 1 on the surface) with an
//! exact gradient, normalised to `f = (1 − G)/|∇G|`: the first-order signed distance, exact on
//! the surface and close to the Euclidean distance near it. The gauges are nested p-norms and
//! star-shaped radii, evaluated so that no power can overflow (ε down to 1e-3 gives exponents
//! of 2000).

use super::{Aabb, Field, Region};
use crate::curve::{PolarCurve, Superellipse};
use crate::solid::{Solid, Supershape3dKind};
use crate::spec::ShapeKind;
use crate::{check_range, Error, Pose};
use nalgebra::{Point3, Vector2, Vector3};
use std::f64::consts::TAU;

/// A 2D profile for extrusions and revolutions.
// A superformula carries its function pair (two polynomials at most, ~300 bytes); a scene holds
// a handful of profiles, so boxing it would buy nothing but an allocation per evaluation setup.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum Profile {
    /// A superellipse.
    Superellipse(Superellipse),
    /// A single-turn superformula or closed C-point curve (star-shaped about the origin).
    Polar(PolarCurve),
}

/// One leaf of a CSG tree: a solid, or a 2D profile made solid.
#[derive(Clone, Debug, PartialEq)]
pub struct Primitive {
    shape: Body,
    pose: Pose,
    /// Half-extents of the local box holding the solid.
    half: Vector3<f64>,
    /// Beyond this distance from the local box the field is replaced by minus that distance:
    /// the sign is kept and no blend reaches that far (the CSG widens it for large blends).
    margin: f64,
    /// A bound L on |∇G| over all space, if finite: then (1 − G)/L is 1-Lipschitz and a lower
    /// bound of the distance to the surface, which makes [`Field::classify`] rigorous.
    gauge_lipschitz: Option<f64>,
}

// One per leaf, built once: boxing the large variant would only add an indirection per evaluation.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
/// What a primitive's field is made of: a solid, or a 2D profile extruded or revolved.
enum Body {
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
            Solid::Deformed(d) => {
                // The largest |coordinate| of the deformed surface on a 96 × 48 grid, with a
                // margin for what the grid misses.
                let mut half = Vector3::zeros();
                for i in 0..=48 {
                    for j in 0..96 {
                        let eta = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / 48.0;
                        let omega = TAU * j as f64 / 96.0;
                        half = half.sup(&d.deform(&d.base().point_local(eta, omega)).coords.abs());
                    }
                }
                half * 1.05
            }
            Solid::Supertoroid(t) => {
                let [a1, a2, a3] = t.scale();
                Vector3::new(a1 * (t.a4() + 1.0), a2 * (t.a4() + 1.0), a3)
            }
            Solid::Supershape3d(s) => {
                let r1 = 1.02 * s.r1().extent().1;
                let r2 = 1.02 * s.r2().extent().1;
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
            Solid::Deformed(d) => *d.pose(),
            Solid::Supertoroid(t) => *t.pose(),
            Solid::Supershape3d(s) => *s.pose(),
            Solid::Sweep(s) => *s.pose(),
        };
        Ok(Primitive::build(Body::Solid(solid), pose, half))
    }

    /// A profile in the xy plane extruded over z ∈ [−height/2, height/2], then placed by `pose`.
    pub fn extrusion(profile: Profile, height: f64, pose: Pose) -> Result<Self, Error> {
        let height = check_range("height", height, 0.0, 1e12, true)?;
        let [hx, hy] = profile_half(&profile)?;
        Ok(Primitive::build(Body::Extrusion { profile, half_height: height / 2.0 }, pose, Vector3::new(hx, hy, height / 2.0)))
    }

    /// A profile revolved about the z axis: the profile's x becomes the distance from the axis
    /// and its y becomes z (the half x ≥ 0 of the profile sweeps the solid), placed by `pose`.
    pub fn revolution(profile: Profile, pose: Pose) -> Result<Self, Error> {
        let [hx, hy] = profile_half(&profile)?;
        Ok(Primitive::build(Body::Revolution { profile }, pose, Vector3::new(hx, hx, hy)))
    }

    fn build(shape: Body, pose: Pose, half: Vector3<f64>) -> Self {
        let gauge_lipschitz = match &shape {
            // Nested p-norms with p ≥ 1 (ε ≤ 2): each level's gradient has Euclidean norm ≤ c(p),
            // so |∇G| ≤ c(2/ε1)·c(2/ε2)/min(a). Pinched shapes (ε > 2) have cusps: no bound.
            Body::Solid(Solid::Superellipsoid(s)) => nested_bound(s.eps1(), s.eps2(), s.scale()),
            Body::Solid(Solid::Supertoroid(t)) => nested_bound(t.eps1(), t.eps2(), t.scale()),
            Body::Solid(Solid::Supershape3d(s)) if s.twist() == 0.0 => {
                // |∇G|² = H_a²|∇ρ|² + H_b² ≤ |∇H|²·max(|∇ρ|², 1)
                star_lipschitz(|phi| polar(s.r2(), phi)).zip(star_lipschitz(|phi| polar(s.r1(), phi))).map(|(l2, l1)| l2 * l1.max(1.0))
            }
            Body::Solid(_) => None,
            Body::Extrusion { profile, .. } | Body::Revolution { profile } => match profile {
                Profile::Superellipse(e) if e.nx() == e.ny() && e.nx() >= 1.0 => Some(pnorm_gradient_bound(e.nx()) / e.a().min(e.b())),
                Profile::Superellipse(_) => None,
                Profile::Polar(f) => star_lipschitz(|phi| polar(f, phi)),
            },
        };
        Primitive { shape, pose, half, margin: 0.05 * half.norm(), gauge_lipschitz }
    }

    /// The kind name of the underlying shape ([`crate::spec::ShapeKind`], or `sweep`).
    pub fn kind(&self) -> &'static str {
        match &self.shape {
            Body::Solid(s) => s.kind(),
            Body::Extrusion { profile, .. } | Body::Revolution { profile } => match profile {
                Profile::Superellipse(_) => ShapeKind::Superellipse.name(),
                Profile::Polar(PolarCurve::Formula(_)) => ShapeKind::Superformula.name(),
                Profile::Polar(PolarCurve::CPoints(_)) => ShapeKind::CPoints.name(),
            },
        }
    }

    pub(crate) fn widen_margin(&mut self, reach: f64) {
        // a blend reaching r/4 acts where operands differ by less than r: stay exact that far
        self.margin = self.margin.max(4.0 * reach);
    }

    /// The field in the primitive's frame: the normalised gauge, capped by the distance to
    /// the box faces inside and by the radial distance outside (both at least the true
    /// distance, so the caps only remove overshoot far from the surface), and `−distance` to
    /// the box beyond the margin.
    fn local_value(&self, q: &Point3<f64>) -> f64 {
        let outside = Aabb::centered(self.half).distance(q);
        if outside > self.margin {
            return -outside;
        }
        let inner = (self.half - q.coords.abs()).min();
        match &self.shape {
            Body::Extrusion { profile, half_height } => {
                let (g, grad) = profile_gauge(profile, q.x, q.y);
                capped(g, grad.norm(), inner, q.xy().coords.norm(), true).min(half_height - q.z.abs())
            }
            Body::Revolution { profile } => {
                let (g, grad) = profile_gauge(profile, q.x.hypot(q.y), q.z);
                capped(g, grad.norm(), inner, q.coords.norm(), true)
            }
            Body::Solid(solid) => {
                let (g, grad) = solid_gauge(solid, q);
                let star = matches!(solid, Solid::Superellipsoid(_))
                    || matches!(solid, Solid::Supershape3d(s) if s.kind() == Supershape3dKind::Spherical);
                capped(g, grad.norm(), inner, q.coords.norm(), star)
            }
        }
    }

    /// (1 − G)/L in the primitive's frame: a 1-Lipschitz lower bound of the signed distance with
    /// the sign of the field (|value| ≥ it, since |∇G| ≤ L).
    fn local_lower_bound(&self, q: &Point3<f64>, lipschitz: f64) -> f64 {
        match &self.shape {
            Body::Extrusion { profile, half_height } => {
                ((1.0 - profile_gauge(profile, q.x, q.y).0) / lipschitz).min(half_height - q.z.abs())
            }
            Body::Revolution { profile } => (1.0 - profile_gauge(profile, q.x.hypot(q.y), q.z).0) / lipschitz,
            Body::Solid(solid) => (1.0 - solid_gauge(solid, q).0) / lipschitz,
        }
    }
}

/// The gauge G (< 1 inside) of a solid and its gradient, in the shape frame.
fn solid_gauge(solid: &Solid, q: &Point3<f64>) -> (f64, Vector3<f64>) {
    match solid {
        Solid::Superellipsoid(s) => {
            let [a1, a2, a3] = s.scale();
            let (ring, d_ring) = pnorm2(q.x / a1, q.y / a2, 2.0 / s.eps2());
            let (g, dg) = pnorm2(ring, q.z / a3, 2.0 / s.eps1());
            (g, Vector3::new(dg.x * d_ring.x / a1, dg.x * d_ring.y / a2, dg.y / a3))
        }
        Solid::Deformed(d) => {
            // The superellipsoid's gauge at the undeformed point; ∇ through J⁻ᵀ.
            let u = d.undeform(q);
            let (g, grad) = solid_gauge(&Solid::Superellipsoid(*d.base()), &u);
            (g, d.carry_normal(&u, &grad) / d.jacobian(&u).determinant())
        }
        Solid::Supertoroid(t) => {
            let [a1, a2, a3] = t.scale();
            let (ring, d_ring) = pnorm2(q.x / a1, q.y / a2, 2.0 / t.eps2());
            let (g, dg) = pnorm2(ring - t.a4(), q.z / a3, 2.0 / t.eps1());
            (g, Vector3::new(dg.x * d_ring.x / a1, dg.x * d_ring.y / a2, dg.y / a3))
        }
        Solid::Supershape3d(s) => {
            // ρ = |(x, y)|/r1(θ) is the distance in the profile plane; r2 is a star gauge there.
            let (rho, d_rho) = star_gauge(|phi| polar(s.r1(), phi), q.x, q.y);
            let grad_rho = Vector3::new(d_rho.x, d_rho.y, 0.0);
            match s.kind() {
                Supershape3dKind::Spherical => {
                    let (g, dg) = star_gauge(|phi| polar(s.r2(), phi), rho, q.z);
                    (g, grad_rho * dg.x + Vector3::z() * dg.y)
                }
                Supershape3dKind::Toroidal { radius } => {
                    // Undo the twist: the profile point was turned by τθ about the tube centre.
                    let theta = q.y.atan2(q.x);
                    let tau = s.twist();
                    let (sn, cs) = (tau * theta).sin_cos();
                    let (u, w) = (rho - radius, q.z);
                    let (a, b) = (cs * u + sn * w, -sn * u + cs * w);
                    let (g, dg) = star_gauge(|phi| polar(s.r2(), phi), a, b);
                    let rr = q.x * q.x + q.y * q.y;
                    let grad_theta = if rr > 0.0 { Vector3::new(-q.y / rr, q.x / rr, 0.0) } else { Vector3::zeros() };
                    let grad_a = grad_rho * cs + Vector3::z() * sn + grad_theta * (tau * b);
                    let grad_b = -grad_rho * sn + Vector3::z() * cs - grad_theta * (tau * a);
                    (g, grad_a * dg.x + grad_b * dg.y)
                }
            }
        }
        Solid::Sweep(_) => unreachable!("refused by Primitive::solid"),
    }
}

/// (1 − G)/|∇G|, capped by `inner` (distance to the box faces) inside and, for gauges
/// homogeneous about the origin, by the radial distance |q|·(1 − 1/G) outside.
#[inline]
fn capped(g: f64, grad_norm: f64, inner: f64, radius: f64, star: bool) -> f64 {
    let taubin = if grad_norm > 0.0 && grad_norm.is_finite() { (1.0 - g) / grad_norm } else { inner.max(0.0) * (1.0 - g) };
    if g < 1.0 {
        taubin.min(inner.max(0.0))
    } else if star && g > 1.0 {
        taubin.max(-radius * (1.0 - 1.0 / g))
    } else {
        taubin
    }
}

fn nested_bound(eps1: f64, eps2: f64, scale: [f64; 3]) -> Option<f64> {
    let min = scale.iter().fold(f64::INFINITY, |m, &a| m.min(a));
    (eps1 <= 2.0 && eps2 <= 2.0).then(|| pnorm_gradient_bound(2.0 / eps1) * pnorm_gradient_bound(2.0 / eps2) / min)
}

/// Bound on the Euclidean norm of the gradient of the p-norm, p ≥ 1: the dual q-norm is ≤ 1,
/// and ‖v‖₂ ≤ 2^(1/2 − 1/q)·‖v‖_q when q > 2.
fn pnorm_gradient_bound(p: f64) -> f64 {
    if p >= 2.0 {
        1.0
    } else {
        2f64.powf(1.0 / p - 0.5)
    }
}

/// max |∇G| = max √(1/r² + r′²/r⁴) of a star gauge, sampled at 4096 angles with a 10 % margin;
/// `None` at a cusp (infinite slope).
fn star_lipschitz(polar: impl Fn(f64) -> (f64, f64)) -> Option<f64> {
    let n = 4096;
    let max = (0..n)
        .map(|i| polar(TAU * (i as f64 + 0.5) / n as f64))
        .map(|(r, dr)| (1.0 / (r * r) + dr * dr / r.powi(4)).sqrt())
        .fold(0.0, f64::max);
    (max.is_finite() && max > 0.0).then_some(1.1 * max)
}

impl Field for Primitive {
    fn value(&self, p: &Point3<f64>) -> f64 {
        self.local_value(&self.pose.inverse_transform_point(p))
    }

    fn bounds(&self) -> Aabb {
        Aabb::centered(self.half).transformed(&self.pose, &Vector3::repeat(1.0))
    }

    /// Uses the 1-Lipschitz lower bound (1 − G)/L where L is known, the box otherwise.
    fn classify(&self, center: &Point3<f64>, radius: f64, slack: f64) -> Region {
        let q = self.pose.inverse_transform_point(center);
        let nearest = Aabb::centered(self.half).distance(&q) - radius;
        // Wholly beyond the margin the value is −(distance to the box).
        if nearest > self.margin && nearest > slack {
            return Region::Outside;
        }
        if nearest > 0.0 && slack <= 0.0 {
            return Region::Outside;
        }
        // Part of the ball may be in the culled zone, where the value is only ≤ −margin.
        if slack > self.margin && nearest + 2.0 * radius > self.margin {
            return Region::Boundary;
        }
        match self.gauge_lipschitz {
            Some(lipschitz) => {
                let bound = self.local_lower_bound(&q, lipschitz);
                if bound - radius > slack {
                    Region::Inside
                } else if bound + radius < -slack {
                    Region::Outside
                } else {
                    Region::Boundary
                }
            }
            None => Region::Boundary,
        }
    }
}

/// Half-extents of a profile's box; the profile must be a closed star-shaped curve.
fn profile_half(profile: &Profile) -> Result<[f64; 2], Error> {
    match profile {
        Profile::Superellipse(e) => Ok([e.a(), e.b()]),
        Profile::Polar(f) => {
            if !f.is_single_turn() {
                let why = match f {
                    PolarCurve::Formula(_) => "a profile must close after one turn (a star-shaped superformula)",
                    PolarCurve::CPoints(_) => "a profile must be a closed C-point curve",
                };
                return Err(Error::invalid("profile", "more than one turn or open", why));
            }
            let (lo, hi) = f.extent();
            if !(lo > 0.0 && hi.is_finite()) {
                return Err(Error::invalid("profile", format!("radius in [{lo}, {hi}]"), "the radius must stay positive and finite"));
            }
            Ok([1.02 * hi, 1.02 * hi])
        }
    }
}

/// The gauge of a profile at (x, y) and its gradient.
fn profile_gauge(profile: &Profile, x: f64, y: f64) -> (f64, Vector2<f64>) {
    match profile {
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
        Profile::Polar(f) => star_gauge(|phi| polar(f, phi), x, y),
    }
}

fn polar(f: &PolarCurve, phi: f64) -> (f64, f64) {
    let s = f.polar(phi);
    (s.r, s.dr)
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
