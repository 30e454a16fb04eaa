//! Compact shape codes: one shape (or a whole CSG scene) in a few bytes, and a printable,
//! URL-safe text form of it.
//!
//! # Format, version 0
//!
//! Byte 0 is a header: bits 7–5 the format version (0), bits 4–2 the kind (0 superellipse,
//! 1 superformula, 2 superellipsoid, 3 supertoroid, 4 supershape3d, 5 scene, 6 C-point curve,
//! 7 sweep),
//! bit 0 the precision of every real that follows:
//!
//! - **compact** (bit 0 = 0): a *decimal16*, `m · 10^e` with a signed 14-bit mantissa
//!   (−8192…8191) and e ∈ −3…0 — exact for the values a designer types (0.004, 0.1, 1.25,
//!   4.394, 15, 7000: at most three decimals) and rounded to 0.001 (or to 4 digits beyond
//!   8.191) otherwise;
//! - **precise** (bit 0 = 1): an IEEE f32 (7 significant digits).
//!
//! Then a flags byte (which optional parameters follow), the parameters in [`crate::spec::params`] order,
//! and a CRC-8 check byte over everything before it, which catches any single corrupted byte
//! and all but 1/256 of random corruption. Rotations are stored as ZYX Euler angles in degrees
//! (so 90° stays exact); symmetry numbers m = p/q as two bytes p, q (escapes, with q = 0: p = 0
//! an f32 irrational m, p = 1 u16 terms, p = 2 u32 terms). Compact codes take 12–17
//! bytes for a superformula curve, ≤ 27 for a superellipsoid or supertoroid with a pose, and
//! ≤ 40 for a 3D supershape except the fully general case (posed, toroidal, twisted, a, b ≠ 1
//! in both factors: 43). A 3D supershape whose factors have m1 ≠ m2, phases, a constant factor
//! or explicit turns sets bit 6 of its flags and writes each factor as a superformula's body
//! (its own flags byte, then its parameters), so every parameter of every kind has a code.
//!
//! A superformula's flags bit 7 announces an extras byte: the modulation (bits 0–2: 0 none,
//! 1 constant, 2 rhodonea, 3 Archimedean, 4 logarithmic, 5 rhodonea with a phase), the
//! function pair in place of (cos, sin) (bits 3–5: 0 cos/sin, 1 cot/tan, 2 Jacobi, 3
//! supercircle, 4 polynomials) and explicit turns (bit 7), followed by the modulation's value
//! (a rhodonea's k, then its phase when not 0),
//! the turns, and the pair's modulus or exponent (one real) or its two polynomials (a byte with
//! their lengths in the low and high nibble, then the coefficients): +3 bytes for Jacobi's pair.
//!
//! A C-point curve's flags byte holds the transition (bits 4–6, in [`Transition::ALL`] order)
//! and an open curve (bit 7); then the number of C-points, and per C-point its angle in degrees
//! and a superformula's body (flags, m as p and q, n1 n2 n3): 11 bytes per C-point plus 4 — 26
//! for two, 48 for four (a, b ≠ 1 or phases add 4 bytes to a C-point, m1 ≠ m2 adds 2).
//!
//! A *section* — a 3D supershape's factor written in full, a sweep's cross-section — is a
//! superformula's body (flags bits 0–3 clear) or, with bit 0 of its first byte set, a C-point
//! curve's body as above (a 3D supershape with a C-point factor writes both factors in full:
//! 36 bytes for a two-C-point cross-section and a plain profile).
//!
//! A superellipsoid's flags byte holds the pose bits, a taper (bit 2: Kx, Ky follow the
//! semi-axes) and a bend (bit 3: curvature and plane angle in degrees): +4 bytes each.
//!
//! A sweep's flags byte holds the pose bits, a helix (bit 2), an end cross-section that differs
//! from the start (bit 3), sizes other than 1 (bit 4) and a helix's growth (bit 5); then the start
//! (a superformula's body), the end, the two sizes, the length or the helix's radius, pitch,
//! turns \[growth\], and the pose: 14 bytes for a straight sweep of a plain cross-section.
//!
//! [`Precision::Auto`] picks compact when every value is exactly representable, so
//! `decode(encode(s)) == s`; otherwise precise (f32). A decoded code re-encodes to the same
//! bytes. A code with a bad check byte, a truncated or over-long body, an unknown version or
//! parameters out of range is an error.
//!
//! The text form is a kind prefix (`se`, `sf`, `sq`, `st`, `s3`, `cs`, `cp`, `sw`), a dash and the bytes in
//! unpadded base64url. The format is frozen: this example is a test.
//!
//! ```
//! use supershape::code::{self, Decoded, Precision};
//! use supershape::{Shape, Superellipsoid};
//!
//! let shape = Shape::Superellipsoid(Superellipsoid::new(0.5, 1.5, [1.0, 2.0, 3.0])?);
//! let text = code::encode_text(&shape, Precision::Auto)?;
//! assert_eq!(text, "sq-CAD0AdwF6APQB7gLLA"); // 13 bytes
//! assert_eq!(code::decode_text(&text)?, Decoded::Shape(shape));
//! # Ok::<(), supershape::Error>(())
//! ```

use crate::curve::{
    CPoint, CPointCurve, FunctionPair, Modulation, PolarCurve, Polynomial, Superellipse, Superformula, SuperformulaParams, Symmetry,
    Transition,
};
use crate::implicit::{Blend, SceneNode, SceneOp, SceneShape, Solidify};
use crate::shape::Shape;
use crate::solid::{
    Bend, Deformation, DeformedSuperellipsoid, Superellipsoid, Supershape3d, Supershape3dKind, Supertoroid, Sweep, SweepPath,
};
use crate::spec::{euler_zyx_deg, rotation_from_euler_zyx_deg, Placement, ShapeKind};
use crate::{Error, Pose};
use base64::Engine;

/// The format version written by this library.
pub const VERSION: u8 = 0;

/// Text prefixes by kind number: the first five [`ShapeKind::ALL`] in order, scenes, then
/// C-point curves and sweeps.
const PREFIXES: [&str; 8] = ["se", "sf", "sq", "st", "s3", "cs", "cp", "sw"];
const SCENE: u8 = 5;
const CPOINTS: u8 = 6;
const SWEEP: u8 = 7;
/// The low flags of a section (product factor, sweep cross-section) that is a C-point curve.
const SECTION_CPOINTS: u8 = 1;

/// Whether a superformula needs its extras byte: a modulation, explicit turns or another pair.
fn has_extras(p: &SuperformulaParams) -> bool {
    p.modulation != Modulation::None || p.turns.is_some() || p.functions != FunctionPair::CosSin
}

/// The kind number of a shape kind (scenes hold 5).
fn kind_number(kind: ShapeKind) -> u8 {
    match kind {
        ShapeKind::CPoints => CPOINTS,
        ShapeKind::Sweep => SWEEP,
        _ => ShapeKind::ALL.iter().position(|k| *k == kind).expect("every kind is in ALL") as u8,
    }
}
const CRC: crc::Crc<u8> = crc::Crc::<u8>::new(&crc::CRC_8_SMBUS);

/// How reals are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Precision {
    /// Compact if lossless, else precise.
    #[default]
    Auto,
    /// Decimal16, rounding values that do not fit to 3–4 significant digits.
    Compact,
    /// f32.
    Precise,
}

/// What a code holds.
// Made once per decode; boxing the shape would only add an allocation.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum Decoded {
    /// One shape.
    Shape(Shape),
    /// A CSG scene.
    Scene(SceneNode),
}

/// The binary code of one shape.
pub fn encode(shape: &Shape, precision: Precision) -> Result<Vec<u8>, Error> {
    with_precision(precision, |w| w.shape(shape, None))
}

/// The binary code of a scene tree (every shape in it, the operations, blends and placements).
pub fn encode_scene(root: &SceneNode, precision: Precision) -> Result<Vec<u8>, Error> {
    with_precision(precision, |w| {
        w.header(SCENE);
        w.node(root)
    })
}

/// How the reals of a code are stored (`None` for an empty code): [`Precision::Compact`] or
/// [`Precision::Precise`], read from the header.
pub fn precision_of(code: &[u8]) -> Option<Precision> {
    code.first().map(|h| if h & 1 == 1 { Precision::Precise } else { Precision::Compact })
}

/// The text form: kind prefix, `-`, base64url.
pub fn to_text(code: &[u8]) -> Result<String, Error> {
    let kind = code.first().map(|h| usize::from(h >> 2 & 7)).filter(|&k| k < PREFIXES.len()).ok_or_else(|| bad("no header"))?;
    Ok(format!("{}-{}", PREFIXES[kind], base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(code)))
}

/// The bytes of a text code, checked against its prefix (not yet decoded).
pub fn from_text(text: &str) -> Result<Vec<u8>, Error> {
    let text = text.trim();
    let (prefix, body) = text.split_once('-').ok_or_else(|| bad("expected <kind>-<base64url>, e.g. sq-QAMA…"))?;
    let bytes = base64::engine::general_purpose::URL_SAFE_NO_PAD.decode(body).map_err(|e| bad(&format!("not base64url: {e}")))?;
    let kind = bytes.first().map(|h| usize::from(h >> 2 & 7));
    if kind.and_then(|k| PREFIXES.get(k)) != Some(&prefix) {
        return Err(bad(&format!("prefix {prefix:?} does not match the code's kind")));
    }
    Ok(bytes)
}

/// Decodes a binary code.
pub fn decode(code: &[u8]) -> Result<Decoded, Error> {
    let (&check, body) = code.split_last().ok_or_else(|| bad("empty"))?;
    if CRC.checksum(body) != check {
        return Err(bad("check byte mismatch (corrupt or mistyped code)"));
    }
    let header = *body.first().ok_or_else(|| bad("no header"))?;
    if header >> 5 != VERSION {
        return Err(bad(&format!("format version {} is newer than this reader (version {VERSION})", header >> 5)));
    }
    let mut r = Reader { bytes: body, pos: 0, precise: header & 1 == 1 };
    let decoded = if header >> 2 & 7 == SCENE {
        r.pos = 1;
        Decoded::Scene(r.node(0)?)
    } else {
        Decoded::Shape(r.shape()?.0)
    };
    if r.pos != body.len() {
        return Err(bad(&format!("{} unexpected bytes after the shape", body.len() - r.pos)));
    }
    Ok(decoded)
}

/// Text code of one shape.
pub fn encode_text(shape: &Shape, precision: Precision) -> Result<String, Error> {
    to_text(&encode(shape, precision)?)
}

/// Decodes a text code.
pub fn decode_text(text: &str) -> Result<Decoded, Error> {
    decode(&from_text(text)?)
}

fn bad(why: &str) -> Error {
    Error::Code(why.to_string())
}

fn with_precision(precision: Precision, build: impl Fn(&mut Writer) -> Result<(), Error>) -> Result<Vec<u8>, Error> {
    let run = |mode: Mode| -> Result<Vec<u8>, Error> {
        let mut w = Writer { bytes: Vec::new(), mode };
        build(&mut w)?;
        let check = CRC.checksum(&w.bytes);
        w.bytes.push(check);
        Ok(w.bytes)
    };
    match precision {
        Precision::Compact => run(Mode::Rounded),
        Precision::Precise => run(Mode::Precise),
        Precision::Auto => match run(Mode::Exact) {
            Err(Error::Code(why)) if why == INEXACT => run(Mode::Precise),
            other => other,
        },
    }
}

const INEXACT: &str = "not exactly representable";

#[derive(Clone, Copy, PartialEq)]
enum Mode {
    /// Decimal16, failing on any value it cannot hold exactly.
    Exact,
    /// Decimal16, rounded.
    Rounded,
    /// f32.
    Precise,
}

/// `m · 10^e` with a signed 14-bit m (−8192…8191) and e ∈ −3…0, packed as 2 exponent bits over
/// 14 mantissa bits.
fn decimal16_decode(bits: u16) -> f64 {
    let e = i32::from(bits >> 14) - 3;
    let m = f64::from(((bits << 2) as i16) >> 2);
    m / 10f64.powi(-e)
}

/// The decimal16 nearest `v` with the most decimals (None out of range); `exact` asks for
/// equality.
fn decimal16_encode(v: f64, exact: bool) -> Option<u16> {
    if !v.is_finite() {
        return None;
    }
    (-3..=0).find_map(|e: i32| {
        let m = (v * 10f64.powi(-e)).round();
        if !(-8192.0..=8191.0).contains(&m) {
            return None;
        }
        let bits = (((e + 3) as u16) << 14) | ((m as i16 as u16) & 0x3FFF);
        (!exact || decimal16_decode(bits) == v).then_some(bits)
    })
}

struct Writer {
    bytes: Vec<u8>,
    mode: Mode,
}

impl Writer {
    fn header(&mut self, kind: u8) {
        self.bytes.push(VERSION << 5 | kind << 2 | u8::from(self.mode == Mode::Precise));
    }

    fn real(&mut self, v: f64) -> Result<(), Error> {
        match self.mode {
            Mode::Precise => {
                let f = v as f32;
                if !f.is_finite() {
                    return Err(bad(&format!("{v} does not fit an f32")));
                }
                self.bytes.extend_from_slice(&f.to_le_bytes());
            }
            mode => {
                let bits = decimal16_encode(v, mode == Mode::Exact)
                    .ok_or_else(|| bad(if mode == Mode::Exact { INEXACT } else { "value beyond ±8191 in a compact code" }))?;
                self.bytes.extend_from_slice(&bits.to_le_bytes());
            }
        }
        Ok(())
    }

    fn reals(&mut self, vs: &[f64]) -> Result<(), Error> {
        vs.iter().try_for_each(|&v| self.real(v))
    }

    /// p, q bytes; q = 0 escapes to an f32 (irrational m), to u16 p, u16 q (large ratios) or to
    /// u32 p, u32 q (ratios beyond u16 terms). A real is written as the number a
    /// reader will see: an f32 that is a ratio ([`Symmetry::canonical`]) is written as that
    /// ratio, so a decoded code re-encodes to the same bytes.
    fn symmetry(&mut self, m: Symmetry) -> Result<(), Error> {
        let m = match m {
            Symmetry::Real(v) => {
                if self.mode == Mode::Exact && f64::from(v as f32) != v {
                    return Err(bad(INEXACT));
                }
                let stored = f64::from(v as f32);
                Symmetry::Real(stored).canonical("m").unwrap_or(Symmetry::Real(stored))
            }
            ratio => ratio,
        };
        let f32_escape = |w: &mut Writer, v: f64| {
            w.bytes.extend_from_slice(&[0, 0]);
            w.bytes.extend_from_slice(&(v as f32).to_le_bytes());
        };
        match m {
            Symmetry::Rational { p, q } if p <= 255 && q <= 255 => self.bytes.extend_from_slice(&[p as u8, q as u8]),
            Symmetry::Rational { p, q } if p <= 65535 && q <= 65535 => {
                self.bytes.extend_from_slice(&[1, 0]);
                self.bytes.extend_from_slice(&(p as u16).to_le_bytes());
                self.bytes.extend_from_slice(&(q as u16).to_le_bytes());
            }
            Symmetry::Rational { p, q } => {
                // Terms are at most 1e6 (`Symmetry::rational`), so u32 holds them.
                self.bytes.extend_from_slice(&[2, 0]);
                self.bytes.extend_from_slice(&(p as u32).to_le_bytes());
                self.bytes.extend_from_slice(&(q as u32).to_le_bytes());
            }
            Symmetry::Real(v) => f32_escape(self, v),
        }
        Ok(())
    }

    /// Placement flags (bit 0 translation, bit 1 rotation) are in the caller's flag byte.
    fn pose(&mut self, pose: &Pose) -> Result<(), Error> {
        let t = pose.translation.vector;
        if t != nalgebra::Vector3::zeros() {
            self.reals(&[t.x, t.y, t.z])?;
        }
        if pose.rotation.angle() != 0.0 {
            let degrees = euler_zyx_deg(&pose.rotation);
            if self.mode == Mode::Exact {
                // Exact when the rounded angles rebuild the same rotation.
                let rounded = degrees.map(|d| decimal16_encode(d, false).map(decimal16_decode).unwrap_or(f64::NAN));
                if !(rounded.iter().all(|d| d.is_finite()) && rotation_from_euler_zyx_deg(rounded).angle_to(&pose.rotation) < 1e-12) {
                    return Err(bad(INEXACT));
                }
                let mode = std::mem::replace(&mut self.mode, Mode::Rounded);
                let result = self.reals(&degrees);
                self.mode = mode;
                return result;
            }
            self.reals(&degrees)?;
        }
        Ok(())
    }

    fn shape(&mut self, shape: &Shape, leaf: Option<(Solidify, &Pose)>) -> Result<(), Error> {
        self.header(kind_number(shape.kind()));
        let pose_flags = |p: &Pose| u8::from(p.translation.vector != nalgebra::Vector3::zeros()) | u8::from(p.rotation.angle() != 0.0) << 1;
        match shape {
            Shape::Superellipse(e) => {
                let (flags, pose) = leaf_flags(leaf, pose_flags);
                self.bytes.push(flags | u8::from(e.nx() != e.ny()) << 4);
                self.reals(&[e.a(), e.b(), e.nx()])?;
                if e.nx() != e.ny() {
                    self.real(e.ny())?;
                }
                self.leaf_tail(leaf, pose)?;
            }
            Shape::Superformula(f) => {
                let (flags, pose) = leaf_flags(leaf, pose_flags);
                self.formula(f.params(), flags)?;
                self.leaf_tail(leaf, pose)?;
            }
            Shape::Superellipsoid(s) => {
                self.bytes.push(pose_flags(s.pose()));
                self.reals(&[s.eps1(), s.eps2()])?;
                self.reals(&s.scale())?;
                self.pose(s.pose())?;
            }
            Shape::Deformed(d) => {
                let s = d.base();
                let Deformation { taper, bend } = *d.deformation();
                let (tapered, bent) = (taper != [0.0, 0.0], bend.curvature != 0.0);
                self.bytes.push(pose_flags(s.pose()) | u8::from(tapered) << 2 | u8::from(bent) << 3);
                self.reals(&[s.eps1(), s.eps2()])?;
                self.reals(&s.scale())?;
                if tapered {
                    self.reals(&taper)?;
                }
                if bent {
                    self.reals(&[bend.curvature, bend.angle_deg])?;
                }
                self.pose(s.pose())?;
            }
            Shape::Supertoroid(t) => {
                self.bytes.push(pose_flags(t.pose()));
                self.reals(&[t.eps1(), t.eps2()])?;
                self.reals(&t.scale())?;
                self.real(t.a4())?;
                self.pose(t.pose())?;
            }
            Shape::Supershape3d(s) => {
                // Plain superformula factors (one m, no phases, no extras) take the short form;
                // otherwise both are written in full as sections (bit 6).
                let plain = |f: &PolarCurve| match f {
                    PolarCurve::Formula(f) => {
                        let p = f.params();
                        (p.m1 == p.m2 && p.alpha == 0.0 && p.beta == 0.0 && !has_extras(p)).then_some(*p)
                    }
                    PolarCurve::CPoints(_) => None,
                };
                let short = plain(s.r1()).zip(plain(s.r2()));
                let ab = |p: &SuperformulaParams| p.a != 1.0 || p.b != 1.0;
                let toroidal = matches!(s.kind(), Supershape3dKind::Toroidal { .. });
                let short_ab = |k: usize| short.is_some_and(|pair| ab(if k == 0 { &pair.0 } else { &pair.1 }));
                self.bytes.push(
                    pose_flags(s.pose())
                        | u8::from(toroidal) << 2
                        | u8::from(s.twist() != 0.0) << 3
                        | u8::from(short_ab(0)) << 4
                        | u8::from(short_ab(1)) << 5
                        | u8::from(short.is_none()) << 6,
                );
                match short {
                    Some((p1, p2)) => {
                        for p in [p1, p2] {
                            self.symmetry(p.m1)?;
                            self.reals(&[p.n1, p.n2, p.n3])?;
                            if ab(&p) {
                                self.reals(&[p.a, p.b])?;
                            }
                        }
                    }
                    None => {
                        self.section(s.r1())?;
                        self.section(s.r2())?;
                    }
                }
                if let Supershape3dKind::Toroidal { radius } = s.kind() {
                    self.real(radius)?;
                }
                if s.twist() != 0.0 {
                    self.real(s.twist())?;
                }
                self.pose(s.pose())?;
            }
            Shape::CPoints(c) => {
                let (flags, pose) = leaf_flags(leaf, pose_flags);
                self.cpoints(c, flags)?;
                self.leaf_tail(leaf, pose)?;
            }
            Shape::Sweep(s) => {
                let helix = match s.path() {
                    SweepPath::Line { .. } => None,
                    SweepPath::Helix { radius, pitch, turns, growth } => Some([radius, pitch, turns, growth]),
                };
                let differs = s.end() != s.start();
                let sized = s.scale() != [1.0, 1.0];
                let grows = helix.is_some_and(|h| h[3] != 0.0);
                self.bytes.push(
                    pose_flags(s.pose())
                        | u8::from(helix.is_some()) << 2
                        | u8::from(differs) << 3
                        | u8::from(sized) << 4
                        | u8::from(grows) << 5,
                );
                self.section(s.start())?;
                if differs {
                    self.section(s.end())?;
                }
                if sized {
                    self.reals(&s.scale())?;
                }
                match (s.path(), helix) {
                    (SweepPath::Line { length }, _) => self.real(length)?,
                    (_, Some(h)) => self.reals(&h[..if grows { 4 } else { 3 }])?,
                    (SweepPath::Helix { .. }, None) => unreachable!("a helix has its parameters"),
                }
                self.pose(s.pose())?;
            }
        }
        Ok(())
    }

    /// A C-point curve's body: its flags byte (`low` in bits 0–3, the transition in bits 4–6,
    /// an open curve in bit 7), the number of C-points, and per C-point its angle and a
    /// superformula's body.
    fn cpoints(&mut self, c: &CPointCurve, low: u8) -> Result<(), Error> {
        let transition = Transition::ALL.iter().position(|t| *t == c.transition()).expect("every transition is in ALL") as u8;
        self.bytes.push(low | transition << 4 | u8::from(!c.closed()) << 7);
        self.bytes.push(u8::try_from(c.cpoints().len()).map_err(|_| bad("too many C-points"))?);
        for p in c.cpoints() {
            self.real(p.angle_deg)?;
            self.formula(&p.params, 0)?;
        }
        Ok(())
    }

    /// A product factor or sweep cross-section: a superformula's body (flags bits 0–3 clear) or
    /// a C-point curve's (bit 0 set).
    fn section(&mut self, curve: &PolarCurve) -> Result<(), Error> {
        match curve {
            PolarCurve::Formula(f) => self.formula(f.params(), 0),
            PolarCurve::CPoints(c) => self.cpoints(c, SECTION_CPOINTS),
        }
    }

    /// A superformula's body: its flags byte (`low` in bits 0–3, which optional parts follow
    /// in bits 4–7), m1 [m2], n1 n2 n3 [a b] [α β] [extras byte: modulation tag in bits 0–2,
    /// function pair in bits 3–5, turns in bit 7; then k [phase] or the modulation's value, turns, and
    /// the pair's modulus, exponent or polynomials].
    fn formula(&mut self, p: &SuperformulaParams, low: u8) -> Result<(), Error> {
        self.bytes.push(
            low | u8::from(p.m1 != p.m2) << 4
                | u8::from(p.a != 1.0 || p.b != 1.0) << 5
                | u8::from(p.alpha != 0.0 || p.beta != 0.0) << 6
                | u8::from(has_extras(p)) << 7,
        );
        self.symmetry(p.m1)?;
        if p.m1 != p.m2 {
            self.symmetry(p.m2)?;
        }
        self.reals(&[p.n1, p.n2, p.n3])?;
        if p.a != 1.0 || p.b != 1.0 {
            self.reals(&[p.a, p.b])?;
        }
        if p.alpha != 0.0 || p.beta != 0.0 {
            self.reals(&[p.alpha, p.beta])?;
        }
        if has_extras(p) {
            let (tag, value) = match p.modulation {
                Modulation::None => (0, None),
                Modulation::Constant { scale } => (1, Some(scale)),
                // A phase takes its own tag so that codes written before it existed still read.
                Modulation::Rhodonea { phase: 0.0, .. } => (2, None),
                Modulation::Rhodonea { phase, .. } => (5, Some(phase)),
                Modulation::Archimedean { growth } => (3, Some(growth)),
                Modulation::Logarithmic { growth } => (4, Some(growth)),
            };
            self.bytes.push(tag | (p.functions.index() as u8) << 3 | u8::from(p.turns.is_some()) << 7);
            if let Modulation::Rhodonea { k, .. } = p.modulation {
                self.symmetry(k)?;
            }
            if let Some(v) = value {
                self.real(v)?;
            }
            if let Some(t) = p.turns {
                self.real(t)?;
            }
            match p.functions {
                FunctionPair::CosSin | FunctionPair::CotTan => {}
                FunctionPair::Jacobi { modulus } => self.real(modulus)?,
                FunctionPair::Supercircle { n } => self.real(n)?,
                FunctionPair::Polynomial { first, second } => {
                    let (c1, c2) = (first.coefficients(), second.coefficients());
                    self.bytes.push(c1.len() as u8 | (c2.len() as u8) << 4);
                    self.reals(c1)?;
                    self.reals(c2)?;
                }
            }
        }
        Ok(())
    }

    /// In a scene, a 2D leaf ends with how it becomes solid and its placement.
    fn leaf_tail(&mut self, leaf: Option<(Solidify, &Pose)>, pose: Option<&Pose>) -> Result<(), Error> {
        match leaf {
            Some((Solidify::Extrude(h), _)) => self.real(h)?,
            Some((Solidify::Revolve, _)) => {}
            Some((Solidify::Solid, _)) => return Err(bad("a 2D leaf must be extruded or revolved")),
            None => return Ok(()),
        }
        self.pose(pose.expect("a leaf has a pose"))
    }

    fn node(&mut self, node: &SceneNode) -> Result<(), Error> {
        let op = match node {
            SceneNode::Shape(s) => {
                self.bytes.push(0);
                let (shape, solidify) = s.to_shape()?;
                let pose = s.placement.pose()?;
                return self.shape(&shape, shape.curve().is_some().then_some((solidify, &pose)));
            }
            SceneNode::Union(op) | SceneNode::Intersection(op) | SceneNode::Difference(op) | SceneNode::Complement(op) => op,
        };
        let code = match node {
            SceneNode::Union(_) => 1,
            SceneNode::Intersection(_) => 2,
            SceneNode::Difference(_) => 3,
            _ => 4,
        };
        let (blend, param) = match op.blend {
            Blend::R0 => (0, None),
            Blend::Alpha { alpha } => (1, Some(alpha)),
            Blend::MinMax => (2, None),
            Blend::Smooth { radius } => (3, Some(radius)),
        };
        let pose = op.placement.pose()?;
        let flags =
            if pose.translation.vector != nalgebra::Vector3::zeros() { 1 } else { 0 } | if pose.rotation.angle() != 0.0 { 2 } else { 0 };
        self.bytes.push(code | blend << 3 | flags << 5 | u8::from(op.scale_by.is_some()) << 7);
        if let Some(v) = param {
            self.real(v)?;
        }
        if let Some(s) = op.scale_by {
            self.reals(&s)?;
        }
        self.pose(&pose)?;
        let count = u8::try_from(op.children.len()).map_err(|_| bad("an operation with more than 255 operands"))?;
        self.bytes.push(count);
        op.children.iter().try_for_each(|c| self.node(c))
    }
}

fn leaf_flags(leaf: Option<(Solidify, &Pose)>, pose_flags: impl Fn(&Pose) -> u8) -> (u8, Option<&Pose>) {
    match leaf {
        Some((solidify, pose)) => (pose_flags(pose) | u8::from(matches!(solidify, Solidify::Revolve)) << 2 | 1 << 3, Some(pose)),
        None => (0, None),
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
    precise: bool,
}

/// Deepest scene tree a reader accepts (a guard against stack exhaustion).
const MAX_DEPTH: usize = 64;

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], Error> {
        let slice = self.bytes.get(self.pos..self.pos + N).ok_or_else(|| bad("truncated"))?;
        self.pos += N;
        Ok(slice.try_into().expect("N bytes"))
    }

    fn byte(&mut self) -> Result<u8, Error> {
        Ok(self.take::<1>()?[0])
    }

    fn real(&mut self) -> Result<f64, Error> {
        Ok(if self.precise { f64::from(f32::from_le_bytes(self.take()?)) } else { decimal16_decode(u16::from_le_bytes(self.take()?)) })
    }

    fn reals<const N: usize>(&mut self) -> Result<[f64; N], Error> {
        let mut out = [0.0; N];
        for v in &mut out {
            *v = self.real()?;
        }
        Ok(out)
    }

    fn symmetry(&mut self) -> Result<Symmetry, Error> {
        let [p, q] = self.take()?;
        match (p, q) {
            (0, 0) => Ok(Symmetry::Real(f64::from(f32::from_le_bytes(self.take()?)))),
            (1, 0) => Symmetry::rational(u16::from_le_bytes(self.take()?).into(), u16::from_le_bytes(self.take()?).into()),
            (2, 0) => Symmetry::rational(u32::from_le_bytes(self.take()?).into(), u32::from_le_bytes(self.take()?).into()),
            (_, 0) => Err(bad("bad symmetry escape")),
            (p, q) => Symmetry::rational(p.into(), q.into()),
        }
    }

    fn pose(&mut self, flags: u8) -> Result<Pose, Error> {
        let placement = Placement {
            translation: if flags & 1 == 1 { Some(self.reals()?) } else { None },
            euler_zyx_deg: if flags & 2 == 2 { Some(self.reals()?) } else { None },
            rotation: None,
        };
        placement.pose()
    }

    /// A C-point curve's body after its flags byte (see `Writer::cpoints`).
    fn cpoints(&mut self, flags: u8) -> Result<CPointCurve, Error> {
        let transition = *Transition::ALL.get(usize::from(flags >> 4 & 7)).ok_or_else(|| bad("unknown transition"))?;
        let count = self.byte()?;
        let cpoints = (0..count)
            .map(|_| {
                let angle_deg = self.real()?;
                let own = self.byte()?;
                if own & 15 != 0 {
                    return Err(bad("a C-point with placement flags"));
                }
                Ok(CPoint { angle_deg, params: self.formula(own)? })
            })
            .collect::<Result<Vec<_>, Error>>()?;
        CPointCurve::new(cpoints, transition, flags & 128 == 0)
    }

    /// A product factor or sweep cross-section (see `Writer::section`).
    fn section(&mut self) -> Result<PolarCurve, Error> {
        let own = self.byte()?;
        match own & 15 {
            0 => Ok(Superformula::new(self.formula(own)?)?.into()),
            SECTION_CPOINTS => Ok(self.cpoints(own)?.into()),
            _ => Err(bad("a section with placement flags")),
        }
    }

    /// A superformula's body after its flags byte (see `Writer::formula`).
    fn formula(&mut self, flags: u8) -> Result<SuperformulaParams, Error> {
        let m1 = self.symmetry()?;
        let m2 = if flags & 16 != 0 { self.symmetry()? } else { m1 };
        let [n1, n2, n3] = self.reals()?;
        let mut p = SuperformulaParams::new(m1, n1, n2, n3);
        p.m2 = m2;
        if flags & 32 != 0 {
            [p.a, p.b] = self.reals()?;
        }
        if flags & 64 != 0 {
            [p.alpha, p.beta] = self.reals()?;
        }
        if flags & 128 != 0 {
            let tag = self.byte()?;
            if tag & 0x40 != 0 {
                return Err(bad("unknown bit 6 in a superformula's extras"));
            }
            p.modulation = match tag & 7 {
                0 => Modulation::None,
                1 => Modulation::Constant { scale: self.real()? },
                2 => Modulation::Rhodonea { k: self.symmetry()?, phase: 0.0 },
                3 => Modulation::Archimedean { growth: self.real()? },
                4 => Modulation::Logarithmic { growth: self.real()? },
                5 => Modulation::Rhodonea { k: self.symmetry()?, phase: self.real()? },
                t => return Err(bad(&format!("unknown modulation {t}"))),
            };
            if tag & 0x80 != 0 {
                p.turns = Some(self.real()?);
            }
            p.functions = match tag >> 3 & 7 {
                0 => FunctionPair::CosSin,
                1 => FunctionPair::CotTan,
                2 => FunctionPair::Jacobi { modulus: self.real()? },
                3 => FunctionPair::Supercircle { n: self.real()? },
                4 => {
                    let lengths = self.byte()?;
                    let mut polynomial = |len: u8| -> Result<Polynomial, Error> {
                        let coefficients = (0..len).map(|_| self.real()).collect::<Result<Vec<f64>, Error>>()?;
                        Polynomial::new(&coefficients)
                    };
                    let first = polynomial(lengths & 15)?;
                    FunctionPair::Polynomial { first, second: polynomial(lengths >> 4)? }
                }
                t => return Err(bad(&format!("unknown function pair {t}"))),
            };
        }
        Ok(p)
    }

    /// A shape, and for a scene's 2D leaf how it is made solid and placed.
    fn shape(&mut self) -> Result<(Shape, Option<(Solidify, Pose)>), Error> {
        let header = self.byte()?;
        if header >> 5 != VERSION || (header & 1 == 1) != self.precise {
            return Err(bad("inconsistent shape header"));
        }
        let flags = self.byte()?;
        let shape = match header >> 2 & 7 {
            0 => {
                let [a, b, nx] = self.reals()?;
                let ny = if flags & 16 != 0 { self.real()? } else { nx };
                Shape::Superellipse(Superellipse::with_exponents(a, b, nx, ny)?)
            }
            1 => Shape::Superformula(Superformula::new(self.formula(flags)?)?),
            2 => {
                if flags & 0xF0 != 0 {
                    return Err(bad("unknown superellipsoid flags"));
                }
                let [e1, e2, a1, a2, a3] = self.reals()?;
                let base = Superellipsoid::new(e1, e2, [a1, a2, a3])?;
                let taper = if flags & 4 != 0 { self.reals()? } else { [0.0, 0.0] };
                let [curvature, angle_deg] = if flags & 8 != 0 { self.reals()? } else { [0.0, 0.0] };
                let base = base.with_pose(self.pose(flags)?)?;
                let deformation = Deformation { taper, bend: Bend { curvature, angle_deg } };
                if deformation.is_none() {
                    Shape::Superellipsoid(base)
                } else {
                    Shape::Deformed(DeformedSuperellipsoid::new(base, deformation)?)
                }
            }
            3 => {
                let [e1, e2, a1, a2, a3, a4] = self.reals()?;
                Shape::Supertoroid(Supertoroid::new(e1, e2, [a1, a2, a3], a4)?.with_pose(self.pose(flags)?)?)
            }
            4 => {
                let mut factor = |ab: bool| -> Result<PolarCurve, Error> {
                    if flags & 64 != 0 {
                        return self.section();
                    }
                    let m = self.symmetry()?;
                    let [n1, n2, n3] = self.reals()?;
                    let mut p = SuperformulaParams::new(m, n1, n2, n3);
                    if ab {
                        [p.a, p.b] = self.reals()?;
                    }
                    Ok(Superformula::new(p)?.into())
                };
                let r1 = factor(flags & 16 != 0)?;
                let r2 = factor(flags & 32 != 0)?;
                let s = if flags & 4 != 0 { Supershape3d::toroidal(r1, r2, self.real()?)? } else { Supershape3d::spherical(r1, r2)? };
                let twist = if flags & 8 != 0 { self.real()? } else { 0.0 };
                Shape::Supershape3d(s.with_twist(twist)?.with_pose(self.pose(flags)?)?)
            }
            6 => Shape::CPoints(self.cpoints(flags)?),
            7 => {
                if flags & 0xC0 != 0 {
                    return Err(bad("unknown sweep flags"));
                }
                let start = self.section()?;
                let end = if flags & 8 != 0 { self.section()? } else { start.clone() };
                let sizes = if flags & 16 != 0 { self.reals()? } else { [1.0, 1.0] };
                let path = if flags & 4 != 0 {
                    let [radius, pitch, turns] = self.reals()?;
                    let growth = if flags & 32 != 0 { self.real()? } else { 0.0 };
                    SweepPath::Helix { radius, pitch, turns, growth }
                } else {
                    SweepPath::Line { length: self.real()? }
                };
                Shape::Sweep(Sweep::new(start, end, sizes, path)?.with_pose(self.pose(flags)?)?)
            }
            k => return Err(bad(&format!("unknown kind {k}"))),
        };
        let is_2d = shape.curve().is_some();
        let leaf = if is_2d && flags & 8 != 0 {
            let solidify = if flags & 4 != 0 { Solidify::Revolve } else { Solidify::Extrude(self.real()?) };
            Some((solidify, self.pose(flags)?))
        } else {
            None
        };
        Ok((shape, leaf))
    }

    fn node(&mut self, depth: usize) -> Result<SceneNode, Error> {
        if depth > MAX_DEPTH {
            return Err(bad("scene nested too deeply"));
        }
        let tag = self.byte()?;
        if tag == 0 {
            let (shape, leaf) = self.shape()?;
            let (solidify, pose) = match leaf {
                Some(l) => l,
                None if shape.solid().is_some() => (Solidify::Solid, Pose::identity()),
                None => return Err(bad("a 2D leaf without extrusion or revolution")),
            };
            return Ok(SceneNode::Shape(SceneShape::from_shape(&shape, solidify, &pose)));
        }
        let blend = match tag >> 3 & 3 {
            0 => Blend::R0,
            1 => Blend::Alpha { alpha: self.real()? },
            2 => Blend::MinMax,
            _ => Blend::Smooth { radius: self.real()? },
        };
        let scale_by = if tag & 128 != 0 { Some(self.reals()?) } else { None };
        let pose = self.pose(tag >> 5 & 3)?;
        let count = self.byte()?;
        let children = (0..count).map(|_| self.node(depth + 1)).collect::<Result<Vec<_>, _>>()?;
        let op = SceneOp { children, blend, placement: Placement::from_pose(&pose), scale_by };
        Ok(match tag & 7 {
            1 => SceneNode::Union(op),
            2 => SceneNode::Intersection(op),
            3 => SceneNode::Difference(op),
            4 => SceneNode::Complement(op),
            t => return Err(bad(&format!("unknown operation {t}"))),
        })
    }
}
