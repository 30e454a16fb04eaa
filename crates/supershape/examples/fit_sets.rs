//! Fits 20 synthetic clouds of each recipe and prints a summary (development tool).
use supershape::fit::{fit, metrics, FitMethod, FitOptions};
use supershape::sample::synth::{synthesize, SynthSet};
fn main() {
    let method: FitMethod = std::env::args()
        .nth(1)
        .unwrap_or("ems".into())
        .parse()
        .unwrap();
    let only = std::env::args().nth(2);
    for set in SynthSet::ALL {
        if only.as_deref().is_some_and(|o| o != set.name()) {
            continue;
        }
        let (mut ious, mut times, mut good, mut evals): (Vec<f64>, Vec<f64>, usize, Vec<usize>) =
            (vec![], vec![], 0, vec![]);
        for i in 0..20 {
            let c = synthesize(set, 1, i, 1000).unwrap();
            let t = std::time::Instant::now();
            let f = fit(
                &c.points,
                &FitOptions {
                    method,
                    ..Default::default()
                },
            )
            .unwrap();
            let dt = t.elapsed().as_secs_f64() * 1e3 / (c.points.len() as f64 / 1000.0);
            let iou = metrics::volumetric_iou(&f.superellipsoid, &c.truth, 20000, 5);
            if iou > 0.9 {
                good += 1;
            }
            if std::env::var("VERBOSE").is_ok() {
                println!(
                    "  {i}: iou {iou:.3} eps ({:.2},{:.2}) vs ({:.2},{:.2}) ms {dt:.1} evals {}",
                    f.superellipsoid.eps1(),
                    f.superellipsoid.eps2(),
                    c.truth.eps1(),
                    c.truth.eps2(),
                    f.evaluations
                );
            }
            ious.push(iou);
            times.push(dt);
            evals.push(f.evaluations);
        }
        ious.sort_by(f64::total_cmp);
        times.sort_by(f64::total_cmp);
        evals.sort();
        println!(
            "{:<10} IoU>0.9 {good:>2}/20  median IoU {:.4}  median ms/1k {:.2}  passes {}",
            set.name(),
            ious[10],
            times[10],
            evals[10]
        );
    }
}
