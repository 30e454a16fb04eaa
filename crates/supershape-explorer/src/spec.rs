//! [`Spec`]: a shape as the page edits it — its kind and every parameter in one flat JSON object
//! under the DESIGN §2 names — and the [`schema`] of each kind the page builds its controls from.
//!
//! ```json
//! {"kind": "superformula", "m": "7/6", "m2": null, "n1": 0.3, "n2": 0.3, "n3": 0.3, "a": 1, "b": 1, …}
//! {"kind": "superellipsoid", "eps1": 0.5, "eps2": 1.5, "scale": [1, 2, 3], "translation": [0, 0, 0], "euler_zyx_deg": [0, 0, 0]}
//! {"kind": "supershape3d", "r1": {"m": "6", "n1": 1, "n2": 7, "n3": 8, "a": 1, "b": 1}, "r2": {…}, "torus": null, "twist": 0, …}
//! ```
//!
//! Symmetry numbers are text (`"6"`, `"7/6"`, `"3.14159"`; a JSON number is accepted too), an
//! absent optional parameter is `null`, and a parameter left out takes its default. Unknown keys
//! and values of the wrong type are errors, so a typo never silently does nothing.

use crate::ExplorerError;
use nalgebra::{Translation3, UnitQuaternion};
use serde_json::{json, Map, Value};
use std::sync::OnceLock;
use supershape::curve::{Modulation, SuperformulaParams, Symmetry};
use supershape::solid::{Supershape3d, Supershape3dKind};
use supershape::{Pose, Shape, Superellipse, Superellipsoid, Superformula, Supertoroid};

/// What values a parameter takes. `min`/`max` bound the page's slider, not the parameter: the
/// library validates the true domain, and a typed value may go beyond the slider.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ParamType {
    /// A real; `log`: the slider (and a variation) moves it by factors rather than steps.
    Number {
        /// Slider minimum.
        min: f64,
        /// Slider maximum.
        max: f64,
        /// Multiplicative scale.
        log: bool,
    },
    /// A symmetry number: integer, `p/q` or decimal.
    Symmetry,
    /// One word out of `choices`.
    Choice {
        /// The allowed words.
        choices: &'static [&'static str],
    },
    /// Three reals, each on the slider range.
    Vec3 {
        /// Slider minimum.
        min: f64,
        /// Slider maximum.
        max: f64,
        /// Multiplicative scale.
        log: bool,
    },
    /// A superformula factor of a 3D supershape: an object with the [`FACTOR`] parameters.
    Factor,
}

/// One parameter of a kind.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Param {
    /// The DESIGN §2 name, the JSON key.
    pub name: &'static str,
    /// One line for the page.
    pub help: &'static str,
    /// Its values.
    #[serde(flatten)]
    pub ty: ParamType,
    /// The default (`null`: absent).
    pub default: Value,
    /// May be `null`.
    pub optional: bool,
    /// Variations may change it (not the pose: a moved copy is not a new shape).
    pub vary: bool,
}

/// The parameters of one kind.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct KindSchema {
    /// The DESIGN §2 kind name.
    pub kind: &'static str,
    /// 2D curves are drawn flat and exported as SVG; solids are meshed.
    pub dimension: u8,
    /// Its parameters, in display order.
    pub params: Vec<Param>,
}

const POSITIVE: ParamType = ParamType::Number { min: 0.05, max: 5.0, log: true };
const EXPONENT: ParamType = ParamType::Number { min: 0.05, max: 40.0, log: true };
const PHASE: ParamType = ParamType::Number { min: -std::f64::consts::PI, max: std::f64::consts::PI, log: false };
const EPS: ParamType = ParamType::Number { min: 0.02, max: 4.0, log: true };

fn param(name: &'static str, help: &'static str, ty: ParamType, default: Value) -> Param {
    Param { name, help, ty, default, optional: false, vary: true }
}

fn optional(mut p: Param) -> Param {
    p.optional = true;
    p
}

fn fixed(mut p: Param) -> Param {
    p.vary = false;
    p
}

fn pose_params() -> [Param; 2] {
    [
        fixed(param("translation", "t in p_world = R·p + t", ParamType::Vec3 { min: -5.0, max: 5.0, log: false }, json!([0, 0, 0]))),
        fixed(param(
            "euler_zyx_deg",
            "rotation as ZYX Euler angles [z, y, x], degrees (R = Rz·Ry·Rx)",
            ParamType::Vec3 { min: -180.0, max: 180.0, log: false },
            json!([0, 0, 0]),
        )),
    ]
}

/// The parameters of a 3D supershape factor `m,n1,n2,n3,a,b`.
pub fn factor_params() -> &'static [Param] {
    static FACTOR: OnceLock<Vec<Param>> = OnceLock::new();
    FACTOR.get_or_init(|| {
        vec![
            param("m", "symmetry: integer, p/q or decimal", ParamType::Symmetry, json!("6")),
            param("n1", "overall exponent", EXPONENT, json!(1)),
            param("n2", "exponent of the cosine term", EXPONENT, json!(7)),
            param("n3", "exponent of the sine term", EXPONENT, json!(8)),
            param("a", "scale of the cosine term", POSITIVE, json!(1)),
            param("b", "scale of the sine term", POSITIVE, json!(1)),
        ]
    })
}

/// Every kind's schema (the five DESIGN §2 kinds; sweeps have no code, so the explorer leaves
/// them to the CLI).
pub fn schema() -> &'static [KindSchema] {
    static SCHEMA: OnceLock<Vec<KindSchema>> = OnceLock::new();
    SCHEMA.get_or_init(|| {
        let mut superformula = vec![
            param("m", "symmetry m1 (and m2 unless set): integer, p/q or decimal", ParamType::Symmetry, json!("6")),
            optional(param("m2", "symmetry of the sine term, when it differs", ParamType::Symmetry, Value::Null)),
        ];
        superformula.extend(factor_params()[1..].iter().cloned());
        superformula.extend([
            param("alpha", "phase of the cosine term, radians", PHASE, json!(0)),
            param("beta", "phase of the sine term, radians", PHASE, json!(0)),
            fixed(param(
                "modulation",
                "factor on r: rhodonea cos(kφ), Archimedean 1 + g·φ/2π, logarithmic exp(g·φ/2π)",
                ParamType::Choice { choices: &["none", "rhodonea", "archimedean", "logarithmic"] },
                json!("none"),
            )),
            param("k", "rhodonea petal number", ParamType::Symmetry, json!("2")),
            param("growth", "spiral growth g per turn", ParamType::Number { min: -2.0, max: 2.0, log: false }, json!(0.5)),
            fixed(optional(param(
                "turns",
                "turns of φ (default: the closing period; needed for irrational m and spirals)",
                ParamType::Number { min: 0.5, max: 50.0, log: true },
                Value::Null,
            ))),
        ]);
        let superellipsoid = |extra: Option<Param>| {
            let mut p = vec![
                param("eps1", "north–south exponent ε1", EPS, json!(1)),
                param("eps2", "east–west exponent ε2", EPS, json!(1)),
                param("scale", "semi-axes [a1, a2, a3]", ParamType::Vec3 { min: 0.1, max: 5.0, log: true }, json!([1, 1, 1])),
            ];
            p.extend(extra);
            p.extend(pose_params());
            p
        };
        let mut supershape3d = vec![
            param("r1", "cross-section superformula (longitude θ)", ParamType::Factor, factor_default(&json!({}))),
            param(
                "r2",
                "profile superformula (latitude φ)",
                ParamType::Factor,
                factor_default(&json!({"m": "4", "n1": 12, "n2": 15, "n3": 15})),
            ),
            optional(param(
                "torus",
                "toroidal product with this major radius",
                ParamType::Number { min: 0.5, max: 5.0, log: true },
                Value::Null,
            )),
            param("twist", "cross-section rotation per radian", ParamType::Number { min: -2.0, max: 2.0, log: false }, json!(0)),
        ];
        supershape3d.extend(pose_params());
        vec![
            KindSchema {
                kind: "superellipse",
                dimension: 2,
                params: vec![
                    param("a", "semi-axis along x", POSITIVE, json!(1)),
                    param("b", "semi-axis along y", POSITIVE, json!(1)),
                    param("n", "exponent: |x/a|^n + |y/b|^n = 1", EXPONENT, json!(2.5)),
                    optional(param("ny", "separate exponent of the y term", EXPONENT, Value::Null)),
                ],
            },
            KindSchema { kind: "superformula", dimension: 2, params: superformula },
            KindSchema { kind: "superellipsoid", dimension: 3, params: superellipsoid(None) },
            KindSchema {
                kind: "supertoroid",
                dimension: 3,
                params: superellipsoid(Some(param(
                    "a4",
                    "ring offset a4 (> 1)",
                    ParamType::Number { min: 1.05, max: 6.0, log: true },
                    json!(2),
                ))),
            },
            KindSchema { kind: "supershape3d", dimension: 3, params: supershape3d },
        ]
    })
}

fn factor_default(over: &Value) -> Value {
    let mut m: Map<String, Value> = factor_params().iter().map(|p| (p.name.to_string(), p.default.clone())).collect();
    if let Value::Object(o) = over {
        m.extend(o.clone());
    }
    Value::Object(m)
}

/// The schema of `kind`.
pub fn kind_schema(kind: &str) -> Result<&'static KindSchema, ExplorerError> {
    schema().iter().find(|k| k.kind == kind).ok_or_else(|| {
        ExplorerError::bad(format!(
            "unknown kind {kind:?}: expected superellipse, superformula, superellipsoid, supertoroid or supershape3d"
        ))
    })
}

/// A shape as the page holds it: kind plus every parameter (defaults filled in), checked
/// against the schema. Serialises flat: `{"kind": …, "<param>": …}`.
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    schema: &'static KindSchema,
    values: Map<String, Value>,
}

impl serde::Serialize for Spec {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut all = Map::new();
        all.insert("kind".into(), json!(self.schema.kind));
        all.extend(self.values.clone());
        all.serialize(serializer)
    }
}

impl Spec {
    /// Parses and checks a JSON object (see the module docs).
    pub fn parse(value: &Value) -> Result<Spec, ExplorerError> {
        let object = value.as_object().ok_or_else(|| ExplorerError::bad("a shape must be a JSON object with a \"kind\""))?;
        let kind = object.get("kind").and_then(Value::as_str).ok_or_else(|| ExplorerError::bad("the shape has no \"kind\" (text)"))?;
        let schema = kind_schema(kind)?;
        let values = check_object(object, &schema.params, kind, &["kind"])?;
        Ok(Spec { schema, values })
    }

    /// The default shape of a kind.
    pub fn default_of(kind: &str) -> Result<Spec, ExplorerError> {
        Spec::parse(&json!({ "kind": kind }))
    }

    /// The kind's schema.
    pub fn schema(&self) -> &'static KindSchema {
        self.schema
    }

    /// The value of parameter `name` (every schema parameter has one).
    pub fn get(&self, name: &str) -> &Value {
        &self.values[name]
    }

    /// Replaces a parameter's value, re-checking it.
    pub fn set(&mut self, name: &str, value: Value) -> Result<(), ExplorerError> {
        let mut object = self.values.clone();
        object.insert(name.to_string(), value);
        self.values = check_object(&object, &self.schema.params, self.schema.kind, &[])?;
        Ok(())
    }

    fn number(&self, name: &str) -> f64 {
        number_in(&self.values, name)
    }

    fn optional_number(&self, name: &str) -> Option<f64> {
        self.values[name].as_f64()
    }

    fn vec3(&self, name: &str) -> [f64; 3] {
        vec3_in(&self.values, name)
    }

    fn symmetry(&self, name: &str) -> Result<Option<Symmetry>, ExplorerError> {
        symmetry_in(&self.values, name)
    }

    fn pose(&self) -> Pose {
        let t = self.vec3("translation");
        let [z, y, x] = self.vec3("euler_zyx_deg").map(f64::to_radians);
        // nalgebra's (roll, pitch, yaw) is R = Rz(yaw)·Ry(pitch)·Rx(roll): ZYX intrinsic.
        Pose::from_parts(Translation3::new(t[0], t[1], t[2]), UnitQuaternion::from_euler_angles(x, y, z))
    }

    /// The library shape (every parameter validated by the library).
    pub fn to_shape(&self) -> Result<Shape, ExplorerError> {
        Ok(match self.schema.kind {
            "superellipse" => {
                let n = self.number("n");
                Shape::Superellipse(Superellipse::with_exponents(
                    self.number("a"),
                    self.number("b"),
                    n,
                    self.optional_number("ny").unwrap_or(n),
                )?)
            }
            "superformula" => Shape::Superformula(Superformula::new(self.superformula_params()?)?),
            "superellipsoid" => Shape::Superellipsoid(
                Superellipsoid::new(self.number("eps1"), self.number("eps2"), self.vec3("scale"))?.with_pose(self.pose())?,
            ),
            "supertoroid" => Shape::Supertoroid(
                Supertoroid::new(self.number("eps1"), self.number("eps2"), self.vec3("scale"), self.number("a4"))?
                    .with_pose(self.pose())?,
            ),
            _ => {
                let factor = |name: &str| -> Result<Superformula, ExplorerError> {
                    let f = self.values[name].as_object().expect("checked: a factor object");
                    let m = symmetry_in(f, "m")?.expect("m is not optional");
                    let mut p = SuperformulaParams::new(m, number_in(f, "n1"), number_in(f, "n2"), number_in(f, "n3"));
                    (p.a, p.b) = (number_in(f, "a"), number_in(f, "b"));
                    Superformula::new(p).map_err(|e| ExplorerError::bad(format!("{name}: {e}")))
                };
                let (r1, r2) = (factor("r1")?, factor("r2")?);
                let s = match self.optional_number("torus") {
                    Some(radius) => Supershape3d::toroidal(r1, r2, radius)?,
                    None => Supershape3d::spherical(r1, r2)?,
                };
                Shape::Supershape3d(s.with_twist(self.number("twist"))?.with_pose(self.pose())?)
            }
        })
    }

    fn superformula_params(&self) -> Result<SuperformulaParams, ExplorerError> {
        let m1 = self.symmetry("m")?.expect("m is not optional");
        let mut p = SuperformulaParams::new(m1, self.number("n1"), self.number("n2"), self.number("n3"));
        p.m2 = self.symmetry("m2")?.unwrap_or(m1);
        (p.a, p.b, p.alpha, p.beta) = (self.number("a"), self.number("b"), self.number("alpha"), self.number("beta"));
        p.modulation = match self.values["modulation"].as_str() {
            Some("rhodonea") => Modulation::Rhodonea { k: self.symmetry("k")?.expect("k is not optional") },
            Some("archimedean") => Modulation::Archimedean { growth: self.number("growth") },
            Some("logarithmic") => Modulation::Logarithmic { growth: self.number("growth") },
            _ => Modulation::None,
        };
        p.turns = self.optional_number("turns");
        Ok(p)
    }

    /// The spec of a library shape (a decoded code, a fit). Shapes the page cannot make — a
    /// constant modulation, 3D factors with m1 ≠ m2, phases or modulation — are errors.
    pub fn from_shape(shape: &Shape) -> Result<Spec, ExplorerError> {
        let mut spec = Spec::default_of(shape.kind())?;
        let v = &mut spec.values;
        let mut put = |name: &str, value: Value| {
            v.insert(name.to_string(), value);
        };
        match shape {
            Shape::Superellipse(e) => {
                put("a", json!(e.a()));
                put("b", json!(e.b()));
                put("n", json!(e.nx()));
                put("ny", if e.ny() != e.nx() { json!(e.ny()) } else { Value::Null });
            }
            Shape::Superformula(f) => {
                let p = f.params();
                put("m", json!(p.m1.to_string()));
                put("m2", if p.m2 != p.m1 { json!(p.m2.to_string()) } else { Value::Null });
                for (name, x) in [("n1", p.n1), ("n2", p.n2), ("n3", p.n3), ("a", p.a), ("b", p.b), ("alpha", p.alpha), ("beta", p.beta)] {
                    put(name, json!(x));
                }
                match p.modulation {
                    Modulation::None => {}
                    Modulation::Rhodonea { k } => {
                        put("modulation", json!("rhodonea"));
                        put("k", json!(k.to_string()));
                    }
                    Modulation::Archimedean { growth } | Modulation::Logarithmic { growth } => {
                        let word = if matches!(p.modulation, Modulation::Archimedean { .. }) { "archimedean" } else { "logarithmic" };
                        put("modulation", json!(word));
                        put("growth", json!(growth));
                    }
                    Modulation::Constant { .. } => {
                        return Err(ExplorerError::bad("a superformula with a constant modulation has no explorer form"))
                    }
                }
                put("turns", json!(p.turns));
            }
            Shape::Superellipsoid(s) => {
                put("eps1", json!(s.eps1()));
                put("eps2", json!(s.eps2()));
                put("scale", json!(s.scale()));
                put_pose(&mut put, s.pose());
            }
            Shape::Supertoroid(s) => {
                put("eps1", json!(s.eps1()));
                put("eps2", json!(s.eps2()));
                put("scale", json!(s.scale()));
                put("a4", json!(s.a4()));
                put_pose(&mut put, s.pose());
            }
            Shape::Supershape3d(s) => {
                for (name, f) in [("r1", s.r1()), ("r2", s.r2())] {
                    let p = f.params();
                    if p.m1 != p.m2 || p.alpha != 0.0 || p.beta != 0.0 || p.modulation != Modulation::None || p.turns.is_some() {
                        return Err(ExplorerError::bad(format!(
                            "{name}: a factor with m1 ≠ m2, phases or modulation has no explorer form"
                        )));
                    }
                    put(name, json!({"m": p.m1.to_string(), "n1": p.n1, "n2": p.n2, "n3": p.n3, "a": p.a, "b": p.b}));
                }
                put(
                    "torus",
                    match s.kind() {
                        Supershape3dKind::Toroidal { radius } => json!(radius),
                        Supershape3dKind::Spherical => Value::Null,
                    },
                );
                put("twist", json!(s.twist()));
                put_pose(&mut put, s.pose());
            }
        }
        Ok(spec)
    }
}

fn put_pose(put: &mut impl FnMut(&str, Value), pose: &Pose) {
    put("translation", json!(pose.translation.vector.as_slice()));
    let (x, y, z) = pose.rotation.euler_angles();
    // Nine decimals undo the round trip through a quaternion (90° stays 90, not 89.99999999999999),
    // and angles are kept in (−180°, 180°] so that a half turn reads the same whatever its sign.
    let degrees = |a: f64| match (a.to_degrees() * 1e9).round() / 1e9 + 0.0 {
        d if d <= -180.0 => d + 360.0,
        d => d,
    };
    put("euler_zyx_deg", json!([z, y, x].map(degrees)));
}

fn number_in(values: &Map<String, Value>, name: &str) -> f64 {
    values[name].as_f64().expect("checked: a number")
}

fn vec3_in(values: &Map<String, Value>, name: &str) -> [f64; 3] {
    let a = values[name].as_array().expect("checked: three numbers");
    std::array::from_fn(|i| a[i].as_f64().expect("checked: three numbers"))
}

fn symmetry_in(values: &Map<String, Value>, name: &str) -> Result<Option<Symmetry>, ExplorerError> {
    match &values[name] {
        Value::Null => Ok(None),
        Value::String(text) => Ok(Some(Symmetry::parse(text)?)),
        other => unreachable!("checked: {name} is text or null, not {other}"),
    }
}

/// Checks `object` against `params`: no unknown keys (but `allowed`), every value of its type
/// (symmetry numbers normalised to text), defaults for the missing.
fn check_object(object: &Map<String, Value>, params: &[Param], what: &str, allowed: &[&str]) -> Result<Map<String, Value>, ExplorerError> {
    if let Some(key) = object.keys().find(|k| !allowed.contains(&k.as_str()) && !params.iter().any(|p| p.name == k.as_str())) {
        let names: Vec<&str> = params.iter().map(|p| p.name).collect();
        return Err(ExplorerError::bad(format!("{key:?} is not a parameter of a {what} (expected one of {})", names.join(", "))));
    }
    let mut out = Map::new();
    for p in params {
        let value = object.get(p.name).cloned().unwrap_or_else(|| p.default.clone());
        let checked = check_value(p, value).map_err(|reason| ExplorerError::bad(format!("{what} {}: {reason}", p.name)))?;
        out.insert(p.name.to_string(), checked);
    }
    Ok(out)
}

fn check_value(p: &Param, value: Value) -> Result<Value, String> {
    if value.is_null() {
        return if p.optional { Ok(Value::Null) } else { Err("must be given (it is not optional)".into()) };
    }
    // Reals are kept as f64 so that `2` and `2.0` are the same spec.
    let real = |v: &Value| v.as_f64().filter(|x| x.is_finite()).map(|x| json!(x));
    match p.ty {
        ParamType::Number { .. } => real(&value).ok_or_else(|| format!("expected a finite number, got {value}")),
        ParamType::Symmetry => {
            let text = match &value {
                Value::String(s) => s.trim().to_string(),
                Value::Number(n) => n.to_string(),
                other => return Err(format!("expected a number or \"p/q\", got {other}")),
            };
            let m = Symmetry::parse(&text).map_err(|e| e.to_string())?;
            Ok(json!(m.to_string()))
        }
        ParamType::Choice { choices } => match value.as_str() {
            Some(word) if choices.contains(&word) => Ok(value),
            _ => Err(format!("expected one of {}, got {value}", choices.join(", "))),
        },
        ParamType::Vec3 { .. } => match value.as_array().map(|a| a.iter().map(real).collect::<Option<Vec<Value>>>()) {
            Some(Some(a)) if a.len() == 3 => Ok(Value::Array(a)),
            _ => Err(format!("expected three finite numbers [x, y, z], got {value}")),
        },
        ParamType::Factor => match value.as_object() {
            Some(o) => check_object(o, factor_params(), "factor", &[]).map(Value::Object).map_err(|e| e.to_string()),
            None => Err(format!("expected an object {{m, n1, n2, n3, a, b}}, got {value}")),
        },
    }
}
