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
    /// The parts of B the machine holds in its own registers rather than
    /// reading them through a port: everything but the offsets, which the
    /// ramps move between solves (A1², A2², v1..v4, level, tracked, mean
    /// level, g1, g2, the detectors). An update writes them there at its
    /// end, and the swap after it puts the same values in force, so they
    /// are B at the next solve
    /// ([`crate::fxp::ucode::program::Program::held`]).
    pub const HELD: [u8; 17] = [
        B + 2,
        B + 3,
        B + 4,
        B + 5,
        B + 6,
        B + 7,
        B + 8,
        B + 9,
        B + 10,
        B + 11,
        B + 12,
        BDET,
        BDET + 1,
        BDET + 2,
        BDET + 3,
        BDET + 4,
        BDET + 5,
    ];
    /// W's A1², A2², which the machine also holds: the held values where no
    /// swap came with this solve's tick, else the values before the last
    /// update (the previous registers, which an update copies from the
    /// held ones before it writes them;
    /// [`crate::fxp::ucode::program::Program::prev`]). W's t, t1 and
    /// mean(R) come through their ports (held as well, they overflowed the
    /// register file of the widest configuration).
    pub const W_HELD: [u8; 2] = [W + 4, W + 5];
    /// 1 until the first swap after a reset: the held registers are not yet
    /// B (a reset does not clear the register file), and the program loads
    /// the initial state's values into them first.
    pub const FRESH: u8 = 47;
    /// 1 when this solve's tick also swapped the last update in (W is then
    /// the state before it).
    pub const SWAP_NOW: u8 = 48;
    pub const COUNT: usize = 49;
}

/// Output ports (`Out`): what the factor registers take at the swap (the
/// rest of the new state stays in the held registers, [`inp::HELD`]).
pub mod out {
    /// 0 NO_COVERAGE, 1 SINGULAR, 2 an update, 3 no update (re-acquire).
    pub const KIND: u8 = 0;
    pub const NEXT: u8 = 1;
    pub const CONV: u8 = 2;
    /// o1, o2, g1, g2, t, t1, A1², A2², mean(R).
    pub const F: u8 = 3;
    /// The offsets' ramps (v1, v2; ports 14..24 are no longer written).
    pub const V: u8 = 12;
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
