//! The anchor registers: recent usable samples of each sector, which a new
//! sample forms its triples and pairs with (the sums they feed are
//! `online::accumulate` and `fxp::accumulate`).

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
