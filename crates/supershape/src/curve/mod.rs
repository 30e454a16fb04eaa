//! Planar curves: superellipses and superformulas.

mod cpoints;
mod function_pair;
mod polar_curve;
pub(crate) mod superellipse;
mod superformula;

pub use cpoints::{CPoint, CPointCurve, Transition};
pub use function_pair::{FunctionPair, PairBreak, PairTerms, Polynomial};
pub use polar_curve::PolarCurve;
pub use superellipse::{supercos, supersin, CurveSample, Superellipse};
pub use superformula::{Modulation, PolarSample, Superformula, SuperformulaParams, Symmetry};

use nalgebra::{Point2, Vector2};

/// A planar curve with a well-conditioned parametrisation `t ∈ domain()`.
///
/// "Well-conditioned" means that equal steps in `t` never squeeze a finite stretch of curve into
/// a vanishing parameter interval (as the angle parametrisation of a superellipse with a large
/// exponent does), so resampling by arc length on a fine grid in `t` is accurate.
pub trait Curve2 {
    /// The parameter interval `[t0, t1]`.
    fn domain(&self) -> [f64; 2];
    /// Whether `point(t0) == point(t1)`.
    fn is_closed(&self) -> bool;
    /// The point at parameter `t`.
    fn point(&self, t: f64) -> Point2<f64>;

    /// `count` parameters spread along the curve by arc length, with extra density (at most
    /// 4×) where it turns: spacing ∝ 1 / (1 + min(κ·R, 3)), where κ is the curvature and `R` the
    /// radius of a circle of the same length. The ends of the domain are included for an open
    /// curve; a closed curve gets `count` parameters starting at `t0` (the end is implied).
    ///
    /// Computed on a polyline of `max(64·count, 8192)` points (uniform in `t`), inverted
    /// piecewise linearly.
    fn even_parameters(&self, count: usize) -> Vec<f64> {
        let [t0, t1] = self.domain();
        even_parameters(|t| self.point(t), t0, t1, count, self.is_closed())
    }
}

/// See [`Curve2::even_parameters`]; `point` is evaluated on a fine uniform grid of `[t0, t1]`.
pub fn even_parameters(point: impl Fn(f64) -> Point2<f64>, t0: f64, t1: f64, count: usize, closed: bool) -> Vec<f64> {
    let count = count.max(2);
    ArcLengthTable::new(point, t0, t1, (64 * count).max(8192), closed, 3.0).parameters(count)
}

/// Cumulative (weighted) arc length of a curve on a fine uniform grid of its parameter, for
/// placing any number of points along it by inverting the table.
pub struct ArcLengthTable {
    ts: Vec<f64>,
    cumulative: Vec<f64>,
    closed: bool,
}

impl ArcLengthTable {
    /// Tabulates `point` at `fine + 1` parameters in [t0, t1]. Each segment counts its chord
    /// length times (1 + min(κR, `corner_weight`)) — `corner_weight = 0` is pure arc length.
    pub fn new(point: impl Fn(f64) -> Point2<f64>, t0: f64, t1: f64, fine: usize, closed: bool, corner_weight: f64) -> Self {
        let fine = fine.max(2);
        let ts: Vec<f64> = (0..=fine).map(|i| t0 + (t1 - t0) * i as f64 / fine as f64).collect();
        let pts: Vec<Point2<f64>> = ts.iter().map(|&t| point(t)).collect();
        let chords: Vec<f64> = pts.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
        let length: f64 = chords.iter().sum();
        let mut cumulative = Vec::with_capacity(fine + 1);
        cumulative.push(0.0);
        if !(length.is_finite() && length > 0.0) {
            // Degenerate curve: fall back to uniform parameters.
            cumulative.extend((1..=fine).map(|i| i as f64));
            return ArcLengthTable { ts, cumulative, closed };
        }
        let reference_radius = length / std::f64::consts::TAU;
        let dirs: Vec<Option<Vector2<f64>>> = (0..fine).map(|i| (chords[i] > 0.0).then(|| (pts[i + 1] - pts[i]) / chords[i])).collect();
        // Turning angle at vertex i, between segments i−1 and i.
        let turn_at = |i: usize| -> f64 {
            let (prev, next) = match i {
                0 if closed => (dirs[fine - 1], dirs[0]),
                0 => return 0.0,
                i if i == fine => return 0.0,
                i => (dirs[i - 1], dirs[i]),
            };
            match (prev, next) {
                (Some(p), Some(n)) => p.perp(&n).atan2(p.dot(&n)).abs(),
                _ => 0.0,
            }
        };
        let turns: Vec<f64> = if corner_weight > 0.0 { (0..=fine).map(turn_at).collect() } else { vec![0.0; fine + 1] };
        let mut acc = 0.0;
        for i in 0..fine {
            let chord = chords[i];
            let turn = 0.5 * (turns[i] + turns[i + 1]);
            let densify = if chord > 0.0 { (turn * reference_radius / chord).min(corner_weight) } else { 0.0 };
            acc += chord * (1.0 + densify);
            cumulative.push(acc);
        }
        ArcLengthTable { ts, cumulative, closed }
    }

    /// Total (weighted) length.
    pub fn length(&self) -> f64 {
        *self.cumulative.last().expect("at least two entries")
    }

    /// `count` parameters at equal (weighted) length: for a closed curve starting at t0 with
    /// the end implied, for an open one including both ends.
    pub fn parameters(&self, count: usize) -> Vec<f64> {
        let count = count.max(if self.closed { 1 } else { 2 });
        let slots = if self.closed { count } else { count - 1 };
        let total = self.length();
        let fine = self.ts.len() - 1;
        let mut out = Vec::with_capacity(count);
        let mut j = 0;
        for k in 0..count {
            let target = total * k as f64 / slots as f64;
            while j + 1 < fine && self.cumulative[j + 1] < target {
                j += 1;
            }
            let span = self.cumulative[j + 1] - self.cumulative[j];
            let frac = if span > 0.0 { ((target - self.cumulative[j]) / span).clamp(0.0, 1.0) } else { 0.0 };
            out.push(self.ts[j] + frac * (self.ts[j + 1] - self.ts[j]));
        }
        out[0] = self.ts[0];
        if !self.closed {
            out[count - 1] = self.ts[fine];
        }
        out
    }
}
