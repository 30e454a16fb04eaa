//! glTF 2.0 binary (GLB): one node and mesh per [`GlbNode`], f32 positions and unit normals,
//! u32 indices, a PBR material per node. Laid out as the glTF 2.0 specification requires
//! (§4.4 GLB: 12-byte header, JSON chunk padded with spaces, BIN chunk padded with zeros, 4-byte
//! alignment; POSITION accessors carry exact min/max), so the Khronos glTF-Validator accepts it.

use crate::IoError;
use bytemuck::cast_slice;
use nalgebra::{Point3, Vector3};
use serde_json::json;
use std::io::Write;
use supershape::mesh::TriMesh;

const MAGIC: u32 = 0x4654_6C67; // "glTF"
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;
const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// One named, coloured mesh of a GLB scene.
#[derive(Clone, Copy, Debug)]
pub struct GlbNode<'a> {
    /// Node and mesh name.
    pub name: &'a str,
    /// The mesh.
    pub mesh: &'a TriMesh,
    /// Linear RGBA base colour.
    pub color: [f32; 4],
    /// Per-vertex linear RGB colours (COLOR_0), multiplying the base colour.
    pub vertex_colors: Option<&'a [[f32; 3]]>,
}

/// Writes the nodes as one GLB scene.
pub fn write_glb<W: Write>(out: &mut W, nodes: &[GlbNode]) -> Result<(), IoError> {
    let mut bin: Vec<u8> = Vec::new();
    let (mut views, mut accessors, mut meshes, mut materials, mut scene_nodes) = (vec![], vec![], vec![], vec![], vec![]);
    let mut push_view = |bin: &mut Vec<u8>, bytes: &[u8], target: u32| -> usize {
        let offset = bin.len();
        bin.extend_from_slice(bytes);
        bin.resize(bin.len().next_multiple_of(4), 0);
        views.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len(), "target": target}));
        views.len() - 1
    };
    for (i, node) in nodes.iter().enumerate() {
        let mesh = node.mesh;
        if mesh.positions.is_empty() || mesh.triangles.is_empty() {
            return Err(IoError::Unsupported(format!("node {:?} has an empty mesh; glTF needs at least one triangle", node.name)));
        }
        let positions: Vec<[f32; 3]> = mesh.positions.iter().map(|p| [p.x as f32, p.y as f32, p.z as f32]).collect();
        let normals: Vec<[f32; 3]> = mesh
            .normals
            .iter()
            .map(|n| {
                let v = Vector3::new(n.x as f32, n.y as f32, n.z as f32);
                let v = v.try_normalize(0.0).unwrap_or(Vector3::z());
                [v.x, v.y, v.z]
            })
            .collect();
        if normals.len() != positions.len() {
            return Err(IoError::Unsupported(format!("node {:?}: {} normals for {} vertices", node.name, normals.len(), positions.len())));
        }
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        for p in &positions {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let indices: Vec<u32> = mesh.triangles.iter().flatten().copied().collect();
        let pv = push_view(&mut bin, cast_slice(&positions), ARRAY_BUFFER);
        let nv = push_view(&mut bin, cast_slice(&normals), ARRAY_BUFFER);
        let iv = push_view(&mut bin, cast_slice(&indices), ELEMENT_ARRAY_BUFFER);
        let base = accessors.len();
        accessors.push(json!({"bufferView": pv, "componentType": FLOAT, "count": positions.len(), "type": "VEC3", "min": lo, "max": hi}));
        accessors.push(json!({"bufferView": nv, "componentType": FLOAT, "count": normals.len(), "type": "VEC3"}));
        accessors.push(json!({"bufferView": iv, "componentType": UNSIGNED_INT, "count": indices.len(), "type": "SCALAR"}));
        let mut attributes = json!({"POSITION": base, "NORMAL": base + 1});
        if let Some(colors) = node.vertex_colors {
            if colors.len() != positions.len() {
                return Err(IoError::Unsupported(format!(
                    "node {:?}: {} colours for {} vertices",
                    node.name,
                    colors.len(),
                    positions.len()
                )));
            }
            let cv = push_view(&mut bin, cast_slice(colors), ARRAY_BUFFER);
            attributes["COLOR_0"] = json!(accessors.len());
            accessors.push(json!({"bufferView": cv, "componentType": FLOAT, "count": colors.len(), "type": "VEC3"}));
        }
        materials.push(json!({"name": node.name, "pbrMetallicRoughness": {"baseColorFactor": node.color, "metallicFactor": 0.1, "roughnessFactor": 0.6}}));
        meshes.push(json!({"name": node.name, "primitives": [{"attributes": attributes, "indices": base + 2, "material": i, "mode": 4}]}));
        scene_nodes.push(json!({"name": node.name, "mesh": i}));
    }
    let doc = json!({
        "asset": {"version": "2.0", "generator": concat!("supershape ", env!("CARGO_PKG_VERSION"))},
        "scene": 0,
        "scenes": [{"nodes": (0..nodes.len()).collect::<Vec<_>>()}],
        "nodes": scene_nodes,
        "meshes": meshes,
        "materials": materials,
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": bin.len()}],
    });
    let mut text = serde_json::to_vec(&doc).map_err(|e| IoError::malformed("glTF", e.to_string()))?;
    text.resize(text.len().next_multiple_of(4), b' ');
    let total = 12 + 8 + text.len() + 8 + bin.len();
    let total = u32::try_from(total).map_err(|_| IoError::Unsupported("GLB larger than 4 GiB".into()))?;
    let mut out = std::io::BufWriter::new(out);
    for word in [MAGIC, 2, total, text.len() as u32, CHUNK_JSON] {
        out.write_all(&word.to_le_bytes())?;
    }
    out.write_all(&text)?;
    for word in [bin.len() as u32, CHUNK_BIN] {
        out.write_all(&word.to_le_bytes())?;
    }
    out.write_all(&bin)?;
    out.flush()?;
    Ok(())
}

/// Reads every triangle mesh of a GLB (glTF 2.0 binary) into one mesh, each placed by its
/// node's world transform (the default scene's nodes, or every scene's when none is default;
/// meshes no node uses are left out). Triangle lists, strips and fans; non-indexed primitives;
/// point and line primitives skipped. Parsed by the `gltf` crate; the accessors are checked
/// against their buffers here first, since its reader indexes them unchecked.
pub fn read_glb(bytes: &[u8]) -> Result<TriMesh, IoError> {
    read_gltf(bytes, None)
}

/// [`read_glb`] of a `.glb` or a `.gltf` (JSON) file's bytes: buffers from the BIN chunk,
/// `data:` URIs (base64), or files relative to `folder` (none: external buffers are an error).
pub fn read_gltf(bytes: &[u8], folder: Option<&std::path::Path>) -> Result<TriMesh, IoError> {
    use ::gltf::buffer::Source;
    use base64::Engine as _;
    let bad = |reason: String| IoError::malformed("glTF", reason);
    let document = ::gltf::Gltf::from_slice(bytes).map_err(|e| bad(e.to_string()))?;
    let mut buffers = Vec::new();
    for buffer in document.buffers() {
        let data = match buffer.source() {
            Source::Bin => document.blob.clone().ok_or_else(|| bad("a buffer refers to a missing BIN chunk".into()))?,
            Source::Uri(uri) if uri.starts_with("data:") => {
                let payload = uri.split_once(";base64,").map(|(_, p)| p).ok_or_else(|| bad("a data URI that is not base64".into()))?;
                base64::engine::general_purpose::STANDARD.decode(payload).map_err(|e| bad(format!("a data URI: {e}")))?
            }
            Source::Uri(uri) => match folder {
                Some(folder) => std::fs::read(folder.join(uri)).map_err(|e| bad(format!("buffer {uri}: {e}")))?,
                None => return Err(bad(format!("buffer {uri} is an external file"))),
            },
        };
        if data.len() < buffer.length() {
            return Err(bad(format!("buffer {} holds {} bytes of the {} declared", buffer.index(), data.len(), buffer.length())));
        }
        buffers.push(data);
    }
    let roots: Vec<::gltf::Node> = match document.default_scene() {
        Some(scene) => scene.nodes().collect(),
        None => document.scenes().flat_map(|s| s.nodes()).collect(),
    };
    let mut mesh = TriMesh::default();
    // Depth-first with each node's world matrix; a node graph that is not a tree is refused.
    let mut stack: Vec<(::gltf::Node, nalgebra::Matrix4<f64>, usize)> =
        roots.into_iter().map(|n| (n, nalgebra::Matrix4::identity(), 0)).collect();
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > 64 {
            return Err(bad("nodes nested deeper than 64 (a cycle?)".into()));
        }
        let local = nalgebra::Matrix4::from_fn(|r, c| f64::from(node.transform().matrix()[c][r]));
        let world = parent * local;
        if let Some(m) = node.mesh() {
            for primitive in m.primitives() {
                append_primitive(&mut mesh, &primitive, &buffers, &world)?;
            }
        }
        stack.extend(node.children().map(|c| (c, world, depth + 1)));
    }
    if mesh.triangles.is_empty() {
        return Err(bad("no triangle mesh in the scene".into()));
    }
    // The file's normals when every primitive has them, else normals from the faces.
    if mesh.normals.len() != mesh.positions.len() {
        mesh.normals.clear();
    }
    crate::validated(mesh, "glTF")
}

/// Whether `accessor` lies inside its buffer view and the view inside its buffer (sparse
/// accessors and accessors without a view are refused).
fn check_accessor(accessor: &::gltf::Accessor, buffers: &[Vec<u8>]) -> Result<(), IoError> {
    let bad = |reason: &str| IoError::malformed("glTF", format!("accessor {}: {reason}", accessor.index()));
    if accessor.sparse().is_some() {
        return Err(bad("sparse accessors are not supported"));
    }
    let view = accessor.view().ok_or_else(|| bad("no buffer view"))?;
    let element = accessor.size();
    let stride = view.stride().unwrap_or(element);
    let end = match accessor.count() {
        0 => Some(accessor.offset()),
        n => (n - 1).checked_mul(stride).and_then(|s| s.checked_add(accessor.offset() + element)),
    };
    if end.is_none_or(|e| e > view.length()) || stride < element {
        return Err(bad("outside its buffer view"));
    }
    let data = &buffers[view.buffer().index()];
    if view.offset().checked_add(view.length()).is_none_or(|e| e > data.len()) {
        return Err(bad("its buffer view is outside the buffer"));
    }
    Ok(())
}

fn append_primitive(
    mesh: &mut TriMesh,
    primitive: &::gltf::Primitive,
    buffers: &[Vec<u8>],
    world: &nalgebra::Matrix4<f64>,
) -> Result<(), IoError> {
    use ::gltf::mesh::Mode;
    let Some(positions) = primitive.get(&::gltf::Semantic::Positions) else { return Ok(()) };
    check_accessor(&positions, buffers)?;
    if positions.data_type() != ::gltf::accessor::DataType::F32 || positions.dimensions() != ::gltf::accessor::Dimensions::Vec3 {
        return Err(IoError::malformed("glTF", "POSITION must be float VEC3"));
    }
    if let Some(indices) = primitive.indices() {
        check_accessor(&indices, buffers)?;
    }
    let reader = primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let base = mesh.positions.len();
    let Some(read) = reader.read_positions() else { return Ok(()) };
    // A projective node matrix (w ≠ 1) is applied as such; w = 0 gives a non-finite vertex,
    // refused with the others.
    let nowhere = Point3::new(f64::NAN, 0.0, 0.0);
    mesh.positions.extend(
        read.map(|p| {
            Point3::from_homogeneous(world * nalgebra::Vector4::new(p[0].into(), p[1].into(), p[2].into(), 1.0)).unwrap_or(nowhere)
        }),
    );
    let count = mesh.positions.len() - base;
    // Normals turn by the inverse transpose of the node's linear part.
    let normal_matrix = world.fixed_view::<3, 3>(0, 0).try_inverse().map(|m| m.transpose());
    match (primitive.get(&::gltf::Semantic::Normals), normal_matrix) {
        (Some(normals), Some(turn)) if mesh.normals.len() == base && normals.count() == count => {
            check_accessor(&normals, buffers)?;
            if let Some(read) = reader.read_normals() {
                mesh.normals.extend(read.map(|n| {
                    (turn * Vector3::new(n[0].into(), n[1].into(), n[2].into())).try_normalize(0.0).unwrap_or_else(Vector3::zeros)
                }));
            }
        }
        _ => mesh.normals.clear(),
    }
    let indices: Vec<usize> = match reader.read_indices() {
        Some(read) => read.into_u32().map(|i| i as usize).collect(),
        None => (0..count).collect(),
    };
    if let Some(&i) = indices.iter().find(|&&i| i >= count) {
        return Err(IoError::malformed("glTF", format!("index {i} past the primitive's {count} vertices")));
    }
    let corner = |i: usize| (base + indices[i]) as u32;
    match primitive.mode() {
        Mode::Triangles => mesh.triangles.extend((0..indices.len() / 3).map(|t| [corner(3 * t), corner(3 * t + 1), corner(3 * t + 2)])),
        // Every other strip triangle is wound the other way: swap two corners to keep the orientation.
        Mode::TriangleStrip => mesh.triangles.extend((2..indices.len()).map(|k| {
            if k % 2 == 0 {
                [corner(k - 2), corner(k - 1), corner(k)]
            } else {
                [corner(k - 1), corner(k - 2), corner(k)]
            }
        })),
        Mode::TriangleFan => mesh.triangles.extend((2..indices.len()).map(|k| [corner(0), corner(k - 1), corner(k)])),
        Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip => {}
    }
    Ok(())
}
