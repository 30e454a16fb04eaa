//! Scene files: a CSG tree of shapes with poses, as JSON (or any serde format).
//!
//! ```json
//! {"name": "peg", "root": {"op": "union", "blend": {"type": "smooth", "radius": 0.05}, "children": [
//!   {"op": "shape", "kind": "superellipsoid", "eps1": 0.2, "eps2": 0.2, "scale": [1, 1, 0.2]},
//!   {"op": "shape", "kind": "superformula", "m": 6, "n1": 2, "n2": 7, "n3": 7, "extrude": 1.0,
//!    "translation": [0, 0, 0.5]}]}}
//! ```
//!
//! A leaf is a shape description ([`ShapeSpec`], `docs/ARCHITECTURE.md`); `translation` and
//! `rotation` (3×3, row-major rows) or `euler_zyx_deg` (ZYX intrinsic, degrees) place a shape
//! or an operation ([`Placement`]), and `scale_by` stretches an operation's result. 2D kinds
//! need `extrude` (a height) or `revolve: true`.

use super::{Blend, Csg, Primitive, Profile};
use crate::curve::PolarCurve;
use crate::shape::Shape;
use crate::spec::{Placement, ShapeKind, ShapeSpec};
use crate::{Error, Pose};
use serde::{Deserialize, Serialize};

/// A scene: a named CSG tree.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// A name for the model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The tree.
    pub root: SceneNode,
}

/// A node of a scene tree, tagged by `"op"`.
// Scene trees are small and built once; boxing leaves would complicate every match for nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "op", rename_all = "snake_case")]
pub enum SceneNode {
    /// A leaf shape.
    Shape(SceneShape),
    /// The union of the children.
    Union(SceneOp),
    /// The intersection of the children.
    Intersection(SceneOp),
    /// The first child minus the others.
    Difference(SceneOp),
    /// Everything outside the single child.
    Complement(SceneOp),
}

/// The operands and placement of an operation.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneOp {
    /// Operands.
    pub children: Vec<SceneNode>,
    /// R-function or smooth blend (default R0).
    #[serde(default)]
    pub blend: Blend,
    /// Where the result goes.
    #[serde(flatten)]
    pub placement: Placement,
    /// Per-axis stretch of the result, applied before the placement.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale_by: Option<[f64; 3]>,
}

/// A leaf: one shape description ([`ShapeSpec`], flat, its `kind` beside its parameters) and,
/// for a 2D kind, how it becomes a solid (`extrude`: a height, or `revolve: true`) and where it
/// goes (`translation`, `euler_zyx_deg` or `rotation`; a 3D kind's pose is its own).
#[derive(Clone, Debug, PartialEq)]
pub struct SceneShape {
    /// The shape.
    pub spec: ShapeSpec,
    /// How a 2D shape becomes solid ([`Solidify::Solid`] for a 3D kind).
    pub solidify: Solidify,
    /// Where a 2D shape goes (empty for a 3D kind).
    pub placement: Placement,
}

/// How a 2D profile becomes a solid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Solidify {
    /// A 3D kind: nothing to do.
    Solid,
    /// Extruded over z ∈ [−h/2, h/2].
    Extrude(f64),
    /// Revolved about z.
    Revolve,
}

/// The keys of a leaf that are not the shape's own.
const PLACEMENT_KEYS: [&str; 3] = ["translation", "rotation", "euler_zyx_deg"];

impl SceneShape {
    /// The shape and how it is made solid.
    pub fn to_shape(&self) -> Result<(Shape, Solidify), Error> {
        let shape = self.spec.to_shape()?;
        if shape.solid().is_none() && self.solidify == Solidify::Solid {
            return Err(Error::invalid(
                "extrude",
                "missing",
                format!("a {} in a scene needs extrude (a height) or revolve: true", shape.kind()),
            ));
        }
        Ok((shape, self.solidify))
    }

    /// The field of this leaf.
    pub fn to_primitive(&self) -> Result<Primitive, Error> {
        let (shape, solidify) = self.to_shape()?;
        primitive(&shape, solidify, self.placement.pose()?)
    }

    /// The scene leaf of a shape (its pose for 3D kinds, `pose` for 2D ones).
    pub fn from_shape(shape: &Shape, solidify: Solidify, pose: &Pose) -> SceneShape {
        let flat = shape.solid().is_none();
        SceneShape {
            spec: ShapeSpec::from_shape(shape),
            solidify: if flat { solidify } else { Solidify::Solid },
            placement: if flat { Placement::from_pose(pose) } else { Placement::default() },
        }
    }

    fn from_json(value: serde_json::Value) -> Result<SceneShape, Error> {
        let serde_json::Value::Object(mut map) = value else {
            return Err(Error::Spec("a scene leaf must be an object with a \"kind\"".into()));
        };
        let kind: ShapeKind = map
            .remove("kind")
            .as_ref()
            .and_then(|k| k.as_str())
            .ok_or_else(|| Error::Spec("a scene leaf has no \"kind\" (text)".into()))?
            .parse()?;
        let mut leaf = SceneShape { spec: ShapeSpec::new(kind), solidify: Solidify::Solid, placement: Placement::default() };
        if kind.dimension() == 2 {
            let extrude = map.remove("extrude").filter(|v| !v.is_null());
            let revolve = map.remove("revolve").filter(|v| !v.is_null());
            leaf.solidify = match (extrude, revolve) {
                (Some(_), Some(serde_json::Value::Bool(true))) => {
                    return Err(Error::invalid("extrude", "extrude and revolve", "give one, not both"))
                }
                (Some(h), _) => Solidify::Extrude(h.as_f64().ok_or_else(|| Error::Spec("extrude: expected a height (a number)".into()))?),
                (None, Some(serde_json::Value::Bool(true))) => Solidify::Revolve,
                (None, Some(serde_json::Value::Bool(false)) | None) => Solidify::Solid,
                (None, Some(_)) => return Err(Error::Spec("revolve: expected true or false".into())),
            };
            let placement: serde_json::Map<_, _> = PLACEMENT_KEYS.iter().filter_map(|k| Some((k.to_string(), map.remove(*k)?))).collect();
            leaf.placement =
                serde_json::from_value(serde_json::Value::Object(placement)).map_err(|e| Error::Spec(format!("placement: {e}")))?;
        }
        leaf.spec = ShapeSpec::from_json_map(kind, &map)?;
        Ok(leaf)
    }
}

impl Serialize for SceneShape {
    /// The description's entries, then `extrude` / `revolve` and the placement of a 2D shape.
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(None)?;
        map.serialize_entry("kind", self.spec.kind().name())?;
        for (p, v) in self.spec.iter() {
            map.serialize_entry(p.name, v)?;
        }
        match self.solidify {
            Solidify::Extrude(h) => map.serialize_entry("extrude", &h)?,
            Solidify::Revolve => map.serialize_entry("revolve", &true)?,
            Solidify::Solid => {}
        }
        let Placement { translation, rotation, euler_zyx_deg } = &self.placement;
        if let Some(t) = translation {
            map.serialize_entry("translation", t)?;
        }
        if let Some(r) = rotation {
            map.serialize_entry("rotation", r)?;
        }
        if let Some(e) = euler_zyx_deg {
            map.serialize_entry("euler_zyx_deg", e)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for SceneShape {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        SceneShape::from_json(serde_json::Value::deserialize(deserializer)?).map_err(serde::de::Error::custom)
    }
}

/// The field of a shape made solid; `pose` places 2D profiles.
pub fn primitive(shape: &Shape, solidify: Solidify, pose: Pose) -> Result<Primitive, Error> {
    let profile = match shape {
        Shape::Superellipse(e) => Profile::Superellipse(*e),
        Shape::Superformula(f) => Profile::Polar(PolarCurve::Formula(*f)),
        Shape::CPoints(c) => Profile::Polar(PolarCurve::CPoints(c.clone())),
        _ => return Primitive::solid(shape.solid().expect("a 3D kind")),
    };
    match solidify {
        Solidify::Extrude(h) => Primitive::extrusion(profile, h, pose),
        Solidify::Revolve => Primitive::revolution(profile, pose),
        Solidify::Solid => Err(Error::invalid("extrude", "missing", "a 2D shape needs extrude or revolve to become a solid")),
    }
}

impl SceneNode {
    /// The CSG tree.
    pub fn to_csg(&self) -> Result<Csg, Error> {
        let op = match self {
            SceneNode::Shape(s) => return Ok(Csg::primitive(s.to_primitive()?)),
            SceneNode::Union(op) | SceneNode::Intersection(op) | SceneNode::Difference(op) | SceneNode::Complement(op) => op,
        };
        let mut children = op.children.iter().map(SceneNode::to_csg).collect::<Result<Vec<_>, _>>()?;
        let csg = match self {
            SceneNode::Union(_) => Csg::union(children, op.blend)?,
            SceneNode::Intersection(_) => Csg::intersection(children, op.blend)?,
            SceneNode::Difference(_) => {
                if children.len() < 2 {
                    return Err(Error::invalid("children", children.len(), "a difference needs a base and at least one shape to remove"));
                }
                let base = children.remove(0);
                Csg::difference(base, children, op.blend)?
            }
            _ => {
                if children.len() != 1 {
                    return Err(Error::invalid("children", children.len(), "a complement takes exactly one child"));
                }
                Csg::complement(children.remove(0))
            }
        };
        let pose = op.placement.pose()?;
        match op.scale_by {
            None if pose == Pose::identity() => Ok(csg),
            scale => csg.transformed(pose, scale.unwrap_or([1.0; 3])),
        }
    }

    /// Number of leaves.
    pub fn leaf_count(&self) -> usize {
        match self {
            SceneNode::Shape(_) => 1,
            SceneNode::Union(op) | SceneNode::Intersection(op) | SceneNode::Difference(op) | SceneNode::Complement(op) => {
                op.children.iter().map(SceneNode::leaf_count).sum()
            }
        }
    }
}

impl Scene {
    /// The CSG tree of the root.
    pub fn to_csg(&self) -> Result<Csg, Error> {
        self.root.to_csg()
    }
}
