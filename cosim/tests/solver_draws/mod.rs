//! The solver's draws, shared by the RTL block test (`block_solver.rs`) and
//! the microcoded solver's test (`ucode_solver.rs`): windows and states
//! that reach every path of the solve (see `block_solver.rs`'s doc). The
//! widths come from a lookup by the header's parameter names, so that a
//! Verilated block or the generated header can supply them.
#![allow(dead_code)]

use amrcomp_eval::paper;
use amrcomp_model::control::drift::Detector;
use amrcomp_model::control::extremes::Extremes;
use amrcomp_model::control::sequencer::Gear;
use amrcomp_model::fxp::accumulate::FxSums;
use amrcomp_model::fxp::arith::wrap_s;
use amrcomp_model::fxp::noise::FxNoiseMeter;
use amrcomp_model::fxp::{FxCalibrator, FxState, PipelineConfig};
use proptest::prelude::*;
use std::sync::OnceLock;

/// What the calibrator went through on the paper's cases: its states (every
/// 61 samples from reset) and each case's codes.
pub struct Corpus {
    pub states: Vec<FxState>,
    pub codes: Vec<Vec<(i64, i64)>>,
}

pub fn corpus() -> &'static Corpus {
    static C: OnceLock<Corpus> = OnceLock::new();
    C.get_or_init(|| corpus_of(&PipelineConfig::default()))
}

/// The corpus of a configuration (states and codes at its widths).
pub fn corpus_of(cfg: &PipelineConfig) -> Corpus {
    let adc = cfg.adc();
    let (mut states, mut codes) = (vec![], vec![]);
    for case in paper::cases() {
        let mut spec = paper::case_sensor(&case, paper::F_ONLINE_HZ, 12_000);
        spec.noise_rms_v = 20e-6;
        let tr = spec.simulate().expect("valid").trace;
        let c: Vec<(i64, i64)> = tr.vout1.iter().zip(&tr.vout2).map(|(&a, &b)| (adc.code(a), adc.code(b))).collect();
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
}

/// A detector as the RTL holds it: {k[4:0], run[3:0], sign[1:0]} (sign 01
/// +, 11 −, 00 none).
pub fn det_bits(d: &Detector) -> u128 {
    let sg = match d.sign {
        1 => 0b01,
        -1 => 0b11,
        _ => 0,
    };
    (u128::from(d.k) << 6) | (u128::from(d.run) << 2) | sg
}

pub fn gear_code(g: Gear) -> u128 {
    match g {
        Gear::Seed => 0,
        Gear::Refine => 1,
        Gear::Track => 2,
    }
}

/// One draw: indices into the corpus, the selectors and raw bits the
/// window is made from.
#[derive(Clone, Debug)]
pub struct Draw {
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

pub fn draw() -> impl Strategy<Value = Draw> {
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
pub struct Case {
    pub sums: FxSums,
    pub ext: Extremes<i64>,
    pub noise: FxNoiseMeter,
    pub covered: bool,
    pub ticks: u32,
    pub gear: Gear,
    pub w: FxState,
    pub b: FxState,
}

/// The case of draw `d` at the default configuration, widths by `param`
/// (the header's names).
pub fn make(d: &Draw, param: &dyn Fn(&str) -> u32) -> Case {
    make_at(d, &PipelineConfig::default(), corpus(), param)
}

/// The case of draw `d` at `cfg`, from `c` (that configuration's corpus).
pub fn make_at(d: &Draw, cfg: &PipelineConfig, c: &Corpus, param: &dyn Fn(&str) -> u32) -> Case {
    let f = cfg.formats();
    let p = param;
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
