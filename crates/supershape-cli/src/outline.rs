//! `fit-outline`: the superformula fitted to 2D outlines — point lists, SVG paths, silhouette
//! images — one file or a folder of them.

use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::Point2;
use rayon::prelude::*;
use serde_json::json;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use supershape::code::{self, Precision};
use supershape::curve::FunctionPair;
pub use supershape::fit::OutlineOptions;
use supershape::fit::{fit_outline, OutlineFit, Spiral};
use supershape::measure::{polygon_measures, PolygonMeasures};
use supershape::spec::ShapeSpec;
use supershape::Shape;

const EXTENSIONS: [&str; 6] = ["csv", "txt", "xy", "svg", "png", "jpg"];

/// One fitted outline and what goes into its report.
struct Fitted {
    points: Vec<Point2<f64>>,
    notes: Vec<String>,
    /// Holes inside the outline (SVG), and millimetres per unit where the file says.
    holes: Vec<Vec<Point2<f64>>>,
    mm_per_unit: Option<f64>,
    fit: OutlineFit,
    /// The measures of the fitted curve and of the outline as polygons (closed outlines).
    fit_measures: Option<PolygonMeasures>,
    outline_measures: Option<PolygonMeasures>,
    /// A spiral's arc lengths: the fitted curve's and the outline's, as traced.
    arc_lengths: Option<[f64; 2]>,
    seconds: f64,
}

fn fit_file(path: &Path, options: &OutlineOptions) -> Result<Fitted> {
    let input = supershape_io::read_outline(path).with_context(|| path.display().to_string())?;
    fit_input(input, options).with_context(|| path.display().to_string())
}

fn fit_input(input: supershape_io::OutlineInput, options: &OutlineOptions) -> Result<Fitted> {
    let start = std::time::Instant::now();
    let fit = fit_outline(&input.points, options)?;
    let seconds = start.elapsed().as_secs_f64();
    // A spiral and a rose enclose no area of their own (a rose's petals are traced twice when
    // p·q is odd, and meet at its centre): no polygon measures.
    if fit.spiral.is_some() || fit.rose.is_some() {
        let length = |p: &[Point2<f64>]| p.windows(2).map(|w| (w[1] - w[0]).norm()).sum::<f64>();
        let arc_lengths = fit.spiral.map(|_| [length(&fit.curve_points(8192)), length(&input.points)]);
        return Ok(Fitted {
            points: input.points,
            notes: input.notes,
            holes: input.holes,
            mm_per_unit: input.mm_per_unit,
            fit,
            fit_measures: None,
            outline_measures: None,
            arc_lengths,
            seconds,
        });
    }
    let fit_measures = Some(polygon_measures(&fit.curve_points(4096)).context("the fitted curve encloses no area")?);
    // The raw outline as a polygon in angular order about the fitted centre (it is star-shaped
    // from there, or the fit would have been refused).
    let mut ordered = input.points.clone();
    ordered.sort_by(|a, b| {
        let (da, db) = (a - fit.centre, b - fit.centre);
        da.y.atan2(da.x).total_cmp(&db.y.atan2(db.x))
    });
    Ok(Fitted {
        outline_measures: polygon_measures(&ordered),
        points: input.points,
        notes: input.notes,
        holes: input.holes,
        mm_per_unit: input.mm_per_unit,
        fit,
        fit_measures,
        arc_lengths: None,
        seconds,
    })
}

/// The phase δ of a fitted rose's factor cos(kφ + δ).
fn rose_phase(fit: &OutlineFit) -> Option<f64> {
    match fit.superformula.params().modulation {
        supershape::curve::Modulation::Rhodonea { phase, .. } => Some(phase),
        _ => None,
    }
}

/// The fitted curve as a shape: the C-point curve when there is one, else the superformula.
fn fitted_shape(fit: &OutlineFit) -> Shape {
    match &fit.cpoints {
        Some(curve) => Shape::CPoints(curve.clone()),
        None => Shape::Superformula(fit.superformula),
    }
}

fn report(path: &Path, f: &Fitted) -> serde_json::Value {
    let shape = fitted_shape(&f.fit);
    json!({
        "file": path, "points": f.points.len(), "notes": f.notes, "mm_per_unit": f.mm_per_unit,
        "holes": f.holes.iter().map(|h| json!({"points": h.len(), "area": supershape::measure::signed_area(h).abs()})).collect::<Vec<_>>(),
        "m": f.fit.m, "n1": f.fit.n[0], "n2": f.fit.n[1], "n3": f.fit.n[2], "b": f.fit.b, "scale": f.fit.scale,
        "rotation_deg": f.fit.rotation.to_degrees(), "centre": [f.fit.centre.x, f.fit.centre.y], "functions": pair_text(&f.fit),
        "rms_residual": f.fit.rms_residual, "fold": f.fit.fold, "relative_residual": f.fit.relative_residual, "relative_residual_all": f.fit.relative_residual_all, "r_squared": f.fit.r_squared,
        "outliers": f.fit.outliers, "candidates": f.fit.candidates.iter().map(|(m, bic)| json!({"m": m, "bic": bic})).collect::<Vec<_>>(),
        "shape": serde_json::to_value(ShapeSpec::from_shape(&shape)).unwrap_or_default(),
        "code": code::encode_text(&shape, Precision::Auto).ok(),
        "measures": {"fit": f.fit_measures, "outline": f.outline_measures},
        "cpoints": f.fit.cpoints.as_ref().map(|c| c.cpoints().iter().map(|c| json!({
            "angle_deg": c.angle_deg, "n1": c.params.n1, "n2": c.params.n2, "n3": c.params.n3, "a": c.params.a, "b": c.params.b,
        })).collect::<Vec<_>>()),
        "spiral": f.fit.spiral.map(|(kind, growth)| json!({
            "kind": spiral_name(kind), "growth": growth, "turns": (f.fit.angles[1] - f.fit.angles[0]) / std::f64::consts::TAU,
            "angles": f.fit.angles, "arc_length": {"fit": f.arc_lengths.map(|a| a[0]), "outline": f.arc_lengths.map(|a| a[1])},
        })),
        "rose": f.fit.rose.map(|k| json!({"k": k.to_string(), "phase": rose_phase(&f.fit)})),
        "seconds": f.seconds,
    })
}

/// The outline's points, the fitted curve and its centre, as SVG (y down, as SVG draws).
fn overlay(f: &Fitted) -> String {
    let curve = f.fit.curve_points(1024);
    let (lo, hi) = f.points.iter().chain(&curve).fold((f.points[0], f.points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let size = (hi - lo).max().max(f64::MIN_POSITIVE);
    let scale = 760.0 / size;
    let at = |p: &Point2<f64>| ((p.x - lo.x) * scale + 20.0, (hi.y - p.y) * scale + 20.0);
    let (w, h) = ((hi.x - lo.x) * scale + 40.0, (hi.y - lo.y) * scale + 40.0);
    let mut s = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}"><rect width="100%" height="100%" fill="white"/>"#
    );
    let dot = (2.0f64).min(600.0 / f.points.len() as f64 + 0.8);
    for p in &f.points {
        let (x, y) = at(p);
        let _ = write!(s, r##"<circle cx="{x:.1}" cy="{y:.1}" r="{dot:.1}" fill="#444"/>"##);
    }
    let path: Vec<String> = curve
        .iter()
        .map(|p| {
            let (x, y) = at(p);
            format!("{x:.1} {y:.1}")
        })
        .collect();
    let close = if f.fit.spiral.is_some() { "" } else { "Z" };
    let _ = write!(s, r##"<path d="M{}{close}" fill="none" stroke="#d62728" stroke-width="2"/>"##, path.join("L"));
    let (cx, cy) = at(&f.fit.centre);
    let _ = write!(s, r##"<path d="M{:.1} {cy:.1}h12M{cx:.1} {:.1}v12" stroke="#1f77b4" stroke-width="2"/>"##, cx - 6.0, cy - 6.0);
    let _ = write!(
        s,
        r##"<text x="24" y="18" font-family="sans-serif" font-size="13">m = {}, n = ({:.3}, {:.3}, {:.3}), b = {:.3}; residual {:.2} % of the radius ({:.2} % over every point)</text></svg>"##,
        f.fit.m,
        f.fit.n[0],
        f.fit.n[1],
        f.fit.n[2],
        f.fit.b,
        100.0 * f.fit.relative_residual,
        100.0 * f.fit.relative_residual_all
    );
    s.push('\n');
    s
}

/// The CSV columns of the batch mode.
const COLUMNS: &str = "file,points,m,fold,n1,n2,n3,b,functions,spiral,growth,turns,cpoints,rose,scale,rotation_deg,centre_x,centre_y,relative_residual,relative_residual_all,r_squared,outliers,fit_area,fit_perimeter,fit_Ix,fit_Iy,fit_J,fit_compactness,outline_area,outline_perimeter,outline_Ix,outline_Iy,outline_J,outline_compactness,code,error";

fn csv_row(path: &Path, result: &Result<Fitted>) -> String {
    let file = path.display().to_string().replace(',', ";");
    match result {
        Ok(f) => {
            let m = |x: &PolygonMeasures| format!("{},{},{},{},{},{}", x.area, x.perimeter, x.ix, x.iy, x.j, x.compactness);
            let code = code::encode_text(&fitted_shape(&f.fit), Precision::Auto).unwrap_or_default();
            format!(
                "{file},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},",
                f.points.len(),
                f.fit.m,
                f.fit.fold,
                f.fit.n[0],
                f.fit.n[1],
                f.fit.n[2],
                f.fit.b,
                pair_text(&f.fit),
                f.fit.spiral.map_or("", |s| spiral_name(s.0)),
                f.fit.spiral.map_or(String::new(), |s| s.1.to_string()),
                f.fit.spiral.map_or(String::new(), |_| ((f.fit.angles[1] - f.fit.angles[0]) / std::f64::consts::TAU).to_string()),
                f.fit.cpoints.as_ref().map_or(0, |c| c.cpoints().len()),
                f.fit.rose.map_or(String::new(), |k| k.to_string()),
                f.fit.scale,
                f.fit.rotation.to_degrees(),
                f.fit.centre.x,
                f.fit.centre.y,
                f.fit.relative_residual,
                f.fit.relative_residual_all,
                f.fit.r_squared,
                f.fit.outliers,
                f.fit_measures.as_ref().map_or(",,,,,".to_string(), m),
                f.outline_measures.as_ref().map_or(",,,,,".to_string(), m),
                code
            )
        }
        Err(e) => format!("{file}{}{}", ",".repeat(COLUMNS.matches(',').count() - 1), format!("{e:#}").replace([',', '\n'], ";")),
    }
}

/// The fit's options from `--max-m`, `--functions NAME[:VALUE]` (a pair named without its
/// value has it fitted) and `--spiral KIND`.
pub fn options(max_m: u32, functions: &str, spiral: Option<&str>) -> Result<OutlineOptions> {
    let spiral = match spiral {
        None => None,
        Some("logarithmic" | "log") => Some(Spiral::Logarithmic),
        Some("archimedean") => Some(Spiral::Archimedean),
        Some(other) => bail!("--spiral {other}: expected logarithmic or archimedean"),
    };
    let (name, value) = match functions.split_once(':') {
        Some((name, value)) => {
            (name, Some(value.trim().parse::<f64>().with_context(|| format!("--functions {functions}: {value} is not a number"))?))
        }
        None => (functions, None),
    };
    let pair = match (name.trim().replace('-', "_").as_str(), value) {
        ("cos_sin", None) => FunctionPair::CosSin,
        ("jacobi", modulus) => FunctionPair::Jacobi { modulus: modulus.unwrap_or(0.5) },
        ("supercircle", n) => FunctionPair::Supercircle { n: n.unwrap_or(2.0) },
        ("cot_tan" | "polynomial", _) => {
            bail!("--functions {functions}: its curves never make a closed outline about an inner centre (cos_sin, jacobi or supercircle can)")
        }
        _ => bail!("--functions {functions}: expected cos_sin, jacobi[:K] or supercircle[:N]"),
    };
    Ok(OutlineOptions {
        max_m,
        functions: pair,
        fit_pair_parameter: value.is_none() && pair != FunctionPair::CosSin,
        spiral,
        ..OutlineOptions::default()
    })
}

/// The name of a spiral as `--spiral` takes it.
fn spiral_name(spiral: Spiral) -> &'static str {
    match spiral {
        Spiral::Logarithmic => "logarithmic",
        Spiral::Archimedean => "archimedean",
    }
}

/// The pair of a fit as `--functions` takes it (`jacobi:0.9`).
fn pair_text(fit: &OutlineFit) -> String {
    match fit.superformula.params().functions {
        FunctionPair::Jacobi { modulus } => format!("jacobi:{modulus}"),
        FunctionPair::Supercircle { n } => format!("supercircle:{n}"),
        pair => pair.name().to_string(),
    }
}

/// `supershape fit-outline INPUT`; `all`: every outline of the file (each filled region of an
/// SVG), fitted and reported as the folder mode reports files.
pub fn run(input: &Path, output: Option<&Path>, csv: Option<&Path>, options: &OutlineOptions, json_out: bool, all: bool) -> Result<()> {
    let options = *options;
    if all && !input.is_dir() {
        let outlines = supershape_io::read_outlines(input).with_context(|| input.display().to_string())?;
        let labels: Vec<PathBuf> = (0..outlines.len()).map(|k| PathBuf::from(format!("{}#{k}", input.display()))).collect();
        let start = std::time::Instant::now();
        let results: Vec<Result<Fitted>> = outlines.into_par_iter().map(|o| fit_input(o, &options)).collect();
        return table(&labels, &results, start.elapsed().as_secs_f64(), csv, json_out);
    }
    if input.is_dir() {
        let mut files: Vec<PathBuf> = std::fs::read_dir(input)
            .with_context(|| format!("reading {}", input.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.extension()
                    .and_then(|e| e.to_str())
                    .is_some_and(|e| EXTENSIONS.contains(&e.to_ascii_lowercase().as_str()) || e.eq_ignore_ascii_case("jpeg"))
            })
            .collect();
        files.sort();
        if files.is_empty() {
            bail!("{} holds no outline file (.csv, .txt, .xy, .svg, .png, .jpg)", input.display());
        }
        let bar = ProgressBar::new(files.len() as u64);
        bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} outlines {msg}").expect("static template"));
        let start = std::time::Instant::now();
        let results: Vec<Result<Fitted>> = files
            .par_iter()
            .map(|f| {
                let r = fit_file(f, &options);
                bar.inc(1);
                r
            })
            .collect();
        bar.finish_and_clear();
        return table(&files, &results, start.elapsed().as_secs_f64(), csv, json_out);
    }
    let fitted = fit_file(input, &options)?;
    if let Some(path) = output {
        if !path.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg")) {
            bail!("{}: the overlay is an .svg file", path.display());
        }
        std::fs::write(path, overlay(&fitted)).with_context(|| format!("writing {}", path.display()))?;
    }
    if json_out {
        crate::print_json(&report(input, &fitted));
    } else {
        let f = &fitted.fit;
        println!(
            "m = {} ({}-fold), n = ({:.4}, {:.4}, {:.4}), b = {:.4}, functions {}, scale {:.6}, rotation {:.2}°, centre ({:.4}, {:.4})",
            f.m,
            f.fold,
            f.n[0],
            f.n[1],
            f.n[2],
            f.b,
            pair_text(f),
            f.scale,
            f.rotation.to_degrees(),
            f.centre.x,
            f.centre.y
        );
        println!(
            "residual {:.3} % of the radius ({:.3} % over every point), R² {:.5}, {} outliers of {} points ({:.1} ms)",
            100.0 * f.relative_residual,
            100.0 * f.relative_residual_all,
            f.r_squared,
            f.outliers,
            fitted.points.len(),
            1e3 * fitted.seconds
        );
        let row = |name: &str, m: &PolygonMeasures| {
            println!(
                "  {name:<8} area {:.6}  perimeter {:.6}  Ix {:.6}  Iy {:.6}  J {:.6}  compactness {:.6}",
                m.area, m.perimeter, m.ix, m.iy, m.j, m.compactness
            )
        };
        if let Some(curve) = &f.cpoints {
            println!("  {} C-points (the closed fit above refitted; residuals and measures are theirs):", curve.cpoints().len());
            for c in curve.cpoints() {
                let p = &c.params;
                println!("    at {:.2}°: n = ({:.4}, {:.4}, {:.4}), a = {:.6}, b = {:.6}", c.angle_deg, p.n1, p.n2, p.n3, p.a, p.b);
            }
        }
        if let (Some(k), Some(phase)) = (f.rose, rose_phase(f)) {
            let classical = if f.m == 0 { " (m = 0: the classical rose, r = 1)" } else { "" };
            println!("  rose: cos(kφ + δ) with k = {k}, δ = {phase:.6}{classical}; no area measures");
        }
        if let Some(m) = &fitted.fit_measures {
            row("fit", m);
        }
        if let (Some((kind, growth)), Some([fit, outline])) = (f.spiral, fitted.arc_lengths) {
            let turns = (f.angles[1] - f.angles[0]) / std::f64::consts::TAU;
            println!(
                "  {} spiral, growth {growth:.6} per turn over {turns:.3} turns; arc length fit {fit:.6}, outline {outline:.6}",
                spiral_name(kind)
            );
        }
        if let Some(m) = &fitted.outline_measures {
            row("outline", m);
        }
        for note in &fitted.notes {
            println!("  note: {note}");
        }
        if let Ok(code) = code::encode_text(&fitted_shape(f), Precision::Auto) {
            println!("code {code}");
        }
    }
    Ok(())
}

/// `supershape synth --outlines`: `count` outlines of every recipe with their truth, as
/// `RECIPE_NNN.csv` and `RECIPE_NNN.json` (`{"set", "shape", "centre", "outliers"}`).
pub fn run_synth(count: usize, points: usize, seed: u64, out: &Path) -> Result<usize> {
    use supershape::sample::outline::{synthesize_outline, OutlineSet};
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut written = 0;
    for set in OutlineSet::ALL {
        for index in 0..count {
            let outline = synthesize_outline(set, seed, index as u64, points)?;
            let stem = out.join(format!("{}_{index:03}", set.name()));
            crate::write_curve(&stem.with_extension("csv"), &outline.points, true)?;
            let truth = json!({
                "set": set.name(), "shape": ShapeSpec::from_shape(&Shape::Superformula(outline.truth)),
                "centre": [outline.centre.x, outline.centre.y],
                "outliers": outline.is_outlier.iter().enumerate().filter(|(_, &o)| o).map(|(i, _)| i).collect::<Vec<_>>(),
            });
            std::fs::write(stem.with_extension("json"), serde_json::to_string_pretty(&truth)?)?;
            written += 1;
        }
    }
    Ok(written)
}

/// Whether `dir` holds synthetic outlines with truth (`synth --outlines`).
pub fn has_outlines(dir: &Path) -> bool {
    std::fs::read_dir(dir).into_iter().flatten().flatten().any(|e| {
        let name = e.file_name().to_string_lossy().into_owned();
        name.ends_with(".json") && recipe_of(&e.path()).is_some()
    })
}

/// The recipe of a `RECIPE_NNN.json` truth file.
fn recipe_of(path: &Path) -> Option<supershape::sample::outline::OutlineSet> {
    let stem = path.file_stem()?.to_str()?;
    let (name, number) = stem.rsplit_once('_')?;
    number.chars().all(|c| c.is_ascii_digit()).then(|| supershape::sample::outline::OutlineSet::from_name(name)).flatten()
}

/// `supershape eval DIR` on synthetic outlines: per recipe, the share fitted with IoU > 0.95
/// against the truth, the share with m (or its equivalent 2m, m/2) recovered, and the median time.
pub fn run_eval(dir: &Path, json_out: bool) -> Result<()> {
    use supershape::fit::metrics::polygon_iou;
    use supershape::sample::outline::OutlineSet;
    let options = OutlineOptions::default();
    let mut rows = Vec::new();
    for set in OutlineSet::ALL {
        let mut truths: Vec<PathBuf> = std::fs::read_dir(dir)
            .with_context(|| format!("reading {}", dir.display()))?
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|e| e == "json") && recipe_of(p) == Some(set))
            .collect();
        truths.sort();
        if truths.is_empty() {
            continue;
        }
        let results: Vec<Result<(f64, bool, f64)>> = truths
            .par_iter()
            .map(|truth_path| {
                let truth: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(truth_path)?)?;
                let shape = ShapeSpec::from_json(&truth["shape"])?.to_shape()?;
                let centre = Point2::new(truth["centre"][0].as_f64().unwrap_or(0.0), truth["centre"][1].as_f64().unwrap_or(0.0));
                let Shape::Superformula(curve) = shape else { bail!("{}: the truth is not a superformula", truth_path.display()) };
                let points = supershape_io::read_outline(&truth_path.with_extension("csv"))?.points;
                let start = std::time::Instant::now();
                let fit = fit_outline(&points, &options)?;
                let seconds = start.elapsed().as_secs_f64();
                let truth_polygon: Vec<Point2<f64>> =
                    (0..720).map(|k| centre + curve.point_at_angle(std::f64::consts::TAU * k as f64 / 720.0).coords).collect();
                let m = curve.params().m1.value() as u32;
                Ok((polygon_iou(&truth_polygon, &fit.curve_points(720), 200), fit.m == m || fit.m == 2 * m || 2 * fit.m == m, seconds))
            })
            .collect();
        let n = results.len();
        let ok: Vec<&(f64, bool, f64)> = results.iter().flatten().collect();
        let good = ok.iter().filter(|r| r.0 > 0.95).count();
        let m_right = ok.iter().filter(|r| r.1).count();
        let median_ms = supershape::fit::metrics::median(ok.iter().map(|r| r.2 * 1e3)).unwrap_or(f64::NAN);
        rows.push(json!({"set": set.name(), "outlines": n, "iou_above_0_95": good, "m_recovered": m_right, "failed": n - ok.len(), "median_ms": median_ms}));
    }
    if rows.is_empty() {
        bail!("{} holds no synthetic outlines (make some with `supershape synth --outlines`)", dir.display());
    }
    if json_out {
        crate::print_json(&json!({"sets": rows}));
    } else {
        println!("{:<28} {:>8} {:>14} {:>12} {:>8} {:>10}", "set", "outlines", "IoU > 0.95", "m (or 2m)", "failed", "median ms");
        for r in &rows {
            let count = |key: &str| r[key].as_u64().unwrap_or(0);
            println!(
                "{:<28} {:>8} {:>14} {:>12} {:>8} {:>10.2}",
                r["set"].as_str().unwrap_or(""),
                count("outlines"),
                count("iou_above_0_95"),
                count("m_recovered"),
                count("failed"),
                r["median_ms"].as_f64().unwrap_or(f64::NAN)
            );
        }
    }
    Ok(())
}

/// The folder mode's report of several fits: a CSV row each (or JSON with `json_out`).
fn table(files: &[PathBuf], results: &[Result<Fitted>], seconds: f64, csv: Option<&Path>, json_out: bool) -> Result<()> {
    let mut table = format!("{COLUMNS}\n");
    for (f, r) in files.iter().zip(results) {
        table.push_str(&csv_row(f, r));
        table.push('\n');
    }
    match csv {
        Some(path) => std::fs::write(path, &table).with_context(|| format!("writing {}", path.display()))?,
        None if !json_out => print!("{table}"),
        None => {}
    }
    let failed = results.iter().filter(|r| r.is_err()).count();
    if json_out {
        let fits: Vec<serde_json::Value> = files
            .iter()
            .zip(results)
            .map(|(f, r)| match r {
                Ok(fit) => report(f, fit),
                Err(e) => json!({"file": f, "error": format!("{e:#}")}),
            })
            .collect();
        crate::print_json(
            &json!({"fits": fits, "files": files.len(), "failed": failed, "seconds": seconds, "outlines_per_second": files.len() as f64 / seconds}),
        );
    } else {
        eprintln!("{} outlines in {seconds:.2} s ({:.0} per second), {failed} failed", files.len(), files.len() as f64 / seconds);
    }
    Ok(())
}
