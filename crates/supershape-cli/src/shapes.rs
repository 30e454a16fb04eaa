//! Command-line parameters of each shape kind (DESIGN §2 names) and their conversion into
//! library shapes.

use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand};
use std::str::FromStr;
use supershape::code::Decoded;
use supershape::solid::{Solid, Supershape3d, Sweep, SweepPath};
use supershape::{Modulation, Pose, Shape, Superellipse, Superellipsoid, Superformula, SuperformulaParams, Supertoroid, Symmetry};

/// A comma-separated list of numbers, e.g. `1,2,3`.
#[derive(Clone, Debug, PartialEq)]
pub struct Numbers(pub Vec<f64>);

impl FromStr for Numbers {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        s.split(',')
            .map(|t| t.trim().parse::<f64>().map_err(|_| format!("{t:?} is not a number")))
            .collect::<Result<Vec<_>, _>>()
            .map(Numbers)
    }
}

impl Numbers {
    fn exactly<const N: usize>(&self, what: &str) -> Result<[f64; N]> {
        <[f64; N]>::try_from(self.0.as_slice())
            .map_err(|_| anyhow::anyhow!("{what} needs {N} comma-separated numbers, got {}", self.0.len()))
    }
}

/// A superformula given as `m,n1,n2,n3[,a,b]` (m may be `p/q`).
#[derive(Clone, Debug)]
pub struct FormulaSpec(pub SuperformulaParams);

impl FromStr for FormulaSpec {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let p = SuperformulaParams::parse_list(s).map_err(|e| e.to_string())?;
        Ok(FormulaSpec(p))
    }
}

/// Where the shape sits: `p_world = R·p + t`.
#[derive(Args, Clone, Debug, Default)]
pub struct PoseArgs {
    /// Translation t as x,y,z.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub translate: Option<Numbers>,
    /// Rotation as ZYX intrinsic Euler angles in degrees (R = Rz·Ry·Rx), as z,y,x.
    #[arg(long, value_name = "Z,Y,X", allow_hyphen_values = true)]
    pub euler_zyx: Option<Numbers>,
}

impl PoseArgs {
    pub fn pose(&self) -> Result<Pose> {
        let placement = supershape::implicit::Placement {
            translation: self.translate.as_ref().map(|n| n.exactly::<3>("--translate")).transpose()?,
            euler_zyx_deg: self.euler_zyx.as_ref().map(|n| n.exactly::<3>("--euler-zyx")).transpose()?,
            rotation: None,
        };
        Ok(placement.pose()?)
    }
}

#[derive(Args, Clone, Debug)]
pub struct SuperellipseArgs {
    /// Semi-axis along x.
    #[arg(long, default_value_t = 1.0)]
    pub a: f64,
    /// Semi-axis along y.
    #[arg(long, default_value_t = 1.0)]
    pub b: f64,
    /// Exponent n (|x/a|^n + |y/b|^n = 1).
    #[arg(long, default_value_t = 2.0)]
    pub n: f64,
    /// Separate exponent of the x term (overrides n).
    #[arg(long)]
    pub nx: Option<f64>,
    /// Separate exponent of the y term (overrides n).
    #[arg(long)]
    pub ny: Option<f64>,
}

impl SuperellipseArgs {
    pub fn build(&self) -> Result<Superellipse> {
        Ok(Superellipse::with_exponents(self.a, self.b, self.nx.unwrap_or(self.n), self.ny.unwrap_or(self.n))?)
    }
}

#[derive(Args, Clone, Debug)]
pub struct SuperformulaArgs {
    /// Symmetry m (integer, p/q, or a decimal); sets m1 and m2.
    #[arg(long, default_value = "6")]
    pub m: String,
    /// Symmetry of the cosine term (overrides m).
    #[arg(long)]
    pub m1: Option<String>,
    /// Symmetry of the sine term (overrides m).
    #[arg(long)]
    pub m2: Option<String>,
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub n1: f64,
    #[arg(long, default_value_t = 7.0)]
    pub n2: f64,
    #[arg(long, default_value_t = 8.0)]
    pub n3: f64,
    #[arg(long, default_value_t = 1.0)]
    pub a: f64,
    #[arg(long, default_value_t = 1.0)]
    pub b: f64,
    /// Phase of the cosine term, radians.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub alpha: f64,
    /// Phase of the sine term, radians.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub beta: f64,
    /// Number of turns (default: the closing period; required for irrational m or spirals).
    #[arg(long)]
    pub turns: Option<f64>,
    /// Multiply r by cos(k·φ) (a rhodonea; k may be p/q).
    #[arg(long, value_name = "K", conflicts_with_all = ["archimedean", "log_spiral"])]
    pub rhodonea: Option<String>,
    /// Multiply r by 1 + g·φ/2π (Archimedean spiral, growth g per turn).
    #[arg(long, value_name = "G", conflicts_with = "log_spiral")]
    pub archimedean: Option<f64>,
    /// Multiply r by exp(g·φ/2π) (logarithmic spiral).
    #[arg(long, value_name = "G", allow_hyphen_values = true)]
    pub log_spiral: Option<f64>,
}

impl SuperformulaArgs {
    pub fn build(&self) -> Result<Superformula> {
        let m = Symmetry::parse(&self.m)?;
        let m1 = self.m1.as_deref().map(Symmetry::parse).transpose()?.unwrap_or(m);
        let m2 = self.m2.as_deref().map(Symmetry::parse).transpose()?.unwrap_or(m);
        let modulation = match (&self.rhodonea, self.archimedean, self.log_spiral) {
            (Some(k), _, _) => Modulation::Rhodonea { k: Symmetry::parse(k)? },
            (_, Some(growth), _) => Modulation::Archimedean { growth },
            (_, _, Some(growth)) => Modulation::Logarithmic { growth },
            _ => Modulation::None,
        };
        let params = SuperformulaParams {
            m1,
            m2,
            n1: self.n1,
            n2: self.n2,
            n3: self.n3,
            a: self.a,
            b: self.b,
            alpha: self.alpha,
            beta: self.beta,
            modulation,
            turns: self.turns,
        };
        Ok(Superformula::new(params)?)
    }
}

#[derive(Args, Clone, Debug)]
pub struct SuperellipsoidArgs {
    /// North–south exponent ε1 (of a supertoroid: the tube's cross-section).
    #[arg(long, default_value_t = 1.0)]
    pub eps1: f64,
    /// East–west exponent ε2 (of a supertoroid: the ring).
    #[arg(long, default_value_t = 1.0)]
    pub eps2: f64,
    /// Semi-axes a1,a2,a3.
    #[arg(long, value_name = "A1,A2,A3", default_value = "1,1,1")]
    pub scale: Numbers,
    #[command(flatten)]
    pub pose: PoseArgs,
}

#[derive(Args, Clone, Debug)]
pub struct SupertoroidArgs {
    #[command(flatten)]
    pub base: SuperellipsoidArgs,
    /// Ring offset a4 (> 1).
    #[arg(long, default_value_t = 2.0)]
    pub a4: f64,
}

#[derive(Args, Clone, Debug)]
pub struct Supershape3dArgs {
    /// Cross-section superformula m,n1,n2,n3[,a,b].
    #[arg(long, default_value = "6,1,7,8")]
    pub r1: FormulaSpec,
    /// Profile superformula m,n1,n2,n3[,a,b].
    #[arg(long, default_value = "4,12,15,15")]
    pub r2: FormulaSpec,
    /// Toroidal product with this major radius.
    #[arg(long, value_name = "R")]
    pub torus: Option<f64>,
    /// Twist τ: radians of cross-section rotation per radian of φ (spherical) or θ (toroidal).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub twist: f64,
    #[command(flatten)]
    pub pose: PoseArgs,
}

#[derive(Args, Clone, Debug)]
pub struct SweepArgs {
    /// Cross-section at the start, m,n1,n2,n3[,a,b].
    #[arg(long, default_value = "5,2,7,7")]
    pub start: FormulaSpec,
    /// Cross-section at the end (same m), default: the start.
    #[arg(long)]
    pub end: Option<FormulaSpec>,
    /// Cross-section size at start and end, s0,s1.
    #[arg(long, value_name = "S0,S1", default_value = "0.3,0.3")]
    pub size: Numbers,
    /// A straight path of this length along z.
    #[arg(long, value_name = "LENGTH", conflicts_with = "helix")]
    pub line: Option<f64>,
    /// A helix: radius,pitch,turns[,growth per turn].
    #[arg(long, value_name = "R,PITCH,TURNS[,GROWTH]", default_value = "1.5,1.5,3")]
    pub helix: Numbers,
    #[command(flatten)]
    pub pose: PoseArgs,
}

/// A 3D shape kind and its parameters.
#[derive(Subcommand, Clone, Debug)]
pub enum SolidArgs {
    /// Barr superellipsoid (eps1, eps2, scale).
    #[command(allow_negative_numbers = true)]
    Superellipsoid(SuperellipsoidArgs),
    /// Barr supertoroid (eps1, eps2, scale, a4).
    #[command(allow_negative_numbers = true)]
    Supertoroid(SupertoroidArgs),
    /// Gielis 3D supershape: spherical or toroidal product of two superformulas.
    #[command(allow_negative_numbers = true)]
    Supershape3d(Supershape3dArgs),
    /// A superformula cross-section swept along a line or helix.
    #[command(allow_negative_numbers = true)]
    Sweep(SweepArgs),
}

impl SolidArgs {
    pub fn build(&self) -> Result<Solid> {
        Ok(match self {
            SolidArgs::Superellipsoid(a) => {
                Solid::Superellipsoid(Superellipsoid::new(a.eps1, a.eps2, a.scale.exactly::<3>("--scale")?)?.with_pose(a.pose.pose()?)?)
            }
            SolidArgs::Supertoroid(a) => Solid::Supertoroid(
                Supertoroid::new(a.base.eps1, a.base.eps2, a.base.scale.exactly::<3>("--scale")?, a.a4)?.with_pose(a.base.pose.pose()?)?,
            ),
            SolidArgs::Supershape3d(a) => {
                let r1 = Superformula::new(a.r1.0).context("--r1")?;
                let r2 = Superformula::new(a.r2.0).context("--r2")?;
                let s = match a.torus {
                    Some(radius) => Supershape3d::toroidal(r1, r2, radius)?,
                    None => Supershape3d::spherical(r1, r2)?,
                };
                Solid::Supershape3d(s.with_twist(a.twist)?.with_pose(a.pose.pose()?)?)
            }
            SolidArgs::Sweep(a) => {
                let start = Superformula::new(a.start.0).context("--start")?;
                let end = match &a.end {
                    Some(e) => Superformula::new(e.0).context("--end")?,
                    None => start,
                };
                let path = match a.line {
                    Some(length) => SweepPath::Line { length },
                    None => {
                        let h = &a.helix.0;
                        if !(h.len() == 3 || h.len() == 4) {
                            bail!("--helix needs radius,pitch,turns[,growth]");
                        }
                        SweepPath::Helix { radius: h[0], pitch: h[1], turns: h[2], growth: h.get(3).copied().unwrap_or(0.0) }
                    }
                };
                Solid::Sweep(Sweep::new(start, end, a.size.exactly::<2>("--size")?, path)?.with_pose(a.pose.pose()?)?)
            }
        })
    }
}

/// A 2D curve kind and its parameters.
#[derive(Subcommand, Clone, Debug)]
pub enum CurveArgs {
    /// Lamé curve |x/a|^n + |y/b|^n = 1.
    #[command(allow_negative_numbers = true)]
    Superellipse(SuperellipseArgs),
    /// Gielis superformula.
    #[command(allow_negative_numbers = true)]
    Superformula(SuperformulaArgs),
}

/// Any shape kind, for `measure`.
#[derive(Subcommand, Clone, Debug)]
pub enum ShapeArgs {
    #[command(flatten)]
    Curve(CurveArgs),
    #[command(flatten)]
    Solid(SolidArgs),
}

/// A shape given on the command line, by parameters or by `--code`.
#[derive(Clone, Debug)]
pub enum Given {
    /// A 2D curve (superellipse or superformula).
    Curve(Shape),
    /// A 3D solid.
    Solid(Solid),
}

impl Given {
    /// From a shape code's text form.
    pub fn from_code(code: &str) -> Result<Given> {
        match supershape::code::decode_text(code)? {
            Decoded::Shape(shape) => Ok(match shape.solid() {
                Some(solid) => Given::Solid(solid),
                None => Given::Curve(shape),
            }),
            Decoded::Scene(_) => bail!("{code:.12}… is a scene code: mesh it with `supershape csg --code`"),
        }
    }

    /// From parameters or a code (exactly one of them).
    pub fn resolve(args: Option<&ShapeArgs>, code: Option<&str>) -> Result<Given> {
        match (args, code) {
            (Some(_), Some(_)) => bail!("give a shape kind with parameters or --code, not both"),
            (None, None) => bail!("give a shape kind (e.g. superellipsoid --eps1 0.5) or --code CODE"),
            (None, Some(code)) => Given::from_code(code),
            (Some(ShapeArgs::Solid(s)), None) => Ok(Given::Solid(s.build()?)),
            (Some(ShapeArgs::Curve(CurveArgs::Superellipse(a))), None) => Ok(Given::Curve(Shape::Superellipse(a.build()?))),
            (Some(ShapeArgs::Curve(CurveArgs::Superformula(a))), None) => Ok(Given::Curve(Shape::Superformula(a.build()?))),
        }
    }

    /// The solid, or an error naming the command for curves.
    pub fn into_solid(self) -> Result<Solid> {
        match self {
            Given::Solid(s) => Ok(s),
            Given::Curve(c) => bail!("a {} is a 2D curve: use `supershape curve`", c.kind()),
        }
    }

    /// The curve, or an error naming the command for solids.
    pub fn into_curve(self) -> Result<Shape> {
        match self {
            Given::Curve(c) => Ok(c),
            Given::Solid(s) => bail!("a {} is a 3D solid: use `supershape mesh`", s.kind()),
        }
    }

    /// As a library shape, for codes.
    pub fn into_shape(self) -> Result<Shape> {
        match self {
            Given::Curve(c) => Ok(c),
            Given::Solid(s) => Ok(Shape::try_from(s)?),
        }
    }
}
