//! Implicit fields, R-function CSG and isosurface meshing: volumes against closed forms,
//! manifoldness, the Boolean identities, and the classification that lets meshing skip space.

use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use supershape::implicit::{Blend, Csg, Field, Primitive, Profile, Region};
use supershape::mesh::isosurface::{mesh_field, IsosurfaceOptions};
use supershape::solid::{Solid, Supershape3d};

use supershape::{Pose, Superellipse, Superellipsoid, Superformula, Supertoroid};

fn ellipsoid(e1: f64, e2: f64, scale: [f64; 3], at: [f64; 3]) -> Superellipsoid {
    Superellipsoid::new(e1, e2, scale).unwrap().with_pose(Pose::translation(at[0], at[1], at[2])).unwrap()
}

fn leaf(s: Superellipsoid) -> Csg {
    Csg::primitive(Primitive::solid(Solid::Superellipsoid(s)).unwrap())
}

#[test]
fn the_field_is_zero_on_the_surface_and_signed() {
    let s = Superellipsoid::new(0.3, 1.7, [1.0, 2.0, 0.5])
        .unwrap()
        .with_pose(Pose::new(Vector3::new(0.3, -1.0, 2.0), Vector3::new(0.2, 0.5, -0.4)))
        .unwrap();
    let f = Primitive::solid(Solid::Superellipsoid(s)).unwrap();
    for i in 0..40 {
        for j in 0..40 {
            let (eta, omega) = (-1.5 + 3.0 * i as f64 / 39.0, -3.1 + 6.2 * j as f64 / 39.0);
            let p = s.point(eta, omega);
            assert!(f.value(&p).abs() < 1e-9, "f = {} on the surface", f.value(&p));
            let n = s.normal(eta, omega).into_inner();
            // near the surface the field is the signed distance to first order
            assert!((f.value(&(p - n * 1e-3)) - 1e-3).abs() < 2e-5);
            assert!((f.value(&(p + n * 1e-3)) + 1e-3).abs() < 2e-5);
        }
    }
}

#[test]
fn meshed_volume_converges_to_the_closed_form() {
    let s = Superellipsoid::new(0.5, 1.0, [1.0, 1.5, 0.8]).unwrap();
    let exact = s.volume();
    let mut last = f64::INFINITY;
    for n in [32, 64, 128] {
        let mesh = mesh_field(&leaf(s), &IsosurfaceOptions::cells(n)).unwrap();
        assert!(mesh.is_closed_manifold(), "{:?}", mesh.manifold_report());
        assert_eq!(mesh.euler_characteristic(), 2);
        let err = (mesh.volume() / exact - 1.0).abs();
        assert!(err < last, "error {err} did not shrink at {n} cells");
        last = err;
    }
    assert!(last < 2e-3, "volume error {last} at 128 cells");
}

fn volume_of(csg: &Csg, cells: usize) -> f64 {
    let mesh = mesh_field(csg, &IsosurfaceOptions::cells(cells)).unwrap();
    assert!(mesh.is_closed_manifold(), "{:?}", mesh.manifold_report());
    mesh.volume()
}

#[test]
fn a_union_of_disjoint_parts_has_the_sum_of_their_volumes() {
    let parts = [
        ellipsoid(0.3, 0.8, [1.0, 0.7, 0.5], [-2.5, 0.0, 0.0]),
        ellipsoid(1.0, 1.0, [0.6, 0.6, 0.6], [0.0, 1.0, 0.3]),
        ellipsoid(1.5, 0.2, [0.5, 0.9, 0.8], [2.5, -0.5, 0.0]),
    ];
    let exact: f64 = parts.iter().map(|p| p.volume()).sum();
    for blend in [Blend::R0, Blend::MinMax, Blend::Alpha { alpha: 0.5 }] {
        let csg = Csg::union(parts.iter().map(|&p| leaf(p)).collect(), blend).unwrap();
        let v = volume_of(&csg, 200);
        assert!((v / exact - 1.0).abs() < 3e-3, "{blend:?}: {v} vs {exact}");
    }
}

#[test]
fn differences_and_intersections() {
    let big = ellipsoid(1.0, 1.0, [1.0; 3], [0.0; 3]);
    let cube = ellipsoid(0.02, 0.02, [2.0; 3], [0.0; 3]);
    // removing a cube that holds the sphere leaves nothing
    let empty = Csg::difference(leaf(big), vec![leaf(cube)], Blend::R0).unwrap();
    let mesh = mesh_field(&empty, &IsosurfaceOptions::cells(64)).unwrap();
    assert_eq!(mesh.triangle_count(), 0);
    // intersection of disjoint parts is empty too
    let apart = Csg::intersection(vec![leaf(big), leaf(ellipsoid(1.0, 1.0, [1.0; 3], [5.0, 0.0, 0.0]))], Blend::R0).unwrap();
    assert_eq!(mesh_field(&apart, &IsosurfaceOptions::cells(64)).unwrap().triangle_count(), 0);
    // a half-space cut: sphere ∩ {z < 0} by a huge flat box
    let lower = ellipsoid(0.02, 0.02, [3.0, 3.0, 1.5], [0.0, 0.0, -1.5]);
    let half = Csg::intersection(vec![leaf(big), leaf(lower)], Blend::R0).unwrap();
    let v = volume_of(&half, 160);
    assert!((v / (2.0 * std::f64::consts::PI / 3.0) - 1.0).abs() < 3e-3, "{v}");
    // sphere minus a concentric smaller sphere: a hollow shell, two surfaces
    let shell = Csg::difference(leaf(big), vec![leaf(ellipsoid(1.0, 1.0, [0.5; 3], [0.0; 3]))], Blend::MinMax).unwrap();
    let mesh = mesh_field(&shell, &IsosurfaceOptions::cells(128)).unwrap();
    assert!(mesh.is_closed_manifold());
    assert_eq!(mesh.euler_characteristic(), 4);
    let exact = 4.0 / 3.0 * std::f64::consts::PI * (1.0 - 0.125);
    assert!((mesh.volume() / exact - 1.0).abs() < 3e-3);
}

#[test]
fn other_primitives_mesh_to_their_volumes() {
    let torus = Supertoroid::new(0.5, 1.0, [1.0, 1.2, 0.6], 2.5).unwrap();
    let c = Superformula::simple(4.0, 2.0, 2.0, 2.0).unwrap();
    let star = Superformula::simple(5.0, 2.0, 7.0, 7.0).unwrap();
    // A C-point cross-section: symmetry 3 at 0°, 5 at 180°.
    let three_five = {
        use supershape::curve::{CPoint, CPointCurve, Transition};
        let at = |angle_deg: f64, m: f64, n: f64| CPoint { angle_deg, params: *Superformula::simple(m, 2.0, n, n).unwrap().params() };
        CPointCurve::new(vec![at(0.0, 3.0, 4.0), at(180.0, 5.0, 7.0)], Transition::Smoothstep, true).unwrap()
    };
    let cpoint_product = Supershape3d::spherical(three_five, c).unwrap();
    let horn = {
        use supershape::solid::{Bend, Deformation, DeformedSuperellipsoid};
        let base = Superellipsoid::new(0.8, 1.0, [0.5, 0.4, 1.5]).unwrap();
        DeformedSuperellipsoid::new(base, Deformation { taper: [-0.7, -0.5], bend: Bend { curvature: 0.8, angle_deg: 60.0 } }).unwrap()
    };
    let cases: Vec<(Primitive, f64, &str)> = vec![
        (Primitive::solid(Solid::Supertoroid(torus)).unwrap(), torus.volume(), "supertoroid"),
        (Primitive::solid(Solid::Deformed(horn)).unwrap(), horn.volume(), "tapered and bent superellipsoid"),
        (
            Primitive::solid(Solid::Supershape3d(cpoint_product.clone())).unwrap(),
            cpoint_product.volume(1e-10).unwrap(),
            "supershape3d of a C-point cross-section",
        ),
        (
            Primitive::solid(Solid::Supershape3d(Supershape3d::spherical(star, c).unwrap())).unwrap(),
            Supershape3d::spherical(star, c).unwrap().volume(1e-10).unwrap(),
            "supershape3d",
        ),
        (
            Primitive::solid(Solid::Supershape3d(Supershape3d::toroidal(star, c, 3.0).unwrap())).unwrap(),
            Supershape3d::toroidal(star, c, 3.0).unwrap().volume(1e-10).unwrap(),
            "toroidal supershape",
        ),
        (
            Primitive::extrusion(Profile::Polar(star.into()), 0.8, Pose::identity()).unwrap(),
            star.area(1e-12).unwrap() * 0.8,
            "extruded superformula",
        ),
        (
            Primitive::extrusion(Profile::Superellipse(Superellipse::new(1.0, 0.5, 4.0).unwrap()), 2.0, Pose::identity()).unwrap(),
            Superellipse::new(1.0, 0.5, 4.0).unwrap().area() * 2.0,
            "extruded superellipse",
        ),
        (
            // a unit disc revolved about z is a sphere
            Primitive::revolution(Profile::Superellipse(Superellipse::new(1.0, 1.0, 2.0).unwrap()), Pose::identity()).unwrap(),
            4.0 / 3.0 * std::f64::consts::PI,
            "revolved circle",
        ),
    ];
    for (prim, exact, name) in cases {
        let mesh = mesh_field(&prim, &IsosurfaceOptions::cells(160)).unwrap();
        assert!(mesh.is_closed_manifold(), "{name}: {:?}", mesh.manifold_report());
        let err = (mesh.volume() / exact - 1.0).abs();
        assert!(err < 5e-3, "{name}: volume {} vs {exact} ({err:e})", mesh.volume());
    }
}

#[test]
fn smooth_blends_fill_the_crease_and_stay_manifold() {
    let a = ellipsoid(1.0, 1.0, [1.0; 3], [-0.8, 0.0, 0.0]);
    let b = ellipsoid(1.0, 1.0, [1.0; 3], [0.8, 0.0, 0.0]);
    let sharp = volume_of(&Csg::union(vec![leaf(a), leaf(b)], Blend::MinMax).unwrap(), 128);
    let smooth = volume_of(&Csg::union(vec![leaf(a), leaf(b)], Blend::Smooth { radius: 0.3 }).unwrap(), 128);
    // the lens-shaped overlap: two caps of height 0.2 each
    let exact = 2.0 * 4.0 / 3.0 * std::f64::consts::PI - 2.0 * std::f64::consts::PI * 0.2f64.powi(2) * (3.0 - 0.2) / 3.0;
    assert!((sharp / exact - 1.0).abs() < 3e-3, "{sharp} vs {exact}");
    assert!(smooth > sharp * 1.002, "the blend adds material in the crease: {smooth} vs {sharp}");
    assert!(smooth < sharp * 1.05);
    // a scaled transform scales the volume by the determinant
    let stretched = leaf(a).transformed(Pose::translation(1.0, 2.0, 3.0), [2.0, 1.0, 0.5]).unwrap();
    assert!((volume_of(&stretched, 160) / a.volume() - 1.0).abs() < 3e-3);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]
    /// Classification never claims Inside or Outside for a ball the surface crosses.
    #[test]
    fn classification_is_conservative(
        e1 in 0.05f64..3.5, e2 in 0.05f64..3.5, a1 in 0.05f64..2.0, a3 in 0.02f64..2.0,
        cx in -3.0f64..3.0, cy in -3.0f64..3.0, cz in -3.0f64..3.0, r in 0.01f64..1.5, blend in 0usize..4,
    ) {
        let thin = ellipsoid(e1, e2, [a1, 1.0, a3], [0.3, 0.0, 0.0]);
        let other = Supertoroid::new(e2.min(2.0), e1.min(2.0), [0.5, 0.5, 0.3], 2.0).unwrap();
        let blend = [Blend::R0, Blend::MinMax, Blend::Alpha { alpha: -0.5 }, Blend::Smooth { radius: 0.4 }][blend];
        let csg = Csg::difference(
            Csg::union(vec![leaf(thin), leaf(ellipsoid(2.0, 2.0, [0.6, 0.5, 0.4], [-0.8, 0.2, 0.0])), Csg::primitive(Primitive::solid(Solid::Supertoroid(other)).unwrap())], blend).unwrap(),
            vec![leaf(ellipsoid(1.0, 1.0, [0.4; 3], [1.0, 0.0, 0.0]))],
            blend,
        ).unwrap();
        let c = Point3::new(cx, cy, cz);
        let region = csg.classify(&c, r, 0.0);
        if region != Region::Boundary {
            for i in 0..400 {
                // points spread through the ball
                let t = i as f64 / 400.0;
                let dir = Vector3::new((t * 97.0).sin(), (t * 61.0).cos(), (t * 37.0).sin()).normalize();
                let p = c + dir * (r * (t * 13.0).fract().cbrt());
                let inside = csg.value(&p) > 0.0;
                prop_assert_eq!(inside, region == Region::Inside, "{:?} wrong at {:?}", region, p);
            }
        }
    }
}
