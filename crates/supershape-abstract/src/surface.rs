//! Distances from points to superquadric surfaces (tapered and bent ones too).
//!
//! The radial distance that EMS minimises overestimates the Euclidean distance badly off the
//! long axes of thin parts (a point 0.01 above a plate of thickness 0.03 can be 0.1 away along
//! its ray), which would hand the points of a thin part to its neighbours. Assignment and the
//! abstraction's cost therefore use the distance to a dense area-uniform sample of each surface
//! (k-d tree), corrected to the tangent plane of the nearest sample when it lies within three
//! sample spacings — Euclidean to ~1 % of the spacing.

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{Point3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::num::NonZeroUsize;
use supershape::solid::DeformedSuperellipsoid;
use supershape::Error;

/// One superquadric's sampled surface.
pub(crate) struct PartSurface {
    /// The part ([`supershape::solid::Deformation::NONE`] for a rigid one).
    pub shape: DeformedSuperellipsoid,
    pub sampled: Samples,
    /// Surface area.
    pub area: f64,
}

/// Points of a surface with their unit normals, searchable by a k-d tree.
pub(crate) struct Samples {
    pub points: Vec<Point3<f64>>,
    normals: Vec<Vector3<f64>>,
    tree: ImmutableKdTree<f64, 3>,
    lo: Point3<f64>,
    hi: Point3<f64>,
    /// Typical distance between neighbouring samples.
    spacing: f64,
}

/// Most samples per part: a part far larger than the spacing gets a coarser sample.
const MAX_SAMPLES: usize = 40_000;

impl PartSurface {
    /// Samples `shape` about `spacing` apart.
    pub fn new(shape: impl Into<DeformedSuperellipsoid>, spacing: f64, seed: u64) -> Result<Self, Error> {
        let shape: DeformedSuperellipsoid = shape.into();
        let area = shape.surface_area(1e-4)?;
        let count = ((area / (spacing * spacing)).ceil() as usize).clamp(200, MAX_SAMPLES);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let samples = supershape::sample::random_deformed_surface_samples_at(&shape, count, 64, &mut rng)?;
        let normals = samples
            .iter()
            .map(|q| {
                let n = shape.gradient(q);
                let norm = n.norm();
                if norm.is_finite() && norm > 0.0 {
                    n / norm
                } else {
                    Vector3::zeros()
                }
            })
            .collect();
        let spacing = (area / count as f64).sqrt();
        let sampled = Samples::new(samples, normals, spacing).ok_or_else(|| Error::InvalidInput("no surface samples".into()))?;
        Ok(PartSurface { shape, sampled, area })
    }

    /// Unsigned distance from `p` to the surface, or `cap` if it is at least that far.
    pub fn distance(&self, p: &Point3<f64>, cap: f64) -> f64 {
        self.sampled.distance(p, cap)
    }
}

impl Samples {
    /// `count` area-uniform samples of a mesh's surface (stratified, seeded), each with its
    /// triangle's normal: the surface of a solid that has no closed-form sampling here (a
    /// supertoroid).
    pub fn of_mesh(mesh: &supershape::mesh::TriMesh, count: usize, seed: u64) -> Option<Samples> {
        let samples = supershape::sample::mesh_surface_samples_on_faces(mesh, count, &mut ChaCha8Rng::seed_from_u64(seed)).ok()?;
        let normal = |k: usize| {
            let [a, b, c] = mesh.triangles[k].map(|i| mesh.positions[i as usize]);
            (b - a).cross(&(c - a)).try_normalize(0.0).unwrap_or_else(Vector3::zeros)
        };
        let (points, normals) = samples.into_iter().map(|(p, k)| (p, normal(k))).unzip();
        Samples::new(points, normals, (mesh.surface_area() / count as f64).sqrt())
    }

    /// `None` without points.
    fn new(points: Vec<Point3<f64>>, normals: Vec<Vector3<f64>>, spacing: f64) -> Option<Samples> {
        let first = *points.first()?;
        let entries: Vec<[f64; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
        let tree = ImmutableKdTree::new_from_slice(&entries).ok()?;
        let (lo, hi) = points.iter().fold((first, first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        Some(Samples { points, normals, tree, lo, hi, spacing })
    }

    /// The samples where `keep` holds (`None` if none does): the exposed part of a surface.
    pub fn subset(&self, keep: &[bool]) -> Option<Samples> {
        let chosen = (0..self.points.len()).filter(|&j| keep[j]);
        let (points, normals) = chosen.map(|j| (self.points[j], self.normals[j])).unzip();
        Samples::new(points, normals, self.spacing)
    }

    /// The box of the samples.
    pub fn bounds(&self) -> (Point3<f64>, Point3<f64>) {
        (self.lo, self.hi)
    }

    /// Unsigned distance from `p` to the surface, or `cap` if it is at least that far.
    pub fn distance(&self, p: &Point3<f64>, cap: f64) -> f64 {
        let outside = (self.lo - p).sup(&(p - self.hi)).sup(&Vector3::zeros());
        if outside.norm() >= cap {
            return cap;
        }
        // Only a sample within the cap, or within the reach of the tangent-plane correction,
        // can give less than the cap: the bounded search prunes the rest of the tree (~3× faster
        // than an unbounded one from inside a part's box, same result).
        let reach = cap.max(3.0 * self.spacing);
        let nearest =
            self.tree.query(&[p.x, p.y, p.z]).nearest_n::<SquaredEuclidean<f64>>(NonZeroUsize::MIN).within(reach * reach).execute();
        let Some(k) = nearest.first().map(|n| n.item as usize) else {
            return cap;
        };
        let offset = p - self.points[k];
        let d = offset.norm();
        let n = &self.normals[k];
        let d = if d < 3.0 * self.spacing && n.norm_squared() > 0.0 { offset.dot(n).abs().min(d) } else { d };
        d.min(cap)
    }
}
