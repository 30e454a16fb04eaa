//! The fit JSON of DESIGN §2 (a contract): superquadrics with eps1, eps2, scale, rotation (3×3
//! rows), translation, inlier_ratio, residual.

use crate::IoError;
use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion};
use serde_json::{json, Value};
use supershape::{Pose, Superellipsoid};

/// One entry of `"superquadrics"`.
pub fn superquadric_json(s: &Superellipsoid, inlier_ratio: f64, residual: f64) -> Value {
    let r = s.pose().rotation.to_rotation_matrix();
    let rows: Vec<[f64; 3]> = (0..3).map(|i| [r[(i, 0)], r[(i, 1)], r[(i, 2)]]).collect();
    let t = s.pose().translation.vector;
    json!({"eps1": s.eps1(), "eps2": s.eps2(), "scale": s.scale(), "rotation": rows, "translation": [t.x, t.y, t.z],
           "inlier_ratio": inlier_ratio, "residual": residual})
}

/// The superquadrics of a fit JSON document. The rotation is re-orthonormalised (a JSON
/// round trip through decimal text can leave it 1e-16 off).
pub fn superquadrics_from_json(doc: &Value) -> Result<Vec<Superellipsoid>, IoError> {
    let bad = |r: String| IoError::malformed("fit JSON", r);
    let list = doc["superquadrics"].as_array().ok_or_else(|| bad("no \"superquadrics\" array".into()))?;
    list.iter()
        .enumerate()
        .map(|(i, e)| {
            let num = |v: &Value, what: &str| v.as_f64().ok_or_else(|| bad(format!("superquadric {i}: {what} is not a number")));
            let triple = |v: &Value, what: &str| -> Result<[f64; 3], IoError> {
                let a = v.as_array().filter(|a| a.len() == 3).ok_or_else(|| bad(format!("superquadric {i}: {what} needs 3 numbers")))?;
                Ok([num(&a[0], what)?, num(&a[1], what)?, num(&a[2], what)?])
            };
            let rows =
                e["rotation"].as_array().filter(|a| a.len() == 3).ok_or_else(|| bad(format!("superquadric {i}: rotation needs 3 rows")))?;
            let r: Vec<[f64; 3]> = rows.iter().map(|row| triple(row, "rotation row")).collect::<Result<_, _>>()?;
            let m = Matrix3::from_fn(|a, b| r[a][b]);
            let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&m));
            let t = triple(&e["translation"], "translation")?;
            let s = Superellipsoid::new(num(&e["eps1"], "eps1")?, num(&e["eps2"], "eps2")?, triple(&e["scale"], "scale")?)
                .and_then(|s| s.with_pose(Pose::from_parts(Translation3::new(t[0], t[1], t[2]), rotation)))
                .map_err(|err| bad(format!("superquadric {i}: {err}")))?;
            Ok(s)
        })
        .collect()
}
