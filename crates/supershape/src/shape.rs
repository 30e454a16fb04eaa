//! [`Shape`]: any one of the shape kinds ([`ShapeKind`]), as codes, scenes and the CLI
//! handle them.

use crate::curve::{CPointCurve, Curve2, Superellipse, Superformula};
use crate::solid::{DeformedSuperellipsoid, Solid, Superellipsoid, Supershape3d, Supertoroid, Sweep};
use crate::spec::ShapeKind;

/// One shape of one of the seven kinds.
// A 3D supershape holds two superformulas; boxing it would cost an allocation per shape to
// save a few hundred bytes on curves.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A Lamé curve.
    Superellipse(Superellipse),
    /// A Gielis curve.
    Superformula(Superformula),
    /// A Barr superellipsoid.
    Superellipsoid(Superellipsoid),
    /// A tapered and/or bent superellipsoid (kind superellipsoid, with its deformation).
    Deformed(DeformedSuperellipsoid),
    /// A Barr supertoroid.
    Supertoroid(Supertoroid),
    /// A Gielis 3D supershape.
    Supershape3d(Supershape3d),
    /// A C-point curve.
    CPoints(CPointCurve),
    /// A sweep.
    Sweep(Sweep),
}

impl Shape {
    /// The kind.
    pub fn kind(&self) -> ShapeKind {
        match self {
            Shape::Superellipse(_) => ShapeKind::Superellipse,
            Shape::Superformula(_) => ShapeKind::Superformula,
            Shape::Superellipsoid(_) | Shape::Deformed(_) => ShapeKind::Superellipsoid,
            Shape::Supertoroid(_) => ShapeKind::Supertoroid,
            Shape::Supershape3d(_) => ShapeKind::Supershape3d,
            Shape::CPoints(_) => ShapeKind::CPoints,
            Shape::Sweep(_) => ShapeKind::Sweep,
        }
    }

    /// The solid, for the 3D kinds.
    pub fn solid(&self) -> Option<Solid> {
        match self {
            Shape::Superellipsoid(s) => Some(Solid::Superellipsoid(*s)),
            Shape::Deformed(s) => Some(Solid::Deformed(*s)),
            Shape::Supertoroid(s) => Some(Solid::Supertoroid(*s)),
            Shape::Supershape3d(s) => Some(Solid::Supershape3d(s.clone())),
            Shape::Sweep(s) => Some(Solid::Sweep(s.clone())),
            Shape::Superellipse(_) | Shape::Superformula(_) | Shape::CPoints(_) => None,
        }
    }

    /// The planar curve, for the 2D kinds: sample it with [`Curve2::even_parameters`] and
    /// [`Curve2::point`]; [`Curve2::is_closed`] tells whether it closes.
    pub fn curve(&self) -> Option<&dyn Curve2> {
        match self {
            Shape::Superellipse(e) => Some(e),
            Shape::Superformula(f) => Some(f),
            Shape::CPoints(c) => Some(c),
            _ => None,
        }
    }
}

impl From<Solid> for Shape {
    fn from(solid: Solid) -> Self {
        match solid {
            Solid::Superellipsoid(s) => Shape::Superellipsoid(s),
            Solid::Deformed(s) => Shape::Deformed(s),
            Solid::Supertoroid(s) => Shape::Supertoroid(s),
            Solid::Supershape3d(s) => Shape::Supershape3d(s),
            Solid::Sweep(s) => Shape::Sweep(s),
        }
    }
}
