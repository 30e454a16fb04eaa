//! Superformula fits of synthetic outlines with known truth: clean, noisy, with gaps and outliers.

use nalgebra::Point2;
use std::f64::consts::TAU;
use supershape::fit::metrics::polygon_iou;
use supershape::fit::{fit_outline, OutlineOptions};
use supershape::sample::outline::{synthesize_outline, OutlineSet};

fn score(set: OutlineSet, seed: u64, cases: usize) -> (usize, usize) {
    let (mut good, mut m_right) = (0, 0);
    for index in 0..cases as u64 {
        let outline = synthesize_outline(set, seed, index, 1000).unwrap();
        let fit = match fit_outline(&outline.points, &OutlineOptions::default()) {
            Ok(fit) => fit,
            Err(e) => {
                eprintln!("  refused: {e}");
                continue;
            }
        };
        let truth_polygon: Vec<Point2<f64>> = (0..720).map(|k| outline.truth_point(TAU * k as f64 / 720.0)).collect();
        let value = polygon_iou(&truth_polygon, &fit.curve_points(720), 200);
        let truth = outline.truth.params();
        if value <= 0.95 {
            eprintln!(
                "  IoU {value:.3}: truth m = {} n = ({:.2}, {:.2}, {:.2}) b = {:.2}; fit m = {} n = ({:.2}, {:.2}, {:.2}) b = {:.2}",
                truth.m1.value(),
                truth.n1,
                truth.n2,
                truth.n3,
                truth.b,
                fit.m,
                fit.n[0],
                fit.n[1],
                fit.n[2],
                fit.b
            );
        }
        good += usize::from(value > 0.95);
        // m and 2m with unequal terms can draw the same outline (|cos| and |sin| of mφ/4 repeat
        // every π): either counts as the symmetry recovered, the IoU decides the rest.
        let m = truth.m1.value() as u32;
        m_right += usize::from(fit.m == m || fit.m == 2 * m || 2 * fit.m == m);
    }
    (good, m_right)
}

#[test]
fn clean_and_noisy_outlines_are_recovered() {
    let (clean, m_clean) = score(OutlineSet::Clean, 1, 20);
    let (noisy, m_noisy) = score(OutlineSet::Noise, 2, 20);
    eprintln!("clean: IoU > 0.95 on {clean}/20 (m or an equivalent {m_clean}); noise 1 %: {noisy}/20 (m {m_noisy})");
    assert!(clean >= 19 && noisy >= 19, "clean {clean}/20, noisy {noisy}/20");
    assert!(m_clean >= 18 && m_noisy >= 18, "m recovered on {m_clean}/20 and {m_noisy}/20");
}

#[test]
fn gaps_and_outliers_are_survived() {
    let (gap, _) = score(OutlineSet::Gap, 3, 20);
    eprintln!("noise 1 %, 20 % gap: IoU > 0.95 on {gap}/20");
    let (good, m_right) = score(OutlineSet::Hard, 3, 20);
    eprintln!("noise 1 %, 20 % gap, 5 % outliers: IoU > 0.95 on {good}/20 (m or an equivalent {m_right})");
    assert!(gap >= 17 && good >= 17, "{gap}/20, {good}/20");
}

#[test]
fn bad_outlines_are_clear_errors() {
    let options = OutlineOptions::default();
    let line: Vec<Point2<f64>> = (0..50).map(|k| Point2::new(k as f64, 2.0 * k as f64)).collect();
    assert!(fit_outline(&line, &options).unwrap_err().to_string().contains("one line"));
    assert!(fit_outline(&line[..3], &options).unwrap_err().to_string().contains("at least 8"));
    // A C shape: an outer and an inner arc over the same directions, so rays from its centre
    // meet it twice.
    let c: Vec<Point2<f64>> = (0..400)
        .map(|k| {
            let t = 0.3 + (TAU - 0.6) * (k % 200) as f64 / 200.0;
            let r = if k < 200 { 1.0 } else { 0.6 };
            Point2::new(r * t.cos(), r * t.sin())
        })
        .collect();
    assert!(fit_outline(&c, &options).unwrap_err().to_string().contains("star-shaped"));
    let mut nan = line.clone();
    nan[3].x = f64::NAN;
    assert!(fit_outline(&nan, &options).is_err());
}

/// A clean 5-fold starfish with equal terms, exactly and as written to six decimals (as the
/// explorer's browser test drops it), is m = 5 and fitted to rounding: its m = 10 twin fits as
/// closely, and a search that dropped slow candidates too early returned 10; the m = 5 fit then
/// crawled along its n1–n2 valley under a wrong exponent gradient (fixed).
#[test]
fn a_clean_starfish_is_five_fold() {
    for decimals in [None, Some(1e6)] {
        let points: Vec<Point2<f64>> = (0..500)
            .map(|k| {
                let phi = TAU * k as f64 / 500.0;
                let u = 5.0 * phi / 4.0;
                let r = (u.cos().abs().powi(7) + u.sin().abs().powi(7)).powf(-0.5);
                let written = |v: f64| decimals.map_or(v, |d| (v * d).round() / d);
                Point2::new(written(r * phi.cos() + 1.0), written(r * phi.sin()))
            })
            .collect();
        let fit = fit_outline(&points, &OutlineOptions::default()).unwrap();
        assert!(fit.m == 5 && fit.fold == 5, "{decimals:?}: m {} candidates {:?}", fit.m, fit.candidates);
        let floor = decimals.map_or(1e-12, |d| 1.0 / d);
        assert!(fit.relative_residual < floor, "{decimals:?}: residual {}", fit.relative_residual);
    }
}

/// Real outlines: the 126 mosquito wings of Rohlf & Archie (1984), 100 points each, shipped in
/// `examples/outlines/mosquito-wings` (Apache-2.0, from the ktch package; see the folder's
/// README). Every wing is two-fold and fitted; the bounds are the measured figures with a
/// margin, so a change that fits real outlines worse fails here even when the synthetic ones
/// still pass. The superformula cannot follow the wing's narrow rounded tip; those points lie on
/// the outline, so they are not outliers and the fit answers for them (a first robust fit set
/// them aside: inliers 3.3 %, every point 7.2 %, the fitted wing's area 5 % short; measured
/// now: 5.0 % and 5.4 %, area 1.8 %).
#[test]
fn real_mosquito_wings_are_fitted() {
    use rayon::prelude::*;
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/outlines/mosquito-wings");
    let mut files: Vec<_> = std::fs::read_dir(&folder).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert_eq!(files.len(), 126);
    let fits: Vec<_> = files
        .par_iter()
        .map(|path| {
            let text = std::fs::read_to_string(path).unwrap();
            let points: Vec<Point2<f64>> = text
                .lines()
                .skip(1)
                .map(|line| {
                    let (x, y) = line.split_once(',').unwrap();
                    Point2::new(x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            let fit = |options: OutlineOptions| fit_outline(&points, &options).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            (fit(OutlineOptions::default()), fit(OutlineOptions { cpoints: 3, ..OutlineOptions::default() }))
        })
        .collect();
    let (fits, cpoint_fits): (Vec<_>, Vec<_>) = fits.into_iter().unzip();
    let median_and_worst = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (v[v.len() / 2], v[v.len() - 1])
    };
    let (inliers, worst) = median_and_worst(fits.iter().map(|f| f.relative_residual).collect());
    let (all, worst_all) = median_and_worst(fits.iter().map(|f| f.relative_residual_all).collect());
    let two_fold = fits.iter().filter(|f| f.m == 2).count();
    eprintln!(
        "wings: residual median {inliers:.4} (worst {worst:.4}), over every point {all:.4} (worst {worst_all:.4}); m = 2 on {two_fold}/126"
    );
    assert!(two_fold >= 124 && fits.iter().all(|f| f.m % 2 == 0), "m = 2 on {two_fold}/126");
    assert!(inliers < 0.06 && worst < 0.09, "{inliers}, {worst}");
    assert!(all < 0.065 && worst_all < 0.1, "{all}, {worst_all}");
    let outliers: usize = fits.iter().map(|f| f.outliers).sum();
    assert!(outliers < 300, "{outliers} outliers in 12 600 points of clean outlines");
    // Three C-points, each with its own exponents (the seed's §2): the wing's tip, base and
    // sides no longer share one superformula. Measured: median 1.36 % (worst 2.25 %), 1.55 % over
    // every point, from 5.02 % and 5.43 % — with 19 parameters for 100 points instead of 8.
    let (cp, cp_worst) = median_and_worst(cpoint_fits.iter().map(|f| f.relative_residual).collect());
    let (cp_all, _) = median_and_worst(cpoint_fits.iter().map(|f| f.relative_residual_all).collect());
    let better = fits.iter().zip(&cpoint_fits).filter(|(a, b)| b.relative_residual_all < a.relative_residual_all).count();
    eprintln!("wings with 3 C-points: residual median {cp:.4} (worst {cp_worst:.4}), over every point {cp_all:.4}; closer on {better}/126");
    assert!(cp < 0.02 && cp_worst < 0.05 && cp_all < 0.025 && better >= 120, "{cp} {cp_worst} {cp_all} {better}");
    assert!(cpoint_fits.iter().all(|f| f.cpoints.as_ref().is_some_and(|c| c.cpoints().len() == 3)));
}

/// The generalised pairs (Gielis seed §3.1) as the fit's model: an outline drawn with Jacobi's
/// (cn, sn) or the supercircle's pair, moved and turned, is fitted to rounding when the fit is
/// given its pair, and visibly worse by (cos, sin) — the option changes what is fitted. The pairs
/// that cannot describe a closed outline about an inner centre are refused in one line.
#[test]
fn generalised_function_pairs_are_fitted_when_asked() {
    use supershape::curve::{FunctionPair, Modulation, Superformula, SuperformulaParams, Symmetry};
    for (functions, m, n, b) in
        [(FunctionPair::Jacobi { modulus: 0.9 }, 4, [2.0, 5.0, 5.0], 1.0), (FunctionPair::Supercircle { n: 0.6 }, 6, [1.5, 3.0, 4.0], 1.3)]
    {
        let mut params = SuperformulaParams::new(Symmetry::integer(m), n[0], n[1], n[2]);
        params.b = b;
        params.alpha = 0.4;
        params.beta = 0.4;
        params.functions = functions;
        params.modulation = Modulation::Constant { scale: 3.0 };
        let truth = Superformula::new(params).unwrap();
        let centre = Point2::new(-2.0, 5.0);
        let points: Vec<Point2<f64>> = (0..600).map(|k| centre + truth.point_at_angle(TAU * k as f64 / 600.0).coords).collect();
        let fit = fit_outline(&points, &OutlineOptions { functions, ..OutlineOptions::default() }).unwrap();
        // (cos, sin) fits it far worse, or not at all (refused: residual above 20 %).
        let plain = fit_outline(&points, &OutlineOptions::default()).map_or(1.0, |f| f.relative_residual);
        eprintln!(
            "{functions:?}: m {} n {:?} b {:.4} residual {:.1e}; with (cos, sin): {plain:.1e}",
            fit.m, fit.n, fit.b, fit.relative_residual
        );
        assert_eq!(fit.superformula.params().functions, functions);
        assert!(fit.relative_residual < 1e-6, "{functions:?}: residual {}", fit.relative_residual);
        assert!(fit.m == m as u32 || fit.m == 2 * m as u32, "{functions:?}: m {}", fit.m);
        assert!((fit.centre - centre).norm() < 1e-6, "{functions:?}: centre {}", fit.centre);
        let iou = polygon_iou(&points, &fit.curve_points(720), 200);
        assert!(iou > 0.999, "{functions:?}: IoU {iou}");
        assert!(plain > 1e-3, "{functions:?}: (cos, sin) fits it as well ({plain})");
        // The pair's own parameter found from a wrong start.
        let start = match functions {
            FunctionPair::Jacobi { .. } => FunctionPair::Jacobi { modulus: 0.3 },
            _ => FunctionPair::Supercircle { n: 3.0 },
        };
        let searched =
            fit_outline(&points, &OutlineOptions { functions: start, fit_pair_parameter: true, ..OutlineOptions::default() }).unwrap();
        let found = searched.superformula.params().functions;
        eprintln!("  searched from {start:?}: {found:?}, residual {:.1e}", searched.relative_residual);
        let close = match (found, functions) {
            (FunctionPair::Jacobi { modulus: a }, FunctionPair::Jacobi { modulus: b }) => (a - b).abs() < 0.01,
            (FunctionPair::Supercircle { n: a }, FunctionPair::Supercircle { n: b }) => (a / b).ln().abs() < 0.02,
            _ => false,
        };
        assert!(close && searched.relative_residual < 2e-3, "{functions:?}: searched {found:?}, residual {}", searched.relative_residual);
    }
    let square: Vec<Point2<f64>> = (0..100).map(|k| Point2::new((TAU * k as f64 / 100.0).cos(), (TAU * k as f64 / 100.0).sin())).collect();
    for (functions, says) in [(FunctionPair::CotTan, "centre"), (FunctionPair::Jacobi { modulus: 1.5 }, "modulus")] {
        let e = fit_outline(&square, &OutlineOptions { functions, ..OutlineOptions::default() }).unwrap_err().to_string();
        assert!(e.contains(says), "{functions:?}: {e}");
    }
}

/// A deterministic uniform generator on [0, 1) (a 64-bit LCG's high bits).
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

/// How a synthetic spiral outline is drawn: over `turns` turns of `truth` from φ = 2π·`start`
/// (in turns), `count` points evenly in φ, mirrored (clockwise) when asked, moved to `centre`,
/// with relative noise (standard deviation per coordinate, of the radius) and `strays` points
/// uniform in the bounding box inserted along the trace.
struct SpiralDraw {
    start: f64,
    turns: f64,
    count: usize,
    centre: Point2<f64>,
    mirrored: bool,
    noise: f64,
    strays: usize,
}

/// The drawn points and the clean curve, both in data coordinates.
fn spiral_outline(truth: &supershape::curve::Superformula, draw: &SpiralDraw, state: &mut u64) -> (Vec<Point2<f64>>, Vec<Point2<f64>>) {
    let place = |p: Point2<f64>| draw.centre + nalgebra::Vector2::new(if draw.mirrored { -p.x } else { p.x }, p.y);
    let clean: Vec<Point2<f64>> = (0..draw.count)
        .map(|k| place(truth.point_at_angle(TAU * (draw.start + draw.turns * k as f64 / (draw.count - 1) as f64))))
        .collect();
    // Uniform on [−√3, √3): unit variance.
    let mut points: Vec<Point2<f64>> = clean
        .iter()
        .map(|p| {
            let r = (p - draw.centre).norm() * draw.noise * 2.0 * 3f64.sqrt();
            Point2::new(p.x + r * (uniform(state) - 0.5), p.y + r * (uniform(state) - 0.5))
        })
        .collect();
    let (lo, hi) = clean.iter().fold((clean[0], clean[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    for _ in 0..draw.strays {
        let at = 1 + (uniform(state) * (points.len() - 2) as f64) as usize;
        points.insert(at, Point2::new(lo.x + (hi.x - lo.x) * uniform(state), lo.y + (hi.y - lo.y) * uniform(state)));
    }
    (points, clean)
}

/// A spiral superformula of symmetry m, exponents n, phases 0.3, the modulation and turns given.
fn spiral_truth(modulation: supershape::curve::Modulation, m: u64, n: [f64; 3], turns: f64) -> supershape::curve::Superformula {
    use supershape::curve::{Superformula, SuperformulaParams, Symmetry};
    let mut params = SuperformulaParams::new(Symmetry::integer(m), n[0], n[1], n[2]);
    params.modulation = modulation;
    params.turns = Some(turns);
    params.alpha = 0.3;
    params.beta = 0.3;
    Superformula::new(params).unwrap()
}

/// The largest distance from any point of `a` to the polyline `b`.
fn farthest_from(a: &[Point2<f64>], b: &[Point2<f64>]) -> f64 {
    let to_segment = |p: &Point2<f64>, s: &Point2<f64>, e: &Point2<f64>| {
        let d = e - s;
        let t = ((p - s).dot(&d) / d.norm_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
        (p - (s + d * t)).norm()
    };
    a.iter().map(|p| b.windows(2).map(|w| to_segment(p, &w[0], &w[1])).fold(f64::INFINITY, f64::min)).fold(0.0, f64::max)
}

/// Spirals (Gielis seed: f(φ) "spirals … based on observations in botany"): a logarithmic
/// spiral with a five-lobed section, turning clockwise, with 1 % noise and 3 % stray points, is
/// recovered — growth, symmetry, pole, and the curve within 1 % of its size of the truth both
/// ways — and a clean Archimedean one to rounding. Points out of order are refused.
#[test]
fn spirals_traced_in_order_are_fitted() {
    use supershape::curve::Modulation;
    use supershape::fit::Spiral;
    let options = |spiral| OutlineOptions { spiral: Some(spiral), ..OutlineOptions::default() };
    let draw = |turns, noise, strays, mirrored| SpiralDraw {
        start: 0.3,
        turns,
        count: 800,
        centre: Point2::new(3.0, -1.0),
        mirrored,
        noise,
        strays,
    };
    let truth = spiral_truth(Modulation::Logarithmic { growth: 0.5 }, 5, [3.0, 6.0, 6.0], 3.0);
    let (points, clean) = spiral_outline(&truth, &draw(2.7, 0.01, 24, true), &mut 7);
    let fit = fit_outline(&points, &options(Spiral::Logarithmic)).unwrap();
    let (lo, hi) = clean.iter().fold((clean[0], clean[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let size = (hi - lo).norm();
    let curve = fit.curve_points(4000);
    let (off, missed) = (farthest_from(&curve, &clean) / size, farthest_from(&clean, &curve) / size);
    eprintln!(
        "logarithmic (size {size:.3}): m {} growth {:?} centre {} turns {:.3} residual {:.2e} ({:.2e} all) outliers {}; curve off the truth {off:.2e}, truth off the curve {missed:.2e}",
        fit.m,
        fit.spiral,
        fit.centre,
        (fit.angles[1] - fit.angles[0]) / TAU,
        fit.relative_residual,
        fit.relative_residual_all,
        fit.outliers
    );
    // Mirrored, the spiral shrinks as φ grows counter-clockwise: growth −0.5.
    assert!(matches!(fit.spiral, Some((Spiral::Logarithmic, g)) if (g + 0.5).abs() < 0.01), "{:?}", fit.spiral);
    assert!(fit.m == 5 || fit.m == 10, "m {}", fit.m);
    assert!((fit.centre - Point2::new(3.0, -1.0)).norm() < 0.005 * size, "centre {}", fit.centre);
    assert!(off < 0.01 && missed < 0.01, "{off} {missed}");
    assert!(fit.outliers >= 20 && fit.outliers <= 40, "outliers {}", fit.outliers);
    assert!(((fit.angles[1] - fit.angles[0]) / TAU - 2.7).abs() < 0.01);

    let truth = spiral_truth(Modulation::Archimedean { growth: 1.5 }, 6, [2.0, 5.0, 5.0], 2.8);
    let (points, clean) = spiral_outline(&truth, &draw(2.5, 0.0, 0, false), &mut 7);
    let fit = fit_outline(&points, &options(Spiral::Archimedean)).unwrap();
    eprintln!("Archimedean: m {} growth {:?} residual {:.2e}", fit.m, fit.spiral, fit.relative_residual);
    assert!(matches!(fit.spiral, Some((Spiral::Archimedean, g)) if (g - 1.5).abs() < 1e-6), "{:?}", fit.spiral);
    // Fitted to rounding, in the truth's own angle: the same point at every φ.
    assert!(fit.relative_residual < 1e-9, "{}", fit.relative_residual);
    for (k, p) in clean.iter().enumerate() {
        let phi = TAU * (0.3 + 2.5 * k as f64 / (clean.len() - 1) as f64);
        assert!((fit.point(phi) - p).norm() < 1e-9, "φ {phi}: {} vs {p}", fit.point(phi));
    }

    // Out of order, the trace's angle cannot be unwrapped.
    let mut shuffled = points.clone();
    for k in 0..shuffled.len() {
        shuffled.swap(k, (k * 7919 + 13) % points.len());
    }
    let e = fit_outline(&shuffled, &options(Spiral::Archimedean)).unwrap_err().to_string();
    assert!(e.contains("in order"), "{e}");
}

/// Held-out spirals drawn at random (fixed seed): m from 2 to 8, n1 in [1, 10] and n2 in
/// [1.5, 10] (log-uniform), growth 0.2 to 1.2 a turn either way (logarithmic) or 0.4 to 2.4
/// (Archimedean), 1.2 to 4 turns from a random start, 600 to 1 400 points, random pose and
/// handedness, 1 % noise and 2 % stray points. Scored by the curve's distance from the truth both
/// ways, within 2 % of the size: measured 19/20 and 20/20; sections with n1 below 1 (spikes
/// many times their inner radius) are not drawn — the pole search often fails on them.
#[test]
fn random_spirals_are_recovered() {
    use supershape::curve::Modulation;
    use supershape::fit::Spiral;
    for (spiral, at_least) in [(Spiral::Logarithmic, 18), (Spiral::Archimedean, 19)] {
        let mut state = 2026u64;
        let mut good = 0;
        for case in 0..20 {
            let u = &mut state;
            let m = 2 + (uniform(u) * 7.0) as u64;
            let n1 = 10f64.powf(uniform(u));
            let n2 = 1.5 * (10.0f64 / 1.5).powf(uniform(u));
            let n3 = if m % 2 == 1 { n2 } else { n2 * (0.7 + 0.6 * uniform(u)) };
            let growth = 0.2 + uniform(u);
            let modulation = match spiral {
                Spiral::Logarithmic => Modulation::Logarithmic { growth: if uniform(u) < 0.5 { -growth } else { growth } },
                Spiral::Archimedean => Modulation::Archimedean { growth: 2.0 * growth },
            };
            let (start, turns) = (uniform(u), 1.2 + 2.8 * uniform(u));
            let truth = spiral_truth(modulation, m, [n1, n2, n3], start + turns);
            let count = 600 + (uniform(u) * 800.0) as usize;
            let centre = Point2::new(10.0 * uniform(u) - 5.0, 10.0 * uniform(u) - 5.0);
            let draw = SpiralDraw { start, turns, count, centre, mirrored: uniform(u) < 0.5, noise: 0.01, strays: count / 50 };
            let (points, clean) = spiral_outline(&truth, &draw, u);
            let (lo, hi) = clean.iter().fold((clean[0], clean[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
            let size = (hi - lo).norm();
            match fit_outline(&points, &OutlineOptions { spiral: Some(spiral), ..OutlineOptions::default() }) {
                Ok(fit) => {
                    let curve = fit.curve_points(3000);
                    let worst = farthest_from(&curve, &clean).max(farthest_from(&clean, &curve)) / size;
                    good += usize::from(worst < 0.02);
                    if worst >= 0.02 {
                        eprintln!(
                            "  {spiral:?} {case}: m {m} n ({n1:.2}, {n2:.2}, {n3:.2}) {modulation:?}: fit m {} {:?}, {worst:.3} off",
                            fit.m, fit.spiral
                        );
                    }
                }
                Err(e) => eprintln!("  {spiral:?} {case}: m {m} n ({n1:.2}, {n2:.2}, {n3:.2}) {modulation:?}: {e}"),
            }
        }
        eprintln!("{spiral:?}: within 2 % on {good}/20");
        assert!(good >= at_least, "{spiral:?}: {good}/20");
    }
}

/// An outline drawn as a C-point curve (two C-points with their own exponents and sizes, the
/// cosine transition, moved and turned) is recovered to rounding by a two-C-point fit, which is
/// the library's own curve: every drawn point lies on the fitted C-point curve.
#[test]
fn a_cpoint_outline_is_recovered_with_cpoints() {
    use supershape::curve::{CPoint, CPointCurve, SuperformulaParams, Symmetry, Transition};
    let cpoint = |angle_deg: f64, n: [f64; 3], size: f64| {
        let mut params = SuperformulaParams::new(Symmetry::integer(4), n[0], n[1], n[2]);
        params.a = size;
        params.b = size;
        // One phase for both (the lobes turned by 20°): a phase that moved between C-points
        // would shift the lobes across the span, which the fit does not model.
        params.alpha = -20f64.to_radians();
        params.beta = params.alpha;
        CPoint { angle_deg, params }
    };
    let truth =
        CPointCurve::new(vec![cpoint(20.0, [2.0, 4.0, 4.0], 1.0), cpoint(200.0, [5.0, 9.0, 7.0], 0.8)], Transition::Cosine, true).unwrap();
    let centre = Point2::new(1.0, 2.0);
    let points: Vec<Point2<f64>> = (0..720).map(|k| centre + truth.point_at_angle(TAU * k as f64 / 720.0).coords).collect();
    let plain = fit_outline(&points, &OutlineOptions::default()).unwrap();
    let fit = fit_outline(&points, &OutlineOptions { cpoints: 2, ..OutlineOptions::default() }).unwrap();
    eprintln!("C-point truth: one superformula {:.2e}, two C-points {:.2e}", plain.relative_residual, fit.relative_residual);
    assert!(plain.relative_residual > 1e-3, "one superformula fits it already: {}", plain.relative_residual);
    assert!(fit.relative_residual < 1e-6, "{}", fit.relative_residual);
    for (k, p) in points.iter().enumerate().step_by(7) {
        let d = p - fit.centre;
        let on = fit.point(d.y.atan2(d.x));
        assert!((on - p).norm() < 1e-5, "point {k}: {p} vs {on}");
    }
}

/// Roses (the rhodonea factor of the Gielis seed, f = cos(kφ + δ)) drawn at random (fixed seed):
/// k from 2, 3, 4, 5, 6, 7, 3/2, 5/2, 7/2, 2/3; half of them classical (R = 1), half times a
/// superformula R of m 2 to 8 (n1 in [0.9, 4.5], n2 in [1, 4]) at its own phase; random size,
/// centre and phase, 400 to 1 200 points at random along the curve (so in no order), noise of
/// 1 % of the size per coordinate. k must come back exactly, and the curve lie within 3 % of
/// the size of the truth both ways.
#[test]
fn random_roses_are_recovered() {
    use supershape::curve::{Modulation, Superformula, SuperformulaParams, Symmetry};
    let mut state = 1917u64;
    let (mut right_k, mut close) = (0, 0);
    for case in 0..12 {
        let u = &mut state;
        let petals: [(u64, u64); 10] = [(2, 1), (3, 1), (4, 1), (5, 1), (6, 1), (7, 1), (3, 2), (5, 2), (7, 2), (2, 3)];
        let (p, q) = petals[(uniform(u) * petals.len() as f64) as usize];
        let m = if case % 2 == 0 { 0 } else { 2 + (uniform(u) * 7.0) as u64 };
        let n1 = 2.0 * 5f64.powf(uniform(u) - 0.5);
        let n2 = 2.0 * 4f64.powf(uniform(u) - 0.5);
        let n3 = if m % 2 == 1 { n2 } else { n2 * (0.8 + 0.4 * uniform(u)) };
        let mut params = SuperformulaParams::new(Symmetry::integer(m), n1, n2, n3);
        params.alpha = TAU * uniform(u);
        params.beta = params.alpha;
        params.modulation = Modulation::Rhodonea { k: Symmetry::rational(p, q).unwrap(), phase: TAU * uniform(u) };
        let truth = Superformula::new(params).unwrap();
        let turns = truth.turns();
        let count = 400 + (uniform(u) * 800.0) as usize;
        let centre = Point2::new(10.0 * uniform(u) - 5.0, 10.0 * uniform(u) - 5.0);
        let scale = 0.5 + 3.0 * uniform(u);
        let at = |t: f64| centre + scale * truth.point_at_angle(TAU * turns * t).coords;
        let clean: Vec<Point2<f64>> = (0..=4000).map(|i| at(i as f64 / 4000.0)).collect();
        let (lo, hi) = clean.iter().fold((clean[0], clean[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let size = (hi - lo).norm();
        let points: Vec<Point2<f64>> = (0..count)
            .map(|_| {
                let p = at(uniform(u));
                let noise = 0.01 * size * 2.0 * 3f64.sqrt();
                Point2::new(p.x + noise * (uniform(u) - 0.5), p.y + noise * (uniform(u) - 0.5))
            })
            .collect();
        match fit_outline(&points, &OutlineOptions { rose: true, ..OutlineOptions::default() }) {
            Ok(fit) => {
                let curve = fit.curve_points(4000);
                let worst = farthest_from(&curve, &clean).max(farthest_from(&clean, &curve)) / size;
                let k = fit.rose.expect("a rose");
                right_k += usize::from(k == Symmetry::rational(p, q).unwrap());
                close += usize::from(worst < 0.03);
                eprintln!("  {case}: k {p}/{q} m {m}: fit k {k} m {}, residual {:.4}, {worst:.3} off", fit.m, fit.relative_residual);
            }
            Err(e) => eprintln!("  {case}: k {p}/{q} m {m}: {e}"),
        }
    }
    eprintln!("roses: k exact {right_k}/12, within 3 % {close}/12");
    assert!(right_k >= 11 && close >= 10, "k {right_k}/12, close {close}/12");
    // A rose is a closed curve through its centre: not a spiral, and C-points are not fitted to it.
    let circle: Vec<Point2<f64>> = (0..50).map(|i| Point2::new((i as f64 * 0.3).cos(), (i as f64 * 0.3).sin())).collect();
    for options in [
        OutlineOptions { rose: true, spiral: Some(supershape::fit::Spiral::Logarithmic), ..OutlineOptions::default() },
        OutlineOptions { rose: true, cpoints: 2, ..OutlineOptions::default() },
    ] {
        assert!(fit_outline(&circle, &options).unwrap_err().to_string().contains("rose"));
    }
    // A circle is near some rose of many turns everywhere, but most of that rose is far from it.
    let e = fit_outline(&circle, &OutlineOptions { rose: true, ..OutlineOptions::default() }).unwrap_err().to_string();
    assert!(e.contains("not a rose"), "{e}");
}
