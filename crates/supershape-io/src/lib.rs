//! # supershape-io
//!
//! Writers (and, for round trips and later input, readers) of the formats supershape meshes
//! and curves travel in: OBJ, STL (binary and ASCII), PLY (ASCII and binary little-endian),
//! glTF 2.0 binary (GLB), and SVG / CSV polylines for 2D curves.
//!
//! STL goes through `stl_io`, OBJ is read with `tobj`; OBJ writing, GLB and SVG are small
//! enough to write by hand (GLB: a JSON chunk and a binary chunk), and PLY and PCD are read
//! and written directly, streaming (`ply.rs` says why).

mod cloud;
mod curve;
mod gltf;
mod json;
mod obj;
mod outline;
mod ply;
mod stl;
mod svg;

pub use cloud::{
    read_points, read_points_at_most, read_points_from, read_surface, read_surface_at_most, surface_sample_count, write_points, MeshPoints,
    Surface,
};
pub use curve::{write_csv, write_svg};
pub use gltf::{read_glb, read_gltf, write_glb, GlbNode};
pub use json::{BatchEntry, DeformationEntry, FitDocument, SuperquadricEntry};
pub use outline::{parse_points, parse_svg, parse_svg_all, read_outline, read_outline_from, read_outlines, trace_silhouette, OutlineInput};
pub use svg::{parse_svg_outlines, SvgOutlines, SvgShape};

use std::io::{BufRead, Read, Seek, Write};
use std::path::Path;
use supershape::mesh::TriMesh;

/// Errors of reading and writing.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// An I/O error from the reader or writer.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The data is not valid in its format.
    #[error("malformed {format} data: {reason}")]
    Malformed {
        /// The format being read.
        format: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A file extension or format that is not supported here.
    #[error("unsupported format: {0}")]
    Unsupported(String),
}

impl IoError {
    /// The reason is kept to one line of at most 160 characters (a reader may quote the input).
    pub(crate) fn malformed(format: &'static str, reason: impl Into<String>) -> Self {
        IoError::Malformed { format, reason: supershape::shorten(&supershape::one_line(&reason.into()), 160) }
    }
}

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront OBJ with vertex normals.
    Obj,
    /// Binary STL (per-face normals).
    StlBinary,
    /// ASCII STL.
    StlAscii,
    /// ASCII PLY with normals.
    PlyAscii,
    /// Binary little-endian PLY with normals.
    PlyBinary,
    /// glTF 2.0 binary container.
    Glb,
}

impl MeshFormat {
    /// The format named by a path's extension (`.obj`, `.stl`, `.ply`, `.glb`); `ascii` selects
    /// the text variant of STL and PLY.
    pub fn from_path(path: &Path, ascii: bool) -> Result<Self, IoError> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match (ext.as_deref(), ascii) {
            (Some("obj"), _) => Ok(MeshFormat::Obj),
            (Some("stl"), false) => Ok(MeshFormat::StlBinary),
            (Some("stl"), true) => Ok(MeshFormat::StlAscii),
            (Some("ply"), false) => Ok(MeshFormat::PlyBinary),
            (Some("ply"), true) => Ok(MeshFormat::PlyAscii),
            (Some("glb"), _) => Ok(MeshFormat::Glb),
            _ => Err(IoError::Unsupported(format!("{}: expected a .obj, .stl, .ply or .glb file", path.display()))),
        }
    }
}

/// Writes `mesh` in `format`.
pub fn write_mesh<W: Write>(out: &mut W, mesh: &TriMesh, format: MeshFormat) -> Result<(), IoError> {
    match format {
        MeshFormat::Obj => obj::write(out, mesh),
        MeshFormat::StlBinary => stl::write_binary(out, mesh),
        MeshFormat::StlAscii => stl::write_ascii(out, mesh),
        MeshFormat::PlyAscii => ply::write(out, mesh, None, false),
        MeshFormat::PlyBinary => ply::write(out, mesh, None, true),
        MeshFormat::Glb => write_glb(out, &[GlbNode { name: "supershape", mesh, color: [0.8, 0.55, 0.25, 1.0], vertex_colors: None }]),
    }
}

/// Reads a mesh in `format`. STL vertices are merged by exact position (STL stores triangles
/// only) and the triangles left with a repeated corner, which have no area, dropped; its
/// normals are recomputed from the faces.
pub fn read_mesh<R: Read + Seek + BufRead>(input: &mut R, format: MeshFormat) -> Result<TriMesh, IoError> {
    match format {
        MeshFormat::Obj => obj::read(input),
        MeshFormat::StlBinary | MeshFormat::StlAscii => stl::read(input),
        MeshFormat::PlyAscii | MeshFormat::PlyBinary => ply::read(input),
        MeshFormat::Glb => {
            let mut bytes = Vec::new();
            input.read_to_end(&mut bytes)?;
            read_glb(&bytes)
        }
    }
}

/// Writes `mesh` to `path`, the format from its extension.
pub fn save_mesh(path: &Path, mesh: &TriMesh, ascii: bool) -> Result<(), IoError> {
    let format = MeshFormat::from_path(path, ascii)?;
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    write_mesh(&mut out, mesh, format)?;
    out.flush()?;
    Ok(())
}

/// Writes a mesh with a linear RGB colour (0–1) per vertex — a stress or error field — as PLY
/// (`red`, `green`, `blue` bytes; binary unless `ascii`) or GLB (`COLOR_0`), chosen by the
/// extension.
pub fn save_colored_mesh(path: &Path, mesh: &TriMesh, colors: &[[f32; 3]], ascii: bool) -> Result<(), IoError> {
    if colors.len() != mesh.positions.len() {
        return Err(IoError::Unsupported(format!("{} colours for {} vertices", colors.len(), mesh.positions.len())));
    }
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    match MeshFormat::from_path(path, ascii)? {
        MeshFormat::PlyAscii => ply::write(&mut out, mesh, Some(colors), false)?,
        MeshFormat::PlyBinary => ply::write(&mut out, mesh, Some(colors), true)?,
        MeshFormat::Glb => write_glb(&mut out, &[GlbNode { name: "field", mesh, color: [1.0; 4], vertex_colors: Some(colors) }])?,
        _ => return Err(IoError::Unsupported(format!("{}: per-vertex colours need .ply or .glb", path.display()))),
    }
    out.flush()?;
    Ok(())
}

/// Checks what a reader produced (finite coordinates, indices in range) and fills in vertex
/// normals from the faces when the file had none.
pub(crate) fn validated(mut mesh: TriMesh, format: &'static str) -> Result<TriMesh, IoError> {
    if let Some(i) = mesh.positions.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
        return Err(IoError::malformed(format, format!("vertex {i} is not finite")));
    }
    let n = mesh.positions.len() as u64;
    if let Some(i) = mesh.triangles.iter().position(|t| t.iter().any(|&i| u64::from(i) >= n)) {
        return Err(IoError::malformed(format, format!("face {i} refers past the {n} vertices")));
    }
    if mesh.normals.len() != mesh.positions.len() {
        mesh = TriMesh::from_faces(mesh.positions, mesh.triangles);
    }
    Ok(mesh)
}
