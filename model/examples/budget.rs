use amrcomp_model::metrics::theta_deg;
use amrcomp_model::settle::cycle_errors;
use amrcomp_model::{eval, evalset};
fn main() {
    let (_, s) = evalset::stress_set().into_iter().nth(1).unwrap();
    let sim = s.simulate().unwrap();
    let or = eval::oracle_theta(&sim.trace, &sim.truth);
    let truth = sim.trace.theta_deg.as_ref().unwrap();
    for d in [0.0, 1e-6, 2e-6, 3e-6, 5e-6, 8e-6] {
        let t = &sim.truth;
        let th: Vec<f64> = (0..sim.trace.len()).map(|i| theta_deg((sim.trace.vout1[i] - t.offset1_v[i] - d) / t.amplitude1_v[i], (sim.trace.vout2[i] - t.offset2_v[i] + d) / t.amplitude2_v[i])).collect();
        let ce = cycle_errors(truth, &th, &or);
        let w = (0..ce.len()).map(|k| ce.max_deg[k] / (1.25 * ce.oracle_max_deg[k] + 0.0005)).fold(0.0, f64::max);
        let r = (0..ce.len()).map(|k| ce.max_deg[k] / ce.oracle_max_deg[k]).fold(0.0, f64::max);
        println!("offset error {d:e}: worst cycle vs limit {w:.3}, worst ratio {r:.3}, bad {}", (0..ce.len()).filter(|&k| !ce.within(k, 1.25, 0.0005)).count());
    }
}
