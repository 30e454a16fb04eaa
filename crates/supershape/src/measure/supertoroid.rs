//! Supertoroid volume.

use crate::math::special::beta;
use crate::solid::Supertoroid;

impl Supertoroid {
    /// Volume 2 a1 a2 a3 a4 ε1 ε2 B(ε1/2, ε1/2) B(ε2/2, ε2/2) (the torus: 2π²Rr²): the ring's
    /// swept area 2·A(ring superellipse) times the tube section's first moment a4·A(tube).
    pub fn volume(&self) -> f64 {
        let [a1, a2, a3] = self.scale();
        let (e1, e2) = (self.eps1(), self.eps2());
        2.0 * a1 * a2 * a3 * self.a4() * e1 * e2 * beta(e1 / 2.0, e1 / 2.0) * beta(e2 / 2.0, e2 / 2.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn torus() {
        // a1 = a2 = a3 = r, R = a4·r
        let t = Supertoroid::new(1.0, 1.0, [0.5; 3], 3.0).unwrap();
        assert!((t.volume() - 2.0 * PI * PI * 1.5 * 0.25).abs() < 1e-13);
    }
}
