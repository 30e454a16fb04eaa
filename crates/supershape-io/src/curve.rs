//! 2D polylines as SVG and CSV.

use crate::IoError;
use nalgebra::Point2;
use std::io::Write;

/// Writes a polyline as an SVG document: y points up (the drawing is flipped into SVG's
/// y-down frame), the view box fits the curve with a 5 % margin, the stroke is 0.4 % of the
/// larger extent. A closed curve becomes a filled path ending in `Z`.
pub fn write_svg<W: Write>(out: &mut W, points: &[Point2<f64>], closed: bool) -> Result<(), IoError> {
    let finite: Vec<&Point2<f64>> = points.iter().filter(|p| p.x.is_finite() && p.y.is_finite()).collect();
    if finite.len() < 2 || finite.len() != points.len() {
        return Err(IoError::Unsupported("an SVG curve needs at least two points, all finite".into()));
    }
    let (mut lo, mut hi) = (*finite[0], *finite[0]);
    for p in &finite {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let extent = (hi.x - lo.x).max(hi.y - lo.y).max(1e-12);
    let margin = 0.05 * extent;
    let (x0, y0) = (lo.x - margin, -(hi.y + margin));
    let (w, h) = (hi.x - lo.x + 2.0 * margin, hi.y - lo.y + 2.0 * margin);
    let mut out = std::io::BufWriter::new(out);
    writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#)?;
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="{x0} {y0} {w} {h}" width="512" height="{}">"#,
        (512.0 * h / w).round().max(1.0)
    )?;
    let fill = if closed { "#f2c9a0" } else { "none" };
    write!(
        out,
        r##"<path fill="{fill}" fill-rule="evenodd" stroke="#8a4b14" stroke-width="{}" stroke-linejoin="round" d=""##,
        0.004 * extent
    )?;
    for (i, p) in points.iter().enumerate() {
        write!(out, "{}{} {}", if i == 0 { "M" } else { " L" }, p.x, -p.y)?;
    }
    writeln!(out, "{}\"/>\n</svg>", if closed { " Z" } else { "" })?;
    out.flush()?;
    Ok(())
}

/// Writes a polyline as CSV with a header `x,y`, full round-trip precision.
pub fn write_csv<W: Write>(out: &mut W, points: &[Point2<f64>]) -> Result<(), IoError> {
    let mut out = std::io::BufWriter::new(out);
    writeln!(out, "x,y")?;
    for p in points {
        writeln!(out, "{},{}", p.x, p.y)?;
    }
    out.flush()?;
    Ok(())
}
