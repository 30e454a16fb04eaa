//! The JSON/binary API (see the crate docs for the routes).

use crate::spec::{factor_params, schema, Spec};
use crate::variation::variations;
use crate::{AppState, ExplorerError, MAX_CURVE_POINTS, MAX_JSON_BODY, MAX_RESOLUTION, MAX_UPLOAD};
use axum::body::Bytes;
use axum::extract::{DefaultBodyLimit, Query, State};
use axum::http::{header, HeaderName, HeaderValue};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde::de::DeserializeOwned;
use serde::Deserialize;
use serde_json::{json, Value};
use std::time::Instant;
use supershape::code::{self, Decoded, Precision};
use supershape::fit::{self, FitOptions};
use supershape::implicit::{Scene, SceneNode, SceneOp, SceneShape, Solidify};
use supershape::mesh::{MeshOptions, TriMesh};
use supershape::solid::{DeformedSuperellipsoid, Solid};
use supershape::{measure, Shape};
use supershape_abstract::AbstractOptions;
use supershape_io::{FitDocument, GlbNode, MeshFormat, MeshPoints, SuperquadricEntry};

/// First four bytes of a binary mesh.
pub const MESH_MAGIC: &[u8; 4] = b"SSM1";

/// Points of an uploaded cloud that are fitted (an even subsample beyond this).
const FIT_POINTS: usize = 20_000;
/// Points of an uploaded cloud sent back to be drawn.
const SHOWN_POINTS: usize = 5_000;

pub(crate) fn routes(state: AppState) -> Router {
    let json_routes = Router::new()
        .route("/api/mesh", post(mesh))
        .route("/api/curve", post(curve))
        .route("/api/measures", post(measures))
        .route("/api/export", post(export))
        .route("/api/export-parts", post(export_parts))
        .route("/api/encode", post(encode))
        .route("/api/decode", post(decode))
        .route("/api/variations", post(vary))
        .layer(DefaultBodyLimit::max(MAX_JSON_BODY));
    let upload = Router::new()
        .route("/api/fit", post(fit_cloud))
        .route("/api/fit-outline", post(fit_outline))
        .layer(DefaultBodyLimit::max(MAX_UPLOAD));
    Router::new()
        .route("/api/schema", get(|| async { Json(json!({ "kinds": schema(), "factor": factor_params() })) }))
        .merge(json_routes)
        .merge(upload)
        .with_state(state)
        .layer(axum::middleware::from_fn(json_rejections))
}

/// axum's own refusals (a body over the limit, a wrong method, a malformed query) are plain
/// text; the page and scripts read every API error as `{"error": "…"}`, so they are rewrapped.
async fn json_rejections(request: axum::extract::Request, next: axum::middleware::Next) -> Response {
    let response = next.run(request).await;
    let json =
        response.headers().get(header::CONTENT_TYPE).and_then(|v| v.to_str().ok()).is_some_and(|v| v.starts_with("application/json"));
    if !response.status().is_client_error() || json {
        return response;
    }
    let status = response.status();
    let text = axum::body::to_bytes(response.into_body(), 4096).await.unwrap_or_default();
    let message = supershape::one_line(&String::from_utf8_lossy(&text));
    let message = if message.is_empty() { status.canonical_reason().unwrap_or("refused").to_string() } else { message };
    (status, Json(json!({ "error": message }))).into_response()
}

/// The binary mesh the page draws, little-endian: `SSM1`, vertex count V (u32), triangle count
/// T (u32), then V·3 f32 positions, V·3 f32 unit normals, T·3 u32 vertex indices (counter-
/// clockwise seen from outside). Every array starts 4-byte aligned, so the page views the
/// buffer as `Float32Array`/`Uint32Array` without copying.
pub fn mesh_bytes(mesh: &TriMesh) -> Vec<u8> {
    let (v, t) = (mesh.positions.len(), mesh.triangles.len());
    let mut out = Vec::with_capacity(12 + 24 * v + 12 * t);
    out.extend_from_slice(MESH_MAGIC);
    out.extend_from_slice(&(v as u32).to_le_bytes());
    out.extend_from_slice(&(t as u32).to_le_bytes());
    for p in &mesh.positions {
        p.coords.iter().for_each(|&c| out.extend_from_slice(&(c as f32).to_le_bytes()));
    }
    for n in &mesh.normals {
        n.iter().for_each(|&c| out.extend_from_slice(&(c as f32).to_le_bytes()));
    }
    for tri in &mesh.triangles {
        tri.iter().for_each(|&i| out.extend_from_slice(&i.to_le_bytes()));
    }
    out
}

fn parse<T: DeserializeOwned>(body: &Bytes) -> Result<T, ExplorerError> {
    serde_json::from_slice(body).map_err(|e| ExplorerError::bad(format!("invalid request: {e}")))
}

fn code_of(shape: &Shape) -> Result<String, ExplorerError> {
    Ok(code::encode_text(shape, Precision::Auto)?)
}

fn solid_of(shape: &Shape) -> Result<supershape::solid::Solid, ExplorerError> {
    shape.solid().ok_or_else(|| ExplorerError::bad(format!("a {} is a 2D curve, not a solid", shape.kind())))
}

fn check_resolution(resolution: usize) -> Result<usize, ExplorerError> {
    if (8..=MAX_RESOLUTION).contains(&resolution) {
        Ok(resolution)
    } else {
        Err(ExplorerError::bad(format!("resolution {resolution} is out of range: give 8 to {MAX_RESOLUTION}")))
    }
}

fn default_resolution() -> usize {
    128
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ShapeRequest {
    shape: Value,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MeshRequest {
    shape: Value,
    #[serde(default = "default_resolution")]
    resolution: usize,
}

async fn mesh(State(state): State<AppState>, body: Bytes) -> Result<Response, ExplorerError> {
    let request: MeshRequest = parse(&body)?;
    let spec = Spec::parse(&request.shape)?;
    let resolution = check_resolution(request.resolution)?;
    let (bytes, code, triangles, ms) = state
        .compute(move || {
            let start = Instant::now();
            let shape = spec.to_shape()?;
            let mesh = solid_of(&shape)?.mesh(&MeshOptions::with_resolution(resolution))?;
            let bytes = mesh_bytes(&mesh);
            Ok((bytes, code_of(&shape).ok(), mesh.triangles.len(), start.elapsed().as_secs_f64() * 1e3))
        })
        .await?;
    let mut response = ([(header::CONTENT_TYPE, "application/octet-stream")], bytes).into_response();
    let headers = response.headers_mut();
    headers.insert(HeaderName::from_static("x-server-ms"), HeaderValue::from(ms.round() as u64));
    headers.insert(HeaderName::from_static("x-triangles"), HeaderValue::from(triangles as u64));
    // A shape without a code (say p/q beyond 255) still meshes; /api/encode says why.
    if let Some(value) = code.and_then(|c| HeaderValue::from_str(&c).ok()) {
        headers.insert(HeaderName::from_static("x-shape-code"), value);
    }
    Ok(response)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CurveRequest {
    shape: Value,
    #[serde(default = "default_curve_points")]
    points: usize,
}

fn default_curve_points() -> usize {
    1500
}

/// Points of a curve spread evenly by arc length, and whether it closes.
fn curve_points(shape: &Shape, count: usize) -> Result<(Vec<nalgebra::Point2<f64>>, bool), ExplorerError> {
    let curve = shape.curve().ok_or_else(|| ExplorerError::bad(format!("a {} is a solid, not a 2D curve", shape.kind())))?;
    Ok((curve.even_parameters(count).into_iter().map(|t| curve.point(t)).collect(), curve.is_closed()))
}

async fn curve(State(state): State<AppState>, body: Bytes) -> Result<Json<Value>, ExplorerError> {
    let request: CurveRequest = parse(&body)?;
    let spec = Spec::parse(&request.shape)?;
    if !(2..=MAX_CURVE_POINTS).contains(&request.points) {
        return Err(ExplorerError::bad(format!("points {} is out of range: give 2 to {MAX_CURVE_POINTS}", request.points)));
    }
    state
        .compute(move || {
            let shape = spec.to_shape()?;
            let (points, closed) = curve_points(&shape, request.points)?;
            let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y]).collect();
            // A C-point curve's C-points on the curve, for the page to draw and drag.
            let handles: Vec<[f64; 2]> = match &shape {
                Shape::CPoints(c) => c.cpoints().iter().map(|p| c.point_at_angle(p.angle_deg.to_radians())).map(|p| [p.x, p.y]).collect(),
                _ => Vec::new(),
            };
            Ok(Json(json!({ "code": code_of(&shape).ok(), "closed": closed, "points": flat, "cpoints": handles })))
        })
        .await
}

/// Resolution of the mesh that estimates what the library has no quadrature for.
const MEASURE_MESH_RESOLUTION: usize = 384;

/// The library's report (quadratures to 1e-9); for solids without a surface-area quadrature or
/// an inertia closed form (supertoroids, 3D supershapes), also `mesh_surface_area`,
/// `mesh_centroid` and `mesh_inertia` of a fine mesh, exact for that polyhedron — estimates,
/// named so, never passed off as the exact measures.
async fn measures(State(state): State<AppState>, body: Bytes) -> Result<Json<Value>, ExplorerError> {
    let spec = Spec::parse(&parse::<ShapeRequest>(&body)?.shape)?;
    state
        .compute(move || {
            let shape = spec.to_shape()?;
            let report = measure::report(&shape, 1e-9)?;
            let mut json = serde_json::to_value(&report).map_err(|e| ExplorerError::Internal(e.to_string()))?;
            if let (Some(solid), None) = (shape.solid(), report.get("inertia")) {
                let mesh = solid.mesh(&MeshOptions::with_resolution(MEASURE_MESH_RESOLUTION))?;
                let mass = mesh.mass_properties();
                json["mesh_surface_area"] = json!(mesh.surface_area());
                json["mesh_centroid"] = json!(mass.centroid.coords.as_slice());
                json["mesh_inertia"] = json!((0..3).map(|i| (0..3).map(|j| mass.inertia[(i, j)]).collect::<Vec<_>>()).collect::<Vec<_>>());
                json["mesh_triangles"] = json!(mesh.triangles.len());
            }
            Ok(Json(json))
        })
        .await
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ExportRequest {
    shape: Value,
    format: String,
    #[serde(default = "default_export_resolution")]
    resolution: usize,
}

fn default_export_resolution() -> usize {
    256
}

async fn export(State(state): State<AppState>, body: Bytes) -> Result<Response, ExplorerError> {
    let request: ExportRequest = parse(&body)?;
    let spec = Spec::parse(&request.shape)?;
    let resolution = check_resolution(request.resolution)?;
    let (mime, format) = match request.format.as_str() {
        "glb" => ("model/gltf-binary", Some(MeshFormat::Glb)),
        "stl" => ("model/stl", Some(MeshFormat::StlBinary)),
        "obj" => ("model/obj", Some(MeshFormat::Obj)),
        "ply" => ("application/octet-stream", Some(MeshFormat::PlyBinary)),
        "svg" => ("image/svg+xml", None),
        other => return Err(ExplorerError::bad(format!("format {other:?}: expected glb, stl, obj, ply or svg"))),
    };
    let extension = request.format;
    let (bytes, name) = state
        .compute(move || {
            let shape = spec.to_shape()?;
            let mut out = Vec::new();
            match format {
                Some(format) => {
                    let mesh = solid_of(&shape)?.mesh(&MeshOptions::with_resolution(resolution))?;
                    supershape_io::write_mesh(&mut out, &mesh, format)?;
                }
                None => {
                    let (points, closed) = curve_points(&shape, 4000)?;
                    supershape_io::write_svg(&mut out, &points, closed)?;
                }
            }
            Ok((out, code_of(&shape).unwrap_or_else(|_| shape.kind().to_string())))
        })
        .await?;
    let disposition = format!("attachment; filename=\"{name}.{extension}\"");
    Ok(([(header::CONTENT_TYPE, mime.to_string()), (header::CONTENT_DISPOSITION, disposition)], bytes).into_response())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PartsRequest {
    parts: Vec<Value>,
    /// Parts removed from the union of `parts` (an abstraction's hollows and bores).
    #[serde(default)]
    subtracted: Vec<Value>,
    format: String,
    #[serde(default = "default_export_resolution")]
    resolution: usize,
}

/// Most parts of one set (an abstraction has at most a few dozen).
const MAX_PARTS: usize = 256;

/// The union of the solids `parts` as a scene (R0 blend: the parts' own surfaces where they
/// do not overlap).
fn union_of(parts: &[Shape]) -> SceneNode {
    let children =
        parts.iter().map(|s| SceneNode::Shape(SceneShape::from_shape(s, Solidify::Solid, &supershape::Pose::identity()))).collect();
    SceneNode::Union(SceneOp { children, ..SceneOp::default() })
}

/// The union of `parts` less the union of `subtracted` (if any) as a scene.
fn carved_of(parts: &[Shape], subtracted: &[Shape]) -> SceneNode {
    if subtracted.is_empty() {
        return union_of(parts);
    }
    SceneNode::Difference(SceneOp { children: vec![union_of(parts), union_of(subtracted)], ..SceneOp::default() })
}

/// A set of solids (an abstraction's parts, less its `subtracted` ones) as one file: `glb` with
/// one node per part — or, when parts are subtracted, one node of the carved solid's
/// isosurface at `resolution` cells — or `scene`: the scene JSON of the set and its code.
async fn export_parts(State(state): State<AppState>, body: Bytes) -> Result<Response, ExplorerError> {
    let request: PartsRequest = parse(&body)?;
    if !(1..=MAX_PARTS).contains(&request.parts.len()) || request.subtracted.len() > MAX_PARTS {
        return Err(ExplorerError::bad(format!(
            "{} parts less {}: give 1 to {MAX_PARTS}, less at most as many",
            request.parts.len(),
            request.subtracted.len()
        )));
    }
    let specs = request.parts.iter().chain(&request.subtracted).map(Spec::parse).collect::<Result<Vec<_>, _>>()?;
    let resolution = check_resolution(request.resolution)?;
    let (format, kept) = (request.format, request.parts.len());
    state
        .compute(move || {
            let every = specs.iter().map(|s| s.to_shape()).collect::<Result<Vec<_>, _>>()?;
            for (i, shape) in every.iter().enumerate() {
                let name = if i < kept { format!("part {}", i + 1) } else { format!("subtracted part {}", i - kept + 1) };
                solid_of(shape).map_err(|e| ExplorerError::bad(format!("{name}: {e}")))?;
            }
            let (shapes, subtracted) = every.split_at(kept);
            match format.as_str() {
                "glb" if !subtracted.is_empty() => {
                    let field = carved_of(shapes, subtracted).to_csg()?;
                    let mesh = supershape::mesh::isosurface::mesh_field(
                        &field,
                        &supershape::mesh::isosurface::IsosurfaceOptions::cells(resolution),
                    )?;
                    let mut out = Vec::new();
                    supershape_io::write_glb(
                        &mut out,
                        &[GlbNode { name: "carved solid", mesh: &mesh, color: part_color(0), vertex_colors: None }],
                    )?;
                    let disposition = format!("attachment; filename=\"parts-{}-less-{}.glb\"", shapes.len(), subtracted.len());
                    Ok(([(header::CONTENT_TYPE, "model/gltf-binary".to_string()), (header::CONTENT_DISPOSITION, disposition)], out)
                        .into_response())
                }
                "glb" => {
                    let meshes = shapes
                        .iter()
                        .map(|s| Ok(solid_of(s)?.mesh(&MeshOptions::with_resolution(resolution))?))
                        .collect::<Result<Vec<_>, ExplorerError>>()?;
                    let names: Vec<String> = (1..=meshes.len()).map(|i| format!("part {i}")).collect();
                    let nodes: Vec<GlbNode> = meshes
                        .iter()
                        .zip(&names)
                        .enumerate()
                        .map(|(i, (mesh, name))| GlbNode { name, mesh, color: part_color(i), vertex_colors: None })
                        .collect();
                    let mut out = Vec::new();
                    supershape_io::write_glb(&mut out, &nodes)?;
                    let disposition = format!("attachment; filename=\"parts-{}.glb\"", shapes.len());
                    Ok(([(header::CONTENT_TYPE, "model/gltf-binary".to_string()), (header::CONTENT_DISPOSITION, disposition)], out)
                        .into_response())
                }
                "scene" => {
                    let root = carved_of(shapes, subtracted);
                    let code = code::to_text(&code::encode_scene(&root, Precision::Auto)?)?;
                    let name = match subtracted.len() {
                        0 => format!("{} parts", shapes.len()),
                        k => format!("{} parts less {k}", shapes.len()),
                    };
                    let scene = Scene { name: Some(name), root };
                    Ok(Json(json!({ "scene": scene, "code": code })).into_response())
                }
                other => Err(ExplorerError::bad(format!("format {other:?}: expected glb or scene"))),
            }
        })
        .await
}

/// A set of parts as [`carved_of`] writes it: the leaves of a plain union, or of a difference
/// of two plain unions (the parts, the subtracted ones).
fn carved_parts_of(root: &SceneNode) -> Option<(Vec<&SceneShape>, Vec<&SceneShape>)> {
    if let SceneNode::Difference(op) = root {
        let [kept, subtracted] = &op.children[..] else { return None };
        if !is_plain(op) {
            return None;
        }
        return Some((parts_of(kept)?, parts_of(subtracted)?));
    }
    Some((parts_of(root)?, Vec::new()))
}

/// Whether an operation has the default blend and no placement or stretch.
fn is_plain(op: &SceneOp) -> bool {
    let plain = SceneOp::default();
    op.blend == plain.blend && op.placement == plain.placement && op.scale_by.is_none()
}

/// The leaves of a union of solids without blend, placement or stretch (at least one).
fn parts_of(root: &SceneNode) -> Option<Vec<&SceneShape>> {
    let SceneNode::Union(op) = root else { return None };
    if op.children.is_empty() || !is_plain(op) {
        return None;
    }
    op.children
        .iter()
        .map(|c| if let SceneNode::Shape(leaf) = c { (leaf.solidify == Solidify::Solid).then_some(leaf) } else { None })
        .collect()
}

/// A distinct colour per part (golden-angle hues, linear RGB).
fn part_color(i: usize) -> [f32; 4] {
    let hue = (i as f32 * 0.381_966) % 1.0;
    let channel = |offset: f32| {
        let x = ((hue + offset) % 1.0 * 6.0 - 3.0).abs() - 1.0;
        0.15 + 0.7 * x.clamp(0.0, 1.0)
    };
    [channel(0.0), channel(2.0 / 3.0), channel(1.0 / 3.0), 1.0]
}

async fn encode(body: Bytes) -> Result<Json<Value>, ExplorerError> {
    let spec = Spec::parse(&parse::<ShapeRequest>(&body)?.shape)?;
    let shape = spec.to_shape()?;
    Ok(Json(json!({ "code": code_of(&shape)? })))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DecodeRequest {
    code: String,
}

async fn decode(body: Bytes) -> Result<Json<Value>, ExplorerError> {
    let request: DecodeRequest = parse(&body)?;
    match code::decode_text(&request.code)? {
        Decoded::Shape(shape) => Ok(Json(json!({ "shape": Spec::from_shape(&shape), "code": code_of(&shape)? }))),
        // A set of parts as `export-parts` writes it (a plain union of solids, less another)
        // opens as its parts and subtracted parts.
        Decoded::Scene(root) if carved_parts_of(&root).is_some() => {
            let (kept, subtracted) = carved_parts_of(&root).expect("checked by the guard");
            let entries = |leaves: Vec<&SceneShape>| {
                leaves
                    .into_iter()
                    .map(|leaf| {
                        let (shape, _) = leaf.to_shape()?;
                        Ok(json!({ "shape": Spec::from_shape(&shape), "code": code_of(&shape).ok() }))
                    })
                    .collect::<Result<Vec<_>, ExplorerError>>()
            };
            let (parts, subtracted) = (entries(kept)?, entries(subtracted)?);
            Ok(Json(json!({ "shape": parts[0]["shape"], "parts": parts, "subtracted": subtracted, "code": request.code })))
        }
        Decoded::Scene(_) => Err(ExplorerError::bad("this is a CSG scene code: mesh it with `supershape csg --code`")),
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct VariationRequest {
    shape: Value,
    #[serde(default)]
    seed: u64,
    #[serde(default = "default_strength")]
    strength: f64,
}

fn default_strength() -> f64 {
    1.0
}

async fn vary(State(state): State<AppState>, body: Bytes) -> Result<Json<Value>, ExplorerError> {
    let request: VariationRequest = parse(&body)?;
    let spec = Spec::parse(&request.shape)?;
    state.compute(move || Ok(Json(json!({ "variations": variations(&spec, request.seed, request.strength, 9)? })))).await
}

#[derive(Deserialize)]
struct FitQuery {
    name: Option<String>,
    #[serde(default)]
    parts: Parts,
}

/// One superquadric for the cloud, or the whole object as several (shape abstraction); rigid,
/// or tapered and bent where that pays.
#[derive(Deserialize, Default, Clone, Copy)]
enum Parts {
    #[default]
    #[serde(rename = "one")]
    One,
    #[serde(rename = "many")]
    Many,
    /// One superquadric, deformed if the information criterion says so (`fit --deform auto`).
    #[serde(rename = "one-deformed")]
    OneDeformed,
    /// Parts that may be tapered and bent (`abstract --deform`).
    #[serde(rename = "many-deformed")]
    ManyDeformed,
}

async fn fit_cloud(State(state): State<AppState>, Query(query): Query<FitQuery>, body: Bytes) -> Result<Json<Value>, ExplorerError> {
    let name =
        query.name.ok_or_else(|| ExplorerError::bad("give the file's name: /api/fit?name=scan.ply (its extension names the format)"))?;
    let extension = name.rsplit_once('.').map(|(_, e)| e.to_string()).unwrap_or_default();
    state
        .compute(move || {
            let start = Instant::now();
            let points = supershape_io::read_points_from(&body, &extension, &name, MeshPoints::Sample { count: FIT_POINTS, seed: 1 })?;
            let shown: Vec<f64> = every_kth(&points, SHOWN_POINTS).iter().flat_map(|p| [p.x, p.y, p.z]).collect();
            // A deformed superellipsoid is its own shape kind only when it is deformed.
            let shape_of =
                |d: &DeformedSuperellipsoid| if d.deformation().is_none() { Shape::Superellipsoid(*d.base()) } else { Shape::Deformed(*d) };
            let entry_of = |d: &DeformedSuperellipsoid, share: f64, residual: f64| {
                if d.deformation().is_none() {
                    SuperquadricEntry::new(d.base(), share, residual)
                } else {
                    SuperquadricEntry::deformed(d, share, residual)
                }
            };
            let part = |d: &DeformedSuperellipsoid, share: f64| -> Value {
                let shape = shape_of(d);
                json!({ "shape": Spec::from_shape(&shape), "code": code_of(&shape).ok(), "share": share })
            };
            let options = FitOptions::default();
            match query.parts {
                Parts::One | Parts::OneDeformed => {
                    let cloud = every_kth(&points, FIT_POINTS);
                    let (fitted, ratio, residual) = if matches!(query.parts, Parts::OneDeformed) {
                        let f = fit::fit_deformed(&cloud, &options, fit::DeformMode::Auto)?;
                        // `auto` keeps the rigid fit where no deformation pays.
                        let fitted = match f.solid {
                            Solid::Deformed(d) => d,
                            _ => f.rigid.superellipsoid.into(),
                        };
                        (fitted, f.inlier_ratio, f.residual)
                    } else {
                        let f = fit::fit(&cloud, &options)?;
                        (f.superellipsoid.into(), f.inlier_ratio, f.residual)
                    };
                    let document = FitDocument::new(
                        vec![entry_of(&fitted, ratio, residual)],
                        options.method.name(),
                        points.len(),
                        start.elapsed().as_secs_f64(),
                    );
                    Ok(Json(json!({ "points": shown, "fit": document, "parts": [part(&fitted, ratio)] })))
                }
                Parts::Many | Parts::ManyDeformed => {
                    // The abstraction subsamples large clouds itself and labels every point.
                    let options = AbstractOptions { deform: matches!(query.parts, Parts::ManyDeformed), ..AbstractOptions::default() };
                    let abstraction = supershape_abstract::abstract_points(&points, &options, &|_| {})?;
                    // Labels count the toroids after the primitives, the subtracted parts after both.
                    let kept = abstraction.primitives.len() + abstraction.toroids.len();
                    let mut counts = vec![0usize; kept + abstraction.subtracted.len()];
                    abstraction.labels.iter().flatten().for_each(|&i| counts[i] += 1);
                    let found = abstraction.parts()?;
                    let mut parts: Vec<(f64, &DeformedSuperellipsoid)> =
                        found.iter().zip(&counts).map(|(s, &c)| (c as f64 / points.len() as f64, s)).collect();
                    parts.sort_by(|a, b| b.0.total_cmp(&a.0));
                    let share = |k: usize| counts[k] as f64 / points.len() as f64;
                    let toroids: Vec<(f64, &supershape::solid::Supertoroid)> =
                        abstraction.toroids.iter().enumerate().map(|(t, s)| (share(found.len() + t), s)).collect();
                    let entries = parts
                        .iter()
                        .map(|(share, s)| entry_of(s, *share, 0.0))
                        .chain(toroids.iter().map(|(share, t)| SuperquadricEntry::supertoroid(t, *share, 0.0)))
                        .collect();
                    let share = |j: usize| share(kept + j);
                    let subtracted: Vec<(f64, &DeformedSuperellipsoid)> =
                        abstraction.subtracted.iter().enumerate().map(|(j, s)| (share(j), s)).collect();
                    let fit_json = FitDocument {
                        subtracted: subtracted.iter().map(|(share, s)| entry_of(s, *share, 0.0)).collect(),
                        coverage: Some(abstraction.coverage),
                        tolerance: Some(abstraction.tolerance),
                        ..FitDocument::new(entries, abstraction.method.name(), points.len(), start.elapsed().as_secs_f64())
                    };
                    let parts: Vec<Value> = parts
                        .iter()
                        .map(|(share, s)| part(s, *share))
                        .chain(toroids.iter().map(|(share, t)| {
                            let shape = Shape::Supertoroid(**t);
                            json!({ "shape": Spec::from_shape(&shape), "code": code_of(&shape).ok(), "share": share })
                        }))
                        .collect();
                    // Cavities (the inside of a mug, bores), shown apart: the solid is the parts less these.
                    let subtracted: Vec<Value> = subtracted.iter().map(|(share, s)| part(s, *share)).collect();
                    Ok(Json(json!({ "points": shown, "fit": fit_json, "parts": parts, "subtracted": subtracted })))
                }
            }
        })
        .await
}

/// The query of `/api/fit-outline`: the file's name (its extension names the format) and the
/// model — `cpoints=2…4` refits with C-points, `spiral=logarithmic|archimedean` fits a spiral
/// traced in order, `rose=true` a rose (the rhodonea factor times the superformula).
#[derive(Deserialize)]
struct OutlineQuery {
    name: Option<String>,
    #[serde(default)]
    cpoints: usize,
    spiral: Option<String>,
    #[serde(default)]
    rose: bool,
}

/// The superformula fitted to an uploaded outline (points, SVG or a silhouette image): the fit,
/// the shape about its centre (a C-point curve or a spiral when asked), and the outline's points
/// (at most 2 000) moved to that centre.
async fn fit_outline(State(state): State<AppState>, Query(query): Query<OutlineQuery>, body: Bytes) -> Result<Json<Value>, ExplorerError> {
    let name = query
        .name
        .ok_or_else(|| ExplorerError::bad("give the file's name: /api/fit-outline?name=leaf.csv (its extension names the format)"))?;
    let extension = name.rsplit_once('.').map(|(_, e)| e.to_string()).unwrap_or_default();
    let spiral = match query.spiral.as_deref() {
        None | Some("") => None,
        Some("logarithmic") => Some(fit::Spiral::Logarithmic),
        Some("archimedean") => Some(fit::Spiral::Archimedean),
        Some(other) => return Err(ExplorerError::bad(format!("spiral={other}: expected logarithmic or archimedean"))),
    };
    let options = fit::OutlineOptions { cpoints: query.cpoints, spiral, rose: query.rose, ..fit::OutlineOptions::default() };
    state
        .compute(move || {
            let start = Instant::now();
            let outline = supershape_io::read_outline_from(&body, &extension)?;
            let fitted = fit::fit_outline(&outline.points, &options)?;
            let step = outline.points.len().div_ceil(2000).max(1);
            let shown: Vec<f64> =
                outline.points.iter().step_by(step).flat_map(|p| [p.x - fitted.centre.x, p.y - fitted.centre.y]).collect();
            let shape = match &fitted.cpoints {
                Some(curve) => Shape::CPoints(curve.clone()),
                None => Shape::Superformula(fitted.superformula),
            };
            Ok(Json(json!({
                "points": shown, "shape": Spec::from_shape(&shape), "code": code_of(&shape).ok(), "notes": outline.notes,
                "fit": {"m": fitted.m, "fold": fitted.fold, "n1": fitted.n[0], "n2": fitted.n[1], "n3": fitted.n[2], "b": fitted.b, "scale": fitted.scale,
                        "rotation_deg": fitted.rotation.to_degrees(), "centre": [fitted.centre.x, fitted.centre.y],
                        "relative_residual": fitted.relative_residual, "r_squared": fitted.r_squared, "outliers": fitted.outliers,
                        "cpoints": fitted.cpoints.as_ref().map(|c| c.cpoints().len()), "growth": fitted.spiral.map(|s| s.1),
                        "turns": fitted.spiral.map(|_| (fitted.angles[1] - fitted.angles[0]) / std::f64::consts::TAU),
                        "rose_k": fitted.rose.map(|k| k.to_string()),
                        "points": outline.points.len(), "seconds": start.elapsed().as_secs_f64()},
            })))
        })
        .await
}

/// At most `limit` of `points`, evenly spread over the input order.
fn every_kth(points: &[nalgebra::Point3<f64>], limit: usize) -> Vec<nalgebra::Point3<f64>> {
    let step = points.len().div_ceil(limit).max(1);
    points.iter().step_by(step).copied().collect()
}
