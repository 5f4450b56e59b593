//! Word-length exploration: the accuracy of a pipeline configuration over an
//! evaluation set (the paper's five cases and simulated stress traces).
//!
//! For each trace the fixed-point model runs from reset; the error metrics
//! are taken over the second half of each trace (a fixed range, whatever
//! the model reports), and each trace's settle cycle (the first electrical
//! cycle from which every cycle's max error stays within 1.25× the
//! oracle's + 0.0005°, [`amrcomp_eval::settle`]) is reported beside them.
//!
//! The traces are not held: each configuration streams each trace from its
//! sensor description ([`SensorSpec::stream`], the same samples bit for bit
//! as [`SensorSpec::simulate`]) through the model and scores it in constant
//! memory ([`amrcomp_eval::settle::SettleTracker`]; the second half starts at a
//! sample known from the description's length), so a sweep's memory does
//! not grow with `evaluation.samples`. The price is one simulation per
//! configuration and trace instead of one per trace.

use serde::{Deserialize, Serialize};

use amrcomp_eval::eval;
use amrcomp_model::fxp::PipelineConfig;
use amrcomp_model::metrics::{theta_deg, wrap_err_deg};
use amrcomp_model::sensor::SensorSpec;
use amrcomp_model::ModelError;

/// One trace of the evaluation set.
#[derive(Clone, Debug, Serialize)]
pub struct EvalTrace {
    pub name: String,
    pub spec: SensorSpec,
}

/// The default evaluation set: the paper's five cases (no noise, 2 kHz)
/// and the stress set, each cut to `samples` samples.
pub fn default_set(samples: usize) -> Vec<EvalTrace> {
    let mut v: Vec<EvalTrace> = amrcomp_eval::paper::cases()
        .iter()
        .map(|c| EvalTrace {
            name: format!("paper-case-{}", c.case),
            spec: amrcomp_eval::paper::case_sensor(c, amrcomp_eval::paper::F_ONLINE_HZ, samples),
        })
        .collect();
    for (n, mut s) in amrcomp_eval::evalset::stress_set() {
        let total: f64 = samples as f64 / s.sample_rate_hz;
        // Keep the profile's shape, compressed to the requested length.
        let full = s.sample_count() as f64 / s.sample_rate_hz;
        let k = (total / full).min(1.0);
        for seg in &mut s.rotation {
            scale_segment(seg, k);
        }
        v.push(EvalTrace { name: n.to_string(), spec: s });
    }
    v
}

fn scale_segment(seg: &mut amrcomp_model::sensor::Segment, k: f64) {
    use amrcomp_model::sensor::Segment::*;
    match seg {
        Constant { duration_s, .. } | Ramp { duration_s, .. } | Hold { duration_s } | Wobble { duration_s, .. } => {
            *duration_s *= k
        }
        Sweep { duration_s, .. } => *duration_s *= k,
    }
}

/// A word-length field the search narrows, from `wide` towards `narrow`
/// (which may be the larger number: more dropped bits are narrower).
#[derive(Clone, Debug)]
pub struct Knob {
    pub field: String,
    pub wide: u32,
    pub narrow: u32,
}

impl Knob {
    /// A knob over `wide..=narrow`.
    pub fn new(field: &str, wide: u32, narrow: u32) -> Knob {
        Knob { field: field.to_string(), wide, narrow }
    }

    /// The values from wide to narrow.
    pub fn values(&self) -> Vec<u32> {
        if self.narrow <= self.wide {
            (self.narrow..=self.wide).rev().collect()
        } else {
            (self.wide..=self.narrow).collect()
        }
    }
}

/// The default search space: every word length of the pipeline, from a wide
/// start (at least the default's precision everywhere) to the narrowest
/// value the configuration allows. Algorithm parameters (window, smoothing,
/// thresholds) are not word lengths and stay as configured.
pub fn default_knobs() -> Vec<Knob> {
    vec![
        Knob::new("offset_frac_bits", 12, 0),
        Knob::new("comp_frac_bits", 8, 0),
        Knob::new("est_drop_bits", 0, 16),
        Knob::new("gain_frac_bits", 26, 8),
        Knob::new("t_frac_bits", 26, 8),
        Knob::new("r_frac_bits", 6, 0),
        Knob::new("div_frac_bits", 22, 4),
        Knob::new("axis_frac_bits", 10, 0),
        Knob::new("cordic_iterations", 26, 4),
        Knob::new("cordic_guard_bits", 8, 0),
        Knob::new("angle_bits", 24, 8),
    ]
}

/// Accuracy of one configuration over a set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Accuracy {
    /// Largest |θ error| over the second half of every trace, degrees.
    pub max_deg: f64,
    /// RMS θ error over the second half of every trace, degrees.
    pub rms_deg: f64,
    /// Largest |θ − θ_oracle| over the second halves: the error the pipeline adds
    /// to the oracle (each analog sample compensated in f64 with the true
    /// offsets and amplitudes of its instant), so sensor noise, harmonics
    /// and α, which the oracle sees too, drop out. Degrees.
    pub excess_max_deg: f64,
    /// RMS of θ − θ_oracle over the second halves, degrees.
    pub excess_rms_deg: f64,
    /// Largest |final offset − true offset|, ADC LSB.
    pub offset_err_lsb: f64,
    /// Largest |final A1/A2 over the true one − 1|.
    pub gain_err: f64,
    /// Latest settle cycle over the traces that settle.
    pub settle_cycles: usize,
    /// Traces that never settle (their last cycle is over the bound).
    pub unsettled: usize,
}

/// The sensor descriptions of a set, checked, ready to be streamed and
/// scored many times.
pub struct Prepared {
    specs: Vec<SensorSpec>,
}

impl Prepared {
    /// The sensor descriptions, in the order of the set.
    pub fn specs(&self) -> &[SensorSpec] {
        &self.specs
    }

    /// The number of traces.
    pub fn len(&self) -> usize {
        self.specs.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.specs.is_empty()
    }
}

/// Checks every trace's sensor description.
///
/// # Errors
/// The first invalid sensor description.
pub fn prepare(set: &[EvalTrace]) -> Result<Prepared, ModelError> {
    for t in set {
        t.spec.validate()?;
    }
    Ok(Prepared { specs: set.iter().map(|t| t.spec.clone()).collect() })
}

/// One trace's share of an [`Accuracy`]: traces can be scored in any order
/// (or in parallel) and merged.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Partial {
    max_deg: f64,
    sq: f64,
    excess_max: f64,
    excess_sq: f64,
    n: usize,
    offset_err_lsb: f64,
    gain_err: f64,
    settle_cycles: usize,
    unsettled: usize,
}

impl Partial {
    /// Both shares together.
    pub fn merge(self, o: Partial) -> Partial {
        Partial {
            max_deg: self.max_deg.max(o.max_deg),
            sq: self.sq + o.sq,
            excess_max: self.excess_max.max(o.excess_max),
            excess_sq: self.excess_sq + o.excess_sq,
            n: self.n + o.n,
            offset_err_lsb: self.offset_err_lsb.max(o.offset_err_lsb),
            gain_err: self.gain_err.max(o.gain_err),
            settle_cycles: self.settle_cycles.max(o.settle_cycles),
            unsettled: self.unsettled + o.unsettled,
        }
    }

    /// The accuracy over every merged trace.
    pub fn finish(self) -> Accuracy {
        Accuracy {
            max_deg: self.max_deg,
            rms_deg: if self.n > 0 { (self.sq / self.n as f64).sqrt() } else { f64::NAN },
            excess_max_deg: self.excess_max,
            excess_rms_deg: if self.n > 0 { (self.excess_sq / self.n as f64).sqrt() } else { f64::NAN },
            offset_err_lsb: self.offset_err_lsb,
            gain_err: self.gain_err,
            settle_cycles: self.settle_cycles,
            unsettled: self.unsettled,
        }
    }
}

/// Scores a configuration on trace `i` of a prepared set.
///
/// # Errors
/// An invalid configuration.
///
/// # Panics
/// `i` out of range.
pub fn trace_accuracy(cfg: &PipelineConfig, p: &Prepared, i: usize) -> Result<Partial, ModelError> {
    let spec = &p.specs[i];
    let stream = spec.stream()?;
    let from = stream.len() / 2;
    let (lsb, adc) = (cfg.lsb_v(), cfg.adc());
    let mut cal = amrcomp_model::fxp::FxCalibrator::new(cfg.clone())?;
    let mut settle = amrcomp_eval::settle::SettleTracker::default();
    let mut a = Partial::default();
    let mut last = None;
    for (k, s) in stream.enumerate() {
        let o = cal.step(adc.code(s.vout1), adc.code(s.vout2));
        let th = eval::fx_output_volts(cfg, &o).theta_deg;
        // The oracle: the true offsets and amplitudes of the instant
        // (eval::oracle_theta, sample by sample).
        let r = theta_deg((s.vout1 - s.offset1_v) / s.amplitude1_v, (s.vout2 - s.offset2_v) / s.amplitude2_v);
        settle.push(s.theta_deg, th, r);
        if k >= from {
            let e = wrap_err_deg(th, s.theta_deg);
            a.max_deg = a.max_deg.max(e.abs());
            a.sq += e * e;
            let x = wrap_err_deg(th, r);
            a.excess_max = a.excess_max.max(x.abs());
            a.excess_sq += x * x;
            a.n += 1;
        }
        last = Some(s);
    }
    match settle.settled() {
        Some((c, _)) => a.settle_cycles = c,
        None => a.unsettled = 1,
    }
    if let Some(t) = last {
        let f = cal.factors().to_volts(cfg);
        let d1 = (f.offset1_v - t.offset1_v).abs() / lsb;
        let d2 = (f.offset2_v - t.offset2_v).abs() / lsb;
        let (a1, a2) = f.amplitudes_v();
        a.offset_err_lsb = d1.max(d2);
        a.gain_err = ((a1 / a2) / (t.amplitude1_v / t.amplitude2_v) - 1.0).abs();
    }
    Ok(a)
}

/// Scores a configuration over every trace of a set, one after the other.
///
/// # Errors
/// An invalid configuration.
pub fn accuracy(cfg: &PipelineConfig, p: &Prepared) -> Result<Accuracy, ModelError> {
    let mut a = Partial::default();
    for i in 0..p.len() {
        a = a.merge(trace_accuracy(cfg, p, i)?);
    }
    Ok(a.finish())
}
