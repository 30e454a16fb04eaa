//! 3D solids: superellipsoids, supertoroids, 3D supershapes and sweeps, each with a pose.
//!
//! Measures live in [`crate::measure`], meshing in [`crate::mesh`]: a shape file holds the
//! definition, its validation and its pointwise evaluation only.

mod deformed;
mod superellipsoid;
mod supershape3d;
pub(crate) mod supertoroid;
mod sweep;

pub use deformed::{Bend, Deformation, DeformedSuperellipsoid};
pub use superellipsoid::Superellipsoid;
pub use supershape3d::{Supershape3d, Supershape3dKind};
pub use supertoroid::Supertoroid;
pub use sweep::{Sweep, SweepPath};

use crate::spec::ShapeKind;
use crate::{check_range, Error};

/// A rigid transform world-from-shape: `p_world = R·p_shape + t`.
pub type Pose = nalgebra::Isometry3<f64>;

/// Smallest superellipsoid / supertoroid exponent accepted.
pub const MIN_EPS: f64 = 1e-3;
/// Largest superellipsoid / supertoroid exponent accepted: beyond 4 the pinched shape has
/// cusps too sharp for any useful mesh or measure.
pub const MAX_EPS: f64 = 4.0;

pub(crate) fn check_eps(name: &'static str, eps: f64) -> Result<f64, Error> {
    check_range(name, eps, MIN_EPS, MAX_EPS, false)
}

pub(crate) fn check_scale(scale: [f64; 3]) -> Result<[f64; 3], Error> {
    for a in scale {
        check_range("scale", a, 0.0, 1e12, true)?;
    }
    Ok(scale)
}

pub(crate) fn check_pose(pose: &Pose) -> Result<(), Error> {
    let ok = pose.translation.vector.iter().chain(pose.rotation.coords.iter()).all(|v| v.is_finite());
    if ok {
        Ok(())
    } else {
        Err(Error::invalid("pose", pose, "must be finite"))
    }
}

/// Any of the solids, for code that handles them uniformly (the CLI, scenes).
#[derive(Clone, Debug, PartialEq)]
pub enum Solid {
    /// A superellipsoid.
    Superellipsoid(Superellipsoid),
    /// A tapered and/or bent superellipsoid.
    Deformed(DeformedSuperellipsoid),
    /// A supertoroid.
    Supertoroid(Supertoroid),
    /// A 3D supershape.
    Supershape3d(Supershape3d),
    /// A sweep (helix or generalised cylinder).
    Sweep(Sweep),
}

impl Solid {
    /// The kind's name ([`crate::spec::ShapeKind`]'s, or `sweep`).
    pub fn kind(&self) -> &'static str {
        match self {
            Solid::Superellipsoid(_) | Solid::Deformed(_) => ShapeKind::Superellipsoid.name(),
            Solid::Supertoroid(_) => ShapeKind::Supertoroid.name(),
            Solid::Supershape3d(_) => ShapeKind::Supershape3d.name(),
            Solid::Sweep(_) => ShapeKind::Sweep.name(),
        }
    }
}
