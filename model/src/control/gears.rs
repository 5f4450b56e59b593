//! The rules of the gears, on deviation levels: shared by the f64 solver
//! and the fixed-point solver (and followed by the RTL's), so that both
//! decide the same way from the same levels.
//!
//! A *deviation level* says how close an estimate lies to a set of factors
//! as a power of two: level `n` means every offset is within `2^−n·√R` and
//! every squared amplitude within `2^−n·2R` of the factors (`R` = mean(R)
//! of the factors compared with), an angle error of about `2^−n` rad
//! electrical; it is the largest such `n` in `0..=31` (0 also for anything
//! farther). Each window's `dev` is the level of its estimate against the
//! factors `W` the window was compensated with: how far the window's own
//! plane was off. The noise meter ([`crate::control::noise`]) gives the window's
//! noise level on the same scale.
//!
//! Per solved window, in this order:
//!
//! 1. gear `Seed` → the estimate is taken whole, next gear `Refine`;
//! 2. gear `Refine`: the estimate is taken whole and the gear stays while
//!    `dev < refine_tol_log2` (still far) and `dev` is at least two levels
//!    above the level of the estimate in force (the iteration still
//!    contracts, by 4× or more); otherwise the window is a tracking window
//!    (step 4): the iteration has reached the estimator's noise, and taking
//!    noisy estimates whole would pass that noise to the factors;
//! 3. gear `Track` with `dev < reacquire_tol_log2` → no update, next gear
//!    `Seed` (the sensor changed: re-acquisition);
//! 4. tracking: smoothing by `2^−shift` with `shift = min(smoothing_shift,
//!    bit_len(tracked + 1))` (1/2, 1/4, 1/4, 1/8, … after an acquisition:
//!    about the running mean of the estimates so far, until the full
//!    smoothing) and the drift loop;
//! 5. CONVERGED from the swap on when tracking and the running mean of the
//!    `dev` levels since the acquisition, `m ← m + ⌊(8·dev − m)/2^k⌋` in
//!    eighths of a level with `k = min(smoothing_shift, bit_len(tracked))`
//!    (whole, 1/2, 1/4, 1/4, 1/8, …), reaches `8·min(conv_tol_log2,
//!    noise level)`: the planes of the windows since the acquisition agreed
//!    with their estimates within `2^−conv_tol_log2`, or within the
//!    samples' own noise when that is larger (a noisy signal cannot be
//!    judged more finely, and its oracle error is larger in proportion).

use crate::control::sequencer::Gear;

/// Largest deviation level.
pub const MAX_LEVEL: u32 = 31;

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
        Gear::Refine if dev < p.refine_tol_log2 && dev > level_in_force + 1 => Use::Whole,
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

/// Rule 5: the smoothing of the running mean of the deviations after
/// `tracked` earlier tracking updates: whole at the first, then 1/2, 1/4,
/// 1/4, 1/8, … up to `2^−smoothing_shift` (the running mean of all
/// deviations since the acquisition, then an exponential mean).
pub fn mean_shift(smoothing_shift: u32, tracked: u32) -> u32 {
    smoothing_shift.min(32 - tracked.leading_zeros())
}

/// Rule 5: the running mean of the deviation levels (eighths of a level)
/// after a tracking window of level `dev`: `m ← m + ⌊(8·dev − m) / 2^k⌋`
/// with `k` from [`mean_shift`].
pub fn mean_level(prev: u32, dev: u32, smoothing_shift: u32, tracked: u32) -> u32 {
    let d = 8 * dev as i32 - prev as i32;
    (prev as i32 + (d >> mean_shift(smoothing_shift, tracked))) as u32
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
    fn running_mean_starts_whole() {
        let s: Vec<u32> = (0..9).map(|n| mean_shift(3, n)).collect();
        assert_eq!(s, vec![0, 1, 2, 2, 3, 3, 3, 3, 3]);
    }
}
