//! Float-only replica of goalset::measure + stress set + paper cases (prototype harness).
use amrcomp_model::fxp::PipelineConfig;
use amrcomp_model::goals::{self, Draw, Engine, Scored};
use amrcomp_model::sensor::SensorSpec;
use amrcomp_model::{eval, evalset, paper};

fn f(spec: &SensorSpec, cfg: &PipelineConfig) -> Scored {
    goals::run_and_score(spec, cfg, if std::env::var("FX").is_ok() { Engine::Fixed } else { Engine::Float }).unwrap()
}

fn eng() -> usize {
    0
}

fn main() {
    let cfg = PipelineConfig::default();
    let only = std::env::var("ONLY").unwrap_or_default();
    let want = |k: &str| only.is_empty() || only.contains(k);
    let mut d = Draw::new(20261214);
    let mut out = String::new();
    // G1
    let (mut late, mut worst_rel) = (0, 0.0f64);
    let mut lates = vec![];
    let mut g1_dis = 0;
    for i in 0..40 {
        let spc = (8f64.ln() + (4000f64 / 8.0).ln() * i as f64 / 39.0).exp() * if i % 2 == 0 { 1.0 } else { -1.0 };
        let (a1, ratio) = (d.range(0.04, 0.07), d.range(0.75, 1.25));
        let o = [d.range(-0.1, 0.1), d.range(-0.1, 0.1)];
        let n = ((30.0 * spc.abs()) as usize).max(12 * cfg.window_len as usize);
        let start = d.range(0.0, 180.0);
        if !want("1") { continue; }
        let spec = goals::clean(a1, ratio, o, spc, start, n);
        let lim = goals::clean_settle_limit(&cfg, spc);
        let s = f(&spec, &cfg);
        g1_dis += (s.dishonest_samples > 0) as usize;
        match s.settled_cycle {
            Some(c) => {
                worst_rel = worst_rel.max(c as f64 / lim as f64);
                if c > lim { late += 1; lates.push(format!("{spc:.0}:{c}/{lim}")); }
            }
            None => { late += 1; lates.push(format!("{spc:.0}:never")); }
        }
    }
    if want("1") { out += &format!("G1 engaged {} ", eng()); out += &format!("G1 late {late}/40 worst {worst_rel:.2} {:?} dis {g1_dis}\n", lates); }
    let (mut lat, mut marg, mut g2_dis) = (0usize, 0.0f64, 0);
    let mut g2w = String::new();
    for k in 0..24 {
        let noise = [5e-6, 10e-6, 20e-6][k % 3];
        let f0 = d.range(300.0, 2300.0);
        let (a1, ratio) = (d.range(0.055, 0.075), d.range(0.75, 1.2));
        let o = [d.range(-0.1, 0.1), d.range(-0.1, 0.1)];
        let start = d.range(0.0, 180.0);
        if !want("2") { continue; }
        let spec = goals::noisy_varying(a1, ratio, o, noise, f0, start, k as u64);
        let s = f(&spec, &cfg);
        g2_dis += (s.dishonest_samples > 0) as usize;
        let c = s.settled_cycle.unwrap_or(999);
        let m = s.half_max_deg / (1.15 * s.half_oracle_deg + 0.0005);
        if c > lat || m > marg { g2w += &format!(" k{k}:c{c},m{m:.3}"); }
        lat = lat.max(c);
        marg = marg.max(m);
    }
    if want("2") { out += &format!("G2 engaged {} ", eng()); out += &format!("G2 latest {lat} bound {marg:.3} dis {g2_dis} [{g2w}]\n"); }
    if want("3") {
        for drift_v in [0.25e-3, 0.5e-3, 1e-3, 2e-3] {
            let mut row = vec![];
            for spc in [400.0, 700.0, 1000.0, 2000.0, 4000.0] {
                row.push(format!("{:.2}", f(&goals::drifting(drift_v, 10e-6, spc, 80_000, 1), &cfg).half_ratio()));
            }
            out += &format!("G3 {:.2}mV {} engaged {}\n", drift_v * 1e3, row.join(" "), eng());
        }
    }
    if want("4") {
        let mut cyc = vec![];
        for (k, spc) in [300.0, 500.0, 700.0, 1000.0, 2000.0, 3000.0].into_iter().enumerate() {
            for noise in [10e-6, 20e-6] {
                let at = 80_000 + 137 * k;
                let step = if k % 2 == 0 { 2e-3 } else { -2e-3 };
                let s = f(&goals::stepping(spc, noise, step, at, 160_000, 17.0 * k as f64, k as u64), &cfg);
                cyc.push(format!("{}{}", s.settled_after(at).map_or("never".into(), |c| c.to_string()),
                    if s.acquisitions != 2 { format!("(acq{})", s.acquisitions) } else { String::new() }));
            }
        }
        let mut st = 0;
        for (k, spc) in [300.0, 700.0, 1500.0, 4000.0].into_iter().enumerate() {
            st += f(&goals::stepping(spc, 20e-6, 0.0, 0, 200_000, 10.0, k as u64), &cfg).acquisitions - 1;
        }
        out += &format!("G4 engaged {} ", eng()); out += &format!("G4 steps {} stationary_spurious {st}\n", cyc.join(" "));
    }
    if want("5") {
        // honesty over random configs (float only), same draw sequence as goalset (after the families)
        let mut dd = Draw::new(20261214);
        for _ in 0..40 { for _ in 0..5 { dd.uniform(); } }
        for _ in 0..24 { for _ in 0..6 { dd.uniform(); } }
        let (mut runs, mut bad, mut tried) = (0, 0, 0);
        while runs < 24 * 3 && tried < 1000 {
            tried += 1;
            let pick = |d: &mut Draw, lo: u32, hi: u32| lo + (d.uniform() * (hi - lo + 1) as f64) as u32;
            let sh = pick(&mut dd, 2, 8);
            let dr = pick(&mut dd, 0, 16);
            let c = PipelineConfig {
                window_len: [512, 768, 1024, 2048, 4096][pick(&mut dd, 0, 4) as usize],
                max_window_ticks: pick(&mut dd, 1, 32),
                smoothing_shift: sh,
                drift_shift: if dr < sh + 2 { 0 } else { dr },
                refine_tol_log2: pick(&mut dd, 4, 30),
                reacquire_tol_log2: pick(&mut dd, 2, 16),
                conv_tol_log2: pick(&mut dd, 15, 30),
                anchor_decimation_log2: pick(&mut dd, 0, 8),
                anchor_slots_log2: pick(&mut dd, 0, 3),
                cordic_iterations: pick(&mut dd, 4, 32),
                angle_bits: pick(&mut dd, 10, 24),
                cordic_guard_bits: pick(&mut dd, 0, 8),
                min_step_lsb: pick(&mut dd, 0, 300),
                ..cfg.clone()
            };
            if c.validate().is_err() { continue; }
            let seed = (2 * runs) as u64;
            let specs = [
                paper::case_sensor(&paper::cases()[(2 * runs) % 5], 1997.0, 60_000),
                goals::noisy_varying(0.066, 0.85, [0.05, -0.03], 20e-6, 900.0, 40.0, seed),
                goals::drifting(0.25e-3, 0.0, 700.0, 80_000, seed),
            ];
            for spec in &specs {
                runs += 1;
                bad += (f(spec, &c).dishonest_samples > 0) as usize;
            }
        }
        out += &format!("G5 engaged {} ", eng()); out += &format!("G5 honesty runs {runs} dishonest {bad} (+G1 {g1_dis} G2 {g2_dis})\n");
    }
    if want("6") {
        let mut pm = 0.0f64;
        let mut pc = vec![];
        for c in paper::cases().iter() {
            let sim = paper::case_sensor(c, paper::F_ONLINE_HZ, paper::ONLINE_SAMPLES).simulate().unwrap();
            let run = eval::run(&sim.trace, &cfg.calibrator_config()).unwrap();
            let e = eval::errors(&sim.trace, &run, Some(&sim.truth)).unwrap();
            let h = e.second_half.unwrap().compensated;
            pm = pm.max(h);
            pc.push(format!("{h:.5}"));
        }
        let mut sr = vec![];
        for (n, spec) in evalset::stress_set() {
            let s = f(&spec, &cfg);
            sr.push(format!("{n}:{:.3}(c{})", s.half_ratio(), s.settled_cycle.map_or(-1, |c| c as i64)));
        }
        out += &format!("G6 engaged {} ", eng()); out += &format!("G6 paper max {pm:.5} [{}] stress {}\n", pc.join(" "), sr.join(" "));
    }
    if only.contains('r') {
        let mut worst = 0.0f64;
        for spc in [1500.0, 2000.0, 3000.0, 4000.0, 5000.0] {
            let mut row = vec![];
            for seed in 1..=8u64 {
                let mut sp = goals::drifting(1e-3, 10e-6, spc, 80_000, seed);
                sp.start_deg = 37.0 * seed as f64;
                let r = f(&sp, &cfg).half_ratio();
                worst = worst.max(r);
                row.push(format!("{r:.2}"));
            }
            out += &format!("R {spc:.0}: {}\n", row.join(" "));
        }
        out += &format!("R worst {worst:.3}\n");
    }
    print!("{out}");
}
