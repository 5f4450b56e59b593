fn main() {
    let cfg = amrcomp_model::CalibratorConfig::default();
    let (n, s0) = amrcomp_model::evalset::stress_set().into_iter().nth(1).unwrap();
    for variant in 0..4 {
        let mut s = s0.clone();
        if variant & 1 == 1 {
            s.noise_rms_v = 0.0;
        }
        if variant & 2 == 2 {
            s.drift = None;
        }
        let sc = amrcomp_model::evalset::score(n, &s, &cfg).unwrap();
        println!(
            "{n} nonoise={} nodrift={} upd {} conv {:?} max {:.5} oracle {:.5} ratio {:.3} rms {:.5}/{:.5}",
            variant & 1,
            variant >> 1,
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
