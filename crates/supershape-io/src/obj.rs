//! Wavefront OBJ: positions and normals written with round-trip precision (`{}` prints the
//! shortest decimal that reads back to the same f64), faces as `f v//vn`.

use crate::{validated, IoError};
use nalgebra::{Point3, Vector3};
use std::io::{BufRead, Write};
use supershape::mesh::TriMesh;

pub(crate) fn write<W: Write>(out: &mut W, mesh: &TriMesh) -> Result<(), IoError> {
    let mut out = std::io::BufWriter::new(out);
    writeln!(out, "# supershape {} vertices, {} triangles", mesh.positions.len(), mesh.triangles.len())?;
    for p in &mesh.positions {
        writeln!(out, "v {} {} {}", p.x, p.y, p.z)?;
    }
    for n in &mesh.normals {
        writeln!(out, "vn {} {} {}", n.x, n.y, n.z)?;
    }
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| i + 1);
        writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}")?;
    }
    out.flush()?;
    Ok(())
}

pub(crate) fn read<R: BufRead>(input: &mut R) -> Result<TriMesh, IoError> {
    let options = tobj::LoadOptions { single_index: true, triangulate: true, ..Default::default() };
    let (models, _) = tobj::load_obj_buf(input, &options, |_| Err(tobj::LoadError::GenericFailure))
        .map_err(|e| IoError::malformed("OBJ", e.to_string()))?;
    let mut mesh = TriMesh::default();
    for model in models {
        let m = model.mesh;
        let base = mesh.positions.len() as u32;
        mesh.positions.extend(m.positions.chunks_exact(3).map(|c| Point3::new(c[0], c[1], c[2])));
        if m.normals.len() == m.positions.len() {
            mesh.normals.extend(m.normals.chunks_exact(3).map(|c| Vector3::new(c[0], c[1], c[2])));
        }
        mesh.triangles.extend(m.indices.chunks_exact(3).map(|c| [c[0] + base, c[1] + base, c[2] + base]));
    }
    validated(mesh, "OBJ")
}
