//! The solver's program ([`crate::fxp::solver::solve`] and the anchor move
//! of the swap, as the RTL's solver computes them), written for one
//! configuration's widths.

use super::asm::{Asm, Label, V};
use super::machine::{Cond, Instr};
use super::ports::{inp, kind, out};
use super::small::{br_input, k1};
use super::track;
use crate::fxp::config::PipelineConfig;
use crate::fxp::hdl::solver_widths;

/// Limbs of a signed value of magnitude below `2^bits`.
pub fn lim(bits: u32) -> u8 {
    (bits + 1).div_ceil(16) as u8
}

/// A program and its worst-case clocks (the longest path through it).
pub struct Program {
    pub code: Vec<Instr>,
    pub worst_clocks: u64,
    /// Limbs of a wide value, and how many of them were added because a
    /// product's operands rounded up to more limbs than the widest value.
    pub limbs: u8,
    pub widened: u8,
    /// Registers the program uses.
    pub registers: usize,
    /// The registers loaded from input ports before the start (port,
    /// register): the window sums, which the RTL's loader takes from
    /// `accumulate_fold`'s memory limb by limb.
    pub preloads: Vec<(u8, V)>,
    /// The registers that hold B's parts from one solve to the next (input
    /// port, register), in the order of [`inp::HELD`]: below everything
    /// else, so that nothing else writes them; an update's last
    /// instructions write the new state into them.
    pub held: Vec<(u8, V)>,
    /// The previous registers (input port, register), in the order of
    /// [`inp::W_HELD`]: W where a solve's tick swapped the last update in.
    pub prev: Vec<(u8, V)>,
}

impl Program {
    /// The limbs the loader writes before the start (every preload's).
    pub fn preload_limbs(&self) -> u32 {
        self.preloads.iter().map(|&(_, v)| u32::from(v.n)).sum()
    }
}

/// The inputs every path reads.
pub struct Inputs {
    pub gear: V,
    /// W: o1, o2, t, t1, A1², A2², mean(R).
    pub w: [V; 7],
    /// The held registers ([`Program::held`]) and the previous ones
    /// ([`Program::prev`]).
    pub held: Vec<(u8, V)>,
    pub prev: Vec<(u8, V)>,
}

fn out_kind(m: &mut Asm, k: i128) {
    m.scope(|m| {
        let v = k1(m, k as i64);
        m.output(out::KIND, v);
    });
    m.emit(Instr::Halt);
}

/// The program of `cfg`. Its wide values hold the widest product,
/// dividend and seed term (and 4 bits more); where a product's operands
/// round up to more limbs than that, it is written again with values that
/// much wider.
pub fn solver_program(cfg: &PipelineConfig) -> Program {
    let sw = solver_widths(cfg);
    let widest = sw.mul_p.max(sw.div_num).max(sw.seed_n + cfg.offset_frac_bits) + 4;
    let base = widest.div_ceil(16) as u8;
    let mut l = base;
    loop {
        let (p, short) = written(cfg, l);
        if short == 0 {
            return Program { widened: l - base, ..p };
        }
        assert!(l < base + 4, "ucode: products still lack {short} limbs at {l}-limb values");
        l += short;
    }
}

/// The program of `cfg` with `l`-limb wide values, and the limbs its
/// narrowest product destination lacked.
fn written(cfg: &PipelineConfig, l: u8) -> (Program, u8) {
    let f = cfg.formats();
    let mut m = Asm::new(l);
    let held = track::held(&mut m, &f);
    let prev = track::prev(&mut m, &f);
    track::fresh_start(&mut m, &held, cfg);
    let (mut nocov, mut singular) = (m.label(), m.label());
    let cov = m.alloc(1);
    m.input(cov, inp::COV);
    m.tst(cov);
    m.br(Cond::Zero, &mut nocov);
    let gear = m.alloc(1);
    m.input(gear, inp::GEAR);
    // W: o1, o2, t, t1, mean(R) through their ports; its A1², A2² are the
    // previous registers, which hold them where this tick swapped the last
    // update in, and which otherwise get the held values first.
    let wl = [lim(f.offset), lim(f.offset), lim(f.t), lim(f.t), lim(f.r)];
    let wp = wl.map(|n| m.alloc(n));
    for (&v, p) in wp.iter().zip([inp::W, inp::W + 1, inp::W + 2, inp::W + 3, inp::W + 6]) {
        m.input(v, p);
    }
    let mut now = m.label();
    br_input(&mut m, inp::SWAP_NOW, Cond::NotZero, &mut now);
    for (&(_, d), s) in prev.iter().zip(track::held_w(&held)) {
        m.mov(d, s);
    }
    m.place(now);
    let w = [wp[0], wp[1], wp[2], wp[3], prev[0].1, prev[1].1, wp[4]];
    let est = [m.wide(), m.wide(), m.wide(), m.wide()];
    let (mut by_sums, mut have) = (m.label(), m.label());
    m.tst(gear);
    m.br(Cond::NotZero, &mut by_sums);
    super::seed::seed(&mut m, est, cfg, &f, &mut singular);
    m.br(Cond::Always, &mut have);
    m.place(by_sums);
    estimate(&mut m, est, &w, cfg, &f, &mut singular);
    m.place(have);
    let ins = Inputs { gear, w, held, prev };
    track::rest(&mut m, &ins, est, cfg, &f, &mut singular);
    m.place(nocov);
    out_kind(&mut m, kind::NO_COVERAGE);
    m.place(singular);
    out_kind(&mut m, kind::SINGULAR);
    let (worst, registers) = (m.worst_halt, m.peak);
    let short = m.short;
    let (held, prev) = (ins.held, ins.prev);
    (
        Program {
            code: m.prog,
            worst_clocks: worst,
            limbs: l,
            widened: 0,
            registers,
            preloads: m.preloads,
            held,
            prev,
        },
        short,
    )
}

/// Step 2 from the sums (model: `solver::estimate`).
fn estimate(m: &mut Asm, est: [V; 4], w: &[V; 7], cfg: &PipelineConfig, f: &crate::fxp::Formats, bad: &mut Label) {
    m.scope(|m| {
        let widths = [
            f.acc_tri_num,
            f.acc_tri_num,
            f.acc_tri_den,
            f.acc_pair_num,
            f.acc_pair_num,
            f.acc_pair_den,
            f.acc_pair_den,
        ];
        let s: Vec<V> = widths
            .iter()
            .enumerate()
            .map(|(i, &b)| {
                let v = m.alloc(lim(b + 1));
                m.preload(v, inp::SUM + i as u8);
                v
            })
            .collect();
        let (n1, n2, den, num7, num8, den7, den8) = (s[0], s[1], s[2], s[3], s[4], s[5], s[6]);
        for v in [den, den7, den8, num7, num8] {
            m.tst(v);
            m.br(Cond::Le, bad);
        }
        let l = m.l;
        let (cu, cv) = (m.alloc(lim(f.q_centre + 1)), m.alloc(lim(f.q_centre + 1)));
        let (s1, s2) = (m.alloc(lim(f.q_axis + 1)), m.alloc(lim(f.q_axis + 1)));
        m.scope(|m| {
            let t = m.alloc(l);
            let (tb, pb) = (f.acc_tri_num + cfg.div_frac_bits, f.acc_pair_num + cfg.axis_frac_bits);
            m.shl(t, n1, cfg.div_frac_bits);
            m.div_round_s(cu, t.bits(tb), den, f.q_centre, Some(&mut *bad));
            m.shl(t, n2, cfg.div_frac_bits);
            m.div_round_s(cv, t.bits(tb), den, f.q_centre, Some(&mut *bad));
            m.shl(t, num7, cfg.axis_frac_bits);
            m.div_round_u(s1, t.bits(pb), den7, f.q_axis, Some(&mut *bad));
            m.shl(t, num8, cfg.axis_frac_bits);
            m.div_round_u(s2, t.bits(pb), den8, f.q_axis, Some(&mut *bad));
        });
        m.tst(s1);
        m.br(Cond::Zero, bad);
        m.tst(s2);
        m.br(Cond::Zero, bad);
        let (wo, wt, wt1) = ([w[0], w[1]], w[2], w[3]);
        // o = sat(W.o + round_shift(c·t, shift_offset), offset); A² = sat_u(round_shift(s·t², shift_a2), r).
        m.scope(|m| {
            let (p, q) = (m.alloc(l), m.alloc(l));
            for (i, (c, t)) in [(cu, wt), (cv, wt1)].into_iter().enumerate() {
                m.mul(p, c, lim(f.q_centre + 1), t, lim(f.t));
                m.round_shift(q, p, f.shift_offset);
                m.add(q, q, wo[i]);
                m.sat_s(est[i], q, f.offset);
            }
            for (i, (sq, t)) in [(s1, wt), (s2, wt1)].into_iter().enumerate() {
                m.mul(p, sq, lim(f.q_axis + 1), t, lim(f.t));
                m.mul(q, p, lim(f.q_axis + f.t + 1), t, lim(f.t));
                m.round_shift(p, q, f.shift_a2);
                m.sat_u(est[2 + i], p, f.r);
            }
        });
    });
}
