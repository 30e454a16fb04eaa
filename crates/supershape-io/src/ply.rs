//! PLY, read and written directly: ASCII and binary (little- and big-endian) of every scalar
//! type, any elements and properties (the ones not used are skipped), polygon faces
//! fan-triangulated.
//!
//! Written here rather than through `ply-rs`: that crate decodes each vertex into a string-keyed
//! map of boxed properties — about 1 s and 490 MB for a million points. A vertex record of
//! scalars has a fixed size, so the binary body is read in blocks and x, y, z (and normals) are
//! decoded at their byte offsets: the points are all that is kept, and the file streams.

use crate::{validated, IoError};
use nalgebra::{Point3, Vector3};
use std::io::{BufRead, Read, Write};
use supershape::mesh::TriMesh;

/// A PLY scalar type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    /// The value in the first `size()` bytes of `b` (which the caller guarantees).
    #[inline]
    fn decode(self, b: &[u8], big_endian: bool) -> f64 {
        macro_rules! num {
            ($t:ty, $n:expr) => {{
                let mut a = [0u8; $n];
                a.copy_from_slice(&b[..$n]);
                (if big_endian { <$t>::from_be_bytes(a) } else { <$t>::from_le_bytes(a) }) as f64
            }};
        }
        match self {
            Scalar::I8 => f64::from(b[0] as i8),
            Scalar::U8 => f64::from(b[0]),
            Scalar::I16 => num!(i16, 2),
            Scalar::U16 => num!(u16, 2),
            Scalar::I32 => num!(i32, 4),
            Scalar::U32 => num!(u32, 4),
            Scalar::F32 => num!(f32, 4),
            Scalar::F64 => num!(f64, 8),
        }
    }
}

#[derive(Clone, Debug)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Clone, Debug)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: usize,
    properties: Vec<Property>,
}

impl Element {
    /// The byte size of a record when every property is a scalar.
    fn fixed_size(&self) -> Option<usize> {
        self.properties.iter().map(|p| if let Kind::Scalar(s) = p.kind { Some(s.size()) } else { None }).sum()
    }

    /// The index of the scalar property `name`.
    fn scalar(&self, name: &str) -> Option<usize> {
        self.properties.iter().position(|p| p.name == name && matches!(p.kind, Kind::Scalar(_)))
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Ascii,
    Binary { big_endian: bool },
}

fn bad(reason: impl Into<String>) -> IoError {
    IoError::malformed("PLY", reason)
}

/// The header, up to and including `end_header`.
fn header<R: BufRead>(input: &mut R) -> Result<(Format, Vec<Element>), IoError> {
    // A header is a few hundred bytes; a file that has not ended it within this many is not PLY.
    const MAX_HEADER: u64 = 1 << 20;
    let mut limited = input.take(MAX_HEADER);
    let mut line = Vec::new();
    let mut next_line = |line: &mut Vec<u8>| -> Result<String, IoError> {
        line.clear();
        if limited.read_until(b'\n', line)? == 0 {
            return Err(bad("the header has no end_header line"));
        }
        Ok(String::from_utf8_lossy(line).trim().to_string())
    };
    if next_line(&mut line)? != "ply" {
        return Err(bad("the file does not start with \"ply\""));
    }
    let (mut format, mut elements) = (None, Vec::<Element>::new());
    loop {
        let text = next_line(&mut line)?;
        let words: Vec<&str> = text.split_ascii_whitespace().collect();
        match words.as_slice() {
            ["end_header"] => break,
            ["format", f, _version] => {
                format = Some(match *f {
                    "ascii" => Format::Ascii,
                    "binary_little_endian" => Format::Binary { big_endian: false },
                    "binary_big_endian" => Format::Binary { big_endian: true },
                    other => return Err(bad(format!("unknown format {other:?}"))),
                })
            }
            ["comment", ..] | ["obj_info", ..] | [] => {}
            ["element", name, count] => {
                let count = count.parse().map_err(|_| bad(format!("element {name}: bad count {count:?}")))?;
                elements.push(Element { name: name.to_string(), count, properties: Vec::new() });
            }
            ["property", rest @ ..] => {
                let element = elements.last_mut().ok_or_else(|| bad("a property before any element"))?;
                let scalar = |t: &str| Scalar::parse(t).ok_or_else(|| bad(format!("unknown property type {t:?}")));
                let (kind, name) = match rest {
                    ["list", count, item, name] => (Kind::List { count: scalar(count)?, item: scalar(item)? }, name),
                    [t, name] => (Kind::Scalar(scalar(t)?), name),
                    _ => return Err(bad(format!("bad property line {text:?}"))),
                };
                element.properties.push(Property { name: name.to_string(), kind });
            }
            _ => return Err(bad(format!("bad header line {text:?}"))),
        }
    }
    Ok((format.ok_or_else(|| bad("no format line"))?, elements))
}

/// What a PLY file holds: vertex positions, normals when every vertex has nx, ny, nz, and the
/// triangles of its faces.
pub(crate) struct PlyData {
    pub positions: Vec<Point3<f64>>,
    pub normals: Vec<Vector3<f64>>,
    pub triangles: Vec<[u32; 3]>,
}

/// What to read.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ReadPlan {
    /// Read the faces (else reading stops after the vertices).
    pub faces: bool,
    /// Keep at most this many vertices, every k-th — unless faces are read and the file has
    /// some: a mesh is read whole.
    pub max_points: Option<usize>,
}

/// Reads a record's values one at a time, binary or ASCII.
struct Records<'a, R: BufRead> {
    input: &'a mut R,
    format: Format,
    /// ASCII: the tokens of the current line.
    tokens: std::collections::VecDeque<String>,
    line: String,
}

impl<R: BufRead> Records<'_, R> {
    fn value(&mut self, s: Scalar, at: &dyn Fn() -> String) -> Result<f64, IoError> {
        match self.format {
            Format::Binary { big_endian } => {
                let mut b = [0u8; 8];
                self.input.read_exact(&mut b[..s.size()]).map_err(|_| bad(format!("the file ends inside {}", at())))?;
                Ok(s.decode(&b, big_endian))
            }
            Format::Ascii => {
                while self.tokens.is_empty() {
                    self.line.clear();
                    if self.input.read_line(&mut self.line)? == 0 {
                        return Err(bad(format!("the file ends inside {}", at())));
                    }
                    self.tokens.extend(self.line.split_ascii_whitespace().map(str::to_string));
                }
                let token = self.tokens.pop_front().unwrap_or_default();
                token.parse().map_err(|_| bad(format!("{}: {token:?} is not a number", at())))
            }
        }
    }

    /// Reads one record of `e` into `out` (list properties as their items).
    fn record(&mut self, e: &Element, row: usize, out: &mut Vec<Vec<f64>>) -> Result<(), IoError> {
        // A polygon has a few vertices; a list count beyond this is a corrupt file, not a face.
        const MAX_LIST: f64 = 65_536.0;
        out.resize(e.properties.len(), Vec::new());
        for (p, values) in e.properties.iter().zip(out.iter_mut()) {
            values.clear();
            let at = || format!("{} {row} ({})", e.name, p.name);
            match p.kind {
                Kind::Scalar(s) => values.push(self.value(s, &at)?),
                Kind::List { count, item } => {
                    let n = self.value(count, &at)?;
                    if !(0.0..=MAX_LIST).contains(&n) || n.fract() != 0.0 {
                        return Err(bad(format!("{}: list length {n}", at())));
                    }
                    for _ in 0..n as usize {
                        values.push(self.value(item, &at)?);
                    }
                }
            }
        }
        if self.format == Format::Ascii && !self.tokens.is_empty() {
            return Err(bad(format!("{} {row}: {} values too many", e.name, self.tokens.len())));
        }
        Ok(())
    }
}

/// Reads a PLY file's vertices and, if `plan.faces`, its faces.
pub(crate) fn read_data<R: BufRead>(input: &mut R, plan: ReadPlan) -> Result<PlyData, IoError> {
    let (format, elements) = header(input)?;
    let has_faces = elements.iter().any(|e| e.name == "face" && e.count > 0);
    let plan = ReadPlan { max_points: plan.max_points.filter(|_| !(plan.faces && has_faces)), ..plan };
    let mut data = PlyData { positions: Vec::new(), normals: Vec::new(), triangles: Vec::new() };
    let mut seen_vertices = false;
    let mut records = Records { input, format, tokens: Default::default(), line: String::new() };
    let mut values = Vec::new();
    for e in &elements {
        match e.name.as_str() {
            "vertex" => {
                read_vertices(&mut records, e, plan.max_points, &mut data)?;
                seen_vertices = true;
            }
            "face" if plan.faces && plan.max_points.is_none() => {
                let list = e
                    .properties
                    .iter()
                    .position(|p| matches!(p.kind, Kind::List { .. }) && (p.name == "vertex_indices" || p.name == "vertex_index"))
                    .ok_or_else(|| bad("the face element has no vertex_indices list"))?;
                data.triangles.reserve(e.count.min(1 << 22));
                for row in 0..e.count {
                    records.record(e, row, &mut values)?;
                    let ids = &values[list];
                    if ids.len() < 3 {
                        return Err(bad(format!("face {row} has {} vertices", ids.len())));
                    }
                    let index = |v: f64| {
                        if (0.0..4_294_967_296.0).contains(&v) {
                            Ok(v as u32)
                        } else {
                            Err(bad(format!("face {row}: index {v}")))
                        }
                    };
                    for k in 1..ids.len() - 1 {
                        data.triangles.push([index(ids[0])?, index(ids[k])?, index(ids[k + 1])?]);
                    }
                }
            }
            _ if seen_vertices && !(plan.faces && plan.max_points.is_none()) => break,
            _ => skip(&mut records, e)?,
        }
    }
    if !seen_vertices {
        return Err(bad("no vertex element"));
    }
    Ok(data)
}

/// Skips an element's records.
fn skip<R: BufRead>(records: &mut Records<'_, R>, e: &Element) -> Result<(), IoError> {
    match (records.format, e.fixed_size()) {
        (Format::Binary { .. }, Some(size)) => {
            let bytes = (size as u64).checked_mul(e.count as u64).ok_or_else(|| bad(format!("element {} is too large", e.name)))?;
            let skipped = std::io::copy(&mut (&mut *records.input).take(bytes), &mut std::io::sink())?;
            if skipped < bytes {
                return Err(bad(format!("the file ends inside element {}", e.name)));
            }
        }
        _ => {
            let mut values = Vec::new();
            for row in 0..e.count {
                records.record(e, row, &mut values)?;
            }
        }
    }
    Ok(())
}

/// Reads the vertex element: x, y, z and, when present, nx, ny, nz, keeping every k-th vertex
/// so that at most `max_points` remain.
fn read_vertices<R: BufRead>(
    records: &mut Records<'_, R>,
    e: &Element,
    max_points: Option<usize>,
    data: &mut PlyData,
) -> Result<(), IoError> {
    let column = |name: &str| e.scalar(name).ok_or_else(|| bad(format!("the vertex element has no numeric {name}")));
    let xyz = [column("x")?, column("y")?, column("z")?];
    let normal = match (e.scalar("nx"), e.scalar("ny"), e.scalar("nz")) {
        (Some(a), Some(b), Some(c)) => Some([a, b, c]),
        _ => None,
    };
    let stride = max_points.map_or(1, |m| e.count.div_ceil(m.max(1)).max(1));
    let kept = e.count.div_ceil(stride);
    data.positions.reserve(kept.min(1 << 20));
    if normal.is_some() {
        data.normals.reserve(kept.min(1 << 20));
    }
    match (records.format, e.fixed_size()) {
        (Format::Binary { big_endian }, Some(size)) => {
            // Byte offset and type of each property in the record.
            let mut offsets = Vec::with_capacity(e.properties.len());
            let mut at = 0;
            for p in &e.properties {
                let Kind::Scalar(s) = p.kind else { unreachable!("fixed_size has only scalars") };
                offsets.push((at, s));
                at += s.size();
            }
            let decode = |record: &[u8], k: usize| {
                let (o, s) = offsets[k];
                s.decode(&record[o..], big_endian)
            };
            // Blocks of records, whole records only: 1 MiB buffers stream a file of any size.
            let per_block = ((1 << 20) / size.max(1)).max(1);
            let mut block = vec![0u8; per_block * size];
            let mut row = 0;
            while row < e.count {
                let n = per_block.min(e.count - row);
                let bytes = &mut block[..n * size];
                records.input.read_exact(bytes).map_err(|_| bad(format!("the file ends inside the vertices ({} declared)", e.count)))?;
                for (i, record) in bytes.chunks_exact(size).enumerate() {
                    if (row + i) % stride != 0 {
                        continue;
                    }
                    data.positions.push(Point3::new(decode(record, xyz[0]), decode(record, xyz[1]), decode(record, xyz[2])));
                    if let Some([a, b, c]) = normal {
                        data.normals.push(Vector3::new(decode(record, a), decode(record, b), decode(record, c)));
                    }
                }
                row += n;
            }
        }
        _ => {
            let mut values = Vec::new();
            for row in 0..e.count {
                records.record(e, row, &mut values)?;
                if row % stride != 0 {
                    continue;
                }
                data.positions.push(Point3::new(values[xyz[0]][0], values[xyz[1]][0], values[xyz[2]][0]));
                if let Some([a, b, c]) = normal {
                    data.normals.push(Vector3::new(values[a][0], values[b][0], values[c][0]));
                }
            }
        }
    }
    Ok(())
}

/// Reads a PLY mesh (or a cloud: a mesh without triangles).
pub(crate) fn read<R: BufRead>(input: &mut R) -> Result<TriMesh, IoError> {
    let data = read_data(input, ReadPlan { faces: true, max_points: None })?;
    validated(TriMesh { positions: data.positions, normals: data.normals, triangles: data.triangles }, "PLY")
}

/// Writes `mesh` (normals when it has one per vertex, optional 8-bit colours) as PLY, binary
/// little-endian or ASCII.
pub(crate) fn write<W: Write>(out: &mut W, mesh: &TriMesh, colors: Option<&[[f32; 3]]>, binary: bool) -> Result<(), IoError> {
    let normals = (mesh.normals.len() == mesh.positions.len()).then_some(&mesh.normals);
    let mut head = format!(
        "ply\nformat {} 1.0\ncomment supershape\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\n",
        if binary { "binary_little_endian" } else { "ascii" },
        mesh.positions.len()
    );
    if normals.is_some() {
        head += "property double nx\nproperty double ny\nproperty double nz\n";
    }
    if colors.is_some() {
        head += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    }
    head += &format!("element face {}\nproperty list uchar uint vertex_indices\nend_header\n", mesh.triangles.len());
    let mut out = std::io::BufWriter::with_capacity(1 << 20, out);
    out.write_all(head.as_bytes())?;
    let byte = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
    for (i, p) in mesh.positions.iter().enumerate() {
        let n = normals.map(|n| n[i]);
        let rgb = colors.map(|c| c[i].map(byte));
        if binary {
            for v in [p.x, p.y, p.z].into_iter().chain(n.iter().flat_map(|n| [n.x, n.y, n.z])) {
                out.write_all(&v.to_le_bytes())?;
            }
            if let Some(rgb) = rgb {
                out.write_all(&rgb)?;
            }
        } else {
            write!(out, "{} {} {}", p.x, p.y, p.z)?;
            if let Some(n) = n {
                write!(out, " {} {} {}", n.x, n.y, n.z)?;
            }
            if let Some([r, g, b]) = rgb {
                write!(out, " {r} {g} {b}")?;
            }
            writeln!(out)?;
        }
    }
    for t in &mesh.triangles {
        if binary {
            out.write_all(&[3])?;
            for i in t {
                out.write_all(&i.to_le_bytes())?;
            }
        } else {
            writeln!(out, "3 {} {} {}", t[0], t[1], t[2])?;
        }
    }
    out.flush()?;
    Ok(())
}
