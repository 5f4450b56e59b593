//! Ticks, windows, the atomic factor swap and the status word: the control
//! shared by the f64 calibrator and the fixed-point model, so that both
//! follow the order of events of [`super`] by construction.
//!
//! The owner calls [`Sequencer::begin_sample`] before each sample. At a tick
//! boundary it answers what happens there, in this order: the open window
//! closes (or not), then the pending outcome takes effect (the owner swaps
//! in `swap_in`), then, if a window closed, the owner solves it and hands the
//! outcome back with [`Sequencer::set_pending`]; the outcome takes effect at
//! the next tick.

use super::sector::Coverage;
use super::status;

/// Why a window gave no new factors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reject {
    /// The window did not cover a full electrical cycle.
    NoCoverage,
    /// Degenerate sums or an out-of-range result.
    Singular,
}

/// A solved window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution<F> {
    pub factors: F,
    /// Every estimate was within the convergence tolerance of the factors
    /// in force while it was solved.
    pub within_tol: bool,
}

/// What a tick boundary asks of the owner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tick<F> {
    /// The open window closes; `true` if it covered a full electrical cycle.
    /// The owner latches its sums and the factors in force *before* the swap.
    pub close: Option<bool>,
    /// New factors to make active now (after latching).
    pub swap_in: Option<F>,
}

/// The control state.
#[derive(Clone, Debug)]
pub struct Sequencer<F> {
    window_len: u32,
    max_window_ticks: u32,
    conv_windows: u32,
    pos: u32,
    ticks: u32,
    /// Coverage of the open window.
    pub coverage: Coverage,
    pending: Option<Result<Solution<F>, Reject>>,
    settled: u32,
    state: u16,
    n: u64,
    updates: u64,
    first_converged: Option<u64>,
}

impl<F: Copy> Sequencer<F> {
    /// After reset: the initial factors in force, no window.
    pub fn new(window_len: u32, max_window_ticks: u32, conv_windows: u32) -> Self {
        Sequencer {
            window_len,
            max_window_ticks,
            conv_windows,
            pos: 0,
            ticks: 0,
            coverage: Coverage::default(),
            pending: None,
            settled: 0,
            state: status::INITIAL,
            n: 0,
            updates: 0,
            first_converged: None,
        }
    }

    /// Call before each sample. `None` unless the sample starts a tick.
    #[inline]
    pub fn begin_sample(&mut self) -> Option<Tick<F>> {
        if self.pos < self.window_len {
            self.state &= !status::UPDATED;
            return None;
        }
        self.pos = 0;
        self.ticks += 1;
        let covered = self.coverage.full_cycle();
        let close = (covered || self.ticks >= self.max_window_ticks).then_some(covered);
        let mut swap_in = None;
        self.state &= !status::UPDATED;
        match self.pending.take() {
            Some(Ok(sol)) => {
                swap_in = Some(sol.factors);
                self.updates += 1;
                self.state &=
                    !(status::HOLD | status::NO_COVERAGE | status::SINGULAR | status::INITIAL | status::CONVERGED);
                self.settled = if sol.within_tol { (self.settled + 1).min(self.conv_windows) } else { 0 };
                if self.settled >= self.conv_windows {
                    self.state |= status::CONVERGED;
                }
                self.state |= status::UPDATED;
            }
            Some(Err(r)) => {
                self.state &= !(status::NO_COVERAGE | status::SINGULAR);
                self.state |= status::HOLD
                    | match r {
                        Reject::NoCoverage => status::NO_COVERAGE,
                        Reject::Singular => status::SINGULAR,
                    };
            }
            None => {}
        }
        if close.is_some() {
            self.coverage.restart();
            self.ticks = 0;
        }
        Some(Tick { close, swap_in })
    }

    /// Hands over the outcome of the window that closed at this tick.
    pub fn set_pending(&mut self, outcome: Result<Solution<F>, Reject>) {
        self.pending = Some(outcome);
    }

    /// True while no window has been accepted (the solver's first update
    /// takes its estimate whole).
    pub fn is_initial(&self) -> bool {
        self.state & status::INITIAL != 0
    }

    #[inline]
    /// Ends the sample: its status word, given its own flags
    /// ([`status::SATURATED`], [`status::WEAK`]).
    pub fn end_sample(&mut self, sample_flags: u16) -> u16 {
        let st = self.state | sample_flags;
        if st & status::CONVERGED != 0 && self.first_converged.is_none() {
            self.first_converged = Some(self.n);
        }
        self.n += 1;
        self.pos += 1;
        st
    }

    /// Accepted updates so far.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// First sample flagged converged.
    pub fn first_converged(&self) -> Option<u64> {
        self.first_converged
    }

    /// Samples consumed.
    pub fn samples(&self) -> u64 {
        self.n
    }
}
