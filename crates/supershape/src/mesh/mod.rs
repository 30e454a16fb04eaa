//! Triangle meshes: the mesh type, its mass properties and topology checks, and parametric
//! meshing of every solid (watertight and manifold by construction).

pub mod isosurface;
mod parametric;
mod rings;

use nalgebra::{Matrix3, Point3, Vector3};

/// How finely to mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshOptions {
    /// Segments around the longest ring (the equator of a superellipsoid). Rounded to the
    /// nearest c·2^k with c ∈ {4, …, 7} so rings can be thinned by halving towards the poles;
    /// the other direction gets as many segments as keep quads near-square.
    pub resolution: usize,
}

impl MeshOptions {
    /// `resolution` segments around.
    pub fn with_resolution(resolution: usize) -> Self {
        MeshOptions { resolution }
    }
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions { resolution: 128 }
    }
}

/// An indexed triangle mesh with per-vertex unit normals; triangles wind counter-clockwise seen
/// from outside.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions.
    pub positions: Vec<Point3<f64>>,
    /// Per-vertex unit normals (same length as `positions`).
    pub normals: Vec<Vector3<f64>>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

/// Volume, centroid and inertia tensor of a solid of unit density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// Volume.
    pub volume: f64,
    /// Centroid.
    pub centroid: Point3<f64>,
    /// Inertia tensor about the centroid, unit density: I = ∫ (|r|²·Id − r rᵀ) dV.
    pub inertia: Matrix3<f64>,
}

/// Topology defects of a mesh; all zero for a closed, oriented 2-manifold.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ManifoldReport {
    /// Edges used by one triangle only.
    pub boundary_edges: usize,
    /// Edges used by three or more triangles.
    pub non_manifold_edges: usize,
    /// Edges whose two triangles traverse them in the same direction (inconsistent winding).
    pub misoriented_edges: usize,
    /// Triangles with a repeated vertex index.
    pub degenerate_triangles: usize,
}

impl ManifoldReport {
    /// No defect of any kind.
    pub fn is_closed_manifold(&self) -> bool {
        *self == ManifoldReport::default()
    }
}

impl TriMesh {
    /// A mesh of `positions` and `triangles` whose vertex normals are the area-weighted means
    /// of the adjacent face normals (for data without normals: a file, an array).
    pub fn from_faces(positions: Vec<Point3<f64>>, triangles: Vec<[u32; 3]>) -> TriMesh {
        let mut mesh = TriMesh { positions, normals: Vec::new(), triangles };
        mesh.normals = fill_normals(&mesh, vec![None; mesh.positions.len()]);
        mesh
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    fn corners(&self, t: &[u32; 3]) -> [Point3<f64>; 3] {
        t.map(|i| self.positions[i as usize])
    }

    /// Signed volume by the divergence theorem (positive for outward winding).
    pub fn volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = self.corners(t);
                a.coords.dot(&b.coords.cross(&c.coords))
            })
            .sum::<f64>()
            / 6.0
    }

    /// Total triangle area.
    pub fn surface_area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = self.corners(t);
                (b - a).cross(&(c - a)).norm()
            })
            .sum::<f64>()
            / 2.0
    }

    /// Volume, centroid and unit-density inertia of the enclosed solid, exactly for the
    /// polyhedron (sum over tetrahedra from the origin: ∫x_i x_j dV = D/120·(Σ_k v_k,i v_k,j +
    /// (Σ_k v_k,i)(Σ_k v_k,j)), D the 6-volume of the tetrahedron).
    pub fn mass_properties(&self) -> MassProperties {
        let mut volume = 0.0;
        let mut first = Vector3::zeros();
        let mut second = Matrix3::zeros();
        for t in &self.triangles {
            let [a, b, c] = self.corners(t).map(|p| p.coords);
            let d = a.dot(&b.cross(&c));
            volume += d / 6.0;
            let s = a + b + c;
            first += s * (d / 24.0);
            second += (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose()) * (d / 120.0);
        }
        let centroid = first / volume;
        let central = second - centroid * centroid.transpose() * volume;
        let inertia = Matrix3::identity() * central.trace() - central;
        MassProperties { volume, centroid: Point3::from(centroid), inertia }
    }

    /// Appends `other`'s vertices and triangles (a disjoint union: nothing is welded).
    pub fn append(&mut self, other: &TriMesh) {
        let offset = self.positions.len() as u32;
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.triangles.extend(other.triangles.iter().map(|t| t.map(|i| i + offset)));
    }

    /// Counts boundary, non-manifold and misoriented edges and degenerate triangles.
    pub fn manifold_report(&self) -> ManifoldReport {
        let mut report = ManifoldReport::default();
        // Undirected edge key with a direction bit.
        let mut edges: Vec<(u64, bool)> = Vec::with_capacity(self.triangles.len() * 3);
        for t in &self.triangles {
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                report.degenerate_triangles += 1;
            }
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let (lo, hi) = if a < b { (a, b) } else { (b, a) };
                edges.push(((u64::from(lo) << 32) | u64::from(hi), a < b));
            }
        }
        edges.sort_unstable();
        let mut i = 0;
        while i < edges.len() {
            let mut j = i;
            while j < edges.len() && edges[j].0 == edges[i].0 {
                j += 1;
            }
            match j - i {
                1 => report.boundary_edges += 1,
                2 if edges[i].1 == edges[i + 1].1 => report.misoriented_edges += 1,
                2 => {}
                _ => report.non_manifold_edges += 1,
            }
            i = j;
        }
        report
    }

    /// Whether the mesh is a closed, consistently oriented edge-manifold with no degenerate
    /// triangle.
    pub fn is_closed_manifold(&self) -> bool {
        self.manifold_report().is_closed_manifold()
    }

    /// Euler characteristic V − E + F (2 for a sphere, 0 for a torus) of a closed manifold mesh.
    pub fn euler_characteristic(&self) -> i64 {
        // every edge is shared by two triangles
        self.positions.len() as i64 - (self.triangles.len() as i64 * 3) / 2 + self.triangles.len() as i64
    }

    /// Axis-aligned bounds (min, max); `None` for an empty mesh.
    pub fn bounds(&self) -> Option<(Point3<f64>, Point3<f64>)> {
        let first = *self.positions.first()?;
        Some(self.positions.iter().fold((first, first), |(lo, hi), p| (lo.inf(p), hi.sup(p))))
    }

    /// The smallest interior angle over all triangles, radians (a sliver has a tiny one).
    pub fn min_angle(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = self.corners(t);
                let angle = |p: Point3<f64>, q: Point3<f64>, r: Point3<f64>| (q - p).angle(&(r - p));
                angle(a, b, c).min(angle(b, c, a)).min(angle(c, a, b))
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Applies a rigid transform to positions and normals.
    pub fn transform(&mut self, pose: &crate::Pose) {
        if *pose == crate::Pose::identity() {
            return;
        }
        for p in &mut self.positions {
            *p = pose * *p;
        }
        for n in &mut self.normals {
            *n = pose.rotation * *n;
        }
    }
}

/// Unit normals: the analytic ones where given and finite, elsewhere the area-weighted mean of
/// the adjacent face normals.
pub(crate) fn fill_normals(mesh: &TriMesh, analytic: Vec<Option<Vector3<f64>>>) -> Vec<Vector3<f64>> {
    let mut normals: Vec<Vector3<f64>> = analytic
        .iter()
        .map(|n| n.filter(|v| v.iter().all(|c| c.is_finite()) && v.norm() > 0.0).map_or(Vector3::zeros(), |v| v.normalize()))
        .collect();
    let missing: Vec<bool> = normals.iter().map(|n| *n == Vector3::zeros()).collect();
    if missing.iter().any(|&m| m) {
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            let face = (b - a).cross(&(c - a));
            for &i in t {
                if missing[i as usize] {
                    normals[i as usize] += face;
                }
            }
        }
        for (n, &m) in normals.iter_mut().zip(&missing) {
            if m {
                *n = n.try_normalize(0.0).unwrap_or(Vector3::z());
            }
        }
    }
    normals
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> TriMesh {
        let positions: Vec<Point3<f64>> =
            (0..8).map(|i| Point3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64)).collect();
        let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
        let triangles = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
        TriMesh { normals: vec![Vector3::z(); 8], positions, triangles }
    }

    #[test]
    fn unit_cube_properties() {
        let m = cube();
        assert!(m.is_closed_manifold());
        assert_eq!(m.euler_characteristic(), 2);
        let mp = m.mass_properties();
        assert!((mp.volume - 1.0).abs() < 1e-15);
        assert!((mp.centroid - Point3::new(0.5, 0.5, 0.5)).norm() < 1e-15);
        // cube of side 1: I = 1/6 on the diagonal about the centroid
        assert!((mp.inertia - Matrix3::identity() / 6.0).norm() < 1e-14);
        assert!((m.surface_area() - 6.0).abs() < 1e-14);
    }

    #[test]
    fn defects_are_reported() {
        let mut m = cube();
        m.triangles.pop();
        assert_eq!(m.manifold_report().boundary_edges, 3);
        let mut m = cube();
        m.triangles[0].swap(0, 1);
        assert_eq!(m.manifold_report().misoriented_edges, 3);
    }
}
