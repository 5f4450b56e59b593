//! The sequential divider: radix-2 restoring division, one quotient bit per
//! step, as the solver's single shared divider computes it.
//!
//! `div_u(num, den, qbits)` computes `floor(num / den)` in `qbits` steps:
//!
//! ```text
//! rem ← num >> qbits                  (must be < den, else overflow)
//! for i = qbits−1 … 0:
//!     rem ← 2·rem + bit i of num
//!     q   ← 2·q + (rem ≥ den)
//!     if rem ≥ den: rem ← rem − den
//! ```
//!
//! The remainder never reaches `2·den`, so the datapath is one bit wider
//! than the divisor. Defined results: `den = 0` gives the all-ones quotient
//! with `by_zero`; a quotient that needs more than `qbits` bits gives the
//! all-ones quotient with `overflow`. [`div_round_u`] rounds half up by
//! dividing `2·num` with one more step and halving; [`div_round_s`] works
//! on the magnitude (sign-magnitude), so it rounds half away from zero.

/// A quotient and its flags.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DivOut {
    pub q: u128,
    pub overflow: bool,
    pub by_zero: bool,
}

impl DivOut {
    /// True if either flag is set.
    pub fn failed(&self) -> bool {
        self.overflow || self.by_zero
    }
}

fn all_ones(qbits: u32) -> u128 {
    if qbits >= 128 {
        u128::MAX
    } else {
        (1u128 << qbits) - 1
    }
}

/// `floor(num / den)` in `qbits` (1..=126) restoring steps.
///
/// ```
/// use amrcomp_model::fxp::divider::div_u;
/// assert_eq!(div_u(100, 7, 8).q, 14);
/// assert!(div_u(100, 0, 8).by_zero);
/// assert!(div_u(1 << 20, 1, 8).overflow);
/// ```
pub fn div_u(num: u128, den: u128, qbits: u32) -> DivOut {
    if den == 0 {
        return DivOut { q: all_ones(qbits), overflow: false, by_zero: true };
    }
    let mut rem = num >> qbits;
    if rem >= den {
        return DivOut { q: all_ones(qbits), overflow: true, by_zero: false };
    }
    let mut q = 0u128;
    for i in (0..qbits).rev() {
        rem = (rem << 1) | ((num >> i) & 1);
        q <<= 1;
        if rem >= den {
            rem -= den;
            q |= 1;
        }
    }
    DivOut { q, overflow: false, by_zero: false }
}

/// `num / den` rounded half up, in `qbits + 1` steps.
pub fn div_round_u(num: u128, den: u128, qbits: u32) -> DivOut {
    let d = div_u(num << 1, den, qbits + 1);
    if d.failed() {
        return DivOut { q: all_ones(qbits), ..d };
    }
    let q = (d.q + 1) >> 1;
    if q > all_ones(qbits) {
        DivOut { q: all_ones(qbits), overflow: true, by_zero: false }
    } else {
        DivOut { q, overflow: false, by_zero: false }
    }
}

/// Signed `num / den` (den > 0), magnitude rounded half up, sign restored:
/// round half away from zero. The quotient magnitude has `qbits` bits.
pub fn div_round_s(num: i128, den: u128, qbits: u32) -> (i128, DivOut) {
    let d = div_round_u(num.unsigned_abs(), den, qbits);
    let m = d.q as i128;
    (if num < 0 { -m } else { m }, d)
}
