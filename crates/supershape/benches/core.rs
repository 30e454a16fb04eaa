//! Hot paths of the geometric core.
//!
//! Run: `cargo bench -p supershape --bench core`.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use nalgebra::{Point3, Translation3, UnitQuaternion};
use std::hint::black_box;
use supershape::mesh::MeshOptions;
use supershape::{Pose, Superellipsoid, Superformula};

fn points(n: usize) -> Vec<Point3<f64>> {
    // A deterministic low-discrepancy cloud in [-2, 2]³ (R3 sequence).
    let g = 1.220_744_084_605_759_5_f64;
    let (a1, a2, a3) = (1.0 / g, 1.0 / (g * g), 1.0 / (g * g * g));
    (0..n)
        .map(|i| {
            let i = i as f64;
            Point3::new(4.0 * (0.5 + a1 * i).fract() - 2.0, 4.0 * (0.5 + a2 * i).fract() - 2.0, 4.0 * (0.5 + a3 * i).fract() - 2.0)
        })
        .collect()
}

fn inside_outside(c: &mut Criterion) {
    let pose = Pose::from_parts(Translation3::new(0.1, 0.2, 0.3), UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1));
    let s = Superellipsoid::new(0.6, 1.3, [1.0, 1.5, 0.8]).unwrap().with_pose(pose).unwrap();
    let pts = points(100_000);
    let mut group = c.benchmark_group("inside_outside");
    group.throughput(Throughput::Elements(pts.len() as u64));
    group
        .bench_function("superellipsoid_posed_100k_points", |b| b.iter(|| pts.iter().map(|p| s.inside_outside(black_box(p))).sum::<f64>()));
    group.bench_function("superellipsoid_gradient_100k_points", |b| b.iter(|| pts.iter().map(|p| s.gradient(black_box(p)).x).sum::<f64>()));
    group.bench_function("radial_residual_and_jacobian_100k_points", |b| {
        b.iter(|| pts.iter().map(|p| supershape::fit::radial_residual(&s, black_box(p)).1[3]).sum::<f64>())
    });
    // Tapered and bent: the inverse deformation before F.
    let deformation =
        supershape::solid::Deformation { taper: [0.4, -0.3], bend: supershape::solid::Bend { curvature: 0.3, angle_deg: 30.0 } };
    let d = supershape::solid::DeformedSuperellipsoid::new(s, deformation).unwrap();
    group.bench_function("deformed_superellipsoid_100k_points", |b| {
        b.iter(|| pts.iter().map(|p| d.inside_outside(black_box(p))).sum::<f64>())
    });
    group.finish();
}

fn meshing(c: &mut Criterion) {
    // ≈ 1M triangles with normals, one thread.
    let s = Superellipsoid::new(0.3, 0.7, [1.0, 1.2, 1.5]).unwrap();
    let opts = MeshOptions::with_resolution(1024);
    let triangles = s.mesh(&opts).unwrap().triangle_count();
    let mut group = c.benchmark_group("mesh");
    group.sample_size(20);
    group.throughput(Throughput::Elements(triangles as u64));
    group.bench_function(format!("mesh_superellipsoid_{}k_triangles", triangles / 1000), |b| {
        b.iter_batched(|| (), |_| s.mesh(black_box(&opts)).unwrap(), BatchSize::PerIteration)
    });
    group.finish();
}

fn measures(c: &mut Criterion) {
    let flower = Superformula::simple(6.0, 1.0, 7.0, 8.0).unwrap();
    let cusps = Superformula::simple(5.0, 1.0, 0.3, 0.3).unwrap();
    let mut group = c.benchmark_group("measure");
    group.bench_function("superformula_perimeter_1e-10_m6", |b| b.iter(|| black_box(&flower).perimeter(1e-10).unwrap()));
    group.bench_function("superformula_perimeter_1e-10_cusps", |b| b.iter(|| black_box(&cusps).perimeter(1e-10).unwrap()));
    group.bench_function("pi_n_2.5", |b| b.iter(|| supershape::measure::pi_n(black_box(2.5)).unwrap()));
    let s = Superellipsoid::new(0.1, 0.3, [1.0, 2.0, 3.0]).unwrap();
    group.bench_function("superellipsoid_surface_area_1e-9", |b| b.iter(|| black_box(&s).surface_area(1e-9).unwrap()));
    // A C-point curve: four C-points (square, star, m = 3, phases), monotone Hermite transitions.
    let sf = |m: f64, n1: f64, n2: f64| supershape::SuperformulaParams::new(supershape::Symmetry::from_f64(m).unwrap(), n1, n2, n2);
    let mut shifted = sf(6.0, 1.0, 7.0);
    (shifted.alpha, shifted.beta) = (0.3, 0.3);
    let cpoints = [(0.0, sf(4.0, 100.0, 100.0)), (100.0, sf(5.0, 0.4, 1.7)), (190.0, sf(3.0, 2.0, 4.0)), (275.0, shifted)]
        .map(|(angle_deg, params)| supershape::curve::CPoint { angle_deg, params });
    let curve = supershape::curve::CPointCurve::new(cpoints.to_vec(), supershape::curve::Transition::Hermite, true).unwrap();
    group.bench_function("cpoints_perimeter_1e-10_four_cpoints", |b| b.iter(|| black_box(&curve).perimeter(1e-10).unwrap()));
    group.bench_function("cpoints_radius_10k_angles", |b| {
        b.iter(|| (0..10_000).map(|i| black_box(&curve).polar(i as f64 * 6.283e-4).v).sum::<f64>())
    });
    // The same curve as the cross-section of a 3D product (volume by split quadrature; mesh).
    let circle = Superformula::simple(4.0, 2.0, 2.0, 2.0).unwrap();
    let product = supershape::Supershape3d::spherical(curve.clone(), circle).unwrap();
    group.bench_function("cpoint_product_volume_1e-10", |b| b.iter(|| black_box(&product).volume(1e-10).unwrap()));
    group.bench_function("cpoint_product_mesh_256", |b| b.iter(|| black_box(&product).mesh(&MeshOptions::with_resolution(256)).unwrap()));
    let plain = supershape::Supershape3d::spherical(Superformula::simple(6.0, 1.0, 7.0, 8.0).unwrap(), circle).unwrap();
    group.bench_function("superformula_product_mesh_256", |b| {
        b.iter(|| black_box(&plain).mesh(&MeshOptions::with_resolution(256)).unwrap())
    });
    // Function pairs (generalised transformations): radius evaluation and a perimeter each.
    use supershape::curve::FunctionPair;
    for (name, functions) in [
        ("cos_sin", FunctionPair::CosSin),
        ("cot_tan", FunctionPair::CotTan),
        ("jacobi", FunctionPair::Jacobi { modulus: 0.9 }),
        ("supercircle", FunctionPair::Supercircle { n: 0.6 }),
    ] {
        let pair = Superformula::new(supershape::SuperformulaParams { functions, ..sf(6.0, 1.0, 4.0) }).unwrap();
        group.bench_function(format!("pair_{name}_radius_10k_angles"), |b| {
            b.iter(|| (0..10_000).map(|i| black_box(&pair).polar(i as f64 * 6.283e-4).r).sum::<f64>())
        });
        group.bench_function(format!("pair_{name}_perimeter_1e-10"), |b| b.iter(|| black_box(&pair).perimeter(1e-10).unwrap()));
    }
    group.finish();
}

fn recovery(c: &mut Criterion) {
    use supershape::fit::{fit, FitMethod, FitOptions};
    use supershape::sample::synth::{synthesize, SynthSet};
    let mut group = c.benchmark_group("fit");
    group.sample_size(30);
    for set in [SynthSet::Clean, SynthSet::Noise, SynthSet::Outlier50, SynthSet::Demo] {
        // 1000 surface points (the outlier sets add theirs on top).
        let cloud = synthesize(set, 1, 0, 1000).unwrap();
        group.throughput(Throughput::Elements(cloud.points.len() as u64));
        group.bench_function(format!("ems_fit_1k_points_{}", set.name()), |b| {
            b.iter(|| fit(black_box(&cloud.points), &FitOptions::default()).unwrap())
        });
    }
    // Small clouds: a 30 % view of 300 points (fixed costs dominate).
    let view = synthesize(SynthSet::Partial30, 1, 0, 300).unwrap();
    group.throughput(Throughput::Elements(view.points.len() as u64));
    group.bench_function("ems_fit_300_points_partial30", |b| b.iter(|| fit(black_box(&view.points), &FitOptions::default()).unwrap()));
    // Deformed recipes: the deformed fit beside the rigid fit of the same cloud.
    use supershape::sample::synth::{synthesize_deformed, DeformedSet};
    for set in DeformedSet::ALL {
        let cloud = synthesize_deformed(set, 1, 0, 1000).unwrap();
        group.throughput(Throughput::Elements(cloud.points.len() as u64));
        group.bench_function(format!("rigid_fit_1k_points_{}", set.name()), |b| {
            b.iter(|| fit(black_box(&cloud.points), &FitOptions::default()).unwrap())
        });
        group.bench_function(format!("deformed_fit_1k_points_{}", set.name()), |b| {
            b.iter(|| {
                supershape::fit::fit_deformed(black_box(&cloud.points), &FitOptions::default(), supershape::fit::DeformMode::Both).unwrap()
            })
        });
    }
    let cloud = synthesize(SynthSet::Noise, 1, 0, 1000).unwrap();
    group.throughput(Throughput::Elements(cloud.points.len() as u64));
    for method in [FitMethod::Radial, FitMethod::Lsq] {
        let opts = FitOptions { method, ..FitOptions::default() };
        group
            .bench_function(format!("{}_fit_1k_points_noise", method.name()), |b| b.iter(|| fit(black_box(&cloud.points), &opts).unwrap()));
    }
    // What Marching-Primitives fits per core: the truncated field on 8 000 grid nodes.
    let truth = Superellipsoid::new(0.4, 0.8, [1.2, 0.7, 0.5])
        .unwrap()
        .with_pose(Pose::from_parts(Translation3::new(0.3, -0.2, 0.1), UnitQuaternion::from_euler_angles(0.2, 0.1, 0.4)))
        .unwrap();
    let truncation = 0.3;
    let nodes: Vec<Point3<f64>> = (0..8000)
        .map(|n| Point3::new((n % 20) as f64, (n / 20 % 20) as f64, (n / 400) as f64) * (3.0 / 19.0) - nalgebra::Vector3::repeat(1.5))
        .collect();
    let field: Vec<f64> = nodes.iter().map(|p| supershape::fit::signed_radial_distance(&truth, p).clamp(-truncation, truncation)).collect();
    let sphere = Superellipsoid::new(1.0, 1.0, [0.8; 3]).unwrap();
    group.throughput(Throughput::Elements(nodes.len() as u64));
    group.bench_function("sdf_fit_8k_nodes", |b| {
        b.iter(|| supershape::fit::fit_sdf(black_box(&nodes), &field, truncation, &sphere, &FitOptions::default()).unwrap())
    });
    group.finish();
    // A scan-sized cloud: converged on 2 000 points, polished on 50 000, posteriors for all.
    let large = synthesize(SynthSet::Noise, 1, 0, 1_000_000).unwrap();
    let mut group = c.benchmark_group("fit_large");
    group.sample_size(10);
    group.throughput(Throughput::Elements(large.points.len() as u64));
    group.bench_function("ems_fit_1m_points_noise", |b| b.iter(|| fit(black_box(&large.points), &FitOptions::default()).unwrap()));
    group.finish();
}

/// The issue-4 target: a ten-primitive scene with mixed operations on a 256³ grid, both cores.
fn isosurface(c: &mut Criterion) {
    use supershape::implicit::{Field, Scene};
    use supershape::mesh::isosurface::{mesh_field, IsosurfaceOptions};
    let scene: Scene = serde_json::from_str(include_str!("../../../examples/scenes/ten-parts.json")).unwrap();
    let csg = scene.to_csg().unwrap();
    let pts = points(100_000);
    let mut group = c.benchmark_group("csg");
    group.throughput(Throughput::Elements(pts.len() as u64));
    group.bench_function("ten_part_field_100k_points", |b| b.iter(|| pts.iter().map(|p| csg.value(black_box(p))).sum::<f64>()));
    group.finish();
    let mut group = c.benchmark_group("isosurface");
    group.sample_size(10);
    group.bench_function("ten_part_scene_256_cells", |b| b.iter(|| mesh_field(black_box(&csg), &IsosurfaceOptions::cells(256)).unwrap()));
    group.finish();
}

/// The superformula fitted to a 1 000-point outline (m = 5 starfish, 1 % noise), m search
/// included, one core; the same outline refitted with three C-points; a 1 000-point logarithmic
/// spiral (the same section, growth 0.5 a turn, three turns) fitted as a spiral.
fn outline(c: &mut Criterion) {
    use supershape::curve::Modulation;
    use supershape::fit::{fit_outline, OutlineOptions, Spiral};
    let star = supershape::Superformula::new(supershape::SuperformulaParams::new(supershape::Symmetry::integer(5), 3.0, 6.0, 6.0)).unwrap();
    let outline: Vec<nalgebra::Point2<f64>> = (0..1000)
        .map(|k| {
            let phi = std::f64::consts::TAU * k as f64 / 1000.0;
            let wobble = 1.0 + 0.01 * (37.0 * phi).sin();
            nalgebra::Point2::from(star.point_at_angle(phi).coords * wobble)
        })
        .collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let mut group = c.benchmark_group("outline");
    group.bench_function("superformula_fit_1k_points_one_core", |b| {
        b.iter(|| pool.install(|| fit_outline(black_box(&outline), &OutlineOptions::default()).unwrap().m))
    });
    let three = OutlineOptions { cpoints: 3, ..OutlineOptions::default() };
    group.bench_function("cpoints_3_fit_1k_points_one_core", |b| {
        b.iter(|| pool.install(|| fit_outline(black_box(&outline), &three).unwrap().m))
    });
    let mut params = *star.params();
    params.modulation = Modulation::Logarithmic { growth: 0.5 };
    params.turns = Some(3.0);
    let shell = supershape::Superformula::new(params).unwrap();
    let spiral: Vec<nalgebra::Point2<f64>> =
        (0..1000).map(|k| shell.point_at_angle(std::f64::consts::TAU * 3.0 * k as f64 / 999.0)).collect();
    let logarithmic = OutlineOptions { spiral: Some(Spiral::Logarithmic), ..OutlineOptions::default() };
    group.bench_function("spiral_fit_1k_points_one_core", |b| {
        b.iter(|| pool.install(|| fit_outline(black_box(&spiral), &logarithmic).unwrap().m))
    });
    // A five-petal rose times the starfish's R, 1 000 points.
    let mut params = *star.params();
    params.modulation = Modulation::Rhodonea { k: supershape::Symmetry::integer(5), phase: 0.4 };
    let rose = supershape::Superformula::new(params).unwrap();
    let flower: Vec<nalgebra::Point2<f64>> =
        (0..1000).map(|k| rose.point_at_angle(std::f64::consts::TAU * rose.turns() * k as f64 / 1000.0)).collect();
    let roses = OutlineOptions { rose: true, ..OutlineOptions::default() };
    group.bench_function("rose_fit_1k_points_one_core", |b| b.iter(|| pool.install(|| fit_outline(black_box(&flower), &roses).unwrap().m)));
    group.finish();
}

criterion_group!(benches, inside_outside, meshing, measures, recovery, isosurface, outline);
criterion_main!(benches);
