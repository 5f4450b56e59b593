//! The phase term on paper case 5 with a phase error α, noise-free, from
//! reset: `cargo run --release -p amrcomp-eval --example phase`.
use amrcomp_eval::{eval, goals, paper};
use amrcomp_model::{Calibrator, CalibratorConfig};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let c = &paper::cases()[4];
    println!("alpha_deg phase settled_cycle first_conv_cycle half_max_deg oracle_deg gain_oracle_deg ratio dishonest alpha_est_deg");
    for alpha in [-5.0, -2.0, -1.0, -0.3, 0.0, 0.3, 1.0, 2.0, 5.0] {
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
    Ok(())
}
