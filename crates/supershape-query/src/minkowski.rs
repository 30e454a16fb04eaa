//! Minkowski sums of convex superellipsoids, and the configuration-space obstacle of a robot
//! body among obstacles.
//!
//! The support function of a sum is the sum of support functions, h_{A⊕B} = h_A + h_B, and its
//! boundary point of outward normal n is x_A(n) + x_B(n). Parametrised by A's surface — the point
//! x of A with normal n(x), plus B's support point for n — it is a closed form (Ruan &
//! Chirikjian, CAD 2022): for an ellipsoid B = {y : |E⁻¹y| ≤ 1} the added point is E²n/|En|,
//! which is what the ℓ2 case of the support function gives. Meshing it on A's mesh keeps A's
//! topology: the sum's mesh is closed and consistently oriented when A's is, and its normals are
//! A's.

use crate::support::Support;
use crate::QueryError;
use nalgebra::{Point3, Vector3};
use supershape::mesh::{MeshOptions, TriMesh};
use supershape::Superellipsoid;

/// A ⊕ B of two posed convex superellipsoids.
#[derive(Clone, Copy, Debug)]
pub struct MinkowskiSum {
    a: Superellipsoid,
    support_a: Support,
    support_b: Support,
    /// −1 when B enters reflected (a configuration-space obstacle: A ⊕ (−B)).
    sign: f64,
}

impl MinkowskiSum {
    /// A ⊕ B; a non-convex operand is an error.
    pub fn new(a: &Superellipsoid, b: &Superellipsoid) -> Result<MinkowskiSum, QueryError> {
        Self::build(a, b, 1.0)
    }

    /// The configuration-space obstacle of a robot body among an obstacle: the positions of the
    /// robot's reference point (the origin of its own frame, where its pose puts it) at which the
    /// robot, translated there, meets the obstacle — obstacle ⊕ (−robot), the robot taken with
    /// its pose's rotation and without its translation.
    pub fn configuration_obstacle(obstacle: &Superellipsoid, robot: &Superellipsoid) -> Result<MinkowskiSum, QueryError> {
        let mut pose = *robot.pose();
        pose.translation.vector = Vector3::zeros();
        Self::build(obstacle, &robot.with_pose(pose).map_err(QueryError::Shape)?, -1.0)
    }

    fn build(a: &Superellipsoid, b: &Superellipsoid, sign: f64) -> Result<MinkowskiSum, QueryError> {
        let convex = |s: &Superellipsoid| Support::new(s).ok_or(QueryError::NotConvex { eps1: s.eps1(), eps2: s.eps2() });
        Ok(MinkowskiSum { a: *a, support_a: convex(a)?, support_b: convex(b)?, sign })
    }

    /// h(u) = h_A(u) + h_B(u) (with B reflected: h_B(−u)), and the boundary point where it is
    /// reached.
    pub fn support(&self, u: &Vector3<f64>) -> (f64, Point3<f64>) {
        let (ha, xa) = self.support_a.support(u);
        let (hb, xb) = self.support_b.support(&(u * self.sign));
        (ha + hb, xa + xb.coords * self.sign)
    }

    /// The boundary point over A's surface point (η, ω): A's point plus B's support point for A's
    /// normal there, and that normal (the sum's normal too).
    pub fn point(&self, eta: f64, omega: f64) -> (Point3<f64>, Vector3<f64>) {
        let n = self.a.normal(eta, omega).into_inner();
        (self.a.point(eta, omega) + self.added(&n), n)
    }

    fn added(&self, n: &Vector3<f64>) -> Vector3<f64> {
        self.support_b.support(&(n * self.sign)).1.coords * self.sign
    }

    /// A closed, consistently oriented mesh: A's mesh with every vertex moved by B's support
    /// point for its normal.
    pub fn mesh(&self, options: &MeshOptions) -> Result<TriMesh, QueryError> {
        let mut mesh = self.a.mesh(options).map_err(QueryError::Shape)?;
        for (p, n) in mesh.positions.iter_mut().zip(&mesh.normals) {
            *p += self.added(n);
        }
        Ok(mesh)
    }
}
