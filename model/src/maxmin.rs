//! The max/min method of the paper's Section II, the baseline it compares
//! against: per bridge, offset = (max + min) / 2 and amplitude =
//! (max − min) / 2 of the samples seen.

use crate::error::ModelError;

/// Factors found by the max/min method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaxMinFactors {
    pub offset1_v: f64,
    pub offset2_v: f64,
    pub amplitude1_v: f64,
    pub amplitude2_v: f64,
}

impl MaxMinFactors {
    /// Offset-compensated point.
    pub fn offset_only(&self, v1: f64, v2: f64) -> (f64, f64) {
        (v1 - self.offset1_v, v2 - self.offset2_v)
    }
    /// Offset- and amplitude-compensated point, scaled to the mean amplitude.
    pub fn compensate(&self, v1: f64, v2: f64) -> (f64, f64) {
        let m = 0.5 * (self.amplitude1_v + self.amplitude2_v);
        ((v1 - self.offset1_v) * m / self.amplitude1_v, (v2 - self.offset2_v) * m / self.amplitude2_v)
    }
}

/// Estimates the factors from the extremes of the samples.
///
/// # Errors
/// [`ModelError::Degenerate`] when there is no sample or a bridge never moves.
pub fn estimate(vout1: &[f64], vout2: &[f64]) -> Result<MaxMinFactors, ModelError> {
    let ext = |v: &[f64]| v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    let (lo1, hi1) = ext(vout1);
    let (lo2, hi2) = ext(vout2);
    if !(hi1 > lo1 && hi2 > lo2) {
        return Err(ModelError::Degenerate("max/min: a bridge output never changes".into()));
    }
    Ok(MaxMinFactors {
        offset1_v: 0.5 * (hi1 + lo1),
        offset2_v: 0.5 * (hi2 + lo2),
        amplitude1_v: 0.5 * (hi1 - lo1),
        amplitude2_v: 0.5 * (hi2 - lo2),
    })
}
