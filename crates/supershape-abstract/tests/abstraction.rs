//! Shape abstraction against ground truth: synthetic multi-part objects, a table with thin legs,
//! invariance to scale and pose, Marching-Primitives on a closed mesh, and bad input.

use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use supershape::implicit::{Csg, Field, Primitive};
use supershape::mesh::isosurface::{mesh_field, IsosurfaceOptions};
use supershape::sample::synth::{carved_surface_samples, synthesize_multi, synthesize_multi_deformed, table_parts, union_surface_samples};
use supershape::solid::{DeformedSuperellipsoid, Solid};
use supershape::{Pose, Superellipsoid};
use supershape_abstract::{abstract_mesh, abstract_points, eval, AbstractOptions, MeshSolid, Method, SdfGrid};

fn quiet(_: &str) {}

fn box_of(points: &[Point3<f64>]) -> (Point3<f64>, Point3<f64>) {
    points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)))
}

fn union_iou(a: &[Superellipsoid], b: &[Superellipsoid], around: &[Point3<f64>]) -> f64 {
    eval::iou(a, |p| b.iter().any(|s| s.inside_outside(p) <= 1.0), box_of(around), 200_000, 9)
}

fn table_cloud(points: usize, noise: f64, seed: u64) -> Vec<Point3<f64>> {
    union_surface_samples(&table_parts(), points, noise, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap().0
}

#[test]
fn synthetic_multi_part_objects_are_recovered() {
    // Objects 2, 10 and 13 of seed 1: 3, 3 and 2 parts, one of them thin.
    for index in [2, 10, 13] {
        let object = synthesize_multi(1, index, 3000, 0.002).unwrap();
        let result = abstract_points(&object.points, &AbstractOptions::default(), &quiet).unwrap();
        let iou = union_iou(&result.primitives, &object.parts, &object.points);
        let chamfer = eval::chamfer_l1(&object.points, &result.primitives, 1).unwrap();
        assert!(iou > 0.9, "object {index}: IoU {iou}");
        assert!(chamfer < 0.01, "object {index}: Chamfer-L1 {chamfer}");
        assert!(result.primitives.len() <= object.parts.len() + 2, "object {index}: {} primitives", result.primitives.len());
        assert_eq!(result.labels.len(), object.points.len());
        assert!(result.coverage > 0.95, "object {index}: coverage {}", result.coverage);
        // Overlapping parts are not cavities.
        assert!(result.subtracted.is_empty(), "object {index}: {} subtracted parts", result.subtracted.len());
    }
}

#[test]
fn parts_bulging_past_the_data_are_refined_away() {
    // Object 12 of seed 1 at 0.5 % noise: 5 parts. Charging surface only up to τ from the data
    // left 7 parts, swollen past it, at IoU 0.85; the second refinement, charging up to 2τ,
    // finds the 5 (IoU 0.975).
    let object = synthesize_multi(1, 12, 5000, 0.005).unwrap();
    let result = abstract_points(&object.points, &AbstractOptions::default(), &quiet).unwrap();
    let iou = union_iou(&result.primitives, &object.parts, &object.points);
    assert!(iou > 0.95, "IoU {iou}");
    assert!(result.primitives.len() <= 6, "{} primitives", result.primitives.len());
    assert!(result.coverage > 0.9, "coverage {}", result.coverage);
}

#[test]
fn a_solid_part_inside_bloated_ones_is_not_a_cavity() {
    // Object 45 of seed 1 at 0.5 % noise (thin plates crossing a solid): the refinement's
    // bloated parts contained the true solid part, whose surface is all on the data and its
    // inside void — as a cavity's — so it was subtracted, and the IoU fell to 0.13. The parts
    // around a cavity must show their own surface too.
    let object = synthesize_multi(1, 45, 5000, 0.005).unwrap();
    let result = abstract_points(&object.points, &AbstractOptions::default(), &quiet).unwrap();
    assert!(result.subtracted.is_empty(), "{} subtracted parts", result.subtracted.len());
    let iou = union_iou(&result.primitives, &object.parts, &object.points);
    assert!(iou > 0.8, "IoU {iou}");
}

fn posed(eps: [f64; 2], scale: [f64; 3], centre: [f64; 3], turn: &UnitQuaternion<f64>) -> DeformedSuperellipsoid {
    let t = turn * Vector3::from(centre);
    Superellipsoid::new(eps[0], eps[1], scale).unwrap().with_pose(Pose::from_parts(Translation3::from(t), *turn)).unwrap().into()
}

#[test]
fn hollows_and_bores_become_subtracted_parts() {
    let turn = UnitQuaternion::from_euler_angles(0.4, -0.3, 1.1);
    // A mug (a round-edged cylinder less a narrower one open at the top, and a handle) and a
    // flange with three bores through it, both turned off the axes.
    let mug = (
        vec![posed([0.1, 1.0], [0.4, 0.4, 0.5], [0.0, 0.0, 0.5], &turn), posed([0.5, 1.0], [0.06, 0.05, 0.25], [0.45, 0.0, 0.5], &turn)],
        vec![posed([0.1, 1.0], [0.35, 0.35, 0.5], [0.0, 0.0, 0.58], &turn)],
    );
    let bore = |x: f64, y: f64| posed([0.1, 1.0], [0.08, 0.08, 0.3], [x, y, 0.0], &turn);
    let flange = (vec![posed([0.1, 1.0], [0.5, 0.5, 0.15], [0.0; 3], &turn)], vec![bore(0.0, 0.0), bore(0.3, 0.1), bore(-0.2, -0.28)]);
    // A point of each solid's wall.
    let walls = [turn * Point3::new(0.0, 0.0, 0.04), turn * Point3::new(0.4, -0.1, 0.0)];
    for ((name, (solid, cavities)), wall) in [("mug", mug), ("flange", flange)].into_iter().zip(walls) {
        let points = carved_surface_samples(&solid, &cavities, 5000, 0.002, &mut ChaCha8Rng::seed_from_u64(5)).unwrap().0;
        let result = abstract_points(&points, &AbstractOptions::default(), &quiet).unwrap();
        let parts = result.parts().unwrap();
        let inside =
            |p: &Point3<f64>| solid.iter().any(|s| s.inside_outside(p) <= 1.0) && !cavities.iter().any(|s| s.inside_outside(p) < 1.0);
        let iou = eval::carved_iou(&parts, &result.subtracted, inside, box_of(&points), 200_000, 9);
        let filled = eval::iou(&parts, inside, box_of(&points), 200_000, 9);
        let chamfer = eval::carved_chamfer_l1(&points, &parts, &result.subtracted, 1).unwrap();
        let chamfer_filled = eval::chamfer_l1(&points, &parts, 1).unwrap();
        let summary = format!(
            "{name}: {} parts less {} subtracted, IoU {iou:.3} (without subtracting {filled:.3}), Chamfer-L1 {chamfer:.4} ({chamfer_filled:.4})",
            parts.len(),
            result.subtracted.len()
        );
        assert!(result.subtracted.len() >= cavities.len().min(2), "{summary}");
        assert!(iou > 0.95 && iou > filled + 0.03, "{summary}");
        assert!(chamfer < 0.01 && chamfer < 0.8 * chamfer_filled, "{summary}");
        // Labels number the subtracted parts after the others, and some points are on them.
        assert!(result.labels.iter().flatten().any(|&k| k >= parts.len()), "{summary}");
        assert!(result.labels.iter().flatten().all(|&k| k < parts.len() + result.subtracted.len()), "{summary}");
        // The carved solid as one field (f ≥ 0 inside): the wall in, the hollow out.
        let csg = result.csg().unwrap();
        let hollow = cavities[0].base().pose() * Point3::origin();
        assert!(Field::value(&csg, &hollow) < 0.0 && Field::value(&csg, &wall) > 0.0, "{summary}: carved field");
    }
}

#[test]
fn a_noisy_solid_plate_is_not_hollowed_into_a_shell() {
    // A plate with two bores under noise of 0.4 % of its diagonal (τ 1.2 %): its noisy sheet of
    // points lies within τ of both the plate's surface and a copy of it shrunk by 1.7σ, and that
    // copy lowered the cost as a cavity — a shell with the plate's surface, IoU 0.05.
    let turn = UnitQuaternion::new_normalize(nalgebra::Quaternion::new(
        0.5533393235127074,
        -0.7941691613446801,
        0.25092145173155767,
        0.012221345446162879,
    ));
    let at = |scale: [f64; 3], centre: [f64; 3]| -> DeformedSuperellipsoid {
        Superellipsoid::new(0.1, 1.0, scale)
            .unwrap()
            .with_pose(Pose::from_parts(Translation3::from(Vector3::from(centre)), turn))
            .unwrap()
            .into()
    };
    let plate =
        [at([1.009952204723116, 1.009952204723116, 0.3029856614169348], [0.5977100858558675, -2.5331922690598008, 2.8669126649079635])];
    let bores = [
        at([0.13131967244855802, 0.13131967244855802, 0.6059713228338696], [0.07264575860646205, -2.327208845890551, 2.98744908561225]),
        at([0.11591419073551938, 0.11591419073551938, 0.6059713228338696], [0.776523734134334, -2.848474994870723, 2.265752236224573]),
    ];
    let points = carved_surface_samples(&plate, &bores, 5000, 0.0040398, &mut ChaCha8Rng::seed_from_u64(14)).unwrap().0;
    let result = abstract_points(&points, &AbstractOptions::default(), &quiet).unwrap();
    let inside = |p: &Point3<f64>| plate[0].inside_outside(p) <= 1.0 && !bores.iter().any(|s| s.inside_outside(p) < 1.0);
    let iou = eval::carved_iou(&result.parts().unwrap(), &result.subtracted, inside, box_of(&points), 200_000, 9);
    assert!(iou > 0.9, "{} parts less {} subtracted, IoU {iou:.3}", result.primitives.len(), result.subtracted.len());
}

#[test]
fn bent_and_tapered_objects_take_fewer_deformed_parts() {
    // Object 3 of seed 1 of the deformed multi-part set: two bent parts, which rigid parts
    // explain only as a chain of five.
    let index = 3;
    let object = synthesize_multi_deformed(1, index, 3000, 0.002).unwrap();
    let rigid = abstract_points(&object.points, &AbstractOptions::default(), &quiet).unwrap();
    let deformed = abstract_points(&object.points, &AbstractOptions { deform: true, ..AbstractOptions::default() }, &quiet).unwrap();
    let parts = deformed.parts().unwrap();
    let chamfer_rigid = eval::chamfer_l1(&object.points, &rigid.primitives, 1).unwrap();
    let chamfer = eval::chamfer_l1(&object.points, &parts, 1).unwrap();
    let iou = eval::iou(&parts, |p| object.parts.iter().any(|s| s.inside_outside(p) <= 1.0), box_of(&object.points), 200_000, 9);
    let summary = format!(
        "object {index}: truth {} parts; rigid {} (Chamfer {chamfer_rigid:.4}); deformed {} with {} deformed (Chamfer {chamfer:.4}, IoU {iou:.3})",
        object.parts.len(),
        rigid.primitives.len(),
        parts.len(),
        deformed.deformed_count()
    );
    assert!(deformed.deformed_count() > 0 && parts.len() < rigid.primitives.len(), "{summary}");
    assert!(parts.len() <= object.parts.len() + 1 && chamfer <= 1.05 * chamfer_rigid && iou > 0.85, "{summary}");
    assert!(deformed.coverage > 0.95, "{summary}: coverage {}", deformed.coverage);
}

/// Resamples `points` as a scan does: kept with a probability rising 50-fold along x (a density
/// gradient away from the scanner) or only in thin slabs across z (scan lines), by a seeded
/// hash so the test is deterministic.
fn scanned(points: &[Point3<f64>], scan_lines: bool) -> Vec<Point3<f64>> {
    let (lo, hi) = box_of(points);
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut uniform = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    points
        .iter()
        .copied()
        .filter(|p| {
            let u = uniform();
            if scan_lines {
                ((p.z - lo.z) / (hi.z - lo.z) * 60.0).fract() < 0.15
            } else {
                u < 0.02 + 0.98 * ((p.x - lo.x) / (hi.x - lo.x)).powi(3)
            }
        })
        .collect()
}

#[test]
fn unevenly_sampled_scans_do_not_collapse() {
    // Issue 15: a scan denser in some regions collapsed to one primitive explaining 9 % of its
    // points. Measured on 12 objects each: a 50-fold density gradient now leaves at worst 94 % of
    // the points within the tolerance (77 % with one global spacing), scan lines 95 % (78 %).
    for (index, scan_lines) in [(9, false), (2, false), (9, true)] {
        let object = synthesize_multi(5, index, 20_000, 0.003).unwrap();
        let points = scanned(&object.points, scan_lines);
        let result = abstract_points(&points, &AbstractOptions::default(), &quiet).unwrap();
        let chamfer = eval::chamfer_l1(&object.points, &result.primitives, 1).unwrap();
        assert!(
            result.coverage > 0.85,
            "object {index}, scan lines {scan_lines}: {} primitives cover {}",
            result.primitives.len(),
            result.coverage
        );
        assert!(chamfer < 0.015, "object {index}, scan lines {scan_lines}: Chamfer-L1 {chamfer}");
    }
}

#[test]
fn repeated_points_are_one_point() {
    // A scan merged from overlapping passes repeats points exactly (here each five times, in
    // blocks); it used to fail with "no superquadric explains enough of the points".
    let object = synthesize_multi(1, 2, 2000, 0.002).unwrap();
    let repeated: Vec<Point3<f64>> = (0..5).flat_map(|_| object.points.iter().copied()).collect();
    let result = abstract_points(&repeated, &AbstractOptions::default(), &quiet).unwrap();
    assert!(result.coverage > 0.95, "coverage {}", result.coverage);
    assert!(union_iou(&result.primitives, &object.parts, &object.points) > 0.9);
    assert_eq!(result.labels.len(), repeated.len());
}

#[test]
fn thin_table_legs_each_get_a_primitive() {
    // Seed 1 at 10 000 points is the benchmark's table, which a prune cascade once reduced to
    // one primitive explaining 2 % of it.
    for (points, seed) in [(5000, 4), (10_000, 1)] {
        let cloud = table_cloud(points, 0.002, seed);
        let result = abstract_points(&cloud, &AbstractOptions::default(), &quiet).unwrap();
        let truth = table_parts();
        for (k, leg) in truth.iter().enumerate().skip(1) {
            let best = result.primitives.iter().map(|p| supershape::fit::metrics::volumetric_iou(p, leg, 20_000, 1)).fold(0.0, f64::max);
            assert!(best > 0.5, "seed {seed}, leg {k}: best IoU of one primitive with it {best}; found {:?}", result.primitives);
        }
        let iou = union_iou(&result.primitives, &truth, &cloud);
        assert!(iou > 0.85, "seed {seed}: table IoU {iou}");
        assert!(result.coverage > 0.95, "seed {seed}: coverage {}", result.coverage);
    }
}

#[test]
fn abstraction_is_invariant_to_scale_and_pose() {
    // The normalisation turns the cloud into its principal frame and rounds it: a moved, turned
    // or rescaled cloud gives the moved parts, not merely parts about as good.
    let object = synthesize_multi(1, 2, 2000, 0.002).unwrap();
    let reference = abstract_points(&object.points, &AbstractOptions::default(), &quiet).unwrap();
    let diagonal = {
        let (lo, hi) = box_of(&object.points);
        (hi - lo).norm()
    };
    let motions = [
        (0.01, Pose::from_parts(Translation3::new(30.0, -7.0, 2.5), UnitQuaternion::from_euler_angles(0.4, -1.1, 2.0))),
        (100.0, Pose::from_parts(Translation3::new(-3.0, 0.5, 9.0), UnitQuaternion::from_euler_angles(-2.7, 0.3, -0.9))),
        (1.0, Pose::from_parts(Translation3::new(0.0, 0.0, 0.0), UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2))),
    ];
    for (scale, motion) in motions {
        let moved: Vec<Point3<f64>> = object.points.iter().map(|p| motion * Point3::from(p.coords * scale)).collect();
        let result = abstract_points(&moved, &AbstractOptions::default(), &quiet).unwrap();
        assert_eq!(result.primitives.len(), reference.primitives.len(), "scale {scale}");
        // Map the primitives back and compare them with the reference's, part by part.
        let inverse = motion.inverse();
        let back: Vec<Superellipsoid> = result
            .primitives
            .iter()
            .map(|s| {
                let pose = inverse * *s.pose();
                let pose = Pose::from_parts(Translation3::from(pose.translation.vector / scale), pose.rotation);
                Superellipsoid::new(s.eps1(), s.eps2(), s.scale().map(|a| a / scale)).unwrap().with_pose(pose).unwrap()
            })
            .collect();
        for (b, r) in back.iter().zip(&reference.primitives) {
            let centre_shift = (b.pose().translation.vector - r.pose().translation.vector).norm();
            assert!(centre_shift < 1e-6 * diagonal, "scale {scale}: a part moved by {centre_shift}");
            assert!((b.eps1() - r.eps1()).abs() < 1e-6 && (b.eps2() - r.eps2()).abs() < 1e-6, "scale {scale}: {b:?} vs {r:?}");
        }
        let iou = union_iou(&back, &reference.primitives, &object.points);
        assert!(iou > 0.999, "scale {scale}: IoU with the unmoved result {iou}");
        assert!((result.tolerance / scale - reference.tolerance).abs() < 1e-6 * reference.tolerance);
    }
}

#[test]
fn marching_primitives_abstracts_a_closed_mesh() {
    let csg = Csg::union(
        table_parts().iter().map(|s| Csg::primitive(Primitive::solid(Solid::Superellipsoid(*s)).unwrap())).collect(),
        supershape::implicit::Blend::R0,
    )
    .unwrap();
    let mesh = mesh_field(&csg, &IsosurfaceOptions::cells(96)).unwrap();
    assert!(mesh.is_closed_manifold());
    let options = AbstractOptions { resolution: 80, ..AbstractOptions::default() };
    let result = abstract_mesh(&mesh, &AbstractOptions { method: Some(Method::Marching), ..options }, &quiet).unwrap();
    assert_eq!(result.method, Method::Marching);
    let solid = MeshSolid::new(&mesh).unwrap();
    let mesh_iou = |a: &supershape_abstract::Abstraction| {
        eval::carved_iou(&a.parts().unwrap(), &a.subtracted, |p| solid.signed_distance(p) < 0.0, box_of(&mesh.positions), 200_000, 2)
    };
    let iou = mesh_iou(&result);
    assert!(iou > 0.8, "IoU {iou} with {} primitives", result.primitives.len());
    assert!((5..=10).contains(&result.primitives.len()), "{} primitives", result.primitives.len());
    assert!(result.coverage > 0.9, "coverage {}", result.coverage);
    // Left to choose, the abstraction compares the methods where marching fits poorly (the
    // thin legs at 80 cells): never worse than marching.
    let chosen = abstract_mesh(&mesh, &options, &quiet).unwrap();
    assert!(mesh_iou(&chosen) >= iou - 0.01, "chosen {:?}: IoU {} against marching's {iou}", chosen.method, mesh_iou(&chosen));
    // The hierarchical method on the same mesh's surface samples works too.
    let hierarchical = abstract_mesh(&mesh, &AbstractOptions { method: Some(Method::Hierarchical), ..options }, &quiet).unwrap();
    assert!(!hierarchical.primitives.is_empty() && hierarchical.labels.is_empty());
}

#[test]
fn mesh_sdf_grid_is_the_signed_distance() {
    let sphere = Superellipsoid::new(1.0, 1.0, [1.0; 3]).unwrap();
    let mesh = sphere.mesh(&supershape::mesh::MeshOptions::with_resolution(128)).unwrap();
    let grid = SdfGrid::from_mesh(&mesh, 24).unwrap();
    // The row-by-row bounded search finds what the unbounded one does.
    let solid = MeshSolid::new(&mesh).unwrap();
    for (n, v) in grid.values.iter().enumerate() {
        let exact = grid.node(n).coords.norm() - 1.0;
        assert!((v - exact).abs() < 2e-3, "node {n}: {v} vs {exact}");
        assert_eq!(*v, solid.signed_distance(&grid.node(n)), "node {n}");
    }
    // An inward-facing copy gives the same field.
    let mut flipped = mesh.clone();
    flipped.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    let other = SdfGrid::from_mesh(&flipped, 24).unwrap();
    assert!(grid.values.iter().zip(&other.values).all(|(a, b)| (a - b).abs() < 1e-12));
}

#[test]
fn capped_sdf_grid_is_the_distance_up_to_its_cap() {
    // A hollow shell (an enclosed cavity far from its walls, which must come out outside) and
    // a solid (an interior far from the surface, which must stay exact).
    let sphere = |r: f64| Superellipsoid::new(1.0, 1.0, [r; 3]).unwrap().mesh(&supershape::mesh::MeshOptions::with_resolution(64)).unwrap();
    let mut shell = sphere(1.0);
    let mut inner = sphere(0.6);
    inner.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    shell.append(&inner);
    for (mesh, cap_cells) in [(shell, 2.0), (sphere(1.0), 1.5)] {
        let full = SdfGrid::from_mesh(&mesh, 32).unwrap();
        let capped = SdfGrid::from_mesh_capped(&mesh, 32, cap_cells).unwrap();
        let cap = cap_cells * full.cell;
        assert!(full.values.iter().any(|&v| v > cap) && full.values.iter().any(|&v| v < -cap));
        for (n, (f, c)) in full.values.iter().zip(&capped.values).enumerate() {
            assert_eq!(f.min(cap), *c, "node {n}");
        }
    }
    let sphere_mesh = sphere(1.0);
    assert!(SdfGrid::from_mesh_capped(&sphere_mesh, 32, 0.5).is_err());
    assert!(SdfGrid::from_mesh_capped(&sphere_mesh, 32, f64::NAN).is_err());
}

#[test]
fn union_chamfer_of_exact_samples_is_small() {
    let parts = table_parts();
    let (points, _) = union_surface_samples(&parts, 20_000, 0.0, &mut ChaCha8Rng::seed_from_u64(1)).unwrap();
    let chamfer = eval::chamfer_l1(&points, &parts, 3).unwrap();
    // The estimate of identical surfaces is the sampling gap of 20 000 points.
    assert!(chamfer < 4e-3, "{chamfer}");
    let shifted: Vec<Superellipsoid> = parts
        .iter()
        .map(|s| {
            s.with_pose(Pose::from_parts(Translation3::from(s.pose().translation.vector + Vector3::new(0.15, 0.0, 0.0)), s.pose().rotation))
                .unwrap()
        })
        .collect();
    assert!(eval::chamfer_l1(&points, &shifted, 3).unwrap() > 3.0 * chamfer);
}

#[test]
fn bad_input_is_a_clear_error() {
    let options = AbstractOptions::default();
    assert!(abstract_points(&[], &options, &quiet).is_err());
    let few: Vec<Point3<f64>> = (0..10).map(|i| Point3::new(i as f64, 0.0, 1.0)).collect();
    assert!(abstract_points(&few, &options, &quiet).is_err());
    let mut cloud = table_cloud(500, 0.0, 4);
    assert!(abstract_points(&vec![Point3::new(1.0, 2.0, 3.0); 100], &options, &quiet).is_err());
    for bad in [
        AbstractOptions { max_primitives: 0, ..options },
        AbstractOptions { tolerance: f64::NAN, ..options },
        AbstractOptions { resolution: 4, ..options },
        AbstractOptions { method: Some(Method::Marching), ..options },
    ] {
        assert!(abstract_points(&cloud, &bad, &quiet).is_err(), "{bad:?}");
    }
    cloud[7].y = f64::NAN;
    let err = abstract_points(&cloud, &options, &quiet).unwrap_err().to_string();
    assert!(err.contains("point 7"), "{err}");
    // An open mesh cannot be marched.
    let mut open = Superellipsoid::new(1.0, 1.0, [1.0; 3]).unwrap().mesh(&supershape::mesh::MeshOptions::with_resolution(16)).unwrap();
    open.triangles.truncate(open.triangles.len() / 2);
    assert!(abstract_mesh(&open, &AbstractOptions { method: Some(Method::Marching), ..options }, &quiet).is_err());
    assert!(SdfGrid::new(Point3::origin(), 1.0, [4, 4, 4], vec![0.0; 63]).is_err());
    assert!("nonsense".parse::<Method>().is_err());
}
