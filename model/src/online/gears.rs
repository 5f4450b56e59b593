//! The rules of the gears, on deviation levels: shared by the f64 solver
//! and the fixed-point solver (and followed by the RTL's), so that both
//! decide the same way from the same levels.
//!
//! A *deviation level* is how close an estimate lies to a set of factors,
//! as a power of two: level `n` means every offset is within `2^−n·√R` and
//! every squared amplitude within `2^−n·2R` of the factors (`R` = mean(R)
//! of the factors compared with), an angle error of about `2^−(n+1)` rad;
//! it is the largest such `n` in `0..=31` (0 also for anything farther).
//! Each window gives two levels:
//!
//! * `dev`: the estimate against the factors `W` the window was
//!   compensated with (how far the window's own plane was off);
//! * `scatter`: the estimate against the previous estimate (how much
//!   successive estimates differ: the estimator's noise on this signal,
//!   plus the drift of one window).
//!
//! From the levels, per solved window, in this order:
//!
//! 1. gear `Seed` → the estimate is taken whole, next gear `Refine`;
//! 2. gear `Refine` with `dev ≥ refine_tol_log2` (already close) or
//!    `dev ≤` the level of the estimate in force (the iteration no longer
//!    halves the deviation: it has reached the estimator's noise) → the
//!    window is treated as a tracking window (step 4); otherwise the
//!    estimate is taken whole and the gear stays `Refine`;
//! 3. gear `Track` with `dev < reacquire_tol_log2` → no update, next gear
//!    `Seed` (the sensor changed: re-acquisition);
//! 4. tracking: smoothing by `2^−shift` with `shift = min(smoothing_shift,
//!    bit_len(tracked + 1))` (1/2, 1/4, 1/4, 1/8, … after an acquisition:
//!    about the running mean of the estimates so far, until the full
//!    smoothing), the drift loop, and the smoothed scatter
//!    `ŝ ← ŝ + ⌊(4·scatter − ŝ) / 4⌋` (quarter levels; 124 after an
//!    acquisition, i.e. no scatter seen);
//! 5. CONVERGED from the swap on when tracking and
//!    `dev ≥ min(conv_tol_log2, ⌊ŝ/4⌋ − 1)`, one level less while CONVERGED
//!    is already set: the window's plane agrees with its estimate within
//!    the tolerance, or within twice the scatter of successive estimates
//!    when the signal is noisy (so the flag is as strict as the signal
//!    allows, and does not flicker on noise).

use super::sequencer::Gear;

/// Largest deviation level.
pub const MAX_LEVEL: u32 = 31;
/// The smoothed scatter after an acquisition: no scatter seen.
pub const SCATTER_RESET: u32 = 4 * MAX_LEVEL;

/// What a solved window does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Use {
    /// The estimate becomes the factors.
    Whole,
    /// The factors follow the estimate through the tracking loop.
    Track,
    /// No update: re-acquisition starts.
    Reacquire,
}

/// The thresholds of the rules.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GearParams {
    pub refine_tol_log2: u32,
    pub reacquire_tol_log2: u32,
    pub conv_tol_log2: u32,
    pub smoothing_shift: u32,
}

/// Rules 1–3: how a window solved in `gear` with level `dev` is used, given
/// the level of the estimate in force.
pub fn use_of(gear: Gear, dev: u32, level_in_force: u32, p: &GearParams) -> Use {
    match gear {
        Gear::Seed => Use::Whole,
        Gear::Refine if dev < p.refine_tol_log2 && dev > level_in_force => Use::Whole,
        Gear::Refine => Use::Track,
        Gear::Track if dev < p.reacquire_tol_log2 => Use::Reacquire,
        Gear::Track => Use::Track,
    }
}

/// The gear after a window used as `u` in `gear`.
pub fn next_gear(gear: Gear, u: Use) -> Gear {
    match (gear, u) {
        (_, Use::Reacquire) => Gear::Seed,
        (_, Use::Track) => Gear::Track,
        (Gear::Seed | Gear::Refine, Use::Whole) => Gear::Refine,
        (Gear::Track, Use::Whole) => Gear::Track,
    }
}

/// Rule 4: the smoothing shift of a tracking update after `tracked` earlier
/// tracking updates.
pub fn tracking_shift(smoothing_shift: u32, tracked: u32) -> u32 {
    smoothing_shift.min(32 - (tracked + 1).leading_zeros())
}

/// Rule 4: the smoothed scatter after a tracking window of level `scatter`.
pub fn smoothed_scatter(prev: u32, scatter: u32) -> u32 {
    let d = 4 * scatter as i32 - prev as i32;
    (prev as i32 + (d >> 2)) as u32
}

/// Rule 5: CONVERGED from the swap of a window used as `u`.
pub fn converged(u: Use, dev: u32, scatter_q2: u32, conv_now: bool, p: &GearParams) -> bool {
    let need = p.conv_tol_log2.min((scatter_q2 / 4).saturating_sub(1));
    u == Use::Track && dev >= need.saturating_sub(conv_now as u32)
}

/// The level of a deviation `d` (≥ 0, relative as in the module doc).
pub fn level_of(d: f64) -> u32 {
    if d <= 0.0 {
        return MAX_LEVEL;
    }
    let n = (-d.log2()).floor();
    if n.is_nan() || n < 0.0 {
        0
    } else {
        (n as u32).min(MAX_LEVEL)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_are_floors_of_the_exponent() {
        assert_eq!(level_of(0.3), 1);
        assert_eq!(level_of(0.25), 2);
        assert_eq!(level_of(0.2499), 2);
        assert_eq!(level_of(2.0), 0);
        assert_eq!(level_of(0.0), MAX_LEVEL);
        assert_eq!(level_of(1e-30), MAX_LEVEL);
    }

    #[test]
    fn schedule_runs_from_a_half_to_the_full_smoothing() {
        let s: Vec<u32> = (0..9).map(|n| tracking_shift(3, n)).collect();
        assert_eq!(s, vec![1, 2, 2, 3, 3, 3, 3, 3, 3]);
    }

    #[test]
    fn scatter_moves_a_quarter_of_the_way() {
        assert_eq!(smoothed_scatter(SCATTER_RESET, 15), 124 - 16);
        assert_eq!(smoothed_scatter(40, 12), 42);
        assert_eq!(smoothed_scatter(40, 9), 39);
    }
}
