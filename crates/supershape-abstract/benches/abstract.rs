//! Abstraction hot paths: hierarchical EMS on a 10k-point multi-part cloud and on the table; a
//! plate with three bores (subtracted parts); Marching-Primitives on the table's closed mesh at
//! a 100-cell grid; the mesh SDF grid alone.
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Translation3, UnitQuaternion};
use rand::SeedableRng;
use std::hint::black_box;
use supershape::implicit::{Blend, Csg, Primitive};
use supershape::mesh::isosurface::{mesh_field, IsosurfaceOptions};
use supershape::sample::synth::{carved_surface_samples, synthesize_multi, table_parts, union_surface_samples};
use supershape::solid::{DeformedSuperellipsoid, Solid};
use supershape::{Pose, Superellipsoid};
use supershape_abstract::{abstract_mesh, abstract_points, AbstractOptions, Method, SdfGrid};

fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("abstract");
    group.sample_size(10);
    let object = synthesize_multi(1, 4, 10_000, 0.002).expect("synthetic object");
    group.bench_function("hierarchical_10k_points_6_parts", |b| {
        b.iter(|| abstract_points(black_box(&object.points), &AbstractOptions::default(), &|_| {}).expect("abstraction"))
    });
    let table = union_surface_samples(&table_parts(), 10_000, 0.002, &mut rand_chacha::ChaCha8Rng::seed_from_u64(1)).expect("samples").0;
    group.bench_function("hierarchical_10k_points_table", |b| {
        b.iter(|| abstract_points(black_box(&table), &AbstractOptions::default(), &|_| {}).expect("abstraction"))
    });
    // A plate less three bores: the carving stage at work.
    let part = |scale: [f64; 3], x: f64, y: f64| -> DeformedSuperellipsoid {
        let pose = Pose::from_parts(Translation3::new(x, y, 0.0), UnitQuaternion::identity());
        Superellipsoid::new(0.1, 1.0, scale).and_then(|s| s.with_pose(pose)).expect("valid").into()
    };
    let bores = [part([0.08, 0.08, 0.3], 0.0, 0.0), part([0.08, 0.08, 0.3], 0.3, 0.1), part([0.08, 0.08, 0.3], -0.2, -0.28)];
    let plate =
        carved_surface_samples(&[part([0.5, 0.5, 0.15], 0.0, 0.0)], &bores, 5000, 0.002, &mut rand_chacha::ChaCha8Rng::seed_from_u64(5))
            .expect("samples")
            .0;
    group.bench_function("hierarchical_5k_points_plate_with_3_bores", |b| {
        b.iter(|| abstract_points(black_box(&plate), &AbstractOptions::default(), &|_| {}).expect("abstraction"))
    });
    let csg = Csg::union(
        table_parts().iter().map(|s| Csg::primitive(Primitive::solid(Solid::Superellipsoid(*s)).expect("primitive"))).collect(),
        Blend::R0,
    )
    .expect("union");
    let mesh = mesh_field(&csg, &IsosurfaceOptions::cells(128)).expect("mesh");
    group.bench_function("sdf_grid_100_cells_table_mesh", |b| b.iter(|| SdfGrid::from_mesh(black_box(&mesh), 100).expect("grid")));
    // What the marching method builds: the field capped four cells outside.
    group.bench_function("sdf_grid_capped_100_cells_table_mesh", |b| {
        b.iter(|| SdfGrid::from_mesh_capped(black_box(&mesh), 100, 4.0).expect("grid"))
    });
    group.bench_function("marching_100_cells_table_mesh", |b| {
        let marching = AbstractOptions { method: Some(Method::Marching), ..AbstractOptions::default() };
        b.iter(|| abstract_mesh(black_box(&mesh), &marching, &|_| {}).expect("abstraction"))
    });
    group.finish();
}

criterion_group!(abstraction, benches);
criterion_main!(abstraction);
