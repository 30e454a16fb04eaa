//! [`Spec`]: a shape as the page edits it — the library's shape description
//! ([`supershape::spec::ShapeSpec`]) with every parameter present, defaults filled in — and the
//! [`schema`] of each kind the page builds its controls from, both read from the library's
//! parameter table ([`supershape::spec::params`]), so a parameter added there appears here.
//!
//! ```json
//! {"kind": "superformula", "m": "7/6", "m2": null, "n1": 0.3, "n2": 0.3, "n3": 0.3, "a": 1, "b": 1, …}
//! {"kind": "superellipsoid", "eps1": 0.5, "eps2": 1.5, "scale": [1, 2, 3], "translation": [0, 0, 0], "euler_zyx_deg": [0, 0, 0]}
//! {"kind": "supershape3d", "r1": {"m": "6", "n1": 1, "n2": 7, "n3": 8, "a": 1, "b": 1, …}, "r2": {…}, "torus": null, "twist": 0, …}
//! ```
//!
//! Symmetry numbers are text (`"6"`, `"7/6"`, `"3.14159"`; a JSON number is accepted too), an
//! absent optional parameter is `null`, and a parameter left out takes its default. Unknown keys
//! and values of the wrong type are errors, so a typo never silently does nothing. A parameter
//! that does not apply (a rhodonea's `k` without a rhodonea) keeps its value for the page but
//! does not reach the shape. Rotations are edited as `euler_zyx_deg`: the matrix form
//! `rotation` of the description is not offered.

use crate::ExplorerError;
use serde_json::{Map, Value};
use std::sync::OnceLock;
use supershape::spec::{self as description, ParamValue, ShapeKind, ShapeSpec};
use supershape::Shape;

/// What values a parameter takes, as the page draws it. `min`/`max` bound the slider, not the
/// parameter: the library validates the true domain, and a typed value may go beyond the slider.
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
    /// A factor of a 3D supershape or a sweep's cross-section: an object with the
    /// [`factor_params`], or a C-point curve `{"kind": "cpoints", "cpoints": […], "transition": …}`.
    Factor,
    /// C-points: a list of objects, each an `angle` (degrees) and the [`factor_params`].
    #[serde(rename = "cpoints")]
    CPoints,
    /// A list of reals (a polynomial's coefficients).
    Numbers,
}

/// One parameter of a kind, as the page sees it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Param {
    /// The description's name, the JSON key.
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
    /// Variations may change it (not the pose or a choice: a moved copy is not a new shape).
    pub vary: bool,
    /// Shown and used only while the named choice holds one of these words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub when: Option<(&'static str, &'static [&'static str])>,
    /// The library's parameter.
    #[serde(skip)]
    pub library: &'static description::Param,
}

/// The parameters of one kind.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct KindSchema {
    /// The kind.
    pub kind: ShapeKind,
    /// 2D curves are drawn flat and exported as SVG; solids are meshed.
    pub dimension: u8,
    /// Its parameters, in display order.
    pub params: Vec<Param>,
}

/// The page's view of a kind's parameters (all but the rotation matrix).
fn page_params(kind: ShapeKind) -> Vec<Param> {
    kind.params()
        .iter()
        .filter_map(|p| {
            let range = p.typical.unwrap_or(description::Typical { min: 0.0, max: 1.0, log: false });
            let ty = match p.ty {
                description::ParamType::Number => ParamType::Number { min: range.min, max: range.max, log: range.log },
                description::ParamType::Vec3 => ParamType::Vec3 { min: range.min, max: range.max, log: range.log },
                description::ParamType::Symmetry => ParamType::Symmetry,
                description::ParamType::Choice => ParamType::Choice { choices: p.choices },
                description::ParamType::Formula => ParamType::Factor,
                description::ParamType::CPoints => ParamType::CPoints,
                description::ParamType::Numbers => ParamType::Numbers,
                description::ParamType::Rows => return None,
            };
            let default = match &p.default {
                Some(v) => filled_value(v),
                None => Value::Null,
            };
            Some(Param { name: p.name, help: p.help, ty, default, optional: p.default.is_none(), vary: p.form, when: p.when, library: p })
        })
        .collect()
}

/// The parameters of a 3D supershape factor: those of a superformula.
pub fn factor_params() -> &'static [Param] {
    static FACTOR: OnceLock<Vec<Param>> = OnceLock::new();
    FACTOR.get_or_init(|| page_params(ShapeKind::Superformula))
}

/// The kind of a factor object: a C-point curve when it says `"kind": "cpoints"`, else a
/// superformula.
pub fn factor_kind(object: &Map<String, Value>) -> ShapeKind {
    if object.get("kind").and_then(Value::as_str) == Some(ShapeKind::CPoints.name()) {
        ShapeKind::CPoints
    } else {
        ShapeKind::Superformula
    }
}

/// The parameters of a factor of `kind`.
fn section_params(kind: ShapeKind) -> &'static [Param] {
    match kind {
        ShapeKind::CPoints => &schema()[ShapeKind::CPoints as usize].params,
        _ => factor_params(),
    }
}

/// Every kind's schema, in [`ShapeKind::ALL`] order.
pub fn schema() -> &'static [KindSchema] {
    static SCHEMA: OnceLock<Vec<KindSchema>> = OnceLock::new();
    SCHEMA.get_or_init(|| {
        ShapeKind::ALL.iter().map(|&kind| KindSchema { kind, dimension: kind.dimension(), params: page_params(kind) }).collect()
    })
}

/// The schema of `kind`.
pub fn kind_schema(kind: &str) -> Result<&'static KindSchema, ExplorerError> {
    let kind: ShapeKind = kind.parse()?;
    Ok(&schema()[kind as usize])
}

/// A description with every page parameter present: the set values, the defaults, `null`s.
fn filled(spec: &ShapeSpec) -> Map<String, Value> {
    let schema =
        if spec.kind() == ShapeKind::Superformula { factor_params() } else { &kind_schema(spec.kind().name()).expect("a kind").params };
    schema.iter().map(|p| (p.name.to_string(), spec.get(p.name).map_or_else(|| p.default.clone(), filled_value))).collect()
}

/// A value as the page holds it: factors and C-points with every superformula parameter.
fn filled_value(value: &ParamValue) -> Value {
    match value {
        ParamValue::Formula(f) if f.kind() == ShapeKind::CPoints => {
            let mut object = Map::from_iter([("kind".to_string(), Value::String(f.kind().name().into()))]);
            object.extend(filled(f));
            Value::Object(object)
        }
        ParamValue::Formula(f) => Value::Object(filled(f)),
        ParamValue::CPoints(points) => Value::Array(points.iter().map(|(angle, f)| cpoint_object(*angle, filled(f))).collect()),
        v => v.to_json(),
    }
}

/// `{"angle": …, <factor parameters>}`.
fn cpoint_object(angle: f64, factor: Map<String, Value>) -> Value {
    let mut object = Map::new();
    object.insert("angle".into(), serde_json::json!(angle));
    object.extend(factor);
    Value::Object(object)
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
        all.insert("kind".into(), Value::String(self.schema.kind.name().into()));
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
    pub fn default_of(kind: ShapeKind) -> Spec {
        let schema = &schema()[kind as usize];
        Spec { schema, values: schema.params.iter().map(|p| (p.name.to_string(), p.default.clone())).collect() }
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
        self.values = check_object(&object, &self.schema.params, self.schema.kind.name(), &[])?;
        Ok(())
    }

    /// The library's description: the values that are set and apply.
    pub fn description(&self) -> Result<ShapeSpec, ExplorerError> {
        Ok(description_of(self.schema.kind, &self.values, &self.schema.params)?)
    }

    /// The library shape (every parameter validated by the library).
    pub fn to_shape(&self) -> Result<Shape, ExplorerError> {
        Ok(self.description()?.to_shape()?)
    }

    /// The spec of a library shape (a decoded code, a fit).
    pub fn from_shape(shape: &Shape) -> Spec {
        let kind = shape.kind();
        Spec { schema: &schema()[kind as usize], values: filled(&ShapeSpec::from_shape(shape)) }
    }
}

/// The description of checked `values`: non-null values that apply, factors in turn.
fn description_of(kind: ShapeKind, values: &Map<String, Value>, params: &[Param]) -> Result<ShapeSpec, supershape::Error> {
    let mut spec = ShapeSpec::new(kind);
    for p in params {
        let value = match &values[p.name] {
            Value::Null => continue,
            Value::Object(factor) => {
                let kind = factor_kind(factor);
                ParamValue::Formula(Box::new(description_of(kind, factor, section_params(kind))?))
            }
            Value::Array(points) if p.ty == ParamType::CPoints => ParamValue::CPoints(
                points
                    .iter()
                    .map(|point| {
                        let mut factor = point.as_object().cloned().unwrap_or_default();
                        let angle = factor.remove("angle").and_then(|a| a.as_f64()).unwrap_or(0.0);
                        Ok((angle, description_of(ShapeKind::Superformula, &factor, factor_params())?))
                    })
                    .collect::<Result<Vec<_>, supershape::Error>>()?,
            ),
            v => ParamValue::from_json(p.library, v)?,
        };
        spec.set(p.name, Some(value))?;
    }
    for p in params {
        if !spec.applies(p.library) {
            spec.set(p.name, None)?;
        }
    }
    Ok(spec)
}

/// Checks `object` against `params`: no unknown keys (but `allowed`), every value of its type
/// (normalised: symmetry numbers as text, reals as f64, factors as full objects), defaults for
/// the missing.
fn check_object(object: &Map<String, Value>, params: &[Param], what: &str, allowed: &[&str]) -> Result<Map<String, Value>, ExplorerError> {
    if let Some(key) = object.keys().find(|k| !allowed.contains(&k.as_str()) && !params.iter().any(|p| p.name == k.as_str())) {
        let names: Vec<&str> = params.iter().map(|p| p.name).collect();
        return Err(ExplorerError::bad(format!(
            "{:?} is not a parameter of a {what} (expected one of {})",
            supershape::short_text(key),
            names.join(", ")
        )));
    }
    let mut out = Map::new();
    for p in params {
        let value = object.get(p.name).cloned().unwrap_or_else(|| p.default.clone());
        let checked = check_value(p, value).map_err(|reason| ExplorerError::bad(format!("{what}: {reason}")))?;
        out.insert(p.name.to_string(), checked);
    }
    Ok(out)
}

fn check_value(p: &Param, value: Value) -> Result<Value, String> {
    if value.is_null() {
        return if p.optional { Ok(Value::Null) } else { Err(format!("{} must be given (it is not optional)", p.name)) };
    }
    if p.ty == ParamType::Factor {
        let object = match value {
            Value::Object(o) => o,
            Value::String(list) => match ParamValue::from_json(p.library, &Value::String(list)).map_err(|e| e.to_string())? {
                ParamValue::Formula(f) => f.to_json_map(f.kind() != ShapeKind::Superformula),
                _ => unreachable!("a factor reads as a formula"),
            },
            other => {
                return Err(format!(
                    "{}: expected an object {{m, n1, n2, n3, …}}, got {}",
                    p.name,
                    supershape::short_text(&other.to_string())
                ))
            }
        };
        let kind = factor_kind(&object);
        let mut checked = check_object(&object, section_params(kind), p.name, &["kind"]).map_err(|e| e.to_string())?;
        match object.get("kind") {
            None => {}
            Some(Value::String(k)) if k == ShapeKind::Superformula.name() => {}
            Some(Value::String(k)) if k == ShapeKind::CPoints.name() => {
                checked.insert("kind".into(), Value::String(k.clone()));
            }
            Some(other) => return Err(format!("{}: a factor is a superformula or a C-point curve, not {other}", p.name)),
        }
        return Ok(Value::Object(checked));
    }
    if p.ty == ParamType::CPoints {
        // The library reads every form (a list, the text form) and checks each C-point's keys.
        let ParamValue::CPoints(points) = ParamValue::from_json(p.library, &value).map_err(|e| e.to_string())? else {
            unreachable!("C-points read as C-points")
        };
        return points
            .iter()
            .enumerate()
            .map(|(k, (angle, f))| {
                let factor =
                    check_object(&f.to_json_map(false), factor_params(), &format!("C-point {k}"), &[]).map_err(|e| e.to_string())?;
                Ok(cpoint_object(*angle, factor))
            })
            .collect::<Result<Vec<_>, String>>()
            .map(Value::Array);
    }
    // JSON has no non-finite numbers, so every real read here is finite.
    Ok(ParamValue::from_json(p.library, &value).map_err(|e| e.to_string())?.to_json())
}
