//! The one mesher behind every parametric solid: a stack of closed rings of vertices, joined
//! ring to ring, capped by a single pole vertex at each end (sphere and tube topology) or closed
//! back onto the first ring (torus topology).
//!
//! Watertightness holds by construction, not by welding positions after the fact: a ring's
//! seam is an index wrap and a pole is one vertex, so no rounding in a signed power can open a
//! crack (the VTK/SCIRun superquadric bug). Rings may hold fewer vertices towards a pole — each
//! ring takes every s-th of the `n_master` positions, s a power of two — so triangles near a
//! pole are not needles.

use super::{fill_normals, TriMesh};
use nalgebra::{Point3, Vector3};

/// A vertex with its normal, if the shape knows it analytically there.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Vertex {
    pub position: Point3<f64>,
    pub normal: Option<Vector3<f64>>,
}

/// How rings are laid out.
pub(crate) struct RingLayout {
    /// Positions in a full ring.
    pub n_master: usize,
    /// Per ring, the power-of-two stride through the master positions (1 = full ring).
    pub strides: Vec<usize>,
    /// Torus topology: the last ring joins the first, whose master index `shift` lies at the
    /// last ring's master index 0 (non-zero for a twisted ring). `None`: two poles.
    pub periodic_shift: Option<usize>,
}

/// Rounds a requested ring size to the nearest c·2^k, c ∈ {4, …, 7}, at least 8.
pub(crate) fn round_resolution(requested: usize) -> usize {
    let mut best = 8usize;
    for k in 1..30 {
        for c in 4..=7usize {
            let candidate = c << k;
            if candidate.abs_diff(requested) < best.abs_diff(requested) {
                best = candidate;
            }
        }
    }
    best
}

/// Strides that keep each ring's segment length near `spacing`: ring j with circumference c_j
/// needs about c_j/spacing vertices; strides change by at most 2× between neighbours and leave
/// at least 4 vertices per ring.
pub(crate) fn ring_strides(n_master: usize, circumferences: &[f64], spacing: f64) -> Vec<usize> {
    let max_stride = 1usize << n_master.trailing_zeros();
    let max_stride = (1..=max_stride).rev().find(|s| s.is_power_of_two() && n_master / s >= 4).unwrap_or(1);
    let mut strides: Vec<usize> = circumferences
        .iter()
        .map(|&c| {
            let needed = (c / spacing).max(1.0);
            let ratio = n_master as f64 / needed;
            if ratio.is_finite() && ratio >= 2.0 {
                (1usize << (ratio.log2().floor() as u32).min(30)).min(max_stride)
            } else {
                1
            }
        })
        .collect();
    for j in 1..strides.len() {
        strides[j] = strides[j].min(2 * strides[j - 1]);
    }
    for j in (0..strides.len().saturating_sub(1)).rev() {
        strides[j] = strides[j].min(2 * strides[j + 1]);
    }
    strides
}

/// Builds the mesh. `vertex(ring, master_index)` gives the ring vertices; `poles` the two end
/// vertices when the layout is not periodic (the first below ring 0, the second above the last).
/// Triangles wind so that, for rings running counter-clockwise about +z and stacked upwards,
/// normals point outwards; if the enclosed volume comes out negative the winding is flipped.
pub(crate) fn ring_mesh(layout: &RingLayout, poles: Option<[Vertex; 2]>, vertex: impl Fn(usize, usize) -> Vertex) -> TriMesh {
    let n = layout.n_master;
    let ring_sizes: Vec<usize> = layout.strides.iter().map(|s| n / s).collect();
    let total: usize = ring_sizes.iter().sum::<usize>() + if poles.is_some() { 2 } else { 0 };
    let mut positions = Vec::with_capacity(total);
    let mut normals: Vec<Option<Vector3<f64>>> = Vec::with_capacity(total);
    let mut bases = Vec::with_capacity(ring_sizes.len());
    for (j, &stride) in layout.strides.iter().enumerate() {
        bases.push(positions.len() as u32);
        for k in 0..n / stride {
            let v = vertex(j, k * stride);
            positions.push(v.position);
            normals.push(v.normal);
        }
    }
    let mut triangles: Vec<[u32; 3]> = Vec::with_capacity(2 * total);
    let rings = ring_sizes.len();
    let ring_pair = |a: usize, b: usize| (bases[a], ring_sizes[a], layout.strides[a], bases[b], ring_sizes[b], layout.strides[b]);
    for j in 0..rings.saturating_sub(1) {
        let (a0, na, sa, b0, nb, sb) = ring_pair(j, j + 1);
        zip(&mut triangles, &positions, (a0, na, sa), (b0, nb, sb, 0));
    }
    match (layout.periodic_shift, poles) {
        (Some(shift), _) => {
            let (a0, na, sa, b0, nb, sb) = ring_pair(rings - 1, 0);
            zip(&mut triangles, &positions, (a0, na, sa), (b0, nb, sb, (shift % n) / sb));
        }
        (None, Some([south, north])) => {
            let s = positions.len() as u32;
            positions.push(south.position);
            normals.push(south.normal);
            let t = positions.len() as u32;
            positions.push(north.position);
            normals.push(north.normal);
            let (b0, nb) = (bases[0], ring_sizes[0] as u32);
            for k in 0..nb {
                triangles.push([b0 + (k + 1) % nb, b0 + k, s]);
            }
            let (b0, nb) = (bases[rings - 1], ring_sizes[rings - 1] as u32);
            for k in 0..nb {
                triangles.push([b0 + k, b0 + (k + 1) % nb, t]);
            }
        }
        (None, None) => {}
    }
    let mut mesh = TriMesh { positions, normals: Vec::new(), triangles };
    if mesh.volume() < 0.0 {
        for t in &mut mesh.triangles {
            t.swap(1, 2);
        }
    }
    mesh.normals = fill_normals(&mesh, normals);
    mesh
}

/// Joins ring A (base, size, stride) to ring B (base, size, stride, first index) with
/// `size_a + size_b` triangles, advancing along whichever ring's next master position comes
/// first and, on ties, taking the shorter diagonal.
fn zip(triangles: &mut Vec<[u32; 3]>, positions: &[Point3<f64>], a: (u32, usize, usize), b: (u32, usize, usize, usize)) {
    let (a0, na, sa) = a;
    let (b0, nb, sb, b_first) = b;
    let va = |i: usize| a0 + (i % na) as u32;
    let vb = |i: usize| b0 + ((b_first + i) % nb) as u32;
    let (mut ia, mut ib) = (0usize, 0usize);
    while ia < na || ib < nb {
        let advance_a = if ia == na {
            false
        } else if ib == nb {
            true
        } else {
            let (next_a, next_b) = ((ia + 1) * sa, (ib + 1) * sb);
            if next_a != next_b {
                next_a < next_b
            } else {
                let p = |v: u32| positions[v as usize];
                (p(va(ia + 1)) - p(vb(ib))).norm_squared() < (p(va(ia)) - p(vb(ib + 1))).norm_squared()
            }
        };
        if advance_a {
            triangles.push([va(ia), va(ia + 1), vb(ib)]);
            ia += 1;
        } else {
            triangles.push([va(ia), vb(ib + 1), vb(ib)]);
            ib += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolution_rounding() {
        assert_eq!(round_resolution(1000), 1024);
        assert_eq!(round_resolution(100), 96);
        assert_eq!(round_resolution(128), 128);
        assert_eq!(round_resolution(3), 8);
    }

    #[test]
    fn strides_halve_towards_small_rings() {
        let c = [0.1, 0.5, 1.0, 3.0, 6.0, 3.0, 0.1];
        let s = ring_strides(64, &c, 0.1);
        assert_eq!(s, vec![16, 8, 4, 2, 1, 2, 4]);
    }
}
