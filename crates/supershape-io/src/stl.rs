//! STL through `stl_io` (binary); ASCII STL is written here (stl_io writes binary only).

use crate::{validated, IoError};
use nalgebra::Point3;
use std::io::{Read, Seek, Write};
use stl_io::{Normal, Triangle, Vertex};
use supershape::mesh::TriMesh;

fn triangles(mesh: &TriMesh) -> impl ExactSizeIterator<Item = Triangle> + '_ {
    mesh.triangles.iter().map(|t| {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        let n = (b - a).cross(&(c - a)).try_normalize(0.0).unwrap_or_default();
        let v = |p: Point3<f64>| Vertex::new([p.x as f32, p.y as f32, p.z as f32]);
        Triangle { normal: Normal::new([n.x as f32, n.y as f32, n.z as f32]), vertices: [v(a), v(b), v(c)] }
    })
}

pub(crate) fn write_binary<W: Write>(out: &mut W, mesh: &TriMesh) -> Result<(), IoError> {
    stl_io::write_stl(out, triangles(mesh))?;
    Ok(())
}

pub(crate) fn write_ascii<W: Write>(out: &mut W, mesh: &TriMesh) -> Result<(), IoError> {
    let mut out = std::io::BufWriter::new(out);
    writeln!(out, "solid supershape")?;
    for t in triangles(mesh) {
        let [nx, ny, nz] = t.normal.0;
        writeln!(out, "  facet normal {nx:e} {ny:e} {nz:e}\n    outer loop")?;
        for v in t.vertices {
            let [x, y, z] = v.0;
            writeln!(out, "      vertex {x:e} {y:e} {z:e}")?;
        }
        writeln!(out, "    endloop\n  endfacet")?;
    }
    writeln!(out, "endsolid supershape")?;
    out.flush()?;
    Ok(())
}

pub(crate) fn read<R: Read + Seek>(input: &mut R) -> Result<TriMesh, IoError> {
    let indexed = stl_io::read_stl(input).map_err(|e| IoError::malformed("STL", e.to_string()))?;
    let mesh = TriMesh {
        positions: indexed.vertices.iter().map(|v| Point3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))).collect(),
        normals: Vec::new(),
        // Corners a hair apart in the writer's mesh (finer than f32) are one vertex here: their
        // triangles have no area, and dropping them is the edge collapse that keeps the surface
        // closed (an isosurface through a grid node makes such slivers).
        triangles: indexed.faces.iter().map(|f| f.vertices.map(|i| i as u32)).filter(|[a, b, c]| a != b && b != c && a != c).collect(),
    };
    validated(mesh, "STL")
}
