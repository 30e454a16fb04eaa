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
