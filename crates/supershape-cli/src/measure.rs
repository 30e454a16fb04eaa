//! The `measure` command's output: the library's [`MeasureReport`] as a table or JSON.

use crate::shapes::Given;
use anyhow::Result;
use supershape::measure::{self, MeasureReport, MeasureValue};

pub fn report(shape: &Given, tol: f64) -> Result<MeasureReport> {
    Ok(match shape {
        Given::Curve(curve) => measure::report(curve, tol)?,
        Given::Solid(solid) => measure::solid_report(solid, tol)?,
    })
}

/// An aligned two-column table (matrices one row per line).
pub fn to_table(report: &MeasureReport) -> String {
    let mut out = String::new();
    for (k, v) in &report.0 {
        match v {
            MeasureValue::Matrix(rows) => {
                for (i, row) in rows.iter().enumerate() {
                    let cells: Vec<String> = row.iter().map(|c| format!("{c:>22}")).collect();
                    out += &format!("{:<16}{}\n", if i == 0 { *k } else { "" }, cells.join(" "));
                }
            }
            MeasureValue::Number(x) => out += &format!("{k:<16}{x}\n"),
            MeasureValue::Flag(b) => out += &format!("{k:<16}{b}\n"),
            MeasureValue::Text(t) => out += &format!("{k:<16}{t}\n"),
            MeasureValue::Vector(x) => out += &format!("{k:<16}{x:?}\n"),
        }
    }
    out
}
