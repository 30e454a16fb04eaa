//! Forward-mode dual numbers v + d·ε (ε² = 0): a value and its exact derivative along one
//! variable, carried through arithmetic and the elementary functions.
//!
//! Written here because the C-point curve's radius depends on its angle through every moving
//! parameter at once (exponents, scales, phases): differentiating it by hand would be a page of
//! chain rules per transition, and the AD crates bring a generic numeric tower for the ten
//! operations used.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A value and its derivative.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual {
    /// The value.
    pub v: f64,
    /// Its derivative with respect to the chosen variable.
    pub d: f64,
}

impl Dual {
    /// A constant (derivative 0).
    pub const fn constant(v: f64) -> Dual {
        Dual { v, d: 0.0 }
    }

    /// A value with the given derivative.
    pub const fn new(v: f64, d: f64) -> Dual {
        Dual { v, d }
    }

    /// |x|; the derivative at 0 is taken as 0 (the one-sided derivatives are ±d).
    pub fn abs(self) -> Dual {
        if self.v < 0.0 {
            -self
        } else if self.v > 0.0 {
            self
        } else {
            Dual::new(0.0, 0.0)
        }
    }

    /// sin x.
    pub fn sin(self) -> Dual {
        let (s, c) = self.v.sin_cos();
        Dual::new(s, c * self.d)
    }

    /// cos x.
    pub fn cos(self) -> Dual {
        let (s, c) = self.v.sin_cos();
        Dual::new(c, -s * self.d)
    }

    /// xʸ for x ≥ 0 with both parts varying: d(xʸ) = xʸ·(y′ ln x + y x′/x). At x = 0 the value is
    /// 0 (y > 0) and the derivative 0 for y > 1, infinite for y < 1 (a cusp) — its limit.
    pub fn pow(self, y: Dual) -> Dual {
        if y.v == 0.0 && y.d == 0.0 {
            return Dual::constant(1.0);
        }
        if self.v == 0.0 {
            let d = if y.v > 1.0 || self.d == 0.0 {
                0.0
            } else if y.v == 1.0 {
                self.d
            } else {
                f64::INFINITY.copysign(self.d)
            };
            return Dual::new(0.0, d);
        }
        // y·x^(y−1)·x′ rather than xʸ·y·x′/x: near x = 0 the quotient is 0·∞ once xʸ underflows.
        let value = self.v.powf(y.v);
        let through_base = if self.d == 0.0 { 0.0 } else { y.v * self.v.powf(y.v - 1.0) * self.d };
        let through_exponent = if y.d == 0.0 { 0.0 } else { value * self.v.ln() * y.d };
        Dual::new(value, through_base + through_exponent)
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual::new(self.v + o.v, self.d + o.d)
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual::new(self.v - o.v, self.d - o.d)
    }
}

impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual::new(self.v * o.v, self.d * o.v + self.v * o.d)
    }
}

impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        Dual::new(self.v / o.v, (self.d * o.v - self.v * o.d) / (o.v * o.v))
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual::new(-self.v, -self.d)
    }
}

impl Mul<f64> for Dual {
    type Output = Dual;
    fn mul(self, k: f64) -> Dual {
        Dual::new(self.v * k, self.d * k)
    }
}

impl Add<f64> for Dual {
    type Output = Dual;
    fn add(self, k: f64) -> Dual {
        Dual::new(self.v + k, self.d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences of a function of x agree with the dual derivative.
    fn check(f: impl Fn(Dual) -> Dual, x: f64) {
        let exact = f(Dual::new(x, 1.0));
        let h = 1e-6;
        let numeric = (f(Dual::constant(x + h)).v - f(Dual::constant(x - h)).v) / (2.0 * h);
        assert!((exact.d - numeric).abs() <= 1e-7 * (1.0 + numeric.abs()), "at {x}: {} vs {numeric}", exact.d);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for x in [0.3, 1.1, 2.7] {
            check(|t| t.sin() * t.cos() + t * t, x);
            check(|t| (t.cos().abs() + Dual::constant(0.5)).pow(t * 0.5 + 1.0), x);
            check(|t| (t + 1.0) / (t * t + 2.0), x);
            check(|t| -(t.sin().abs()).pow(Dual::constant(0.7)), x);
        }
    }

    #[test]
    fn powers_at_zero_take_their_limits() {
        let zero = Dual::new(0.0, 1.0);
        assert_eq!(zero.pow(Dual::constant(2.0)), Dual::new(0.0, 0.0));
        assert_eq!(zero.pow(Dual::constant(1.0)), Dual::new(0.0, 1.0));
        assert_eq!(zero.pow(Dual::constant(0.5)).d, f64::INFINITY);
        assert_eq!(Dual::new(3.0, 1.0).pow(Dual::constant(0.0)), Dual::constant(1.0));
    }
}
