//! One part when one part is enough: meshes that another library wrote (trimesh, in
//! `tests/data/other-tools`) of shapes that are one superquadric come back as one part, as
//! meshes and as clouds of their surface; objects of several parts keep them.

use rand::SeedableRng;
use supershape::sample::synth::synthesize_multi;
use supershape_abstract::{abstract_mesh, abstract_points, eval, AbstractOptions};
use supershape_io::{read_surface, Surface};

fn quiet(_: &str) {}

#[test]
fn a_box_a_cylinder_a_capsule_and_a_sphere_are_one_part() {
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/other-tools");
    for name in ["box.obj", "cylinder.stl", "capsule.ply", "icosphere.off", "cylinder.glb"] {
        let Surface::Mesh(mesh) = read_surface(&data.join(name)).unwrap() else { panic!("{name}: a mesh") };
        let result = abstract_mesh(&mesh, &AbstractOptions::default(), &quiet).unwrap();
        assert_eq!(result.primitives.len(), 1, "{name}");
        let samples = supershape::sample::mesh_surface_samples(&mesh, 20_000, &mut rand_chacha::ChaCha8Rng::seed_from_u64(4)).unwrap();
        let chamfer = eval::chamfer_l1(&samples, &result.primitives, 5).unwrap();
        assert!(chamfer < 0.01, "{name}: Chamfer-L1 {:.3} % of the diagonal", 100.0 * chamfer);
        // The same surface as a cloud.
        let cloud = abstract_points(&samples, &AbstractOptions::default(), &quiet).unwrap();
        assert_eq!(cloud.primitives.len(), 1, "{name} as points");
        assert!(cloud.subtracted.is_empty(), "{name} as points");
    }
}

#[test]
fn a_torus_is_one_supertoroid() {
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/other-tools");
    for name in ["torus.obj", "torus.glb"] {
        let Surface::Mesh(mesh) = read_surface(&data.join(name)).unwrap() else { panic!("{name}: a mesh") };
        let result = abstract_mesh(&mesh, &AbstractOptions::default(), &quiet).unwrap();
        assert!(
            result.primitives.is_empty() && result.toroids.len() == 1,
            "{name}: {} + {}",
            result.primitives.len(),
            result.toroids.len()
        );
        let t = result.toroids[0];
        // trimesh's torus: major radius 2, tube 0.5 at its 16-gon's corners.
        assert!((t.scale()[0] * t.a4() - 2.0).abs() < 0.02 && (t.scale()[2] - 0.49).abs() < 0.015, "{name}: {t:?}");
        let samples = supershape::sample::mesh_surface_samples(&mesh, 20_000, &mut rand_chacha::ChaCha8Rng::seed_from_u64(4)).unwrap();
        let chamfer = eval::solids_chamfer_l1(&samples, &result.solids().unwrap(), 5).unwrap();
        assert!(chamfer < 0.01, "{name}: Chamfer-L1 {:.3} % of the diagonal", 100.0 * chamfer);
        let solid = supershape_abstract::MeshSolid::new(&mesh).unwrap();
        let (lo, hi) = samples.iter().fold((samples[0], samples[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let iou = eval::solids_iou(&result.solids().unwrap(), |p| solid.signed_distance(p) < 0.0, (lo, hi), 100_000, 3).unwrap();
        assert!(iou > 0.97, "{name}: IoU {iou}");
        // As a cloud: one toroid, every point labelled with it.
        let cloud = abstract_points(&samples, &AbstractOptions::default(), &quiet).unwrap();
        assert_eq!((cloud.primitives.len(), cloud.toroids.len()), (0, 1), "{name} as points");
        assert!(cloud.labels.iter().filter(|l| **l == Some(0)).count() > 19_900 && cloud.coverage > 0.99);
    }
}

#[test]
fn objects_of_several_parts_are_not_squeezed_into_one() {
    // Objects 2, 10 and 13 of seed 1 (3, 3 and 2 parts) and a table: none is one part.
    for index in [2, 10, 13] {
        let object = synthesize_multi(1, index, 5000, 0.002).unwrap();
        let result = abstract_points(&object.points, &AbstractOptions::default(), &quiet).unwrap();
        assert!(result.primitives.len() >= 2, "object {index}: {} parts", result.primitives.len());
    }
}
