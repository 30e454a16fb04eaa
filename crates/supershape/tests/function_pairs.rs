//! Generalised Gielis transformations: superformulas with (cot, tan), Jacobi's (cn, sn), the
//! supercircle pair and polynomials in place of (cos, sin), checked against independent
//! polygons, against the plain superformula where they reduce to it, and for closure and errors.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};
use supershape::curve::{Curve2, FunctionPair, Polynomial, Superformula, SuperformulaParams, Symmetry};
use supershape::measure::polygon_measures;

fn formula(m: u64, n: [f64; 3], functions: FunctionPair) -> SuperformulaParams {
    SuperformulaParams { functions, ..SuperformulaParams::new(Symmetry::integer(m), n[0], n[1], n[2]) }
}

/// Area and perimeter of a polygon through the curve (an independent check: no quadrature,
/// no breaks of the library's). Its vertices are graded towards every angle where ψ1 = m·φ/4
/// is a multiple of π/2 (where the pairs' terms vanish or have poles, and r has its cusps) when
/// `graded`, and uniform in φ otherwise; `count` vertices in all.
fn polygon(curve: &Superformula, count: usize, graded: bool) -> (f64, f64) {
    let [lo, hi] = curve.domain();
    let m = curve.params().m1.value();
    let spans = if graded { ((hi - lo) * m / (2.0 * PI)).round() as usize } else { 1 };
    let per_span = count / spans;
    // w(u) = u⁴/(u⁴ + (1 − u)⁴): vertices crowd both ends of each span.
    let grade = |u: f64| if graded { u.powi(4) / (u.powi(4) + (1.0 - u).powi(4)) } else { u };
    let width = (hi - lo) / spans as f64;
    let points: Vec<_> = (0..spans)
        .flat_map(|k| (0..per_span).map(move |i| lo + width * (k as f64 + grade(i as f64 / per_span as f64))))
        .map(|phi| curve.point_at_angle(phi))
        .collect();
    let m = polygon_measures(&points).expect("a polygon");
    (m.area, m.perimeter)
}

#[test]
fn the_seeds_cotan_tan_curves() {
    // Fig. 3 right: Eq. (2) with cot and tan, n = 0.5, 1, 2, 5, 20 (m = 4: ψ = φ).
    for n in [0.5, 1.0, 2.0, 5.0, 20.0] {
        let curve = Superformula::new(formula(4, [n, n, n], FunctionPair::CotTan)).unwrap();
        assert_eq!(curve.turns(), 1.0, "closes after one turn");
        assert!(curve.closes());
        // Through the origin where cot or tan has its pole, 2^(−1/n) on the diagonals.
        for phi in [0.0, FRAC_PI_2, PI] {
            assert!(curve.radius(phi).abs() < 1e-12, "n {n}: r({phi}) = {}", curve.radius(phi));
        }
        assert!((curve.radius(FRAC_PI_4) - 2f64.powf(-1.0 / n)).abs() < 1e-15);
        let (area, perimeter) = (curve.area(1e-12).unwrap(), curve.perimeter(1e-12).unwrap());
        let (poly_area, poly_perimeter) = polygon(&curve, 400_000, true);
        assert!((area - poly_area).abs() < 1e-7 * area, "n {n}: area {area} vs polygon {poly_area}");
        assert!((perimeter - poly_perimeter).abs() < 1e-6 * perimeter, "n {n}: perimeter {perimeter} vs {poly_perimeter}");
    }
    // n = 2 in closed form: r² = 1/(cot² + tan²) = (sin²2φ/4)/(1 − sin²2φ/2), and
    // ∫₀^{2π} du/(2 − sin²u) = 2π/√2, so the area ½∮r² dφ = π(√2 − 1)/2 (mpmath.quad agrees).
    let curve = Superformula::new(formula(4, [2.0, 2.0, 2.0], FunctionPair::CotTan)).unwrap();
    let exact = PI * (2f64.sqrt() - 1.0) / 2.0;
    let area = curve.area(1e-13).unwrap();
    assert!((area - exact).abs() < 2e-15, "{area} vs {exact}");
}

#[test]
fn every_pair_measures_like_its_polygon() {
    let poly =
        FunctionPair::Polynomial { first: Polynomial::new(&[1.0, 0.0, -0.5]).unwrap(), second: Polynomial::new(&[0.3, 1.0]).unwrap() };
    let cases = [
        (formula(5, [1.0, 3.0, 4.0], FunctionPair::Jacobi { modulus: 0.5 }), None),
        (formula(6, [0.7, 1.5, 2.5], FunctionPair::Jacobi { modulus: 0.95 }), None),
        (formula(6, [1.0, 0.6, 0.6], FunctionPair::Supercircle { n: 0.7 }), None),
        (formula(3, [2.0, 4.0, 4.0], FunctionPair::Supercircle { n: 5.0 }), None),
        (formula(8, [1.5, 1.0, 3.0], FunctionPair::CotTan), None),
        (formula(4, [1.0, 2.0, 2.0], poly), Some(0.25)),
    ];
    for (params, turns) in cases {
        let curve = Superformula::new(SuperformulaParams { turns, ..params }).unwrap();
        let area = curve.area(1e-12).unwrap();
        let perimeter = curve.perimeter(1e-12).unwrap();
        let (poly_area, poly_perimeter) = polygon(&curve, 400_000, curve.closes());
        let name = params.functions.name();
        if curve.closes() {
            assert!((area - poly_area).abs() < 1e-7 * area, "{name}: area {area} vs polygon {poly_area}");
        }
        // An open curve's polygon is closed by its chord: compare the arc length without it.
        let [lo, hi] = curve.domain();
        let chord = if curve.closes() { 0.0 } else { (curve.point_at_angle(hi) - curve.point_at_angle(lo)).norm() };
        let arc = poly_perimeter - chord + if curve.closes() { 0.0 } else { step_length(&curve, 400_000) };
        assert!((perimeter - arc).abs() < 1e-6 * perimeter, "{name}: perimeter {perimeter} vs polygon {arc}");
    }
}

/// The last segment of the open polygon of [`polygon`] (to its end point), which it leaves out.
fn step_length(curve: &Superformula, count: usize) -> f64 {
    let [lo, hi] = curve.domain();
    let last = curve.point_at_angle(lo + (hi - lo) * (count - 1) as f64 / count as f64);
    (curve.point_at_angle(hi) - last).norm()
}

#[test]
fn the_identity_cases_are_the_plain_superformula() {
    let base = SuperformulaParams { a: 1.3, alpha: 0.2, beta: 0.2, ..formula(7, [0.8, 1.7, 2.3], FunctionPair::CosSin) };
    let plain = Superformula::new(base).unwrap();
    for functions in [FunctionPair::Jacobi { modulus: 0.0 }, FunctionPair::Supercircle { n: 2.0 }] {
        let other = Superformula::new(SuperformulaParams { functions, ..base }).unwrap();
        assert_eq!(other.turns(), plain.turns());
        for i in 0..200 {
            let phi = 0.0371 * i as f64;
            let (a, b) = (plain.polar(phi), other.polar(phi));
            assert!((a.r - b.r).abs() < 1e-14 * a.r && (a.dr - b.dr).abs() < 1e-12 * (1.0 + a.dr.abs()), "{functions:?} at {phi}");
        }
        let (a, b) = (plain.perimeter(1e-12).unwrap(), other.perimeter(1e-12).unwrap());
        assert!((a - b).abs() < 1e-12 * a, "{functions:?}: {a} vs {b}");
    }
}

#[test]
fn closing_periods_follow_the_pair() {
    // m = 3 with a ≠ b closes after 2 turns for every periodic pair; a = b, n2 = n3 after one
    // (q turns) for the pairs that swap at a quarter period, not for Jacobi's with k > 0.
    for functions in [FunctionPair::CotTan, FunctionPair::Jacobi { modulus: 0.7 }, FunctionPair::Supercircle { n: 3.0 }] {
        let uneven = Superformula::new(SuperformulaParams { a: 1.6, ..formula(3, [1.0, 2.0, 3.0], functions) }).unwrap();
        assert_eq!(uneven.turns(), 2.0, "{functions:?}");
        let symmetric = Superformula::new(formula(3, [1.0, 2.0, 2.0], functions)).unwrap();
        assert_eq!(symmetric.turns(), if functions.swaps_at_quarter() { 1.0 } else { 2.0 }, "{functions:?}");
        for curve in [uneven, symmetric] {
            let span = TAU * curve.turns();
            for i in 0..30 {
                let phi = 0.217 * i as f64 + 0.01;
                let (r0, r1) = (curve.radius(phi), curve.radius(phi + span));
                assert!((r0 - r1).abs() < 1e-12 * (1.0 + r0), "{functions:?}: r({phi}) = {r0}, a period later {r1}");
            }
        }
    }
}

#[test]
fn poles_and_open_curves_are_errors_that_say_so() {
    let err = |p: SuperformulaParams| Superformula::new(p).unwrap_err().to_string();
    let message = err(formula(4, [-1.0, 1.0, 1.0], FunctionPair::CotTan));
    assert!(message.contains("poles") && message.contains("n1 > 0"), "{message}");
    let poly = FunctionPair::Polynomial { first: Polynomial::new(&[1.0, -1.0]).unwrap(), second: Polynomial::new(&[0.0, 1.0]).unwrap() };
    let message = err(formula(4, [1.0, 1.0, 1.0], poly));
    assert!(message.contains("never closes") && message.contains("turns"), "{message}");
    // Two polynomials vanishing together: P = ψ − 1, Q = ψ² − 1 share ψ = 1.
    let shared =
        FunctionPair::Polynomial { first: Polynomial::new(&[-1.0, 1.0]).unwrap(), second: Polynomial::new(&[-1.0, 0.0, 1.0]).unwrap() };
    let message = err(SuperformulaParams { turns: Some(1.0), ..formula(4, [1.0, 1.0, 1.0], shared) });
    assert!(message.contains("both terms vanish"), "{message}");
    // Phases that make cos ψ1 and sin ψ2 vanish together: r would be infinite.
    let message = err(SuperformulaParams { alpha: FRAC_PI_2, ..formula(4, [1.0, 1.0, 1.0], FunctionPair::CosSin) });
    assert!(message.contains("both terms vanish"), "{message}");
    assert!(err(formula(4, [1.0, 1.0, 1.0], FunctionPair::Jacobi { modulus: 1.0 })).contains("modulus"));
    assert!(err(formula(4, [1.0, 1.0, 1.0], FunctionPair::Supercircle { n: -2.0 })).contains("pair_n"));
}
