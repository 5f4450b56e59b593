//! Offset subtraction and gain multiplication: the per-sample datapath.

use super::factors::ActiveFactors;

/// Output of the compensation datapath for one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Compensated {
    /// Offset-compensated voltages (eq. 5, 6), V.
    pub vout1c: f64,
    pub vout2c: f64,
    /// Offset- and amplitude-compensated voltages (eq. 9, 10), V, and the
    /// phase term: `vout2ca` has `vout1ca·tan α` taken off.
    pub vout1ca: f64,
    pub vout2ca: f64,
}

/// Offset subtraction first, then multiplication by the reciprocal gain,
/// then the phase term (`k = 0`: the paper's eq. 9, 10 exactly).
#[inline]
pub fn compensate(v1: f64, v2: f64, a: &ActiveFactors) -> Compensated {
    let vout1c = v1 - a.f.offset1_v;
    let vout2c = v2 - a.f.offset2_v;
    let vout1ca = vout1c * a.g1;
    Compensated { vout1c, vout2c, vout1ca, vout2ca: vout2c * a.g2 - vout1ca * a.k }
}
