//! The factor set of the online calibrator and its derived quantities.

use serde::{Deserialize, Serialize};

/// Compensation factors, as the paper names them, and the phase term.
///
/// The compensated output is `vout1ca = (vout1 − offset1_v) / t` and
/// `vout2ca = (vout2 − offset2_v) / (t1·cos α) − vout1ca·tan α`; with correct
/// factors it lies on the circle of radius `sqrt(mean_r_v2)`, where
/// `mean_r_v2 = (A1² + A2²) / 2` is the paper's mean(R) over a uniformly
/// sampled cycle, and `t = A1 / sqrt(mean_r_v2)`, `t1 = A2 / sqrt(mean_r_v2)`
/// (eq. 7–10). `sin_alpha` is `sin α` of a bridge 2 that reads
/// `A2·sin(φ + α)` (zero, and not written, in the paper's method).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Factors {
    pub offset1_v: f64,
    pub offset2_v: f64,
    pub t: f64,
    pub t1: f64,
    pub mean_r_v2: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub sin_alpha: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// Largest |sin α| the phase term accepts (α of 15°, far beyond an AMR
/// bridge's few degrees); an estimate beyond it is rejected as singular.
pub const SIN_ALPHA_MAX: f64 = 0.258_819_045_102_520_76;

impl Default for Factors {
    /// No offset, no imbalance, no phase error, mean(R) of a 68 mV bridge
    /// (the paper's).
    fn default() -> Self {
        Factors { offset1_v: 0.0, offset2_v: 0.0, t: 1.0, t1: 1.0, mean_r_v2: 0.068 * 0.068, sin_alpha: 0.0 }
    }
}

impl Factors {
    /// Builds the factors of a sensor with known offsets and amplitudes.
    pub fn from_sensor(o1: f64, o2: f64, a1: f64, a2: f64) -> Self {
        let r = 0.5 * (a1 * a1 + a2 * a2);
        Factors { offset1_v: o1, offset2_v: o2, t: a1 / r.sqrt(), t1: a2 / r.sqrt(), mean_r_v2: r, sin_alpha: 0.0 }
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

    /// True when every field is finite, the gains and radius positive and
    /// `|sin_alpha| ≤` `SIN_ALPHA_MAX` (sin 15°).
    pub fn is_valid(&self) -> bool {
        [self.offset1_v, self.offset2_v, self.t, self.t1, self.mean_r_v2].iter().all(|v| v.is_finite())
            && self.t > 0.0
            && self.t1 > 0.0
            && self.mean_r_v2 > 0.0
            && self.sin_alpha.abs() <= SIN_ALPHA_MAX
    }

    /// `cos α`.
    pub fn cos_alpha(&self) -> f64 {
        (1.0 - self.sin_alpha * self.sin_alpha).sqrt()
    }
}

/// Factors in force in the datapath: the [`Factors`] plus the reciprocal
/// gains `g1 = 1/t`, `g2 = 1/(t1·cos α)` and the phase term `k = tan α`, so
/// that compensation multiplies and never divides per sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActiveFactors {
    pub f: Factors,
    pub g1: f64,
    pub g2: f64,
    pub k: f64,
}

impl ActiveFactors {
    /// Derives the reciprocal gains and the phase term (exactly `1/t1` and
    /// 0 without a phase error).
    pub fn new(f: Factors) -> Self {
        let c = f.cos_alpha();
        ActiveFactors { f, g1: 1.0 / f.t, g2: 1.0 / (f.t1 * c), k: f.sin_alpha / c }
    }
}
