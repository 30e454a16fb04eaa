//! Sweeps: a superformula cross-section carried along a line or a helix, its parameters
//! interpolated from start to end (Gielis' generalised cylinders and helices).

use super::{check_pose, Pose};
use crate::curve::{CPoint, CPointCurve, PolarCurve, Superformula, SuperformulaParams};
use crate::{check_range, Error};
use nalgebra::{Point2, Point3};
use std::f64::consts::TAU;

/// The path a sweep follows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SweepPath {
    /// Straight along +z from z = 0 to `length`; cross-section in the xy plane.
    Line {
        /// Length (> 0).
        length: f64,
    },
    /// A helix about z: the cross-section lies in the meridian plane (x: radial, y: along z)
    /// at angle ψ ∈ [0, 2π·turns], its centre at radius `radius + growth·ψ/2π` and height
    /// `pitch·ψ/2π`.
    Helix {
        /// Radius of the centre line at ψ = 0.
        radius: f64,
        /// Rise per turn.
        pitch: f64,
        /// Number of turns (> 0).
        turns: f64,
        /// Radius increase per turn (≥ 0 keeps turns from crossing each other inward).
        growth: f64,
    },
}

/// A cross-section swept along a path: at path fraction t ∈ [0, 1] the cross-section has the
/// parameters n1, n2, n3, a, b, α, β and the size `scale` linearly interpolated from `start` to
/// `end` (m cannot change: a non-integer intermediate m would not close). The cross-sections
/// are superformulas or closed C-point curves; two C-point curves interpolate C-point by
/// C-point (angles too), so they need as many C-points, the same transition and the same m at
/// each. Both ends are capped with flat faces, so the solid is closed.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    start: PolarCurve,
    end: PolarCurve,
    scale: [f64; 2],
    path: SweepPath,
    pose: Pose,
}

impl Sweep {
    /// A sweep of the cross-section `start` (scaled by `scale[0]`) into `end` (scaled by
    /// `scale[1]`) along `path`. Rejected: cross-sections that do not close in one turn, have
    /// poles (cot/tan: the tube would pinch) or whose m differ; a helix whose tube crosses the axis (radius ≤ largest x-extent) or whose turns
    /// overlap (pitch ≤ height of the cross-section); both checked on 4096-point samplings.
    pub fn new(start: impl Into<PolarCurve>, end: impl Into<PolarCurve>, scale: [f64; 2], path: SweepPath) -> Result<Self, Error> {
        let (start, end) = (start.into(), end.into());
        start.check_factor("start")?;
        end.check_factor("end")?;
        if start.functions() != end.functions() {
            return Err(Error::invalid(
                "functions",
                end.functions().name(),
                "start and end cross-sections must use the same function pair",
            ));
        }
        let same_m = |ps: &SuperformulaParams, pe: &SuperformulaParams| ps.m1 == pe.m1 && ps.m2 == pe.m2;
        match (&start, &end) {
            (PolarCurve::Formula(a), PolarCurve::Formula(b)) if !same_m(a.params(), b.params()) => {
                let (ps, pe) = (a.params(), b.params());
                return Err(Error::invalid("m", format!("{} → {}", ps.m1, pe.m1), "start and end cross-sections must have the same m"));
            }
            (PolarCurve::Formula(_), PolarCurve::Formula(_)) => {}
            (PolarCurve::CPoints(a), PolarCurve::CPoints(b)) => {
                let matched = a.cpoints().len() == b.cpoints().len()
                    && a.transition() == b.transition()
                    && a.cpoints().iter().zip(b.cpoints()).all(|(p, q)| same_m(&p.params, &q.params));
                if !matched {
                    return Err(Error::invalid(
                        "end",
                        format!("{} C-points", b.cpoints().len()),
                        "a C-point end section needs the start's number of C-points, its transition and the same m at each C-point",
                    ));
                }
            }
            _ => {
                return Err(Error::invalid(
                    "end",
                    "another kind",
                    "start and end cross-sections must both be superformulas or both C-point curves",
                ))
            }
        }
        for s in scale {
            check_range("scale", s, 0.0, 1e12, true)?;
        }
        let sweep = Sweep { start, end, scale, path, pose: Pose::identity() };
        // Extents over 17 cross-sections along the path.
        let (mut max_r, mut min_r) = (0.0f64, f64::INFINITY);
        for k in 0..=16 {
            let (section, s) = sweep.cross_section(k as f64 / 16.0)?;
            let (lo, hi) = section.extent();
            min_r = min_r.min(lo * s);
            max_r = max_r.max(hi * s);
        }
        if !(min_r > 0.0 && max_r.is_finite()) {
            return Err(Error::invalid("cross-section", min_r, "the radius must stay positive and finite along the path"));
        }
        match path {
            SweepPath::Line { length } => {
                check_range("length", length, 0.0, 1e12, true)?;
            }
            SweepPath::Helix { radius, pitch, turns, growth } => {
                check_range("turns", turns, 0.0, 1000.0, true)?;
                check_range("growth", growth, 0.0, 1e12, false)?;
                check_range("pitch", pitch, 0.0, 1e12, false)?;
                check_range("radius", radius, max_r, 1e12, true)
                    .map_err(|_| Error::invalid("radius", radius, format!("must exceed the cross-section's largest radius {max_r:.6}")))?;
                if turns > 1.0 && pitch <= 2.0 * max_r {
                    return Err(Error::invalid(
                        "pitch",
                        pitch,
                        format!("successive turns overlap: need pitch > {:.6} (the cross-section's height)", 2.0 * max_r),
                    ));
                }
            }
        }
        Ok(sweep)
    }

    /// The same sweep placed by `pose`.
    pub fn with_pose(mut self, pose: Pose) -> Result<Self, Error> {
        check_pose(&pose)?;
        self.pose = pose;
        Ok(self)
    }

    /// The path.
    pub fn path(&self) -> SweepPath {
        self.path
    }
    /// World-from-shape pose.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }
    /// The cross-section at the start.
    pub fn start(&self) -> &PolarCurve {
        &self.start
    }
    /// The cross-section at the end.
    pub fn end(&self) -> &PolarCurve {
        &self.end
    }
    /// Cross-section sizes at start and end.
    pub fn scale(&self) -> [f64; 2] {
        self.scale
    }

    /// The cross-section at path fraction `t ∈ [0, 1]` and its size factor.
    pub fn cross_section(&self, t: f64) -> Result<(PolarCurve, f64), Error> {
        let size = self.scale[0] + (self.scale[1] - self.scale[0]) * t;
        if self.end == self.start {
            return Ok((self.start.clone(), size));
        }
        let section = match (&self.start, &self.end) {
            (PolarCurve::Formula(a), PolarCurve::Formula(b)) => Superformula::new(lerp_params(a.params(), b.params(), t))?.into(),
            (PolarCurve::CPoints(a), PolarCurve::CPoints(b)) => {
                let cpoints = a
                    .cpoints()
                    .iter()
                    .zip(b.cpoints())
                    .map(|(p, q)| CPoint {
                        angle_deg: p.angle_deg + (q.angle_deg - p.angle_deg) * t,
                        params: lerp_params(&p.params, &q.params, t),
                    })
                    .collect();
                CPointCurve::new(cpoints, a.transition(), true)?.into()
            }
            _ => unreachable!("both ends are of one kind (checked by Sweep::new)"),
        };
        Ok((section, size))
    }

    /// The centre of the cross-section at path fraction t, shape frame.
    pub fn centre(&self, t: f64) -> Point3<f64> {
        self.place(t, Point2::origin())
    }

    /// Places a cross-section point `q` (already scaled) at path fraction t, shape frame.
    pub(crate) fn place(&self, t: f64, q: Point2<f64>) -> Point3<f64> {
        match self.path {
            SweepPath::Line { length } => Point3::new(q.x, q.y, length * t),
            SweepPath::Helix { radius, pitch, turns, growth } => {
                let psi = TAU * turns * t;
                let ring = radius + growth * turns * t + q.x;
                let (s, c) = psi.sin_cos();
                Point3::new(ring * c, ring * s, pitch * turns * t + q.y)
            }
        }
    }

    /// The surface point at path fraction t ∈ [0, 1] and cross-section angle θ, world frame.
    pub fn point(&self, t: f64, theta: f64) -> Result<Point3<f64>, Error> {
        let (section, s) = self.cross_section(t)?;
        Ok(self.pose * self.place(t, section.point_at_angle(theta) * s))
    }
}

/// The parameters n1, n2, n3, a, b, α, β moved linearly from `ps` (t = 0) to `pe` (t = 1); m
/// and the function pair stay `ps`'s.
fn lerp_params(ps: &SuperformulaParams, pe: &SuperformulaParams, t: f64) -> SuperformulaParams {
    let lerp = |a: f64, b: f64| a + (b - a) * t;
    SuperformulaParams {
        n1: lerp(ps.n1, pe.n1),
        n2: lerp(ps.n2, pe.n2),
        n3: lerp(ps.n3, pe.n3),
        a: lerp(ps.a, pe.a),
        b: lerp(ps.b, pe.b),
        alpha: lerp(ps.alpha, pe.alpha),
        beta: lerp(ps.beta, pe.beta),
        ..*ps
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation() {
        let c = Superformula::simple(4.0, 2.0, 2.0, 2.0).unwrap();
        let star = Superformula::simple(5.0, 2.0, 7.0, 7.0).unwrap();
        assert!(Sweep::new(c, star, [1.0, 1.0], SweepPath::Line { length: 2.0 }).is_err()); // m differs
        assert!(Sweep::new(c, c, [0.3, 0.3], SweepPath::Helix { radius: 0.2, pitch: 1.0, turns: 2.0, growth: 0.0 }).is_err());
        assert!(Sweep::new(c, c, [0.3, 0.3], SweepPath::Helix { radius: 1.0, pitch: 0.5, turns: 2.0, growth: 0.0 }).is_err());
        let h = Sweep::new(c, c, [0.3, 0.2], SweepPath::Helix { radius: 1.0, pitch: 1.0, turns: 2.0, growth: 0.0 }).unwrap();
        let p = h.point(0.5, 0.0).unwrap();
        assert!((p - Point3::new(1.0 + 0.25, 0.0, 1.0)).norm() < 1e-12);
    }
}
