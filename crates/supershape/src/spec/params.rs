//! The parameters of every kind: names, meaning, types, defaults and typical ranges — the one
//! table scenes, codes' decoded form, the explorer's schema and the CLI's options are read from.

use super::{ParamValue, ShapeKind, ShapeSpec};
use crate::curve::{FunctionPair, Symmetry};
use serde::Serialize;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// The type of a parameter's value, and how it is written in a description.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ParamType {
    /// A real.
    Number,
    /// A symmetry number: `6`, `"7/6"`, `2.5` (read as 5/2) or an irrational decimal; written as text.
    Symmetry,
    /// One word of a fixed list.
    Choice,
    /// Three reals `[x, y, z]`.
    Vec3,
    /// A 3×3 matrix as three rows.
    Rows,
    /// A superformula (a factor of a 3D supershape): an object of the superformula's
    /// parameters, or the text `m,n1,n2,n3[,a,b]`.
    Formula,
    /// C-points: a list of objects `{"angle": degrees, <superformula parameters>}`, or the text
    /// `angle:m,n1,n2,n3[,a,b];…`.
    #[serde(rename = "cpoints")]
    CPoints,
    /// A list of reals `[c0, c1, …]`, or the text `c0,c1,…`.
    Numbers,
}

/// Where a parameter's values usually lie: slider ranges and search bounds, not its domain (the
/// shape's constructor validates that, and a value outside this range may be perfectly valid).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Typical {
    /// Low end.
    pub min: f64,
    /// High end.
    pub max: f64,
    /// Whether it is multiplicative (exponents, sizes): move it by factors, not steps.
    pub log: bool,
}

/// One parameter of a kind.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Param {
    /// Its name: the key in a description, `--name` (with `-` for `_`) on the command line.
    pub name: &'static str,
    /// What it is, in one line, with its units.
    pub help: &'static str,
    /// Its type.
    #[serde(rename = "type")]
    pub ty: ParamType,
    /// For [`ParamType::Choice`], the words it takes.
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    pub choices: &'static [&'static str],
    /// Whether a description must give it (when it applies). An optional parameter that is
    /// left out takes its `default`, or is absent when it has none.
    pub required: bool,
    /// The value taken when an optional parameter is left out; for a required one, the value a
    /// tool starts from (the CLI's default, the explorer's initial shape).
    pub default: Option<ParamValue>,
    /// Typical values (sliders, variations, search bounds).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub typical: Option<Typical>,
    /// Whether it changes the form (variations and optimisers may move it); the pose and the
    /// choice of a modulation do not.
    pub form: bool,
    /// It applies only when the parameter named here holds one of these words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub when: Option<(&'static str, &'static [&'static str])>,
}

impl Param {
    fn new(name: &'static str, help: &'static str, ty: ParamType) -> Param {
        Param { name, help, ty, choices: &[], required: false, default: None, typical: None, form: true, when: None }
    }
    fn required(mut self, start: ParamValue) -> Param {
        self.required = true;
        self.default = Some(start);
        self
    }
    fn default(mut self, value: ParamValue) -> Param {
        self.default = Some(value);
        self
    }
    fn typical(mut self, min: f64, max: f64, log: bool) -> Param {
        self.typical = Some(Typical { min, max, log });
        self
    }
    fn fixed(mut self) -> Param {
        self.form = false;
        self
    }
    fn when(mut self, name: &'static str, words: &'static [&'static str]) -> Param {
        self.when = Some((name, words));
        self
    }
}

fn number(name: &'static str, help: &'static str) -> Param {
    Param::new(name, help, ParamType::Number)
}

fn symmetry(name: &'static str, help: &'static str) -> Param {
    Param::new(name, help, ParamType::Symmetry)
}

fn vec3(name: &'static str, help: &'static str) -> Param {
    Param::new(name, help, ParamType::Vec3)
}

fn int(m: u64) -> ParamValue {
    ParamValue::Symmetry(Symmetry::integer(m))
}

fn num(x: f64) -> ParamValue {
    ParamValue::Number(x)
}

/// The words of `functions`, the pair in place of (cos, sin).
pub const FUNCTION_PAIRS: &[&str] = &FunctionPair::NAMES;

/// The words of `modulation`.
pub const MODULATIONS: &[&str] = &["none", "constant", "rhodonea", "archimedean", "logarithmic"];

fn superformula() -> Vec<Param> {
    vec![
        symmetry("m", "symmetry m1 of the cosine term (and m2 unless given): integer, p/q or decimal").required(int(6)),
        symmetry("m2", "symmetry of the sine term, when it differs from m"),
        number("n1", "overall exponent n1 (≠ 0)").required(num(1.0)).typical(0.05, 40.0, true),
        number("n2", "exponent n2 of the cosine term (≥ 0)").required(num(7.0)).typical(0.05, 40.0, true),
        number("n3", "exponent n3 of the sine term (≥ 0)").required(num(8.0)).typical(0.05, 40.0, true),
        number("a", "scale a of the cosine term (> 0)").default(num(1.0)).typical(0.05, 5.0, true),
        number("b", "scale b of the sine term (> 0)").default(num(1.0)).typical(0.05, 5.0, true),
        number("alpha", "phase α of the cosine term, radians").default(num(0.0)).typical(-PI, PI, false),
        number("beta", "phase β of the sine term, radians").default(num(0.0)).typical(-PI, PI, false),
        Param {
            choices: MODULATIONS,
            ..Param::new(
                "modulation",
                "factor f(φ) on r: constant c, rhodonea cos(kφ + δ), Archimedean 1 + g·φ/2π, logarithmic exp(g·φ/2π)",
                ParamType::Choice,
            )
        }
        .default(ParamValue::Word("none"))
        .fixed(),
        number("factor", "the constant factor c (> 0)").required(num(1.0)).typical(0.05, 5.0, true).when("modulation", &["constant"]),
        symmetry("k", "rhodonea petal number k: integer, p/q or decimal").required(int(2)).when("modulation", &["rhodonea"]),
        number("phase", "rhodonea phase δ in cos(kφ + δ), radians (turns the petals by −δ/k)")
            .default(num(0.0))
            .typical(-PI, PI, false)
            .when("modulation", &["rhodonea"]),
        number("growth", "spiral growth g per turn")
            .required(num(0.5))
            .typical(-2.0, 2.0, false)
            .when("modulation", &["archimedean", "logarithmic"]),
        number("turns", "turns of φ (default: the closing period; needed for irrational m, spirals and polynomials)")
            .typical(0.5, 50.0, true)
            .fixed(),
        Param {
            choices: FUNCTION_PAIRS,
            ..Param::new(
                "functions",
                "the pair in place of (cos, sin): cos_sin, cot_tan, jacobi (cn, sn), supercircle (its cos and sin), polynomial",
                ParamType::Choice,
            )
        }
        .default(ParamValue::Word("cos_sin"))
        .fixed(),
        number("modulus", "Jacobi modulus k of (cn, sn), in [0, 1): k = 0 is (cos, sin)")
            .required(num(0.7))
            .typical(0.0, 0.99, false)
            .when("functions", &["jacobi"]),
        number("pair_n", "exponent n of the supercircle |x|^n + |y|^n = 1 whose cosine and sine are used (n = 2: cos, sin)")
            .required(num(4.0))
            .typical(0.3, 20.0, true)
            .when("functions", &["supercircle"]),
        Param::new("poly1", "polynomial P(ψ1) in place of cos: coefficients c0,c1,… lowest first (degree ≤ 5)", ParamType::Numbers)
            .required(ParamValue::Numbers(vec![1.0, 0.0, -0.5]))
            .when("functions", &["polynomial"]),
        Param::new("poly2", "polynomial Q(ψ2) in place of sin: coefficients c0,c1,… lowest first (degree ≤ 5)", ParamType::Numbers)
            .required(ParamValue::Numbers(vec![0.0, 1.0]))
            .when("functions", &["polynomial"]),
    ]
}

fn pose() -> [Param; 3] {
    [
        vec3("translation", "t in p_world = R·p + t").default(ParamValue::Vec3([0.0; 3])).typical(-5.0, 5.0, false).fixed(),
        vec3("euler_zyx_deg", "rotation as ZYX Euler angles [z, y, x], degrees (R = Rz·Ry·Rx)")
            .default(ParamValue::Vec3([0.0; 3]))
            .typical(-180.0, 180.0, false)
            .fixed(),
        Param::new("rotation", "rotation R as the rows of a 3×3 matrix (instead of euler_zyx_deg)", ParamType::Rows).fixed(),
    ]
}

/// A superellipsoid's tapering and bending (Barr; Solina & Bajcsy), all 0 by default.
fn deformation() -> Vec<Param> {
    vec![
        number("taper_x", "linear taper Kx ∈ [−1, 1]: the x extent at height z is scaled by 1 + Kx·z/a3")
            .default(num(0.0))
            .typical(-1.0, 1.0, false),
        number("taper_y", "linear taper Ky ∈ [−1, 1] of the y extent").default(num(0.0)).typical(-1.0, 1.0, false),
        number("bend", "bending curvature k ≥ 0 (1/length): the z axis becomes an arc of radius 1/k")
            .default(num(0.0))
            .typical(0.0, 1.0, false),
        number("bend_angle", "the bending plane's angle about z from x, degrees (the axis bends towards it)")
            .default(num(0.0))
            .typical(-180.0, 180.0, false),
    ]
}

fn barr(extra: Vec<Param>) -> Vec<Param> {
    let mut p = vec![
        number("eps1", "north–south exponent ε1 (of a supertoroid: its tube)").required(num(1.0)).typical(0.02, 4.0, true),
        number("eps2", "east–west exponent ε2 (of a supertoroid: its ring)").required(num(1.0)).typical(0.02, 4.0, true),
        vec3("scale", "semi-axes [a1, a2, a3]").default(ParamValue::Vec3([1.0; 3])).typical(0.1, 5.0, true),
    ];
    p.extend(extra);
    p.extend(pose());
    p
}

fn factor(name: &'static str, help: &'static str, m: u64, n: [f64; 3]) -> Param {
    Param::new(name, help, ParamType::Formula).required(ParamValue::Formula(Box::new(formula_start(m, n))))
}

/// The words of a C-point curve's `transition`, in the code format's order.
pub const TRANSITIONS: &[&str] = &["step", "linear", "smoothstep", "cosine", "hermite"];

/// A superformula description of m, n1, n2, n3 built without the table (which is being built).
fn formula_start(m: u64, n: [f64; 3]) -> ShapeSpec {
    let mut start = ShapeSpec::new(ShapeKind::Superformula);
    start.values.insert("m", int(m));
    for (key, x) in ["n1", "n2", "n3"].into_iter().zip(n) {
        start.values.insert(key, num(x));
    }
    start
}

fn cpoints() -> Vec<Param> {
    // The seed's example: the symmetry changes from 3 to 5 around the curve.
    let start = ParamValue::CPoints(vec![(0.0, formula_start(3, [1.0, 4.0, 4.0])), (180.0, formula_start(5, [1.0, 4.0, 4.0]))]);
    vec![
        Param::new(
            "cpoints",
            "C-points: angle (degrees) and superformula parameters at each, angle:m,n1,n2,n3[,a,b];…",
            ParamType::CPoints,
        )
        .required(start),
        Param {
            choices: TRANSITIONS,
            ..Param::new("transition", "how parameters move between C-points: step, linear, smoothstep, cosine, hermite", ParamType::Choice)
        }
        .default(ParamValue::Word("smoothstep"))
        .fixed(),
        Param {
            choices: &["closed", "open"],
            ..Param::new(
                "closure",
                "closed (one full turn, wrapping to the first C-point) or open (first to last C-point)",
                ParamType::Choice,
            )
        }
        .default(ParamValue::Word("closed"))
        .fixed(),
    ]
}

/// The words of a sweep's `path`.
pub const SWEEP_PATHS: &[&str] = &["line", "helix"];

fn sweep() -> Vec<Param> {
    let helix = |p: Param| p.when("path", &["helix"]);
    let mut params = vec![
        Param::new(
            "start",
            "cross-section at the start: a superformula closing after one turn, or a closed C-point curve",
            ParamType::Formula,
        )
        .required(ParamValue::Formula(Box::new(formula_start(5, [2.0, 7.0, 7.0])))),
        Param::new("end", "cross-section at the end, same m (C-points: as many, same m at each; absent: the start)", ParamType::Formula),
        number("start_size", "size factor of the cross-section at the start").default(num(1.0)).typical(0.05, 5.0, true),
        number("end_size", "size factor of the cross-section at the end").default(num(1.0)).typical(0.05, 5.0, true),
        Param {
            choices: SWEEP_PATHS,
            ..Param::new("path", "line (along z) or helix (about z, the cross-section in the meridian plane)", ParamType::Choice)
        }
        .default(ParamValue::Word("line"))
        .fixed(),
        number("length", "length of the line").required(num(4.0)).typical(0.2, 20.0, true).when("path", &["line"]),
        helix(
            number("radius", "helix radius of the centre line (> the cross-section's radius)").required(num(4.0)).typical(0.5, 20.0, true),
        ),
        helix(number("pitch", "rise per turn (> the cross-section's height when turns > 1)").required(num(5.0)).typical(0.5, 20.0, true)),
        helix(number("turns", "number of turns of the helix").required(num(2.0)).typical(0.25, 10.0, true)),
        helix(number("growth", "radius increase per turn (a conical spiral)").default(num(0.0)).typical(0.0, 5.0, false)),
    ];
    params.extend(pose());
    params
}

/// The parameters of `kind`, in display order.
pub fn params(kind: ShapeKind) -> &'static [Param] {
    static TABLE: OnceLock<[Vec<Param>; 7]> = OnceLock::new();
    let table = TABLE.get_or_init(|| {
        let mut supershape3d = vec![
            factor(
                "r1",
                "cross-section r1(θ), longitude: a superformula or a C-point curve {\"kind\": \"cpoints\", …}",
                6,
                [1.0, 7.0, 8.0],
            ),
            factor("r2", "profile r2(φ), latitude: a superformula or a C-point curve", 4, [12.0, 15.0, 15.0]),
            number("torus", "toroidal product with this major radius R (absent: spherical)").typical(0.5, 5.0, true),
            number("twist", "cross-section rotation τ, radians per radian of φ (toroidal: of θ)")
                .default(num(0.0))
                .typical(-2.0, 2.0, false),
        ];
        supershape3d.extend(pose());
        [
            vec![
                number("a", "semi-axis a along x").default(num(1.0)).typical(0.05, 5.0, true),
                number("b", "semi-axis b along y").default(num(1.0)).typical(0.05, 5.0, true),
                number("n", "exponent n: |x/a|^n + |y/b|^ny = 1").required(num(2.0)).typical(0.05, 40.0, true),
                number("ny", "separate exponent of the y term (default: n)").typical(0.05, 40.0, true),
            ],
            superformula(),
            barr(deformation()),
            barr(vec![number("a4", "ring offset a4 (> 1): major radius over tube radius").required(num(2.0)).typical(1.05, 6.0, true)]),
            supershape3d,
            cpoints(),
            sweep(),
        ]
    });
    &table[kind as usize]
}
