//! Angle computation and error metrics.

use rustfft::{num_complex::Complex, FftPlanner};

/// θ = atan2(v2, v1) / 2 in degrees, in [0, 180).
///
/// ```
/// use amrcomp_model::metrics::theta_deg;
/// assert!((theta_deg(0.0, 1.0) - 45.0).abs() < 1e-12);
/// assert!((theta_deg(0.0, -1.0) - 135.0).abs() < 1e-12);
/// ```
pub fn theta_deg(v1: f64, v2: f64) -> f64 {
    let t = v2.atan2(v1).to_degrees() / 2.0;
    let w = rem_euclid_180(t);
    // rem_euclid can round up to exactly 180.0 for tiny negative inputs.
    if w >= 180.0 {
        0.0
    } else {
        w
    }
}

/// The difference `a − b` of two magnetic angles, wrapped to [−90, 90).
///
/// ```
/// use amrcomp_model::metrics::wrap_err_deg;
/// assert!((wrap_err_deg(179.9, 0.1) + 0.2).abs() < 1e-9);
/// assert!((wrap_err_deg(0.1, 179.9) - 0.2).abs() < 1e-9);
/// ```
pub fn wrap_err_deg(a: f64, b: f64) -> f64 {
    rem_euclid_180(a - b + 90.0) - 90.0
}

/// `x.rem_euclid(180.0)`, the same bits, without the software `fmod`
/// std calls for it (the scoring of a trace makes nine a sample).
///
/// For 180 ≤ a = |x| < 2^52 the remainder is r = a − 180·k with
/// k = ⌊fl(a / 180)⌋, and that is ⌊a / 180⌋: the rounded quotient cannot
/// reach the next integer k from below, since k − a/180 ≥ ulp(a)/180 and
/// ulp(a) ≥ 128·ulp(k) (a ≥ 128·k), more than the half gap below k.
/// 180·k is an exact integer and r (a remainder, a multiple of ulp(a) below
/// 180) is representable, so the subtraction is exact: r is `a % 180`. Then,
/// as `rem_euclid` does, a negative x gives −r, plus 180 (rounded) when it
/// is below zero. Anything else (NaN, ±inf, |x| ≥ 2^52) is std's.
///
/// ```
/// use amrcomp_model::metrics::rem_euclid_180;
/// for x in [0.0, -0.0, 179.99, 180.0, -180.0, 541.5, -1e-30, 3.6e6 + 0.36] {
///     assert_eq!(rem_euclid_180(x).to_bits(), x.rem_euclid(180.0).to_bits());
/// }
/// ```
#[inline]
pub fn rem_euclid_180(x: f64) -> f64 {
    let a = x.abs();
    // NaN fails this test too.
    if a.is_nan() || a >= 4_503_599_627_370_496.0 {
        return x.rem_euclid(180.0);
    }
    let r = if a < 180.0 { a } else { a - 180.0 * (a / 180.0).floor() };
    if x.is_sign_negative() {
        let r = -r;
        if r < 0.0 {
            r + 180.0
        } else {
            r
        }
    } else {
        r
    }
}

/// Largest |wrapped error| over the samples from `start`, degrees; `None`
/// when there is no sample from `start` on (an empty range has no max, and
/// reading it as 0 would pass any bound).
///
/// ```
/// use amrcomp_model::metrics::max_abs_err_deg;
/// assert_eq!(max_abs_err_deg(&[1.0, 2.5], &[1.0, 2.0], 0), Some(0.5));
/// assert_eq!(max_abs_err_deg(&[1.0, 2.5], &[1.0, 2.0], 2), None);
/// ```
pub fn max_abs_err_deg(est: &[f64], truth: &[f64], start: usize) -> Option<f64> {
    let n = est.len().min(truth.len());
    (start < n).then(|| {
        est[start..n].iter().zip(&truth[start..n]).map(|(&e, &t)| wrap_err_deg(e, t).abs()).fold(0.0, f64::max)
    })
}

/// RMS of the wrapped error over the samples from `start`, degrees; `None`
/// for an empty range.
pub fn rms_err_deg(est: &[f64], truth: &[f64], start: usize) -> Option<f64> {
    let n = est.len().min(truth.len());
    (start < n).then(|| {
        let s: f64 = est[start..n].iter().zip(&truth[start..n]).map(|(&e, &t)| wrap_err_deg(e, t).powi(2)).sum();
        (s / (n - start) as f64).sqrt()
    })
}

/// One line of an angle-error spectrum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpectrumLine {
    /// Harmonic of the electrical frequency (1 = the sensor's frequency).
    pub harmonic: usize,
    /// Amplitude of that sinusoidal component of the error, degrees.
    pub amplitude_deg: f64,
}

/// Amplitude spectrum of an angle-error signal recorded over exactly
/// `cycles` electrical cycles at constant speed: the FFT bin `k·cycles` is
/// harmonic `k` of the electrical frequency. Amplitudes are single-sided
/// (2·|X_k| / N), the mean error is dropped. Returns harmonics
/// `1..=max_harmonic` (fewer when the record is too short).
pub fn error_spectrum(err_deg: &[f64], cycles: usize, max_harmonic: usize) -> Vec<SpectrumLine> {
    let n = err_deg.len();
    if n < 2 || cycles == 0 {
        return Vec::new();
    }
    let mut buf: Vec<Complex<f64>> = err_deg.iter().map(|&e| Complex::new(e, 0.0)).collect();
    let fft = FftPlanner::new().plan_fft_forward(n);
    fft.process(&mut buf);
    (1..=max_harmonic)
        .take_while(|k| k * cycles < n / 2)
        .map(|k| SpectrumLine { harmonic: k, amplitude_deg: 2.0 * buf[k * cycles].norm() / n as f64 })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::rem_euclid_180;
    use proptest::prelude::*;

    fn same(x: f64) {
        let (ours, std) = (rem_euclid_180(x), x.rem_euclid(180.0));
        assert!(
            ours.to_bits() == std.to_bits() || (ours.is_nan() && std.is_nan()),
            "{x:e}: ours {ours:e}, std {std:e}"
        );
    }

    /// The ends: zeros, multiples of 180 and their neighbours, the 2^52
    /// limit, the tiny negatives that round up to 180, NaN and infinities.
    #[test]
    fn rem_euclid_180_at_the_ends() {
        let mut xs = vec![0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MIN_POSITIVE, -f64::MIN_POSITIVE];
        xs.extend([-1e-300, -1e-17, -1e-15, 4_503_599_627_370_496.0, 4_503_599_627_370_495.5, 9.007e15, f64::MAX]);
        for k in [1.0f64, 2.0, 3.0, 1e3, 1e6, 1e9, 1e12, 2.5e13] {
            let m: f64 = 180.0 * k;
            for x in [m, m.next_up(), m.next_down(), m + 90.0, m - 1e-9] {
                xs.extend([x, -x]);
            }
        }
        for x in xs {
            same(x);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]
        /// Any finite value, by its bits (every binade equally), and
        /// values near the angles a trace holds.
        #[test]
        fn rem_euclid_180_is_std_bit_for_bit(bits in any::<u64>(), y in -1e7f64..1e7) {
            same(f64::from_bits(bits));
            same(y);
        }
    }
}
