//! The noise meter: how noisy the samples are, measured from the samples
//! themselves, so that CONVERGED can be as strict as the signal allows and
//! no stricter.
//!
//! With correct factors every compensated sample lies on the circle of
//! radius² `R`; noise moves its radius² by about `2·√R·n`. The second
//! difference of radius² over three consecutive usable samples,
//! `Δ²r² = r²ₙ − 2·r²ₙ₋₁ + r²ₙ₋₂`, then has a mean magnitude of about
//! `√6·2·√R·σ·√(2/π) ≈ 3.9·√R·σ`, while a wrong factor, which bends the
//! radius only slowly around the circle, adds to it only its curvature
//! times the square of the angle between samples. The meter therefore
//! counts only samples that moved less than `min_amplitude / 4` (|Δx| + |Δy|)
//! from the one before (an angle of at most a quarter radian, where a
//! factor error leaks at most an eighth of itself into the reading), and
//! the window's noise level ([`crate::control::gears`]) is the largest `m` with
//! `Σ|Δ²r²| · 2^m ≤ 4·count·R`: relative noise `σ/√R ≤ 2^−m`, about.
//! No qualifying sample (very fast rotation) reads as no noise: the
//! strictest tolerance.

use num_traits::{Signed, Zero};

/// The meter of one window, generic over the coordinate type `P` and the
/// radius² type `R` (f64 here; integers in [`crate::fxp::noise`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseMeter<P, R> {
    /// r² and the point of the last two usable samples, newest first.
    hist: [Option<(R, (P, P))>; 2],
    /// Σ|Δ²r²| and the number of terms.
    pub sum: R,
    pub count: u32,
}

impl<P, R: Zero> Default for NoiseMeter<P, R> {
    fn default() -> Self {
        NoiseMeter { hist: [None, None], sum: R::zero(), count: 0 }
    }
}

impl<P: Copy + Signed + PartialOrd, R: Copy + Signed> NoiseMeter<P, R> {
    /// Takes in a usable compensated sample `p` with radius² `r2`;
    /// `max_step` is the largest |Δx| + |Δy| that counts.
    #[inline]
    pub fn visit(&mut self, p: (P, P), r2: R, max_step: P) {
        if let [Some((r1, p1)), Some((r0, _))] = self.hist {
            if (p.0 - p1.0).abs() + (p.1 - p1.1).abs() <= max_step {
                self.sum = self.sum + (r2 - r1 - r1 + r0).abs();
                self.count += 1;
            }
        }
        self.hist = [Some((r2, p)), self.hist[0]];
    }

    /// Breaks the run of consecutive samples (an unusable sample, a factor
    /// swap).
    #[inline]
    pub fn gap(&mut self) {
        self.hist = [None, None];
    }

    /// Starts a new window (the run of samples goes on): clears the sum and
    /// the count only.
    pub fn restart(&mut self) {
        self.sum = R::zero();
        self.count = 0;
    }
}

impl NoiseMeter<f64, f64> {
    /// The window's noise level relative to radius² `r`.
    pub fn level(&self, r: f64) -> u32 {
        if self.count == 0 {
            return crate::control::gears::MAX_LEVEL;
        }
        crate::control::gears::level_of(self.sum / (4.0 * self.count as f64 * r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_noise_of_a_circle() {
        let mut m = NoiseMeter::<f64, f64>::default();
        let mut s = 1u64;
        for k in 0..2000 {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let n = ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2e-4;
            let a = k as f64 * 0.01;
            let p = (0.068 * a.cos() + n, 0.068 * a.sin());
            m.visit(p, p.0 * p.0 + p.1 * p.1, 0.0025);
        }
        assert!(m.count > 1900, "{}", m.count);
    }
}
