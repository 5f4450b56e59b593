//! The solver's machine: 16-bit lanes over a 256-word register file, one
//! instruction at a time, each vector instruction running over `n` limbs
//! (least significant first, the carry chained), so that a wide value is a
//! run of limbs and the datapath is one limb wide.
//!
//! Values are two's complement, `n` limbs at `R[base..base+n]`; a read
//! past a source's own limbs (`na`, `nb`) gives its sign limb (0 or
//! 0xffff, from bit 15 of its last limb), so every operand is read
//! sign-extended to the limbs of the result.
//!
//! Four instructions are sequences the RTL runs itself, so that the
//! program stays small enough for block RAM: `Mul` (a product, limb rows
//! on one 16 × 16 multiplier), `Divr` (a rounded division on the shared
//! divider, signed or not, with its failure flag), `Sqrt` (the shared
//! square root) and `Sat` (a saturation, a test pass and a write pass).
//!
//! Clocks ([`clocks`]): a vector instruction of `n` limbs takes `n + 1`
//! (one for the first read of the synchronous register file); a scalar
//! one and a branch 2; the sequences as listed there. These counts are the
//! machine's definition, and the RTL's clock counter is checked against
//! them.

use std::cell::RefCell;

use crate::fxp::arith::{sat_s, sat_u};
use crate::fxp::divider::div_round_u;
use crate::fxp::sqrt::isqrt;

/// Limbs a register file holds.
pub const RF_WORDS: usize = 256;
/// Clocks of a rounded division beyond its operands' and result's limbs
/// and its `k + 1` quotient steps.
pub const DIV_EXTRA: u64 = 4;
/// Clocks of a square root beyond its operand's and result's limbs and
/// its `k` steps.
pub const SQRT_EXTRA: u64 = 2;

/// Clocks of an instruction, as `hdl/rtl/ucode_cpu.v` takes them (the next
/// word is fetched in an instruction's last clock, so a fetch costs none):
/// a vector instruction reads limb `i` in clock `i` and writes it in `i + 1`;
/// `Shrv`/`Shlv` read their shift first; `Divr` loads its operands, runs
/// 16 steps a numerator limb and one more, rounds, and writes its limbs.
pub fn clocks(i: &Instr) -> u64 {
    match *i {
        Instr::Add { n, .. }
        | Instr::Sub { n, .. }
        | Instr::And { n, .. }
        | Instr::Or { n, .. }
        | Instr::Tst { n, .. }
        | Instr::Shr { n, .. }
        | Instr::Shl { n, .. }
        | Instr::Addb { n, .. }
        | Instr::Out { n, .. } => n as u64 + 1,
        Instr::Shrv { n, .. } | Instr::Shlv { n, .. } => n as u64 + 2,
        Instr::In { n, .. } => n as u64,
        Instr::Ldi { .. } | Instr::Br { .. } | Instr::Halt => 1,
        Instr::Ldt { .. } => 3,
        Instr::Ext { na, n, .. } => n as u64 - na as u64 + 1,
        // Row j of n − j limbs after its multiplier limb's read, for j < n.
        Instr::Mul { n, .. } => {
            let n = n as u64;
            n * (n + 1) / 2 + 2 * n
        }
        Instr::Divr { n, na, nb, .. } => (na as u64 + 1).max(nb as u64) + 16 * na as u64 + n as u64 + DIV_EXTRA,
        Instr::Sqrt { n, na, k, .. } => na as u64 + n as u64 + k as u64 + SQRT_EXTRA,
        Instr::Sat { n, na, .. } => na as u64 + n as u64 + 2,
    }
}

/// The 48-bit word of an instruction (`hdl/rtl/ucode_cpu.v`'s fields): op
/// `[4:0]`, d `[12:5]`, a `[20:13]`, b `[28:21]`, na `[32:29]`, nb `[36:33]`,
/// n `[40:37]`, k `[47:41]`; an immediate at `[44:29]`, a branch's target at
/// `[40:29]` and its condition in d; a port in b.
pub fn encode(i: &Instr) -> u64 {
    let f = |op: u64, d: u8, a: u8, b: u8, na: u8, nb: u8, n: u8, k: u8| {
        assert!(na < 16 && nb < 16 && n < 16 && k < 128, "ucode: a field out of range in {i:?}");
        op | (d as u64) << 5
            | (a as u64) << 13
            | (b as u64) << 21
            | (na as u64) << 29
            | (nb as u64) << 33
            | (n as u64) << 37
            | (k as u64) << 41
    };
    match *i {
        Instr::Halt => 0,
        Instr::Add { d, a, na, b, nb, n } => f(1, d, a, b, na, nb, n, 0),
        Instr::Sub { d, a, na, b, nb, n } => f(2, d, a, b, na, nb, n, 0),
        Instr::And { d, a, na, b, nb, n } => f(3, d, a, b, na, nb, n, 0),
        Instr::Or { d, a, na, b, nb, n } => f(4, d, a, b, na, nb, n, 0),
        Instr::Tst { a, na, n } => f(5, 0, a, 0, na, 0, n, 0),
        Instr::Shr { d, a, na, n, k } => f(6, d, a, 0, na, 0, n, k),
        Instr::Shl { d, a, na, n, k } => f(7, d, a, 0, na, 0, n, k),
        Instr::Shrv { d, a, na, n, b } => f(8, d, a, b, na, 0, n, 0),
        Instr::Shlv { d, a, na, n, b } => f(9, d, a, b, na, 0, n, 0),
        Instr::Addb { d, a, na, n, k } => f(10, d, a, 0, na, 0, n, k),
        Instr::Mul { d, n, a, na, b, nb } => f(11, d, a, b, na, nb, n, 0),
        Instr::Ext { d, na, n } => f(12, d, 0, 0, na, 0, n, 0),
        Instr::Ldi { d, imm } => 13 | (d as u64) << 5 | (imm as u64) << 29,
        Instr::In { d, p, n } => f(14, d, 0, p, 0, 0, n, 0),
        Instr::Out { p, a, n } => f(15, 0, a, p, 0, 0, n, 0),
        Instr::Ldt { d, a, b } => f(16, d, a, b, 0, 0, 0, 0),
        Instr::Divr { d, n, a, na, b, nb, k, signed } => f(if signed { 18 } else { 17 }, d, a, b, na, nb, n, k),
        Instr::Sqrt { d, n, a, na, k } => f(19, d, a, 0, na, 0, n, k),
        Instr::Sat { d, n, a, na, w, signed } => f(if signed { 20 } else { 21 }, d, a, 0, na, 0, n, w),
        Instr::Br { c, to } => {
            assert!(to < 1 << 12, "ucode: a branch target beyond 12 bits");
            let c = match c {
                Cond::Always => 0,
                Cond::Neg => 1,
                Cond::NotNeg => 2,
                Cond::Zero => 3,
                Cond::NotZero => 4,
                Cond::Le => 5,
                Cond::Gt => 6,
                Cond::Fail => 7,
            };
            22 | c << 5 | (to as u64) << 29
        }
    }
}

/// Branch conditions on the flags of the last flag-setting instruction
/// (`N`: bit 15 of its last limb; `Z`: every limb it produced was 0) and
/// on the divider's failure flag `F`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cond {
    Always,
    Neg,
    NotNeg,
    Zero,
    NotZero,
    /// `N or Z`: the value is ≤ 0.
    Le,
    /// `not N and not Z`: the value is > 0.
    Gt,
    Fail,
}

/// One instruction. Register fields are limb addresses; `n` the limbs
/// written (or read, for `Tst`, `Ldx`, `Ldy`, `Out`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Instr {
    /// `d = a + b`; flags.
    Add { d: u8, a: u8, na: u8, b: u8, nb: u8, n: u8 },
    /// `d = a − b`; flags.
    Sub { d: u8, a: u8, na: u8, b: u8, nb: u8, n: u8 },
    /// `d = a & b`, limb by limb; flags.
    And { d: u8, a: u8, na: u8, b: u8, nb: u8, n: u8 },
    /// `d = a | b`; flags.
    Or { d: u8, a: u8, na: u8, b: u8, nb: u8, n: u8 },
    /// Flags of `a` (nothing written).
    Tst { a: u8, na: u8, n: u8 },
    /// `d = a >> k`, arithmetic; flags.
    Shr { d: u8, a: u8, na: u8, n: u8, k: u8 },
    /// `d = a << k`; flags.
    Shl { d: u8, a: u8, na: u8, n: u8, k: u8 },
    /// `d = a >> R[b]` (its low 7 bits), arithmetic; flags.
    Shrv { d: u8, a: u8, na: u8, n: u8, b: u8 },
    /// `d = a << R[b]` (its low 7 bits); flags.
    Shlv { d: u8, a: u8, na: u8, n: u8, b: u8 },
    /// `d = a + 2^k`; flags.
    Addb { d: u8, a: u8, na: u8, n: u8, k: u8 },
    /// `d = a · b` modulo 2^(16n), both read sign-extended to `n` limbs (so
    /// the signed product when it fits): rows `j < n` of `a · b[j]`.
    Mul { d: u8, n: u8, a: u8, na: u8, b: u8, nb: u8 },
    /// Limbs `na..n` at `d` = the sign of limb `na − 1`: a value widened in
    /// place.
    Ext { d: u8, na: u8, n: u8 },
    /// `R[d] = imm`.
    Ldi { d: u8, imm: u16 },
    /// `d = input port p`, sign-extended to `n` limbs.
    In { d: u8, p: u8, n: u8 },
    /// Output port `p` = `a`, `n` limbs.
    Out { p: u8, a: u8, n: u8 },
    /// `R[d] = R[a + R[b]]` (the low 8 bits of `R[b]`): a table read.
    Ldt { d: u8, a: u8, b: u8 },
    /// `d = div_round_u(a, b, k)` ([`div_round_u`]: `a` non-negative) or,
    /// `signed`, `div_round_s(a, b, k)`; `F` = the division failed (then
    /// the quotient is all ones, its sign restored).
    Divr { d: u8, n: u8, a: u8, na: u8, b: u8, nb: u8, k: u8, signed: bool },
    /// `d = ⌊√a⌋`, `k` result bits ([`isqrt`]: bits of `a` above `2k` ignored).
    Sqrt { d: u8, n: u8, a: u8, na: u8, k: u8 },
    /// `d = sat_s(a, w)` or, not `signed`, `sat_u(a, w)` ([`crate::fxp::arith`]).
    Sat { d: u8, n: u8, a: u8, na: u8, w: u8, signed: bool },
    /// Jump to `to` when `c` holds.
    Br { c: Cond, to: u16 },
    /// The end of the program.
    Halt,
}

/// True when the limb ranges `(at, n)` do not overlap.
fn disjoint(x: (u8, u8), y: (u8, u8)) -> bool {
    let (a, b) = (x.0 as usize, y.0 as usize);
    a + x.1 as usize <= b || b + y.1 as usize <= a
}

/// A run of the machine: registers, flags, ports, clocks.
pub struct Machine<'a> {
    prog: &'a [Instr],
    pub r: [u16; RF_WORDS],
    neg: bool,
    zero: bool,
    fail: bool,
    /// Input ports, as signed values.
    pub inputs: Vec<i128>,
    /// Output ports: limbs written, by port.
    pub outputs: Vec<Vec<u16>>,
    /// Clocks so far.
    pub clocks: u64,
    /// Instructions executed (a guard against a program that loops).
    pub steps: u64,
    /// Addresses the current limb read (for the hazard check).
    reads: RefCell<Vec<usize>>,
    /// Debugging: print each instruction that writes into this range.
    pub watch: Option<std::ops::Range<usize>>,
}

impl<'a> Machine<'a> {
    /// A machine at reset with `ports_out` output ports.
    pub fn new(prog: &'a [Instr], inputs: Vec<i128>, ports_out: usize) -> Self {
        Machine {
            prog,
            r: [0; RF_WORDS],
            neg: false,
            zero: false,
            fail: false,
            inputs,
            outputs: vec![Vec::new(); ports_out],
            clocks: 0,
            steps: 0,
            reads: RefCell::new(Vec::new()),
            watch: None,
        }
    }

    /// Writes each preload's input port into its registers, sign-extended
    /// (what the RTL's loader does before it starts the machine).
    pub fn preload(&mut self, loads: &[(u8, super::asm::V)]) {
        for &(port, v) in loads {
            let x = self.inputs[port as usize];
            self.put(v.at, v.n, x);
        }
    }

    /// Limb `i` of the `na`-limb value at `a`, sign-filled past its limbs
    /// (and 0 below limb 0). A read past the limbs reads the last limb (the
    /// RTL's address is clamped to it and its data replaced by the sign).
    fn rd(&self, a: u8, na: u8, i: i32) -> u16 {
        if i < 0 || na == 0 {
            return 0;
        }
        let at = (a as usize + (i as usize).min(na as usize - 1)) % RF_WORDS;
        self.reads.borrow_mut().push(at);
        let v = self.r[at];
        if (i as u32) < na as u32 {
            v
        } else if v & 0x8000 != 0 {
            0xffff
        } else {
            0
        }
    }

    fn wr(&mut self, d: u8, i: u8, v: u16) {
        self.r[(d as usize + i as usize) % RF_WORDS] = v;
    }

    fn flags(&mut self, limbs: &[u16]) {
        self.neg = limbs.last().is_some_and(|l| l & 0x8000 != 0);
        self.zero = limbs.iter().all(|&l| l == 0);
    }

    /// The signed value of the `na`-limb value at `a`, read as `n` limbs
    /// (sign-extended; at most 128 bits kept).
    fn value(&self, a: u8, na: u8, n: u8) -> i128 {
        let n = n.min(8);
        let raw = (0..n).rev().fold(0u128, |v, i| (v << 16) | self.rd(a, na, i as i32) as u128) as i128;
        self.reads.borrow_mut().clear();
        if n >= 8 {
            raw
        } else {
            crate::fxp::arith::wrap_s(raw, 16 * n as u32)
        }
    }

    /// Writes `n` limbs of `v` at `d` (limbs past 128 bits: its sign).
    fn put(&mut self, d: u8, n: u8, v: i128) {
        for i in 0..n {
            self.wr(d, i, (v >> (16 * i as u32).min(127)) as u16);
        }
    }

    /// Limb `i`'s reads must not see a limb this instruction wrote before
    /// (at limbs below `i`): the register file is written a clock after it
    /// is read, so the RTL would see the new value where this model sees
    /// the old one. A program that breaks the rule is wrong; the assembler
    /// never emits one.
    fn check_reads(&self, written: &[usize], what: &str) {
        let mut r = self.reads.borrow_mut();
        for at in r.iter() {
            assert!(!written.contains(at), "ucode: {what} reads R[{at}] after writing it");
        }
        r.clear();
    }

    fn vector(&mut self, d: Option<u8>, n: u8, mut f: impl FnMut(&Self, i32) -> u16) {
        self.reads.borrow_mut().clear();
        let mut written = Vec::new();
        let mut limbs = Vec::with_capacity(n as usize);
        for i in 0..n {
            limbs.push(f(self, i as i32));
            self.check_reads(&written, "a vector instruction");
            if let Some(d) = d {
                written.push((d as usize + i as usize) % RF_WORDS);
            }
        }
        if let Some(d) = d {
            for (i, &l) in limbs.iter().enumerate() {
                self.wr(d, i as u8, l);
            }
        }
        self.flags(&limbs);
    }

    /// `d = a ± b` over `n` limbs, the fields `(d, a, na, b, nb, n)`.
    fn arith(&mut self, (d, a, na, b, nb, n): (u8, u8, u8, u8, u8, u8), sub: bool) {
        let mut carry = u32::from(sub);
        self.vector(Some(d), n, |m, i| {
            let y = m.rd(b, nb, i);
            let s = m.rd(a, na, i) as u32 + if sub { !y } else { y } as u32 + carry;
            carry = s >> 16;
            s as u16
        });
    }

    /// Runs to `Halt`. Panics on a program that runs past its end or more
    /// than `limit` instructions (a bug of the program, not of its data).
    pub fn run(&mut self, limit: u64) {
        let mut pc = 0usize;
        loop {
            self.steps += 1;
            assert!(self.steps <= limit, "ucode: more than {limit} instructions");
            let ins = *self.prog.get(pc).expect("ucode: ran past the program's end");
            let before = self.watch.as_ref().map(|_| self.r);
            let at = pc;
            pc += 1;
            self.exec(ins, &mut pc);
            self.clocks += clocks(&ins);
            if let (Some(w), Some(b)) = (self.watch.clone(), before) {
                if w.clone().any(|i| b[i] != self.r[i]) {
                    let v: Vec<String> = w.clone().rev().map(|i| format!("{:04x}", self.r[i])).collect();
                    eprintln!("{at:5} {ins:?} -> {}", v.join(""));
                }
            }
            if matches!(ins, Instr::Halt) {
                return;
            }
        }
    }

    fn exec(&mut self, ins: Instr, pc: &mut usize) {
        {
            match ins {
                Instr::Add { d, a, na, b, nb, n } => self.arith((d, a, na, b, nb, n), false),
                Instr::Sub { d, a, na, b, nb, n } => self.arith((d, a, na, b, nb, n), true),
                Instr::And { d, a, na, b, nb, n } => self.vector(Some(d), n, |m, i| m.rd(a, na, i) & m.rd(b, nb, i)),
                Instr::Or { d, a, na, b, nb, n } => self.vector(Some(d), n, |m, i| m.rd(a, na, i) | m.rd(b, nb, i)),
                Instr::Tst { a, na, n } => self.vector(None, n, |m, i| m.rd(a, na, i)),
                Instr::Shr { d, a, na, n, k } => self.shr(d, a, na, n, k),
                Instr::Shl { d, a, na, n, k } => self.shl(d, a, na, n, k),
                Instr::Shrv { d, a, na, n, b } => {
                    let k = (self.r[b as usize] & 0x7f) as u8;
                    self.shr(d, a, na, n, k)
                }
                Instr::Shlv { d, a, na, n, b } => {
                    let k = (self.r[b as usize] & 0x7f) as u8;
                    self.shl(d, a, na, n, k)
                }
                Instr::Addb { d, a, na, n, k } => {
                    let mut carry = 0u32;
                    self.vector(Some(d), n, |m, i| {
                        let bit = if i == (k / 16) as i32 { 1u32 << (k % 16) } else { 0 };
                        let s = m.rd(a, na, i) as u32 + bit + carry;
                        carry = s >> 16;
                        s as u16
                    })
                }
                Instr::Ldi { d, imm } => {
                    self.r[d as usize] = imm;
                }
                Instr::In { d, p, n } => {
                    let v = self.inputs[p as usize];
                    for i in 0..n {
                        self.wr(d, i, (v >> (16 * i as u32).min(127)) as u16);
                    }
                }
                Instr::Out { p, a, n } => {
                    self.outputs[p as usize] = (0..n).map(|i| self.rd(a, n, i as i32)).collect();
                }
                Instr::Ldt { d, a, b } => {
                    let v = self.r[(a as usize + (self.r[b as usize] & 0xff) as usize) % RF_WORDS];
                    self.r[d as usize] = v;
                }
                Instr::Mul { d, n, a, na, b, nb } => {
                    assert!(disjoint((d, n), (a, na)) && disjoint((d, n), (b, nb)), "ucode: Mul writes an operand");
                    let p = self.value(a, na, n).wrapping_mul(self.value(b, nb, n));
                    self.put(d, n, p);
                }
                Instr::Ext { d, na, n } => {
                    let s = if self.r[(d as usize + na as usize - 1) % RF_WORDS] & 0x8000 != 0 { 0xffff } else { 0 };
                    for i in na..n {
                        self.wr(d, i, s);
                    }
                }
                Instr::Divr { d, n, a, na, b, nb, k, signed } => {
                    let x = self.value(a, na, na);
                    let y = self.value(b, nb, nb) as u128;
                    let o = div_round_u(if signed { x.unsigned_abs() } else { x as u128 }, y, k as u32);
                    let q = o.q as i128;
                    self.fail = o.failed();
                    self.put(d, n, if signed && x < 0 { -q } else { q });
                }
                Instr::Sqrt { d, n, a, na, k } => {
                    let x = self.value(a, na, na) as u128;
                    self.put(d, n, isqrt(x, k as u32) as i128);
                }
                Instr::Sat { d, n, a, na, w, signed } => {
                    assert!(d == a || disjoint((d, n), (a, na)), "ucode: Sat overlaps its operand");
                    let x = self.value(a, na, na);
                    let v = if signed { sat_s(x, w as u32).0 } else { sat_u(x, w as u32).0 };
                    self.put(d, n, v);
                }
                Instr::Br { c, to } => {
                    let take = match c {
                        Cond::Always => true,
                        Cond::Neg => self.neg,
                        Cond::NotNeg => !self.neg,
                        Cond::Zero => self.zero,
                        Cond::NotZero => !self.zero,
                        Cond::Le => self.neg || self.zero,
                        Cond::Gt => !self.neg && !self.zero,
                        Cond::Fail => self.fail,
                    };
                    if take {
                        *pc = to as usize;
                    }
                }
                Instr::Halt => {}
            }
        }
    }

    fn shr(&mut self, d: u8, a: u8, na: u8, n: u8, k: u8) {
        let (q, s) = ((k / 16) as i32, (k % 16) as u32);
        self.vector(Some(d), n, |m, i| {
            let w = (m.rd(a, na, i + q + 1) as u32) << 16 | m.rd(a, na, i + q) as u32;
            (w >> s) as u16
        });
    }

    fn shl(&mut self, d: u8, a: u8, na: u8, n: u8, k: u8) {
        let (q, s) = ((k / 16) as i32, (k % 16) as u32);
        self.vector(Some(d), n, |m, i| {
            let w = (m.rd(a, na, i - q) as u32) << 16 | m.rd(a, na, i - q - 1) as u32;
            ((w << s) >> 16) as u16
        });
    }
}
