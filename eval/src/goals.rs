//! The online-calibration goals as measurements: the families of traces
//! they are judged on, and how a run is scored from reset
//! (`docs/online-calibrator.md` states the goals and the numbers).
//!
//! Every family is a function of a few parameters, so that property tests
//! draw them at random and the report (`amrcomp paper`) runs a fixed,
//! seeded selection. A run is scored per electrical cycle against the
//! oracle ([`crate::settle`]): when it settles, its max error over the
//! second half of the trace, whether CONVERGED was ever set on a sample
//! whose error exceeded twice the oracle's max of that cycle plus 0.002°
//! ("dishonest"), and when CONVERGED first came.

use serde::Serialize;

use crate::eval;
use crate::settle::{cycle_errors, CycleErrors};
use amrcomp_model::fxp::PipelineConfig;
use amrcomp_model::metrics::wrap_err_deg;
use amrcomp_model::sensor::{Bridge, Drift, DriftModel, Segment, SensorSpec, Simulated};
use amrcomp_model::{status, Adc, Calibrator, ModelError};

/// Sample rate of every family, Hz.
pub const FS_HZ: f64 = 1.0e6;
/// CONVERGED is honest on a sample whose error is at most this many times
/// the oracle's max of its cycle plus [`HONEST_MARGIN_DEG`].
pub const HONEST_RATIO: f64 = 2.0;
/// See [`HONEST_RATIO`], degrees.
pub const HONEST_MARGIN_DEG: f64 = 0.002;

/// Which implementation runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// The f64 calibrator with the pipeline's settings.
    Float,
    /// The bit-accurate fixed-point model.
    Fixed,
}

/// A run, scored from reset.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scored {
    /// Max errors per cycle, the run's and the oracle's.
    #[serde(skip)]
    pub cycles: CycleErrors,
    /// First cycle from which every cycle is within 1.25× the oracle + 0.0005°.
    pub settled_cycle: Option<usize>,
    /// Mean samples per electrical cycle of the trace.
    pub samples_per_cycle: f64,
    /// Max |error| over the second half of the trace, the run's and the oracle's, degrees.
    pub half_max_deg: f64,
    pub half_oracle_deg: f64,
    /// First sample flagged CONVERGED.
    pub first_converged: Option<usize>,
    /// Samples flagged CONVERGED, and those of them over the honesty bound.
    pub converged_samples: usize,
    pub dishonest_samples: usize,
    /// First dishonest sample.
    pub first_dishonest: Option<usize>,
    /// Acquisitions (1 from reset, plus one per re-acquisition).
    pub acquisitions: u64,
}

impl Scored {
    /// Second-half max error over the oracle's.
    pub fn half_ratio(&self) -> f64 {
        self.half_max_deg / self.half_oracle_deg
    }

    /// The cycle within which [`Scored::settled_cycle`] falls, from the cycle
    /// holding `sample` on (`None` when it never settles after it).
    pub fn settled_after(&self, sample: usize) -> Option<usize> {
        let k0 = self.cycles.start.partition_point(|&s| s <= sample).saturating_sub(1);
        let mut c = None;
        for k in (k0..self.cycles.len()).rev() {
            if !self.cycles.within(k, crate::settle::SETTLE_RATIO, crate::settle::SETTLE_MARGIN_DEG) {
                break;
            }
            c = Some(k - k0);
        }
        c
    }
}

/// θ (degrees) and status of every sample, the first CONVERGED sample and
/// the acquisitions of `engine` on a simulated trace.
///
/// # Errors
/// An invalid configuration.
pub fn run(sim: &Simulated, cfg: &PipelineConfig, engine: Engine) -> Result<(Vec<f64>, Vec<u16>, u64), ModelError> {
    let tr = &sim.trace;
    Ok(match engine {
        Engine::Float => {
            let mut cal = Calibrator::new(cfg.calibrator_config())?;
            let (th, st) =
                tr.vout1.iter().zip(&tr.vout2).map(|(&a, &b)| cal.step(a, b)).map(|o| (o.theta_deg, o.status)).unzip();
            (th, st, cal.acquisitions())
        }
        Engine::Fixed => {
            let mut cal = amrcomp_model::fxp::FxCalibrator::new(cfg.clone())?;
            let adc = cfg.adc();
            let (th, st) = tr
                .vout1
                .iter()
                .zip(&tr.vout2)
                .map(|(&a, &b)| cal.step(adc.code(a), adc.code(b)))
                .map(|o| (amrcomp_model::fxp::factors::theta_code_deg(cfg, o.theta), o.status))
                .unzip();
            (th, st, cal.acquisitions())
        }
    })
}

/// Scores θ and status of a run of `sim` (see the module doc).
///
/// # Panics
/// A trace without its true angle (every simulated trace has one).
pub fn score(sim: &Simulated, theta: &[f64], status: &[u16], acquisitions: u64) -> Scored {
    let truth = sim.trace.theta_deg.as_deref().expect("simulated traces carry θ");
    let oracle = eval::oracle_theta(&sim.trace, &sim.truth);
    let cycles = cycle_errors(truth, theta, &oracle);
    let n = truth.len();
    let half = n / 2;
    let mx =
        |v: &[f64]| v[half..].iter().zip(&truth[half..]).map(|(&e, &t)| wrap_err_deg(e, t).abs()).fold(0.0, f64::max);
    let (mut conv, mut bad, mut first_bad, mut first_conv) = (0, 0, None, None);
    let mut k = 0;
    for i in 0..n {
        while k + 1 < cycles.len() && cycles.start[k + 1] <= i {
            k += 1;
        }
        if status[i] & status::CONVERGED != 0 {
            conv += 1;
            first_conv.get_or_insert(i);
            if wrap_err_deg(theta[i], truth[i]).abs() > HONEST_RATIO * cycles.oracle_max_deg[k] + HONEST_MARGIN_DEG {
                bad += 1;
                first_bad.get_or_insert(i);
            }
        }
    }
    Scored {
        settled_cycle: cycles.settled(),
        samples_per_cycle: n as f64 / cycles.len().max(1) as f64,
        half_max_deg: mx(theta),
        half_oracle_deg: mx(&oracle),
        first_converged: first_conv,
        converged_samples: conv,
        dishonest_samples: bad,
        first_dishonest: first_bad,
        acquisitions,
        cycles,
    }
}

/// Simulates `spec` and scores `engine` on it.
///
/// # Errors
/// An invalid sensor or configuration.
pub fn run_and_score(spec: &SensorSpec, cfg: &PipelineConfig, engine: Engine) -> Result<Scored, ModelError> {
    let sim = spec.simulate()?;
    let (th, st, acq) = run(&sim, cfg, engine)?;
    Ok(score(&sim, &th, &st, acq))
}

fn sensor(o: [f64; 2], a: [f64; 2], noise: f64, seed: u64, start: f64, rotation: Vec<Segment>) -> SensorSpec {
    SensorSpec {
        sample_rate_hz: FS_HZ,
        start_deg: start,
        bridge1: Bridge { offset_v: o[0], amplitude_v: a[0], harmonics: vec![] },
        bridge2: Bridge { offset_v: o[1], amplitude_v: a[1], harmonics: vec![] },
        alpha_deg: 0.0,
        noise_rms_v: noise,
        seed,
        drift: None,
        rotation,
        adc: Some(Adc::default()),
    }
}

/// Goal 1's family: noise-free, amplitude `a1` and `a1·ratio`, offsets
/// `o·a1`, `spc` samples per electrical cycle (negative: reverse), started
/// at `start` degrees, for `samples` samples.
pub fn clean(a1: f64, ratio: f64, o: [f64; 2], spc: f64, start: f64, samples: usize) -> SensorSpec {
    let dur = samples as f64 / FS_HZ;
    sensor(
        [o[0] * a1, o[1] * a1],
        [a1, a1 * ratio],
        0.0,
        0,
        start,
        vec![Segment::Constant { speed_hz: FS_HZ / spc, duration_s: dur }],
    )
}

/// Goal 2's family: noise `noise` V rms, mean speed `f0` Hz with a wobble, a
/// reversal through a stand-still, reverse rotation and back (80 000
/// samples).
pub fn noisy_varying(a1: f64, ratio: f64, o: [f64; 2], noise: f64, f0: f64, start: f64, seed: u64) -> SensorSpec {
    let rot = vec![
        Segment::Wobble { mean_hz: f0, depth_hz: 0.4 * f0, mod_hz: 37.0, duration_s: 0.03 },
        Segment::Ramp { from_hz: f0, to_hz: -f0, duration_s: 0.01 },
        Segment::Hold { duration_s: 0.005 },
        Segment::Constant { speed_hz: -0.7 * f0, duration_s: 0.015 },
        Segment::Ramp { from_hz: -0.7 * f0, to_hz: f0, duration_s: 0.01 },
        Segment::Wobble { mean_hz: f0, depth_hz: 0.5 * f0, mod_hz: 23.0, duration_s: 0.01 },
    ];
    sensor([o[0] * a1, o[1] * a1], [a1, a1 * ratio], noise, seed, start, rot)
}

/// Goal 3's family: bridge 1's offset drifting linearly by `drift_v` over
/// `samples` samples at `spc` samples per cycle, noise `noise` V rms.
pub fn drifting(drift_v: f64, noise: f64, spc: f64, samples: usize, seed: u64) -> SensorSpec {
    let mut s = sensor(
        [3e-3, -2e-3],
        [0.068, 0.060],
        noise,
        seed,
        0.0,
        vec![Segment::Constant { speed_hz: FS_HZ / spc, duration_s: samples as f64 / FS_HZ }],
    );
    s.drift = Some(Drift {
        model: DriftModel::Linear,
        tau_s: 0.0,
        offset1_v: drift_v,
        offset2_v: 0.0,
        amplitude1_rel: 0.0,
        amplitude2_rel: 0.0,
    });
    s
}

/// Goal 4's family: at sample `at` the offsets step by `±step_v` (sign of
/// `sign`) and bridge 1's amplitude by 2%; `spc` samples per cycle
/// (negative: reverse), noise `noise`, `samples` samples.
pub fn stepping(spc: f64, noise: f64, step_v: f64, at: usize, samples: usize, start: f64, seed: u64) -> SensorSpec {
    let mut s = sensor(
        [3e-3, -2e-3],
        [0.068, 0.060],
        noise,
        seed,
        start,
        vec![Segment::Constant { speed_hz: FS_HZ / spc, duration_s: samples as f64 / FS_HZ }],
    );
    s.drift = Some(Drift {
        model: DriftModel::Step,
        tau_s: at as f64 / FS_HZ,
        offset1_v: step_v,
        offset2_v: -step_v,
        amplitude1_rel: 0.02,
        amplitude2_rel: 0.0,
    });
    s
}

/// The settle limit of goal 1 in cycles: 4 electrical cycles or
/// 4 × `window_len` samples, whichever is longer.
pub fn clean_settle_limit(cfg: &PipelineConfig, spc: f64) -> usize {
    4usize.max((4.0 * cfg.window_len as f64 / spc.abs()).ceil() as usize)
}

/// A deterministic stream of numbers in [0, 1) for the report's fixed
/// selections (64-bit LCG, Knuth's constants).
pub struct Draw(u64);

impl Draw {
    /// A stream from `seed`.
    pub fn new(seed: u64) -> Self {
        Draw(seed)
    }

    /// The next number in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The next number in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_oracle_itself_settles_at_once_and_is_honest() {
        let sim = clean(0.068, 0.9, [0.05, -0.03], 500.0, 10.0, 20_000).simulate().unwrap();
        let th = eval::oracle_theta(&sim.trace, &sim.truth);
        let st = vec![status::CONVERGED; th.len()];
        let s = score(&sim, &th, &st, 1);
        assert_eq!(s.settled_cycle, Some(0));
        assert_eq!(s.dishonest_samples, 0);
        assert_eq!(s.converged_samples, th.len());
        assert!((s.half_ratio() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_wrong_angle_flagged_converged_is_dishonest() {
        let sim = clean(0.068, 0.9, [0.05, -0.03], 500.0, 10.0, 20_000).simulate().unwrap();
        let mut th = eval::oracle_theta(&sim.trace, &sim.truth);
        th[15_250] += 0.01;
        let st = vec![status::CONVERGED; th.len()];
        let s = score(&sim, &th, &st, 1);
        assert_eq!(s.dishonest_samples, 1);
        assert_eq!(s.first_dishonest, Some(15_250));
        // That cycle is then over the settle bound: settled only after it.
        assert_eq!(s.settled_cycle, Some(31));
    }
}
