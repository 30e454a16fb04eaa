//! The `measure` reports: a flat list of named values (DESIGN §2 measure JSON keys).

use crate::shapes::Given;
use anyhow::Result;
use nalgebra::Matrix3;
use serde_json::{json, Map, Value};
use supershape::measure;
use supershape::solid::Solid;
use supershape::{Shape, Superellipse, Superformula};

/// Named measures in display order.
#[derive(Default, Debug)]
pub struct Report(pub Vec<(&'static str, Value)>);

impl Report {
    fn push(&mut self, key: &'static str, value: impl Into<Value>) {
        self.0.push((key, value.into()));
    }

    /// The flat JSON object.
    pub fn to_json(&self) -> Value {
        Value::Object(self.0.iter().map(|(k, v)| (k.to_string(), v.clone())).collect::<Map<_, _>>())
    }

    /// An aligned two-column table.
    pub fn to_table(&self) -> String {
        let mut out = String::new();
        for (k, v) in &self.0 {
            match v {
                Value::Array(rows) if rows.iter().all(Value::is_array) => {
                    for (i, row) in rows.iter().enumerate() {
                        let cells: Vec<String> = row.as_array().into_iter().flatten().map(|c| format!("{:>22}", fmt(c))).collect();
                        out += &format!("{:<16}{}\n", if i == 0 { *k } else { "" }, cells.join(" "));
                    }
                }
                _ => out += &format!("{:<16}{}\n", k, fmt(v)),
            }
        }
        out
    }
}

fn fmt(v: &Value) -> String {
    match v {
        Value::Number(n) => n.as_f64().map_or(n.to_string(), |x| format!("{x}")),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn matrix(m: &Matrix3<f64>) -> Value {
    json!((0..3).map(|i| (0..3).map(|j| m[(i, j)]).collect::<Vec<_>>()).collect::<Vec<_>>())
}

pub fn superellipse_report(e: &Superellipse, tol: f64) -> Result<Report> {
    let mut r = Report::default();
    r.push("kind", "superellipse");
    let perimeter = e.perimeter(tol)?;
    let (ix, iy, j) = e.second_moments();
    r.push("area", e.area());
    r.push("perimeter", perimeter);
    r.push("Ix", ix);
    r.push("Iy", iy);
    r.push("J", j);
    r.push("compactness", e.area() / perimeter);
    if e.nx() == e.ny() {
        r.push("pi_n", measure::pi_n(e.nx())?);
    }
    Ok(r)
}

pub fn superformula_report(s: &Superformula, tol: f64) -> Result<Report> {
    let mut r = Report::default();
    r.push("kind", "superformula");
    let m = s.moments(tol)?;
    let perimeter = s.perimeter(tol)?;
    r.push("turns", s.turns());
    r.push("closed", s.closes());
    r.push("area", m.area);
    r.push("perimeter", perimeter);
    r.push("centroid", json!([m.centroid.x, m.centroid.y]));
    r.push("Ix", m.ix);
    r.push("Iy", m.iy);
    r.push("Ixy", m.ixy);
    r.push("J", m.j);
    r.push("compactness", m.area / perimeter);
    Ok(r)
}

pub fn solid_report(solid: &Solid, tol: f64) -> Result<Report> {
    let mut r = Report::default();
    r.push("kind", solid.kind());
    match solid {
        Solid::Superellipsoid(s) => {
            r.push("volume", s.volume());
            r.push("surface_area", s.surface_area(tol)?);
            r.push("centroid", json!(s.pose().translation.vector.as_slice()));
            r.push("inertia", matrix(&s.inertia()));
        }
        Solid::Supertoroid(s) => r.push("volume", s.volume()),
        Solid::Supershape3d(s) => r.push("volume", s.volume(tol)?),
        Solid::Sweep(s) => r.push("volume", s.volume(tol)?),
    }
    r.push("tolerance", tol);
    Ok(r)
}

pub fn report(shape: &Given, tol: f64) -> Result<Report> {
    match shape {
        Given::Curve(Shape::Superellipse(e)) => superellipse_report(e, tol),
        Given::Curve(Shape::Superformula(f)) => superformula_report(f, tol),
        Given::Curve(other) => unreachable!("{} is not a curve", other.kind()),
        Given::Solid(s) => solid_report(s, tol),
    }
}
