//! Sector registers and the window accumulators.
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

use crate::geometry::{pair_terms, triple_terms, Point};

/// The anchors of a new sample: the registers of the next two sectors.
pub type Anchors<T> = (Option<(T, T)>, Option<(T, T)>);

/// Most anchor slots per sector.
pub const MAX_SLOTS: usize = 8;

/// Recent usable samples of each sector, generic over the number type
/// (f64 here, integers in the fixed-point model): `2^slots_log2` slots a
/// sector, so that the triples of one quarter cycle do not all share the
/// same two anchors (the anchor noise dominates a window's estimate; four
/// slots halve it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectorRegs<T> {
    regs: [[Option<(T, T)>; MAX_SLOTS]; 4],
    lfsr: u16,
    mask: u16,
    slot_mask: u16,
    slot: usize,
}

impl<T: Copy> SectorRegs<T> {
    /// Empty registers; a sample replaces a valid register only when the
    /// low `decimation_log2` bits of the LFSR are all zero.
    pub fn new(decimation_log2: u32, slots_log2: u32) -> Self {
        SectorRegs {
            regs: [[None; MAX_SLOTS]; 4],
            lfsr: LFSR_SEED,
            mask: ((1u32 << decimation_log2) - 1) as u16,
            slot_mask: ((1u32 << slots_log2) - 1) as u16,
            slot: 0,
        }
    }

    /// Empties every register (the LFSR runs on): an acquisition swap, after
    /// which the stored samples belong to a plane no longer in force.
    pub fn clear(&mut self) {
        self.regs = [[None; MAX_SLOTS]; 4];
    }

    /// Steps the LFSR for a new sample and picks its slot: bits 8 and up of
    /// the new LFSR state.
    #[inline]
    pub fn next_slot(&mut self) {
        self.lfsr = lfsr_step(self.lfsr);
        self.slot = ((self.lfsr >> 8) & self.slot_mask) as usize;
    }

    /// The slot the last [`Self::next_slot`] picked (0 before the first).
    pub fn slot(&self) -> usize {
        self.slot
    }

    /// The anchors of the new sample in sector `s`: its slot of sectors
    /// `s+1` and `s+2` (mod 4).
    #[inline]
    pub fn anchors(&self, s: u8) -> Anchors<T> {
        let s = s as usize;
        (self.regs[(s + 1) % 4][self.slot], self.regs[(s + 2) % 4][self.slot])
    }

    /// Maps every stored point (the anchor move at a swap: the f64
    /// calibrator adds, the fixed-point one adds modulo the point width).
    pub fn map_all(&mut self, f: impl Fn((T, T)) -> (T, T)) {
        for r in self.regs.iter_mut().flatten().flatten() {
            *r = f(*r);
        }
    }

    /// Stores `p` in its slot of sector `s` if that register is empty or the
    /// LFSR's low bits are zero.
    #[inline]
    pub fn store(&mut self, s: u8, p: (T, T)) {
        let r = &mut self.regs[s as usize][self.slot];
        if r.is_none() || self.lfsr & self.mask == 0 {
            *r = Some(p);
        }
    }
}

/// Reset value of the anchor LFSR.
pub const LFSR_SEED: u16 = 0xACE1;

/// One step of the 16-bit Galois LFSR x^16 + x^14 + x^13 + x^11 + 1
/// (taps 0xB400, period 65535).
#[inline]
pub fn lfsr_step(x: u16) -> u16 {
    (x >> 1) ^ (0u16.wrapping_sub(x & 1) & 0xB400)
}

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
