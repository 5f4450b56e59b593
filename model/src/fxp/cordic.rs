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
        let (x, y, mut z) = if x < 0 { (-x, -y, self.half_turn()) } else { (x, y, 0) };
        let (mut x, mut y) = (x << self.guard, y << self.guard);
        let a = &self.atan[..];
        // Branch-free form of step 3: m = 0 when y ≥ 0, −1 when y < 0, and
        // (v ^ m) − m is v or −v. Unrolled so that every shift count is a
        // constant (the table length is at most 32).
        macro_rules! step {
            ($($i:literal)*) => {$(
                if $i < a.len() {
                    let m = y >> 63;
                    let (dx, dy) = (y >> $i, x >> $i);
                    x = (x - m) + (dx ^ m);
                    y = (y + m) - (dy ^ m);
                    z = (z - m) + (a[$i] ^ m);
                }
            )*};
        }
        step!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31);
        let _ = (x, y);
        wrap_u(round_shr(z as i128, self.guard), self.angle_bits) as u32
    }
}
