//! Shape codes: exact round trips, sizes, and clear errors for every kind of damage.

use proptest::prelude::*;
use supershape::code::{self, Decoded, Precision};
use supershape::implicit::{Scene, SceneNode};
use supershape::solid::Supershape3d;
use supershape::spec::ParamValue;
use supershape::{Pose, Shape, Superellipse, Superellipsoid, Superformula, SuperformulaParams, Supertoroid, Symmetry};

fn placed(t: [f64; 3], zyx_deg: [f64; 3]) -> Pose {
    supershape::spec::Placement { translation: Some(t), euler_zyx_deg: Some(zyx_deg), rotation: None }.pose().unwrap()
}

fn samples() -> Vec<Shape> {
    let sf = |m: &str, n: [f64; 3]| Superformula::new(SuperformulaParams::new(Symmetry::parse(m).unwrap(), n[0], n[1], n[2])).unwrap();
    let mut lopsided = SuperformulaParams::new(Symmetry::parse("7/6").unwrap(), 0.3, 0.3, 0.3);
    (lopsided.a, lopsided.b, lopsided.alpha) = (1.5, 0.75, 0.25);
    vec![
        Shape::Superellipse(Superellipse::new(2.0, 1.0, 4.394).unwrap()),
        Shape::Superformula(sf("6", [1.0, 7.0, 8.0])),
        Shape::Superformula(Superformula::new(lopsided).unwrap()),
        Shape::Superellipsoid(
            Superellipsoid::new(0.1, 1.5, [1.0, 2.0, 0.25]).unwrap().with_pose(placed([0.5, -1.25, 3.0], [90.0, 0.0, 45.0])).unwrap(),
        ),
        Shape::Supertoroid(
            Supertoroid::new(0.5, 1.0, [1.0, 1.0, 0.5], 3.0).unwrap().with_pose(placed([0.0, 0.0, 1.5], [0.0, 30.0, 0.0])).unwrap(),
        ),
        Shape::Supershape3d(Supershape3d::spherical(sf("6", [1.0, 7.0, 8.0]), sf("4", [12.0, 15.0, 15.0])).unwrap()),
        Shape::Supershape3d(
            Supershape3d::toroidal(sf("4", [2.0, 2.0, 2.0]), sf("4", [10.0, 10.0, 10.0]), 3.0)
                .unwrap()
                .with_twist(0.25)
                .unwrap()
                .with_pose(placed([1.0, 2.0, 3.0], [10.0, 20.0, 30.0]))
                .unwrap(),
        ),
    ]
}

#[test]
fn typed_values_round_trip_exactly_in_compact_codes() {
    for shape in samples() {
        let bytes = code::encode(&shape, Precision::Auto).unwrap();
        assert_eq!(bytes[0] & 1, 0, "{} should be compact", shape.kind());
        let limit = if matches!(shape, Shape::Superellipse(_) | Shape::Superformula(_)) { 20 } else { 40 };
        assert!(bytes.len() <= limit, "{}: {} bytes", shape.kind(), bytes.len());
        let text = code::to_text(&bytes).unwrap();
        assert!(text.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_'), "{text}");
        let Decoded::Shape(back) = code::decode_text(&text).unwrap() else { panic!("not a shape") };
        match (&shape, &back) {
            // rotations are rebuilt from their angles: equal to rounding
            (Shape::Superellipsoid(a), Shape::Superellipsoid(b)) => {
                assert_eq!((a.eps1(), a.eps2(), a.scale()), (b.eps1(), b.eps2(), b.scale()));
                assert!(a.pose().rotation.angle_to(&b.pose().rotation) < 1e-12);
                assert_eq!(a.pose().translation, b.pose().translation);
            }
            (Shape::Supertoroid(_), _) | (Shape::Supershape3d(_), _) => assert_eq!(shape.kind(), back.kind()),
            _ => assert_eq!(shape, back),
        }
        // a decoded code re-encodes to the same bytes
        assert_eq!(code::encode(&back, Precision::Auto).unwrap(), bytes, "{}", shape.kind());
    }
}

#[test]
fn untypable_values_fall_back_to_f32() {
    let s = Shape::Superellipsoid(Superellipsoid::new(0.123456789, 1.0, [1.234567, 1.0, 1.0]).unwrap());
    let bytes = code::encode(&s, Precision::Auto).unwrap();
    assert_eq!(bytes[0] & 1, 1);
    let Decoded::Shape(Shape::Superellipsoid(back)) = code::decode(&bytes).unwrap() else { panic!() };
    assert_eq!(back.eps1(), 0.123456789_f64 as f32 as f64);
    assert_eq!(back.scale()[0], 1.234567_f64 as f32 as f64);
    // forced compact rounds to 3–4 digits
    let compact = code::encode(&s, Precision::Compact).unwrap();
    let Decoded::Shape(Shape::Superellipsoid(c)) = code::decode(&compact).unwrap() else { panic!() };
    assert_eq!(c.eps1(), 0.123);
    assert_eq!(c.scale()[0], 1.235);
}

#[test]
fn ratios_beyond_u16_terms_round_trip_exactly() {
    // A real m the shape recognises as a ratio with large terms (the CI's proptest found
    // 19.598125064386526 = 190239/9707) once had no code at all; as a closed curve it must stay
    // that ratio, not become an irrational f32 that never closes.
    for (p, q) in [(190239, 9707), (70000, 3), (1_000_000, 3)] {
        let m = Symmetry::rational(p, q).unwrap();
        let shape = Shape::Superformula(Superformula::new(SuperformulaParams::new(m, 0.2, 0.1, 0.1)).unwrap());
        let bytes = code::encode(&shape, Precision::Auto).unwrap();
        assert_eq!(bytes[0] & 1, 0, "{p}/{q}: exact, so compact");
        let Decoded::Shape(back) = code::decode(&bytes).unwrap() else { panic!("a shape") };
        assert_eq!(back, shape, "{p}/{q}");
        assert_eq!(code::encode(&back, Precision::Auto).unwrap(), bytes, "{p}/{q} re-encodes to itself");
    }
}

#[test]
fn damaged_codes_are_errors() {
    let bytes = code::encode(&samples()[3], Precision::Auto).unwrap();
    // every single-byte corruption is caught by the CRC
    for i in 0..bytes.len() {
        for flip in [1u8, 0x10, 0x80, 0xFF] {
            let mut b = bytes.clone();
            b[i] ^= flip;
            assert!(code::decode(&b).is_err(), "byte {i} ^ {flip:#x} accepted");
        }
    }
    for n in 0..bytes.len() {
        assert!(code::decode(&bytes[..n]).is_err(), "truncated to {n} accepted");
    }
    let text = code::to_text(&bytes).unwrap();
    for bad in ["", "sq", "sq-", "xx-AAAA", "st-", "sq-!!!!", &format!("{text}A"), &format!("sf{}", &text[2..]), &text[..text.len() - 2]] {
        let err = code::decode_text(bad).unwrap_err();
        assert!(err.to_string().starts_with("invalid shape code"), "{bad:?}: {err}");
    }
    // a newer version is refused by name
    let mut newer = bytes[..bytes.len() - 1].to_vec();
    newer[0] |= 1 << 5;
    newer.push(crc8(&newer));
    assert!(code::decode(&newer).unwrap_err().to_string().contains("version"));
    // over-long: extra bytes before a valid check byte
    let mut long = bytes[..bytes.len() - 1].to_vec();
    long.extend_from_slice(&[0, 0]);
    long.push(crc8(&long));
    assert!(code::decode(&long).unwrap_err().to_string().contains("unexpected bytes"));
    // a valid frame with out-of-range parameters is a typed parameter error, not a panic
    let mut zero_scale = bytes[..bytes.len() - 1].to_vec();
    zero_scale[6] = 0;
    zero_scale[7] = 0;
    zero_scale.push(crc8(&zero_scale));
    assert!(matches!(code::decode(&zero_scale), Err(supershape::Error::InvalidParameter { .. })));
}

fn crc8(bytes: &[u8]) -> u8 {
    // CRC-8/SMBUS, polynomial 0x07, written out independently of the codec
    bytes.iter().fold(0u8, |mut c, &b| {
        c ^= b;
        for _ in 0..8 {
            c = if c & 0x80 != 0 { (c << 1) ^ 0x07 } else { c << 1 };
        }
        c
    })
}

#[test]
fn scenes_encode_sixteen_shapes_in_under_500_bytes() {
    let mut children = Vec::new();
    for i in 0..16 {
        let x = i as f64 * 0.75;
        children.push(format!(
            r#"{{"op":"shape","kind":"superellipsoid","eps1":{},"eps2":{},"scale":[0.5,0.4,{}],"translation":[{x},0,0],"euler_zyx_deg":[{},0,0]}}"#,
            (i + 1) as f64 / 10.0,
            1.5,
            (30 + 5 * i) as f64 / 100.0,
            15 * i
        ));
    }
    let json = format!(r#"{{"root":{{"op":"union","blend":{{"type":"smooth","radius":0.1}},"children":[{}]}}}}"#, children.join(","));
    let scene: Scene = serde_json::from_str(&json).unwrap();
    let bytes = code::encode_scene(&scene.root, Precision::Auto).unwrap();
    assert!(bytes.len() < 500, "{} bytes", bytes.len());
    let Decoded::Scene(back) = code::decode_text(&code::to_text(&bytes).unwrap()).unwrap() else { panic!() };
    assert_eq!(back.leaf_count(), 16);
    assert_eq!(code::encode_scene(&back, Precision::Auto).unwrap(), bytes);
    let SceneNode::Union(op) = &back else { panic!() };
    let SceneNode::Shape(leaf) = &op.children[5] else { panic!() };
    assert_eq!(leaf.spec.get("eps1"), Some(&ParamValue::Number(0.6)));
    assert_eq!(leaf.spec.get("translation"), Some(&ParamValue::Vec3([3.75, 0.0, 0.0])));
}

proptest! {
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..64)) {
        let _ = code::decode(&bytes);
    }

    #[test]
    fn precise_codes_hold_f32(e1 in 0.01f64..4.0, e2 in 0.01f64..4.0, a in 0.01f64..100.0, z in -50.0f64..50.0) {
        let s = Shape::Superellipsoid(Superellipsoid::new(e1, e2, [a, 1.0, 2.0]).unwrap().with_pose(Pose::translation(0.0, 0.0, z)).unwrap());
        let bytes = code::encode(&s, Precision::Precise).unwrap();
        let Decoded::Shape(Shape::Superellipsoid(b)) = code::decode(&bytes).unwrap() else { panic!() };
        prop_assert_eq!(b.eps1(), e1 as f32 as f64);
        prop_assert_eq!(b.scale()[0], a as f32 as f64);
        prop_assert_eq!(b.pose().translation.z, z as f32 as f64);
        prop_assert_eq!(code::encode(&Shape::Superellipsoid(b), Precision::Precise).unwrap(), bytes);
    }
}

#[test]
fn a_supershape_with_general_factors_has_a_lossless_code() {
    use supershape::curve::{Modulation, Symmetry};
    use supershape::{Superformula, SuperformulaParams, Supershape3d};
    let mut p1 = SuperformulaParams::new(Symmetry::integer(6), 1.0, 7.0, 8.0);
    (p1.m2, p1.alpha, p1.beta) = (Symmetry::integer(4), 0.25, -0.5);
    let mut p2 = SuperformulaParams::new(Symmetry::integer(4), 12.0, 15.0, 15.0);
    (p2.modulation, p2.turns) = (Modulation::Constant { scale: 1.5 }, Some(1.0));
    let s = Supershape3d::spherical(Superformula::new(p1).unwrap(), Superformula::new(p2).unwrap()).unwrap().with_twist(0.25).unwrap();
    let shape = Shape::Supershape3d(s);
    let bytes = code::encode(&shape, Precision::Auto).unwrap();
    assert_eq!(code::precision_of(&bytes), Some(Precision::Compact));
    assert!(bytes.len() <= 40, "{} bytes", bytes.len());
    assert_eq!(code::decode(&bytes).unwrap(), Decoded::Shape(shape));
}

/// C-point curves: a few bytes per C-point, exact round trips, every transition and closure.
#[test]
fn cpoint_curves_round_trip_in_a_few_bytes_per_cpoint() {
    use supershape::curve::{CPoint, CPointCurve, Transition};
    let sf = |m: &str, n: [f64; 3]| SuperformulaParams::new(Symmetry::parse(m).unwrap(), n[0], n[1], n[2]);
    let mut lopsided = sf("5", [0.5, 1.7, 1.7]);
    (lopsided.a, lopsided.b, lopsided.alpha) = (1.5, 0.75, 0.25);
    let four = vec![
        CPoint { angle_deg: 0.0, params: sf("4", [100.0, 100.0, 100.0]) },
        CPoint { angle_deg: 100.0, params: sf("5", [0.4, 1.7, 1.7]) },
        CPoint { angle_deg: 190.0, params: sf("3", [2.0, 4.0, 4.0]) },
        CPoint { angle_deg: 275.5, params: lopsided },
    ];
    for transition in Transition::ALL {
        for closed in [true, false] {
            let shape = Shape::CPoints(CPointCurve::new(four.clone(), transition, closed).unwrap());
            let bytes = code::encode(&shape, Precision::Auto).unwrap();
            assert_eq!(bytes[0] & 1, 0, "compact");
            assert!(bytes.len() <= 60, "four C-points in {} bytes", bytes.len());
            let text = code::to_text(&bytes).unwrap();
            assert!(text.starts_with("cp-") && text.len() < 100, "{text}");
            assert_eq!(code::decode_text(&text).unwrap(), Decoded::Shape(shape.clone()));
            assert_eq!(supershape::spec::ShapeSpec::from_shape(&shape).to_shape().unwrap(), shape);
        }
    }
    // 11 bytes per plain C-point plus 4, as the format documentation says.
    let two = Shape::CPoints(CPointCurve::new(four[1..3].to_vec(), Transition::Smoothstep, true).unwrap());
    assert_eq!(code::encode(&two, Precision::Auto).unwrap().len(), 26);
}

/// Function pairs: the extras byte and the pair's parameters, exact in compact codes.
#[test]
fn function_pairs_round_trip_in_three_bytes_or_so() {
    use supershape::curve::{FunctionPair, Polynomial};
    let plain = SuperformulaParams::new(Symmetry::integer(6), 1.0, 4.0, 4.0);
    let size = |functions: FunctionPair, turns: Option<f64>| {
        let shape = Shape::Superformula(Superformula::new(SuperformulaParams { functions, turns, ..plain }).unwrap());
        let bytes = code::encode(&shape, Precision::Auto).unwrap();
        assert_eq!(bytes[0] & 1, 0, "compact");
        assert_eq!(code::decode(&bytes).unwrap(), Decoded::Shape(shape.clone()), "{functions:?}");
        bytes.len()
    };
    let base = size(FunctionPair::CosSin, None);
    assert_eq!(size(FunctionPair::CotTan, None), base + 1, "the extras byte");
    assert_eq!(size(FunctionPair::Jacobi { modulus: 0.9 }, None), base + 3, "extras byte and a real");
    assert_eq!(size(FunctionPair::Supercircle { n: 0.75 }, None), base + 3);
    let first = Polynomial::new(&[1.0, 0.0, -0.5]).unwrap();
    let second = Polynomial::new(&[0.0, 1.0]).unwrap();
    // extras, turns, the lengths byte and five coefficients.
    assert_eq!(size(FunctionPair::Polynomial { first, second }, Some(0.5)), base + 1 + 2 + 1 + 10);
    // A pair number beyond the five, and the unused bit 6 of the extras byte, are errors.
    let shape = Shape::Superformula(Superformula::new(SuperformulaParams { functions: FunctionPair::CotTan, ..plain }).unwrap());
    let bytes = code::encode(&shape, Precision::Auto).unwrap();
    let extras = bytes.iter().rposition(|b| *b == 1 << 3).expect("the extras byte of cot/tan");
    for bad in [7u8 << 3, 1 << 3 | 1 << 6] {
        let mut damaged = bytes.clone();
        damaged[extras] = bad;
        let last = damaged.len() - 1;
        damaged[last] = crc8(&damaged[..last]);
        assert!(code::decode(&damaged).is_err(), "extras byte {bad:#x}");
    }
}

/// Sweeps: a kind with a code (kind 7, `sw-`), exact in compact form, the sizes stated.
#[test]
fn sweeps_round_trip_in_a_few_bytes() {
    use supershape::solid::{Sweep, SweepPath};
    let star = Superformula::new(SuperformulaParams::new(Symmetry::integer(8), 1.0, 4.0, 4.0)).unwrap();
    let rounder = Superformula::new(SuperformulaParams::new(Symmetry::integer(8), 3.0, 4.0, 4.0)).unwrap();
    let cases = [
        (Sweep::new(star, star, [1.0, 1.0], SweepPath::Line { length: 4.0 }).unwrap(), 14),
        (Sweep::new(star, rounder, [0.6, 0.4], SweepPath::Line { length: 4.0 }).unwrap(), 14 + 9 + 4),
        (
            Sweep::new(star, star, [0.3, 0.3], SweepPath::Helix { radius: 1.5, pitch: 1.5, turns: 3.0, growth: 0.25 })
                .unwrap()
                .with_pose(placed([1.0, 0.0, -2.0], [90.0, 0.0, 0.0]))
                .unwrap(),
            14 + 4 + 6 + 12,
        ),
    ];
    for (sweep, size) in cases {
        let shape = Shape::Sweep(sweep);
        let bytes = code::encode(&shape, Precision::Auto).unwrap();
        assert_eq!(bytes[0] & 1, 0, "compact");
        assert_eq!(bytes.len(), size, "{shape:?}");
        let text = code::to_text(&bytes).unwrap();
        assert!(text.starts_with("sw-"), "{text}");
        assert_eq!(code::decode_text(&text).unwrap(), Decoded::Shape(shape.clone()));
        assert_eq!(supershape::spec::ShapeSpec::from_shape(&shape).to_shape().unwrap(), shape);
    }
}

/// C-point curves as product factors and sweep cross-sections: a section whose first byte has
/// bit 0 set is a C-point curve's body (2 + 11 bytes per plain C-point); exact round trips
/// through codes and through JSON descriptions.
#[test]
fn cpoint_sections_round_trip() {
    use supershape::curve::{CPoint, CPointCurve, Transition};
    use supershape::solid::{Sweep, SweepPath};
    let sf = |m: &str, n: [f64; 3]| SuperformulaParams::new(Symmetry::parse(m).unwrap(), n[0], n[1], n[2]);
    let section = |points: &[(f64, SuperformulaParams)]| {
        CPointCurve::new(points.iter().map(|&(angle_deg, params)| CPoint { angle_deg, params }).collect(), Transition::Cosine, true)
            .unwrap()
    };
    let three_five = section(&[(0.0, sf("3", [2.0, 4.0, 4.0])), (180.0, sf("5", [2.0, 7.0, 7.0]))]);
    let square_star = section(&[(0.0, sf("4", [100.0, 100.0, 100.0])), (180.0, sf("4", [0.6, 1.5, 1.5]))]);
    let later = section(&[(20.0, sf("4", [50.0, 60.0, 60.0])), (170.0, sf("4", [1.5, 2.0, 2.0]))]);
    let circle = Superformula::new(sf("4", [2.0, 2.0, 2.0])).unwrap();
    let cases = [
        // header, flags, the C-point section (2 + 2·11), the superformula's body (9), check byte
        (Shape::Supershape3d(Supershape3d::spherical(three_five.clone(), circle).unwrap()), 2 + 24 + 9 + 1),
        (Shape::Supershape3d(Supershape3d::toroidal(circle, square_star.clone(), 3.0).unwrap()), 2 + 9 + 24 + 2 + 1),
        (Shape::Supershape3d(Supershape3d::spherical(three_five, square_star.clone()).unwrap()), 2 + 24 + 24 + 1),
        (
            Shape::Sweep(Sweep::new(square_star.clone(), square_star.clone(), [1.0, 1.0], SweepPath::Line { length: 2.0 }).unwrap()),
            2 + 24 + 2 + 1,
        ),
        (Shape::Sweep(Sweep::new(square_star, later, [1.0, 0.5], SweepPath::Line { length: 2.0 }).unwrap()), 2 + 48 + 4 + 2 + 1),
    ];
    for (shape, size) in cases {
        let bytes = code::encode(&shape, Precision::Auto).unwrap();
        assert_eq!(bytes[0] & 1, 0, "compact");
        assert_eq!(bytes.len(), size, "{shape:?}");
        assert_eq!(code::decode(&bytes).unwrap(), Decoded::Shape(shape.clone()));
        let spec = supershape::spec::ShapeSpec::from_shape(&shape);
        let json = serde_json::to_value(&spec).unwrap();
        let back = supershape::spec::ShapeSpec::from_json(&json).unwrap();
        assert_eq!(back.to_shape().unwrap(), shape, "{json}");
    }
    // A section's low flags other than 0 (superformula) and 1 (C-point curve) are errors.
    let shape = Shape::Supershape3d(Supershape3d::spherical(section(&[(0.0, sf("4", [2.0, 2.0, 2.0]))]), circle).unwrap());
    let mut bytes = code::encode(&shape, Precision::Auto).unwrap();
    assert_eq!(bytes[2] & 15, 1, "the C-point section's flags");
    bytes[2] = bytes[2] & !15 | 2;
    let last = bytes.len() - 1;
    bytes[last] = crc8(&bytes[..last]);
    assert!(code::decode(&bytes).is_err());
    // A nested description of another kind is refused.
    let wrong = serde_json::json!({"kind": "supershape3d", "r1": {"kind": "superellipsoid"}, "r2": {"m": 4, "n1": 2, "n2": 2, "n3": 2}});
    assert!(supershape::spec::ShapeSpec::from_json(&wrong).is_err());
}

/// Deformed superellipsoids: the superellipsoid's code with a taper (+4 bytes) and a bend (+4),
/// exact round trips through codes and descriptions; no deformation is the plain code.
#[test]
fn deformed_superellipsoids_round_trip_in_a_few_more_bytes() {
    use supershape::solid::{Bend, Deformation, DeformedSuperellipsoid};
    let base = Superellipsoid::new(0.5, 1.5, [1.0, 2.0, 3.0]).unwrap();
    let plain = code::encode(&Shape::Superellipsoid(base), Precision::Auto).unwrap().len();
    let with = |taper: [f64; 2], curvature: f64, angle_deg: f64| {
        Shape::Deformed(DeformedSuperellipsoid::new(base, Deformation { taper, bend: Bend { curvature, angle_deg } }).unwrap())
    };
    for (shape, size) in
        [(with([0.5, -0.25], 0.0, 0.0), plain + 4), (with([0.0, 0.0], 0.2, 90.0), plain + 4), (with([-1.0, 0.75], 0.125, -30.5), plain + 8)]
    {
        let bytes = code::encode(&shape, Precision::Auto).unwrap();
        assert_eq!(bytes[0] & 1, 0, "compact");
        assert_eq!(bytes.len(), size, "{shape:?}");
        let text = code::to_text(&bytes).unwrap();
        assert!(text.starts_with("sq-"), "{text}");
        assert_eq!(code::decode_text(&text).unwrap(), Decoded::Shape(shape.clone()));
        let spec = supershape::spec::ShapeSpec::from_shape(&shape);
        assert_eq!(spec.kind(), supershape::spec::ShapeKind::Superellipsoid);
        assert_eq!(spec.to_shape().unwrap(), shape);
    }
    // A zero deformation is the superellipsoid itself; unknown flag bits are refused.
    let none = Shape::Deformed(DeformedSuperellipsoid::new(base, Deformation::NONE).unwrap());
    assert_eq!(code::decode(&code::encode(&none, Precision::Auto).unwrap()).unwrap(), Decoded::Shape(Shape::Superellipsoid(base)));
    let mut bytes = code::encode(&with([0.5, 0.0], 0.0, 0.0), Precision::Auto).unwrap();
    bytes[1] |= 0x40;
    let last = bytes.len() - 1;
    bytes[last] = crc8(&bytes[..last]);
    assert!(code::decode(&bytes).is_err());
}

/// A rhodonea's phase has its own modulation tag: a rose without one keeps the code it had
/// before phases existed (the text below was written then), and a phased rose round-trips.
#[test]
fn rhodonea_phases_round_trip_and_old_rose_codes_still_read() {
    use supershape::curve::Modulation;
    let rose = |phase: f64| {
        let mut p = SuperformulaParams::new(Symmetry::integer(4), 2.0, 2.0, 2.0);
        p.modulation = Modulation::Rhodonea { k: Symmetry::rational(5, 2).unwrap(), phase };
        Shape::Superformula(Superformula::new(p).unwrap())
    };
    let written_before_phases = "sf-BIAEAdAH0AfQBwIFAoc";
    assert_eq!(code::to_text(&code::encode(&rose(0.0), Precision::Auto).unwrap()).unwrap(), written_before_phases);
    assert_eq!(code::decode_text(written_before_phases).unwrap(), Decoded::Shape(rose(0.0)));
    for phase in [0.75, -2.5, 1e-3] {
        let bytes = code::encode(&rose(phase), Precision::Auto).unwrap();
        assert_eq!(code::decode(&bytes).unwrap(), Decoded::Shape(rose(phase)), "phase {phase}");
        assert_eq!(bytes.len(), code::encode(&rose(0.0), Precision::Auto).unwrap().len() + 2, "a compact real more");
    }
}
