//! CORDIC in vectoring mode: θ from (vout1ca, vout2ca) without a divider.
//!
//! Angles are fractions of one electrical turn: the output code has
//! `angle_bits` bits and `2^angle_bits` is one turn, i.e. 360° electrical =
//! 180° of the magnetic angle θ, so the code *is* θ in units of
//! `180° / 2^angle_bits`, wrapping modulo 180° as θ does.
//!
//! Steps (the RTL follows them):
//! 1. **Quadrant**: if `x < 0`, rotate by 180° (`x, y ← −x, −y`, `z ← ½ turn`),
//!    else `z ← 0`; the vector then lies in the right half plane, within the
//!    CORDIC's ±99.9° convergence range.
//! 2. **Scale**: `x, y ← x·2^g, y·2^g` (`g = cordic_guard_bits`), so that the
//!    shifted terms of late iterations keep bits.
//! 3. **Iterate** `i = 0 … n−1`: if `y ≥ 0`: `x ← x + (y >> i)`,
//!    `y ← y − (x >> i)`, `z ← z + atan_i`; else the opposite signs. `>>` is
//!    an arithmetic shift (floor). `atan_i = round(atan(2^−i) / 2π ·
//!    2^(angle_bits + g))`, generated from the config ([`CordicTable::new`]).
//! 4. **Output**: `θ = round_shr(z, g)` wrapped to `angle_bits` bits.
//!
//! Gain: the iterations scale the vector by `K = Π sqrt(1 + 2^−2i) ≈ 1.647`;
//! only the angle is used, so K is never compensated, but the x/y registers
//! carry two extra integer bits for it and for the quadrant flip. (0, 0)
//! gives `Σ atan_i` (about 100° electrical); the estimator never uses such a
//! sample (it is below the minimum amplitude).

use super::arith::{round_shr, wrap_u};

/// The angle table and widths of one configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct CordicTable {
    /// `atan(2^−i)` in units of `2^−(angle_bits + guard)` turns.
    pub atan: Vec<i64>,
    pub angle_bits: u32,
    pub guard: u32,
}

impl CordicTable {
    /// Generates the table: `round(atan(2^−i) / 2π · 2^(angle_bits + guard))`.
    pub fn new(iterations: u32, angle_bits: u32, guard: u32) -> Self {
        let scale = (2f64).powi((angle_bits + guard) as i32) / std::f64::consts::TAU;
        let atan = (0..iterations).map(|i| ((2f64).powi(-(i as i32)).atan() * scale).round() as i64).collect();
        CordicTable { atan, angle_bits, guard }
    }

    /// Half a turn in the z register's units.
    fn half_turn(&self) -> i64 {
        1i64 << (self.angle_bits + self.guard - 1)
    }

    /// θ code of the vector (x, y) (steps 1–4 of the module doc).
    #[inline]
    pub fn vector(&self, x: i64, y: i64) -> u32 {
        self.lanes::<i64, 1>([(x, y)])[0]
    }

    /// θ codes of N vectors, each exactly as [`CordicTable::vector`] gives
    /// it: the N iterations run in lockstep, so that the core overlaps the
    /// N dependency chains (each iteration waits for the sign of the last),
    /// and on 32-bit words where they provably fit, so that the compiler
    /// puts four lanes in one SIMD register (`FxCalibrator::step_block`
    /// uses N = 4).
    ///
    /// The 32-bit words hold every value when comp + guard ≤ 30 and
    /// angle_bits + guard ≤ 29: after the flip, |x|, |y| < 2^(comp−1+g),
    /// the iterations grow the vector by K < 1.6468 (and each floor shift
    /// by less than one unit a step), so every x, y (and every sum formed
    /// on the way) stays below 1.6468·√2·2^(comp−1+g) + 64 < 2^31; z stays
    /// within half a turn plus Σ atan_i < 2^(angle_bits+g+1). `comp` is
    /// the bits of the inputs, so the caller states it (`comp_bits`).
    #[inline]
    pub fn vector_lanes<const N: usize>(&self, v: [(i64, i64); N], comp_bits: u32) -> [u32; N] {
        if comp_bits + self.guard <= 30 && self.angle_bits + self.guard <= 29 {
            self.lanes::<i32, N>(v)
        } else {
            self.lanes::<i64, N>(v)
        }
    }

    #[inline]
    fn lanes<W: Word, const N: usize>(&self, v: [(i64, i64); N]) -> [u32; N] {
        let (mut x, mut y, mut z) = ([W::ZERO; N], [W::ZERO; N], [W::ZERO; N]);
        for (k, &(vx, vy)) in v.iter().enumerate() {
            let (vx, vy, vz) = if vx < 0 { (-vx, -vy, self.half_turn()) } else { (vx, vy, 0) };
            (x[k], y[k], z[k]) = (W::of(vx << self.guard), W::of(vy << self.guard), W::of(vz));
        }
        let a = &self.atan[..];
        // Branch-free form of step 3: m = 0 when y ≥ 0, −1 when y < 0, and
        // (v ^ m) − m is v or −v. Unrolled so that every shift count is a
        // constant (the table length is at most 32).
        macro_rules! step {
            ($($i:literal)*) => {$(
                if $i < a.len() {
                    let ai = W::of(a[$i]);
                    for k in 0..N {
                        let m = y[k] >> W::SIGN;
                        let (dx, dy) = (y[k] >> $i, x[k] >> $i);
                        x[k] = (x[k] - m) + (dx ^ m);
                        y[k] = (y[k] + m) - (dy ^ m);
                        z[k] = (z[k] - m) + (ai ^ m);
                    }
                }
            )*};
        }
        step!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31);
        let _ = (x, y);
        z.map(|z| wrap_u(round_shr(i128::from(z.wide()), self.guard), self.angle_bits) as u32)
    }
}

/// A CORDIC register word: i64, or i32 where the values fit.
trait Word:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::BitXor<Output = Self>
    + std::ops::Shr<u32, Output = Self>
{
    const ZERO: Self;
    /// Shift that leaves the sign in every bit.
    const SIGN: u32;
    /// The word of a value that fits it.
    fn of(v: i64) -> Self;
    fn wide(self) -> i64;
}

impl Word for i64 {
    const ZERO: i64 = 0;
    const SIGN: u32 = 63;
    #[inline]
    fn of(v: i64) -> i64 {
        v
    }
    #[inline]
    fn wide(self) -> i64 {
        self
    }
}

impl Word for i32 {
    const ZERO: i32 = 0;
    const SIGN: u32 = 31;
    #[inline]
    fn of(v: i64) -> i32 {
        v as i32
    }
    #[inline]
    fn wide(self) -> i64 {
        i64::from(self)
    }
}
