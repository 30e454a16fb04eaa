//! Signed distance grids: sampled from a closed triangle mesh or from any field.

use nalgebra::{Point3, Vector3};
use parry3d_f64::math::Vector as ParryVector;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{TriMesh as ParryMesh, TriMeshFlags};
use rayon::prelude::*;
use supershape::mesh::TriMesh;
use supershape::Error;

/// Signed distances (negative inside) at the nodes of a regular grid:
/// node (i, j, k) is at `origin + cell·(i, j, k)`, its value at `values[i + nx·(j + ny·k)]`.
#[derive(Clone, Debug, PartialEq)]
pub struct SdfGrid {
    /// The node (0, 0, 0), world frame.
    pub origin: Point3<f64>,
    /// Node spacing, world units.
    pub cell: f64,
    /// Nodes along x, y, z.
    pub dims: [usize; 3],
    /// The signed distances, x fastest.
    pub values: Vec<f64>,
}

/// Nodes of padding around the object: the field must be positive on the grid's border.
const PADDING: usize = 2;

impl SdfGrid {
    /// A grid from its parts; errors if `values` has not one finite entry per node or the cell
    /// is not positive.
    pub fn new(origin: Point3<f64>, cell: f64, dims: [usize; 3], values: Vec<f64>) -> Result<Self, Error> {
        supershape::check_range("cell", cell, 0.0, f64::MAX, true)?;
        if dims.iter().any(|&d| d < 4) || dims.iter().product::<usize>() != values.len() {
            return Err(Error::InvalidInput(format!("grid of {dims:?} nodes needs at least 4 per axis and {} values", values.len())));
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::InvalidInput(format!("grid value {i} is not finite")));
        }
        if !origin.coords.iter().all(|c| c.is_finite()) {
            return Err(Error::InvalidInput("grid origin is not finite".into()));
        }
        Ok(SdfGrid { origin, cell, dims, values })
    }

    /// Samples `field` (signed distance, negative inside) on a grid over the box `lo`–`hi`
    /// padded by two cells, `resolution` cells along its longest side.
    pub fn sample(lo: Point3<f64>, hi: Point3<f64>, resolution: usize, field: impl Fn(&Point3<f64>) -> f64 + Sync) -> Result<Self, Error> {
        let grid = SdfGrid::layout(lo, hi, resolution)?;
        let values = (0..grid.dims.iter().product::<usize>()).into_par_iter().map(|n| field(&grid.node(n))).collect();
        SdfGrid::new(grid.origin, grid.cell, grid.dims, values)
    }

    /// The signed distance grid of a closed, consistently oriented triangle mesh (see
    /// [`MeshSolid::signed_distance`]), the same values to the bit. Nodes go a row of x at a
    /// time: the nearest surface point of a node's predecessor bounds its own distance, and the
    /// bounded search skips most of the mesh's hierarchy (1.5× faster on 1 M-triangle meshes).
    pub fn from_mesh(mesh: &TriMesh, resolution: usize) -> Result<Self, Error> {
        let solid = MeshSolid::new(mesh)?;
        let (lo, hi) = mesh.positions.iter().fold((mesh.positions[0], mesh.positions[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let grid = SdfGrid::layout(lo, hi, resolution)?;
        let [nx, ny, nz] = grid.dims;
        let rows: Vec<Vec<f64>> = (0..ny * nz)
            .into_par_iter()
            .map(|row| {
                let mut nearest = None;
                (0..nx)
                    .map(|i| {
                        let (d, point) = solid.signed_distance_within(&grid.node(i + nx * row), nearest);
                        nearest = Some(point);
                        d
                    })
                    .collect()
            })
            .collect();
        SdfGrid::new(grid.origin, grid.cell, grid.dims, rows.concat())
    }

    /// The nodes (no values) of a grid over the box `lo`–`hi` padded by two cells, `resolution`
    /// cells along its longest side.
    fn layout(lo: Point3<f64>, hi: Point3<f64>, resolution: usize) -> Result<Self, Error> {
        let extent = hi - lo;
        let longest = extent.max();
        if !(longest > 0.0 && longest.is_finite()) || resolution < 4 {
            return Err(Error::InvalidInput(format!("cannot grid the box {lo} – {hi} at {resolution} cells")));
        }
        let cell = longest / resolution as f64;
        let dims = [0, 1, 2].map(|k| (extent[k] / cell).ceil() as usize + 1 + 2 * PADDING);
        Ok(SdfGrid { origin: lo - Vector3::repeat(PADDING as f64 * cell), cell, dims, values: Vec::new() })
    }

    /// The position of node number `n`.
    pub fn node(&self, n: usize) -> Point3<f64> {
        let [nx, ny, _] = self.dims;
        let (i, j, k) = (n % nx, (n / nx) % ny, n / (nx * ny));
        self.origin + Vector3::new(i as f64, j as f64, k as f64) * self.cell
    }

    /// The box of the nodes.
    pub fn bounds(&self) -> (Point3<f64>, Point3<f64>) {
        let far = Vector3::from_fn(|k, _| (self.dims[k] - 1) as f64 * self.cell);
        (self.origin, self.origin + far)
    }
}

/// A closed, consistently oriented triangle mesh as a solid: signed distance and inside test.
pub struct MeshSolid {
    shape: ParryMesh,
    /// −1 when the mesh's triangles face inward.
    orientation: f64,
}

impl MeshSolid {
    /// Errors unless `mesh` is a closed manifold.
    pub fn new(mesh: &TriMesh) -> Result<Self, Error> {
        if !mesh.is_closed_manifold() {
            return Err(Error::InvalidInput("a signed distance needs a closed, consistently oriented mesh".into()));
        }
        let vertices: Vec<ParryVector> = mesh.positions.iter().map(|p| ParryVector::new(p.x, p.y, p.z)).collect();
        let shape = ParryMesh::with_flags(vertices, mesh.triangles.clone(), TriMeshFlags::ORIENTED)
            .map_err(|e| Error::InvalidInput(format!("mesh: {e}")))?;
        // Pseudo-normals assume outward faces; a closed mesh with negative volume faces inward.
        Ok(MeshSolid { shape, orientation: if mesh.volume() < 0.0 { -1.0 } else { 1.0 } })
    }

    /// Signed distance (negative inside): the distance to the nearest triangle by parry's BVH
    /// point projection, the sign from its angle-weighted pseudo-normal test (Bærentzen &
    /// Aanæs 2005), exact for closed oriented meshes.
    pub fn signed_distance(&self, p: &Point3<f64>) -> f64 {
        self.signed_distance_within(p, None).0
    }

    /// The signed distance of `p` and its nearest surface point. A known `surface` point (say,
    /// a neighbour's nearest) bounds the search by its distance, which leaves the answer as it is:
    /// the nearest point is no farther than any surface point.
    fn signed_distance_within(&self, p: &Point3<f64>, surface: Option<Point3<f64>>) -> (f64, Point3<f64>) {
        let q = ParryVector::new(p.x, p.y, p.z);
        // A hair above the bound, so that rounding in the search's own distances cannot lose the
        // point that attains it.
        let bounded = surface.and_then(|s| {
            let bound = (s - p).norm() * (1.0 + 1e-9) + f64::MIN_POSITIVE;
            self.shape.project_local_point_with_max_dist(q, false, bound)
        });
        let projection = bounded.unwrap_or_else(|| self.shape.project_local_point(q, false));
        let d = (projection.point - q).length();
        let nearest = Point3::new(projection.point.x, projection.point.y, projection.point.z);
        (self.orientation * if projection.is_inside { -d } else { d }, nearest)
    }
}
