//! The window accumulators of the fixed-point pipeline: the same triple
//! and pair terms as the f64 calibrator (`online::accumulate`),
//! exact on integers.
//!
//! Points `p` are signed `Formats::point`-bit words (|p| ≤ 2^(P−1)). Term
//! bounds, which set the widths in [`super::config::Formats`]:
//!
//! * `A = |b|² − |a|²`, `B`: |·| ≤ 2^(2P−1); `C … F`: |·| ≤ 2^P;
//! * `num1 = A·C − B·D`, `num2 = B·E − A·F`: |·| ≤ 2^(3P), so 3P + 1 bits;
//! * `den = 2(C·E − D·F)`: |·| ≤ 2^(2P+2), so 2P + 3 bits;
//! * pair `num = (x_b·y_a)² − (x_a·y_b)²`: |·| ≤ 2^(4P−4), 4P − 2 bits is
//!   ample; `den7 = y_a² − y_b²`, `den8 = x_b² − x_a²`: |·| ≤ 2^(2P−2), 2P bits.
//!
//! A window adds at most `window_len · max_window_ticks` terms of each
//! kind, so each accumulator gets `bit_len` of that count on top of its
//! term width: no input stream can overflow it (`tests/fxp_properties.rs`
//! drives whole windows of all-maximum and alternating codes through the
//! bound).

use std::ops::{Add, Mul, Sub};

use crate::control::anchors::SectorRegs;

/// The sums of one window (signed sums and unsigned magnitudes, i128).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FxSums {
    pub tri_num1: i128,
    pub tri_num2: i128,
    pub tri_den: i128,
    pub pair_num7: i128,
    pub pair_den7: i128,
    pub pair_num8: i128,
    pub pair_den8: i128,
}

impl FxSums {
    /// True when every sum lies within its accumulator width.
    pub fn fits(&self, f: &super::config::Formats) -> bool {
        use super::arith::{smax, smin};
        let ok = |v: i128, b: u32| v >= smin(b) && v <= smax(b);
        ok(self.tri_num1, f.acc_tri_num)
            && ok(self.tri_num2, f.acc_tri_num)
            && ok(self.tri_den, f.acc_tri_den)
            && ok(self.pair_num7, f.acc_pair_num)
            && ok(self.pair_num8, f.acc_pair_num)
            && ok(self.pair_den7, f.acc_pair_den)
            && ok(self.pair_den8, f.acc_pair_den)
    }
}

type P = (i64, i64);

/// `triple_terms` on integers: `(num1, num2, den)`, computed in `T`
/// (`i64` when `Formats::tri_num` ≤ 63 bits, else `i128`; the results are
/// the same, the narrow type is faster).
#[inline]
pub fn triple_terms<T>(a: P, b: P, c: P) -> (i128, i128, i128)
where
    T: Copy + From<i64> + Into<i128> + Add<Output = T> + Sub<Output = T> + Mul<Output = T>,
{
    let w = |v: i64| T::from(v);
    let sq = |p: P| w(p.0) * w(p.0) + w(p.1) * w(p.1);
    let ra = sq(a);
    let ta = sq(b) - ra;
    let tb = sq(c) - ra;
    let tc = w(c.1 - a.1);
    let td = w(b.1 - a.1);
    let te = w(b.0 - a.0);
    let tf = w(c.0 - a.0);
    let two = w(2);
    ((ta * tc - tb * td).into(), (tb * te - ta * tf).into(), (two * (tc * te - td * tf)).into())
}

/// `pair_terms` on integers: `(num, den7, den8)`. The products and
/// denominators (2P − 2 bits) always fit `i64` for a valid config; the
/// squares of the products are widened to `i128`.
#[inline]
pub fn pair_terms(a: P, b: P) -> (i128, i128, i128) {
    let p = b.0 * a.1;
    let q = a.0 * b.1;
    let num = p as i128 * p as i128 - q as i128 * q as i128;
    ((num), (a.1 * a.1 - b.1 * b.1) as i128, (b.0 * b.0 - a.0 * a.0) as i128)
}

#[inline]
fn signed(num: i128, den: i128) -> i128 {
    if den < 0 {
        -num
    } else {
        num
    }
}

/// Adds the terms of the usable point `p` in sector `s`, then stores it;
/// `narrow` selects the `i64` form of the triple terms.
#[inline]
pub fn accumulate(regs: &mut SectorRegs<i64>, s: u8, p: P, sums: &mut FxSums, narrow: bool) {
    regs.next_slot();
    let (next, after) = regs.anchors(s);
    if let (Some(b), Some(c)) = (next, after) {
        let (n1, n2, den) = if narrow { triple_terms::<i64>(p, b, c) } else { triple_terms::<i128>(p, b, c) };
        sums.tri_num1 += signed(n1, den);
        sums.tri_num2 += signed(n2, den);
        sums.tri_den += den.abs();
    }
    if let Some(b) = next {
        let (num, d7, d8) = pair_terms(p, b);
        sums.pair_num7 += signed(num, d7);
        sums.pair_den7 += d7.abs();
        sums.pair_num8 += signed(num, d8);
        sums.pair_den8 += d8.abs();
    }
    regs.store(s, p);
}
