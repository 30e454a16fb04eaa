//! Planar curves: superellipses and superformulas.

pub(crate) mod superellipse;
mod superformula;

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
pub fn even_parameters(
    point: impl Fn(f64) -> Point2<f64>,
    t0: f64,
    t1: f64,
    count: usize,
    closed: bool,
) -> Vec<f64> {
    let count = count.max(2);
    let fine = (64 * count).max(8192);
    let ts: Vec<f64> = (0..=fine)
        .map(|i| t0 + (t1 - t0) * i as f64 / fine as f64)
        .collect();
    let pts: Vec<Point2<f64>> = ts.iter().map(|&t| point(t)).collect();
    let chords: Vec<f64> = pts.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let length: f64 = chords.iter().sum();
    if !(length.is_finite() && length > 0.0) {
        return (0..count)
            .map(|i| t0 + (t1 - t0) * i as f64 / (count - usize::from(!closed)) as f64)
            .collect();
    }
    let reference_radius = length / std::f64::consts::TAU;
    // Turning angle at each fine vertex, split evenly between its two segments.
    let direction = |i: usize| -> Option<Vector2<f64>> {
        let d = pts[i + 1] - pts[i];
        (d.norm() > 0.0).then(|| d.normalize())
    };
    let dirs: Vec<Option<Vector2<f64>>> = (0..fine).map(direction).collect();
    let turn_at = |i: usize| -> f64 {
        // vertex i between segment i-1 and i
        let (prev, next) = if i == 0 {
            if !closed {
                return 0.0;
            }
            (dirs[fine - 1], dirs[0])
        } else if i == fine {
            return 0.0;
        } else {
            (dirs[i - 1], dirs[i])
        };
        match (prev, next) {
            (Some(p), Some(n)) => p.perp(&n).atan2(p.dot(&n)).abs(),
            _ => 0.0,
        }
    };
    let turns: Vec<f64> = (0..=fine).map(turn_at).collect();
    let mut cumulative = Vec::with_capacity(fine + 1);
    cumulative.push(0.0);
    let mut acc = 0.0;
    for i in 0..fine {
        let chord = chords[i];
        let turn = 0.5 * (turns[i] + turns[i + 1]);
        let densify = if chord > 0.0 {
            (turn * reference_radius / chord).min(3.0)
        } else {
            0.0
        };
        acc += chord * (1.0 + densify);
        cumulative.push(acc);
    }
    let slots = if closed { count } else { count - 1 };
    let mut out = Vec::with_capacity(count);
    let mut j = 0;
    for k in 0..count {
        let target = acc * k as f64 / slots as f64;
        while j + 1 < fine && cumulative[j + 1] < target {
            j += 1;
        }
        let span = cumulative[j + 1] - cumulative[j];
        let frac = if span > 0.0 {
            ((target - cumulative[j]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(ts[j] + frac * (ts[j + 1] - ts[j]));
    }
    if !closed {
        out[count - 1] = t1;
    }
    out[0] = t0;
    out
}
