//! `supershape._native`: the Rust library behind the `supershape` Python package.
//!
//! Every function takes numpy arrays (read in place when C-contiguous float64, which the
//! Python layer arranges) or JSON text of the documents of ARCHITECTURE.md §5 (shape
//! descriptions, scenes, fit documents), and releases the GIL while it works. The Python
//! package (`python/supershape/`) turns the JSON into dicts and result classes; users call that,
//! not this module.

use nalgebra::{Point3, Vector3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::prelude::*;
use rand::SeedableRng;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;
use supershape::code::{self, Decoded, Precision};
use supershape::fit::{FitMethod, FitOptions, Screening};
use supershape::implicit::Scene;
use supershape::mesh::isosurface::{mesh_field, IsosurfaceOptions, Resolution};
use supershape::mesh::{MeshOptions, TriMesh};
use supershape::spec::ShapeSpec;
use supershape::{Shape, Superellipsoid};
use supershape_abstract::{AbstractOptions, Method};
use supershape_batch::{Job, Reading};
use supershape_io::{IoError, MeshPoints};

/// A library error as the `ValueError` of one line the CLI would print.
fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(supershape::one_line(&e.to_string()))
}

/// A reader's error: `FileNotFoundError` / `OSError` for the file system, else `ValueError`.
fn read_error(path: &Path, e: IoError) -> PyErr {
    let message = supershape::said_of(&path.display().to_string(), &e.to_string());
    match e {
        IoError::Io(io) if io.kind() == std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(message),
        IoError::Io(_) => PyOSError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// The rows of an N×3 float64 array as points, without a copy.
fn points_of<'a>(array: &'a PyReadonlyArray2<'_, f64>) -> PyResult<&'a [Point3<f64>]> {
    let shape = array.shape();
    if shape[1] != 3 {
        return Err(PyValueError::new_err(format!("points must be an N×3 array, got N×{}", shape[1])));
    }
    let flat = array.as_slice().map_err(|_| PyValueError::new_err("points must be a C-contiguous float64 array"))?;
    Ok(bytemuck::cast_slice(flat))
}

/// Points as an N×3 float64 array.
fn points_array<'py>(py: Python<'py>, points: &[Point3<f64>]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = bytemuck::cast_slice(points).to_vec();
    flat.into_pyarray(py).reshape([points.len(), 3])
}

/// A mesh as (vertices N×3 float64, faces M×3 uint32, normals N×3 float64).
type MeshArrays<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<u32>>, Bound<'py, PyArray2<f64>>);

fn mesh_arrays<'py>(py: Python<'py>, mesh: &TriMesh) -> PyResult<MeshArrays<'py>> {
    let faces: Vec<u32> = mesh.triangles.iter().flatten().copied().collect();
    let normals: Vec<Point3<f64>> = mesh.normals.iter().map(|n| Point3::from(*n)).collect();
    Ok((points_array(py, &mesh.positions)?, faces.into_pyarray(py).reshape([mesh.triangles.len(), 3])?, points_array(py, &normals)?))
}

/// A shape from a description's JSON text or a code (`sq-…`).
fn shape_of(text: &str) -> PyResult<Shape> {
    let text = text.trim();
    if text.starts_with('{') {
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| value_error(format!("shape description: {e}")))?;
        ShapeSpec::from_json(&value).and_then(|s| s.to_shape()).map_err(value_error)
    } else {
        match code::decode_text(text).map_err(value_error)? {
            Decoded::Shape(shape) => Ok(shape),
            Decoded::Scene(_) => Err(PyValueError::new_err("a scene code is not one shape: use scene_mesh")),
        }
    }
}

fn superellipsoid_of(text: &str) -> PyResult<Superellipsoid> {
    match shape_of(text)? {
        Shape::Superellipsoid(s) => Ok(s),
        other => Err(PyValueError::new_err(format!("expected a superellipsoid, got a {}", other.kind().name()))),
    }
}

fn fit_options(method: &str, outlier_ratio: Option<f64>, screening: &str) -> PyResult<FitOptions> {
    let screening = match screening {
        "converged" => Screening::Converged,
        "quick" => Screening::Quick,
        other => return Err(value_error(format!("screening {other:?}: expected converged or quick"))),
    };
    let options =
        FitOptions { method: method.parse::<FitMethod>().map_err(value_error)?, outlier_ratio, screening, ..FitOptions::default() };
    options.check().map_err(value_error)?;
    Ok(options)
}

fn json_text(value: &impl serde::Serialize) -> String {
    serde_json::to_string(value).expect("documents serialise")
}

/// One fit, deformed when `deform` names a mode: (fit document JSON, per-point inlier
/// posterior).
fn fit_deformed_one(points: &[Point3<f64>], options: &FitOptions, deform: &str) -> Result<(String, Vec<f64>), String> {
    let mode = deform.parse::<supershape::fit::DeformMode>().map_err(|e| e.to_string())?;
    let start = Instant::now();
    let f = supershape::fit::fit_deformed(points, options, mode).map_err(|e| supershape::one_line(&e.to_string()))?;
    let doc = supershape_batch::deformed_fit_document(&f, options.method, points.len(), start.elapsed().as_secs_f64());
    Ok((json_text(&doc), f.inlier_posteriors))
}

/// One fit: (fit document JSON, per-point inlier posterior).
fn fit_one(points: &[Point3<f64>], options: &FitOptions) -> Result<(String, Vec<f64>), String> {
    let start = Instant::now();
    let f = supershape::fit::fit(points, options).map_err(|e| supershape::one_line(&e.to_string()))?;
    let doc = supershape_batch::fit_document(&f, options.method, points.len(), start.elapsed().as_secs_f64());
    Ok((json_text(&doc), f.inlier_posteriors))
}

/// Fits one superquadric; returns (fit document JSON, inlier posterior per point).
#[pyfunction]
#[pyo3(signature = (points, method = "ems", outlier_ratio = None, screening = "converged", deform = None, model = "superellipsoid"))]
fn fit<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    method: &str,
    outlier_ratio: Option<f64>,
    screening: &str,
    deform: Option<&str>,
    model: &str,
) -> PyResult<(String, Bound<'py, PyArray1<f64>>)> {
    let options = fit_options(method, outlier_ratio, screening)?;
    let model: supershape::fit::FitModel = model.parse().map_err(value_error)?;
    if deform.is_some() && model != supershape::fit::FitModel::Superellipsoid {
        return Err(PyValueError::new_err("deform fits a superellipsoid: it takes no model"));
    }
    let cloud = points_of(&points)?;
    let (doc, posterior) = py
        .detach(|| match (deform, model) {
            (Some(mode), _) => fit_deformed_one(cloud, &options, mode),
            (None, supershape::fit::FitModel::Superellipsoid) => fit_one(cloud, &options),
            (None, model) => supershape_batch::model_fit(cloud, &options, model)
                .map(|f| (f.document.to_string(), f.posterior))
                .map_err(|e| supershape::one_line(&e.to_string())),
        })
        .map_err(PyValueError::new_err)?;
    Ok((doc, posterior.into_pyarray(py)))
}

/// Per cloud of `fit_many`: (document JSON, posterior) or (None, None, the error).
type ManyFit<'py> = (Option<String>, Option<Bound<'py, PyArray1<f64>>>, Option<String>);

/// Fits every cloud in parallel (rayon); per cloud (document JSON, posterior) or the error text.
#[pyfunction]
#[pyo3(signature = (clouds, method = "ems", outlier_ratio = None, screening = "converged"))]
fn fit_many<'py>(
    py: Python<'py>,
    clouds: Vec<PyReadonlyArray2<'py, f64>>,
    method: &str,
    outlier_ratio: Option<f64>,
    screening: &str,
) -> PyResult<Vec<ManyFit<'py>>> {
    let options = fit_options(method, outlier_ratio, screening)?;
    let views = clouds.iter().map(points_of).collect::<PyResult<Vec<_>>>()?;
    let results: Vec<Result<(String, Vec<f64>), String>> = py.detach(|| views.par_iter().map(|c| fit_one(c, &options)).collect());
    Ok(results
        .into_iter()
        .map(|r| match r {
            Ok((doc, posterior)) => (Some(doc), Some(posterior.into_pyarray(py)), None),
            Err(e) => (None, None, Some(e)),
        })
        .collect())
}

fn abstract_options(
    method: Option<&str>,
    max_primitives: usize,
    tolerance: f64,
    resolution: usize,
    deform: bool,
) -> PyResult<AbstractOptions> {
    let options = AbstractOptions {
        method: method.map(str::parse::<Method>).transpose().map_err(value_error)?,
        max_primitives,
        tolerance,
        resolution,
        deform,
        ..AbstractOptions::default()
    };
    options.check().map_err(value_error)?;
    Ok(options)
}

/// Shape abstraction of a cloud (`faces` None) or a mesh; returns (fit document JSON with
/// per-point labels for a cloud, labels as int64 with −1 for unexplained points).
#[pyfunction]
#[pyo3(signature = (points, faces = None, method = None, max_primitives = 20, tolerance = 0.01, resolution = 100, deform = false))]
#[allow(clippy::too_many_arguments)] // a Python keyword signature
fn abstract_shape<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    faces: Option<PyReadonlyArray2<'py, u32>>,
    method: Option<&str>,
    max_primitives: usize,
    tolerance: f64,
    resolution: usize,
    deform: bool,
) -> PyResult<(String, Bound<'py, PyArray1<i64>>)> {
    let options = abstract_options(method, max_primitives, tolerance, resolution, deform)?;
    let cloud = points_of(&points)?;
    let triangles = match &faces {
        Some(f) if f.shape()[1] == 3 => {
            let flat = f.as_slice().map_err(|_| PyValueError::new_err("faces must be a C-contiguous uint32 array"))?;
            let triangles: Vec<[u32; 3]> = bytemuck::cast_slice(flat).to_vec();
            if let Some(bad) = triangles.iter().flatten().find(|&&i| i as usize >= cloud.len()) {
                return Err(PyValueError::new_err(format!("face index {bad} is out of range for {} vertices", cloud.len())));
            }
            Some(triangles)
        }
        Some(_) => return Err(PyValueError::new_err("faces must be an M×3 array")),
        None => None,
    };
    let quiet = |_: &str| {};
    let (doc, labels) = py
        .detach(|| {
            let start = Instant::now();
            match triangles {
                None => {
                    let result = supershape_abstract::abstract_points(cloud, &options, &quiet)?;
                    let doc = supershape_batch::abstraction_document(&result, cloud, start.elapsed().as_secs_f64(), false)?;
                    Ok::<_, supershape::Error>((doc, result.labels))
                }
                Some(triangles) => {
                    let mesh = TriMesh::from_faces(cloud.to_vec(), triangles);
                    let result = supershape_abstract::abstract_mesh(&mesh, &options, &quiet)?;
                    let mut doc = supershape_batch::abstraction_document(&result, &[], start.elapsed().as_secs_f64(), false)?;
                    doc.points = cloud.len();
                    doc.input_kind = Some("mesh".into());
                    Ok((doc, Vec::new()))
                }
            }
        })
        .map_err(value_error)?;
    let labels: Vec<i64> = labels.iter().map(|l| l.map_or(-1, |k| k as i64)).collect();
    Ok((json_text(&doc), labels.into_pyarray(py)))
}

/// A watertight mesh of a solid (description JSON or code): (vertices, faces, normals).
#[pyfunction]
#[pyo3(signature = (shape, resolution = 64))]
fn mesh<'py>(py: Python<'py>, shape: &str, resolution: usize) -> PyResult<MeshArrays<'py>> {
    let shape = shape_of(shape)?;
    let solid = shape.solid().ok_or_else(|| PyValueError::new_err(format!("a {} is a curve: use outline()", shape.kind().name())))?;
    let mesh = py.detach(|| solid.mesh(&MeshOptions::with_resolution(resolution))).map_err(value_error)?;
    mesh_arrays(py, &mesh)
}

/// `count` points along a curve (description JSON or code), evenly spaced by arc length: N×2.
#[pyfunction]
#[pyo3(signature = (shape, count = 512))]
fn outline<'py>(py: Python<'py>, shape: &str, count: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let shape = shape_of(shape)?;
    let curve = shape.curve().ok_or_else(|| PyValueError::new_err(format!("a {} is a solid: use mesh()", shape.kind().name())))?;
    if count < 3 {
        return Err(PyValueError::new_err("count must be at least 3"));
    }
    let flat: Vec<f64> = curve
        .even_parameters(count)
        .into_iter()
        .flat_map(|t| {
            let p = curve.point(t);
            [p.x, p.y]
        })
        .collect();
    flat.into_pyarray(py).reshape([count, 2])
}

/// A CSG scene (scene JSON, or a scene or solid code) meshed by the isosurface mesher.
#[pyfunction]
#[pyo3(signature = (scene, resolution = 100))]
fn scene_mesh<'py>(py: Python<'py>, scene: &str, resolution: usize) -> PyResult<MeshArrays<'py>> {
    let scene = scene.trim();
    let root = if scene.starts_with('{') {
        serde_json::from_str::<Scene>(scene).map_err(|e| value_error(format!("scene: {e}")))?.root
    } else {
        match code::decode_text(scene).map_err(value_error)? {
            Decoded::Scene(root) => root,
            Decoded::Shape(shape) if shape.solid().is_some() => supershape::implicit::SceneNode::Shape(
                supershape::implicit::SceneShape::from_shape(&shape, supershape::implicit::Solidify::Solid, &supershape::Pose::identity()),
            ),
            Decoded::Shape(shape) => {
                return Err(PyValueError::new_err(format!("a {} code is a 2D curve, not a scene", shape.kind().name())))
            }
        }
    };
    let mesh = py
        .detach(|| {
            let csg = root.to_csg()?;
            mesh_field(&csg, &IsosurfaceOptions { resolution: Resolution::Cells(resolution), ..IsosurfaceOptions::cells(2) })
        })
        .map_err(value_error)?;
    mesh_arrays(py, &mesh)
}

/// Every measure of a shape, as the measure JSON (ARCHITECTURE.md §5).
#[pyfunction]
#[pyo3(signature = (shape, rel_tol = 1e-10))]
fn measure(py: Python<'_>, shape: &str, rel_tol: f64) -> PyResult<String> {
    let shape = shape_of(shape)?;
    let report = py.detach(|| supershape::measure::report(&shape, rel_tol)).map_err(value_error)?;
    Ok(json_text(&report))
}

/// The canonical description of a shape (JSON), from a description or a code.
#[pyfunction]
fn describe(shape: &str) -> PyResult<String> {
    Ok(json_text(&ShapeSpec::from_shape(&shape_of(shape)?)))
}

fn precision_of(name: &str) -> PyResult<Precision> {
    match name {
        "auto" => Ok(Precision::Auto),
        "compact" => Ok(Precision::Compact),
        "precise" => Ok(Precision::Precise),
        other => Err(value_error(format!("precision {other:?}: expected auto, compact or precise"))),
    }
}

/// The code text of a shape (description JSON) or of a scene (scene JSON with a `root`).
#[pyfunction]
#[pyo3(signature = (shape, precision = "auto"))]
fn encode(shape: &str, precision: &str) -> PyResult<String> {
    let precision = precision_of(precision)?;
    let value: serde_json::Value = serde_json::from_str(shape).map_err(|e| value_error(format!("shape description: {e}")))?;
    let bytes = if value.get("root").is_some() {
        let scene: Scene = serde_json::from_value(value).map_err(|e| value_error(format!("scene: {e}")))?;
        code::encode_scene(&scene.root, precision)
    } else {
        ShapeSpec::from_json(&value).and_then(|s| s.to_shape()).and_then(|s| code::encode(&s, precision))
    };
    bytes.and_then(|b| code::to_text(&b)).map_err(value_error)
}

/// What a code holds: `{"shape": description}` or `{"scene": {"root": …}}` (JSON).
#[pyfunction]
fn decode(text: &str) -> PyResult<String> {
    Ok(match code::decode_text(text).map_err(value_error)? {
        Decoded::Shape(shape) => json_text(&serde_json::json!({ "shape": ShapeSpec::from_shape(&shape) })),
        Decoded::Scene(root) => json_text(&serde_json::json!({ "scene": Scene { name: None, root } })),
    })
}

/// `count` area-uniform random points on a solid's surface (seeded): N×3.
#[pyfunction]
#[pyo3(signature = (shape, count, seed = 0))]
fn sample<'py>(py: Python<'py>, shape: &str, count: usize, seed: u64) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let shape = shape_of(shape)?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let points = py
        .detach(|| match &shape {
            Shape::Superellipsoid(s) => supershape::sample::random_surface_samples(s, count, &mut rng),
            other => {
                let solid = other
                    .solid()
                    .ok_or_else(|| supershape::Error::InvalidInput(format!("a {} is a curve: use outline()", other.kind().name())))?;
                supershape::sample::mesh_surface_samples(&solid.mesh(&MeshOptions::with_resolution(128))?, count, &mut rng)
            }
        })
        .map_err(value_error)?;
    points_array(py, &points)
}

/// A synthetic cloud: (points, truth JSON, per-point outlier flags).
type SynthCloud<'py> = (Bound<'py, PyArray2<f64>>, String, Bound<'py, PyArray1<bool>>);

/// Cloud `index` of a `synth` recipe with its truth: (points, truth as a fit-document entry
/// JSON, is_outlier).
#[pyfunction]
#[pyo3(signature = (set, index = 0, points = 1000, seed = 0))]
fn synth<'py>(py: Python<'py>, set: &str, index: u64, points: usize, seed: u64) -> PyResult<SynthCloud<'py>> {
    let set = supershape::sample::synth::SynthSet::from_name(set).map_err(value_error)?;
    let cloud = py.detach(|| supershape::sample::synth::synthesize(set, seed, index, points)).map_err(value_error)?;
    let truth = json_text(&supershape_io::SuperquadricEntry::new(&cloud.truth, 1.0, 0.0));
    Ok((points_array(py, &cloud.points)?, truth, cloud.is_outlier.into_pyarray(py)))
}

/// The points of a cloud or mesh file (PLY, PCD, XYZ/CSV/TXT/PTS, OBJ/STL/OFF): N×3.
#[pyfunction]
#[pyo3(signature = (path, max_points = None, sample = None, vertices = false))]
fn read_points<'py>(
    py: Python<'py>,
    path: PathBuf,
    max_points: Option<usize>,
    sample: Option<usize>,
    vertices: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let mesh_points = MeshPoints::from_options(sample, vertices).map_err(|e| read_error(&path, e))?;
    let points = py.detach(|| supershape_io::read_points_at_most(&path, mesh_points, max_points)).map_err(|e| read_error(&path, e))?;
    points_array(py, &points)
}

/// Writes points (format by extension: .ply, .pcd, .xyz, .txt, .csv).
#[pyfunction]
#[pyo3(signature = (path, points, ascii = false))]
fn write_points(py: Python<'_>, path: PathBuf, points: PyReadonlyArray2<'_, f64>, ascii: bool) -> PyResult<()> {
    let cloud = points_of(&points)?;
    py.detach(|| supershape_io::write_points(&path, cloud, ascii)).map_err(|e| read_error(&path, e))
}

/// Writes a mesh (format by extension: .obj, .stl, .ply, .glb).
#[pyfunction]
#[pyo3(signature = (path, vertices, faces, ascii = false))]
fn write_mesh(
    py: Python<'_>,
    path: PathBuf,
    vertices: PyReadonlyArray2<'_, f64>,
    faces: PyReadonlyArray2<'_, u32>,
    ascii: bool,
) -> PyResult<()> {
    let positions = points_of(&vertices)?.to_vec();
    if faces.shape()[1] != 3 {
        return Err(PyValueError::new_err("faces must be an M×3 array"));
    }
    let flat = faces.as_slice().map_err(|_| PyValueError::new_err("faces must be a C-contiguous uint32 array"))?;
    let triangles: Vec<[u32; 3]> = bytemuck::cast_slice(flat).to_vec();
    if let Some(bad) = triangles.iter().flatten().find(|&&i| i as usize >= positions.len()) {
        return Err(PyValueError::new_err(format!("face index {bad} is out of range for {} vertices", positions.len())));
    }
    let mesh = TriMesh::from_faces(positions, triangles);
    py.detach(|| supershape_io::save_mesh(&path, &mesh, ascii)).map_err(|e| read_error(&path, e))
}

/// Signed distance, closest points, normal and certificate of two convex superellipsoids (JSON).
#[pyfunction]
fn proximity(py: Python<'_>, a: &str, b: &str) -> PyResult<String> {
    let (a, b) = (superellipsoid_of(a)?, superellipsoid_of(b)?);
    let p = py.detach(|| supershape_query::proximity(&a, &b)).map_err(value_error)?;
    Ok(json_text(&serde_json::json!({
        "distance": p.distance, "intersecting": p.intersecting,
        "point_a": [p.point_a.x, p.point_a.y, p.point_a.z], "point_b": [p.point_b.x, p.point_b.y, p.point_b.z],
        "normal": [p.normal.x, p.normal.y, p.normal.z], "certificate": p.certificate,
    })))
}

/// The first time in [0, max_time] at which A and B, translating, touch (None if never).
#[pyfunction]
fn time_of_impact(py: Python<'_>, a: &str, velocity_a: [f64; 3], b: &str, velocity_b: [f64; 3], max_time: f64) -> PyResult<Option<f64>> {
    let (a, b) = (superellipsoid_of(a)?, superellipsoid_of(b)?);
    py.detach(|| supershape_query::time_of_impact(&a, Vector3::from(velocity_a), &b, Vector3::from(velocity_b), max_time))
        .map_err(value_error)
}

/// Optimises a shape's parameters: `vary` as `NAME=LO..HI`, constraints as `MEASURE<=V` etc.
/// Returns the optimum (JSON, with the optimal shape's description under `shape`).
#[pyfunction]
#[allow(clippy::too_many_arguments)] // a Python keyword signature
#[pyo3(signature = (shape, vary, objective, maximize = false, subject_to = Vec::new(), starts = 4, seed = 0))]
fn optimize(
    py: Python<'_>,
    shape: &str,
    vary: Vec<String>,
    objective: String,
    maximize: bool,
    subject_to: Vec<String>,
    starts: usize,
    seed: u64,
) -> PyResult<String> {
    use supershape_optimize::{Constraint, Goal, Problem, ShapeMeasures, Variable};
    let base = ShapeSpec::from_shape(&shape_of(shape)?);
    let vary = vary.iter().map(|v| Variable::parse(v)).collect::<Result<Vec<_>, _>>().map_err(value_error)?;
    let constraints = subject_to.iter().map(|c| Constraint::parse(c)).collect::<Result<Vec<_>, _>>().map_err(value_error)?;
    let measures = ShapeMeasures::default();
    let goal = if maximize { Goal::Maximize } else { Goal::Minimize };
    let problem = Problem { base, vary, objective, goal, constraints, measures: &measures, starts, seed };
    let optimum = py.detach(|| problem.solve()).map_err(value_error)?;
    let mut value = serde_json::to_value(&optimum).expect("an optimum serialises");
    value["shape"] = serde_json::to_value(&optimum.spec).expect("a description serialises");
    Ok(value.to_string())
}

/// A dataset job from its JSON: `{"kind": "fit", "method", "outlier_ratio", "sample", "vertices",
/// "max_points", "deform" (a mode)}` or `{"kind": "abstract", "method", "max_primitives",
/// "tolerance", "resolution", "labels", "max_points", "deform" (true or false)}` (every key but `kind` optional).
fn job_of(text: &str) -> PyResult<Job> {
    #[derive(serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct JobSpec {
        kind: String,
        method: Option<String>,
        outlier_ratio: Option<f64>,
        screening: Option<String>,
        sample: Option<usize>,
        #[serde(default)]
        vertices: bool,
        max_points: Option<usize>,
        max_primitives: Option<usize>,
        tolerance: Option<f64>,
        resolution: Option<usize>,
        labels: Option<bool>,
        deform: Option<DeformSpec>,
    }
    /// `"deform"`: a mode for a fit job, a flag for an abstraction.
    #[derive(serde::Deserialize)]
    #[serde(untagged)]
    enum DeformSpec {
        Flag(bool),
        Mode(String),
    }
    let spec: JobSpec = serde_json::from_str(text).map_err(|e| value_error(format!("job: {e}")))?;
    match spec.kind.as_str() {
        "fit" => Ok(Job::Fit {
            options: fit_options(
                spec.method.as_deref().unwrap_or("ems"),
                spec.outlier_ratio,
                spec.screening.as_deref().unwrap_or("converged"),
            )?,
            reading: Reading {
                mesh_points: MeshPoints::from_options(spec.sample, spec.vertices).map_err(value_error)?,
                max_points: spec.max_points,
            },
            deform: match spec.deform {
                None => None,
                Some(DeformSpec::Mode(mode)) => Some(mode.parse().map_err(value_error)?),
                Some(DeformSpec::Flag(_)) => return Err(value_error("job: a fit's deform is a mode: taper, bend, both or auto")),
            },
        }),
        "abstract" => {
            let d = AbstractOptions::default();
            Ok(Job::Abstract {
                options: abstract_options(
                    spec.method.as_deref(),
                    spec.max_primitives.unwrap_or(d.max_primitives),
                    spec.tolerance.unwrap_or(d.tolerance),
                    spec.resolution.unwrap_or(d.resolution),
                    match spec.deform {
                        None => d.deform,
                        Some(DeformSpec::Flag(on)) => on,
                        Some(DeformSpec::Mode(_)) => return Err(value_error("job: an abstraction's deform is true or false")),
                    },
                )?,
                max_points: spec.max_points,
                labels: spec.labels.unwrap_or(false),
            })
        }
        other => Err(value_error(format!("job kind {other:?}: expected fit or abstract"))),
    }
}

/// Runs a job on each path (in parallel on `threads` threads, default all cores) and returns
/// one results line (JSON) per path, in order; an input's failure is its line's `error`. What
/// a Ray task calls, with the CPUs the task holds, so tasks do not oversubscribe a node.
#[pyfunction]
#[pyo3(signature = (paths, job, threads = None))]
fn process_inputs(py: Python<'_>, paths: Vec<PathBuf>, job: &str, threads: Option<usize>) -> PyResult<Vec<String>> {
    let job = job_of(job)?;
    let work = || paths.par_iter().map(|p| json_text(&job.entry(p))).collect();
    match threads {
        None => Ok(py.detach(work)),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(n.max(1)).build().map_err(|e| PyOSError::new_err(e.to_string()))?;
            Ok(py.detach(|| pool.install(work)))
        }
    }
}

/// Runs a job over inputs on this machine (rayon), appending to `out` and skipping inputs it
/// already holds; returns the summary (JSON). `progress` draws a bar on stderr.
#[pyfunction]
#[pyo3(signature = (inputs, out, job, progress = false))]
fn run_dataset(py: Python<'_>, inputs: Vec<PathBuf>, out: PathBuf, job: &str, progress: bool) -> PyResult<String> {
    let job = job_of(job)?;
    let summary = py.detach(|| {
        let bar = if progress { indicatif::ProgressBar::new(inputs.len() as u64) } else { indicatif::ProgressBar::hidden() };
        let summary = supershape_batch::run(&inputs, &job, &out, &|_| bar.inc(1));
        bar.finish_and_clear();
        summary
    });
    Ok(json_text(&summary.map_err(value_error)?))
}

/// The inputs a results file already holds.
#[pyfunction]
fn finished_inputs(out: PathBuf) -> PyResult<Vec<String>> {
    let mut done = path_texts(supershape_batch::finished_inputs(&out).map_err(value_error)?);
    done.sort();
    Ok(done)
}

/// Paths as Python `str` (what the results lines hold), not `pathlib.Path`.
fn path_texts(paths: impl IntoIterator<Item = PathBuf>) -> Vec<String> {
    paths.into_iter().map(|p| p.to_string_lossy().into_owned()).collect()
}

/// Every input file under a folder, at any depth, sorted.
#[pyfunction]
fn inputs_in_tree(dir: PathBuf) -> PyResult<Vec<String>> {
    Ok(path_texts(supershape_batch::inputs_in_tree(&dir).map_err(value_error)?))
}

/// The inputs a manifest names (relative to its folder).
#[pyfunction]
fn read_manifest(path: PathBuf) -> PyResult<Vec<String>> {
    Ok(path_texts(supershape_batch::read_manifest(&path).map_err(value_error)?))
}

/// The canonical ZYX Euler angles (degrees, ARCHITECTURE.md §4) of a rotation matrix (rows).
#[pyfunction]
fn euler_zyx_deg(rows: [[f64; 3]; 3]) -> PyResult<[f64; 3]> {
    let rotation = supershape::spec::rotation_from_rows(&rows).map_err(value_error)?;
    Ok(supershape::spec::euler_zyx_deg(&rotation))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(fit_many, m)?)?;
    m.add_function(wrap_pyfunction!(abstract_shape, m)?)?;
    m.add_function(wrap_pyfunction!(mesh, m)?)?;
    m.add_function(wrap_pyfunction!(outline, m)?)?;
    m.add_function(wrap_pyfunction!(scene_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(measure, m)?)?;
    m.add_function(wrap_pyfunction!(describe, m)?)?;
    m.add_function(wrap_pyfunction!(encode, m)?)?;
    m.add_function(wrap_pyfunction!(decode, m)?)?;
    m.add_function(wrap_pyfunction!(sample, m)?)?;
    m.add_function(wrap_pyfunction!(synth, m)?)?;
    m.add_function(wrap_pyfunction!(read_points, m)?)?;
    m.add_function(wrap_pyfunction!(write_points, m)?)?;
    m.add_function(wrap_pyfunction!(write_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(proximity, m)?)?;
    m.add_function(wrap_pyfunction!(time_of_impact, m)?)?;
    m.add_function(wrap_pyfunction!(optimize, m)?)?;
    m.add_function(wrap_pyfunction!(process_inputs, m)?)?;
    m.add_function(wrap_pyfunction!(run_dataset, m)?)?;
    m.add_function(wrap_pyfunction!(finished_inputs, m)?)?;
    m.add_function(wrap_pyfunction!(inputs_in_tree, m)?)?;
    m.add_function(wrap_pyfunction!(read_manifest, m)?)?;
    m.add_function(wrap_pyfunction!(euler_zyx_deg, m)?)?;
    Ok(())
}
