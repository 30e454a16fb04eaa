//! Point clouds in: PLY (ASCII, binary little/big endian, float/double; extra properties
//! ignored), PCD (ascii, binary, binary_compressed; NaN points of organised clouds dropped;
//! extra fields ignored), XYZ/CSV/TXT/PTS (whitespace or comma separated), and meshes
//! (OBJ, STL, OFF, PLY with faces, glTF/GLB) as area-uniform samples of their surface — a CAD
//! mesh has vertices only where the surface bends, none on its flat faces — or, when asked, as
//! their vertices.

use crate::ply::ReadPlan;
use crate::IoError;
use nalgebra::Point3;
use std::fs::File;
use std::io::{BufRead, BufReader, Cursor, Read};
use std::path::Path;
use supershape::mesh::TriMesh;

/// What a point-cloud or mesh file holds.
#[derive(Clone, Debug, PartialEq)]
pub enum Surface {
    /// A point cloud (finite points only).
    Points(Vec<Point3<f64>>),
    /// A triangle mesh (OBJ, STL, OFF, or PLY with faces).
    Mesh(TriMesh),
}

/// Reads `path` as a mesh if its format has faces and it has triangles, else as a point cloud
/// (see [`read_points`]).
pub fn read_surface(path: &Path) -> Result<Surface, IoError> {
    read_surface_at_most(path, None)
}

/// [`read_surface`] keeping at most `max_points` points of a cloud (see
/// [`read_points_at_most`]); meshes are read whole.
pub fn read_surface_at_most(path: &Path, max_points: Option<usize>) -> Result<Surface, IoError> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).unwrap_or_default();
    let mesh = match ext.as_str() {
        "ply" => {
            let data = crate::ply::read_data(&mut open(path)?, ReadPlan { faces: true, max_points })?;
            if data.triangles.is_empty() {
                return Ok(Surface::Points(finite(data.positions, &path.display().to_string())?));
            }
            Some(crate::validated(TriMesh { positions: data.positions, normals: data.normals, triangles: data.triangles }, "PLY")?)
        }
        "off" => Some(read_off(&std::fs::read(path)?)?),
        "glb" | "gltf" => Some(crate::read_gltf(&std::fs::read(path)?, path.parent())?),
        "obj" | "stl" => {
            let format = crate::MeshFormat::from_path(path, false)?;
            Some(crate::read_mesh(&mut std::io::BufReader::new(std::fs::File::open(path)?), format)?)
        }
        _ => None,
    };
    match mesh {
        Some(mesh) if !mesh.triangles.is_empty() => {
            if let Some(i) = mesh.positions.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
                return Err(IoError::malformed("mesh", format!("{}: vertex {i} is not finite", path.display())));
            }
            Ok(Surface::Mesh(mesh))
        }
        _ => Ok(Surface::Points(read_points_at_most(path, MeshPoints::Vertices, max_points)?)),
    }
}

/// How to turn a mesh file into points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshPoints {
    /// Area-uniform samples of the surface, [`surface_sample_count`] of them (seeded): what a
    /// mesh given as data means. The default.
    Surface {
        /// Random seed.
        seed: u64,
    },
    /// Use the mesh's vertices (a scan whose vertices are its measurements).
    Vertices,
    /// Draw this many area-uniform points on its surface (seeded).
    Sample {
        /// Number of points.
        count: usize,
        /// Random seed.
        seed: u64,
    },
}

impl Default for MeshPoints {
    fn default() -> Self {
        MeshPoints::Surface { seed: 0 }
    }
}

impl MeshPoints {
    /// From the usual options (seed 0): `count` samples when given, the vertices when
    /// `vertices`, else the default surface sample. Asking for both is an error.
    pub fn from_options(count: Option<usize>, vertices: bool) -> Result<MeshPoints, IoError> {
        match (count, vertices) {
            (Some(_), true) => Err(IoError::Unsupported("a mesh is read as samples or as its vertices, not both".into())),
            (Some(0), false) => Err(IoError::Unsupported("0 surface samples".into())),
            (Some(count), false) => Ok(MeshPoints::Sample { count, seed: 0 }),
            (None, true) => Ok(MeshPoints::Vertices),
            (None, false) => Ok(MeshPoints::default()),
        }
    }
}

/// How many points [`MeshPoints::Surface`] draws on a mesh: twice its vertex count, at least
/// 20 000 (a low-poly CAD mesh of 8 or 66 vertices is still a whole surface) and at most 200 000
/// (a denser sample adds no information to one superquadric or a few).
pub fn surface_sample_count(mesh: &TriMesh) -> usize {
    mesh.positions.len().saturating_mul(2).clamp(20_000, 200_000)
}

/// Reads a point cloud (or a mesh, turned into points by `mesh_points`) from `path`, the format
/// from the extension. Points with a non-finite coordinate are dropped (organised PCD clouds mark
/// missing pixels with NaN); a file with no finite point is an error.
pub fn read_points(path: &Path, mesh_points: MeshPoints) -> Result<Vec<Point3<f64>>, IoError> {
    read_points_at_most(path, mesh_points, None)
}

/// [`read_points`] keeping at most `max_points` points: every k-th, k = ⌈count/max_points⌉.
/// PLY and PCD files stream (their headers give the count): memory is bounded by the points
/// kept, whatever the file's size. Text and mesh formats are read whole, then thinned.
pub fn read_points_at_most(path: &Path, mesh_points: MeshPoints, max_points: Option<usize>) -> Result<Vec<Point3<f64>>, IoError> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or_default();
    read_cloud(&mut open(path)?, ext, &path.display().to_string(), mesh_points, max_points)
}

/// [`read_points`] of a file's bytes (an upload, say): `extension` names the format (`ply`,
/// `pcd`, `xyz`, `csv`, `txt`, `pts`, `obj`, `stl`, `off`, `glb`), `name` is used in error
/// messages.
pub fn read_points_from(bytes: &[u8], extension: &str, name: &str, mesh_points: MeshPoints) -> Result<Vec<Point3<f64>>, IoError> {
    read_cloud(&mut Cursor::new(bytes), extension, name, mesh_points, None)
}

fn open(path: &Path) -> Result<BufReader<File>, IoError> {
    let file = File::open(path).map_err(|e| IoError::Io(std::io::Error::new(e.kind(), format!("{}: {e}", path.display()))))?;
    Ok(BufReader::with_capacity(1 << 20, file))
}

fn read_cloud<R: BufRead>(
    input: &mut R,
    extension: &str,
    name: &str,
    mesh_points: MeshPoints,
    max_points: Option<usize>,
) -> Result<Vec<Point3<f64>>, IoError> {
    let extension = extension.to_ascii_lowercase();
    let whole = |input: &mut R| -> Result<Vec<u8>, IoError> {
        let mut bytes = Vec::new();
        input.read_to_end(&mut bytes)?;
        Ok(bytes)
    };
    let points = match extension.as_str() {
        "pcd" => read_pcd(input, max_points)?,
        "ply" => {
            let faces = mesh_points != MeshPoints::Vertices;
            // A cloud streams, thinned as it is read; a mesh is read whole, then sampled.
            let data = crate::ply::read_data(input, ReadPlan { faces, max_points })?;
            if data.triangles.is_empty() {
                thinned(data.positions, max_points)
            } else {
                let mesh =
                    crate::validated(TriMesh { positions: data.positions, normals: data.normals, triangles: data.triangles }, "PLY")?;
                thinned(mesh_to_points(mesh, mesh_points)?, max_points)
            }
        }
        "xyz" | "csv" | "txt" | "pts" => thinned(read_xyz(&whole(input)?)?, max_points),
        "off" => thinned(mesh_to_points(read_off(&whole(input)?)?, mesh_points)?, max_points),
        "obj" | "stl" => {
            let format = if extension == "obj" { crate::MeshFormat::Obj } else { crate::MeshFormat::StlBinary };
            thinned(mesh_to_points(crate::read_mesh(&mut Cursor::new(whole(input)?), format)?, mesh_points)?, max_points)
        }
        "glb" | "gltf" => thinned(mesh_to_points(crate::read_gltf(&whole(input)?, None)?, mesh_points)?, max_points),
        _ => {
            return Err(IoError::Unsupported(format!(
                "{name}: expected .ply, .pcd, .xyz, .csv, .txt, .pts, .obj, .stl, .off, .glb or .gltf"
            )))
        }
    };
    finite(points, name)
}

/// Every k-th point, at most `max_points`.
fn thinned(points: Vec<Point3<f64>>, max_points: Option<usize>) -> Vec<Point3<f64>> {
    match max_points {
        Some(m) if points.len() > m => {
            let step = points.len().div_ceil(m.max(1));
            points.into_iter().step_by(step).collect()
        }
        _ => points,
    }
}

/// The finite points; none is an error.
fn finite(mut points: Vec<Point3<f64>>, name: &str) -> Result<Vec<Point3<f64>>, IoError> {
    points.retain(|p| p.coords.iter().all(|c| c.is_finite()));
    if points.is_empty() {
        return Err(IoError::malformed("point cloud", format!("{name}: no finite points")));
    }
    Ok(points)
}

fn mesh_to_points(mesh: TriMesh, how: MeshPoints) -> Result<Vec<Point3<f64>>, IoError> {
    match how {
        MeshPoints::Vertices => Ok(mesh.positions),
        MeshPoints::Sample { count, seed } => sample(&mesh, count, seed),
        MeshPoints::Surface { seed } => sample(&mesh, surface_sample_count(&mesh), seed),
    }
}

fn sample(mesh: &TriMesh, count: usize, seed: u64) -> Result<Vec<Point3<f64>>, IoError> {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    supershape::sample::mesh_surface_samples_stratified(mesh, count, &mut rng).map_err(|e| IoError::malformed("mesh", e.to_string()))
}

/// Whitespace- or comma-separated text, x y z in the first three columns; leading lines that do
/// not parse (headers) and lines starting with `#` or `//` are skipped.
fn read_xyz(bytes: &[u8]) -> Result<Vec<Point3<f64>>, IoError> {
    let text = std::str::from_utf8(bytes).map_err(|_| IoError::malformed("XYZ", "not UTF-8 text"))?;
    let mut points = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with("//") {
            continue;
        }
        let fields: Vec<&str> = line.split(|c: char| c == ',' || c == ';' || c.is_whitespace()).filter(|f| !f.is_empty()).collect();
        let parsed: Option<Vec<f64>> = fields.iter().take(3).map(|f| f.parse::<f64>().ok()).collect();
        match parsed {
            Some(v) if v.len() == 3 => points.push(Point3::new(v[0], v[1], v[2])),
            _ if points.is_empty() => continue, // a header line
            _ => return Err(IoError::malformed("XYZ", format!("line {}: expected three numbers, got {line:?}", number + 1))),
        }
    }
    Ok(points)
}

/// Object File Format: `OFF`, counts, vertices, polygon faces (fan-triangulated).
fn read_off(bytes: &[u8]) -> Result<TriMesh, IoError> {
    let text = std::str::from_utf8(bytes).map_err(|_| IoError::malformed("OFF", "not UTF-8 text"))?;
    let mut tokens = text.lines().map(|l| l.split('#').next().unwrap_or("")).flat_map(str::split_whitespace);
    match tokens.next() {
        Some("OFF") => {}
        other => return Err(IoError::malformed("OFF", format!("expected the OFF keyword, found {other:?}"))),
    }
    let mut next_num = |what: &str| -> Result<f64, IoError> {
        tokens.next().and_then(|t| t.parse::<f64>().ok()).ok_or_else(|| IoError::malformed("OFF", format!("expected {what}")))
    };
    let (nv, nf) = (next_num("a vertex count")? as usize, next_num("a face count")? as usize);
    next_num("an edge count")?;
    let mut mesh = TriMesh::default();
    for _ in 0..nv {
        mesh.positions.push(Point3::new(next_num("x")?, next_num("y")?, next_num("z")?));
    }
    for _ in 0..nf {
        let n = next_num("a face size")? as usize;
        let idx: Vec<u32> = (0..n).map(|_| next_num("a vertex index").map(|v| v as u32)).collect::<Result<_, _>>()?;
        for k in 1..n.saturating_sub(1) {
            mesh.triangles.push([idx[0], idx[k], idx[k + 1]]);
        }
    }
    crate::validated(mesh, "OFF")
}

/// The PCD header fields that matter here.
struct PcdHeader {
    fields: Vec<String>,
    sizes: Vec<usize>,
    types: Vec<char>,
    counts: Vec<usize>,
    points: usize,
    data: String,
}

/// Point Cloud Library PCD v0.7: ascii, binary (row-major records) and binary_compressed
/// (LZF-compressed, column-major by field), read as a stream keeping every k-th point so that
/// at most `max_points` remain (binary_compressed must hold its compressed block and the
/// decompressed one).
fn read_pcd<R: BufRead>(input: &mut R, max_points: Option<usize>) -> Result<Vec<Point3<f64>>, IoError> {
    let bad = |r: &str| IoError::malformed("PCD", r);
    let mut header = PcdHeader { fields: vec![], sizes: vec![], types: vec![], counts: vec![], points: 0, data: String::new() };
    let (mut width, mut height) = (0usize, 1usize);
    let mut header_bytes = 0;
    loop {
        let mut line = String::new();
        let read = input.read_line(&mut line).map_err(|_| bad("the header is not text"))?;
        header_bytes += read;
        if read == 0 || header_bytes > 1 << 20 {
            return Err(bad("header ends before DATA"));
        }
        let mut parts = line.split_whitespace();
        let Some(key) = parts.next() else { continue };
        let rest: Vec<&str> = parts.collect();
        let nums = |r: &[&str]| {
            r.iter().map(|t| t.parse::<usize>().map_err(|_| bad(&format!("bad number {t:?} in {key}")))).collect::<Result<Vec<_>, _>>()
        };
        match key {
            k if k.starts_with('#') => {}
            "FIELDS" => header.fields = rest.iter().map(|s| s.to_string()).collect(),
            "SIZE" => header.sizes = nums(&rest)?,
            "TYPE" => header.types = rest.iter().map(|s| s.chars().next().unwrap_or('?')).collect(),
            "COUNT" => header.counts = nums(&rest)?,
            "WIDTH" => width = nums(&rest)?.first().copied().unwrap_or(0),
            "HEIGHT" => height = nums(&rest)?.first().copied().unwrap_or(1),
            "POINTS" => header.points = nums(&rest)?.first().copied().unwrap_or(0),
            "DATA" => {
                header.data = rest.first().map(|s| s.to_string()).unwrap_or_default();
                break;
            }
            _ => {}
        }
    }
    if header.points == 0 {
        header.points = width.checked_mul(height).ok_or_else(|| bad("WIDTH × HEIGHT overflows"))?;
    }
    let nf = header.fields.len();
    if header.counts.is_empty() {
        header.counts = vec![1; nf];
    }
    if header.sizes.len() != nf || header.types.len() != nf || header.counts.len() != nf {
        return Err(bad("FIELDS, SIZE, TYPE and COUNT disagree in length"));
    }
    if header.sizes.iter().any(|&s| !matches!(s, 1 | 2 | 4 | 8)) || header.counts.iter().any(|&c| c == 0 || c > 1 << 16) {
        return Err(bad("a SIZE is not 1, 2, 4 or 8, or a COUNT is 0 or huge"));
    }
    let column = |name: &str| header.fields.iter().position(|f| f == name).ok_or_else(|| bad(&format!("no {name} field")));
    let xyz = [column("x")?, column("y")?, column("z")?];
    for &f in &xyz {
        value(&[0; 8], header.types[f], header.sizes[f])?;
    }
    let n = header.points;
    let stride = max_points.map_or(1, |m| n.div_ceil(m.max(1)).max(1));
    let mut points = Vec::with_capacity(n.div_ceil(stride).min(1 << 20));
    // Byte size of each field in a record, and its offset.
    let widths: Vec<usize> = header.sizes.iter().zip(&header.counts).map(|(s, c)| s * c).collect();
    let offsets: Vec<usize> = widths.iter().scan(0, |acc, w| Some(std::mem::replace(acc, *acc + w))).collect();
    let record: usize = widths.iter().sum();
    let decode = |b: &[u8], k: usize| value(b, header.types[xyz[k]], header.sizes[xyz[k]]);
    match header.data.as_str() {
        "ascii" => {
            // Column index of each field's first value in a row.
            let columns: Vec<usize> = header.counts.iter().scan(0, |acc, c| Some(std::mem::replace(acc, *acc + c))).collect();
            let mut line = String::new();
            let mut row = 0;
            while row < n {
                line.clear();
                if input.read_line(&mut line).map_err(|_| bad("ascii data is not UTF-8"))? == 0 {
                    break;
                }
                if line.trim().is_empty() {
                    continue;
                }
                if row % stride == 0 {
                    let v: Vec<&str> = line.split_whitespace().collect();
                    let get = |k: usize| {
                        v.get(columns[xyz[k]]).and_then(|t| t.parse::<f64>().ok()).ok_or_else(|| bad(&format!("bad row {:?}", line.trim())))
                    };
                    points.push(Point3::new(get(0)?, get(1)?, get(2)?));
                }
                row += 1;
            }
        }
        "binary" => {
            let per_block = ((1 << 20) / record).max(1);
            let mut block = vec![0u8; per_block * record];
            let mut row = 0;
            while row < n {
                let count = per_block.min(n - row);
                let bytes = &mut block[..count * record];
                input.read_exact(bytes).map_err(|_| bad("binary data shorter than POINTS records"))?;
                for (i, r) in bytes.chunks_exact(record).enumerate() {
                    if (row + i) % stride == 0 {
                        let at = |k: usize| &r[offsets[xyz[k]]..];
                        points.push(Point3::new(decode(at(0), 0)?, decode(at(1), 1)?, decode(at(2), 2)?));
                    }
                }
                row += count;
            }
        }
        "binary_compressed" => {
            let mut sizes = [0u8; 8];
            input.read_exact(&mut sizes).map_err(|_| bad("truncated compressed header"))?;
            let word = |k: usize| u32::from_le_bytes([sizes[k], sizes[k + 1], sizes[k + 2], sizes[k + 3]]) as usize;
            let (compressed, raw) = (word(0), word(4));
            let mut data = Vec::new();
            input.take(compressed as u64).read_to_end(&mut data)?;
            if data.len() < compressed {
                return Err(bad("truncated compressed data"));
            }
            let plain = lzf_decompress(&data, raw)?;
            drop(data);
            // Column-major: all values of field 0, then field 1, …
            let column_start: Vec<usize> = widths.iter().scan(0, |acc, w| Some(std::mem::replace(acc, *acc + w * n))).collect();
            if plain.len() < record.saturating_mul(n) {
                return Err(bad("decompressed data shorter than the fields"));
            }
            for i in (0..n).step_by(stride) {
                let at = |k: usize| &plain[column_start[xyz[k]] + i * widths[xyz[k]]..];
                points.push(Point3::new(decode(at(0), 0)?, decode(at(1), 1)?, decode(at(2), 2)?));
            }
        }
        other => return Err(bad(&format!("unknown DATA encoding {other:?}"))),
    }
    Ok(points)
}

/// One little-endian scalar of PCD type `kind` (F, I, U) and `size` bytes.
fn value(b: &[u8], kind: char, size: usize) -> Result<f64, IoError> {
    let bytes = b.get(..size).ok_or_else(|| IoError::malformed("PCD", "truncated value"))?;
    let mut buf = [0u8; 8];
    buf[..size].copy_from_slice(bytes);
    Ok(match (kind, size) {
        ('F', 4) => f32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]).into(),
        ('F', 8) => f64::from_le_bytes(buf),
        ('U', 1) => buf[0].into(),
        ('U', 2) => u16::from_le_bytes([buf[0], buf[1]]).into(),
        ('U', 4) => u32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]).into(),
        ('I', 1) => (buf[0] as i8).into(),
        ('I', 2) => i16::from_le_bytes([buf[0], buf[1]]).into(),
        ('I', 4) => i32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]).into(),
        _ => return Err(IoError::malformed("PCD", format!("unsupported field type {kind}{size}"))),
    })
}

/// LZF decompression (Lehmann's liblzf format, as PCL writes it). Written here because the
/// `lzf` crate is deprecated; the format is two rules: a control byte c < 32 copies the next
/// c + 1 literal bytes; otherwise it is a back reference of length (c >> 5) + 2 (plus the next
/// byte when c >> 5 == 7) at distance ((c & 31) << 8) + next byte + 1.
pub(crate) fn lzf_decompress(input: &[u8], expected: usize) -> Result<Vec<u8>, IoError> {
    let bad = |r: &str| IoError::malformed("PCD", format!("LZF: {r}"));
    // A corrupt header may declare gigabytes: grow as the data does.
    let mut out = Vec::with_capacity(expected.min(input.len().saturating_mul(8)));
    let mut i = 0;
    while i < input.len() {
        let ctrl = input[i] as usize;
        i += 1;
        if ctrl < 32 {
            let run = input.get(i..i + ctrl + 1).ok_or_else(|| bad("literal run past the end"))?;
            out.extend_from_slice(run);
            i += ctrl + 1;
        } else {
            let mut len = ctrl >> 5;
            if len == 7 {
                len += *input.get(i).ok_or_else(|| bad("truncated length"))? as usize;
                i += 1;
            }
            let low = *input.get(i).ok_or_else(|| bad("truncated offset"))? as usize;
            i += 1;
            let distance = ((ctrl & 31) << 8) + low + 1;
            let from = out.len().checked_sub(distance).ok_or_else(|| bad("reference before the start"))?;
            for k in 0..len + 2 {
                let byte = out[from + k];
                out.push(byte);
            }
        }
        if out.len() > expected {
            return Err(bad("output longer than declared"));
        }
    }
    if out.len() != expected {
        return Err(bad(&format!("{} bytes decompressed, {expected} declared", out.len())));
    }
    Ok(out)
}

/// Writes points as PLY or PCD (binary little-endian doubles, or ASCII with `ascii`), or as
/// XYZ text for `.xyz`/`.txt`/`.csv` (comma separated for `.csv`), the format from the
/// extension.
pub fn write_points(path: &Path, points: &[Point3<f64>], ascii: bool) -> Result<(), IoError> {
    use std::io::Write;
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).unwrap_or_default();
    let n = points.len();
    let (header, separator) = match ext.as_str() {
        "ply" => {
            let encoding = if ascii { "ascii" } else { "binary_little_endian" };
            (format!("ply\nformat {encoding} 1.0\ncomment supershape point cloud\nelement vertex {n}\nproperty double x\nproperty double y\nproperty double z\nend_header\n"), ' ')
        }
        "pcd" => {
            let data = if ascii { "ascii" } else { "binary" };
            (format!("# .PCD v0.7 - supershape point cloud\nVERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {data}\n"), ' ')
        }
        "xyz" | "txt" => (String::new(), ' '),
        "csv" => (String::new(), ','),
        _ => return Err(IoError::Unsupported(format!("{}: expected .ply, .pcd, .xyz, .txt or .csv", path.display()))),
    };
    let binary = !ascii && matches!(ext.as_str(), "ply" | "pcd");
    let mut out = std::io::BufWriter::with_capacity(1 << 20, File::create(path)?);
    out.write_all(header.as_bytes())?;
    for p in points {
        if binary {
            for c in [p.x, p.y, p.z] {
                out.write_all(&c.to_le_bytes())?;
            }
        } else {
            writeln!(out, "{}{separator}{}{separator}{}", p.x, p.y, p.z)?;
        }
    }
    out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::lzf_decompress;

    #[test]
    fn lzf_back_references() {
        // literal "abc", then a 6-byte match at distance 3
        assert_eq!(lzf_decompress(&[2, b'a', b'b', b'c', 0x80, 2], 9).unwrap(), b"abcabcabc");
        // long match: length field 7 plus an extra byte (7 + 3 + 2 = 12 bytes), distance 1
        assert_eq!(lzf_decompress(&[0, b'z', 0xE0, 3, 0], 13).unwrap(), vec![b'z'; 13]);
        assert!(lzf_decompress(&[0x80, 5], 10).is_err()); // reference before the start
        assert!(lzf_decompress(&[5, b'a'], 6).is_err()); // literal past the end
        assert!(lzf_decompress(&[0, b'a'], 2).is_err()); // shorter than declared
    }
}
