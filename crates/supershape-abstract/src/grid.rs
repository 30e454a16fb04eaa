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
    /// [`MeshSolid::signed_distance`]).
    pub fn from_mesh(mesh: &TriMesh, resolution: usize) -> Result<Self, Error> {
        SdfGrid::from_mesh_capped(mesh, resolution, f64::INFINITY)
    }

    /// The signed distance grid of a closed, consistently oriented triangle mesh, exact inside
    /// the mesh and up to `cap_cells` cells outside it; nodes farther outside hold `cap_cells`
    /// cells (a truncated field: all that fitting to a truncated distance needs, and what makes
    /// a hollow mesh cheap — a node's search costs about its distance from the surface, and
    /// most of a mug's grid is air). Values not capped are those of
    /// [`MeshSolid::signed_distance`] to the bit.
    ///
    /// Nodes go a row of x at a time, each search bounded by the cap and by the distance to the
    /// predecessor's nearest surface point (≥ the node's own distance). The nodes with no
    /// surface within the cap form 6-connected regions that no surface crosses (two neighbours
    /// farther than a cell from it have none between them), so one search per region gives its
    /// sign; the inside regions are then searched in full.
    pub fn from_mesh_capped(mesh: &TriMesh, resolution: usize, cap_cells: f64) -> Result<Self, Error> {
        if cap_cells.is_nan() || cap_cells < 1.0 {
            return Err(Error::invalid("cap_cells", cap_cells, "expected at least one cell"));
        }
        let solid = MeshSolid::new(mesh)?;
        let (lo, hi) = mesh.positions.iter().fold((mesh.positions[0], mesh.positions[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let grid = SdfGrid::layout(lo, hi, resolution)?;
        let cap = cap_cells * grid.cell;
        let nx = grid.dims[0];
        // Runs of consecutive nodes along x, each searched in order with its predecessor's hint;
        // a node with no surface within the cap is NaN for now.
        let search = |run: &[usize], cap: f64| -> Vec<f64> {
            let mut nearest: Option<Point3<f64>> = None;
            run.iter()
                .map(|&n| {
                    let p = grid.node(n);
                    let hint = nearest.map_or(f64::INFINITY, |s| (s - p).norm() * (1.0 + 1e-9) + f64::MIN_POSITIVE);
                    // The hint's point lies within its bound; should rounding lose it, the cap
                    // still decides.
                    let found = solid
                        .signed_distance_within(&p, hint.min(cap))
                        .or_else(|| (hint < cap).then(|| solid.signed_distance_within(&p, cap)).flatten());
                    nearest = found.map(|(_, s)| s);
                    found.map_or(f64::NAN, |(d, _)| d)
                })
                .collect()
        };
        let all: Vec<usize> = (0..grid.dims.iter().product::<usize>()).collect();
        let mut values: Vec<f64> = all.par_chunks(nx).flat_map_iter(|row| search(row, cap)).collect();
        for region in components(&grid.dims, |n| values[n].is_nan()) {
            if solid.signed_distance(&grid.node(region[0])) > 0.0 {
                region.iter().for_each(|&n| values[n] = cap);
            } else {
                let runs: Vec<&[usize]> = region.chunk_by(|&a, &b| b == a + 1 && b % nx != 0).collect();
                let found: Vec<Vec<f64>> = runs.par_iter().map(|run| search(run, f64::INFINITY)).collect();
                for (run, found) in runs.iter().zip(found) {
                    run.iter().zip(found).for_each(|(&n, d)| values[n] = d);
                }
            }
        }
        SdfGrid::new(grid.origin, grid.cell, grid.dims, values)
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
        self.signed_distance_within(p, f64::INFINITY).map_or(0.0, |(d, _)| d)
    }

    /// The signed distance of `p` and its nearest surface point, if that lies within
    /// `max_distance` (which bounds the search: a known surface point's distance, say a
    /// neighbour's nearest, leaves the answer as it is and skips most of the hierarchy).
    fn signed_distance_within(&self, p: &Point3<f64>, max_distance: f64) -> Option<(f64, Point3<f64>)> {
        let q = ParryVector::new(p.x, p.y, p.z);
        let projection = if max_distance.is_finite() {
            self.shape.project_local_point_with_max_dist(q, false, max_distance)?
        } else {
            self.shape.project_local_point(q, false)
        };
        let d = (projection.point - q).length();
        let nearest = Point3::new(projection.point.x, projection.point.y, projection.point.z);
        Some((self.orientation * if projection.is_inside { -d } else { d }, nearest))
    }
}

/// Connected components (6-neighbour) of the nodes of a grid of `dims` where `inside`, each
/// sorted.
pub(crate) fn components(dims: &[usize; 3], inside: impl Fn(usize) -> bool) -> Vec<Vec<usize>> {
    let [nx, ny, nz] = dims.map(|d| d as isize);
    let total = (nx * ny * nz) as usize;
    let mut seen = vec![false; total];
    let mut out = Vec::new();
    for start in 0..total {
        if seen[start] || !inside(start) {
            continue;
        }
        seen[start] = true;
        let mut members = vec![start];
        let mut next = 0;
        while next < members.len() {
            let n = members[next] as isize;
            next += 1;
            let (i, j, k) = (n % nx, (n / nx) % ny, n / (nx * ny));
            for (di, dj, dk) in [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)] {
                let (a, b, c) = (i + di, j + dj, k + dk);
                if a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz {
                    continue;
                }
                let m = (a + nx * (b + ny * c)) as usize;
                if !seen[m] && inside(m) {
                    seen[m] = true;
                    members.push(m);
                }
            }
        }
        members.sort_unstable();
        out.push(members);
    }
    out
}
