//! The tracking loop's rules for the offsets: shared by the f64 solver and
//! the fixed-point solver (and followed by the RTL's), like
//! [`crate::control::gears`].
//!
//! A linear offset drift is followed by a per-tick *ramp* `r`: at every tick
//! (after a swap, if any) each offset moves by its `r`, so the factors in
//! force slide with the drift between windows instead of stepping at each
//! swap. The solver learns `r` from the windows, in one of two modes per
//! offset:
//!
//! * **slow** (the normal case): `r ← r + e·2^−j / n` with `e = x_E − W.x`
//!   (the window's deviation from its own factors) and the offset
//!   `x ← B.x + (x_E − B.x)·2^−sh`;
//! * **engaged** (a drift was detected): the least-squares α-β gains of a
//!   filter restarted `k` windows ago, as powers of two
//!   ([`ab_shifts`]): `x ← B.x + ν·2^−α + ν·2^−(β+1)`, `r ← r + ν·2^−β / n`
//!   with `ν = x_E − B.x`, each gain at least the slow one.
//!
//! `n` is the window's ticks: `r` is per tick, the deviations per window.
//! The shifts are per tick too: a window of `n` ticks has `l = round(log2 n)`
//! ([`round_log2`]), `sh = max(1, shift − l)` (`shift` from
//! [`crate::control::gears::tracking_shift`], applied to the amplitudes too) and
//! `j = max(drift_shift − l, max(1, smoothing_shift − l) + 2)` ([`Shifts`]),
//! so that the loop's bandwidth per second does not fall when a window
//! spans many ticks (slow rotation, long windows).
//!
//! **The detector** ([`Detector::step`]): a window is *above the noise* for
//! an offset when the level of `e` (on the deviation scale of
//! [`crate::control::gears`]) is at most [`FLOOR`] and at least [`MARGIN`] levels
//! below the window's noise level. [`RUN`] tracked windows in a row above
//! the noise with the same sign of `e` engage the α-β schedule at
//! `k = K0`; it then counts `k` up by one a window and returns to slow once
//! both scheduled gains are no larger than the slow ones (or `k` passes
//! [`MAX_K`]). A stationary sensor, noisy or not, leaves every window's
//! deviation at its noise and never engages; a drift leaves the slow loop
//! behind by the same sign window after window, and the schedule learns its
//! rate within a few windows.
//!
//! Why (measured in docs/online-calibrator.md): the slow loop alone
//! followed 1 mV per 80 000 samples at 1.56× the oracle at 4 000 samples a
//! cycle, and an α-β schedule from every acquisition learnt the
//! acquisition's last transient as a rate (goals 1 and 2 failed).

/// Levels a window's deviation must lie below its noise level to count.
pub const MARGIN: u32 = 2;
/// Largest deviation level that counts (a noise-free window reads 31).
pub const FLOOR: u32 = 12;
/// Windows in a row above the noise, of one sign, that engage.
pub const RUN: u32 = 3;
/// The schedule's `k` at engagement.
pub const K0: u32 = 3;
/// Largest `k`: the schedule returns to slow after it.
pub const MAX_K: u32 = 31;
/// Saturation of the run counter.
pub const MAX_RUN: u32 = 15;
/// Fractional bits of the fixed-point ramp and of the offsets' fraction
/// registers (offset LSB·2^−16).
pub const RAMP_FRAC: u32 = 16;

/// `round(log2 n)` for `n ≥ 1` (0 for 0): the `m` with
/// `2^(m−½) ≤ n < 2^(m+½)`, i.e. `2^(2m−1) ≤ n² < 2^(2m+1)`.
pub fn round_log2(n: u32) -> u32 {
    if n <= 1 {
        return 0;
    }
    let m = 31 - n.leading_zeros();
    let sq = (n as u64) * (n as u64);
    if sq >= 1u64 << (2 * m + 1) {
        m + 1
    } else {
        m
    }
}

/// The smallest `m ≥ 0` with `p/q < 2^(m+½)`, i.e. `p² < q²·2^(2m+1)`:
/// `round(log2(p/q))` floored at 0.
fn round_log2_ratio(p: u64, q: u64) -> u32 {
    let (p2, q2) = (p as u128 * p as u128, q as u128 * q as u128);
    (0..64).find(|&m| p2 < q2 << (2 * m + 1)).unwrap_or(64)
}

/// The α-β filter's gains after `k` windows, `α = 2(2k−1)/(k(k+1))` and
/// `β = 6/(k(k+1))`, as the nearest powers of two `2^−a`, `2^−b`: `(a, b)`.
pub fn ab_shifts(k: u32) -> (u32, u32) {
    let k = k.max(1) as u64;
    let p = k * (k + 1);
    (round_log2_ratio(p, 2 * (2 * k - 1)), round_log2_ratio(p, 6))
}

/// The shifts of one tracking window of `n` ticks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shifts {
    /// `round(log2 n)`.
    pub l: u32,
    /// Smoothing of the factors (offsets and amplitudes).
    pub sh: u32,
    /// The offsets' slow ramp gain `2^−j` (per window); `None` without a
    /// drift loop.
    pub j: Option<u32>,
}

impl Shifts {
    /// `tracked` earlier tracking updates (for [`crate::control::gears::tracking_shift`]).
    pub fn of(smoothing_shift: u32, drift_shift: u32, tracked: u32, n: u32) -> Self {
        let l = round_log2(n);
        let sh = crate::control::gears::tracking_shift(smoothing_shift, tracked).saturating_sub(l).max(1);
        let floor = smoothing_shift.saturating_sub(l).max(1) + 2;
        let j = (drift_shift > 0).then(|| drift_shift.saturating_sub(l).max(floor));
        Shifts { l, sh, j }
    }
}

/// One offset's detector and schedule state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Detector {
    /// Sign of `e` of the last windows above the noise: −1, +1, or 0.
    pub sign: i8,
    /// Windows in a row above the noise with that sign, up to [`MAX_RUN`].
    pub run: u32,
    /// The α-β schedule's `k`; 0: slow.
    pub k: u32,
}

impl Detector {
    /// The state after a tracking window whose `e` has deviation level
    /// `lev` and sign `positive`, with the window's noise level `noise`
    /// and shifts `s`.
    pub fn step(self, lev: u32, positive: bool, noise: u32, s: &Shifts) -> Detector {
        let above = lev + MARGIN <= noise && lev <= FLOOR;
        let sg: i8 = if positive { 1 } else { -1 };
        let (sign, mut run) = match above {
            true if sg == self.sign => (sg, (self.run + 1).min(MAX_RUN)),
            true => (sg, 1),
            false => (0, 0),
        };
        let mut k = 0;
        if self.k > 0 {
            k = self.k + 1;
            let (a, b) = ab_shifts(k);
            if k > MAX_K || s.j.is_none_or(|j| b >= j && a >= s.sh) {
                k = 0;
            }
        }
        if k == 0 && self.k == 0 && run >= RUN && s.j.is_some() {
            k = K0;
            run = 0;
        }
        Detector { sign, run, k }
    }

    /// The engaged gains `(α, β)` shifts, each no smaller a gain than the
    /// slow one; `None` when slow.
    pub fn gains(&self, s: &Shifts) -> Option<(u32, u32)> {
        let j = s.j?;
        (self.k > 0).then(|| {
            let (a, b) = ab_shifts(self.k);
            (a.min(s.sh), b.min(j))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_log2_rounds_at_the_geometric_midpoint() {
        let got: Vec<u32> = (0..=12).map(round_log2).collect();
        // 2^0.5 = 1.41, 2^1.5 = 2.83, 2^2.5 = 5.66, 2^3.5 = 11.3
        assert_eq!(got, [0, 0, 1, 2, 2, 2, 3, 3, 3, 3, 3, 3, 4]);
        assert_eq!(round_log2(256), 8);
    }

    #[test]
    fn ab_shifts_follow_the_least_squares_gains() {
        let t: Vec<(u32, u32)> = (3..=10).map(ab_shifts).collect();
        assert_eq!(t, [(0, 1), (1, 2), (1, 2), (1, 3), (1, 3), (1, 4), (1, 4), (2, 4)]);
        for k in 1..=MAX_K {
            let (a, b) = ab_shifts(k);
            let (k, a_ls, b_ls) = (k as f64, (a as f64).exp2(), (b as f64).exp2());
            let alpha = 2.0 * (2.0 * k - 1.0) / (k * (k + 1.0));
            let beta = 6.0 / (k * (k + 1.0));
            assert!((alpha * a_ls).log2().abs() <= 0.5 || (a == 0 && alpha >= 1.0), "k {k}");
            assert!((beta * b_ls).log2().abs() <= 0.5 || (b == 0 && beta >= 1.0), "k {k}");
        }
    }

    #[test]
    fn shifts_shorten_with_the_ticks_of_a_window() {
        assert_eq!(Shifts::of(3, 6, 10, 1), Shifts { l: 0, sh: 3, j: Some(6) });
        assert_eq!(Shifts::of(3, 6, 10, 10), Shifts { l: 3, sh: 1, j: Some(3) });
        assert_eq!(Shifts::of(3, 0, 10, 4), Shifts { l: 2, sh: 1, j: None });
        assert_eq!(Shifts::of(3, 6, 0, 1).sh, 1);
    }

    #[test]
    fn three_windows_of_one_sign_engage_and_the_schedule_ends() {
        let s = Shifts::of(3, 6, 10, 10);
        let mut d = Detector::default();
        for _ in 0..2 {
            d = d.step(8, true, 20, &s);
            assert_eq!(d.k, 0);
        }
        d = d.step(8, true, 20, &s);
        assert_eq!((d.k, d.run), (K0, 0));
        assert_eq!(d.gains(&s), Some((0, 1)));
        let mut n = 0;
        while d.k > 0 {
            d = d.step(31, true, 31, &s);
            n += 1;
        }
        assert_eq!(n, 3, "k = 4, 5 engaged, 6 back at the slow gains");
        // Noise-level deviations and sign changes never engage.
        let mut d = Detector::default();
        for i in 0..50 {
            d = d.step(if i % 3 == 0 { 19 } else { 8 }, i % 2 == 0, 20, &s);
            assert_eq!(d.k, 0);
        }
    }
}
