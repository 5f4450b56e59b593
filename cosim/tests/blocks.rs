//! Block-level tests: each RTL module Verilated on its own
//! (`amrcomp_cosim::block`) against its model twin, exhaustively at small
//! widths and at random (proptest, plus directed corners) at the default
//! configuration's widths. A mismatch names the block, the inputs and
//! both results.

use amrcomp_cosim::block::Block;
use amrcomp_model::control::extremes::Extremes;
use amrcomp_model::control::sector::{sector, Coverage};
use amrcomp_model::control::sequencer::{Gear, Reject, Sequencer, Solution, Tick};
use amrcomp_model::fxp::arith::{round_sat_shr, round_shr, sat_u};
use amrcomp_model::fxp::compensate::{gain_mul, offset_sub};
use amrcomp_model::fxp::divider::{div_u, DivOut};
use amrcomp_model::fxp::gate::StepGate;
use amrcomp_model::fxp::noise::FxNoiseMeter;
use amrcomp_model::fxp::sqrt::isqrt;
use amrcomp_model::fxp::{FxFactors, FxState, PipelineConfig};
use proptest::prelude::*;

fn clog2(n: i64) -> u32 {
    64 - ((n - 1) as u64).leading_zeros()
}

/// One division on the RTL divider: the numerator split at `qbits` as the
/// solver's `dsplit` does; returns the result and the clocks from the
/// start edge to the one after which done_o is high.
fn divide(b: &mut Block, num: u128, den: u128, qbits: u32) -> (DivOut, u32) {
    let (dw, qw) = (b.param("DenW") as u32, b.param("QuotW") as u32);
    let hi = num >> qbits;
    let lo = (num & ((1u128 << qbits) - 1)) << (qw - qbits);
    b.set("start_i", 1, 1);
    b.set("ovf_i", i128::from(hi >> dw != 0), 1);
    b.set("hi_i", hi as i128, dw);
    b.set("lo_i", lo as i128, qw);
    b.set("den_i", den as i128, dw);
    b.set("qbits_i", i128::from(qbits), clog2(i64::from(qw) + 1));
    b.clock();
    b.set("start_i", 0, 1);
    let mut clocks = 1;
    while b.get("done_o") == 0 {
        assert!(clocks <= qw + 2, "{}: no done_o after {clocks} clocks", "divider");
        b.clock();
        clocks += 1;
    }
    let out = DivOut { q: b.get("q_o"), overflow: b.get("overflow_o") == 1, by_zero: b.get("by_zero_o") == 1 };
    (out, clocks)
}

fn check_divide(b: &mut Block, num: u128, den: u128, qbits: u32) {
    let want = div_u(num, den, qbits);
    let (got, clocks) = divide(b, num, den, qbits);
    assert_eq!(got, want, "divider: {num} / {den} in {qbits} bits");
    // A failure is known at the start edge; a division takes qbits steps more.
    let latency = if want.failed() { 1 } else { qbits + 1 };
    assert_eq!(clocks, latency, "divider: latency of {num} / {den} in {qbits} bits");
}

#[test]
fn divider_small_exhaustive() {
    let mut b = Block::new("divider_small");
    b.reset();
    let (dw, qw) = (b.param("DenW") as u32, b.param("QuotW") as u32);
    for qbits in 1..=qw {
        for den in 0..1u128 << dw {
            // Every numerator whose high part fits, and the first ones past it.
            for num in 0..1u128 << (dw + qbits + 1) {
                check_divide(&mut b, num, den, qbits);
            }
        }
    }
}

#[test]
fn divider_configured_corners() {
    let mut b = Block::new("divider_cfg");
    b.reset();
    let (dw, qw) = (b.param("DenW") as u32, b.param("QuotW") as u32);
    let dmax = (1u128 << dw) - 1;
    for qbits in [1, 2, qw / 2, qw - 1, qw] {
        let top = 1u128 << qbits;
        for den in [1, 2, 3, 12_345, dmax - 1, dmax] {
            for num in [0, 1, den - 1, den, 7 * den, den * (top - 1), den * top - 1, den * top, den * top + 1] {
                check_divide(&mut b, num, den, qbits);
            }
            // The high part reaching 2^DenW: an overflow whatever den.
            check_divide(&mut b, (1u128 << (dw + qbits)) + 5, den, qbits);
        }
        check_divide(&mut b, 0, 0, qbits);
        check_divide(&mut b, 12_345, 0, qbits);
    }
}

#[test]
fn isqrt_small_exhaustive() {
    let mut b = Block::new("isqrt_small");
    b.reset();
    let rw = b.param("RootW") as u32;
    for x in 0..1u128 << (2 * rw) {
        check_isqrt(&mut b, x, rw);
    }
}

fn check_isqrt(b: &mut Block, x: u128, rw: u32) {
    b.set("start_i", 1, 1);
    b.set("x_i", x as i128, 2 * rw);
    b.clock();
    b.set("start_i", 0, 1);
    let mut clocks = 1;
    while b.get("done_o") == 0 {
        assert!(clocks <= rw + 2, "isqrt: no done_o after {clocks} clocks");
        b.clock();
        clocks += 1;
    }
    assert_eq!(b.get("root_o"), isqrt(x, rw), "isqrt({x}) in {rw} bits");
    assert_eq!(clocks, rw + 1, "isqrt: latency");
}

fn check_rss(b: &mut Block, x: i128) {
    let (iw, s, ow) = (b.param("InW") as u32, b.param("Shift") as u32, b.param("OutW") as u32);
    b.set("x_i", x, iw);
    b.eval();
    assert_eq!(b.get_signed("y_o", ow), round_sat_shr(x, s, ow), "{}: x = {x}", "round_sat_shr");
}

#[test]
fn round_sat_shr_small_exhaustive() {
    let mut b = Block::new("rss_small");
    let iw = b.param("InW") as u32;
    for x in -(1i128 << (iw - 1))..1i128 << (iw - 1) {
        check_rss(&mut b, x);
    }
}

/// The solver's A² rounding at its corners: every single bit, every run
/// of ones from bit 0, and their negations (each bit above the output
/// then decides the saturation alone, which random values, with many high
/// bits set, almost never make it do).
#[test]
fn round_sat_shr_unsigned_a2_corners() {
    let mut b = Block::new("rss_a2");
    let (iw, s, ow) = (b.param("InW") as u32, b.param("Shift") as u32, b.param("OutW") as u32);
    for k in 0..iw - 1 {
        for x in [1i128 << k, (1i128 << k) - 1, -(1i128 << k), 1 - (1i128 << k)] {
            b.set("x_i", x, iw);
            b.eval();
            assert_eq!(b.get("y_o") as i128, sat_u(round_shr(x, s), ow).0, "rss_a2: x = {x}");
        }
    }
}

#[test]
fn gain_mul_small_exhaustive() {
    let mut b = Block::new("gain_mul_small");
    let (iw, gw, s, ow) =
        (b.param("InW") as u32, b.param("GainW") as u32, b.param("Shift") as u32, b.param("OutW") as u32);
    for xc in -(1i128 << (iw - 1))..1i128 << (iw - 1) {
        for g in 0..1i128 << gw {
            b.set("xc_i", xc, iw);
            b.set("g_i", g, gw);
            b.eval();
            // The model's gain_mul: the full product, rounded, then saturated.
            assert_eq!(b.get_signed("xca_o", ow), round_sat_shr(xc * g, s, ow), "gain_mul: {xc} * {g}");
        }
    }
}

#[test]
fn sector_sel_small_exhaustive() {
    let mut b = Block::new("sector_sel_small");
    let w = b.param("InW") as u32;
    let r = -(1i64 << (w - 1))..1i64 << (w - 1);
    for x in r.clone() {
        for y in r.clone() {
            b.set("x_i", i128::from(x), w);
            b.set("y_i", i128::from(y), w);
            b.eval();
            assert_eq!(b.get("s_o"), u128::from(sector(x, y)), "sector_sel({x}, {y})");
        }
    }
}

/// A signed value of `bits` bits, any.
fn signed(bits: u32) -> impl Strategy<Value = i128> {
    -(1i128 << (bits - 1))..(1i128 << (bits - 1))
}

fn cfg() -> PipelineConfig {
    PipelineConfig::default()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn divider_configured_random(qsel in 0.0f64..1.0, den in any::<u128>(), q in any::<u128>(), r in any::<u128>(), raw in any::<u128>(), in_range: bool) {
        let mut b = Block::new("divider_cfg");
        b.reset();
        let (dw, qw) = (b.param("DenW") as u32, b.param("QuotW") as u32);
        let qbits = 1 + (qsel * f64::from(qw - 1)).round() as u32;
        let den = den >> (128 - dw);
        // Half the cases a quotient that fits (num = q*den + r), half any numerator.
        let num = if in_range && den > 0 {
            (q >> (128 - qbits)) * den + (r % den)
        } else {
            raw >> (128 - (dw + qbits + 1))
        };
        check_divide(&mut b, num, den, qbits);
        // Back to back: the next start on the clock after done.
        check_divide(&mut b, num / 3, den | 1, qbits);
    }

    #[test]
    fn isqrt_configured_random(x in any::<u128>()) {
        let mut b = Block::new("isqrt_cfg");
        b.reset();
        let rw = b.param("RootW") as u32;
        check_isqrt(&mut b, x >> (128 - 2 * rw), rw);
        let r = isqrt(x >> (128 - 2 * rw), rw);
        // A perfect square and the value just below it.
        check_isqrt(&mut b, r * r, rw);
        if r > 0 {
            check_isqrt(&mut b, r * r - 1, rw);
        }
    }

    #[test]
    fn round_sat_shr_configured_random(x in any::<i128>(), which: bool) {
        let mut b = Block::new(if which { "rss_point" } else { "rss_gain" });
        let iw = b.param("InW") as u32;
        check_rss(&mut b, x >> (128 - iw));
    }

    /// The solver's A² rounding (unsigned saturation), x of every bit
    /// length and sign, so that each bit above the output decides the
    /// saturation alone in some case.
    #[test]
    fn round_sat_shr_unsigned_a2(x in any::<i128>(), len in 0u32..128) {
        let mut b = Block::new("rss_a2");
        let (iw, s, ow) = (b.param("InW") as u32, b.param("Shift") as u32, b.param("OutW") as u32);
        let x = (x << (128 - iw)) >> (128 - iw) >> (len % iw);
        b.set("x_i", x, iw);
        b.eval();
        prop_assert_eq!(b.get("y_o") as i128, sat_u(round_shr(x, s), ow).0, "rss_a2: x = {}", x);
    }

    #[test]
    fn gain_mul_configured_random(xc in any::<i128>(), g in any::<u128>()) {
        let c = cfg();
        let f = c.formats();
        let mut b = Block::new("gain_mul_cfg");
        let (iw, gw, s) = (b.param("InW") as u32, b.param("GainW") as u32, b.param("Shift") as u32);
        let (xc, g) = (xc >> (128 - iw), g >> (128 - gw));
        b.set("xc_i", xc, iw);
        b.set("g_i", g as i128, gw);
        b.eval();
        prop_assert_eq!(b.get_signed("xca_o", f.comp) as i64, gain_mul(xc as i64, g as u64, s, &f));
    }

    #[test]
    fn offset_sub_configured_random(x in signed(16), o in any::<i128>()) {
        let c = cfg();
        let mut b = Block::new("offset_sub_cfg");
        let (iw, ow, of, yw) = (b.param("InW") as u32, b.param("OffsetW") as u32, b.param("OffsetFrac") as u32, b.param("OutW") as u32);
        prop_assume!(iw == c.adc_bits);
        let o = o >> (128 - ow);
        b.set("x_i", x, iw);
        b.set("o_i", o, ow);
        b.eval();
        prop_assert_eq!(b.get_signed("xc_o", yw) as i64, offset_sub(x as i64, o as i64, of));
    }

    /// Any pair, and near-ties: |y| = |x| + d for a small d, |x| of any
    /// bit length (zero included), the signs drawn (the compare |x| >= |y|
    /// and the zero tests decide only there).
    #[test]
    fn sector_sel_configured_random(x in any::<i128>(), y in any::<i128>(), tie: bool, len in 0u32..32, d in -3i128..=3, sx: bool, sy: bool, swap: bool) {
        let mut b = Block::new("sector_sel_cfg");
        let w = b.param("InW") as u32;
        let (x, y) = if tie {
            let lim = (1i128 << (w - 1)) - 1;
            let m = (x.rem_euclid(1i128 << 62) >> (62 - len.min(w - 1))).min(lim);
            let n = (m + d).clamp(0, lim);
            let (m, n) = if swap { (n, m) } else { (m, n) };
            (if sx { -m } else { m }, if sy { -n } else { n })
        } else {
            (x >> (128 - w), y >> (128 - w))
        };
        b.set("x_i", x, w);
        b.set("y_i", y, w);
        b.eval();
        prop_assert_eq!(b.get("s_o"), u128::from(sector(x as i64, y as i64)), "sector_sel({}, {})", x, y);
    }

    /// Coverage over a window's worth of samples: mostly neighbouring
    /// sectors forward and back, some stays, some two-sector jumps, window
    /// restarts, unusable samples and clocks without a sample.
    #[test]
    fn coverage_follows_the_model(steps in prop::collection::vec((0u8..20, 0u8..40, 0u8..10, 0u8..10), 1..2000)) {
        let mut b = Block::new("coverage_cfg");
        b.reset();
        let mut m = Coverage::default();
        let mut s = 0u8;
        for (i, &(mv, rs, vis, en)) in steps.iter().enumerate() {
            s = (s + match mv { 0..=9 => 1, 10..=13 => 3, 14..=17 => 0, _ => 2 }) % 4;
            let (en, restart, visit) = (en != 0, rs == 0, vis != 0);
            b.set("en_i", i128::from(en), 1);
            b.set("restart_i", i128::from(restart), 1);
            b.set("visit_i", i128::from(visit), 1);
            b.set("s_i", i128::from(s), 2);
            b.clock();
            if en {
                if restart {
                    m.restart();
                }
                if visit {
                    m.visit(s);
                }
            }
            prop_assert_eq!(b.get("full_cycle_o") == 1, m.full_cycle(), "step {}", i);
        }
    }
}

/// One step of the noise meter on the RTL and on its twin: the RTL's
/// order (a window restart, then a gap, then the sample: visited if usable,
/// else the run breaks), the sum and the count compared after the edge;
/// in the split form (Split 1) after the clock that follows it, in which
/// en_i is low and the sample's inputs are scrambled (the folded top's r²
/// changes then), so the add must use what the edge registered; `idle`
/// adds a third such clock, so that samples come an odd number of clocks
/// apart too (a hold path turned into a toggle, which an even count of
/// clocks undoes, shows then). `flags` are (en, clear, gap, usable, idle).
fn noise_step(b: &mut Block, m: &mut FxNoiseMeter, flags: (bool, bool, bool, bool, bool), p: (i64, i64), r2: i128) {
    let (en, clear, gap, usable, idle) = flags;
    let (w, rw, step) = (b.param("InW") as u32, b.param("Rad2W") as u32, b.param("Step"));
    b.set("en_i", i128::from(en), 1);
    b.set("clear_i", i128::from(clear), 1);
    b.set("gap_i", i128::from(gap), 1);
    b.set("usable_i", i128::from(usable), 1);
    b.set("x_i", i128::from(p.0), w);
    b.set("y_i", i128::from(p.1), w);
    b.set("r2_i", r2, rw);
    b.clock();
    if b.param("Split") == 1 {
        b.set("en_i", 0, 1);
        b.set("clear_i", i128::from(!clear), 1);
        b.set("gap_i", i128::from(!gap), 1);
        b.set("usable_i", i128::from(!usable), 1);
        b.set("x_i", !i128::from(p.0), w);
        b.set("y_i", !i128::from(p.1), w);
        b.set("r2_i", !r2, rw);
        b.clock();
        if idle {
            b.set("r2_i", r2 ^ 0x5555_5555_5555, rw);
            b.clock();
        }
    }
    if en {
        if clear {
            m.restart();
        }
        if gap {
            m.gap();
        }
        if usable {
            m.visit(p, r2, step);
        } else {
            m.gap();
        }
    }
}

/// How a stream's point moves: anywhere, by at most step / 2 in each
/// coordinate, or by |dx| + |dy| within 2 of the step (the gate's edge).
#[derive(Clone, Copy)]
enum Move {
    Jump,
    Near,
    Edge,
}

impl Move {
    /// A stream's draw (0 a jump, 1 an edge move, else a near one).
    fn of(sel: u8) -> Move {
        match sel {
            0 => Move::Jump,
            1 => Move::Edge,
            _ => Move::Near,
        }
    }
}

/// The next point of a stream (clamped to [-lim - 1, lim]).
fn walk(p: (i64, i64), lim: i64, step: i64, how: Move, (rx, ry): (u64, u64)) -> (i64, i64) {
    let clamp = |v: i64| v.clamp(-lim - 1, lim);
    if let Move::Edge = how {
        let total = (step + (rx % 5) as i64 - 2).max(0);
        let ax = (ry % (total as u64 + 1)) as i64;
        let sg = |bit: u64| if (rx >> bit) & 1 == 1 { -1 } else { 1 };
        return (clamp(p.0 + sg(8) * ax), clamp(p.1 + sg(9) * (total - ax)));
    }
    let span = if let Move::Jump = how { 2 * lim as u64 + 1 } else { (step as u64 / 2).max(1) };
    let mv = |v: i64, r: u64| clamp(v + (r % (2 * span + 1)) as i64 - span as i64);
    (mv(p.0, rx), mv(p.1, ry))
}

/// A step-gate stream: points that move about the step (below and above
/// it) and sometimes jump, forgets, unusable samples and clocks without a
/// sample; pass_o (combinational, before the edge) against the twin's at
/// every sample.
fn gate_stream(b: &mut Block, steps: &[(u8, u8, u8, u8, u64, u64)]) -> Result<(), TestCaseError> {
    let (w, step) = (b.param("InW") as u32, b.param("MinStep"));
    let lim = (1i64 << (w - 1)) - 1;
    let mut g = StepGate::default();
    let mut p = (0i64, 0i64);
    for (i, &(en, fg, use_, jump, rx, ry)) in steps.iter().enumerate() {
        p = walk(p, lim, step, Move::of(jump), (rx, ry));
        let (en, forget, usable) = (en != 0, fg == 0, use_ != 0);
        b.set("en_i", i128::from(en), 1);
        b.set("forget_i", i128::from(forget), 1);
        b.set("usable_i", i128::from(usable), 1);
        b.set("x_i", i128::from(p.0), w);
        b.set("y_i", i128::from(p.1), w);
        b.eval();
        if en {
            if forget {
                g.forget();
            }
            let want = usable && g.pass(p, step);
            prop_assert_eq!(b.get("pass_o") == 1, want, "step_gate: pass at step {} ({:?})", i, p);
        }
        b.clock();
    }
    Ok(())
}

/// One drawn sequencer step: (en, sector move, done, outcome, next gear, converged).
type SeqDraw = (u8, u8, u16, u8, u8, bool);

/// A sequencer stream: consumed samples (their sectors walk mostly
/// forward, so windows close by coverage as well as at their last tick) and
/// clocks without one, and solver outcomes (update, rejection for either
/// reason, re-acquisition) at random clocks, also on a sample's clock. The
/// twin's coverage gives covered_i, as coverage.v does in the top. On
/// every sample, the tick's answers, the gear, HOLD and the status word
/// against the twin's. Returns the longest window handed over, in ticks.
fn seq_stream(b: &mut Block, steps: &[SeqDraw]) -> Result<u32, TestCaseError> {
    let sw = b.param("StatusW") as u32;
    let mut m = Sequencer::<()>::new(b.param("WindowLen") as u32, b.param("MaxWindowTicks") as u32);
    if b.param("Coarse") != 0 {
        m.set_coarse();
    }
    let gear = |g: Gear| match g {
        Gear::Seed => 0u128,
        Gear::Refine => 1,
        Gear::Track => 2,
    };
    let (mut s, mut longest) = (0u8, 0u32);
    for (i, &(en, mv, done, out, next, conv)) in steps.iter().enumerate() {
        let (en, done) = (en != 0, done == 0);
        let (upd, rej, nocov) = (out < 4, (4..7).contains(&out), out == 5);
        b.set("en_i", i128::from(en), 1);
        b.set("covered_i", i128::from(m.coverage.full_cycle()), 1);
        b.set("sol_done_i", i128::from(done), 1);
        b.set("sol_update_i", i128::from(upd), 1);
        b.set("sol_reject_i", i128::from(rej), 1);
        b.set("sol_nocov_i", i128::from(nocov), 1);
        b.set("sol_next_i", i128::from(next % 3), 2);
        b.set("sol_conv_i", i128::from(conv), 1);
        b.eval();
        if en {
            let t = m.begin_sample();
            let at = |what: &str| format!("sequencer: {what} at step {i}");
            prop_assert_eq!(b.get("tick_o") == 1, t.is_some(), "{}", at("tick_o"));
            let t = t.unwrap_or(Tick { solve: None, swap_in: None, restart: false, window_ticks: 0 });
            prop_assert_eq!(b.get("solve_o") == 1, t.solve.is_some(), "{}", at("solve_o"));
            prop_assert_eq!(b.get("swap_o") == 1, t.swap_in.is_some(), "{}", at("swap_o"));
            prop_assert_eq!(b.get("restart_o") == 1, t.restart, "{}", at("restart_o"));
            prop_assert_eq!(b.get("clear_o") == 1, t.solve.is_some() || t.restart, "{}", at("clear_o"));
            if t.solve.is_some() {
                prop_assert_eq!(b.get("win_ticks_o"), u128::from(t.window_ticks), "{}", at("win_ticks_o"));
                longest = longest.max(t.window_ticks);
            }
            prop_assert_eq!(b.get("gear_o"), gear(m.gear()), "{}", at("gear_o"));
            prop_assert_eq!(b.get("hold_o") == 1, m.holding(), "{}", at("hold_o"));
            let st = m.end_sample(0);
            prop_assert_eq!(b.get("status_o"), u128::from(st) & ((1u128 << sw) - 1), "{}", at("status_o"));
            s = (s + match mv {
                0..=11 => 1,
                12..=14 => 3,
                15..=17 => 0,
                _ => 2,
            }) % 4;
            m.coverage.visit(s);
        }
        if done {
            let next = [Gear::Seed, Gear::Refine, Gear::Track][usize::from(next % 3)];
            m.set_pending(if upd {
                Ok(Solution { update: Some(()), next, converged: conv })
            } else if rej {
                Err(if nocov { Reject::NoCoverage } else { Reject::Singular })
            } else {
                Ok(Solution { update: None, next, converged: conv })
            });
        }
        b.clock();
    }
    Ok(longest)
}

/// One drawn factor_regs step: (swap, tick) selectors and the raw bits of
/// the new state's eighteen registers.
type FacDraw = (u8, u8, [u128; 18]);

/// The factor registers' widths, in port order (o1, o2, g1, g2, t, t1, a1,
/// a2, r, v1, v2, v3, v4, lvl, trk, mlv, det1, det2) and whether each is signed.
fn fac_widths(b: &Block) -> [(u32, bool); 18] {
    let w = |n: &str| b.param(n) as u32;
    let (o, g, t, r, vo, va, d) =
        (w("OffsetW"), w("GainW"), w("TW"), w("RW"), w("DriftOW"), w("DriftAW"), w("DetectW"));
    [
        (o, true),
        (o, true),
        (g, false),
        (g, false),
        (t, false),
        (t, false),
        (r, false),
        (r, false),
        (r, false),
        (vo, true),
        (vo, true),
        (va, true),
        (va, true),
        (5, false),
        (8, false),
        (8, false),
        (d, false),
        (d, false),
    ]
}

/// The twin's state as the eighteen registers' values, in port order; the
/// drift detectors' bits are kept beside it (factor_regs only holds them).
fn fac_regs(st: &FxState, det: [i128; 2]) -> [i128; 18] {
    let f = &st.f;
    [
        f.offset1.into(),
        f.offset2.into(),
        f.g1.into(),
        f.g2.into(),
        f.t.into(),
        f.t1.into(),
        f.a1sq.into(),
        f.a2sq.into(),
        f.mean_r.into(),
        st.drift[0].into(),
        st.drift[1].into(),
        st.drift[2].into(),
        st.drift[3].into(),
        st.level.into(),
        st.tracked.into(),
        st.mean_level.into(),
        det[0],
        det[1],
    ]
}

const FAC_PORTS: [&str; 18] =
    ["o1", "o2", "g1", "g2", "t", "t1", "a1", "a2", "r", "v1", "v2", "v3", "v4", "lvl", "trk", "mlv", "det1", "det2"];

/// A factor_regs stream: swaps of random states (any value of each
/// register) and ticks, alone and together, and clocks with neither; the
/// offsets and gains the sample uses (act_*, before the edge) and every
/// register after it against the twin ([`FxState`], whose `ramp` is the
/// calibrator's). With `scaled`, each value is shifted right by a drawn
/// count below its width (arithmetically if signed): magnitudes of every
/// size, so that small ramps move the offsets' fractions for many ticks
/// without saturating.
fn fac_stream(b: &mut Block, steps: &[FacDraw], scaled: bool) -> Result<(), TestCaseError> {
    let ws = fac_widths(b);
    let ob = ws[0].0;
    let val = |raw: u128, (bits, signed): (u32, bool)| -> i128 {
        let v = (raw >> (128 - bits)) as i128;
        let v = if signed { (v << (128 - bits)) >> (128 - bits) } else { v };
        if scaled {
            v >> ((raw & 0x7f) as u32 % bits)
        } else {
            v
        }
    };
    let init = FxFactors {
        offset1: 0,
        offset2: 0,
        g1: b.param("InitG") as u64,
        g2: b.param("InitG") as u64,
        t: b.param("InitT") as u64,
        t1: b.param("InitT") as u64,
        a1sq: b.param("InitR") as u64,
        a2sq: b.param("InitR") as u64,
        mean_r: b.param("InitR") as u64,
    };
    let (mut st, mut det) = (FxState::initial(init), [0i128; 2]);
    for (i, &(sw, tk, raw)) in steps.iter().enumerate() {
        let (swap, tick) = (sw == 0, tk == 0);
        let new: Vec<i128> = raw.iter().zip(ws).map(|(&r, w)| val(r, w)).collect();
        b.set("swap_i", i128::from(swap), 1);
        b.set("tick_i", i128::from(tick), 1);
        for (k, port) in FAC_PORTS.iter().enumerate() {
            b.set(&format!("new_{port}_i"), new[k], ws[k].0);
        }
        b.eval();
        if swap {
            let f = FxFactors {
                offset1: new[0] as i64,
                offset2: new[1] as i64,
                g1: new[2] as u64,
                g2: new[3] as u64,
                t: new[4] as u64,
                t1: new[5] as u64,
                a1sq: new[6] as u64,
                a2sq: new[7] as u64,
                mean_r: new[8] as u64,
            };
            st = FxState::initial(f);
            st.drift = [new[9] as i64, new[10] as i64, new[11] as i64, new[12] as i64];
            (st.level, st.tracked, st.mean_level) = (new[13] as u32, new[14] as u32, new[15] as u32);
            det = [new[16], new[17]];
        }
        prop_assert_eq!(b.get("act_g1_o"), u128::from(st.f.g1), "factor_regs: act_g1_o at step {}", i);
        prop_assert_eq!(b.get("act_g2_o"), u128::from(st.f.g2), "factor_regs: act_g2_o at step {}", i);
        if tick {
            st.ramp(ob);
        }
        prop_assert_eq!(b.get_signed("act_o1_o", ob), i128::from(st.f.offset1), "factor_regs: act_o1_o at step {}", i);
        prop_assert_eq!(b.get_signed("act_o2_o", ob), i128::from(st.f.offset2), "factor_regs: act_o2_o at step {}", i);
        b.clock();
        let want = fac_regs(&st, det);
        for (k, port) in FAC_PORTS.iter().enumerate() {
            let got =
                if ws[k].1 { b.get_signed(&format!("{port}_o"), ws[k].0) } else { b.get(&format!("{port}_o")) as i128 };
            prop_assert_eq!(got, want[k], "factor_regs: {}_o after step {}", port, i);
        }
    }
    Ok(())
}

/// A code for the extremes' stream: any value, or (half the time) one of
/// four, so that ties are common at any width.
fn code() -> impl Strategy<Value = i128> {
    prop_oneof![any::<i128>(), (-2i128..2).prop_map(|v| v << 126)]
}

/// An extremes stream: (en, clear, visit) selectors and the two codes of
/// each step; after every clock the valid bits and the four held samples
/// (x_max, y_max, x_min, y_min, in the RTL's order) against the twin's,
/// whose window restarts at a clear. At 3 bits, and with [`code`] at the
/// ADC's width, ties (the first sample kept) are common.
fn extremes_stream(b: &mut Block, steps: &[(u8, u8, u8, i128, i128)]) -> Result<(), TestCaseError> {
    let w = b.param("CodeW") as u32;
    let mut m = Extremes::<i64>::default();
    for (i, &(en, clr, vis, x, y)) in steps.iter().enumerate() {
        let (en, clear, visit) = (en != 0, clr == 0, vis != 0);
        let (x, y) = (x >> (128 - w), y >> (128 - w));
        b.set("en_i", i128::from(en), 1);
        b.set("clear_i", i128::from(clear), 1);
        b.set("visit_i", i128::from(visit), 1);
        b.set("x_i", x, w);
        b.set("y_i", y, w);
        b.clock();
        if en {
            if clear {
                m = Extremes::default();
            }
            if visit {
                m.visit((x as i64, y as i64));
            }
        }
        let want = m.points();
        prop_assert_eq!(
            b.get("vld_o"),
            if want.is_some() { 0b1111 } else { 0 },
            "extremes: valid bits after step {}",
            i
        );
        if let Some(pts) = want {
            for (k, &(px, py)) in pts.iter().enumerate() {
                let got = (
                    b.get_signed(&format!("x{}_o", k + 1), w) as i64,
                    b.get_signed(&format!("y{}_o", k + 1), w) as i64,
                );
                prop_assert_eq!(got, (px, py), "extremes: point {} after step {}", k + 1, i);
            }
        }
    }
    Ok(())
}

/// One drawn step: (en, clear, gap, usable, jump) selectors, the x and y
/// moves, r2's bits.
type NoiseDraw = (u8, u8, u8, u8, u8, u64, u64, u128);

/// The sum's top bits: |d2| at its largest, 2 (2^Rad2W - 1), at every
/// term (r2 alternating 0 and full scale, the point still), for as many
/// terms as the count holds, the sum and count checked every 1 024 samples.
#[test]
fn noise_meter_configured_sum_reaches_its_top_bits() {
    let mut b = Block::new("noise_cfg");
    b.reset();
    let (rw, sw, cw) = (b.param("Rad2W") as u32, b.param("SumW") as u32, b.param("CountW") as u32);
    let mut m = FxNoiseMeter::default();
    let full = (1i128 << rw) - 1;
    let samples = (1u32 << cw) + 1; // 2^CountW - 1 terms
    for i in 0..samples {
        noise_step(&mut b, &mut m, (true, i == 0, false, true, false), (0, 0), if i % 2 == 0 { 0 } else { full });
        if i % 1024 == 0 || i + 1 == samples {
            assert_eq!(b.get("sum_o"), m.sum as u128 & ((1u128 << sw) - 1), "noise_meter: sum after sample {i}");
            assert_eq!(b.get("count_o"), u128::from(m.count), "noise_meter: count after sample {i}");
        }
    }
    assert_eq!(m.count, (1 << cw) - 1, "noise_meter: not every term counted");
    assert!(m.sum >> (sw - 2) != 0, "noise_meter: the sum never reached bit {}", sw - 2);
}

/// A noise-meter stream: points that mostly move less than `step` (the
/// terms that count) and sometimes jump, r2 anywhere in its range, random
/// restarts, gaps, unusable samples and clocks without a sample.
fn noise_stream(b: &mut Block, steps: &[NoiseDraw]) -> Result<(), TestCaseError> {
    let (w, rw, sw, step) = (b.param("InW") as u32, b.param("Rad2W") as u32, b.param("SumW") as u32, b.param("Step"));
    let lim = (1i64 << (w - 1)) - 1;
    let mut m = FxNoiseMeter::default();
    let mut p = (0i64, 0i64);
    for (i, &(en, clr, gap, use_, jump, rx, ry, r2)) in steps.iter().enumerate() {
        p = walk(p, lim, step, Move::of(jump), (rx, ry));
        // The draw's low bit (below the r² it gives) picks a third clock.
        let idle = r2 & 1 == 1;
        let r2 = (r2 >> (128 - rw)) as i128;
        noise_step(b, &mut m, (en != 0, clr == 0, gap == 0, use_ != 0, idle), p, r2);
        let sum = (m.sum as u128) & ((1u128 << sw) - 1);
        prop_assert_eq!(b.get("sum_o"), sum, "noise_meter: sum after step {}", i);
        prop_assert_eq!(b.get("count_o"), u128::from(m.count), "noise_meter: count after step {}", i);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn step_gate_small_follows_the_model(steps in prop::collection::vec((0u8..8, 0u8..20, 0u8..8, 0u8..4, any::<u64>(), any::<u64>()), 1..200)) {
        let mut b = Block::new("step_gate_small");
        b.reset();
        gate_stream(&mut b, &steps)?;
    }

    #[test]
    fn step_gate_configured_follows_the_model(steps in prop::collection::vec((0u8..8, 0u8..40, 0u8..10, 0u8..6, any::<u64>(), any::<u64>()), 1..1500)) {
        let mut b = Block::new("step_gate_cfg");
        b.reset();
        gate_stream(&mut b, &steps)?;
    }

    #[test]
    fn sequencer_small_follows_the_model(steps in prop::collection::vec((0u8..3, 0u8..20, 0u16..12, 0u8..8, 0u8..3, any::<bool>()), 1..400), coarse: bool) {
        let mut b = Block::new(if coarse { "seq_coarse" } else { "seq_small" });
        b.reset();
        seq_stream(&mut b, &steps)?;
    }

    #[test]
    fn sequencer_configured_follows_the_model(steps in prop::collection::vec((0u8..3, 0u8..20, 0u16..400, 0u8..8, 0u8..3, any::<bool>()), 1..6000)) {
        let mut b = Block::new("seq_cfg");
        b.reset();
        seq_stream(&mut b, &steps)?;
    }

    /// The longest window, 255 ticks: the sectors never cover a cycle, so
    /// each window closes at its last tick (the tick counter's range end);
    /// the outcomes are rejections only (an accepted seed would restart the
    /// window before its last tick).
    #[test]
    fn sequencer_longest_window_follows_the_model(steps in prop::collection::vec((1u8..3, 15u8..19, 0u16..60, 4u8..7, 0u8..3, any::<bool>()), 1200..2400)) {
        let mut b = Block::new("seq_long");
        b.reset();
        prop_assert_eq!(seq_stream(&mut b, &steps)?, 255, "sequencer: no window of 255 ticks");
    }

    #[test]
    fn factor_regs_small_follows_the_model(steps in prop::collection::vec((0u8..6, 0u8..2, any::<[u128; 18]>()), 1..300)) {
        let mut b = Block::new("factor_regs_small");
        b.reset();
        fac_stream(&mut b, &steps, false)?;
    }

    #[test]
    fn factor_regs_configured_follows_the_model(steps in prop::collection::vec((0u8..6, 0u8..3, any::<[u128; 18]>()), 1..300)) {
        let mut b = Block::new("factor_regs_cfg");
        b.reset();
        fac_stream(&mut b, &steps, false)?;
    }

    /// Long runs of ticks between rare swaps, values of every magnitude:
    /// the offsets' RampFrac fraction bits carry into the offsets only
    /// after many ticks of a small ramp.
    #[test]
    fn factor_regs_configured_long_ramps(steps in prop::collection::vec((0u8..150, 0u8..2, any::<[u128; 18]>()), 500..2000)) {
        let mut b = Block::new("factor_regs_cfg");
        b.reset();
        fac_stream(&mut b, &steps, true)?;
    }

    #[test]
    fn extremes_small_follows_the_model(steps in prop::collection::vec((0u8..6, 0u8..15, 0u8..4, any::<i128>(), any::<i128>()), 1..200)) {
        let mut b = Block::new("extremes_small");
        b.reset();
        extremes_stream(&mut b, &steps)?;
    }

    #[test]
    fn extremes_configured_follows_the_model(steps in prop::collection::vec((0u8..6, 0u8..60, 0u8..4, code(), code()), 1..1500)) {
        let mut b = Block::new("extremes_cfg");
        b.reset();
        extremes_stream(&mut b, &steps)?;
    }

    #[test]
    fn noise_meter_small_follows_the_model(steps in prop::collection::vec((0u8..8, 0u8..30, 0u8..12, 0u8..6, 0u8..4, any::<u64>(), any::<u64>(), any::<u128>()), 1..100)) {
        let mut b = Block::new("noise_small");
        b.reset();
        noise_stream(&mut b, &steps)?;
    }

    #[test]
    fn noise_meter_small_split_follows_the_model(steps in prop::collection::vec((0u8..8, 0u8..30, 0u8..12, 0u8..6, 0u8..4, any::<u64>(), any::<u64>(), any::<u128>()), 1..100)) {
        let mut b = Block::new("noise_small_split");
        b.reset();
        noise_stream(&mut b, &steps)?;
    }

    #[test]
    fn noise_meter_configured_follows_the_model(steps in prop::collection::vec((0u8..8, 0u8..60, 0u8..30, 0u8..10, 0u8..6, any::<u64>(), any::<u64>(), any::<u128>()), 1..1500)) {
        let mut b = Block::new("noise_cfg");
        b.reset();
        noise_stream(&mut b, &steps)?;
    }
}

/// The CORDIC's inputs: corners (origin, the axes, full scale, the
/// half-turn branch at x < 0) and random pairs of CompW bits.
fn cordic_inputs(w: u32, n: usize, seed: u64) -> Vec<(i64, i64)> {
    let m = (1i64 << (w - 1)) - 1;
    let mut v = vec![(0, 0), (1, 0), (-1, 0), (0, 1), (0, -1), (m, 0), (-m - 1, 0), (0, m), (0, -m - 1)];
    v.extend([(m, m), (-m - 1, -m - 1), (m, -m - 1), (-m - 1, m), (-1, -1), (-1, 1), (3, -2)]);
    let mut s = seed | 1;
    for _ in 0..n {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        let x = ((s as i64) << 1 >> (64 - w)) >> 1;
        let y = ((s.rotate_left(29) as i64) >> (64 - w)) >> 1 << 1;
        v.push((x, y));
    }
    v
}

fn cordic_table(b: &Block) -> amrcomp_model::fxp::cordic::CordicTable {
    amrcomp_model::fxp::cordic::CordicTable::new(
        b.param("Iter") as u32,
        b.param("AngleW") as u32,
        b.param("Guard") as u32,
    )
}

/// All iterations combinational: theta in the clock of its inputs.
#[test]
fn cordic_combinational_matches_the_model() {
    let mut b = Block::new("cordic_comb");
    let (w, t) = (b.param("InW") as u32, cordic_table(&b));
    b.reset();
    b.set("en_i", 1, 1);
    b.set("start_i", 1, 1);
    for (x, y) in cordic_inputs(w, 20_000, 1) {
        b.set("x_i", i128::from(x), w);
        b.set("y_i", i128::from(y), w);
        b.eval();
        assert_eq!(b.get("done_o"), 1);
        assert_eq!(b.get("theta_o"), u128::from(t.vector(x, y)), "cordic_comb({x}, {y})");
    }
}

/// Folded: one start, then PerClock iterations a clock; done_o (and theta)
/// in the clock of the last ones, ceil(Iter / PerClock) clocks on.
#[test]
fn cordic_folded_matches_the_model() {
    for name in ["cordic_fold", "cordic_fold3"] {
        let mut b = Block::new(name);
        let (w, t) = (b.param("InW") as u32, cordic_table(&b));
        let clocks = (b.param("Iter") + b.param("PerClock") - 1) / b.param("PerClock");
        b.reset();
        b.set("en_i", 1, 1);
        for (x, y) in cordic_inputs(w, 3_000, 2) {
            b.set("x_i", i128::from(x), w);
            b.set("y_i", i128::from(y), w);
            b.set("start_i", 1, 1);
            b.clock();
            b.set("start_i", 0, 1);
            // The inputs change after the start edge: the folded CORDIC holds its own.
            b.set("x_i", 0, w);
            b.set("y_i", 0, w);
            let mut n = 1;
            loop {
                b.eval();
                if b.get("done_o") == 1 {
                    break;
                }
                assert!(n <= clocks, "{name}: no done_o after {n} clocks");
                b.clock();
                n += 1;
            }
            assert_eq!(n, clocks, "{name}: clocks to done");
            assert_eq!(b.get("theta_o"), u128::from(t.vector(x, y)), "{name}({x}, {y})");
            b.clock();
        }
    }
}

/// Pipelined: a sample enters every clock the stages advance; its theta
/// leaves Stages - 1 advancing edges later, in order, whatever clocks the
/// stages hold (en_i low) in between.
#[test]
fn cordic_pipelined_matches_the_model() {
    let mut b = Block::new("cordic_pipe");
    let (w, t) = (b.param("InW") as u32, cordic_table(&b));
    let stages = b.param("Stages") as usize;
    b.reset();
    let inputs = cordic_inputs(w, 20_000, 3);
    let (mut sent, mut got) = (0usize, 0usize);
    let mut rng = 12_345u64;
    let mut clocks = 0;
    while got < inputs.len() {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        let adv = rng % 4 != 0;
        let (x, y) = inputs.get(sent).copied().unwrap_or((0, 0));
        b.set("en_i", i128::from(adv), 1);
        b.set("start_i", i128::from(adv && sent < inputs.len()), 1);
        b.set("x_i", i128::from(x), w);
        b.set("y_i", i128::from(y), w);
        b.eval();
        if adv && b.get("done_o") == 1 {
            let (ex, ey) = inputs[got];
            assert_eq!(b.get("theta_o"), u128::from(t.vector(ex, ey)), "cordic_pipe sample {got} ({ex}, {ey})");
            if sent < inputs.len() {
                assert_eq!(sent - got, stages - 1, "cordic_pipe: samples in flight at clock {clocks}, sample {got}");
            }
            got += 1;
        }
        if adv && sent < inputs.len() {
            sent += 1;
        }
        b.clock();
        clocks += 1;
        assert!(clocks < 4 * inputs.len() + 100, "cordic_pipe: stalled at {got}");
    }
}
