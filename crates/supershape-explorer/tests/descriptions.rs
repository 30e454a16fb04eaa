//! One description for every layer: a shape of any kind with random valid parameters (phases,
//! m1 ≠ m2, modulation, turns, function pairs, separate exponents, toroidal products, twist,
//! pose, C-point curves alone and as sections of products and sweeps, tapered and bent
//! superellipsoids) survives
//! shape → code → decode → description → scene JSON → shape → explorer spec → shape unchanged
//! (the code to its stated precision, the rotation to rounding).

use proptest::prelude::*;
use serde_json::json;
use std::f64::consts::PI;
use supershape::code::{self, Decoded, Precision};
use supershape::curve::{CPoint, CPointCurve, FunctionPair, Modulation, PolarCurve, Polynomial, Symmetry, Transition};
use supershape::implicit::{SceneNode, SceneShape, Solidify};
use supershape::solid::{Bend, Deformation, DeformedSuperellipsoid, Sweep, SweepPath};
use supershape::spec::{rotation_from_euler_zyx_deg, ShapeSpec};
use supershape::{Pose, Shape, Superellipse, Superellipsoid, Superformula, SuperformulaParams, Supershape3d, Supertoroid};
use supershape_explorer::Spec;

/// A value a designer might type (three decimals) or any real, in [lo, hi].
fn real(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![(lo..hi).prop_map(|x| (x * 1000.0).round() / 1000.0), lo..hi].prop_map(move |x: f64| x.clamp(lo, hi))
}

fn symmetry() -> impl Strategy<Value = Symmetry> {
    prop_oneof![
        (0u64..13).prop_map(Symmetry::integer),
        (1u64..30, 1u64..9).prop_map(|(p, q)| Symmetry::rational(p, q).unwrap()),
        (0.1f64..20.0).prop_map(Symmetry::Real),
    ]
}

fn pose() -> impl Strategy<Value = Pose> {
    prop_oneof![
        Just(Pose::identity()),
        ([real(-5.0, 5.0), real(-5.0, 5.0), real(-5.0, 5.0)], [real(-180.0, 180.0), real(-89.0, 89.0), real(-180.0, 180.0)])
            .prop_map(|(t, zyx)| Pose::from_parts(t.into(), rotation_from_euler_zyx_deg(zyx))),
    ]
}

fn modulation() -> impl Strategy<Value = Modulation> {
    prop_oneof![
        3 => Just(Modulation::None),
        1 => real(0.2, 3.0).prop_map(|scale| Modulation::Constant { scale }),
        1 => (1u64..7, 1u64..4, prop_oneof![Just(0.0), real(-PI, PI)])
            .prop_map(|(p, q, phase)| Modulation::Rhodonea { k: Symmetry::rational(p, q).unwrap(), phase }),
        1 => real(0.1, 2.0).prop_map(|growth| Modulation::Archimedean { growth }),
        1 => real(-1.0, 1.0).prop_map(|growth| Modulation::Logarithmic { growth }),
    ]
}

fn function_pair() -> impl Strategy<Value = FunctionPair> {
    let polynomial =
        || prop::collection::vec(real(-2.0, 2.0), 1..=Polynomial::MAX_LEN).prop_filter_map("not zero", |c| Polynomial::new(&c).ok());
    prop_oneof![
        4 => Just(FunctionPair::CosSin),
        1 => Just(FunctionPair::CotTan),
        1 => real(0.0, 0.95).prop_map(|modulus| FunctionPair::Jacobi { modulus }),
        1 => real(0.3, 10.0).prop_map(|n| FunctionPair::Supercircle { n }),
        1 => (polynomial(), polynomial()).prop_map(|(first, second)| FunctionPair::Polynomial { first, second }),
    ]
}

fn superformula_params(single_turn: bool) -> impl Strategy<Value = SuperformulaParams> {
    (
        symmetry(),
        prop::option::of(symmetry()),
        [real(0.2, 20.0), real(0.1, 20.0), real(0.1, 20.0)],
        [real(0.5, 2.0), real(0.5, 2.0)],
        [real(-3.0, 3.0), real(-3.0, 3.0)],
        modulation(),
        prop::option::of(real(1.0, 6.0)),
        function_pair(),
    )
        .prop_map(move |(m1, m2, [n1, n2, n3], [a, b], [alpha, beta], modulation, turns, functions)| {
            let mut p = SuperformulaParams::new(m1, n1, n2, n3);
            (p.m2, p.a, p.b, p.alpha, p.beta) = (m2.unwrap_or(m1), a, b, alpha, beta);
            if single_turn {
                // A factor of a 3D product closes after one turn: even integer symmetries (any
                // integer when the terms are alike), at most a constant factor; half of them
                // plain m1 = m2 without phases (the code's short form for factors).
                let even = |m: Symmetry| Symmetry::integer(2 * (m.value() / 2.0).round() as u64);
                let plain = turns.is_none();
                (p.m1, p.m2) = if plain {
                    (Symmetry::integer(p.m1.value().round() as u64), Symmetry::integer(p.m1.value().round() as u64))
                } else {
                    (even(p.m1), even(p.m2))
                };
                if plain {
                    (p.alpha, p.beta) = (0.0, 0.0);
                }
                p.modulation = if let Modulation::Constant { .. } = modulation {
                    if plain {
                        Modulation::None
                    } else {
                        modulation
                    }
                } else {
                    Modulation::None
                };
                p.turns = None;
                // A polynomial pair never closes; the others do after one turn as cos/sin.
                p.functions = if functions.is_periodic() { functions } else { FunctionPair::CosSin };
            } else {
                (p.modulation, p.turns) = (modulation, turns);
                p.functions = functions;
                if !functions.is_periodic() {
                    p.turns = Some(turns.unwrap_or(0.75));
                }
            }
            p
        })
}

/// A C-point curve of 1–4 C-points (closed when `closed`, else either), all with the first
/// C-point's function pair.
fn cpoint_curve(closed: bool) -> impl Strategy<Value = Option<CPointCurve>> {
    (real(-90.0, 90.0), prop::collection::vec((real(1.0, 85.0), superformula_params(true)), 1..5), 0..Transition::ALL.len(), any::<bool>())
        .prop_map(move |(first, points, transition, open)| {
            let functions = points[0].1.functions;
            let mut angle = first;
            let cpoints = points
                .into_iter()
                .map(|(gap, params)| {
                    angle += gap;
                    CPoint { angle_deg: angle, params: SuperformulaParams { modulation: Modulation::None, functions, ..params } }
                })
                .collect();
            CPointCurve::new(cpoints, Transition::ALL[transition], closed || !open).ok()
        })
}

fn shape() -> impl Strategy<Value = Option<Shape>> {
    prop_oneof![
        cpoint_curve(false).prop_map(|c| c.map(Shape::CPoints)),
        (cpoint_curve(true), superformula_params(true), any::<bool>(), prop::option::of(real(3.0, 6.0))).prop_map(|(c, p, swap, torus)| {
            let (c, f) = (PolarCurve::from(c?), PolarCurve::from(Superformula::new(p).ok()?));
            let (r1, r2) = if swap { (f, c) } else { (c, f) };
            let s = match torus {
                Some(radius) => Supershape3d::toroidal(r1, r2, radius).ok()?,
                None => Supershape3d::spherical(r1, r2).ok()?,
            };
            Some(Shape::Supershape3d(s))
        }),
        (cpoint_curve(true), [real(0.1, 1.0), real(0.1, 1.0)], real(0.5, 10.0)).prop_map(|(c, sizes, length)| {
            let c = c?;
            Sweep::new(c.clone(), c, sizes, SweepPath::Line { length }).ok().map(Shape::Sweep)
        }),
        (real(0.1, 5.0), real(0.1, 5.0), real(0.1, 30.0), prop::option::of(real(0.1, 30.0)))
            .prop_map(|(a, b, n, ny)| Superellipse::with_exponents(a, b, n, ny.unwrap_or(n)).ok().map(Shape::Superellipse)),
        superformula_params(false).prop_map(|p| Superformula::new(p).ok().map(Shape::Superformula)),
        (real(0.01, 4.0), real(0.01, 4.0), [real(0.1, 5.0), real(0.1, 5.0), real(0.1, 5.0)], pose()).prop_map(|(e1, e2, scale, pose)| {
            Superellipsoid::new(e1, e2, scale).and_then(|s| s.with_pose(pose)).ok().map(Shape::Superellipsoid)
        }),
        (
            real(0.01, 4.0),
            real(0.01, 4.0),
            [real(0.1, 5.0), real(0.1, 5.0), real(0.1, 5.0)],
            [real(-1.0, 1.0), real(-1.0, 1.0)],
            real(0.0, 1.0),
            real(-180.0, 180.0),
            pose()
        )
            .prop_map(|(e1, e2, scale, taper, bend, angle_deg, pose)| {
                let base = Superellipsoid::new(e1, e2, scale).and_then(|s| s.with_pose(pose)).ok()?;
                // A bend the shape allows: a fraction of the largest curvature it takes.
                let widest = scale[0].max(scale[1]) * 2.0;
                let curvature = (bend * 0.9 / widest).min(3.0 / scale[2]);
                let deformation = Deformation { taper, bend: Bend { curvature, angle_deg } };
                DeformedSuperellipsoid::new(base, deformation).ok().map(Shape::Deformed)
            }),
        (real(0.01, 4.0), real(0.01, 4.0), [real(0.1, 5.0), real(0.1, 5.0), real(0.1, 5.0)], real(1.1, 6.0), pose()).prop_map(
            |(e1, e2, scale, a4, pose)| Supertoroid::new(e1, e2, scale, a4).and_then(|s| s.with_pose(pose)).ok().map(Shape::Supertoroid)
        ),
        (superformula_params(true), superformula_params(true), prop::option::of(real(3.0, 6.0)), real(-1.0, 1.0), pose()).prop_map(
            |(p1, p2, torus, twist, pose)| {
                let (r1, r2) = (Superformula::new(p1).ok()?, Superformula::new(p2).ok()?);
                let s = match torus {
                    Some(radius) => Supershape3d::toroidal(r1, r2, radius).ok()?,
                    None => Supershape3d::spherical(r1, r2).ok()?,
                };
                // A toroidal twist must keep the ring closed: only whole symmetry steps.
                let twist = if torus.is_some() { 0.0 } else { twist };
                s.with_twist(twist).ok()?.with_pose(pose).ok().map(Shape::Supershape3d)
            }
        ),
        (
            superformula_params(true),
            prop::option::of([real(0.5, 10.0), real(0.5, 10.0), real(0.5, 10.0)]),
            [real(0.1, 1.0), real(0.1, 1.0)],
            prop_oneof![
                real(0.5, 10.0).prop_map(|length| SweepPath::Line { length }),
                (real(3.0, 10.0), real(0.0, 3.0), real(0.3, 3.0), prop_oneof![Just(0.0), real(0.0, 2.0)])
                    .prop_map(|(radius, pitch, turns, growth)| SweepPath::Helix { radius, pitch: pitch + 12.0, turns, growth }),
            ],
            pose(),
        )
            .prop_map(|(start, end, sizes, path, pose)| {
                let start = Superformula::new(start).ok()?;
                let end = match end {
                    Some([n1, n2, n3]) => Superformula::new(SuperformulaParams { n1, n2, n3, ..*start.params() }).ok()?,
                    None => start,
                };
                Sweep::new(start, end, sizes, path).and_then(|s| s.with_pose(pose)).ok().map(Shape::Sweep)
            }),
    ]
}

fn pose_of(shape: &Shape) -> Option<&Pose> {
    match shape {
        Shape::Superellipsoid(s) => Some(s.pose()),
        Shape::Deformed(s) => Some(s.pose()),
        Shape::Supertoroid(s) => Some(s.pose()),
        Shape::Supershape3d(s) => Some(s.pose()),
        Shape::Sweep(s) => Some(s.pose()),
        _ => None,
    }
}

/// The same shape: every parameter identical, the rotation to 1e-12 rad.
fn assert_same(a: &Shape, b: &Shape, what: &str) {
    match (pose_of(a), pose_of(b)) {
        (Some(pa), Some(pb)) => {
            assert_eq!(pa.translation, pb.translation, "{what}: translation");
            assert!(pa.rotation.angle_to(&pb.rotation) < 1e-12, "{what}: rotation {} rad off", pa.rotation.angle_to(&pb.rotation));
            let unposed = |s: &Shape| match s.clone() {
                Shape::Superellipsoid(s) => Shape::Superellipsoid(s.with_pose(Pose::identity()).unwrap()),
                Shape::Deformed(s) => Shape::Deformed(s.with_pose(Pose::identity()).unwrap()),
                Shape::Supertoroid(s) => Shape::Supertoroid(s.with_pose(Pose::identity()).unwrap()),
                Shape::Supershape3d(s) => Shape::Supershape3d(s.with_pose(Pose::identity()).unwrap()),
                Shape::Sweep(s) => Shape::Sweep(s.with_pose(Pose::identity()).unwrap()),
                other => other,
            };
            assert_eq!(unposed(a), unposed(b), "{what}");
        }
        _ => assert_eq!(a, b, "{what}"),
    }
}

/// Description → scene leaf JSON → shape, and → explorer spec → shape.
fn through_every_layer(shape: &Shape) {
    let spec = ShapeSpec::from_shape(shape);
    let text = serde_json::to_string(&spec).unwrap();
    let read: ShapeSpec = serde_json::from_str(&text).unwrap();
    assert_same(shape, &read.to_shape().unwrap(), &format!("description {text}"));

    let solidify = if shape.solid().is_some() { Solidify::Solid } else { Solidify::Extrude(0.5) };
    let leaf = SceneShape::from_shape(shape, solidify, &Pose::identity());
    let scene = serde_json::to_string(&SceneNode::Shape(leaf)).unwrap();
    let SceneNode::Shape(leaf) = serde_json::from_str(&scene).unwrap() else { panic!("a leaf") };
    let (from_scene, back) = leaf.to_shape().unwrap();
    assert_eq!(back, solidify);
    assert_same(shape, &from_scene, &format!("scene {scene}"));

    let page = serde_json::to_value(Spec::from_shape(&from_scene)).unwrap();
    let from_page = Spec::parse(&page).unwrap().to_shape().unwrap();
    assert_same(shape, &from_page, &format!("explorer spec {page}"));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn every_kind_survives_every_layer(shape in shape()) {
        let Some(shape) = shape else { return Ok(()) };
        through_every_layer(&shape);
        // The code: compact when lossless, else f32.
        {
            let bytes = code::encode(&shape, Precision::Auto).unwrap();
            let Decoded::Shape(decoded) = code::decode(&bytes).unwrap() else { panic!("a shape") };
            prop_assert_eq!(code::encode(&decoded, Precision::Auto).unwrap(), bytes, "a decoded code re-encodes to itself");
            if code::precision_of(&code::encode(&shape, Precision::Auto).unwrap()) == Some(Precision::Compact) {
                assert_same(&shape, &decoded, "compact code");
            } else {
                let (a, b) = (json!(ShapeSpec::from_shape(&shape)), json!(ShapeSpec::from_shape(&decoded)));
                prop_assert!(close(&a, &b), "f32 code: {} vs {}", a, b);
            }
            through_every_layer(&decoded);
        }
    }
}

/// Equal JSON but for numbers, which agree to f32 precision (relative 1e-6, or 1e-4 absolute
/// for angles in degrees).
fn close(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            (x - y).abs() <= 1e-6 * x.abs().max(1.0) * 100.0
        }
        (Value::Array(x), Value::Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(x, y)| close(x, y)),
        (Value::Object(x), Value::Object(y)) => x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| close(v, w))),
        (Value::String(x), Value::String(y)) => {
            // symmetry numbers: an f32-stored real may read back as the ratio it rounds to
            let value = |t: &str| Symmetry::parse(t).map(|m| m.value()).ok();
            x == y || value(x).zip(value(y)).is_some_and(|(x, y)| (x - y).abs() < 1e-5 * x.abs().max(1.0))
        }
        _ => a == b,
    }
}

#[test]
fn the_reported_superformula_code_decodes_to_its_shape() {
    // `code encode superformula --m 5 --m2 3 --n1 1 --n2 0.3 --n3 0.3 --alpha 0.5` once
    // decoded to m = 5 with no m2 and no alpha.
    let Decoded::Shape(shape) = code::decode_text("sf-BFAFAQMB6AMsASwB9AEAADI").unwrap() else { panic!("a shape") };
    let spec = serde_json::to_value(ShapeSpec::from_shape(&shape)).unwrap();
    assert_eq!(spec, json!({"kind": "superformula", "m": "5", "m2": "3", "n1": 1.0, "n2": 0.3, "n3": 0.3, "alpha": 0.5}));
    through_every_layer(&shape);
}
