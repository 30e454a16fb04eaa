//! SVG outlines as drawing programs write them: every basic shape (`path` with every command,
//! arcs included, `rect` with rounded corners, `circle`, `ellipse`, `polygon`, `polyline`), each
//! placed by its nested `transform`s (translate, scale, rotate, skewX/Y, matrix) and `<use>`
//! references, lengths in any unit, holes found by the fill rule.
//!
//! Written on roxmltree and svgtypes (which parse the XML, paths, transforms and lengths in f64)
//! rather than usvg, which resolves the same things but into f32 paths: a shape written as a
//! `<circle>` and as a `<path>` of arcs must give the same outline to 1e-9, and f32 keeps 1e-7.
//!
//! Coordinates are the root's user units (its viewBox's), y flipped to point up. Curves are
//! flattened exactly onto the curve (arcs and ellipses at a fixed angular step from the
//! ellipse's own axis, so a circle and the same circle as four arcs give the same points;
//! Béziers at 64 steps each), then every edge is cut into equal pieces no longer than 1/1024 of
//! its loop's perimeter: a polygon of four corners is an outline of 1 024 points along its
//! edges, and the pieces depend only on the edges, not on where the loop was started.

use crate::IoError;
use nalgebra::{Matrix3, Point2, Vector3};
use std::f64::consts::TAU;
use std::str::FromStr;
use supershape::measure::signed_area;

/// One filled region of an SVG: an outer boundary and the holes the fill rule cuts from it.
#[derive(Clone, Debug, PartialEq)]
pub struct SvgShape {
    /// The outer boundary, counter-clockwise (y up), starting at its lowest-x point.
    pub outline: Vec<Point2<f64>>,
    /// Boundaries of the holes inside it, clockwise.
    pub holes: Vec<Vec<Point2<f64>>>,
    /// The element it came from (`path#id`, `circle`, …).
    pub element: String,
}

/// An SVG document's filled regions, largest outer area first, and its units.
#[derive(Clone, Debug, PartialEq)]
pub struct SvgOutlines {
    /// The regions.
    pub shapes: Vec<SvgShape>,
    /// Millimetres per user unit, from the root's `width` and `viewBox` (CSS units: 96 px per
    /// inch when the size is in px or has no unit).
    pub mm_per_unit: f64,
    /// How the units were read, for the notes.
    pub units: String,
}

/// Angular step of flattened arcs: 256 per turn.
const ARC_STEPS_PER_TURN: f64 = 256.0;
/// Pieces per Bézier segment.
const BEZIER_STEPS: usize = 64;
/// Edges are cut to at most the perimeter over this.
const DENSITY: f64 = 1024.0;
/// Depth of `<use>` references followed (they may refer to each other).
const MAX_USE_DEPTH: usize = 8;

/// The elements whose content is not drawn where it stands.
const NOT_RENDERED: [&str; 14] = [
    "defs",
    "clipPath",
    "mask",
    "pattern",
    "marker",
    "symbol",
    "metadata",
    "title",
    "desc",
    "style",
    "linearGradient",
    "radialGradient",
    "filter",
    "namedview",
];

/// Every filled region of an SVG document (see the module's doc).
pub fn parse_svg_outlines(text: &str) -> Result<SvgOutlines, IoError> {
    // Matplotlib, Illustrator and Inkscape's plain SVG start with a DOCTYPE: allowed (roxmltree
    // expands no external entity, and bounds the internal ones).
    let options = roxmltree::ParsingOptions { allow_dtd: true, ..roxmltree::ParsingOptions::default() };
    let document = roxmltree::Document::parse_with_options(text, options).map_err(|e| IoError::malformed("SVG", e.to_string()))?;
    let root = document.root_element();
    if root.tag_name().name() != "svg" {
        return Err(IoError::malformed("SVG", format!("the root element is <{}>, not <svg>", root.tag_name().name())));
    }
    let view_box = match root.attribute("viewBox") {
        Some(v) => Some(svgtypes::ViewBox::from_str(v).map_err(|e| IoError::malformed("SVG viewBox", e.to_string()))?),
        None => None,
    };
    let viewport = view_box.map_or([100.0, 100.0], |v| [v.w, v.h]);
    let reader = Reader { document: &document, viewport };
    let (mm_per_unit, units) = units(&root, view_box.as_ref());
    let mut loops = Vec::new();
    reader.walk(root, Matrix3::identity(), 0, &mut loops)?;
    let mut shapes = Vec::new();
    for element in loops {
        shapes.extend(regions(element));
    }
    if shapes.is_empty() {
        return Err(IoError::malformed("SVG", "no path, polygon, polyline, rect, circle or ellipse enclosing an area"));
    }
    shapes.sort_by(|a, b| signed_area(&b.outline).total_cmp(&signed_area(&a.outline)));
    Ok(SvgOutlines { shapes, mm_per_unit, units })
}

/// Millimetres per user unit and a sentence saying so.
fn units(root: &roxmltree::Node, view_box: Option<&svgtypes::ViewBox>) -> (f64, String) {
    let px_mm = 25.4 / 96.0;
    let width = root.attribute("width").and_then(|w| svgtypes::Length::from_str(w).ok());
    let absolute = width.and_then(|w| unit_px(w.unit).map(|px| (w, px * w.number)));
    match (absolute, view_box) {
        (Some((w, width_px)), Some(v)) if v.w > 0.0 && width_px > 0.0 => {
            let mm = width_px * px_mm / v.w;
            (mm, format!("1 user unit = {mm:.6} mm (width {}{} over a viewBox {} wide)", w.number, unit_name(w.unit), v.w))
        }
        (Some((w, width_px)), None) if w.number > 0.0 => {
            let mm = width_px / w.number * px_mm;
            (mm, format!("1 user unit = {mm:.6} mm (width in {}, no viewBox)", unit_name(w.unit)))
        }
        _ => (px_mm, format!("1 user unit = 1 px = {px_mm:.6} mm (no absolute width)")),
    }
}

/// CSS pixels per unit of an absolute length (font-relative units as 16 px per em).
fn unit_px(unit: svgtypes::LengthUnit) -> Option<f64> {
    use svgtypes::LengthUnit as U;
    match unit {
        U::None | U::Px => Some(1.0),
        U::Mm => Some(96.0 / 25.4),
        U::Cm => Some(96.0 / 2.54),
        U::In => Some(96.0),
        U::Pt => Some(4.0 / 3.0),
        U::Pc => Some(16.0),
        U::Em => Some(16.0),
        U::Ex => Some(8.0),
        U::Percent => None,
    }
}

fn unit_name(unit: svgtypes::LengthUnit) -> &'static str {
    use svgtypes::LengthUnit as U;
    match unit {
        U::None => "",
        U::Px => "px",
        U::Mm => "mm",
        U::Cm => "cm",
        U::In => "in",
        U::Pt => "pt",
        U::Pc => "pc",
        U::Em => "em",
        U::Ex => "ex",
        U::Percent => "%",
    }
}

/// The closed loops of one element, world coordinates (y up), and its fill rule.
struct ElementLoops {
    loops: Vec<Vec<Point2<f64>>>,
    even_odd: bool,
    name: String,
}

struct Reader<'a, 'input> {
    document: &'a roxmltree::Document<'input>,
    /// The viewBox's width and height, for percentages.
    viewport: [f64; 2],
}

/// Along which extent a percentage length is taken.
#[derive(Clone, Copy)]
enum Axis {
    X,
    Y,
    Diagonal,
}

impl Reader<'_, '_> {
    fn walk(&self, node: roxmltree::Node, parent: Matrix3<f64>, uses: usize, out: &mut Vec<ElementLoops>) -> Result<(), IoError> {
        let name = node.tag_name().name();
        if NOT_RENDERED.contains(&name) || style(&node, "display").as_deref() == Some("none") {
            return Ok(());
        }
        let mut ctm = parent * transform(&node)?;
        if name == "use" {
            if uses >= MAX_USE_DEPTH {
                return Err(IoError::malformed("SVG", format!("<use> references nested deeper than {MAX_USE_DEPTH} (a cycle?)")));
            }
            let href = node.attribute("href").or_else(|| node.attribute(("http://www.w3.org/1999/xlink", "href")));
            let Some(id) = href.and_then(|h| h.strip_prefix('#')) else { return Ok(()) };
            let Some(target) = self.document.descendants().find(|n| n.attribute("id") == Some(id)) else { return Ok(()) };
            ctm *= translation(self.length(&node, "x", Axis::X, 0.0)?, self.length(&node, "y", Axis::Y, 0.0)?);
            // A <symbol> referenced by <use> is drawn: its children, not the symbol itself.
            if target.tag_name().name() == "symbol" {
                for child in target.children().filter(roxmltree::Node::is_element) {
                    self.walk(child, ctm, uses + 1, out)?;
                }
                return Ok(());
            }
            return self.walk(target, ctm, uses + 1, out);
        }
        let local = self.element_loops(&node)?;
        if !local.is_empty() && drawn(&node) {
            let flip = |p: &Point2<f64>| {
                let q = ctm * Vector3::new(p.x, p.y, 1.0);
                Point2::new(q.x, -q.y)
            };
            let loops: Vec<Vec<Point2<f64>>> = local.iter().map(|l| densified(&l.iter().map(flip).collect::<Vec<_>>())).collect();
            let id = node.attribute("id").map_or(String::new(), |id| format!("#{id}"));
            let even_odd = inherited(&node, "fill-rule").as_deref() == Some("evenodd");
            out.push(ElementLoops { loops, even_odd, name: format!("{name}{id}") });
        }
        for child in node.children().filter(roxmltree::Node::is_element) {
            self.walk(child, ctm, uses, out)?;
        }
        Ok(())
    }

    /// A length attribute in user units (`default` when absent).
    fn length(&self, node: &roxmltree::Node, attribute: &str, axis: Axis, default: f64) -> Result<f64, IoError> {
        let Some(text) = node.attribute(attribute) else { return Ok(default) };
        let length = svgtypes::Length::from_str(text)
            .map_err(|e| IoError::malformed("SVG", format!("<{}> {attribute}={text:?}: {e}", node.tag_name().name())))?;
        let value = match unit_px(length.unit) {
            Some(px) => length.number * px,
            None => {
                let [w, h] = self.viewport;
                let extent = match axis {
                    Axis::X => w,
                    Axis::Y => h,
                    Axis::Diagonal => ((w * w + h * h) / 2.0).sqrt(),
                };
                length.number / 100.0 * extent
            }
        };
        if !value.is_finite() {
            return Err(IoError::malformed("SVG", format!("<{}> {attribute}={text:?} is not finite", node.tag_name().name())));
        }
        Ok(value)
    }

    /// An ellipse's or a rounded rectangle's `rx`, `ry` (SVG 2: an absent or `auto` radius takes
    /// the other's value; neither is 0).
    fn radii(&self, node: &roxmltree::Node) -> Result<(f64, f64), IoError> {
        let given = |name| node.attribute(name).filter(|v| *v != "auto").is_some();
        Ok(match (given("rx"), given("ry")) {
            (true, true) => (self.length(node, "rx", Axis::X, 0.0)?, self.length(node, "ry", Axis::Y, 0.0)?),
            (true, false) => (self.length(node, "rx", Axis::X, 0.0)?, self.length(node, "rx", Axis::X, 0.0)?),
            (false, true) => (self.length(node, "ry", Axis::Y, 0.0)?, self.length(node, "ry", Axis::Y, 0.0)?),
            (false, false) => (0.0, 0.0),
        })
    }

    /// The element's closed loops in its own coordinates (empty for anything that is not a shape).
    fn element_loops(&self, node: &roxmltree::Node) -> Result<Vec<Vec<Point2<f64>>>, IoError> {
        let len = |attribute, axis| self.length(node, attribute, axis, 0.0);
        Ok(match node.tag_name().name() {
            "path" => path_loops(node.attribute("d").unwrap_or(""))?,
            "polygon" | "polyline" => {
                let points: Vec<Point2<f64>> =
                    svgtypes::PointsParser::from(node.attribute("points").unwrap_or("")).map(|(x, y)| Point2::new(x, y)).collect();
                vec![points]
            }
            "circle" => {
                let r = len("r", Axis::Diagonal)?;
                vec![ellipse(Point2::new(len("cx", Axis::X)?, len("cy", Axis::Y)?), r, r)]
            }
            "ellipse" => {
                let (rx, ry) = self.radii(node)?;
                vec![ellipse(Point2::new(len("cx", Axis::X)?, len("cy", Axis::Y)?), rx, ry)]
            }
            "rect" => {
                let (x, y, w, h) = (len("x", Axis::X)?, len("y", Axis::Y)?, len("width", Axis::X)?, len("height", Axis::Y)?);
                let (rx, ry) = self.radii(node)?;
                if w > 0.0 && h > 0.0 {
                    vec![rounded_rect(x, y, w, h, rx.clamp(0.0, w / 2.0), ry.clamp(0.0, h / 2.0))]
                } else {
                    vec![]
                }
            }
            _ => vec![],
        }
        .into_iter()
        .filter(|l| l.len() >= 2 && l.iter().all(|p| p.x.is_finite() && p.y.is_finite()))
        .collect())
    }
}

/// The element's own `transform` as a 3×3 matrix.
fn transform(node: &roxmltree::Node) -> Result<Matrix3<f64>, IoError> {
    let Some(text) = node.attribute("transform") else { return Ok(Matrix3::identity()) };
    let t = svgtypes::Transform::from_str(text)
        .map_err(|e| IoError::malformed("SVG", format!("<{}> transform={text:?}: {e}", node.tag_name().name())))?;
    Ok(Matrix3::new(t.a, t.c, t.e, t.b, t.d, t.f, 0.0, 0.0, 1.0))
}

fn translation(x: f64, y: f64) -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, x, 0.0, 1.0, y, 0.0, 0.0, 1.0)
}

/// A presentation property from the element's `style` or its attribute.
fn style(node: &roxmltree::Node, property: &str) -> Option<String> {
    let from_style = node.attribute("style").and_then(|s| {
        s.split(';').filter_map(|d| d.split_once(':')).find(|(k, _)| k.trim() == property).map(|(_, v)| v.trim().to_string())
    });
    from_style.or_else(|| node.attribute(property).map(|v| v.trim().to_string()))
}

/// Whether a shape shows on white paper: filled or stroked in a colour other than white, not
/// fully transparent. Plotting libraries draw the figure's and the axes' backgrounds as white
/// rectangles, which are not the outline wanted.
fn drawn(node: &roxmltree::Node) -> bool {
    let opaque = |property: &str| inherited(node, property).and_then(|v| v.parse::<f64>().ok()).is_none_or(|o| o > 0.0);
    let visible = |paint: Option<String>, opacity: &str| {
        let paint = paint.map(|p| p.to_ascii_lowercase().replace(' ', ""));
        let white = matches!(paint.as_deref(), Some("none" | "transparent" | "white" | "#fff" | "#ffffff" | "rgb(255,255,255)"));
        !white && opaque(opacity)
    };
    let fill = visible(Some(inherited(node, "fill").unwrap_or_else(|| "black".into())), "fill-opacity");
    let stroke = inherited(node, "stroke").is_some() && visible(inherited(node, "stroke"), "stroke-opacity");
    (fill || stroke) && opaque("opacity")
}

/// A property inherited from the nearest ancestor that sets it.
fn inherited(node: &roxmltree::Node, property: &str) -> Option<String> {
    node.ancestors().filter(roxmltree::Node::is_element).find_map(|n| style(&n, property)).filter(|v| v != "inherit")
}

/// An ellipse about `centre`, from angle 0 (the +x end of the rx axis) in the SVG's direction.
fn ellipse(centre: Point2<f64>, rx: f64, ry: f64) -> Vec<Point2<f64>> {
    if !(rx > 0.0 && ry > 0.0) {
        return vec![];
    }
    let mut points = vec![Point2::new(centre.x + rx, centre.y)];
    arc_points(centre, rx, ry, 0.0, 0.0, TAU, &mut points);
    points.pop(); // the end is the start
    points
}

/// A rectangle with corners rounded by quarter ellipses of radii rx, ry, clockwise on screen
/// from (x + rx, y), as SVG's own equivalent path runs.
fn rounded_rect(x: f64, y: f64, w: f64, h: f64, rx: f64, ry: f64) -> Vec<Point2<f64>> {
    if rx == 0.0 || ry == 0.0 {
        return vec![Point2::new(x, y), Point2::new(x + w, y), Point2::new(x + w, y + h), Point2::new(x, y + h)];
    }
    let quarter = TAU / 4.0;
    let mut points = vec![Point2::new(x + rx, y)];
    // Corners: top right, bottom right, bottom left, top left (y down), each a quarter turn.
    let corners =
        [(x + w - rx, y + ry, -quarter), (x + w - rx, y + h - ry, 0.0), (x + rx, y + h - ry, quarter), (x + rx, y + ry, 2.0 * quarter)];
    for (cx, cy, from) in corners {
        points.push(Point2::new(cx + rx * from.cos(), cy + ry * from.sin()));
        arc_points(Point2::new(cx, cy), rx, ry, 0.0, from, quarter, &mut points);
    }
    points.pop();
    points
}

/// Points of the arc of the ellipse (centre, radii, x-axis rotation φ) from angle θ0 through
/// Δθ, the first left out, at the fixed angular step (a whole number of steps where Δθ is one
/// within rounding).
fn arc_points(centre: Point2<f64>, rx: f64, ry: f64, phi: f64, theta0: f64, delta: f64, out: &mut Vec<Point2<f64>>) {
    let steps = ((delta.abs() / TAU * ARC_STEPS_PER_TURN) - 1e-9).ceil().max(1.0) as usize;
    let (sin_phi, cos_phi) = phi.sin_cos();
    for k in 1..=steps {
        let theta = theta0 + delta * k as f64 / steps as f64;
        let (s, c) = theta.sin_cos();
        out.push(Point2::new(centre.x + rx * c * cos_phi - ry * s * sin_phi, centre.y + rx * c * sin_phi + ry * s * cos_phi));
    }
}

/// The SVG arc from `from` to `to` (SVG 1.1 F.6.5: endpoint to centre parameterisation, radii
/// scaled up when too small), appended without its start.
#[allow(clippy::too_many_arguments)]
fn svg_arc(from: Point2<f64>, rx: f64, ry: f64, rotation_deg: f64, large: bool, sweep: bool, to: Point2<f64>, out: &mut Vec<Point2<f64>>) {
    let (mut rx, mut ry) = (rx.abs(), ry.abs());
    if from == to {
        return;
    }
    if rx == 0.0 || ry == 0.0 {
        out.push(to);
        return;
    }
    let phi = rotation_deg.to_radians();
    let (sin_phi, cos_phi) = phi.sin_cos();
    let (dx, dy) = ((from.x - to.x) / 2.0, (from.y - to.y) / 2.0);
    let (x1, y1) = (cos_phi * dx + sin_phi * dy, -sin_phi * dx + cos_phi * dy);
    let lambda = (x1 / rx).powi(2) + (y1 / ry).powi(2);
    if lambda > 1.0 {
        (rx, ry) = (rx * lambda.sqrt(), ry * lambda.sqrt());
    }
    let numerator = (rx * ry).powi(2) - (rx * y1).powi(2) - (ry * x1).powi(2);
    let denominator = (rx * y1).powi(2) + (ry * x1).powi(2);
    let mut factor = (numerator / denominator).max(0.0).sqrt();
    if large == sweep {
        factor = -factor;
    }
    let (cx1, cy1) = (factor * rx * y1 / ry, -factor * ry * x1 / rx);
    let centre = Point2::new(cos_phi * cx1 - sin_phi * cy1 + (from.x + to.x) / 2.0, sin_phi * cx1 + cos_phi * cy1 + (from.y + to.y) / 2.0);
    let angle = |ux: f64, uy: f64| uy.atan2(ux);
    let theta0 = angle((x1 - cx1) / rx, (y1 - cy1) / ry);
    let mut delta = angle((-x1 - cx1) / rx, (-y1 - cy1) / ry) - theta0;
    if sweep && delta < 0.0 {
        delta += TAU;
    } else if !sweep && delta > 0.0 {
        delta -= TAU;
    }
    arc_points(centre, rx, ry, phi, theta0, delta, out);
    // The last point is the end point given, not its recomputation.
    if let Some(last) = out.last_mut() {
        *last = to;
    }
}

/// The subpaths of a path's `d`, every command of SVG 1.1 (relative ones too), each as a loop.
fn path_loops(d: &str) -> Result<Vec<Vec<Point2<f64>>>, IoError> {
    use svgtypes::PathSegment as S;
    let mut loops = Vec::new();
    let mut current: Vec<Point2<f64>> = Vec::new();
    let mut at = Point2::origin();
    let mut start = Point2::origin();
    // The reflected control point of S and T (the previous C's or Q's second control point).
    let (mut last_cubic, mut last_quadratic): (Option<Point2<f64>>, Option<Point2<f64>>) = (None, None);
    for segment in svgtypes::PathParser::from(d) {
        let segment = segment.map_err(|e| IoError::malformed("SVG path", e.to_string()))?;
        let point = |abs: bool, x: f64, y: f64| if abs { Point2::new(x, y) } else { Point2::new(at.x + x, at.y + y) };
        let (mut cubic, mut quadratic) = (None, None);
        match segment {
            S::MoveTo { abs, x, y } => {
                if current.len() > 1 {
                    loops.push(std::mem::take(&mut current));
                }
                current.clear();
                at = point(abs, x, y);
                start = at;
                current.push(at);
            }
            S::LineTo { abs, x, y } => {
                at = point(abs, x, y);
                current.push(at);
            }
            S::HorizontalLineTo { abs, x } => {
                at = Point2::new(if abs { x } else { at.x + x }, at.y);
                current.push(at);
            }
            S::VerticalLineTo { abs, y } => {
                at = Point2::new(at.x, if abs { y } else { at.y + y });
                current.push(at);
            }
            S::CurveTo { abs, x1, y1, x2, y2, x, y } => {
                let (p1, p2, p3) = (point(abs, x1, y1), point(abs, x2, y2), point(abs, x, y));
                bezier(&[at, p1, p2, p3], &mut current);
                (at, cubic) = (p3, Some(p2));
            }
            S::SmoothCurveTo { abs, x2, y2, x, y } => {
                let p1 = last_cubic.map_or(at, |c| Point2::from(2.0 * at.coords - c.coords));
                let (p2, p3) = (point(abs, x2, y2), point(abs, x, y));
                bezier(&[at, p1, p2, p3], &mut current);
                (at, cubic) = (p3, Some(p2));
            }
            S::Quadratic { abs, x1, y1, x, y } => {
                let (p1, p2) = (point(abs, x1, y1), point(abs, x, y));
                bezier(&[at, p1, p2], &mut current);
                (at, quadratic) = (p2, Some(p1));
            }
            S::SmoothQuadratic { abs, x, y } => {
                let p1 = last_quadratic.map_or(at, |c| Point2::from(2.0 * at.coords - c.coords));
                let p2 = point(abs, x, y);
                bezier(&[at, p1, p2], &mut current);
                (at, quadratic) = (p2, Some(p1));
            }
            S::EllipticalArc { abs, rx, ry, x_axis_rotation, large_arc, sweep, x, y } => {
                let to = point(abs, x, y);
                svg_arc(at, rx, ry, x_axis_rotation, large_arc, sweep, to, &mut current);
                at = to;
            }
            S::ClosePath { .. } => {
                if current.len() > 1 {
                    loops.push(std::mem::take(&mut current));
                }
                // A command after Z starts at the subpath's start.
                at = start;
                current.push(at);
            }
        }
        (last_cubic, last_quadratic) = (cubic, quadratic);
    }
    if current.len() > 1 {
        loops.push(current);
    }
    Ok(loops)
}

/// A Bézier curve of any degree by de Casteljau's points at 64 equal parameter steps, its start
/// left out.
fn bezier(control: &[Point2<f64>], out: &mut Vec<Point2<f64>>) {
    for k in 1..=BEZIER_STEPS {
        let t = k as f64 / BEZIER_STEPS as f64;
        let mut p: Vec<Point2<f64>> = control.to_vec();
        while p.len() > 1 {
            p = p.windows(2).map(|w| Point2::from(w[0].coords * (1.0 - t) + w[1].coords * t)).collect();
        }
        out.push(p[0]);
    }
}

/// A closed loop without repeated points, every edge (the closing one too) cut into equal
/// pieces of at most perimeter/1024, in the input's order and orientation.
fn densified(points: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut corners: Vec<Point2<f64>> = Vec::with_capacity(points.len());
    for &p in points {
        if corners.last() != Some(&p) {
            corners.push(p);
        }
    }
    while corners.len() > 1 && corners.first() == corners.last() {
        corners.pop();
    }
    // A corner where the loop goes straight on is no corner: [a, b] and [b, c] are one edge
    // (a side drawn in two strokes, or a rectangle started mid-side).
    let mut k = 0;
    while corners.len() > 3 && k < corners.len() {
        let n = corners.len();
        let (a, b, c) = (corners[(k + n - 1) % n], corners[k], corners[(k + 1) % n]);
        let (u, v) = (b - a, c - b);
        if (u.perp(&v)).abs() <= 1e-12 * u.norm() * v.norm() && u.dot(&v) > 0.0 {
            corners.remove(k);
        } else {
            k += 1;
        }
    }
    if corners.len() < 3 {
        return corners;
    }
    let n = corners.len();
    let perimeter: f64 = (0..n).map(|i| (corners[(i + 1) % n] - corners[i]).norm()).sum();
    let step = perimeter / DENSITY;
    let mut out = Vec::new();
    for i in 0..n {
        let (a, b) = (corners[i], corners[(i + 1) % n]);
        // Tolerant of rounding: an edge of exactly k steps is cut into k pieces, not k + 1.
        let pieces = (((b - a).norm() / step) - 1e-9).ceil().max(1.0) as usize;
        out.extend((0..pieces).map(|k| a + (b - a) * (k as f64 / pieces as f64)));
    }
    out
}

/// Counter-clockwise and from its smallest point: the same loop whichever way it was written.
fn canonical(mut points: Vec<Point2<f64>>) -> Vec<Point2<f64>> {
    if signed_area(&points) < 0.0 {
        points.reverse();
    }
    if let Some(first) = (0..points.len()).min_by(|&i, &j| points[i].x.total_cmp(&points[j].x).then(points[i].y.total_cmp(&points[j].y))) {
        points.rotate_left(first);
    }
    points
}

/// Whether `p` is inside the polygon (crossing number).
fn contains(polygon: &[Point2<f64>], p: &Point2<f64>) -> bool {
    let mut inside = false;
    let n = polygon.len();
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            inside = !inside;
        }
    }
    inside
}

/// The filled regions of one element's loops: each loop's winding number just inside it and
/// just outside it (the sum of the orientations of the loops that contain it) decide, by the
/// fill rule, whether it bounds a filled region from outside (an outline) or from inside (a
/// hole); a hole belongs to the smallest outline containing it.
fn regions(element: ElementLoops) -> Vec<SvgShape> {
    let loops: Vec<Vec<Point2<f64>>> = element.loops.into_iter().filter(|l| l.len() >= 3 && signed_area(l).abs() > 0.0).collect();
    let orientation: Vec<i32> = loops.iter().map(|l| if signed_area(l) > 0.0 { 1 } else { -1 }).collect();
    let area: Vec<f64> = loops.iter().map(|l| signed_area(l).abs()).collect();
    // Loop i lies in loop j when j is larger and holds i's first point.
    let within = |i: usize, j: usize| i != j && area[j] > area[i] && contains(&loops[j], &loops[i][0]);
    let filled = |winding: i32| if element.even_odd { winding % 2 != 0 } else { winding != 0 };
    let mut outlines = Vec::new();
    let mut holes = Vec::new();
    for i in 0..loops.len() {
        let outside: i32 = (0..loops.len()).filter(|&j| within(i, j)).map(|j| orientation[j]).sum();
        // Even-odd counts crossings, not their direction.
        let (outside, inside) = if element.even_odd {
            let depth = (0..loops.len()).filter(|&j| within(i, j)).count() as i32;
            (depth, depth + 1)
        } else {
            (outside, outside + orientation[i])
        };
        match (filled(outside), filled(inside)) {
            (false, true) => outlines.push(i),
            (true, false) => holes.push(i),
            _ => {}
        }
    }
    let mut shapes: Vec<SvgShape> =
        outlines.iter().map(|&i| SvgShape { outline: canonical(loops[i].clone()), holes: vec![], element: element.name.clone() }).collect();
    for h in holes {
        let owner =
            (0..outlines.len()).filter(|&k| within(h, outlines[k])).min_by(|&a, &b| area[outlines[a]].total_cmp(&area[outlines[b]]));
        if let Some(k) = owner {
            let mut hole = canonical(loops[h].clone());
            hole.reverse();
            shapes[k].holes.push(hole);
        }
    }
    shapes
}
