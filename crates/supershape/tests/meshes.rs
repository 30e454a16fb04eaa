//! Parametric meshes: closed manifolds whose measures converge to the closed forms.

use nalgebra::{Translation3, UnitQuaternion};
use supershape::mesh::{MeshOptions, TriMesh};
use supershape::{Pose, Superellipsoid, Superformula, SuperformulaParams, Supershape3d, Supertoroid, Sweep, SweepPath, Symmetry};

fn pose() -> Pose {
    Pose::from_parts(Translation3::new(1.0, -2.0, 0.5), UnitQuaternion::from_euler_angles(0.4, 1.1, -0.3))
}

/// Closed, oriented, every position distinct (poles and seams are single vertices), unit normals
/// that point away from the faces' inside.
fn assert_well_formed(mesh: &TriMesh, euler: i64, what: &str) {
    let report = mesh.manifold_report();
    assert!(report.is_closed_manifold(), "{what}: {report:?}");
    assert_eq!(mesh.euler_characteristic(), euler, "{what}");
    let mut keys: Vec<[i64; 3]> = mesh.positions.iter().map(|p| [p.x, p.y, p.z].map(|c| (c * 1e9).round() as i64)).collect();
    keys.sort_unstable();
    keys.dedup();
    assert_eq!(keys.len(), mesh.positions.len(), "{what}: duplicated vertex positions");
    assert_eq!(mesh.normals.len(), mesh.positions.len());
    let mut face_normals = vec![nalgebra::Vector3::zeros(); mesh.positions.len()];
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        let n = (b - a).cross(&(c - a));
        for &i in t {
            face_normals[i as usize] += n;
        }
    }
    let inward = mesh.normals.iter().zip(&face_normals).filter(|(n, f)| n.dot(f) <= 0.0).count();
    assert_eq!(inward, 0, "{what}: normals against the faces");
    assert!(mesh.normals.iter().all(|n| (n.norm() - 1.0).abs() < 1e-12), "{what}");
    assert!(mesh.volume() > 0.0, "{what}: inward winding");
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn superellipsoids_are_watertight_and_converge_to_closed_forms() {
    for &(e1, e2) in &[(1.0, 1.0), (0.1, 0.1), (0.01, 0.01), (0.01, 1.0), (1.9, 0.3), (2.0, 2.0), (3.5, 3.0), (0.5, 1.5)] {
        let s = Superellipsoid::new(e1, e2, [1.0, 2.0, 3.0]).unwrap().with_pose(pose()).unwrap();
        let coarse = s.mesh(&MeshOptions::with_resolution(128)).unwrap();
        let fine = s.mesh(&MeshOptions::with_resolution(512)).unwrap();
        let what = format!("superellipsoid eps = ({e1}, {e2})");
        assert_well_formed(&coarse, 2, &what);
        assert_well_formed(&fine, 2, &what);
        let v = s.volume();
        let (ec, ef) = (rel(coarse.volume(), v), rel(fine.volume(), v));
        assert!(ef < 2e-3, "{what}: volume error {ef}");
        assert!(ef < ec / 3.0 || ef < 1e-6, "{what}: volume does not converge ({ec} → {ef})");
        // Inertia about the centroid, compared in world axes.
        let mp = fine.mass_properties();
        assert!((mp.centroid.coords - s.pose().translation.vector).norm() < 3e-3, "{what}");
        let i = s.inertia();
        assert!((mp.inertia - i).norm() / i.norm() < 5e-3, "{what}: inertia {} vs {}", mp.inertia, i);
        if e1 <= 2.0 && e2 <= 2.0 {
            let area = s.surface_area(1e-10).unwrap();
            assert!(rel(fine.surface_area(), area) < 2e-3, "{what}: area {} vs {area}", fine.surface_area());
        }
    }
}

#[test]
fn small_eps_meshes_have_no_slivers() {
    for &(e1, e2) in &[(0.01, 0.01), (0.05, 1.0), (1.0, 0.02)] {
        let s = Superellipsoid::new(e1, e2, [1.0, 1.0, 1.0]).unwrap();
        let m = s.mesh(&MeshOptions::with_resolution(128)).unwrap();
        let min = m.min_angle().to_degrees();
        assert!(min > 4.0, "eps = ({e1}, {e2}): smallest angle {min}°");
    }
}

#[test]
fn surface_area_quadrature_agrees_with_mesh_limit_at_small_eps() {
    // Richardson extrapolation of the mesh area (second order) must meet the quadrature.
    let s = Superellipsoid::new(0.05, 0.05, [1.0, 1.5, 0.7]).unwrap();
    let a1 = s.mesh(&MeshOptions::with_resolution(512)).unwrap().surface_area();
    let a2 = s.mesh(&MeshOptions::with_resolution(1024)).unwrap().surface_area();
    let extrapolated = (4.0 * a2 - a1) / 3.0;
    let exact = s.surface_area(1e-10).unwrap();
    assert!(rel(extrapolated, exact) < 2e-4, "{extrapolated} vs {exact} ({a1}, {a2})");
}

#[test]
fn supertoroids_are_genus_one() {
    for &(e1, e2) in &[(1.0, 1.0), (0.1, 0.1), (0.3, 1.7), (1.5, 0.5)] {
        let t = Supertoroid::new(e1, e2, [1.0, 1.3, 0.6], 2.5).unwrap().with_pose(pose()).unwrap();
        let m = t.mesh(&MeshOptions::with_resolution(384)).unwrap();
        let what = format!("supertoroid eps = ({e1}, {e2})");
        assert_well_formed(&m, 0, &what);
        assert!(rel(m.volume(), t.volume()) < 2e-3, "{what}: {} vs {}", m.volume(), t.volume());
    }
}

fn sf(m: &str, n1: f64, n2: f64, n3: f64) -> Superformula {
    Superformula::new(SuperformulaParams::new(Symmetry::parse(m).unwrap(), n1, n2, n3)).unwrap()
}

#[test]
fn supershapes_mesh_and_volume() {
    let cases = [
        (sf("6", 1.0, 7.0, 8.0), sf("4", 12.0, 15.0, 15.0)),
        (sf("5", 2.0, 7.0, 7.0), sf("3", 5.0, 6.0, 6.0)),
        (sf("4", 2.0, 2.0, 2.0), sf("4", 2.0, 2.0, 2.0)),
        (sf("8", 1.5, 3.0, 3.0), sf("2", 0.8, 1.0, 1.0)),
    ];
    for (r1, r2) in cases {
        let s = Supershape3d::spherical(r1, r2).unwrap().with_pose(pose()).unwrap();
        let v = s.volume(1e-10).unwrap();
        let m = s.mesh(&MeshOptions::with_resolution(512)).unwrap();
        assert_well_formed(&m, 2, "spherical supershape");
        assert!(rel(m.volume(), v) < 3e-3, "spherical: {} vs {v}", m.volume());
        // Twisting turns each slice rigidly: the volume stays.
        let twisted = s.clone().with_twist(0.7).unwrap();
        let mt = twisted.mesh(&MeshOptions::with_resolution(512)).unwrap();
        assert_well_formed(&mt, 2, "twisted supershape");
        assert!(rel(mt.volume(), v) < 3e-3, "twisted: {} vs {v}", mt.volume());
        let t = Supershape3d::toroidal(r1, r2, 3.0).unwrap();
        let vt = t.volume(1e-10).unwrap();
        let m = t.mesh(&MeshOptions::with_resolution(512)).unwrap();
        assert_well_formed(&m, 0, "toroidal supershape");
        assert!(rel(m.volume(), vt) < 3e-3, "toroidal: {} vs {vt}", m.volume());
    }
}

/// Factors with other function pairs: Jacobi's (cn, sn) and the supercircle's cosine and sine.
#[test]
fn supershapes_of_other_function_pairs_mesh_and_measure() {
    use supershape::curve::FunctionPair;
    let with = |m: &str, n: [f64; 3], functions: FunctionPair| {
        Superformula::new(SuperformulaParams { functions, ..SuperformulaParams::new(Symmetry::parse(m).unwrap(), n[0], n[1], n[2]) })
            .unwrap()
    };
    let cases = [
        (with("6", [1.0, 3.0, 4.0], FunctionPair::Jacobi { modulus: 0.8 }), sf("4", 2.0, 2.0, 2.0)),
        (
            with("6", [2.0, 3.0, 3.0], FunctionPair::Supercircle { n: 3.0 }),
            with("4", [2.0, 5.0, 5.0], FunctionPair::Jacobi { modulus: 0.5 }),
        ),
    ];
    for (r1, r2) in cases {
        let what = format!("{} × {}", r1.params().functions.name(), r2.params().functions.name());
        let s = Supershape3d::spherical(r1, r2).unwrap();
        let v = s.volume(1e-10).unwrap();
        let m = s.mesh(&MeshOptions::with_resolution(512)).unwrap();
        assert_well_formed(&m, 2, &what);
        assert!(rel(m.volume(), v) < 3e-3, "{what}: mesh {} vs {v}", m.volume());
        let t = Supershape3d::toroidal(r1, r2, 3.0).unwrap();
        let m = t.mesh(&MeshOptions::with_resolution(512)).unwrap();
        assert_well_formed(&m, 0, &what);
        assert!(rel(m.volume(), t.volume(1e-10).unwrap()) < 3e-3, "{what}: toroidal");
    }
    // cot and tan pinch the product to its axis: refused, with the reason.
    let cot = with("4", [1.0, 1.0, 1.0], FunctionPair::CotTan);
    let message = Supershape3d::spherical(cot, sf("4", 2.0, 2.0, 2.0)).unwrap_err().to_string();
    assert!(message.contains("pinch"), "{message}");
}

#[test]
fn twisted_ring_closes_and_keeps_its_volume() {
    let square = sf("4", 10.0, 10.0, 10.0);
    let ring = sf("4", 2.0, 2.0, 2.0);
    let t = Supershape3d::toroidal(ring, square, 3.0).unwrap();
    let plain = t.volume(1e-10).unwrap();
    let twisted = t.with_twist(0.25).unwrap();
    let m = twisted.mesh(&MeshOptions::with_resolution(256)).unwrap();
    assert_well_formed(&m, 0, "twisted ring");
    let v = twisted.volume(1e-10).unwrap();
    // A square centred on its rotation centre: rotation does not move mass radially on average.
    assert!(rel(v, plain) < 1e-9);
    assert!(rel(m.volume(), v) < 5e-3, "{} vs {v}", m.volume());
}

#[test]
fn sweeps_are_capped_solids() {
    let start = sf("5", 2.0, 7.0, 7.0);
    let mut end_params = *start.params();
    end_params.n1 = 0.8;
    let end = Superformula::new(end_params).unwrap();
    let line = Sweep::new(start, end, [1.0, 0.5], SweepPath::Line { length: 3.0 }).unwrap();
    let helix = Sweep::new(start, end, [0.15, 0.1], SweepPath::Helix { radius: 1.5, pitch: 2.0, turns: 2.5, growth: 0.2 })
        .unwrap()
        .with_pose(pose())
        .unwrap();
    for (what, s) in [("line sweep", line), ("helix sweep", helix)] {
        let v = s.volume(1e-10).unwrap();
        let m = s.mesh(&MeshOptions::with_resolution(256)).unwrap();
        assert_well_formed(&m, 2, what);
        assert!(rel(m.volume(), v) < 3e-3, "{what}: {} vs {v}", m.volume());
    }
}

/// C-point curves as product factors and sweep cross-sections (Gielis seed §2 applied in 3D).
mod cpoint_sections {
    use super::*;
    use supershape::curve::{CPoint, CPointCurve, PolarCurve, Transition};

    fn params(m: &str, n: [f64; 3]) -> SuperformulaParams {
        SuperformulaParams::new(Symmetry::parse(m).unwrap(), n[0], n[1], n[2])
    }

    fn curve(points: &[(f64, SuperformulaParams)], transition: Transition) -> CPointCurve {
        CPointCurve::new(points.iter().map(|&(angle_deg, params)| CPoint { angle_deg, params }).collect(), transition, true).unwrap()
    }

    /// Symmetry 3 at 0°, 5 at 180° (the seed's example), and a square that becomes a star.
    fn three_to_five(transition: Transition) -> CPointCurve {
        curve(&[(0.0, params("3", [2.0, 4.0, 4.0])), (180.0, params("5", [2.0, 7.0, 7.0]))], transition)
    }

    #[test]
    fn one_parameter_set_everywhere_is_the_plain_product() {
        let (p1, p2) = (params("6", [1.0, 7.0, 8.0]), params("4", [12.0, 15.0, 15.0]));
        let c1 = curve(&[(-30.0, p1), (100.0, p1), (200.0, p1)], Transition::Hermite);
        let c2 = curve(&[(10.0, p2), (95.0, p2)], Transition::Cosine);
        let (f1, f2) = (Superformula::new(p1).unwrap(), Superformula::new(p2).unwrap());
        let plain = Supershape3d::spherical(f1, f2).unwrap();
        let cpoint = Supershape3d::spherical(c1.clone(), c2.clone()).unwrap();
        let (v, vc) = (plain.volume(1e-12).unwrap(), cpoint.volume(1e-12).unwrap());
        assert!(rel(vc, v) < 1e-11, "{vc} vs {v}");
        for i in 0..50 {
            let (theta, phi) = (-3.1 + 0.124 * i as f64, -1.5 + 0.06 * i as f64);
            assert!((plain.point(theta, phi) - cpoint.point(theta, phi)).norm() < 1e-12);
        }
        let torus = Supershape3d::toroidal(c1, c2, 3.0).unwrap().volume(1e-12).unwrap();
        let plain_torus = Supershape3d::toroidal(f1, f2, 3.0).unwrap().volume(1e-12).unwrap();
        assert!(rel(torus, plain_torus) < 1e-11);
    }

    /// Closed forms from the curve's own measures: with a unit-circle profile the spherical
    /// product's volume is 4A/3 (A the cross-section's area); with a unit-circle cross-section
    /// the toroidal product's is 2π(R·A2 + A2·x̄2) (Pappus, x̄2 the profile's centroid).
    #[test]
    fn volumes_follow_the_curves_own_measures_and_meshes() {
        let circle = Superformula::new(params("4", [2.0, 2.0, 2.0])).unwrap();
        for transition in [Transition::Linear, Transition::Smoothstep, Transition::Hermite, Transition::Step] {
            let c = three_to_five(transition);
            let what = format!("3 → 5, {}", transition.name());
            let area = c.area(1e-13).unwrap();
            let s = Supershape3d::spherical(c.clone(), circle).unwrap().with_pose(pose()).unwrap();
            let v = s.volume(1e-12).unwrap();
            assert!(rel(v, 4.0 * area / 3.0) < 1e-11, "{what}: {v} vs {}", 4.0 * area / 3.0);
            let m = s.mesh(&MeshOptions::with_resolution(512)).unwrap();
            assert_well_formed(&m, 2, &what);
            assert!(rel(m.volume(), v) < 3e-3, "{what}: mesh {} vs {v}", m.volume());

            let moments = c.moments(1e-13).unwrap();
            let t = Supershape3d::toroidal(circle, c.clone(), 3.0).unwrap();
            let pappus = std::f64::consts::TAU * moments.area * (3.0 + moments.centroid.x);
            let vt = t.volume(1e-12).unwrap();
            assert!(rel(vt, pappus) < 1e-10, "{what}: torus {vt} vs Pappus {pappus}");
            let m = t.mesh(&MeshOptions::with_resolution(384)).unwrap();
            assert_well_formed(&m, 0, &what);
            assert!(rel(m.volume(), vt) < 3e-3, "{what}: torus mesh {} vs {vt}", m.volume());
        }
    }

    #[test]
    fn sweeps_carry_cpoint_sections() {
        let square = params("4", [100.0, 100.0, 100.0]);
        let star = params("4", [0.6, 1.5, 1.5]);
        let morph = curve(&[(0.0, square), (180.0, star)], Transition::Smoothstep);
        let later = curve(&[(30.0, params("4", [60.0, 60.0, 60.0])), (150.0, params("4", [1.2, 2.0, 2.0]))], Transition::Smoothstep);
        // A straight sweep of one section: length × area.
        let prism = Sweep::new(morph.clone(), morph.clone(), [1.0, 1.0], SweepPath::Line { length: 2.5 }).unwrap();
        let area = morph.area(1e-13).unwrap();
        assert!(rel(prism.volume(1e-11).unwrap(), 2.5 * area) < 1e-10);
        let between = Sweep::new(morph.clone(), later.clone(), [1.0, 0.6], SweepPath::Line { length: 3.0 }).unwrap();
        // Halfway, every C-point holds the mean of both ends' angles and parameters.
        let (mid, size) = between.cross_section(0.5).unwrap();
        assert_eq!(size, 0.8);
        let PolarCurve::CPoints(mid) = mid else { panic!("a C-point section") };
        assert_eq!(mid.cpoints()[1].angle_deg, 165.0);
        assert_eq!(mid.cpoints()[0].params.n1, 80.0);
        let helix = Sweep::new(morph, later, [0.2, 0.15], SweepPath::Helix { radius: 1.5, pitch: 1.5, turns: 2.0, growth: 0.0 }).unwrap();
        for (what, s) in [("C-point prism", prism), ("C-point line sweep", between), ("C-point helix", helix)] {
            let v = s.volume(1e-10).unwrap();
            let m = s.mesh(&MeshOptions::with_resolution(256)).unwrap();
            assert_well_formed(&m, 2, what);
            assert!(rel(m.volume(), v) < 3e-3, "{what}: {} vs {v}", m.volume());
        }
    }

    #[test]
    fn sections_that_cannot_make_a_solid_are_refused() {
        let circle = Superformula::new(params("4", [2.0, 2.0, 2.0])).unwrap();
        let open = CPointCurve::new(
            vec![
                CPoint { angle_deg: 0.0, params: params("4", [2.0, 2.0, 2.0]) },
                CPoint { angle_deg: 90.0, params: params("3", [2.0, 2.0, 2.0]) },
            ],
            Transition::Linear,
            false,
        )
        .unwrap();
        let message = Supershape3d::spherical(open, circle).unwrap_err().to_string();
        assert!(message.contains("closed C-point curve"), "{message}");
        let five = three_to_five(Transition::Linear);
        let message = Sweep::new(five.clone(), circle, [1.0, 1.0], SweepPath::Line { length: 1.0 }).unwrap_err().to_string();
        assert!(message.contains("both be superformulas or both C-point curves"), "{message}");
        let three_points = curve(
            &[(0.0, params("3", [2.0, 4.0, 4.0])), (90.0, params("4", [2.0, 4.0, 4.0])), (180.0, params("5", [2.0, 7.0, 7.0]))],
            Transition::Linear,
        );
        let message = Sweep::new(five, three_points, [1.0, 1.0], SweepPath::Line { length: 1.0 }).unwrap_err().to_string();
        assert!(message.contains("number of C-points"), "{message}");
    }
}

/// Tapered and bent superellipsoids: closed meshes whose volume, area, centroid and inertia
/// converge to the measures (closed-form volume, quadratures otherwise).
#[test]
fn deformed_superellipsoids_mesh_to_their_measures() {
    use supershape::solid::{Bend, Deformation, DeformedSuperellipsoid};
    let cases = [
        ([0.5, 1.0], [0.6, -0.4], 0.0, 0.0),
        ([1.0, 1.0], [0.0, 0.0], 0.45, 30.0),
        ([0.3, 0.6], [-0.7, 0.5], 0.35, -100.0),
        ([1.2, 0.4], [1.0, 1.0], 0.2, 90.0),
    ];
    for (eps, taper, curvature, angle_deg) in cases {
        let what = format!("ε {eps:?}, taper {taper:?}, bend {curvature} at {angle_deg}°");
        let base = Superellipsoid::new(eps[0], eps[1], [0.9, 0.6, 2.0]).unwrap().with_pose(pose()).unwrap();
        let d = DeformedSuperellipsoid::new(base, Deformation { taper, bend: Bend { curvature, angle_deg } }).unwrap();
        let mesh = d.mesh(&MeshOptions::with_resolution(512)).unwrap();
        // A taper of ±1 pinches a pole end to a point: the ring there collapses onto the pole.
        if taper.iter().all(|k| k.abs() < 1.0) {
            assert_well_formed(&mesh, 2, &what);
        } else {
            assert!(mesh.manifold_report().is_closed_manifold(), "{what}");
        }
        let mass = mesh.mass_properties();
        let v = d.volume();
        assert!(rel(mass.volume, v) < 1e-3, "{what}: mesh {} vs {v}", mass.volume);
        let area = d.surface_area(1e-8).unwrap();
        assert!(rel(mesh.surface_area(), area) < 2e-3, "{what}: area {} vs {area}", mesh.surface_area());
        let centroid = d.centroid(1e-10).unwrap();
        assert!((mass.centroid - centroid).norm() < 1e-3, "{what}: centroid {} vs {centroid}", mass.centroid);
        let inertia = d.inertia(1e-10).unwrap();
        assert!((mass.inertia - inertia).norm() < 3e-3 * inertia.norm(), "{what}: inertia\n{}\nvs\n{inertia}", mass.inertia);
    }
}

#[test]
fn bad_resolution_is_an_error() {
    let s = Superellipsoid::new(1.0, 1.0, [1.0; 3]).unwrap();
    assert!(s.mesh(&MeshOptions::with_resolution(2)).is_err());
    assert!(s.mesh(&MeshOptions::with_resolution(1 << 20)).is_err());
}
