//! C-point curves: a superformula whose parameters change around the curve (Gielis seed §2:
//! "for every C-point, another set of parameter values in Eq. (4) could be assigned and between
//! these C-points appropriate transition functions can be defined").
//!
//! Each C-point k sits at a polar angle φₖ and carries a full parameter set pₖ = (m1, m2, n1,
//! n2, n3, a, b, α, β). Between φₖ and φₖ₊₁ every parameter moves from pₖ to pₖ₊₁ by the
//! [`Transition`]; a closed curve wraps from the last C-point to the first. The radius is
//!
//! r(φ) = (|cos ψ1(φ)|/a(φ))^n2(φ) + |sin ψ2(φ)|/b(φ))^n3(φ))^(−1/n1(φ)),
//!
//! with the phases ψ1 = α(φ) + s1·Φ1(φ), Φ1(φ) = m1(φ0)·φ0/4 + ∫_{φ0}^{φ} m1(u)/4 du (ψ2 alike
//! with m2, β, s2): m(φ) is the *local* symmetry number — the lobes are 8π/m apart wherever the
//! curve is — and a curve whose C-points all hold one parameter set is exactly that
//! superformula. A closed curve makes one turn; it closes when the phase gained over the turn is
//! a whole number of periods of the terms (π, or π/2 when every C-point has m1 = m2, α = β,
//! a = b and n2 = n3): the mean of m over the turn must be a whole number (an even one in
//! general). The closing scales s1, s2 are the nearest factors that make it so — 1 whenever the
//! mean is whole already (C-points with m = 3 and m = 5 and any symmetric transition: mean 4),
//! else within 1 ± 1/(2·mean) (two C-points of m = 4 and 5: mean 4.5, scaled by 10/9; a mean too
//! small for one period is stretched to one; a mean halfway between rounds up);
//! [`CPointCurve::closing_scales`] reports them, and the measure report lists them.
//!
//! Continuity in φ: [`Transition::Step`] jumps at each C-point (the curve joins the two radii
//! with a radial segment, counted in the perimeter); `Linear` is C⁰; `Smoothstep`, `Cosine` and
//! `Hermite` are C¹ wherever the superformula of the C-point is itself smooth there (not at a
//! kink or cusp of its own).

use super::{Curve2, FunctionPair, Modulation, PairBreak, PairTerms, Superformula, SuperformulaParams};
use crate::math::dual::Dual;
use crate::Error;
use nalgebra::Point2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// How the parameters move from one C-point to the next, as a function of t ∈ [0, 1] across
/// the span.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Transition {
    /// Hold the C-point's parameters over its span and jump at the next (w = 0).
    Step,
    /// w = t: continuous radius, kinks at the C-points.
    Linear,
    /// w = 3t² − 2t³: the parameters come to rest at each C-point (C¹ radius).
    Smoothstep,
    /// w = (1 − cos πt)/2: as smoothstep, with a sine-shaped speed.
    Cosine,
    /// Monotone cubic (Fritsch–Carlson) through the C-points: the parameters pass each C-point
    /// with a matched, non-zero speed and never overshoot their neighbours (C¹ radius).
    Hermite,
}

impl Transition {
    /// Every transition, in the order of the code format.
    pub const ALL: [Transition; 5] =
        [Transition::Step, Transition::Linear, Transition::Smoothstep, Transition::Cosine, Transition::Hermite];

    /// Its name (`step`, `linear`, `smoothstep`, `cosine`, `hermite`).
    pub fn name(self) -> &'static str {
        match self {
            Transition::Step => "step",
            Transition::Linear => "linear",
            Transition::Smoothstep => "smoothstep",
            Transition::Cosine => "cosine",
            Transition::Hermite => "hermite",
        }
    }

    /// The transition of a name.
    pub fn from_name(name: &str) -> Result<Transition, Error> {
        Transition::ALL
            .into_iter()
            .find(|t| t.name() == name)
            .ok_or_else(|| Error::invalid("transition", name, format!("expected one of {}", Transition::ALL.map(|t| t.name()).join(", "))))
    }

    /// (w(t), w′(t), ∫₀ᵗ w) of the weight-based transitions.
    fn weight(self, t: f64) -> (f64, f64, f64) {
        match self {
            Transition::Step | Transition::Hermite => (0.0, 0.0, 0.0),
            Transition::Linear => (t, 1.0, t * t / 2.0),
            Transition::Smoothstep => (t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t), t * t * t * (1.0 - t / 2.0)),
            Transition::Cosine => ((1.0 - (PI * t).cos()) / 2.0, PI * (PI * t).sin() / 2.0, (t - (PI * t).sin() / PI) / 2.0),
        }
    }
}

/// One C-point: a polar angle and the superformula parameters that hold there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CPoint {
    /// The polar angle φₖ in degrees, as descriptions and codes hold it (radians do not all
    /// survive a trip through degrees; degrees do).
    pub angle_deg: f64,
    /// The parameters at φₖ (no modulation, no `turns`).
    pub params: SuperformulaParams,
}

/// Numeric parameters in the order m1, m2, n1, n2, n3, a, b, α, β.
const COUNT: usize = 9;
const M1: usize = 0;
const M2: usize = 1;

fn numeric(p: &SuperformulaParams) -> [f64; COUNT] {
    [p.m1.value(), p.m2.value(), p.n1, p.n2, p.n3, p.a, p.b, p.alpha, p.beta]
}

/// The span from one C-point to the next.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Span {
    start: f64,
    width: f64,
    from: [f64; COUNT],
    to: [f64; COUNT],
    /// dp/dφ at both ends (Hermite only).
    slopes: ([f64; COUNT], [f64; COUNT]),
    /// Φ1, Φ2 (unscaled) at the start.
    phase: [f64; 2],
    /// The functions in place of (cos, sin), one pair for the whole curve.
    functions: FunctionPair,
}

/// A validated C-point curve (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct CPointCurve {
    cpoints: Vec<CPoint>,
    transition: Transition,
    closed: bool,
    spans: Vec<Span>,
    scales: [f64; 2],
}

impl CPointCurve {
    /// Most C-points of one curve.
    pub const MAX_CPOINTS: usize = 64;

    /// A curve through `cpoints` (angles strictly increasing; for a closed curve within one
    /// turn), each a valid superformula with no modulation and no `turns`, all with n1 of one
    /// sign (else r would pass through infinity between two C-points).
    pub fn new(cpoints: Vec<CPoint>, transition: Transition, closed: bool) -> Result<CPointCurve, Error> {
        let least = if closed { 1 } else { 2 };
        if !(least..=Self::MAX_CPOINTS).contains(&cpoints.len()) {
            return Err(Error::invalid(
                "cpoints",
                cpoints.len(),
                format!("a {} curve needs {least} to {} C-points", if closed { "closed" } else { "open" }, Self::MAX_CPOINTS),
            ));
        }
        for (k, c) in cpoints.iter().enumerate() {
            let within = |e: Error| e.within(&format!("C-point {k}"));
            crate::check_range("angle", c.angle_deg, -1e6, 1e6, false).map_err(within)?;
            if c.params.modulation != Modulation::None || c.params.turns.is_some() {
                return Err(Error::invalid(
                    "cpoints",
                    k,
                    "a C-point holds m, m2, n1, n2, n3, a, b, alpha, beta only (no modulation or turns)",
                ));
            }
            if c.params.functions != cpoints[0].params.functions || !c.params.functions.is_periodic() {
                return Err(Error::invalid(
                    "functions",
                    c.params.functions.name(),
                    format!("at C-point {k}: every C-point takes the first one's function pair, a periodic one"),
                ));
            }
            Superformula::new(SuperformulaParams { turns: Some(1.0), ..c.params }).map_err(within)?;
            if c.params.n1.signum() != cpoints[0].params.n1.signum() {
                return Err(Error::invalid("n1", c.params.n1, format!("changes sign at C-point {k}: every C-point needs n1 of one sign")));
            }
        }
        for (k, w) in cpoints.windows(2).enumerate() {
            if w[1].angle_deg <= w[0].angle_deg {
                return Err(Error::invalid(
                    "angle",
                    w[1].angle_deg,
                    format!("C-point {} must come after C-point {k} (angles increase)", k + 1),
                ));
            }
        }
        let last = cpoints[cpoints.len() - 1].angle_deg;
        if closed && last - cpoints[0].angle_deg >= 360.0 {
            return Err(Error::invalid("angle", last, "the C-points of a closed curve lie within one turn"));
        }
        let angles: Vec<f64> = cpoints.iter().map(|c| c.angle_deg.to_radians()).collect();
        let first = angles[0];
        let values: Vec<[f64; COUNT]> = cpoints.iter().map(|c| numeric(&c.params)).collect();
        let count = if closed { cpoints.len() } else { cpoints.len() - 1 };
        let end = |k: usize| if k + 1 < angles.len() { angles[k + 1] } else { first + TAU };
        let widths: Vec<f64> = (0..count).map(|k| end(k) - angles[k]).collect();
        let slopes = hermite_slopes(&values, &widths, closed);
        let mut phase = [values[0][M1] * first / 4.0, values[0][M2] * first / 4.0];
        let mut spans = Vec::with_capacity(count);
        for k in 0..count {
            let next = (k + 1) % cpoints.len();
            let span = Span {
                start: angles[k],
                width: widths[k],
                from: values[k],
                to: values[next],
                slopes: (slopes[k], slopes[next]),
                phase,
                functions: cpoints[0].params.functions,
            };
            let gained = [span.phase_integral(transition, M1, 1.0), span.phase_integral(transition, M2, 1.0)];
            phase = [phase[0] + gained[0], phase[1] + gained[1]];
            spans.push(span);
        }
        let scales = if closed { closing_scales(&cpoints, &spans, transition)? } else { [1.0, 1.0] };
        Ok(CPointCurve { cpoints, transition, closed, spans, scales })
    }

    /// The C-points.
    pub fn cpoints(&self) -> &[CPoint] {
        &self.cpoints
    }

    /// The transition between C-points.
    pub fn transition(&self) -> Transition {
        self.transition
    }

    /// Whether the curve wraps from the last C-point to the first (one full turn).
    pub fn closed(&self) -> bool {
        self.closed
    }

    /// The factors (s1, s2) applied to the phases so a closed curve closes (1, 1 for an open
    /// curve and whenever the phases close as they are).
    pub fn closing_scales(&self) -> [f64; 2] {
        self.scales
    }

    /// The angles [φ0, φ0 + 2π] (closed) or [φ0, φ_last] (open).
    pub fn angle_domain(&self) -> [f64; 2] {
        let first = self.spans[0].start;
        if self.closed {
            [first, first + TAU]
        } else {
            let last = &self.spans[self.spans.len() - 1];
            [first, last.start + last.width]
        }
    }

    /// The span holding φ (the later one at a C-point; the ends clamp).
    fn span_at(&self, phi: f64) -> (&Span, f64) {
        let [lo, hi] = self.angle_domain();
        let phi = if self.closed { lo + (phi - lo).rem_euclid(TAU) } else { phi.clamp(lo, hi) };
        let k = self.spans.partition_point(|s| s.start <= phi).saturating_sub(1);
        (&self.spans[k], phi)
    }

    /// r(φ) and dr/dφ (a jump of the step transition is not in the derivative).
    pub fn polar(&self, phi: f64) -> Dual {
        let (span, phi) = self.span_at(phi);
        span.radius(self.transition, phi, self.scales)
    }

    /// C-point k's angle in radians.
    fn cpoint_angle(&self, k: usize) -> f64 {
        match self.spans.get(k) {
            Some(span) => span.start,
            None => {
                let last = &self.spans[self.spans.len() - 1];
                last.start + last.width
            }
        }
    }

    /// The radius just before a C-point's angle (from the span that ends there) and at it.
    fn radii_around(&self, k: usize) -> (f64, f64) {
        let spans = &self.spans;
        let before = if k == 0 { spans.len() - 1 } else { k - 1 };
        let s = &spans[before];
        (s.radius(self.transition, s.start + s.width, self.scales).v, self.polar(self.cpoint_angle(k)).v)
    }

    /// The radial jumps |r(φₖ⁻) − r(φₖ⁺)| of a step transition at its C-points (interior ones for
    /// an open curve); zero for the continuous transitions.
    pub fn jumps(&self) -> Vec<f64> {
        if self.transition != Transition::Step {
            return Vec::new();
        }
        let interior = if self.closed { 0..self.cpoints.len() } else { 1..self.cpoints.len() - 1 };
        interior
            .map(|k| {
                let (a, b) = self.radii_around(k);
                (a - b).abs()
            })
            .collect()
    }

    /// Where the radius may not be smooth: the C-points and every break of c(ψ1) and s(ψ2)
    /// (zeros: kinks, or cusps for exponents below 1; poles), sorted, with the domain's ends
    /// first and last.
    pub fn breaks(&self) -> Vec<f64> {
        self.break_kinds().into_iter().map(|(phi, _)| phi).collect()
    }

    /// [`CPointCurve::breaks`] with the break of each term there (`[c(ψ1), s(ψ2)]`).
    pub(crate) fn break_kinds(&self) -> Vec<(f64, [Option<PairBreak>; 2])> {
        let [lo, hi] = self.angle_domain();
        let mut out = vec![(lo, [None; 2]), (hi, [None; 2])];
        let functions = self.spans[0].functions;
        let terms = [(M1, true), (M2, false)].into_iter().flat_map(|(term, first)| functions.breaks(first).iter().map(move |b| (term, *b)));
        for span in &self.spans {
            out.push((span.start, [None; 2]));
            for (term, pair_break) in terms.clone() {
                let k = term - M1;
                let offset = f64::from(pair_break.quadrant) * FRAC_PI_2;
                let psi = |phi: f64| span.phase(self.transition, phi, self.scales, term).v - offset;
                const SAMPLES: usize = 48;
                let at = |i: usize| span.start + span.width * i as f64 / SAMPLES as f64;
                for i in 0..SAMPLES {
                    let (a, b) = (at(i), at(i + 1));
                    let (pa, pb) = (psi(a), psi(b));
                    let (j0, j1) = ((pa.min(pb) / PI).ceil() as i64, (pa.max(pb) / PI).floor() as i64);
                    for j in j0..=j1 {
                        let level = j as f64 * PI;
                        if let Ok(root) = crate::math::roots::brent_root(|x| psi(x) - level, a, b, 1e-15 * hi.abs().max(1.0)) {
                            let mut kind = [None; 2];
                            kind[k] = Some(pair_break);
                            out.push((root, kind));
                        }
                    }
                }
            }
        }
        out.retain(|(x, _)| *x >= lo && *x <= hi);
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        let close = 1e-13 * hi.abs().max(1.0);
        let mut merged: Vec<(f64, [Option<PairBreak>; 2])> = Vec::with_capacity(out.len());
        for (phi, kind) in out {
            match merged.last_mut() {
                Some(last) if phi - last.0 <= close => {
                    last.1 = [last.1[0].or(kind[0]), last.1[1].or(kind[1])];
                }
                _ => merged.push((phi, kind)),
            }
        }
        merged
    }

    /// r and r′ at φ, at distances `left` and `right` from the ends of a quadrature piece whose
    /// ends are the breaks `kinds`: next to a break of a term its value is taken from the exact
    /// distance (the pair's quadrant form at ψ′·d: for cos, |sin(ψ′·d)|) rather than from ψ(φ)
    /// of a rounded φ, so cusps integrate to full precision.
    pub(crate) fn polar_near_breaks(&self, phi: f64, left: f64, right: f64, kinds: BreakPair) -> Dual {
        let (span, phi) = self.span_at(phi);
        let (d, kind, sign) = if left <= right { (left, kinds.0, 1.0) } else { (right, kinds.1, -1.0) };
        let overrides: [Option<Dual>; 2] = std::array::from_fn(|k| {
            let rate = span.phase(self.transition, phi, self.scales, M1 + k).d;
            let pair_break = kind[k].filter(|_| (rate * d).abs() < 1e-3)?;
            let terms = span.functions.at_quadrant(pair_break.quadrant, sign * rate * d);
            Some(term_of(&terms, k == 0, rate))
        });
        span.radius_with(self.transition, phi, self.scales, overrides)
    }

    /// The point r(φ)·(cos φ, sin φ).
    pub fn point_at_angle(&self, phi: f64) -> Point2<f64> {
        let r = self.polar(phi).v;
        let (s, c) = phi.sin_cos();
        Point2::new(r * c, r * s)
    }
}

impl Span {
    /// Parameter `i` at φ and its derivative.
    fn param(&self, transition: Transition, i: usize, phi: f64) -> Dual {
        let t = ((phi - self.start) / self.width).clamp(0.0, 1.0);
        let (a, b) = (self.from[i], self.to[i]);
        if transition == Transition::Hermite {
            let (h00, h10, h01, h11) =
                (2.0 * t.powi(3) - 3.0 * t * t + 1.0, t.powi(3) - 2.0 * t * t + t, -2.0 * t.powi(3) + 3.0 * t * t, t.powi(3) - t * t);
            let (d00, d10, d01, d11) = (6.0 * t * t - 6.0 * t, 3.0 * t * t - 4.0 * t + 1.0, -6.0 * t * t + 6.0 * t, 3.0 * t * t - 2.0 * t);
            let (ma, mb) = (self.slopes.0[i] * self.width, self.slopes.1[i] * self.width);
            let v = h00 * a + h10 * ma + h01 * b + h11 * mb;
            let d = (d00 * a + d10 * ma + d01 * b + d11 * mb) / self.width;
            return Dual::new(v, d);
        }
        let (w, dw, _) = transition.weight(t);
        Dual::new(a + (b - a) * w, (b - a) * dw / self.width)
    }

    /// ∫ from the span's start to t·width of m_term(u)/4 du.
    fn phase_integral(&self, transition: Transition, term: usize, t: f64) -> f64 {
        let (a, b) = (self.from[term], self.to[term]);
        let integral = if transition == Transition::Hermite {
            let (i00, i10, i01, i11) = (
                t - t.powi(3) + t.powi(4) / 2.0,
                t * t / 2.0 - 2.0 * t.powi(3) / 3.0 + t.powi(4) / 4.0,
                t.powi(3) - t.powi(4) / 2.0,
                -t.powi(3) / 3.0 + t.powi(4) / 4.0,
            );
            let (ma, mb) = (self.slopes.0[term] * self.width, self.slopes.1[term] * self.width);
            i00 * a + i10 * ma + i01 * b + i11 * mb
        } else {
            a * t + (b - a) * transition.weight(t).2
        };
        self.width * integral / 4.0
    }

    /// ψ1 (`term` = M1) or ψ2 at φ.
    fn phase(&self, transition: Transition, phi: f64, scales: [f64; 2], term: usize) -> Dual {
        let t = ((phi - self.start) / self.width).clamp(0.0, 1.0);
        let k = term - M1;
        let rate = self.param(transition, term, phi).v / 4.0;
        let gained = Dual::new(self.phase[k] + self.phase_integral(transition, term, t), rate);
        self.param(transition, 7 + k, phi) + gained * scales[k]
    }

    fn radius(&self, transition: Transition, phi: f64, scales: [f64; 2]) -> Dual {
        self.radius_with(transition, phi, scales, [None, None])
    }

    /// The radius with |c(ψ1)| and |s(ψ2)| replaced where `overrides` gives them.
    fn radius_with(&self, transition: Transition, phi: f64, scales: [f64; 2], overrides: [Option<Dual>; 2]) -> Dual {
        let p = |i| self.param(transition, i, phi);
        let (n1, n2, n3, a, b) = (p(2), p(3), p(4), p(5), p(6));
        let term = |k: usize| {
            let psi = self.phase(transition, phi, scales, M1 + k);
            term_of(&self.functions.at(psi.v), k == 0, psi.d)
        };
        let c = overrides[0].unwrap_or_else(|| term(0));
        let s = overrides[1].unwrap_or_else(|| term(1));
        ((c / a).pow(n2) + (s / b).pow(n3)).pow(Dual::constant(-1.0) / n1)
    }
}

/// The breaks at the two ends of a quadrature piece, each `[c(ψ1), s(ψ2)]`.
pub(crate) type BreakPair = ([Option<PairBreak>; 2], [Option<PairBreak>; 2]);

/// |c| (`first`) or |s| of the pair's values, with its derivative in φ (dψ/dφ = `rate`).
fn term_of(terms: &PairTerms, first: bool, rate: f64) -> Dual {
    let (v, dv) = if first { (terms.c, terms.dc) } else { (terms.s, terms.ds) };
    Dual::new(v.abs(), v.signum() * dv * rate)
}

/// dp/dφ at each C-point for the monotone cubic (Fritsch–Butland weights; zero at a local
/// extremum and at the ends of an open curve).
fn hermite_slopes(values: &[[f64; COUNT]], widths: &[f64], closed: bool) -> Vec<[f64; COUNT]> {
    let n = values.len();
    let secant = |k: usize, i: usize| (values[(k + 1) % n][i] - values[k][i]) / widths[k];
    (0..n)
        .map(|k| {
            let has_before = closed || k > 0;
            let has_after = closed || k + 1 < n;
            if !(has_before && has_after) || widths.is_empty() {
                return [0.0; COUNT];
            }
            let before = (k + widths.len() - 1) % widths.len();
            let after = k % widths.len();
            std::array::from_fn(|i| {
                let (d0, d1) = (secant(before, i), secant(after, i));
                if d0 * d1 <= 0.0 {
                    return 0.0;
                }
                let (h0, h1) = (widths[before], widths[after]);
                let (w0, w1) = (2.0 * h1 + h0, h1 + 2.0 * h0);
                (w0 + w1) / (w0 / d0 + w1 / d1)
            })
        })
        .collect()
}

/// (s1, s2) closing the phases of a closed curve.
fn closing_scales(cpoints: &[CPoint], spans: &[Span], transition: Transition) -> Result<[f64; 2], Error> {
    let symmetric = cpoints.iter().all(|c| {
        let p = &c.params;
        p.m1 == p.m2 && p.alpha == p.beta && p.a == p.b && p.n2 == p.n3 && p.functions.swaps_at_quarter()
    });
    let period = if symmetric { FRAC_PI_2 } else { PI };
    let total = |term: usize| spans.iter().map(|s| s.phase_integral(transition, term, 1.0)).sum::<f64>();
    let scale = |term: usize| -> Result<f64, Error> {
        let gained = total(term);
        if gained == 0.0 {
            return Ok(1.0);
        }
        // The nearest whole number of periods, at least one: a mean symmetry below one
        // period's worth (C-points of m = 2 and 0: mean 1, half a period) is stretched to one
        // rather than refused, so no rounding of the parameters can turn a curve invalid.
        // Halfway (to a relative 1e-6) rounds up, whatever the rounding of the C-point angles:
        // a tie broken by the last bit would let an f32 code of the curve decode to the other
        // closing scale, a different curve.
        let whole = gained.abs() / period;
        let rounded = if (whole.fract() - 0.5).abs() <= 1e-6 * whole.max(1.0) { whole.floor() + 1.0 } else { whole.round() };
        let periods = rounded.max(1.0).copysign(gained);
        // Whole periods already (to rounding) keep their exact phases.
        let s = periods * period / gained;
        Ok(if (s - 1.0).abs() < 1e-12 { 1.0 } else { s })
    };
    Ok([scale(M1)?, scale(M2)?])
}

impl Curve2 for CPointCurve {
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
    use crate::curve::Symmetry;
    use crate::measure::polygon_measures;

    fn params(m: f64, n1: f64, n2: f64, n3: f64) -> SuperformulaParams {
        SuperformulaParams::new(Symmetry::from_f64(m).unwrap(), n1, n2, n3)
    }

    fn curve(points: &[(f64, SuperformulaParams)], transition: Transition, closed: bool) -> CPointCurve {
        let cpoints = points.iter().map(|&(angle_deg, params)| CPoint { angle_deg, params }).collect();
        CPointCurve::new(cpoints, transition, closed).unwrap()
    }

    /// The seed's example: symmetry 3 at 0°, 5 at 180°.
    fn three_to_five(transition: Transition) -> CPointCurve {
        three_to_five_at(transition, 180.0)
    }

    fn three_to_five_at(transition: Transition, second: f64) -> CPointCurve {
        curve(&[(0.0, params(3.0, 2.0, 4.0, 4.0)), (second, params(5.0, 2.0, 4.0, 4.0))], transition, true)
    }

    #[test]
    fn a_halfway_mean_closes_the_same_way_after_rounding() {
        // m = 14 at 30.713…° and 4 at 105.597…°, linear: the mean symmetry is 9 (4.5 periods
        // of π) to the last bits, and the f32 rounding of the angles (a code) once flipped the
        // closing scale from 10/9 to 8/9 — a different curve whose largest radius was nearly
        // twice the original's. The CI's property test found it.
        let angles = [30.713002119534806, 105.59673304812421];
        let build = |angles: [f64; 2]| {
            curve(&[(angles[0], params(14.0, 15.256, 0.1, 15.153)), (angles[1], params(4.0, 7.97, 3.531, 0.1))], Transition::Linear, true)
        };
        let near = |c: &CPointCurve| c.closing_scales().iter().all(|s| (s - 10.0 / 9.0).abs() < 1e-9);
        assert!(near(&build(angles)), "{:?}", build(angles).closing_scales());
        for nudge in [-1e-6, -1e-9, 1e-9, 1e-6] {
            let rounded = build([angles[0] + nudge, angles[1] - nudge]);
            assert!(near(&rounded), "nudged by {nudge}°: {:?}", rounded.closing_scales());
        }
        assert!(near(&build(angles.map(|a| f64::from(a as f32)))));
    }

    /// A dense polygon of the curve (the radial segments of a step included as chords).
    fn polygon(c: &CPointCurve, count: usize) -> Vec<Point2<f64>> {
        let [lo, hi] = c.angle_domain();
        let mut points: Vec<Point2<f64>> = (0..count).map(|i| c.point_at_angle(lo + (hi - lo) * i as f64 / count as f64)).collect();
        if c.transition() == Transition::Step {
            // Both radii at every C-point, so the polygon has the radial segment.
            for k in 0..c.cpoints().len() {
                let (before, _) = c.radii_around(k);
                let phi = c.cpoints()[k].angle_deg.to_radians();
                let at = points.partition_point(|p| p.y.atan2(p.x).rem_euclid(TAU) < phi.rem_euclid(TAU) - 1e-12);
                points.insert(at, Point2::new(before * phi.cos(), before * phi.sin()));
            }
        }
        points
    }

    #[test]
    fn one_parameter_set_everywhere_is_the_superformula() {
        let sets = [
            params(5.0, 2.0, 7.0, 7.0),
            params(6.0, 1.0, 7.0, 8.0),
            {
                let mut p = params(4.0, 2.0, 2.0, 2.0);
                p.a = 2.0;
                p
            },
            params(3.0, 0.5, 0.5, 0.5),
        ];
        for p in sets {
            let plain = Superformula::new(p).unwrap();
            for transition in Transition::ALL {
                let c = curve(&[(10.0, p), (100.0, p), (250.0, p)], transition, true);
                assert_eq!(c.closing_scales(), [1.0, 1.0]);
                for i in 0..500 {
                    let phi = 0.1 + TAU * i as f64 / 500.0;
                    let (a, b) = (c.polar(phi).v, plain.radius(phi));
                    assert!((a - b).abs() <= 1e-13 * b, "{transition:?} {p:?} at {phi}: {a} vs {b}");
                }
                let (area, plain_area) = (c.area(1e-12).unwrap(), plain.area(1e-12).unwrap());
                assert!((area / plain_area - 1.0).abs() < 1e-11, "{transition:?}: {area} vs {plain_area}");
                let (perimeter, plain_perimeter) = (c.perimeter(1e-12).unwrap(), plain.perimeter(1e-12).unwrap());
                assert!((perimeter / plain_perimeter - 1.0).abs() < 1e-10, "{transition:?}: {perimeter} vs {plain_perimeter}");
            }
        }
    }

    #[test]
    fn symmetry_three_to_five_closes_as_it_is() {
        for transition in Transition::ALL {
            let c = three_to_five(transition);
            assert_eq!(c.closing_scales(), [1.0, 1.0], "{transition:?}");
            let [lo, hi] = c.angle_domain();
            let (a, b) = (c.point_at_angle(lo), c.point_at_angle(hi - 1e-9));
            if transition != Transition::Step {
                assert!((a - b).norm() < 1e-6, "{transition:?}: the curve closes continuously");
            }
        }
        // A mean symmetry that is not whole: the phase is scaled (by little) so it closes.
        let c = curve(
            &[(0.0, params(3.0, 2.0, 4.0, 4.0)), (90.0, params(6.0, 2.0, 4.0, 4.0)), (200.0, params(4.0, 2.0, 4.0, 4.0))],
            Transition::Linear,
            true,
        );
        let [s1, _] = c.closing_scales();
        assert!(s1 != 1.0 && (s1 - 1.0).abs() < 0.1, "{s1}");
        let (a, b) = (c.polar(0.0).v, c.polar(TAU - 1e-12).v);
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }

    #[test]
    fn continuity_at_the_cpoints_is_as_documented() {
        let h = 1e-6;
        for transition in Transition::ALL {
            // Symmetry and exponents change; at 100° the phase is not at a symmetric point of
            // the lobes, so kinks would show.
            let c = curve(&[(0.0, params(3.0, 2.0, 4.0, 4.0)), (100.0, params(5.0, 2.0, 6.0, 6.0))], transition, true);
            // (The wrap at 0° sits at a symmetric point of the lobes: no kink to see there.)
            for phi in [100f64.to_radians()] {
                let (left, right) = (c.polar(phi - h), c.polar(phi + h));
                let jump = (left.v - right.v).abs();
                if transition == Transition::Step {
                    assert!(jump > 1e-3, "a step of the exponents jumps");
                    continue;
                }
                assert!(jump < 1e-4, "{transition:?}: C⁰ at {phi}: {jump}");
                // One-sided derivatives: the dual derivative just either side.
                let (dl, dr) = (c.polar(phi - 1e-9).d, c.polar(phi + 1e-9).d);
                let kink = (dl - dr).abs();
                if transition == Transition::Linear {
                    assert!(kink > 1e-2, "linear: a kink at {phi} ({dl} vs {dr})");
                } else {
                    assert!(kink < 1e-6, "{transition:?}: C¹ at {phi} ({dl} vs {dr})");
                }
                // The dual derivative is the derivative (central differences off the C-point).
                let x = phi + 0.05;
                let numeric = (c.polar(x + h).v - c.polar(x - h).v) / (2.0 * h);
                assert!((c.polar(x).d - numeric).abs() < 1e-6 * (1.0 + numeric.abs()), "{transition:?}");
            }
        }
        // With m alone moving, even a linear transition is C¹: m enters through its integral.
        let c = three_to_five_at(Transition::Linear, 100.0);
        let phi = 100f64.to_radians();
        assert!((c.polar(phi - 1e-4).d - c.polar(phi + 1e-4).d).abs() < 1e-2);
    }

    #[test]
    fn a_step_of_the_exponents_jumps_radially() {
        let c = curve(&[(0.0, params(4.0, 2.0, 2.0, 2.0)), (45.0, params(4.0, 0.5, 1.0, 1.0))], Transition::Step, true);
        let jumps = c.jumps();
        assert_eq!(jumps.len(), 2);
        let (before, after) = c.radii_around(1);
        // The circle (r = 1) meets the diamond |x| + |y| = 1 / 2 on the diagonal (r = 1/2).
        assert!((before - 1.0).abs() < 1e-12 && (after - 0.5).abs() < 1e-12, "{before} {after}");
        assert_eq!(jumps[1], (before - after).abs());
    }

    #[test]
    fn measures_match_a_dense_polygon() {
        let square = {
            let mut p = params(4.0, 100.0, 100.0, 100.0);
            p.a = 1.0;
            p
        };
        let star = params(5.0, 0.4, 1.7, 1.7);
        let mut with_phase = params(6.0, 1.0, 7.0, 8.0);
        with_phase.alpha = 0.3;
        with_phase.beta = 0.3;
        let cases = [
            curve(&[(0.0, square), (180.0, star)], Transition::Smoothstep, true),
            curve(&[(0.0, square), (120.0, star), (240.0, with_phase)], Transition::Hermite, true),
            curve(&[(30.0, params(3.0, 2.0, 4.0, 4.0)), (200.0, params(5.0, 2.0, 4.0, 4.0))], Transition::Step, true),
            three_to_five(Transition::Cosine),
            three_to_five(Transition::Linear),
        ];
        for c in &cases {
            let reference = polygon_measures(&polygon(c, 400_000)).unwrap();
            let m = c.moments(1e-11).unwrap();
            let perimeter = c.perimeter(1e-11).unwrap();
            assert!((m.area / reference.area - 1.0).abs() < 1e-6, "{:?}: area {} vs {}", c.transition(), m.area, reference.area);
            assert!(
                (perimeter / reference.perimeter - 1.0).abs() < 1e-5,
                "{:?}: perimeter {perimeter} vs {}",
                c.transition(),
                reference.perimeter
            );
            assert!((m.centroid - Point2::from(reference.centroid)).norm() < 1e-6 * m.area.sqrt(), "{:?}", c.transition());
            assert!((m.ix / reference.ix - 1.0).abs() < 1e-5 && (m.iy / reference.iy - 1.0).abs() < 1e-5, "{:?}", c.transition());
        }
    }

    #[test]
    fn function_pairs_hold_across_the_cpoints() {
        let with = |mut p: SuperformulaParams, functions: FunctionPair| {
            p.functions = functions;
            p
        };
        for functions in [FunctionPair::CotTan, FunctionPair::Jacobi { modulus: 0.8 }, FunctionPair::Supercircle { n: 0.7 }] {
            // One parameter set everywhere is that superformula, with the pair.
            let p = with(params(6.0, 1.5, 3.0, 3.0), functions);
            let plain = Superformula::new(p).unwrap();
            let c = curve(&[(10.0, p), (200.0, p)], Transition::Hermite, true);
            for i in 0..300 {
                let phi = 0.1 + TAU * i as f64 / 300.0;
                let (a, b) = (c.polar(phi).v, plain.radius(phi));
                assert!((a - b).abs() <= 1e-13 * (1.0 + b), "{functions:?} at {phi}: {a} vs {b}");
            }
            let (area, plain_area) = (c.area(1e-12).unwrap(), plain.area(1e-12).unwrap());
            assert!((area / plain_area - 1.0).abs() < 1e-11, "{functions:?}: {area} vs {plain_area}");
            // The symmetry changing from 4 to 8 with the pair: measures as a dense polygon's.
            let changing = curve(
                &[(0.0, with(params(4.0, 2.0, 2.0, 2.0), functions)), (180.0, with(params(8.0, 2.0, 3.0, 3.0), functions))],
                Transition::Smoothstep,
                true,
            );
            let reference = polygon_measures(&polygon(&changing, 400_000)).unwrap();
            let area = changing.area(1e-11).unwrap();
            assert!((area / reference.area - 1.0).abs() < 1e-6, "{functions:?}: area {area} vs {}", reference.area);
        }
        // One pair for the whole curve, and a periodic one.
        let cot = with(params(4.0, 1.0, 1.0, 1.0), FunctionPair::CotTan);
        let mixed = CPointCurve::new(
            vec![CPoint { angle_deg: 0.0, params: cot }, CPoint { angle_deg: 90.0, params: params(4.0, 1.0, 1.0, 1.0) }],
            Transition::Linear,
            true,
        );
        assert!(mixed.unwrap_err().to_string().contains("function pair"));
    }

    #[test]
    fn open_curves_and_bad_input() {
        let c = curve(&[(0.0, params(4.0, 2.0, 2.0, 2.0)), (90.0, params(8.0, 2.0, 2.0, 2.0))], Transition::Linear, false);
        assert_eq!(c.angle_domain(), [0.0, FRAC_PI_2]);
        assert!(!c.is_closed() && c.area(1e-10).unwrap() > 0.0);
        let p = params(4.0, 2.0, 2.0, 2.0);
        let make = |points: Vec<(f64, SuperformulaParams)>, closed: bool| {
            CPointCurve::new(
                points.into_iter().map(|(angle_deg, params)| CPoint { angle_deg, params }).collect(),
                Transition::Linear,
                closed,
            )
        };
        assert!(make(vec![(10.0, p), (5.0, p)], true).is_err(), "angles must increase");
        assert!(make(vec![(0.0, p), (360.0, p)], true).is_err(), "within one turn");
        assert!(make(vec![(0.0, p)], false).is_err(), "an open curve needs two");
        assert!(make(vec![], true).is_err());
        assert!(make(vec![(0.0, p), (90.0, params(4.0, -2.0, 2.0, 2.0))], true).is_err(), "n1 changes sign");
        let mut spiral = p;
        spiral.modulation = Modulation::Archimedean { growth: 1.0 };
        assert!(make(vec![(0.0, spiral)], true).is_err());
        assert!(make(vec![(0.0, params(4.0, 2.0, -1.0, 2.0))], true).is_err(), "each C-point is validated");
        assert!(make(vec![(f64::NAN, p)], true).is_err());
    }
}
