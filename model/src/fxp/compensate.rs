//! Offset subtraction and gain multiplication, bit-true.
//!
//! Formats (defaults in parentheses): input `x` signed `adc_bits` LSB (16);
//! offset `o` signed LSB·2^−OF (24 bits, OF = 8); gain `g` unsigned
//! 2.GF (22 bits, GF = 20); output `xca` signed LSB·2^−CF (21 bits, CF = 4).

use super::arith::round_sat_shr;
use super::config::Formats;

/// `offset_sub`: `xc = x·2^OF − o`, exact (no rounding, cannot overflow
/// `Formats::xc` bits).
#[inline]
pub fn offset_sub(x: i64, o: i64, of: u32) -> i64 {
    (x << of) - o
}

/// `gain_mul`: `xca = sat(round_shr(xc·g, OF + GF − CF))` to `Formats::comp`
/// bits: the full product first, then one rounding (half up), then
/// saturation.
#[inline]
pub fn gain_mul(xc: i64, g: u64, shift: u32, f: &Formats) -> i64 {
    round_sat_shr(xc as i128 * g as i128, shift, f.comp) as i64
}
