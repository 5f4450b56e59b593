//! The solver as a program for a small machine (issue 10's microcoded
//! solver): [`machine`] defines the machine (16-bit lanes, a 256-word
//! register file, the shared divider and square root), [`asm`] the
//! assembler and its wide operations, [`program`] the program of one
//! configuration, which computes what [`crate::fxp::solver::solve`] and
//! the swap's anchor move compute, bit for bit. [`run`] executes it on a
//! window and two states and decodes its outputs, so that the program can
//! be checked against the model and, later, the RTL that runs it against
//! this machine.

pub mod asm;
pub mod machine;
pub mod ports;
pub mod program;
pub mod rom;
mod seed;
mod small;
mod track;

use crate::control::drift::Detector;
use crate::control::sequencer::{Gear, Reject, Solution};
use crate::fxp::arith::wrap_s;
use crate::fxp::config::PipelineConfig;
use crate::fxp::factors::{FxFactors, FxState};
use crate::fxp::solver::FxWindow;
use asm::V;
use machine::Machine;
use ports::{inp, kind, out};
use program::Program;

/// What a run of the program gives: the solve's outcome, the anchor move
/// (dx, dy) of an update, the clocks it took, and the held and previous
/// registers' values after it (in the order of [`inp::HELD`] and
/// [`inp::W_HELD`]: after an update the new state and the held values
/// before it, else what they held before).
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub outcome: Result<Solution<FxState>, Reject>,
    pub anchor_move: Option<(i64, i64)>,
    pub clocks: u64,
    pub held: Vec<i128>,
    pub prev: Vec<i128>,
}

fn gear_code(g: Gear) -> i128 {
    match g {
        Gear::Seed => 0,
        Gear::Refine => 1,
        Gear::Track => 2,
    }
}

/// The input ports of a solve.
pub fn inputs(win: &FxWindow, w: &FxState, b: &FxState, gear: Gear) -> Vec<i128> {
    let mut v = vec![0i128; inp::COUNT];
    v[inp::COV as usize] = i128::from(win.covered);
    v[inp::GEAR as usize] = gear_code(gear);
    v[inp::TICKS as usize] = i128::from(win.ticks);
    let pts = win.extremes.points();
    v[inp::EVLD as usize] = if pts.is_some() { 15 } else { 0 };
    for (k, &(x, y)) in pts.unwrap_or([(0, 0); 4]).iter().enumerate() {
        v[inp::EX as usize + 2 * k] = i128::from(x);
        v[inp::EX as usize + 2 * k + 1] = i128::from(y);
    }
    let s = win.sums;
    for (i, x) in
        [s.tri_num1, s.tri_num2, s.tri_den, s.pair_num7, s.pair_num8, s.pair_den7, s.pair_den8].into_iter().enumerate()
    {
        v[inp::SUM as usize + i] = x;
    }
    v[inp::NSUM as usize] = win.noise.sum.unsigned_abs() as i128;
    v[inp::NCNT as usize] = i128::from(win.noise.count);
    let wf = &w.f;
    for (i, x) in [wf.offset1, wf.offset2, wf.t as i64, wf.t1 as i64, wf.a1sq as i64, wf.a2sq as i64, wf.mean_r as i64]
        .into_iter()
        .enumerate()
    {
        v[inp::W as usize + i] = i128::from(x);
    }
    for (port, x) in b_ports(b) {
        v[port as usize] = x;
    }
    v
}

/// B's values by input port (`inp::B` .. and `inp::BDET` ..): what the
/// ports offer, or the held registers hold ([`inp::HELD`]).
pub fn b_ports(b: &FxState) -> Vec<(u8, i128)> {
    let bf = &b.f;
    let bs = [
        i128::from(bf.offset1),
        i128::from(bf.offset2),
        i128::from(bf.a1sq),
        i128::from(bf.a2sq),
        i128::from(b.drift[0]),
        i128::from(b.drift[1]),
        i128::from(b.drift[2]),
        i128::from(b.drift[3]),
        i128::from(b.level),
        i128::from(b.tracked),
        i128::from(b.mean_level),
        i128::from(bf.g1),
        i128::from(bf.g2),
    ];
    let mut v: Vec<(u8, i128)> = bs.into_iter().enumerate().map(|(i, x)| (inp::B + i as u8, x)).collect();
    for (k, d) in b.detect.iter().enumerate() {
        let p = inp::BDET + 3 * k as u8;
        v.extend([(p, i128::from(d.sign)), (p + 1, i128::from(d.run)), (p + 2, i128::from(d.k))]);
    }
    v
}

/// The signed value of an output port's limbs.
fn value(limbs: &[u16]) -> i128 {
    let n = limbs.len() as u32;
    let raw = limbs.iter().rev().fold(0i128, |v, &l| (v << 16) | i128::from(l));
    if n == 0 || n >= 8 {
        raw
    } else {
        wrap_s(raw, 16 * n)
    }
}

/// How a solve finds the machine's held and previous registers
/// ([`inp::HELD`], [`inp::W_HELD`]).
#[derive(Clone, Copy, Debug)]
pub enum Start<'a> {
    /// This solve's tick swapped the last update in: the held registers
    /// hold B, the previous ones W (any W and B).
    Swapped,
    /// No swap with this tick: the held registers hold B, whose A1², A2²
    /// are also W's (W's own are not read).
    Held,
    /// The first solve after a reset (FRESH): B is the initial state, and
    /// so are W's A1², A2²; the registers hold whatever they held (this
    /// state's values).
    Fresh(&'a FxState),
}

/// Runs `prog` on a solve's inputs (`cfg` for the anchor move's width),
/// its tick having swapped the last update in ([`Start::Swapped`]).
pub fn run(prog: &Program, cfg: &PipelineConfig, win: &FxWindow, w: &FxState, b: &FxState, gear: Gear) -> Run {
    run_from(prog, cfg, win, w, b, gear, Start::Swapped)
}

/// [`run`] from the registers `start` describes.
pub fn run_from(
    prog: &Program,
    cfg: &PipelineConfig,
    win: &FxWindow,
    w: &FxState,
    b: &FxState,
    gear: Gear,
    start: Start,
) -> Run {
    let mut ins = inputs(win, w, b, gear);
    // Without a swap the previous registers are not W: they hold a value
    // of their own (the program writes them before it reads them).
    let stale = |ins: &mut Vec<i128>| {
        for p in inp::W_HELD {
            ins[p as usize] = !ins[p as usize];
        }
    };
    match start {
        Start::Swapped => ins[inp::SWAP_NOW as usize] = 1,
        Start::Held => stale(&mut ins),
        Start::Fresh(h) => {
            stale(&mut ins);
            for (port, x) in b_ports(h) {
                if inp::HELD.contains(&port) {
                    ins[port as usize] = x;
                }
            }
            ins[inp::FRESH as usize] = 1;
        }
    }
    let mut m = Machine::new(&prog.code, ins, out::COUNT);
    m.preload(&prog.preloads);
    m.preload(&prog.held);
    m.preload(&prog.prev);
    m.run(1_000_000);
    let o = |p: u8| value(&m.outputs[p as usize]);
    // A register's value after the run, and a held one's by its port.
    let reg = |v: V| value(&m.r[v.at as usize..(v.at + v.n) as usize]);
    let h = |p: u8| reg(prog.held.iter().find(|&&(q, _)| q == p).expect("ucode: a held port").1);
    let k = o(out::KIND);
    let outcome = match k {
        kind::NO_COVERAGE => Err(Reject::NoCoverage),
        kind::SINGULAR => Err(Reject::Singular),
        _ => {
            let next = [Gear::Seed, Gear::Refine, Gear::Track][o(out::NEXT) as usize];
            let update = (k == kind::UPDATE).then(|| {
                let fv = |i: u8| o(out::F + i);
                let det = |i: u8| Detector {
                    sign: h(inp::BDET + 3 * i) as i8,
                    run: h(inp::BDET + 3 * i + 1) as u32,
                    k: h(inp::BDET + 3 * i + 2) as u32,
                };
                FxState {
                    f: FxFactors {
                        offset1: fv(0) as i64,
                        offset2: fv(1) as i64,
                        g1: fv(2) as u64,
                        g2: fv(3) as u64,
                        t: fv(4) as u64,
                        t1: fv(5) as u64,
                        a1sq: fv(6) as u64,
                        a2sq: fv(7) as u64,
                        mean_r: fv(8) as u64,
                    },
                    drift: [o(out::V) as i64, o(out::V + 1) as i64, h(inp::B + 6) as i64, h(inp::B + 7) as i64],
                    frac: [0; 2],
                    detect: [det(0), det(1)],
                    level: h(inp::B + 8) as u32,
                    tracked: h(inp::B + 9) as u32,
                    mean_level: h(inp::B + 10) as u32,
                }
            });
            Ok(Solution { update, next, converged: o(out::CONV) != 0 })
        }
    };
    let pw = cfg.formats().point;
    let anchor_move = (k == kind::UPDATE).then(|| (wrap_s(o(out::DX), pw) as i64, wrap_s(o(out::DX + 1), pw) as i64));
    let regs = |r: &[(u8, V)]| r.iter().map(|&(_, v)| reg(v)).collect();
    Run { outcome, anchor_move, clocks: m.clocks, held: regs(&prog.held), prev: regs(&prog.prev) }
}
