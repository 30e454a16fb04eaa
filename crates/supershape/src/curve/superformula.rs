//! Gielis' superformula r(φ) = (|cos(m1·φ/4 + α)/a|^n2 + |sin(m2·φ/4 + β)/b|^n3)^(−1/n1),
//! with rational or irrational symmetry numbers, an optional modulating factor f(φ), and
//! (cos, sin) replaceable by another [`FunctionPair`].

use super::function_pair::{FunctionPair, PairBreak, PairTerms};
use super::superellipse::CurveSample;
use super::Curve2;
use crate::math::quadrature::{integrate_pieces, Integral};
use crate::math::{gcd, lcm, rational_approximation};
use crate::{check_range, Error};
use nalgebra::Point2;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Largest number of turns a curve may take (its closing period or the `turns` given).
pub const MAX_TURNS: f64 = 10_000.0;

/// A symmetry number m: rational `p/q` (the curve closes) or irrational (it never does).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Symmetry {
    /// m = p/q, kept in lowest terms.
    Rational {
        /// Numerator.
        p: u64,
        /// Denominator (≥ 1).
        q: u64,
    },
    /// An irrational (or not exactly rational) m ≥ 0.
    Real(f64),
}

impl Symmetry {
    /// m = p/q in lowest terms; `q = 0` is an error.
    pub fn rational(p: u64, q: u64) -> Result<Self, Error> {
        if q == 0 || p > 1_000_000 || q > 1_000_000 {
            return Err(Error::invalid("m", format!("{p}/{q}"), "needs 0 ≤ p ≤ 1e6 and 1 ≤ q ≤ 1e6"));
        }
        let g = gcd(p, q).max(1);
        Ok(Symmetry::Rational { p: p / g, q: q / g })
    }

    /// An integer m.
    pub fn integer(m: u64) -> Self {
        Symmetry::Rational { p: m, q: 1 }
    }

    /// From a real number: recognised as `p/q` when it equals one with `q ≤ 10⁴` to 1e-12
    /// (so `2.5` is 5/2), otherwise irrational.
    pub fn from_f64(m: f64) -> Result<Self, Error> {
        check_range("m", m, 0.0, 1e6, false)?;
        Ok(match rational_approximation(m, 10_000, 1e-12) {
            Some((p, q)) if p >= 0 => Symmetry::rational(p as u64, q)?,
            _ => Symmetry::Real(m),
        })
    }

    /// Parses `6`, `7/6`, `2.5` or `3.14159…`.
    pub fn parse(text: &str) -> Result<Self, Error> {
        let text = text.trim();
        let bad = || Error::invalid("m", text, "expected a number or a ratio p/q of integers");
        if let Some((p, q)) = text.split_once('/') {
            let p: u64 = p.trim().parse().map_err(|_| bad())?;
            let q: u64 = q.trim().parse().map_err(|_| bad())?;
            return Symmetry::rational(p, q);
        }
        Symmetry::from_f64(text.parse().map_err(|_| bad())?)
    }

    /// The same number in its one canonical form: a ratio in lowest terms, and a real that
    /// [`Symmetry::from_f64`] recognises as a ratio turned into one, so that writing m as text
    /// and reading it back always gives the same m. `name` is the parameter it is, for errors.
    pub fn canonical(self, name: &'static str) -> Result<Self, Error> {
        match self {
            Symmetry::Rational { p, q } => {
                Symmetry::rational(p, q).map_err(|_| Error::invalid(name, self, "needs 0 ≤ p ≤ 1e6 and 1 ≤ q ≤ 1e6"))
            }
            Symmetry::Real(m) => {
                check_range(name, m, 0.0, 1e6, false)?;
                Symmetry::from_f64(m)
            }
        }
    }

    /// The value of m.
    pub fn value(&self) -> f64 {
        match *self {
            Symmetry::Rational { p, q } => p as f64 / q as f64,
            Symmetry::Real(m) => m,
        }
    }

    /// Turns after which |cos(mφ/4 + α)| and |sin(mφ/4 + β)| repeat: 2q/gcd(p, 2) for
    /// m = p/q (ARCHITECTURE.md §3), `None` if m is irrational.
    pub fn closing_turns(&self) -> Option<u64> {
        match *self {
            Symmetry::Rational { p: 0, .. } => Some(1),
            Symmetry::Rational { p, q } => Some(2 * q / gcd(p, 2)),
            Symmetry::Real(_) => None,
        }
    }
}

impl std::fmt::Display for Symmetry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Symmetry::Rational { p, q: 1 } => write!(f, "{p}"),
            Symmetry::Rational { p, q } => write!(f, "{p}/{q}"),
            Symmetry::Real(m) => write!(f, "{m}"),
        }
    }
}

/// A factor f(φ) multiplying the superformula radius.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Modulation {
    /// f = 1.
    #[default]
    None,
    /// f = `scale`, a constant.
    Constant {
        /// The constant factor (> 0).
        scale: f64,
    },
    /// Rhodonea f = cos(kφ + δ): the radius changes sign, giving rose-like petals.
    Rhodonea {
        /// The petal number k.
        k: Symmetry,
        /// The phase δ, radians (turns the petals by −δ/k).
        #[serde(default)]
        phase: f64,
    },
    /// Archimedean spiral f = 1 + g·φ/(2π): the radius grows by g per turn.
    Archimedean {
        /// Growth per turn g; f must stay positive over the turns: g > −1/turns.
        growth: f64,
    },
    /// Logarithmic spiral f = exp(g·φ/(2π)): the radius grows by a factor e^g per turn.
    Logarithmic {
        /// Growth rate per turn g (≠ 0).
        growth: f64,
    },
}

impl Modulation {
    /// (f(φ), f′(φ)).
    #[inline]
    fn eval(&self, phi: f64) -> (f64, f64) {
        match *self {
            Modulation::None => (1.0, 0.0),
            Modulation::Constant { scale } => (scale, 0.0),
            Modulation::Rhodonea { k, phase } => {
                let k = k.value();
                let (s, c) = (k * phi + phase).sin_cos();
                (c, -k * s)
            }
            Modulation::Archimedean { growth } => (1.0 + growth * phi / TAU, growth / TAU),
            Modulation::Logarithmic { growth } => {
                let f = (growth * phi / TAU).exp();
                (f, growth / TAU * f)
            }
        }
    }

    /// Turns after which f repeats: 1 for constants, q for a rhodonea with k = p/q, `None`
    /// for spirals and irrational k.
    fn closing_turns(&self) -> Option<u64> {
        match *self {
            Modulation::None | Modulation::Constant { .. } => Some(1),
            Modulation::Rhodonea { k: Symmetry::Rational { q, .. }, .. } => Some(q),
            _ => None,
        }
    }

    fn validate(&self) -> Result<(), Error> {
        match *self {
            Modulation::Constant { scale } => check_range("scale", scale, 0.0, f64::MAX, true).map(drop),
            // A negative growth (the radius shrinking as φ grows: a spiral turning clockwise
            // outwards) is checked against the turns in `Superformula::new`.
            Modulation::Archimedean { growth } => check_range("growth", growth, -1e6, 1e6, false).map(drop),
            Modulation::Logarithmic { growth } => {
                check_range("growth", growth, -100.0, 100.0, false)?;
                if growth == 0.0 {
                    return Err(Error::invalid("growth", growth, "a logarithmic spiral needs growth ≠ 0"));
                }
                Ok(())
            }
            Modulation::Rhodonea { k, phase } => {
                check_range("k", k.value(), 0.0, 1e6, false)?;
                check_range("phase", phase, -1e6, 1e6, false).map(drop)
            }
            Modulation::None => Ok(()),
        }
    }
}

/// The parameters of a superformula (the names of [`crate::spec::params`]). Build a [`Superformula`] from them with
/// [`Superformula::new`], which validates them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SuperformulaParams {
    /// Symmetry number of the cosine term.
    pub m1: Symmetry,
    /// Symmetry number of the sine term (usually equal to `m1`).
    pub m2: Symmetry,
    /// Overall exponent n1 (≠ 0).
    pub n1: f64,
    /// Exponent of the cosine term (≥ 0).
    pub n2: f64,
    /// Exponent of the sine term (≥ 0).
    pub n3: f64,
    /// Scale of the cosine term (> 0).
    pub a: f64,
    /// Scale of the sine term (> 0).
    pub b: f64,
    /// Phase of the cosine term, radians.
    pub alpha: f64,
    /// Phase of the sine term, radians.
    pub beta: f64,
    /// Factor f(φ) multiplying r.
    pub modulation: Modulation,
    /// Number of turns φ ∈ [0, 2π·turns]; `None` takes the closing period.
    pub turns: Option<f64>,
    /// The functions in place of (cos, sin).
    #[serde(default)]
    pub functions: FunctionPair,
}

impl SuperformulaParams {
    /// m1 = m2 = m, a = b = 1, no phases, no modulation.
    pub fn new(m: Symmetry, n1: f64, n2: f64, n3: f64) -> Self {
        SuperformulaParams {
            m1: m,
            m2: m,
            n1,
            n2,
            n3,
            a: 1.0,
            b: 1.0,
            alpha: 0.0,
            beta: 0.0,
            modulation: Modulation::None,
            turns: None,
            functions: FunctionPair::CosSin,
        }
    }

    /// Parses the list form `m,n1,n2,n3[,a,b]` (m may be `p/q`), as in `--r1 6,1,7,8`.
    pub fn parse_list(text: &str) -> Result<Self, Error> {
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        if !(parts.len() == 4 || parts.len() == 6) {
            return Err(Error::invalid("superformula", text, "expected m,n1,n2,n3[,a,b]"));
        }
        let m = Symmetry::parse(parts[0])?;
        let num = |t: &str| t.parse::<f64>().map_err(|_| Error::invalid("superformula", t, "is not a number"));
        let mut p = SuperformulaParams::new(m, num(parts[1])?, num(parts[2])?, num(parts[3])?);
        if parts.len() == 6 {
            p.a = num(parts[4])?;
            p.b = num(parts[5])?;
        }
        Ok(p)
    }

    /// The list form read by [`SuperformulaParams::parse_list`] (m1 only; a, b when not 1).
    pub fn to_list(&self) -> String {
        let mut s = format!("{},{},{},{}", self.m1, self.n1, self.n2, self.n3);
        if self.a != 1.0 || self.b != 1.0 {
            s += &format!(",{},{}", self.a, self.b);
        }
        s
    }
}

/// A validated superformula curve ρ(φ) = f(φ)·r(φ), φ ∈ [0, 2π·turns].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Superformula {
    params: SuperformulaParams,
    m1: f64,
    m2: f64,
    turns: f64,
    closed: bool,
}

/// A point of the superformula in polar form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolarSample {
    /// The polar angle φ.
    pub phi: f64,
    /// The modulated radius ρ = f·r (may be negative for a rhodonea).
    pub r: f64,
    /// dρ/dφ (infinite at a cusp, where n2 or n3 < 1).
    pub dr: f64,
}

/// Which term of the superformula vanishes (or has a pole) at a break, for exact evaluation
/// near it.
#[derive(Clone, Copy, Default, Debug)]
struct BreakKind {
    first: Option<PairBreak>,
    second: Option<PairBreak>,
}

impl BreakKind {
    fn both_vanish(&self) -> bool {
        self.first.is_some_and(|b| b.zero) && self.second.is_some_and(|b| b.zero)
    }
}

impl Superformula {
    /// Validates `params` (every exponent finite, n1 ≠ 0, a, b > 0, a closing period or
    /// `turns` ≤ 10⁴, r finite everywhere); symmetry numbers are kept in their
    /// [`Symmetry::canonical`] form.
    pub fn new(mut params: SuperformulaParams) -> Result<Self, Error> {
        params.m1 = params.m1.canonical("m1")?;
        params.m2 = params.m2.canonical("m2")?;
        if let Modulation::Rhodonea { k, phase } = params.modulation {
            params.modulation = Modulation::Rhodonea { k: k.canonical("k")?, phase };
        }
        let p = &params;
        let n1 = check_range("n1", p.n1, -1000.0, 1000.0, false)?;
        if n1.abs() < 1e-3 {
            return Err(Error::invalid("n1", n1, "|n1| must be at least 1e-3"));
        }
        check_range("n2", p.n2, 0.0, 1000.0, false)?;
        check_range("n3", p.n3, 0.0, 1000.0, false)?;
        check_range("a", p.a, 0.0, 1e12, true)?;
        check_range("b", p.b, 0.0, 1e12, true)?;
        check_range("alpha", p.alpha, -1e6, 1e6, false)?;
        check_range("beta", p.beta, -1e6, 1e6, false)?;
        let m1 = check_range("m1", p.m1.value(), 0.0, 1e6, false)?;
        let m2 = check_range("m2", p.m2.value(), 0.0, 1e6, false)?;
        p.modulation.validate()?;
        p.functions.validate()?;
        if p.functions.has_poles() && n1 < 0.0 && (p.n2 > 0.0 || p.n3 > 0.0) {
            return Err(Error::invalid("n1", n1, format!("{} has poles, where r = ∞ for n1 < 0: use n1 > 0", p.functions.name())));
        }
        let symmetric = p.m1 == p.m2 && p.alpha == p.beta && p.a == p.b && p.n2 == p.n3 && p.functions.swaps_at_quarter();
        let period = match (p.m1, p.m1.closing_turns(), p.m2.closing_turns()) {
            _ if !p.functions.is_periodic() => None,
            (Symmetry::Rational { q, .. }, Some(_), Some(_)) if symmetric => Some(q),
            (_, Some(k1), Some(k2)) => Some(lcm(k1, k2)),
            _ => None,
        }
        .and_then(|k| p.modulation.closing_turns().map(|km| lcm(k, km)));
        let (turns, closed) = match (p.turns, period) {
            (Some(t), period) => {
                let t = check_range("turns", t, 0.0, MAX_TURNS, true)?;
                let closed = period.is_some_and(|k| (t / k as f64).fract() == 0.0);
                (t, closed)
            }
            (None, Some(k)) if k as f64 <= MAX_TURNS => (k as f64, true),
            (None, Some(k)) => {
                return Err(Error::invalid("turns", k, format!("the curve closes only after {k} turns; give turns ≤ {MAX_TURNS}")))
            }
            (None, None) if !p.functions.is_periodic() => {
                return Err(Error::invalid(
                    "turns",
                    "none",
                    "a polynomial pair is not periodic, so the curve never closes: give the number of turns",
                ))
            }
            (None, None) => {
                return Err(Error::invalid("turns", "none", "an irrational m or a spiral never closes: give the number of turns"))
            }
        };
        if let Modulation::Archimedean { growth } = params.modulation {
            if 1.0 + growth * turns <= 0.0 {
                return Err(Error::invalid(
                    "growth",
                    growth,
                    format!("f = 1 + g·φ/2π reaches 0 within the {turns} turns: give g > −1/turns"),
                ));
            }
        }
        let curve = Superformula { params, m1, m2, turns, closed };
        curve.check_finite()?;
        Ok(curve)
    }

    /// r = ∞ where both terms vanish together (n1 > 0) — possible with phases, m1 ≠ m2 or a
    /// polynomial pair. Checked on the domain's first 2·10⁵ breaks (the whole domain for every
    /// curve but those of very large m and many turns).
    fn check_finite(&self) -> Result<(), Error> {
        let p = &self.params;
        // With one argument ψ the zeros of c and s lie at different quadrants of every pair.
        let one_argument = p.m1 == p.m2 && p.alpha == p.beta && p.functions.is_periodic();
        if one_argument || p.n1 < 0.0 || p.n2 == 0.0 || p.n3 == 0.0 {
            return Ok(());
        }
        let [lo, hi] = self.angle_domain();
        let per_radian = (self.m1 + self.m2) / (4.0 * PI) * 2.0;
        let hi = hi.min(lo + 2e5 / per_radian.max(1e-300));
        if let Some((phi, _)) = self.breaks(lo, hi).into_iter().find(|(_, kind)| kind.both_vanish()) {
            return Err(Error::invalid(
                "superformula",
                format!("φ = {}", crate::short_number(phi)),
                "both terms vanish there, so r = ∞: change a phase, m or the function pair",
            ));
        }
        Ok(())
    }

    /// The common case r(φ) with m1 = m2 = m and a = b = 1.
    pub fn simple(m: f64, n1: f64, n2: f64, n3: f64) -> Result<Self, Error> {
        Self::new(SuperformulaParams::new(Symmetry::from_f64(m)?, n1, n2, n3))
    }

    /// The parameters it was built from.
    pub fn params(&self) -> &SuperformulaParams {
        &self.params
    }

    /// Number of turns of the domain φ ∈ [0, 2π·turns].
    pub fn turns(&self) -> f64 {
        self.turns
    }

    /// Whether the curve closes on its domain.
    pub fn closes(&self) -> bool {
        self.closed
    }

    /// Whether the curve is a plain function of one turn: it closes after one turn, with no
    /// sign-changing or spiral factor — the requirement for a factor of a 3D product.
    pub fn is_single_turn(&self) -> bool {
        self.closed && self.turns == 1.0 && matches!(self.params.modulation, Modulation::None | Modulation::Constant { .. })
    }

    /// The superformula radius r(φ) without modulation.
    pub fn radius(&self, phi: f64) -> f64 {
        self.polar_raw(phi).0
    }

    /// ρ(φ) = f(φ)·r(φ) and its derivative.
    pub fn polar(&self, phi: f64) -> PolarSample {
        let (r, dr) = self.polar_raw(phi);
        self.modulate(phi, r, dr)
    }

    fn modulate(&self, phi: f64, r: f64, dr: f64) -> PolarSample {
        let (f, df) = self.params.modulation.eval(phi);
        PolarSample { phi, r: r * f, dr: dr * f + r * df }
    }

    /// (r, r′) from φ directly.
    fn polar_raw(&self, phi: f64) -> (f64, f64) {
        let p = &self.params;
        let (psi1, psi2) = (self.m1 * phi / 4.0 + p.alpha, self.m2 * phi / 4.0 + p.beta);
        let first = p.functions.at(psi1);
        let second = if psi2 == psi1 { first } else { p.functions.at(psi2) };
        self.radius_from_terms(&first, &second)
    }

    /// (r, r′) from the pair's c (with c′) at ψ1 = m1φ/4 + α and s (with s′) at ψ2 = m2φ/4 + β.
    #[inline]
    fn radius_from_terms(&self, first: &PairTerms, second: &PairTerms) -> (f64, f64) {
        let p = &self.params;
        let ca = first.c.abs() / p.a;
        let sb = second.s.abs() / p.b;
        let u = ca.powf(p.n2);
        let v = sb.powf(p.n3);
        let sum = u + v;
        let r = sum.powf(-1.0 / p.n1);
        if sum.is_infinite() {
            // At a pole of cot or tan (n1 > 0 is enforced): r = 0 and r′ is taken as 0, its
            // limit when the exponent ratio exceeds 1 (a single point either way).
            return (r, 0.0);
        }
        // r′ = −(r/n1)·(u·n2·(c′/c)·m1/4 + v·n3·(s′/s)·m2/4)/(u + v): weights u/Σ, v/Σ ≤ 1 and
        // logarithmic derivatives keep every factor finite next to a pole; a vanishing term
        // (u = 0) contributes nothing, as does a constant one (n = 0).
        let rate = |w: f64, n: f64, log_d: f64, m: f64| if w == 0.0 || n == 0.0 { 0.0 } else { w / sum * n * log_d * m / 4.0 };
        let dr = -r / p.n1 * (rate(u, p.n2, first.log_dc, self.m1) + rate(v, p.n3, second.log_ds, self.m2));
        (r, dr)
    }

    /// The point ρ(φ)·(cos φ, sin φ).
    pub fn point_at_angle(&self, phi: f64) -> Point2<f64> {
        let rho = self.polar(phi).r;
        let (s, c) = phi.sin_cos();
        Point2::new(rho * c, rho * s)
    }

    /// Point and support-normalised outward normal (n·p = 1) at angle φ:
    /// n = (ρ cos φ + ρ′ sin φ, ρ sin φ − ρ′ cos φ)/ρ². Not finite at a cusp or where ρ = 0.
    pub fn sample(&self, phi: f64) -> CurveSample {
        CurveSample::from_polar(&self.polar(phi))
    }

    /// Angles in [lo, hi] where a term vanishes or has a pole (kinks or cusps of r), with
    /// [lo, hi] as the first and last entries.
    fn breaks(&self, lo: f64, hi: f64) -> Vec<(f64, BreakKind)> {
        let p = &self.params;
        let mut out = vec![(lo, BreakKind::default()), (hi, BreakKind::default())];
        for (first, m, phase) in [(true, self.m1, p.alpha), (false, self.m2, p.beta)] {
            if m == 0.0 {
                continue;
            }
            let kind =
                |b: Option<PairBreak>| if first { BreakKind { first: b, second: None } } else { BreakKind { first: None, second: b } };
            if let FunctionPair::Polynomial { first: poly1, second: poly2 } = &p.functions {
                let poly = if first { poly1 } else { poly2 };
                let roots = poly.real_roots(m * lo / 4.0 + phase, m * hi / 4.0 + phase);
                out.extend(roots.into_iter().map(|psi| ((psi - phase) * 4.0 / m, kind(Some(PairBreak { quadrant: 0, zero: true })))));
                continue;
            }
            for &b in p.functions.breaks(first) {
                // m·φ/4 + phase = offset + jπ
                let offset = f64::from(b.quadrant) * FRAC_PI_2;
                let j0 = ((m * lo / 4.0 + phase - offset) / PI).ceil() as i64;
                let j1 = ((m * hi / 4.0 + phase - offset) / PI).floor() as i64;
                for j in j0..=j1 {
                    let phi = (offset + j as f64 * PI - phase) * 4.0 / m;
                    if phi >= lo && phi <= hi {
                        out.push((phi, kind(Some(b))));
                    }
                }
            }
        }
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        let scale = hi.abs().max(lo.abs()).max(1.0) * 1e-14;
        let mut merged: Vec<(f64, BreakKind)> = Vec::with_capacity(out.len());
        for (phi, kind) in out {
            match merged.last_mut() {
                Some(last) if phi - last.0 <= scale => {
                    last.1.first = last.1.first.or(kind.first);
                    last.1.second = last.1.second.or(kind.second);
                }
                _ => merged.push((phi, kind)),
            }
        }
        // The first and last entries must be exactly lo and hi.
        merged[0].0 = lo;
        let n = merged.len();
        merged[n - 1].0 = hi;
        merged
    }

    /// ∫ g(ρ, ρ′, φ) dφ over [lo, hi] to relative tolerance `rel_tol` (relative to ∫|g|).
    ///
    /// The interval is split at every zero (and pole) of c(ψ1) and s(ψ2) (where r has kinks
    /// and, for exponents below 1, integrable cusps) and each piece in four. Near a break, the
    /// term is evaluated from the exact distance d to it (for cos: ±sin(m·d/4)), so cusps of
    /// any strength integrate to full precision.
    pub fn integrate(&self, lo: f64, hi: f64, rel_tol: f64, g: impl Fn(&PolarSample) -> f64) -> Result<Integral, Error> {
        const SUBDIVISIONS: usize = 4;
        let breaks = self.breaks(lo, hi);
        let mut pieces: Vec<f64> = Vec::new();
        let mut kinds: Vec<(BreakKind, BreakKind)> = Vec::new();
        for w in breaks.windows(2) {
            let ((x0, k0), (x1, k1)) = (w[0], w[1]);
            for i in 0..SUBDIVISIONS {
                pieces.push(x0 + (x1 - x0) * i as f64 / SUBDIVISIONS as f64);
                let left = if i == 0 { k0 } else { BreakKind::default() };
                let right = if i + 1 == SUBDIVISIONS { k1 } else { BreakKind::default() };
                kinds.push((left, right));
            }
        }
        pieces.push(hi);
        let p = &self.params;
        integrate_pieces(
            |piece, phi, dl, dr| {
                let (left, right) = kinds[piece];
                let near_left = dl <= dr;
                let (d, kind) = if near_left { (dl, left) } else { (-dr, right) };
                // ψ = (the break's ψ) + m·d/4; the pair's quadrant form takes that offset exactly.
                let term = |at_break: Option<PairBreak>, m: f64, phase: f64| match at_break {
                    Some(b) if !matches!(p.functions, FunctionPair::Polynomial { .. }) => p.functions.at_quadrant(b.quadrant, m * d / 4.0),
                    _ => p.functions.at(m * phi / 4.0 + phase),
                };
                let first = term(kind.first, self.m1, p.alpha);
                let second = term(kind.second, self.m2, p.beta);
                let (r, dr_) = self.radius_from_terms(&first, &second);
                g(&self.modulate(phi, r, dr_))
            },
            &pieces,
            rel_tol,
        )
    }

    /// The domain [0, 2π·turns].
    pub fn angle_domain(&self) -> [f64; 2] {
        [0.0, TAU * self.turns]
    }
}

impl Curve2 for Superformula {
    fn domain(&self) -> [f64; 2] {
        self.angle_domain()
    }
    fn is_closed(&self) -> bool {
        self.closed
    }
    fn point(&self, t: f64) -> Point2<f64> {
        self.point_at_angle(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closing_periods() {
        let sf = |m: &str, a: f64| {
            let mut p = SuperformulaParams::new(Symmetry::parse(m).unwrap(), 1.0, 1.0, 1.0);
            p.a = a;
            Superformula::new(p).unwrap().turns()
        };
        assert_eq!(sf("6", 1.0), 1.0);
        assert_eq!(sf("3", 2.0), 2.0); // odd m, a ≠ b: 2 turns
        assert_eq!(sf("7/6", 1.0), 6.0); // a = b, n2 = n3: q turns
        assert_eq!(sf("7/6", 2.0), 12.0); // 2q / gcd(7, 2)
        assert_eq!(sf("8/3", 2.0), 3.0); // 2q / gcd(8, 2)
        let irrational = SuperformulaParams::new(Symmetry::parse("3.14159265358979").unwrap(), 1.0, 1.0, 1.0);
        assert!(Superformula::new(irrational).is_err());
        let with_turns = SuperformulaParams { turns: Some(5.0), ..irrational };
        assert!(!Superformula::new(with_turns).unwrap().closes());
    }

    #[test]
    fn curve_really_closes_after_its_period() {
        for m in ["7/6", "5/2", "3", "8/3", "11/4"] {
            for a in [1.0, 1.7] {
                let mut p = SuperformulaParams::new(Symmetry::parse(m).unwrap(), 0.7, 1.3, 2.1);
                p.a = a;
                let s = Superformula::new(p).unwrap();
                let span = TAU * s.turns();
                for i in 0..20 {
                    let phi = 0.31 * i as f64;
                    let (r0, r1) = (s.radius(phi), s.radius(phi + span));
                    assert!((r0 - r1).abs() < 1e-9 * r0, "m = {m}, a = {a}");
                }
            }
        }
    }

    #[test]
    fn derivative_matches_finite_difference() {
        let mut p = SuperformulaParams::new(Symmetry::integer(5), 0.8, 1.7, 2.3);
        p.a = 1.3;
        p.alpha = 0.2;
        p.modulation = Modulation::Rhodonea { k: Symmetry::integer(2), phase: 0.0 };
        let s = Superformula::new(p).unwrap();
        for i in 0..40 {
            let phi = 0.123 + 0.157 * i as f64;
            let h = 1e-6;
            let fd = (s.polar(phi + h).r - s.polar(phi - h).r) / (2.0 * h);
            let an = s.polar(phi).dr;
            assert!((fd - an).abs() < 1e-6 * (1.0 + an.abs()), "phi {phi}: {fd} vs {an}");
        }
    }

    #[test]
    fn rejects_bad_parameters() {
        let ok = SuperformulaParams::new(Symmetry::integer(4), 1.0, 1.0, 1.0);
        assert!(Superformula::new(SuperformulaParams { n1: 0.0, ..ok }).is_err());
        assert!(Superformula::new(SuperformulaParams { n2: f64::NAN, ..ok }).is_err());
        assert!(Superformula::new(SuperformulaParams { a: -1.0, ..ok }).is_err());
        assert!(Superformula::new(SuperformulaParams { modulation: Modulation::Archimedean { growth: 1.0 }, ..ok }).is_err());
        assert!(Symmetry::parse("7/0").is_err());
        assert!(Symmetry::parse("x").is_err());
        assert_eq!(Symmetry::parse("14/12").unwrap(), Symmetry::Rational { p: 7, q: 6 });
    }
}
