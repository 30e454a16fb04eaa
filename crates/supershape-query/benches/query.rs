//! Queries between posed convex superellipsoids, side by side with parry's GJK on convex
//! polyhedra of the same shapes (about 1 000 hull vertices each).
//!
//! Run: `cargo bench -p supershape-query --bench query`.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Translation3;
use parry3d_f64::math::Vector;
use parry3d_f64::shape::ConvexPolyhedron;
use std::hint::black_box;
use supershape::mesh::MeshOptions;
use supershape::spec::rotation_from_euler_zyx_deg;
use supershape::{Pose, Superellipsoid};
use supershape_query::{intersects, parry_pose, proximity, ConvexSuperellipsoid};

fn pair(gap: f64) -> (Superellipsoid, Superellipsoid) {
    let a = Superellipsoid::new(0.4, 0.8, [1.0, 0.6, 0.9])
        .unwrap()
        .with_pose(Pose::from_parts(Translation3::new(0.0, 0.0, 0.0), rotation_from_euler_zyx_deg([20.0, 10.0, -5.0])))
        .unwrap();
    let b = Superellipsoid::new(1.2, 0.5, [0.7, 0.5, 1.1])
        .unwrap()
        .with_pose(Pose::from_parts(Translation3::new(2.0 + gap, 0.3, -0.2), rotation_from_euler_zyx_deg([-35.0, 25.0, 60.0])))
        .unwrap();
    (a, b)
}

/// The convex hull of a mesh of `s` (its own frame) with about `vertices` vertices.
fn polyhedron(s: &Superellipsoid, vertices: usize) -> ConvexPolyhedron {
    let unposed = s.with_pose(Pose::identity()).unwrap();
    let resolution = ((2.0 * vertices as f64).sqrt()).round() as usize;
    let mesh = unposed.mesh(&MeshOptions::with_resolution(resolution)).unwrap();
    let points: Vec<Vector> = mesh.positions.iter().map(|p| Vector::new(p.x, p.y, p.z)).collect();
    ConvexPolyhedron::from_convex_hull(&points).unwrap()
}

fn queries(c: &mut Criterion) {
    let mut group = c.benchmark_group("query");
    let (a, b) = pair(0.5);
    let (ga, gb) = (ConvexSuperellipsoid::new(&a).unwrap(), ConvexSuperellipsoid::new(&b).unwrap());
    let (pa, pb) = (parry_pose(a.pose()), parry_pose(b.pose()));
    let (ha, hb) = (polyhedron(&a, 1000), polyhedron(&b, 1000));
    group.bench_function("distance_separated_exact", |bench| bench.iter(|| proximity(black_box(&a), black_box(&b)).unwrap().distance));
    group.bench_function("distance_separated_parry_gjk_on_support_maps", |bench| {
        bench.iter(|| parry3d_f64::query::distance(&pa, black_box(&ga), &pb, black_box(&gb)).unwrap().distance)
    });
    group.bench_function("distance_separated_parry_gjk_on_1000_vertex_polyhedra", |bench| {
        bench.iter(|| parry3d_f64::query::distance(&pa, black_box(&ha), &pb, black_box(&hb)).unwrap().distance)
    });
    group.bench_function("intersection_test", |bench| bench.iter(|| intersects(black_box(&a), black_box(&b)).unwrap()));
    group.bench_function("intersection_test_parry_on_1000_vertex_polyhedra", |bench| {
        bench.iter(|| parry3d_f64::query::intersection_test(&pa, black_box(&ha), &pb, black_box(&hb)).unwrap().intersecting)
    });
    let (a, b) = pair(-0.3);
    let (pa, pb) = (parry_pose(a.pose()), parry_pose(b.pose()));
    group.bench_function("penetration_depth_exact", |bench| bench.iter(|| proximity(black_box(&a), black_box(&b)).unwrap().distance));
    group.bench_function("penetration_depth_parry_epa_on_1000_vertex_polyhedra", |bench| {
        bench.iter(|| parry3d_f64::query::contact(&pa, black_box(&ha), &pb, black_box(&hb), 0.0).unwrap().map(|c| c.dist))
    });
    let (a, b) = pair(1.5);
    group.bench_function("time_of_impact", |bench| {
        bench.iter(|| {
            supershape_query::time_of_impact(
                black_box(&a),
                nalgebra::Vector3::zeros(),
                black_box(&b),
                nalgebra::Vector3::new(-1.0, 0.0, 0.0),
                10.0,
            )
            .unwrap()
        })
    });
    // A scan abstracted into 20 parts against a two-finger gripper just above it.
    let scan = supershape_query::Body::new(
        (0..20)
            .map(|k| {
                let (x, y) = ((k % 5) as f64 * 1.2 - 2.4, (k / 5) as f64 * 1.2 - 1.8);
                Superellipsoid::new(0.3 + 0.05 * (k % 7) as f64, 0.8, [0.5, 0.4, 0.3 + 0.02 * k as f64])
                    .unwrap()
                    .with_pose(Pose::from_parts(Translation3::new(x, y, 0.0), rotation_from_euler_zyx_deg([7.0 * k as f64, 0.0, 0.0])))
                    .unwrap()
            })
            .collect(),
    )
    .unwrap();
    let finger = |x: f64| Superellipsoid::new(0.1, 0.1, [0.1, 0.3, 0.8]).unwrap().with_pose(Pose::translation(x, 0.1, 1.6)).unwrap();
    let gripper = supershape_query::Body::new(vec![finger(-0.4), finger(0.4)]).unwrap();
    group.bench_function("union_of_20_parts_vs_gripper", |bench| {
        bench.iter(|| supershape_query::body_proximity(black_box(&scan), black_box(&gripper)).unwrap().pair.distance)
    });
    group.finish();
}

criterion_group!(benches, queries);
criterion_main!(benches);
