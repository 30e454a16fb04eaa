//! Hierarchical EMS with joint refinement, for point clouds (normalised: bounding-box diagonal 1).
//!
//! 1. *Hierarchy* (after the EMS reference's hierarchical mode): fit one superquadric by EMS to
//!    a cluster; the points it does not explain (farther than τ from its surface) are split into
//!    Euclidean clusters, and each is fitted in turn, largest first. A fit that explains too few
//!    points has its cluster cut in two across its principal axis instead.
//! 2. *Refinement* minimises one cost, C = Σᵢ min(dᵢ, τ)² + δ·Σⱼ min(eⱼ, c)²·ΔA + λ·K — dᵢ the
//!    Euclidean distance from point i to its nearest primitive; eⱼ the distance from a sample j
//!    of a primitive's exposed surface (inside no other primitive) to the nearest point, less
//!    1.5× the typical gap between samples of the data (0 if negative), each
//!    sample standing for the area ΔA around it and δ the points per unit area, so surface
//!    that no data supports costs what as many missing points would (c times τ farther: see
//!    the end of this list); K the number of
//!    primitives, λ = 4·m·τ² the price of a primitive (m = the least points it must explain) — by moves
//!    that are each kept only if C falls:
//!    refit every primitive to the points nearest to it (warm-started EMS); split one in two
//!    across the principal axis of its points; add primitives for the clusters of uncovered
//!    points; replace two adjacent primitives by one fitted
//!    to both point sets (merge, as the split/merge moves of Wu et al.'s nonparametric
//!    abstraction); delete primitives whose points others explain (prune: redundant, or mostly
//!    inside another). Thin parts survive because their points are farther than τ from every
//!    other primitive.
//! 3. *Carving* (`carve`) turns hollows into subtracted parts. The exposure cap c is τ until
//!    then: a hollow's inner part, before it is subtracted, shows its open end, and at a larger
//!    cap that costs more than the points of the inner wall it explains — the refinement would
//!    replace it by bloated solid parts. When no cavity is found the refinement goes on with
//!    c = 2τ and the result is carved again: a part bulging 2τ past the data then costs four
//!    times a missing point per unit area, not one (measured: the EMS dog 2.09 % → 1.24 %
//!    Chamfer-L1).

use crate::cluster::euclidean_clusters;
use crate::surface::PartSurface;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::Mutex;
use supershape::fit::{fit, fit_deformed, fit_deformed_from, fit_from, DeformMode, FitOptions, Screening};
use supershape::solid::{DeformedSuperellipsoid, Solid};
use supershape::Superellipsoid;

/// Which probes of one part lie inside another.
type Mask = std::sync::Arc<Vec<bool>>;

/// One primitive with what the cost needs of it.
pub(crate) struct Part {
    /// Unique within a run (keys the exposure cache).
    pub id: u64,
    pub surface: PartSurface,
    /// Distance from every point to this surface, capped at 3τ.
    pub column: Vec<f64>,
    /// A subsample of the surface for the exposed-surface term ...
    pub probes: Vec<Point3<f64>>,
    /// ... the area each stands for times the data's density there, δ·ΔA ...
    pub probe_weight: Vec<f64>,
    /// ... and its unsupported distance e (0 where the data covers it).
    pub probe_gap: Vec<f64>,
}

impl Part {
    /// The cost of probe `j` were it exposed: δ·ΔA·min(e, cap)².
    pub fn probe_cost(&self, j: usize, cap: f64) -> f64 {
        self.probe_weight[j] * self.probe_gap[j].min(cap).powi(2)
    }
}

/// Probe k of a part is its sample k × this.
pub(crate) fn probe_stride(surface: &PartSurface) -> usize {
    surface.sampled.points.len().div_ceil(PROBES).max(1)
}

/// Settings of one run (normalised units).
pub(crate) struct Cloud<'a> {
    pub points: &'a [Point3<f64>],
    /// Inlier distance.
    pub tau: f64,
    /// Least number of points a primitive must explain.
    pub min_points: usize,
    /// Least link radius of the Euclidean clustering (a point links at 3× its spacing if more).
    pub link: f64,
    /// Per point, the local sample spacing (`cluster::local_spacing`).
    pub spacing: Vec<f64>,
    /// Most primitives kept.
    pub max_primitives: usize,
    /// Unsupported distance beyond which exposed surface costs no more: τ, or 2τ once carving
    /// found no hollow (see the module documentation).
    pub exposure_cap: f64,
    pub progress: &'a (dyn Fn(&str) + Sync),
    /// Whether refits and merges may also try tapered and bent parts.
    pub deform: bool,
    pub tree: ImmutableKdTree<f64, 3>,
    /// For parts (a, b): which of a's probes lie inside b.
    inside: Mutex<HashMap<(u64, u64), Mask>>,
    next_id: std::sync::atomic::AtomicU64,
}

const MAX_ROUNDS: usize = 8;
const LAMBDA_POINTS: f64 = 4.0;
const MERGE_TRIES: usize = 6;
const PROBES: usize = 3000;
/// The exposure cap, over τ, once carving found no hollow.
pub(crate) const BULGE_CAP: f64 = 2.0;
/// A refinement round lowering C by less than this share ends the refinement.
const CONVERGED: f64 = 0.01;
/// Least share of the points a prune leaves explained.
const COVERED_SHARE: f64 = 0.7;

impl<'a> Cloud<'a> {
    pub fn new(
        points: &'a [Point3<f64>],
        tau: f64,
        min_points: usize,
        link: f64,
        spacing: Vec<f64>,
        max_primitives: usize,
        progress: &'a (dyn Fn(&str) + Sync),
    ) -> Self {
        let entries: Vec<[f64; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
        let tree = ImmutableKdTree::new_from_slice(&entries).expect("finite points");
        Cloud {
            points,
            tau,
            min_points,
            link,
            spacing,
            max_primitives,
            exposure_cap: tau,
            progress,
            deform: false,
            tree,
            inside: Mutex::new(HashMap::new()),
            next_id: std::sync::atomic::AtomicU64::new(0),
        }
    }

    /// The clustering link radius at point `i`.
    pub fn link_radius(&self, i: usize) -> f64 {
        self.link.max(3.0 * self.spacing[i])
    }

    pub fn cap(&self) -> f64 {
        3.0 * self.tau
    }

    pub fn lambda(&self) -> f64 {
        LAMBDA_POINTS * self.min_points as f64 * self.tau * self.tau
    }

    /// A part for `shape`: its sampled surface, distance column and probes.
    pub fn part(&self, shape: &DeformedSuperellipsoid) -> Option<Part> {
        let id = self.next_id.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        // Seeded by the shape, not by `id`, whose order depends on thread scheduling: the same
        // input must give the same abstraction.
        let (base, deformation) = (shape.base(), shape.deformation());
        let seed = [base.eps1(), base.eps2(), deformation.taper[0], deformation.taper[1], deformation.bend.curvature]
            .iter()
            .chain(&base.scale())
            .chain(base.pose().translation.vector.iter())
            .fold(0u64, |h, v| (h ^ v.to_bits()).wrapping_mul(0x100_0000_01b3));
        let surface = PartSurface::new(*shape, self.tau, seed).ok()?;
        let cap = self.cap();
        let column = self.points.par_iter().map(|p| surface.distance(p, cap)).collect();
        let stride = probe_stride(&surface);
        let probes: Vec<Point3<f64>> = surface.sampled.points.iter().step_by(stride).copied().collect();
        let area = surface.area / probes.len() as f64;
        let (probe_weight, probe_gap) = probes
            .par_iter()
            .map(|q| {
                let nearest = self.tree.query(&[q.x, q.y, q.z]).nearest_one::<SquaredEuclidean<f64>>().execute();
                // At the local spacing s of the data (density δ = 1/(4s²)) a point of the surface
                // is typically s from the nearest sample: only distance beyond 1.5 s is unsupported.
                let s = self.spacing[nearest.item as usize].max(1e-9);
                (area / (4.0 * s * s), (nearest.distance.sqrt() - 1.5 * s).max(0.0))
            })
            .unzip();
        Some(Part { id, surface, column, probes, probe_weight, probe_gap })
    }

    /// Which of `a`'s probes lie inside `b` (cached).
    fn inside_mask(&self, a: &Part, b: &Part) -> Mask {
        if let Some(mask) = self.inside.lock().expect("not poisoned").get(&(a.id, b.id)) {
            return mask.clone();
        }
        let mask = std::sync::Arc::new(a.probes.iter().map(|q| b.surface.shape.is_inside(q)).collect::<Vec<bool>>());
        self.inside.lock().expect("not poisoned").insert((a.id, b.id), mask.clone());
        mask
    }

    /// Per probe of `a`, whether it lies inside another of `parts`.
    pub fn hidden_probes(&self, a: &Part, parts: &[&Part]) -> Vec<bool> {
        let masks: Vec<_> = parts.iter().filter(|b| b.id != a.id).map(|b| self.inside_mask(a, b)).collect();
        (0..a.probes.len()).map(|j| masks.iter().any(|m| m[j])).collect()
    }

    /// C for a set of parts.
    fn cost(&self, parts: &[&Part]) -> f64 {
        let tau = self.tau;
        // Terms are collected in order and summed serially: a parallel reduction's order, and so
        // its rounding, varies from run to run, and a cost comparison may flip on it.
        let data: Vec<f64> =
            (0..self.points.len()).into_par_iter().map(|i| parts.iter().fold(tau, |m, p| m.min(p.column[i])).powi(2)).collect();
        let exposed: Vec<f64> = parts
            .par_iter()
            .map(|a| {
                let hidden = self.hidden_probes(a, parts);
                (0..a.probes.len()).filter(|&j| !hidden[j]).map(|j| a.probe_cost(j, self.exposure_cap)).sum::<f64>()
            })
            .collect();
        let (data, exposed): (f64, f64) = (data.iter().sum(), exposed.iter().sum());
        data + exposed + self.lambda() * parts.len() as f64
    }

    /// Per point, its nearest part and distance (`usize::MAX` and the cap if none).
    pub fn nearest(&self, parts: &[Part]) -> Vec<(usize, f64)> {
        (0..self.points.len())
            .into_par_iter()
            .map(|i| {
                parts
                    .iter()
                    .enumerate()
                    .fold((usize::MAX, self.cap()), |best, (k, p)| if p.column[i] < best.1 { (k, p.column[i]) } else { best })
            })
            .collect()
    }

    /// The EMS fit to `indices` (from `warm` too, if given) as a part.
    pub fn fit_part(&self, indices: &[usize], warm: Option<&Superellipsoid>) -> Option<Part> {
        let points: Vec<Point3<f64>> = indices.iter().map(|&i| self.points[i]).collect();
        let options = FitOptions { screening: Screening::Quick, ..FitOptions::default() };
        let fitted = match warm {
            Some(w) => fit_from(&points, w, &options),
            None => fit(&points, &options),
        }
        .ok()?;
        self.part(&fitted.superellipsoid.into())
    }

    /// The rigid fit to `indices` warm-started from `warm`'s undeformed superellipsoid and, when
    /// deformations are on, the tapered and bent fit too (from `warm` if it is deformed): the
    /// candidates for one part.
    fn fit_candidates(&self, indices: &[usize], warm: &DeformedSuperellipsoid) -> Vec<Part> {
        let mut candidates: Vec<Part> = self.fit_part(indices, Some(warm.base())).into_iter().collect();
        if self.deform {
            let points: Vec<Point3<f64>> = indices.iter().map(|&i| self.points[i]).collect();
            let options = FitOptions { screening: Screening::Quick, ..FitOptions::default() };
            let fitted = if warm.deformation().is_none() {
                fit_deformed(&points, &options, DeformMode::Both)
            } else {
                fit_deformed_from(&points, warm, &options, DeformMode::Both)
            };
            if let Ok(Solid::Deformed(shape)) = fitted.map(|f| f.solid) {
                candidates.extend(self.part(&shape));
            }
        }
        candidates
    }

    /// Stage 1: the hierarchy — EMS fits of clusters, each kept if it explains m points; a
    /// cluster whose fit does not is cut in two.
    pub fn hierarchy(&self) -> Vec<Part> {
        let budget = 2 * self.max_primitives;
        let all: Vec<usize> = (0..self.points.len()).collect();
        let mut queue: Vec<Vec<usize>> = euclidean_clusters(self.points, &all, &|i| self.link_radius(i));
        queue.retain(|c| c.len() >= self.min_points);
        let mut parts: Vec<Part> = Vec::new();
        let mut attempts = 0;
        while let Some(cluster) = pop_largest(&mut queue) {
            if parts.len() >= budget || attempts >= 4 * budget {
                break;
            }
            attempts += 1;
            (self.progress)(&format!("hierarchical EMS: {} primitives, fitting {} points", parts.len(), cluster.len()));
            // No exposure term here: a part's surface hidden inside neighbours not yet fitted
            // would count as unsupported. Refinement judges with the full cost.
            let Some(part) = self
                .fit_part(&cluster, None)
                .filter(|part| cluster.iter().filter(|&&i| part.column[i] < self.tau).count() >= self.min_points)
            else {
                queue.extend(self.halves(&cluster));
                continue;
            };
            let rest: Vec<usize> = cluster.iter().copied().filter(|&i| part.column[i] >= self.tau).collect();
            parts.push(part);
            queue.extend(
                euclidean_clusters(self.points, &rest, &|i| self.link_radius(i)).into_iter().filter(|c| c.len() >= self.min_points),
            );
        }
        parts
    }

    /// A cluster cut in two at the median of its principal axis (both halves big enough).
    fn halves(&self, cluster: &[usize]) -> Vec<Vec<usize>> {
        if cluster.len() < 2 * self.min_points {
            return Vec::new();
        }
        let n = cluster.len() as f64;
        let centre = cluster.iter().fold(Vector3::zeros(), |a, &i| a + self.points[i].coords) / n;
        let cov = cluster.iter().fold(nalgebra::Matrix3::zeros(), |a, &i| {
            let d = self.points[i].coords - centre;
            a + d * d.transpose()
        });
        let eigen = cov.symmetric_eigen();
        let axis = eigen.eigenvectors.column(eigen.eigenvalues.imax()).into_owned();
        let mut keyed: Vec<(f64, usize)> = cluster.iter().map(|&i| ((self.points[i].coords - centre).dot(&axis), i)).collect();
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (a, b) = keyed.split_at(keyed.len() / 2);
        vec![a.iter().map(|x| x.1).collect(), b.iter().map(|x| x.1).collect()]
    }

    /// Stage 2: refinement by cost-lowering moves, in rounds until a round lowers C by less
    /// than 1 % (8 at most).
    pub fn refine(&self, mut parts: Vec<Part>) -> Vec<Part> {
        let mut before = self.total(&parts);
        for round in 0..MAX_ROUNDS {
            (self.progress)(&format!("refinement round {}: {} primitives", round + 1, parts.len()));
            let mut changed = self.refit(&mut parts);
            changed |= self.split(&mut parts);
            changed |= self.add_uncovered(&mut parts);
            changed |= self.merge(&mut parts);
            changed |= self.prune(&mut parts);
            let after = self.total(&parts);
            if !changed || after > (1.0 - CONVERGED) * before {
                break;
            }
            before = after;
        }
        while parts.len() > self.max_primitives {
            let k = self.cheapest_removal(&parts, None).expect("more than one part").0;
            parts.remove(k);
        }
        parts
    }

    fn total(&self, parts: &[Part]) -> f64 {
        self.cost(&parts.iter().collect::<Vec<_>>())
    }

    /// Refits each primitive to the points nearest to it; keeps each refit that lowers C.
    fn refit(&self, parts: &mut [Part]) -> bool {
        let nearest = self.nearest(parts);
        let candidates: Vec<Vec<Part>> = (0..parts.len())
            .into_par_iter()
            .map(|k| {
                let own: Vec<usize> = (0..self.points.len()).filter(|&i| nearest[i].0 == k && nearest[i].1 < 2.0 * self.tau).collect();
                if own.len() < self.min_points {
                    return Vec::new();
                }
                self.fit_candidates(&own, &parts[k].surface.shape)
            })
            .collect();
        let mut changed = false;
        let mut cost = self.total(parts);
        for (k, candidate) in candidates.into_iter().enumerate().flat_map(|(k, c)| c.into_iter().map(move |c| (k, c))) {
            let trial = self.cost(&parts.iter().enumerate().map(|(j, p)| if j == k { &candidate } else { p }).collect::<Vec<_>>());
            if trial < cost - 1e-12 {
                cost = trial;
                parts[k] = candidate;
                changed = true;
            }
        }
        changed
    }

    /// Tries replacing each primitive by two, fitted to the halves of its points across their
    /// principal axis; applies the best split that lowers C.
    fn split(&self, parts: &mut Vec<Part>) -> bool {
        if parts.len() >= 2 * self.max_primitives {
            return false;
        }
        let nearest = self.nearest(parts);
        let trials: Vec<(usize, Part, Part)> = (0..parts.len())
            .into_par_iter()
            .filter_map(|k| {
                let own: Vec<usize> = (0..self.points.len()).filter(|&i| nearest[i].0 == k && nearest[i].1 < 2.0 * self.tau).collect();
                let [a, b]: [Vec<usize>; 2] = self.halves(&own).try_into().ok()?;
                Some((k, self.fit_part(&a, None)?, self.fit_part(&b, None)?))
            })
            .collect();
        let cost = self.total(parts);
        let best = trials
            .into_iter()
            .map(|(k, a, b)| {
                let set: Vec<&Part> = parts.iter().enumerate().filter(|(j, _)| *j != k).map(|(_, p)| p).chain([&a, &b]).collect();
                (self.cost(&set), k, a, b)
            })
            .min_by(|x, y| x.0.total_cmp(&y.0));
        match best {
            Some((trial, k, a, b)) if trial < cost => {
                parts[k] = a;
                parts.push(b);
                true
            }
            _ => false,
        }
    }

    /// Fits new primitives to the clusters of points no primitive explains (halving a cluster
    /// whose fit does not pay, twice at most).
    fn add_uncovered(&self, parts: &mut Vec<Part>) -> bool {
        let nearest = self.nearest(parts);
        let uncovered: Vec<usize> = (0..self.points.len()).filter(|&i| nearest[i].1 >= self.tau).collect();
        let mut queue: Vec<(Vec<usize>, usize)> = euclidean_clusters(self.points, &uncovered, &|i| self.link_radius(i))
            .into_iter()
            .filter(|c| c.len() >= self.min_points)
            .map(|c| (c, 0))
            .collect();
        let mut changed = false;
        let mut cost = self.total(parts);
        while let Some((cluster, depth)) = queue.pop() {
            if parts.len() >= 2 * self.max_primitives {
                break;
            }
            let accepted = self.fit_part(&cluster, None).and_then(|part| {
                let trial = self.cost(&parts.iter().chain([&part]).collect::<Vec<_>>());
                (trial < cost).then_some((part, trial))
            });
            match accepted {
                Some((part, trial)) => {
                    cost = trial;
                    parts.push(part);
                    changed = true;
                }
                None if depth < 2 => queue.extend(self.halves(&cluster).into_iter().map(|c| (c, depth + 1))),
                None => {}
            }
        }
        changed
    }

    /// Tries replacing adjacent pairs — the most points near both first — by one primitive.
    fn merge(&self, parts: &mut Vec<Part>) -> bool {
        let count = parts.len();
        if count < 2 {
            return false;
        }
        let nearest = self.nearest(parts);
        let mut adjacency = vec![0usize; count * count];
        for (i, &(k, _)) in nearest.iter().enumerate() {
            if k == usize::MAX {
                continue;
            }
            for (l, p) in parts.iter().enumerate() {
                if l != k && p.column[i] < 2.0 * self.tau {
                    adjacency[k.min(l) * count + k.max(l)] += 1;
                }
            }
        }
        let mut pairs: Vec<(usize, usize, usize)> = (0..count)
            .flat_map(|k| (k + 1..count).map(move |l| (k, l)))
            .map(|(k, l)| (adjacency[k * count + l], k, l))
            .filter(|&(a, _, _)| a >= self.min_points / 2)
            .collect();
        pairs.sort_by_key(|p| std::cmp::Reverse(p.0));
        pairs.truncate(MERGE_TRIES);
        let trials: Vec<(usize, usize, Part)> = pairs
            .par_iter()
            .flat_map_iter(|&(_, k, l)| {
                let union: Vec<usize> =
                    (0..self.points.len()).filter(|&i| (nearest[i].0 == k || nearest[i].0 == l) && nearest[i].1 < 2.0 * self.tau).collect();
                let warm = if parts[k].surface.area >= parts[l].surface.area { &parts[k] } else { &parts[l] };
                self.fit_candidates(&union, &warm.surface.shape).into_iter().map(move |p| (k, l, p))
            })
            .collect();
        let cost = self.total(parts);
        let best = trials
            .into_iter()
            .map(|(k, l, part)| {
                let set: Vec<&Part> = parts.iter().enumerate().filter(|(j, _)| *j != k && *j != l).map(|(_, p)| p).chain([&part]).collect();
                (self.cost(&set), k, l, part)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match best {
            Some((trial, k, l, part)) if trial < cost => {
                parts[k] = part;
                parts.remove(l);
                true
            }
            _ => false,
        }
    }

    /// The part whose removal raises C least, and C without it; with `floor`, only among the
    /// removals that leave at least that many points within τ of a part (`None` if none does).
    fn cheapest_removal(&self, parts: &[Part], floor: Option<usize>) -> Option<(usize, f64)> {
        (0..parts.len())
            .filter_map(|k| {
                let rest: Vec<&Part> = parts.iter().enumerate().filter(|(j, _)| *j != k).map(|(_, p)| p).collect();
                floor.is_none_or(|floor| self.covered(&rest) >= floor).then(|| (k, self.cost(&rest)))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// How many points lie within τ of one of `parts`.
    fn covered(&self, parts: &[&Part]) -> usize {
        (0..self.points.len()).into_par_iter().filter(|&i| parts.iter().any(|p| p.column[i] < self.tau)).count()
    }

    /// Removes parts, one at a time, while a removal lowers C — never below 70 % of the points
    /// explained (or below the share explained now, if less). Removing a bloated part exposes
    /// its neighbours' surface that it hid, which can make their removal pay in turn before any
    /// refit repairs them: unguarded, that cascade has ended at one part explaining 5 % of an
    /// eight-part object.
    fn prune(&self, parts: &mut Vec<Part>) -> bool {
        let mut changed = false;
        let floor = (COVERED_SHARE * self.points.len() as f64).ceil() as usize;
        while parts.len() > 1 {
            let cost = self.total(parts);
            let now = self.covered(&parts.iter().collect::<Vec<_>>());
            let Some((k, without)) = self.cheapest_removal(parts, Some(floor.min(now))) else {
                break;
            };
            if without >= cost {
                break;
            }
            parts.remove(k);
            changed = true;
        }
        changed
    }
}

fn pop_largest(queue: &mut Vec<Vec<usize>>) -> Option<Vec<usize>> {
    let k = (0..queue.len()).max_by_key(|&k| queue[k].len())?;
    Some(queue.swap_remove(k))
}

#[cfg(test)]
mod tests {
    use super::*;
    use supershape::Pose;

    #[test]
    fn prune_keeps_most_points_explained() {
        // A sheet of points tiled by 16 flat boxes standing on it: each box's base explains its
        // tile, its top (5τ above the data) is unsupported surface that, at the 2τ cap, costs
        // four times the tile's points — every removal pays, and an unguarded prune would
        // leave one box.
        let side = 64;
        let points: Vec<Point3<f64>> = (0..side * side)
            .map(|k| Point3::new((k % side) as f64 / side as f64 * 0.7 - 0.35, (k / side) as f64 / side as f64 * 0.7 - 0.35, 0.0))
            .collect();
        let tau = 0.01;
        let spacing = crate::cluster::local_spacing(&points);
        let quiet = |_: &str| {};
        let mut cloud = Cloud::new(&points, tau, 15, 0.005, spacing, 20, &quiet);
        cloud.exposure_cap = BULGE_CAP * tau;
        let tile = 0.7 / 4.0;
        let mut parts: Vec<Part> = (0..16)
            .map(|k| {
                let centre = [(k % 4) as f64 * tile - 0.35 + tile / 2.0, (k / 4) as f64 * tile - 0.35 + tile / 2.0, 2.5 * tau];
                let pose = Pose::from_parts(centre.into(), nalgebra::UnitQuaternion::identity());
                let block = Superellipsoid::new(0.1, 0.1, [tile / 2.0, tile / 2.0, 2.5 * tau]).unwrap().with_pose(pose).unwrap();
                cloud.part(&block.into()).unwrap()
            })
            .collect();
        let before = cloud.total(&parts);
        assert!(cloud.prune(&mut parts));
        let covered = cloud.covered(&parts.iter().collect::<Vec<_>>()) as f64 / points.len() as f64;
        assert!(cloud.total(&parts) < before);
        assert!((COVERED_SHARE..0.8).contains(&covered), "{} parts explain {covered}", parts.len());
    }
}
