//! # supershape
//!
//! Superquadrics and Gielis supershapes: the shapes, their exact measures, and watertight
//! triangle meshes.
//!
//! - [`curve`]: 2D — [`Superellipse`] (Lamé curves) and [`Superformula`] (Gielis).
//! - [`solid`]: 3D — [`Superellipsoid`], [`Supertoroid`], [`Supershape3d`] (spherical and
//!   toroidal products, twist) and [`Sweep`] (helices and generalised cylinders).
//! - [`measure`]: area, perimeter, moments, volume, surface area, inertia, `pi_n`, compactness —
//!   closed forms where they exist, adaptive quadrature to a stated tolerance otherwise.
//! - [`mesh`]: a triangle mesh type, parametric meshing that is watertight and manifold by
//!   construction, and mesh mass properties.
//!
//! Conventions (`DESIGN.md` §2): f64 throughout; the superellipsoid inside-outside function is
//! `F = (|x/a1|^(2/ε2) + |y/a2|^(2/ε2))^(ε2/ε1) + |z/a3|^(2/ε1)`; poses map shape to world,
//! `p_world = R·p_shape + t`.
//!
//! ```
//! use supershape::{Superellipsoid, mesh::MeshOptions};
//!
//! let s = Superellipsoid::new(0.5, 1.0, [1.0, 2.0, 3.0])?;
//! // Closed-form volume (Jaklič, Leonardis & Solina 2000).
//! let v = s.volume();
//! let mesh = s.mesh(&MeshOptions::with_resolution(256))?;
//! assert!(mesh.is_closed_manifold());
//! assert!((mesh.volume() / v - 1.0).abs() < 1e-3);
//! # Ok::<(), supershape::Error>(())
//! ```

pub mod code;
pub mod curve;
pub mod fit;
pub mod implicit;
pub mod math;
pub mod measure;
pub mod mesh;
pub mod sample;
mod shape;
pub mod solid;

pub use curve::{Curve2, Modulation, Superellipse, Superformula, SuperformulaParams, Symmetry};
pub use shape::Shape;
pub use solid::{Pose, Superellipsoid, Supershape3d, Supertoroid, Sweep, SweepPath};

/// Every error the library returns.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A shape parameter is out of its valid range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter's name, as in DESIGN §2 (`eps1`, `n1`, …).
        name: &'static str,
        /// The offending value, formatted.
        value: String,
        /// What the valid range is.
        reason: String,
    },
    /// A quadrature failed (non-finite integrand, or no convergence).
    #[error("quadrature failed: {0}")]
    Quadrature(String),
    /// A root finder failed.
    #[error("root finding failed: {0}")]
    Root(String),
    /// Input data (a point cloud) that cannot be used.
    #[error("invalid input: {0}")]
    InvalidInput(String),
    /// A shape code that cannot be read.
    #[error("invalid shape code: {0}")]
    Code(String),
    /// A mesh could not be built as asked.
    #[error("meshing failed: {0}")]
    Mesh(String),
}

impl Error {
    /// An [`Error::InvalidParameter`] (for crates built on this one).
    pub fn invalid(name: &'static str, value: impl std::fmt::Display, reason: impl Into<String>) -> Self {
        Error::InvalidParameter { name, value: value.to_string(), reason: reason.into() }
    }
}

/// `Ok(x)` if `x` is finite and `lo < x ≤ hi` (or `lo ≤ x` when `open_low` is false), else an
/// [`Error::InvalidParameter`] naming the range.
pub fn check_range(name: &'static str, x: f64, lo: f64, hi: f64, open_low: bool) -> Result<f64, Error> {
    let above = if open_low { x > lo } else { x >= lo };
    if x.is_finite() && above && x <= hi {
        Ok(x)
    } else {
        let bracket = if open_low { "(" } else { "[" };
        Err(Error::invalid(name, x, format!("must be a finite number in {bracket}{lo}, {hi}]")))
    }
}
