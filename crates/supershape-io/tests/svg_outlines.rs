//! SVG outlines as drawing programs write them: one outline written as every basic shape and
//! under nested transforms reads as the same points and fits the same; holes by the fill rule;
//! units; a matplotlib figure.

use nalgebra::Point2;
use supershape::fit::{fit_outline, OutlineOptions};
use supershape::measure::polygon_measures;
use supershape_io::{parse_svg, parse_svg_all, read_outline};

fn svg(body: &str) -> String {
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="100mm" height="100mm" viewBox="0 0 100 100">{body}</svg>"#
    )
}

/// The same points, to `tol`.
fn same(a: &[Point2<f64>], b: &[Point2<f64>], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: point counts");
    let worst = a.iter().zip(b).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max);
    assert!(worst <= tol, "{what}: points {worst:e} apart");
}

/// Every written form reads as the first's points, and fits and measures the same to 1e-9.
fn equivalent(forms: &[(&str, String)]) {
    let base = parse_svg(&svg(&forms[0].1)).unwrap().points;
    let base_fit = fit_outline(&base, &OutlineOptions::default()).unwrap();
    let base_measures = polygon_measures(&base).unwrap();
    for (name, body) in &forms[1..] {
        let points = parse_svg(&svg(body)).unwrap_or_else(|e| panic!("{name}: {e}")).points;
        same(&base, &points, 1e-9, name);
        let f = fit_outline(&points, &OutlineOptions::default()).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(1.0);
        assert!(f.m == base_fit.m && close(f.scale, base_fit.scale), "{name}: m {} scale {} against {}", f.m, f.scale, base_fit.scale);
        assert!(f.n.iter().zip(&base_fit.n).all(|(a, b)| close(*a, *b)), "{name}: n {:?} against {:?}", f.n, base_fit.n);
        assert!(close(f.centre.x, base_fit.centre.x) && close(f.centre.y, base_fit.centre.y), "{name}: centre");
        let m = polygon_measures(&points).unwrap();
        for (a, b) in
            [(m.area, base_measures.area), (m.perimeter, base_measures.perimeter), (m.ix, base_measures.ix), (m.j, base_measures.j)]
        {
            assert!(close(a, b), "{name}: measure {a} against {b}");
        }
    }
}

#[test]
fn a_rectangle_written_six_ways_is_one_outline() {
    equivalent(&[
        ("rect", r#"<rect x="30" y="40" width="40" height="20"/>"#.into()),
        ("polygon", r#"<polygon points="70,60 30,60 30,40 70,40"/>"#.into()),
        ("path, started mid-side", r#"<path d="m 40,40 30,0 0,20 -40,0 0,-20 z"/>"#.into()),
        (
            "nested translate",
            r#"<g transform="translate(-12.5,-30)"><g transform="translate(12.5 30)"><path d="M30 40h40v20H30z"/></g></g>"#.into(),
        ),
        ("scale", r#"<g transform="scale(2)"><rect x="15" y="20" width="20" height="10"/></g>"#.into()),
        ("rotate", r#"<g transform="rotate(90 50 50)"><rect x="40" y="30" width="20" height="40"/></g>"#.into()),
        ("matrix", r#"<g transform="matrix(1 0 0 1 10 0)"><polyline points="20,40 60,40 60,60 20,60"/></g>"#.into()),
    ]);
    // Four corners are an outline of 1 024 points along its edges, not a refusal.
    let points = parse_svg(&svg(r#"<polygon points="0,0 10,0 10,10"/>"#)).unwrap().points;
    assert!(points.len() >= 1024, "{}", points.len());
}

#[test]
fn an_ellipse_written_as_an_element_arcs_a_circle_transformed_and_a_use_is_one_outline() {
    equivalent(&[
        ("ellipse", r#"<ellipse cx="50" cy="50" rx="20" ry="10"/>"#.into()),
        ("four arcs", r#"<path d="M70 50A20 10 0 0 1 50 60A20 10 0 0 1 30 50A20 10 0 0 1 50 40A20 10 0 0 1 70 50Z"/>"#.into()),
        ("relative arcs", r#"<path d="m70 50a20 10 0 0 1 -20 10a20 10 0 0 1 -20 -10a20 10 0 0 1 20 -10a20 10 0 0 1 20 10z"/>"#.into()),
        ("scaled circle", r#"<circle cx="25" cy="50" r="10" transform="translate(50 0) scale(2 1) translate(-25 0)"/>"#.into()),
        ("use", r##"<defs><ellipse id="e" cx="0" cy="0" rx="20" ry="10"/></defs><use xlink:href="#e" x="50" y="50"/>"##.into()),
        ("lengths in mm", r#"<g transform="scale(0.1)"><ellipse cx="500" cy="500" rx="200" ry="100"/></g>"#.into()),
    ]);
    // The 256 flattening points lie on the ellipse (y flipped: up), the rest on its chords.
    let points = parse_svg(&svg(r#"<ellipse cx="50" cy="50" rx="20" ry="10"/>"#)).unwrap().points;
    let on = |p: &Point2<f64>| ((p.x - 50.0) / 20.0).powi(2) + ((p.y + 50.0) / 10.0).powi(2) - 1.0;
    assert_eq!(points.iter().filter(|p| on(p).abs() < 1e-12).count(), 256);
    assert!(points.iter().all(|p| on(p) < 1e-12 && on(p) > -1e-3));
}

#[test]
fn skew_and_rotation_move_every_point_as_the_transform_says() {
    let plain = parse_svg(&svg(r#"<rect x="0" y="0" width="10" height="10"/>"#)).unwrap().points;
    let skewed = parse_svg(&svg(r#"<g transform="skewX(45)"><rect x="0" y="0" width="10" height="10"/></g>"#)).unwrap().points;
    let area = |p: &[Point2<f64>]| polygon_measures(p).unwrap().area;
    assert!((area(&plain) - 100.0).abs() < 1e-9 && (area(&skewed) - 100.0).abs() < 1e-9);
    // x' = x + y on screen; screen y is −y here.
    let top = skewed.iter().map(|p| p.x).fold(f64::MIN, f64::max);
    assert!((top - 20.0).abs() < 1e-9, "{top}");
}

#[test]
fn holes_follow_the_fill_rule() {
    let ring =
        |rule: &str, inner: &str| svg(&format!(r#"<path fill-rule="{rule}" d="M70 50A20 20 0 0 1 30 50A20 20 0 0 1 70 50Z {inner}"/>"#));
    let same_way = "M60 50A10 10 0 0 1 40 50A10 10 0 0 1 60 50Z";
    let other_way = "M60 50A10 10 0 0 0 40 50A10 10 0 0 0 60 50Z";
    let holes = |text: String| parse_svg(&text).unwrap().holes.len();
    assert_eq!(holes(ring("evenodd", same_way)), 1);
    assert_eq!(holes(ring("evenodd", other_way)), 1);
    assert_eq!(holes(ring("nonzero", same_way)), 0, "wound the same way, the inner loop fills");
    assert_eq!(holes(ring("nonzero", other_way)), 1);
    let input = parse_svg(&ring("evenodd", same_way)).unwrap();
    let hole_area = polygon_measures(&input.holes[0]).unwrap().area;
    assert!((hole_area - std::f64::consts::PI * 100.0).abs() < 0.1, "{hole_area}");
    assert!(input.notes.iter().any(|n| n.contains("1 hole")), "{:?}", input.notes);
}

#[test]
fn several_shapes_largest_first_and_units_reported() {
    let text =
        svg(r#"<circle cx="20" cy="20" r="5"/><rect x="50" y="50" width="30" height="30" rx="5"/><path d="M0 0L1 1" stroke="black"/>"#);
    let all = parse_svg_all(&text).unwrap();
    assert_eq!(all.len(), 2);
    assert!(polygon_measures(&all[0].points).unwrap().area > polygon_measures(&all[1].points).unwrap().area);
    // A rounded rectangle's area: the square less four corners of (1 − π/4)·r².
    let rounded = 900.0 - 4.0 * (1.0 - std::f64::consts::FRAC_PI_4) * 25.0;
    assert!((polygon_measures(&all[0].points).unwrap().area - rounded).abs() < 1e-3 * rounded);
    assert_eq!(all[0].mm_per_unit, Some(1.0));
    let inches =
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="4in" height="3in" viewBox="0 0 288 216"><circle cx="9" cy="9" r="4"/></svg>"#;
    let input = parse_svg(inches).unwrap();
    assert!((input.mm_per_unit.unwrap() - 25.4 / 72.0).abs() < 1e-12);
    assert!(input.notes.iter().any(|n| n.contains("0.352778 mm")), "{:?}", input.notes);
}

#[test]
fn hidden_and_background_shapes_are_not_outlines() {
    let text = svg(concat!(
        r#"<rect width="100" height="100" style="fill:#ffffff"/>"#,
        r#"<defs><circle id="c" cx="0" cy="0" r="40"/></defs>"#,
        r#"<circle cx="50" cy="50" r="45" display="none"/>"#,
        r#"<g style="opacity:0"><circle cx="50" cy="50" r="44"/></g>"#,
        r#"<circle cx="50" cy="50" r="10"/>"#
    ));
    let all = parse_svg_all(&text).unwrap();
    assert_eq!(all.len(), 1);
    assert!((polygon_measures(&all[0].points).unwrap().area - std::f64::consts::PI * 100.0).abs() < 0.1);
    let none = svg(r#"<rect width="100" height="100" fill="white"/>"#);
    assert!(parse_svg(&none).unwrap_err().to_string().contains("no path"));
    assert!(parse_svg(&svg(r#"<rect width="x"/>"#)).is_err());
    assert!(parse_svg(&svg(r#"<g transform="rotate(oops)"><circle r="1"/></g>"#)).is_err());
    assert!(parse_svg("<html/>").is_err());
}

#[test]
fn a_matplotlib_figure_gives_its_patch_not_its_background() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/other-tools/matplotlib_ellipse.svg");
    let input = read_outline(&path).unwrap();
    // A DOCTYPE, white figure and axes rectangles, glyphs as <use>d paths: the ellipse is taken.
    let area = polygon_measures(&input.points).unwrap().area;
    let page = 288.0 * 216.0;
    assert!(area > 0.02 * page && area < 0.2 * page, "area {area}");
    let fit = fit_outline(&input.points, &OutlineOptions::default()).unwrap();
    assert!(fit.relative_residual < 2e-3, "an ellipse: residual {}", fit.relative_residual);
    assert!((fit.n[1] - 2.0).abs() < 0.05 && (fit.n[0] - 2.0).abs() < 0.05, "{:?}", fit.n);
    assert!((input.mm_per_unit.unwrap() - 25.4 / 72.0).abs() < 1e-12);
}

#[test]
fn inkscape_paths_are_the_shapes_it_was_given() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/other-tools");
    let read = |name: &str| supershape_io::read_outlines(&dir.join(name)).unwrap();
    let (source, inkscape) = (read("inkscape_source.svg"), read("inkscape_object_to_path.svg"));
    assert_eq!((source.len(), inkscape.len()), (2, 2));
    // The ellipse: Inkscape's four arcs (endpoints written exactly) are the element's points.
    same(&source[0].points, &inkscape[0].points, 1e-9, "the ellipse");
    // The rounded rectangle: Inkscape's Béziers stand for the quarter circles to ~3e-4 of r.
    let (a, b) = (polygon_measures(&source[1].points).unwrap(), polygon_measures(&inkscape[1].points).unwrap());
    assert!((a.area - b.area).abs() < 1e-3 * a.area && (a.perimeter - b.perimeter).abs() < 1e-3 * a.perimeter, "{a:?} {b:?}");
    // The exact area less what the chords cut off: 256 per turn, each ½r²(Δθ − sin Δθ).
    let step = std::f64::consts::TAU / 256.0;
    let chords = 256.0 * 0.5 * 4.0 * (step - step.sin());
    assert!((a.area - (200.0 - (4.0 - std::f64::consts::PI) * 4.0 - chords)).abs() < 1e-9, "{}", a.area);
    for input in inkscape.iter().chain(&source) {
        assert_eq!(input.mm_per_unit, Some(1.0));
    }
    // The layer's translate and the ellipse's own rotation: centre (50, 50), y up.
    let fit = fit_outline(&inkscape[0].points, &OutlineOptions::default()).unwrap();
    assert!((fit.centre.x - 50.0).abs() < 1e-6 && (fit.centre.y + 50.0).abs() < 1e-6, "{:?}", fit.centre);
}
