//! The named rounding, truncation and saturation steps of the fixed-point
//! pipeline. Every step of the model is one of these, and each has a
//! Verilog twin of the same name (`hdl/rtl/`, next issue).
//!
//! Conventions: values are two's-complement integers held in `i128`
//! (wide enough for every word of every valid configuration); a *format*
//! is a bit width and a number of fractional bits. Shifts are arithmetic.

/// Round half up, then drop `s` fractional bits: `floor((x + 2^(s−1)) / 2^s)`.
/// Ties go towards +∞ (−2.5 → −2, 2.5 → 3). `s = 0` returns `x`.
///
/// ```
/// use amrcomp_model::fxp::arith::round_shr;
/// assert_eq!(round_shr(5, 1), 3);   // 2.5 → 3
/// assert_eq!(round_shr(-5, 1), -2); // −2.5 → −2
/// assert_eq!(round_shr(-6, 2), -1); // −1.5 → −1
/// ```
#[inline]
pub fn round_shr(x: i128, s: u32) -> i128 {
    if s == 0 {
        x
    } else {
        (x + (1i128 << (s - 1))) >> s
    }
}

/// Truncate: drop `s` fractional bits, `floor(x / 2^s)`.
#[inline]
pub fn trunc_shr(x: i128, s: u32) -> i128 {
    x >> s
}

/// Rescale by `2^−s` for a signed shift count: [`round_shr`] when `s > 0`,
/// an exact left shift when `s ≤ 0`.
#[inline]
pub fn round_shift(x: i128, s: i32) -> i128 {
    if s >= 0 {
        round_shr(x, s as u32)
    } else {
        x << (-s) as u32
    }
}

/// Largest value of a signed `bits`-bit word.
#[inline]
pub fn smax(bits: u32) -> i128 {
    (1i128 << (bits - 1)) - 1
}

/// Smallest value of a signed `bits`-bit word.
#[inline]
pub fn smin(bits: u32) -> i128 {
    -(1i128 << (bits - 1))
}

/// Largest value of an unsigned `bits`-bit word.
#[inline]
pub fn umax(bits: u32) -> i128 {
    (1i128 << bits) - 1
}

/// Saturate to a signed `bits`-bit word; the flag tells if it clipped.
#[inline]
pub fn sat_s(x: i128, bits: u32) -> (i128, bool) {
    if x > smax(bits) {
        (smax(bits), true)
    } else if x < smin(bits) {
        (smin(bits), true)
    } else {
        (x, false)
    }
}

/// Saturate to an unsigned `bits`-bit word (negative values to 0).
#[inline]
pub fn sat_u(x: i128, bits: u32) -> (i128, bool) {
    if x > umax(bits) {
        (umax(bits), true)
    } else if x < 0 {
        (0, true)
    } else {
        (x, false)
    }
}

/// [`round_sat_shr`] on 64-bit words, its shift and width fixed
/// beforehand (a hot loop's constants): `((x + 2^(s−1)) >> s)` clamped to
/// the signed `bits`-bit range, the same value as `round_sat_shr(x, s,
/// bits)` for |x| < 2^62 (the sum cannot overflow; `s = 0` adds 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RoundSat64 {
    s: u32,
    half: i64,
    lo: i64,
    hi: i64,
}

impl RoundSat64 {
    /// The step for shift `s` and width `bits`, if both suit 64-bit words
    /// (s ≤ 62, 1 ≤ bits ≤ 63).
    pub fn new(s: u32, bits: u32) -> Option<RoundSat64> {
        (s <= 62 && (1..=63).contains(&bits)).then(|| RoundSat64 {
            s,
            half: if s == 0 { 0 } else { 1 << (s - 1) },
            lo: smin(bits) as i64,
            hi: smax(bits) as i64,
        })
    }

    /// `round_sat_shr(x, s, bits)` for |x| < 2^62.
    #[inline]
    pub fn apply(&self, x: i64) -> i64 {
        ((x + self.half) >> self.s).clamp(self.lo, self.hi)
    }
}

/// Round first, then saturate: `sat_s(round_shr(x, s), bits)`.
#[inline]
pub fn round_sat_shr(x: i128, s: u32, bits: u32) -> i128 {
    sat_s(round_shr(x, s), bits).0
}

/// Wrap to an unsigned `bits`-bit word (modulo `2^bits`), as the angle
/// register does.
#[inline]
pub fn wrap_u(x: i128, bits: u32) -> i128 {
    x & umax(bits)
}

/// Wrap to a signed `bits`-bit word (modulo `2^bits`, two's complement).
#[inline]
pub fn wrap_s(x: i128, bits: u32) -> i128 {
    (x << (128 - bits)) >> (128 - bits)
}

/// Number of bits of the unsigned value `n` (`0` for 0): `ceil(log2(n+1))`.
#[inline]
pub fn bit_len(n: u128) -> u32 {
    128 - n.leading_zeros()
}
