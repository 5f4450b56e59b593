//! Running a trace through the calibrator and scoring it.

use serde::Serialize;

use amrcomp_model::metrics::{max_abs_err_deg, rms_err_deg, theta_deg};
use amrcomp_model::sensor::{Trace, TrueParams};
use amrcomp_model::Factors;
use amrcomp_model::ModelError;
use amrcomp_model::{Calibrator, CalibratorConfig, Output};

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

/// Errors of a run over one range of samples (from `from_sample` to the
/// end), degrees.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RangeErrors {
    pub from_sample: usize,
    /// Max |error| of the compensated θ, and its rms.
    pub compensated: f64,
    pub compensated_rms: f64,
    /// Max |error| with the offsets compensated only.
    pub offset_compensated: f64,
    /// Max |error| of the oracle over the same samples, when the trace
    /// carries its true parameters.
    pub oracle: Option<f64>,
}

/// Angle errors of a run against the true angle, scored from reset.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Errors {
    /// Raw atan2 of the uncompensated trace, all samples.
    pub uncompensated: f64,
    /// The first electrical cycle from which every cycle's max error stays
    /// within 1.25× the reference's + 0.0005° ([`crate::settle`]), and its
    /// first sample; `None`: never.
    pub settled_cycle: Option<usize>,
    pub settled_at_sample: Option<usize>,
    /// What the cycles are compared with: `"oracle"` (true factors of each
    /// instant, when the trace carries them) or `"steady state"` (the run's
    /// own median per-cycle max over the second half, when it does not).
    pub settle_reference: &'static str,
    /// The same errors over fixed ranges: from the settled cycle on, from
    /// electrical cycle 4 on, over the second half, and from the first
    /// CONVERGED sample on; `None` when the range is empty.
    pub after_settle: Option<RangeErrors>,
    pub after_cycle_4: Option<RangeErrors>,
    pub second_half: Option<RangeErrors>,
    pub after_converged: Option<RangeErrors>,
}

/// Scores a run from reset; `None` when the trace has no true angle.
/// `truth` (the true offsets and amplitudes of each sample) adds the oracle.
pub fn errors(trace: &Trace, run: &Run, truth: Option<&TrueParams>) -> Option<Errors> {
    let theta = trace.theta_deg.as_ref()?;
    let n = trace.len();
    let raw: Vec<f64> = trace.vout1.iter().zip(&trace.vout2).map(|(&a, &b)| theta_deg(a, b)).collect();
    let oc: Vec<f64> = run.outputs.iter().map(|o| theta_deg(o.vout1c, o.vout2c)).collect();
    let th: Vec<f64> = run.outputs.iter().map(|o| o.theta_deg).collect();
    let oracle = truth.map(|t| oracle_theta(trace, t));
    let (cycles, reference) = match &oracle {
        Some(o) => (crate::settle::cycle_errors(theta, &th, o), "oracle"),
        None => {
            // No oracle: each cycle against the run's own steady state.
            let mut c = crate::settle::cycle_errors(theta, &th, &th);
            let half = c.start.partition_point(|&s| s < n / 2);
            let mut tail: Vec<f64> = c.max_deg[half..].to_vec();
            tail.sort_by(f64::total_cmp);
            let med = tail.get(tail.len() / 2).copied().unwrap_or(0.0);
            c.oracle_max_deg.iter_mut().for_each(|v| *v = med);
            (c, "steady state")
        }
    };
    let settled_cycle = cycles.settled();
    let range = |from: Option<usize>| {
        let from = from.filter(|&f| f < n)?;
        Some(RangeErrors {
            from_sample: from,
            compensated: max_abs_err_deg(&th, theta, from)?,
            compensated_rms: rms_err_deg(&th, theta, from)?,
            offset_compensated: max_abs_err_deg(&oc, theta, from)?,
            oracle: oracle.as_ref().and_then(|o| max_abs_err_deg(o, theta, from)),
        })
    };
    Some(Errors {
        uncompensated: max_abs_err_deg(&raw, theta, 0)?,
        settled_cycle,
        settled_at_sample: settled_cycle.map(|c| cycles.start[c]),
        settle_reference: reference,
        after_settle: range(settled_cycle.map(|c| cycles.start[c])),
        after_cycle_4: range(cycles.start.get(4).copied()),
        second_half: range(Some(n / 2)),
        after_converged: range(run.converged_at.map(|c| c as usize)),
    })
}

/// The oracle: each sample compensated with the true offsets, amplitudes
/// and phase shift α of that instant (`y' = (y − x·sin α) / cos α` on the
/// normalised bridges; without α, exactly the offsets and amplitudes).
/// Returns θ in degrees per sample.
pub fn oracle_theta(trace: &Trace, truth: &TrueParams) -> Vec<f64> {
    theta_with(trace, truth, truth.alpha_rad)
}

/// True offset-and-gain compensation only (the paper's oracle): what a
/// calibrator without the phase term reaches at best.
pub fn gain_oracle_theta(trace: &Trace, truth: &TrueParams) -> Vec<f64> {
    theta_with(trace, truth, 0.0)
}

fn theta_with(trace: &Trace, truth: &TrueParams, alpha_rad: f64) -> Vec<f64> {
    let (s, c) = alpha_rad.sin_cos();
    (0..trace.len())
        .map(|i| {
            let x = (trace.vout1[i] - truth.offset1_v[i]) / truth.amplitude1_v[i];
            let y = (trace.vout2[i] - truth.offset2_v[i]) / truth.amplitude2_v[i];
            theta_deg(x, (y - x * s) / c)
        })
        .collect()
}

/// A run of the fixed-point model: the same [`Run`] (outputs converted to
/// volts and degrees, exactly) plus the raw integer outputs and factors.
#[derive(Clone, Debug, PartialEq)]
pub struct FxRun {
    pub run: Run,
    pub raw: Vec<amrcomp_model::fxp::FxOutput>,
    pub raw_factors: amrcomp_model::fxp::FxFactors,
    /// Factor registers after each accepted update, with the index of the
    /// first sample that uses them (the reset values at sample 0 first).
    pub updates: Vec<(u64, amrcomp_model::fxp::FxFactors)>,
}

/// Converts one raw output to volts and degrees.
pub fn fx_output_volts(cfg: &amrcomp_model::fxp::PipelineConfig, o: &amrcomp_model::fxp::FxOutput) -> Output {
    let lsb = cfg.lsb_v();
    let c = lsb * (-(cfg.comp_frac_bits as f64)).exp2();
    let x = lsb * (-(cfg.offset_frac_bits as f64)).exp2();
    Output {
        vout1ca: o.xca as f64 * c,
        vout2ca: o.yca as f64 * c,
        vout1c: o.xc as f64 * x,
        vout2c: o.yc as f64 * x,
        theta_deg: amrcomp_model::fxp::factors::theta_code_deg(cfg, o.theta),
        status: o.status,
    }
}

/// Streams a trace (volts, converted to codes by the config's ADC) through
/// a fresh fixed-point calibrator.
///
/// # Errors
/// The first invalid field of `cfg`.
pub fn run_fixed(trace: &Trace, cfg: &amrcomp_model::fxp::PipelineConfig) -> Result<FxRun, ModelError> {
    let codes: Vec<(i64, i64)> = {
        let adc = cfg.adc();
        trace.vout1.iter().zip(&trace.vout2).map(|(&a, &b)| (adc.code(a), adc.code(b))).collect()
    };
    run_codes(&codes, cfg)
}

/// Streams ADC codes through a fresh fixed-point calibrator.
///
/// # Errors
/// The first invalid field of `cfg`.
pub fn run_codes(codes: &[(i64, i64)], cfg: &amrcomp_model::fxp::PipelineConfig) -> Result<FxRun, ModelError> {
    let mut cal = amrcomp_model::fxp::FxCalibrator::new(cfg.clone())?;
    let mut raw = Vec::with_capacity(codes.len());
    let mut updates = vec![(0, cal.factors())];
    for (i, &(x, y)) in codes.iter().enumerate() {
        let o = cal.step(x, y);
        if o.status & amrcomp_model::status::UPDATED != 0 {
            updates.push((i as u64, cal.factors()));
        }
        raw.push(o);
    }
    let outputs = raw.iter().map(|o| fx_output_volts(cfg, o)).collect();
    let f = cal.factors();
    Ok(FxRun {
        run: Run { outputs, factors: f.to_volts(cfg), updates: cal.updates(), converged_at: cal.first_converged() },
        raw,
        raw_factors: f,
        updates,
    })
}
