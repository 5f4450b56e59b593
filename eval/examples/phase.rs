//! The phase term on paper case 5 with a phase error α, noise-free, from
//! reset: `cargo run --release -p amrcomp-eval --example phase`.
use amrcomp_eval::{eval, goals, paper};
use amrcomp_model::{Calibrator, CalibratorConfig};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let c = &paper::cases()[4];
    println!("alpha_deg phase settled_cycle first_conv_cycle half_max_deg oracle_deg gain_oracle_deg ratio dishonest alpha_est_deg");
    for alpha in [-5.0, -2.0, -1.0, -0.3, 0.0, 0.3, 1.0, 2.0, 5.0, 20.0] {
        let mut spec = paper::case_sensor(c, paper::F_ONLINE_HZ, paper::ONLINE_SAMPLES);
        spec.alpha_deg = alpha;
        let sim = spec.simulate()?;
        for phase in [false, true] {
            let mut cal = Calibrator::new(CalibratorConfig { phase_term: phase, ..CalibratorConfig::default() })?;
            let (th, st): (Vec<f64>, Vec<u16>) = sim
                .trace
                .vout1
                .iter()
                .zip(&sim.trace.vout2)
                .map(|(&a, &b)| cal.step(a, b))
                .map(|o| (o.theta_deg, o.status))
                .unzip();
            let s = goals::score(&sim, &th, &st, cal.acquisitions());
            let gain = eval::gain_oracle_theta(&sim.trace, &sim.truth);
            let truth = sim.trace.theta_deg.as_deref().unwrap_or_default();
            let half = truth.len() / 2;
            let g = amrcomp_model::metrics::max_abs_err_deg(&gain[half..], &truth[half..], 0).unwrap_or(f64::NAN);
            let spc = s.samples_per_cycle;
            println!(
                "{alpha:5.1} {phase:5} {:?} {:?} {:.5} {:.5} {:.5} {:.3} {} {:.4}",
                s.settled_cycle,
                s.first_converged.map(|i| (i as f64 / spc).floor() as usize),
                s.half_max_deg,
                s.half_oracle_deg,
                g,
                s.half_max_deg / s.half_oracle_deg,
                s.dishonest_samples,
                cal.factors().sin_alpha.asin().to_degrees(),
            );
        }
    }
    // The stress set (α = 0), and with α = 1°: second-half max error over
    // the oracle's, the phase term on and off.
    println!("trace alpha_deg off_ratio on_ratio");
    for (name, spec) in amrcomp_eval::evalset::stress_set() {
        for alpha in [0.0, 1.0] {
            let mut spec = spec.clone();
            spec.alpha_deg = alpha;
            let sim = spec.simulate()?;
            let truth = sim.trace.theta_deg.as_deref().unwrap_or_default();
            let half = truth.len() / 2;
            let or = eval::oracle_theta(&sim.trace, &sim.truth);
            let o = amrcomp_model::metrics::max_abs_err_deg(&or[half..], &truth[half..], 0).unwrap_or(f64::NAN);
            let r = |phase: bool| -> Result<f64, Box<dyn std::error::Error>> {
                let mut cal = Calibrator::new(CalibratorConfig { phase_term: phase, ..CalibratorConfig::default() })?;
                let th: Vec<f64> =
                    sim.trace.vout1.iter().zip(&sim.trace.vout2).map(|(&a, &b)| cal.step(a, b).theta_deg).collect();
                Ok(amrcomp_model::metrics::max_abs_err_deg(&th[half..], &truth[half..], 0).unwrap_or(f64::NAN) / o)
            };
            println!("{name} {alpha} {:.3} {:.3}", r(false)?, r(true)?);
        }
    }
    // Noisy, varying speed with reversals, α = 0.3° and a 0.2 % third
    // harmonic on both bridges: against true offset-and-gain compensation.
    println!("seed phase half_max_deg gain_oracle_deg ratio alpha_est_deg alpha_oracle_deg");
    for seed in 1..=5u64 {
        let mut spec = goals::noisy_varying(0.066, 0.85, [0.05, -0.03], 20e-6, 900.0, 40.0, seed);
        spec.alpha_deg = 0.3;
        for b in [&mut spec.bridge1, &mut spec.bridge2] {
            b.harmonics = vec![amrcomp_model::sensor::Harmonic { order: 3, rel_amplitude: 0.002, phase_deg: 0.0 }];
        }
        let sim = spec.simulate()?;
        let truth = sim.trace.theta_deg.as_deref().unwrap_or_default();
        let half = truth.len() / 2;
        let gain = eval::gain_oracle_theta(&sim.trace, &sim.truth);
        let g = amrcomp_model::metrics::max_abs_err_deg(&gain[half..], &truth[half..], 0).unwrap_or(f64::NAN);
        let full = eval::oracle_theta(&sim.trace, &sim.truth);
        let o = amrcomp_model::metrics::max_abs_err_deg(&full[half..], &truth[half..], 0).unwrap_or(f64::NAN);
        for phase in [false, true] {
            let mut cal = Calibrator::new(CalibratorConfig { phase_term: phase, ..CalibratorConfig::default() })?;
            let th: Vec<f64> =
                sim.trace.vout1.iter().zip(&sim.trace.vout2).map(|(&a, &b)| cal.step(a, b).theta_deg).collect();
            let m = amrcomp_model::metrics::max_abs_err_deg(&th[half..], &truth[half..], 0).unwrap_or(f64::NAN);
            println!(
                "{seed} {phase:5} {m:.5} {g:.5} {:.3} {:.4} {o:.5}",
                m / g,
                cal.factors().sin_alpha.asin().to_degrees()
            );
        }
    }
    Ok(())
}
