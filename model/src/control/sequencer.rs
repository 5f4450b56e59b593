//! Ticks, windows, gears, the atomic factor swap and the status word: the
//! control shared by the f64 calibrator and the fixed-point model, so that
//! both follow the order of events of [`super`] by construction.
//!
//! The owner calls [`Sequencer::begin_sample`] before each sample. At a tick
//! boundary it answers what happens there, in this order: the open window
//! closes (or not), then the pending outcome takes effect (the owner swaps
//! in `swap_in`; on an acquisition swap, `restart`, the owner also empties
//! the anchor registers and the open window is dropped), then, if a window
//! is handed over (`solve`), the owner solves it in the gear [`Sequencer::gear`]
//! and hands the outcome back with [`Sequencer::set_pending`]; the outcome
//! takes effect at the next tick.

use crate::control::sector::Coverage;
use crate::control::status;

/// How the next solved window is used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Gear {
    /// Acquisition, first window: the factors are taken whole from the
    /// window's extreme points ([`crate::control::extremes`]).
    Seed,
    /// Acquisition: the factors are taken whole from the window's triple and
    /// pair estimate, while each estimate still moves them by more than
    /// half of what the one before did.
    Refine,
    /// Tracking: the factors follow the estimates through the smoothing and
    /// drift loop.
    Track,
}

impl Gear {
    /// True in the acquisition gears.
    pub fn acquiring(self) -> bool {
        self != Gear::Track
    }
}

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
    /// New factor state to swap in; `None` keeps the factors (a tracking
    /// window that moved too far: re-acquisition starts).
    pub update: Option<F>,
    /// The gear from the swap on.
    pub next: Gear,
    /// CONVERGED from the swap on.
    pub converged: bool,
}

/// What a tick boundary asks of the owner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tick<F> {
    /// A window is handed to the solver; `true` if it covered a full
    /// electrical cycle. The owner latches its sums and the factors in force
    /// *before* the swap, solves in the gear after it, then clears the sums.
    pub solve: Option<bool>,
    /// New factors to make active now (after latching).
    pub swap_in: Option<F>,
    /// An acquisition swap: the owner empties the anchor registers and the
    /// window sums (the open window, compensated with the factors just
    /// replaced, is dropped; so is a window closing now).
    pub restart: bool,
    /// Ticks the window handed over to `solve` spans (1..=max_window_ticks).
    pub window_ticks: u32,
}

/// The control state.
#[derive(Clone, Debug)]
pub struct Sequencer<F> {
    window_len: u32,
    max_window_ticks: u32,
    pos: u32,
    ticks: u32,
    /// Coverage of the open window.
    pub coverage: Coverage,
    pending: Option<Result<Solution<F>, Reject>>,
    gear: Gear,
    state: u16,
    n: u64,
    updates: u64,
    acquisitions: u64,
    first_converged: Option<u64>,
}

impl<F: Copy> Sequencer<F> {
    /// After reset: the initial factors in force, no window, gear Seed.
    pub fn new(window_len: u32, max_window_ticks: u32) -> Self {
        Sequencer {
            window_len,
            max_window_ticks,
            pos: 0,
            ticks: 0,
            coverage: Coverage::default(),
            pending: None,
            gear: Gear::Seed,
            state: status::INITIAL | status::ACQUIRING,
            n: 0,
            updates: 0,
            acquisitions: 1,
            first_converged: None,
        }
    }

    /// Call before each sample. `None` unless the sample starts a tick.
    #[inline]
    pub fn begin_sample(&mut self) -> Option<Tick<F>> {
        self.state &= !status::UPDATED;
        if self.pos < self.window_len {
            return None;
        }
        self.pos = 0;
        self.ticks += 1;
        let covered = self.coverage.full_cycle();
        let close = covered || self.ticks >= self.max_window_ticks;
        let mut swap_in = None;
        let mut restart = false;
        match self.pending.take() {
            Some(Ok(sol)) => {
                self.state &= !(status::HOLD | status::NO_COVERAGE | status::SINGULAR | status::CONVERGED);
                if let Some(f) = sol.update {
                    swap_in = Some(f);
                    self.updates += 1;
                    self.state &= !status::INITIAL;
                    self.state |= status::UPDATED;
                    restart = self.gear == Gear::Seed;
                }
                if sol.next.acquiring() && !self.gear.acquiring() {
                    self.acquisitions += 1;
                }
                self.gear = sol.next;
                self.state &= !status::ACQUIRING;
                if self.gear.acquiring() {
                    self.state |= status::ACQUIRING;
                }
                if sol.converged && self.state & status::COARSE == 0 {
                    self.state |= status::CONVERGED;
                }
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
        let solve = (close && !restart).then_some(covered);
        let window_ticks = self.ticks;
        if close || restart {
            self.coverage.restart();
            self.ticks = 0;
        }
        Some(Tick { solve, swap_in, restart, window_ticks })
    }

    /// Marks the configuration as too coarse to vouch for CONVERGED: the
    /// status carries [`status::COARSE`] from now on and never CONVERGED.
    pub fn set_coarse(&mut self) {
        self.state |= status::COARSE;
    }

    /// Hands over the outcome of the window handed over at this tick.
    pub fn set_pending(&mut self, outcome: Result<Solution<F>, Reject>) {
        self.pending = Some(outcome);
    }

    /// CONVERGED is set (after this tick's swap).
    pub fn converged(&self) -> bool {
        self.state & status::CONVERGED != 0
    }

    /// The gear the window handed over at this tick is solved in.
    pub fn gear(&self) -> Gear {
        self.gear
    }

    /// HOLD is set (after this tick's outcome): the last window was
    /// rejected, so the offsets' ramps stop until one is accepted.
    pub fn holding(&self) -> bool {
        self.state & status::HOLD != 0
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

    /// Acquisitions so far: 1 from reset, plus one per re-acquisition.
    pub fn acquisitions(&self) -> u64 {
        self.acquisitions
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
