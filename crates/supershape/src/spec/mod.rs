//! [`ShapeSpec`]: the one description of a shape — its [`ShapeKind`] and its named parameters —
//! that scenes, decoded codes, the explorer and the CLI all read and write
//! (`docs/ARCHITECTURE.md`, "The shape description").
//!
//! ```json
//! {"kind": "superformula", "m": "7/6", "n1": 0.3, "n2": 0.3, "n3": 0.3}
//! {"kind": "superellipsoid", "eps1": 0.5, "eps2": 1.5, "scale": [1, 2, 3], "euler_zyx_deg": [90, 0, 0]}
//! {"kind": "supershape3d", "r1": {"m": "6", "n1": 1, "n2": 7, "n3": 8}, "r2": "4,12,15,15", "torus": 3}
//! ```
//!
//! Every parameter of every kind is in [`params`]; a description names only those it sets, and
//! one left out takes its default. [`ShapeSpec::from_shape`] is canonical (defaults left out,
//! symmetry numbers as text, rotations as [`euler_zyx_deg`]) and lossless:
//! `ShapeSpec::from_shape(&s).to_shape() == s` for every parameter, the rotation to rounding
//! (≤ 1e-15 rad).
//!
//! ```
//! use supershape::spec::{ShapeKind, ShapeSpec};
//!
//! let spec: ShapeSpec = serde_json::from_str(r#"{"kind": "superformula", "m": 5, "m2": 3, "n1": 1, "n2": 0.3, "n3": 0.3, "alpha": 0.5}"#).unwrap();
//! assert_eq!(spec.kind(), ShapeKind::Superformula);
//! let shape = spec.to_shape()?;
//! assert_eq!(ShapeSpec::from_shape(&shape), spec);
//! assert_eq!(serde_json::to_string(&spec).unwrap(), r#"{"kind":"superformula","m":"5","m2":"3","n1":1.0,"n2":0.3,"n3":0.3,"alpha":0.5}"#);
//! # Ok::<(), supershape::Error>(())
//! ```

mod params;
mod placement;

pub use params::{params, Param, ParamType, Typical, FUNCTION_PAIRS, MODULATIONS};
pub use placement::{euler_zyx_deg, rotation_from_euler_zyx_deg, rotation_from_rows, rotation_rows, Placement};

use crate::curve::{
    CPoint, CPointCurve, FunctionPair, Modulation, PolarCurve, Polynomial, Superellipse, Superformula, SuperformulaParams, Symmetry,
    Transition,
};
use crate::shape::Shape;
use crate::solid::{
    Bend, Deformation, DeformedSuperellipsoid, Superellipsoid, Supershape3d, Supershape3dKind, Supertoroid, Sweep, SweepPath,
};
use crate::{short_text, Error, Pose};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use std::collections::BTreeMap;

/// The kinds of shape: the only place their names are spelled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ShapeKind {
    /// A Lamé curve.
    Superellipse,
    /// A Gielis curve.
    Superformula,
    /// A Barr superellipsoid.
    Superellipsoid,
    /// A Barr supertoroid.
    Supertoroid,
    /// A Gielis 3D supershape.
    Supershape3d,
    /// A C-point curve: superformula parameters that change around the curve.
    CPoints,
    /// A superformula cross-section swept along a line or a helix.
    Sweep,
}

impl ShapeKind {
    /// Every kind, in the order of the code format's kind numbers (then scenes, 5, then the
    /// C-point curve, 6, and the sweep, 7).
    pub const ALL: [ShapeKind; 7] = [
        ShapeKind::Superellipse,
        ShapeKind::Superformula,
        ShapeKind::Superellipsoid,
        ShapeKind::Supertoroid,
        ShapeKind::Supershape3d,
        ShapeKind::CPoints,
        ShapeKind::Sweep,
    ];

    /// The name: `superellipse`, `superformula`, `superellipsoid`, `supertoroid`,
    /// `supershape3d`, `cpoints`, `sweep`.
    pub fn name(self) -> &'static str {
        match self {
            ShapeKind::Superellipse => "superellipse",
            ShapeKind::Superformula => "superformula",
            ShapeKind::Superellipsoid => "superellipsoid",
            ShapeKind::Supertoroid => "supertoroid",
            ShapeKind::Supershape3d => "supershape3d",
            ShapeKind::CPoints => "cpoints",
            ShapeKind::Sweep => "sweep",
        }
    }

    /// What it is, in one line.
    pub fn about(self) -> &'static str {
        match self {
            ShapeKind::Superellipse => "Lamé curve |x/a|^n + |y/b|^ny = 1",
            ShapeKind::Superformula => "Gielis superformula r(φ) = (|cos(m1·φ/4 + α)/a|^n2 + |sin(m2·φ/4 + β)/b|^n3)^(−1/n1)",
            ShapeKind::Superellipsoid => "Barr superellipsoid (eps1, eps2, scale, pose)",
            ShapeKind::Supertoroid => "Barr supertoroid (eps1, eps2, scale, a4, pose)",
            ShapeKind::Supershape3d => "Gielis 3D supershape: spherical or toroidal product of two superformulas",
            ShapeKind::CPoints => "C-point curve: a superformula whose parameters move between C-points around the curve",
            ShapeKind::Sweep => {
                "sweep: a superformula cross-section carried along a line or a helix, its parameters moving from start to end"
            }
        }
    }

    /// 2 for curves, 3 for solids.
    pub fn dimension(self) -> u8 {
        match self {
            ShapeKind::Superellipse | ShapeKind::Superformula | ShapeKind::CPoints => 2,
            _ => 3,
        }
    }

    /// Its parameters.
    pub fn params(self) -> &'static [Param] {
        params(self)
    }

    /// The parameter called `name`.
    pub fn param(self, name: &str) -> Option<&'static Param> {
        self.params().iter().find(|p| p.name == name)
    }
}

impl std::fmt::Display for ShapeKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ShapeKind {
    type Err = Error;
    fn from_str(text: &str) -> Result<Self, Error> {
        ShapeKind::ALL.into_iter().find(|k| k.name() == text).ok_or_else(|| {
            let names: Vec<&str> = ShapeKind::ALL.iter().map(|k| k.name()).collect();
            Error::Spec(format!("unknown kind {:?}: expected {}", short_text(text), names.join(", ")))
        })
    }
}

impl Serialize for ShapeKind {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for ShapeKind {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        String::deserialize(deserializer)?.parse().map_err(serde::de::Error::custom)
    }
}

/// The value of one parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    /// A real.
    Number(f64),
    /// A symmetry number.
    Symmetry(Symmetry),
    /// A word of the parameter's choices.
    Word(&'static str),
    /// Three reals.
    Vec3([f64; 3]),
    /// A 3×3 matrix by rows.
    Rows([[f64; 3]; 3]),
    /// A section: a superformula description (its kind implied) or, where a solid takes one
    /// (product factors, sweep cross-sections), a C-point curve's (JSON `"kind": "cpoints"`).
    Formula(Box<ShapeSpec>),
    /// C-points: each an angle in degrees and a superformula description.
    CPoints(Vec<(f64, ShapeSpec)>),
    /// A list of reals.
    Numbers(Vec<f64>),
}

impl ParamValue {
    /// As JSON: numbers, symmetry numbers as text, words, arrays, a superformula as an object.
    pub fn to_json(&self) -> Value {
        match self {
            ParamValue::Number(x) => serde_json::json!(x),
            ParamValue::Symmetry(m) => Value::String(m.to_string()),
            ParamValue::Word(w) => Value::String((*w).to_string()),
            ParamValue::Vec3(v) => serde_json::json!(v),
            ParamValue::Numbers(v) => serde_json::json!(v),
            ParamValue::Rows(r) => serde_json::json!(r),
            ParamValue::Formula(f) => Value::Object(f.to_json_map(f.kind != ShapeKind::Superformula)),
            ParamValue::CPoints(points) => Value::Array(
                points
                    .iter()
                    .map(|(angle, f)| {
                        let mut map = Map::new();
                        map.insert("angle".into(), serde_json::json!(angle));
                        map.extend(f.to_json_map(false));
                        Value::Object(map)
                    })
                    .collect(),
            ),
        }
    }

    /// C-points from the text form `angle:m,n1,n2,n3[,a,b];…` (degrees), as `--cpoints` takes it.
    pub fn parse_cpoints(text: &str) -> Result<ParamValue, Error> {
        let points = text
            .split(';')
            .map(str::trim)
            .filter(|t| !t.is_empty())
            .map(|point| {
                let (angle, list) =
                    point.split_once(':').ok_or_else(|| Error::invalid("cpoints", point, "expected angle:m,n1,n2,n3[,a,b]"))?;
                let angle: f64 =
                    angle.trim().parse().map_err(|_| Error::invalid("cpoints", angle, "the angle is not a number (degrees)"))?;
                Ok((angle, ShapeSpec::from_params(&SuperformulaParams::parse_list(list)?)))
            })
            .collect::<Result<Vec<_>, Error>>()?;
        Ok(ParamValue::CPoints(points))
    }

    /// Reals from the text form `c0,c1,…`, as `--poly1` takes it.
    pub fn parse_numbers(name: &'static str, text: &str) -> Result<Vec<f64>, Error> {
        text.split(',')
            .map(|t| t.trim().parse::<f64>().map_err(|_| Error::invalid(name, t, "is not a number (expected c0,c1,…)")))
            .collect()
    }

    /// Reads a value of `param`'s type (see [`ParamType`]).
    pub fn from_json(param: &'static Param, value: &Value) -> Result<ParamValue, Error> {
        let wrong = |expected: &str| Error::Spec(format!("{}: expected {expected}, got {}", param.name, short_text(&value.to_string())));
        let real = |v: &Value| v.as_f64();
        let reals = |v: &Value| -> Option<[f64; 3]> {
            let a = v.as_array().filter(|a| a.len() == 3)?;
            Some([real(&a[0])?, real(&a[1])?, real(&a[2])?])
        };
        Ok(match param.ty {
            ParamType::Number => ParamValue::Number(real(value).ok_or_else(|| wrong("a number"))?),
            ParamType::Symmetry => ParamValue::Symmetry(match value {
                Value::Number(n) => Symmetry::from_f64(n.as_f64().ok_or_else(|| wrong("a number"))?)?,
                Value::String(text) => Symmetry::parse(text)?,
                _ => return Err(wrong("a number or \"p/q\"")),
            }),
            ParamType::Choice => {
                let word = value.as_str().and_then(|w| param.choices.iter().find(|c| **c == w));
                ParamValue::Word(word.ok_or_else(|| wrong(&format!("one of {}", param.choices.join(", "))))?)
            }
            ParamType::Vec3 => ParamValue::Vec3(reals(value).ok_or_else(|| wrong("three numbers [x, y, z]"))?),
            ParamType::Numbers => ParamValue::Numbers(match value {
                Value::Array(items) => items.iter().map(real).collect::<Option<Vec<f64>>>().ok_or_else(|| wrong("a list of numbers"))?,
                Value::String(text) => ParamValue::parse_numbers(param.name, text)?,
                _ => return Err(wrong("a list of numbers [c0, c1, …] or \"c0,c1,…\"")),
            }),
            ParamType::Rows => {
                let rows = value.as_array().filter(|a| a.len() == 3).and_then(|a| Some([reals(&a[0])?, reals(&a[1])?, reals(&a[2])?]));
                ParamValue::Rows(rows.ok_or_else(|| wrong("three rows of three numbers"))?)
            }
            ParamType::Formula => ParamValue::Formula(Box::new(match value {
                Value::String(list) => ShapeSpec::from_params(&SuperformulaParams::parse_list(list)?),
                Value::Object(map) => {
                    let kind = match map.get("kind") {
                        None => ShapeKind::Superformula,
                        Some(kind) => match kind.as_str().map(str::parse::<ShapeKind>) {
                            Some(Ok(kind @ (ShapeKind::Superformula | ShapeKind::CPoints))) => kind,
                            _ => return Err(wrong("a section of kind superformula or cpoints")),
                        },
                    };
                    let mut rest = map.clone();
                    rest.remove("kind");
                    ShapeSpec::from_json_map(kind, &rest).map_err(|e| e.within(param.name))?
                }
                _ => {
                    return Err(wrong(
                        "a superformula {m, n1, n2, n3, …}, a C-point curve {\"kind\": \"cpoints\", …} or \"m,n1,n2,n3[,a,b]\"",
                    ))
                }
            })),
            ParamType::CPoints => match value {
                Value::String(text) => ParamValue::parse_cpoints(text)?,
                Value::Array(items) => ParamValue::CPoints(
                    items
                        .iter()
                        .enumerate()
                        .map(|(k, item)| {
                            let expected = || wrong("C-points [{\"angle\": degrees, \"m\": …, \"n1\": …}, …]");
                            let mut map = item.as_object().ok_or_else(expected)?.clone();
                            let angle = map.remove("angle").and_then(|a| a.as_f64()).ok_or_else(expected)?;
                            let formula =
                                ShapeSpec::from_json_map(ShapeKind::Superformula, &map).map_err(|e| e.within(&format!("C-point {k}")))?;
                            Ok((angle, formula))
                        })
                        .collect::<Result<Vec<_>, Error>>()?,
                ),
                _ => return Err(wrong("a list of C-points or \"angle:m,n1,n2,n3;…\"")),
            },
        })
    }
}

impl Serialize for ParamValue {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.to_json().serialize(serializer)
    }
}

/// A shape as named parameters: the interchange form of every layer. Build one from a shape
/// ([`ShapeSpec::from_shape`]), from JSON (serde), or parameter by parameter
/// ([`ShapeSpec::new`], [`ShapeSpec::set`]); [`ShapeSpec::to_shape`] validates it.
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeSpec {
    kind: ShapeKind,
    values: BTreeMap<&'static str, ParamValue>,
}

impl ShapeSpec {
    /// A description of `kind` with no parameter set.
    pub fn new(kind: ShapeKind) -> ShapeSpec {
        ShapeSpec { kind, values: BTreeMap::new() }
    }

    /// The kind's starting shape: every required parameter that applies (a line's `length`,
    /// not a helix's `pitch`) at its starting value.
    pub fn default_of(kind: ShapeKind) -> ShapeSpec {
        let values =
            kind.params().iter().filter(|p| p.required && p.when.is_none()).filter_map(|p| Some((p.name, p.default.clone()?))).collect();
        let mut spec = ShapeSpec { kind, values };
        for p in kind.params().iter().filter(|p| p.required && p.when.is_some()) {
            if spec.applies(p) {
                spec.values.insert(p.name, p.default.clone().expect("a required parameter has a starting value"));
            }
        }
        spec
    }

    /// The kind.
    pub fn kind(&self) -> ShapeKind {
        self.kind
    }

    /// The value set for `name` (not its default).
    pub fn get(&self, name: &str) -> Option<&ParamValue> {
        self.values.get(name)
    }

    /// The parameters set, in the kind's order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static Param, &ParamValue)> {
        self.kind.params().iter().filter_map(|p| Some((p, self.values.get(p.name)?)))
    }

    /// Sets parameter `name` (`None` clears it); an unknown name or a value of the wrong type
    /// is an error. The shape's own rules are checked by [`ShapeSpec::to_shape`].
    pub fn set(&mut self, name: &str, value: Option<ParamValue>) -> Result<(), Error> {
        let param = self.param(name)?;
        match value {
            None => {
                self.values.remove(param.name);
            }
            Some(v) => {
                let fits = matches!(
                    (&v, param.ty),
                    (ParamValue::Number(_), ParamType::Number)
                        | (ParamValue::Symmetry(_), ParamType::Symmetry)
                        | (ParamValue::Vec3(_), ParamType::Vec3)
                        | (ParamValue::Rows(_), ParamType::Rows)
                        | (ParamValue::Formula(_), ParamType::Formula)
                        | (ParamValue::CPoints(_), ParamType::CPoints)
                        | (ParamValue::Numbers(_), ParamType::Numbers)
                ) || matches!(v, ParamValue::Word(w) if param.choices.contains(&w));
                if !fits {
                    return Err(Error::Spec(format!("{name}: a {:?} value does not fit a {:?} parameter", v, param.ty)));
                }
                if let ParamValue::Formula(f) = &v {
                    if !matches!(f.kind, ShapeKind::Superformula | ShapeKind::CPoints) {
                        return Err(Error::Spec(format!(
                            "{name}: a section is a superformula or a C-point curve, not a {}",
                            f.kind.name()
                        )));
                    }
                }
                self.values.insert(param.name, v);
            }
        }
        Ok(())
    }

    /// Whether `param` applies, given the choices made (a rhodonea's `k` only with a rhodonea).
    pub fn applies(&self, param: &Param) -> bool {
        match param.when {
            None => true,
            Some((name, words)) => match self.value(name) {
                Some(ParamValue::Word(w)) => words.contains(&w),
                _ => false,
            },
        }
    }

    /// The value of `name`: as set, else its default (`None` for an absent optional one).
    pub fn value(&self, name: &str) -> Option<ParamValue> {
        self.values.get(name).cloned().or_else(|| self.kind.param(name).and_then(|p| p.default.clone()).filter(|_| !self.is_required(name)))
    }

    fn is_required(&self, name: &str) -> bool {
        self.kind.param(name).is_some_and(|p| p.required)
    }

    fn param(&self, name: &str) -> Result<&'static Param, Error> {
        self.kind.param(name).ok_or_else(|| {
            let names: Vec<&str> = self.kind.params().iter().map(|p| p.name).collect();
            Error::Spec(format!("{:?} is not a parameter of a {} (expected one of {})", short_text(name), self.kind, names.join(", ")))
        })
    }

    /// A required parameter's value, or an error naming it.
    fn need(&self, name: &'static str) -> Result<ParamValue, Error> {
        self.value(name).ok_or_else(|| Error::Spec(format!("a {} needs {name}", self.kind)))
    }

    fn number(&self, name: &'static str) -> Result<f64, Error> {
        match self.need(name)? {
            ParamValue::Number(x) => Ok(x),
            _ => unreachable!("{name} is a number (checked by set)"),
        }
    }

    fn optional_number(&self, name: &'static str) -> Option<f64> {
        self.value(name).and_then(|v| if let ParamValue::Number(x) = v { Some(x) } else { None })
    }

    fn symmetry(&self, name: &'static str) -> Result<Symmetry, Error> {
        match self.need(name)? {
            ParamValue::Symmetry(m) => Ok(m),
            _ => unreachable!("{name} is a symmetry number (checked by set)"),
        }
    }

    fn vec3(&self, name: &'static str) -> Result<[f64; 3], Error> {
        match self.need(name)? {
            ParamValue::Vec3(v) => Ok(v),
            _ => unreachable!("{name} is a vector (checked by set)"),
        }
    }

    fn pose(&self) -> Result<Pose, Error> {
        let rows = match self.values.get("rotation") {
            Some(ParamValue::Rows(r)) => Some(*r),
            _ => None,
        };
        let euler = match self.values.get("euler_zyx_deg") {
            Some(ParamValue::Vec3(v)) => Some(*v),
            _ => None,
        };
        Placement { translation: Some(self.vec3("translation")?), rotation: rows, euler_zyx_deg: euler }.pose()
    }

    /// The shape (every parameter validated by its constructor). A parameter set where it does
    /// not apply (`k` without a rhodonea) is an error rather than silently ignored.
    pub fn to_shape(&self) -> Result<Shape, Error> {
        if let Some((p, _)) = self.iter().find(|(p, _)| !self.applies(p)) {
            let (on, words) = p.when.expect("only conditional parameters can fail to apply");
            return Err(Error::Spec(format!("{} is used only with {on} = {}", p.name, words.join(" or "))));
        }
        Ok(match self.kind {
            ShapeKind::Superellipse => {
                let n = self.number("n")?;
                Shape::Superellipse(Superellipse::with_exponents(
                    self.number("a")?,
                    self.number("b")?,
                    n,
                    self.optional_number("ny").unwrap_or(n),
                )?)
            }
            ShapeKind::Superformula => Shape::Superformula(Superformula::new(self.superformula_params()?)?),
            ShapeKind::Superellipsoid => {
                let base = Superellipsoid::new(self.number("eps1")?, self.number("eps2")?, self.vec3("scale")?)?.with_pose(self.pose()?)?;
                let deformation = Deformation {
                    taper: [self.number("taper_x")?, self.number("taper_y")?],
                    bend: Bend { curvature: self.number("bend")?, angle_deg: self.number("bend_angle")? },
                };
                if deformation.is_none() {
                    Shape::Superellipsoid(base)
                } else {
                    Shape::Deformed(DeformedSuperellipsoid::new(base, deformation)?)
                }
            }
            ShapeKind::Supertoroid => Shape::Supertoroid(
                Supertoroid::new(self.number("eps1")?, self.number("eps2")?, self.vec3("scale")?, self.number("a4")?)?
                    .with_pose(self.pose()?)?,
            ),
            ShapeKind::Supershape3d => {
                let (r1, r2) = (self.section("r1")?, self.section("r2")?);
                let s = match self.optional_number("torus") {
                    Some(radius) => Supershape3d::toroidal(r1, r2, radius)?,
                    None => Supershape3d::spherical(r1, r2)?,
                };
                Shape::Supershape3d(s.with_twist(self.number("twist")?)?.with_pose(self.pose()?)?)
            }
            ShapeKind::CPoints => {
                let ParamValue::CPoints(points) = self.need("cpoints")? else { unreachable!("cpoints are C-points (checked by set)") };
                let cpoints = points
                    .iter()
                    .enumerate()
                    .map(|(k, (angle, f))| {
                        let params = f.superformula_params().map_err(|e| e.within(&format!("C-point {k}")))?;
                        Ok(CPoint { angle_deg: *angle, params })
                    })
                    .collect::<Result<Vec<_>, Error>>()?;
                let ParamValue::Word(transition) = self.need("transition")? else { unreachable!("a choice") };
                let closed = self.value("closure") != Some(ParamValue::Word("open"));
                Shape::CPoints(CPointCurve::new(cpoints, Transition::from_name(transition)?, closed)?)
            }
            ShapeKind::Sweep => {
                let start = self.section("start")?;
                let end = if self.value("end").is_some() { self.section("end")? } else { start.clone() };
                let path = match self.value("path") {
                    Some(ParamValue::Word("helix")) => SweepPath::Helix {
                        radius: self.number("radius")?,
                        pitch: self.number("pitch")?,
                        turns: self.number("turns")?,
                        growth: self.number("growth")?,
                    },
                    _ => SweepPath::Line { length: self.number("length")? },
                };
                let sizes = [self.number("start_size")?, self.number("end_size")?];
                Shape::Sweep(Sweep::new(start, end, sizes, path)?.with_pose(self.pose()?)?)
            }
        })
    }

    /// The section `name`: a superformula or a C-point curve.
    fn section(&self, name: &'static str) -> Result<PolarCurve, Error> {
        let ParamValue::Formula(f) = self.need(name)? else { unreachable!("{name} is a section (checked by set)") };
        match f.kind {
            ShapeKind::CPoints => match f.to_shape().map_err(|e| e.within(name))? {
                Shape::CPoints(c) => Ok(c.into()),
                _ => unreachable!("a C-point description makes a C-point curve"),
            },
            _ => Ok(Superformula::new(f.superformula_params()?).map_err(|e| e.within(name))?.into()),
        }
    }

    /// The description of a section (see [`ParamValue::Formula`]).
    fn from_section(curve: &PolarCurve) -> ParamValue {
        ParamValue::Formula(Box::new(match curve {
            PolarCurve::Formula(f) => ShapeSpec::from_params(f.params()),
            PolarCurve::CPoints(c) => ShapeSpec::from_shape(&Shape::CPoints(c.clone())),
        }))
    }

    fn superformula_params(&self) -> Result<SuperformulaParams, Error> {
        let m1 = self.symmetry("m")?;
        let mut p = SuperformulaParams::new(m1, self.number("n1")?, self.number("n2")?, self.number("n3")?);
        p.m2 = match self.value("m2") {
            Some(ParamValue::Symmetry(m2)) => m2,
            _ => m1,
        };
        (p.a, p.b, p.alpha, p.beta) = (self.number("a")?, self.number("b")?, self.number("alpha")?, self.number("beta")?);
        p.modulation = match self.value("modulation") {
            Some(ParamValue::Word("constant")) => Modulation::Constant { scale: self.number("factor")? },
            Some(ParamValue::Word("rhodonea")) => Modulation::Rhodonea { k: self.symmetry("k")?, phase: self.number("phase")? },
            Some(ParamValue::Word("archimedean")) => Modulation::Archimedean { growth: self.number("growth")? },
            Some(ParamValue::Word("logarithmic")) => Modulation::Logarithmic { growth: self.number("growth")? },
            _ => Modulation::None,
        };
        p.turns = self.optional_number("turns");
        let polynomial = |name: &'static str| -> Result<Polynomial, Error> {
            match self.need(name)? {
                ParamValue::Numbers(c) => Polynomial::new(&c).map_err(|e| e.within(name)),
                _ => unreachable!("{name} is a list of numbers (checked by set)"),
            }
        };
        p.functions = match self.value("functions") {
            Some(ParamValue::Word("cot_tan")) => FunctionPair::CotTan,
            Some(ParamValue::Word("jacobi")) => FunctionPair::Jacobi { modulus: self.number("modulus")? },
            Some(ParamValue::Word("supercircle")) => FunctionPair::Supercircle { n: self.number("pair_n")? },
            Some(ParamValue::Word("polynomial")) => FunctionPair::Polynomial { first: polynomial("poly1")?, second: polynomial("poly2")? },
            _ => FunctionPair::CosSin,
        };
        Ok(p)
    }

    /// The canonical description of a shape: every required parameter, the others only where
    /// they differ from their defaults.
    pub fn from_shape(shape: &Shape) -> ShapeSpec {
        let mut spec = ShapeSpec::new(shape.kind());
        let n = ParamValue::Number;
        match shape {
            Shape::Superellipse(e) => {
                spec.put("a", n(e.a()));
                spec.put("b", n(e.b()));
                spec.put("n", n(e.nx()));
                if e.ny() != e.nx() {
                    spec.put("ny", n(e.ny()));
                }
            }
            Shape::Superformula(f) => return ShapeSpec::from_params(f.params()),
            Shape::Superellipsoid(s) => {
                spec.put("eps1", n(s.eps1()));
                spec.put("eps2", n(s.eps2()));
                spec.put("scale", ParamValue::Vec3(s.scale()));
                spec.put_pose(s.pose());
            }
            Shape::Deformed(d) => {
                spec = ShapeSpec::from_shape(&Shape::Superellipsoid(*d.base()));
                let Deformation { taper: [kx, ky], bend } = *d.deformation();
                for (name, x) in [("taper_x", kx), ("taper_y", ky), ("bend", bend.curvature), ("bend_angle", bend.angle_deg)] {
                    spec.put(name, n(x));
                }
            }
            Shape::Supertoroid(s) => {
                spec.put("eps1", n(s.eps1()));
                spec.put("eps2", n(s.eps2()));
                spec.put("scale", ParamValue::Vec3(s.scale()));
                spec.put("a4", n(s.a4()));
                spec.put_pose(s.pose());
            }
            Shape::Supershape3d(s) => {
                spec.put("r1", ShapeSpec::from_section(s.r1()));
                spec.put("r2", ShapeSpec::from_section(s.r2()));
                if let Supershape3dKind::Toroidal { radius } = s.kind() {
                    spec.put("torus", n(radius));
                }
                spec.put("twist", n(s.twist()));
                spec.put_pose(s.pose());
            }
            Shape::CPoints(c) => {
                let points = c.cpoints().iter().map(|p| (p.angle_deg, ShapeSpec::from_params(&p.params))).collect();
                spec.put("cpoints", ParamValue::CPoints(points));
                spec.put("transition", ParamValue::Word(c.transition().name()));
                spec.put("closure", ParamValue::Word(if c.closed() { "closed" } else { "open" }));
            }
            Shape::Sweep(s) => {
                spec.put("start", ShapeSpec::from_section(s.start()));
                if s.end() != s.start() {
                    spec.put("end", ShapeSpec::from_section(s.end()));
                }
                let [start_size, end_size] = s.scale();
                spec.put("start_size", n(start_size));
                spec.put("end_size", n(end_size));
                match s.path() {
                    SweepPath::Line { length } => spec.put("length", n(length)),
                    SweepPath::Helix { radius, pitch, turns, growth } => {
                        spec.put("path", ParamValue::Word("helix"));
                        for (name, x) in [("radius", radius), ("pitch", pitch), ("turns", turns), ("growth", growth)] {
                            spec.put(name, n(x));
                        }
                    }
                }
                spec.put_pose(s.pose());
            }
        }
        spec
    }

    /// The canonical description of a superformula's parameters.
    pub fn from_params(p: &SuperformulaParams) -> ShapeSpec {
        let mut spec = ShapeSpec::new(ShapeKind::Superformula);
        let n = ParamValue::Number;
        spec.put("m", ParamValue::Symmetry(p.m1));
        if p.m2 != p.m1 {
            spec.put("m2", ParamValue::Symmetry(p.m2));
        }
        for (name, x) in [("n1", p.n1), ("n2", p.n2), ("n3", p.n3), ("a", p.a), ("b", p.b), ("alpha", p.alpha), ("beta", p.beta)] {
            spec.put(name, n(x));
        }
        let (word, value) = match p.modulation {
            Modulation::None => ("none", None),
            Modulation::Constant { scale } => ("constant", Some(("factor", n(scale)))),
            Modulation::Rhodonea { k, phase } => {
                spec.put("phase", n(phase));
                ("rhodonea", Some(("k", ParamValue::Symmetry(k))))
            }
            Modulation::Archimedean { growth } => ("archimedean", Some(("growth", n(growth)))),
            Modulation::Logarithmic { growth } => ("logarithmic", Some(("growth", n(growth)))),
        };
        spec.put("modulation", ParamValue::Word(word));
        if let Some((name, v)) = value {
            spec.put(name, v);
        }
        if let Some(t) = p.turns {
            spec.put("turns", n(t));
        }
        spec.put("functions", ParamValue::Word(p.functions.name()));
        match p.functions {
            FunctionPair::Jacobi { modulus } => spec.put("modulus", n(modulus)),
            FunctionPair::Supercircle { n: exponent } => spec.put("pair_n", n(exponent)),
            FunctionPair::Polynomial { first, second } => {
                spec.put("poly1", ParamValue::Numbers(first.coefficients().to_vec()));
                spec.put("poly2", ParamValue::Numbers(second.coefficients().to_vec()));
            }
            FunctionPair::CosSin | FunctionPair::CotTan => {}
        }
        spec
    }

    /// Sets a parameter the canonical way: an optional one at its default is left out.
    fn put(&mut self, name: &'static str, value: ParamValue) {
        let param = self.kind.param(name).expect("a parameter of the kind");
        if param.required || param.default.as_ref() != Some(&value) {
            self.values.insert(param.name, value);
        }
    }

    fn put_pose(&mut self, pose: &Pose) {
        let placement = Placement::from_pose(pose);
        if let Some(t) = placement.translation {
            self.put("translation", ParamValue::Vec3(t));
        }
        if let Some(zyx) = placement.euler_zyx_deg {
            self.put("euler_zyx_deg", ParamValue::Vec3(zyx));
        }
    }

    /// Reads a description of `kind` from the keys of a JSON object (`kind` excluded); a `null`
    /// value is the same as leaving the key out.
    pub fn from_json_map(kind: ShapeKind, map: &Map<String, Value>) -> Result<ShapeSpec, Error> {
        let mut spec = ShapeSpec::new(kind);
        for (key, value) in map {
            let param = spec.param(key)?;
            if !value.is_null() {
                spec.values.insert(param.name, ParamValue::from_json(param, value)?);
            }
        }
        Ok(spec)
    }

    /// The parameters set, as JSON object entries (with `"kind"` when `with_kind`).
    pub fn to_json_map(&self, with_kind: bool) -> Map<String, Value> {
        let mut map = Map::new();
        if with_kind {
            map.insert("kind".into(), Value::String(self.kind.name().into()));
        }
        map.extend(self.iter().map(|(p, v)| (p.name.to_string(), v.to_json())));
        map
    }

    /// Reads a description from a JSON object with a `"kind"`.
    pub fn from_json(value: &Value) -> Result<ShapeSpec, Error> {
        let map = value.as_object().ok_or_else(|| Error::Spec("a shape must be a JSON object with a \"kind\"".into()))?;
        let kind: ShapeKind =
            map.get("kind").and_then(Value::as_str).ok_or_else(|| Error::Spec("the shape has no \"kind\" (text)".into()))?.parse()?;
        let mut rest = map.clone();
        rest.remove("kind");
        ShapeSpec::from_json_map(kind, &rest)
    }
}

impl Serialize for ShapeSpec {
    /// `kind` first, then the parameters set in the kind's order.
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(self.values.len() + 1))?;
        map.serialize_entry("kind", self.kind.name())?;
        for (p, v) in self.iter() {
            map.serialize_entry(p.name, v)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for ShapeSpec {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        ShapeSpec::from_json(&Value::deserialize(deserializer)?).map_err(serde::de::Error::custom)
    }
}

impl From<&Shape> for ShapeSpec {
    fn from(shape: &Shape) -> ShapeSpec {
        ShapeSpec::from_shape(shape)
    }
}

impl TryFrom<&ShapeSpec> for Shape {
    type Error = Error;
    fn try_from(spec: &ShapeSpec) -> Result<Shape, Error> {
        spec.to_shape()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_architecture_document_names_every_parameter() {
        let doc = include_str!("../../../../docs/ARCHITECTURE.md");
        for kind in ShapeKind::ALL {
            assert!(doc.contains(&format!("| {} |", kind.name())), "{kind} missing from ARCHITECTURE.md §3");
            for p in kind.params() {
                assert!(doc.contains(&format!("`{}`", p.name)), "{kind}.{} missing from ARCHITECTURE.md §3", p.name);
            }
        }
    }

    #[test]
    fn every_kind_has_a_valid_starting_shape_and_round_trips() {
        for kind in ShapeKind::ALL {
            let spec = ShapeSpec::default_of(kind);
            let shape = spec.to_shape().unwrap();
            assert_eq!(shape.kind(), kind);
            assert_eq!(ShapeSpec::from_shape(&shape).to_shape().unwrap(), shape);
            assert_eq!(kind.name().parse::<ShapeKind>().unwrap(), kind);
        }
        assert!("cube".parse::<ShapeKind>().is_err());
    }

    #[test]
    fn descriptions_refuse_what_they_cannot_mean() {
        let bad = [
            (r#"{"kind": "superellipsoid", "eps1": 1, "eps2": 1, "epsilon": 2}"#, "not a parameter"),
            (r#"{"kind": "superellipsoid", "eps2": 1}"#, "needs eps1"),
            (r#"{"kind": "superformula", "m": 5, "n1": 1, "n2": 1, "n3": 1, "k": 3}"#, "only with modulation"),
            (r#"{"kind": "superformula", "m": 5, "n1": 1, "n2": 1, "n3": 1, "modulation": "wobble"}"#, "one of"),
            (r#"{"kind": "superellipsoid", "eps1": 1, "eps2": 1, "scale": [1, 2]}"#, "three numbers"),
            (
                r#"{"kind": "superellipsoid", "eps1": 1, "eps2": 1, "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "euler_zyx_deg": [0, 0, 0]}"#,
                "not both",
            ),
            (r#"{"kind": "supershape3d", "r1": "6,1,7", "r2": "4,1,1,1"}"#, "m,n1,n2,n3"),
        ];
        for (text, needle) in bad {
            let error =
                serde_json::from_str::<ShapeSpec>(text).map_err(|e| e.to_string()).and_then(|s| s.to_shape().map_err(|e| e.to_string()));
            let message = error.expect_err(text);
            assert!(message.contains(needle), "{text}: {message}");
        }
        // The rhodonea's k applies with a rhodonea, and defaults are filled where they apply.
        let rose: ShapeSpec =
            serde_json::from_str(r#"{"kind": "superformula", "m": 6, "n1": 1, "n2": 7, "n3": 8, "modulation": "rhodonea", "k": "3/2"}"#)
                .unwrap();
        let Shape::Superformula(f) = rose.to_shape().unwrap() else { panic!("a superformula") };
        assert_eq!(f.params().modulation, Modulation::Rhodonea { k: Symmetry::rational(3, 2).unwrap(), phase: 0.0 });
    }
}
