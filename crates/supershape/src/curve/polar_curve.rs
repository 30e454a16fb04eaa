//! A closed curve in polar form r(φ) over one turn — a superformula or a C-point curve — as
//! the cross-section and profile of a 3D product and the cross-section of a sweep.

use super::{CPointCurve, CurveSample, FunctionPair, PolarSample, Superformula};
use crate::math::quadrature::Integral;
use crate::Error;
use nalgebra::{Point2, Vector2};
use std::f64::consts::TAU;

/// A star-shaped closed curve ρ = r(φ): a superformula, or a C-point curve whose parameters
/// change around the turn (Gielis seed §2). Products and sweeps take either; the measures and
/// meshes of the solid follow from r(φ), r′(φ) and quadrature split at the curve's breaks.
// A superformula carries its function pair (~300 bytes); a solid holds two sections, so boxing
// would buy nothing but an allocation and an indirection on every radius evaluation.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum PolarCurve {
    /// A superformula (with its own closing period).
    Formula(Superformula),
    /// A C-point curve.
    CPoints(CPointCurve),
}

impl From<Superformula> for PolarCurve {
    fn from(f: Superformula) -> Self {
        PolarCurve::Formula(f)
    }
}

impl From<CPointCurve> for PolarCurve {
    fn from(c: CPointCurve) -> Self {
        PolarCurve::CPoints(c)
    }
}

impl PolarCurve {
    /// ρ(φ) and dρ/dφ (a step transition's jump is not in the derivative).
    pub fn polar(&self, phi: f64) -> PolarSample {
        match self {
            PolarCurve::Formula(f) => f.polar(phi),
            PolarCurve::CPoints(c) => {
                let r = c.polar(phi);
                PolarSample { phi, r: r.v, dr: r.d }
            }
        }
    }

    /// The radius ρ(φ).
    pub fn radius(&self, phi: f64) -> f64 {
        self.polar(phi).r
    }

    /// The point ρ(φ)·(cos φ, sin φ).
    pub fn point_at_angle(&self, phi: f64) -> Point2<f64> {
        let (s, c) = phi.sin_cos();
        let r = self.radius(phi);
        Point2::new(r * c, r * s)
    }

    /// Point and support-normalised outward normal at φ, as [`Superformula::sample`].
    pub fn sample(&self, phi: f64) -> CurveSample {
        CurveSample::from_polar(&self.polar(phi))
    }

    /// The functions in place of (cos, sin).
    pub fn functions(&self) -> &FunctionPair {
        match self {
            PolarCurve::Formula(f) => &f.params().functions,
            PolarCurve::CPoints(c) => &c.cpoints()[0].params.functions,
        }
    }

    /// Whether the curve closes after exactly one turn with no spiral or rhodonea factor (a
    /// closed C-point curve always does).
    pub fn is_single_turn(&self) -> bool {
        match self {
            PolarCurve::Formula(f) => f.is_single_turn(),
            PolarCurve::CPoints(c) => c.closed(),
        }
    }

    /// Whether r(φ) is continuous (every curve but a C-point curve with step transitions).
    pub fn is_continuous(&self) -> bool {
        !matches!(self, PolarCurve::CPoints(c) if !c.jumps().is_empty())
    }

    /// The superformula, if this is one.
    pub fn as_formula(&self) -> Option<&Superformula> {
        match self {
            PolarCurve::Formula(f) => Some(f),
            PolarCurve::CPoints(_) => None,
        }
    }

    /// ∫ g(ρ, ρ′, φ) dφ over [lo, hi] to relative tolerance `rel_tol`, split at every kink,
    /// cusp and C-point.
    pub fn integrate(&self, lo: f64, hi: f64, rel_tol: f64, g: impl Fn(&PolarSample) -> f64) -> Result<Integral, Error> {
        match self {
            PolarCurve::Formula(f) => f.integrate(lo, hi, rel_tol, g),
            PolarCurve::CPoints(c) => c.integrate(lo, hi, rel_tol, g),
        }
    }

    /// The enclosed area ½∮ρ² dφ, to relative tolerance `rel_tol`.
    pub fn area(&self, rel_tol: f64) -> Result<f64, Error> {
        match self {
            PolarCurve::Formula(f) => f.area(rel_tol),
            PolarCurve::CPoints(c) => c.area(rel_tol),
        }
    }

    /// (min, max) of the radius over one turn, sampled at 4096 angles and on both sides of
    /// every C-point (where a step jumps); NaN if any sample is.
    pub fn extent(&self) -> (f64, f64) {
        let n = 4096;
        let grid = (0..n).map(|i| TAU * i as f64 / n as f64);
        let sides: Vec<f64> = match self {
            PolarCurve::Formula(_) => Vec::new(),
            PolarCurve::CPoints(c) => {
                c.cpoints().iter().flat_map(|p| [p.angle_deg.to_radians() - 1e-9, p.angle_deg.to_radians()]).collect()
            }
        };
        grid.chain(sides).map(|phi| self.radius(phi)).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            if v.is_nan() || lo.is_nan() {
                (f64::NAN, f64::NAN)
            } else {
                (lo.min(v), hi.max(v))
            }
        })
    }

    /// Checks that the curve can be the factor or cross-section `name` of a solid: one turn,
    /// no poles (where r = 0 the solid would pinch), a positive and finite radius.
    pub(crate) fn check_factor(&self, name: &'static str) -> Result<(), Error> {
        if !self.is_single_turn() {
            let why = match self {
                PolarCurve::Formula(_) => {
                    "must close after one turn (integer m, or m = p/q with q = 1 after symmetry) and have no spiral or rhodonea factor"
                }
                PolarCurve::CPoints(_) => "must be a closed C-point curve (one turn)",
            };
            return Err(Error::invalid(name, self.describe(), why));
        }
        if self.functions().has_poles() {
            return Err(Error::invalid(
                name,
                self.functions().name(),
                "r = 0 at every pole of cot and tan, so the product would pinch to a line: use this pair in 2D",
            ));
        }
        let (lo, hi) = self.extent();
        if !(lo > 0.0 && hi.is_finite()) {
            return Err(Error::invalid(name, format!("radius in [{lo}, {hi}]"), "the radius must stay positive and finite"));
        }
        Ok(())
    }

    /// A short description for error messages: m, or the number of C-points.
    fn describe(&self) -> String {
        match self {
            PolarCurve::Formula(f) => format!("m = {}", f.params().m1),
            PolarCurve::CPoints(c) => format!("{} C-points, {}", c.cpoints().len(), if c.closed() { "closed" } else { "open" }),
        }
    }
}

impl CurveSample {
    /// The point and support-normalised normal n = (ρ cos φ + ρ′ sin φ, ρ sin φ − ρ′ cos φ)/ρ²
    /// of a polar sample.
    pub(crate) fn from_polar(q: &PolarSample) -> CurveSample {
        let (s, c) = q.phi.sin_cos();
        let normal = Vector2::new(q.r * c + q.dr * s, q.r * s - q.dr * c) / (q.r * q.r);
        CurveSample { point: Point2::new(q.r * c, q.r * s), normal }
    }
}
