//! The stress set: simulated traces that exercise the online calibrator
//! beyond the paper's clean cases: 16-bit ADC, white noise, varying speed
//! with reversals, stand-stills, slow rotation, drift (linear and
//! exponential aging) and amplitude imbalance up to 25%. Each trace is
//! scored against the oracle (the same samples compensated with the true
//! offsets and amplitudes of each instant).

use serde::Serialize;

use crate::eval;
use crate::goals::{self, Engine, Scored};
use amrcomp_model::fxp::PipelineConfig;
use amrcomp_model::metrics::max_abs_err_deg;
use amrcomp_model::sensor::{Bridge, Drift, DriftModel, Segment, SensorSpec};
use amrcomp_model::Adc;
use amrcomp_model::CalibratorConfig;
use amrcomp_model::ModelError;

fn sensor(o: [f64; 2], a: [f64; 2], noise: f64, seed: u64, drift: Option<Drift>, rotation: Vec<Segment>) -> SensorSpec {
    SensorSpec {
        sample_rate_hz: 1.0e6,
        start_deg: 10.0,
        bridge1: Bridge { offset_v: o[0], amplitude_v: a[0], harmonics: vec![] },
        bridge2: Bridge { offset_v: o[1], amplitude_v: a[1], harmonics: vec![] },
        alpha_deg: 0.0,
        noise_rms_v: noise,
        seed,
        drift,
        rotation,
        adc: Some(Adc::default()),
    }
}

/// The named traces of the stress set.
pub fn stress_set() -> Vec<(&'static str, SensorSpec)> {
    use Segment::*;
    vec![
        (
            "varying-reversing-25pct",
            sensor(
                [3.0e-3, -2.0e-3],
                [70.0e-3, 52.5e-3],
                20e-6,
                1,
                Some(Drift {
                    model: DriftModel::Linear,
                    tau_s: 0.0,
                    offset1_v: 0.1e-3,
                    offset2_v: -0.05e-3,
                    amplitude1_rel: -0.002,
                    amplitude2_rel: 0.001,
                }),
                vec![
                    Wobble { mean_hz: 1500.0, depth_hz: 800.0, mod_hz: 7.0, duration_s: 0.3 },
                    Ramp { from_hz: 1500.0, to_hz: -1200.0, duration_s: 0.1 },
                    Hold { duration_s: 0.05 },
                    Constant { speed_hz: -900.0, duration_s: 0.15 },
                    Ramp { from_hz: -900.0, to_hz: 2500.0, duration_s: 0.1 },
                    Hold { duration_s: 0.03 },
                    Wobble { mean_hz: 2000.0, depth_hz: 1500.0, mod_hz: 11.0, duration_s: 0.3 },
                ],
            ),
        ),
        (
            "exponential-aging",
            sensor(
                [-4.0e-3, 1.5e-3],
                [66.0e-3, 69.0e-3],
                10e-6,
                2,
                Some(Drift {
                    model: DriftModel::Exponential,
                    tau_s: 0.5,
                    offset1_v: 0.2e-3,
                    offset2_v: 0.1e-3,
                    amplitude1_rel: -0.003,
                    amplitude2_rel: 0.0,
                }),
                vec![Constant { speed_hz: -1300.0, duration_s: 1.0 }],
            ),
        ),
        (
            "slow-imbalanced",
            sensor(
                [1.0e-3, 2.5e-3],
                [60.0e-3, 75.0e-3],
                20e-6,
                3,
                None,
                vec![
                    Constant { speed_hz: 250.0, duration_s: 0.6 },
                    Hold { duration_s: 0.1 },
                    Constant { speed_hz: -300.0, duration_s: 0.4 },
                ],
            ),
        ),
        (
            "back-and-forth",
            sensor(
                [-2.0e-3, -3.0e-3],
                [68.0e-3, 64.0e-3],
                20e-6,
                4,
                Some(Drift {
                    model: DriftModel::Linear,
                    tau_s: 0.0,
                    offset1_v: -0.05e-3,
                    offset2_v: 0.05e-3,
                    amplitude1_rel: 0.001,
                    amplitude2_rel: -0.001,
                }),
                (0..4)
                    .flat_map(|_| {
                        [
                            Ramp { from_hz: 2500.0, to_hz: -2500.0, duration_s: 0.1 },
                            Hold { duration_s: 0.01 },
                            Ramp { from_hz: -2500.0, to_hz: 2500.0, duration_s: 0.1 },
                        ]
                    })
                    .collect(),
            ),
        ),
    ]
}

/// Score of one trace, from reset: when it settles, and the errors over
/// the second half beside the oracle's (each sample compensated with the
/// true offsets and amplitudes of that instant) on the same samples; also
/// when CONVERGED first came and whether it was ever dishonest.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Score {
    pub name: String,
    pub samples: usize,
    pub samples_per_cycle: f64,
    /// The f64 calibrator.
    pub float: Scored,
    /// The fixed-point model.
    pub fixed: Scored,
}

impl Score {
    /// Calibrator second-half max error over the oracle's.
    pub fn ratio(&self) -> f64 {
        self.float.half_ratio()
    }

    /// Fixed-point second-half max error over the oracle's.
    pub fn fixed_ratio(&self) -> f64 {
        self.fixed.half_ratio()
    }
}

/// Runs and scores one sensor with the f64 calibrator and the fixed-point
/// model of the same configuration.
///
/// # Errors
/// Invalid sensor or config.
pub fn score(name: &str, spec: &SensorSpec, cfg: &PipelineConfig) -> Result<Score, ModelError> {
    let sim = spec.simulate()?;
    let go = |e: Engine| -> Result<Scored, ModelError> {
        let (th, st, acq) = goals::run(&sim, cfg, e)?;
        Ok(goals::score(&sim, &th, &st, acq))
    };
    let float = go(Engine::Float)?;
    Ok(Score {
        name: name.to_string(),
        samples: sim.trace.len(),
        samples_per_cycle: float.samples_per_cycle,
        fixed: go(Engine::Fixed)?,
        float,
    })
}

/// One row of the α / harmonics study.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BiasRow {
    pub name: String,
    /// Final offsets minus the true ones, V.
    pub offset_bias_v: [f64; 2],
    /// Final (A1/A2 implied by t/t1) over the true A1/A2, minus 1.
    pub ratio_bias: f64,
    /// First sample flagged converged.
    pub converged_at: Option<u64>,
    /// Max error over the second half of the trace, calibrator and oracle, degrees.
    pub max_deg: f64,
    pub oracle_max_deg: f64,
}

/// How α and harmonics bias the calibrator: the paper's case 5 (no noise,
/// 16-bit ADC, 1997 Hz) with one impairment added at a time.
///
/// # Errors
/// Invalid sensor (none here).
pub fn bias_study(cfg: &CalibratorConfig) -> Result<Vec<BiasRow>, ModelError> {
    use amrcomp_model::sensor::Harmonic;
    let c5 = crate::paper::cases()[4];
    let base = crate::paper::case_sensor(&c5, crate::paper::F_ONLINE_HZ, 300_000);
    let harm = |order, rel_amplitude, p2: f64| {
        let mut s = base.clone();
        s.bridge1.harmonics = vec![Harmonic { order, rel_amplitude, phase_deg: 0.0 }];
        s.bridge2.harmonics = vec![Harmonic { order, rel_amplitude, phase_deg: p2 }];
        s
    };
    let mut cases: Vec<(String, SensorSpec)> = vec![("none".into(), base.clone())];
    for a in [0.1, 0.5, 1.0, 2.0] {
        let mut s = base.clone();
        s.alpha_deg = a;
        cases.push((format!("alpha {a} deg"), s));
    }
    cases.push(("2nd harmonic 0.5%".into(), harm(2, 0.005, 0.0)));
    cases.push(("3rd harmonic 0.5%, same sign".into(), harm(3, 0.005, 0.0)));
    cases.push(("3rd harmonic 0.5%, opposite sign".into(), harm(3, 0.005, 180.0)));
    cases.push(("5th harmonic 0.5%".into(), harm(5, 0.005, 0.0)));
    cases
        .into_iter()
        .map(|(name, s)| {
            let sim = s.simulate()?;
            let run = eval::run(&sim.trace, cfg)?;
            let truth = sim.trace.theta_deg.as_deref().unwrap_or(&[]);
            let from = sim.trace.len() / 2;
            let th: Vec<f64> = run.outputs.iter().map(|o| o.theta_deg).collect();
            // Offsets and amplitudes only: the oracle keeps the error the
            // impairment (α too) causes.
            let or = eval::gain_oracle_theta(&sim.trace, &sim.truth);
            let f = run.factors;
            let (a1, a2) = f.amplitudes_v();
            Ok(BiasRow {
                name,
                offset_bias_v: [f.offset1_v - s.bridge1.offset_v, f.offset2_v - s.bridge2.offset_v],
                ratio_bias: (a1 / a2) / (s.bridge1.amplitude_v / s.bridge2.amplitude_v) - 1.0,
                converged_at: run.converged_at,
                max_deg: max_abs_err_deg(&th, truth, from).unwrap_or(f64::NAN),
                oracle_max_deg: max_abs_err_deg(&or, truth, from).unwrap_or(f64::NAN),
            })
        })
        .collect()
}
