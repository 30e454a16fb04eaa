//! [`Shape`]: any one of the five DESIGN §2 shape kinds, as codes, scenes and the CLI handle them.

use crate::curve::{Superellipse, Superformula};
use crate::solid::{Solid, Superellipsoid, Supershape3d, Supertoroid};

/// One shape of a DESIGN §2 kind: `superellipse`, `superformula`, `superellipsoid`,
/// `supertoroid` or `supershape3d`.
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
    /// A Barr supertoroid.
    Supertoroid(Supertoroid),
    /// A Gielis 3D supershape.
    Supershape3d(Supershape3d),
}

impl Shape {
    /// The DESIGN §2 kind name.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Superellipse(_) => "superellipse",
            Shape::Superformula(_) => "superformula",
            Shape::Superellipsoid(_) => "superellipsoid",
            Shape::Supertoroid(_) => "supertoroid",
            Shape::Supershape3d(_) => "supershape3d",
        }
    }

    /// The solid, for the 3D kinds.
    pub fn solid(&self) -> Option<Solid> {
        match self {
            Shape::Superellipsoid(s) => Some(Solid::Superellipsoid(*s)),
            Shape::Supertoroid(s) => Some(Solid::Supertoroid(*s)),
            Shape::Supershape3d(s) => Some(Solid::Supershape3d(s.clone())),
            Shape::Superellipse(_) | Shape::Superformula(_) => None,
        }
    }
}

impl TryFrom<Solid> for Shape {
    type Error = crate::Error;
    fn try_from(solid: Solid) -> Result<Self, Self::Error> {
        match solid {
            Solid::Superellipsoid(s) => Ok(Shape::Superellipsoid(s)),
            Solid::Supertoroid(s) => Ok(Shape::Supertoroid(s)),
            Solid::Supershape3d(s) => Ok(Shape::Supershape3d(s)),
            Solid::Sweep(_) => Err(crate::Error::invalid("kind", "sweep", "a sweep is not one of the five shape kinds")),
        }
    }
}
