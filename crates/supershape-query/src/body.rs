//! [`Body`]: a union of convex superellipsoids — the parts `supershape abstract` finds for a
//! scanned object, or the fingers of a gripper — and the queries between bodies.
//!
//! Pairs of parts are visited in the order of a lower bound on their distance (the gap between
//! their bounding spheres), and the exact pair query ([`proximity`]) runs only while that bound
//! — and the dual value along the line of centres, a second lower bound — is below the best
//! distance found: a scan abstracted into 20 parts against a two-finger gripper evaluates a
//! handful of the 40 pairs.

use crate::shape::{parry_pose, ConvexSuperellipsoid};
use crate::support::Support;
use crate::{intersects, proximity, Proximity, QueryError};
use nalgebra::{Point3, Vector3};
use parry3d_f64::shape::{Compound, SharedShape};
use supershape::Superellipsoid;

/// A union of posed convex superellipsoids.
#[derive(Clone, Debug)]
pub struct Body {
    parts: Vec<Superellipsoid>,
    /// World bounding sphere of each part: centre and radius.
    spheres: Vec<(Point3<f64>, f64)>,
    supports: Vec<Support>,
}

/// How two bodies lie relative to each other, and which parts decide it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyProximity {
    /// The deciding pair: the closest pair when apart, the most deeply overlapping one when not.
    pub pair: Proximity,
    /// Index of the deciding part of the first body.
    pub part_a: usize,
    /// Index of the deciding part of the second body.
    pub part_b: usize,
    /// How many part pairs were queried exactly.
    pub pairs_queried: usize,
}

impl Body {
    /// A body of `parts`; an empty list or a non-convex part is an error.
    pub fn new(parts: Vec<Superellipsoid>) -> Result<Body, QueryError> {
        if parts.is_empty() {
            return Err(QueryError::InvalidInput("a body needs at least one part".into()));
        }
        let spheres = parts
            .iter()
            .map(|s| {
                let convex = ConvexSuperellipsoid::new(s)?;
                let radius = parry3d_f64::shape::Shape::compute_local_bounding_sphere(&convex).radius;
                Ok((Point3::from(s.pose().translation.vector), radius))
            })
            .collect::<Result<Vec<_>, QueryError>>()?;
        let supports = parts.iter().map(|s| Support::new(s).expect("convex: checked above")).collect();
        Ok(Body { parts, spheres, supports })
    }

    /// The parts.
    pub fn parts(&self) -> &[Superellipsoid] {
        &self.parts
    }

    /// The same body as a parry compound (its parts in a BVH), for parry's own queries and
    /// broad phase.
    pub fn to_compound(&self) -> Result<Compound, QueryError> {
        let shapes = self
            .parts
            .iter()
            .map(|s| Ok((parry_pose(s.pose()), SharedShape::new(ConvexSuperellipsoid::new(s)?))))
            .collect::<Result<Vec<_>, QueryError>>()?;
        Ok(Compound::new(shapes))
    }

    /// The body moved by `offset`.
    pub fn translated(&self, offset: &Vector3<f64>) -> Result<Body, QueryError> {
        let parts = self
            .parts
            .iter()
            .map(|s| {
                let mut pose = *s.pose();
                pose.translation.vector += offset;
                s.with_pose(pose).map_err(QueryError::Shape)
            })
            .collect::<Result<Vec<_>, _>>()?;
        Body::new(parts)
    }

    /// Part pairs with the lower bound on their distance, nearest first.
    fn pairs_by_bound(&self, other: &Body) -> Vec<(f64, usize, usize)> {
        let mut pairs: Vec<(f64, usize, usize)> = self
            .spheres
            .iter()
            .enumerate()
            .flat_map(|(i, (ca, ra))| other.spheres.iter().enumerate().map(move |(j, (cb, rb))| ((cb - ca).norm() - ra - rb, i, j)))
            .collect();
        pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
        pairs
    }
}

/// The distance between two bodies (the least over their part pairs, exact and certified as
/// [`proximity`]) when they are apart; when parts overlap, the deepest overlapping pair (its
/// signed distance is minus that pair's penetration depth — a union has no single depth).
pub fn body_proximity(a: &Body, b: &Body) -> Result<BodyProximity, QueryError> {
    let mut best: Option<BodyProximity> = None;
    let mut queried = 0;
    for (bound, i, j) in a.pairs_by_bound(b) {
        // Apart so far: a pair whose spheres are farther than the best distance cannot win. Once
        // an overlap is found, only overlapping pairs (bound < 0) can be deeper.
        let limit = best.map_or(f64::INFINITY, |p| p.pair.distance.max(0.0));
        if bound > limit {
            break;
        }
        // A tighter bound, still cheap: the dual value along the line of centres (weak duality:
        // −h_A(u) − h_B(−u) ≤ the distance for every unit u).
        let (sa, sb) = (&a.supports[i], &b.supports[j]);
        let line = b.spheres[j].0 - a.spheres[i].0;
        if line.norm() > 0.0 {
            let u = line.normalize();
            if -(sa.support(&u).0 + sb.support(&-u).0) > limit {
                continue;
            }
        }
        let pair = proximity(&a.parts[i], &b.parts[j])?;
        queried += 1;
        if best.is_none_or(|p| pair.distance < p.pair.distance) {
            best = Some(BodyProximity { pair, part_a: i, part_b: j, pairs_queried: 0 });
        }
    }
    let mut found = best.expect("bodies have parts");
    found.pairs_queried = queried;
    Ok(found)
}

/// Whether two bodies share a point: the first part pair whose bounding spheres meet and whose
/// parts intersect.
pub fn bodies_intersect(a: &Body, b: &Body) -> Result<bool, QueryError> {
    for (bound, i, j) in a.pairs_by_bound(b) {
        if bound > 0.0 {
            return Ok(false);
        }
        if intersects(&a.parts[i], &b.parts[j])? {
            return Ok(true);
        }
    }
    Ok(false)
}

/// The first time t ∈ [0, `max_time`] at which body B, moving with `velocity` (no rotation),
/// touches the static body A, with the pair that touches first: the least of the part pairs'
/// [`time_of_impact`](crate::time_of_impact), skipping pairs whose bounding spheres cannot meet
/// within the time.
pub fn body_time_of_impact(a: &Body, b: &Body, velocity: Vector3<f64>, max_time: f64) -> Result<Option<(f64, usize, usize)>, QueryError> {
    if !(velocity.iter().all(|v| v.is_finite()) && max_time.is_finite() && max_time >= 0.0) {
        return Err(QueryError::InvalidInput("the velocity and the time limit must be finite (the limit ≥ 0)".into()));
    }
    let mut first: Option<(f64, usize, usize)> = None;
    for (bound, i, j) in a.pairs_by_bound(b) {
        // A pair farther apart than B travels before the first contact found cannot come first.
        if bound > velocity.norm() * first.map_or(max_time, |f| f.0) {
            break;
        }
        let t = crate::time_of_impact(&a.parts[i], Vector3::zeros(), &b.parts[j], velocity, first.map_or(max_time, |f| f.0))?;
        if let Some(t) = t.filter(|&t| first.is_none_or(|f| t < f.0)) {
            first = Some((t, i, j));
        }
    }
    Ok(first)
}
