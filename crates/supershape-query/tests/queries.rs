//! Queries against independent references: the dual formulation maximised by a derivative-free
//! pattern search from many random starts, the optimality conditions of the closest points on
//! the implicit surfaces (their gradients, not the support function), dense surface sampling,
//! and parry's own GJK on the same support maps.

use nalgebra::{Point3, Translation3, Vector3};
use parry3d_f64::query::PointQuery;
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use supershape::spec::rotation_from_euler_zyx_deg;
use supershape::{Pose, Superellipsoid};
use supershape_query::support::Support;
use supershape_query::{intersects, parry_pose, proximity, time_of_impact, ConvexSuperellipsoid, QueryError};

/// A posed convex superellipsoid with ε ∈ [0.2, 1.8] (a smooth support function without
/// near-creases) and aspect ratios up to 20.
fn random_shape(rng: &mut impl Rng, centre: Vector3<f64>) -> Superellipsoid {
    random_shape_with(rng, centre, &[0.2, 1.8])
}

/// The same, one exponent in five drawn from `limits` (2: flat faces and edges).
fn random_shape_with(rng: &mut impl Rng, centre: Vector3<f64>, limits: &[f64]) -> Superellipsoid {
    let eps =
        |rng: &mut dyn rand::Rng| if rng.random_bool(0.2) { limits[rng.random_range(0..limits.len())] } else { rng.random_range(0.2..1.8) };
    // Aspect ratios up to 20.
    let scale = [rng.random_range(0.1..2.0), rng.random_range(0.1..2.0), rng.random_range(0.1..2.0)];
    let zyx = [rng.random_range(-180.0..180.0), rng.random_range(-89.0..89.0), rng.random_range(-180.0..180.0)];
    Superellipsoid::new(eps(rng), eps(rng), scale)
        .unwrap()
        .with_pose(Pose::from_parts(Translation3::from(centre), rotation_from_euler_zyx_deg(zyx)))
        .unwrap()
}

fn unit(rng: &mut impl Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
        if v.norm() > 0.1 && v.norm() <= 1.0 {
            return v.normalize();
        }
    }
}

/// max over unit u of f(u), derivative-free: the best of 4000 random directions, then a (1+1)
/// evolution strategy (a random tangent step of size σ, σ × 1.5 on success, × 0.9 on failure)
/// until σ < 1e-13 rad.
fn pattern_search(f: impl Fn(&Vector3<f64>) -> f64, rng: &mut impl Rng) -> f64 {
    let (mut u, mut best) = (0..4000).map(|_| unit(rng)).map(|u| (u, f(&u))).max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    let mut sigma: f64 = 0.05;
    for _ in 0..400_000 {
        if sigma < 1e-13 {
            break;
        }
        let candidate = (u + unit(rng) * sigma).normalize();
        let value = f(&candidate);
        if value > best {
            (u, best) = (candidate, value);
            sigma = (sigma * 1.5).min(0.5);
        } else {
            sigma *= 0.9;
        }
    }
    best
}

/// The dual value −h_A(u) − h_B(−u).
fn dual(a: &Superellipsoid, b: &Superellipsoid) -> impl Fn(&Vector3<f64>) -> f64 {
    let (sa, sb) = (Support::new(a).unwrap(), Support::new(b).unwrap());
    move |u: &Vector3<f64>| -sa.support(u).0 - sb.support(&-u).0
}

/// Surface points on a grid of `n` + 1 latitudes by 2`n` longitudes.
fn surface_grid(s: &Superellipsoid, n: usize) -> Vec<Point3<f64>> {
    use std::f64::consts::{FRAC_PI_2, PI};
    let step = PI / n as f64;
    (0..=n).flat_map(|i| (0..2 * n).map(move |j| s.point(-FRAC_PI_2 + step * i as f64, -PI + step * j as f64))).collect()
}

/// A shape at the origin and one whose centre is `distance` away in a random direction.
fn pair_at(rng: &mut impl Rng, distance: f64) -> (Superellipsoid, Superellipsoid) {
    let a = random_shape(rng, Vector3::zeros());
    let centre = unit(rng) * distance;
    (a, random_shape(rng, centre))
}

fn size(a: &Superellipsoid, b: &Superellipsoid) -> f64 {
    Vector3::from(a.scale()).norm().max(Vector3::from(b.scale()).norm())
}

#[test]
fn separated_distances_match_the_dual_reference_and_the_optimality_conditions() {
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    let (mut worst, mut exact): (f64, usize) = (0.0, 0);
    for case in 0..60 {
        let a = random_shape(&mut rng, Vector3::zeros());
        let centre = unit(&mut rng) * rng.random_range(4.5..8.0);
        let b = random_shape(&mut rng, centre);
        let p = proximity(&a, &b).unwrap();
        assert!(!p.intersecting && p.distance > 0.0, "case {case}");
        // Weak duality: every dual value, the reference's too, is at most the distance, which
        // is at most the certified primal bound.
        let reference = pattern_search(dual(&a, &b), &mut rng);
        assert!(p.certificate <= 1e-8 * size(&a, &b), "case {case}: certificate {}", p.certificate);
        assert!(
            reference <= p.distance + p.certificate + 1e-15,
            "case {case}: reference {reference} above {} + {}",
            p.distance,
            p.certificate
        );
        worst = worst.max(p.certificate / p.distance);
        exact += usize::from(p.certificate <= 1e-12 * p.distance);
        // Closest points on both surfaces (the implicit function, not the support code), the
        // segment along both normals where the surface is not nearly creased.
        for (s, x, toward) in [(&a, p.point_a, p.normal), (&b, p.point_b, -p.normal)] {
            assert!(s.radial_distance(&x) < 1e-9 * size(&a, &b), "case {case}: off the surface by {}", s.radial_distance(&x));
            let n = s.gradient(&x).normalize();
            if (0.5..1.5).contains(&s.eps1()) && (0.5..1.5).contains(&s.eps2()) {
                assert!(n.dot(&toward) > 1.0 - 1e-8, "case {case}: normal {n} vs {toward}");
            }
        }
        assert!(((p.point_b - p.point_a).norm() - p.distance).abs() <= p.certificate + 1e-15);
    }
    eprintln!("certified to 1e-12 relative: {exact} of 60; largest certified relative error {worst:e}");
    assert!(exact >= 50, "only {exact} of 60 pairs certified to 1e-12");
}

/// Exponents near the limits — 0.05 and 0.1 (near-boxes: nearly flat faces, tight edges), 1.95
/// and exactly 2 (octahedral edges; at 2 a non-smooth support function) — leave the optimum on
/// a near-crease: the distance lies between the derivative-free dual reference and GJK's primal
/// bound, and the certificate, which bounds the error, stays below 1e-6 of the size.
#[test]
fn flat_faces_and_edges_are_bracketed() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut worst: f64 = 0.0;
    for case in 0..40 {
        let a = random_shape_with(&mut rng, Vector3::zeros(), &[2.0, 0.05, 0.1, 1.95]);
        let centre = unit(&mut rng) * rng.random_range(4.5..8.0);
        let b = random_shape_with(&mut rng, centre, &[2.0, 0.05, 0.1, 1.95]);
        let p = proximity(&a, &b).unwrap();
        let (ga, gb) = (ConvexSuperellipsoid::new(&a).unwrap(), ConvexSuperellipsoid::new(&b).unwrap());
        let gjk = parry3d_f64::query::distance(&parry_pose(a.pose()), &ga, &parry_pose(b.pose()), &gb).unwrap().distance;
        let lower = pattern_search(dual(&a, &b), &mut rng);
        // Both the reference and ours are dual values (lower bounds); GJK's is a primal one.
        assert!(
            lower <= p.distance + p.certificate && p.distance <= gjk + 1e-12,
            "case {case}: [{}, +{}] vs [{lower}, {gjk}]",
            p.distance,
            p.certificate
        );
        assert!(p.certificate <= 1e-6 * size(&a, &b), "case {case}: certificate {}", p.certificate);
        assert!((p.point_b - p.point_a).norm() <= p.distance + p.certificate + 1e-15);
        worst = worst.max(p.certificate / p.distance);
    }
    eprintln!("near the limits: largest certified relative error {worst:e}");
}

#[test]
fn dense_sampling_never_finds_a_closer_pair() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..10 {
        let (a, b) = pair_at(&mut rng, 5.0);
        let p = proximity(&a, &b).unwrap();
        let (sa, sb) = (surface_grid(&a, 120), surface_grid(&b, 120));
        let near_b: Vec<&Point3<f64>> = sb.iter().filter(|x| (*x - p.point_b).norm() < 1.0).collect();
        let sampled = sa
            .iter()
            .filter(|x| (*x - p.point_a).norm() < 1.0)
            .flat_map(|x| near_b.iter().map(move |y| (*y - x).norm()))
            .fold(f64::MAX, f64::min);
        assert!(sampled >= p.distance - 1e-12, "sampling found {sampled} < {}", p.distance);
        assert!(sampled - p.distance < 0.05, "sampling {sampled} is far above {}", p.distance);
    }
}

#[test]
fn near_touching_pairs_keep_their_tiny_gap() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for case in 0..30 {
        let (a, b0) = pair_at(&mut rng, 5.0);
        let p0 = proximity(&a, &b0).unwrap();
        // Slide B along the normal until the gap is 1e-6 of the size.
        let target = 1e-6 * size(&a, &b0);
        let mut pose = *b0.pose();
        pose.translation.vector -= p0.normal * (p0.distance - target);
        let b = b0.with_pose(pose).unwrap();
        let p = proximity(&a, &b).unwrap();
        // (The slide used the first pair's normal, so the gap is near the target, not on it.)
        assert!(p.distance > 0.5 * target && p.distance < 2.0 * target, "case {case}: {} vs {target}", p.distance);
        let reference = pattern_search(dual(&a, &b), &mut rng);
        assert!(reference <= p.distance + p.certificate + 1e-15, "case {case}: reference {reference} above {}", p.distance);
        // 1e-14 of the size for curved contacts; a near-box face (ε = 0.1) against a curved side
        // leaves the points known to 1e-9 of the size.
        assert!(p.certificate <= 1e-9 * size(&a, &b), "case {case}: certificate {}", p.certificate);
        assert!(!intersects(&a, &b).unwrap() || p.distance < 1e-9, "case {case}: GJK sees an overlap at gap {}", p.distance);
    }
}

#[test]
fn penetration_depth_is_the_smallest_separating_motion() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut loose = 0;
    for case in 0..150 {
        let a = random_shape(&mut rng, Vector3::zeros());
        let centre = unit(&mut rng) * rng.random_range(0.0..0.6);
        let b = random_shape(&mut rng, centre);
        let p = proximity(&a, &b).unwrap();
        assert!(p.intersecting && p.distance < 0.0, "case {case}: {}", p.distance);
        // The reference: min over u of h_A(u) + h_B(−u) from many starts; every u bounds the
        // depth from above, so ours must be at least as small.
        let reference = -pattern_search(dual(&a, &b), &mut rng);
        assert!(-p.distance <= reference + 1e-12 * size(&a, &b), "case {case}: depth {} vs reference {reference}", -p.distance);
        // Near-box pairs can end short of stationarity (the depth is still an upper bound, and
        // still no larger than the reference's): count them.
        if p.certificate > 1e-9 * size(&a, &b) {
            loose += 1;
            continue;
        }
        // Moving B by the depth along the normal leaves them touching.
        let mut pose = *b.pose();
        pose.translation.vector += p.normal * (-p.distance);
        let moved = proximity(&a, &b.with_pose(pose).unwrap()).unwrap();
        assert!(moved.distance.abs() < 1e-8 * size(&a, &b), "case {case}: after separation {}", moved.distance);
        assert!(intersects(&a, &b).unwrap());
    }
    eprintln!("penetration: {loose} of 150 overlapping pairs short of stationarity");
    assert!(loose <= 2, "{loose} of 150 pairs short of stationarity");
}

#[test]
fn no_direction_shows_a_shallower_penetration() {
    // Near-boxes (ε down to 0.05) give the depth many local optima: every direction u bounds it
    // from above by h_A(u) + h_B(−u), so 20 000 random ones must never beat ours.
    let mut rng = ChaCha8Rng::seed_from_u64(78);
    let mut overlapping = 0;
    while overlapping < 200 {
        let a = random_shape_with(&mut rng, Vector3::zeros(), &[0.05, 2.0]);
        let centre = Vector3::from_fn(|_, _| rng.random_range(-0.8..0.8));
        let b = random_shape_with(&mut rng, centre, &[0.05, 2.0]);
        let p = proximity(&a, &b).unwrap();
        if !p.intersecting {
            continue;
        }
        overlapping += 1;
        let (sa, sb) = (Support::new(&a).unwrap(), Support::new(&b).unwrap());
        let shallowest = (0..20_000).map(|_| unit(&mut rng)).map(|u| sa.support(&u).0 + sb.support(&-u).0).fold(f64::INFINITY, f64::min);
        assert!(-p.distance <= shallowest + 1e-9 * size(&a, &b), "depth {} but a direction gives {shallowest}", -p.distance);
    }
}

#[test]
fn parry_queries_take_superellipsoids() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..20 {
        let (a, b) = pair_at(&mut rng, 5.0);
        let (ga, gb) = (ConvexSuperellipsoid::new(&a).unwrap(), ConvexSuperellipsoid::new(&b).unwrap());
        let parry = parry3d_f64::query::distance(&parry_pose(a.pose()), &ga, &parry_pose(b.pose()), &gb).unwrap().distance;
        let ours = proximity(&a, &b).unwrap().distance;
        // GJK stops at a relative gap of ~5e-8 in its own measure: its distance is an upper
        // bound, within 1e-5 of the exact one.
        assert!((parry - ours).abs() < 1e-5 * ours, "parry {parry} vs {ours}");
        assert!(parry >= ours - 1e-12, "GJK's distance is an upper bound: {parry} < {ours}");
    }
    // A ball against a superellipsoid goes through the point projection.
    let s = Superellipsoid::new(0.3, 1.2, [1.0, 2.0, 0.5]).unwrap();
    let ball_shape = Superellipsoid::new(1.0, 1.0, [0.25; 3]).unwrap().with_pose(Pose::translation(1.2, 2.1, 0.9)).unwrap();
    let parry = parry3d_f64::query::distance(
        &parry_pose(s.pose()),
        &ConvexSuperellipsoid::new(&s).unwrap(),
        &parry_pose(ball_shape.pose()),
        &parry3d_f64::shape::Ball::new(0.25),
    )
    .unwrap()
    .distance;
    let ours = proximity(&s, &ball_shape).unwrap().distance;
    assert!((parry - ours).abs() < 1e-12, "ball: parry {parry} vs {ours}");
}

#[test]
fn point_projection_is_exact_inside_and_out() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for _ in 0..30 {
        let s = random_shape(&mut rng, Vector3::zeros()).with_pose(Pose::identity()).unwrap();
        let shape = ConvexSuperellipsoid::new(&s).unwrap();
        for scale in [0.3, 0.9, 1.05, 3.0] {
            let p = Point3::from(unit(&mut rng).component_mul(&Vector3::from(s.scale())) * scale);
            let (x, inside, distance) = shape.project_to_surface(&p);
            assert_eq!(inside, s.inside_outside(&p) <= 1.0);
            assert!((s.inside_outside(&x) - 1.0).abs() < 1e-8, "off the surface: F = {}", s.inside_outside(&x));
            assert!(((p - x).norm() - distance).abs() < 1e-12 * (1.0 + distance));
            // p − x along the normal at x (outside: outward, inside: inward) where the surface
            // is not nearly creased.
            let n = s.gradient(&x).normalize();
            if distance > 1e-9 && (0.5..1.5).contains(&s.eps1()) && (0.5..1.5).contains(&s.eps2()) {
                let d = (p - x) / distance * if inside { -1.0 } else { 1.0 };
                assert!(d.dot(&n) > 1.0 - 1e-7, "not along the normal: {} at scale {scale}", d.dot(&n));
            }
            // Dense sampling finds no nearer surface point.
            let nearest = surface_grid(&s, 90).iter().map(|x| (x - p).norm()).fold(f64::MAX, f64::min);
            assert!(nearest >= distance - 1e-9, "sampling found {nearest} < {distance} (inside {inside}, ε = {}, {})", s.eps1(), s.eps2());
            let projection = shape.project_local_point(parry3d_f64::math::Vector::new(p.x, p.y, p.z), true);
            assert_eq!(projection.is_inside, inside);
        }
    }
}

#[test]
fn time_of_impact_is_the_first_contact() {
    let a = Superellipsoid::new(0.2, 0.2, [1.0, 1.0, 0.3]).unwrap();
    let b = Superellipsoid::new(1.0, 1.0, [0.5; 3]).unwrap().with_pose(Pose::translation(4.0, 0.2, 0.1)).unwrap();
    let t = time_of_impact(&a, Vector3::zeros(), &b, Vector3::new(-1.0, 0.0, 0.0), 10.0).unwrap().expect("they meet");
    let at = |t: f64| proximity(&a, &b.with_pose(Pose::translation(4.0 - t, 0.2, 0.1)).unwrap()).unwrap().distance;
    assert!(at(t).abs() < 1e-10, "d(t) = {}", at(t));
    assert!(at(t - 1e-6) > 0.0);
    assert_eq!(time_of_impact(&a, Vector3::zeros(), &b, Vector3::new(1.0, 0.0, 0.0), 10.0).unwrap(), None, "moving apart");
    assert_eq!(time_of_impact(&a, Vector3::zeros(), &b, Vector3::new(-1.0, 0.0, 0.0), 1.0).unwrap(), None, "too short a time");
}

#[test]
fn bad_input_is_a_clear_error() {
    let convex = Superellipsoid::new(1.0, 1.0, [1.0; 3]).unwrap();
    let pinched = Superellipsoid::new(2.5, 1.0, [1.0; 3]).unwrap();
    let e = proximity(&convex, &pinched).unwrap_err();
    assert!(matches!(e, QueryError::NotConvex { .. }) && e.to_string().contains("not convex"), "{e}");
    assert!(intersects(&pinched, &convex).is_err());
    let e = time_of_impact(&convex, Vector3::new(f64::NAN, 0.0, 0.0), &convex, Vector3::zeros(), 1.0).unwrap_err();
    assert!(matches!(e, QueryError::InvalidInput(_)), "{e}");
}

/// A convex polyhedron of 1 000 hull vertices is off by its facets; the closed-form support
/// map is not.
#[test]
fn polyhedra_are_off_by_their_facet_error() {
    use supershape::mesh::MeshOptions;
    let a = Superellipsoid::new(0.4, 0.8, [1.0, 0.6, 0.9]).unwrap();
    let b = Superellipsoid::new(1.2, 0.5, [0.7, 0.5, 1.1]).unwrap().with_pose(Pose::translation(2.5, 0.3, -0.2)).unwrap();
    let hull = |s: &Superellipsoid| {
        let mesh = s.with_pose(Pose::identity()).unwrap().mesh(&MeshOptions::with_resolution(45)).unwrap();
        let points: Vec<parry3d_f64::math::Vector> = mesh.positions.iter().map(|p| parry3d_f64::math::Vector::new(p.x, p.y, p.z)).collect();
        parry3d_f64::shape::ConvexPolyhedron::from_convex_hull(&points).unwrap()
    };
    let (ha, hb) = (hull(&a), hull(&b));
    assert!((800..1400).contains(&ha.points().len()), "{} vertices", ha.points().len());
    let polyhedral = parry3d_f64::query::distance(&parry_pose(a.pose()), &ha, &parry_pose(b.pose()), &hb).unwrap().distance;
    let exact = proximity(&a, &b).unwrap();
    let error = (polyhedral - exact.distance).abs() / exact.distance;
    eprintln!(
        "1000-vertex polyhedra: distance {polyhedral} vs exact {} ({error:.1e} relative), certificate {:.1e}",
        exact.distance, exact.certificate
    );
    assert!(error > 1e-5 && exact.certificate < 1e-12, "{error}");
}

/// A body of parts against another: the same answer as every pair queried, with few pairs
/// actually queried.
#[test]
fn bodies_answer_as_their_closest_pair() {
    use supershape_query::{bodies_intersect, body_proximity, Body};
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let scan = Body::new(
        (0..20)
            .map(|_| {
                let centre = Vector3::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), rng.random_range(-1.0..1.0));
                random_shape(&mut rng, centre)
            })
            .collect(),
    )
    .unwrap();
    let finger = |x: f64| Superellipsoid::new(0.1, 0.1, [0.1, 0.3, 0.8]).unwrap().with_pose(Pose::translation(x, 0.0, 3.5)).unwrap();
    let gripper = Body::new(vec![finger(-0.5), finger(0.5)]).unwrap();
    for dz in [0.0, -1.0, -2.0, -3.0] {
        let g = gripper.translated(&Vector3::new(0.0, 0.0, dz)).unwrap();
        let found = body_proximity(&scan, &g).unwrap();
        let brute =
            scan.parts().iter().flat_map(|a| g.parts().iter().map(move |b| proximity(a, b).unwrap().distance)).fold(f64::MAX, f64::min);
        assert!((found.pair.distance - brute).abs() < 1e-12, "dz {dz}: {} vs {brute}", found.pair.distance);
        assert_eq!(bodies_intersect(&scan, &g).unwrap(), brute <= 0.0);
        assert!(found.pairs_queried < 40, "dz {dz}: {} pairs queried", found.pairs_queried);
        // parry's compound of the same parts agrees where the bodies are apart.
        if brute > 0.0 {
            let parry = parry3d_f64::query::distance(
                &parry3d_f64::math::Pose::IDENTITY,
                &scan.to_compound().unwrap(),
                &parry3d_f64::math::Pose::IDENTITY,
                &g.to_compound().unwrap(),
            )
            .unwrap()
            .distance;
            assert!((parry - brute).abs() < 1e-5 * brute.max(1e-3), "parry compound {parry} vs {brute}");
        }
    }
    assert!(Body::new(vec![]).is_err());
}

#[test]
fn minkowski_sums_lie_on_the_boundary_of_the_sum() {
    use supershape::mesh::MeshOptions;
    use supershape_query::MinkowskiSum;
    // Two balls: a ball of the summed radius around the summed centres.
    let a = Superellipsoid::new(1.0, 1.0, [0.7; 3]).unwrap().with_pose(Pose::translation(1.0, 0.0, 0.0)).unwrap();
    let b = Superellipsoid::new(1.0, 1.0, [0.4; 3]).unwrap().with_pose(Pose::translation(0.0, 2.0, 0.0)).unwrap();
    let mesh = MinkowskiSum::new(&a, &b).unwrap().mesh(&MeshOptions::with_resolution(96)).unwrap();
    assert!(mesh.is_closed_manifold());
    for p in &mesh.positions {
        assert!(((p - Point3::new(1.0, 2.0, 0.0)).norm() - 1.1).abs() < 1e-12);
    }
    let ball = 4.0 / 3.0 * std::f64::consts::PI * 1.1f64.powi(3);
    assert!((mesh.volume() / ball - 1.0).abs() < 2e-3, "{} vs {ball}", mesh.volume());
    // Random convex pairs: every vertex is the sum's support point for its normal, and no sum of
    // surface samples goes beyond the sum's support function.
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    for _ in 0..10 {
        let (a, b) = pair_at(&mut rng, 3.0);
        let sum = MinkowskiSum::new(&a, &b).unwrap();
        let mesh = sum.mesh(&MeshOptions::with_resolution(48)).unwrap();
        assert!(mesh.is_closed_manifold());
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            let h = sum.support(n).0;
            assert!((n.dot(&p.coords) - h).abs() < 1e-12 * size(&a, &b), "off the boundary by {}", n.dot(&p.coords) - h);
        }
        let (sa, sb) = (surface_grid(&a, 30), surface_grid(&b, 30));
        for _ in 0..20 {
            let v = unit(&mut rng);
            let sampled =
                sa.iter().map(|x| v.dot(&x.coords)).fold(f64::MIN, f64::max) + sb.iter().map(|x| v.dot(&x.coords)).fold(f64::MIN, f64::max);
            let h = sum.support(&v).0;
            assert!(sampled <= h + 1e-12 && h - sampled < 0.05 * size(&a, &b), "sampled {sampled} vs h {h}");
        }
    }
}

#[test]
fn the_configuration_obstacle_is_where_the_robot_touches() {
    use supershape::mesh::MeshOptions;
    use supershape_query::MinkowskiSum;
    let obstacle = Superellipsoid::new(0.3, 0.6, [1.0, 0.8, 0.5])
        .unwrap()
        .with_pose(Pose::from_parts(Translation3::new(0.5, -0.2, 0.1), rotation_from_euler_zyx_deg([30.0, 10.0, 0.0])))
        .unwrap();
    let robot = Superellipsoid::new(0.2, 0.2, [0.3, 0.1, 0.4])
        .unwrap()
        .with_pose(Pose::from_parts(Translation3::new(9.0, 9.0, 9.0), rotation_from_euler_zyx_deg([0.0, 40.0, 15.0])))
        .unwrap();
    let c = MinkowskiSum::configuration_obstacle(&obstacle, &robot).unwrap();
    let mesh = c.mesh(&MeshOptions::with_resolution(32)).unwrap();
    assert!(mesh.is_closed_manifold());
    // The robot with its reference point on the obstacle's C-space boundary just touches it.
    for p in mesh.positions.iter().step_by(37) {
        let mut pose = *robot.pose();
        pose.translation.vector = p.coords;
        let d = proximity(&obstacle, &robot.with_pose(pose).unwrap()).unwrap().distance;
        assert!(d.abs() < 1e-9, "robot at a C-obstacle boundary point is {d} from the obstacle");
    }
}

#[test]
fn a_body_meets_a_body_when_its_first_pair_does() {
    use supershape_query::{body_time_of_impact, Body};
    let table = Body::new(vec![
        Superellipsoid::new(0.2, 0.2, [1.0, 0.6, 0.05]).unwrap().with_pose(Pose::translation(0.0, 0.0, 1.0)).unwrap(),
        Superellipsoid::new(0.2, 0.5, [0.05, 0.05, 0.5]).unwrap().with_pose(Pose::translation(0.9, 0.5, 0.5)).unwrap(),
    ])
    .unwrap();
    let finger = |x: f64| Superellipsoid::new(0.1, 0.1, [0.03, 0.08, 0.2]).unwrap().with_pose(Pose::translation(x, 0.1, 2.0)).unwrap();
    let gripper = Body::new(vec![finger(-0.3), finger(0.3)]).unwrap();
    let velocity = Vector3::new(0.0, 0.0, -0.5);
    let (t, part, _) = body_time_of_impact(&table, &gripper, velocity, 10.0).unwrap().expect("they meet");
    assert_eq!(part, 0, "the top is met first");
    // Fingers 0.2 tall, the top 0.05 thick: from z = 2.0 to about 1.25 at 0.5 per second (the
    // rounded superellipsoid faces sit a hair inside the boxes), touching exactly then.
    assert!((t - 1.5).abs() < 1e-6, "{t}");
    let touching = gripper.translated(&(velocity * t)).unwrap();
    let d = supershape_query::body_proximity(&table, &touching).unwrap().pair.distance;
    assert!(d.abs() < 1e-11, "gap at the time of impact: {d}");
    assert!(body_time_of_impact(&table, &gripper, -velocity, 10.0).unwrap().is_none());
}

#[test]
fn non_convex_solids_go_through_meshes_with_their_accuracy() {
    use supershape::solid::Solid;
    use supershape::Supertoroid;
    use supershape_query::solid_proximity;
    // A ring of major radius 2 and tube radius 1, a ball of radius 0.5.
    let ring = Solid::Supertoroid(Supertoroid::new(1.0, 1.0, [1.0; 3], 2.0).unwrap());
    let ball = |x: f64, y: f64, z: f64| {
        Solid::Superellipsoid(Superellipsoid::new(1.0, 1.0, [0.5; 3]).unwrap().with_pose(Pose::translation(x, y, z)).unwrap())
    };
    // In the hole: apart (a convex hull of the ring would hold it).
    let hole = solid_proximity(&ring, &ball(0.0, 0.0, 0.0), 128).unwrap();
    assert!(!hole.intersecting && (hole.distance - 0.5).abs() <= hole.accuracy + 1e-9, "{hole:?}");
    assert!(hole.accuracy > 0.0 && hole.accuracy < 5e-3, "deviation {}", hole.accuracy);
    // Above: √13 − 1.5.
    let above = solid_proximity(&ring, &ball(0.0, 0.0, 3.0), 128).unwrap();
    assert!((above.distance - (13f64.sqrt() - 1.5)).abs() <= above.accuracy + 1e-9, "{above:?}");
    // Inside the tube (no surface crossing): intersecting by containment.
    let inside = solid_proximity(
        &ring,
        &Solid::Superellipsoid(Superellipsoid::new(1.0, 1.0, [0.2; 3]).unwrap().with_pose(Pose::translation(2.0, 0.0, 0.0)).unwrap()),
        128,
    )
    .unwrap();
    assert!(inside.intersecting, "{inside:?}");
    // A pinched superellipsoid (ε = 3): a ball at its centre is inside it, one beyond its tip is not.
    let star = Solid::Superellipsoid(Superellipsoid::new(3.0, 3.0, [1.0; 3]).unwrap());
    assert!(solid_proximity(&star, &ball(0.0, 0.0, 0.0), 96).unwrap().intersecting);
    let out = solid_proximity(&star, &ball(0.0, 0.0, 2.0), 96).unwrap();
    assert!(!out.intersecting && (out.distance - 0.5).abs() <= out.accuracy + 1e-9, "{out:?}");
    // Two convex superellipsoids keep the exact path.
    let exact = solid_proximity(&ball(0.0, 0.0, 0.0), &ball(3.0, 0.0, 0.0), 8).unwrap();
    assert!((exact.distance - 2.0).abs() < 1e-12 && exact.accuracy < 1e-12);
}

#[test]
fn bent_superellipsoids_are_query_operands_through_their_meshes() {
    use nalgebra::{Point3, Translation3, UnitQuaternion};
    use supershape::solid::{Bend, Deformation, DeformedSuperellipsoid, Solid};
    use supershape_query::solid_proximity;
    // A round rod (radius 0.2, half-length π/2) bent with curvature 1: half of a torus of major
    // radius 1 about the centre of curvature, whose inner side is 0.8 from it everywhere.
    let pose = Pose::from_parts(Translation3::new(0.5, -1.0, 2.0), UnitQuaternion::from_euler_angles(0.3, -0.8, 1.2));
    let rod = Superellipsoid::new(0.2, 1.0, [0.2, 0.2, std::f64::consts::FRAC_PI_2]).unwrap().with_pose(pose).unwrap();
    let bent = DeformedSuperellipsoid::new(rod, Deformation { taper: [0.0, 0.0], bend: Bend { curvature: 1.0, angle_deg: 0.0 } }).unwrap();
    let ball = |centre: Point3<f64>, r: f64| {
        Solid::Superellipsoid(
            Superellipsoid::new(1.0, 1.0, [r; 3]).unwrap().with_pose(Pose::translation(centre.x, centre.y, centre.z)).unwrap(),
        )
    };
    let bent = Solid::Deformed(bent);
    // A ball of radius 0.3 at the centre of curvature: 0.8 − 0.3 = 0.5 apart.
    let centre = pose * Point3::new(1.0, 0.0, 0.0);
    let apart = solid_proximity(&bent, &ball(centre, 0.3), 128).unwrap();
    assert!(!apart.intersecting && (apart.distance - 0.5).abs() <= apart.accuracy + 1e-9, "{apart:?}");
    assert!(apart.accuracy > 0.0 && apart.accuracy < 5e-3, "deviation {}", apart.accuracy);
    // The witness on the bent rod lies on its inner side, 0.8 from the centre.
    assert!(((apart.point_a - centre).norm() - 0.8).abs() <= apart.accuracy + 1e-9, "{apart:?}");
    // A small ball on the bent axis, a quarter turn along it: inside.
    let on_axis = pose * Point3::new(1.0 - (0.25f64).cos(), 0.0, (0.25f64).sin());
    assert!(solid_proximity(&bent, &ball(on_axis, 0.05), 128).unwrap().intersecting);
}

#[test]
fn csg_scenes_are_query_operands_through_their_meshes() {
    use supershape::implicit::Scene;
    use supershape::solid::Solid;
    use supershape_query::{meshed_proximity, MeshedSolid};
    // A rounded box with a spherical hole of radius 0.6; a ball of radius 0.2 in the hole.
    let scene: Scene = serde_json::from_str(
        r#"{"root": {"op": "difference", "children": [
            {"op": "shape", "kind": "superellipsoid", "eps1": 0.3, "eps2": 0.3, "scale": [1, 1, 1]},
            {"op": "shape", "kind": "superellipsoid", "eps1": 1, "eps2": 1, "scale": [0.6, 0.6, 0.6]}]}}"#,
    )
    .unwrap();
    let holed = MeshedSolid::from_scene(&scene, 48).unwrap();
    let ball = |x: f64| {
        MeshedSolid::new(
            &Solid::Superellipsoid(Superellipsoid::new(1.0, 1.0, [0.2; 3]).unwrap().with_pose(Pose::translation(x, 0.0, 0.0)).unwrap()),
            96,
        )
        .unwrap()
    };
    let inside_hole = meshed_proximity(&holed, &ball(0.0)).unwrap();
    assert!(!inside_hole.intersecting, "the ball sits in the hole: {inside_hole:?}");
    assert!((inside_hole.distance - 0.4).abs() <= inside_hole.accuracy + 1e-9, "{inside_hole:?}");
    assert!(inside_hole.accuracy < 0.02, "deviation {}", inside_hole.accuracy);
    // In the material: intersecting by containment (no surface crossing).
    let in_material = meshed_proximity(
        &holed,
        &MeshedSolid::new(
            &Solid::Superellipsoid(Superellipsoid::new(1.0, 1.0, [0.05; 3]).unwrap().with_pose(Pose::translation(0.8, 0.0, 0.0)).unwrap()),
            48,
        )
        .unwrap(),
    )
    .unwrap();
    assert!(in_material.intersecting, "{in_material:?}");
}
