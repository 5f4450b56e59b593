//! Reproduction of the paper's experiments (Tables II, III, IV, VI and the
//! data of Figs. 5 and 6) from the sensor parameters it publishes.
//!
//! Set-up, chosen where the paper is silent (see `docs/paper-reproduction.md`):
//! electrical frequency 2 kHz (the paper's), sample rate 1 MHz, so one
//! cycle is 500 samples; the default 16-bit ±0.1 V ADC; no noise; θ starts
//! at 0. The batch method runs on one recorded cycle. The online calibrator
//! runs on a 0.3 s trace at 1997 Hz (the same sensor, with a sampling clock
//! not locked to the rotation, as in a real drive; at exactly 500 samples a
//! cycle the ADC's rounding pattern repeats every cycle and no averaging
//! removes it, see the docs).

use serde::Serialize;

use crate::eval;
use amrcomp_model::batch::{self, BatchFactors};
use amrcomp_model::fxp::PipelineConfig;
use amrcomp_model::maxmin;
use amrcomp_model::metrics::{error_spectrum, max_abs_err_deg, theta_deg, wrap_err_deg, SpectrumLine};
use amrcomp_model::ModelError;

use amrcomp_model::sensor::{Bridge, Harmonic, SensorSpec, Trace};

/// Electrical frequency of the paper's simulations, Hz.
pub const F_ELEC_HZ: f64 = 2000.0;
/// Sample rate chosen for the reproduction, Hz.
pub const FS_HZ: f64 = 1.0e6;
/// Samples in one recorded cycle (FS / F).
pub const CYCLE: usize = 500;
/// Electrical frequency of the online runs, Hz.
pub const F_ONLINE_HZ: f64 = 2000.0;
/// Samples of each online run.
pub const ONLINE_SAMPLES: usize = 300_000;

/// What the paper publishes for one case.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Published {
    pub offset_after_v: [f64; 2],
    pub amplitude_after_v: [f64; 2],
    pub error1_deg: f64,
    pub error2_deg: f64,
    pub error3_deg: f64,
}

/// One simulated case of Tables II–IV: the sensor's offsets and amplitudes
/// ("before" columns) and the published results.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PaperCase {
    pub case: u32,
    pub offset_v: [f64; 2],
    pub amplitude_v: [f64; 2],
    pub published: Published,
}

const fn case(n: u32, o: [f64; 2], a: [f64; 2], oa: [f64; 2], e: [f64; 3]) -> PaperCase {
    PaperCase {
        case: n,
        offset_v: o,
        amplitude_v: a,
        published: Published {
            offset_after_v: oa,
            // Table III: both bridges end at the same amplitude, the "after" column.
            amplitude_after_v: [0.0, 0.0],
            error1_deg: e[0],
            error2_deg: e[1],
            error3_deg: e[2],
        },
    }
}

/// Tables II, III and IV.
pub fn cases() -> [PaperCase; 5] {
    let mut c = [
        case(1, [-0.8e-3, 2.2e-3], [68.0e-3, 68.1e-3], [0.7e-6, -1.3e-6], [1.01, 0.03, 0.0017]),
        case(2, [-3.4e-3, 3.9e-3], [68.7e-3, 67.8e-3], [3.0e-6, -0.6e-6], [2.38, 0.19, 0.0029]),
        case(3, [-6.4e-3, -1.9e-3], [68.2e-3, 68.1e-3], [4.0e-6, 2.3e-6], [2.83, 0.01, 0.0051]),
        case(4, [1.4e-3, 0.1e-3], [68.4e-3, 67.1e-3], [3.8e-6, 0.2e-6], [0.81, 0.28, 0.0038]),
        case(5, [4.8e-3, -3.8e-3], [68.9e-3, 66.1e-3], [-17e-6, -3.8e-6], [3.21, 0.61, 0.01]),
    ];
    let after = [68.1e-3, 68.2e-3, 68.2e-3, 67.8e-3, 67.5e-3];
    for (k, a) in c.iter_mut().zip(after) {
        k.published.amplitude_after_v = [a, a];
    }
    c
}

/// The sensor of a case, at the given speed and length.
pub fn case_sensor(c: &PaperCase, speed_hz: f64, samples: usize) -> SensorSpec {
    SensorSpec::simple(c.offset_v[0], c.offset_v[1], c.amplitude_v[0], c.amplitude_v[1], speed_hz, FS_HZ, samples)
}

/// Max angle error per electrical cycle from reset, the calibrator's (f64
/// and fixed-point) and the oracle's, for the convergence figure.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Convergence {
    pub float_deg: Vec<f64>,
    pub fixed_deg: Vec<f64>,
    pub oracle_deg: Vec<f64>,
}

/// Cycles of [`Convergence`] kept for the figure.
pub const CONVERGENCE_CYCLES: usize = 40;

impl Convergence {
    /// The first [`CONVERGENCE_CYCLES`] cycles of two scored runs of one trace.
    pub fn of(float: &crate::goals::Scored, fixed: &crate::goals::Scored) -> Self {
        let k = CONVERGENCE_CYCLES.min(float.cycles.len()).min(fixed.cycles.len());
        Convergence {
            float_deg: float.cycles.max_deg[..k].to_vec(),
            fixed_deg: fixed.cycles.max_deg[..k].to_vec(),
            oracle_deg: float.cycles.oracle_max_deg[..k].to_vec(),
        }
    }
}

/// The online calibrator on a case, scored from reset: the errors are over
/// the second half of the trace (the steady state), beside the cycle the
/// run settled in and the first CONVERGED sample.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OnlineResult {
    pub offset_after_v: [f64; 2],
    pub amplitude_after_v: [f64; 2],
    pub error2_deg: f64,
    pub error3_deg: f64,
    /// The oracle (true offsets and amplitudes) over the same samples.
    pub oracle_deg: f64,
    pub settled_cycle: Option<usize>,
    pub converged_at: Option<u64>,
    pub updates: u64,
    /// The bit-accurate fixed-point model on the same trace.
    pub fixed_error3_deg: f64,
    pub fixed_settled_cycle: Option<usize>,
    pub fixed_converged_at: Option<u64>,
    /// Per-cycle errors from reset.
    pub convergence: Convergence,
}

/// Results of one case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseResult {
    pub case: u32,
    pub offset_before_v: [f64; 2],
    /// Residual offset of the compensated cycle (its mean), V.
    pub offset_after_v: [f64; 2],
    /// Fundamental amplitude of the raw cycle, V.
    pub amplitude_before_v: [f64; 2],
    /// Fundamental amplitude of the compensated cycle, V.
    pub amplitude_after_v: [f64; 2],
    pub error1_deg: f64,
    pub error2_deg: f64,
    pub error3_deg: f64,
    pub batch: BatchSummary,
    pub online: OnlineResult,
    pub published: Published,
}

/// The batch factors as found.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BatchSummary {
    pub offset_v: [f64; 2],
    pub t: [f64; 2],
    pub mean_r_v2: f64,
}

/// Mean and fundamental amplitude of one cycle of a signal, given the true
/// electrical angle of each sample.
fn mean_and_fundamental(v: &[f64], theta_deg: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let (mut c, mut s) = (0.0, 0.0);
    for (&x, &th) in v.iter().zip(theta_deg) {
        let phi = 2.0 * th.to_radians();
        c += x * phi.cos();
        s += x * phi.sin();
    }
    (mean, 2.0 * (c * c + s * s).sqrt() / n)
}

/// θ of every sample of a trace after a point-wise compensation.
fn thetas(tr: &Trace, f: impl Fn(f64, f64) -> (f64, f64)) -> Vec<f64> {
    tr.vout1
        .iter()
        .zip(&tr.vout2)
        .map(|(&a, &b)| {
            let (x, y) = f(a, b);
            theta_deg(x, y)
        })
        .collect()
}

/// The three stages of the paper on a trace and a factor set: errors per sample.
pub fn stage_errors(tr: &Trace, bf: &BatchFactors) -> [Vec<f64>; 3] {
    let truth = tr.theta_deg.as_deref().unwrap_or(&[]);
    let err = |th: Vec<f64>| th.iter().zip(truth).map(|(&e, &t)| wrap_err_deg(e, t)).collect::<Vec<f64>>();
    [
        err(thetas(tr, |a, b| (a, b))),
        err(thetas(tr, |a, b| bf.offset_only(a, b))),
        err(thetas(tr, |a, b| bf.compensate(a, b))),
    ]
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, &x| m.max(x.abs()))
}

/// Runs one case: the batch method on one cycle, the online calibrator on a
/// long trace.
///
/// # Errors
/// Propagates estimator errors (none on the paper's parameters).
pub fn run_case(c: &PaperCase, cfg: &PipelineConfig) -> Result<CaseResult, ModelError> {
    let cyc = case_sensor(c, F_ELEC_HZ, CYCLE).simulate()?.trace;
    let bf = batch::estimate(&cyc.vout1, &cyc.vout2)?;
    let th = cyc.theta_deg.clone().unwrap_or_default();
    let comp: Vec<(f64, f64)> = cyc.vout1.iter().zip(&cyc.vout2).map(|(&a, &b)| bf.compensate(a, b)).collect();
    let (c1, c2): (Vec<f64>, Vec<f64>) = comp.into_iter().unzip();
    let (m1, f1) = mean_and_fundamental(&c1, &th);
    let (m2, f2) = mean_and_fundamental(&c2, &th);
    let (_, r1) = mean_and_fundamental(&cyc.vout1, &th);
    let (_, r2) = mean_and_fundamental(&cyc.vout2, &th);
    let [e1, e2, e3] = stage_errors(&cyc, &bf);
    // Residual offset after compensation: the mean of the offset-compensated
    // (not the gain-scaled) cycle, so that it is in the sensor's volts.
    let online = run_online(c, cfg)?;
    Ok(CaseResult {
        case: c.case,
        offset_before_v: c.offset_v,
        offset_after_v: [m1 * bf.t, m2 * bf.t1],
        amplitude_before_v: [r1, r2],
        amplitude_after_v: [f1, f2],
        error1_deg: max_abs(&e1),
        error2_deg: max_abs(&e2),
        error3_deg: max_abs(&e3),
        batch: BatchSummary { offset_v: [bf.offset1_v, bf.offset2_v], t: [bf.t, bf.t1], mean_r_v2: bf.mean_r_v2 },
        online,
        published: c.published,
    })
}

fn run_online(c: &PaperCase, cfg: &PipelineConfig) -> Result<OnlineResult, ModelError> {
    use crate::goals;
    let sim = case_sensor(c, F_ONLINE_HZ, ONLINE_SAMPLES).simulate()?;
    let run = eval::run(&sim.trace, &cfg.calibrator_config())?;
    let fx = eval::run_fixed(&sim.trace, cfg)?;
    let none = || ModelError::Degenerate("no true angle".into());
    let e = eval::errors(&sim.trace, &run, Some(&sim.truth)).ok_or_else(none)?;
    let ef = eval::errors(&sim.trace, &fx.run, Some(&sim.truth)).ok_or_else(none)?;
    let (h, hf) = (e.second_half.ok_or_else(none)?, ef.second_half.ok_or_else(none)?);
    let scored = |r: &eval::Run, acq| {
        let th: Vec<f64> = r.outputs.iter().map(|o| o.theta_deg).collect();
        let st: Vec<u16> = r.outputs.iter().map(|o| o.status).collect();
        goals::score(&sim, &th, &st, acq)
    };
    let f = run.factors;
    let (a1, a2) = (c.amplitude_v[0] / f.t, c.amplitude_v[1] / f.t1);
    Ok(OnlineResult {
        offset_after_v: [c.offset_v[0] - f.offset1_v, c.offset_v[1] - f.offset2_v],
        amplitude_after_v: [a1, a2],
        error2_deg: h.offset_compensated,
        error3_deg: h.compensated,
        oracle_deg: h.oracle.unwrap_or(f64::NAN),
        settled_cycle: e.settled_cycle,
        converged_at: run.converged_at,
        updates: run.updates,
        fixed_error3_deg: hf.compensated,
        fixed_settled_cycle: ef.settled_cycle,
        fixed_converged_at: fx.run.converged_at,
        convergence: Convergence::of(&scored(&run, 1), &scored(&fx.run, 1)),
    })
}

/// Fig. 5: error spectra of case 5 at the three stages, over 16 cycles.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spectra {
    /// Electrical frequency, Hz: harmonic k is at k·this.
    pub f_elec_hz: f64,
    pub uncompensated: Vec<SpectrumLineOut>,
    pub offset_compensated: Vec<SpectrumLineOut>,
    pub compensated: Vec<SpectrumLineOut>,
}

/// A spectrum line, serialisable.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SpectrumLineOut {
    pub harmonic: usize,
    pub freq_hz: f64,
    pub amplitude_deg: f64,
}

fn out(v: Vec<SpectrumLine>) -> Vec<SpectrumLineOut> {
    v.into_iter()
        .map(|l| SpectrumLineOut {
            harmonic: l.harmonic,
            freq_hz: l.harmonic as f64 * F_ELEC_HZ,
            amplitude_deg: l.amplitude_deg,
        })
        .collect()
}

/// Fig. 5 and Fig. 6 data for a case: spectra over 16 cycles, and one
/// cycle's Lissajous curves at the three stages.
///
/// # Errors
/// Propagates estimator errors.
pub fn figures(c: &PaperCase) -> Result<(Spectra, Lissajous), ModelError> {
    const CYCLES: usize = 16;
    let cyc = case_sensor(c, F_ELEC_HZ, CYCLE).simulate()?.trace;
    let bf = batch::estimate(&cyc.vout1, &cyc.vout2)?;
    let long = case_sensor(c, F_ELEC_HZ, CYCLE * CYCLES).simulate()?.trace;
    let [a, b, cc] = stage_errors(&long, &bf);
    let spectra = Spectra {
        f_elec_hz: F_ELEC_HZ,
        uncompensated: out(error_spectrum(&a, CYCLES, 10)),
        offset_compensated: out(error_spectrum(&b, CYCLES, 10)),
        compensated: out(error_spectrum(&cc, CYCLES, 10)),
    };
    let pts = |f: &dyn Fn(f64, f64) -> (f64, f64)| cyc.vout1.iter().zip(&cyc.vout2).map(|(&x, &y)| f(x, y)).collect();
    let liss = Lissajous {
        raw: pts(&|x, y| (x, y)),
        offset_compensated: pts(&|x, y| bf.offset_only(x, y)),
        compensated: pts(&|x, y| bf.compensate(x, y)),
    };
    Ok((spectra, liss))
}

/// Fig. 6 data: one cycle at three stages, (vout1, vout2) in volts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Lissajous {
    pub raw: Vec<(f64, f64)>,
    pub offset_compensated: Vec<(f64, f64)>,
    pub compensated: Vec<(f64, f64)>,
}

/// The stand-in for the paper's commercial "sensor 1" of Tables V/VI, whose
/// raw data are not published: offsets, a small imbalance and a common 3rd
/// harmonic chosen so that its errors land near the paper's E1–E3. One
/// cycle of 360 samples (1° electrical apart).
pub fn table6_sensor() -> SensorSpec {
    // A 3rd harmonic of opposite sign in the two bridges turns the
    // Lissajous circle into a rounded square: an angle error at 4× the
    // electrical frequency that no offset or gain removes (the paper's E3).
    let h = |phase_deg| vec![Harmonic { order: 3, rel_amplitude: 0.0035, phase_deg }];
    let mut s = SensorSpec::simple(1.3e-3, -1.4e-3, 67.97e-3, 68.03e-3, F_ELEC_HZ, F_ELEC_HZ * 360.0, 360);
    s.bridge1 = Bridge { harmonics: h(0.0), ..s.bridge1 };
    s.bridge2 = Bridge { harmonics: h(180.0), ..s.bridge2 };
    s
}

/// One row of Table VI.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Table6Row {
    pub e1_deg: f64,
    pub e2_deg: f64,
    pub e3_deg: f64,
    pub e4_deg: f64,
    pub e5_deg: f64,
}

/// Table VI, our run and the paper's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Table6 {
    /// Case 1: the sampled extremes are at the true extreme angles.
    pub case1: Table6Row,
    /// Case 2: the samples within 4° (magnetic) of each bridge's maximum
    /// were not acquired, so the largest sample seen is about 4° off.
    pub case2: Table6Row,
    /// Magnetic degrees of the gap around each maximum in case 2.
    pub miss_deg: f64,
    pub published_case1: Table6Row,
    pub published_case2: Table6Row,
}

fn table6_row(tr: &Trace, keep: &[usize]) -> Result<Table6Row, ModelError> {
    let sub = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let v1 = sub(&tr.vout1);
    let v2 = sub(&tr.vout2);
    let bf = batch::estimate(&v1, &v2)?;
    let mm = maxmin::estimate(&v1, &v2)?;
    // Errors are taken over the whole cycle: the factors come from the
    // samples acquired, the angle error is what the sensor then shows everywhere.
    let [e1, e2, e3] = stage_errors(tr, &bf);
    let truth = tr.theta_deg.as_deref().unwrap_or(&[]);
    let e = |f: &dyn Fn(f64, f64) -> (f64, f64)| {
        max_abs_err_deg(&thetas(tr, f), truth, 0).ok_or_else(|| ModelError::Degenerate("empty cycle".into()))
    };
    Ok(Table6Row {
        e1_deg: max_abs(&e1),
        e2_deg: max_abs(&e2),
        e3_deg: max_abs(&e3),
        e4_deg: e(&|a, b| mm.offset_only(a, b))?,
        e5_deg: e(&|a, b| mm.compensate(a, b))?,
    })
}

/// Runs the Table VI experiment.
///
/// # Errors
/// Propagates estimator errors.
pub fn table6() -> Result<Table6, ModelError> {
    const MISS_DEG: f64 = 4.0;
    let tr = table6_sensor().simulate()?.trace;
    let all: Vec<usize> = (0..tr.len()).collect();
    // Electrical angle of sample i is i degrees; bridge 1 peaks at 0°,
    // bridge 2 at 90°. Drop the samples within 2·MISS_DEG electrical of both
    // maxima (the minima are still seen), so the largest sample of each
    // bridge is MISS_DEG magnetic off its peak.
    let miss = (2.0 * MISS_DEG) as i64;
    let near = |i: usize, peak: i64| {
        let d = (i as i64 - peak).rem_euclid(360);
        d < miss || d > 360 - miss
    };
    let mut keep: Vec<usize> = all.iter().copied().filter(|&i| !near(i, 0) && !near(i, 90)).collect();
    if keep.len() % 2 == 1 {
        keep.pop();
    }
    let p = |e: [f64; 5]| Table6Row { e1_deg: e[0], e2_deg: e[1], e3_deg: e[2], e4_deg: e[3], e5_deg: e[4] };
    Ok(Table6 {
        case1: table6_row(&tr, &all)?,
        case2: table6_row(&tr, &keep)?,
        miss_deg: MISS_DEG,
        published_case1: p([0.8635, 0.1138, 0.1005, 0.0800, 0.0816]),
        published_case2: p([0.8635, 0.1161, 0.1141, 0.2492, 0.2144]),
    })
}
