//! Write → read round trips for every mesh format, and malformed input.

use std::io::Cursor;
use supershape::mesh::{MeshOptions, TriMesh};
use supershape::{Superellipsoid, Supertoroid};
use supershape_io::{read_mesh, write_mesh, IoError, MeshFormat};

fn sample() -> TriMesh {
    Superellipsoid::new(0.4, 1.3, [1.0, 2.0, 0.7]).unwrap().mesh(&MeshOptions::with_resolution(48)).unwrap()
}

/// Same triangles with bit-identical corner positions and normals (a reader may renumber
/// vertices).
fn assert_identical_corners(a: &TriMesh, b: &TriMesh, what: &str) {
    assert_eq!(a.triangles.len(), b.triangles.len(), "{what}");
    assert_eq!(a.positions.len(), b.positions.len(), "{what}");
    for (ta, tb) in a.triangles.iter().zip(&b.triangles) {
        for k in 0..3 {
            let (ia, ib) = (ta[k] as usize, tb[k] as usize);
            assert!(a.positions[ia] == b.positions[ib] && a.normals[ia] == b.normals[ib], "{what}: corner differs");
        }
    }
}

fn roundtrip(mesh: &TriMesh, format: MeshFormat) -> TriMesh {
    let mut bytes = Vec::new();
    write_mesh(&mut bytes, mesh, format).unwrap();
    read_mesh(&mut Cursor::new(bytes), format).unwrap()
}

#[test]
fn obj_and_ply_are_exact() {
    let mesh = sample();
    for format in [MeshFormat::Obj, MeshFormat::PlyAscii, MeshFormat::PlyBinary] {
        let back = roundtrip(&mesh, format);
        assert_identical_corners(&back, &mesh, &format!("{format:?}"));
    }
}

#[test]
fn glb_is_exact_to_f32() {
    let mesh = sample();
    let back = roundtrip(&mesh, MeshFormat::Glb);
    assert_eq!(back.triangles, mesh.triangles);
    for (a, b) in back.positions.iter().zip(&mesh.positions) {
        for k in 0..3 {
            assert_eq!(a[k], f64::from(b[k] as f32));
        }
    }
    for (a, b) in back.normals.iter().zip(&mesh.normals) {
        assert!((a - b).norm() < 1e-6);
    }
}

#[test]
fn stl_keeps_the_closed_surface() {
    let mesh = Supertoroid::new(0.5, 1.0, [1.0; 3], 2.0).unwrap().mesh(&MeshOptions::with_resolution(64)).unwrap();
    for format in [MeshFormat::StlBinary, MeshFormat::StlAscii] {
        let back = roundtrip(&mesh, format);
        assert_eq!(back.triangles.len(), mesh.triangles.len());
        assert_eq!(back.positions.len(), mesh.positions.len(), "{format:?}: vertices re-merged");
        assert!(back.is_closed_manifold(), "{format:?}");
        assert!((back.volume() / mesh.volume() - 1.0).abs() < 1e-6);
    }
}

#[test]
fn stl_collapses_corners_finer_than_f32() {
    // Two corners of one edge 1e-12 apart are distinct in the mesh and one vertex in the file:
    // the two triangles on that edge have no area there, and the surface read back is closed.
    let mut mesh = Superellipsoid::new(1.0, 1.0, [1.0; 3]).unwrap().mesh(&MeshOptions::with_resolution(32)).unwrap();
    let [a, b, _] = mesh.triangles[mesh.triangles.len() / 3];
    mesh.positions[b as usize] = mesh.positions[a as usize] + nalgebra::Vector3::new(1e-12, 0.0, 0.0);
    assert!(mesh.is_closed_manifold());
    for format in [MeshFormat::StlBinary, MeshFormat::StlAscii] {
        let back = roundtrip(&mesh, format);
        assert_eq!(back.positions.len(), mesh.positions.len() - 1, "{format:?}");
        assert_eq!(back.triangles.len(), mesh.triangles.len() - 2, "{format:?}");
        assert!(back.is_closed_manifold(), "{format:?}");
    }
}

#[test]
fn format_from_extension() {
    use std::path::Path;
    assert_eq!(MeshFormat::from_path(Path::new("a.GLB"), false).unwrap(), MeshFormat::Glb);
    assert_eq!(MeshFormat::from_path(Path::new("a.stl"), true).unwrap(), MeshFormat::StlAscii);
    assert_eq!(MeshFormat::from_path(Path::new("a.ply"), false).unwrap(), MeshFormat::PlyBinary);
    assert!(MeshFormat::from_path(Path::new("a.fbx"), false).is_err());
    assert!(MeshFormat::from_path(Path::new("noext"), false).is_err());
}

#[test]
fn malformed_input_is_an_error_not_a_panic() {
    let mesh = sample();
    let mut glb = Vec::new();
    write_mesh(&mut glb, &mesh, MeshFormat::Glb).unwrap();
    for cut in [0, 7, 12, 30, glb.len() / 2, glb.len() - 1] {
        let r = read_mesh(&mut Cursor::new(glb[..cut].to_vec()), MeshFormat::Glb);
        assert!(matches!(r, Err(IoError::Malformed { .. })), "cut at {cut}");
    }
    let bad_obj = b"v 0 0 0\nv 1 0 0\nf 1 2 9\n".to_vec();
    assert!(read_mesh(&mut Cursor::new(bad_obj), MeshFormat::Obj).is_err());
    let nan_obj = b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec();
    assert!(read_mesh(&mut Cursor::new(nan_obj), MeshFormat::Obj).is_err());
    let bad_ply = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n".to_vec();
    assert!(read_mesh(&mut Cursor::new(bad_ply), MeshFormat::PlyAscii).is_err());
    let ply_bad_index = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n".to_vec();
    assert!(read_mesh(&mut Cursor::new(ply_bad_index), MeshFormat::PlyAscii).is_err());
    assert!(read_mesh(&mut Cursor::new(b"solid x\nfacet normal".to_vec()), MeshFormat::StlAscii).is_err());
    let empty = TriMesh::default();
    assert!(write_mesh(&mut Vec::new(), &empty, MeshFormat::Glb).is_err());
}

#[test]
fn svg_and_csv_are_well_formed() {
    use supershape::Curve2;
    let s = supershape::Superformula::simple(7.0 / 6.0, 0.3, 0.3, 0.3).unwrap();
    let pts: Vec<_> = s.even_parameters(2000).into_iter().map(|t| s.point(t)).collect();
    let mut svg = Vec::new();
    supershape_io::write_svg(&mut svg, &pts, true).unwrap();
    let text = String::from_utf8(svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let path = doc.descendants().find(|n| n.has_tag_name("path")).unwrap();
    let d = path.attribute("d").unwrap();
    assert_eq!(d.matches('L').count(), pts.len() - 1);
    assert!(d.ends_with('Z'));
    let mut csv = Vec::new();
    supershape_io::write_csv(&mut csv, &pts).unwrap();
    let text = String::from_utf8(csv).unwrap();
    let parsed: Vec<(f64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let (x, y) = l.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect();
    assert!(parsed.iter().zip(&pts).all(|(a, p)| a.0 == p.x && a.1 == p.y));
    assert!(supershape_io::write_svg(&mut Vec::new(), &[pts[0]], false).is_err());
}
