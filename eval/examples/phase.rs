//! The phase term measured, for docs/online-calibrator.md:
//! `cargo run --release -p amrcomp-eval --example phase`.
use amrcomp_eval::phase::{half_max_deg, harmonic_trace, run, study};
use amrcomp_eval::{eval, evalset};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("paper case 5: alpha_deg phase settled_cycle first_conv_cycle half_max_deg oracle_deg gain_oracle_deg ratio dishonest alpha_found_deg");
    for r in study()? {
        println!(
            "{:5.1} {:5} {:?} {:?} {:.5} {:.5} {:.5} {:.3} {} {:.4}",
            r.alpha_deg,
            r.phase_term,
            r.settled_cycle,
            r.first_converged_cycle,
            r.half_max_deg,
            r.oracle_deg,
            r.gain_oracle_deg,
            r.half_max_deg / r.oracle_deg,
            r.dishonest_samples,
            r.alpha_found_deg
        );
    }
    println!("stress set: trace alpha_deg off_ratio on_ratio (second-half max over the oracle's)");
    for (name, spec) in evalset::stress_set() {
        for alpha in [0.0, 1.0] {
            let mut spec = spec.clone();
            spec.alpha_deg = alpha;
            let sim = spec.simulate()?;
            let o = half_max_deg(&sim, &eval::oracle_theta(&sim.trace, &sim.truth));
            let off = half_max_deg(&sim, &run(&sim, false)?.0) / o;
            let on = half_max_deg(&sim, &run(&sim, true)?.0) / o;
            println!("{name} {alpha} {off:.3} {on:.3}");
        }
    }
    println!("harmonic trace: seed phase half_max_deg gain_oracle_deg ratio alpha_found_deg alpha_oracle_deg");
    for seed in 1..=5u64 {
        let sim = harmonic_trace(seed).simulate()?;
        let g = half_max_deg(&sim, &eval::gain_oracle_theta(&sim.trace, &sim.truth));
        let o = half_max_deg(&sim, &eval::oracle_theta(&sim.trace, &sim.truth));
        for phase in [false, true] {
            let (th, _, cal) = run(&sim, phase)?;
            let m = half_max_deg(&sim, &th);
            println!(
                "{seed} {phase:5} {m:.5} {g:.5} {:.3} {:.4} {o:.5}",
                m / g,
                cal.factors().sin_alpha.asin().to_degrees()
            );
        }
    }
    Ok(())
}
