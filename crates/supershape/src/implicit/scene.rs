//! Scene files: a CSG tree of shapes with poses, as JSON (or any serde format).
//!
//! ```json
//! {"name": "peg", "root": {"op": "union", "blend": {"type": "smooth", "radius": 0.05}, "children": [
//!   {"op": "shape", "kind": "superellipsoid", "eps1": 0.2, "eps2": 0.2, "scale": [1, 1, 0.2]},
//!   {"op": "shape", "kind": "superformula", "m": 6, "n1": 2, "n2": 7, "n3": 7, "extrude": 1.0,
//!    "translation": [0, 0, 0.5]}]}}
//! ```
//!
//! Shape parameters use the DESIGN §2 names; `translation` and `rotation` (3×3, row-major
//! rows) or `euler_zyx_deg` (ZYX intrinsic, degrees) place a shape or an operation, and
//! `scale_by` stretches an operation's result. 2D kinds need `extrude` (a height) or
//! `revolve: true`.

use super::{Blend, Csg, Primitive, Profile};
use crate::curve::{Superellipse, Superformula, SuperformulaParams, Symmetry};
use crate::shape::Shape;
use crate::solid::{Superellipsoid, Supershape3d, Supershape3dKind, Supertoroid};
use crate::{Error, Pose};
use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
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

/// A pose given as translation plus a rotation matrix or ZYX Euler angles in degrees.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Placement {
    /// [x, y, z].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub translation: Option<[f64; 3]>,
    /// Rows of a proper rotation matrix.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<[[f64; 3]; 3]>,
    /// [z, y, x] in degrees, R = Rz·Ry·Rx.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub euler_zyx_deg: Option<[f64; 3]>,
}

/// A leaf: one shape of a DESIGN §2 kind with its parameters, flat.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneShape {
    /// `superellipse`, `superformula`, `superellipsoid`, `supertoroid` or `supershape3d`.
    pub kind: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[allow(missing_docs)]
    pub eps1: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[allow(missing_docs)]
    pub eps2: Option<f64>,
    /// Semi-axes [a1, a2, a3] (superellipsoid, supertoroid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[allow(missing_docs)]
    pub a4: Option<f64>,
    /// Superellipse / superformula `a`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a: Option<f64>,
    /// Superellipse / superformula `b`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub b: Option<f64>,
    /// Superellipse exponent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n: Option<f64>,
    /// Superformula symmetry: a number or `"p/q"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m: Option<SymmetryText>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[allow(missing_docs)]
    pub n1: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[allow(missing_docs)]
    pub n2: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[allow(missing_docs)]
    pub n3: Option<f64>,
    /// 3D supershape factors `"m,n1,n2,n3[,a,b]"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r1: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[allow(missing_docs)]
    pub r2: Option<String>,
    /// Toroidal product with this major radius.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torus: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[allow(missing_docs)]
    pub twist: Option<f64>,
    /// Extrude a 2D kind over z ∈ [−h/2, h/2].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extrude: Option<f64>,
    /// Revolve a 2D kind about z.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub revolve: Option<bool>,
    /// Where the shape goes.
    #[serde(flatten)]
    pub placement: Placement,
}

/// A symmetry number in a scene: `6`, `2.5` or `"7/6"`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum SymmetryText {
    /// A number.
    Number(f64),
    /// `p/q` or a number as text.
    Text(String),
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

impl Placement {
    /// The pose (identity when empty); a rotation that is not proper is an error.
    pub fn pose(&self) -> Result<Pose, Error> {
        let t = self.translation.unwrap_or([0.0; 3]);
        let rotation = match (&self.rotation, &self.euler_zyx_deg) {
            (Some(_), Some(_)) => return Err(Error::invalid("rotation", "rotation and euler_zyx_deg", "give one, not both")),
            (Some(rows), None) => {
                let m = Matrix3::from_fn(|i, j| rows[i][j]);
                let orthonormal = (m.transpose() * m - Matrix3::identity()).norm() < 1e-6 && m.determinant() > 0.0;
                if !orthonormal {
                    return Err(Error::invalid("rotation", format!("{rows:?}"), "must be a proper rotation matrix (orthonormal, det +1)"));
                }
                UnitQuaternion::from_matrix(&m)
            }
            (None, Some([z, y, x])) => {
                let r = Rotation3::from_axis_angle(&Vector3::z_axis(), z.to_radians())
                    * Rotation3::from_axis_angle(&Vector3::y_axis(), y.to_radians())
                    * Rotation3::from_axis_angle(&Vector3::x_axis(), x.to_radians());
                UnitQuaternion::from_rotation_matrix(&r)
            }
            (None, None) => UnitQuaternion::identity(),
        };
        let pose = Pose::from_parts(Translation3::new(t[0], t[1], t[2]), rotation);
        crate::solid::check_pose(&pose)?;
        Ok(pose)
    }

    /// The placement of a pose (translation and rotation rows), empty parts left out.
    pub fn from_pose(pose: &Pose) -> Placement {
        let t = pose.translation.vector;
        let r = pose.rotation.to_rotation_matrix();
        Placement {
            translation: (t != Vector3::zeros()).then(|| [t.x, t.y, t.z]),
            rotation: (pose.rotation.angle() != 0.0).then(|| std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)]))),
            euler_zyx_deg: None,
        }
    }
}

impl SceneShape {
    /// The shape and how it is made solid.
    pub fn to_shape(&self) -> Result<(Shape, Solidify), Error> {
        let pose = self.placement.pose()?;
        let used: &[&str] = match self.kind.as_str() {
            "superellipsoid" => &["eps1", "eps2", "scale"],
            "supertoroid" => &["eps1", "eps2", "scale", "a4"],
            "superellipse" => &["a", "b", "n", "extrude", "revolve"],
            "superformula" => &["m", "n1", "n2", "n3", "a", "b", "extrude", "revolve"],
            "supershape3d" => &["r1", "r2", "torus", "twist"],
            other => {
                return Err(Error::invalid(
                    "kind",
                    other,
                    "expected superellipse, superformula, superellipsoid, supertoroid or supershape3d",
                ))
            }
        };
        if let Some(extra) = self.present().into_iter().find(|f| !used.contains(f)) {
            return Err(Error::invalid("scene", extra, format!("is not a parameter of a {}", self.kind)));
        }
        let need =
            |v: Option<f64>, name: &'static str| v.ok_or_else(|| Error::invalid(name, "missing", format!("a {} needs {name}", self.kind)));
        let solidify = match (self.extrude, self.revolve) {
            (Some(_), Some(true)) => return Err(Error::invalid("extrude", "extrude and revolve", "give one, not both")),
            (Some(h), _) => Solidify::Extrude(h),
            (None, Some(true)) => Solidify::Revolve,
            _ if used.contains(&"extrude") => {
                return Err(Error::invalid(
                    "extrude",
                    "missing",
                    format!("a {} in a scene needs extrude (a height) or revolve: true", self.kind),
                ))
            }
            _ => Solidify::Solid,
        };
        let shape = match self.kind.as_str() {
            "superellipsoid" => Shape::Superellipsoid(
                Superellipsoid::new(need(self.eps1, "eps1")?, need(self.eps2, "eps2")?, self.scale.unwrap_or([1.0; 3]))?.with_pose(pose)?,
            ),
            "supertoroid" => Shape::Supertoroid(
                Supertoroid::new(need(self.eps1, "eps1")?, need(self.eps2, "eps2")?, self.scale.unwrap_or([1.0; 3]), need(self.a4, "a4")?)?
                    .with_pose(pose)?,
            ),
            "superellipse" => Shape::Superellipse(Superellipse::new(self.a.unwrap_or(1.0), self.b.unwrap_or(1.0), need(self.n, "n")?)?),
            "superformula" => {
                let m = match &self.m {
                    Some(SymmetryText::Number(m)) => Symmetry::from_f64(*m)?,
                    Some(SymmetryText::Text(t)) => Symmetry::parse(t)?,
                    None => return Err(Error::invalid("m", "missing", "a superformula needs m")),
                };
                let mut p = SuperformulaParams::new(m, need(self.n1, "n1")?, need(self.n2, "n2")?, need(self.n3, "n3")?);
                p.a = self.a.unwrap_or(1.0);
                p.b = self.b.unwrap_or(1.0);
                Shape::Superformula(Superformula::new(p)?)
            }
            _ => {
                let factor = |v: &Option<String>, name: &'static str| -> Result<Superformula, Error> {
                    let text = v.as_deref().ok_or_else(|| Error::invalid(name, "missing", "a supershape3d needs r1 and r2"))?;
                    Superformula::new(SuperformulaParams::parse_list(text)?)
                };
                let (r1, r2) = (factor(&self.r1, "r1")?, factor(&self.r2, "r2")?);
                let s = match self.torus {
                    Some(radius) => Supershape3d::toroidal(r1, r2, radius)?,
                    None => Supershape3d::spherical(r1, r2)?,
                };
                Shape::Supershape3d(s.with_twist(self.twist.unwrap_or(0.0))?.with_pose(pose)?)
            }
        };
        Ok((shape, solidify))
    }

    /// The field of this leaf.
    pub fn to_primitive(&self) -> Result<Primitive, Error> {
        let (shape, solidify) = self.to_shape()?;
        primitive(&shape, solidify, self.placement.pose()?)
    }

    /// The scene leaf of a shape (its pose for 3D kinds, `pose` for 2D ones).
    pub fn from_shape(shape: &Shape, solidify: Solidify, pose: &Pose) -> SceneShape {
        let mut s = SceneShape { kind: shape.kind().to_string(), ..SceneShape::default() };
        match shape {
            Shape::Superellipsoid(e) => {
                (s.eps1, s.eps2, s.scale) = (Some(e.eps1()), Some(e.eps2()), Some(e.scale()));
                s.placement = Placement::from_pose(e.pose());
            }
            Shape::Supertoroid(t) => {
                (s.eps1, s.eps2, s.scale, s.a4) = (Some(t.eps1()), Some(t.eps2()), Some(t.scale()), Some(t.a4()));
                s.placement = Placement::from_pose(t.pose());
            }
            Shape::Supershape3d(x) => {
                (s.r1, s.r2) = (Some(x.r1().params().to_list()), Some(x.r2().params().to_list()));
                if let Supershape3dKind::Toroidal { radius } = x.kind() {
                    s.torus = Some(radius);
                }
                s.twist = (x.twist() != 0.0).then_some(x.twist());
                s.placement = Placement::from_pose(x.pose());
            }
            Shape::Superellipse(e) => {
                (s.a, s.b, s.n) = (Some(e.a()), Some(e.b()), Some(e.nx()));
                s.placement = Placement::from_pose(pose);
            }
            Shape::Superformula(f) => {
                let p = f.params();
                s.m = Some(SymmetryText::Text(p.m1.to_string()));
                (s.n1, s.n2, s.n3) = (Some(p.n1), Some(p.n2), Some(p.n3));
                (s.a, s.b) = ((p.a != 1.0).then_some(p.a), (p.b != 1.0).then_some(p.b));
                s.placement = Placement::from_pose(pose);
            }
        }
        match solidify {
            Solidify::Extrude(h) => s.extrude = Some(h),
            Solidify::Revolve => s.revolve = Some(true),
            Solidify::Solid => {}
        }
        s
    }

    fn present(&self) -> Vec<&'static str> {
        let f = |on: bool, name: &'static str| on.then_some(name);
        [
            f(self.eps1.is_some(), "eps1"),
            f(self.eps2.is_some(), "eps2"),
            f(self.scale.is_some(), "scale"),
            f(self.a4.is_some(), "a4"),
            f(self.a.is_some(), "a"),
            f(self.b.is_some(), "b"),
            f(self.n.is_some(), "n"),
            f(self.m.is_some(), "m"),
            f(self.n1.is_some(), "n1"),
            f(self.n2.is_some(), "n2"),
            f(self.n3.is_some(), "n3"),
            f(self.r1.is_some(), "r1"),
            f(self.r2.is_some(), "r2"),
            f(self.torus.is_some(), "torus"),
            f(self.twist.is_some(), "twist"),
            f(self.extrude.is_some(), "extrude"),
            f(self.revolve.is_some(), "revolve"),
        ]
        .into_iter()
        .flatten()
        .collect()
    }
}

/// The field of a shape made solid; `pose` places 2D profiles.
pub fn primitive(shape: &Shape, solidify: Solidify, pose: Pose) -> Result<Primitive, Error> {
    let profile = match shape {
        Shape::Superellipse(e) => Profile::Superellipse(*e),
        Shape::Superformula(f) => Profile::Superformula(*f),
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
