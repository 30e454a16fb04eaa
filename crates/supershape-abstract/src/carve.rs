//! Subtracted parts: hollows and bores.
//!
//! The refinement's cost measures a point's distance to each part's whole surface, so a part
//! nested inside another — the inner wall of a mug, a bore through a flange — explains its
//! points although the union hides its surface: the union is then the solid object, its
//! hollow filled. Such a part is a cavity, and the object is the union of the others less it.
//! After refinement every part mostly hidden inside others (over half its probes) is tried as
//! subtracted, each of its ends that lies inside the solid also carried out through it (the open
//! top of a mug, both ends of a bore), and each choice is kept when it lowers the refinement's
//! cost measured on the surface the result really has: a kept part's surface outside every other kept part and
//! every subtracted one, a subtracted part's inside some kept part and outside the other
//! subtracted ones. Then the points still farther than τ from that surface but inside the solid
//! (a bore the refinement left unfitted, its cost seeing no difference between points inside
//! and outside) are clustered, and each cluster's fit is tried as a cavity the same way.
//! A cavity must show most of its wall: at least 75 % of its surface inside the solid within
//! 1.5 spacings of a point (60 % before its ends are opened); the parts around it must show as
//! much of their own exposed surface (a solid part nested in bloated ones that contain it shows
//! its whole surface, as a cavity does, while theirs floats off the data: 54–59 % supported
//! against 82–91 % around true cavities); its inside must be void of points; and not nearly all
//! the points on its surface may be within τ of the solid's too (a shell thinner than τ).

use crate::cloud::{probe_stride, Cloud, Part};
use crate::cluster::euclidean_clusters;
use crate::surface::Samples;
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;
use std::collections::HashMap;
use supershape::{Pose, Superellipsoid};

/// Rounds of fitting new cavities to the points left inside the solid.
const MAX_NEW_ROUNDS: usize = 3;
/// Least share of a part's probes inside other parts for it to be tried as a cavity.
const HIDDEN_SHARE: f64 = 0.5;
/// Least share of a cavity's wall (its surface inside the solid) with data on it. A hollow's
/// wall is what the points show (85–88 % on mugs and bores sampled at random, the rest the
/// gaps of random sampling); parts merely overlapping inside an organic shape (the EMS
/// animals, PCL's chef) leave 18–60 % supported when taken as cavities.
const WALL_SUPPORT: f64 = 0.75;
/// The same before its ends are opened: a bore's ends still plug it (77 % of the wall of a bore
/// four times longer than wide shows data then).
const UNOPENED_WALL_SUPPORT: f64 = 0.6;
/// Least share of the points on a cavity's surface (within τ) that are also within τ of the
/// solid's for it to be refused: a shell thinner than τ all over, which points on the surface
/// alone cannot show — a solid plate's noisy sheet split between its surface and a copy of it
/// shrunk by 1.7σ (97 % of the copy's points shared, measured), or a wall below the tolerance.
/// True hollows and bores share where their walls are thin: 3–90 % measured on random cups and
/// plates.
const SHARED_WALL: f64 = 0.95;

/// The parts split into kept and subtracted ones, and per point its nearest exposed surface
/// (an index into kept then subtracted parts) and the distance to it ([`Cloud::nearest`]'s
/// when nothing is subtracted).
pub(crate) struct Carved {
    pub kept: Vec<Part>,
    pub subtracted: Vec<Part>,
    pub nearest: Vec<(usize, f64)>,
}

/// Which samples of one part lie inside another, by part ids.
type Masks = HashMap<(u64, u64), Vec<bool>>;
/// A cost and, per point, its nearest exposed surface and the distance.
type Costed = (f64, Vec<(usize, f64)>);

impl Cloud<'_> {
    /// Turns the cavities among `parts` into subtracted parts, and fits cavities to the points
    /// left inside the solid (see the module documentation).
    pub fn carve(&self, parts: Vec<Part>) -> Carved {
        let refs: Vec<&Part> = parts.iter().collect();
        let mut hidden: Vec<(f64, usize)> = refs
            .iter()
            .enumerate()
            .map(|(k, part)| {
                let hidden = self.hidden_probes(part, &refs);
                (hidden.iter().filter(|&&h| h).count() as f64 / hidden.len().max(1) as f64, k)
            })
            .filter(|&(share, _)| share > HIDDEN_SHARE)
            .collect();
        // Enclosed points by the distances to whole surfaces; once a cost is computed, by those
        // to the exposed ones (which a hidden part's points may lack).
        let whole_nearest = self.nearest(&parts);
        let mut enclosed = Some(self.enclosed_clusters(&refs, &[], &whole_nearest));
        if hidden.is_empty() && enclosed.as_ref().is_some_and(Vec::is_empty) {
            return Carved { kept: parts, subtracted: Vec::new(), nearest: whole_nearest };
        }
        hidden.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut masks = Masks::new();
        // The cost of the result so far, computed once a candidate is plausible.
        let mut best: Option<Costed> = None;
        let mut parts: Vec<Option<Part>> = parts.into_iter().map(Some).collect();
        let mut subtracted: Vec<Part> = Vec::new();
        for (_, k) in hidden {
            let Some(part) = parts[k].take() else { continue };
            let others: Vec<&Part> = parts.iter().flatten().collect();
            if !self.plausible_cavity(&part, &others, &mut masks) {
                parts[k] = Some(part);
                continue;
            }
            let cost = best
                .get_or_insert_with(|| self.exposed_cost(&others.iter().copied().chain([&part]).collect::<Vec<_>>(), &[], &mut masks))
                .0;
            match self.as_cavity(&part, &others, &subtracted, cost, &mut masks) {
                Some((opened, costed)) => {
                    best = Some(costed);
                    subtracted.push(opened.unwrap_or(part));
                }
                None => parts[k] = Some(part),
            }
        }
        let kept: Vec<Part> = parts.into_iter().flatten().collect();
        // Cavities the refinement did not fit: its cost sees no difference between a bore's
        // points inside the solid and any other unexplained ones.
        for _ in 0..MAX_NEW_ROUNDS {
            let kept_refs: Vec<&Part> = kept.iter().collect();
            let subtracted_refs: Vec<&Part> = subtracted.iter().collect();
            let clusters = match (&best, enclosed.take()) {
                (None, Some(clusters)) => clusters,
                (Some(b), _) => self.enclosed_clusters(&kept_refs, &subtracted_refs, &b.1),
                (None, None) => break,
            };
            let mut added = false;
            for cluster in clusters {
                if kept.len() + subtracted.len() >= self.max_primitives {
                    break;
                }
                let Some(part) = self.fit_part(&cluster, None).filter(|p| self.plausible_cavity(p, &kept_refs, &mut masks)) else {
                    continue;
                };
                let cost = best.get_or_insert_with(|| self.exposed_cost(&kept_refs, &subtracted.iter().collect::<Vec<_>>(), &mut masks)).0;
                if let Some((opened, costed)) = self.as_cavity(&part, &kept_refs, &subtracted, cost, &mut masks) {
                    best = Some(costed);
                    subtracted.push(opened.unwrap_or(part));
                    added = true;
                }
            }
            if !added {
                break;
            }
        }
        // With nothing subtracted the kept parts are the parts, in order.
        let nearest = match best {
            Some(b) if !subtracted.is_empty() => b.1,
            _ => whole_nearest,
        };
        Carved { kept, subtracted, nearest }
    }

    /// Whether enough of `part`'s surface inside `solid` has data on it for a cavity whose ends
    /// are still closed. Overlapping parts of an organic shape show little of it (at most 60 %
    /// on the real scans tried): refused before the costlier trials.
    fn plausible_cavity(&self, part: &Part, solid: &[&Part], masks: &mut Masks) -> bool {
        if !self.empty_inside(part) {
            return false;
        }
        cache_masks(&[part], solid, masks);
        self.wall_support(part, solid, masks) >= UNOPENED_WALL_SUPPORT
    }

    /// Whether a cavity's inside is void: fewer points deeper than τ inside it than a tenth of
    /// those within τ of its surface (its wall; noise puts 0.1 % of them that deep). A part
    /// where several thin plates cross has its surface near data everywhere — as a cavity's
    /// is — but the plates run through it.
    fn empty_inside(&self, part: &Part) -> bool {
        let (wall, deep) = self
            .points
            .par_iter()
            .zip(&part.column)
            .fold(
                || (0usize, 0usize),
                |(wall, deep), (p, &d)| {
                    if d < self.tau {
                        (wall + 1, deep)
                    } else if part.surface.shape.is_inside(p) {
                        (wall, deep + 1)
                    } else {
                        (wall, deep)
                    }
                },
            )
            .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
        10 * deep < wall
    }

    /// `part` subtracted from `solid` besides `subtracted` — each of its ends that lies inside
    /// the solid carried out of it where that pays: the open top of a mug, both ends of a bore,
    /// not the mug's bottom, whose points would lose their surface — with its cost and nearest
    /// surfaces, if the cost falls below `cost` and its wall is supported. The part returned is
    /// the opened one, `None` when no end was opened (`part` itself is the cavity).
    fn as_cavity(&self, part: &Part, solid: &[&Part], subtracted: &[Part], cost: f64, masks: &mut Masks) -> Option<(Option<Part>, Costed)> {
        let with =
            |cavity: &Part, masks: &mut Masks| self.exposed_cost(solid, &subtracted.iter().chain([cavity]).collect::<Vec<_>>(), masks);
        let mut costed = with(part, masks);
        let mut opened: Option<Part> = None;
        for axis in 0..3 {
            for side in [1.0, -1.0] {
                let Some(trial) = self.opened(opened.as_ref().unwrap_or(part), solid, axis, side) else { continue };
                let trial_cost = with(&trial, masks);
                if trial_cost.0 < costed.0 {
                    (opened, costed) = (Some(trial), trial_cost);
                }
            }
        }
        let cavity = opened.as_ref().unwrap_or(part);
        let supported = self.wall_support(cavity, solid, masks) >= WALL_SUPPORT
            && self.host_support(cavity, solid, subtracted, masks) >= WALL_SUPPORT
            && self.shared_wall(cavity, solid) < SHARED_WALL;
        (costed.0 < cost && supported).then_some((opened, costed))
    }

    /// Clusters (of at least m points) of the points farther than τ from every surface by
    /// `nearest` that lie inside `kept` parts and outside `subtracted` ones, largest first.
    fn enclosed_clusters(&self, kept: &[&Part], subtracted: &[&Part], nearest: &[(usize, f64)]) -> Vec<Vec<usize>> {
        let inside = |p: &Point3<f64>, parts: &[&Part]| parts.iter().any(|q| q.surface.shape.is_inside(p));
        let enclosed: Vec<usize> = (0..self.points.len())
            .filter(|&i| nearest[i].1 >= self.tau && inside(&self.points[i], kept) && !inside(&self.points[i], subtracted))
            .collect();
        let mut clusters = euclidean_clusters(self.points, &enclosed, &|i| self.link_radius(i));
        clusters.retain(|c| c.len() >= self.min_points);
        clusters
    }

    /// Per point, its nearest exposed surface and the distance (capped), for `kept` parts less
    /// `subtracted` ones; the refinement's cost on those surfaces.
    pub fn exposed_cost(&self, kept: &[&Part], subtracted: &[&Part], masks: &mut Masks) -> Costed {
        let all: Vec<&Part> = kept.iter().chain(subtracted).copied().collect();
        cache_masks(&all, &all, masks);
        let inside_any = |a: &Part, group: &[&Part], j: usize| group.iter().any(|b| b.id != a.id && masks[&(a.id, b.id)][j]);
        let exposed: Vec<Vec<bool>> = all
            .iter()
            .enumerate()
            .map(|(k, a)| {
                (0..a.surface.sampled.points.len())
                    .map(|j| {
                        let removed = inside_any(a, subtracted, j);
                        if k < kept.len() {
                            !removed && !inside_any(a, kept, j)
                        } else {
                            !removed && inside_any(a, kept, j)
                        }
                    })
                    .collect()
            })
            .collect();
        let surfaces: Vec<Option<Samples>> = all.iter().zip(&exposed).map(|(a, keep)| a.surface.sampled.subset(keep)).collect();
        let cap = self.cap();
        let nearest: Vec<(usize, f64)> = self
            .points
            .par_iter()
            .map(|p| {
                surfaces
                    .iter()
                    .enumerate()
                    .filter_map(|(k, s)| Some((k, s.as_ref()?.distance(p, cap))))
                    .fold((usize::MAX, cap), |best, (k, d)| if d < best.1 { (k, d) } else { best })
            })
            .collect();
        let data: f64 = nearest.iter().map(|n| n.1.min(self.tau).powi(2)).sum();
        let surface: f64 = all
            .iter()
            .zip(&exposed)
            .map(|(a, keep)| {
                let stride = probe_stride(&a.surface);
                (0..a.probes.len()).filter(|&j| keep[j * stride]).map(|j| a.probe_cost(j, self.exposure_cap)).sum::<f64>()
            })
            .sum();
        (data + surface + self.lambda() * all.len() as f64, nearest)
    }

    /// The share of the exposed surface of the parts of `solid` around `cavity` (those some of
    /// its samples lie in; their surface outside the other parts, `subtracted` and `cavity`)
    /// that data supports.
    fn host_support(&self, cavity: &Part, solid: &[&Part], subtracted: &[Part], masks: &Masks) -> f64 {
        let cavity_stride = probe_stride(&cavity.surface);
        let removed: Vec<&Part> = subtracted.iter().chain([cavity]).collect();
        let (mut exposed, mut supported) = (0usize, 0usize);
        for host in solid.iter().filter(|h| (0..cavity.probes.len()).any(|j| masks[&(cavity.id, h.id)][j * cavity_stride])) {
            let stride = probe_stride(&host.surface);
            for j in 0..host.probes.len() {
                let inside = |b: &&Part| b.id != host.id && masks[&(host.id, b.id)][j * stride];
                if solid.iter().any(inside) || removed.iter().any(inside) {
                    continue;
                }
                exposed += 1;
                supported += usize::from(host.probe_gap[j] == 0.0);
            }
        }
        supported as f64 / exposed.max(1) as f64
    }

    /// The share of the points within τ of `cavity`'s surface that lie within τ of a part of
    /// `solid` too.
    fn shared_wall(&self, cavity: &Part, solid: &[&Part]) -> f64 {
        let near: Vec<usize> = (0..self.points.len()).filter(|&i| cavity.column[i] < self.tau).collect();
        let shared = near.iter().filter(|&&i| solid.iter().any(|p| p.column[i] < self.tau)).count();
        shared as f64 / near.len().max(1) as f64
    }

    /// The share of `cavity`'s probes inside `solid` that data supports.
    fn wall_support(&self, cavity: &Part, solid: &[&Part], masks: &Masks) -> f64 {
        let stride = probe_stride(&cavity.surface);
        let wall: Vec<usize> = (0..cavity.probes.len()).filter(|&j| solid.iter().any(|b| masks[&(cavity.id, b.id)][j * stride])).collect();
        let supported = wall.iter().filter(|&&j| cavity.probe_gap[j] == 0.0).count();
        supported as f64 / wall.len().max(1) as f64
    }

    /// `part` with its end along `side`·axis carried out of `solid` (by 2τ past where the axis
    /// leaves it); `None` for a deformed part, an end outside the solid, or a failed part.
    fn opened(&self, part: &Part, solid: &[&Part], axis: usize, side: f64) -> Option<Part> {
        let shape = &part.surface.shape;
        if !shape.deformation().is_none() {
            return None;
        }
        let base = *shape.base();
        let (centre, rotation) = (base.pose().translation.vector, base.pose().rotation);
        let in_solid = |x: &Vector3<f64>| solid.iter().any(|p| p.surface.shape.is_inside(&Point3::from(*x)));
        let direction = rotation * Vector3::ith(axis, side);
        let mut scale = base.scale();
        let a = scale[axis];
        let mut t = a;
        while t < a + 1.0 && in_solid(&(centre + direction * t)) {
            t += 0.5 * self.tau;
        }
        if t == a {
            return None;
        }
        let grow = t + 2.0 * self.tau - a;
        scale[axis] += 0.5 * grow;
        let pose = Pose::from_parts((centre + direction * (0.5 * grow)).into(), rotation);
        self.part(&Superellipsoid::new(base.eps1(), base.eps2(), scale).ok()?.with_pose(pose).ok()?.into())
    }
}

/// Computes the masks of every part of `a` in every other part of `b` not yet in `masks`.
fn cache_masks(a: &[&Part], b: &[&Part], masks: &mut Masks) {
    let missing: Vec<(&Part, &Part)> = a
        .iter()
        .flat_map(|&p| b.iter().map(move |&q| (p, q)))
        .filter(|(p, q)| p.id != q.id && !masks.contains_key(&(p.id, q.id)))
        .collect();
    let computed: Vec<((u64, u64), Vec<bool>)> = missing.par_iter().map(|(p, q)| ((p.id, q.id), samples_inside(p, q))).collect();
    masks.extend(computed);
}

/// Which samples of `a` lie inside `b` (none outside b's box, which its samples bound).
fn samples_inside(a: &Part, b: &Part) -> Vec<bool> {
    let (lo, hi) = b.surface.sampled.bounds();
    a.surface
        .sampled
        .points
        .iter()
        .map(|q| q.coords.iter().zip(lo.iter().zip(hi.iter())).all(|(x, (l, h))| x >= l && x <= h) && b.surface.shape.is_inside(q))
        .collect()
}
