//! `fit`, `sample`, `synth` and `eval`: recovering superquadrics from point clouds.

use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::Point3;
use rayon::prelude::*;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;
use supershape::fit::{fit, fit_deformed, metrics, DeformMode, Fit, FitModel, FitOptions};
use supershape::mesh::MeshOptions;
use supershape::sample::synth::{synthesize, synthesize_deformed, DeformedSet, SynthSet};
use supershape::solid::Solid;
use supershape::spec::euler_zyx_deg;
use supershape::Shape;
use supershape_batch::{deformed_fit_document, fit_document, is_input, model_fit, Job, Reading};
use supershape_io::{read_points, read_points_at_most, write_points, BatchEntry, FitDocument, MeshPoints, SuperquadricEntry};

pub fn options(method: &str, outlier_ratio: Option<f64>) -> Result<FitOptions> {
    Ok(FitOptions { method: method.parse()?, outlier_ratio, ..FitOptions::default() })
}

/// The input files directly in `dir` (not below it: a tree is a dataset, `--out`).
fn clouds_in(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && is_input(p))
        .collect();
    files.sort();
    Ok(files)
}

pub fn progress(len: usize) -> ProgressBar {
    let bar = ProgressBar::new(len as u64);
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} {msg} ({eta})").expect("static template"));
    bar
}

/// `supershape fit INPUT`: one cloud, or every cloud of a folder in parallel.
pub fn run_fit(
    input: &Path,
    opts: &FitOptions,
    reading: Reading,
    deform: Option<DeformMode>,
    output: Option<&Path>,
    json_out: bool,
) -> Result<()> {
    if input.is_dir() {
        let files = clouds_in(input)?;
        if files.is_empty() {
            bail!("{}: no point cloud files", input.display());
        }
        let bar = progress(files.len());
        let job = Job::Fit { options: *opts, reading, deform };
        let results: Vec<BatchEntry> = files
            .par_iter()
            .map(|path| {
                let r = job.run(path);
                bar.inc(1);
                match r {
                    Ok(doc) => BatchEntry { file: path.clone(), fit: Some(doc), error: None },
                    Err(e) => BatchEntry { file: path.clone(), fit: None, error: Some(e) },
                }
            })
            .collect();
        bar.finish_and_clear();
        if json_out {
            println!("{}", serde_json::to_string_pretty(&json!({"fits": results}))?);
        } else {
            for r in &results {
                match (&r.error, r.fit.as_ref().and_then(|f| f.superquadrics.first())) {
                    (Some(e), _) => println!("{}: error: {e}", r.file.display()),
                    (None, Some(s)) => println!(
                        "{}: eps = ({:.4}, {:.4}), scale = {:?}, inliers {:.1} %{}",
                        r.file.display(),
                        s.eps1,
                        s.eps2,
                        s.scale,
                        100.0 * s.inlier_ratio,
                        s.deformation.as_ref().map_or(String::new(), |d| format!(
                            ", taper = ({:.3}, {:.3}), bend = {:.4} at {:.1}°",
                            d.taper[0], d.taper[1], d.bend, d.bend_angle
                        ))
                    ),
                    (None, None) => {}
                }
            }
        }
        return Ok(());
    }
    if let Some(mode) = deform {
        return run_fit_deformed(input, opts, mode, reading, output, json_out);
    }
    let (doc, f) = fit_file(input, opts, reading)?;
    if let Some(path) = output {
        let mesh = f.superellipsoid.mesh(&MeshOptions::with_resolution(128))?;
        supershape_io::save_mesh(path, &mesh, false).with_context(|| format!("writing {}", path.display()))?;
    }
    if json_out {
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        let s = &f.superellipsoid;
        let t = s.pose().translation.vector;
        println!("method {}  points {}  {:.2} ms", opts.method.name(), f.inlier_posteriors.len(), doc.seconds * 1e3);
        println!("eps1 {:.6}  eps2 {:.6}", s.eps1(), s.eps2());
        println!("scale {:.6} {:.6} {:.6}", s.scale()[0], s.scale()[1], s.scale()[2]);
        println!("translation {:.6} {:.6} {:.6}", t.x, t.y, t.z);
        println!("rotation (ZYX Euler, degrees) {:?}", euler_zyx_deg(&s.pose().rotation).map(|a| (a * 1e4).round() / 1e4 + 0.0));
        println!("inlier ratio {:.4}  residual {:.6}", f.inlier_ratio, f.residual);
        for k in f.unobserved_axes() {
            println!(
                "a{} unobserved: the points span {:.0} % of the extent along it; its size is extrapolated from the shape",
                k + 1,
                100.0 * f.observed_extent[k]
            );
        }
    }
    Ok(())
}

/// `supershape fit INPUT --model supertoroid|auto`: one cloud, a supertoroid — or, with auto,
/// whichever of it and the superellipsoid has the lower information criterion.
pub fn run_fit_model(
    input: &Path,
    opts: &FitOptions,
    reading: Reading,
    model: FitModel,
    output: Option<&Path>,
    json_out: bool,
) -> Result<()> {
    let points = read_points_at_most(input, reading.mesh_points, reading.max_points)?;
    let fitted = model_fit(&points, opts, model).with_context(|| input.display().to_string())?;
    if let Some(path) = output {
        let mesh = fitted.solid.mesh(&MeshOptions::with_resolution(128))?;
        supershape_io::save_mesh(path, &mesh, false).with_context(|| format!("writing {}", path.display()))?;
    }
    if json_out {
        println!("{}", serde_json::to_string_pretty(&fitted.document)?);
    } else {
        let doc: FitDocument = serde_json::from_value(fitted.document.clone())?;
        let e = &doc.superquadrics[0];
        println!("{}  points {}  {:.2} ms", fitted.document["model"]["chosen"].as_str().unwrap_or(""), points.len(), doc.seconds * 1e3);
        println!("eps1 {:.6}  eps2 {:.6}{}", e.eps1, e.eps2, e.a4.map_or(String::new(), |a4| format!("  a4 {a4:.6}")));
        println!("scale {:.6} {:.6} {:.6}", e.scale[0], e.scale[1], e.scale[2]);
        println!("translation {:.6} {:.6} {:.6}", e.translation[0], e.translation[1], e.translation[2]);
        println!("inlier ratio {:.4}  residual {:.6}", e.inlier_ratio, e.residual);
    }
    Ok(())
}

/// `supershape fit INPUT --deform MODE`: one cloud, a tapered and/or bent superquadric.
fn run_fit_deformed(
    input: &Path,
    opts: &FitOptions,
    mode: DeformMode,
    reading: Reading,
    output: Option<&Path>,
    json_out: bool,
) -> Result<()> {
    let points = read_points_at_most(input, reading.mesh_points, reading.max_points)?;
    let start = Instant::now();
    let f = fit_deformed(&points, opts, mode).with_context(|| input.display().to_string())?;
    let seconds = start.elapsed().as_secs_f64();
    let doc = deformed_fit_document(&f, opts.method, points.len(), seconds);
    if let Some(path) = output {
        let mesh = f.solid.mesh(&MeshOptions::with_resolution(128))?;
        supershape_io::save_mesh(path, &mesh, false).with_context(|| format!("writing {}", path.display()))?;
    }
    let chosen = if matches!(f.solid, Solid::Deformed(_)) { "deformed" } else { "rigid" };
    if json_out {
        let mut value = serde_json::to_value(&doc)?;
        value["deform"] = json!({"mode": mode.name(), "chosen": chosen, "bic": {"rigid": f.bic[0], "deformed": f.bic[1]}});
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        let e = &doc.superquadrics[0];
        println!("method {} --deform {}  points {}  {:.2} ms: {chosen}", opts.method.name(), mode.name(), points.len(), seconds * 1e3);
        println!("eps1 {:.6}  eps2 {:.6}", e.eps1, e.eps2);
        println!("scale {:.6} {:.6} {:.6}", e.scale[0], e.scale[1], e.scale[2]);
        if let Some(d) = e.deformation {
            println!("taper {:.6} {:.6}  bend {:.6} at {:.3}°", d.taper[0], d.taper[1], d.bend, d.bend_angle);
        }
        println!("translation {:.6} {:.6} {:.6}", e.translation[0], e.translation[1], e.translation[2]);
        println!("inlier ratio {:.4}  residual {:.6}  BIC rigid {:.1}, deformed {:.1}", f.inlier_ratio, f.residual, f.bic[0], f.bic[1]);
    }
    Ok(())
}

fn fit_file(path: &Path, opts: &FitOptions, reading: Reading) -> Result<(FitDocument, Fit)> {
    let points = read_points_at_most(path, reading.mesh_points, reading.max_points)?;
    let start = Instant::now();
    let f = fit(&points, opts).with_context(|| path.display().to_string())?;
    let seconds = start.elapsed().as_secs_f64();
    Ok((fit_document(&f, opts.method, points.len(), seconds), f))
}

/// `supershape sample`: points on a superellipsoid, equal-distance or area-uniform; on a
/// tapered or bent one, area-uniform on its fine mesh.
pub fn run_sample(shape: &Shape, spacing: Option<f64>, random: Option<usize>, seed: u64, output: &Path, ascii: bool) -> Result<usize> {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let points = match (shape, spacing, random) {
        (Shape::Superellipsoid(s), Some(d), None) => supershape::sample::equal_distance_samples(s, d)?,
        (Shape::Superellipsoid(s), None, Some(n)) => supershape::sample::random_surface_samples(s, n, &mut rng)?,
        (Shape::Deformed(d), None, Some(n)) => {
            supershape::sample::mesh_surface_samples(&d.mesh(&MeshOptions::with_resolution(256))?, n, &mut rng)?
        }
        (Shape::Deformed(_), Some(_), None) => bail!("equal-distance samples are for undeformed superellipsoids: use --random N"),
        (Shape::Superellipsoid(_) | Shape::Deformed(_), _, _) => bail!("give exactly one of --spacing D or --random N"),
        _ => bail!("sample draws points on superellipsoids"),
    };
    write_points(output, &points, ascii)?;
    Ok(points.len())
}

/// The method name of ground-truth documents.
const GROUND_TRUTH: &str = "ground_truth";

/// A synthetic recipe: a rigid set, or a deformed one (tapered, bent, both).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Recipe {
    /// A rigid superquadric recipe.
    Rigid(SynthSet),
    /// A deformed superquadric recipe.
    Deformed(DeformedSet),
}

impl Recipe {
    /// The recipes of a comma-separated list: set names, `all` (the rigid sets) and `deformed`
    /// (the deformed ones).
    pub fn parse_list(text: &str) -> Result<Vec<Recipe>> {
        let mut out = Vec::new();
        for name in text.split(',').map(str::trim) {
            match name {
                "all" => out.extend(SynthSet::ALL.map(Recipe::Rigid)),
                "deformed" => out.extend(DeformedSet::ALL.map(Recipe::Deformed)),
                _ => out.push(match DeformedSet::from_name(name) {
                    Ok(set) => Recipe::Deformed(set),
                    Err(_) => Recipe::Rigid(SynthSet::from_name(name)?),
                }),
            }
        }
        Ok(out)
    }

    fn name(self) -> &'static str {
        match self {
            Recipe::Rigid(set) => set.name(),
            Recipe::Deformed(set) => set.name(),
        }
    }
}

/// `supershape synth`: ground-truth clouds of the named recipes, with their truth as fit JSON.
pub fn run_synth(recipes: &[Recipe], count: usize, points: usize, seed: u64, out: &Path) -> Result<usize> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut written = 0;
    for &recipe in recipes {
        for i in 0..count {
            let (cloud, is_outlier, entry) = match recipe {
                Recipe::Rigid(set) => {
                    let c = synthesize(set, seed, i as u64, points)?;
                    (
                        c.points,
                        c.is_outlier,
                        Box::new(move |ratio| SuperquadricEntry::new(&c.truth, ratio, 0.0)) as Box<dyn Fn(f64) -> SuperquadricEntry>,
                    )
                }
                Recipe::Deformed(set) => {
                    let c = synthesize_deformed(set, seed, i as u64, points)?;
                    (
                        c.points,
                        c.is_outlier,
                        Box::new(move |ratio| SuperquadricEntry::deformed(&c.truth, ratio, 0.0)) as Box<dyn Fn(f64) -> SuperquadricEntry>,
                    )
                }
            };
            let stem = format!("{}_{i:03}", recipe.name());
            write_points(&out.join(format!("{stem}.ply")), &cloud, false)?;
            let outliers: Vec<usize> = is_outlier.iter().enumerate().filter(|(_, &o)| o).map(|(k, _)| k).collect();
            let truth = FitDocument {
                set: Some(recipe.name().to_string()),
                seed: Some(seed),
                outlier_indices: Some(outliers.clone()),
                ..FitDocument::new(vec![entry(1.0 - outliers.len() as f64 / cloud.len() as f64)], GROUND_TRUTH, cloud.len(), 0.0)
            };
            std::fs::write(out.join(format!("{stem}.json")), serde_json::to_string_pretty(&truth)?)?;
            written += 1;
        }
    }
    Ok(written)
}

/// Writes `count` multi-part objects (PLY + truth JSON with every part and per-point labels).
pub fn run_synth_multi(count: usize, points: usize, seed: u64, out: &Path) -> Result<usize> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    for i in 0..count {
        let c = supershape::sample::synth::synthesize_multi(seed, i as u64, points, 0.005)?;
        let stem = format!("multi_{i:03}");
        write_points(&out.join(format!("{stem}.ply")), &c.points, false)?;
        let parts: Vec<_> = c
            .parts
            .iter()
            .enumerate()
            .map(|(k, p)| SuperquadricEntry::new(p, c.labels.iter().filter(|&&l| l == k).count() as f64 / c.points.len() as f64, 0.0))
            .collect();
        let truth = FitDocument {
            set: Some("multi".into()),
            seed: Some(seed),
            labels: Some(c.labels.iter().map(|&l| Some(l)).collect()),
            ..FitDocument::new(parts, GROUND_TRUTH, c.points.len(), 0.0)
        };
        std::fs::write(out.join(format!("{stem}.json")), serde_json::to_string_pretty(&truth)?)?;
    }
    Ok(count)
}

/// One evaluated cloud.
#[derive(serde::Serialize)]
struct Evaluation {
    cloud: String,
    set: String,
    points: usize,
    seconds: f64,
    iou: f64,
    /// Deformed truths: the IoU of the rigid fit of the same cloud.
    #[serde(skip_serializing_if = "Option::is_none")]
    rigid_iou: Option<f64>,
    /// Rigid truths: Chamfer distance over the mean semi-axis.
    #[serde(skip_serializing_if = "Option::is_none")]
    chamfer_rel: Option<f64>,
    /// Fitted volume over true volume: a partial view must not be explained by a solid far
    /// larger than the object.
    volume_ratio: f64,
    #[serde(skip)]
    outliers: Option<metrics::OutlierScore>,
}

/// One row of `eval`'s table.
#[derive(serde::Serialize)]
struct SetSummary {
    set: String,
    clouds: usize,
    median_points: Option<f64>,
    median_ms: Option<f64>,
    median_ms_per_1k_points: Option<f64>,
    median_iou: Option<f64>,
    #[serde(rename = "iou_above_0.9")]
    iou_above_0_9: usize,
    /// Deformed sets: rigid fits above IoU 0.9.
    #[serde(rename = "rigid_iou_above_0.9", skip_serializing_if = "Option::is_none")]
    rigid_iou_above_0_9: Option<usize>,
    median_chamfer_over_mean_axis: Option<f64>,
    /// Fits whose volume exceeds twice the true volume.
    volume_above_2x: usize,
    outlier_precision: Option<f64>,
    outlier_recall: Option<f64>,
}

/// `supershape eval DIR`: fits each cloud that has a ground-truth JSON beside it (one thread per
/// fit, timed) and reports per set.
pub fn run_eval(dir: &Path, opts: &FitOptions, json_out: bool) -> Result<()> {
    let files: Vec<(PathBuf, PathBuf)> =
        clouds_in(dir)?.into_iter().map(|p| (p.with_extension("json"), p)).filter(|(j, _)| j.exists()).map(|(j, p)| (p, j)).collect();
    if files.is_empty() {
        bail!("{}: no clouds with a ground-truth .json beside them (make some with `supershape synth`)", dir.display());
    }
    let bar = progress(files.len());
    // Timing is measured one fit at a time so it is not disturbed by parallel fits.
    let mut evaluations = Vec::new();
    for (cloud, truth_path) in &files {
        bar.set_message(cloud.file_name().and_then(|n| n.to_str()).unwrap_or("").to_string());
        let doc = FitDocument::from_json(&std::fs::read_to_string(truth_path)?).with_context(|| truth_path.display().to_string())?;
        let truth = doc.superquadrics.first().context("ground truth has no superquadric")?.solid()?;
        let points: Vec<Point3<f64>> = read_points(cloud, MeshPoints::default())?;
        let start = Instant::now();
        // A deformed truth is fitted deformed (taper and bend), and its rigid fit scored beside.
        let (posteriors, seconds, iou, rigid_iou, chamfer_rel, volume_ratio) = match &truth {
            Solid::Deformed(t) => {
                let f = fit_deformed(&points, opts, DeformMode::Both).with_context(|| cloud.display().to_string())?;
                let seconds = start.elapsed().as_secs_f64();
                let Solid::Deformed(fitted) = &f.solid else { unreachable!("--deform both keeps the deformation") };
                let iou = metrics::volumetric_iou(fitted, t, 40_000, 11);
                let rigid = metrics::volumetric_iou(&f.rigid.superellipsoid, t, 40_000, 11);
                (f.inlier_posteriors, seconds, iou, Some(rigid), None, fitted.volume() / t.volume())
            }
            Solid::Superellipsoid(t) => {
                let f = fit(&points, opts).with_context(|| cloud.display().to_string())?;
                let seconds = start.elapsed().as_secs_f64();
                let mean_axis = t.scale().iter().sum::<f64>() / 3.0;
                let chamfer = metrics::chamfer_distance(&f.superellipsoid, t, 2000, 13)? / mean_axis;
                let iou = metrics::volumetric_iou(&f.superellipsoid, t, 40_000, 11);
                (f.inlier_posteriors, seconds, iou, None, Some(chamfer), f.superellipsoid.volume() / t.volume())
            }
            _ => bail!("{}: the truth is not a superquadric", truth_path.display()),
        };
        let outliers = doc.outlier_indices.as_ref().filter(|a| !a.is_empty()).map(|indices| {
            let mut is_outlier = vec![false; points.len()];
            indices.iter().filter(|&&i| i < points.len()).for_each(|&i| is_outlier[i] = true);
            let flagged: Vec<bool> = posteriors.iter().map(|&z| z < 0.5).collect();
            metrics::outlier_score(&flagged, &is_outlier)
        });
        let set = doc.set.clone().unwrap_or_else(|| {
            cloud.file_stem().and_then(|s| s.to_str()).and_then(|s| s.rsplit_once('_')).map_or("all".into(), |(a, _)| a.to_string())
        });
        let cloud = cloud.file_name().and_then(|n| n.to_str()).unwrap_or("").to_string();
        evaluations.push(Evaluation { cloud, set, points: points.len(), seconds, iou, rigid_iou, chamfer_rel, volume_ratio, outliers });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let mut sets: Vec<String> = evaluations.iter().map(|e| e.set.clone()).collect();
    sets.dedup();
    let order = |s: &String| {
        SynthSet::ALL.iter().map(|k| k.name()).chain(DeformedSet::ALL.iter().map(|k| k.name())).position(|k| k == s).unwrap_or(usize::MAX)
    };
    sets.sort_by_key(order);
    sets.dedup();
    let rows: Vec<SetSummary> = sets
        .iter()
        .map(|set| {
            let e: Vec<&Evaluation> = evaluations.iter().filter(|e| &e.set == set).collect();
            let median_of = |f: &dyn Fn(&Evaluation) -> f64| metrics::median(e.iter().map(|e| f(e)));
            let scores: Vec<metrics::OutlierScore> = e.iter().filter_map(|e| e.outliers).collect();
            SetSummary {
                set: set.clone(),
                clouds: e.len(),
                median_points: median_of(&|e| e.points as f64),
                median_ms: median_of(&|e| e.seconds * 1e3),
                median_ms_per_1k_points: median_of(&|e| e.seconds * 1e6 / e.points as f64),
                median_iou: median_of(&|e| e.iou),
                iou_above_0_9: e.iter().filter(|e| e.iou > 0.9).count(),
                rigid_iou_above_0_9: e
                    .iter()
                    .any(|e| e.rigid_iou.is_some())
                    .then(|| e.iter().filter(|e| e.rigid_iou.is_some_and(|r| r > 0.9)).count()),
                median_chamfer_over_mean_axis: metrics::median(e.iter().filter_map(|e| e.chamfer_rel)),
                volume_above_2x: e.iter().filter(|e| e.volume_ratio > 2.0).count(),
                outlier_precision: metrics::median(scores.iter().filter_map(|s| s.precision)),
                outlier_recall: metrics::median(scores.iter().filter_map(|s| s.recall)),
            }
        })
        .collect();
    if json_out {
        println!("{}", serde_json::to_string_pretty(&json!({"method": opts.method.name(), "sets": rows, "clouds": evaluations}))?);
        return Ok(());
    }
    println!(
        "method {}\n{:<10} {:>6} {:>9} {:>10} {:>10} {:>10} {:>10} {:>11} {:>8} {:>9} {:>9}",
        opts.method.name(),
        "set",
        "clouds",
        "median ms",
        "ms/1k pts",
        "median IoU",
        "IoU > 0.9",
        "rigid",
        "Chamfer/ā",
        "vol > 2×",
        "out.prec",
        "out.rec"
    );
    let cell = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.4}"));
    for r in &rows {
        println!(
            "{:<10} {:>6} {:>9.2} {:>10.2} {:>10.4} {:>7}/{:<2} {:>10} {:>11} {:>8} {:>9} {:>9}",
            r.set,
            r.clouds,
            r.median_ms.unwrap_or(f64::NAN),
            r.median_ms_per_1k_points.unwrap_or(f64::NAN),
            r.median_iou.unwrap_or(f64::NAN),
            r.iou_above_0_9,
            r.clouds,
            r.rigid_iou_above_0_9.map_or("-".to_string(), |n| format!("{n}/{}", r.clouds)),
            r.median_chamfer_over_mean_axis.map_or("-".to_string(), |v| format!("{v:.5}")),
            r.volume_above_2x,
            cell(r.outlier_precision),
            cell(r.outlier_recall)
        );
    }
    Ok(())
}
