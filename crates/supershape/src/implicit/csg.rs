//! R-function CSG: Boolean operations on fields, with a choice of R-function or a smooth blend.

use super::{Aabb, Field, Primitive, Region};
use crate::{check_range, Error, Pose};
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// How a union or intersection combines two fields f1, f2 (Rvachev's R-functions, ARCHITECTURE.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Blend {
    /// R0: f1 + f2 ± √(f1² + f2²). The sharp Boolean result with a field that is smooth
    /// everywhere except where both arguments vanish.
    #[default]
    R0,
    /// R_α = (f1 + f2 ± √(f1² + f2² − 2α·f1·f2))/(1 + α), α ∈ (−1, 1]; α = 0 is R0, α = 1 is
    /// min/max. Same zero set as min/max for every α.
    Alpha {
        /// α in (−1, 1].
        alpha: f64,
    },
    /// max (union) and min (intersection): distance-preserving, creased.
    MinMax,
    /// A rounded union / intersection: the polynomial smooth max/min
    /// max(f1, f2) + h²/(4r), h = max(r − |f1 − f2|, 0), which fills (or rounds) concave
    /// (convex) creases over about `radius` and is the sharp result where |f1 − f2| ≥ r. With
    /// more operands it acts on the two largest (smallest) values.
    Smooth {
        /// Blend radius r (> 0, units of length).
        radius: f64,
    },
}

impl Blend {
    fn validate(self) -> Result<Self, Error> {
        match self {
            Blend::Alpha { alpha } => check_range("alpha", alpha, -1.0, 1.0, true).map(|_| self),
            Blend::Smooth { radius } => check_range("radius", radius, 0.0, 1e12, true).map(|_| self),
            _ => Ok(self),
        }
    }

    /// How far the blend can move the zero set from the sharp result, in field units: a smooth
    /// blend of any number of operands adds at most r/4 (it acts on the two largest only).
    fn reach(self) -> f64 {
        match self {
            Blend::Smooth { radius } => radius / 4.0,
            _ => 0.0,
        }
    }

    /// The slack children need so that folding `operands` of them keeps `slack`: two values
    /// below −c unite to at most −k·c, k = (2 − √(2 − 2α))/(1 + α) ∈ [½, 1] (k = 2 − √2 for
    /// R0), once per pairwise step, and a smooth blend adds up to r/4 per step.
    fn child_slack(self, slack: f64, operands: usize) -> f64 {
        if slack <= 0.0 {
            return self.reach();
        }
        let k = match self {
            Blend::R0 => 2.0 - std::f64::consts::SQRT_2,
            Blend::Alpha { alpha } => (2.0 - (2.0 - 2.0 * alpha).sqrt()) / (1.0 + alpha),
            Blend::MinMax | Blend::Smooth { .. } => 1.0,
        };
        slack / k.powi(operands.saturating_sub(1) as i32) + self.reach()
    }

    /// The blended union of two field values.
    #[inline]
    pub fn union(self, f1: f64, f2: f64) -> f64 {
        match self {
            Blend::R0 => f1 + f2 + (f1 * f1 + f2 * f2).sqrt(),
            Blend::Alpha { alpha } => (f1 + f2 + (f1 * f1 + f2 * f2 - 2.0 * alpha * f1 * f2).max(0.0).sqrt()) / (1.0 + alpha),
            Blend::MinMax => f1.max(f2),
            Blend::Smooth { radius } => {
                let h = (radius - (f1 - f2).abs()).max(0.0);
                f1.max(f2) + h * h / (4.0 * radius)
            }
        }
    }

    /// The blended intersection of two field values: −union(−f1, −f2).
    #[inline]
    pub fn intersection(self, f1: f64, f2: f64) -> f64 {
        -self.union(-f1, -f2)
    }
}

/// A CSG tree over [`Primitive`]s. Bounds are computed when a node is built.
#[derive(Clone, Debug, PartialEq)]
pub struct Csg {
    node: Node,
    bounds: Aabb,
}

#[derive(Clone, Debug, PartialEq)]
enum Node {
    Leaf(Box<Primitive>),
    Union(Vec<Csg>, Blend),
    Intersection(Vec<Csg>, Blend),
    Complement(Box<Csg>),
    /// world = pose · diag(scale) · local; values are multiplied by min(scale) so they stay
    /// lengths (a lower bound of the stretch).
    Transform {
        child: Box<Csg>,
        pose: Pose,
        scale: Vector3<f64>,
        min_scale: f64,
    },
}

impl From<Primitive> for Csg {
    fn from(p: Primitive) -> Self {
        Csg::primitive(p)
    }
}

impl Csg {
    /// A single primitive.
    pub fn primitive(p: Primitive) -> Self {
        let bounds = p.bounds();
        Csg { node: Node::Leaf(Box::new(p)), bounds }
    }

    /// The union of `children` (at least one).
    pub fn union(children: Vec<Csg>, blend: Blend) -> Result<Self, Error> {
        let (mut children, blend) = Csg::operands(children, blend)?;
        let reach = blend.reach();
        for c in &mut children {
            c.widen_margins(reach);
        }
        let bounds = children.iter().fold(Aabb::EMPTY, |b, c| b.union(&c.bounds)).expanded(4.0 * reach);
        Ok(Csg { node: Node::Union(children, blend), bounds })
    }

    /// The intersection of `children` (at least one).
    pub fn intersection(children: Vec<Csg>, blend: Blend) -> Result<Self, Error> {
        let (mut children, blend) = Csg::operands(children, blend)?;
        let reach = blend.reach();
        for c in &mut children {
            c.widen_margins(reach);
        }
        let bounds = children.iter().fold(Aabb::EVERYWHERE, |b, c| b.intersection(&c.bounds));
        Ok(Csg { node: Node::Intersection(children, blend), bounds })
    }

    /// `base` minus every one of `subtract`: base ∩ ¬s1 ∩ ¬s2 …
    pub fn difference(base: Csg, subtract: Vec<Csg>, blend: Blend) -> Result<Self, Error> {
        let mut operands = vec![base];
        operands.extend(subtract.into_iter().map(Csg::complement));
        let mut csg = Csg::intersection(operands, blend)?;
        if let Node::Intersection(children, _) = &csg.node {
            csg.bounds = children[0].bounds;
        }
        Ok(csg)
    }

    /// Everything outside `child` (unbounded: intersect it with something bounded to mesh).
    pub fn complement(child: Csg) -> Self {
        Csg { node: Node::Complement(Box::new(child)), bounds: Aabb::EVERYWHERE }
    }

    /// `child` scaled by `scale` (per axis, > 0) about the origin, then placed by `pose`.
    pub fn transformed(self, pose: Pose, scale: [f64; 3]) -> Result<Self, Error> {
        for s in scale {
            check_range("scale", s, 0.0, 1e12, true)?;
        }
        crate::solid::check_pose(&pose)?;
        let scale = Vector3::from(scale);
        let bounds = self.bounds.transformed(&pose, &scale);
        Ok(Csg { node: Node::Transform { child: Box::new(self), pose, scale, min_scale: scale.min() }, bounds })
    }

    fn operands(children: Vec<Csg>, blend: Blend) -> Result<(Vec<Csg>, Blend), Error> {
        if children.is_empty() {
            return Err(Error::invalid("children", 0, "a union or intersection needs at least one operand"));
        }
        Ok((children, blend.validate()?))
    }

    fn widen_margins(&mut self, reach: f64) {
        match &mut self.node {
            Node::Leaf(p) => p.widen_margin(reach),
            Node::Union(c, b) | Node::Intersection(c, b) => {
                let r = reach + b.reach();
                c.iter_mut().for_each(|c| c.widen_margins(r));
            }
            Node::Complement(c) => c.widen_margins(reach),
            Node::Transform { child, min_scale, .. } => child.widen_margins(reach / *min_scale),
        }
    }

    /// Number of primitives in the tree.
    pub fn primitive_count(&self) -> usize {
        match &self.node {
            Node::Leaf(_) => 1,
            Node::Union(c, _) | Node::Intersection(c, _) => c.iter().map(Csg::primitive_count).sum(),
            Node::Complement(c) => c.primitive_count(),
            Node::Transform { child, .. } => child.primitive_count(),
        }
    }
}

impl Field for Csg {
    fn value(&self, p: &Point3<f64>) -> f64 {
        match &self.node {
            Node::Leaf(prim) => prim.value(p),
            Node::Union(children, blend) => combine(children, p, *blend, 1.0),
            Node::Intersection(children, blend) => -combine(children, p, *blend, -1.0),
            Node::Complement(child) => -child.value(p),
            Node::Transform { child, pose, scale, min_scale } => {
                let local = pose.inverse_transform_point(p).coords.component_div(scale);
                child.value(&Point3::from(local)) * min_scale
            }
        }
    }

    fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Propagates the children's classes by Boolean logic: the R-functions keep the min/max
    /// zero set, and a smooth blend moves it by at most r/4, which is added to the children's
    /// slack.
    fn classify(&self, center: &Point3<f64>, radius: f64, slack: f64) -> Region {
        // Outside the bounds the value is negative; how negative is not known, so only for slack 0.
        if slack <= 0.0 && self.bounds.is_bounded() && self.bounds.distance(center) > radius {
            return Region::Outside;
        }
        match &self.node {
            Node::Leaf(prim) => prim.classify(center, radius, slack),
            // union ≥ max(children): one child Inside decides; all Outside (with the slack the
            // blend needs) ⇒ Outside. The intersection is the dual.
            Node::Union(children, blend) => {
                combine_regions(children, center, radius, blend.child_slack(slack, children.len()), Region::Inside)
            }
            Node::Intersection(children, blend) => {
                combine_regions(children, center, radius, blend.child_slack(slack, children.len()), Region::Outside)
            }
            Node::Complement(child) => child.classify(center, radius, slack).complement(),
            Node::Transform { child, pose, scale, min_scale } => {
                let local = Point3::from(pose.inverse_transform_point(center).coords.component_div(scale));
                child.classify(&local, radius / min_scale, slack / min_scale)
            }
        }
    }
}

/// `decisive` if any child is, its opposite if all children are, else Boundary.
fn combine_regions(children: &[Csg], center: &Point3<f64>, radius: f64, slack: f64, decisive: Region) -> Region {
    let mut unanimous = true;
    for c in children {
        match c.classify(center, radius, slack) {
            r if r == decisive => return decisive,
            Region::Boundary => unanimous = false,
            _ => {}
        }
    }
    if unanimous {
        decisive.complement()
    } else {
        Region::Boundary
    }
}

/// The union (`sign` = 1) or, negated, the intersection (`sign` = −1, on negated values) of
/// the children. R-functions fold pairwise; the smooth blend takes the two largest values, so
/// that any number of operands moves the surface by at most r/4.
#[inline]
fn combine(children: &[Csg], p: &Point3<f64>, blend: Blend, sign: f64) -> f64 {
    let value = |c: &Csg| sign * c.value(p);
    if let Blend::Smooth { .. } = blend {
        let (mut first, mut second) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        for c in children {
            let v = value(c);
            if v > first {
                (first, second) = (v, first);
            } else if v > second {
                second = v;
            }
        }
        return if second == f64::NEG_INFINITY { first } else { blend.union(first, second) };
    }
    let mut acc = value(&children[0]);
    for c in &children[1..] {
        acc = blend.union(acc, value(c));
    }
    acc
}
