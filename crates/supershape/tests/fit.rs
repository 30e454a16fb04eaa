//! Recovery of one superquadric: accuracy on ground truth, invariances, determinism, bad input.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use supershape::fit::{fit, metrics, FitMethod, FitOptions};
use supershape::sample::synth::{synthesize, SynthSet};
use supershape::{Error, Pose, Superellipsoid};

fn opts(method: FitMethod) -> FitOptions {
    FitOptions { method, ..FitOptions::default() }
}

#[test]
fn every_method_recovers_clean_clouds() {
    for method in [FitMethod::Ems, FitMethod::Radial, FitMethod::Lsq] {
        let mut ious = Vec::new();
        for i in 0..5 {
            let c = synthesize(SynthSet::Clean, 3, i, 600).unwrap();
            let f = fit(&c.points, &opts(method)).unwrap();
            ious.push(metrics::volumetric_iou(&f.superellipsoid, &c.truth, 20_000, 1));
        }
        ious.sort_by(f64::total_cmp);
        // LSQ on the inside-outside function is biased for elongated shapes; radial and EMS are exact.
        let need = if method == FitMethod::Lsq { 0.85 } else { 0.98 };
        assert!(ious[2] > need, "{method:?}: median IoU {}", ious[2]);
    }
}

#[test]
fn ems_is_robust_to_outliers_and_labels_them() {
    // Success rates measured on 100 clouds (README): outlier50 93–98 %, partial60, noise 100 %.
    // Ten seeded clouds each must reach IoU > 0.9 at least nine times (eight for outlier50).
    for (set, need) in [(SynthSet::Outlier50, 8), (SynthSet::Partial60, 9), (SynthSet::Noise, 9)] {
        let mut good = 0;
        for i in 0..10 {
            let c = synthesize(set, 5, i, 1000).unwrap();
            let f = fit(&c.points, &opts(FitMethod::Ems)).unwrap();
            let iou = metrics::volumetric_iou(&f.superellipsoid, &c.truth, 20_000, 2);
            if iou <= 0.9 {
                continue;
            }
            good += 1;
            if set == SynthSet::Outlier50 {
                let flagged: Vec<bool> = f.inlier_posteriors.iter().map(|&z| z < 0.5).collect();
                let agree = flagged.iter().zip(&c.is_outlier).filter(|(a, b)| a == b).count() as f64 / flagged.len() as f64;
                assert!(agree > 0.97, "outlier labels agree on {agree}");
                assert!((f.inlier_ratio - 0.5).abs() < 0.05);
            }
        }
        assert!(good >= need, "{set:?}: {good}/10");
    }
}

/// The superquadric `s` moved by `motion`, then scaled about the origin by `k`.
fn moved_and_scaled(s: &Superellipsoid, motion: &Isometry3<f64>, k: f64) -> Superellipsoid {
    let pose = motion * s.pose();
    let pose = Isometry3::from_parts(Translation3::from(pose.translation.vector * k), pose.rotation);
    Superellipsoid::new(s.eps1(), s.eps2(), s.scale().map(|a| a * k)).unwrap().with_pose(pose).unwrap()
}

#[test]
fn fit_is_equivariant_under_scale_and_rigid_motion() {
    // Every cloud of a set, turned and moved and then scaled ×1, ×0.01 and ×100, fits to the
    // moved and scaled fit of the original (issue 15: one demo cloud in 20 used to give IoU 0.94).
    for (set, seed) in [(SynthSet::Demo, 31), (SynthSet::Partial30, 32), (SynthSet::Outlier50, 33)] {
        for i in 0..8 {
            let c = synthesize(set, seed, i, 400).unwrap();
            let base = fit(&c.points, &opts(FitMethod::Ems)).unwrap().superellipsoid;
            let motion = Isometry3::from_parts(
                Translation3::new(5.0, -3.0, 2.0),
                UnitQuaternion::from_euler_angles(0.7 + i as f64, -0.2, 1.9 * i as f64),
            );
            for k in [1.0, 0.01, 100.0] {
                let moved: Vec<Point3<f64>> = c.points.iter().map(|p| Point3::from((motion * p).coords * k)).collect();
                let f = fit(&moved, &opts(FitMethod::Ems)).unwrap().superellipsoid;
                let iou = metrics::volumetric_iou(&f, &moved_and_scaled(&base, &motion, k), 20_000, 3);
                assert!(iou > 0.98, "{set:?} {i} ×{k}: moved fit vs moved base IoU {iou}");
                assert!((f.eps1() - base.eps1()).abs() < 1e-6 && (f.eps2() - base.eps2()).abs() < 1e-6, "{set:?} {i} ×{k}");
            }
        }
    }
}

#[test]
fn partial_views_are_not_explained_by_larger_solids() {
    // A 30 % patch of 300 points: measured on 200 clouds, 94 % above IoU 0.9 and 2 % above
    // twice the true volume (these used to reach 8×). Twenty seeded clouds must do as well.
    let (mut good, mut oversized) = (0, 0);
    for i in 0..20 {
        let c = synthesize(SynthSet::Partial30, 41, i, 300).unwrap();
        let f = fit(&c.points, &opts(FitMethod::Ems)).unwrap();
        good += usize::from(metrics::volumetric_iou(&f.superellipsoid, &c.truth, 20_000, 5) > 0.9);
        oversized += usize::from(f.superellipsoid.volume() > 2.0 * c.truth.volume());
    }
    assert!(good >= 18 && oversized <= 1, "{good}/20 above IoU 0.9, {oversized} above twice the true volume");
}

#[test]
fn a_patch_is_not_a_sliver_of_a_far_larger_solid() {
    // Cloud 77 of seed 2: a 30 % view of a flat-faced solid (ε ≈ (1.5, 1.9)) that the likeliest
    // start explained as a sliver of a solid 21 times its volume, fitting the clean patch to
    // σ ≈ 1e-3 while spanning under 30 % of each axis (IoU 0.04). A screened start that spans
    // the patch reaches the true, likelier fit.
    let c = synthesize(SynthSet::Partial30, 2, 77, 1000).unwrap();
    let f = fit(&c.points, &opts(FitMethod::Ems)).unwrap();
    let iou = metrics::volumetric_iou(&f.superellipsoid, &c.truth, 20_000, 5);
    assert!(iou > 0.95, "IoU {iou}, volume {} of the truth", f.superellipsoid.volume() / c.truth.volume());
}

#[test]
fn a_clean_view_missed_by_far_more_than_its_noise_is_looked_at_again() {
    // Seed 2 cloud 30 and seed 31 cloud 58: clean 30 % views that the usual starts fitted as
    // solids 32 and 3.3 times the true volume, missing the patch by 4 % and 5 % of its size
    // (RMS radial distance) where the surface itself has no noise. The sphere start with other
    // exponents reaches the exact solid.
    for (seed, index) in [(2, 30), (31, 58)] {
        let c = synthesize(SynthSet::Partial30, seed, index, 1000).unwrap();
        let f = fit(&c.points, &opts(FitMethod::Ems)).unwrap();
        let iou = metrics::volumetric_iou(&f.superellipsoid, &c.truth, 20_000, 5);
        assert!(iou > 0.95, "seed {seed} cloud {index}: IoU {iou}, volume {} of the truth", f.superellipsoid.volume() / c.truth.volume());
        assert!(f.residual < 1e-3 * c.truth.scale().iter().sum::<f64>(), "residual {}", f.residual);
    }
}

#[test]
fn fit_is_deterministic() {
    let c = synthesize(SynthSet::Demo, 2, 1, 500).unwrap();
    let a = fit(&c.points, &opts(FitMethod::Ems)).unwrap();
    let b = fit(&c.points, &opts(FitMethod::Ems)).unwrap();
    assert_eq!(a, b);
}

#[test]
fn degenerate_clouds_are_errors() {
    let ok = |pts: &[Point3<f64>]| fit(pts, &FitOptions::default());
    assert!(matches!(ok(&[]), Err(Error::InvalidInput(_))));
    let few: Vec<Point3<f64>> = (0..5).map(|i| Point3::new(i as f64, 0.0, 1.0)).collect();
    assert!(matches!(ok(&few), Err(Error::InvalidInput(_))));
    let same = vec![Point3::new(1.0, 2.0, 3.0); 50];
    assert!(matches!(ok(&same), Err(Error::InvalidInput(_))));
    let line: Vec<Point3<f64>> = (0..50).map(|i| Point3::new(i as f64, 2.0 * i as f64, -(i as f64))).collect();
    assert!(matches!(ok(&line), Err(Error::InvalidInput(_))));
    let mut nan = synthesize(SynthSet::Clean, 1, 0, 100).unwrap().points;
    nan[7].y = f64::NAN;
    assert!(matches!(ok(&nan), Err(Error::InvalidInput(_))));
    let good = synthesize(SynthSet::Clean, 1, 0, 100).unwrap().points;
    assert!(fit(&good, &FitOptions { outlier_ratio: Some(1.5), ..FitOptions::default() }).is_err());
    assert!(fit(&good, &FitOptions { eps_bounds: [0.0, 2.0], ..FitOptions::default() }).is_err());
}

#[test]
fn the_pose_convention_matches_design() {
    // p_world = R·p_shape + t: a cloud sampled from a posed shape fits back to that pose.
    let pose = Pose::from_parts(Translation3::new(1.0, 2.0, 3.0), UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3));
    let truth = Superellipsoid::new(0.5, 1.0, [1.0, 1.6, 2.3]).unwrap().with_pose(pose).unwrap();
    let pts = supershape::sample::equal_distance_samples(&truth, 0.1).unwrap();
    let f = fit(&pts, &FitOptions::default()).unwrap();
    assert!((f.superellipsoid.pose().translation.vector - pose.translation.vector).norm() < 1e-4);
    assert!(metrics::volumetric_iou(&f.superellipsoid, &truth, 40_000, 4) > 0.995);
    assert!(f.residual < 1e-4);
}

#[test]
fn multi_part_objects_are_sampled_on_the_union_surface() {
    use supershape::sample::synth::synthesize_multi;
    let mut thin = 0;
    for index in 0..12 {
        let c = synthesize_multi(5, index, 3000, 0.0).unwrap();
        assert!((2..=8).contains(&c.parts.len()));
        assert_eq!(c.points.len(), 3000);
        assert_eq!(c, synthesize_multi(5, index, 3000, 0.0).unwrap(), "deterministic");
        for (p, &l) in c.points.iter().zip(&c.labels) {
            assert!((c.parts[l].inside_outside(p) - 1.0).abs() < 1e-6, "on its own part");
            for (j, q) in c.parts.iter().enumerate() {
                assert!(j == l || q.inside_outside(p) >= 1.0, "a point hidden inside part {j}");
            }
        }
        // every part but a wholly swallowed one shows up
        let seen = (0..c.parts.len()).filter(|i| c.labels.contains(i)).count();
        assert!(seen + 1 >= c.parts.len());
        thin += c.parts.iter().filter(|p| p.scale().iter().any(|&a| a <= 0.12)).count();
    }
    assert!(thin >= 4, "thin parts are part of the recipe ({thin})");
    let noisy = synthesize_multi(5, 0, 500, 0.01).unwrap();
    assert_ne!(noisy.points, synthesize_multi(5, 0, 500, 0.0).unwrap().points);
    assert!(synthesize_multi(5, 0, 5, 0.0).is_err());
    assert!(synthesize_multi(5, 0, 500, f64::NAN).is_err());
}

/// Tapered and bent superquadrics (1000 points, 2 % noise, 10 % outliers): the deformed fit
/// against the truth, beside the rigid fit of the same clouds; on rigid clouds the choosing mode
/// keeps the rigid fit.
#[test]
fn deformed_clouds_are_recovered_and_rigid_ones_stay_rigid() {
    use supershape::fit::{fit_deformed, metrics::volumetric_iou, DeformMode};
    use supershape::sample::synth::{synthesize_deformed, DeformedSet};
    use supershape::solid::Solid;
    const CLOUDS: u64 = 20;
    for (seed, set) in [11, 12].into_iter().flat_map(|seed| DeformedSet::ALL.map(|set| (seed, set))) {
        let (mut good, mut rigid_good, mut ious) = (0, 0, Vec::new());
        for i in 0..CLOUDS {
            let cloud = synthesize_deformed(set, seed, i, 1000).unwrap();
            let f = fit_deformed(&cloud.points, &FitOptions::default(), DeformMode::Both).unwrap();
            let Solid::Deformed(fitted) = &f.solid else { panic!("a deformed solid") };
            let iou = volumetric_iou(fitted, &cloud.truth, 40_000, i);
            let rigid = volumetric_iou(&f.rigid.superellipsoid, &cloud.truth, 40_000, i);
            good += usize::from(iou > 0.9);
            rigid_good += usize::from(rigid > 0.9);
            ious.push((iou * 1000.0).round() / 1000.0);
        }
        println!(
            "seed {seed} {}: deformed fit IoU > 0.9 on {good}/{CLOUDS}, rigid fit on {rigid_good}/{CLOUDS}; IoUs {ious:?}",
            set.name()
        );
        // Measured: 19, 20, 20 of 20 on seed 11 and 20, 20, 18 on seed 12; over seeds 11–26
        // (320 clouds a set) 312, 320 and 303 — 95 % for taper_bend, whose 20-cloud sets read
        // 18–20 (the target of issue 18 is 19).
        assert!(good >= 18, "seed {seed} {}: IoU > 0.9 on only {good}/{CLOUDS}: {ious:?}", set.name());
    }
    let mut rigid_kept = 0;
    for i in 0..CLOUDS {
        let cloud = synthesize(SynthSet::Noise, 12, i, 1000).unwrap();
        let f = fit_deformed(&cloud.points, &FitOptions::default(), DeformMode::Auto).unwrap();
        rigid_kept += usize::from(matches!(f.solid, Solid::Superellipsoid(_)));
    }
    println!("rigid noisy clouds: auto keeps the rigid fit on {rigid_kept}/{CLOUDS}");
    assert!(rigid_kept >= 19, "auto deformed {} of {CLOUDS} rigid clouds", CLOUDS as usize - rigid_kept);
}
