//! Running a trace through the calibrator and scoring it.

use crate::error::ModelError;
use crate::metrics::{max_abs_err_deg, rms_err_deg, theta_deg};
use crate::online::{Calibrator, CalibratorConfig, Output};
use crate::sensor::{Trace, TrueParams};
use crate::Factors;

/// Everything a run of the calibrator over a trace gives.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub outputs: Vec<Output>,
    pub factors: Factors,
    pub updates: u64,
    /// First sample flagged converged.
    pub converged_at: Option<u64>,
}

/// Streams a trace through a fresh calibrator.
///
/// # Errors
/// The first invalid field of `cfg`.
pub fn run(trace: &Trace, cfg: &CalibratorConfig) -> Result<Run, ModelError> {
    let mut cal = Calibrator::new(cfg.clone())?;
    let outputs = trace.vout1.iter().zip(&trace.vout2).map(|(&a, &b)| cal.step(a, b)).collect();
    Ok(Run { outputs, factors: cal.factors(), updates: cal.updates(), converged_at: cal.first_converged() })
}

/// Max angle errors of a run against the true angle, degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Errors {
    /// Raw atan2 of the uncompensated trace, all samples.
    pub uncompensated: f64,
    /// Offset-only compensation with the factors in force, from convergence on.
    pub offset_compensated: f64,
    /// Full compensation, from convergence on.
    pub compensated: f64,
    /// RMS of the full compensation, from convergence on.
    pub compensated_rms: f64,
    /// First sample the errors after compensation are taken from.
    pub from_sample: usize,
}

/// Scores a run; `None` when the trace has no true angle.
pub fn errors(trace: &Trace, run: &Run) -> Option<Errors> {
    let truth = trace.theta_deg.as_ref()?;
    let raw: Vec<f64> = trace.vout1.iter().zip(&trace.vout2).map(|(&a, &b)| theta_deg(a, b)).collect();
    let from = run.converged_at.map_or(trace.len(), |c| c as usize);
    let oc: Vec<f64> = run.outputs.iter().map(|o| theta_deg(o.vout1c, o.vout2c)).collect();
    let th: Vec<f64> = run.outputs.iter().map(|o| o.theta_deg).collect();
    Some(Errors {
        uncompensated: max_abs_err_deg(&raw, truth, 0),
        offset_compensated: max_abs_err_deg(&oc, truth, from),
        compensated: max_abs_err_deg(&th, truth, from),
        compensated_rms: rms_err_deg(&th, truth, from),
        from_sample: from,
    })
}

/// The oracle: each sample compensated with the true offsets and
/// amplitudes of that instant. Returns θ in degrees per sample.
pub fn oracle_theta(trace: &Trace, truth: &TrueParams) -> Vec<f64> {
    (0..trace.len())
        .map(|i| {
            let x = (trace.vout1[i] - truth.offset1_v[i]) / truth.amplitude1_v[i];
            let y = (trace.vout2[i] - truth.offset2_v[i]) / truth.amplitude2_v[i];
            theta_deg(x, y)
        })
        .collect()
}
