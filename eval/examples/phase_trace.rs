//! Scratch: the factor trajectory of the phase term at one α.
use amrcomp_eval::paper;
use amrcomp_model::{Calibrator, CalibratorConfig};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let alpha: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let c = &paper::cases()[4];
    let mut spec = paper::case_sensor(c, paper::F_ONLINE_HZ, 100_000);
    spec.alpha_deg = alpha;
    let sim = spec.simulate()?;
    let mut cal = Calibrator::new(CalibratorConfig::default())?;
    for (i, (&a, &b)) in sim.trace.vout1.iter().zip(&sim.trace.vout2).enumerate() {
        let o = cal.step(a, b);
        if o.status & amrcomp_model::status::UPDATED != 0 {
            let f = cal.factors();
            let s = cal.state();
            println!(
                "{i:6} cyc {:5.1} st {:04x} o1 {:+.6e} o2 {:+.6e} t {:.6} t1 {:.6} alpha {:+.5} lvl {} mean {} tracked {}",
                i as f64 / 500.0, o.status, f.offset1_v - c.offset_v[0], f.offset2_v - c.offset_v[1], f.t, f.t1,
                f.sin_alpha.asin().to_degrees(), s.level, s.mean_level, s.tracked
            );
        }
    }
    Ok(())
}
