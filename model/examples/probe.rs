use amrcomp_model::*;

fn main() {
    let cases = [(-0.8e-3, 2.2e-3, 68.0e-3, 68.1e-3), (-3.4e-3, 3.9e-3, 68.7e-3, 67.8e-3), (-6.4e-3, -1.9e-3, 68.2e-3, 68.1e-3), (1.4e-3, 0.1e-3, 68.4e-3, 67.1e-3), (4.8e-3, -3.8e-3, 68.9e-3, 66.1e-3)];
    let args: Vec<String> = std::env::args().collect();
    let w: u32 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(1024);
    let sh: u32 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(2);
    for (i, &(o1, o2, a1, a2)) in cases.iter().enumerate() {
        let spec = SensorSpec::simple(o1, o2, a1, a2, 2000.0, 1.0e6, 400_000);
        let mut spec = spec; if std::env::var("NOADC").is_ok() { spec.adc = None; } if let Ok(s) = std::env::var("SPEED") { spec.rotation = vec![sensor::Segment::Constant { speed_hz: s.parse().unwrap(), duration_s: 0.4 }]; } let sim = spec.simulate().unwrap();
        let cfg = CalibratorConfig { window_len: w, smoothing_shift: sh, conv_tol_log2: std::env::var("CONV").map(|s| s.parse().unwrap()).unwrap_or(13), ..Default::default() };
        let run = eval::run(&sim.trace, &cfg).unwrap();
        let e = eval::errors(&sim.trace, &run).unwrap();
        let or = eval::oracle_theta(&sim.trace, &sim.truth);
        let oe = metrics::max_abs_err_deg(&or, sim.trace.theta_deg.as_ref().unwrap(), e.from_sample);
        let f = run.factors; let tr = sim.trace.theta_deg.as_ref().unwrap(); print!("tail100k {:.5} tail200k {:.5} ", tail_err(&run, tr, 100_000), tail_err(&run, tr, 200_000));
        println!("case {} conv@{:?} upd {} e1 {:.4} e2 {:.4} e3 {:.5} oracle {:.5}  do1 {:.2e} do2 {:.2e} a1 {:.3e} a2 {:.3e}", i+1, run.converged_at, run.updates, e.uncompensated, e.offset_compensated, e.compensated, oe, f.offset1_v-o1, f.offset2_v-o2, f.amplitudes_v().0/a1-1.0, f.amplitudes_v().1/a2-1.0);
    }
}
#[allow(dead_code)]
fn tail_err(run: &eval::Run, truth: &[f64], from: usize) -> f64 {
    let th: Vec<f64> = run.outputs.iter().map(|o| o.theta_deg).collect();
    metrics::max_abs_err_deg(&th, truth, from)
}
