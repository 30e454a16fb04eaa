//! [`variations`]: shapes near a given one, as the Gielis explorer's "variation" button makes
//! them — each changes one to three parameters of the current shape.
//!
//! A real moves by a factor e^N(0, (0.35·s)²) when its scale is multiplicative (exponents,
//! sizes), otherwise by N(0, (0.1·s·range)²), s the strength; it stays within the slider range
//! widened to include its current value. A symmetry number steps to a nearby integer (±1…3) or,
//! one time in three (not in a 3D supershape's factors, which must close after one turn), to a
//! nearby ratio p/q with q ≤ 6, so rational symmetries turn up as the seed says they should.
//! Inside a factor (and inside each C-point of a C-point curve) only its symmetry, exponents
//! and scales vary ([`FACTOR_KNOBS`]): a phase or
//! a second symmetry turns a profile off its axis, which reads as a broken shape rather than a
//! neighbour; they stay as the designer set them.
//! Changed reals are rounded to the decimals a compact code stores exactly (three below 8.191,
//! two below 81.91, …), so every variation's code is short and decodes to exactly the shape
//! shown. Seeded: the same shape, seed and strength give the same
//! nine shapes.

use crate::spec::{factor_params, Param, ParamType, Spec};
use crate::ExplorerError;
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde_json::{json, Value};
use supershape::code::{self, Precision};

/// One shape near the current one.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Variation {
    /// The shape.
    pub shape: Spec,
    /// Its code (absent if it has none).
    pub code: Option<String>,
    /// What changed: parameter names, `r1.n2` inside a factor, `scale[0]` inside a vector.
    pub changed: Vec<String>,
}

/// A parameter, or a part of one, that a variation may change.
#[derive(Clone, Copy)]
struct Knob {
    param: &'static Param,
    /// Inside a factor: the factor parameter.
    part: Option<&'static Param>,
    /// Inside a vector: the component; inside C-points: the C-point.
    index: Option<usize>,
    /// The C-points are those of a factor that is a C-point curve.
    factor_cpoints: bool,
}

impl Knob {
    fn label(&self) -> String {
        let name = if self.factor_cpoints { format!("{}.cpoints", self.param.name) } else { self.param.name.to_string() };
        match (self.part, self.index) {
            (Some(part), Some(i)) => format!("{name}[{i}].{}", part.name),
            (Some(part), None) => format!("{name}.{}", part.name),
            (None, Some(i)) => format!("{name}[{i}]"),
            (None, None) => name,
        }
    }

    /// The parameter whose type governs the move.
    fn leaf(&self) -> &'static Param {
        self.part.unwrap_or(self.param)
    }

    /// The knob's place in the parameter's value.
    fn locate<'a>(&self, whole: &'a mut Value) -> &'a mut Value {
        let v = if self.factor_cpoints { &mut whole["cpoints"] } else { whole };
        match (self.part, self.index) {
            (Some(part), Some(i)) => &mut v[i][part.name],
            (Some(part), None) => &mut v[part.name],
            (None, Some(i)) => &mut v[i],
            (None, None) => v,
        }
    }

    fn read(&self, spec: &Spec) -> Value {
        self.locate(&mut spec.get(self.param.name).clone()).clone()
    }

    fn write(&self, spec: &mut Spec, value: Value) -> Result<(), ExplorerError> {
        let mut whole = spec.get(self.param.name).clone();
        *self.locate(&mut whole) = value;
        spec.set(self.param.name, whole)
    }
}

/// The parts of a 3D supershape factor that variations move (the pair's modulus and exponent
/// only where that pair is chosen).
pub const FACTOR_KNOBS: [&str; 8] = ["m", "n1", "n2", "n3", "a", "b", "modulus", "pair_n"];

/// The [`FACTOR_KNOBS`] of the function pair.
const PAIR_KNOBS: [&str; 2] = ["modulus", "pair_n"];

/// Whether `param` is set and applies in `values` (a rhodonea's `k` only with a rhodonea,
/// spiral growth only with a spiral).
fn matters(param: &Param, values: &Value) -> bool {
    let applies = match param.when {
        None => true,
        Some((name, words)) => values[name].as_str().is_some_and(|w| words.contains(&w)),
    };
    param.vary && applies && !values[param.name].is_null()
}

/// The knobs of `spec`: every `vary` parameter that is set and matters.
fn knobs(spec: &Spec) -> Vec<Knob> {
    let values = serde_json::to_value(spec).expect("a spec serialises");
    let mut out = Vec::new();
    for param in spec.schema().params.iter().filter(|p| matters(p, &values)) {
        match param.ty {
            ParamType::Factor if values[param.name]["cpoints"].is_array() => {
                out.extend(cpoint_knobs(param, &values[param.name]["cpoints"], true));
            }
            ParamType::Factor => out.extend(
                factor_params()
                    .iter()
                    .filter(|part| FACTOR_KNOBS.contains(&part.name) && matters(part, &values[param.name]))
                    .map(|part| Knob { param, part: Some(part), index: None, factor_cpoints: false }),
            ),
            ParamType::CPoints => out.extend(cpoint_knobs(param, &values[param.name], false)),
            ParamType::Vec3 { .. } => out.extend((0..3).map(|i| Knob { param, part: None, index: Some(i), factor_cpoints: false })),
            ParamType::Numbers => {
                let count = values[param.name].as_array().map_or(0, Vec::len);
                out.extend((0..count).map(|i| Knob { param, part: None, index: Some(i), factor_cpoints: false }));
            }
            ParamType::Choice { .. } => {}
            _ => out.push(Knob { param, part: None, index: None, factor_cpoints: false }),
        }
    }
    out
}

/// The knobs of every C-point in `points`: the [`FACTOR_KNOBS`] that matter there, but not the
/// function pair's modulus or exponent, which every C-point shares.
fn cpoint_knobs(param: &'static Param, points: &Value, factor_cpoints: bool) -> Vec<Knob> {
    let points = points.as_array().map_or(&[][..], Vec::as_slice);
    points
        .iter()
        .enumerate()
        .flat_map(|(i, point)| {
            factor_params()
                .iter()
                .filter(move |part| FACTOR_KNOBS.contains(&part.name) && !PAIR_KNOBS.contains(&part.name) && matters(part, point))
                .map(move |part| Knob { param, part: Some(part), index: Some(i), factor_cpoints })
        })
        .collect()
}

/// Rounds to the decimals a compact code keeps exactly (a 14-bit mantissa, up to 3 decimals).
fn round_for_code(x: f64) -> f64 {
    let decimals = match x.abs() {
        a if a < 8.191 => 3,
        a if a < 81.91 => 2,
        a if a < 819.1 => 1,
        _ => 0,
    };
    let scale = 10f64.powi(decimals);
    (x * scale).round() / scale + 0.0
}

fn vary_real(x: f64, ty: ParamType, strength: f64, rng: &mut impl Rng) -> f64 {
    let (min, max, log) = match ty {
        ParamType::Number { min, max, log } | ParamType::Vec3 { min, max, log } => (min, max, log),
        _ => unreachable!("a real parameter"),
    };
    let (lo, hi) = (min.min(x), max.max(x));
    let moved = if log && x > 0.0 {
        x * (Normal::new(0.0, 0.35 * strength).expect("finite σ").sample(rng)).exp()
    } else {
        x + Normal::new(0.0, 0.1 * strength * (max - min)).expect("finite σ").sample(rng)
    };
    round_for_code(moved.clamp(lo, hi))
}

fn vary_symmetry(text: &str, rational: bool, strength: f64, rng: &mut impl Rng) -> Result<String, ExplorerError> {
    let m = supershape::curve::Symmetry::parse(text)?.value();
    let reach = (3.0 * strength).round().max(1.0) as i64;
    let step = rng.random_range(1..=reach) * if rng.random_bool(0.5) { 1 } else { -1 };
    Ok(if rational && rng.random_bool(1.0 / 3.0) {
        let q = rng.random_range(2..=6_i64);
        let p = ((m * q as f64).round() as i64 + step).max(1);
        format!("{p}/{q}")
    } else {
        ((m.round() as i64 + step).max(1)).to_string()
    })
}

fn vary_knob(spec: &mut Spec, knob: Knob, strength: f64, rng: &mut impl Rng) -> Result<(), ExplorerError> {
    let current = knob.read(spec);
    let moved = match knob.leaf().ty {
        // A 3D supershape's factors must close after one turn: integers only.
        ParamType::Symmetry => json!(vary_symmetry(current.as_str().unwrap_or("1"), knob.part.is_none(), strength, rng)?),
        // A polynomial's coefficient: a step on the scale of its own size.
        ParamType::Numbers => {
            let c = current.as_f64().unwrap_or(0.0);
            json!(round_for_code(c + Normal::new(0.0, 0.1 * strength * (1.0 + c.abs())).expect("finite σ").sample(rng)))
        }
        ty => json!(vary_real(current.as_f64().unwrap_or(1.0), ty, strength, rng)),
    };
    knob.write(spec, moved)
}

/// `count` distinct valid shapes near `spec`, each differing from it in one to three knobs.
/// `strength` ∈ (0, 4] scales every move (1: moderate).
pub fn variations(spec: &Spec, seed: u64, strength: f64, count: usize) -> Result<Vec<Variation>, ExplorerError> {
    if !(strength > 0.0 && strength <= 4.0) {
        return Err(ExplorerError::bad(format!("strength {strength} is out of range: give (0, 4]")));
    }
    let knobs = knobs(spec);
    if knobs.is_empty() {
        return Err(ExplorerError::bad(format!("a {} has no parameter to vary", spec.schema().kind)));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out: Vec<Variation> = Vec::with_capacity(count);
    // Invalid draws (an exponent pushed out of its domain) and repeats are drawn again; 100
    // draws per variation is far more than any shape needs, and bounds the work on odd ones.
    for _ in 0..100 * count {
        if out.len() == count {
            break;
        }
        let changes = match rng.random_range(0..10) {
            0..5 => 1,
            5..8 => 2,
            _ => 3,
        }
        .min(knobs.len());
        let mut candidate = spec.clone();
        let mut changed = Vec::new();
        let mut ok = true;
        while changed.len() < changes {
            let knob = knobs[rng.random_range(0..knobs.len())];
            if changed.contains(&knob.label()) {
                continue;
            }
            ok &= vary_knob(&mut candidate, knob, strength, &mut rng).is_ok();
            changed.push(knob.label());
        }
        if !ok || candidate == *spec || out.iter().any(|v| v.shape == candidate) {
            continue;
        }
        let Ok(shape) = candidate.to_shape() else { continue };
        let code = code::encode_text(&shape, Precision::Auto).ok();
        out.push(Variation { shape: candidate, code, changed });
    }
    if out.len() < count {
        return Err(ExplorerError::bad(format!("found only {} valid variations of this shape", out.len())));
    }
    Ok(out)
}
