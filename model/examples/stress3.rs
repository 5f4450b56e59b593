use amrcomp_model::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let sh: u32 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(2);
    let w: u32 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1024);
    let idx: usize = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(1);
    let cfg = CalibratorConfig { smoothing_shift: sh, window_len: w, ..Default::default() };
    let (n, mut s) = evalset::stress_set().into_iter().nth(idx).unwrap();
    s.drift = None;
    let sim = s.simulate().unwrap();
    let mut cal = Calibrator::new(cfg.clone()).unwrap();
    let (mut so, mut sa, mut k) = (0.0, 0.0, 0);
    for i in 0..sim.trace.len() {
        let o = cal.step(sim.trace.vout1[i], sim.trace.vout2[i]);
        if i > 100_000 && o.status & status::UPDATED != 0 {
            let f = cal.factors();
            let t = &sim.truth;
            let d1 = f.offset1_v - t.offset1_v[i];
            let d2 = f.offset2_v - t.offset2_v[i];
            let (a1, a2) = f.amplitudes_v();
            let r = (a1 / a2) / (t.amplitude1_v[i] / t.amplitude2_v[i]) - 1.0;
            so += d1 * d1 + d2 * d2;
            sa += r * r;
            k += 1;
        }
    }
    let sc = evalset::score(n, &s, &cfg).unwrap();
    println!(
        "{n} sh {sh} w {w}: rms offset err {:.3e} V, rms ratio err {:.3e}; ratio {:.3} rms {:.5}/{:.5}",
        (so / k as f64).sqrt(),
        (sa / k as f64).sqrt(),
        sc.ratio(),
        sc.rms_deg,
        sc.oracle_rms_deg
    );
}
