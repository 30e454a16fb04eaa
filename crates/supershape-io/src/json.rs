//! The fit document (`docs/ARCHITECTURE.md`, "Fit documents"): what `fit`, `abstract`, `synth`
//! and the explorer write, and what `eval`, `eval-abstraction` and the queries read.
//!
//! ```json
//! {"superquadrics": [{"eps1": 0.5, "eps2": 1.0, "scale": [1, 2, 3], "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
//!                     "translation": [0, 0, 0], "inlier_ratio": 0.98, "residual": 0.004}],
//!  "method": "ems", "points": 1000, "seconds": 0.002}
//! ```

use crate::IoError;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use supershape::solid::{Bend, Deformation, DeformedSuperellipsoid, Solid, Supertoroid};
use supershape::spec::{rotation_rows, Placement};
use supershape::Superellipsoid;

/// One superquadric of a fit document: ε1, ε2, semi-axes, pose (rotation as matrix rows,
/// `p_world = R·p + t`), the share of the points it explains and their RMS distance to it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SuperquadricEntry {
    /// ε1.
    pub eps1: f64,
    /// ε2.
    pub eps2: f64,
    /// [a1, a2, a3].
    pub scale: [f64; 3],
    /// R by rows.
    pub rotation: [[f64; 3]; 3],
    /// t.
    pub translation: [f64; 3],
    /// Share of the input points this superquadric explains (1 for ground truth).
    #[serde(default)]
    pub inlier_ratio: f64,
    /// RMS radial distance of those points (0 for ground truth).
    #[serde(default)]
    pub residual: f64,
    /// Single fits: per semi-axis, the share of the extent along it that the inliers span
    /// (`supershape::fit::Fit::observed_extent`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub observed_extent: Option<[f64; 3]>,
    /// Single fits: the semi-axes (0, 1, 2) whose extent the points do not span — a partial view
    /// whose size along them is extrapolated, not measured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unobserved_axes: Option<Vec<usize>>,
    /// A tapered and/or bent superquadric: its deformation (absent: rigid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deformation: Option<DeformationEntry>,
    /// A supertoroid: its ring offset a4 > 1 (ARCHITECTURE.md §3; absent: a superellipsoid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a4: Option<f64>,
}

/// The deformation of a superquadric entry (`supershape::solid::Deformation`): tapers Kx, Ky,
/// the bend's curvature (1/length) and its plane's angle about z (degrees).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeformationEntry {
    /// [Kx, Ky].
    pub taper: [f64; 2],
    /// Curvature k.
    pub bend: f64,
    /// The bending plane's angle, degrees.
    pub bend_angle: f64,
}

impl SuperquadricEntry {
    /// The entry of `s`.
    pub fn new(s: &Superellipsoid, inlier_ratio: f64, residual: f64) -> SuperquadricEntry {
        SuperquadricEntry::posed([s.eps1(), s.eps2()], s.scale(), s.pose(), inlier_ratio, residual)
    }

    /// A rigid entry of these exponents, semi-axes and pose.
    fn posed(eps: [f64; 2], scale: [f64; 3], pose: &supershape::Pose, inlier_ratio: f64, residual: f64) -> SuperquadricEntry {
        let t = pose.translation.vector;
        SuperquadricEntry {
            eps1: eps[0],
            eps2: eps[1],
            scale,
            rotation: rotation_rows(&pose.rotation),
            translation: [t.x, t.y, t.z],
            inlier_ratio,
            residual,
            observed_extent: None,
            unobserved_axes: None,
            deformation: None,
            a4: None,
        }
    }

    /// The entry of a deformed superellipsoid.
    pub fn deformed(d: &DeformedSuperellipsoid, inlier_ratio: f64, residual: f64) -> SuperquadricEntry {
        let Deformation { taper, bend } = *d.deformation();
        SuperquadricEntry {
            deformation: Some(DeformationEntry { taper, bend: bend.curvature, bend_angle: bend.angle_deg }),
            ..SuperquadricEntry::new(d.base(), inlier_ratio, residual)
        }
    }

    /// The entry of a supertoroid.
    pub fn supertoroid(t: &Supertoroid, inlier_ratio: f64, residual: f64) -> SuperquadricEntry {
        SuperquadricEntry {
            a4: Some(t.a4()),
            ..SuperquadricEntry::posed([t.eps1(), t.eps2()], t.scale(), t.pose(), inlier_ratio, residual)
        }
    }

    /// The solid: the supertoroid when the entry has `a4`, else the superellipsoid, deformed if
    /// the entry has a (non-zero) deformation.
    pub fn solid(&self) -> Result<Solid, supershape::Error> {
        if let Some(a4) = self.a4 {
            if self.deformation.is_some() {
                return Err(supershape::Error::InvalidInput("a supertoroid entry with a deformation".into()));
            }
            let placement = Placement { translation: Some(self.translation), rotation: Some(self.rotation), euler_zyx_deg: None };
            return Ok(Solid::Supertoroid(Supertoroid::new(self.eps1, self.eps2, self.scale, a4)?.with_pose(placement.pose()?)?));
        }
        let part = self.part()?;
        Ok(if part.deformation().is_none() { Solid::Superellipsoid(*part.base()) } else { Solid::Deformed(part) })
    }

    /// The superellipsoid with its deformation ([`Deformation::NONE`] without one).
    pub fn part(&self) -> Result<DeformedSuperellipsoid, supershape::Error> {
        let base = self.superellipsoid()?;
        match self.deformation {
            None => Ok(base.into()),
            Some(DeformationEntry { taper, bend, bend_angle }) => {
                DeformedSuperellipsoid::new(base, Deformation { taper, bend: Bend { curvature: bend, angle_deg: bend_angle } })
            }
        }
    }

    /// The superellipsoid (the rotation re-orthonormalised: rows read back from decimal text
    /// can be 1e-16 off).
    pub fn superellipsoid(&self) -> Result<Superellipsoid, supershape::Error> {
        if self.a4.is_some() {
            return Err(supershape::Error::InvalidInput("a supertoroid, not a superellipsoid".into()));
        }
        let placement = Placement { translation: Some(self.translation), rotation: Some(self.rotation), euler_zyx_deg: None };
        Superellipsoid::new(self.eps1, self.eps2, self.scale)?.with_pose(placement.pose()?)
    }
}

/// A fit document: the superquadrics found (or given as truth), how, on how many points, in
/// how long; abstraction, ground truth and batch runs add the optional fields.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FitDocument {
    /// The superquadrics.
    pub superquadrics: Vec<SuperquadricEntry>,
    /// Abstraction: superquadrics subtracted from the union of `superquadrics` (hollows, bores);
    /// the object is ⋃ superquadrics − ⋃ subtracted. Absent when there are none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub subtracted: Vec<SuperquadricEntry>,
    /// The method's name (`ems`, `radial`, `lsq`, an abstraction method, `ground_truth`).
    #[serde(default)]
    pub method: String,
    /// Points (or mesh vertices) in the input.
    #[serde(default)]
    pub points: usize,
    /// Wall time of the fit.
    #[serde(default)]
    pub seconds: f64,
    /// Abstraction: share of the input surface within the tolerance of a primitive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coverage: Option<f64>,
    /// Abstraction: the distance tolerance used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// Per input point, the index of the superquadric it belongs to (`null`: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub labels: Option<Vec<Option<usize>>>,
    /// The input file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub input: Option<PathBuf>,
    /// `mesh` when the input was a mesh rather than a cloud.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub input_kind: Option<String>,
    /// Ground truth: the synthetic set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub set: Option<String>,
    /// Ground truth: the seed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Ground truth: the indices of the outlier points.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outlier_indices: Option<Vec<usize>>,
}

impl FitDocument {
    /// A document of `entries` found by `method`.
    pub fn new(superquadrics: Vec<SuperquadricEntry>, method: &str, points: usize, seconds: f64) -> FitDocument {
        FitDocument { superquadrics, method: method.to_string(), points, seconds, ..FitDocument::default() }
    }

    /// Reads a document (any extra keys are ignored, so a parts file with more in it still reads).
    pub fn from_json(text: &str) -> Result<FitDocument, IoError> {
        serde_json::from_str(text).map_err(|e| IoError::malformed("fit JSON", supershape::short_text(&e.to_string())))
    }

    /// The superquadrics as superellipsoids; an invalid entry, or a tapered or bent one (see
    /// [`FitDocument::parts`]), is an error naming its index.
    pub fn superellipsoids(&self) -> Result<Vec<Superellipsoid>, IoError> {
        self.superquadrics
            .iter()
            .enumerate()
            .map(|(i, e)| match e.deformation {
                Some(_) => {
                    Err(IoError::malformed("fit JSON", format!("superquadric {i} is tapered or bent; expected rigid superquadrics")))
                }
                None => e.superellipsoid().map_err(|err| IoError::malformed("fit JSON", format!("superquadric {i}: {err}"))),
            })
            .collect()
    }

    /// The superquadrics with their deformations ([`Deformation::NONE`] for a rigid entry); an
    /// invalid entry is an error naming its index.
    pub fn parts(&self) -> Result<Vec<DeformedSuperellipsoid>, IoError> {
        entries_as_parts(&self.superquadrics, "superquadric")
    }

    /// The subtracted superquadrics with their deformations, as [`FitDocument::parts`].
    pub fn subtracted_parts(&self) -> Result<Vec<DeformedSuperellipsoid>, IoError> {
        entries_as_parts(&self.subtracted, "subtracted superquadric")
    }
}

fn entries_as_parts(entries: &[SuperquadricEntry], what: &str) -> Result<Vec<DeformedSuperellipsoid>, IoError> {
    entries.iter().enumerate().map(|(i, e)| e.part().map_err(|err| IoError::malformed("fit JSON", format!("{what} {i}: {err}")))).collect()
}

/// One input of a batch fit (`fit DIR --json`): its file and its document, or why it failed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BatchEntry {
    /// The input file.
    pub file: PathBuf,
    /// The fit, when it succeeded.
    #[serde(flatten, default, skip_serializing_if = "Option::is_none")]
    pub fit: Option<FitDocument>,
    /// The error, when it failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}
