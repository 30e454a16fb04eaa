//! `supershape demo`: a gallery of every shape kind, written to a folder, and a table of their
//! measures with each closed form or quadrature checked against its own mesh.

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use std::path::Path;
use supershape::curve::{CPoint, CPointCurve, FunctionPair, Transition};
use supershape::mesh::MeshOptions;
use supershape::solid::{Solid, Supershape3d, Sweep, SweepPath};
use supershape::{measure, Curve2, Modulation, Superellipse, Superellipsoid, Superformula, SuperformulaParams, Supertoroid, Symmetry};

fn sf(m: &str, n1: f64, n2: f64, n3: f64) -> Result<Superformula> {
    Ok(Superformula::new(SuperformulaParams::new(Symmetry::parse(m)?, n1, n2, n3))?)
}

fn solids() -> Result<Vec<(&'static str, &'static str, Solid)>> {
    let pose = supershape::Pose::new(nalgebra::Vector3::new(0.0, 0.0, 0.5), nalgebra::Vector3::new(0.3, 0.2, 0.0));
    let mut spring_end = *sf("4", 2.0, 2.0, 2.0)?.params();
    spring_end.n1 = 0.7;
    Ok(vec![
        (
            "rounded_box.glb",
            "superellipsoid ε=(0.1, 0.1) a=(1, 1.5, 0.7)",
            Solid::Superellipsoid(Superellipsoid::new(0.1, 0.1, [1.0, 1.5, 0.7])?),
        ),
        (
            "pillow.stl",
            "superellipsoid ε=(1.5, 0.4) a=(1, 1, 1), posed",
            Solid::Superellipsoid(Superellipsoid::new(1.5, 0.4, [1.0, 1.0, 1.0])?.with_pose(pose)?),
        ),
        (
            "horn.glb",
            "superellipsoid ε=(0.8, 1) tapered −0.8, bent k=0.6",
            Solid::Deformed(supershape::solid::DeformedSuperellipsoid::new(
                Superellipsoid::new(0.8, 1.0, [0.5, 0.5, 2.0])?,
                supershape::solid::Deformation { taper: [-0.8, -0.8], bend: supershape::solid::Bend { curvature: 0.6, angle_deg: 0.0 } },
            )?),
        ),
        (
            "cpoint_flower.glb",
            "supershape3d r1=C-points m 3→5, r2=4,2,2,2",
            Solid::Supershape3d(Supershape3d::spherical(
                supershape::curve::CPointCurve::new(
                    vec![
                        supershape::curve::CPoint { angle_deg: 0.0, params: *sf("3", 2.0, 4.0, 4.0)?.params() },
                        supershape::curve::CPoint { angle_deg: 180.0, params: *sf("5", 2.0, 7.0, 7.0)?.params() },
                    ],
                    supershape::curve::Transition::Smoothstep,
                    true,
                )?,
                sf("4", 2.0, 2.0, 2.0)?,
            )?),
        ),
        ("square_ring.glb", "supertoroid ε=(0.2, 0.2) a4=2.5", Solid::Supertoroid(Supertoroid::new(0.2, 0.2, [1.0, 1.0, 0.6], 2.5)?)),
        (
            "flower.glb",
            "supershape3d r1=6,1,7,8 r2=4,12,15,15",
            Solid::Supershape3d(Supershape3d::spherical(sf("6", 1.0, 7.0, 8.0)?, sf("4", 12.0, 15.0, 15.0)?)?),
        ),
        (
            "twisted_star.obj",
            "supershape3d r1=5,2,7,7 r2=2,1,1,1 twist 1.2",
            Solid::Supershape3d(Supershape3d::spherical(sf("5", 2.0, 7.0, 7.0)?, sf("2", 1.0, 1.0, 1.0)?)?.with_twist(1.2)?),
        ),
        (
            "star_torus.ply",
            "supershape3d toroidal R=3 r1=4,2,2,2 r2=5,2,7,7",
            Solid::Supershape3d(Supershape3d::toroidal(sf("4", 2.0, 2.0, 2.0)?, sf("5", 2.0, 7.0, 7.0)?, 3.0)?),
        ),
        (
            "spring.glb",
            "sweep helix R=1.5 pitch=1.2 3 turns, circle → rounded square",
            Solid::Sweep(Sweep::new(
                sf("4", 2.0, 2.0, 2.0)?,
                Superformula::new(spring_end)?,
                [0.35, 0.25],
                SweepPath::Helix { radius: 1.5, pitch: 1.2, turns: 3.0, growth: 0.0 },
            )?),
        ),
        (
            "column.glb",
            "sweep line L=4, star m=8 tapering",
            Solid::Sweep(Sweep::new(sf("8", 1.0, 4.0, 4.0)?, sf("8", 3.0, 4.0, 4.0)?, [0.6, 0.4], SweepPath::Line { length: 4.0 })?),
        ),
    ])
}

/// A gallery curve: file name, description, points, closed.
type GalleryCurve = (&'static str, &'static str, Vec<nalgebra::Point2<f64>>, bool);

fn curves() -> Result<Vec<GalleryCurve>> {
    let mut out = Vec::new();
    let sample =
        |c: &dyn Curve2, n: usize| -> Vec<nalgebra::Point2<f64>> { c.even_parameters(n).into_iter().map(|t| c.point(t)).collect() };
    let compact = Superellipse::new(1.0, 1.0, measure::most_compact_supercircle()?)?;
    out.push(("most_compact_supercircle.svg", "superellipse n = 4.394… (maximal compactness)", sample(&compact, 800), true));
    let starfish = sf("5", 2.0, 7.0, 7.0)?;
    out.push(("starfish.svg", "superformula m=5 n=(2, 7, 7)", sample(&starfish, 2000), true));
    let rational = sf("7/6", 0.3, 0.3, 0.3)?;
    out.push(("rational_m_7_6.svg", "superformula m=7/6 n=(0.3, 0.3, 0.3), closes after 6 turns", sample(&rational, 6000), true));
    let mut rose = *sf("6", 1.0, 7.0, 8.0)?.params();
    rose.modulation = Modulation::Rhodonea { k: Symmetry::integer(3), phase: 0.0 };
    let rose = Superformula::new(rose)?;
    out.push(("rhodonea.svg", "superformula m=6 n=(1, 7, 8) × cos 3φ", sample(&rose, 3000), true));
    let mut spiral = *sf("5", 2.0, 7.0, 7.0)?.params();
    spiral.modulation = Modulation::Archimedean { growth: 0.6 };
    spiral.turns = Some(4.0);
    let spiral = Superformula::new(spiral)?;
    out.push(("spiral.svg", "superformula m=5 with an Archimedean spiral, 4 turns", sample(&spiral, 4000), false));
    // C-points (Gielis seed §2): the local symmetry goes from 3 to 5 and back around the curve;
    // a square (n = 100) becomes a four-pointed star (n1 = 0.4) between two C-points.
    let cpoints = |points: &[(f64, SuperformulaParams)], transition| {
        let cpoints = points.iter().map(|&(deg, params)| CPoint { angle_deg: deg, params }).collect();
        CPointCurve::new(cpoints, transition, true)
    };
    let three_to_five =
        cpoints(&[(0.0, *sf("3", 1.0, 4.0, 4.0)?.params()), (180.0, *sf("5", 1.0, 4.0, 4.0)?.params())], Transition::Smoothstep)?;
    out.push(("cpoints_3_to_5.svg", "C-points: symmetry 3 at 0°, 5 at 180° (smoothstep)", sample(&three_to_five, 3000), true));
    let square_star =
        cpoints(&[(0.0, *sf("4", 100.0, 100.0, 100.0)?.params()), (180.0, *sf("4", 0.4, 1.7, 1.7)?.params())], Transition::Hermite)?;
    out.push(("cpoints_square_to_star.svg", "C-points: a square at 0° into a star at 180° (hermite)", sample(&square_star, 3000), true));
    // Generalised transformations (seed §3.1): cos and sin replaced by cot and tan (its Fig. 3),
    // by Jacobi's cn and sn, and by the supercircle's own cosine and sine (its Fig. 2).
    let with = |m: &str, n: [f64; 3], functions: FunctionPair| -> Result<Superformula> {
        Ok(Superformula::new(SuperformulaParams { functions, ..*sf(m, n[0], n[1], n[2])?.params() })?)
    };
    let cot_tan = with("4", [2.0, 2.0, 2.0], FunctionPair::CotTan)?;
    out.push(("pair_cot_tan.svg", "cot and tan in place of cos and sin, m=4 n=(2, 2, 2)", sample(&cot_tan, 3000), true));
    let jacobi = with("6", [1.0, 4.0, 4.0], FunctionPair::Jacobi { modulus: 0.95 })?;
    out.push(("pair_jacobi.svg", "Jacobi cn and sn (k = 0.95), m=6 n=(1, 4, 4)", sample(&jacobi, 3000), true));
    let supercircle = with("6", [1.0, 2.0, 2.0], FunctionPair::Supercircle { n: 0.6 })?;
    out.push(("pair_supercircle.svg", "the supercircle's cosine and sine (n = 0.6), m=6 n=(1, 2, 2)", sample(&supercircle, 3000), true));
    Ok(out)
}

pub fn run(out: &Path, resolution: usize, json: bool) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let solids = solids()?;
    let curves = curves()?;
    let bar = ProgressBar::new((solids.len() + curves.len()) as u64);
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}").expect("static template"));
    let mut rows = Vec::new();
    for (file, what, solid) in &solids {
        bar.set_message(*file);
        // A long sweep gets as many rings as keep its quads square: fewer segments around.
        let around = if matches!(solid, Solid::Sweep(_)) { (resolution / 4).max(16) } else { resolution };
        let mesh = solid.mesh(&MeshOptions::with_resolution(around))?;
        let path = out.join(file);
        supershape_io::save_mesh(&path, &mesh, false).with_context(|| format!("writing {}", path.display()))?;
        let exact = match solid {
            Solid::Superellipsoid(s) => s.volume(),
            Solid::Deformed(s) => s.volume(),
            Solid::Supertoroid(s) => s.volume(),
            Solid::Supershape3d(s) => s.volume(measure::DEFAULT_TOLERANCE)?,
            Solid::Sweep(s) => s.volume(measure::DEFAULT_TOLERANCE)?,
        };
        let mesh_volume = mesh.volume();
        rows.push(json!({"file": file, "shape": what, "kind": solid.kind(), "volume": exact, "mesh_volume": mesh_volume,
            "relative_difference": (mesh_volume / exact - 1.0).abs(), "triangles": mesh.triangles.len(), "closed_manifold": mesh.is_closed_manifold()}));
        bar.inc(1);
    }
    let mut curve_rows = Vec::new();
    for (file, what, points, closed) in &curves {
        bar.set_message(*file);
        crate::write_curve(&out.join(file), points, *closed)?;
        curve_rows.push(json!({"file": file, "shape": what, "points": points.len()}));
        bar.inc(1);
    }
    bar.finish_and_clear();

    let ellipse = {
        let mut p = SuperformulaParams::new(Symmetry::integer(4), 2.0, 2.0, 2.0);
        p.a = 2.0;
        Superformula::new(p)?
    };
    let constants = json!({
        "pi_1": measure::pi_n(1.0)?, "pi_2": measure::pi_n(2.0)?, "pi_2/3": measure::pi_n(2.0 / 3.0)?,
        "n_with_pi_n_equal_pi": measure::pi_n_equals_pi()?, "n_of_max_compactness": measure::most_compact_supercircle()?,
        "max_compactness": measure::compactness(measure::most_compact_supercircle()?)?,
        "ellipse_2x1_perimeter": ellipse.perimeter(1e-12)?,
    });
    let recovery = recovery(out)?;
    let modeling = modeling(out)?;
    let (abstraction, parts) = abstraction(out)?;
    let queries = queries(&parts)?;
    let design = design(out)?;
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({"output": out, "solids": rows, "curves": curve_rows, "constants": constants,
                "recovery": recovery, "modeling": modeling, "abstraction": abstraction, "queries": queries, "design": design}))?
        );
        return Ok(());
    }
    println!("Gallery written to {}/\n", out.display());
    println!(
        "{:<20} {:<62} {:>18} {:>18} {:>9} {:>9} watertight",
        "file", "shape", "volume (exact)", "mesh volume", "rel.diff", "triangles"
    );
    for r in &rows {
        println!(
            "{:<20} {:<62} {:>18.12} {:>18.12} {:>9.2e} {:>9} {}",
            r["file"].as_str().unwrap_or(""),
            r["shape"].as_str().unwrap_or(""),
            r["volume"].as_f64().unwrap_or(f64::NAN),
            r["mesh_volume"].as_f64().unwrap_or(f64::NAN),
            r["relative_difference"].as_f64().unwrap_or(f64::NAN),
            r["triangles"],
            if r["closed_manifold"].as_bool() == Some(true) { "yes" } else { "NO" }
        );
    }
    println!();
    for r in &curve_rows {
        println!("{:<30} {}", r["file"].as_str().unwrap_or(""), r["shape"].as_str().unwrap_or(""));
    }
    println!("\nSupercircle constants (Gielis):");
    for (k, v) in constants.as_object().into_iter().flatten() {
        println!("  {:<24} {:.15}", k, v.as_f64().unwrap_or(f64::NAN));
    }
    println!(
        "\nRecovery (EMS) of {} — {} points: {}",
        recovery["cloud"].as_str().unwrap_or(""),
        recovery["points"],
        recovery["recipe"].as_str().unwrap_or("")
    );
    println!("  {:<14} {:>34} {:>34}", "", "ground truth", "fit");
    println!("  (a fit may name the axes in another order, with the rotation to match: the same solid; the IoU compares solids)");
    for key in ["eps1", "eps2", "scale", "translation", "euler_zyx_deg"] {
        println!("  {:<14} {:>34} {:>34}", key, compact(&recovery["truth"][key]), compact(&recovery["fit"][key]));
    }
    println!(
        "  volumetric IoU {:.4}, Chamfer/ā {:.5}, outliers found {:.1} % (precision {:.3}), {:.2} ms; fitted mesh {}",
        recovery["iou"].as_f64().unwrap_or(f64::NAN),
        recovery["chamfer_over_mean_axis"].as_f64().unwrap_or(f64::NAN),
        100.0 * recovery["outlier_recall"].as_f64().unwrap_or(f64::NAN),
        recovery["outlier_precision"].as_f64().unwrap_or(f64::NAN),
        recovery["milliseconds"].as_f64().unwrap_or(f64::NAN),
        recovery["fitted_mesh"].as_str().unwrap_or("")
    );
    println!(
        "\nModeling (R-function CSG): {} — {} primitives: a plate and an upright joined by a smooth blend (r = 0.25) with a rib and a boss, minus four holes",
        modeling["scene"].as_str().unwrap_or(""),
        modeling["primitives"]
    );
    println!(
        "  {} triangles, closed manifold: {}, volume {:.5} (Monte Carlo on the field: {:.5} ± {:.5}), meshed in {:.2} s, written to {}",
        modeling["triangles"],
        if modeling["closed_manifold"].as_bool() == Some(true) { "yes" } else { "NO" },
        modeling["mesh_volume"].as_f64().unwrap_or(f64::NAN),
        modeling["monte_carlo_volume"].as_f64().unwrap_or(f64::NAN),
        modeling["monte_carlo_sigma"].as_f64().unwrap_or(f64::NAN),
        modeling["seconds"].as_f64().unwrap_or(f64::NAN),
        modeling["mesh"].as_str().unwrap_or("")
    );
    println!("  the whole model as a {}-byte code: {}", modeling["code_bytes"], modeling["code"].as_str().unwrap_or(""));
    println!(
        "\nAbstraction (hierarchical EMS + split/merge/prune) of {} — {} points on a table of 5 superquadrics (legs 3.6 % of the diagonal thick), noise σ = 0.2 % of the diagonal",
        abstraction["cloud"].as_str().unwrap_or(""),
        abstraction["points"]
    );
    println!("  {:<10} {:>6} {:>6} {:>36} {:>24}", "", "eps1", "eps2", "scale", "centre");
    for (who, list) in [("truth", &abstraction["truth"]), ("found", &abstraction["found"])] {
        for s in list.as_array().into_iter().flatten() {
            println!(
                "  {:<10} {:>6.3} {:>6.3} {:>36} {:>24}",
                who,
                s["eps1"].as_f64().unwrap_or(f64::NAN),
                s["eps2"].as_f64().unwrap_or(f64::NAN),
                compact(&s["scale"]),
                compact(&s["translation"])
            );
        }
    }
    println!(
        "  {} primitives for {} parts, volumetric IoU {:.4}, Chamfer-L1 {:.3} % of the diagonal, {:.2} s; parts written to {}",
        abstraction["found"].as_array().map_or(0, Vec::len),
        abstraction["truth"].as_array().map_or(0, Vec::len),
        abstraction["iou"].as_f64().unwrap_or(f64::NAN),
        100.0 * abstraction["chamfer_l1_over_diagonal"].as_f64().unwrap_or(f64::NAN),
        abstraction["seconds"].as_f64().unwrap_or(f64::NAN),
        abstraction["parts"].as_str().unwrap_or("")
    );
    let q = |key: &str| queries[key].as_f64().unwrap_or(f64::NAN);
    println!("\nQueries: a two-finger gripper (boxes, ε = 0.1) above the {} abstracted parts, descending at 1 m/s", queries["parts"]);
    println!(
        "  distance {:.12} (certified to {:.0e}, {} part pairs queried) in {:.1} µs; first contact after {:.9} s (finger {} on part {}, gap there {:.0e}) in {:.1} µs",
        q("distance"),
        q("certificate"),
        queries["pairs_queried"],
        q("distance_us"),
        q("time_of_impact"),
        queries["finger"],
        queries["part"],
        q("gap_at_contact"),
        q("toi_us")
    );
    println!("  1 cm further: penetration depth {:.12} in {:.1} µs", q("penetration_depth_1cm"), q("depth_us"));
    let d = |key: &str| design[key].as_f64().unwrap_or(f64::NAN);
    println!("\nDesign (Gielis §4): a 10 × 30 plate in tension σy = 1 with a hole |x|ⁿ + |y|ⁿ = 1 (coarse mesh)");
    let sweep: Vec<String> = design["sweep"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|p| format!("n = {:.1}: {:.4}", p["n"].as_f64().unwrap_or(f64::NAN), p["max_von_mises"].as_f64().unwrap_or(f64::NAN)))
        .collect();
    println!("  peak von Mises {}", sweep.join(", "));
    println!(
        "  least peak stress at n = {:.3} ({:+.2} % from the circle; seed Table 1: −13.4 % at n = 3), {} solves in {:.2} s; field written to {}",
        d("optimal_n"),
        d("reduction_percent"),
        design["solves"],
        d("seconds"),
        design["picture"].as_str().unwrap_or("")
    );
    println!("  most compact supercircle by the general optimiser: n = {:.9} (closed form {:.9})", d("compact_n"), d("compact_n_exact"));
    Ok(())
}

/// The design part: the seed's plate with a superelliptic hole swept and optimised over n on a
/// coarse mesh, its field pictured, and the compactness optimum found by the general optimiser.
fn design(out: &Path) -> Result<serde_json::Value> {
    use supershape::spec::{ParamValue, ShapeKind, ShapeSpec};
    use supershape_optimize::{Goal, Measures, PlateStress, Problem, ShapeMeasures, Variable};
    let stress = PlateStress {
        size: [10.0, 30.0],
        tension: [0.0, 1.0],
        material: supershape_fea::Material::new(200e3, 0.3)?,
        per_hole: 96,
        h_max: 1.0,
        geometry: ShapeMeasures::default(),
    };
    let hole = |n: f64| -> Result<ShapeSpec> {
        let mut spec = ShapeSpec::default_of(ShapeKind::Superellipse);
        spec.set("n", Some(ParamValue::Number(n)))?;
        Ok(spec)
    };
    let start = std::time::Instant::now();
    let sweep = [2.0, 2.5, 3.0, 3.5, 4.0]
        .iter()
        .map(|&n| Ok(json!({"n": n, "max_von_mises": stress.evaluate(&hole(n)?.to_shape()?, &["max_von_mises"])?[0]})))
        .collect::<Result<Vec<_>>>()?;
    let circle = sweep[0]["max_von_mises"].as_f64().unwrap_or(f64::NAN);
    let problem = |base, objective: &str, goal, lo, hi, measures| Problem {
        base,
        vary: vec![Variable { name: "n".into(), lo, hi }],
        objective: objective.into(),
        goal,
        constraints: vec![],
        measures,
        starts: 1,
        seed: 1,
    };
    let optimum = problem(hole(2.0)?, "max_von_mises", Goal::Minimize, 2.0, 4.0, &stress).solve()?;
    let seconds = start.elapsed().as_secs_f64();
    let n = optimum.values[0].1;
    let plate = supershape_fea::Plate::rectangle(10.0, 30.0, stress.material).with_hole(hole(n)?.to_shape()?, nalgebra::Point2::origin());
    let solution =
        supershape_fea::solve(&plate, &supershape_fea::Loads::tension(0.0, 1.0), &supershape_fea::MeshSize::around_holes(2.0, 96, 1.0))?;
    let values = supershape_fea::plot::Field::VonMises.values(&solution);
    let picture = "plate_optimal_hole.svg";
    std::fs::write(out.join(picture), supershape_fea::plot::svg(&solution, &values, "von Mises stress"))?;
    let geometry = ShapeMeasures::default();
    let compact = problem(hole(2.0)?, "compactness", Goal::Maximize, 0.5, 20.0, &geometry).solve()?;
    Ok(json!({
        "sweep": sweep, "optimal_n": n, "peak": optimum.objective, "reduction_percent": 100.0 * (optimum.objective / circle - 1.0),
        "solves": optimum.evaluations + sweep.len(), "seconds": seconds, "picture": picture,
        "compact_n": compact.values[0].1, "compact_n_exact": supershape::measure::most_compact_supercircle()?,
    }))
}

/// The abstraction part: a table of five superquadrics sampled with noise, abstracted, compared
/// with the truth, and its parts exported one coloured node each.
fn abstraction(out: &Path) -> Result<(serde_json::Value, Vec<Superellipsoid>)> {
    use rand::SeedableRng;
    use supershape::sample::synth::{table_parts, union_surface_samples};
    let truth = table_parts();
    let (points, _) = union_surface_samples(&truth, 5000, 0.002, &mut rand_chacha::ChaCha8Rng::seed_from_u64(2026))?;
    let cloud_path = out.join("table_cloud.ply");
    supershape_io::write_points(&cloud_path, &points, false)?;
    let start = std::time::Instant::now();
    let result = supershape_abstract::abstract_points(&points, &supershape_abstract::AbstractOptions::default(), &|_| {})?;
    let seconds = start.elapsed().as_secs_f64();
    let parts_path = out.join("table_parts.glb");
    let parts = result.parts()?;
    let truth_parts: Vec<_> = truth.iter().map(|&s| s.into()).collect();
    crate::abstraction::write_parts(&parts_path, &result)?;
    let m = crate::abstraction::measure(&supershape_io::Surface::Points(points.clone()), (&parts, &result.subtracted), Some(&truth_parts))?;
    let list = |parts: &[Superellipsoid]| parts.iter().map(|s| supershape_io::SuperquadricEntry::new(s, 0.0, 0.0)).collect::<Vec<_>>();
    let summary = json!({"cloud": cloud_path, "parts": parts_path, "points": points.len(), "truth": list(&truth), "found": list(&result.primitives),
        "iou": m.iou, "chamfer_l1_over_diagonal": m.chamfer, "seconds": seconds});
    Ok((summary, result.primitives))
}

/// The query part: a two-finger gripper descending onto the abstracted table — its distance,
/// first contact (time of impact) and the depth if it went 1 cm further — each timed as the
/// median of 101 runs.
fn queries(parts: &[Superellipsoid]) -> Result<serde_json::Value> {
    use nalgebra::Vector3;
    use supershape_query::{body_proximity, body_time_of_impact, Body};
    let median_microseconds = |run: &mut dyn FnMut() -> Result<()>| -> Result<f64> {
        let mut times = Vec::with_capacity(101);
        for _ in 0..101 {
            let start = std::time::Instant::now();
            run()?;
            times.push(start.elapsed().as_secs_f64() * 1e6);
        }
        supershape::fit::metrics::median(times).context("no timings")
    };
    let object = Body::new(parts.to_vec())?;
    let top = parts.iter().map(|s| s.pose().translation.z + s.scale()[2]).fold(f64::MIN, f64::max);
    let finger = |x: f64| {
        Superellipsoid::new(0.1, 0.1, [0.03, 0.08, 0.2]).and_then(|s| s.with_pose(supershape::Pose::translation(x, 0.1, top + 1.0)))
    };
    let gripper = Body::new(vec![finger(-0.25)?, finger(0.25)?])?;
    let velocity = Vector3::new(0.0, 0.0, -1.0);
    let apart = body_proximity(&object, &gripper)?;
    let distance_us = median_microseconds(&mut || Ok(body_proximity(&object, &gripper).map(|_| ())?))?;
    let (time, part, finger_index) =
        body_time_of_impact(&object, &gripper, velocity, 10.0)?.context("the gripper never touches the table")?;
    let toi_us = median_microseconds(&mut || Ok(body_time_of_impact(&object, &gripper, velocity, 10.0).map(|_| ())?))?;
    let touching = body_proximity(&object, &gripper.translated(&(velocity * time))?)?;
    let pressed = gripper.translated(&(velocity * (time + 0.01)))?;
    let overlap = body_proximity(&object, &pressed)?;
    let depth_us = median_microseconds(&mut || Ok(body_proximity(&object, &pressed).map(|_| ())?))?;
    Ok(json!({
        "parts": parts.len(), "distance": apart.pair.distance, "certificate": apart.pair.certificate, "distance_us": distance_us,
        "pairs_queried": apart.pairs_queried, "time_of_impact": time, "part": part, "finger": finger_index, "toi_us": toi_us,
        "contact_point": touching.pair.point_a.coords.as_slice(), "gap_at_contact": touching.pair.distance,
        "penetration_depth_1cm": -overlap.pair.distance, "depth_us": depth_us,
    }))
}

/// The CSG part: the bracket example scene meshed, checked against a Monte-Carlo volume of its
/// field, exported, and encoded.
fn modeling(out: &Path) -> Result<serde_json::Value> {
    use rand::{RngExt, SeedableRng};
    use supershape::implicit::{Field, Scene};
    let scene: Scene = serde_json::from_str(include_str!("../../../examples/scenes/bracket.json"))?;
    let start = std::time::Instant::now();
    let mesh = crate::model::mesh_scene(&scene, 160, None)?;
    let seconds = start.elapsed().as_secs_f64();
    let file = "bracket.glb";
    supershape_io::save_mesh(&out.join(file), &mesh, false)?;
    // An estimate of the volume independent of the mesher: the inside test at random points.
    let csg = scene.to_csg()?;
    let b = csg.bounds();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let samples = 200_000;
    let hits = (0..samples)
        .filter(|_| csg.contains(&nalgebra::Point3::from(nalgebra::Vector3::from_fn(|i, _| rng.random_range(b.min[i]..b.max[i])))))
        .count() as f64;
    let box_volume = (b.max - b.min).product();
    let fraction = hits / samples as f64;
    let code = supershape::code::encode_scene(&scene.root, supershape::code::Precision::Auto)?;
    Ok(json!({
        "scene": scene.name, "primitives": scene.root.leaf_count(), "mesh": file, "triangles": mesh.triangles.len(),
        "closed_manifold": mesh.is_closed_manifold(), "mesh_volume": mesh.volume(), "seconds": seconds,
        "monte_carlo_volume": fraction * box_volume, "monte_carlo_sigma": box_volume * (fraction * (1.0 - fraction) / samples as f64).sqrt(),
        "code": supershape::code::to_text(&code)?, "code_bytes": code.len(),
    }))
}

/// A JSON number or array of numbers, four decimals.
fn compact(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Array(a) => {
            format!("[{}]", a.iter().map(compact).collect::<Vec<_>>().join(", "))
        }
        serde_json::Value::Number(n) => format!("{:.4}", n.as_f64().unwrap_or(f64::NAN)),
        other => other.to_string(),
    }
}

/// The fitting part: a synthetic cloud with noise, a partial view and outliers (the EMS
/// authors' demo recipe), its EMS fit, and the truth beside it.
fn recovery(out: &Path) -> Result<serde_json::Value> {
    use supershape::fit::{fit, metrics, FitOptions};
    use supershape::sample::synth::{synthesize, SynthSet};
    let cloud = synthesize(SynthSet::Demo, 2026, 0, 1000)?;
    let cloud_path = out.join("noisy_partial_cloud.ply");
    supershape_io::write_points(&cloud_path, &cloud.points, false)?;
    let start = std::time::Instant::now();
    let f = fit(&cloud.points, &FitOptions::default())?;
    let milliseconds = start.elapsed().as_secs_f64() * 1e3;
    let mesh_path = out.join("noisy_partial_cloud_fit.glb");
    supershape_io::save_mesh(&mesh_path, &f.superellipsoid.mesh(&MeshOptions::with_resolution(128))?, false)?;
    let describe = |s: &Superellipsoid| {
        let t = s.pose().translation.vector;
        json!({"eps1": s.eps1(), "eps2": s.eps2(), "scale": s.scale(), "translation": [t.x, t.y, t.z],
               "euler_zyx_deg": supershape::spec::euler_zyx_deg(&s.pose().rotation)})
    };
    let flagged: Vec<bool> = f.inlier_posteriors.iter().map(|&z| z < 0.5).collect();
    let outliers = metrics::outlier_score(&flagged, &cloud.is_outlier);
    let mean_axis = cloud.truth.scale().iter().sum::<f64>() / 3.0;
    Ok(json!({
        "cloud": cloud_path, "fitted_mesh": mesh_path, "points": cloud.points.len(),
        "recipe": "60 % partial view, uniform noise ±5 % of a1, Gaussian outliers N(t, 2I) = 40 % of the surface points",
        "truth": describe(&cloud.truth), "fit": describe(&f.superellipsoid),
        "iou": metrics::volumetric_iou(&f.superellipsoid, &cloud.truth, 100_000, 1),
        "chamfer_over_mean_axis": metrics::chamfer_distance(&f.superellipsoid, &cloud.truth, 2000, 2)? / mean_axis,
        "outlier_recall": outliers.recall, "outlier_precision": outliers.precision,
        "milliseconds": milliseconds,
    }))
}
