//! The window accumulators (the sector registers they read are
//! [`crate::control::anchors`]).
//!
//! The estimator keeps, for each of the four sectors, the latest usable
//! compensated sample seen there (a valid bit and two values: eight
//! registers). When a usable sample arrives in sector `s`:
//!
//! 1. **Triple**: if sectors `s+1` and `s+2` (mod 4) hold samples, the
//!    triple (new, reg[s+1], reg[s+2]) adds its eq. (3)/(4) terms
//!    area-weighted: `Σ sign(den)·num1`, `Σ sign(den)·num2`, `Σ |den|`.
//!    The window's residual centre is then `Σ sign(den)·num / Σ |den|`, the
//!    mean of the per-triple circumcentres weighted by their triangle's area,
//!    so near-collinear triples (which blow up a mean of quotients) weigh
//!    nothing, and one division per window replaces one per triple.
//! 2. **Pair**: if sector `s+1` holds a sample, the pair (new, reg[s+1])
//!    adds its eq. (7)/(8) terms the same way: `Σ sign(den7)·num`,
//!    `Σ |den7|`, `Σ sign(den8)·num`, `Σ |den8|`. Neighbouring sectors put one
//!    point with |y| < |x| and one with |y| > |x|, which keeps the
//!    denominators away from zero except near the sector boundaries, where
//!    the weight goes to zero with them.
//! 3. reg[s] ← new sample.
//!
//! The registers survive window boundaries and factor swaps (a sample
//! stored under the previous factors may pair with one under the new; the
//! mismatch is of the order of the last factor change, which vanishes as the
//! factors settle). The sums are cleared at every window boundary.

use crate::control::anchors::SectorRegs;
use crate::geometry::{pair_terms, triple_terms, Point};

/// The sums of one window.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sums {
    /// Σ sign(den)·num1, Σ sign(den)·num2, Σ |den| of the triples, V³, V³, V².
    pub tri_num1: f64,
    pub tri_num2: f64,
    pub tri_den: f64,
    /// Σ sign(den7)·num, Σ |den7|, Σ sign(den8)·num, Σ |den8| of the pairs, V⁴ and V².
    pub pair_num7: f64,
    pub pair_den7: f64,
    pub pair_num8: f64,
    pub pair_den8: f64,
    pub triples: u32,
    pub pairs: u32,
}

#[inline]
fn signed(num: f64, den: f64) -> f64 {
    if den < 0.0 {
        -num
    } else {
        num
    }
}

/// Adds the terms of the usable sample `p` in sector `s` to `sums`, then
/// stores it (steps 1–3 of the module doc).
#[inline]
pub fn accumulate(regs: &mut SectorRegs<f64>, s: u8, p: Point, sums: &mut Sums) {
    regs.next_slot();
    let (next, after) = regs.anchors(s);
    if let (Some(b), Some(c)) = (next, after) {
        let (n1, n2, den) = triple_terms(p, b, c);
        sums.tri_num1 += signed(n1, den);
        sums.tri_num2 += signed(n2, den);
        sums.tri_den += den.abs();
        sums.triples += 1;
    }
    if let Some(b) = next {
        let (num, d7, d8) = pair_terms(p, b);
        sums.pair_num7 += signed(num, d7);
        sums.pair_den7 += d7.abs();
        sums.pair_num8 += signed(num, d8);
        sums.pair_den8 += d8.abs();
        sums.pairs += 1;
    }
    regs.store(s, p);
}
