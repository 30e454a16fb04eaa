//! Queries for every solid, convex or not — superellipsoids with ε > 2, supertoroids, 3D
//! supershapes, sweeps, CSG scenes — through a watertight mesh ([`MeshedSolid`], parry's `TriMesh` with
//! pseudo-normals, so points inside count as inside), with the mesh's deviation from the true
//! surface reported beside every answer. Convex superellipsoids keep their exact support map.
//!
//! Accuracy of this path: the distance is exact for the meshes, so within the sum of their
//! deviations of the true one; the deviation is measured at build time as the largest |f| of the
//! solid's length-like implicit field at every facet's centroid and edge midpoints (the mesh's
//! vertices lie on the surface), a first-order estimate of the facets' chordal error.

use crate::shape::{from_parry, parry_pose, to_parry, ConvexSuperellipsoid};
use crate::{proximity, QueryError};
use nalgebra::Point3;
use parry3d_f64::math::Pose;
use parry3d_f64::query::{self, PointQuery};
use parry3d_f64::shape::{Shape, TriMesh, TriMeshFlags};
use supershape::implicit::{Field, Primitive, Scene};
use supershape::mesh::isosurface::{mesh_field, IsosurfaceOptions};
use supershape::mesh::MeshOptions;
use supershape::solid::Solid;
use supershape::Superellipsoid;

/// A solid as a closed, oriented triangle mesh in world coordinates, with its deviation.
#[derive(Clone)]
pub struct MeshedSolid {
    mesh: TriMesh,
    deviation: f64,
    /// A point strictly inside (for containment tests).
    interior: Point3<f64>,
}

impl MeshedSolid {
    /// The solid meshed at `resolution` (segments around its longest ring).
    pub fn new(solid: &Solid, resolution: usize) -> Result<MeshedSolid, QueryError> {
        let mesh = solid.mesh(&MeshOptions::with_resolution(resolution)).map_err(QueryError::Shape)?;
        let field = Primitive::solid(solid.clone()).map_err(QueryError::Shape)?;
        MeshedSolid::from_mesh(&mesh, &field).map_err(|e| match e {
            QueryError::InvalidInput(_) => {
                QueryError::InvalidInput(format!("the {} does not mesh to a closed surface at resolution {resolution}", solid.kind()))
            }
            other => other,
        })
    }

    /// A CSG scene, meshed by the isosurface mesher with `cells` along its longest side.
    pub fn from_scene(scene: &Scene, cells: usize) -> Result<MeshedSolid, QueryError> {
        let csg = scene.to_csg().map_err(QueryError::Shape)?;
        let mesh = mesh_field(&csg, &IsosurfaceOptions::cells(cells)).map_err(QueryError::Shape)?;
        MeshedSolid::from_mesh(&mesh, &csg)
    }

    /// A closed mesh of the solid whose length-like implicit field is `field` (positive inside):
    /// the deviation is the largest |f| at every facet's centroid and edge midpoints.
    pub fn from_mesh(mesh: &supershape::mesh::TriMesh, field: &dyn Field) -> Result<MeshedSolid, QueryError> {
        if mesh.triangles.is_empty() || !mesh.is_closed_manifold() {
            return Err(QueryError::InvalidInput("a meshed solid needs a closed, consistently oriented mesh".into()));
        }
        let p = |i: u32| mesh.positions[i as usize];
        let deviation = mesh
            .triangles
            .iter()
            .flat_map(|&[i, j, k]| {
                let (a, b, c) = (p(i), p(j), p(k));
                [
                    Point3::from((a.coords + b.coords + c.coords) / 3.0),
                    nalgebra::center(&a, &b),
                    nalgebra::center(&b, &c),
                    nalgebra::center(&c, &a),
                ]
            })
            .map(|x| field.value(&x).abs())
            .fold(0.0, f64::max);
        // The deepest of a few vertices pushed inward along their normals.
        let interior = mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .step_by((mesh.positions.len() / 64).max(1))
            .map(|(x, n)| x - n * (4.0 * deviation).max(1e-9))
            .max_by(|a, b| field.value(a).total_cmp(&field.value(b)))
            .expect("a closed mesh has vertices");
        let vertices = mesh.positions.iter().map(|x| to_parry(&x.coords)).collect();
        let trimesh =
            TriMesh::with_flags(vertices, mesh.triangles.clone(), TriMeshFlags::ORIENTED | TriMeshFlags::MERGE_DUPLICATE_VERTICES)
                .map_err(|e| QueryError::Failed(format!("building the mesh: {e:?}")))?;
        Ok(MeshedSolid { mesh: trimesh, deviation, interior })
    }

    /// The largest estimated distance of the mesh from the true surface.
    pub fn deviation(&self) -> f64 {
        self.deviation
    }

    /// The parry mesh (world coordinates).
    pub fn trimesh(&self) -> &TriMesh {
        &self.mesh
    }
}

/// A query operand: a convex superellipsoid (exact) or a meshed solid.
enum Operand {
    Convex(Superellipsoid, ConvexSuperellipsoid),
    Meshed(MeshedSolid),
}

impl Operand {
    fn new(solid: &Solid, resolution: usize) -> Result<Operand, QueryError> {
        match solid {
            Solid::Superellipsoid(s) if s.eps1() <= 2.0 && s.eps2() <= 2.0 => Ok(Operand::Convex(*s, ConvexSuperellipsoid::new(s)?)),
            other => Ok(Operand::Meshed(MeshedSolid::new(other, resolution)?)),
        }
    }

    fn shape(&self) -> (&dyn Shape, Pose) {
        match self {
            Operand::Convex(s, c) => (c, parry_pose(s.pose())),
            Operand::Meshed(m) => (&m.mesh, Pose::IDENTITY),
        }
    }

    fn deviation(&self) -> f64 {
        match self {
            Operand::Convex(..) => 0.0,
            Operand::Meshed(m) => m.deviation,
        }
    }

    fn interior(&self) -> Point3<f64> {
        match self {
            Operand::Convex(s, _) => Point3::from(s.pose().translation.vector),
            Operand::Meshed(m) => m.interior,
        }
    }

    fn contains(&self, p: &Point3<f64>) -> bool {
        match self {
            Operand::Convex(s, _) => s.inside_outside(p) <= 1.0,
            Operand::Meshed(m) => m.mesh.contains_local_point(to_parry(&p.coords)),
        }
    }
}

/// Distance and intersection of any two solids.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidProximity {
    /// The distance (0 when they intersect).
    pub distance: f64,
    /// Whether they share a point: their surfaces cross, or one holds the other.
    pub intersecting: bool,
    /// The closest points (apart); the point of A reported by parry where surfaces cross.
    pub point_a: Point3<f64>,
    /// The closest point of B.
    pub point_b: Point3<f64>,
    /// How far the answer may be from the true solids': the sum of the meshes' deviations (0 for
    /// two convex superellipsoids, which go through [`proximity`] and its certificate).
    pub accuracy: f64,
}

/// The distance between two solids of any kind: exact for two convex superellipsoids, through
/// meshes at `resolution` otherwise (see the module docs for the accuracy).
pub fn solid_proximity(a: &Solid, b: &Solid, resolution: usize) -> Result<SolidProximity, QueryError> {
    if let (Solid::Superellipsoid(sa), Solid::Superellipsoid(sb)) = (a, b) {
        if sa.eps1().max(sa.eps2()).max(sb.eps1()).max(sb.eps2()) <= 2.0 {
            let p = proximity(sa, sb)?;
            return Ok(SolidProximity {
                distance: p.distance.max(0.0),
                intersecting: p.intersecting,
                point_a: p.point_a,
                point_b: p.point_b,
                accuracy: p.certificate,
            });
        }
    }
    operands_proximity(&Operand::new(a, resolution)?, &Operand::new(b, resolution)?)
}

/// The distance between two meshed solids (a CSG scene's mesh, say), to their deviations.
pub fn meshed_proximity(a: &MeshedSolid, b: &MeshedSolid) -> Result<SolidProximity, QueryError> {
    operands_proximity(&Operand::Meshed(a.clone()), &Operand::Meshed(b.clone()))
}

fn operands_proximity(oa: &Operand, ob: &Operand) -> Result<SolidProximity, QueryError> {
    let ((ga, pa), (gb, pb)) = (oa.shape(), ob.shape());
    let accuracy = oa.deviation() + ob.deviation();
    let failed = |e: parry3d_f64::query::Unsupported| QueryError::Failed(e.to_string());
    let crossing = query::intersection_test(&pa, ga, &pb, gb).map_err(failed)?.intersecting;
    let inside = oa.contains(&ob.interior()) || ob.contains(&oa.interior());
    if crossing || inside {
        let p = oa.interior();
        return Ok(SolidProximity { distance: 0.0, intersecting: true, point_a: p, point_b: p, accuracy });
    }
    match query::closest_points(&pa, ga, &pb, gb, f64::MAX).map_err(failed)? {
        query::ClosestPoints::WithinMargin(p1, p2) => {
            let (point_a, point_b) = (Point3::from(from_parry(p1)), Point3::from(from_parry(p2)));
            Ok(SolidProximity { distance: (point_b - point_a).norm(), intersecting: false, point_a, point_b, accuracy })
        }
        query::ClosestPoints::Intersecting => {
            let p = oa.interior();
            Ok(SolidProximity { distance: 0.0, intersecting: true, point_a: p, point_b: p, accuracy })
        }
        query::ClosestPoints::Disjoint => Err(QueryError::Failed("parry found no closest points".into())),
    }
}
