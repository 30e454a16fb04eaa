//! Meshes written by another library (trimesh: `tests/data/other-tools`, made by
//! `tools/other-tools/make_files.py`): read in every format, taken as surfaces, fitted.

use nalgebra::Point3;
use std::path::PathBuf;
use supershape::fit::metrics::{volumetric_iou, Solid3};
use supershape::fit::{fit, FitOptions};
use supershape::mesh::TriMesh;
use supershape_io::{read_points, read_surface, MeshPoints, Surface};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/other-tools").join(name)
}

fn mesh(name: &str) -> TriMesh {
    match read_surface(&data(name)).unwrap_or_else(|e| panic!("{name}: {e}")) {
        Surface::Mesh(m) => m,
        Surface::Points(_) => panic!("{name}: read as points"),
    }
}

/// The analytic shapes trimesh's meshes approximate, centred at the origin, axis along z.
enum Truth {
    Box([f64; 3]),
    Cylinder { radius: f64, half_height: f64 },
    Capsule { radius: f64, half_length: f64 },
    Sphere(f64),
}

impl Solid3 for Truth {
    fn contains(&self, p: &Point3<f64>) -> bool {
        let rho = p.x.hypot(p.y);
        match *self {
            Truth::Box(h) => (0..3).all(|i| p[i].abs() <= h[i]),
            Truth::Cylinder { radius, half_height } => rho <= radius && p.z.abs() <= half_height,
            Truth::Capsule { radius, half_length } => rho.hypot((p.z.abs() - half_length).max(0.0)) <= radius,
            Truth::Sphere(r) => p.coords.norm() <= r,
        }
    }
    fn bounding_box(&self) -> (Point3<f64>, Point3<f64>) {
        let h = match *self {
            Truth::Box(h) => h,
            Truth::Cylinder { radius, half_height } => [radius, radius, half_height],
            Truth::Capsule { radius, half_length } => [radius, radius, radius + half_length],
            Truth::Sphere(r) => [r; 3],
        };
        (Point3::new(-h[0], -h[1], -h[2]), Point3::new(h[0], h[1], h[2]))
    }
}

#[test]
fn every_format_of_another_library_reads_as_the_same_closed_surface() {
    // Volumes of the polyhedra themselves: the box, a 32-gon prism, and what trimesh printed.
    let cases: [(&str, &[&str], usize, f64); 5] = [
        ("box", &["stl", "obj", "ply", "off", "glb"], 12, 24.0),
        ("cylinder", &["stl", "obj", "ply", "off", "glb"], 128, 16.0 * (std::f64::consts::TAU / 32.0).sin() * 4.0),
        ("capsule", &["ply", "glb"], 0, 0.0),
        ("icosphere", &["off", "stl"], 1280, 0.0),
        ("torus", &["obj", "glb"], 1024, 0.0),
    ];
    for (name, formats, triangles, volume) in cases {
        let first = mesh(&format!("{name}.{}", formats[0]));
        assert!(first.is_closed_manifold(), "{name}");
        if triangles > 0 {
            assert_eq!(first.triangles.len(), triangles, "{name}");
        }
        if volume > 0.0 {
            assert!((first.volume().abs() - volume).abs() < 1e-5 * volume, "{name}: volume {} against {volume}", first.volume());
        }
        for ext in &formats[1..] {
            let other = mesh(&format!("{name}.{ext}"));
            assert_eq!(other.triangles.len(), first.triangles.len(), "{name}.{ext}");
            assert_eq!(other.positions.len(), first.positions.len(), "{name}.{ext}");
            // f32 in STL and GLB: volumes agree to single precision.
            assert!((other.volume() - first.volume()).abs() < 1e-5 * first.volume().abs(), "{name}.{ext}");
        }
    }
}

#[test]
fn a_glb_scene_places_each_mesh_by_its_node_transform() {
    let m = mesh("two_boxes_scene.glb");
    assert_eq!(m.triangles.len(), 24);
    let (mut lo, mut hi) = (m.positions[0], m.positions[0]);
    for p in &m.positions {
        (lo, hi) = (lo.inf(p), hi.sup(p));
    }
    // Box a (1×1×1 at x = 5) and box b (2 along x, turned a quarter about z: 2 along y, at z = 3).
    for (got, want) in [lo, hi].iter().zip([Point3::new(-0.5, -1.0, -0.5), Point3::new(5.5, 1.0, 3.5)]) {
        assert!((got - want).norm() < 1e-6, "{got} against {want}");
    }
    let near = |c: Point3<f64>, r: f64| m.positions.iter().filter(|p| (*p - c).amax() <= r + 1e-6).count();
    assert_eq!(near(Point3::new(5.0, 0.0, 0.0), 0.5), 8);
    assert_eq!(near(Point3::new(0.0, 0.0, 3.0), 1.0), 8);
}

#[test]
fn a_cad_mesh_is_fitted_as_its_surface_not_its_vertices() {
    // The best superquadric's IoU with the capsule is 0.968 (IoU optimised directly over a1, a3,
    // ε1 by Nelder–Mead on 4·10⁵ points): a capsule is not a superquadric, and the fit, which
    // minimises distances rather than the IoU, reads 0.959–0.962 by sampling: 0.95 is asked.
    let cases = [
        ("box.obj", Truth::Box([1.0, 1.5, 2.0]), 0.98),
        ("box.stl", Truth::Box([1.0, 1.5, 2.0]), 0.98),
        ("cylinder.stl", Truth::Cylinder { radius: 1.0, half_height: 2.0 }, 0.98),
        ("cylinder.obj", Truth::Cylinder { radius: 1.0, half_height: 2.0 }, 0.98),
        ("cylinder.ply", Truth::Cylinder { radius: 1.0, half_height: 2.0 }, 0.98),
        ("cylinder.off", Truth::Cylinder { radius: 1.0, half_height: 2.0 }, 0.98),
        ("cylinder.glb", Truth::Cylinder { radius: 1.0, half_height: 2.0 }, 0.98),
        ("icosphere.off", Truth::Sphere(1.5), 0.98),
        ("capsule.glb", Truth::Capsule { radius: 1.0, half_length: 1.0 }, 0.95),
    ];
    for (name, truth, least) in cases {
        let points = read_points(&data(name), MeshPoints::default()).unwrap();
        assert_eq!(points.len(), 20_000, "{name}");
        let f = fit(&points, &FitOptions::default()).unwrap();
        let iou = volumetric_iou(&f.superellipsoid, &truth, 200_000, 3);
        assert!(iou > least, "{name}: IoU {iou:.4} with the analytic shape (scale {:?})", f.superellipsoid.scale());
    }
    // Its vertices alone — two rims — are what fitted a radius 45× too large.
    assert_eq!(read_points(&data("cylinder.stl"), MeshPoints::Vertices).unwrap().len(), 66);
    // Eight vertices are no cloud, the surface is.
    let box_vertices = read_points(&data("box.stl"), MeshPoints::Vertices).unwrap();
    assert!(fit(&box_vertices, &FitOptions::default()).is_err());
}

/// Each triangle cut into four at its edges' midpoints: the same surface, 4× the triangles.
fn subdivided(mesh: &TriMesh) -> TriMesh {
    let mut positions = mesh.positions.clone();
    let mut midpoints = std::collections::HashMap::new();
    let mut middle = |a: u32, b: u32, positions: &mut Vec<Point3<f64>>| -> u32 {
        *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
            positions.push(nalgebra::center(&positions[a as usize], &positions[b as usize]));
            positions.len() as u32 - 1
        })
    };
    let mut triangles = Vec::new();
    for &[a, b, c] in &mesh.triangles {
        let (ab, bc, ca) = (middle(a, b, &mut positions), middle(b, c, &mut positions), middle(c, a, &mut positions));
        triangles.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
    }
    TriMesh::from_faces(positions, triangles)
}

#[test]
fn a_dense_and_a_sparse_mesh_of_one_surface_give_one_fit() {
    let sparse = mesh("cylinder.stl");
    let mut dense = sparse.clone();
    for _ in 0..4 {
        dense = subdivided(&dense);
    }
    assert_eq!(dense.triangles.len(), 128 * 256);
    let dir = std::env::temp_dir().join(format!("supershape-dense-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let dense_path = dir.join("dense.ply");
    supershape_io::save_mesh(&dense_path, &dense, false).unwrap();
    let fits = [data("cylinder.stl"), dense_path]
        .map(|p| fit(&read_points(&p, MeshPoints::default()).unwrap(), &FitOptions::default()).unwrap().superellipsoid);
    for i in 0..3 {
        let (a, b) = (fits[0].scale()[i], fits[1].scale()[i]);
        assert!((a - b).abs() <= 0.01 * a, "axis {i}: {a} against {b}");
    }
    assert!((fits[0].eps1() - fits[1].eps1()).abs() < 0.02 && (fits[0].eps2() - fits[1].eps2()).abs() < 0.02);
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn a_mesh_without_area_is_refused_with_a_reason() {
    let dir = std::env::temp_dir().join(format!("supershape-flat-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("flat.off");
    std::fs::write(&path, "OFF\n3 1 0\n0 0 0\n1 1 1\n2 2 2\n3 0 1 2\n").unwrap();
    let e = read_points(&path, MeshPoints::default()).unwrap_err().to_string();
    assert!(e.contains("no area"), "{e}");
    std::fs::remove_dir_all(dir).ok();
}
