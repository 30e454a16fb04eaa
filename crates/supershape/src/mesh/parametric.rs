//! Parametric meshing of each solid.
//!
//! Spherical and toroidal products P(u, v) = (U(u)·(c + V1(v)), V2(v)) are sampled once per
//! curve: the cross-section U and the profile V are each resampled by arc length with bounded
//! densification at corners ([`crate::curve::even_parameters`]) in a well-conditioned parameter
//! (the octant parametrisation of a superellipse, the polar angle of a superformula), so a
//! superellipsoid with ε = 0.01 gets flat faces and its rounded edges, not a cloud of vertices
//! at the corners. Each vertex then costs a few multiplications, and so does its normal:
//! with U's normal N_U scaled so that N_U·U = 1 and the profile normal m, the surface normal is
//! (m1·N_U, m2) (it is orthogonal to ∂P/∂u and ∂P/∂v).

use super::rings::{ring_mesh, ring_strides, round_resolution, RingLayout, Vertex};
use super::{MeshOptions, TriMesh};
use crate::curve::{even_parameters, Curve2, CurveSample, PolarCurve, Superellipse};
use crate::math::rational_approximation;
use crate::solid::{DeformedSuperellipsoid, Solid, Superellipsoid, Supershape3d, Supershape3dKind, Supertoroid, Sweep, SweepPath};
use crate::{Error, Pose};
use nalgebra::{Point2, Point3, Rotation2, Vector3};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

fn check_options(opts: &MeshOptions) -> Result<usize, Error> {
    if opts.resolution < 8 || opts.resolution > 65_536 {
        return Err(Error::Mesh(format!("resolution {} outside [8, 65536]", opts.resolution)));
    }
    Ok(round_resolution(opts.resolution))
}

fn polyline_length(points: impl Iterator<Item = Point2<f64>>, closed: bool) -> f64 {
    let pts: Vec<Point2<f64>> = points.collect();
    let open: f64 = pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    if closed {
        open + (pts[0] - pts[pts.len() - 1]).norm()
    } else {
        open
    }
}

fn curve_length(point: impl Fn(f64) -> Point2<f64>, t0: f64, t1: f64, closed: bool) -> f64 {
    let n = 4096;
    polyline_length((0..=n).map(|i| point(t0 + (t1 - t0) * i as f64 / n as f64)), closed)
}

/// A sampled spherical/toroidal product, before posing.
struct Product {
    /// Cross-section samples (a closed ring).
    cross: Vec<CurveSample>,
    /// Profile samples, one per ring.
    profile: Vec<CurveSample>,
    /// Poles (profile samples at the ends) for the spherical topology.
    poles: Option<[CurveSample; 2]>,
    /// c in U·(c + V1): 0 for spherical products, the ring radius for toroidal ones.
    offset: f64,
    /// Use the analytic normals.
    analytic_normals: bool,
}

impl Product {
    fn position(&self, u: &CurveSample, q: Point2<f64>) -> Point3<f64> {
        let ring = self.offset + q.x;
        Point3::new(u.point.x * ring, u.point.y * ring, q.y)
    }

    fn normal(&self, u: &CurveSample, m: &nalgebra::Vector2<f64>) -> Option<Vector3<f64>> {
        self.analytic_normals.then(|| Vector3::new(m.x * u.normal.x, m.x * u.normal.y, m.y))
    }

    fn mesh(&self, pose: &Pose, rotate_cross: impl Fn(usize) -> Option<Rotation2<f64>>) -> TriMesh {
        let n = self.cross.len();
        let cross_length = polyline_length(self.cross.iter().map(|s| s.point), true);
        let spacing = cross_length * self.profile.iter().map(|q| self.offset + q.point.x).fold(0.0, f64::max) / n as f64;
        let strides = match self.poles {
            Some(_) => {
                let circumferences: Vec<f64> = self.profile.iter().map(|q| (self.offset + q.point.x) * cross_length).collect();
                ring_strides(n, &circumferences, spacing)
            }
            None => vec![1; self.profile.len()],
        };
        let layout = RingLayout { n_master: n, strides, periodic_shift: self.poles.is_none().then_some(0) };
        let pole = |q: &CurveSample| Vertex {
            position: Point3::new(0.0, 0.0, q.point.y),
            normal: self.analytic_normals.then(|| Vector3::new(0.0, 0.0, q.normal.y)),
        };
        let mut mesh = ring_mesh(&layout, self.poles.as_ref().map(|[s, t]| [pole(s), pole(t)]), |j, i| {
            let q = &self.profile[j];
            let u = &self.cross[i];
            match rotate_cross(j) {
                None => Vertex { position: self.position(u, q.point), normal: self.normal(u, &q.normal) },
                Some(rot) => {
                    let turned = CurveSample { point: rot * u.point, normal: rot * u.normal };
                    Vertex { position: self.position(&turned, q.point), normal: None }
                }
            }
        });
        mesh.transform(pose);
        mesh
    }
}

/// Profile ring count keeping quads near-square — segments along the profile ≈ its length over
/// the cross-section spacing — but at least `min`, so a spiky cross-section (whose long
/// perimeter would otherwise leave the profile with a handful of rings) still gets a profile
/// resolved to the same order.
fn profile_segments(n: usize, cross_length: f64, profile_length: f64, min: usize) -> usize {
    ((n as f64 * profile_length / cross_length).round() as usize).max(min)
}

impl Superellipsoid {
    /// A closed, oriented, manifold triangle mesh with analytic per-vertex normals, world frame
    /// (face normals for ε > 2, whose surface has cusps on the axes).
    ///
    /// `opts.resolution` segments around the equator (rounded, see [`MeshOptions`]); about as
    /// many rings from pole to pole as keep quads square, thinned near the poles.
    pub fn mesh(&self, opts: &MeshOptions) -> Result<TriMesh, Error> {
        let n = check_options(opts)?;
        let [a1, a2, a3] = self.scale();
        let cross_curve = Superellipse::new(a1, a2, 2.0 / self.eps2())?;
        let cross: Vec<CurveSample> = cross_curve.even_parameters(n).into_iter().map(|s| cross_curve.sample(s)).collect();
        // Place rings on the profile as it appears in 3D (radial semi-axis ≈ mean of a1, a2);
        // the sample itself comes from the unit-radial profile at the same parameter.
        let placement = Superellipse::new(0.5 * (a1 + a2), a3, 2.0 / self.eps1())?;
        let unit = Superellipse::new(1.0, a3, 2.0 / self.eps1())?;
        let cross_length = curve_length(|s| cross_curve.point_at(s), 0.0, 8.0, true);
        let profile_length = curve_length(|s| placement.point_at(s), -2.0, 2.0, false);
        let segments = profile_segments(n, cross_length, profile_length, n / 4);
        let params = even_parameters(|s| placement.point_at(s), -2.0, 2.0, segments + 1, false);
        let product = Product {
            cross,
            profile: params[1..segments].iter().map(|&s| unit.sample(s)).collect(),
            poles: Some([unit.sample(-2.0), unit.sample(2.0)]),
            offset: 0.0,
            analytic_normals: self.eps1() <= 2.0 && self.eps2() <= 2.0,
        };
        Ok(product.mesh(self.pose(), |_| None))
    }
}

impl DeformedSuperellipsoid {
    /// The superellipsoid's mesh ([`Superellipsoid::mesh`]) carried through the deformation:
    /// positions by B∘T, normals by cof(J) ∝ J⁻ᵀ (the map is smooth and one-to-one, so the mesh stays
    /// closed, manifold and outward).
    pub fn mesh(&self, opts: &MeshOptions) -> Result<TriMesh, Error> {
        let mut mesh = self.base().with_pose(Pose::identity())?.mesh(opts)?;
        for (p, n) in mesh.positions.iter_mut().zip(&mut mesh.normals) {
            if let Some(deformed) = self.carry_normal(p, n).try_normalize(0.0) {
                *n = deformed;
            }
            *p = self.deform(p);
        }
        mesh.transform(self.pose());
        Ok(mesh)
    }
}

impl Supertoroid {
    /// A closed, oriented, manifold (genus-1) triangle mesh with analytic normals (face normals
    /// for ε > 2).
    pub fn mesh(&self, opts: &MeshOptions) -> Result<TriMesh, Error> {
        let n = check_options(opts)?;
        let [a1, a2, a3] = self.scale();
        let cross_curve = Superellipse::new(a1, a2, 2.0 / self.eps2())?;
        let cross: Vec<CurveSample> = cross_curve.even_parameters(n).into_iter().map(|s| cross_curve.sample(s)).collect();
        let placement = Superellipse::new(0.5 * (a1 + a2), a3, 2.0 / self.eps1())?;
        let unit = Superellipse::new(1.0, a3, 2.0 / self.eps1())?;
        let cross_length = curve_length(|s| cross_curve.point_at(s), 0.0, 8.0, true) * self.a4();
        let profile_length = curve_length(|s| placement.point_at(s), 0.0, 8.0, true);
        let segments = profile_segments(n, cross_length, profile_length, 8);
        let product = Product {
            cross,
            profile: placement.even_parameters(segments).into_iter().map(|s| unit.sample(s)).collect(),
            poles: None,
            offset: self.a4(),
            analytic_normals: self.eps1() <= 2.0 && self.eps2() <= 2.0,
        };
        Ok(product.mesh(self.pose(), |_| None))
    }
}

impl Supershape3d {
    /// A closed, oriented, manifold triangle mesh. Normals are analytic where the
    /// superformulas are differentiable; at cusps, poles and for twisted shapes they are the
    /// area-weighted face normals.
    pub fn mesh(&self, opts: &MeshOptions) -> Result<TriMesh, Error> {
        let n = check_options(opts)?;
        let (r1, r2) = (self.r1(), self.r2());
        let cross_params = polar_parameters(r1, -PI, PI, n, true);
        let cross: Vec<CurveSample> = cross_params.iter().map(|&t| r1.sample(t)).collect();
        let cross_length = curve_length(|t| r1.point_at_angle(t), -PI, PI, true);
        let twist = self.twist();
        match self.kind() {
            Supershape3dKind::Spherical => {
                let profile_length = curve_length(|t| r2.point_at_angle(t), -FRAC_PI_2, FRAC_PI_2, false);
                let segments = profile_segments(n, cross_length, profile_length, n / 4);
                let phis = polar_parameters(r2, -FRAC_PI_2, FRAC_PI_2, segments + 1, false);
                let product = Product {
                    cross,
                    profile: phis[1..phis.len() - 1].iter().map(|&t| r2.sample(t)).collect(),
                    poles: Some([r2.sample(-FRAC_PI_2), r2.sample(FRAC_PI_2)]),
                    offset: 0.0,
                    analytic_normals: twist == 0.0 && r1.is_continuous() && r2.is_continuous(),
                };
                let mut mesh = product.mesh(self.pose(), |j| (twist != 0.0).then(|| Rotation2::new(twist * phis[j + 1])));
                // Pole normals from the faces: the pole may be a cone point.
                let poles = mesh.positions.len() - 2;
                recompute_pole_normals(&mut mesh, [poles, poles + 1]);
                Ok(mesh)
            }
            Supershape3dKind::Toroidal { radius } => {
                let profile_length = curve_length(|t| r2.point_at_angle(t), -PI, PI, true);
                let segments = profile_segments(n, cross_length * radius, profile_length, 8);
                if twist == 0.0 {
                    let product = Product {
                        cross,
                        profile: polar_parameters(r2, -PI, PI, segments, true).into_iter().map(|t| r2.sample(t)).collect(),
                        poles: None,
                        offset: radius,
                        analytic_normals: r1.is_continuous() && r2.is_continuous(),
                    };
                    return Ok(product.mesh(self.pose(), |_| None));
                }
                self.twisted_torus_mesh(n, segments, radius)
            }
        }
    }

    /// Twisted ring: rings are the tube's cross-sections (one per longitude), each rotated by
    /// τθ; the profile is sampled uniformly in φ with a count that makes the rotation 2πτ a whole
    /// number of steps, so the last cross-section joins the first with an index shift.
    fn twisted_torus_mesh(&self, n: usize, segments: usize, radius: f64) -> Result<TriMesh, Error> {
        let (r1, r2) = (self.r1(), self.r2());
        let twist = self.twist();
        let (p, q) = rational_approximation(twist, 1000, 1e-12)
            .ok_or_else(|| Error::Mesh(format!("twist {twist} is not a rational p/q with q ≤ 1000")))?;
        let q = q as usize;
        let count = segments.div_ceil(4 * q) * 4 * q; // a multiple of 4q
        let shift = (p.rem_euclid(q as i64) as usize) * count / q;
        let profile: Vec<Point2<f64>> = (0..count).map(|i| r2.point_at_angle(-PI + TAU * i as f64 / count as f64)).collect();
        let thetas = polar_parameters(r1, -PI, PI, n, true);
        let cross: Vec<Point2<f64>> = thetas.iter().map(|&t| r1.point_at_angle(t)).collect();
        let layout = RingLayout { n_master: count, strides: vec![1; n], periodic_shift: Some(shift) };
        let mut mesh = ring_mesh(&layout, None, |j, i| {
            let qp = Rotation2::new(twist * thetas[j]) * profile[i];
            let u = cross[j];
            let ring = radius + qp.x;
            Vertex { position: Point3::new(u.x * ring, u.y * ring, qp.y), normal: None }
        });
        mesh.transform(self.pose());
        Ok(mesh)
    }
}

/// `count` angles of [lo, hi] spread by arc length ([`even_parameters`]) and, where a C-point
/// curve jumps (a step transition), both sides of each jump, so the mesh has the radial wall
/// the curve has instead of a slanted face.
fn polar_parameters(curve: &PolarCurve, lo: f64, hi: f64, count: usize, closed: bool) -> Vec<f64> {
    let mut ts = even_parameters(|t| curve.point_at_angle(t), lo, hi, count, closed);
    if let (PolarCurve::CPoints(c), false) = (curve, curve.is_continuous()) {
        const SIDE: f64 = 1e-9;
        let scale = c.cpoints().iter().map(|p| c.polar(p.angle_deg.to_radians()).v).fold(0.0, f64::max);
        for (p, jump) in c.cpoints().iter().zip(c.jumps()) {
            if jump <= 1e-9 * scale {
                continue;
            }
            for phi in [p.angle_deg.to_radians() - SIDE, p.angle_deg.to_radians()] {
                let phi = if closed { lo + (phi - lo).rem_euclid(TAU) } else { phi };
                if phi > lo && phi < hi {
                    ts.push(phi);
                }
            }
        }
        ts.sort_by(f64::total_cmp);
        ts.dedup_by(|a, b| (*a - *b).abs() < 0.1 * SIDE);
    }
    ts
}

fn recompute_pole_normals(mesh: &mut TriMesh, poles: [usize; 2]) {
    let mut acc = [Vector3::zeros(); 2];
    for t in &mesh.triangles {
        for (k, &p) in poles.iter().enumerate() {
            if t.contains(&(p as u32)) {
                let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
                acc[k] += (b - a).cross(&(c - a));
            }
        }
    }
    for (k, &p) in poles.iter().enumerate() {
        if let Some(n) = acc[k].try_normalize(0.0) {
            mesh.normals[p] = n;
        }
    }
}

impl Sweep {
    /// A closed, oriented, manifold mesh of the swept solid with flat end caps; normals from
    /// the faces. `opts.resolution` segments around the cross-section; along the path, as many
    /// as keep quads near-square.
    pub fn mesh(&self, opts: &MeshOptions) -> Result<TriMesh, Error> {
        let n = check_options(opts)?;
        let (mid, mid_scale) = self.cross_section(0.5)?;
        let thetas = polar_parameters(&mid, -PI, PI, n, true);
        let circumference = curve_length(|t| mid.point_at_angle(t), -PI, PI, true) * mid_scale;
        let path_length = match self.path() {
            SweepPath::Line { length } => length,
            SweepPath::Helix { radius, pitch, turns, growth } => turns * (TAU * (radius + 0.5 * growth * turns)).hypot(pitch),
        };
        let rings = ((n as f64 * path_length / circumference).round() as usize).max(2) + 1;
        let sections: Vec<(PolarCurve, f64, f64)> = (0..rings)
            .map(|j| {
                let t = j as f64 / (rings - 1) as f64;
                self.cross_section(t).map(|(s, k)| (s, k, t))
            })
            .collect::<Result<_, _>>()?;
        let layout = RingLayout { n_master: thetas.len(), strides: vec![1; rings], periodic_shift: None };
        let cap = |t: f64| Vertex { position: self.centre(t), normal: None };
        let mut mesh = ring_mesh(&layout, Some([cap(0.0), cap(1.0)]), |j, i| {
            let (section, scale, t) = &sections[j];
            Vertex { position: self.place(*t, section.point_at_angle(thetas[i]) * *scale), normal: None }
        });
        mesh.transform(self.pose());
        Ok(mesh)
    }
}

impl Solid {
    /// Meshes whichever solid this is.
    pub fn mesh(&self, opts: &MeshOptions) -> Result<TriMesh, Error> {
        match self {
            Solid::Superellipsoid(s) => s.mesh(opts),
            Solid::Deformed(s) => s.mesh(opts),
            Solid::Supertoroid(s) => s.mesh(opts),
            Solid::Supershape3d(s) => s.mesh(opts),
            Solid::Sweep(s) => s.mesh(opts),
        }
    }
}
