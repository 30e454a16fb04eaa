//! Isosurface meshing of any [`Field`]: marching tetrahedra on the Kuhn (Freudenthal)
//! subdivision of a regular grid, visiting only the blocks where the surface can be.
//!
//! Why tetrahedra and not the 256-case marching-cubes table: every cube is split into the six
//! tetrahedra around its main diagonal, the same way in every cube, so the subdivision is a
//! simplicial complex and the zero set of the piecewise-linear interpolant is a closed
//! 2-manifold — watertight, manifold and consistently oriented by construction, with no
//! ambiguous cases to resolve. The price is about twice the triangles of marching cubes.
//!
//! Work is bounded by the field: space is split into blocks of 4³ cells, and an octree over
//! the blocks asks [`Field::classify`] whether a block can hold surface; only those blocks are
//! sampled. Vertices on block faces are shared through a global edge key.

use super::TriMesh;
use crate::implicit::{Field, Region};
use crate::Error;
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;
use std::sync::OnceLock;

/// Grid spacing of an isosurface mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Resolution {
    /// This many cells along the longest side of the field's bounds.
    Cells(usize),
    /// Cells of this edge length.
    CellSize(f64),
}

/// Options of [`mesh_field`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsosurfaceOptions {
    /// Grid spacing.
    pub resolution: Resolution,
    /// Refuse grids with more cells than this (a guard for servers and typos).
    pub max_cells: u64,
}

impl IsosurfaceOptions {
    /// `n` cells along the longest side, at most 1024³ cells in all.
    pub fn cells(n: usize) -> Self {
        IsosurfaceOptions { resolution: Resolution::Cells(n), max_cells: 1 << 30 }
    }
}

const BLOCK: usize = 4;

/// Meshes the zero set of `field` inside its bounds: a closed, consistently oriented
/// (outward, where f < 0) manifold with vertex normals −∇f/|∇f|. An empty solid gives an
/// empty mesh; an unbounded one is an error.
pub fn mesh_field<F: Field + ?Sized>(field: &F, options: &IsosurfaceOptions) -> Result<TriMesh, Error> {
    let bounds = field.bounds();
    if bounds.is_empty() {
        return Ok(TriMesh::default());
    }
    if !bounds.is_bounded() {
        return Err(Error::Mesh("the solid is unbounded (a complement?): intersect it with a bounded shape".into()));
    }
    let extent = bounds.max - bounds.min;
    let h = match options.resolution {
        Resolution::Cells(n) if n >= 2 => extent.max() / n as f64,
        Resolution::CellSize(h) if h > 0.0 && h.is_finite() => h,
        r => return Err(Error::Mesh(format!("invalid resolution {r:?}: need at least 2 cells, or a positive cell size"))),
    };
    if h.is_nan() || h <= 0.0 {
        return Err(Error::Mesh("the solid has zero extent".into()));
    }
    // A margin of 1.5 cells keeps the surface off the grid's faces, so the mesh closes.
    let origin = bounds.min - Vector3::repeat(1.5 * h);
    let blocks: [usize; 3] = std::array::from_fn(|i| ((extent[i] + 3.0 * h) / h / BLOCK as f64).ceil().max(1.0) as usize);
    let cells = blocks.iter().map(|&b| (b * BLOCK) as u64).product::<u64>();
    if cells > options.max_cells {
        return Err(Error::Mesh(format!("{cells} cells exceed the limit of {}; use a coarser resolution", options.max_cells)));
    }
    let grid = Grid { origin, h, points: blocks.map(|b| b * BLOCK + 1) };

    let active = active_blocks(field, &grid, [0; 3], blocks);
    let parts: Vec<BlockMesh> = active.par_iter().map(|&b| march_block(field, &grid, b)).collect();

    let mut vertices: Vec<(u64, Point3<f64>)> = parts.iter().flat_map(|p| p.vertices.iter().copied()).collect();
    vertices.par_sort_unstable_by_key(|v| v.0);
    vertices.dedup_by_key(|v| v.0);
    let index = |key: u64| vertices.binary_search_by_key(&key, |v| v.0).expect("every edge key has a vertex") as u32;
    let triangles: Vec<[u32; 3]> = parts.par_iter().flat_map_iter(|p| p.triangles.iter().map(|t| t.map(index))).collect();
    let positions: Vec<Point3<f64>> = vertices.iter().map(|v| v.1).collect();

    let mut mesh = TriMesh { positions, normals: Vec::new(), triangles };
    // Forward differences (4 evaluations, error ~1e-6 relative) are plenty for shading normals.
    let step = 1e-6 * bounds.diagonal();
    let gradients: Vec<Option<Vector3<f64>>> = mesh
        .positions
        .par_iter()
        .map(|p| {
            let f = field.value(p);
            Some(Vector3::from_fn(|i, _| (f - field.value(&(p + Vector3::ith(i, step)))) / step))
        })
        .collect();
    mesh.normals = super::fill_normals(&mesh, gradients);
    Ok(mesh)
}

struct Grid {
    origin: Point3<f64>,
    h: f64,
    points: [usize; 3],
}

impl Grid {
    fn point(&self, i: usize, j: usize, k: usize) -> Point3<f64> {
        self.origin + Vector3::new(i as f64, j as f64, k as f64) * self.h
    }
    fn key(&self, i: usize, j: usize, k: usize) -> u64 {
        ((k * self.points[1] + j) * self.points[0] + i) as u64
    }
}

/// The blocks in [lo, lo + size) that the field cannot rule out, by octree descent.
fn active_blocks<F: Field + ?Sized>(field: &F, grid: &Grid, lo: [usize; 3], size: [usize; 3]) -> Vec<[usize; 3]> {
    let span = BLOCK as f64 * grid.h;
    let a = grid.origin + Vector3::new(lo[0] as f64, lo[1] as f64, lo[2] as f64) * span;
    let d = Vector3::new(size[0] as f64, size[1] as f64, size[2] as f64) * span;
    if field.classify(&(a + d / 2.0), d.norm() / 2.0, 0.0) != Region::Boundary {
        return Vec::new();
    }
    if size == [1, 1, 1] {
        return vec![lo];
    }
    let halves = size.map(|s| if s > 1 { [s / 2, s - s / 2] } else { [s, 0] });
    let children: Vec<([usize; 3], [usize; 3])> = (0..8)
        .filter_map(|c: usize| {
            let pick = |axis: usize| {
                let bit = (c >> axis) & 1;
                let [first, second] = halves[axis];
                if bit == 0 {
                    Some((lo[axis], first))
                } else if second > 0 {
                    Some((lo[axis] + first, second))
                } else {
                    None
                }
            };
            let (x, y, z) = (pick(0)?, pick(1)?, pick(2)?);
            Some(([x.0, y.0, z.0], [x.1, y.1, z.1]))
        })
        .collect();
    children.into_par_iter().flat_map_iter(|(l, s)| active_blocks(field, grid, l, s)).collect()
}

struct BlockMesh {
    /// (edge key, position), one per edge crossing, sorted by key.
    vertices: Vec<(u64, Point3<f64>)>,
    triangles: Vec<[u64; 3]>,
}

/// The six Kuhn tetrahedra of a cube, as corner indices (bit 0: +x, bit 1: +y, bit 2: +z);
/// every edge runs from a corner to a superset corner.
const TETS: [[usize; 4]; 6] = [[0, 1, 3, 7], [0, 1, 5, 7], [0, 2, 3, 7], [0, 2, 6, 7], [0, 4, 5, 7], [0, 4, 6, 7]];

/// Triangles (as tetrahedron edges) per tetrahedron and inside-mask.
type TriangleTable = [[Vec<[[usize; 2]; 3]>; 16]; 6];

/// For each tetrahedron and inside-mask, the triangles as triples of tetrahedron edges
/// (pairs of local vertex indices), ordered so the normal points out of the solid.
fn triangle_table() -> &'static TriangleTable {
    static TABLE: OnceLock<TriangleTable> = OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|t| {
            let corner = |v: usize| {
                let c = TETS[t][v];
                Vector3::new((c & 1) as f64, ((c >> 1) & 1) as f64, ((c >> 2) & 1) as f64)
            };
            let mid = |e: [usize; 2]| (corner(e[0]) + corner(e[1])) / 2.0;
            std::array::from_fn(|mask| {
                let inside: Vec<usize> = (0..4).filter(|v| mask >> v & 1 == 1).collect();
                let outside: Vec<usize> = (0..4).filter(|v| mask >> v & 1 == 0).collect();
                let polygon: Vec<[usize; 2]> = match (inside.len(), outside.len()) {
                    (1, 3) => outside.iter().map(|&o| [inside[0], o]).collect(),
                    (3, 1) => inside.iter().map(|&i| [i, outside[0]]).collect(),
                    (2, 2) => vec![[inside[0], outside[0]], [inside[0], outside[1]], [inside[1], outside[1]], [inside[1], outside[0]]],
                    _ => return Vec::new(),
                };
                // Orient by the midpoint polygon, whose orientation the true crossings share (they
                // lie on the same edges, in the same plane order).
                let centroid = |vs: &[usize]| vs.iter().map(|&v| corner(v)).sum::<Vector3<f64>>() / vs.len() as f64;
                let outward = centroid(&outside) - centroid(&inside);
                let mut polygon = polygon;
                let n = (mid(polygon[1]) - mid(polygon[0])).cross(&(mid(polygon[2]) - mid(polygon[0])));
                if n.dot(&outward) < 0.0 {
                    polygon.reverse();
                }
                (1..polygon.len() - 1).map(|k| [polygon[0], polygon[k], polygon[k + 1]]).collect()
            })
        })
    })
}

fn march_block<F: Field + ?Sized>(field: &F, grid: &Grid, block: [usize; 3]) -> BlockMesh {
    const N: usize = BLOCK + 1;
    let base = block.map(|b| b * BLOCK);
    let mut values = vec![0.0f64; N * N * N];
    for k in 0..N {
        for j in 0..N {
            for i in 0..N {
                values[(k * N + j) * N + i] = field.value(&grid.point(base[0] + i, base[1] + j, base[2] + k));
            }
        }
    }
    let at = |i: usize, j: usize, k: usize| values[(k * N + j) * N + i];
    let table = triangle_table();
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for k in 0..BLOCK {
        for j in 0..BLOCK {
            for i in 0..BLOCK {
                let corner_value: [f64; 8] = std::array::from_fn(|c| at(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1)));
                let inside = corner_value.map(|v| v >= 0.0);
                if inside.iter().all(|&s| s) || inside.iter().all(|&s| !s) {
                    continue;
                }
                let global = |c: usize| [base[0] + i + (c & 1), base[1] + j + (c >> 1 & 1), base[2] + k + (c >> 2 & 1)];
                for (t, tet) in TETS.iter().enumerate() {
                    let mask = (0..4).fold(0, |m, v| m | (usize::from(inside[tet[v]]) << v));
                    for tri in &table[t][mask] {
                        triangles.push(tri.map(|[a, b]| {
                            // Every tetrahedron edge runs from corner u to a superset corner v.
                            let (u, v) = if tet[a] < tet[b] { (tet[a], tet[b]) } else { (tet[b], tet[a]) };
                            let [gi, gj, gk] = global(u);
                            let key = grid.key(gi, gj, gk) * 8 + (u ^ v) as u64;
                            let (fu, fv) = (corner_value[u], corner_value[v]);
                            let s = fu / (fu - fv);
                            let s = if s.is_finite() { s.clamp(0.0, 1.0) } else { 0.5 };
                            let [vi, vj, vk] = global(v);
                            let (pu, pv) = (grid.point(gi, gj, gk), grid.point(vi, vj, vk));
                            vertices.push((key, pu + (pv - pu) * s));
                            key
                        }));
                    }
                }
            }
        }
    }
    vertices.sort_unstable_by_key(|v| v.0);
    vertices.dedup_by_key(|v| v.0);
    BlockMesh { vertices, triangles }
}
