//! [`ConvexSuperellipsoid`]: a convex superellipsoid as a parry shape, so that every parry query
//! (`distance`, `contact`, `cast_shapes`, the broad phase, compounds) takes superquadrics.

use crate::sphere::maximize;
use crate::support::LocalSupport;
use crate::QueryError;
use nalgebra::{Point3, Vector3};
use parry3d_f64::bounding_volume::{Aabb, BoundingSphere};
use parry3d_f64::mass_properties::MassProperties;
use parry3d_f64::math::{Pose, Real, Vector};
use parry3d_f64::query::details::local_ray_intersection_with_support_map_with_params;
use parry3d_f64::query::gjk::VoronoiSimplex;
use parry3d_f64::query::{PointProjection, PointQuery, Ray, RayCast, RayIntersection};
use parry3d_f64::shape::{FeatureId, Shape, ShapeType, SupportMap, TypedShape};
use supershape::Superellipsoid;

/// nalgebra → glam (parry's vectors).
pub(crate) fn to_parry(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// glam → nalgebra.
pub(crate) fn from_parry(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// A posed shape's pose as parry's.
pub fn parry_pose(pose: &supershape::Pose) -> Pose {
    let q = pose.rotation.quaternion();
    let rotation = parry3d_f64::math::Rot3::from_xyzw(q.i, q.j, q.k, q.w);
    Pose::from_parts(to_parry(&pose.translation.vector), rotation)
}

/// A convex (ε1, ε2 ≤ 2) superellipsoid in its own frame, for parry; place it with the pose of
/// the superellipsoid it was made from ([`parry_pose`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConvexSuperellipsoid {
    shape: Superellipsoid,
    support: LocalSupport,
}

impl ConvexSuperellipsoid {
    /// The shape of `s` without its pose; a non-convex superellipsoid is an error.
    pub fn new(s: &Superellipsoid) -> Result<ConvexSuperellipsoid, QueryError> {
        let shape = s.with_pose(supershape::Pose::identity()).map_err(QueryError::Shape)?;
        let support = LocalSupport::new(&shape).ok_or(QueryError::NotConvex { eps1: s.eps1(), eps2: s.eps2() })?;
        Ok(ConvexSuperellipsoid { shape, support })
    }

    /// The superellipsoid (unposed).
    pub fn superellipsoid(&self) -> &Superellipsoid {
        &self.shape
    }

    /// The closed-form support function.
    pub fn support(&self) -> &LocalSupport {
        &self.support
    }

    /// The point of the surface nearest `p` (local frame), whether `p` is inside, and the
    /// distance. Both cases maximise u·p − h(u) over unit u: outside it is concave on the ball
    /// (one optimum, the distance); inside it is minus the distance to the supporting plane of
    /// normal u, whose maximum — the nearest plane — is found from 15 starts (the axes and
    /// diagonals of the shape's frame, which hold every face of a near-box, and the radial
    /// direction).
    pub fn project_to_surface(&self, p: &Point3<f64>) -> (Point3<f64>, bool, f64) {
        let inside = self.shape.inside_outside_local(p) <= 1.0;
        // u·p − h(u): the signed distance of p beyond the supporting plane of normal u; its
        // maximum is the distance outside, minus the depth inside.
        let objective = |u: &Vector3<f64>| {
            let (h, x, hessian) = self.support.support_with_hessian(u);
            (u.dot(&p.coords) - h, p.coords - x.coords, -hessian)
        };
        let scale = self.support.scale();
        let radial = p.coords.component_div(&scale);
        let mut starts: Vec<Vector3<f64>> = vec![if radial.norm() > 0.0 { radial.component_div(&scale) } else { Vector3::z() }];
        if inside {
            for i in 0..3 {
                starts.extend([Vector3::ith(i, 1.0), Vector3::ith(i, -1.0)]);
            }
            for k in 0..8 {
                starts.push(Vector3::new(
                    if k & 1 == 0 { 1.0 } else { -1.0 } / scale.x,
                    if k & 2 == 0 { 1.0 } else { -1.0 } / scale.y,
                    if k & 4 == 0 { 1.0 } else { -1.0 } / scale.z,
                ));
            }
        }
        let best =
            starts.into_iter().map(|start| maximize(&objective, start, 60)).max_by(|a, b| a.1.total_cmp(&b.1)).expect("at least one start");
        // The nearest point is p − value·u (at the optimum p − x = value·n(x)); on a nearly flat
        // face the support point in direction u is ill-determined, this one is not.
        let (u, value, _) = best;
        (p - u * value, inside, value.abs())
    }
}

impl SupportMap for ConvexSuperellipsoid {
    fn local_support_point(&self, dir: Vector) -> Vector {
        to_parry(&self.support.support(&from_parry(dir)).1.coords)
    }
}

impl PointQuery for ConvexSuperellipsoid {
    fn project_local_point(&self, pt: Vector, solid: bool) -> PointProjection {
        let p = Point3::from(from_parry(pt));
        if solid && self.shape.inside_outside_local(&p) <= 1.0 {
            return PointProjection::new(true, pt);
        }
        let (x, inside, _) = self.project_to_surface(&p);
        PointProjection::new(inside, to_parry(&x.coords))
    }

    fn project_local_point_and_get_feature(&self, pt: Vector) -> (PointProjection, FeatureId) {
        (self.project_local_point(pt, false), FeatureId::Face(0))
    }
}

impl RayCast for ConvexSuperellipsoid {
    fn cast_local_ray_and_get_normal(&self, ray: &Ray, max_time_of_impact: Real, solid: bool) -> Option<RayIntersection> {
        local_ray_intersection_with_support_map_with_params(self, &mut VoronoiSimplex::new(), ray, max_time_of_impact, solid)
    }
}

impl Shape for ConvexSuperellipsoid {
    fn compute_local_aabb(&self) -> Aabb {
        let a = to_parry(&self.support.scale());
        Aabb::new(-a, a)
    }

    /// Around the centre: radius max(a) when both ε ≥ 1 (the shape lies in its ellipsoid), else
    /// |a| (it lies in its box) — superellipsoids shrink as either ε grows.
    fn compute_local_bounding_sphere(&self) -> BoundingSphere {
        let a = self.support.scale();
        let radius = if self.shape.eps1() >= 1.0 && self.shape.eps2() >= 1.0 { a.max() } else { a.norm() };
        BoundingSphere::new(Vector::ZERO, radius)
    }

    fn clone_dyn(&self) -> Box<dyn Shape> {
        Box::new(*self)
    }

    /// A scaled superellipsoid is the superellipsoid with scaled semi-axes (no subdivision).
    fn scale_dyn(&self, scale: Vector, _num_subdivisions: u32) -> Option<Box<dyn Shape>> {
        let a = self.support.scale().component_mul(&from_parry(scale).abs());
        let s = Superellipsoid::new(self.shape.eps1(), self.shape.eps2(), a.into()).ok()?;
        Some(Box::new(ConvexSuperellipsoid::new(&s).ok()?))
    }

    /// From the closed-form volume and inertia (Jaklič, Leonardis & Solina), centred, principal
    /// axes along the shape's own.
    fn mass_properties(&self, density: Real) -> MassProperties {
        let inertia = self.shape.inertia_local() * density;
        MassProperties::new(Vector::ZERO, density * self.shape.volume(), Vector::new(inertia[(0, 0)], inertia[(1, 1)], inertia[(2, 2)]))
    }

    fn shape_type(&self) -> ShapeType {
        ShapeType::Custom
    }

    fn as_typed_shape(&self) -> TypedShape<'_> {
        TypedShape::Custom(self)
    }

    fn ccd_thickness(&self) -> Real {
        self.support.scale().min()
    }

    /// Smooth for ε > 0: a rotation of a quarter turn may change the contact, as for a cuboid.
    fn ccd_angular_thickness(&self) -> Real {
        std::f64::consts::FRAC_PI_2
    }

    fn is_convex(&self) -> bool {
        true
    }

    fn as_support_map(&self) -> Option<&dyn SupportMap> {
        Some(self as &dyn SupportMap)
    }

    fn feature_normal_at_point(&self, _subshape: parry3d_f64::shape::SubShapeId, _feature: FeatureId, point: Vector) -> Option<Vector> {
        let g = self.shape.gradient(&Point3::from(from_parry(point)));
        g.try_normalize(0.0).map(|n| to_parry(&n))
    }
}
