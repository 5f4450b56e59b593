use amrcomp_model::*;
use amrcomp_model::sensor::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let w: u32 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(1024);
    let sh: u32 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(2);
    let conv: u32 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(16);
    let noise: f64 = args.get(4).map(|s| s.parse().unwrap()).unwrap_or(20e-6);
    for seed in 0..4u64 {
        let spec = SensorSpec {
            sample_rate_hz: 1e6, start_deg: 10.0,
            bridge1: Bridge { offset_v: 3e-3, amplitude_v: 0.07, harmonics: vec![] },
            bridge2: Bridge { offset_v: -2e-3, amplitude_v: 0.07*0.75, harmonics: vec![] },
            alpha_deg: 0.0, noise_rms_v: noise, seed,
            drift: Some(Drift { shape: DriftShape::Linear, offset1_v: 0.1e-3, offset2_v: -0.05e-3, amplitude1_rel: -0.002, amplitude2_rel: 0.001 }),
            rotation: vec![
                Segment::Wobble { mean_hz: 1500.0, depth_hz: 800.0, mod_hz: 7.0, duration_s: 0.3 },
                Segment::Ramp { from_hz: 1500.0, to_hz: -1200.0, duration_s: 0.1 },
                Segment::Hold { duration_s: 0.05 },
                Segment::Constant { speed_hz: -900.0, duration_s: 0.15 },
                Segment::Ramp { from_hz: -900.0, to_hz: 2500.0, duration_s: 0.1 },
                Segment::Hold { duration_s: 0.03 },
                Segment::Wobble { mean_hz: 2000.0, depth_hz: 1500.0, mod_hz: 11.0, duration_s: 0.3 },
            ],
            adc: Some(Adc::default()),
        };
        let sim = spec.simulate().unwrap();
        let cfg = CalibratorConfig { window_len: w, smoothing_shift: sh, conv_tol_log2: conv, ..Default::default() };
        let run = eval::run(&sim.trace, &cfg).unwrap();
        let e = eval::errors(&sim.trace, &run).unwrap();
        let or = eval::oracle_theta(&sim.trace, &sim.truth);
        let tr = sim.trace.theta_deg.as_ref().unwrap();
        let oe = metrics::max_abs_err_deg(&or, tr, e.from_sample);
        let holds = run.outputs.iter().filter(|o| o.status & status::UPDATED != 0).count();
        if std::env::var("DUMP").is_ok() { dump(&sim, &run, 10); }
        println!("seed {seed} n {} conv@{:?} upd {} ({holds}) e1 {:.4} e3 {:.5} oracle {:.5} ratio {:.3} rms {:.5} orms {:.5}", sim.trace.len(), run.converged_at, run.updates, e.uncompensated, e.compensated, oe, e.compensated/oe, e.compensated_rms, metrics::rms_err_deg(&or, tr, e.from_sample));
    }
}
#[allow(dead_code)]
pub fn dump(sim: &Simulated, run: &eval::Run, every: usize) {
    let tr = sim.trace.theta_deg.as_ref().unwrap();
    let mut k = 0;
    let mut worst = 0.0f64; let mut worst_i = 0;
    for (i, o) in run.outputs.iter().enumerate() {
        let e = metrics::wrap_err_deg(o.theta_deg, tr[i]).abs();
        if e > worst { worst = e; worst_i = i; }
        if o.status & status::UPDATED != 0 || o.status & status::HOLD != 0 && i % 1024 == 0 {
            k += 1;
            if k % every == 0 { println!("i {i} st {} maxerr_since {worst:.4}@{worst_i} th {:.1}", status::describe(o.status), tr[i]); worst = 0.0; }
        }
    }
}
