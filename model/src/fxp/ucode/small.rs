//! One-limb helpers of the program: minimum, maximum, counts of the
//! thresholds a value reaches (a level scan's form: each test is monotone,
//! so the count of passing tests is the largest passing index).

use super::asm::{Asm, Label, V};
use super::machine::Cond;

/// `d = min(a, b)` (1 limb each).
pub fn min1(m: &mut Asm, d: V, a: V, b: V) {
    let (mut take_b, mut end) = (m.label(), m.label());
    m.scope(|m| {
        let t = m.alloc(1);
        m.sub(t, a, b);
    });
    m.br(Cond::Gt, &mut take_b);
    m.mov(d, a);
    m.br(Cond::Always, &mut end);
    m.place(take_b);
    m.mov(d, b);
    m.place(end);
}

/// `d = max(a, b)` (1 limb each).
pub fn max1(m: &mut Asm, d: V, a: V, b: V) {
    let (mut take_b, mut end) = (m.label(), m.label());
    m.scope(|m| {
        let t = m.alloc(1);
        m.sub(t, a, b);
    });
    m.br(Cond::Neg, &mut take_b);
    m.mov(d, a);
    m.br(Cond::Always, &mut end);
    m.place(take_b);
    m.mov(d, b);
    m.place(end);
}

/// A 1-limb constant.
pub fn k1(m: &mut Asm, v: i64) -> V {
    let d = m.alloc(1);
    m.ldi(d, v as i128);
    d
}

/// `d = a + v` (1 limb), `v` a small constant.
pub fn addk(m: &mut Asm, d: V, a: V, v: i64) {
    m.scope(|m| {
        let c = k1(m, v);
        m.add(d, a, c);
    });
}

/// `d = bit_len(x)` for `0 ≤ x < 2^bits`: the count of `j` in `0..bits`
/// with `x ≥ 2^j`.
pub fn bit_len(m: &mut Asm, d: V, x: V, bits: u16) {
    let z = m.zero;
    m.mov(d, z);
    m.scope(|m| {
        let c = m.alloc(x.n + 1);
        let one = m.one;
        m.mov(c, one);
        m.repeat(bits, |m| {
            let mut no = m.label();
            m.scope(|m| {
                let t = m.alloc(c.n);
                m.sub(t, x, c);
            });
            m.br(Cond::Neg, &mut no);
            let one = m.one;
            m.add(d, d, one);
            m.place(no);
            m.add(c, c, c);
        });
    });
}

/// Reads the one-limb input `port` and jumps to `l` when `c` holds of it
/// (the program's flags: FRESH, SWAP_NOW).
pub fn br_input(m: &mut Asm, port: u8, c: Cond, l: &mut Label) {
    m.scope(|m| {
        let v = m.alloc(1);
        m.input(v, port);
        m.tst(v);
        m.br(c, l);
    });
}
