use amrcomp_model::sensor::{Bridge, Drift, DriftModel, Segment};
use amrcomp_model::settle::cycle_errors;
use amrcomp_model::metrics::wrap_err_deg;
use amrcomp_model::{eval, status, Adc, CalibratorConfig, SensorSpec};

struct R { conv_frac: f64, ce: amrcomp_model::settle::CycleErrors, settled: Option<usize>, ncyc: usize, spc: f64, half_ratio: f64, half_max: f64, half_or: f64, conv_bad: usize, conv_at: Option<u64>, acq: u64 }

fn pipeline(c: &CalibratorConfig) -> amrcomp_model::fxp::PipelineConfig {
    amrcomp_model::fxp::PipelineConfig {
        window_len: c.window_len, max_window_ticks: c.max_window_ticks, smoothing_shift: c.smoothing_shift,
        drift_shift: c.drift_shift, refine_tol_log2: c.refine_tol_log2, reacquire_tol_log2: c.reacquire_tol_log2,
        conv_tol_log2: c.conv_tol_log2, anchor_decimation_log2: c.anchor_decimation_log2, anchor_slots_log2: c.anchor_slots_log2,
        ..Default::default()
    }
}

fn run(s: &SensorSpec, cfg: &CalibratorConfig) -> R {
    let sim = s.simulate().unwrap();
    let fixed = std::env::var("ENGINE").ok().as_deref() == Some("fixed");
    let (outs, first_conv, acq): (Vec<amrcomp_model::Output>, Option<u64>, u64) = if fixed {
        let pc = pipeline(cfg);
        let mut cal = amrcomp_model::fxp::FxCalibrator::new(pc.clone()).unwrap();
        let adc = pc.adc();
        let o = sim.trace.vout1.iter().zip(&sim.trace.vout2).map(|(&a, &b)| eval::fx_output_volts(&pc, &cal.step(adc.code(a), adc.code(b)))).collect();
        (o, cal.first_converged(), cal.acquisitions())
    } else {
        let mut cal = amrcomp_model::Calibrator::new(cfg.clone()).unwrap();
        let o = sim.trace.vout1.iter().zip(&sim.trace.vout2).map(|(&a, &b)| cal.step(a, b)).collect();
        (o, cal.first_converged(), cal.acquisitions())
    };
    let th: Vec<f64> = outs.iter().map(|o| o.theta_deg).collect();
    let truth = sim.trace.theta_deg.as_ref().unwrap();
    let or = eval::oracle_theta(&sim.trace, &sim.truth);
    let ce = cycle_errors(truth, &th, &or);
    let n = th.len();
    let h = n / 2;
    let mx = |v: &[f64], a: usize| v[a..].iter().zip(&truth[a..]).map(|(&e, &t)| wrap_err_deg(e, t).abs()).fold(0.0, f64::max);
    let (hm, ho) = (mx(&th, h), mx(&or, h));
    let mut conv_bad = 0;
    for i in 0..n {
        if outs[i].status & status::CONVERGED != 0 {
            let e = wrap_err_deg(th[i], truth[i]).abs();
            let o = wrap_err_deg(or[i], truth[i]).abs();
            // per-cycle comparison: use cycle oracle
            let _ = o;
            let k = ce.start.partition_point(|&s| s <= i) - 1;
            if e > 2.0 * ce.oracle_max_deg[k] + 0.002 { conv_bad += 1; }
        }
    }
    let lim = |k: usize| 1.25 * ce.oracle_max_deg[k] + 0.0005;
    let wa = |from: usize| (from..ce.len()).map(|k| (k, ce.max_deg[k] / lim(k))).fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    let _ = wa;
    let conv_frac = outs[h..].iter().filter(|o| o.status & status::CONVERGED != 0).count() as f64 / (n - h) as f64;
    R { conv_frac, settled: ce.settled(), ce: ce.clone(), ncyc: ce.len(), spc: n as f64 / ce.len() as f64, half_ratio: hm / ho, half_max: hm, half_or: ho, conv_bad, conv_at: first_conv, acq }
}

fn lcg(s: &mut u64) -> f64 { *s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407); (*s >> 11) as f64 / (1u64 << 53) as f64 }

fn main() {
    let mut cfg = CalibratorConfig::default();
    let args: Vec<String> = std::env::args().collect();
    for a in &args[1..] {
        let (k, v) = a.split_once('=').unwrap();
        let v: u32 = v.parse().unwrap();
        match k { "s" => cfg.smoothing_shift = v, "j" => cfg.drift_shift = v, "rt" => cfg.refine_tol_log2 = v, "ra" => cfg.reacquire_tol_log2 = v, "w" => cfg.window_len = v, "mt" => cfg.max_window_ticks = v, "ct" => cfg.conv_tol_log2 = v, "k" => cfg.anchor_slots_log2 = v, "d" => cfg.anchor_decimation_log2 = v, _ => panic!() }
    }
    let w = cfg.window_len as f64;
    // G1
    let mut seed = 7u64;
    let mut worst = 0.0f64;
    let mut fails = 0;
    let mut bad = 0;
    for i in 0..40 {
        let a1 = 0.05 + 0.03 * lcg(&mut seed);
        let r = 0.75 + 0.5 * lcg(&mut seed);
        let o1 = (lcg(&mut seed) * 0.2 - 0.1) * a1;
        let o2 = (lcg(&mut seed) * 0.2 - 0.1) * a1;
        let spc = (8f64.ln() + (4000f64 / 8.0).ln() * (i as f64 / 39.0)).exp();
        let sgn = if lcg(&mut seed) < 0.5 { -1.0 } else { 1.0 };
        let n = ((30.0 * spc).max(12.0 * w)) as usize;
        let mut s = SensorSpec::simple(o1, o2, a1, a1 * r, sgn * 1e6 / spc, 1e6, n);
        s.start_deg = 180.0 * lcg(&mut seed);
        let res = run(&s, &cfg);
        let lim = 4usize.max((4.0 * w / spc).ceil() as usize);
        let rel = res.settled.map_or(f64::INFINITY, |c| c as f64 / lim as f64);
        worst = worst.max(rel);
        let ce = &res.ce;
        let wa = (lim..ce.len()).map(|k| (k, ce.max_deg[k] / (1.25 * ce.oracle_max_deg[k] + 0.0005))).fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        if res.settled.is_none_or(|c| c > lim) { fails += 1; print!("  worst after lim: cycle {} at {:.3}x", wa.0, wa.1); println!("  G1 fail spc {spc:.1} r {r:.3} o {:.3} {:.3}: settled {:?} lim {lim} of {}", o1/a1, o2/a1, res.settled, res.ncyc); }
        bad += res.conv_bad;
    }
    println!("G1: fails {fails}/40, worst settled/limit {worst:.2}, conv_bad samples {bad}");
    // G2: noisy varying
    let mut fails2 = 0; let mut worst_half = 0.0f64;
    for k in 0..12 {
        let noise = [5e-6, 10e-6, 20e-6][k % 3];
        let a1 = 0.06 + 0.02 * lcg(&mut seed);
        let r = 0.75 + 0.5 * lcg(&mut seed);
        let o1 = (lcg(&mut seed) * 0.2 - 0.1) * a1;
        let o2 = (lcg(&mut seed) * 0.2 - 0.1) * a1;
        let f0 = 300.0 + 2000.0 * lcg(&mut seed);
        let rot = vec![
            Segment::Wobble { mean_hz: f0, depth_hz: 0.4 * f0, mod_hz: 37.0, duration_s: 0.03 },
            Segment::Ramp { from_hz: f0, to_hz: -f0, duration_s: 0.01 },
            Segment::Hold { duration_s: 0.005 },
            Segment::Constant { speed_hz: -0.7 * f0, duration_s: 0.015 },
            Segment::Ramp { from_hz: -0.7 * f0, to_hz: f0, duration_s: 0.01 },
            Segment::Wobble { mean_hz: f0, depth_hz: 0.5 * f0, mod_hz: 23.0, duration_s: 0.01 },
        ];
        let s = SensorSpec { sample_rate_hz: 1e6, start_deg: 180.0 * lcg(&mut seed), bridge1: Bridge { offset_v: o1, amplitude_v: a1, harmonics: vec![] }, bridge2: Bridge { offset_v: o2, amplitude_v: a1 * r, harmonics: vec![] }, alpha_deg: 0.0, noise_rms_v: noise, seed: k as u64, drift: None, rotation: rot, adc: Some(Adc::default()) };
        if std::env::var("DUMP").ok() == Some(k.to_string()) { dump(&s, &cfg); }
        let res = run(&s, &cfg);
        let hr = res.half_max / (1.15 * res.half_or + 0.0005);
        worst_half = worst_half.max(hr);
        if res.settled.is_none_or(|c| c > 8) || hr > 1.0 { fails2 += 1; }
        let ce = &res.ce;
        let badc: Vec<String> = (8..ce.len()).filter(|&k| !ce.within(k, 1.25, 0.0005)).map(|k| format!("{k}@{}:{:.3}", ce.start[k], ce.max_deg[k] / (1.25 * ce.oracle_max_deg[k] + 0.0005))).collect();
        println!("    bad cycles {badc:?}");
        println!("  G2 conv_frac {:.3} f0 {f0:.0} noise {noise:e} r {r:.2}: settled {:?}/{} half {:.4}/{:.4}={:.3} conv_bad {} conv_at {:?} acq {}", res.conv_frac, res.settled, res.ncyc, res.half_max, res.half_or, res.half_ratio, res.conv_bad, res.conv_at, res.acq);
    }
    println!("G2: fails {fails2}/12 worst half/limit {worst_half:.3}");
    if std::env::var("DUMPD").is_ok() {
        let mut c = cfg.clone(); c.window_len = 1024; c.max_window_ticks = 5; c.smoothing_shift = 2; c.drift_shift = 10; c.refine_tol_log2 = 11; c.reacquire_tol_log2 = 11; c.conv_tol_log2 = 15; c.anchor_decimation_log2 = 0; c.anchor_slots_log2 = 3;
        let mut s = SensorSpec::simple(3e-3, -2e-3, 0.068, 0.060, 1e6 / 700.0, 1e6, 80_000); s.drift = Some(Drift { model: DriftModel::Linear, tau_s: 0.0, offset1_v: 0.25e-3, offset2_v: 0.0, amplitude1_rel: 0.0, amplitude2_rel: 0.0 });
        dump(&s, &c);
        let r = run(&s, &c);
        let ce = &r.ce;
        for k in 0..12 { println!("cycle {k} start {} max {:.5} or {:.5}", ce.start[k], ce.max_deg[k], ce.oracle_max_deg[k]); }
    }
    // G3 drift
    for (k, noise) in [0.0, 10e-6, 20e-6].iter().enumerate() {
        let mut s = SensorSpec::simple(3e-3, -2e-3, 0.068, 0.060, 1e6 / 700.0, 1e6, 80_000);
        s.noise_rms_v = *noise; s.seed = 100 + k as u64;
        s.drift = Some(Drift { model: DriftModel::Linear, tau_s: 0.0, offset1_v: 1e-3, offset2_v: 0.0, amplitude1_rel: 0.0, amplitude2_rel: 0.0 });
        if std::env::var("DUMP3").ok() == Some(k.to_string()) { dump(&s, &cfg); }
        let res = run(&s, &cfg);
        println!("G3 drift noise {noise:e}: half {:.4}/{:.4} = {:.3} (goal 1.2) settled {:?} conv_bad {}", res.half_max, res.half_or, res.half_ratio, res.settled, res.conv_bad);
    }
    // G4 steps
    let mut worst4 = 0usize; let mut spurious = 0; let mut stale = 0usize;
    for k in 0..12 {
        let spc = [300.0, 500.0, 700.0, 1000.0, 1500.0, 2500.0][k % 6];
        let noise = if k < 6 { 10e-6 } else { 20e-6 };
        let sgn = if k % 2 == 0 { 1.0 } else { -1.0 };
        let mut s = SensorSpec::simple(3e-3, -2e-3, 0.068, 0.060, 1e6 / spc, 1e6, 160_000);
        s.noise_rms_v = noise; s.seed = 200 + k as u64; s.start_deg = 17.0 * k as f64;
        let t_step = 0.08 + 0.0003 * k as f64;
        s.drift = Some(Drift { model: DriftModel::Step, tau_s: t_step, offset1_v: 2e-3 * sgn, offset2_v: -2e-3 * sgn, amplitude1_rel: 0.02, amplitude2_rel: 0.0 });
        if std::env::var("DUMP4").ok() == Some(k.to_string()) { dump(&s, &cfg); }
        let res = run(&s, &cfg);
        let ce = &res.ce;
        let step_at = (t_step * 1e6) as usize;
        let kc = ce.start.partition_point(|&x| x <= step_at);
        let mut c = None;
        for q in (kc..ce.len()).rev() { if !ce.within(q, 1.25, 0.0005) { break; } c = Some(q); }
        let re = c.map_or(usize::MAX, |c| c - kc);
        worst4 = worst4.max(re);
        if res.acq != 2 { spurious += 1; }
        stale += res.conv_bad;
        println!("  G4 spc {spc} noise {noise:e}: resettled after {re} cycles, acquisitions {}, conv_bad {}", res.acq, res.conv_bad);
    }
    println!("G4: worst {worst4} cycles, wrong acquisition counts {spurious}, conv_bad samples {stale}");
    // G5 honesty over random configs
    let mut seed5 = 99u64; let mut bad5 = 0;
    let n5: usize = std::env::var("N5").ok().map_or(24, |v| v.parse().unwrap());
    for k in 0..n5 {
        let mut c = CalibratorConfig::default();
        c.window_len = [64, 128, 256, 512, 1024, 2048, 4096][(lcg(&mut seed5) * 7.0) as usize];
        c.max_window_ticks = 1 + (lcg(&mut seed5) * 32.0) as u32;
        c.smoothing_shift = (lcg(&mut seed5) * 9.0) as u32;
        c.drift_shift = (lcg(&mut seed5) * 17.0) as u32;
        c.refine_tol_log2 = 4 + (lcg(&mut seed5) * 27.0) as u32;
        c.reacquire_tol_log2 = 2 + (lcg(&mut seed5) * 15.0) as u32;
        c.anchor_decimation_log2 = (lcg(&mut seed5) * 9.0) as u32;
        c.anchor_slots_log2 = (lcg(&mut seed5) * 4.0) as u32;
        c.conv_tol_log2 = std::env::var("CTLO").ok().map_or(13, |v| v.parse().unwrap()) + (lcg(&mut seed5) * 4.0) as u32;
        if c.validate().is_err() || pipeline(&c).validate().is_err() { continue; }
        let cases: Vec<SensorSpec> = vec![
            amrcomp_model::paper::case_sensor(&amrcomp_model::paper::cases()[k % 5], 1997.0, 100_000),
            { let mut s = SensorSpec::simple(4e-3, 2e-3, 0.07, 0.055, -1e6 / 900.0, 1e6, 100_000); s.noise_rms_v = 20e-6; s.seed = k as u64; s },
            { let mut s = SensorSpec::simple(3e-3, -2e-3, 0.068, 0.060, 1e6 / 700.0, 1e6, 80_000); s.drift = Some(Drift { model: DriftModel::Linear, tau_s: 0.0, offset1_v: 0.25e-3, offset2_v: 0.0, amplitude1_rel: 0.0, amplitude2_rel: 0.0 }); s },
        ];
        for (ci, s) in cases.iter().enumerate() { let r = run(s, &c); if r.conv_bad > 0 { bad5 += 1; println!("  G5 dishonest case {ci}: w {} mt {} s {} j {} rt {} ra {} ct {} dec {} slots {} conv_bad {} conv_at {:?}", c.window_len, c.max_window_ticks, c.smoothing_shift, c.drift_shift, c.refine_tol_log2, c.reacquire_tol_log2, c.conv_tol_log2, c.anchor_decimation_log2, c.anchor_slots_log2, r.conv_bad, r.conv_at); } }
    }
    println!("G5: dishonest runs {bad5}");
    // G5 paper cases
    for c in amrcomp_model::paper::cases() {
        let s = amrcomp_model::paper::case_sensor(&c, 1997.0, 60_000);
        if std::env::var("DUMPP").ok() == Some(c.case.to_string()) { dump(&s, &cfg); }
        let res = run(&s, &cfg);
        println!("paper case {}: settled {:?} conv_at {:?} ({:.1} cycles) half max {:.5} (or {:.5}) conv_bad {}", c.case, res.settled, res.conv_at, res.conv_at.map_or(f64::NAN, |c| c as f64 / res.spc), res.half_max, res.half_or, res.conv_bad);
    }
    // stress
    for (name, s) in amrcomp_model::evalset::stress_set() {
        if std::env::var("DUMPS").ok().as_deref() == Some(name) { dump(&s, &cfg); }
        let res = run(&s, &cfg);
        println!("stress {name}: settled {:?}/{} half ratio {:.3} conv_bad {} conv_at {:?} acq {} conv_frac {:.3}", res.settled, res.ncyc, res.half_ratio, res.conv_bad, res.conv_at, res.acq, res.conv_frac);
    }
}

fn dump(s: &SensorSpec, cfg: &CalibratorConfig) {
    let sim = s.simulate().unwrap();
    let mut cal = amrcomp_model::Calibrator::new(cfg.clone()).unwrap();
    let a1 = s.bridge1.amplitude_v;
    let mut th = vec![];
    for (i, (&x, &y)) in sim.trace.vout1.iter().zip(&sim.trace.vout2).enumerate() {
        let o = cal.step(x, y);
        th.push(o.theta_deg);
        if o.status & status::UPDATED != 0 {
            let st = cal.state();
            let f = st.f;
            let (e1, e2) = f.amplitudes_v();
            let t = &sim.truth;
            println!("{i:6} {} level {} n {} o_err {:.2e} {:.2e} ratio_err {:.2e}", status::describe(o.status), st.level, st.tracked, (f.offset1_v - t.offset1_v[i]) / a1, (f.offset2_v - t.offset2_v[i]) / a1, (e1 / e2) / (t.amplitude1_v[i] / t.amplitude2_v[i]) - 1.0);
        }
    }
    let or = eval::oracle_theta(&sim.trace, &sim.truth);
    let ce = cycle_errors(sim.trace.theta_deg.as_ref().unwrap(), &th, &or);
    for k in 0..ce.len() {
        if !ce.within(k, 1.25, 0.0005) { println!("bad cycle {k} start {} max {:.5} oracle {:.5}", ce.start[k], ce.max_deg[k], ce.oracle_max_deg[k]); }
    }
}
