use amrcomp_model::settle::cycle_errors;
use amrcomp_model::{eval, status, CalibratorConfig, SensorSpec};
fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let (spc, r, o1, o2, noise) = (a[0], a[1], a[2], a[3], a.get(4).copied().unwrap_or(0.0));
    let a1 = 0.068;
    let n = (30.0 * spc).max(12.0 * 1024.0) as usize;
    let mut s = SensorSpec::simple(o1 * a1, o2 * a1, a1, a1 * r, 1e6 / spc, 1e6, n);
    s.noise_rms_v = noise;
    s.start_deg = a.get(5).copied().unwrap_or(33.0);
    let sim = s.simulate().unwrap();
    let mut cal = amrcomp_model::Calibrator::new(CalibratorConfig::default()).unwrap();
    let mut th = vec![];
    for (i, (&x, &y)) in sim.trace.vout1.iter().zip(&sim.trace.vout2).enumerate() {
        let o = cal.step(x, y);
        th.push(o.theta_deg);
        if o.status & status::UPDATED != 0 || (i % 1024 == 0 && i > 0) {
            let st = cal.state();
            let f = st.f;
            let (e1, e2) = f.amplitudes_v();
            println!("{i:6} {} level {} o_err {:.2e} {:.2e} ratio_err {:.2e}", status::describe(o.status), st.level, (f.offset1_v - o1 * a1) / a1, (f.offset2_v - o2 * a1) / a1, (e1 / e2) * r - 1.0);
        }
    }
    let or = eval::oracle_theta(&sim.trace, &sim.truth);
    let ce = cycle_errors(sim.trace.theta_deg.as_ref().unwrap(), &th, &or);
    for k in 0..ce.len().min(20) {
        println!("cycle {k} start {} max {:.5} oracle {:.5} {}", ce.start[k], ce.max_deg[k], ce.oracle_max_deg[k], if ce.within(k, 1.25, 0.0005) { "ok" } else { "BAD" });
    }
}
