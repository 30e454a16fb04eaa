//! Ground-truth synthetic point clouds for recovery benchmarks: random superquadrics sampled
//! with noise, outliers and partial views, by named recipe.

use super::{random_deformed_surface_samples_at, random_rotation, random_surface_samples};
use crate::solid::{Bend, Deformation, DeformedSuperellipsoid, Superellipsoid};
use crate::{Error, Pose};
use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// A named recipe.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SynthSet {
    /// Surface points only.
    Clean,
    /// Gaussian noise σ = 2 % of the mean semi-axis.
    Noise,
    /// Gaussian noise σ = 5 % of the mean semi-axis.
    Noise5,
    /// 20 % of the cloud uniform outliers in the bounding box enlarged 1.5×.
    Outlier20,
    /// 50 % of the cloud uniform outliers.
    Outlier50,
    /// Gaussian noise σ = 2 % of the mean semi-axis and 20 % uniform outliers.
    NoiseOutlier20,
    /// A contiguous patch of 60 % of the surface points (the nearest to a random surface point).
    Partial60,
    /// A contiguous 30 % patch.
    Partial30,
    /// The EMS authors' demo recipe: ε ∈ [0.004, 2], semi-axes in [0.5, 2.5], a 60 % patch,
    /// uniform noise ±5 % of a1, and Gaussian outliers N(t, 2I) numbering 40 % of the points.
    Demo,
}

impl SynthSet {
    /// Every recipe, in report order.
    pub const ALL: [SynthSet; 9] = [
        SynthSet::Clean,
        SynthSet::Noise,
        SynthSet::Noise5,
        SynthSet::Outlier20,
        SynthSet::Outlier50,
        SynthSet::NoiseOutlier20,
        SynthSet::Partial60,
        SynthSet::Partial30,
        SynthSet::Demo,
    ];

    /// The recipe's name (`clean`, `noise`, …).
    pub fn name(&self) -> &'static str {
        match self {
            SynthSet::Clean => "clean",
            SynthSet::Noise => "noise",
            SynthSet::Noise5 => "noise5",
            SynthSet::Outlier20 => "outlier20",
            SynthSet::Outlier50 => "outlier50",
            SynthSet::NoiseOutlier20 => "noise_outlier20",
            SynthSet::Partial60 => "partial60",
            SynthSet::Partial30 => "partial30",
            SynthSet::Demo => "demo",
        }
    }

    /// The recipe of a name.
    pub fn from_name(name: &str) -> Result<Self, Error> {
        SynthSet::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| Error::invalid("set", name, format!("expected one of {}", SynthSet::ALL.map(|s| s.name()).join(", "))))
    }
}

/// A synthetic cloud with its ground truth.
#[derive(Clone, Debug)]
pub struct SynthCloud {
    /// The superquadric the surface points were drawn from.
    pub truth: Superellipsoid,
    /// The cloud: surface points (noisy) then outliers, shuffled.
    pub points: Vec<Point3<f64>>,
    /// Per point, whether it is an outlier.
    pub is_outlier: Vec<bool>,
}

/// Draws cloud number `index` of a set from `seed` (deterministic), with `surface_points`
/// points on the visible surface before outliers are added.
pub fn synthesize(set: SynthSet, seed: u64, index: u64, surface_points: usize) -> Result<SynthCloud, Error> {
    if surface_points < 10 {
        return Err(Error::invalid("points", surface_points, "need at least 10"));
    }
    // Each recipe draws from its own stream, keyed by a fixed number so that adding a recipe never
    // changes the clouds of the others.
    let stream = match set {
        SynthSet::Clean => 0,
        SynthSet::Noise => 1,
        SynthSet::Noise5 => 2,
        SynthSet::Outlier20 => 3,
        SynthSet::Outlier50 => 4,
        SynthSet::Partial60 => 5,
        SynthSet::Partial30 => 6,
        SynthSet::Demo => 7,
        SynthSet::NoiseOutlier20 => 8,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ index.wrapping_add(stream * 1_000_003));
    let (eps_range, axis_range) = if set == SynthSet::Demo { ((0.004, 2.0), (0.5, 2.5)) } else { ((0.1, 1.9), (0.5, 3.0)) };
    let eps = [rng.random_range(eps_range.0..eps_range.1), rng.random_range(eps_range.0..eps_range.1)];
    let scale = [0; 3].map(|_| rng.random_range(axis_range.0..axis_range.1));
    let rotation = UnitQuaternion::from_rotation_matrix(&random_rotation(&mut rng));
    let t = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
    let truth = Superellipsoid::new(eps[0], eps[1], scale)?.with_pose(Pose::from_parts(Translation3::from(t), rotation))?;
    let mean_axis = scale.iter().sum::<f64>() / 3.0;

    let patch = match set {
        SynthSet::Partial60 | SynthSet::Demo => Some(0.6),
        SynthSet::Partial30 => Some(0.3),
        _ => None,
    };
    let drawn = patch.map_or(surface_points, |share| (surface_points as f64 / share).round() as usize);
    let mut surface = random_surface_samples(&truth, drawn, &mut rng)?;
    if patch.is_some() {
        // The surface_points nearest to a random surface point: a contiguous view.
        let centre = surface[rng.random_range(0..surface.len())];
        surface.sort_by(|a, b| (a - centre).norm_squared().total_cmp(&(b - centre).norm_squared()));
        surface.truncate(surface_points);
    }
    match set {
        SynthSet::Noise | SynthSet::Noise5 | SynthSet::NoiseOutlier20 => {
            let sigma = if set == SynthSet::Noise5 { 0.05 } else { 0.02 } * mean_axis;
            let normal = Normal::new(0.0, sigma).expect("σ > 0");
            for p in &mut surface {
                *p += Vector3::from_fn(|_, _| normal.sample(&mut rng));
            }
        }
        SynthSet::Demo => {
            let half = 0.05 * scale[0];
            for p in &mut surface {
                *p += Vector3::from_fn(|_, _| rng.random_range(-half..half));
            }
        }
        _ => {}
    }
    let mut outliers = Vec::new();
    match set {
        SynthSet::Outlier20 | SynthSet::Outlier50 | SynthSet::NoiseOutlier20 => {
            let share = if set == SynthSet::Outlier50 { 0.5 } else { 0.2 };
            let count = (surface.len() as f64 * share / (1.0 - share)).round() as usize;
            let (lo, hi) = surface.iter().fold((surface[0], surface[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
            let (centre, half) = (nalgebra::center(&lo, &hi), (hi - lo) * 0.75);
            for _ in 0..count {
                outliers.push(centre + Vector3::from_fn(|k, _| rng.random_range(-half[k]..=half[k])));
            }
        }
        SynthSet::Demo => {
            let normal = Normal::new(0.0, 2f64.sqrt()).expect("σ > 0");
            let count = (surface.len() as f64 * 0.4).round() as usize;
            for _ in 0..count {
                outliers.push(Point3::from(t + Vector3::from_fn(|_, _| normal.sample(&mut rng))));
            }
        }
        _ => {}
    }
    let mut tagged: Vec<(Point3<f64>, bool)> =
        surface.into_iter().map(|p| (p, false)).chain(outliers.into_iter().map(|p| (p, true))).collect();
    // Fisher–Yates with the seeded generator: outliers are not all at the end.
    for i in (1..tagged.len()).rev() {
        tagged.swap(i, rng.random_range(0..=i));
    }
    Ok(SynthCloud { truth, points: tagged.iter().map(|t| t.0).collect(), is_outlier: tagged.iter().map(|t| t.1).collect() })
}

/// A deformed recipe: which deformation the truth carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeformedSet {
    /// Tapered only.
    Taper,
    /// Bent only.
    Bend,
    /// Tapered, then bent.
    TaperBend,
}

impl DeformedSet {
    /// Every deformed recipe.
    pub const ALL: [DeformedSet; 3] = [DeformedSet::Taper, DeformedSet::Bend, DeformedSet::TaperBend];

    /// Its name (`taper`, `bend`, `taper_bend`).
    pub fn name(self) -> &'static str {
        match self {
            DeformedSet::Taper => "taper",
            DeformedSet::Bend => "bend",
            DeformedSet::TaperBend => "taper_bend",
        }
    }

    /// The recipe of a name.
    pub fn from_name(name: &str) -> Result<Self, Error> {
        DeformedSet::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| Error::invalid("set", name, "expected taper, bend or taper_bend"))
    }
}

/// A synthetic cloud of a deformed superquadric with its ground truth.
#[derive(Clone, Debug)]
pub struct DeformedCloud {
    /// The solid the surface points were drawn from.
    pub truth: DeformedSuperellipsoid,
    /// The cloud: surface points (noisy) then outliers, shuffled.
    pub points: Vec<Point3<f64>>,
    /// Per point, whether it is an outlier.
    pub is_outlier: Vec<bool>,
}

/// Draws deformed cloud number `index` of a recipe from `seed`: ε ∈ [0.2, 1.6], an elongated
/// superellipsoid (a1, a2 ∈ [0.3, 0.8], a3 ∈ [1.2, 2.4]), tapers |K| ∈ [0.3, 0.9] of random
/// sign, a bend of 30–80 % of the largest curvature the shape allows in a random plane, a random
/// pose; `surface_points` points on the surface (the undeformed shape's area-uniform samples,
/// deformed) with Gaussian noise of σ = 2 % of the mean semi-axis, plus 10 % uniform outliers
/// in the bounding box enlarged 1.5×.
pub fn synthesize_deformed(set: DeformedSet, seed: u64, index: u64, surface_points: usize) -> Result<DeformedCloud, Error> {
    if surface_points < 10 {
        return Err(Error::invalid("points", surface_points, "need at least 10"));
    }
    let stream = 20 + set as u64;
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ index.wrapping_add(stream * 1_000_003));
    let eps = [rng.random_range(0.2..1.6), rng.random_range(0.2..1.6)];
    let scale = [rng.random_range(0.3..0.8), rng.random_range(0.3..0.8), rng.random_range(1.2..2.4)];
    let base = Superellipsoid::new(eps[0], eps[1], scale)?;
    let mut signed = || rng.random_range(0.3..0.9) * if rng.random_range(0.0..1.0) < 0.5 { -1.0 } else { 1.0 };
    let taper = if set == DeformedSet::Bend { [0.0, 0.0] } else { [signed(), signed()] };
    let bend = if set == DeformedSet::Taper {
        Bend { curvature: 0.0, angle_deg: 0.0 }
    } else {
        let angle_deg = rng.random_range(-180.0..180.0);
        let (pi_limit, fold_limit, _) = DeformedSuperellipsoid::curvature_limits(&base, taper, angle_deg);
        Bend { curvature: rng.random_range(0.3..0.8) * pi_limit.min(fold_limit), angle_deg }
    };
    let rotation = UnitQuaternion::from_rotation_matrix(&random_rotation(&mut rng));
    let t = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
    let pose = Pose::from_parts(Translation3::from(t), rotation);
    let shape = DeformedSuperellipsoid::new(base, Deformation { taper, bend })?;
    let truth = shape.with_pose(pose)?;
    let sigma = 0.02 * scale.iter().sum::<f64>() / 3.0;
    let normal = Normal::new(0.0, sigma).expect("σ > 0");
    let surface: Vec<Point3<f64>> = random_surface_samples(&base, surface_points, &mut rng)?
        .into_iter()
        .map(|q| pose * shape.deform(&q) + Vector3::from_fn(|_, _| normal.sample(&mut rng)))
        .collect();
    let count = (surface.len() as f64 * 0.1 / 0.9).round() as usize;
    let (lo, hi) = surface.iter().fold((surface[0], surface[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let (centre, half) = (nalgebra::center(&lo, &hi), (hi - lo) * 0.75);
    let outliers: Vec<Point3<f64>> = (0..count).map(|_| centre + Vector3::from_fn(|k, _| rng.random_range(-half[k]..=half[k]))).collect();
    let mut tagged: Vec<(Point3<f64>, bool)> =
        surface.into_iter().map(|p| (p, false)).chain(outliers.into_iter().map(|p| (p, true))).collect();
    for i in (1..tagged.len()).rev() {
        tagged.swap(i, rng.random_range(0..=i));
    }
    Ok(DeformedCloud { truth, points: tagged.iter().map(|t| t.0).collect(), is_outlier: tagged.iter().map(|t| t.1).collect() })
}

/// A synthetic multi-part object: the union of several superquadrics, sampled on its outer
/// surface — ground truth for shape abstraction.
#[derive(Clone, Debug, PartialEq)]
pub struct MultiCloud {
    /// The parts.
    pub parts: Vec<Superellipsoid>,
    /// Points on the union's surface (a part's surface outside every other part), with noise.
    pub points: Vec<Point3<f64>>,
    /// Per point, the part it was drawn on.
    pub labels: Vec<usize>,
}

/// Draws multi-part object number `index` from `seed`: 2–8 superquadrics (ε ∈ [0.1, 1.9],
/// semi-axes in [0.3, 1.2], about one in three with a thin axis in [0.05, 0.12]) grown from one
/// another — each centred on the surface of an earlier part, so parts touch or overlap — then
/// `points` area-uniform samples of the union's surface with Gaussian noise of σ = `noise` ×
/// the bounding-box diagonal.
pub fn synthesize_multi(seed: u64, index: u64, points: usize, noise: f64) -> Result<MultiCloud, Error> {
    if points < 10 {
        return Err(Error::invalid("points", points, "need at least 10"));
    }
    crate::check_range("noise", noise, 0.0, 0.1, false)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ index.wrapping_add(9 * 1_000_003));
    let count = rng.random_range(2..=8);
    let mut parts: Vec<Superellipsoid> = Vec::with_capacity(count);
    for _ in 0..count {
        let eps = [rng.random_range(0.1..1.9), rng.random_range(0.1..1.9)];
        let mut scale = [0; 3].map(|_| rng.random_range(0.3..1.2));
        if rng.random_range(0.0..1.0) < 0.35 {
            scale[rng.random_range(0..3)] = rng.random_range(0.05..0.12);
        }
        let centre = match parts.len() {
            0 => Vector3::zeros(),
            n => random_surface_samples(&parts[rng.random_range(0..n)], 1, &mut rng)?[0].coords,
        };
        let rotation = UnitQuaternion::from_rotation_matrix(&random_rotation(&mut rng));
        parts.push(Superellipsoid::new(eps[0], eps[1], scale)?.with_pose(Pose::from_parts(Translation3::from(centre), rotation))?);
    }
    let (points, labels) = union_surface_samples(&parts, points, noise, &mut rng)?;
    Ok(MultiCloud { parts, points, labels })
}

/// A synthetic multi-part object of tapered and bent parts: ground truth for abstraction with
/// deformed primitives.
#[derive(Clone, Debug, PartialEq)]
pub struct DeformedMultiCloud {
    /// The parts.
    pub parts: Vec<DeformedSuperellipsoid>,
    /// Points on the union's surface, with noise.
    pub points: Vec<Point3<f64>>,
    /// Per point, the part it was drawn on.
    pub labels: Vec<usize>,
}

/// Draws deformed multi-part object number `index` from `seed`: 2–5 elongated superquadrics
/// (ε ∈ [0.2, 1.4], cross semi-axes in [0.12, 0.3], half-length in [0.6, 1.2]) — horns, limbs,
/// handles: each bent (at 30–70 % of the tightest valid curvature, in a random plane) with
/// probability 0.7 and tapered (|K| ∈ [0.3, 0.8]) with probability 0.5 — grown from one another as
/// in [`synthesize_multi`], then `points` area-uniform samples of the union's surface with
/// Gaussian noise of σ = `noise` × the bounding-box diagonal.
pub fn synthesize_multi_deformed(seed: u64, index: u64, points: usize, noise: f64) -> Result<DeformedMultiCloud, Error> {
    if points < 10 {
        return Err(Error::invalid("points", points, "need at least 10"));
    }
    crate::check_range("noise", noise, 0.0, 0.1, false)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ index.wrapping_add(10 * 1_000_003));
    let count = rng.random_range(2..=5);
    let mut parts: Vec<DeformedSuperellipsoid> = Vec::with_capacity(count);
    for _ in 0..count {
        let eps = [rng.random_range(0.2..1.4), rng.random_range(0.2..1.4)];
        let scale = [rng.random_range(0.12..0.3), rng.random_range(0.12..0.3), rng.random_range(0.6..1.2)];
        let base = Superellipsoid::new(eps[0], eps[1], scale)?;
        let signed = |rng: &mut ChaCha8Rng| rng.random_range(0.3..0.8) * if rng.random_range(0.0..1.0) < 0.5 { -1.0 } else { 1.0 };
        let taper = if rng.random_range(0.0..1.0) < 0.5 { [signed(&mut rng), signed(&mut rng)] } else { [0.0, 0.0] };
        let bend = if rng.random_range(0.0..1.0) < 0.7 {
            let angle_deg = rng.random_range(-180.0..180.0);
            let (pi_limit, fold_limit, _) = DeformedSuperellipsoid::curvature_limits(&base, taper, angle_deg);
            Bend { curvature: rng.random_range(0.3..0.7) * pi_limit.min(fold_limit), angle_deg }
        } else {
            Bend { curvature: 0.0, angle_deg: 0.0 }
        };
        let centre = match parts.len() {
            0 => Vector3::zeros(),
            n => super::random_deformed_surface_samples_at(&parts[rng.random_range(0..n)], 1, 64, &mut rng)?[0].coords,
        };
        let rotation = UnitQuaternion::from_rotation_matrix(&random_rotation(&mut rng));
        parts.push(
            DeformedSuperellipsoid::new(base, Deformation { taper, bend })?
                .with_pose(Pose::from_parts(Translation3::from(centre), rotation))?,
        );
    }
    let (points, labels) = union_surface_samples(&parts, points, noise, &mut rng)?;
    Ok(DeformedMultiCloud { parts, points, labels })
}

/// A table as five superquadrics (world units, z up): a rounded top 2.4 × 1.4 × 0.12 on four
/// legs 0.1 thick — about 3.6 % of the bounding-box diagonal, the thin parts abstraction must
/// keep. The same object as `examples/scenes/table.json`.
pub fn table_parts() -> Vec<Superellipsoid> {
    let part = |eps: [f64; 2], scale: [f64; 3], t: [f64; 3]| {
        Superellipsoid::new(eps[0], eps[1], scale)
            .and_then(|s| s.with_pose(Pose::from_parts(Translation3::new(t[0], t[1], t[2]), UnitQuaternion::identity())))
            .expect("valid constant parameters")
    };
    let mut parts = vec![part([0.2, 0.3], [1.2, 0.7, 0.06], [0.0, 0.0, 1.0])];
    for (x, y) in [(1.0, 0.5), (-1.0, 0.5), (1.0, -0.5), (-1.0, -0.5)] {
        parts.push(part([0.3, 1.0], [0.05, 0.05, 0.5], [x, y, 0.48]));
    }
    parts
}

/// `points` area-uniform samples of the surface of the union of `parts` — superellipsoids, or
/// tapered and bent ones — (each part's surface where it is inside no other part), with Gaussian noise of σ = `noise` × the bounding-box
/// diagonal, and per point the part it was drawn on.
pub fn union_surface_samples<P: Copy + Into<DeformedSuperellipsoid>>(
    parts: &[P],
    points: usize,
    noise: f64,
    rng: &mut impl Rng,
) -> Result<(Vec<Point3<f64>>, Vec<usize>), Error> {
    carved_surface_samples(parts, &[], points, noise, rng)
}

/// [`union_surface_samples`] of the union of `parts` less the union of `subtracted`: a part's
/// surface where it is inside no other part and no subtracted one, and a subtracted part's where
/// it is inside some part and no other subtracted one (the wall of a hollow). The label of a
/// point on `subtracted[j]` is `parts.len() + j`.
pub fn carved_surface_samples<P: Copy + Into<DeformedSuperellipsoid>>(
    parts: &[P],
    subtracted: &[DeformedSuperellipsoid],
    points: usize,
    noise: f64,
    rng: &mut impl Rng,
) -> Result<(Vec<Point3<f64>>, Vec<usize>), Error> {
    if parts.is_empty() || points == 0 {
        return Err(Error::InvalidInput("need at least one part and one point".into()));
    }
    crate::check_range("noise", noise, 0.0, 0.1, false)?;
    let kept = parts.len();
    let parts: Vec<DeformedSuperellipsoid> = parts.iter().map(|&p| p.into()).chain(subtracted.iter().copied()).collect();
    let areas = parts
        .iter()
        .map(|p| {
            let base = Superellipsoid::new(p.base().eps1(), p.base().eps2(), p.base().scale())?;
            Ok(DeformedSuperellipsoid::new(base, *p.deformation())?.mesh(&crate::mesh::MeshOptions::with_resolution(64))?.surface_area())
        })
        .collect::<Result<Vec<f64>, Error>>()?;
    let total: f64 = areas.iter().sum();
    let inside = |p: &Point3<f64>, own: usize, range: std::ops::Range<usize>| range.filter(|&j| j != own).any(|j| parts[j].is_inside(p));
    let hidden = |p: &Point3<f64>, own: usize| {
        inside(p, own, kept..parts.len()) || if own < kept { inside(p, own, 0..kept) } else { !inside(p, own, 0..kept) }
    };
    let (mut surface, mut labels) = (Vec::with_capacity(points), Vec::with_capacity(points));
    // Area-proportional batches over all parts, keeping the visible points: the kept points are
    // area-uniform on the union's surface, and truncation keeps them so.
    for _ in 0..50 {
        let mut batch: Vec<(Point3<f64>, usize)> = Vec::new();
        for (i, part) in parts.iter().enumerate() {
            let n = (points as f64 * areas[i] / total).ceil() as usize;
            batch.extend(random_deformed_surface_samples_at(part, n, 256, rng)?.into_iter().filter(|p| !hidden(p, i)).map(|p| (p, i)));
        }
        for i in (1..batch.len()).rev() {
            batch.swap(i, rng.random_range(0..=i));
        }
        for (p, i) in batch {
            if surface.len() < points {
                surface.push(p);
                labels.push(i);
            }
        }
        if surface.len() == points {
            break;
        }
    }
    if surface.len() < points {
        return Err(Error::InvalidInput("the union hides almost all of its parts' surfaces (or the subtracted parts remove it)".into()));
    }
    if noise > 0.0 {
        let (lo, hi) = surface.iter().fold((surface[0], surface[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let normal = Normal::new(0.0, noise * (hi - lo).norm()).expect("σ > 0");
        for p in &mut surface {
            *p += Vector3::from_fn(|_, _| normal.sample(rng));
        }
    }
    Ok((surface, labels))
}
