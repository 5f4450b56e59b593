//! The assembler of the solver's program: register allocation, forward
//! labels, counted loops, and the wide operations of the model (adds,
//! shifts, rounding, saturation, products, divisions) as instruction
//! sequences on limbs. It counts the worst-case clocks of what it emits:
//! at a label the longest of the paths that meet there, a loop its count
//! times its body.

use super::machine::{clocks, Cond, Instr, RF_WORDS};

/// A value: `n` limbs at `R[at..]`, two's complement, read sign-extended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct V {
    pub at: u8,
    pub n: u8,
}

impl V {
    /// The value's low limbs that hold `bits` bits of magnitude (a value
    /// known to fit them, read sign-extended as before).
    pub fn bits(self, bits: u32) -> V {
        V { at: self.at, n: self.n.min((bits + 1).div_ceil(16) as u8) }
    }

    /// Limb `i` alone (a 1-limb value).
    pub fn limb(self, i: u8) -> V {
        V { at: self.at + i, n: 1 }
    }
}

/// A forward jump target.
#[derive(Debug)]
pub struct Label {
    from: Vec<usize>,
    worst: Option<u64>,
}

/// The program being written.
pub struct Asm {
    pub prog: Vec<Instr>,
    top: usize,
    /// Worst-case clocks to here; `None` where no path arrives.
    worst: Option<u64>,
    /// The most clocks of any path that reached a `Halt`.
    pub worst_halt: u64,
    /// Limbs of a wide value.
    pub l: u8,
    /// The most registers in use at once.
    pub peak: usize,
    pub zero: V,
    pub one: V,
    /// The registers loaded before the start (input port, register), in
    /// the order of [`Asm::preload`].
    pub preloads: Vec<(u8, V)>,
    /// The most limbs a product lacked in its destination (0: none): a
    /// program written with wide values that many limbs wider fits.
    pub short: u8,
}

impl Asm {
    /// An empty program whose wide values have `l` limbs; it starts by
    /// loading the constants 0 and 1.
    pub fn new(l: u8) -> Asm {
        let mut a = Asm {
            prog: Vec::new(),
            top: 0,
            worst: Some(0),
            worst_halt: 0,
            l,
            peak: 2,
            zero: V { at: 0, n: 1 },
            one: V { at: 1, n: 1 },
            preloads: Vec::new(),
            short: 0,
        };
        a.top = 2;
        a.emit(Instr::Ldi { d: 0, imm: 0 });
        a.emit(Instr::Ldi { d: 1, imm: 1 });
        a
    }

    pub fn emit(&mut self, i: Instr) {
        if let Some(w) = self.worst.as_mut() {
            *w += clocks(&i);
        }
        self.prog.push(i);
        if matches!(i, Instr::Halt) {
            self.worst_halt = self.worst_halt.max(self.worst.unwrap_or(0));
            self.worst = None;
        }
    }

    /// Registers in use (the high-water mark is checked by `alloc`).
    pub fn alloc(&mut self, n: u8) -> V {
        let at = self.top;
        self.top += n as usize;
        self.peak = self.peak.max(self.top);
        assert!(
            self.top <= RF_WORDS,
            "ucode: the register file is full ({} limbs of {l}-limb values)",
            self.top,
            l = self.l
        );
        V { at: at as u8, n }
    }

    /// A wide value's registers.
    pub fn wide(&mut self) -> V {
        let l = self.l;
        self.alloc(l)
    }

    /// Runs `f` and frees what it allocated (its temporaries).
    pub fn scope<R>(&mut self, f: impl FnOnce(&mut Asm) -> R) -> R {
        let top = self.top;
        let r = f(self);
        self.top = top;
        r
    }

    pub fn label(&self) -> Label {
        Label { from: Vec::new(), worst: None }
    }

    /// Jumps to `l` when `c` holds.
    pub fn br(&mut self, c: Cond, l: &mut Label) {
        l.from.push(self.prog.len());
        self.emit(Instr::Br { c, to: 0 });
        l.worst = l.worst.max(self.worst);
        if c == Cond::Always {
            self.worst = None;
        }
    }

    /// Places `l` here.
    pub fn place(&mut self, l: Label) {
        let to = self.prog.len() as u16;
        for &at in &l.from {
            if let Instr::Br { c, .. } = self.prog[at] {
                self.prog[at] = Instr::Br { c, to };
            }
        }
        self.worst = self.worst.max(l.worst);
    }

    /// `body` `count` times (≥ 1), with a 1-limb counter.
    pub fn repeat(&mut self, count: u16, body: impl Fn(&mut Asm)) {
        assert!(count >= 1);
        let c = self.alloc(1);
        self.emit(Instr::Ldi { d: c.at, imm: count });
        let top = self.prog.len() as u16;
        let before = self.worst;
        body(self);
        self.emit(Instr::Sub { d: c.at, a: c.at, na: 1, b: self.one.at, nb: 1, n: 1 });
        self.emit(Instr::Br { c: Cond::NotZero, to: top });
        if let (Some(b), Some(w)) = (before, self.worst) {
            self.worst = Some(b + (w - b) * count as u64);
        }
        self.top = c.at as usize;
    }

    // ---- moves and arithmetic ----

    pub fn ldi(&mut self, d: V, v: i128) {
        for i in 0..d.n {
            self.emit(Instr::Ldi { d: d.at + i, imm: (v >> (16 * i as u32).min(127)) as u16 });
        }
    }

    /// A constant of the limbs it needs (one more than its bits).
    pub fn konst(&mut self, v: i128) -> V {
        let bits = 129 - if v < 0 { (!v).leading_zeros() } else { v.leading_zeros() };
        let d = self.alloc(bits.div_ceil(16) as u8);
        self.ldi(d, v);
        d
    }

    pub fn add(&mut self, d: V, a: V, b: V) {
        self.emit(Instr::Add { d: d.at, a: a.at, na: a.n, b: b.at, nb: b.n, n: d.n });
    }

    pub fn sub(&mut self, d: V, a: V, b: V) {
        self.emit(Instr::Sub { d: d.at, a: a.at, na: a.n, b: b.at, nb: b.n, n: d.n });
    }

    pub fn or(&mut self, d: V, a: V, b: V) {
        self.emit(Instr::Or { d: d.at, a: a.at, na: a.n, b: b.at, nb: b.n, n: d.n });
    }

    pub fn and(&mut self, d: V, a: V, b: V) {
        self.emit(Instr::And { d: d.at, a: a.at, na: a.n, b: b.at, nb: b.n, n: d.n });
    }

    /// `d = R[port]`, sign-extended to d's limbs.
    pub fn input(&mut self, d: V, port: u8) {
        self.emit(Instr::In { d: d.at, p: port, n: d.n });
    }

    /// `d` = input `port`, written into the register file before the
    /// machine starts (the RTL's loader; no instruction, no clock of the
    /// program). Sound only where no path from the start to `d`'s reads
    /// writes `d`'s registers: the estimator's sums, allocated on top of
    /// everything the path to them holds, on the path that writes nothing
    /// else above it (the seed's path writes them, and never reads them).
    pub fn preload(&mut self, d: V, port: u8) {
        self.preloads.push((port, d));
    }

    /// Output `port` = `a`.
    pub fn output(&mut self, port: u8, a: V) {
        self.emit(Instr::Out { p: port, a: a.at, n: a.n });
    }

    /// `d = a` (sign-extended or cut to d's limbs).
    pub fn mov(&mut self, d: V, a: V) {
        let z = self.zero;
        self.add(d, a, z);
    }

    pub fn tst(&mut self, a: V) {
        self.emit(Instr::Tst { a: a.at, na: a.n, n: a.n });
    }

    pub fn shr(&mut self, d: V, a: V, k: u32) {
        self.emit(Instr::Shr { d: d.at, a: a.at, na: a.n, n: d.n, k: k as u8 });
    }

    pub fn shl(&mut self, d: V, a: V, k: u32) {
        assert!(k == 0 || d.at != a.at, "ucode: a left shift in place");
        self.emit(Instr::Shl { d: d.at, a: a.at, na: a.n, n: d.n, k: k as u8 });
    }

    /// `d = round_shr(a, s)`: `(a + 2^(s−1)) >> s`.
    pub fn round_shr(&mut self, d: V, a: V, s: u32) {
        if s == 0 {
            self.mov(d, a);
            return;
        }
        let l = self.l;
        self.scope(|m| {
            let t = m.alloc(l);
            m.emit(Instr::Addb { d: t.at, a: a.at, na: a.n, n: t.n, k: (s - 1) as u8 });
            m.shr(d, t, s);
        });
    }

    /// `d = round_shift(a, s)` (a left shift for `s < 0`).
    pub fn round_shift(&mut self, d: V, a: V, s: i32) {
        if s >= 0 {
            self.round_shr(d, a, s as u32)
        } else {
            self.shl(d, a, (-s) as u32)
        }
    }

    /// `d = round_shr(a, R[s])` for a shift held in a register (0..=127).
    pub fn round_shrv(&mut self, d: V, a: V, s: V) {
        let l = self.l;
        self.scope(|m| {
            let t = m.alloc(l);
            let mut zero = m.label();
            let mut end = m.label();
            m.tst(s);
            m.br(Cond::Zero, &mut zero);
            // 2^(s−1) = (1 << s) >> 1, then the add and the shift.
            let p = m.alloc(l);
            let one = m.one;
            m.emit(Instr::Shlv { d: p.at, a: one.at, na: 1, n: l, b: s.at });
            m.shr(t, p, 1);
            m.add(t, a, t);
            m.emit(Instr::Shrv { d: d.at, a: t.at, na: t.n, n: d.n, b: s.at });
            m.br(Cond::Always, &mut end);
            m.place(zero);
            m.mov(d, a);
            m.place(end);
        });
    }

    /// `d = sat_s(a, bits)`.
    pub fn sat_s(&mut self, d: V, a: V, bits: u32) {
        self.emit(Instr::Sat { d: d.at, n: d.n, a: a.at, na: a.n, w: bits as u8, signed: true });
    }

    /// `d = sat_u(a, bits)` (negative to 0).
    pub fn sat_u(&mut self, d: V, a: V, bits: u32) {
        self.emit(Instr::Sat { d: d.at, n: d.n, a: a.at, na: a.n, w: bits as u8, signed: false });
    }

    /// `d = |a|`; `sg` (1 limb) toggled when `a < 0`.
    pub fn abs_into(&mut self, d: V, a: V, sg: Option<V>) {
        let mut pos = self.label();
        self.mov(d, a);
        self.br(Cond::NotNeg, &mut pos);
        let z = self.zero;
        self.sub(d, z, a);
        if let Some(s) = sg {
            let one = self.one;
            self.sub(s, one, s);
        }
        self.place(pos);
    }

    /// `d = a · b`, signed, `a` of `la` limbs and `b` of `lb` (their
    /// magnitudes below 2^(16·limbs − 1)); the product is written in
    /// `la + lb` limbs and sign-extended to `d`'s.
    /// A destination narrower than that is recorded in [`Asm::short`] (the
    /// program is then written again with wider values).
    pub fn mul(&mut self, d: V, a: V, la: u8, b: V, lb: u8) {
        let n = la + lb;
        self.short = self.short.max(n.saturating_sub(d.n));
        self.emit(Instr::Mul { d: d.at, n, a: a.at, na: a.n.min(la), b: b.at, nb: b.n.min(lb) });
        if d.n > n {
            self.emit(Instr::Ext { d: d.at, na: n, n: d.n });
        }
    }

    /// `q = div_round_u(num, den, k).q` (all ones on a failure); jumps to
    /// `fail` on a failure when given.
    pub fn div_round_u(&mut self, q: V, num: V, den: V, k: u32, fail: Option<&mut Label>) {
        self.divr(q, num, den, k, false, fail);
    }

    /// `q = div_round_s(num, den, k).0`: the magnitude rounded, the sign
    /// restored; jumps to `fail` on a failure when given.
    pub fn div_round_s(&mut self, q: V, num: V, den: V, k: u32, fail: Option<&mut Label>) {
        self.divr(q, num, den, k, true, fail);
    }

    fn divr(&mut self, q: V, num: V, den: V, k: u32, signed: bool, fail: Option<&mut Label>) {
        self.emit(Instr::Divr { d: q.at, n: q.n, a: num.at, na: num.n, b: den.at, nb: den.n, k: k as u8, signed });
        if let Some(l) = fail {
            self.br(Cond::Fail, l);
        }
    }

    /// `d = isqrt(x, k)`.
    pub fn isqrt(&mut self, d: V, x: V, k: u32) {
        self.emit(Instr::Sqrt { d: d.at, n: d.n, a: x.at, na: x.n, k: k as u8 });
    }

    /// Jumps to `l` when `a ≤ b` (signed; `n` limbs hold the difference).
    pub fn br_le(&mut self, a: V, b: V, n: u8, l: &mut Label) {
        self.scope(|m| {
            let t = m.alloc(n);
            m.sub(t, a, b);
            m.br(Cond::Le, l);
        });
    }
}
