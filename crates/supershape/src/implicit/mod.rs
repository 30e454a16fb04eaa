//! Implicit fields: every solid as a function `f(p)` that is positive inside, zero on the
//! surface and negative outside, and R-function CSG over them (Rvachev; ARCHITECTURE.md §3).
//!
//! The fields are *length-like*: near its surface a primitive's `f` approximates the signed
//! Euclidean distance (first-order normalisation `(1 − G)/|∇G|` of a homogeneous gauge `G`,
//! Taubin 1991), so blend radii and mesh cell sizes are in units of length.
//!
//! - [`Primitive`]: a superellipsoid, supertoroid, 3D supershape, or a superellipse /
//!   superformula extruded or revolved, each with its pose.
//! - [`Csg`]: union, intersection, difference and complement with a choice of R-function
//!   ([`Blend`]), and rigid + scale transforms on any node; bounds are propagated.
//! - [`Scene`]: the serde description of a CSG tree (scene files).
//!
//! Meshing is in [`crate::mesh::isosurface`]; codes in [`crate::code`].

mod csg;
mod primitive;
mod scene;

pub use csg::{Blend, Csg};
pub use primitive::{Primitive, Profile};
pub use scene::{primitive, Scene, SceneNode, SceneOp, SceneShape, Solidify};

use nalgebra::{Point3, Vector3};

/// An axis-aligned box; empty when `min > max` on some axis, unbounded when a side is infinite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub min: Point3<f64>,
    /// Upper corner.
    pub max: Point3<f64>,
}

impl Aabb {
    /// All of space.
    pub const EVERYWHERE: Aabb = Aabb {
        min: Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
        max: Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY),
    };
    /// The empty box.
    pub const EMPTY: Aabb = Aabb {
        min: Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY),
        max: Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
    };

    /// The box [−h, h] around the origin.
    pub fn centered(half: Vector3<f64>) -> Aabb {
        Aabb { min: Point3::from(-half), max: Point3::from(half) }
    }
    /// Whether no point is inside.
    pub fn is_empty(&self) -> bool {
        (0..3).any(|i| self.min[i] > self.max[i])
    }
    /// Whether every side is finite.
    pub fn is_bounded(&self) -> bool {
        self.min.iter().chain(self.max.iter()).all(|v| v.is_finite())
    }
    /// The smallest box holding both.
    pub fn union(&self, other: &Aabb) -> Aabb {
        Aabb { min: self.min.inf(&other.min), max: self.max.sup(&other.max) }
    }
    /// The common part (possibly empty).
    pub fn intersection(&self, other: &Aabb) -> Aabb {
        Aabb { min: self.min.sup(&other.min), max: self.max.inf(&other.max) }
    }
    /// Grown by `r` on every side.
    pub fn expanded(&self, r: f64) -> Aabb {
        if self.is_empty() {
            return *self;
        }
        let d = Vector3::repeat(r);
        Aabb { min: self.min - d, max: self.max + d }
    }
    /// Length of the diagonal.
    pub fn diagonal(&self) -> f64 {
        (self.max - self.min).norm()
    }
    /// Euclidean distance from `p` to the box (0 inside).
    pub fn distance(&self, p: &Point3<f64>) -> f64 {
        let d = (self.min - p).sup(&(p - self.max)).sup(&Vector3::zeros());
        d.norm()
    }
    /// The box holding the image of this one under `p ↦ R·diag(s)·p + t`.
    pub fn transformed(&self, pose: &crate::Pose, scale: &Vector3<f64>) -> Aabb {
        if self.is_empty() || !self.is_bounded() {
            return if self.is_empty() { *self } else { Aabb::EVERYWHERE };
        }
        let mut out = Aabb::EMPTY;
        for corner in 0..8 {
            let c = Point3::new(
                if corner & 1 == 0 { self.min.x } else { self.max.x },
                if corner & 2 == 0 { self.min.y } else { self.max.y },
                if corner & 4 == 0 { self.min.z } else { self.max.z },
            );
            let w = pose * Point3::from(c.coords.component_mul(scale));
            out = out.union(&Aabb { min: w, max: w });
        }
        out
    }
}

/// Where a ball lies relative to a field's solid, as [`Field::classify`] reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Region {
    /// Every point has `f > slack`.
    Inside,
    /// Every point has `f < −slack`.
    Outside,
    /// Either may hold; the surface may cross the ball.
    Boundary,
}

impl Region {
    /// Inside ↔ Outside.
    pub fn complement(self) -> Region {
        match self {
            Region::Inside => Region::Outside,
            Region::Outside => Region::Inside,
            Region::Boundary => Region::Boundary,
        }
    }
}

/// Bound on how fast a primitive's field changes per unit length, used to classify space:
/// the normalised gauges are 1-Lipschitz at the surface and stay below 2 elsewhere (checked
/// by a property test against dense sampling).
pub const LIPSCHITZ_BOUND: f64 = 2.0;

/// An implicit solid: `f > 0` inside, `f = 0` on the surface, `f < 0` outside.
pub trait Field: Send + Sync {
    /// f(p), in units of length near the surface.
    fn value(&self, p: &Point3<f64>) -> f64;

    /// A box holding every point with `f ≥ 0` ([`Aabb::EVERYWHERE`] if unbounded).
    fn bounds(&self) -> Aabb;

    /// ∇f(p), by central differences with a step of 1e-6 of the bounds' size (error ~1e-10
    /// relative); implementors with a cheap exact gradient may override.
    fn gradient(&self, p: &Point3<f64>) -> Vector3<f64> {
        let b = self.bounds();
        let size = if b.is_bounded() && !b.is_empty() { b.diagonal() } else { 1.0 };
        let h = 1e-6 * size.max(f64::MIN_POSITIVE);
        let mut g = Vector3::zeros();
        for i in 0..3 {
            let mut e = Vector3::zeros();
            e[i] = h;
            g[i] = (self.value(&(p + e)) - self.value(&(p - e))) / (2.0 * h);
        }
        g
    }

    /// Whether `p` is in the closed solid (`f ≥ 0`).
    fn contains(&self, p: &Point3<f64>) -> bool {
        self.value(p) >= 0.0
    }

    /// Classifies the ball of `radius` around `center`: [`Region::Inside`] if `f > slack` on
    /// all of it, [`Region::Outside`] if `f < −slack`, else [`Region::Boundary`]. Must never
    /// answer Inside or Outside wrongly; Boundary is always safe. The default uses the bounds
    /// and [`LIPSCHITZ_BOUND`].
    fn classify(&self, center: &Point3<f64>, radius: f64, slack: f64) -> Region {
        if slack <= 0.0 && self.bounds().distance(center) > radius {
            return Region::Outside;
        }
        let f = self.value(center);
        let reach = LIPSCHITZ_BOUND * radius + slack;
        if f > reach {
            Region::Inside
        } else if f < -reach {
            Region::Outside
        } else {
            Region::Boundary
        }
    }
}
