//! The solver machine's ports: what the RTL's input multiplexer offers
//! (the window, W, B, the gear) and the output registers it writes, by
//! index, in the order of [`crate::fxp::solver::solve`]'s arguments and
//! results.

/// Input ports (`In`): each a signed value, sign-extended to the limbs read.
pub mod inp {
    /// 1 when the window covered a cycle.
    pub const COV: u8 = 0;
    /// The gear the window was solved in (0 Seed, 1 Refine, 2 Track).
    pub const GEAR: u8 = 1;
    /// Ticks the window spans.
    pub const TICKS: u8 = 2;
    /// The extremes' valid bits (x_max, y_max, x_min, y_min at bits 0..3).
    pub const EVLD: u8 = 3;
    /// The sums: N1, N2, den, num7, num8, den7, den8.
    pub const SUM: u8 = 4;
    /// The extremes: x_max's (x, y), y_max's, x_min's, y_min's.
    pub const EX: u8 = 11;
    /// The noise meter's sum and count.
    pub const NSUM: u8 = 19;
    pub const NCNT: u8 = 20;
    /// W: o1, o2, t, t1, A1², A2², mean(R).
    pub const W: u8 = 21;
    /// B: o1, o2, A1², A2², the four drift registers, level, tracked,
    /// mean level, g1, g2.
    pub const B: u8 = 28;
    /// B's detectors: (sign, run, k) of offset 1, then offset 2.
    pub const BDET: u8 = 41;
    pub const COUNT: usize = 47;
}

/// Output ports (`Out`).
pub mod out {
    /// 0 NO_COVERAGE, 1 SINGULAR, 2 an update, 3 no update (re-acquire).
    pub const KIND: u8 = 0;
    pub const NEXT: u8 = 1;
    pub const CONV: u8 = 2;
    /// o1, o2, g1, g2, t, t1, A1², A2², mean(R).
    pub const F: u8 = 3;
    /// The drift registers.
    pub const V: u8 = 12;
    pub const LVL: u8 = 16;
    pub const TRK: u8 = 17;
    pub const MLV: u8 = 18;
    /// The detectors: (sign, run, k) of offset 1, then offset 2.
    pub const DET: u8 = 19;
    /// The anchor move of each bridge (modulo 2^point).
    pub const DX: u8 = 25;
    pub const COUNT: usize = 27;
}

/// What a solve ended with.
pub mod kind {
    pub const NO_COVERAGE: i128 = 0;
    pub const SINGULAR: i128 = 1;
    pub const UPDATE: i128 = 2;
    pub const REACQUIRE: i128 = 3;
}
