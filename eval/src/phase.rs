//! The f64 calibrator's phase term measured (docs/online-calibrator.md,
//! "The phase term"): paper case 5 with a phase error α between the
//! bridges, from reset, with the term on and off; the noisy trace with a
//! harmonic that the goals name.

use serde::Serialize;

use crate::{eval, goals, paper};
use amrcomp_model::metrics::max_abs_err_deg;
use amrcomp_model::sensor::{Harmonic, SensorSpec, Simulated};
use amrcomp_model::{Calibrator, CalibratorConfig, ModelError};

/// The phase errors of [`study`], degrees: ±5° and between, and one beyond
/// the accepted ±15°.
pub const ALPHAS_DEG: [f64; 10] = [-5.0, -2.0, -1.0, -0.3, 0.0, 0.3, 1.0, 2.0, 5.0, 20.0];

/// One run of [`study`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PhaseRow {
    pub alpha_deg: f64,
    pub phase_term: bool,
    /// Electrical cycle the run settled in ([`crate::settle`]), and of the
    /// first CONVERGED sample.
    pub settled_cycle: Option<usize>,
    pub first_converged_cycle: Option<usize>,
    /// CONVERGED samples over the honesty bound ([`goals::score`]).
    pub dishonest_samples: usize,
    /// Max error over the second half: the calibrator's, the oracle's that
    /// knows α, and true offset-and-gain compensation's, degrees.
    pub half_max_deg: f64,
    pub oracle_deg: f64,
    pub gain_oracle_deg: f64,
    /// The phase error in force at the end, degrees.
    pub alpha_found_deg: f64,
}

/// θ (degrees) and status of every sample of `sim` through a fresh f64
/// calibrator with the default settings and the phase term on or off, and
/// the calibrator after the last sample.
///
/// # Errors
/// None with the default settings.
pub fn run(sim: &Simulated, phase_term: bool) -> Result<(Vec<f64>, Vec<u16>, Calibrator), ModelError> {
    let mut cal = Calibrator::new(CalibratorConfig { phase_term, ..CalibratorConfig::default() })?;
    let (th, st) = sim
        .trace
        .vout1
        .iter()
        .zip(&sim.trace.vout2)
        .map(|(&a, &b)| cal.step(a, b))
        .map(|o| (o.theta_deg, o.status))
        .unzip();
    Ok((th, st, cal))
}

/// Paper case 5 (2 kHz, 300 000 samples, 16-bit ADC, no noise) with a
/// phase error of `alpha_deg`.
pub fn case5(alpha_deg: f64) -> SensorSpec {
    let mut spec = paper::case_sensor(&paper::cases()[4], paper::F_ONLINE_HZ, paper::ONLINE_SAMPLES);
    spec.alpha_deg = alpha_deg;
    spec
}

/// The noisy trace of the harmonic goal: [`goals::noisy_varying`] (20 µV,
/// 900 Hz mean with a wobble, a reversal through a stand-still, 80 000
/// samples) with α = 0.3° and a 0.2 % third harmonic on both bridges.
pub fn harmonic_trace(seed: u64) -> SensorSpec {
    let mut spec = goals::noisy_varying(0.066, 0.85, [0.05, -0.03], 20e-6, 900.0, 40.0, seed);
    spec.alpha_deg = 0.3;
    for b in [&mut spec.bridge1, &mut spec.bridge2] {
        b.harmonics = vec![Harmonic { order: 3, rel_amplitude: 0.002, phase_deg: 0.0 }];
    }
    spec
}

/// Max error over the second half of `theta` against the trace's true
/// angle, degrees.
pub fn half_max_deg(sim: &Simulated, theta: &[f64]) -> f64 {
    let truth = sim.trace.theta_deg.as_deref().unwrap_or_default();
    let half = truth.len() / 2;
    max_abs_err_deg(&theta[half.min(theta.len())..], &truth[half..], 0).unwrap_or(f64::NAN)
}

/// [`ALPHAS_DEG`] × the phase term off and on.
///
/// # Errors
/// None with these sensors.
pub fn study() -> Result<Vec<PhaseRow>, ModelError> {
    let mut rows = vec![];
    for alpha in ALPHAS_DEG {
        let sim = case5(alpha).simulate()?;
        let gain = half_max_deg(&sim, &eval::gain_oracle_theta(&sim.trace, &sim.truth));
        for phase_term in [false, true] {
            let (th, st, cal) = run(&sim, phase_term)?;
            let s = goals::score(&sim, &th, &st, cal.acquisitions());
            let spc = s.samples_per_cycle;
            rows.push(PhaseRow {
                alpha_deg: alpha,
                phase_term,
                settled_cycle: s.settled_cycle,
                first_converged_cycle: s.first_converged.map(|i| (i as f64 / spc) as usize),
                dishonest_samples: s.dishonest_samples,
                half_max_deg: s.half_max_deg,
                oracle_deg: s.half_oracle_deg,
                gain_oracle_deg: gain,
                alpha_found_deg: cal.factors().sin_alpha.asin().to_degrees(),
            });
        }
    }
    Ok(rows)
}
