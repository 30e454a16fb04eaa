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
//! Conventions (`docs/ARCHITECTURE.md` in the repository): f64 throughout; the superellipsoid inside-outside function is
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
pub mod spec;

pub use curve::{Curve2, Modulation, PolarCurve, Superellipse, Superformula, SuperformulaParams, Symmetry};
pub use shape::Shape;
pub use solid::{Pose, Superellipsoid, Supershape3d, Supertoroid, Sweep, SweepPath};

/// Every error the library returns.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A shape parameter is out of its valid range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter's name, as in [`spec::params`] (`eps1`, `n1`, …).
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
    /// A shape description ([`spec::ShapeSpec`]) that does not describe a shape.
    #[error("invalid shape description: {0}")]
    Spec(String),
}

impl Error {
    /// An [`Error::InvalidParameter`] (for crates built on this one).
    /// The value is echoed in short form ([`short_text`]).
    pub fn invalid(name: &'static str, value: impl std::fmt::Display, reason: impl Into<String>) -> Self {
        Error::InvalidParameter { name, value: short_text(&value.to_string()), reason: reason.into() }
    }

    /// The same error, said of the part `what` of a larger whole (a 3D supershape's `r1`).
    pub fn within(self, what: &str) -> Self {
        match self {
            Error::InvalidParameter { name, value, reason } => {
                Error::InvalidParameter { name, value, reason: format!("{reason} (in {what})") }
            }
            Error::Spec(why) => Error::Spec(format!("{what}: {why}")),
            other => other,
        }
    }
}

/// Longest echo of an input in an error message, in characters.
const ECHO_LIMIT: usize = 40;

/// Longest error message any layer prints (CLI, readers, explorer API), in characters.
pub const MESSAGE_LIMIT: usize = 200;

/// `text` cut to `limit` characters, the last of them `…` when anything was cut.
pub fn shorten(text: &str, limit: usize) -> String {
    match text.char_indices().nth(limit.saturating_sub(1)) {
        Some((cut, _)) if text[cut..].chars().count() > 1 => format!("{}…", &text[..cut]),
        _ => text.to_string(),
    }
}

/// `text` cut to 40 characters (with `…`), so an error that echoes its input stays one short
/// line whatever the input was.
pub fn short_text(text: &str) -> String {
    shorten(text, ECHO_LIMIT)
}

/// `message` said of `subject` (a file, an input): `subject: message` as [`one_line`], unless
/// the message names the subject already (readers name their file).
pub fn said_of(subject: &str, message: &str) -> String {
    one_line(&if message.contains(subject) { message.to_string() } else { format!("{subject}: {message}") })
}

/// A message as one line of at most [`MESSAGE_LIMIT`] characters: line breaks become spaces.
pub fn one_line(message: &str) -> String {
    shorten(&message.split_whitespace().collect::<Vec<_>>().join(" "), MESSAGE_LIMIT)
}

/// A number for a message: Rust's shortest round-trip form when it is short, else scientific
/// (`1e308`, not 309 digits; `1e-300`, not 300 zeros).
pub fn short_number(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() <= 20 {
        return plain;
    }
    let scientific = format!("{x:e}");
    if scientific.len() <= 20 {
        scientific
    } else {
        format!("{x:.9e}")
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
        Err(Error::invalid(
            name,
            short_number(x),
            format!("must be a finite number in {bracket}{}, {}]", short_number(lo), short_number(hi)),
        ))
    }
}

#[cfg(test)]
mod message_tests {
    use super::*;

    #[test]
    fn messages_stay_short() {
        assert_eq!(short_number(1e308), "1e308");
        assert_eq!(short_number(1e-300), "1e-300");
        assert_eq!(short_number(0.25), "0.25");
        assert_eq!(shorten("abcdef", 4), "abc…");
        assert_eq!(shorten("abcd", 4), "abcd");
        assert_eq!(one_line(&format!("a\nb {}", "x".repeat(500))).chars().count(), MESSAGE_LIMIT);
        let e = check_range("n", 1e-300, 0.001, 1000.0, false).unwrap_err().to_string();
        assert!(e.len() < 80, "{e}");
        assert!(Error::invalid("m", "9".repeat(5000), "bad").to_string().len() < 80);
    }
}
