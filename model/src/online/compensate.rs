//! Offset subtraction and gain multiplication: the per-sample datapath.

use super::factors::ActiveFactors;

/// Output of the compensation datapath for one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Compensated {
    /// Offset-compensated voltages (eq. 5, 6), V.
    pub vout1c: f64,
    pub vout2c: f64,
    /// Offset- and amplitude-compensated voltages (eq. 9, 10), V.
    pub vout1ca: f64,
    pub vout2ca: f64,
}

/// Offset subtraction first, then multiplication by the reciprocal gain.
#[inline]
pub fn compensate(v1: f64, v2: f64, a: &ActiveFactors) -> Compensated {
    let vout1c = v1 - a.f.offset1_v;
    let vout2c = v2 - a.f.offset2_v;
    Compensated { vout1c, vout2c, vout1ca: vout1c * a.g1, vout2ca: vout2c * a.g2 }
}
