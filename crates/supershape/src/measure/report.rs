//! [`report`]: every measure of one shape as a list of named values, in display order, under the
//! The measure-JSON keys of ARCHITECTURE.md §5 (`area`, `perimeter`, `volume`, `surface_area`, `inertia`, `Ix`,
//! `Iy`, `J`, `pi_n`, `compactness`, …). The CLI's `measure` and the explorer both print it.

use crate::curve::{CPointCurve, Superellipse, Superformula};
use crate::solid::Solid;
use crate::spec::ShapeKind;
use crate::{Error, Shape};
use nalgebra::Matrix3;
use serde::ser::{Serialize, SerializeMap, Serializer};

/// One measured value.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum MeasureValue {
    /// A real number.
    Number(f64),
    /// A yes/no property (e.g. whether a curve closes).
    Flag(bool),
    /// A word (the shape kind).
    Text(&'static str),
    /// A point or vector.
    Vector(Vec<f64>),
    /// A 3×3 tensor as rows.
    Matrix([[f64; 3]; 3]),
}

/// Named measures in display order; serialises as one flat JSON object.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeasureReport(pub Vec<(&'static str, MeasureValue)>);

impl MeasureReport {
    fn push(&mut self, key: &'static str, value: MeasureValue) {
        self.0.push((key, value));
    }

    fn number(&mut self, key: &'static str, value: f64) {
        self.push(key, MeasureValue::Number(value));
    }

    /// The value under `key`.
    pub fn get(&self, key: &str) -> Option<&MeasureValue> {
        self.0.iter().find(|(k, _)| *k == key).map(|(_, v)| v)
    }
}

impl Serialize for MeasureReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

/// Area, perimeter, second moments about the centre (`Ix` = ∫∫y² dA, `Iy` = ∫∫x² dA, `J`),
/// compactness = area / perimeter and, for equal exponents, π_n. `rel_tol` bounds the perimeter
/// quadrature.
pub fn superellipse_report(e: &Superellipse, rel_tol: f64) -> Result<MeasureReport, Error> {
    let mut r = MeasureReport::default();
    r.push("kind", MeasureValue::Text(ShapeKind::Superellipse.name()));
    let perimeter = e.perimeter(rel_tol)?;
    let (ix, iy, j) = e.second_moments();
    r.number("area", e.area());
    r.number("perimeter", perimeter);
    r.number("Ix", ix);
    r.number("Iy", iy);
    r.number("J", j);
    r.number("compactness", e.area() / perimeter);
    if e.nx() == e.ny() {
        r.number("pi_n", super::pi_n(e.nx())?);
    }
    Ok(r)
}

/// Turns, closure, area, perimeter, centroid, second moments about the origin and compactness
/// of a superformula curve (quadratures to `rel_tol`).
pub fn superformula_report(s: &Superformula, rel_tol: f64) -> Result<MeasureReport, Error> {
    let mut r = MeasureReport::default();
    r.push("kind", MeasureValue::Text(ShapeKind::Superformula.name()));
    let m = s.moments(rel_tol)?;
    let perimeter = s.perimeter(rel_tol)?;
    r.number("turns", s.turns());
    r.push("closed", MeasureValue::Flag(s.closes()));
    push_region(&mut r, &m, perimeter);
    Ok(r)
}

/// Area, perimeter, centroid, centroidal second moments and compactness of a polar curve.
fn push_region(r: &mut MeasureReport, m: &super::SuperformulaMoments, perimeter: f64) {
    r.number("area", m.area);
    r.number("perimeter", perimeter);
    r.push("centroid", MeasureValue::Vector(vec![m.centroid.x, m.centroid.y]));
    r.number("Ix", m.ix);
    r.number("Iy", m.iy);
    r.number("Ixy", m.ixy);
    r.number("J", m.j);
    r.number("compactness", m.area / perimeter);
}

/// Closure, area, perimeter (radial joins of a step transition included), centroid, centroidal
/// second moments and compactness of a C-point curve (quadratures to `rel_tol`).
pub fn cpoints_report(c: &CPointCurve, rel_tol: f64) -> Result<MeasureReport, Error> {
    let mut r = MeasureReport::default();
    r.push("kind", MeasureValue::Text(ShapeKind::CPoints.name()));
    let m = c.moments(rel_tol)?;
    let perimeter = c.perimeter(rel_tol)?;
    r.push("closed", MeasureValue::Flag(c.closed()));
    r.push("closing_scales", MeasureValue::Vector(c.closing_scales().to_vec()));
    push_region(&mut r, &m, perimeter);
    Ok(r)
}

/// Volume of any solid; for a superellipsoid also surface area, centroid and the unit-density
/// inertia tensor about the centroid in world axes (quadratures to `rel_tol`).
pub fn solid_report(solid: &Solid, rel_tol: f64) -> Result<MeasureReport, Error> {
    let mut r = MeasureReport::default();
    r.push("kind", MeasureValue::Text(solid.kind()));
    match solid {
        Solid::Superellipsoid(s) => {
            r.number("volume", s.volume());
            r.number("surface_area", s.surface_area(rel_tol)?);
            r.push("centroid", MeasureValue::Vector(s.pose().translation.vector.as_slice().to_vec()));
            r.push("inertia", MeasureValue::Matrix(rows(&s.inertia())));
        }
        Solid::Deformed(s) => {
            r.number("volume", s.volume());
            r.number("surface_area", s.surface_area(rel_tol)?);
            r.push("centroid", MeasureValue::Vector(s.centroid(rel_tol)?.coords.as_slice().to_vec()));
            r.push("inertia", MeasureValue::Matrix(rows(&s.inertia(rel_tol)?)));
        }
        Solid::Supertoroid(s) => r.number("volume", s.volume()),
        Solid::Supershape3d(s) => r.number("volume", s.volume(rel_tol)?),
        Solid::Sweep(s) => r.number("volume", s.volume(rel_tol)?),
    }
    r.number("tolerance", rel_tol);
    Ok(r)
}

/// The report of any of the five shape kinds.
pub fn report(shape: &Shape, rel_tol: f64) -> Result<MeasureReport, Error> {
    match shape {
        Shape::Superellipse(e) => superellipse_report(e, rel_tol),
        Shape::Superformula(f) => superformula_report(f, rel_tol),
        Shape::CPoints(c) => cpoints_report(c, rel_tol),
        _ => solid_report(&shape.solid().expect("a 3D kind"), rel_tol),
    }
}
