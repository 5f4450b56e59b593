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
    let w = t.rem_euclid(180.0);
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
    (a - b + 90.0).rem_euclid(180.0) - 90.0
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
