//! `exp`, `ln` and `ln_1p` for f64 that vectorise: branch-free arithmetic and bit operations,
//! always inlined, so that a loop calling them over an array compiles to SIMD. The fit's
//! residual spends more than half its time in these (eight per point and pass, two more for the
//! mixture's posterior and likelihood); `f64::exp`/`ln` are calls into the platform's libm, one
//! element at a time.
//!
//! Written here because no kept crate provides f64 exp/ln that vectorise *inside the caller's
//! loop* on stable Rust: `wide` and the SLEEF ports work on their own vector types (the caller's
//! whole residual would have to be written in lanes) and pick their instructions at compile
//! time. The algorithms are fdlibm's (Sun, 1993): `exp` by reduction to |r| ≤ ln2/2 and its
//! rational approximation, `ln` by reduction to [√2/2, √2) and the series of
//! ln((1+s)/(1−s)), with fdlibm's coefficients; both within 1 ulp of the true value (measured
//! against std in the tests).
//! No fused multiply-adds: the result is the same bits on every target, vectorised or not.

/// exp, ln and ln(1 + x), from one of two sources: [`Libm`], the platform's, fastest one value
/// at a time (table-driven, with fused multiply-adds where the CPU has them), or [`Lanes`], this
/// module's, which vectorise in a loop. Code generic over it is written once for both.
pub(crate) trait Elementary {
    fn exp(x: f64) -> f64;
    fn ln(x: f64) -> f64;
    /// ln x for a positive, normal, finite x (see [`ln_normal`]).
    fn ln_normal(x: f64) -> f64;
    fn ln_1p(x: f64) -> f64;
}

/// The platform's libm (std's `f64` methods): for values computed one at a time.
pub(crate) struct Libm;

impl Elementary for Libm {
    #[inline(always)]
    fn exp(x: f64) -> f64 {
        x.exp()
    }
    #[inline(always)]
    fn ln(x: f64) -> f64 {
        x.ln()
    }
    #[inline(always)]
    fn ln_normal(x: f64) -> f64 {
        x.ln()
    }
    #[inline(always)]
    fn ln_1p(x: f64) -> f64 {
        x.ln_1p()
    }
}

/// This module's [`exp`], [`ln`] and [`ln_1p`]: for loops over arrays, which they vectorise.
pub(crate) struct Lanes;

impl Elementary for Lanes {
    #[inline(always)]
    fn exp(x: f64) -> f64 {
        exp(x)
    }
    #[inline(always)]
    fn ln(x: f64) -> f64 {
        ln(x)
    }
    #[inline(always)]
    fn ln_normal(x: f64) -> f64 {
        ln_normal(x)
    }
    #[inline(always)]
    fn ln_1p(x: f64) -> f64 {
        ln_1p(x)
    }
}

/// Runs `f` compiled for AVX2 when the CPU has it (x86-64 only): the loops of these functions
/// that `f` inlines then work on four lanes instead of SSE2's two. The bits are the same either
/// way (no instruction set changes the arithmetic's rounding, and nothing here uses FMA).
#[inline(always)]
pub(crate) fn vectorised<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        #[target_feature(enable = "avx2")]
        fn avx2<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        // SAFETY: the CPU has AVX2.
        return unsafe { avx2(f) };
    }
    f()
}

/// ln 2 split so that k·LN2_HI is exact for |k| < 2¹¹.
const LN2_HI: f64 = 0.693_147_180_369_123_8;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
/// 1.5·2⁵²: adding it rounds a value below 2⁵¹ in magnitude to an integer, which the low bits
/// of the sum then hold.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

/// eˣ within 1 ulp; 0 below −745.2, +∞ above 709.8, NaN for NaN.
#[inline(always)]
pub(crate) fn exp(x: f64) -> f64 {
    const P1: f64 = 0.166_666_666_666_666_02;
    const P2: f64 = -0.002_777_777_777_701_559_3;
    const P3: f64 = 6.613_756_321_437_934e-5;
    const P4: f64 = -1.653_390_220_546_525_2e-6;
    const P5: f64 = 4.138_136_797_057_238_5e-8;
    // Past these the result is 0 or +∞ anyway; clamping keeps k in range of the two scalings.
    let x = x.clamp(-746.0, 710.0);
    let k = round(x * std::f64::consts::LOG2_E);
    let hi = x - k * LN2_HI;
    let lo = k * LN2_LO;
    let r = hi - lo;
    let t = r * r;
    let c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
    let y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
    // 2^k as two factors, so that k up to 1024 (e^709.8) and down to −1075 (subnormal results)
    // scale without overflow or a wrong exponent field.
    let half = round(0.5 * k);
    y * power_of_two(half) * power_of_two(k - half)
}

/// `x` rounded to an integer (ties to even) for |x| < 2⁵¹: adding 1.5·2⁵² leaves no fraction
/// bits. (`f64::round` needs SSE4.1 to vectorise.)
#[inline(always)]
fn round(x: f64) -> f64 {
    (x + ROUNDER) - ROUNDER
}

/// 2ᵏ for an integer-valued k in [−1022, 1023], by bit operations that vectorise (no integer
/// conversion or arithmetic shift does on AVX2): k + 1023 + 1.5·2⁵² holds k + 1023 in its low
/// bits, which the shift moves into the exponent field.
#[inline(always)]
fn power_of_two(k: f64) -> f64 {
    f64::from_bits((k + (ROUNDER + 1023.0)).to_bits() << 52)
}

/// ln x within 1 ulp; −∞ at 0, NaN below 0 and for NaN, +∞ at +∞.
#[inline(always)]
pub(crate) fn ln(x: f64) -> f64 {
    const TWO_54: f64 = 18_014_398_509_481_984.0;
    // A subnormal is scaled into the normal range first.
    let subnormal = x < f64::MIN_POSITIVE;
    let scaled = if subnormal { x * TWO_54 } else { x };
    let y = ln_scaled(scaled, if subnormal { 54.0 } else { 0.0 });
    if x > 0.0 && x < f64::INFINITY {
        y
    } else if x == 0.0 {
        f64::NEG_INFINITY
    } else if x == f64::INFINITY {
        x
    } else {
        f64::NAN
    }
}

/// ln x within 1 ulp for a positive, normal, finite x — the same bits as [`ln`] without its
/// subnormal scaling and special cases: for arguments that cannot be anything else (the 1 + x
/// of [`ln_1p`], a density floored at the smallest normal float).
#[inline(always)]
pub(crate) fn ln_normal(x: f64) -> f64 {
    ln_scaled(x, 0.0)
}

/// ln(x·2^(−shift)) for a positive, normal, finite x: fdlibm's reduction to [√2/2, √2) and the
/// series of ln((1+s)/(1−s)).
#[inline(always)]
fn ln_scaled(x: f64, shift: f64) -> f64 {
    const LG1: f64 = 0.666_666_666_666_673_5;
    const LG2: f64 = 0.399_999_999_994_094_2;
    const LG3: f64 = 0.285_714_287_436_623_9;
    const LG4: f64 = 0.222_221_984_321_497_84;
    const LG5: f64 = 0.181_835_721_616_180_5;
    const LG6: f64 = 0.153_138_376_992_093_73;
    const LG7: f64 = 0.147_981_986_051_165_86;
    const MANTISSA: u64 = (1 << 52) - 1;
    let bits = x.to_bits();
    // The exponent field as a float without an integer conversion (none vectorises): its bits
    // placed in the mantissa of 2⁵², minus 2⁵².
    let field = f64::from_bits((bits >> 52) | 0x4330_0000_0000_0000) - 4_503_599_627_370_496.0;
    let m = f64::from_bits((bits & MANTISSA) | 1.0f64.to_bits());
    // m in [1, 2) to [√2/2, √2).
    let above = m > std::f64::consts::SQRT_2;
    let m = if above { 0.5 * m } else { m };
    let k = field - 1023.0 + if above { 1.0 } else { 0.0 } - shift;
    let f = m - 1.0;
    let s = f / (2.0 + f);
    let z = s * s;
    let w = z * z;
    let t1 = w * (LG2 + w * (LG4 + w * LG6));
    let t2 = z * (LG1 + w * (LG3 + w * (LG5 + w * LG7)));
    let half_f2 = 0.5 * f * f;
    k * LN2_HI - ((half_f2 - (s * (half_f2 + t1 + t2) + k * LN2_LO)) - f)
}

/// ln(1 + x) for finite x ≥ 0 within 1 ulp: ln u corrected by the rounding of u = 1 + x
/// (Goldberg, 1991, theorem 4's form).
#[inline(always)]
pub(crate) fn ln_1p(x: f64) -> f64 {
    let u = 1.0 + x;
    ln_normal(u) - ((u - 1.0) - x) / u
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// Distance in units in the last place between two finite floats of one sign.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        (a - b).abs() / (a.abs().max(b.abs()) * f64::EPSILON / 2.0).max(f64::from_bits(1))
    }

    #[test]
    fn exp_is_within_one_ulp_of_std() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut worst: f64 = 0.0;
        for _ in 0..200_000 {
            let x: f64 = rng.random_range(-708.0..709.7);
            worst = worst.max(ulps(exp(x), x.exp()));
            let small: f64 = rng.random_range(-1.0..1.0) * 10f64.powi(rng.random_range(-20..1));
            worst = worst.max(ulps(exp(small), small.exp()));
        }
        assert!(worst <= 2.0, "worst {worst} half-ulps");
        for x in [0.0, -0.0, 1.0, -1.0, 709.78, -745.0, 1e-300] {
            assert!(ulps(exp(x), x.exp()) <= 2.0, "{x}: {} vs {}", exp(x), x.exp());
        }
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(710.0), f64::INFINITY);
        assert_eq!(exp(f64::INFINITY), f64::INFINITY);
        assert_eq!(exp(-746.0), 0.0);
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
        assert!(exp(f64::NAN).is_nan());
        // subnormal results
        assert!((exp(-740.0) / (-740f64).exp() - 1.0).abs() < 1e-3);
    }

    #[test]
    fn ln_is_within_one_ulp_of_std() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let mut worst: f64 = 0.0;
        for _ in 0..200_000 {
            let x = 10f64.powf(rng.random_range(-300.0..300.0));
            worst = worst.max(ulps(ln(x), x.ln()));
            let near_one = 1.0 + rng.random_range(-0.3..0.3) * 10f64.powi(rng.random_range(-15..1));
            worst = worst.max(ulps(ln(near_one), near_one.ln()));
        }
        assert!(worst <= 2.0, "worst {worst} half-ulps");
        for x in [1.0, 2.0, 0.5, f64::MIN_POSITIVE, 5e-324, 1e-310, f64::MAX, std::f64::consts::E] {
            assert!(ulps(ln(x), x.ln()) <= 2.0, "{x}: {} vs {}", ln(x), x.ln());
        }
        assert_eq!(ln(1.0), 0.0);
        assert_eq!(ln(0.0), f64::NEG_INFINITY);
        assert_eq!(ln(-0.0), f64::NEG_INFINITY);
        assert_eq!(ln(f64::INFINITY), f64::INFINITY);
        assert!(ln(-1.0).is_nan() && ln(f64::NAN).is_nan() && ln(f64::NEG_INFINITY).is_nan());
    }

    #[test]
    fn ln_1p_is_within_one_ulp_of_std_on_the_unit_interval() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut worst: f64 = 0.0;
        for _ in 0..200_000 {
            let x = 10f64.powf(rng.random_range(-30.0..0.0));
            worst = worst.max(ulps(ln_1p(x), x.ln_1p()));
        }
        assert!(worst <= 2.0, "worst {worst} half-ulps");
        assert_eq!(ln_1p(0.0), 0.0);
        assert_eq!(ln_1p(1e-300), 1e-300);
    }

    #[test]
    fn ln_normal_is_ln_on_positive_normal_floats() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        for _ in 0..100_000 {
            let x = 10f64.powf(rng.random_range(-307.0..308.0));
            assert_eq!(ln_normal(x).to_bits(), ln(x).to_bits(), "{x}");
        }
        for x in [f64::MIN_POSITIVE, 1.0, f64::MAX, std::f64::consts::SQRT_2] {
            assert_eq!(ln_normal(x).to_bits(), ln(x).to_bits(), "{x}");
        }
    }
}
