//! The program as the RTL takes it: the header's ROM image and the sizes of
//! `ucode_cpu.v`'s registers, from the program itself.

use std::fmt::Write as _;

use super::asm::V;
use super::machine::{encode, Instr};
use super::ports::inp;
use super::program::{solver_program, Program};
use crate::fxp::config::PipelineConfig;

/// The sizes the CPU's parameters take from a program.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sizes {
    /// Program words, a power of two, and their address bits.
    pub depth: usize,
    pub pc_bits: u32,
    /// Limbs of the divider's numerator and denominator registers, and its
    /// quotient's bits kept (the largest `k + 1`).
    pub x_limbs: u32,
    pub y_limbs: u32,
    pub q_bits: u32,
}

/// The sizes of `p`.
pub fn sizes(p: &Program) -> Sizes {
    let depth = p.code.len().next_power_of_two().max(2);
    let (mut x, mut y, mut q) = (1, 1, 2);
    for i in &p.code {
        if let Instr::Divr { na, nb, k, .. } = *i {
            (x, y, q) = (x.max(na as u32), y.max(nb as u32), q.max(k as u32 + 1));
        }
    }
    Sizes { depth, pc_bits: depth.trailing_zeros(), x_limbs: x, y_limbs: y, q_bits: q }
}

/// The words of `p`, word `k` at bits `[48k +: 48]`, as a Verilog literal.
pub fn literal(p: &Program, depth: usize) -> String {
    let mut hex = String::with_capacity(depth * 12);
    for k in (0..depth).rev() {
        let w = p.code.get(k).map_or(0, encode);
        let _ = write!(hex, "{w:012x}");
    }
    format!("{}'h{hex}", depth * 48)
}

/// Appends the program's sizes and ROM to a header.
pub fn header(s: &mut String, cfg: &PipelineConfig) {
    let p = solver_program(cfg);
    let z = sizes(&p);
    let q = |s: &mut String, name: &str, v: u64, what: &str| {
        let _ = writeln!(s, "localparam integer {name} = {v};  // {what}");
    };
    q(s, "UcodeLen", p.code.len() as u64, "the solver program's instructions (fxp::ucode)");
    q(s, "UcodeDepth", z.depth as u64, "its ROM words");
    q(s, "UcodePcW", z.pc_bits.into(), "its address bits");
    q(s, "UcodeXL", z.x_limbs.into(), "limbs of the divider's numerator register");
    q(s, "UcodeYL", z.y_limbs.into(), "limbs of its denominator register");
    q(s, "UcodeQW", z.q_bits.into(), "its quotient bits (the largest k + 1)");
    q(s, "UcodeClocks", p.worst_clocks, "the program's worst-case clocks");
    // The loader's table: the window sums' registers and limbs, sum i (the
    // order of fxp::ucode::ports::inp::SUM) at [8i +: 8] and [4i +: 4].
    let sums: Vec<V> = (0..7u8)
        .map(|i| {
            p.preloads
                .iter()
                .find_map(|&(port, v)| (port == inp::SUM + i).then_some(v))
                .unwrap_or_else(|| panic!("ucode: sum {i} is not preloaded"))
        })
        .collect();
    assert_eq!(p.preloads.len(), 7, "ucode: the loader takes the seven sums only");
    let (at, n) =
        sums.iter().rev().fold((0u64, 0u64), |(a, n), v| ((a << 8) | u64::from(v.at), (n << 4) | u64::from(v.n)));
    let _ = writeln!(s, "localparam [55:0] UcodeSumAt = 56'h{at:014x};  // the sums' registers (sum i at [8i +: 8])");
    let _ = writeln!(s, "localparam [27:0] UcodeSumN = 28'h{n:07x};  // their limbs (sum i at [4i +: 4])");
    let _ = writeln!(s, "localparam [UcodeDepth*48-1:0] UcodeRom = {};", literal(&p, z.depth));
}
