//! `query`: distance, intersection and contact between two superquadrics.

use anyhow::{bail, Context, Result};
use std::path::Path;
use supershape::code::Decoded;
use supershape::implicit::Scene;
use supershape::solid::Solid;
use supershape::spec::ShapeSpec;
use supershape::{Shape, Superellipsoid};
use supershape_io::FitDocument;
use supershape_query::{bodies_intersect, body_proximity, Body, MeshedSolid};

/// What `query` computes.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum QueryKind {
    /// Signed distance, closest points and normal.
    Distance,
    /// Whether they share a point.
    Intersect,
    /// Penetration depth and contact normal (signed distance, closest or deepest points).
    Contact,
}

/// A query operand as given on the command line.
pub enum Operand {
    /// Superellipsoids: one, or the parts of a body.
    Parts(Vec<Superellipsoid>),
    /// Any other solid kind (supertoroid, 3D supershape), queried through its mesh.
    Solid(Box<Solid>),
    /// A CSG scene, queried through its isosurface mesh.
    Scene(Box<Scene>),
}

/// Reads a shape argument: a shape or scene code; a shape description / scene leaf JSON file
/// (`{"kind": …}`); a scene file (JSON with a `root`, or TOML); or a fit document (`fit --json`,
/// or the parts of `abstract --json`: every superquadric is a part of one body).
pub fn read_operand(input: &str) -> Result<Operand> {
    let shape = if Path::new(input).is_file() {
        let text = std::fs::read_to_string(input).with_context(|| format!("reading {input}"))?;
        if input.to_ascii_lowercase().ends_with(".toml") {
            return Ok(Operand::Scene(Box::new(toml::from_str(&text).with_context(|| format!("{input} is not a valid scene"))?)));
        }
        let value: serde_json::Value = serde_json::from_str(&text).with_context(|| format!("{input}: not JSON"))?;
        if value.get("superquadrics").is_some() {
            let doc: FitDocument = serde_json::from_value(value).with_context(|| format!("{input}: not a fit document"))?;
            let parts = doc.parts().with_context(|| input.to_string())?;
            return match parts.as_slice() {
                [] => bail!("{input} holds no superquadric"),
                [part] if !part.deformation().is_none() => Ok(Operand::Solid(Box::new(Solid::Deformed(*part)))),
                parts if parts.iter().all(|p| p.deformation().is_none()) => Ok(Operand::Parts(parts.iter().map(|p| *p.base()).collect())),
                _ => bail!("{input}: a body with tapered or bent parts; query its parts one at a time"),
            };
        }
        if value.get("root").is_some() {
            return Ok(Operand::Scene(Box::new(serde_json::from_value(value).with_context(|| format!("{input} is not a valid scene"))?)));
        }
        let mut map = value.as_object().cloned().with_context(|| format!("{input}: expected a JSON object"))?;
        map.remove("op");
        ShapeSpec::from_json(&serde_json::Value::Object(map)).with_context(|| input.to_string())?.to_shape()?
    } else {
        match supershape::code::decode_text(input).with_context(|| format!("{input:.40} is neither a file nor a shape code"))? {
            Decoded::Shape(shape) => shape,
            Decoded::Scene(root) => return Ok(Operand::Scene(Box::new(Scene { name: None, root }))),
        }
    };
    match shape {
        Shape::Superellipsoid(s) => Ok(Operand::Parts(vec![s])),
        other => match other.solid() {
            Some(solid) => Ok(Operand::Solid(Box::new(solid))),
            None => bail!("{input:.40} is a {}, a 2D curve: queries take solids", other.kind()),
        },
    }
}

/// The superellipsoids of a shape argument (see [`read_operand`]); other solids are an error.
pub fn read_parts(input: &str) -> Result<Vec<Superellipsoid>> {
    match read_operand(input)? {
        Operand::Parts(parts) => Ok(parts),
        Operand::Solid(solid) => bail!("{input:.40} is a {}: this takes superellipsoids", solid.kind()),
        Operand::Scene(_) => bail!("{input:.40} is a scene: this takes superellipsoids"),
    }
}

/// `supershape query KIND A B`: a pair of superellipsoids, or bodies of several parts.
pub fn run_query(kind: QueryKind, a: &str, b: &str, json: bool, resolution: usize) -> Result<()> {
    let convex = |parts: &[Superellipsoid]| parts.iter().all(|s| s.eps1() <= 2.0 && s.eps2() <= 2.0);
    let (a, b) = match (read_operand(a)?, read_operand(b)?) {
        (Operand::Parts(a), Operand::Parts(b)) if convex(&a) && convex(&b) => (a, b),
        (a, b) => return run_meshed_query(kind, &meshed(a, resolution)?, &meshed(b, resolution)?, json),
    };
    let (a, b) = (Body::new(a)?, Body::new(b)?);
    let start = std::time::Instant::now();
    if kind == QueryKind::Intersect {
        let intersecting = bodies_intersect(&a, &b)?;
        let seconds = start.elapsed().as_secs_f64();
        if json {
            crate::print_json(&serde_json::json!({"intersecting": intersecting, "seconds": seconds}));
        } else {
            println!("{}", if intersecting { "intersecting" } else { "apart" });
        }
        return Ok(());
    }
    let found = body_proximity(&a, &b)?;
    let seconds = start.elapsed().as_secs_f64();
    let p = found.pair;
    let depth = (-p.distance).max(0.0);
    let several = a.parts().len() > 1 || b.parts().len() > 1;
    if json {
        let mut out = serde_json::json!({
            "distance": p.distance, "intersecting": p.intersecting, "penetration_depth": depth,
            "point_a": p.point_a.coords.as_slice(), "point_b": p.point_b.coords.as_slice(), "normal": p.normal.as_slice(),
            "certificate": p.certificate, "seconds": seconds,
        });
        if several {
            out["part_a"] = serde_json::json!(found.part_a);
            out["part_b"] = serde_json::json!(found.part_b);
            out["pairs_queried"] = serde_json::json!(found.pairs_queried);
        }
        crate::print_json(&out);
    } else {
        let v = |x: &[f64]| format!("({:.9}, {:.9}, {:.9})", x[0], x[1], x[2]);
        if p.intersecting {
            println!("intersecting: penetration depth {depth:.12} (±{:.1e})", p.certificate);
        } else {
            println!("apart: distance {:.12} (±{:.1e})", p.distance, p.certificate);
        }
        if several {
            println!(
                "parts {} and {} ({} of {} pairs queried)",
                found.part_a,
                found.part_b,
                found.pairs_queried,
                a.parts().len() * b.parts().len()
            );
        }
        println!(
            "point on A {}  point on B {}  normal A→B {}",
            v(p.point_a.coords.as_slice()),
            v(p.point_b.coords.as_slice()),
            v(p.normal.as_slice())
        );
    }
    Ok(())
}

/// An operand that is not a convex superellipsoid, as a watertight mesh at `resolution`.
fn meshed(operand: Operand, resolution: usize) -> Result<MeshedSolid> {
    if !(8..=2048).contains(&resolution) {
        bail!("--resolution must be in 8..=2048, got {resolution}");
    }
    Ok(match operand {
        Operand::Parts(parts) => match <[Superellipsoid; 1]>::try_from(parts) {
            Ok([s]) => MeshedSolid::new(&Solid::Superellipsoid(s), resolution)?,
            Err(_) => bail!("bodies of several parts must be convex (every eps ≤ 2) and queried against convex superellipsoids"),
        },
        Operand::Solid(solid) => MeshedSolid::new(&solid, resolution)?,
        Operand::Scene(scene) => MeshedSolid::from_scene(&scene, resolution)?,
    })
}

/// A query where an operand is not a convex superellipsoid (ε > 2, another solid kind, a CSG
/// scene): through watertight meshes, the accuracy reported beside the answer.
fn run_meshed_query(kind: QueryKind, a: &MeshedSolid, b: &MeshedSolid, json: bool) -> Result<()> {
    let start = std::time::Instant::now();
    let p = supershape_query::meshed_proximity(a, b)?;
    let seconds = start.elapsed().as_secs_f64();
    if json {
        let mut out = serde_json::json!({"intersecting": p.intersecting, "accuracy": p.accuracy, "seconds": seconds, "through": "meshes"});
        if kind != QueryKind::Intersect {
            out["distance"] = serde_json::json!(p.distance);
            out["point_a"] = serde_json::json!(p.point_a.coords.as_slice());
            out["point_b"] = serde_json::json!(p.point_b.coords.as_slice());
        }
        crate::print_json(&out);
    } else if kind == QueryKind::Intersect || p.intersecting {
        println!("{} (through meshes, accuracy ±{:.1e})", if p.intersecting { "intersecting" } else { "apart" }, p.accuracy);
    } else {
        println!("apart: distance {:.9} (through meshes, accuracy ±{:.1e})", p.distance, p.accuracy);
    }
    Ok(())
}

fn single(input: &str) -> Result<Superellipsoid> {
    let mut parts = read_parts(input)?;
    match parts.len() {
        1 => Ok(parts.remove(0)),
        n => bail!("{input} holds {n} superquadrics: a Minkowski sum takes one superellipsoid per operand"),
    }
}

/// `supershape minkowski A B -o sum.glb`: A ⊕ B, or with `cspace` the configuration-space
/// obstacle A ⊕ (−B) of robot B among obstacle A, meshed.
pub fn run_minkowski(a: &str, b: &str, cspace: bool, output: &Path, resolution: usize, json: bool) -> Result<()> {
    supershape_io::MeshFormat::from_path(output, false)?;
    let (a, b) = (single(a)?, single(b)?);
    let sum =
        if cspace { supershape_query::MinkowskiSum::configuration_obstacle(&a, &b)? } else { supershape_query::MinkowskiSum::new(&a, &b)? };
    let mesh = sum.mesh(&supershape::mesh::MeshOptions::with_resolution(resolution))?;
    supershape_io::save_mesh(output, &mesh, false).with_context(|| format!("writing {}", output.display()))?;
    let what = if cspace { "configuration-space obstacle" } else { "Minkowski sum" };
    if json {
        crate::print_json(&serde_json::json!({"output": output, "kind": what, "vertices": mesh.positions.len(),
            "triangles": mesh.triangles.len(), "volume": mesh.volume(), "closed_manifold": mesh.is_closed_manifold()}));
    } else {
        println!("{what}: {} triangles, mesh volume {:.9}, written to {}", mesh.triangles.len(), mesh.volume(), output.display());
    }
    Ok(())
}
