//! Command-line options of each shape kind, read from the library's parameter table (the
//! options are the description's parameter names).

use anyhow::{bail, Result};
use std::str::FromStr;
use supershape::code::Decoded;
use supershape::solid::Solid;
use supershape::spec::{Param, ParamType, ParamValue, ShapeKind, ShapeSpec};
use supershape::Shape;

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

/// Older or shorter spellings of parameter options, kept working.
const ALIASES: [(&str, &str); 4] = [("translation", "translate"), ("euler_zyx_deg", "euler-zyx"), ("n", "nx"), ("m", "m1")];

/// Superformula shortcuts: `--rhodonea K` is `--modulation rhodonea --k K`, and so on.
const MODULATION_SHORTCUTS: [(&str, &str, &str); 3] =
    [("rhodonea", "rhodonea", "k"), ("archimedean", "archimedean", "growth"), ("log-spiral", "logarithmic", "growth")];

/// A shape kind among those in the bit set `KINDS` (bit i: [`ShapeKind::ALL`]`[i]`) with its
/// parameters as options, one per parameter of [`supershape::spec::params`]: `--name VALUE`,
/// `_` spelled `-`; vectors and factors as comma lists (`--scale 1,2,3`, `--r1 6,1,7,8`).
/// Parameters left out take their defaults.
#[derive(Clone, Debug)]
pub struct SpecArgs<const KINDS: u8> {
    kind: ShapeKind,
    given: Vec<(&'static str, String)>,
}

pub const CURVE_KINDS: u8 = 0b0100011;
pub const SOLID_KINDS: u8 = 0b1011100;
pub const ALL_KINDS: u8 = 0b1111111;
pub const SUPERELLIPSOID: u8 = 0b00100;

fn kinds(set: u8) -> impl Iterator<Item = ShapeKind> {
    ShapeKind::ALL.into_iter().enumerate().filter(move |(i, _)| set >> i & 1 == 1).map(|(_, k)| k)
}

fn option_name(param: &str) -> String {
    param.replace('_', "-")
}

fn kind_command(kind: ShapeKind) -> clap::Command {
    let mut command = clap::Command::new(kind.name()).about(kind.about()).allow_negative_numbers(true);
    for p in kind.params() {
        let value_name = match p.ty {
            ParamType::Vec3 if p.name.starts_with("euler_zyx") => "Z,Y,X",
            ParamType::Vec3 => "X,Y,Z",
            ParamType::Rows => "R11,…,R33",
            ParamType::Formula => "M,N1,N2,N3[,A,B]|JSON",
            ParamType::CPoints => "DEG:M,N1,N2,N3[,A,B];…",
            ParamType::Symmetry => "M",
            ParamType::Numbers => "C0,C1,…",
            _ => "VALUE",
        };
        let default = match &p.default {
            Some(v) => format!(" [default: {}]", cli_text(v)),
            None => String::new(),
        };
        let mut arg = clap::Arg::new(p.name)
            .long(option_name(p.name))
            .value_name(value_name)
            .allow_hyphen_values(true)
            .help(format!("{}{default}", p.help));
        if p.ty == ParamType::Choice {
            arg = arg.value_parser(clap::builder::PossibleValuesParser::new(p.choices.iter().copied()));
        }
        if let Some((_, alias)) = ALIASES.iter().find(|(name, _)| *name == p.name) {
            arg = arg.visible_alias(*alias);
        }
        command = command.arg(arg);
    }
    if kind == ShapeKind::Superformula {
        for (flag, word, value) in MODULATION_SHORTCUTS {
            let others: Vec<&str> = MODULATION_SHORTCUTS.iter().map(|s| s.0).filter(|f| *f != flag).chain(["modulation", value]).collect();
            command = command.arg(
                clap::Arg::new(flag)
                    .long(flag)
                    .value_name(value.to_uppercase())
                    .allow_hyphen_values(true)
                    .conflicts_with_all(others)
                    .help(format!("the same as --modulation {word} --{value} {}", value.to_uppercase())),
            );
        }
    }
    command
}

/// A value as it is typed on the command line.
fn cli_text(value: &ParamValue) -> String {
    match value {
        ParamValue::Vec3(v) => v.map(|x| x.to_string()).join(","),
        ParamValue::Numbers(v) => v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(","),
        ParamValue::Formula(f) => formula_list(f),
        ParamValue::CPoints(points) => points.iter().map(|(angle, f)| format!("{angle}:{}", formula_list(f))).collect::<Vec<_>>().join(";"),
        other => match other.to_json() {
            serde_json::Value::String(s) => s,
            v => v.to_string(),
        },
    }
}

/// A superformula description in the list form `m,n1,n2,n3[,a,b]`.
fn formula_list(f: &ShapeSpec) -> String {
    f.to_shape().ok().and_then(|s| if let Shape::Superformula(f) = s { Some(f.params().to_list()) } else { None }).unwrap_or_default()
}

/// A typed option as a description value.
fn cli_value(param: &'static Param, text: &str) -> Result<ParamValue> {
    let numbers = |count: usize| -> Result<Vec<f64>> {
        let v = Numbers::from_str(text).map_err(anyhow::Error::msg)?.0;
        if v.len() != count {
            bail!("--{} needs {count} comma-separated numbers, got {}", option_name(param.name), v.len());
        }
        Ok(v)
    };
    let json = match param.ty {
        ParamType::Number => serde_json::json!(text.trim().parse::<f64>().map_err(|_| anyhow::anyhow!(
            "--{}: {:?} is not a number",
            option_name(param.name),
            supershape::short_text(text)
        ))?),
        ParamType::Vec3 => serde_json::json!(numbers(3)?),
        ParamType::Rows => serde_json::json!(numbers(9)?.chunks(3).collect::<Vec<_>>()),
        // A factor or C-points may also be written as their JSON (every superformula parameter).
        ParamType::Formula | ParamType::CPoints if text.trim_start().starts_with(['{', '[']) => {
            serde_json::from_str(text).map_err(|e| anyhow::anyhow!("--{}: not valid JSON: {e}", option_name(param.name)))?
        }
        ParamType::Symmetry | ParamType::Choice | ParamType::Formula | ParamType::CPoints | ParamType::Numbers => serde_json::json!(text),
    };
    Ok(ParamValue::from_json(param, &json)?)
}

impl<const KINDS: u8> SpecArgs<KINDS> {
    /// The description: the options given, then defaults for every required parameter left
    /// out (`--k` of a rhodonea too).
    pub fn spec(&self) -> Result<ShapeSpec> {
        let mut spec = ShapeSpec::new(self.kind);
        for (name, text) in &self.given {
            match MODULATION_SHORTCUTS.iter().find(|s| s.0 == *name) {
                Some((_, word, value)) => {
                    spec.set("modulation", Some(ParamValue::Word(word)))?;
                    spec.set(value, Some(cli_value(self.kind.param(value).expect("a superformula parameter"), text)?))?;
                }
                None => spec.set(name, Some(cli_value(self.kind.param(name).expect("options are parameters"), text)?))?,
            }
        }
        for p in self.kind.params() {
            if p.required && spec.get(p.name).is_none() && spec.applies(p) {
                spec.set(p.name, p.default.clone())?;
            }
        }
        Ok(spec)
    }

    /// The shape.
    pub fn build(&self) -> Result<Shape> {
        Ok(self.spec()?.to_shape()?)
    }

    /// The same options, as arguments of any kind.
    pub fn widen(self) -> SpecArgs<ALL_KINDS> {
        SpecArgs { kind: self.kind, given: self.given }
    }
}

impl<const KINDS: u8> clap::FromArgMatches for SpecArgs<KINDS> {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let (name, sub) = matches.subcommand().ok_or_else(|| clap::Error::new(clap::error::ErrorKind::MissingSubcommand))?;
        let kind: ShapeKind = name.parse().map_err(|_| clap::Error::new(clap::error::ErrorKind::InvalidSubcommand))?;
        let shortcuts = if kind == ShapeKind::Superformula { &MODULATION_SHORTCUTS[..] } else { &[] };
        let given = kind
            .params()
            .iter()
            .map(|p| p.name)
            .chain(shortcuts.iter().map(|s| s.0))
            .filter_map(|name| Some((name, sub.get_one::<String>(name)?.clone())))
            .collect();
        Ok(SpecArgs { kind, given })
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(matches)?;
        Ok(())
    }
}

impl<const KINDS: u8> clap::Subcommand for SpecArgs<KINDS> {
    fn augment_subcommands(command: clap::Command) -> clap::Command {
        command.subcommands(kinds(KINDS).map(kind_command))
    }

    fn augment_subcommands_for_update(command: clap::Command) -> clap::Command {
        Self::augment_subcommands(command)
    }

    fn has_subcommand(name: &str) -> bool {
        kinds(KINDS).any(|k| k.name() == name)
    }
}

/// A 3D shape kind and its parameters.
pub type SolidArgs = SpecArgs<SOLID_KINDS>;

/// A 2D curve kind and its parameters.
pub type CurveArgs = SpecArgs<CURVE_KINDS>;

/// Any shape kind, for `measure`.
pub type ShapeArgs = SpecArgs<ALL_KINDS>;

/// A shape given on the command line, by parameters or by `--code`.
#[derive(Clone, Debug)]
pub enum Given {
    /// A 2D curve (superellipse or superformula).
    Curve(Shape),
    /// A 3D solid.
    Solid(Solid),
}

impl Given {
    fn from_shape(shape: Shape) -> Given {
        match shape.solid() {
            Some(solid) => Given::Solid(solid),
            None => Given::Curve(shape),
        }
    }

    /// From a shape code's text form.
    pub fn from_code(code: &str) -> Result<Given> {
        match supershape::code::decode_text(code)? {
            Decoded::Shape(shape) => Ok(Given::from_shape(shape)),
            Decoded::Scene(_) => bail!("{code:.12}… is a scene code: mesh it with `supershape csg --code`"),
        }
    }

    /// From parameters or a code (exactly one of them).
    pub fn resolve(args: Option<&ShapeArgs>, code: Option<&str>) -> Result<Given> {
        match (args, code) {
            (Some(_), Some(_)) => bail!("give a shape kind with parameters or --code, not both"),
            (None, None) => bail!("give a shape kind (e.g. superellipsoid --eps1 0.5) or --code CODE"),
            (None, Some(code)) => Given::from_code(code),
            (Some(s), None) => Ok(Given::from_shape(s.build()?)),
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
    pub fn into_shape(self) -> Shape {
        match self {
            Given::Curve(c) => c,
            Given::Solid(s) => Shape::from(s),
        }
    }
}
