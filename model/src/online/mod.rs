//! The online calibrator: the streaming form of the paper's method that the
//! fixed-point model and the Verilog implement.
//!
//! One sample in, one [`Output`] out. State is a few registers (four sector
//! samples, seven sums, a coverage counter, three factor sets), independent
//! of rotation speed and window length. See `docs/online-calibrator.md` for
//! the design and the measurements behind it.
//!
//! # Order of events for sample `n`
//! Time is cut into *ticks* of `W = window_len` samples; a *window* is one
//! or more whole ticks. Sample `n` with `n % W == 0`, `n > 0`, is a tick
//! boundary, and before it is processed:
//!
//! 1. 1. the open window *closes* if it has covered a full electrical cycle
//!       (see [`sector`]) or has reached `max_window_ticks` ticks; it then
//!       hands the solver its sums, its coverage and a copy of the factors in
//!       force (those its last samples were compensated with);
//!    2. the solver's outcome from the previous tick (if a window closed
//!       there) takes effect: on success the new factors become the active
//!       ones (atomic swap of all five) and this sample carries
//!       [`status::UPDATED`]; on rejection the factors are kept and
//!       [`status::HOLD`] is set with its reason;
//!    3. if a window closed in step 1.1, the solver starts on it (smoothing
//!       towards its estimate from the factors just made active) and will
//!       finish by the next tick: the solver always has one whole tick;
//!    4. if a window closed, the sums and the coverage span are cleared and
//!       a new window opens with this sample; otherwise the open window
//!       goes on accumulating.
//! 2. The sample is compensated with the active factors.
//! 3. If the sample is usable (not saturated, radius ≥ the minimum
//!    amplitude) it feeds the coverage tracker and the accumulators.
//! 4. The output carries the compensated pair, θ, and the status.
//!
//! So the factors estimated from a window that closes at tick boundary `b`
//! are first seen by sample `b + W`. At constant speed with more than 1.25
//! electrical cycles per tick, every tick closes a window and the factors
//! are updated every tick; at slower speeds windows stretch over several
//! ticks, so the estimate never rests on less than a full cycle.

pub mod accumulate;
pub mod compensate;
pub mod factors;
pub mod sector;
pub mod sequencer;
pub mod solver;

use serde::{Deserialize, Serialize};

use crate::adc::Adc;
use crate::error::ModelError;
use crate::metrics::theta_deg;
use accumulate::{accumulate, SectorRegs, Sums};
use compensate::compensate;
use factors::{ActiveFactors, Factors};
use sector::sector;
use sequencer::Sequencer;
use solver::{solve, SolverParams};

/// Status bits of an [`Output`].
pub mod status {
    /// The factors in force are settled: the last `conv_windows` accepted
    /// windows all gave estimates within the convergence tolerance of the
    /// factors then in force (the initial transient is over and the
    /// smoothing has had time to settle).
    pub const CONVERGED: u16 = 1 << 0;
    /// This sample is the first to use newly swapped-in factors.
    pub const UPDATED: u16 = 1 << 1;
    /// The latest solved window was rejected; the factors in force are kept.
    pub const HOLD: u16 = 1 << 2;
    /// Reason for HOLD: that window did not cover a full electrical cycle
    /// (stand-still, partial sweep, stuck bridge, too slow for the window).
    pub const NO_COVERAGE: u16 = 1 << 3;
    /// Reason for HOLD: that window's sums were degenerate.
    pub const SINGULAR: u16 = 1 << 4;
    /// This sample is saturated (at the ADC's full scale): not used for estimation.
    pub const SATURATED: u16 = 1 << 5;
    /// This sample's compensated radius is below the minimum amplitude: not used.
    pub const WEAK: u16 = 1 << 6;
    /// No window has been accepted yet: the factors in force are the initial ones.
    pub const INITIAL: u16 = 1 << 7;

    /// Names of the bits, lowest first, for reports.
    pub const NAMES: [&str; 8] =
        ["converged", "updated", "hold", "no_coverage", "singular", "saturated", "weak", "initial"];

    /// The set bits as `name|name`, or `none`.
    pub fn describe(s: u16) -> String {
        let v: Vec<&str> = NAMES.iter().enumerate().filter(|(i, _)| s & (1 << i) != 0).map(|(_, n)| *n).collect();
        if v.is_empty() {
            "none".into()
        } else {
            v.join("|")
        }
    }
}

/// Settings of the online calibrator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CalibratorConfig {
    /// Samples per tick, 64..=2^20: the solver's time budget and the
    /// granularity of windows.
    pub window_len: u32,
    /// A window closes at the first tick where it has covered a full
    /// electrical cycle, and at the latest after this many ticks (then, if
    /// still not covered, it is rejected); 1..=256.
    pub max_window_ticks: u32,
    /// Smoothing of successive estimates, `2^−shift` of the step is taken; 0..=8.
    pub smoothing_shift: u32,
    /// Convergence tolerance `2^−conv_tol_log2`, relative; 4..=30. A window
    /// whose estimates all lie within it of the factors in force counts
    /// towards convergence; one outside restarts the count.
    pub conv_tol_log2: u32,
    /// Consecutive windows within tolerance before CONVERGED is set; 1..=255.
    pub conv_windows: u32,
    /// A usable sample replaces its sector's (valid) register with
    /// probability `2^−anchor_decimation_log2`, drawn from an LFSR; 0..=8.
    pub anchor_decimation_log2: u32,
    /// Samples whose compensated radius is below this are not used, V.
    pub min_amplitude_v: f64,
    /// The ADC the samples came from: samples at its full scale are not used.
    pub adc: Option<Adc>,
    /// Factors in force after reset (for instance from factory calibration).
    pub initial: Factors,
}

impl Default for CalibratorConfig {
    fn default() -> Self {
        CalibratorConfig {
            window_len: 1024,
            max_window_ticks: 16,
            smoothing_shift: 3,
            conv_tol_log2: 8,
            conv_windows: 48,
            anchor_decimation_log2: 3,
            min_amplitude_v: 0.01,
            adc: Some(Adc::default()),
            initial: Factors::default(),
        }
    }
}

impl CalibratorConfig {
    /// Checks every field.
    ///
    /// # Errors
    /// [`ModelError::Field`] naming the field and its bound.
    pub fn validate(&self) -> Result<(), ModelError> {
        if !(64..=1 << 20).contains(&self.window_len) {
            return Err(ModelError::field("window_len", "must be in 64..=1048576"));
        }
        if !(1..=256).contains(&self.max_window_ticks) {
            return Err(ModelError::field("max_window_ticks", "must be in 1..=256"));
        }
        if self.smoothing_shift > 8 {
            return Err(ModelError::field("smoothing_shift", "must be in 0..=8"));
        }
        if !(4..=30).contains(&self.conv_tol_log2) {
            return Err(ModelError::field("conv_tol_log2", "must be in 4..=30"));
        }
        if !(1..=255).contains(&self.conv_windows) {
            return Err(ModelError::field("conv_windows", "must be in 1..=255"));
        }
        if self.anchor_decimation_log2 > 8 {
            return Err(ModelError::field("anchor_decimation_log2", "must be in 0..=8"));
        }
        if !(self.min_amplitude_v.is_finite() && self.min_amplitude_v >= 0.0) {
            return Err(ModelError::field("min_amplitude_v", "must be >= 0"));
        }
        if let Some(adc) = &self.adc {
            adc.validate()?;
        }
        if !self.initial.is_valid() {
            return Err(ModelError::field("initial", "factors must be finite, with t, t1, mean_r_v2 > 0"));
        }
        Ok(())
    }
}

/// What the calibrator gives for one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output {
    /// Compensated voltages (eq. 9, 10), V.
    pub vout1ca: f64,
    pub vout2ca: f64,
    /// Offset-only compensated voltages (eq. 5, 6), V.
    pub vout1c: f64,
    pub vout2c: f64,
    /// θ = atan2(vout2ca, vout1ca) / 2, degrees in [0, 180).
    pub theta_deg: f64,
    /// [`status`] bits.
    pub status: u16,
}

/// The streaming calibrator, in f64.
#[derive(Clone, Debug)]
pub struct Calibrator {
    cfg: CalibratorConfig,
    solver: SolverParams,
    min_r2: f64,
    active: ActiveFactors,
    regs: SectorRegs<f64>,
    sums: Sums,
    seq: Sequencer<Factors>,
}

impl Calibrator {
    /// A calibrator after reset.
    ///
    /// # Errors
    /// The first invalid field of `cfg`.
    pub fn new(cfg: CalibratorConfig) -> Result<Self, ModelError> {
        cfg.validate()?;
        Ok(Calibrator {
            solver: SolverParams {
                smoothing_shift: cfg.smoothing_shift,
                conv_tol: (-(cfg.conv_tol_log2 as f64)).exp2(),
            },
            min_r2: cfg.min_amplitude_v * cfg.min_amplitude_v,
            active: ActiveFactors::new(cfg.initial),
            regs: SectorRegs::new(cfg.anchor_decimation_log2),
            sums: Sums::default(),
            seq: Sequencer::new(cfg.window_len, cfg.max_window_ticks, cfg.conv_windows),
            cfg,
        })
    }

    /// The factors in force.
    pub fn factors(&self) -> Factors {
        self.active.f
    }

    /// Number of accepted factor updates so far.
    pub fn updates(&self) -> u64 {
        self.seq.updates()
    }

    /// Index of the first sample that carried [`status::CONVERGED`].
    pub fn first_converged(&self) -> Option<u64> {
        self.seq.first_converged()
    }

    /// Samples consumed so far.
    pub fn samples(&self) -> u64 {
        self.seq.samples()
    }

    /// Consumes one sample (volts) and gives its compensated output.
    pub fn step(&mut self, v1: f64, v2: f64) -> Output {
        if let Some(tick) = self.seq.begin_sample() {
            // 1.1: the factors the closing window's last samples used.
            let window_factors = self.active.f;
            // 1.2: the swap.
            if let Some(f) = tick.swap_in {
                self.active = ActiveFactors::new(f);
            }
            // 1.3, 1.4: solve the closed window, open the next.
            if let Some(covered) = tick.close {
                let first = self.seq.is_initial();
                self.seq.set_pending(solve(&self.sums, covered, &window_factors, &self.active.f, first, &self.solver));
                self.sums = Sums::default();
            }
        }
        let c = compensate(v1, v2, &self.active);
        let saturated = self.cfg.adc.is_some_and(|a| a.is_saturated(v1) || a.is_saturated(v2));
        let r2 = c.vout1ca * c.vout1ca + c.vout2ca * c.vout2ca;
        let flags = if saturated {
            status::SATURATED
        } else if !r2.is_finite() || r2 < self.min_r2 {
            status::WEAK
        } else {
            let s = sector(c.vout1ca, c.vout2ca);
            self.seq.coverage.visit(s);
            accumulate(&mut self.regs, s, (c.vout1ca, c.vout2ca), &mut self.sums);
            0
        };
        Output {
            vout1ca: c.vout1ca,
            vout2ca: c.vout2ca,
            vout1c: c.vout1c,
            vout2c: c.vout2c,
            theta_deg: theta_deg(c.vout1ca, c.vout2ca),
            status: self.seq.end_sample(flags),
        }
    }
}
