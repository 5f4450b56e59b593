//! Block test of `solver` (the solver FSM on the divider, the square root
//! and the multiplier) against its model twin, `fxp::solver::solve`, at the
//! default configuration's widths, on the serial multiplier (the folded
//! schedule) and on the parallel one.
//!
//! The test plays the top's part: it presents a window (the seven sums, the
//! four extreme samples, the noise sums, coverage, gear, ticks), the state
//! W the window used and the state B in force, pulses `start_i`, holds every
//! input until `done_o`, and checks the outcome (update, reject, no
//! coverage, re-acquisition), the next gear, CONVERGED and every register of
//! the new state, the detectors packed, and the anchor move.
//!
//! Draws: W and B are states the model's calibrator reached on the paper's
//! cases (from reset, through acquisition and tracking), B at or after W,
//! each offset sometimes moved. The sums are made from a chosen estimate:
//! an offset step and an amplitude ratio against W, log-uniform over the
//! deviation levels (so every use of the window, every detector path and
//! both ramps occur), on denominators of any size, with the rounding of
//! the numerator random; one draw in eight takes raw sums (the singular
//! tests, signs, zeros). The extreme samples are those of a stretch of the
//! case's trace (the seed's conic), four points of an ellipse of drawn
//! offsets and amplitudes (imbalances up to 2^9.5, where the seed's
//! divisions fail), or raw codes.
//!
//! Starts come back to back (the next start on the clock after `done_o`)
//! and without a reset between draws.

use amrcomp_cosim::block::Block;
use amrcomp_model::fxp::accumulate::FxSums;
use amrcomp_model::fxp::arith::{round_shr, wrap_s};
use amrcomp_model::fxp::noise::FxNoiseMeter;
use amrcomp_model::fxp::solver::{solve, FxWindow};
use amrcomp_model::fxp::{FxCalibrator, FxState, PipelineConfig};
use amrcomp_model::online::drift::Detector;
use amrcomp_model::online::extremes::Extremes;
use amrcomp_model::online::sequencer::{Gear, Reject, Solution};
use amrcomp_model::paper;
use proptest::prelude::*;
use std::sync::OnceLock;

/// What the calibrator went through on the paper's cases: its states (every
/// 61 samples from reset) and each case's codes.
struct Corpus {
    states: Vec<FxState>,
    codes: Vec<Vec<(i64, i64)>>,
}

fn corpus() -> &'static Corpus {
    static C: OnceLock<Corpus> = OnceLock::new();
    C.get_or_init(|| {
        let cfg = PipelineConfig::default();
        let adc = cfg.adc();
        let (mut states, mut codes) = (vec![], vec![]);
        for case in paper::cases() {
            let mut spec = paper::case_sensor(&case, paper::F_ONLINE_HZ, 12_000);
            spec.noise_rms_v = 20e-6;
            let tr = spec.simulate().expect("valid").trace;
            let c: Vec<(i64, i64)> =
                tr.vout1.iter().zip(&tr.vout2).map(|(&a, &b)| (adc.code(a), adc.code(b))).collect();
            let mut m = FxCalibrator::new(cfg.clone()).expect("valid");
            for (i, &(x, y)) in c.iter().enumerate() {
                m.step(x, y);
                if i % 61 == 0 {
                    states.push(m.state());
                }
            }
            codes.push(c);
        }
        Corpus { states, codes }
    })
}

/// A detector as the RTL holds it: {k[4:0], run[3:0], sign[1:0]} (sign 01
/// +, 11 −, 00 none).
fn det_bits(d: &Detector) -> u128 {
    let sg = match d.sign {
        1 => 0b01,
        -1 => 0b11,
        _ => 0,
    };
    (u128::from(d.k) << 6) | (u128::from(d.run) << 2) | sg
}

fn gear_code(g: Gear) -> u128 {
    match g {
        Gear::Seed => 0,
        Gear::Refine => 1,
        Gear::Track => 2,
    }
}

/// One draw: indices into the corpus, the selectors and raw bits the
/// window is made from.
#[derive(Clone, Debug)]
struct Draw {
    w: usize,
    b_ahead: usize,
    gear: u8,
    covered: u8,
    ticks: u16,
    /// Offset steps and amplitude ratios: log2 magnitudes and signs.
    step: [(u8, bool); 4],
    dens: [u8; 3],
    raw: [u128; 9],
    /// The extremes: a stretch of case `ext.0`'s codes at `ext.1` of
    /// length `ext.2`, raw codes when `ext.3` is 0, or an ellipse of drawn
    /// offsets and amplitudes (from the raw bits) when it is 1.
    ext: (u8, u16, u16, u8),
    noise: (u8, u16),
    /// B's offsets moved (`moved.0` 0), or W's and B's near a rail (1).
    moved: (u8, i64, i64),
    /// B's detectors, drawn (any state) when the top bit is set.
    det: [u16; 2],
}

fn draw() -> impl Strategy<Value = Draw> {
    (
        (any::<usize>(), 0usize..4, 0u8..3, 0u8..16, 1u16..=255, any::<[u16; 2]>()),
        any::<[(u8, bool); 4]>(),
        any::<[u8; 3]>(),
        any::<[u128; 9]>(),
        (any::<u8>(), any::<u16>(), 1u16..2000, 0u8..8),
        (any::<u8>(), any::<u16>()),
        (0u8..4, -4000i64..4000, -4000i64..4000),
    )
        .prop_map(|((w, b_ahead, gear, covered, ticks, det), step, dens, raw, ext, noise, moved)| Draw {
            w,
            b_ahead,
            gear,
            covered,
            ticks,
            step,
            dens,
            raw,
            ext,
            noise,
            moved,
            det,
        })
}

/// Everything one start presents.
struct Case {
    sums: FxSums,
    ext: Extremes<i64>,
    noise: FxNoiseMeter,
    covered: bool,
    ticks: u32,
    gear: Gear,
    w: FxState,
    b: FxState,
}

fn make(d: &Draw, blk: &Block) -> Case {
    let cfg = PipelineConfig::default();
    let f = cfg.formats();
    let c = corpus();
    let p = |n: &str| blk.param(n) as u32;
    let wi = d.w % c.states.len();
    let mut w = c.states[wi];
    let mut b = c.states[(wi + d.b_ahead).min(c.states.len() - 1)];
    let ob = p("OffsetW");
    if d.moved.0 == 0 {
        b.f.offset1 = wrap_s(i128::from(b.f.offset1 + d.moved.1), ob) as i64;
        b.f.offset2 = wrap_s(i128::from(b.f.offset2 + d.moved.2), ob) as i64;
    }
    if d.moved.0 == 1 {
        // W and B near a rail of the offset registers (both moved alike, so
        // the estimate stays near W): the tracking sums' saturation.
        let lim = (1i64 << (ob - 1)) - 1;
        let rail = |o: i64, m: i64| if m >= 0 { lim - m - o } else { -lim - 1 - m - o };
        let (d1, d2) = (rail(w.f.offset1, d.moved.1), rail(w.f.offset2, d.moved.2));
        for st in [&mut w, &mut b] {
            st.f.offset1 = wrap_s(i128::from(st.f.offset1 + d1), ob) as i64;
            st.f.offset2 = wrap_s(i128::from(st.f.offset2 + d2), ob) as i64;
        }
    }
    for (k, &r) in d.det.iter().enumerate() {
        if r & 0x8000 != 0 {
            let sign = [0, 1, -1][usize::from(r % 3)];
            // A run only with a sign (as the detector's step leaves it).
            let run = if sign == 0 { 0 } else { u32::from(r >> 2) % 16 };
            b.detect[k] = Detector { sign, run, k: u32::from(r >> 6) % 32 };
        }
    }
    let gear = [Gear::Seed, Gear::Refine, Gear::Track][d.gear as usize];
    // A value of `bits` bits from raw bits: the top bits, unsigned.
    let top = |r: u128, bits: u32| (r >> (128 - bits)) as i128;
    // log-uniform positive value below 2^bits.
    let logu = |sel: u8, r: u128, bits: u32| -> i128 {
        let k = 1 + u32::from(sel) % bits;
        let v = top(r, k);
        v.max(1)
    };
    let (tnw, tdw, pnw, pdw) = (p("AccTriNumW"), p("AccTriDenW"), p("AccPairNumW"), p("AccPairDenW"));
    let sums = if d.dens[0] % 8 == 0 {
        // Raw sums, any value (the singular tests): numerators signed,
        // denominators (sums of |den|) unsigned, as the ports are.
        let s = |r: u128, bits: u32| wrap_s(top(r, bits), bits);
        let z = |v: i128, r: u128| if r % 5 == 0 { 0 } else { v };
        FxSums {
            tri_num1: z(s(d.raw[0], tnw), d.raw[0]),
            tri_num2: z(s(d.raw[1], tnw), d.raw[1]),
            tri_den: z(top(d.raw[2], tdw), d.raw[2]),
            pair_num7: z(s(d.raw[3], pnw), d.raw[3]),
            pair_den7: z(top(d.raw[4], pdw), d.raw[4]),
            pair_num8: z(s(d.raw[5], pnw), d.raw[5]),
            pair_den8: z(top(d.raw[6], pdw), d.raw[6]),
        }
    } else {
        // An estimate E of W's offsets moved by ±2^k LSB and amplitudes
        // scaled by 1 ± 2^-k, made into sums over random denominators.
        let (df, af) = (cfg.div_frac_bits, cfg.axis_frac_bits);
        let den = |sel: u8, r: u128, bits: u32| logu(sel, r, bits - 2);
        let td = den(d.dens[0], d.raw[2], tdw);
        let (d7, d8) = (den(d.dens[1], d.raw[4], pdw), den(d.dens[2], d.raw[6], pdw));
        let off_step = |(k, neg): (u8, bool)| {
            let v = if k % 24 == 0 { 0 } else { 1i128 << (k % 24) };
            if neg {
                -v
            } else {
                v
            }
        };
        // cu = step * 2^shift_offset / W.t (the estimate's offset step), in
        // point units * 2^DF; the numerator's low bits random.
        let cen = |st: i128, t: u64, r: u128| -> i128 {
            let cu = (st << f.shift_offset.max(0)) / i128::from(t.max(1));
            let num = (cu * td) >> df;
            let lim = (1i128 << (tnw - 1)) - 1;
            (num + (r as i128 % td.max(1))).clamp(-lim, lim)
        };
        let axis = |a2: u64, t: u64, (k, neg): (u8, bool), dn: i128, r: u128| -> i128 {
            let a = i128::from(a2);
            let k = u32::from(k) % 40;
            let a = if k >= 39 {
                a
            } else if neg {
                a - (a >> k)
            } else {
                a + (a >> k)
            };
            let s = (a << f.shift_a2.max(0)) / (i128::from(t) * i128::from(t)).max(1);
            let num = (s * dn) >> af;
            let lim = (1i128 << (pnw - 1)) - 1;
            (num + (r as i128 % dn.max(1))).clamp(-lim, lim)
        };
        FxSums {
            tri_num1: cen(off_step(d.step[0]), w.f.t, d.raw[0]),
            tri_num2: cen(off_step(d.step[1]), w.f.t1, d.raw[1]),
            tri_den: td,
            pair_num7: axis(w.f.a1sq, w.f.t, d.step[2], d7, d.raw[3]),
            pair_den7: d7,
            pair_num8: axis(w.f.a2sq, w.f.t1, d.step[3], d8, d.raw[5]),
            pair_den8: d8,
        }
    };
    let mut ext = Extremes::default();
    if d.ext.3 == 1 {
        // Four points of an ellipse near the axes (phases 90k° ± 20°), the
        // amplitudes log-uniform over 2^5..2^14.5 codes each, so that
        // imbalances up to 2^9.5 make the seed's ρ and A2² fail or vanish.
        let lim = (1i64 << (p("AdcBits") - 1)) - 1;
        let r = d.raw[7];
        let amp = |bits: u128| 2f64.powf(5.0 + (bits % 1000) as f64 * 9.5 / 1000.0);
        let off = |bits: u128| ((bits % 8192) as i64 - 4096) as f64;
        let (a1, a2, o1, o2) = (amp(r), amp(r >> 10), off(r >> 20), off(r >> 33));
        for k in 0..4 {
            let ph = (90.0 * f64::from(k) + ((d.raw[8] >> (8 * k)) % 41) as f64 - 20.0).to_radians();
            let at = |o: f64, a: f64, c: f64| ((o + a * c).round() as i64).clamp(-lim - 1, lim);
            ext.visit((at(o1, a1, ph.cos()), at(o2, a2, ph.sin())));
        }
    } else if d.ext.3 != 0 {
        let codes = &c.codes[d.ext.0 as usize % c.codes.len()];
        let at = d.ext.1 as usize % (codes.len() - 2000);
        for &pt in &codes[at..at + d.ext.2 as usize] {
            ext.visit(pt);
        }
    } else {
        let ab = p("AdcBits");
        for k in 0..4 {
            let x = wrap_s(top(d.raw[7] << (32 * k), ab), ab) as i64;
            let y = wrap_s(top(d.raw[8] << (32 * k), ab), ab) as i64;
            ext.visit((x, y));
        }
    }
    let mut noise = FxNoiseMeter::default();
    let cw = p("NoiseCountW");
    noise.count = u32::from(d.noise.1) % (1 << cw);
    noise.sum = logu(d.noise.0, d.raw[7], p("NoiseSumW") - 1);
    if d.noise.0 % 16 == 0 {
        noise.sum = 0;
    }
    Case { sums, ext, noise, covered: d.covered != 0, ticks: u32::from(d.ticks), gear, w, b }
}

/// The model's outcome of a case.
type Outcome = Result<Solution<FxState>, Reject>;

/// Presents a case, starts the solver, waits for done_o and checks
/// everything against `solve`; returns the model's outcome.
fn run(blk: &mut Block, cs: &Case) -> Result<Outcome, TestCaseError> {
    let cfg = PipelineConfig::default();
    let f = cfg.formats();
    let names = [
        "OffsetW",
        "RW",
        "GainW",
        "TW",
        "DriftOW",
        "DriftAW",
        "AdcBits",
        "AccTriNumW",
        "AccTriDenW",
        "AccPairNumW",
        "AccPairDenW",
        "NoiseSumW",
        "NoiseCountW",
        "DetectW",
        "GainShift",
        "EstDrop",
    ];
    let pv: std::collections::HashMap<&str, u32> = names.iter().map(|&n| (n, blk.param(n) as u32)).collect();
    let p = |n: &str| pv[n];
    let (ob, rw, gw, tw) = (p("OffsetW"), p("RW"), p("GainW"), p("TW"));
    let (dow, daw, ab) = (p("DriftOW"), p("DriftAW"), p("AdcBits"));
    let s = &cs.sums;
    blk.set("covered_i", i128::from(cs.covered), 1);
    blk.set("gear_i", gear_code(cs.gear) as i128, 2);
    for (port, v, bits) in [
        ("tri_num1_i", s.tri_num1, p("AccTriNumW")),
        ("tri_num2_i", s.tri_num2, p("AccTriNumW")),
        ("tri_den_i", s.tri_den, p("AccTriDenW")),
        ("pair_num7_i", s.pair_num7, p("AccPairNumW")),
        ("pair_den7_i", s.pair_den7, p("AccPairDenW")),
        ("pair_num8_i", s.pair_num8, p("AccPairNumW")),
        ("pair_den8_i", s.pair_den8, p("AccPairDenW")),
    ] {
        blk.set(port, v, bits);
    }
    let pts = cs.ext.points();
    blk.set("evld_i", if pts.is_some() { 0b1111 } else { 0 }, 4);
    for (k, &(x, y)) in pts.unwrap_or([(0, 0); 4]).iter().enumerate() {
        blk.set(&format!("ex{}_i", k + 1), i128::from(x), ab);
        blk.set(&format!("ey{}_i", k + 1), i128::from(y), ab);
    }
    blk.set("nsum_i", cs.noise.sum, p("NoiseSumW"));
    blk.set("ncnt_i", i128::from(cs.noise.count), p("NoiseCountW"));
    let (w, b) = (&cs.w.f, &cs.b);
    for (port, v, bits) in [
        ("w_o1_i", i128::from(w.offset1), ob),
        ("w_o2_i", i128::from(w.offset2), ob),
        ("w_t_i", i128::from(w.t), tw),
        ("w_t1_i", i128::from(w.t1), tw),
        ("w_a1_i", i128::from(w.a1sq), rw),
        ("w_a2_i", i128::from(w.a2sq), rw),
        ("w_r_i", i128::from(w.mean_r), rw),
        ("b_o1_i", i128::from(b.f.offset1), ob),
        ("b_o2_i", i128::from(b.f.offset2), ob),
        ("b_a1_i", i128::from(b.f.a1sq), rw),
        ("b_a2_i", i128::from(b.f.a2sq), rw),
        ("b_v1_i", i128::from(b.drift[0]), dow),
        ("b_v2_i", i128::from(b.drift[1]), dow),
        ("b_v3_i", i128::from(b.drift[2]), daw),
        ("b_v4_i", i128::from(b.drift[3]), daw),
        ("b_lvl_i", i128::from(b.level), 5),
        ("b_trk_i", i128::from(b.tracked), 8),
        ("b_mlv_i", i128::from(b.mean_level), 8),
        ("b_g1_i", i128::from(b.f.g1), gw),
        ("b_g2_i", i128::from(b.f.g2), gw),
        ("b_det1_i", det_bits(&b.detect[0]) as i128, p("DetectW")),
        ("b_det2_i", det_bits(&b.detect[1]) as i128, p("DetectW")),
        ("n_i", i128::from(cs.ticks), 9),
    ] {
        blk.set(port, v, bits);
    }
    blk.set("start_i", 1, 1);
    blk.clock();
    blk.set("start_i", 0, 1);
    let mut clocks = 1;
    if blk.param("Folded") == 1 {
        // The sums on the copy port as accumulate_fold hands them over after
        // the window's clear: the seven words in its order, a clock each,
        // the last with sum_last_i, after an idle clock or two.
        let sw = blk.param("SumW") as u32;
        let words = [
            (6u8, s.pair_den8),
            (5, s.pair_den7),
            (2, s.tri_den),
            (3, s.pair_num7),
            (4, s.pair_num8),
            (0, s.tri_num1),
            (1, s.tri_num2),
        ];
        blk.clock();
        clocks += 1;
        for (k, &(idx, v)) in words.iter().enumerate() {
            blk.set("sum_vld_i", 1, 1);
            blk.set("sum_last_i", i128::from(k == words.len() - 1), 1);
            blk.set("sum_idx_i", i128::from(idx), 3);
            blk.set("sum_data_i", v, sw);
            blk.clock();
            clocks += 1;
            prop_assert_eq!(blk.get("done_o"), 0, "solver: done_o before the sums are in");
        }
        blk.set("sum_vld_i", 0, 1);
        blk.set("sum_last_i", 0, 1);
    }
    while blk.get("done_o") == 0 {
        prop_assert!(clocks < 20_000, "solver: no done_o after {} clocks", clocks);
        blk.clock();
        clocks += 1;
    }
    let win = FxWindow { sums: s, extremes: &cs.ext, noise: &cs.noise, covered: cs.covered, ticks: cs.ticks };
    let want = solve(&win, &cs.w, b, cs.gear, &cfg, &f);
    let (upd, rej, noc) = (blk.get("update_o"), blk.get("reject_o"), blk.get("nocov_o"));
    match &want {
        Err(r) => {
            prop_assert_eq!((upd, rej, noc), (0, 1, u128::from(*r == Reject::NoCoverage)), "solver: reject {:?}", r);
        }
        Ok(sol) => {
            prop_assert_eq!((rej, blk.get("next_o")), (0, gear_code(sol.next)), "solver: next gear");
            match sol.update {
                None => prop_assert_eq!(upd, 0, "solver: re-acquisition updates"),
                Some(n) => {
                    prop_assert_eq!(upd, 1, "solver: no update");
                    prop_assert_eq!(blk.get("conv_o"), u128::from(sol.converged), "solver: CONVERGED");
                    let sg = |port: &str, bits| blk.get_signed(port, bits);
                    let ug = |port: &str| blk.get(port) as i128;
                    let gs = p("GainShift") + p("EstDrop");
                    let mv =
                        |o: i64, no: i64, g: u64| wrap_s(round_shr(i128::from(o - no) * i128::from(g), gs), f.point);
                    let got = [
                        sg("o1_o", ob),
                        sg("o2_o", ob),
                        ug("g1_o"),
                        ug("g2_o"),
                        ug("t_o"),
                        ug("t1_o"),
                        ug("a1_o"),
                        ug("a2_o"),
                        ug("r_o"),
                        sg("v1_o", dow),
                        sg("v2_o", dow),
                        sg("v3_o", daw),
                        sg("v4_o", daw),
                        ug("lvl_o"),
                        ug("trk_o"),
                        ug("mlv_o"),
                        ug("det1_o"),
                        ug("det2_o"),
                        sg("dx_o", f.point),
                        sg("dy_o", f.point),
                    ];
                    let nf = &n.f;
                    let exp = [
                        i128::from(nf.offset1),
                        i128::from(nf.offset2),
                        i128::from(nf.g1),
                        i128::from(nf.g2),
                        i128::from(nf.t),
                        i128::from(nf.t1),
                        i128::from(nf.a1sq),
                        i128::from(nf.a2sq),
                        i128::from(nf.mean_r),
                        i128::from(n.drift[0]),
                        i128::from(n.drift[1]),
                        i128::from(n.drift[2]),
                        i128::from(n.drift[3]),
                        i128::from(n.level),
                        i128::from(n.tracked),
                        i128::from(n.mean_level),
                        det_bits(&n.detect[0]) as i128,
                        det_bits(&n.detect[1]) as i128,
                        mv(b.f.offset1, nf.offset1, b.f.g1),
                        mv(b.f.offset2, nf.offset2, b.f.g2),
                    ];
                    const NAMES: [&str; 20] = [
                        "o1", "o2", "g1", "g2", "t", "t1", "a1", "a2", "r", "v1", "v2", "v3", "v4", "lvl", "trk",
                        "mlv", "det1", "det2", "dx", "dy",
                    ];
                    for k in 0..20 {
                        prop_assert_eq!(
                            got[k],
                            exp[k],
                            "solver: {}_o ({:?} gear, {} ticks)",
                            NAMES[k],
                            cs.gear,
                            cs.ticks
                        );
                    }
                }
            }
        }
    }
    blk.clock();
    Ok(want)
}

/// Which outcomes a run of draws reached: (reject, re-acquisition,
/// whole, track, converged, engaged detector) counts.
fn stream(name: &str, draws: &[Draw]) -> Result<[u32; 6], TestCaseError> {
    let mut blk = Block::new(name);
    blk.reset();
    let mut seen = [0u32; 6];
    for (i, d) in draws.iter().enumerate() {
        let cs = make(d, &blk);
        let outcome = run(&mut blk, &cs).map_err(|e| {
            TestCaseError::fail(format!(
                "{e}\n  at draw {i}: {d:?}\n  {:?}\n  gear {:?}, covered {}, ticks {}\n  W {:?}\n  B {:?}",
                cs.sums, cs.gear, cs.covered, cs.ticks, cs.w, cs.b
            ))
        })?;
        match outcome {
            Err(_) => seen[0] += 1,
            Ok(s) => match s.update {
                None => seen[1] += 1,
                Some(n) => {
                    seen[if n.tracked > 0 { 3 } else { 2 }] += 1;
                    seen[4] += u32::from(s.converged);
                    seen[5] += u32::from(n.detect.iter().any(|d| d.k > 0));
                }
            },
        }
    }
    Ok(seen)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]
    #[test]
    fn solver_folded_follows_the_model(draws in prop::collection::vec(draw(), 150..200)) {
        stream("solver_fold", &draws)?;
    }
    #[test]
    fn solver_parallel_follows_the_model(draws in prop::collection::vec(draw(), 150..200)) {
        stream("solver_par", &draws)?;
    }
}

/// The draws reach every outcome (else the random test would pass without
/// testing them): a fixed seed's stream, with its counts.
#[test]
fn solver_draws_reach_every_outcome() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(Config::default(), rng);
    let draws: Vec<Draw> = (0..600).map(|_| draw().new_tree(&mut runner).expect("draw").current()).collect();
    let seen = stream("solver_fold", &draws).expect("the solver follows the model");
    eprintln!("solver outcomes (reject, re-acquire, whole, track, converged, engaged): {seen:?}");
    assert!(seen.iter().all(|&n| n > 0), "an outcome never drawn: {seen:?}");
}
