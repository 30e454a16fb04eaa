//! Reading and writing large clouds and meshes (issue 15 targets: a million points read in
//! ≤ 50 ms, written as fast; issue 46: a 1 M-triangle mesh sampled as a surface in ≤ 50 ms).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::Point3;
use std::hint::black_box;
use std::io::Write;
use supershape::mesh::MeshOptions;
use supershape_io::{read_points, save_mesh, write_points, MeshPoints};

const POINTS: usize = 1_000_000;

/// A million float32 points as binary PLY and binary PCD, the layout scanners write.
fn float_clouds(dir: &std::path::Path) -> [std::path::PathBuf; 2] {
    let bytes: Vec<u8> = (0..POINTS)
        .flat_map(|i| {
            let t = i as f32 * 1e-3;
            [t.sin(), t.cos(), (0.37 * t).sin()]
        })
        .flat_map(f32::to_le_bytes)
        .collect();
    let ply = dir.join("cloud.ply");
    let mut f = std::fs::File::create(&ply).unwrap();
    write!(
        f,
        "ply\nformat binary_little_endian 1.0\nelement vertex {POINTS}\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
    )
    .unwrap();
    f.write_all(&bytes).unwrap();
    let pcd = dir.join("cloud.pcd");
    let mut f = std::fs::File::create(&pcd).unwrap();
    write!(f, "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {POINTS}\nHEIGHT 1\nPOINTS {POINTS}\nDATA binary\n")
        .unwrap();
    f.write_all(&bytes).unwrap();
    [ply, pcd]
}

fn clouds(c: &mut Criterion) {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("io-bench");
    std::fs::create_dir_all(&dir).unwrap();
    let [ply, pcd] = float_clouds(&dir);
    let mut group = c.benchmark_group("cloud_io");
    group.sample_size(10);
    group.throughput(Throughput::Elements(POINTS as u64));
    group.bench_function("read_binary_ply_1m_float_points", |b| b.iter(|| read_points(black_box(&ply), MeshPoints::Vertices).unwrap()));
    group.bench_function("read_binary_pcd_1m_float_points", |b| b.iter(|| read_points(black_box(&pcd), MeshPoints::Vertices).unwrap()));
    let points: Vec<Point3<f64>> = read_points(&ply, MeshPoints::Vertices).unwrap();
    let out_ply = dir.join("out.ply");
    let out_pcd = dir.join("out.pcd");
    group.bench_function("write_binary_ply_1m_points", |b| b.iter(|| write_points(&out_ply, black_box(&points), false).unwrap()));
    group.bench_function("write_binary_pcd_1m_points", |b| b.iter(|| write_points(&out_pcd, black_box(&points), false).unwrap()));
    group.finish();

    // A 500 000-vertex mesh, as the issue measured the old writer on.
    let mesh = supershape::Superellipsoid::new(0.5, 1.0, [1.0, 2.0, 3.0]).unwrap().mesh(&MeshOptions::with_resolution(810)).unwrap();
    let mut group = c.benchmark_group("mesh_io");
    group.sample_size(10);
    group.throughput(Throughput::Elements(mesh.positions.len() as u64));
    let mesh_ply = dir.join("mesh.ply");
    let mesh_stl = dir.join("mesh.stl");
    group.bench_function(format!("write_binary_ply_{}k_vertex_mesh", mesh.positions.len() / 1000), |b| {
        b.iter(|| save_mesh(&mesh_ply, black_box(&mesh), false).unwrap())
    });
    group.bench_function(format!("write_binary_stl_{}k_vertex_mesh", mesh.positions.len() / 1000), |b| {
        b.iter(|| save_mesh(&mesh_stl, black_box(&mesh), false).unwrap())
    });
    group.bench_function(format!("read_binary_ply_{}k_vertex_mesh", mesh.positions.len() / 1000), |b| {
        b.iter(|| supershape_io::read_surface(black_box(&mesh_ply)).unwrap())
    });
    // A mesh taken as data is its surface (issue 46: a 1 M-triangle mesh sampled in ≤ 50 ms):
    // the default count, 200 000 area-uniform points, and the whole read of the file.
    let triangles = mesh.triangles.len() / 1000;
    group.bench_function(format!("sample_{triangles}k_triangle_mesh_surface"), |b| {
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1);
        b.iter(|| {
            supershape::sample::mesh_surface_samples_stratified(black_box(&mesh), supershape_io::surface_sample_count(&mesh), &mut rng)
                .unwrap()
        })
    });
    group.bench_function(format!("read_binary_ply_{triangles}k_triangle_mesh_as_surface_points"), |b| {
        b.iter(|| read_points(black_box(&mesh_ply), MeshPoints::default()).unwrap())
    });
    group.finish();
    std::fs::remove_dir_all(&dir).ok();
}

criterion_group!(benches, clouds);
criterion_main!(benches);
