//! Reading 2D outlines for fitting: point lists (CSV / TXT), SVG files (every filled region,
//! see `svg.rs`) and images (PNG / JPEG silhouettes: a dark object on
//! a light ground).

use crate::IoError;
use nalgebra::Point2;
use std::path::Path;
use supershape::measure::signed_area;

/// An outline as read: its points (in order along it where the source has an order) and what
/// the reader noticed.
#[derive(Clone, Debug, PartialEq)]
pub struct OutlineInput {
    /// The points; y up (images and SVG are flipped from their y-down pixels).
    pub points: Vec<Point2<f64>>,
    /// Boundaries of holes inside the outline (SVG, by its fill rule), clockwise.
    pub holes: Vec<Vec<Point2<f64>>>,
    /// Millimetres per unit of the points, where the file says (SVG's width and viewBox).
    pub mm_per_unit: Option<f64>,
    /// Notes: what was taken as the outline, units, holes, other regions.
    pub notes: Vec<String>,
}

impl OutlineInput {
    /// An outline of `points` with no holes, units or notes.
    pub fn of_points(points: Vec<Point2<f64>>) -> OutlineInput {
        OutlineInput { points, holes: vec![], mm_per_unit: None, notes: vec![] }
    }
}

/// Reads an outline by extension: `.csv`, `.txt`, `.xy` (x,y per line, comma, semicolon or
/// whitespace separated, a header line allowed), `.svg`, `.png`, `.jpg` / `.jpeg`.
pub fn read_outline(path: &Path) -> Result<OutlineInput, IoError> {
    let extension = path.extension().and_then(|e| e.to_str()).unwrap_or_default();
    read_outline_from(&std::fs::read(path)?, extension)
}

/// Every outline a file holds, largest first: each filled region of an SVG; one for the other
/// formats.
pub fn read_outlines(path: &Path) -> Result<Vec<OutlineInput>, IoError> {
    let extension = path.extension().and_then(|e| e.to_str()).unwrap_or_default();
    let bytes = std::fs::read(path)?;
    if extension.eq_ignore_ascii_case("svg") {
        return parse_svg_all(std::str::from_utf8(&bytes).map_err(|_| IoError::malformed("SVG", "not UTF-8 text"))?);
    }
    Ok(vec![read_outline_from(&bytes, extension)?])
}

/// [`read_outline`] of a file's bytes, its format named by `extension`.
pub fn read_outline_from(bytes: &[u8], extension: &str) -> Result<OutlineInput, IoError> {
    let text = || std::str::from_utf8(bytes).map_err(|_| IoError::malformed("outline", "not UTF-8 text"));
    match extension.to_ascii_lowercase().as_str() {
        "csv" | "txt" | "xy" => Ok(OutlineInput::of_points(parse_points(text()?)?)),
        "svg" => parse_svg(text()?),
        "png" | "jpg" | "jpeg" => {
            let image = image::load_from_memory(bytes).map_err(|e| IoError::malformed("image", e.to_string()))?;
            trace_silhouette(&image.to_luma8())
        }
        other => Err(IoError::Unsupported(format!("outline files are .csv, .txt, .xy, .svg, .png or .jpg, not .{other}"))),
    }
}

/// x,y per line; blank lines and `#` comments skipped; a first line that is not numbers is a header.
pub fn parse_points(text: &str) -> Result<Vec<Point2<f64>>, IoError> {
    let mut points = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(|c: char| c == ',' || c == ';' || c.is_whitespace()).filter(|f| !f.is_empty()).collect();
        let parsed: Option<Vec<f64>> = fields.iter().take(2).map(|f| f.parse().ok()).collect();
        match parsed {
            Some(v) if v.len() == 2 && v.iter().all(|x| x.is_finite()) => points.push(Point2::new(v[0], v[1])),
            _ if points.is_empty() && number == 0 => {}
            _ => return Err(IoError::malformed("outline", format!("line {}: expected two finite numbers x,y, got {line:?}", number + 1))),
        }
    }
    if points.is_empty() {
        return Err(IoError::malformed("outline", "no points"));
    }
    Ok(points)
}

/// The largest filled region of an SVG (see [`crate::parse_svg_outlines`]: every basic shape,
/// transforms applied, holes by the fill rule); its holes are kept and named in the notes.
pub fn parse_svg(text: &str) -> Result<OutlineInput, IoError> {
    let mut all = parse_svg_all(text)?;
    let count = all.len();
    let mut first = all.swap_remove(0);
    if count > 1 {
        first.notes.push(format!("{count} filled regions: the largest was taken (--all fits every one)"));
    }
    Ok(first)
}

/// Every filled region of an SVG as an outline, largest first.
pub fn parse_svg_all(text: &str) -> Result<Vec<OutlineInput>, IoError> {
    let svg = crate::svg::parse_svg_outlines(text)?;
    Ok(svg
        .shapes
        .into_iter()
        .map(|shape| {
            let mut notes = vec![format!("<{}>; {}", shape.element, svg.units)];
            if !shape.holes.is_empty() {
                let area: f64 = shape.holes.iter().map(|h| signed_area(h).abs()).sum();
                notes.push(format!("{} hole(s) of area {area:.6} inside the outline, not part of the fit", shape.holes.len()));
            }
            OutlineInput { points: shape.outline, holes: shape.holes, mm_per_unit: Some(svg.mm_per_unit), notes }
        })
        .collect())
}

/// Otsu's threshold of a grey-level histogram.
fn otsu(histogram: &[u64; 256]) -> u8 {
    let total: u64 = histogram.iter().sum();
    let sum: f64 = histogram.iter().enumerate().map(|(i, &h)| i as f64 * h as f64).sum();
    let (mut weight, mut partial, mut best, mut threshold) = (0.0, 0.0, -1.0, 0u8);
    for (i, &h) in histogram.iter().enumerate() {
        weight += h as f64;
        if weight == 0.0 || weight == total as f64 {
            continue;
        }
        partial += i as f64 * h as f64;
        let (mean_low, mean_high) = (partial / weight, (sum - partial) / (total as f64 - weight));
        let between = weight * (total as f64 - weight) * (mean_low - mean_high).powi(2);
        if between > best {
            (best, threshold) = (between, i as u8);
        }
    }
    threshold
}

/// The outer boundary of the largest dark region (Otsu threshold, 8-connected), traced by
/// Moore-neighbour following (holes inside it do not matter: only the outer boundary is traced). Written here rather than
/// taken from imageproc, which would add its dependency tree for one boundary trace.
pub fn trace_silhouette(image: &image::GrayImage) -> Result<OutlineInput, IoError> {
    let (width, height) = (image.width() as i64, image.height() as i64);
    if width < 3 || height < 3 {
        return Err(IoError::malformed("image", "smaller than 3 × 3 pixels"));
    }
    let mut histogram = [0u64; 256];
    for p in image.pixels() {
        histogram[p.0[0] as usize] += 1;
    }
    let threshold = otsu(&histogram);
    let dark = |x: i64, y: i64| x >= 0 && y >= 0 && x < width && y < height && image.get_pixel(x as u32, y as u32).0[0] <= threshold;
    // The largest 8-connected dark component.
    let mut label = vec![0u32; (width * height) as usize];
    let (mut best, mut best_size, mut next) = (0u32, 0usize, 1u32);
    let mut seed_of_best = (0i64, 0i64);
    for y in 0..height {
        for x in 0..width {
            if !dark(x, y) || label[(y * width + x) as usize] != 0 {
                continue;
            }
            let mut stack = vec![(x, y)];
            label[(y * width + x) as usize] = next;
            let mut size = 0;
            while let Some((cx, cy)) = stack.pop() {
                size += 1;
                for (dx, dy) in [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)] {
                    let (nx, ny) = (cx + dx, cy + dy);
                    if dark(nx, ny) && label[(ny * width + nx) as usize] == 0 {
                        label[(ny * width + nx) as usize] = next;
                        stack.push((nx, ny));
                    }
                }
            }
            if size > best_size {
                (best, best_size, seed_of_best) = (next, size, (x, y));
            }
            next += 1;
        }
    }
    let total = (width * height) as usize;
    if best_size < 20 || best_size * 100 > total * 95 || threshold == 255 || threshold == 0 {
        return Err(IoError::malformed("image", "no object found (no dark region clearly apart from a light ground)"));
    }
    let inside = |x: i64, y: i64| x >= 0 && y >= 0 && x < width && y < height && label[(y * width + x) as usize] == best;
    // Moore-neighbour tracing from the first pixel of the region in raster order (its left
    // neighbour is outside), clockwise in image coordinates, until back at the start.
    const AROUND: [(i64, i64); 8] = [(-1, 0), (-1, -1), (0, -1), (1, -1), (1, 0), (1, 1), (0, 1), (-1, 1)];
    let start = seed_of_best;
    let mut boundary = vec![start];
    let (mut current, mut from) = (start, 0usize);
    for _ in 0..4 * total {
        let mut found = None;
        for k in 0..8 {
            let direction = (from + k) % 8;
            let (dx, dy) = AROUND[direction];
            if inside(current.0 + dx, current.1 + dy) {
                found = Some(((current.0 + dx, current.1 + dy), direction));
                break;
            }
        }
        let Some((next_pixel, direction)) = found else { break };
        // Resume the search from the neighbour after the backtrack direction.
        from = (direction + 6) % 8;
        current = next_pixel;
        if current == start {
            break;
        }
        boundary.push(current);
    }
    let mut notes =
        vec![format!("Otsu threshold {threshold}: the largest dark region, {best_size} pixels, {} boundary pixels", boundary.len())];
    if next > 2 {
        notes.push(format!("{} other dark regions ignored", next - 2));
    }
    let points = boundary.into_iter().map(|(x, y)| Point2::new(x as f64 + 0.5, -(y as f64 + 0.5))).collect();
    Ok(OutlineInput { notes, ..OutlineInput::of_points(points) })
}
