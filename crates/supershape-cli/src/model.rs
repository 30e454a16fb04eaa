//! `csg` (mesh a scene) and `code` (encode / decode shape codes).

use crate::shapes::{Given, ShapeArgs};
use crate::{print_json, required_output};
use anyhow::{bail, Context, Result};
use clap::Subcommand;
use serde_json::json;
use std::path::{Path, PathBuf};
use supershape::code::{self, Decoded, Precision};
use supershape::implicit::{Scene, SceneShape, Solidify};
use supershape::mesh::isosurface::{mesh_field, IsosurfaceOptions, Resolution};
use supershape::mesh::TriMesh;
use supershape::spec::ShapeSpec;
use supershape::Pose;

// Parsed once per run.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand)]
pub enum CodeAction {
    /// Print the code of a shape (kind and parameters as for `mesh` / `curve`) or of a scene.
    Encode {
        #[command(subcommand)]
        shape: Option<ShapeArgs>,
        /// Encode a scene file instead.
        #[arg(long, global = true)]
        scene: Option<PathBuf>,
        /// auto (compact when lossless, else f32), compact (round to 3 decimals) or precise (f32).
        #[arg(long, global = true, default_value = "auto")]
        precision: String,
        #[arg(long, global = true)]
        json: bool,
    },
    /// Print what a code holds: its shape description (or scene).
    Decode {
        code: String,
        #[arg(long)]
        json: bool,
    },
}

/// A scene from a JSON file or a scene code.
pub fn load_scene(path: Option<&Path>, code: Option<&str>) -> Result<Scene> {
    match (path, code) {
        (Some(path), None) => {
            let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
            let invalid = || format!("{} is not a valid scene", path.display());
            match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
                Some("toml") => toml::from_str(&text).with_context(invalid),
                _ => serde_json::from_str(&text).with_context(invalid),
            }
        }
        (None, Some(code)) => match code::decode_text(code)? {
            Decoded::Scene(root) => Ok(Scene { name: None, root }),
            // a single solid is a scene of one shape
            Decoded::Shape(shape) if shape.solid().is_some() => Ok(Scene {
                name: None,
                root: supershape::implicit::SceneNode::Shape(SceneShape::from_shape(&shape, Solidify::Solid, &Pose::identity())),
            }),
            Decoded::Shape(shape) => bail!("a {} code is a 2D curve, not a scene", shape.kind()),
        },
        _ => bail!("give a scene file or --code"),
    }
}

/// Meshes a scene with the isosurface mesher.
pub fn mesh_scene(scene: &Scene, resolution: usize, cell_size: Option<f64>) -> Result<TriMesh> {
    let csg = scene.to_csg()?;
    let resolution = match cell_size {
        Some(h) => Resolution::CellSize(h),
        None => Resolution::Cells(resolution),
    };
    Ok(mesh_field(&csg, &IsosurfaceOptions { resolution, ..IsosurfaceOptions::cells(2) })?)
}

pub fn run_csg(
    path: Option<&Path>,
    code: Option<&str>,
    output: Option<&Path>,
    resolution: usize,
    cell_size: Option<f64>,
    ascii: bool,
    json: bool,
) -> Result<()> {
    let output = required_output(&output.map(Path::to_path_buf))?.to_path_buf();
    // Refuse an unknown format before the work, not after.
    supershape_io::MeshFormat::from_path(&output, ascii)?;
    let scene = load_scene(path, code)?;
    let start = std::time::Instant::now();
    let spinner = indicatif::ProgressBar::new_spinner().with_message("meshing");
    spinner.enable_steady_tick(std::time::Duration::from_millis(100));
    let mesh = mesh_scene(&scene, resolution, cell_size);
    spinner.finish_and_clear();
    let mesh = mesh?;
    let seconds = start.elapsed().as_secs_f64();
    if mesh.triangles.is_empty() {
        bail!("the scene is empty: its operations remove everything");
    }
    supershape_io::save_mesh(&output, &mesh, ascii).with_context(|| format!("writing {}", output.display()))?;
    let scene_code = code::encode_scene(&scene.root, Precision::Auto).and_then(|c| code::to_text(&c)).ok();
    let report = mesh.manifold_report();
    let summary = json!({
        "name": scene.name, "primitives": scene.root.leaf_count(), "output": output,
        "vertices": mesh.positions.len(), "triangles": mesh.triangles.len(),
        "volume": mesh.volume(), "surface_area": mesh.surface_area(),
        "closed_manifold": report.is_closed_manifold(), "euler_characteristic": mesh.euler_characteristic(),
        "seconds": seconds, "code": scene_code,
    });
    if json {
        print_json(&summary);
    } else {
        println!(
            "{}: {} primitives, {} triangles, volume {:.6}, {} in {:.2} s, written to {}",
            scene.name.as_deref().unwrap_or("scene"),
            scene.root.leaf_count(),
            mesh.triangles.len(),
            mesh.volume(),
            if report.is_closed_manifold() { "closed manifold" } else { "NOT closed" },
            seconds,
            output.display()
        );
        if let Some(c) = scene_code {
            println!("code: {c}");
        }
    }
    Ok(())
}

pub fn run_code(action: CodeAction) -> Result<()> {
    match action {
        CodeAction::Encode { shape, scene, precision, json } => {
            let precision = match precision.as_str() {
                "auto" => Precision::Auto,
                "compact" => Precision::Compact,
                "precise" => Precision::Precise,
                other => bail!("--precision {other:?}: expected auto, compact or precise"),
            };
            let bytes = match (&shape, &scene) {
                (Some(_), Some(_)) => bail!("give a shape or --scene, not both"),
                (None, Some(path)) => code::encode_scene(&load_scene(Some(path), None)?.root, precision)?,
                (shape, None) => code::encode(&Given::resolve(shape.as_ref(), None)?.into_shape(), precision)?,
            };
            let text = code::to_text(&bytes)?;
            if json {
                let precise = code::precision_of(&bytes) == Some(Precision::Precise);
                print_json(&json!({"code": text, "bytes": bytes.len(), "precision": if precise { "precise" } else { "compact" }}));
            } else {
                println!("{text}");
            }
        }
        CodeAction::Decode { code: text, json } => {
            /// What `code decode --json` prints: the kind, the code's size and what it holds.
            #[derive(serde::Serialize)]
            struct DecodedCode {
                kind: &'static str,
                bytes: usize,
                #[serde(skip_serializing_if = "Option::is_none")]
                shape: Option<ShapeSpec>,
                #[serde(skip_serializing_if = "Option::is_none")]
                primitives: Option<usize>,
                #[serde(skip_serializing_if = "Option::is_none")]
                scene: Option<Scene>,
            }
            let bytes = code::from_text(&text)?;
            let decoded = match code::decode(&bytes)? {
                Decoded::Shape(shape) => DecodedCode {
                    kind: shape.kind().name(),
                    bytes: bytes.len(),
                    shape: Some(ShapeSpec::from_shape(&shape)),
                    primitives: None,
                    scene: None,
                },
                Decoded::Scene(root) => DecodedCode {
                    kind: "scene",
                    bytes: bytes.len(),
                    shape: None,
                    primitives: Some(root.leaf_count()),
                    scene: Some(Scene { name: None, root }),
                },
            };
            if json {
                println!("{}", serde_json::to_string_pretty(&decoded)?);
            } else {
                let inner = match (&decoded.shape, &decoded.scene) {
                    (Some(shape), _) => serde_json::to_string(shape)?,
                    (None, scene) => serde_json::to_string(scene)?,
                };
                println!("{} ({} bytes): {inner}", decoded.kind, decoded.bytes);
            }
        }
    }
    Ok(())
}
