//! Marching-Primitives (Liu, Wu, Lin, Wang & Fang, CVPR 2023): primitives from a signed
//! distance grid, deepest first.
//!
//! At a level L, the nodes with d < −L not yet consumed form connected components (6-neighbour);
//! each component is the core of one part. A superquadric starts from the component's principal
//! axes (semi-axes √(3λ) + L: the core is the part eroded by L), and is fitted by
//! [`supershape::fit::fit_sdf`] to the truncated field on the nodes of the component's box
//! dilated by L + 2t, plus a sparse sample of all nodes farther than t outside the object —
//! Gaussian–uniform weighting, so nodes of neighbouring parts count as outliers. The nodes inside the fitted primitive are consumed; the components at the same level
//! are searched again, and when none is left the level falls (×0.7) until it reaches half a
//! cell. Last, primitives that cover almost no interior node that no other primitive covers
//! are pruned, and the K that cover the most are kept.

use crate::grid::components;
use crate::{AbstractOptions, Abstraction, Frame, Method, SdfGrid};
use nalgebra::{Matrix3, Point3, Rotation3, UnitQuaternion, Vector3};
use rayon::prelude::*;
use supershape::fit::{fit_sdf, signed_radial_distance, FitOptions};
use supershape::{Error, Pose, Superellipsoid};

/// Most field samples per fit (a regular subsample of the dilated box).
const MAX_SAMPLES: usize = 6000;
const LEVEL_FACTOR: f64 = 0.7;
/// The fitted field is the distance truncated at this many cells.
pub(crate) const TRUNCATION_CELLS: f64 = 3.0;
/// Far-outside nodes added to every fit.
const FAR_SAMPLES: usize = 2000;

/// Marching-Primitives on `grid` (world frame).
pub(crate) fn abstract_grid(grid: &SdfGrid, options: &AbstractOptions, progress: &(dyn Fn(&str) + Sync)) -> Result<Abstraction, Error> {
    let (lo, hi) = grid.bounds();
    let frame = Frame::of_box(lo, hi)?;
    let h = grid.cell / frame.scale;
    let nodes: Vec<Point3<f64>> = (0..grid.values.len()).map(|n| frame.apply(&grid.node(n))).collect();
    let sdf: Vec<f64> = grid.values.iter().map(|v| v / frame.scale).collect();
    let interior = sdf.iter().filter(|&&v| v < 0.0).count();
    if interior == 0 {
        return Err(Error::InvalidInput("the distance field has no interior".into()));
    }
    let truncation = TRUNCATION_CELLS * h;
    let min_voxels = 8;
    let deepest = -sdf.iter().cloned().fold(f64::INFINITY, f64::min);
    // Nodes well outside the object, from the whole grid: with every fit, so that no primitive
    // grows into empty space beyond its component's box, where it would be unconstrained.
    let outside: Vec<usize> = (0..sdf.len()).filter(|&n| sdf[n] >= truncation).collect();
    let far_outside: Vec<usize> = outside.iter().step_by(outside.len().div_ceil(FAR_SAMPLES).max(1)).copied().collect();
    let mut consumed = vec![false; sdf.len()];
    let mut primitives: Vec<Superellipsoid> = Vec::new();
    let budget = 2 * options.max_primitives;
    let mut level = LEVEL_FACTOR * deepest;
    while level >= 0.5 * h && primitives.len() < budget {
        let components: Vec<Vec<usize>> =
            components(&grid.dims, |n| !consumed[n] && sdf[n] < -level).into_iter().filter(|c| c.len() >= min_voxels).collect();
        if components.is_empty() {
            level *= LEVEL_FACTOR;
            continue;
        }
        progress(&format!("marching primitives: level {:.4}, {} primitives, {} new cores", level, primitives.len(), components.len()));
        let fitted: Vec<Option<Superellipsoid>> =
            components.par_iter().map(|c| fit_component(grid, &nodes, &sdf, &far_outside, c, level, truncation)).collect();
        for (component, fit) in components.iter().zip(fitted) {
            let mut any = false;
            if let Some(s) = fit {
                let (clo, chi) = box_of(&nodes, component, level + 2.0 * truncation);
                for n in nodes_in_box(grid, &frame, clo, chi) {
                    if !consumed[n] && signed_radial_distance(&s, &nodes[n]) < 0.5 * h {
                        consumed[n] = true;
                        any |= component.binary_search(&n).is_ok();
                    }
                }
                if primitives.len() < budget {
                    primitives.push(s);
                }
            }
            // A fit that swallowed none of its own core must not find the core again.
            if !any {
                component.iter().for_each(|&n| consumed[n] = true);
            }
        }
    }
    let primitives = prune(&nodes, &sdf, primitives, min_voxels, options.max_primitives);
    if primitives.is_empty() {
        return Err(Error::InvalidInput("no primitive could be fitted to the distance field".into()));
    }
    let primitives = primitives.iter().map(|s| frame.world(s)).collect::<Result<Vec<_>, _>>()?;
    Ok(Abstraction {
        deformations: vec![supershape::solid::Deformation::NONE; primitives.len()],
        primitives,
        toroids: Vec::new(),
        subtracted: Vec::new(),
        labels: Vec::new(),
        method: Method::Marching,
        coverage: f64::NAN,
        tolerance: options.tolerance * frame.scale,
    })
}

/// The box of some nodes, dilated by `margin`.
fn box_of(nodes: &[Point3<f64>], members: &[usize], margin: f64) -> (Point3<f64>, Point3<f64>) {
    let first = nodes[members[0]];
    let (lo, hi) = members.iter().fold((first, first), |(lo, hi), &n| (lo.inf(&nodes[n]), hi.sup(&nodes[n])));
    (lo - Vector3::repeat(margin), hi + Vector3::repeat(margin))
}

/// Node numbers inside a normalised box.
fn nodes_in_box(grid: &SdfGrid, frame: &Frame, lo: Point3<f64>, hi: Point3<f64>) -> Vec<usize> {
    let [nx, ny, nz] = grid.dims;
    let origin = frame.apply(&grid.origin);
    let h = grid.cell / frame.scale;
    let range = |k: usize, n: usize| {
        let a = ((lo[k] - origin[k]) / h).floor().max(0.0) as usize;
        let b = (((hi[k] - origin[k]) / h).ceil().max(0.0) as usize).min(n - 1);
        a..=b
    };
    let (ri, rj, rk) = (range(0, nx), range(1, ny), range(2, nz));
    let mut out = Vec::new();
    for k in rk {
        for j in rj.clone() {
            for i in ri.clone() {
                out.push(i + nx * (j + ny * k));
            }
        }
    }
    out
}

/// Fits one primitive to the field around a core component.
fn fit_component(
    grid: &SdfGrid,
    nodes: &[Point3<f64>],
    sdf: &[f64],
    far_outside: &[usize],
    component: &[usize],
    level: f64,
    truncation: f64,
) -> Option<Superellipsoid> {
    let n = component.len() as f64;
    let centre = component.iter().fold(Vector3::zeros(), |a, &m| a + nodes[m].coords) / n;
    let cov = component.iter().fold(Matrix3::zeros(), |a, &m| {
        let d = nodes[m].coords - centre;
        a + d * d.transpose()
    }) / n;
    let eigen = cov.symmetric_eigen();
    let mut axes = eigen.eigenvectors;
    if axes.determinant() < 0.0 {
        axes.column_mut(2).neg_mut();
    }
    let h = {
        let (lo, hi) = grid.bounds();
        grid.cell / (hi - lo).norm()
    };
    let scale = [0, 1, 2].map(|k| (3.0 * eigen.eigenvalues[k].max(0.0)).sqrt() + level + 0.5 * h);
    let start = Superellipsoid::new(1.0, 1.0, scale)
        .ok()?
        .with_pose(Pose::from_parts(centre.into(), UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(axes))))
        .ok()?;
    let (lo, hi) = box_of(nodes, component, level + 2.0 * truncation);
    let frame = Frame::of_box(grid.origin, grid.bounds().1).ok()?;
    let candidates = nodes_in_box(grid, &frame, lo, hi);
    let stride = candidates.len().div_ceil(MAX_SAMPLES).max(1);
    let chosen: Vec<usize> = candidates.into_iter().step_by(stride).chain(far_outside.iter().copied()).collect();
    let points: Vec<Point3<f64>> = chosen.iter().map(|&m| nodes[m]).collect();
    let values: Vec<f64> = chosen.iter().map(|&m| sdf[m].clamp(-truncation, truncation)).collect();
    fit_sdf(&points, &values, truncation, &start, &FitOptions::default()).ok().map(|f| f.superellipsoid)
}

/// Drops primitives that cover fewer than `min_voxels` interior nodes no other primitive covers
/// (redundant), then keeps the `max` covering the most interior nodes.
fn prune(nodes: &[Point3<f64>], sdf: &[f64], mut primitives: Vec<Superellipsoid>, min_voxels: usize, max: usize) -> Vec<Superellipsoid> {
    let interior: Vec<usize> = (0..sdf.len()).filter(|&n| sdf[n] < 0.0).collect();
    let mut inside: Vec<Vec<bool>> = primitives.par_iter().map(|s| interior.iter().map(|&n| s.is_inside(&nodes[n])).collect()).collect();
    // How many primitives cover each interior node.
    let mut cover: Vec<u32> = (0..interior.len()).map(|m| inside.iter().filter(|row| row[m]).count() as u32).collect();
    while !primitives.is_empty() {
        let unique: Vec<usize> = inside.iter().map(|row| (0..interior.len()).filter(|&m| row[m] && cover[m] == 1).count()).collect();
        let k = (0..primitives.len()).min_by_key(|&k| unique[k]).expect("not empty");
        if unique[k] >= min_voxels && primitives.len() <= max {
            break;
        }
        for (c, &hit) in cover.iter_mut().zip(&inside[k]) {
            *c -= u32::from(hit);
        }
        primitives.remove(k);
        inside.remove(k);
    }
    primitives
}
