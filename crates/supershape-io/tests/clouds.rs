//! Point-cloud readers on small files written here: every PCD encoding, PLY encodings and
//! types, XYZ/CSV, OFF, meshes, and bad files.

use nalgebra::Point3;
use std::path::PathBuf;
use supershape_io::{
    read_points, read_points_at_most, read_points_from, read_surface, read_surface_at_most, write_points, MeshPoints, Surface,
};

fn dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("clouds");
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir().join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn cloud() -> Vec<Point3<f64>> {
    (0..37).map(|i| Point3::new(i as f64 * 0.5, (i as f64).sin(), -(i as f64) / 3.0)).collect()
}

fn close(a: &[Point3<f64>], b: &[Point3<f64>], tol: f64) {
    assert_eq!(a.len(), b.len());
    for (p, q) in a.iter().zip(b) {
        assert!((p - q).norm() <= tol, "{p} vs {q}");
    }
}

fn pcd_header(fields: &str, size: &str, kind: &str, n: usize, width: usize, height: usize, data: &str) -> String {
    format!("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS {fields}\nSIZE {size}\nTYPE {kind}\nCOUNT 1 1 1 1\nWIDTH {width}\nHEIGHT {height}\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {data}\n")
}

/// LZF "compression" with literal runs only (a valid LZF stream).
fn lzf_literals(data: &[u8]) -> Vec<u8> {
    data.chunks(32).flat_map(|c| std::iter::once((c.len() - 1) as u8).chain(c.iter().copied())).collect()
}

#[test]
fn pcd_ascii_binary_and_compressed_with_extra_fields_and_nans() {
    let pts = cloud();
    let n = pts.len() + 1; // one NaN point, as in an organised cloud
    let mut with_nan: Vec<[f32; 4]> = pts.iter().map(|p| [p.x as f32, p.y as f32, p.z as f32, 7.0]).collect();
    with_nan.insert(3, [f32::NAN, f32::NAN, f32::NAN, 0.0]);
    let expected: Vec<Point3<f64>> = pts.iter().map(|p| Point3::new(p.x as f32 as f64, p.y as f32 as f64, p.z as f32 as f64)).collect();

    let mut ascii = pcd_header("x y z rgba", "4 4 4 4", "F F F F", n, n, 1, "ascii");
    for r in &with_nan {
        ascii += &format!("{} {} {} {}\n", r[0], r[1], r[2], r[3]);
    }
    close(&read_points(&write("a.pcd", ascii.as_bytes()), MeshPoints::Vertices).unwrap(), &expected, 1e-6);

    let mut binary = pcd_header("x y z rgba", "4 4 4 4", "F F F F", n, n, 1, "binary").into_bytes();
    for r in &with_nan {
        for v in r {
            binary.extend_from_slice(&v.to_le_bytes());
        }
    }
    close(&read_points(&write("b.pcd", &binary), MeshPoints::Vertices).unwrap(), &expected, 0.0);

    // binary_compressed: column-major fields, LZF, organised 2 × (n/2) is not required: HEIGHT 1.
    let mut columns = Vec::new();
    for k in 0..4 {
        for r in &with_nan {
            columns.extend_from_slice(&r[k].to_le_bytes());
        }
    }
    let packed = lzf_literals(&columns);
    let mut compressed = pcd_header("x y z rgba", "4 4 4 4", "F F F F", n, n, 1, "binary_compressed").into_bytes();
    compressed.extend_from_slice(&(packed.len() as u32).to_le_bytes());
    compressed.extend_from_slice(&(columns.len() as u32).to_le_bytes());
    compressed.extend_from_slice(&packed);
    close(&read_points(&write("c.pcd", &compressed), MeshPoints::Vertices).unwrap(), &expected, 0.0);

    // corrupt: truncated compressed data, wrong declared size
    assert!(read_points(&write("d.pcd", &compressed[..compressed.len() - 10]), MeshPoints::Vertices).is_err());
    let all_nan = pcd_header("x y z rgba", "4 4 4 4", "F F F F", 2, 2, 1, "ascii") + "nan nan nan 0\nnan nan nan 0\n";
    assert!(read_points(&write("e.pcd", all_nan.as_bytes()), MeshPoints::Vertices).is_err());
    assert!(read_points(&write("f.pcd", b"VERSION 0.7\nFIELDS a b\n"), MeshPoints::Vertices).is_err());
}

#[test]
fn ply_written_and_read_back_exactly_and_big_endian_floats() {
    let pts = cloud();
    for ascii in [false, true] {
        let p = dir().join(format!("w{ascii}.ply"));
        write_points(&p, &pts, ascii).unwrap();
        close(&read_points(&p, MeshPoints::Vertices).unwrap(), &pts, 0.0);
    }
    let mut be = format!("ply\nformat binary_big_endian 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nend_header\n", pts.len()).into_bytes();
    for p in &pts {
        for c in [p.x, p.y, p.z] {
            be.extend_from_slice(&(c as f32).to_be_bytes());
        }
        be.push(200);
    }
    let back = read_points(&write("be.ply", &be), MeshPoints::Vertices).unwrap();
    close(&back, &pts, 1e-6);
}

#[test]
fn text_clouds_and_meshes() {
    let pts = cloud();
    let p = dir().join("c.xyz");
    write_points(&p, &pts, false).unwrap();
    close(&read_points(&p, MeshPoints::Vertices).unwrap(), &pts, 0.0);
    let csv = "x,y,z\n1,2,3\n4,5,6\n# comment\n7, 8, 9\n";
    assert_eq!(read_points(&write("h.csv", csv.as_bytes()), MeshPoints::Vertices).unwrap().len(), 3);
    assert!(read_points(&write("bad.csv", b"1,2,3\n4,x,6\n"), MeshPoints::Vertices).is_err());
    let off = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";
    let off_path = write("q.off", off.as_bytes());
    assert_eq!(read_points(&off_path, MeshPoints::Vertices).unwrap().len(), 4);
    let sampled = read_points(&off_path, MeshPoints::Sample { count: 500, seed: 1 }).unwrap();
    assert_eq!(sampled.len(), 500);
    assert!(sampled.iter().all(|p| p.z == 0.0 && (0.0..=1.0).contains(&p.x) && (0.0..=1.0).contains(&p.y)));
    assert!(read_points(&write("bad.off", b"OFF\n3 1 0\n0 0 0\n"), MeshPoints::Vertices).is_err());
    assert!(read_points(&write("x.las", b"LASF"), MeshPoints::Vertices).is_err());
    assert!(read_points(&dir().join("missing.ply"), MeshPoints::Vertices).is_err());
    assert!(read_points(&write("empty.xyz", b""), MeshPoints::Vertices).is_err());
}

/// Every reader's error is one line of at most 200 characters, whatever the file holds: long
/// numbers, long garbage tokens and binary noise are quoted in short form or not at all.
#[test]
fn reader_errors_are_one_short_line() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let huge = format!("1{}", "0".repeat(400));
    let tiny = format!("0.{}1", "0".repeat(300));
    let samples: Vec<(&str, String)> = vec![
        ("ply", format!("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 {huge}\n1 1 1\n")),
        ("ply", format!("ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\nproperty double z\nend_header\n{tiny} {} 0\n", "z".repeat(5000))),
        ("xyz", format!("0 0 0\n1 2 {}\n", "x".repeat(5000))),
        ("off", format!("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 {huge}\n")),
        ("pcd", format!("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {huge}\nHEIGHT 1\nPOINTS 1\nDATA ascii\n0 0 0\n")),
    ];
    let mut checked = 0;
    for (ext, text) in &samples {
        for round in 0..200 {
            let mut bytes = text.clone().into_bytes();
            if round > 0 {
                for _ in 0..rng.random_range(1..8) {
                    let i = rng.random_range(0..bytes.len());
                    bytes[i] = rng.random();
                }
            }
            if let Err(e) = read_points_from(&bytes, ext, "mutated", MeshPoints::Vertices) {
                let message = e.to_string();
                assert!(
                    message.chars().count() <= 200 && !message.contains('\n'),
                    "{ext}: {} characters: {message:.300}",
                    message.chars().count()
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 500, "only {checked} errors seen");
}

#[test]
fn ply_with_other_elements_lists_and_quads() {
    // An element before the vertices (skipped), a list property among the vertex's, a quad
    // (fan-triangulated), and a trailing element after the faces.
    let text = "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nelement camera 1\r\nproperty float f\r\nproperty list uchar float k\r\n\
                element vertex 4\r\nproperty double x\r\nproperty double y\r\nproperty list uchar int tags\r\nproperty double z\r\n\
                element face 1\r\nproperty uchar flags\r\nproperty list uchar uint vertex_index\r\nelement edge 1\r\nproperty int a\r\nend_header\r\n\
                2.5 2 0.1 0.2\r\n0 0 0 0\r\n1 0 2 7 7 0\r\n1 1 1 9 0\r\n0 1 0 0\r\n1 4 0 1 2 3\r\n0\r\n";
    let path = write("lists.ply", text.as_bytes());
    let points = read_points(&path, MeshPoints::Vertices).unwrap();
    close(&points, &[Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(1.0, 1.0, 0.0), Point3::new(0.0, 1.0, 0.0)], 0.0);
    let Surface::Mesh(mesh) = read_surface(&path).unwrap() else { panic!("a mesh") };
    assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    // A mesh is read whole even when a cloud would be thinned.
    let Surface::Mesh(whole) = read_surface_at_most(&path, Some(2)).unwrap() else { panic!("a mesh") };
    assert_eq!(whole, mesh);
    // The same file with one value missing from a vertex row is an error naming it.
    let broken = text.replace("1 1 1 9 0\r\n", "1 1 1 9\r\n");
    let e = read_points(&write("broken.ply", broken.as_bytes()), MeshPoints::Vertices).unwrap_err().to_string();
    assert!(e.contains("vertex"), "{e}");
}

#[test]
fn large_clouds_are_thinned_while_reading() {
    let pts: Vec<Point3<f64>> = (0..1000).map(|i| Point3::new(i as f64, 0.5 * i as f64, 1.0)).collect();
    for name in ["thin.ply", "thin.pcd", "thin.xyz"] {
        for ascii in [false, true] {
            let p = dir().join(format!("{ascii}{name}"));
            write_points(&p, &pts, ascii).unwrap();
            close(&read_points(&p, MeshPoints::Vertices).unwrap(), &pts, 0.0);
            // Every 4th point: ⌈1000/300⌉ = 4.
            let thinned = read_points_at_most(&p, MeshPoints::Vertices, Some(300)).unwrap();
            let every_fourth: Vec<Point3<f64>> = pts.iter().step_by(4).copied().collect();
            close(&thinned, &every_fourth, 0.0);
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 300, ..Default::default() })]
    /// Truncated and corrupted PLY and PCD files (binary and ASCII) are errors or clouds, never a
    /// panic or an allocation of what a corrupt header claims.
    #[test]
    fn mutated_ply_and_pcd_never_panic(cut in 0usize..2000, flips in proptest::collection::vec((0usize..2000, 0u8..=255), 0..6), which in 0usize..4) {
        let pts: Vec<Point3<f64>> = (0..40).map(|i| Point3::new(i as f64, 1.0, -2.0)).collect();
        let (name, ascii) = [("m.ply", false), ("m.ply", true), ("m.pcd", false), ("m.pcd", true)][which];
        let p = dir().join(format!("{which}{name}"));
        write_points(&p, &pts, ascii).unwrap();
        let mut bytes = std::fs::read(&p).unwrap();
        for (at, value) in flips {
            let n = bytes.len();
            bytes[at % n] = value;
        }
        bytes.truncate(cut.max(1).min(bytes.len()));
        let _ = read_points_from(&bytes, &name[2..], "mutated", MeshPoints::Vertices);
        let _ = read_points_from(&bytes, &name[2..], "mutated", MeshPoints::Sample { count: 10, seed: 1 });
    }
}
