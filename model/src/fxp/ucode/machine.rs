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
//! Clocks: a vector instruction of `n` limbs takes `n + 1` (one for the
//! first read of the synchronous register file); a scalar one 2; a taken
//! or untaken branch 2; `Div k` takes `k + DIV_EXTRA`, `Sqrt k` takes
//! `k + SQRT_EXTRA`. These counts are the machine's definition, and the
//! RTL's clock counter is checked against them.

use std::cell::RefCell;

use crate::fxp::divider::div_u;
use crate::fxp::sqrt::isqrt;

/// Limbs a register file holds.
pub const RF_WORDS: usize = 256;
/// Clocks of a division beyond its quotient bits.
pub const DIV_EXTRA: u64 = 4;
/// Clocks of a square root beyond its result bits.
pub const SQRT_EXTRA: u64 = 3;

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
    /// `M = R[b]`: the multiplier's limb.
    Ldm { b: u8 },
    /// `d = d + a·M` over `n` limbs, `a` and `M` unsigned (a's limbs past
    /// `na` read 0 when it is non-negative, as the fill gives).
    Mac { d: u8, a: u8, na: u8, n: u8 },
    /// `R[d] = imm`.
    Ldi { d: u8, imm: u16 },
    /// `d = input port p`, sign-extended to `n` limbs.
    In { d: u8, p: u8, n: u8 },
    /// Output port `p` = `a`, `n` limbs.
    Out { p: u8, a: u8, n: u8 },
    /// `R[d] = R[a + R[b]]` (R[b]'s low 8 bits): a table read.
    Ldt { d: u8, a: u8, b: u8 },
    /// The divider's (and square root's) operand `X = a`, `n` limbs, unsigned.
    Ldx { a: u8, n: u8 },
    /// The divider's denominator `Y = a`, `n` limbs, unsigned.
    Ldy { a: u8, n: u8 },
    /// `Q = ⌊X / Y⌋` in `k` steps ([`div_u`]); `F` its failure.
    Div { k: u8 },
    /// `Q = ⌊√X⌋`, `k` result bits ([`isqrt`]); `F` cleared.
    Sqrt { k: u8 },
    /// `d = Q`, `n` limbs.
    Rdq { d: u8, n: u8 },
    /// Jump to `to` when `c` holds.
    Br { c: Cond, to: u16 },
    /// The end of the program.
    Halt,
}

/// A run of the machine: registers, flags, ports, clocks.
pub struct Machine<'a> {
    prog: &'a [Instr],
    pub r: [u16; RF_WORDS],
    neg: bool,
    zero: bool,
    fail: bool,
    m: u16,
    x: u128,
    y: u128,
    q: u128,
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
            m: 0,
            x: 0,
            y: 0,
            q: 0,
            inputs,
            outputs: vec![Vec::new(); ports_out],
            clocks: 0,
            steps: 0,
            reads: RefCell::new(Vec::new()),
            watch: None,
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

    /// The unsigned value of `n` limbs at `a`.
    fn wide(&self, a: u8, n: u8) -> u128 {
        (0..n).rev().fold(0u128, |v, i| (v << 16) | self.rd(a, n, i as i32) as u128)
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
        self.clocks += n as u64 + 1;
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
                Instr::Ldm { b } => {
                    self.m = self.r[b as usize];
                    self.clocks += 2;
                }
                Instr::Mac { d, a, na, n } => {
                    let mut c = 0u64;
                    let mut written = Vec::new();
                    self.reads.borrow_mut().clear();
                    for i in 0..n {
                        let t = self.rd(d, n, i as i32) as u64 + self.rd(a, na, i as i32) as u64 * self.m as u64 + c;
                        self.check_reads(&written, "Mac");
                        self.wr(d, i, t as u16);
                        written.push((d as usize + i as usize) % RF_WORDS);
                        c = t >> 16;
                    }
                    self.clocks += n as u64 + 1;
                }
                Instr::Ldi { d, imm } => {
                    self.r[d as usize] = imm;
                    self.clocks += 2;
                }
                Instr::In { d, p, n } => {
                    let v = self.inputs[p as usize];
                    for i in 0..n {
                        self.wr(d, i, (v >> (16 * i as u32).min(127)) as u16);
                    }
                    self.clocks += n as u64 + 1;
                }
                Instr::Out { p, a, n } => {
                    self.outputs[p as usize] = (0..n).map(|i| self.rd(a, n, i as i32)).collect();
                    self.clocks += n as u64 + 1;
                }
                Instr::Ldt { d, a, b } => {
                    let v = self.r[(a as usize + (self.r[b as usize] & 0xff) as usize) % RF_WORDS];
                    self.r[d as usize] = v;
                    self.clocks += 3;
                }
                Instr::Ldx { a, n } => {
                    self.x = self.wide(a, n);
                    self.clocks += n as u64 + 1;
                }
                Instr::Ldy { a, n } => {
                    self.y = self.wide(a, n);
                    self.clocks += n as u64 + 1;
                }
                Instr::Div { k } => {
                    let o = div_u(self.x, self.y, k as u32);
                    (self.q, self.fail) = (o.q, o.failed());
                    self.clocks += k as u64 + DIV_EXTRA;
                }
                Instr::Sqrt { k } => {
                    (self.q, self.fail) = (isqrt(self.x, k as u32), false);
                    self.clocks += k as u64 + SQRT_EXTRA;
                }
                Instr::Rdq { d, n } => {
                    for i in 0..n {
                        self.wr(d, i, self.q.checked_shr(16 * i as u32).unwrap_or(0) as u16);
                    }
                    self.clocks += n as u64 + 1;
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
                    self.clocks += 2;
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
