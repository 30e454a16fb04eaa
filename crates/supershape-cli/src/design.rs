//! `optimize` and `stress`: shape optimisation and plane-stress analysis of plates with a
//! supershape hole.

use crate::shapes::{CurveArgs, Given, ShapeArgs};
use anyhow::{bail, Context, Result};
use nalgebra::Point2;
use serde_json::json;
use std::path::Path;
use supershape::code::{self, Precision};
use supershape::spec::ShapeSpec;
use supershape::Shape;
use supershape_fea::plot::{field_mesh, svg, Field};
use supershape_fea::{solve, Loads, Material, MeshSize, Plate};
use supershape_optimize::{Constraint, Goal, Measures, PlateStress, Problem, ShapeMeasures, Variable};

/// Which stress a picture shows.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum FieldArg {
    /// Von Mises stress.
    VonMises,
    /// First principal stress.
    Principal,
    /// σxx.
    SigmaXx,
    /// σyy.
    SigmaYy,
    /// τxy.
    TauXy,
}

impl From<FieldArg> for Field {
    fn from(f: FieldArg) -> Field {
        match f {
            FieldArg::VonMises => Field::VonMises,
            FieldArg::Principal => Field::Principal,
            FieldArg::SigmaXx => Field::SigmaXx,
            FieldArg::SigmaYy => Field::SigmaYy,
            FieldArg::TauXy => Field::TauXy,
        }
    }
}

/// The plate, load and mesh of a stress analysis (shared by `stress` and stress objectives).
#[derive(clap::Args, Clone, Debug)]
pub struct PlateArgs {
    /// Plate width and height (centred on the origin).
    #[arg(long, value_name = "W,H", default_value = "10,30", global = true)]
    pub plate: String,
    /// Tension σx, σy on the plate's sides (traction units; stresses come out in them).
    #[arg(long, value_name = "SX,SY", default_value = "0,1", allow_hyphen_values = true, global = true)]
    pub tension: String,
    /// Young's modulus.
    #[arg(long, default_value_t = 200e3, global = true)]
    pub young: f64,
    /// Poisson's ratio.
    #[arg(long, default_value_t = 0.3, global = true)]
    pub poisson: f64,
    /// Element edges around the hole's perimeter.
    #[arg(long, default_value_t = 128, global = true)]
    pub per_hole: usize,
    /// Largest element edge (default: the plate's smaller side / 12).
    #[arg(long, global = true)]
    pub h_max: Option<f64>,
}

fn pair(text: &str, what: &str) -> Result<[f64; 2]> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .with_context(|| format!("{what}: {text:?} is not two numbers"))?;
    match values[..] {
        [a, b] if a.is_finite() && b.is_finite() => Ok([a, b]),
        _ => bail!("{what} takes two finite numbers A,B, got {text:?}"),
    }
}

impl PlateArgs {
    fn stress_measures(&self) -> Result<PlateStress> {
        let size = pair(&self.plate, "--plate")?;
        if !(size[0] > 0.0 && size[1] > 0.0) {
            bail!("--plate needs a positive width and height");
        }
        if !(8..=100_000).contains(&self.per_hole) {
            bail!("--per-hole must be in 8..=100000");
        }
        Ok(PlateStress {
            size,
            tension: pair(&self.tension, "--tension")?,
            material: Material::new(self.young, self.poisson)?,
            per_hole: self.per_hole,
            h_max: self.h_max.unwrap_or(size[0].min(size[1]) / 12.0),
            geometry: ShapeMeasures::default(),
        })
    }
}

/// The hole (or none) from a kind with parameters or a code.
fn hole(shape: Option<CurveArgs>, code: Option<&str>) -> Result<Option<Shape>> {
    if shape.is_none() && code.is_none() {
        return Ok(None);
    }
    let args = shape.map(|s| s.widen());
    Ok(Some(Given::resolve(args.as_ref(), code)?.into_curve()?))
}

/// `supershape stress`.
pub fn run_stress(
    shape: Option<CurveArgs>,
    code: Option<&str>,
    centre: &str,
    plate: &PlateArgs,
    field: FieldArg,
    output: Option<&Path>,
    json: bool,
) -> Result<()> {
    let field = Field::from(field);
    let setup = plate.stress_measures()?;
    let centre = pair(centre, "--centre")?;
    let hole = hole(shape, code)?;
    let mut model = Plate::rectangle(setup.size[0], setup.size[1], setup.material);
    let extent = match &hole {
        Some(shape) => {
            model = model.with_hole(shape.clone(), Point2::new(centre[0], centre[1]));
            let m = ShapeMeasures::default().evaluate(shape, &["width", "height"])?;
            m[0].max(m[1])
        }
        None => setup.size[0].min(setup.size[1]),
    };
    let size = MeshSize::around_holes(extent, setup.per_hole, setup.h_max);
    let start = std::time::Instant::now();
    let solution = solve(&model, &Loads::tension(setup.tension[0], setup.tension[1]), &size)?;
    let seconds = start.elapsed().as_secs_f64();
    let summary = solution.summary();
    if let Some(path) = output {
        let values = field.values(&solution);
        let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("svg") => {
                std::fs::write(path, svg(&solution, &values, field.label())).with_context(|| format!("writing {}", path.display()))?
            }
            Some("ply" | "glb") => {
                let (mesh, colours, _) = field_mesh(&solution, &values);
                supershape_io::save_colored_mesh(path, &mesh, &colours, false).with_context(|| format!("writing {}", path.display()))?;
            }
            _ => bail!("{}: the stress picture is .svg, .ply or .glb", path.display()),
        }
    }
    if json {
        crate::print_json(&json!({
            "max_von_mises": summary.max_von_mises.value, "max_sigma_yy": summary.max_sigma_yy.value,
            "max_sigma_xx": summary.max_sigma_xx.value, "max_principal": summary.max_principal.value,
            "location": summary.max_von_mises.location, "peaks": summary,
            "unknowns": solution.unknowns, "elements": solution.mesh.elements.len(), "nodes": solution.mesh.nodes.len(),
            "seconds": seconds, "output": output,
        }));
    } else {
        let at = |p: [f64; 2]| format!("({:.4}, {:.4})", p[0], p[1]);
        println!(
            "max von Mises {:.6} at {}; max σyy {:.6} at {}; max principal {:.6}",
            summary.max_von_mises.value,
            at(summary.max_von_mises.location),
            summary.max_sigma_yy.value,
            at(summary.max_sigma_yy.location),
            summary.max_principal.value
        );
        println!("{} quadratic elements, {} unknowns, solved in {seconds:.2} s", solution.mesh.elements.len(), solution.unknowns);
        if let Some(path) = output {
            println!("{} written to {}", field.label(), path.display());
        }
    }
    Ok(())
}

/// What `optimize` was asked.
pub struct OptimizeRequest<'a> {
    pub shape: Option<ShapeArgs>,
    pub code: Option<&'a str>,
    pub vary: &'a [String],
    pub minimize: Option<&'a str>,
    pub maximize: Option<&'a str>,
    pub subject_to: &'a [String],
    pub starts: usize,
    pub seed: u64,
    pub plate: &'a PlateArgs,
    pub json: bool,
}

/// `supershape optimize`.
pub fn run_optimize(request: OptimizeRequest) -> Result<()> {
    let base: ShapeSpec = match (&request.shape, request.code) {
        (Some(args), None) => args.spec()?,
        (None, Some(code)) => ShapeSpec::from_shape(&Given::from_code(code)?.into_shape()),
        (Some(_), Some(_)) => bail!("give a shape kind with parameters or --code, not both"),
        (None, None) => bail!("give a shape kind (e.g. superellipse --n 2) or --code CODE"),
    };
    let (objective, goal) = match (request.minimize, request.maximize) {
        (Some(m), None) => (m, Goal::Minimize),
        (None, Some(m)) => (m, Goal::Maximize),
        _ => bail!("give exactly one of --minimize MEASURE or --maximize MEASURE"),
    };
    let vary = request.vary.iter().flat_map(|v| split_list(v)).map(|v| Variable::parse(&v)).collect::<Result<Vec<_>, _>>()?;
    let constraints =
        request.subject_to.iter().flat_map(|c| split_list(c)).map(|c| Constraint::parse(&c)).collect::<Result<Vec<_>, _>>()?;
    if !(1..=1000).contains(&request.starts) {
        bail!("--starts must be in 1..=1000");
    }
    let stress = request.plate.stress_measures()?;
    let measures: &dyn Measures = &stress;
    let problem =
        Problem { base, vary, objective: objective.to_string(), goal, constraints, measures, starts: request.starts, seed: request.seed };
    let start = std::time::Instant::now();
    let optimum = problem.solve()?;
    let seconds = start.elapsed().as_secs_f64();
    let shape = optimum.spec.to_shape()?;
    let code = code::encode_text(&shape, Precision::Auto).ok();
    if request.json {
        crate::print_json(&json!({
            "parameters": optimum.values.iter().map(|(n, v)| (n.clone(), json!(v))).collect::<serde_json::Map<_, _>>(),
            "shape": serde_json::to_value(&optimum.spec)?, "code": code, "objective": {"measure": objective, "goal": goal, "value": optimum.objective},
            "constraints": optimum.constraints.iter().map(|(m, v, r)| json!({"measure": m, "value": v, "residual": r})).collect::<Vec<_>>(),
            "iterations": optimum.iterations, "evaluations": optimum.evaluations, "seconds": seconds,
        }));
    } else {
        let values: Vec<String> = optimum.values.iter().map(|(n, v)| format!("{n} = {v:.10}")).collect();
        println!("{}: {}", if goal == Goal::Minimize { "minimum" } else { "maximum" }, values.join(", "));
        println!("{objective} = {:.12}", optimum.objective);
        for (m, v, r) in &optimum.constraints {
            println!("  {m} = {v:.12} (residual {r:.1e})");
        }
        println!("{} iterations, {} evaluations, {seconds:.2} s", optimum.iterations, optimum.evaluations);
        if let Some(code) = code {
            println!("code {code}");
        }
    }
    Ok(())
}

/// `a=1..2,b=3..4` → the two items (a comma before a name starts a new item).
fn split_list(text: &str) -> Vec<String> {
    let mut items: Vec<String> = Vec::new();
    for piece in text.split(',') {
        match items.last_mut() {
            Some(last) if !piece.contains('=') && !piece.contains('<') && !piece.contains('>') => {
                last.push(',');
                last.push_str(piece);
            }
            _ => items.push(piece.trim().to_string()),
        }
    }
    items
}
