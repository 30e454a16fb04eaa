//! Abstraction of synthetic multi-part objects against their ground truth:
//! `cargo run --release -p supershape-abstract --example synthetic -- [objects] [points] [noise]`.
use supershape::sample::synth::synthesize_multi;
use supershape_abstract::{abstract_points, eval, AbstractOptions};

fn main() -> Result<(), supershape::Error> {
    let args: Vec<String> = std::env::args().collect();
    let objects: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(20);
    let points: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5000);
    let noise: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.002);
    let (mut good, mut count_right) = (0, 0);
    let only: Option<u64> = std::env::var("ONLY").ok().and_then(|s| s.parse().ok());
    let verbose = |m: &str| {
        if std::env::var("VERBOSE").is_ok() {
            eprintln!("{m}")
        }
    };
    for index in (0..objects).filter(|i| only.is_none_or(|o| o == *i)) {
        let object = synthesize_multi(1, index, points, noise)?;
        let start = std::time::Instant::now();
        let result = abstract_points(&object.points, &AbstractOptions::default(), &verbose)?;
        let seconds = start.elapsed().as_secs_f64();
        let (lo, hi) = object.points.iter().fold((object.points[0], object.points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let iou = eval::iou(&result.primitives, |p| object.parts.iter().any(|s| s.inside_outside(p) <= 1.0), (lo, hi), 200_000, index);
        let chamfer = eval::chamfer_l1(&object.points, &result.primitives, 1)?;
        if std::env::var("VERBOSE").is_ok() {
            for t in &object.parts {
                eprintln!("truth eps {:.2} {:.2} scale {:.3?} at {:.3}", t.eps1(), t.eps2(), t.scale(), t.pose().translation.vector.transpose());
            }
            for (k, t) in result.primitives.iter().enumerate() {
                let n = result.labels.iter().filter(|l| **l == Some(k)).count();
                eprintln!("found eps {:.2} {:.2} scale {:.3?} at {:.3} points {n}", t.eps1(), t.eps2(), t.scale(), t.pose().translation.vector.transpose());
            }
        }
        good += usize::from(iou >= 0.9);
        count_right += usize::from(result.primitives.len() == object.parts.len());
        println!(
            "object {index:3}: truth {} parts, found {:2}, IoU {iou:.3}, chamfer {:.4}, coverage {:.3}, {seconds:.2} s",
            object.parts.len(),
            result.primitives.len(),
            chamfer,
            result.coverage
        );
    }
    println!("IoU >= 0.9: {good}/{objects}; count right: {count_right}/{objects}");
    Ok(())
}
