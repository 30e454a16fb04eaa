//! Property tests: invariants over random parameters.

use proptest::prelude::*;
use supershape::mesh::MeshOptions;
use supershape::{Superellipse, Superellipsoid, Superformula, SuperformulaParams, Supertoroid, Symmetry};

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![any::<f64>(), Just(f64::NAN), Just(f64::INFINITY), Just(0.0), -10.0..10.0f64]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Construction either fails with an error or yields a shape whose evaluation is finite.
    #[test]
    fn construction_never_panics(e1 in any_f64(), e2 in any_f64(), a in any_f64(), n in any_f64(), m in any_f64()) {
        if let Ok(s) = Superellipsoid::new(e1, e2, [a, 1.0, 1.0]) {
            prop_assert!(s.volume().is_finite() && s.volume() > 0.0);
        }
        if let Ok(e) = Superellipse::new(a, 1.0, n) {
            prop_assert!(e.area().is_finite());
        }
        if let Ok(s) = Superformula::simple(m, n, 2.0, 2.0) {
            prop_assert!(s.radius(0.3).is_finite() || s.radius(0.3) == f64::INFINITY);
        }
        let _ = Supertoroid::new(e1, e2, [1.0; 3], a);
    }

    /// Every parametric point satisfies F = 1 and its radial distance is 0.
    #[test]
    fn parametric_points_are_on_the_surface(e1 in 0.05..2.0f64, e2 in 0.05..2.0f64, a1 in 0.2..5.0f64, a2 in 0.2..5.0f64, a3 in 0.2..5.0f64,
                                            eta in -1.5..1.5f64, omega in -3.0..3.0f64) {
        let s = Superellipsoid::new(e1, e2, [a1, a2, a3]).unwrap();
        let p = s.point(eta, omega);
        prop_assert!((s.inside_outside(&p) - 1.0).abs() < 1e-9);
        prop_assert!(s.radial_distance(&p) < 1e-9 * (a1 + a2 + a3));
    }

    /// Meshes are closed manifolds whose volume approximates the closed form.
    #[test]
    fn meshes_are_closed(e1 in 0.02..2.5f64, e2 in 0.02..2.5f64, a1 in 0.2..5.0f64, a2 in 0.2..5.0f64, a3 in 0.2..5.0f64) {
        let s = Superellipsoid::new(e1, e2, [a1, a2, a3]).unwrap();
        let m = s.mesh(&MeshOptions::with_resolution(96)).unwrap();
        prop_assert!(m.is_closed_manifold());
        prop_assert_eq!(m.euler_characteristic(), 2);
        prop_assert!((m.volume() / s.volume() - 1.0).abs() < 0.03, "{} vs {}", m.volume(), s.volume());
    }

    /// A rational m closes after its period and the measure integrals are positive.
    #[test]
    fn rational_superformulas_close(p in 1u64..24, q in 1u64..7, n1 in 0.3..5.0f64, n2 in 0.3..8.0f64, n3 in 0.3..8.0f64, a in 0.5..2.0f64) {
        let mut params = SuperformulaParams::new(Symmetry::rational(p, q).unwrap(), n1, n2, n3);
        params.a = a;
        let s = Superformula::new(params).unwrap();
        let span = std::f64::consts::TAU * s.turns();
        // Angles shifted by the period agree up to the rounding of φ + span, which an exponent
        // below 1 amplifies without bound at a cusp (r′ = ∞): compare away from the cusps.
        let m = p as f64 / q as f64;
        for i in 0..16 {
            let phi = 0.37 * i as f64 + 0.05;
            let (sin, cos) = (m * phi / 4.0).sin_cos();
            if sin.abs().min(cos.abs()) < 1e-3 {
                continue;
            }
            let (r0, r1) = (s.radius(phi), s.radius(phi + span));
            prop_assert!((r0 - r1).abs() <= 1e-8 * r0.max(1.0), "φ = {phi}: {r0} vs {r1}");
        }
        prop_assert!(s.area(1e-8).unwrap() > 0.0);
    }

    /// The superformula with m = 4, n1 = n2 = n3 = n is the supercircle: their areas agree.
    #[test]
    fn superformula_contains_the_supercircle(n in 0.4..30.0f64) {
        let s = Superformula::simple(4.0, n, n, n).unwrap();
        let c = Superellipse::supercircle(n).unwrap();
        prop_assert!((s.area(1e-12).unwrap() / c.area() - 1.0).abs() < 1e-10);
    }
}
