//! The noise meter on integers ([`crate::online::noise`] explains it): per
//! usable sample the compensated radius² `r² = xca² + yca²` (exact,
//! `Formats::noise_r2` bits); when the two usable samples before it are in
//! the same run and the sample moved at most `(min_amplitude_lsb·2^CF) >> 2`
//! (|Δxca| + |Δyca|) from the one before, `|r²ₙ − 2r²ₙ₋₁ + r²ₙ₋₂|` is added
//! to the window's sum and the count steps. An unusable sample and a factor
//! swap break the run; a window boundary clears the sum and count only.

/// The meter (integers).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FxNoiseMeter {
    hist: [Option<(i128, (i64, i64))>; 2],
    pub sum: u128,
    pub count: u64,
}

impl FxNoiseMeter {
    /// Takes in a usable compensated sample.
    #[inline]
    pub fn visit(&mut self, p: (i64, i64), r2: i128, max_step: i64) {
        if let [Some((r1, p1)), Some((r0, _))] = self.hist {
            if (p.0 - p1.0).abs() + (p.1 - p1.1).abs() <= max_step {
                self.sum += (r2 - 2 * r1 + r0).unsigned_abs();
                self.count += 1;
            }
        }
        self.hist = [Some((r2, p)), self.hist[0]];
    }

    /// Breaks the run (an unusable sample, a factor swap).
    #[inline]
    pub fn gap(&mut self) {
        self.hist = [None, None];
    }

    /// A new window.
    pub fn restart(&mut self) {
        self.sum = 0;
        self.count = 0;
    }
}
