//! Point clouds in: PLY (ASCII, binary little/big endian, float/double; extra properties
//! ignored), PCD (ascii, binary, binary_compressed; NaN points of organised clouds dropped;
//! extra fields ignored), XYZ/CSV/TXT/PTS (whitespace or comma separated), and meshes
//! (OBJ, STL, OFF, PLY with faces) either as their vertices or as area-uniform surface samples.

use crate::IoError;
use nalgebra::Point3;
use std::io::{BufRead, Cursor};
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
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).unwrap_or_default();
    let mesh = match ext.as_str() {
        "ply" => {
            let bytes = std::fs::read(path).map_err(|e| IoError::Io(std::io::Error::new(e.kind(), format!("{}: {e}", path.display()))))?;
            read_ply_cloud(&bytes)?.1
        }
        "off" => Some(read_off(&std::fs::read(path)?)?),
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
        _ => Ok(Surface::Points(read_points(path, MeshPoints::Vertices)?)),
    }
}

/// How to turn a mesh file into points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshPoints {
    /// Use the mesh's vertices.
    Vertices,
    /// Draw this many area-uniform points on its surface (seeded).
    Sample {
        /// Number of points.
        count: usize,
        /// Random seed.
        seed: u64,
    },
}

/// Reads a point cloud (or a mesh, turned into points by `mesh_points`) from `path`, the format
/// from the extension. Points with a non-finite coordinate are dropped (organised PCD clouds mark
/// missing pixels with NaN); a file with no finite point is an error.
pub fn read_points(path: &Path, mesh_points: MeshPoints) -> Result<Vec<Point3<f64>>, IoError> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or_default();
    let bytes = std::fs::read(path).map_err(|e| IoError::Io(std::io::Error::new(e.kind(), format!("{}: {e}", path.display()))))?;
    read_points_from(&bytes, ext, &path.display().to_string(), mesh_points)
}

/// [`read_points`] of a file's bytes (an upload, say): `extension` names the format (`ply`,
/// `pcd`, `xyz`, `csv`, `txt`, `pts`, `obj`, `stl`, `off`), `name` is used in error messages.
pub fn read_points_from(bytes: &[u8], extension: &str, name: &str, mesh_points: MeshPoints) -> Result<Vec<Point3<f64>>, IoError> {
    let extension = extension.to_ascii_lowercase();
    let points = match extension.as_str() {
        "pcd" => read_pcd(bytes)?,
        "xyz" | "csv" | "txt" | "pts" => read_xyz(bytes)?,
        "ply" => {
            let (points, mesh) = read_ply_cloud(bytes)?;
            match (mesh, mesh_points) {
                (Some(mesh), MeshPoints::Sample { count, seed }) => sample(&mesh, count, seed)?,
                _ => points,
            }
        }
        "off" => mesh_to_points(read_off(bytes)?, mesh_points)?,
        "obj" | "stl" => {
            let format = if extension == "obj" { crate::MeshFormat::Obj } else { crate::MeshFormat::StlBinary };
            mesh_to_points(crate::read_mesh(&mut Cursor::new(bytes), format)?, mesh_points)?
        }
        _ => return Err(IoError::Unsupported(format!("{name}: expected .ply, .pcd, .xyz, .csv, .txt, .pts, .obj, .stl or .off"))),
    };
    let finite: Vec<Point3<f64>> = points.into_iter().filter(|p| p.coords.iter().all(|c| c.is_finite())).collect();
    if finite.is_empty() {
        return Err(IoError::malformed("point cloud", format!("{name}: no finite points")));
    }
    Ok(finite)
}

fn mesh_to_points(mesh: TriMesh, how: MeshPoints) -> Result<Vec<Point3<f64>>, IoError> {
    match how {
        MeshPoints::Vertices => Ok(mesh.positions),
        MeshPoints::Sample { count, seed } => sample(&mesh, count, seed),
    }
}

fn sample(mesh: &TriMesh, count: usize, seed: u64) -> Result<Vec<Point3<f64>>, IoError> {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    supershape::sample::mesh_surface_samples(mesh, count, &mut rng).map_err(|e| IoError::malformed("mesh", e.to_string()))
}

/// PLY vertices (x, y, z of any numeric type) and, if the file has faces, the mesh.
fn read_ply_cloud(bytes: &[u8]) -> Result<(Vec<Point3<f64>>, Option<TriMesh>), IoError> {
    let mesh = crate::ply::read(&mut Cursor::new(bytes))?;
    if mesh.triangles.is_empty() {
        Ok((mesh.positions, None))
    } else {
        Ok((mesh.positions.clone(), Some(mesh)))
    }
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
/// (LZF-compressed, column-major by field).
fn read_pcd(bytes: &[u8]) -> Result<Vec<Point3<f64>>, IoError> {
    let bad = |r: &str| IoError::malformed("PCD", r);
    let mut cursor = Cursor::new(bytes);
    let mut header = PcdHeader { fields: vec![], sizes: vec![], types: vec![], counts: vec![], points: 0, data: String::new() };
    let (mut width, mut height) = (0usize, 1usize);
    loop {
        let mut line = String::new();
        if cursor.read_line(&mut line)? == 0 {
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
        header.points = width * height;
    }
    let nf = header.fields.len();
    if header.counts.is_empty() {
        header.counts = vec![1; nf];
    }
    if header.sizes.len() != nf || header.types.len() != nf || header.counts.len() != nf {
        return Err(bad("FIELDS, SIZE, TYPE and COUNT disagree in length"));
    }
    let column = |name: &str| header.fields.iter().position(|f| f == name).ok_or_else(|| bad(&format!("no {name} field")));
    let xyz = [column("x")?, column("y")?, column("z")?];
    let start = cursor.position() as usize;
    let body = &bytes[start..];
    let n = header.points;
    match header.data.as_str() {
        "ascii" => {
            let text = std::str::from_utf8(body).map_err(|_| bad("ascii data is not UTF-8"))?;
            // Column index of each field's first value in a row.
            let offsets: Vec<usize> = header
                .counts
                .iter()
                .scan(0, |acc, c| {
                    let o = *acc;
                    *acc += c;
                    Some(o)
                })
                .collect();
            text.lines()
                .filter(|l| !l.trim().is_empty())
                .take(n)
                .map(|l| {
                    let v: Vec<&str> = l.split_whitespace().collect();
                    let get =
                        |k: usize| v.get(offsets[xyz[k]]).and_then(|t| t.parse::<f64>().ok()).ok_or_else(|| bad(&format!("bad row {l:?}")));
                    Ok(Point3::new(get(0)?, get(1)?, get(2)?))
                })
                .collect()
        }
        "binary" => {
            let record: usize = header.sizes.iter().zip(&header.counts).map(|(s, c)| s * c).sum();
            let offsets: Vec<usize> = header
                .sizes
                .iter()
                .zip(&header.counts)
                .scan(0, |acc, (s, c)| {
                    let o = *acc;
                    *acc += s * c;
                    Some(o)
                })
                .collect();
            if body.len() < record * n {
                return Err(bad("binary data shorter than POINTS records"));
            }
            (0..n)
                .map(|i| {
                    let get = |k: usize| value(&body[i * record + offsets[xyz[k]]..], header.types[xyz[k]], header.sizes[xyz[k]]);
                    Ok(Point3::new(get(0)?, get(1)?, get(2)?))
                })
                .collect()
        }
        "binary_compressed" => {
            let word = |at: usize| {
                body.get(at..at + 4)
                    .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
                    .ok_or_else(|| bad("truncated compressed header"))
            };
            let (compressed, raw) = (word(0)?, word(4)?);
            let data = body.get(8..8 + compressed).ok_or_else(|| bad("truncated compressed data"))?;
            let plain = lzf_decompress(data, raw)?;
            // Column-major: all values of field 0, then field 1, …
            let mut offsets = Vec::with_capacity(nf);
            let mut acc = 0;
            for k in 0..nf {
                offsets.push(acc);
                acc += header.sizes[k] * header.counts[k] * n;
            }
            if plain.len() < acc {
                return Err(bad("decompressed data shorter than the fields"));
            }
            (0..n)
                .map(|i| {
                    let get = |k: usize| {
                        let f = xyz[k];
                        value(&plain[offsets[f] + i * header.sizes[f] * header.counts[f]..], header.types[f], header.sizes[f])
                    };
                    Ok(Point3::new(get(0)?, get(1)?, get(2)?))
                })
                .collect()
        }
        other => Err(bad(&format!("unknown DATA encoding {other:?}"))),
    }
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
    let mut out = Vec::with_capacity(expected);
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

/// Writes points as PLY (binary little-endian doubles, or ASCII with `ascii`), or as XYZ text
/// for `.xyz`/`.txt`/`.csv` (comma separated for `.csv`), the format from the extension.
pub fn write_points(path: &Path, points: &[Point3<f64>], ascii: bool) -> Result<(), IoError> {
    use std::io::Write;
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).unwrap_or_default();
    let separator = match ext.as_str() {
        "ply" => None,
        "xyz" | "txt" => Some(' '),
        "csv" => Some(','),
        _ => return Err(IoError::Unsupported(format!("{}: expected .ply, .xyz, .txt or .csv", path.display()))),
    };
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    match separator {
        Some(sep) => {
            for p in points {
                writeln!(out, "{}{sep}{}{sep}{}", p.x, p.y, p.z)?;
            }
        }
        None => {
            let encoding = if ascii { "ascii" } else { "binary_little_endian" };
            write!(out, "ply\nformat {encoding} 1.0\ncomment supershape point cloud\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nend_header\n", points.len())?;
            for p in points {
                if ascii {
                    writeln!(out, "{} {} {}", p.x, p.y, p.z)?;
                } else {
                    for c in [p.x, p.y, p.z] {
                        out.write_all(&c.to_le_bytes())?;
                    }
                }
            }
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
