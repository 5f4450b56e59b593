//! The noise meter on integers ([`crate::control::noise`] explains it): per
//! usable sample the compensated radius² `r² = xca² + yca²` (exact,
//! `Formats::noise_r2` bits); when the two usable samples before it are in
//! the same run and the sample moved at most `(min_amplitude_lsb·2^CF) >> 2`
//! (|Δxca| + |Δyca|) from the one before, `|r²ₙ − 2r²ₙ₋₁ + r²ₙ₋₂|` is added
//! to the window's sum and the count steps. An unusable sample and a factor
//! swap break the run; a window boundary clears the sum and count only.

/// The meter on integers: points in compensated LSB (`i64`), radius² and
/// the sum exact (`i128`; the sum of absolute values is never negative).
pub type FxNoiseMeter = crate::control::noise::NoiseMeter<i64, i128>;
