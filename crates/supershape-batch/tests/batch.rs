//! Datasets: shards partition the inputs, manifests resolve paths, runs resume and record
//! per-input errors, and the documents match a direct fit.

use std::path::{Path, PathBuf};
use supershape::fit::metrics::volumetric_iou;
use supershape::sample::synth::{synthesize, SynthSet};
use supershape_batch::{finished_inputs, inputs_in_tree, read_manifest, run, BatchError, Job, Shard};
use supershape_io::BatchEntry;

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("batch").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `count` noisy clouds in two sub-folders, plus one unreadable file; returns the truths by path.
fn dataset(dir: &Path, count: u64) -> Vec<(PathBuf, supershape::Superellipsoid)> {
    let mut truths = Vec::new();
    for k in 0..count {
        let c = synthesize(SynthSet::Noise, 5, k, 400).unwrap();
        let sub = dir.join(if k % 2 == 0 { "even" } else { "odd/deeper" });
        std::fs::create_dir_all(&sub).unwrap();
        let path = sub.join(format!("cloud_{k:03}.ply"));
        supershape_io::write_points(&path, &c.points, false).unwrap();
        truths.push((path, c.truth));
    }
    std::fs::write(dir.join("even/broken.xyz"), "1 2 three\n").unwrap();
    std::fs::write(dir.join("even/notes.md"), "not an input").unwrap();
    truths
}

fn lines(path: &Path) -> Vec<BatchEntry> {
    std::fs::read_to_string(path).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect()
}

#[test]
fn shards_partition_the_inputs_round_robin() {
    let inputs: Vec<usize> = (0..23).collect();
    for n in [1, 2, 5, 23, 40] {
        let mut seen: Vec<usize> = (0..n).flat_map(|i| Shard { index: i, count: n }.select(&inputs)).collect();
        seen.sort();
        assert_eq!(seen, inputs, "{n} shards");
        let sizes: Vec<usize> = (0..n).map(|i| Shard { index: i, count: n }.select(&inputs).len()).collect();
        assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1, "{sizes:?}");
    }
    assert_eq!("3/8".parse::<Shard>().unwrap(), Shard { index: 3, count: 8 });
    for bad in ["8/8", "1/0", "-1/4", "a/b", "3", "", "1/2/3"] {
        assert!(matches!(bad.parse::<Shard>(), Err(BatchError::Shard(_))), "{bad}");
    }
}

#[test]
fn manifests_resolve_relative_paths_and_skip_comments() {
    let dir = scratch("manifest");
    std::fs::write(
        dir.join("list.txt"),
        "# scans\n a/one.ply \n\n/abs/two.pcd\n./b/../../manifest/c.xyz\n../../../../../../../../../../up.ply",
    )
    .unwrap();
    let read = read_manifest(&dir.join("list.txt")).unwrap();
    assert_eq!(read[..3], [dir.join("a/one.ply"), PathBuf::from("/abs/two.pcd"), dir.join("c.xyz")]);
    assert_eq!(read[3], PathBuf::from("/up.ply"), "`..` above the root stays at the root");
    std::fs::write(dir.join("empty.txt"), "# nothing\n\n").unwrap();
    assert!(matches!(read_manifest(&dir.join("empty.txt")), Err(BatchError::NoInputs(_))));
    assert!(matches!(read_manifest(&dir.join("absent.txt")), Err(BatchError::Io { .. })));
}

#[test]
fn a_run_records_every_input_resumes_and_matches_a_direct_fit() {
    let dir = scratch("run");
    let truths = dataset(&dir, 8);
    let inputs = inputs_in_tree(&dir).unwrap();
    assert_eq!(inputs.len(), 9, "8 clouds and the broken file, at any depth, no other files");
    let results = dir.join("results.jsonl");
    let job = Job::fit_default();

    // Half the dataset, then a torn line as a killed run leaves it, then the rest.
    let first = run(&Shard { index: 0, count: 2 }.select(&inputs), &job, &results, &|_| {}).unwrap();
    assert_eq!((first.total, first.skipped), (5, 0));
    let mut text = std::fs::read_to_string(&results).unwrap();
    text.push_str(r#"{"file":"half a line"#);
    std::fs::write(&results, text).unwrap();
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let rest = run(&inputs, &job, &results, &|_| {
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!((rest.total, rest.skipped, rest.succeeded + rest.failed), (9, 5, 4));
    assert_eq!(calls.into_inner(), 4);
    assert_eq!(first.failed + rest.failed, 1);

    let again = run(&inputs, &job, &results, &|_| {}).unwrap();
    assert_eq!((again.skipped, again.succeeded, again.failed), (9, 0, 0), "nothing is done twice");
    assert_eq!(finished_inputs(&results).unwrap().len(), 9);

    let entries: Vec<BatchEntry> =
        std::fs::read_to_string(&results).unwrap().lines().filter_map(|l| serde_json::from_str(l).ok()).collect();
    assert_eq!(entries.len(), 9, "the torn line is the only one that does not parse");
    for e in &entries {
        if e.file.ends_with("broken.xyz") {
            let error = e.error.as_deref().unwrap();
            assert!(error.contains("broken.xyz") && !error.contains('\n'), "{error}");
            continue;
        }
        let doc = e.fit.as_ref().unwrap_or_else(|| panic!("{}: {:?}", e.file.display(), e.error));
        let (_, truth) = truths.iter().find(|(p, _)| *p == e.file).unwrap();
        let fitted = doc.superellipsoids().unwrap().remove(0);
        assert!(volumetric_iou(&fitted, truth, 20_000, 1) > 0.85, "{}", e.file.display());
        // The same document as fitting the file directly (the fit is deterministic).
        let direct = job.run(&e.file).unwrap();
        assert_eq!(direct.superquadrics, doc.superquadrics);
    }
}

#[test]
fn abstraction_jobs_write_documents_with_parts() {
    let dir = scratch("abstract");
    let c = supershape::sample::synth::synthesize_multi(3, 0, 3000, 0.002).unwrap();
    let path = dir.join("object.ply");
    supershape_io::write_points(&path, &c.points, false).unwrap();
    let results = dir.join("parts.jsonl");
    let job = Job::Abstract { options: Default::default(), max_points: None, labels: true };
    let summary = run(std::slice::from_ref(&path), &job, &results, &|_| {}).unwrap();
    assert_eq!(summary.succeeded, 1);
    let entry = lines(&results).remove(0);
    let doc = entry.fit.unwrap();
    assert!(!doc.superquadrics.is_empty() && doc.coverage.unwrap() > 0.8);
    assert_eq!(doc.labels.unwrap().len(), c.points.len());
}

#[test]
fn invalid_options_fail_before_any_input() {
    let dir = scratch("options");
    let results = dir.join("r.jsonl");
    let options = supershape::fit::FitOptions { outlier_ratio: Some(1.5), ..Default::default() };
    let job = Job::Fit { options, reading: Default::default(), deform: None };
    assert!(matches!(run(&[dir.join("x.ply")], &job, &results, &|_| {}), Err(BatchError::Options(_))));
    assert!(!results.exists(), "no results file is created for a run that cannot start");
}

#[test]
fn abstraction_documents_keep_deformed_parts() {
    use nalgebra::{Point3, Translation3, UnitQuaternion};
    use supershape::solid::{Bend, Deformation, DeformedSuperellipsoid};
    use supershape_abstract::{Abstraction, Method};
    let pose = supershape::Pose::from_parts(Translation3::new(0.1, 0.2, -0.3), UnitQuaternion::from_euler_angles(0.5, 0.1, -1.0));
    let bent = Deformation { taper: [0.3, -0.2], bend: Bend { curvature: 0.4, angle_deg: 75.0 } };
    let result = Abstraction {
        primitives: vec![
            supershape::Superellipsoid::new(0.5, 1.2, [0.3, 0.4, 1.5]).unwrap().with_pose(pose).unwrap(),
            supershape::Superellipsoid::new(1.0, 1.0, [0.5; 3]).unwrap(),
        ],
        deformations: vec![bent, Deformation::NONE],
        toroids: vec![],
        subtracted: vec![supershape::Superellipsoid::new(0.1, 1.0, [0.2, 0.2, 0.8]).unwrap().into()],
        labels: vec![Some(0), Some(1), None, Some(2)],
        method: Method::Hierarchical,
        coverage: 2.0 / 3.0,
        tolerance: 0.01,
    };
    let parts = result.parts().unwrap();
    // Points on each part: the deformed one's residual is measured through its deformation.
    // and one on the subtracted part, labelled after the others.
    let points = [parts[0].point(0.3, 1.0), parts[1].point(-0.2, 2.0), Point3::new(5.0, 5.0, 5.0), result.subtracted[0].point(0.1, 0.5)];
    let doc = supershape_batch::abstraction_document(&result, &points, 0.5, true).unwrap();
    assert!(doc.superquadrics[0].deformation.is_some() && doc.superquadrics[1].deformation.is_none());
    assert!(doc.superquadrics.iter().all(|e| e.residual < 1e-12), "{:?}", doc.superquadrics);
    let back = supershape_io::FitDocument::from_json(&serde_json::to_string(&doc).unwrap()).unwrap();
    let read: Vec<DeformedSuperellipsoid> = back.parts().unwrap();
    let subtracted = back.subtracted_parts().unwrap();
    assert_eq!(subtracted.len(), 1);
    assert!(back.subtracted[0].residual < 1e-12 && (back.subtracted[0].inlier_ratio - 0.25).abs() < 1e-12, "{:?}", back.subtracted);
    assert_eq!(subtracted[0].base().scale(), result.subtracted[0].base().scale());
    for (a, b) in read.iter().zip(&parts) {
        assert_eq!(a.deformation(), b.deformation());
        let q = Point3::new(0.2, -0.1, 0.4);
        assert!((a.inside_outside(&q) - b.inside_outside(&q)).abs() < 1e-12);
    }
    // Commands that take rigid superquadrics refuse the deformed one by name.
    let err = back.superellipsoids().unwrap_err().to_string();
    assert!(err.contains("superquadric 0 is tapered or bent"), "{err}");
}
