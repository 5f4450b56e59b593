fn main() {
    let mut cfg = amrcomp_model::CalibratorConfig::default();
    if let Ok(s) = std::env::var("SH") {
        cfg.smoothing_shift = s.parse().unwrap();
    }
    if let Ok(s) = std::env::var("W") {
        cfg.window_len = s.parse().unwrap();
    }
    for (n, s) in amrcomp_model::evalset::stress_set() {
        let sc = amrcomp_model::evalset::score(n, &s, &cfg).unwrap();
        println!(
            "{n:28} n {} upd {} conv {:?} max {:.5} oracle {:.5} ratio {:.3} rms {:.5}/{:.5}",
            sc.samples,
            sc.updates,
            sc.converged_at,
            sc.max_deg,
            sc.oracle_max_deg,
            sc.ratio(),
            sc.rms_deg,
            sc.oracle_rms_deg
        );
    }
}
