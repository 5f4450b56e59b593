//! The factor set of the online calibrator and its derived quantities.

use serde::{Deserialize, Serialize};

/// Compensation factors, as the paper names them.
///
/// The compensated output is `vout1ca = (vout1 − offset1_v) / t` and
/// `vout2ca = (vout2 − offset2_v) / t1`; with correct factors it lies on the
/// circle of radius `sqrt(mean_r_v2)`, where `mean_r_v2 = (A1² + A2²) / 2` is
/// the paper's mean(R) over a uniformly sampled cycle, and
/// `t = A1 / sqrt(mean_r_v2)`, `t1 = A2 / sqrt(mean_r_v2)` (eq. 7–10).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Factors {
    pub offset1_v: f64,
    pub offset2_v: f64,
    pub t: f64,
    pub t1: f64,
    pub mean_r_v2: f64,
}

impl Default for Factors {
    /// No offset, no imbalance, mean(R) of a 68 mV bridge (the paper's).
    fn default() -> Self {
        Factors { offset1_v: 0.0, offset2_v: 0.0, t: 1.0, t1: 1.0, mean_r_v2: 0.068 * 0.068 }
    }
}

impl Factors {
    /// Builds the factors of a sensor with known offsets and amplitudes.
    pub fn from_sensor(o1: f64, o2: f64, a1: f64, a2: f64) -> Self {
        let r = 0.5 * (a1 * a1 + a2 * a2);
        Factors { offset1_v: o1, offset2_v: o2, t: a1 / r.sqrt(), t1: a2 / r.sqrt(), mean_r_v2: r }
    }

    /// Bridge 1 amplitude squared implied by the factors, `t²·mean(R)`, V².
    pub fn a1sq(&self) -> f64 {
        self.t * self.t * self.mean_r_v2
    }

    /// Bridge 2 amplitude squared implied by the factors, `t1²·mean(R)`, V².
    pub fn a2sq(&self) -> f64 {
        self.t1 * self.t1 * self.mean_r_v2
    }

    /// The amplitudes (A1, A2) the factors stand for, V.
    pub fn amplitudes_v(&self) -> (f64, f64) {
        (self.a1sq().sqrt(), self.a2sq().sqrt())
    }

    /// True when every field is finite and the gains and radius positive.
    pub fn is_valid(&self) -> bool {
        [self.offset1_v, self.offset2_v, self.t, self.t1, self.mean_r_v2].iter().all(|v| v.is_finite())
            && self.t > 0.0
            && self.t1 > 0.0
            && self.mean_r_v2 > 0.0
    }
}

/// Factors in force in the datapath: the [`Factors`] plus the reciprocal
/// gains `g1 = 1/t`, `g2 = 1/t1`, so that compensation multiplies and never
/// divides per sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActiveFactors {
    pub f: Factors,
    pub g1: f64,
    pub g2: f64,
}

impl ActiveFactors {
    /// Derives the reciprocal gains.
    pub fn new(f: Factors) -> Self {
        ActiveFactors { f, g1: 1.0 / f.t, g2: 1.0 / f.t1 }
    }
}
