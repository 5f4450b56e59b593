//! Deviation and noise levels on integers ([`crate::control::gears`] defines
//! them): the largest `n` in `1..=31` whose test passes, else 0; each test
//! is monotone in `n`, so the RTL may search in any order.
//!
//! * deviation of `(o1, o2, A1², A2²)` from `(o1', o2', A1²', A2²')` against
//!   `R` (the registers' formats): for both offsets
//!   `(o − o')² ≤ (R·2^(2·OF)) >> (RF + 2n)` and for both squared
//!   amplitudes `|a − a'|·2^n ≤ 2R`;
//! * noise of a window (sum `S`, count `c`, the window's `R`):
//!   `S ≤ (c·R·2^(2 + 2·CF)) >> (n + RF)`; no count reads as level 31.

use super::config::PipelineConfig;
use crate::control::gears::MAX_LEVEL;

fn level(ok: impl Fn(u32) -> bool) -> u32 {
    (1..=MAX_LEVEL).take_while(|&n| ok(n)).last().unwrap_or(0)
}

/// The deviation level of `e` from `w` (o1, o2, A1², A2²) against `r`.
pub fn deviation_level(e: &[i128; 4], w: &[i128; 4], r: u64, cfg: &PipelineConfig) -> u32 {
    let (of, rf) = (cfg.offset_frac_bits, cfg.r_frac_bits);
    let lim = (r as i128) << (2 * of);
    let d2 = [(e[0] - w[0]).pow(2), (e[1] - w[1]).pow(2)];
    let da = [(e[2] - w[2]).abs(), (e[3] - w[3]).abs()];
    level(|n| {
        let l = lim >> (rf + 2 * n);
        d2.iter().all(|&d| d <= l) && da.iter().all(|&d| d << n <= 2 * r as i128)
    })
}

/// The level of one offset's deviation `e` (the offset half of
/// [`deviation_level`]).
pub fn offset_level(e: i128, r: u64, cfg: &PipelineConfig) -> u32 {
    let lim = (r as i128) << (2 * cfg.offset_frac_bits);
    let d2 = e * e;
    level(|n| d2 <= lim >> (cfg.r_frac_bits + 2 * n))
}

/// The noise level of a window against the window's `r`.
pub fn noise_level(sum: u128, count: u64, r: u64, cfg: &PipelineConfig) -> u32 {
    if count == 0 {
        return MAX_LEVEL;
    }
    let rhs = (count as u128 * r as u128) << (2 + 2 * cfg.comp_frac_bits);
    level(|n| sum <= rhs >> (n + cfg.r_frac_bits))
}
