//! Points on surfaces: equal-distance sampling of superellipsoids, area-uniform random sampling
//! of superellipsoids and triangle meshes, and uniformly random rotations.

pub mod outline;
pub mod synth;

use crate::curve::{ArcLengthTable, Superellipse};
use crate::mesh::{MeshOptions, TriMesh};
use crate::solid::{DeformedSuperellipsoid, Superellipsoid};
use crate::Error;
use nalgebra::{Point3, Rotation3, UnitQuaternion};
use rand::{Rng, RngExt};

/// Points on a superellipsoid about `spacing` apart (world frame), every one with F = 1 to
/// rounding.
///
/// The spirit of Pilu & Fisher (1995), "Equal-distance sampling of superellipse models": the
/// surface is a spherical product, so latitudes are placed at equal arc length `spacing` along
/// the profile (the ε1 superellipse, radial semi-axis the mean of a1, a2), and on each latitude
/// ring — the ε2 superellipse scaled by the ring's radius factor — points are placed at equal arc
/// length. Instead of Pilu & Fisher's first-order step Δθ = D/|dP/dθ| with its series start
/// near θ = 0, the arc length is tabulated once in the well-conditioned octant parameter and
/// inverted, which keeps the spacing exact to the table's resolution for every ε.
pub fn equal_distance_samples(s: &Superellipsoid, spacing: f64) -> Result<Vec<Point3<f64>>, Error> {
    let [a1, a2, a3] = s.scale();
    let size = a1.max(a2).max(a3);
    if !(spacing.is_finite() && spacing > 0.0 && spacing >= size * 1e-4) {
        return Err(Error::invalid("spacing", spacing, format!("must be positive and at least 1e-4 of the largest semi-axis ({size})")));
    }
    let ring = Superellipse::new(a1, a2, 2.0 / s.eps2())?;
    let placement = Superellipse::new(0.5 * (a1 + a2), a3, 2.0 / s.eps1())?;
    let unit = Superellipse::new(1.0, a3, 2.0 / s.eps1())?;
    let ring_table = ArcLengthTable::new(|t| ring.point_at(t), 0.0, 8.0, 1 << 15, true, 0.0);
    let profile_table = ArcLengthTable::new(|t| placement.point_at(t), -2.0, 2.0, 1 << 15, false, 0.0);
    let latitudes = ((profile_table.length() / spacing).round() as usize).max(2) + 1;
    let mut points = Vec::new();
    for (j, &t) in profile_table.parameters(latitudes).iter().enumerate() {
        let q = unit.point_at(t);
        if j == 0 || j == latitudes - 1 {
            points.push(Point3::new(0.0, 0.0, q.y));
            continue;
        }
        let count = ((q.x * ring_table.length() / spacing).round() as usize).max(3);
        for u in ring_table.parameters(count) {
            let p = ring.sample(u).point;
            points.push(Point3::new(p.x * q.x, p.y * q.x, q.y));
        }
    }
    Ok(points.into_iter().map(|p| s.pose() * p).collect())
}

/// `count` points area-uniform on a triangle mesh, stratified: the k-th falls at a uniform
/// place in the k-th of `count` equal shares of the area (jittered sampling: denser than
/// i.i.d. nowhere, each triangle gets its area's share of points to within one), returned in
/// random order. One pass over the triangles and one over the points, where i.i.d. draws
/// search the triangles for each point: a 10⁶-triangle mesh in milliseconds.
pub fn mesh_surface_samples_stratified(mesh: &TriMesh, count: usize, rng: &mut impl Rng) -> Result<Vec<Point3<f64>>, Error> {
    Ok(mesh_surface_samples_on_faces(mesh, count, rng)?.into_iter().map(|(p, _)| p).collect())
}

/// [`mesh_surface_samples_stratified`] with the index of each point's triangle (for its normal).
pub fn mesh_surface_samples_on_faces(mesh: &TriMesh, count: usize, rng: &mut impl Rng) -> Result<Vec<(Point3<f64>, usize)>, Error> {
    use rayon::prelude::*;
    let corners = |t: &[u32; 3]| t.map(|i| mesh.positions[i as usize]);
    let areas: Vec<f64> = mesh.triangles.par_iter().map(|t| triangle_area(corners(t))).collect();
    let total: f64 = areas.iter().sum();
    if !(total.is_finite() && total > 0.0) {
        return Err(Error::Mesh("the mesh has no area to sample".into()));
    }
    let mut points = Vec::with_capacity(count);
    let (mut k, mut below) = (0usize, 0.0);
    for i in 0..count {
        let target = (i as f64 + rng.random::<f64>()) / count as f64 * total;
        // Forward to the triangle holding the target (rounding may leave the last short).
        while below + areas[k] < target && k + 1 < areas.len() {
            below += areas[k];
            k += 1;
        }
        let [a, b, c] = corners(&mesh.triangles[k]);
        let (mut u, mut v) = (rng.random::<f64>(), rng.random::<f64>());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        points.push((a + (b - a) * u + (c - a) * v, k));
    }
    // Fisher–Yates: callers take every k-th point or a prefix as a subsample.
    for i in (1..points.len()).rev() {
        points.swap(i, rng.random_range(0..=i));
    }
    Ok(points)
}

fn triangle_area([a, b, c]: [Point3<f64>; 3]) -> f64 {
    0.5 * (b - a).cross(&(c - a)).norm()
}

/// `count` points i.i.d. with density proportional to surface area on a triangle mesh.
pub fn mesh_surface_samples(mesh: &TriMesh, count: usize, rng: &mut impl Rng) -> Result<Vec<Point3<f64>>, Error> {
    let mut cumulative = Vec::with_capacity(mesh.triangles.len());
    let mut total = 0.0;
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        total += 0.5 * (b - a).cross(&(c - a)).norm();
        cumulative.push(total);
    }
    if !(total.is_finite() && total > 0.0) {
        return Err(Error::Mesh("the mesh has no area to sample".into()));
    }
    Ok((0..count)
        .map(|_| {
            let target = rng.random::<f64>() * total;
            let k = cumulative.partition_point(|&c| c < target).min(mesh.triangles.len() - 1);
            let [a, b, c] = mesh.triangles[k].map(|i| mesh.positions[i as usize]);
            let (mut u, mut v) = (rng.random::<f64>(), rng.random::<f64>());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            a + (b - a) * u + (c - a) * v
        })
        .collect())
}

/// `count` points i.i.d. area-uniform on a superellipsoid: area-uniform on a fine mesh, then
/// each moved along its ray from the centre onto F = 1 (p·F^(−ε1/2)), so every point lies on the
/// surface to rounding and the density differs from area-uniform only by the mesh's chordal
/// error (~1e-4 at the 256-segment mesh used).
pub fn random_surface_samples(s: &Superellipsoid, count: usize, rng: &mut impl Rng) -> Result<Vec<Point3<f64>>, Error> {
    random_surface_samples_at(s, count, 256, rng)
}

/// [`random_surface_samples`] drawn from a mesh of `resolution` segments: 64 is ~16× faster
/// than the default 256, with a density off area-uniform by ~2e-3 (every point still on F = 1).
pub fn random_surface_samples_at(
    s: &Superellipsoid,
    count: usize,
    resolution: usize,
    rng: &mut impl Rng,
) -> Result<Vec<Point3<f64>>, Error> {
    random_deformed_surface_samples_at(&DeformedSuperellipsoid::from(*s), count, resolution, rng)
}

/// `count` points i.i.d. area-uniform on a tapered and bent superellipsoid, as
/// [`random_surface_samples_at`]: area-uniform on the deformed shape's mesh of `resolution`
/// segments, each point then taken back through the inverse deformation, moved along its ray onto
/// the superellipsoid's F = 1 and deformed again (the deformed surface is area-weighted by the
/// mesh, not by the undeformed parameters, whose density the deformation would stretch).
pub fn random_deformed_surface_samples_at(
    s: &DeformedSuperellipsoid,
    count: usize,
    resolution: usize,
    rng: &mut impl Rng,
) -> Result<Vec<Point3<f64>>, Error> {
    let base = Superellipsoid::new(s.base().eps1(), s.base().eps2(), s.base().scale())?;
    let local = DeformedSuperellipsoid::new(base, *s.deformation())?;
    let mesh = local.mesh(&MeshOptions::with_resolution(resolution))?;
    let points = mesh_surface_samples(&mesh, count, rng)?;
    Ok(points
        .into_iter()
        .map(|p| {
            let q = local.undeform(&p);
            let f = base.inside_outside_local(&q);
            let p = if f > 0.0 && f.is_finite() { local.deform(&Point3::from(q.coords * f.powf(-base.eps1() / 2.0))) } else { p };
            s.pose() * p
        })
        .collect())
}

/// A rotation drawn uniformly from SO(3) (Shoemake 1992, uniform random quaternion).
pub fn random_rotation(rng: &mut impl Rng) -> Rotation3<f64> {
    let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = nalgebra::Quaternion::new(b * (tau * u3).cos(), a * (tau * u2).sin(), a * (tau * u2).cos(), b * (tau * u3).sin());
    UnitQuaternion::from_quaternion(q).to_rotation_matrix()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn stratified_mesh_samples_give_each_triangle_its_share_to_within_one() {
        // Four triangles in the plane z = 0 of areas 1, 3, 0 (degenerate) and 6, in separate
        // places so each point tells its triangle.
        let positions = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(2.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(10.0, 0.0, 0.0),
            Point3::new(16.0, 0.0, 0.0),
            Point3::new(10.0, 1.0, 0.0),
            Point3::new(20.0, 0.0, 0.0),
            Point3::new(21.0, 0.0, 0.0),
            Point3::new(22.0, 0.0, 0.0),
            Point3::new(30.0, 0.0, 0.0),
            Point3::new(33.0, 0.0, 0.0),
            Point3::new(30.0, 4.0, 0.0),
        ];
        let mesh = TriMesh::from_faces(positions, vec![[0, 1, 2], [3, 4, 5], [6, 7, 8], [9, 10, 11]]);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let points = mesh_surface_samples_stratified(&mesh, 1000, &mut rng).unwrap();
        assert_eq!(points.len(), 1000);
        let count = |lo: f64, hi: f64| points.iter().filter(|p| p.x >= lo && p.x <= hi).count() as i64;
        for (lo, hi, want) in [(0.0, 2.0, 100), (10.0, 16.0, 300), (20.0, 22.0, 0), (30.0, 33.0, 600)] {
            assert!((count(lo, hi) - want).abs() <= 1, "[{lo}, {hi}]: {} against {want}", count(lo, hi));
        }
        // Every point on its triangle: x/a + y/b ≤ 1 in its corner's frame.
        assert!(points.iter().all(|p| p.z == 0.0 && p.y >= 0.0));
        assert!(points.iter().filter(|p| p.x >= 30.0).all(|p| (p.x - 30.0) / 3.0 + p.y / 4.0 <= 1.0 + 1e-12));
        // In random order: the first tenth is spread like the whole.
        let first: Vec<Point3<f64>> = points[..100].to_vec();
        assert!(first.iter().filter(|p| p.x >= 30.0).count() > 40);
        let flat = TriMesh::from_faces(vec![Point3::origin(); 3], vec![[0, 1, 2]]);
        assert!(mesh_surface_samples_stratified(&flat, 10, &mut rng).is_err());
    }

    #[test]
    fn equal_distance_points_are_on_the_surface_and_evenly_spaced() {
        for &(e1, e2, scale) in &[(1.0, 1.0, [1.0, 1.0, 1.0]), (0.1, 0.1, [1.0, 2.0, 0.5]), (1.5, 0.5, [2.0, 1.0, 1.0])] {
            let s = Superellipsoid::new(e1, e2, scale).unwrap();
            let d = 0.05;
            let pts = equal_distance_samples(&s, d).unwrap();
            for p in &pts {
                assert!((s.inside_outside(p) - 1.0).abs() < 1e-12, "{e1} {e2}: F = {}", s.inside_outside(p));
            }
            // median nearest-neighbour distance near d
            let mut nn: Vec<f64> = pts
                .iter()
                .enumerate()
                .map(|(i, p)| pts.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, q)| (p - q).norm()).fold(f64::INFINITY, f64::min))
                .collect();
            nn.sort_by(f64::total_cmp);
            let median = nn[nn.len() / 2];
            assert!((median / d - 1.0).abs() < 0.15, "{e1} {e2}: median spacing {median}");
        }
    }

    #[test]
    fn random_samples_are_on_the_surface() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let s = Superellipsoid::new(0.3, 1.2, [1.0, 2.0, 3.0]).unwrap();
        let pts = random_surface_samples(&s, 2000, &mut rng).unwrap();
        assert!(pts.iter().all(|p| (s.inside_outside(p) - 1.0).abs() < 1e-12));
        // area-uniform: the share of points with z > 0 is 1/2 ± 4σ
        let up = pts.iter().filter(|p| p.z > 0.0).count() as f64 / 2000.0;
        assert!((up - 0.5).abs() < 4.0 * (0.25f64 / 2000.0).sqrt());
        let r = random_rotation(&mut rng);
        assert!((r.matrix().determinant() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn deformed_samples_are_on_the_surface_and_area_uniform() {
        use crate::solid::{Bend, Deformation};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        let pose = crate::Pose::from_parts(nalgebra::Translation3::new(1.0, -2.0, 0.5), UnitQuaternion::from_euler_angles(0.4, 1.0, -0.3));
        let base = Superellipsoid::new(0.6, 1.1, [0.5, 0.3, 1.5]).unwrap().with_pose(pose).unwrap();
        // Strongly tapered: the half above z = 0 holds far less area than the half below.
        let shape =
            DeformedSuperellipsoid::new(base, Deformation { taper: [-0.8, -0.6], bend: Bend { curvature: 0.5, angle_deg: 30.0 } }).unwrap();
        let count = 20_000;
        let pts = random_deformed_surface_samples_at(&shape, count, 64, &mut rng).unwrap();
        assert!(pts.iter().all(|p| (shape.inside_outside(p) - 1.0).abs() < 1e-9));
        let local_height = |p: &Point3<f64>| shape.undeform(&pose.inverse_transform_point(p)).z;
        let up = pts.iter().filter(|p| local_height(p) > 0.0).count() as f64 / count as f64;
        // The same share of the area from a fine mesh, independently of the sampler.
        let mesh = shape.mesh(&MeshOptions::with_resolution(256)).unwrap();
        let (mut above, mut total) = (0.0, 0.0);
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            let area = 0.5 * (b - a).cross(&(c - a)).norm();
            total += area;
            if local_height(&Point3::from((a.coords + b.coords + c.coords) / 3.0)) > 0.0 {
                above += area;
            }
        }
        let expected = above / total;
        assert!(expected < 0.4, "the test shape must be lopsided: {expected}");
        assert!(
            (up - expected).abs() < 4.0 * (expected * (1.0 - expected) / count as f64).sqrt(),
            "share above {up}, area share {expected}"
        );
    }
}
