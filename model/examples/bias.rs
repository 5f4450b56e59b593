fn main() {
    for r in amrcomp_model::evalset::bias_study(&Default::default()).unwrap() {
        println!(
            "{:34} off {:+.2e} {:+.2e} ratio {:+.2e} max {:.5} oracle {:.5}",
            r.name, r.offset_bias_v[0], r.offset_bias_v[1], r.ratio_bias, r.max_deg, r.oracle_max_deg
        );
    }
}
