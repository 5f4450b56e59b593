//! The bit-serial square root: restoring digit-by-digit, one result bit per
//! step.
//!
//! `isqrt(x, rbits)` gives `floor(sqrt(x))` for `x < 4^rbits` in `rbits`
//! steps:
//!
//! ```text
//! rem ← 0, root ← 0
//! for i = rbits−1 … 0:
//!     rem   ← 4·rem + bits 2i+1..2i of x
//!     trial ← 4·root + 1
//!     root  ← 2·root + (rem ≥ trial)
//!     if rem ≥ trial: rem ← rem − trial
//! ```
//!
//! Rounding: floor (truncation). A value with `2F` fractional bits has a
//! root with `F` fractional bits.

/// `floor(sqrt(x))`, `x < 4^rbits`, `rbits` in 1..=63; higher bits of `x`
/// are ignored (the caller sizes `rbits` from the format).
///
/// ```
/// use amrcomp_model::fxp::sqrt::isqrt;
/// assert_eq!(isqrt(99, 4), 9);
/// assert_eq!(isqrt(100, 4), 10);
/// ```
pub fn isqrt(x: u128, rbits: u32) -> u128 {
    let mut rem = 0u128;
    let mut root = 0u128;
    for i in (0..rbits).rev() {
        rem = (rem << 2) | ((x >> (2 * i)) & 3);
        let trial = (root << 2) | 1;
        root <<= 1;
        if rem >= trial {
            rem -= trial;
            root |= 1;
        }
    }
    root
}
