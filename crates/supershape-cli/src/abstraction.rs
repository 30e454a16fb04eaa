//! `abstract` and `eval-abstraction`: many superquadrics from one object.

use anyhow::{bail, Context, Result};
use indicatif::ProgressBar;
use nalgebra::Point3;
use serde_json::json;
use std::path::Path;
use std::time::Instant;
use supershape::fit::metrics;
use supershape::mesh::isosurface::{mesh_field, IsosurfaceOptions};
use supershape::mesh::{MeshOptions, TriMesh};
use supershape::solid::{DeformedSuperellipsoid, Solid};
use supershape_abstract::{abstract_mesh, abstract_points, eval, AbstractOptions, Abstraction, MeshSolid};
use supershape_batch::abstraction_document;
use supershape_io::{read_surface, read_surface_at_most, FitDocument, GlbNode, Surface};

/// Distinct colours for the parts of an abstraction (golden-angle hues).
fn part_colour(k: usize) -> [f32; 4] {
    let h = (k as f32 * 0.381_966) % 1.0;
    let f = |n: f32| {
        let k = (n + h * 6.0) % 6.0;
        0.75 - 0.55 * (k.min(4.0 - k).clamp(0.0, 1.0))
    };
    [f(5.0), f(3.0), f(1.0), 1.0]
}

/// Cells along the longest side of the isosurface of a carved abstraction (a 0.4-radius mug's
/// 0.05 wall spans five; about 6 MB of GLB with its handle).
const CARVED_CELLS: usize = 96;

/// Writes the primitives (deformed ones as they are): one coloured node per primitive (.glb) or
/// one merged mesh. With subtracted parts, the carved solid (the union less them) as one
/// isosurface mesh instead: overlapping meshes cannot show a hollow.
pub fn write_parts(path: &Path, abstraction: &Abstraction) -> Result<()> {
    let meshes = if abstraction.subtracted.is_empty() {
        abstraction.solids()?.iter().map(|p| p.mesh(&MeshOptions::with_resolution(64))).collect::<Result<Vec<TriMesh>, _>>()?
    } else {
        vec![mesh_field(&abstraction.csg()?, &IsosurfaceOptions::cells(CARVED_CELLS))?]
    };
    let is_glb = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("glb"));
    if is_glb {
        let names: Vec<String> = (0..meshes.len()).map(|k| format!("primitive_{k}")).collect();
        let nodes: Vec<GlbNode> = meshes
            .iter()
            .enumerate()
            .map(|(k, mesh)| GlbNode { name: &names[k], mesh, color: part_colour(k), vertex_colors: None })
            .collect();
        let mut out = std::io::BufWriter::new(std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?);
        supershape_io::write_glb(&mut out, &nodes)?;
        std::io::Write::flush(&mut out)?;
    } else {
        let mut merged = TriMesh::default();
        for mesh in &meshes {
            merged.append(mesh);
        }
        supershape_io::save_mesh(path, &merged, false).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// Options of `supershape abstract`.
pub struct AbstractArgs<'a> {
    pub method: Option<&'a str>,
    pub max_primitives: usize,
    pub tolerance: f64,
    pub resolution: usize,
    pub labels: bool,
    pub max_points: Option<usize>,
    pub output: Option<&'a Path>,
    pub json: bool,
    pub deform: bool,
}

impl AbstractArgs<'_> {
    /// The library's options.
    pub fn options(&self) -> Result<AbstractOptions> {
        Ok(AbstractOptions {
            method: self.method.map(str::parse).transpose()?,
            max_primitives: self.max_primitives,
            tolerance: self.tolerance,
            resolution: self.resolution,
            deform: self.deform,
            ..AbstractOptions::default()
        })
    }
}

pub fn run_abstract(input: &Path, args: &AbstractArgs) -> Result<()> {
    if let Some(out) = args.output {
        supershape_io::MeshFormat::from_path(out, false)?;
    }
    let options = args.options()?;
    let surface = read_surface_at_most(input, args.max_points).with_context(|| format!("reading {}", input.display()))?;
    let spinner = ProgressBar::new_spinner();
    spinner.enable_steady_tick(std::time::Duration::from_millis(100));
    let progress = |m: &str| spinner.set_message(m.to_string());
    let start = Instant::now();
    let (result, points) = match &surface {
        Surface::Points(points) => (abstract_points(points, &options, &progress), points.clone()),
        Surface::Mesh(mesh) => (abstract_mesh(mesh, &options, &progress), Vec::new()),
    };
    spinner.finish_and_clear();
    let result = result?;
    let seconds = start.elapsed().as_secs_f64();
    if let Some(out) = args.output {
        write_parts(out, &result)?;
    }
    let mut doc = abstraction_document(&result, &points, seconds, args.labels)?;
    doc.input = Some(input.to_path_buf());
    if let Surface::Mesh(mesh) = &surface {
        doc.points = mesh.positions.len();
        doc.input_kind = Some("mesh".into());
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        println!(
            "{}: {} primitives{}{}{} by {} in {:.2} s; {:.1} % of the surface within {:.4} of a primitive{}",
            input.display(),
            result.primitives.len() + result.toroids.len(),
            match result.toroids.len() {
                0 => String::new(),
                n => format!(" ({n} supertoroid)"),
            },
            match result.deformed_count() {
                0 => String::new(),
                n => format!(" ({n} tapered or bent)"),
            },
            match result.subtracted.len() {
                0 => String::new(),
                n => format!(" less {n} subtracted (hollows, bores)"),
            },
            result.method.name(),
            seconds,
            100.0 * result.coverage,
            result.tolerance,
            args.output.map_or(String::new(), |o| format!("; written to {}", o.display()))
        );
        let subtracted = result.subtracted.iter().map(|p| (p.base(), p.deformation()));
        for (k, (s, d)) in result.primitives.iter().zip(&result.deformations).chain(subtracted).enumerate() {
            let t = s.pose().translation.vector;
            let deformation = if d.is_none() {
                String::new()
            } else {
                format!(", taper = ({:.3}, {:.3}), bend = {:.4} at {:.1}°", d.taper[0], d.taper[1], d.bend.curvature, d.bend.angle_deg)
            };
            println!(
                "  {k:2}: {}eps = ({:.3}, {:.3}), scale = ({:.4}, {:.4}, {:.4}), centre = ({:.4}, {:.4}, {:.4}){deformation}",
                if k >= result.primitives.len() { "subtracted, " } else { "" },
                s.eps1(),
                s.eps2(),
                s.scale()[0],
                s.scale()[1],
                s.scale()[2],
                t.x,
                t.y,
                t.z
            );
        }
        for (k, s) in result.toroids.iter().enumerate() {
            let t = s.pose().translation.vector;
            println!(
                "  {:2}: supertoroid, eps = ({:.3}, {:.3}), scale = ({:.4}, {:.4}, {:.4}), a4 = {:.4}, centre = ({:.4}, {:.4}, {:.4})",
                result.primitives.len() + result.subtracted.len() + k,
                s.eps1(),
                s.eps2(),
                s.scale()[0],
                s.scale()[1],
                s.scale()[2],
                s.a4(),
                t.x,
                t.y,
                t.z
            );
        }
    }
    Ok(())
}

/// Measures of primitives against an input surface (and a solid, when there is one).
pub struct Measures {
    pub chamfer: f64,
    pub iou: Option<f64>,
}

/// Chamfer-L1 of the parts less the `subtracted` ones against the input's points (a cloud, or
/// 20 000 samples of a mesh) and, for a closed mesh or given ground-truth parts, volumetric IoU.
pub fn measure(
    surface: &Surface,
    (parts, subtracted): (&[DeformedSuperellipsoid], &[DeformedSuperellipsoid]),
    truth: Option<&[DeformedSuperellipsoid]>,
) -> Result<Measures> {
    let points = surface_points(surface)?;
    let chamfer = eval::carved_chamfer_l1(&points, parts, subtracted, 5)?;
    let (lo, hi) = bounds(&points);
    let iou = match (truth, surface) {
        (Some(truth), _) => {
            Some(eval::carved_iou(parts, subtracted, |p| truth.iter().any(|s| s.inside_outside(p) <= 1.0), (lo, hi), 400_000, 3))
        }
        (None, Surface::Mesh(mesh)) if mesh.is_closed_manifold() => {
            let solid = MeshSolid::new(mesh)?;
            Some(eval::carved_iou(parts, subtracted, |p| solid.signed_distance(p) < 0.0, (lo, hi), 200_000, 3))
        }
        _ => None,
    };
    Ok(Measures { chamfer, iou })
}

/// The parts of a parts file: superquadrics (deformed ones as they are), or solids of any kind
/// when supertoroids are among them.
enum Parts {
    Superquadrics(Vec<DeformedSuperellipsoid>),
    Solids(Vec<Solid>),
}

/// The parts and subtracted parts of a parts file, and the document.
fn read_parts(path: &Path) -> Result<(Parts, Vec<DeformedSuperellipsoid>, FitDocument)> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let doc = FitDocument::from_json(&text).with_context(|| path.display().to_string())?;
    let parts = if doc.superquadrics.iter().any(|e| e.a4.is_some()) {
        Parts::Solids(doc.superquadrics.iter().map(|e| e.solid()).collect::<Result<_, _>>().with_context(|| path.display().to_string())?)
    } else {
        Parts::Superquadrics(doc.parts().with_context(|| path.display().to_string())?)
    };
    let subtracted = doc.subtracted_parts().with_context(|| path.display().to_string())?;
    Ok((parts, subtracted, doc))
}

/// The points of a cloud, or 20 000 samples of a mesh.
fn surface_points(surface: &Surface) -> Result<Vec<Point3<f64>>> {
    Ok(match surface {
        Surface::Points(p) => p.clone(),
        Surface::Mesh(mesh) => {
            let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(11);
            supershape::sample::mesh_surface_samples(mesh, 20_000, &mut rng)?
        }
    })
}

fn bounds(points: &[Point3<f64>]) -> (Point3<f64>, Point3<f64>) {
    points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)))
}

/// [`measure`] of parts of any kind (supertoroids among them), none subtracted.
fn measure_solids(surface: &Surface, solids: &[Solid]) -> Result<Measures> {
    let points = surface_points(surface)?;
    let chamfer = eval::solids_chamfer_l1(&points, solids, 5)?;
    let iou = match surface {
        Surface::Mesh(mesh) if mesh.is_closed_manifold() => {
            let solid = MeshSolid::new(mesh)?;
            Some(eval::solids_iou(solids, |p| solid.signed_distance(p) < 0.0, bounds(&points), 200_000, 3)?)
        }
        _ => None,
    };
    Ok(Measures { chamfer, iou })
}

pub fn run_eval_abstraction(input: &Path, parts_path: &Path, truth: Option<&Path>, json: bool) -> Result<()> {
    let surface = read_surface(input).with_context(|| format!("reading {}", input.display()))?;
    let (parts, subtracted, doc) = read_parts(parts_path)?;
    // Ground truth is a union of superquadrics (`synth --multi`).
    let truth = match truth.map(read_parts).transpose()?.map(|t| t.0) {
        None => None,
        Some(Parts::Superquadrics(t)) => Some(t),
        Some(Parts::Solids(_)) => bail!("ground truth with supertoroids is not measured"),
    };
    let m = match parts {
        Parts::Superquadrics(parts) if !parts.is_empty() => measure(&surface, (&parts, &subtracted), truth.as_deref())?,
        Parts::Superquadrics(_) => bail!("{}: no superquadrics", parts_path.display()),
        Parts::Solids(_) if !subtracted.is_empty() || truth.is_some() => {
            bail!("{}: parts with supertoroids are measured against the input alone, with nothing subtracted", parts_path.display())
        }
        Parts::Solids(solids) => measure_solids(&surface, &solids)?,
    };
    let count = doc.superquadrics.len();
    let report = json!({"input": input, "parts": parts_path, "primitives": count, "chamfer_l1_over_diagonal": m.chamfer,
        "iou": m.iou, "seconds": doc.seconds, "truth_primitives": truth.as_ref().map(Vec::len)});
    if json {
        crate::print_json(&report);
    } else {
        println!(
            "{}: {} primitives, Chamfer-L1 {:.3} % of the diagonal{}{}",
            input.display(),
            count,
            100.0 * m.chamfer,
            m.iou.map_or(String::new(), |v| format!(", IoU {v:.3}")),
            if doc.seconds > 0.0 { format!(", abstracted in {:.2} s", doc.seconds) } else { String::new() }
        );
    }
    Ok(())
}

/// One object of the synthetic abstraction benchmark.
#[derive(serde::Serialize)]
struct BenchmarkRow {
    index: u64,
    truth_primitives: usize,
    primitives: usize,
    iou: f64,
    chamfer_l1_over_diagonal: f64,
    seconds: f64,
    /// Deformed objects: how many found parts are tapered or bent ...
    #[serde(skip_serializing_if = "Option::is_none")]
    deformed_primitives: Option<usize>,
    /// ... and the rigid method on the same object.
    #[serde(skip_serializing_if = "Option::is_none")]
    rigid: Option<RigidRow>,
}

/// The rigid abstraction of a deformed object.
#[derive(serde::Serialize)]
struct RigidRow {
    primitives: usize,
    iou: f64,
    chamfer_l1_over_diagonal: f64,
    seconds: f64,
}

/// `eval-abstraction --synthetic N`: abstracts N synthetic multi-part objects and compares with
/// their ground truth; with `deformed`, objects of tapered and bent parts, abstracted with
/// deformed parts and rigidly (both reported).
pub fn run_synthetic_benchmark(objects: usize, points: usize, noise: f64, seed: u64, deformed: bool, json: bool) -> Result<()> {
    let bar = crate::recover::progress(objects);
    let mut rows = Vec::new();
    for index in 0..objects as u64 {
        let (cloud, truth) = if deformed {
            let object = supershape::sample::synth::synthesize_multi_deformed(seed, index, points, noise)?;
            (object.points, object.parts)
        } else {
            let object = supershape::sample::synth::synthesize_multi(seed, index, points, noise)?;
            (object.points, object.parts.into_iter().map(DeformedSuperellipsoid::from).collect())
        };
        let surface = Surface::Points(cloud.clone());
        let run = |deform: bool| -> Result<(supershape_abstract::Abstraction, Measures, f64)> {
            let start = Instant::now();
            let result = abstract_points(&cloud, &AbstractOptions { deform, ..AbstractOptions::default() }, &|_| {})?;
            let seconds = start.elapsed().as_secs_f64();
            let m = measure(&surface, (&result.parts()?, &result.subtracted), Some(&truth))?;
            Ok((result, m, seconds))
        };
        let (result, m, seconds) = run(deformed)?;
        let rigid = if deformed {
            let (r, m, seconds) = run(false)?;
            Some(RigidRow { primitives: r.primitives.len(), iou: m.iou.unwrap_or(f64::NAN), chamfer_l1_over_diagonal: m.chamfer, seconds })
        } else {
            None
        };
        rows.push(BenchmarkRow {
            index,
            truth_primitives: truth.len(),
            primitives: result.primitives.len(),
            iou: m.iou.unwrap_or(f64::NAN),
            chamfer_l1_over_diagonal: m.chamfer,
            seconds,
            deformed_primitives: deformed.then(|| result.deformed_count()),
            rigid,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let n = rows.len().max(1) as f64;
    let share = |f: &dyn Fn(&BenchmarkRow) -> bool| rows.iter().filter(|r| f(r)).count() as f64 / n;
    let iou_share = share(&|r| r.iou >= 0.9);
    let count_share = share(&|r| r.primitives == r.truth_primitives);
    let within_one = share(&|r| r.primitives.abs_diff(r.truth_primitives) <= 1);
    let median = |f: fn(&BenchmarkRow) -> f64| metrics::median(rows.iter().map(f)).unwrap_or(f64::NAN);
    let (median_iou, median_chamfer, median_seconds) = (median(|r| r.iou), median(|r| r.chamfer_l1_over_diagonal), median(|r| r.seconds));
    let total = |f: fn(&BenchmarkRow) -> Option<usize>| rows.iter().filter_map(f).sum::<usize>();
    let rigid_median = |f: fn(&RigidRow) -> f64| metrics::median(rows.iter().filter_map(|r| r.rigid.as_ref().map(f))).unwrap_or(f64::NAN);
    let rigid = deformed.then(|| {
        json!({"primitives": total(|r| r.rigid.as_ref().map(|x| x.primitives)), "median_iou": rigid_median(|r| r.iou),
            "median_chamfer_l1_over_diagonal": rigid_median(|r| r.chamfer_l1_over_diagonal), "median_seconds": rigid_median(|r| r.seconds)})
    });
    let summary = json!({"objects": objects, "points": points, "noise": noise, "seed": seed, "deformed": deformed,
        "iou_at_least_0_9": iou_share, "count_right": count_share, "count_within_one": within_one,
        "primitives": total(|r| Some(r.primitives)), "truth_primitives": total(|r| Some(r.truth_primitives)),
        "median_iou": median_iou, "median_chamfer_l1_over_diagonal": median_chamfer,
        "median_seconds": median_seconds, "max_seconds": rows.iter().map(|r| r.seconds).fold(0.0, f64::max),
        "rigid": rigid, "objects_detail": rows});
    if json {
        crate::print_json(&summary);
    } else {
        let rigid_header =
            if deformed { format!(" {:>8} {:>6} {:>7} {:>9} {:>7}", "deformed", "rigid", "IoU", "Chamfer%", "s") } else { String::new() };
        println!("{:>6} {:>6} {:>6} {:>7} {:>9} {:>7}{rigid_header}", "object", "truth", "found", "IoU", "Chamfer%", "s");
        for r in &rows {
            let rigid = match (&r.rigid, r.deformed_primitives) {
                (Some(x), Some(d)) => {
                    format!(" {d:>8} {:>6} {:>7.3} {:>9.3} {:>7.2}", x.primitives, x.iou, 100.0 * x.chamfer_l1_over_diagonal, x.seconds)
                }
                _ => String::new(),
            };
            println!(
                "{:>6} {:>6} {:>6} {:>7.3} {:>9.3} {:>7.2}{rigid}",
                r.index,
                r.truth_primitives,
                r.primitives,
                r.iou,
                100.0 * r.chamfer_l1_over_diagonal,
                r.seconds
            );
        }
        if deformed {
            println!(
                "rigid method on the same objects: {} primitives in all (deformed: {}), median Chamfer-L1 {:.3} %, median IoU {:.3}",
                total(|r| r.rigid.as_ref().map(|x| x.primitives)),
                total(|r| Some(r.primitives)),
                100.0 * rigid_median(|r| r.chamfer_l1_over_diagonal),
                rigid_median(|r| r.iou)
            );
        }
        println!(
            "{objects} objects of {points} points, noise {noise}: IoU ≥ 0.9 on {:.0} %, count right {:.0} % (±1: {:.0} %), median IoU {:.3}, median Chamfer-L1 {:.3} %, median {:.2} s",
            100.0 * iou_share,
            100.0 * count_share,
            100.0 * within_one,
            median_iou,
            100.0 * median_chamfer,
            median_seconds
        );
    }
    Ok(())
}
