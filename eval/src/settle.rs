//! Errors per electrical cycle from reset, and the settle time: the
//! calibrator scored the way a user meets it, from the first sample on.
//!
//! Cycles are counted by the distance the true electrical angle (2θ) has
//! travelled since the first sample: cycle `k` holds the samples whose
//! travelled distance lies in `[360°·k, 360°·(k+1))`. At constant speed that
//! is one electrical revolution per cycle; a reversal counts the way back
//! too; a stand-still stays in the cycle it started in.
//!
//! A trace is *settled* from cycle `c` when every cycle from `c` to the end
//! of the trace (the last one may be partial) has a max angle error within
//! `ratio ×` the oracle's max over the same samples `+ margin`; the oracle
//! compensates each sample with the true offsets and amplitudes of its
//! instant ([`crate::eval::oracle_theta`]). The defaults, 1.25× and
//! 0.0005°, are the online-calibration goals of `docs/online-calibrator.md`.

use serde::Serialize;

use amrcomp_model::metrics::wrap_err_deg;

/// Default settle ratio against the oracle's max error per cycle.
pub const SETTLE_RATIO: f64 = 1.25;
/// Default settle margin over the ratio, degrees.
pub const SETTLE_MARGIN_DEG: f64 = 0.0005;

/// First sample of every electrical cycle of a true-angle sequence (θ in
/// degrees, period 180°); `[0]` for a one-sample trace, empty for none.
pub fn cycle_starts(theta_deg: &[f64]) -> Vec<usize> {
    let mut starts = Vec::new();
    if theta_deg.is_empty() {
        return starts;
    }
    starts.push(0);
    let mut travel = 0.0;
    for i in 1..theta_deg.len() {
        // Electrical step, wrapped to [−180°, 180°).
        travel += (2.0 * wrap_err_deg(theta_deg[i], theta_deg[i - 1])).abs();
        if travel >= 360.0 * starts.len() as f64 {
            starts.push(i);
        }
    }
    starts
}

/// Max errors per cycle of one run.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct CycleErrors {
    /// First sample of each cycle.
    pub start: Vec<usize>,
    /// Max |θ error| of the run in each cycle, degrees.
    pub max_deg: Vec<f64>,
    /// Max |θ error| of the oracle in each cycle, degrees.
    pub oracle_max_deg: Vec<f64>,
}

/// Per-cycle max errors of `theta` (the run) and `oracle` against `truth`
/// (all θ in degrees, one per sample, the same length).
pub fn cycle_errors(truth: &[f64], theta: &[f64], oracle: &[f64]) -> CycleErrors {
    let start = cycle_starts(truth);
    let n = truth.len().min(theta.len()).min(oracle.len());
    let mut c =
        CycleErrors { start: start.clone(), max_deg: vec![0.0; start.len()], oracle_max_deg: vec![0.0; start.len()] };
    for k in 0..start.len() {
        let end = start.get(k + 1).copied().unwrap_or(n).min(n);
        for i in start[k].min(n)..end {
            c.max_deg[k] = c.max_deg[k].max(wrap_err_deg(theta[i], truth[i]).abs());
            c.oracle_max_deg[k] = c.oracle_max_deg[k].max(wrap_err_deg(oracle[i], truth[i]).abs());
        }
    }
    c
}

impl CycleErrors {
    /// Number of cycles (the last may be partial).
    pub fn len(&self) -> usize {
        self.start.len()
    }

    /// True for an empty run.
    pub fn is_empty(&self) -> bool {
        self.start.is_empty()
    }

    /// Whether cycle `k` is within `ratio ×` the oracle `+ margin_deg`.
    pub fn within(&self, k: usize, ratio: f64, margin_deg: f64) -> bool {
        self.max_deg[k] <= ratio * self.oracle_max_deg[k] + margin_deg
    }

    /// The first cycle from which every cycle is within the bound; `None`
    /// when the last cycle is not (or there is no cycle).
    pub fn settled_cycle(&self, ratio: f64, margin_deg: f64) -> Option<usize> {
        let mut c = None;
        for k in (0..self.len()).rev() {
            if !self.within(k, ratio, margin_deg) {
                break;
            }
            c = Some(k);
        }
        c
    }

    /// [`CycleErrors::settled_cycle`] with the default bound.
    pub fn settled(&self) -> Option<usize> {
        self.settled_cycle(SETTLE_RATIO, SETTLE_MARGIN_DEG)
    }

    /// First sample of the settled cycle (default bound).
    pub fn settled_at_sample(&self) -> Option<usize> {
        self.settled().map(|c| self.start[c])
    }
}

/// [`cycle_errors`] and [`CycleErrors::settled`] one sample at a time, in
/// constant memory: the cycles are counted as [`cycle_starts`] counts them,
/// and the settled cycle (the first of the trailing run of cycles within the
/// default bound) is kept as a candidate that a failing cycle drops and a
/// passing one with none sets.
#[derive(Clone, Debug, Default)]
pub struct SettleTracker {
    n: usize,
    travel: f64,
    prev: f64,
    /// Cycles opened so far, and the first sample of the open one.
    cycles: usize,
    start: usize,
    max_deg: f64,
    oracle_max_deg: f64,
    /// The settled cycle so far and its first sample.
    candidate: Option<(usize, usize)>,
}

impl SettleTracker {
    /// One sample: the true θ, the run's θ and the oracle's θ (degrees).
    #[inline]
    pub fn push(&mut self, truth: f64, theta: f64, oracle: f64) {
        if self.n == 0 {
            self.cycles = 1;
        } else {
            self.travel += (2.0 * wrap_err_deg(truth, self.prev)).abs();
            if self.travel >= 360.0 * self.cycles as f64 {
                self.close();
                self.cycles += 1;
                self.start = self.n;
            }
        }
        self.prev = truth;
        self.max_deg = self.max_deg.max(wrap_err_deg(theta, truth).abs());
        self.oracle_max_deg = self.oracle_max_deg.max(wrap_err_deg(oracle, truth).abs());
        self.n += 1;
    }

    /// Scores the open cycle (index `cycles - 1`) and starts the next.
    fn close(&mut self) {
        if self.max_deg <= SETTLE_RATIO * self.oracle_max_deg + SETTLE_MARGIN_DEG {
            self.candidate = self.candidate.or(Some((self.cycles - 1, self.start)));
        } else {
            self.candidate = None;
        }
        self.max_deg = 0.0;
        self.oracle_max_deg = 0.0;
    }

    /// The settled cycle and its first sample, as [`CycleErrors::settled`]
    /// and [`CycleErrors::settled_at_sample`] give them.
    pub fn settled(mut self) -> Option<(usize, usize)> {
        if self.n == 0 {
            return None;
        }
        self.close();
        self.candidate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cycles_count_travel_both_ways_and_stand_stills_stay() {
        // 10 samples a cycle forward (18° of θ each), 5 samples still, back.
        let mut th: Vec<f64> = (0..25).map(|i| (i as f64 * 18.0).rem_euclid(180.0)).collect();
        let last = *th.last().unwrap();
        th.extend(std::iter::repeat_n(last, 5));
        th.extend((1..=10).map(|i| (last - i as f64 * 18.0).rem_euclid(180.0)));
        let s = cycle_starts(&th);
        assert_eq!(s, vec![0, 10, 20, 35]);
    }

    #[test]
    fn settled_needs_every_later_cycle() {
        let c = CycleErrors {
            start: vec![0, 10, 20, 30],
            max_deg: vec![1.0, 0.001, 0.01, 0.001],
            oracle_max_deg: vec![0.001; 4],
        };
        assert_eq!(c.settled(), Some(3));
        assert_eq!(c.settled_at_sample(), Some(30));
        let bad_end = CycleErrors { max_deg: vec![0.001, 0.001, 0.001, 0.1], ..c.clone() };
        assert_eq!(bad_end.settled(), None);
        // The margin: 1.25 × 0.001 + 0.0005 = 0.00175 passes, 0.0018 fails.
        let edge = CycleErrors { max_deg: vec![0.00175, 0.0018, 0.00175, 0.00175], ..c };
        assert_eq!(edge.settled(), Some(2));
    }

    #[test]
    fn the_tracker_settles_where_the_whole_trace_does() {
        // Uneven cycles (a reversal, a stand-still) and errors that cross
        // the bound now and then, over several lengths.
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        // Failures at `fail_rate` in the first `until` share of the trace.
        for len in [0usize, 1, 2, 50, 400, 3000, 7001] {
            for (fail_rate, until) in [(0.0, 1.0), (0.02, 1.0), (0.3, 1.0), (0.3, 0.3), (0.3, 0.71), (1.0, 0.5)] {
                let (mut truth, mut theta, mut oracle) = (Vec::new(), Vec::new(), Vec::new());
                let mut t = 10.0f64;
                for i in 0..len {
                    // Steps of exact binary fractions, so the travel lands on 360° · k.
                    let step = if i % 700 < 100 {
                        -4.5
                    } else if i % 700 < 130 {
                        0.0
                    } else {
                        9.0
                    };
                    t = (t + step).rem_euclid(180.0);
                    let o = 0.01 * rnd();
                    let e = if rnd() < fail_rate && (i as f64) < until * len as f64 { 0.05 } else { o };
                    truth.push(t);
                    oracle.push(t + o);
                    theta.push(t - e);
                }
                let c = cycle_errors(&truth, &theta, &oracle);
                let want = c.settled().zip(c.settled_at_sample());
                let mut tr = SettleTracker::default();
                for i in 0..len {
                    tr.push(truth[i], theta[i], oracle[i]);
                }
                assert_eq!(tr.settled(), want, "{len} samples, fail rate {fail_rate} until {until}");
            }
        }
    }
}
