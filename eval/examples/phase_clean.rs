//! Scratch: a clean sensor's factors with the phase term, update by update.
use amrcomp_model::sensor::SensorSpec;
use amrcomp_model::{Calibrator, CalibratorConfig};

fn main() {
    let speed: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(800.0);
    let mut s = SensorSpec::simple(0.0, 0.0, 0.04, 0.03, speed, 1e6, 400_000);
    s.adc = None;
    let tr = s.simulate().unwrap().trace;
    let mut cal = Calibrator::new(CalibratorConfig::default()).unwrap();
    for (i, (&a, &b)) in tr.vout1.iter().zip(&tr.vout2).enumerate() {
        let o = cal.step(a, b);
        if o.status & amrcomp_model::status::UPDATED != 0 && (i < 20000 || i % 50000 < 1024) {
            let f = cal.factors();
            let (e1, e2) = f.amplitudes_v();
            println!(
                "{i} o {:.2e} {:.2e} a {:.2e} {:.2e} sin_alpha {:.2e}",
                f.offset1_v / 0.04,
                f.offset2_v / 0.04,
                e1 / 0.04 - 1.0,
                e2 / 0.03 - 1.0,
                f.sin_alpha
            );
        }
    }
}
