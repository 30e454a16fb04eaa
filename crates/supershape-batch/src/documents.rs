//! The fit document (ARCHITECTURE.md §5) of one fit and of one abstraction.

use nalgebra::Point3;
use serde_json::json;
use supershape::fit::{
    fit, fit_supertoroid, signed_radial_distance, superellipsoid_bic, DeformedFit, Fit, FitMethod, FitModel, FitOptions, ToroidFit,
};
use supershape::solid::{DeformedSuperellipsoid, Solid};
use supershape_abstract::Abstraction;
use supershape_io::{FitDocument, SuperquadricEntry};

/// The fit document of one fit, with its observed extents.
pub fn fit_document(f: &Fit, method: FitMethod, points: usize, seconds: f64) -> FitDocument {
    let entry = SuperquadricEntry {
        observed_extent: Some(f.observed_extent),
        unobserved_axes: Some(f.unobserved_axes()),
        ..SuperquadricEntry::new(&f.superellipsoid, f.inlier_ratio, f.residual)
    };
    FitDocument::new(vec![entry], method.name(), points, seconds)
}

/// A fit of a chosen family ([`FitModel`]): its document — with `"model": {"asked", "chosen",
/// "bic": {"superellipsoid", "supertoroid"}}` beside the fit document's keys — the solid, and the
/// per-point inlier posterior (1 for the supertoroid's kept points, 0 for the trimmed).
pub struct ModelFit {
    /// The fit document with its `model` key.
    pub document: serde_json::Value,
    /// The fitted solid, world frame.
    pub solid: Solid,
    /// Per input point, the inlier posterior.
    pub posterior: Vec<f64>,
}

/// [`FitModel::Supertoroid`]: the supertoroid; [`FitModel::Auto`]: whichever of it and the
/// superellipsoid has the lower information criterion; [`FitModel::Superellipsoid`]: the
/// superellipsoid alone.
pub fn model_fit(points: &[Point3<f64>], options: &FitOptions, model: FitModel) -> Result<ModelFit, supershape::Error> {
    let start = std::time::Instant::now();
    let toroid = (model != FitModel::Superellipsoid).then(|| fit_supertoroid(points)).transpose()?;
    let rigid = (model != FitModel::Supertoroid).then(|| fit(points, options)).transpose()?;
    let seconds = start.elapsed().as_secs_f64();
    let bic = json!({"superellipsoid": rigid.as_ref().map(superellipsoid_bic), "supertoroid": toroid.as_ref().map(|t| t.bic)});
    let rigid_wins = match (&rigid, &toroid) {
        (Some(f), Some(t)) => superellipsoid_bic(f) <= t.bic,
        (rigid, _) => rigid.is_some(),
    };
    let (document, solid, posterior) = match (rigid, toroid) {
        (Some(f), _) if rigid_wins => {
            (fit_document(&f, options.method, points.len(), seconds), Solid::Superellipsoid(f.superellipsoid), f.inlier_posteriors)
        }
        (_, Some(t)) => {
            let rms = t.residual;
            let posterior = points
                .iter()
                .map(|p| f64::from(u8::from(t.supertoroid.radial_distance(p).abs() <= 3.0 * rms.max(f64::MIN_POSITIVE))))
                .collect();
            (toroid_fit_document(&t, points.len(), seconds), Solid::Supertoroid(t.supertoroid), posterior)
        }
        _ => unreachable!("one family is always fitted"),
    };
    let chosen = if matches!(solid, Solid::Supertoroid(_)) { "supertoroid" } else { "superellipsoid" };
    let mut document = serde_json::to_value(&document).expect("a fit document serialises");
    document["model"] = json!({"asked": model.name(), "chosen": chosen, "bic": bic});
    Ok(ModelFit { document, solid, posterior })
}

/// The fit document of a supertoroid fit (method `supertoroid`).
pub fn toroid_fit_document(f: &ToroidFit, points: usize, seconds: f64) -> FitDocument {
    FitDocument::new(vec![SuperquadricEntry::supertoroid(&f.supertoroid, f.inlier_ratio, f.residual)], "supertoroid", points, seconds)
}

/// The fit document of a deformed fit: the deformed superquadric's entry (with its
/// `deformation`), or the rigid one where `auto` kept the rigid fit.
pub fn deformed_fit_document(f: &DeformedFit, method: FitMethod, points: usize, seconds: f64) -> FitDocument {
    let entry = match &f.solid {
        Solid::Deformed(d) => SuperquadricEntry::deformed(d, f.inlier_ratio, f.residual),
        Solid::Superellipsoid(s) => SuperquadricEntry::new(s, f.inlier_ratio, f.residual),
        _ => unreachable!("a deformed fit is a superellipsoid, deformed or not"),
    };
    FitDocument::new(vec![entry], method.name(), points, seconds)
}

/// The fit document of an abstraction: one entry per primitive (with its `deformation` if it is
/// tapered or bent), then one per toroid (with its `a4`), its inlier ratio the share of the points it explains and its residual their
/// RMS radial distance (in the undeformed frame for a deformed part). `points` are the
/// abstracted points (empty for a mesh input: no per-point shares then). Errors if a
/// deformation is not valid for its primitive.
pub fn abstraction_document(
    result: &Abstraction,
    points: &[Point3<f64>],
    seconds: f64,
    with_labels: bool,
) -> Result<FitDocument, supershape::Error> {
    // The share of the points labelled `k` and their RMS distance to the part.
    let share = |k: usize, distance: &dyn Fn(&Point3<f64>) -> f64| {
        let own: Vec<f64> = points.iter().zip(&result.labels).filter(|(_, l)| **l == Some(k)).map(|(p, _)| distance(p).powi(2)).collect();
        let ratio = if points.is_empty() { 0.0 } else { own.len() as f64 / points.len() as f64 };
        let rms = if own.is_empty() { 0.0 } else { (own.iter().sum::<f64>() / own.len() as f64).sqrt() };
        (ratio, rms)
    };
    let entry = |k: usize, part: &DeformedSuperellipsoid| {
        if part.deformation().is_none() {
            let (ratio, rms) = share(k, &|p| signed_radial_distance(part.base(), p));
            SuperquadricEntry::new(part.base(), ratio, rms)
        } else {
            let (ratio, rms) = share(k, &|p| part.radial_distance(p));
            SuperquadricEntry::deformed(part, ratio, rms)
        }
    };
    let parts = result.parts()?;
    let mut entries: Vec<SuperquadricEntry> = parts.iter().enumerate().map(|(k, part)| entry(k, part)).collect();
    // Labels number the toroids after the primitives, the subtracted parts after both.
    entries.extend(result.toroids.iter().enumerate().map(|(t, toroid)| {
        let (ratio, rms) = share(parts.len() + t, &|p| toroid.radial_distance(p));
        SuperquadricEntry::supertoroid(toroid, ratio, rms)
    }));
    let subtracted = result.subtracted.iter().enumerate().map(|(j, part)| entry(entries.len() + j, part)).collect();
    Ok(FitDocument {
        subtracted,
        coverage: Some(result.coverage),
        tolerance: Some(result.tolerance),
        labels: with_labels.then(|| result.labels.clone()),
        ..FitDocument::new(entries, result.method.name(), points.len(), seconds)
    })
}
