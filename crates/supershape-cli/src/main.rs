//! `supershape`: superquadrics and Gielis supershapes from the command line.
//!
//! A thin layer: argument parsing and output formatting over the `supershape` and
//! `supershape-io` libraries.

mod abstraction;
mod dataset;
mod demo;
mod design;
mod measure;
mod model;
mod outline;
mod query;
mod recover;
mod shapes;

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use serde_json::json;
use shapes::{CurveArgs, Given, ShapeArgs, SolidArgs};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use supershape::measure as measures;
use supershape::mesh::MeshOptions;
use supershape_batch::{Job, Reading};
use supershape_io::MeshPoints;

#[derive(Parser)]
#[command(name = "supershape", version, about = "Superquadrics and Gielis supershapes: shapes, exact measures, watertight meshes.")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Mesh a 3D shape to OBJ, STL, PLY or GLB (format from the extension).
    #[command(
        after_help = "Examples:\n  supershape mesh superellipsoid --eps1 0.5 --eps2 1.5 --scale 1,2,3 -o rounded.glb\n  supershape mesh supershape3d --r1 6,1,7,8 --r2 4,12,15,15 --resolution 512 -o flower.stl\n  supershape mesh supertoroid --eps1 0.3 --a4 3 -o ring.ply --ascii\n  supershape mesh sweep --start 5,2,7,7 --start-size 0.3 --end-size 0.3 --path helix --radius 1.5 --pitch 1.5 --turns 3 -o spring.obj\n  supershape mesh supershape3d --r1 '{\"kind\":\"cpoints\",\"cpoints\":\"0:3,2,4,4;180:5,2,7,7\"}' --r2 4,2,2,2 -o three_to_five.glb\n  supershape mesh --code sq-CAD0AdwF6APQB7gLLA -o from-code.stl"
    )]
    Mesh {
        #[command(subcommand)]
        shape: Option<SolidArgs>,
        /// A shape code (from `supershape code encode`) instead of a kind and parameters.
        #[arg(long)]
        code: Option<String>,
        /// Output file: .obj, .stl, .ply or .glb.
        #[arg(short, long, global = true)]
        output: Option<PathBuf>,
        /// Segments around the longest ring.
        #[arg(long, global = true, default_value_t = 128)]
        resolution: usize,
        /// Write ASCII STL or PLY instead of binary.
        #[arg(long, global = true)]
        ascii: bool,
        /// Print a JSON summary instead of text.
        #[arg(long, global = true)]
        json: bool,
    },
    /// Write a 2D curve as SVG or CSV.
    #[command(
        after_help = "Examples:\n  supershape curve superformula --m 7/6 --n1 0.3 --n2 0.3 --n3 0.3 -o rational.svg\n  supershape curve superellipse --a 2 --b 1 --n 4.394 -o compact.csv\n  supershape curve superformula --m 5 --n1 2 --n2 7 --n3 7 --archimedean 0.5 --turns 4 -o spiral.svg"
    )]
    Curve {
        #[command(subcommand)]
        shape: Option<CurveArgs>,
        /// A shape code instead of a kind and parameters.
        #[arg(long)]
        code: Option<String>,
        /// Output file: .svg or .csv.
        #[arg(short, long, global = true)]
        output: Option<PathBuf>,
        /// Number of points, spread by arc length.
        #[arg(long, global = true, default_value_t = 2000)]
        points: usize,
        /// Print a JSON summary instead of text.
        #[arg(long, global = true)]
        json: bool,
    },
    /// Print every measure of a shape (area, perimeter, moments, volume, surface area, inertia…).
    #[command(
        after_help = "Examples:\n  supershape measure superellipsoid --eps1 0.1 --eps2 0.1 --scale 1,2,3 --json\n  supershape measure superformula --m 4 --n1 2 --n2 2 --n3 2 --a 2\n  supershape measure superellipse --n 4.394"
    )]
    Measure {
        #[command(subcommand)]
        shape: Option<ShapeArgs>,
        /// A shape code instead of a kind and parameters.
        #[arg(long)]
        code: Option<String>,
        /// Relative tolerance of the quadratures.
        #[arg(long, global = true, default_value_t = measures::DEFAULT_TOLERANCE)]
        tolerance: f64,
        /// Print JSON (the measure keys of ARCHITECTURE.md §5) instead of a table.
        #[arg(long, global = true)]
        json: bool,
    },
    /// The supercircle constant π_n (half the perimeter of |x|^n + |y|^n = 1).
    #[command(
        after_help = "Examples:\n  supershape pi-n 1          # 2√2\n  supershape pi-n 0.5\n  supershape pi-n --solve pi # the n < 2 with π_n = π (≈ 0.561494)"
    )]
    PiN {
        /// The exponent n.
        #[arg(required_unless_present = "solve")]
        n: Option<f64>,
        /// Solve for the exponent instead: `pi` finds the n < 2 with π_n = π.
        #[arg(long, value_parser = ["pi"])]
        solve: Option<String>,
        #[arg(long)]
        json: bool,
    },
    /// Compactness (area / perimeter) of the unit supercircle, or the n that maximises it.
    #[command(
        after_help = "Examples:\n  supershape compactness 2          # 0.5, the circle\n  supershape compactness --maximize # n ≈ 4.394"
    )]
    Compactness {
        /// The exponent n.
        #[arg(required_unless_present = "maximize")]
        n: Option<f64>,
        /// Find the exponent of greatest compactness.
        #[arg(long)]
        maximize: bool,
        #[arg(long)]
        json: bool,
    },
    /// Recover a superquadric from a point cloud (PLY, PCD, XYZ/CSV/TXT, or a mesh OBJ/STL/OFF/PLY),
    /// or from every cloud in a folder, in parallel.
    #[command(
        after_help = "Examples:\n  supershape fit scan.ply\n  supershape fit scan.pcd --method radial --json -o fitted.glb\n  supershape fit mesh.obj --sample 2000\n  supershape fit scan_mesh.ply --vertices   # the vertices are the measurements\n  supershape fit clouds/ --json > fits.json\n  supershape fit banana.ply --deform auto -o banana_fit.glb\n  supershape fit tyre.stl --model auto --json   # a supertoroid where it explains the points better\n  supershape fit --manifest list.txt --shard 3/16 --out results_3.jsonl   # one Slurm array task\n  supershape fit dataset/ --out results.jsonl                           # a folder tree, resumable"
    )]
    Fit {
        /// A point cloud or mesh file, or a folder of them (with --out: the whole tree).
        #[arg(required_unless_present = "manifest")]
        input: Option<PathBuf>,
        #[command(flatten)]
        dataset: dataset::DatasetArgs,
        /// ems (robust to noise, outliers, partial views), radial or lsq.
        #[arg(long, default_value = "ems")]
        method: String,
        /// EMS outlier prior w in [0, 0.99); default: estimated from the data.
        #[arg(long)]
        outlier_ratio: Option<f64>,
        /// For a mesh input (OBJ, STL, OFF, PLY with faces, GLB/glTF): fit N area-uniform
        /// samples of its surface [default: twice its vertex count, within 20 000–200 000].
        #[arg(long, value_name = "N", conflicts_with = "vertices")]
        sample: Option<usize>,
        /// For a mesh input: fit its vertices instead of its surface (a scan whose vertices are
        /// the measurements; a CAD mesh has vertices only where its surface bends).
        #[arg(long)]
        vertices: bool,
        /// Keep at most N points of a larger cloud, every k-th, read as a stream (PLY, PCD): a
        /// 10⁸-point scan fits in bounded memory. 0 keeps every point.
        #[arg(long, value_name = "N", default_value_t = 4_000_000)]
        max_points: usize,
        /// Fit a tapered and/or bent superquadric: taper, bend, both, or auto (a deformation
        /// only where it pays by the information criterion). One cloud at a time.
        #[arg(long, value_name = "MODE")]
        deform: Option<String>,
        /// The family fitted: superellipsoid, supertoroid (a ring, a torus, a tyre), or auto (the
        /// one of lower information criterion). One cloud at a time.
        #[arg(long, value_name = "MODEL", default_value = "superellipsoid", conflicts_with = "deform")]
        model: String,
        /// Write the fitted superquadric as a mesh (.glb, .obj, .stl, .ply).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Print the fit document (ARCHITECTURE.md §5).
        #[arg(long)]
        json: bool,
    },
    /// Write points on a superellipsoid: equal-distance (--spacing) or area-uniform (--random).
    #[command(
        after_help = "Examples:\n  supershape sample superellipsoid --eps1 0.3 --eps2 1 --scale 1,2,3 --spacing 0.05 -o cloud.ply\n  supershape sample superellipsoid --random 5000 --seed 3 -o cloud.xyz"
    )]
    Sample {
        #[command(subcommand)]
        shape: SampleShape,
        /// Spacing between neighbouring points (equal-distance sampling).
        #[arg(long, global = true)]
        spacing: Option<f64>,
        /// Number of area-uniform random points.
        #[arg(long, global = true)]
        random: Option<usize>,
        #[arg(long, global = true, default_value_t = 0)]
        seed: u64,
        /// Output .ply, .xyz, .txt or .csv.
        #[arg(short, long, global = true)]
        output: Option<PathBuf>,
        /// ASCII PLY.
        #[arg(long, global = true)]
        ascii: bool,
    },
    /// Generate random ground-truth superquadric clouds (PLY + truth JSON per cloud).
    #[command(
        after_help = "Sets: clean, noise, noise5, outlier20, outlier50, noise_outlier20, partial60, partial30, demo, all; deformed: taper, bend, taper_bend, deformed.\nExamples:\n  supershape synth --set all --count 20 --out bench/\n  supershape synth --set outlier50 --count 5 --points 2000 --seed 7 --out /tmp/o50\n  supershape synth --multi --count 20 --points 5000 --out multi/"
    )]
    Synth {
        /// A set name, a comma-separated list, or `all`.
        #[arg(long, default_value = "all")]
        set: String,
        /// Multi-part objects instead (unions of 2–8 touching superquadrics, some thin, noise σ =
        /// 0.5 % of the diagonal), ground truth for shape abstraction.
        #[arg(long, conflicts_with = "set")]
        multi: bool,
        /// 2D outlines instead (random superformulas under a random pose: clean, 1 % noise, a
        /// 20 % gap, and 5 % outliers too), ground truth for `fit-outline`.
        #[arg(long, conflicts_with_all = ["set", "multi"])]
        outlines: bool,
        /// Clouds per set.
        #[arg(long, default_value_t = 20)]
        count: usize,
        /// Surface points per cloud (before outliers).
        #[arg(long, default_value_t = 1000)]
        points: usize,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output folder.
        #[arg(long, default_value = "synth")]
        out: PathBuf,
    },
    /// Fit every cloud in a folder that has a ground-truth JSON beside it; report time, IoU,
    /// Chamfer distance and outlier precision/recall per set. A folder of `synth --outlines`
    /// outlines is scored as outline fits (IoU > 0.95, m recovered, time).
    #[command(after_help = "Example:\n  supershape synth --out bench && supershape eval bench --method ems")]
    Eval {
        dir: PathBuf,
        #[arg(long, default_value = "ems")]
        method: String,
        #[arg(long)]
        outlier_ratio: Option<f64>,
        #[arg(long)]
        json: bool,
    },
    /// Abstract an object — a point cloud or a mesh — as a handful of superquadrics.
    ///
    /// Point clouds (and open meshes) go through hierarchical EMS with split/merge/prune
    /// refinement; closed meshes through Marching-Primitives on a signed distance grid (and
    /// from their surface too where that fits poorly). Hollows and bores whose walls the points
    /// show become subtracted parts: the object is the union of the parts less them (listed as
    /// `subtracted` in the JSON; -o writes the carved solid).
    #[command(
        after_help = "Examples:\n  supershape synth --multi --count 1 --out multi && supershape abstract multi/multi_000.ply -o parts.glb\n  supershape csg examples/scenes/mug.json -o mug.stl && supershape abstract mug.stl -o mug_parts.glb   # body and handle less the hollow\n  supershape abstract scan.pcd --max-primitives 10 --json --labels > parts.json\n  supershape abstract chair.obj --method marching --resolution 96 -o chair_parts.glb\n  supershape abstract horn_and_handle.ply --deform -o parts.glb\n  supershape abstract --manifest scans.txt --shard 0/8 --out parts_0.jsonl"
    )]
    Abstract {
        /// A point cloud (.ply, .pcd, .xyz, .csv, .txt, .pts) or a mesh (.obj, .stl, .off, .ply
        /// with faces); with --out, a folder tree of them.
        #[arg(required_unless_present = "manifest")]
        input: Option<PathBuf>,
        #[command(flatten)]
        dataset: dataset::DatasetArgs,
        /// hierarchical or marching (default: marching for closed meshes, hierarchical otherwise).
        #[arg(long)]
        method: Option<String>,
        /// Most primitives returned.
        #[arg(long, default_value_t = 20)]
        max_primitives: usize,
        /// Distance within which a primitive explains a point, as a fraction of the bounding-box
        /// diagonal (raised to 3σ of the measured noise).
        #[arg(long, default_value_t = 0.01)]
        tolerance: f64,
        /// Signed-distance grid cells along the longest side (marching).
        #[arg(long, default_value_t = 100)]
        resolution: usize,
        /// Let parts be tapered and bent where one such part explains what rigid ones explain
        /// only as a chain (hierarchical method; slower).
        #[arg(long)]
        deform: bool,
        /// Include per-point labels (primitive index — subtracted parts numbered after the
        /// others — or null) in the JSON.
        #[arg(long)]
        labels: bool,
        /// Keep at most N points of a larger cloud, every k-th, read as a stream (PLY, PCD);
        /// meshes are read whole. 0 keeps every point.
        #[arg(long, value_name = "N", default_value_t = 4_000_000)]
        max_points: usize,
        /// Output mesh: .glb (one coloured node per primitive) or .obj, .stl, .ply (merged); with
        /// subtracted parts, the carved solid as one closed isosurface.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Print the fit document (one entry per primitive).
        #[arg(long)]
        json: bool,
    },
    /// Measure an abstraction: Chamfer-L1 to the input surface (over the bounding-box diagonal),
    /// volumetric IoU for closed meshes or against ground truth, primitive count, time; or run
    /// the synthetic benchmark.
    #[command(
        after_help = "Examples:\n  supershape abstract cat.ply --json > cat_parts.json && supershape eval-abstraction cat.ply cat_parts.json\n  supershape eval-abstraction multi/multi_000.ply parts.json --truth multi/multi_000.json\n  supershape eval-abstraction --synthetic 50 --points 5000 --noise 0.002\n  supershape eval-abstraction --synthetic 10 --deformed --points 3000 --noise 0.002"
    )]
    EvalAbstraction {
        /// The input the abstraction was made from.
        #[arg(required_unless_present = "synthetic")]
        input: Option<PathBuf>,
        /// The abstraction's fit JSON.
        #[arg(required_unless_present = "synthetic")]
        parts: Option<PathBuf>,
        /// Ground-truth parts (fit JSON, e.g. from synth --multi) for the IoU.
        #[arg(long)]
        truth: Option<PathBuf>,
        /// Instead: abstract this many synthetic multi-part objects and compare with their truth.
        #[arg(long, conflicts_with_all = ["input", "parts", "truth"])]
        synthetic: Option<usize>,
        /// Synthetic: points per object.
        #[arg(long, default_value_t = 5000)]
        points: usize,
        /// Synthetic: noise σ as a fraction of the bounding-box diagonal.
        #[arg(long, default_value_t = 0.005)]
        noise: f64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Synthetic: objects of tapered and bent parts, abstracted with deformed parts and,
        /// beside it, rigidly.
        #[arg(long, requires = "synthetic")]
        deformed: bool,
        #[arg(long)]
        json: bool,
    },
    /// Mesh a CSG scene (JSON file or scene code) of supershapes combined by R-functions.
    #[command(
        after_help = "Examples:\n  supershape csg examples/scenes/bracket.json -o bracket.glb\n  supershape csg examples/scenes/gear.json --resolution 256 -o gear.stl --json\n  supershape csg --code cs-… -o model.obj"
    )]
    Csg {
        /// A scene file (.json, or .toml with the same structure).
        scene: Option<PathBuf>,
        /// A scene code instead of a file.
        #[arg(long, conflicts_with = "scene")]
        code: Option<String>,
        /// Output file: .glb, .obj, .stl or .ply.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Grid cells along the longest side of the scene's bounds.
        #[arg(long, default_value_t = 192)]
        resolution: usize,
        /// Grid cell size instead of --resolution.
        #[arg(long)]
        cell_size: Option<f64>,
        /// ASCII STL or PLY.
        #[arg(long)]
        ascii: bool,
        #[arg(long)]
        json: bool,
    },
    /// Encode a shape or scene as a compact code, or decode one.
    #[command(
        after_help = "Examples:\n  supershape code encode superellipsoid --eps1 0.5 --eps2 1 --scale 1,2,3\n  supershape code encode superformula --m 7/6 --n1 0.3 --n2 0.3 --n3 0.3\n  supershape code encode --scene examples/scenes/bracket.json\n  supershape code decode sq-CAD0AdwF6APQB7gLLA --json"
    )]
    Code {
        #[command(subcommand)]
        action: model::CodeAction,
    },
    /// Distance, intersection or contact between two superellipsoids or bodies made of convex
    /// ones (the parts of `abstract --json`), exact; any other solid (ε > 2, supertoroids, 3D
    /// supershapes, CSG scenes) goes through watertight meshes, its accuracy printed beside.
    #[command(
        after_help = "Each shape is a shape or scene code, a shape description JSON file ({\"kind\": \"superellipsoid\", …}), a scene file (JSON or TOML) or a fit document (`fit --json`; the parts of `abstract --json` make one body).\n\nExamples:\n  supershape query distance sq-CAD0AdwF6APQB7gLLA sq-CAHoA-gD6APoA-gDoA8AAAAAFA\n  supershape query contact gripper.json fitted.json --json\n  supershape query intersect a.json b.json\n  supershape query distance examples/scenes/bracket.json sq-CAD0AdwF6APQB7gLLA"
    )]
    Query {
        /// distance, intersect or contact.
        #[arg(value_enum)]
        kind: query::QueryKind,
        /// The first shape.
        a: String,
        /// The second shape.
        b: String,
        /// Print JSON: distance (signed: minus the penetration depth when they overlap),
        /// intersecting, penetration_depth, point_a, point_b, normal, certificate, seconds.
        #[arg(long)]
        json: bool,
        /// Mesh resolution for operands that are not convex superellipsoids: segments around a
        /// solid's longest ring, isosurface cells along a scene's longest side (accuracy grows
        /// as its square).
        #[arg(long, default_value_t = 160)]
        resolution: usize,
    },
    /// Optimise a measure (area, perimeter, compactness, Ix, Iy, J, volume, surface_area,
    /// inertia_xx…, width, height, or a plate's max_von_mises / max_sigma_yy / max_principal
    /// with the shape as its hole) over chosen parameters, within bounds and constraints.
    #[command(
        after_help = "Parameters not varied are given as for `curve` / `mesh`. Stress measures use --plate, --tension, --young, --poisson, --per-hole.\n\nExamples:\n  supershape optimize superellipse --vary n=0.5..20 --maximize compactness\n  supershape optimize superformula --m 4 --vary n1=0.5..8,n2=0.5..8,n3=0.5..8 --maximize area --subject-to perimeter=6.2832 --json\n  supershape optimize superellipse --a 1 --b 1 --vary n=2..4 --minimize max_sigma_yy --plate 10,30 --tension 0,1"
    )]
    Optimize {
        #[command(subcommand)]
        shape: Option<ShapeArgs>,
        /// A shape code instead of a kind and parameters.
        #[arg(long)]
        code: Option<String>,
        /// A parameter to vary with its bounds, NAME=LO..HI (comma-separated or repeated).
        #[arg(long, global = true)]
        vary: Vec<String>,
        /// The measure to minimise.
        #[arg(long, global = true)]
        minimize: Option<String>,
        /// The measure to maximise.
        #[arg(long, global = true)]
        maximize: Option<String>,
        /// Constraints MEASURE=VALUE, MEASURE<=VALUE or MEASURE>=VALUE (comma-separated or repeated).
        #[arg(long, global = true)]
        subject_to: Vec<String>,
        /// Starts for several parameters or constraints (the given values, then seeded draws).
        #[arg(long, global = true, default_value_t = 8)]
        starts: usize,
        /// Seed of the starts.
        #[arg(long, global = true, default_value_t = 1)]
        seed: u64,
        #[command(flatten)]
        plate: design::PlateArgs,
        /// Print JSON: parameters, shape, code, objective, constraints (value, residual), iterations, evaluations, seconds.
        #[arg(long, global = true)]
        json: bool,
    },
    /// Plane-stress analysis of a rectangular plate with a hole bounded by any closed curve,
    /// under tension: peak stresses and where they occur, and a picture of the field.
    #[command(
        after_help = "The hole is a 2D kind with its parameters (as for `curve`) or --code; none: a plain plate.\n\nExamples:\n  supershape stress superellipse --n 3 --a 1 --b 1 --plate 10,30 --tension 0,1 -o plate.svg\n  supershape stress superformula --m 5 --n1 2 --n2 7 --n3 7 --a 0.5 --b 0.5 --plate 8,8 --tension 1,1 -o star.glb --json\n  supershape stress --code se-... --plate 4,12 --per-hole 256 --field sigma-yy -o field.ply"
    )]
    Stress {
        #[command(subcommand)]
        shape: Option<CurveArgs>,
        /// A shape code for the hole instead of a kind and parameters.
        #[arg(long)]
        code: Option<String>,
        /// Where the hole's origin goes.
        #[arg(long, value_name = "X,Y", default_value = "0,0", allow_hyphen_values = true, global = true)]
        centre: String,
        #[command(flatten)]
        plate: design::PlateArgs,
        /// The stress pictured.
        #[arg(long, value_enum, default_value = "von-mises", global = true)]
        field: design::FieldArg,
        /// Picture of the field: .svg (with a colour bar), .ply or .glb (vertex colours).
        #[arg(short, long, global = true)]
        output: Option<PathBuf>,
        /// Print JSON: max_von_mises, max_sigma_yy, max_sigma_xx, max_principal, location, peaks, unknowns, seconds.
        #[arg(long, global = true)]
        json: bool,
    },
    /// Fit the superformula (every parameter, m by a search) to a 2D outline — points (CSV/TXT),
    /// an SVG path, or a silhouette image (PNG/JPEG, a dark object on a light ground) — or to
    /// every outline of a folder, in parallel, one CSV row each.
    #[command(
        after_help = "The outline must be star-shaped from its centre (the superformula is a polar curve r(φ)).\n\nExamples:\n  supershape fit-outline leaf.csv -o overlay.svg\n  supershape fit-outline seed.png --json\n  supershape fit-outline specimens/ --csv table.csv\n  supershape fit-outline petiole.png --functions supercircle --json\n  supershape fit-outline shell.csv --spiral logarithmic -o shell.svg\n  supershape fit-outline wing.csv --cpoints 3 --json\n  supershape fit-outline flower.csv --rose -o rose.svg"
    )]
    FitOutline {
        /// An outline file, or a folder of them.
        input: PathBuf,
        /// Overlay of the outline, the fit and its centre (.svg).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Folder mode: write the table here (default: standard output).
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Largest symmetry m tried.
        #[arg(long, default_value_t = 24)]
        max_m: u32,
        /// The functions in place of (cos, sin): `cos_sin`, `jacobi:K` (modulus K), `supercircle:N`;
        /// `jacobi` or `supercircle` alone also fits K or N (some 20 fits).
        #[arg(long, default_value = "cos_sin")]
        functions: String,
        /// Fit a spiral (`logarithmic` or `archimedean`) to an open outline traced in order: a shell, a horn.
        #[arg(long)]
        spiral: Option<String>,
        /// Refit with 2 to 4 C-points, each with its own a, b, n1, n2, n3 (a leaf's or wing's ends and sides).
        #[arg(long, default_value_t = 0)]
        cpoints: usize,
        /// Fit a rose: the rhodonea factor cos(k(φ − θ)) times the superformula, k = p/q searched (q ≤ 3, k ≤ 12); the curve passes through its centre (about 1 s an outline).
        #[arg(long)]
        rose: bool,
        /// Fit every outline of the file — each filled region of an SVG — one CSV row (or JSON fit) each, largest first.
        #[arg(long)]
        all: bool,
        /// Print JSON: m, n1, n2, n3, b, scale, rotation_deg, centre, functions, residuals, R², shape, code, measures of fit and outline.
        #[arg(long)]
        json: bool,
    },
    /// Mesh the Minkowski sum of two convex superellipsoids, or the configuration-space obstacle
    /// of a robot body (B) among an obstacle (A).
    #[command(
        after_help = "A and B as for `query` (one superellipsoid each).\n\nExamples:\n  supershape minkowski sq-CAD0AdwF6APQB7gLLA sq-CAHoA-gD6APoA-gDoA8AAAAAFA -o sum.glb\n  supershape minkowski obstacle.json robot.json --cspace -o cspace.stl --json"
    )]
    Minkowski {
        /// The first shape (the obstacle with --cspace).
        a: String,
        /// The second shape (the robot body with --cspace: its rotation counts, its translation not).
        b: String,
        /// The configuration-space obstacle A ⊕ (−B) instead of A ⊕ B.
        #[arg(long)]
        cspace: bool,
        /// Output mesh: .obj, .stl, .ply or .glb.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Segments around the longest ring of A's mesh.
        #[arg(long, default_value_t = 128)]
        resolution: usize,
        #[arg(long)]
        json: bool,
    },
    /// Open the Shape Explorer: a local web app to edit shapes live, browse variations, keep a
    /// gallery of codes, export files and fit dropped point clouds.
    #[command(
        after_help = "Examples:\n  supershape explore --open\n  supershape explore --port 9000\n  supershape explore --host 0.0.0.0 --port 8080   # reachable from other machines: no authentication!"
    )]
    Explore {
        /// TCP port (0: any free port).
        #[arg(long, default_value_t = 8080)]
        port: u16,
        /// Address to listen on; loopback by default, so only this machine can connect.
        #[arg(long, default_value = "127.0.0.1")]
        host: std::net::IpAddr,
        /// Open the page in the default browser.
        #[arg(long)]
        open: bool,
        /// Print the address as JSON ({"url": …}) when listening.
        #[arg(long)]
        json: bool,
    },
    /// Run the main job on built-in examples: a gallery of meshes and curves in ./supershape-demo/
    /// and a table of measures checked against meshes.
    #[command(after_help = "Example:\n  supershape demo --out /tmp/gallery")]
    Demo {
        /// Output folder.
        #[arg(long, default_value = "supershape-demo")]
        out: PathBuf,
        /// Segments around each mesh.
        #[arg(long, default_value_t = 256)]
        resolution: usize,
        #[arg(long)]
        json: bool,
    },
}

/// Shapes `sample` accepts.
#[derive(Subcommand)]
enum SampleShape {
    #[command(flatten)]
    Superellipsoid(shapes::SpecArgs<{ shapes::SUPERELLIPSOID }>),
}

fn required_output(output: &Option<PathBuf>) -> Result<&Path> {
    output.as_deref().context("an output file is required: -o FILE")
}

fn print_json(value: &serde_json::Value) {
    println!("{}", serde_json::to_string_pretty(value).expect("JSON values always serialise"));
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Mesh { shape, code, output, resolution, ascii, json } => {
            let path = required_output(&output)?;
            let shape = shape.map(|s| s.widen());
            let solid = Given::resolve(shape.as_ref(), code.as_deref())?.into_solid()?;
            let start = std::time::Instant::now();
            let mesh = solid.mesh(&MeshOptions::with_resolution(resolution))?;
            let seconds = start.elapsed().as_secs_f64();
            supershape_io::save_mesh(path, &mesh, ascii).with_context(|| format!("writing {}", path.display()))?;
            let summary = json!({"kind": solid.kind(), "output": path, "vertices": mesh.positions.len(), "triangles": mesh.triangles.len(), "volume": mesh.volume(), "closed_manifold": mesh.is_closed_manifold(), "seconds": seconds});
            if json {
                print_json(&summary);
            } else {
                println!(
                    "{}: {} vertices, {} triangles, mesh volume {:.9}, written to {}",
                    solid.kind(),
                    mesh.positions.len(),
                    mesh.triangles.len(),
                    mesh.volume(),
                    path.display()
                );
            }
        }
        Command::Curve { shape, code, output, points, json } => {
            let path = required_output(&output)?;
            if !(2..=10_000_000).contains(&points) {
                bail!("--points must be in [2, 10000000]");
            }
            let curve = Given::resolve(shape.map(|s| s.widen()).as_ref(), code.as_deref())?.into_curve()?;
            let kind = curve.kind();
            let line = curve.curve().expect("a 2D kind");
            let (pts, closed): (Vec<_>, bool) =
                (line.even_parameters(points).into_iter().map(|t| line.point(t)).collect(), line.is_closed());
            write_curve(path, &pts, closed)?;
            if json {
                print_json(&json!({"kind": kind, "output": path, "points": pts.len(), "closed": closed}));
            } else {
                println!("{kind}: {} points, written to {}", pts.len(), path.display());
            }
        }
        Command::Measure { shape, code, tolerance, json } => {
            if !(tolerance > 0.0 && tolerance < 1.0) {
                bail!("--tolerance must be in (0, 1)");
            }
            let report = measure::report(&Given::resolve(shape.as_ref(), code.as_deref())?, tolerance)?;
            if json {
                print_json(&serde_json::to_value(&report)?);
            } else {
                print!("{}", measure::to_table(&report));
            }
        }
        Command::PiN { n, solve, json } => {
            let (n, value) = match (solve, n) {
                (Some(_), _) => {
                    let n = measures::pi_n_equals_pi()?;
                    (n, measures::pi_n(n)?)
                }
                (None, Some(n)) => (n, measures::pi_n(n)?),
                (None, None) => bail!("give n or --solve pi"),
            };
            if json {
                print_json(&json!({"n": n, "pi_n": value}));
            } else {
                println!("n = {n:.15}  pi_n = {value:.15}");
            }
        }
        Command::Compactness { n, maximize, json } => {
            let n = if maximize { measures::most_compact_supercircle()? } else { n.context("give n or --maximize")? };
            let c = measures::compactness(n)?;
            if json {
                print_json(&json!({"n": n, "compactness": c}));
            } else {
                println!("n = {n:.15}  compactness = {c:.15}");
            }
        }
        Command::Csg { scene, code, output, resolution, cell_size, ascii, json } => {
            model::run_csg(scene.as_deref(), code.as_deref(), output.as_deref(), resolution, cell_size, ascii, json)?
        }
        Command::Code { action } => model::run_code(action)?,
        Command::Abstract { input, dataset, method, max_primitives, tolerance, resolution, labels, max_points, output, json, deform } => {
            let args = abstraction::AbstractArgs {
                method: method.as_deref(),
                max_primitives,
                tolerance,
                resolution,
                labels,
                max_points: (max_points > 0).then_some(max_points),
                output: output.as_deref(),
                json,
                deform,
            };
            match input {
                Some(input) if !dataset.is_batch() => abstraction::run_abstract(&input, &args)?,
                input => {
                    let job = Job::Abstract { options: args.options()?, max_points: args.max_points, labels };
                    dataset::run_dataset(input.as_deref(), &dataset, &job, json)?
                }
            }
        }
        Command::EvalAbstraction { synthetic: Some(objects), points, noise, seed, deformed, json, .. } => {
            abstraction::run_synthetic_benchmark(objects, points, noise, seed, deformed, json)?
        }
        Command::EvalAbstraction { input: Some(input), parts: Some(parts), truth, json, .. } => {
            abstraction::run_eval_abstraction(&input, &parts, truth.as_deref(), json)?
        }
        Command::EvalAbstraction { .. } => bail!("give INPUT and PARTS, or --synthetic N"),
        Command::Demo { out, resolution, json } => demo::run(&out, resolution, json)?,
        Command::Explore { port, host, open, json } => explore(host, port, open, json)?,
        Command::Optimize { shape, code, vary, minimize, maximize, subject_to, starts, seed, plate, json } => {
            design::run_optimize(design::OptimizeRequest {
                shape,
                code: code.as_deref(),
                vary: &vary,
                minimize: minimize.as_deref(),
                maximize: maximize.as_deref(),
                subject_to: &subject_to,
                starts,
                seed,
                plate: &plate,
                json,
            })?
        }
        Command::Stress { shape, code, centre, plate, field, output, json } => {
            design::run_stress(shape, code.as_deref(), &centre, &plate, field, output.as_deref(), json)?
        }
        Command::FitOutline { input, output, csv, max_m, functions, spiral, cpoints, rose, all, json } => {
            let options = outline::OutlineOptions { cpoints, rose, ..outline::options(max_m, &functions, spiral.as_deref())? };
            outline::run(&input, output.as_deref(), csv.as_deref(), &options, json, all)?
        }
        Command::Query { kind, a, b, json, resolution } => query::run_query(kind, &a, &b, json, resolution)?,
        Command::Minkowski { a, b, cspace, output, resolution, json } => {
            query::run_minkowski(&a, &b, cspace, required_output(&output)?, resolution, json)?
        }
        Command::Fit { input, dataset, method, outlier_ratio, sample, vertices, max_points, deform, model, output, json } => {
            let reading =
                Reading { mesh_points: MeshPoints::from_options(sample, vertices)?, max_points: (max_points > 0).then_some(max_points) };
            let options = recover::options(&method, outlier_ratio)?;
            let deform = deform.as_deref().map(str::parse).transpose()?;
            let model: supershape::fit::FitModel = model.parse()?;
            match input {
                Some(input) if !dataset.is_batch() && model != supershape::fit::FitModel::Superellipsoid => {
                    recover::run_fit_model(&input, &options, reading, model, output.as_deref(), json)?
                }
                _ if model != supershape::fit::FitModel::Superellipsoid => {
                    bail!("--model {model:?} fits one cloud at a time, not a folder or a dataset")
                }
                Some(input) if !dataset.is_batch() => recover::run_fit(&input, &options, reading, deform, output.as_deref(), json)?,
                input => dataset::run_dataset(input.as_deref(), &dataset, &Job::Fit { options, reading, deform }, json)?,
            }
        }
        Command::Sample { shape: SampleShape::Superellipsoid(args), spacing, random, seed, output, ascii } => {
            let path = required_output(&output)?;
            let n = recover::run_sample(&args.build()?, spacing, random, seed, path, ascii)?;
            println!("{n} points written to {}", path.display());
        }
        Command::Synth { outlines: true, count, points, seed, out, .. } => {
            let n = outline::run_synth(count, points, seed, &out)?;
            println!("{n} outlines with ground truth written to {}", out.display());
        }
        Command::Synth { multi: true, count, points, seed, out, .. } => {
            let n = recover::run_synth_multi(count, points, seed, &out)?;
            println!("{n} multi-part objects with ground truth written to {}", out.display());
        }
        Command::Synth { set, count, points, seed, out, .. } => {
            let n = recover::run_synth(&recover::Recipe::parse_list(&set)?, count, points, seed, &out)?;
            println!("{n} clouds with ground truth written to {}", out.display());
        }
        Command::Eval { dir, json, .. } if outline::has_outlines(&dir) => outline::run_eval(&dir, json)?,
        Command::Eval { dir, method, outlier_ratio, json } => recover::run_eval(&dir, &recover::options(&method, outlier_ratio)?, json)?,
    }
    Ok(())
}

pub(crate) fn write_curve(path: &Path, points: &[nalgebra::Point2<f64>], closed: bool) -> Result<()> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let svg = match ext.as_deref() {
        Some("svg") => true,
        Some("csv") => false,
        _ => bail!("{}: expected a .svg or .csv file", path.display()),
    };
    let mut file = std::io::BufWriter::new(std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?);
    if svg {
        supershape_io::write_svg(&mut file, points, closed)?;
    } else {
        supershape_io::write_csv(&mut file, points)?;
    }
    Ok(())
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so `supershape fit … | head -1` would panic in println! once `head`
    // exits; a command-line tool should end quietly as `cat` does.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of one signal before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", supershape::one_line(&format!("{e:#}")));
            ExitCode::FAILURE
        }
    }
}

fn explore(host: std::net::IpAddr, port: u16, open: bool, json: bool) -> Result<()> {
    supershape_explorer::run((host, port).into(), |address| {
        let url = format!("http://{address}/");
        if json {
            println!("{}", json!({ "url": url }));
        } else {
            println!("Shape Explorer at {url}  (Ctrl-C to stop)");
            if !host.is_loopback() {
                println!("warning: listening on {host}, reachable from other machines, without authentication");
            }
        }
        if open {
            let opener = if cfg!(target_os = "macos") {
                "open"
            } else if cfg!(windows) {
                "explorer"
            } else {
                "xdg-open"
            };
            if std::process::Command::new(opener).arg(&url).spawn().is_err() {
                eprintln!("could not start {opener}: open {url} by hand");
            }
        }
    })
    .with_context(|| format!("cannot serve on {host}:{port}"))
}
