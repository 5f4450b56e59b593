//! The online calibrator: the streaming form of the paper's method that the
//! fixed-point model and the Verilog implement (all but the phase term,
//! [`CalibratorConfig::phase_term`], which is this calibrator's alone so
//! far).
//!
//! One sample in, one [`Output`] out. State is a few registers (four sector
//! samples, seven sums, the phase term's moment sums and last point, a
//! coverage counter, three factor sets), independent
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
//!       [`status::UPDATED`]; unless the swap is an acquisition's (which
//!       empties them), the anchor registers move by the offsets' change
//!       times the old gains, so that they stay on the plane in force; on
//!       rejection the factors are kept and [`status::HOLD`] is set with
//!       its reason;
//!    3. the offsets move by their per-tick ramp ([`drift`]), unless
//!       [`status::HOLD`] is set: the ramp extrapolates a drift only while
//!       the windows are accepted, so a stand-still or degenerate input
//!       freezes the offsets one window after the last accepted one;
//!       with the phase term, the phase moments' last point is then
//!       compensated again with the factors now in force ([`phase`]);
//!    4. if a window closed in step 1.1, the solver starts on it (smoothing
//!       towards its estimate from the factors just made active) and will
//!       finish by the next tick: the solver always has one whole tick;
//!    5. if a window closed, the sums and the coverage span are cleared and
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

pub(crate) mod accumulate;
pub(crate) mod compensate;
pub(crate) mod factors;
pub(crate) mod phase;
pub(crate) mod solver;

use serde::{Deserialize, Serialize};

use crate::adc::Adc;
use crate::control::anchors::SectorRegs;
use crate::control::extremes::Extremes;
use crate::control::sector::sector;
use crate::control::sequencer::Sequencer;
use crate::control::status;
use crate::control::{gears, noise};
use crate::error::ModelError;
use crate::metrics::theta_deg;
use accumulate::{accumulate, Sums};
use compensate::compensate;
use factors::{ActiveFactors, Factors};
use phase::PhaseMoments;
use solver::{solve, FactorState, SolverParams, Window};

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
    /// Tracking: each update moves the factors `2^−shift` of the way to the
    /// new estimate; 2..=8 (less smoothing passes the estimator's noise to
    /// the factors and CONVERGED could not be certified).
    pub smoothing_shift: u32,
    /// Tracking: gain `2^−drift_shift` of the drift loop (the integral of
    /// the deviations, so that a linear drift is followed without lag);
    /// 1..=16, or 0 for no drift loop.
    pub drift_shift: u32,
    /// Acquisition ends once a window's deviation is at most
    /// `2^−refine_tol_log2` (or stops halving); 4..=30.
    pub refine_tol_log2: u32,
    /// Tracking: a window whose deviation exceeds `2^−reacquire_tol_log2`
    /// starts a new acquisition (the sensor changed); 2..=16.
    pub reacquire_tol_log2: u32,
    /// CONVERGED needs the windows since the acquisition to have deviated
    /// by `2^−conv_tol_log2` or less (or by no more than the samples'
    /// noise); 15..=30 (looser could certify a lag that breaks the bound of
    /// `docs/online-calibrator.md`).
    pub conv_tol_log2: u32,
    /// A usable sample replaces its sector's (valid) register with
    /// probability `2^−anchor_decimation_log2`, drawn from an LFSR; 0..=8.
    pub anchor_decimation_log2: u32,
    /// `2^anchor_slots_log2` anchor registers per sector; 0..=3.
    pub anchor_slots_log2: u32,
    /// Samples whose compensated radius is below this are not used, V.
    pub min_amplitude_v: f64,
    /// A usable sample feeds the estimator only once it lies at least this
    /// far (|Δx| + |Δy|, compensated) from the last one that did, V: a
    /// stand-still or slow crawl adds no more terms per degree than a fast
    /// turn, so no angle is weighted by the time spent at it.
    pub min_step_v: f64,
    /// The ADC the samples came from: samples at its full scale are not used.
    pub adc: Option<Adc>,
    /// Estimate and compensate the phase error α between the bridges
    /// (beyond the paper: docs/online-calibrator.md, "The phase term");
    /// `false` is the paper's method exactly.
    pub phase_term: bool,
    /// Factors in force after reset (for instance from factory calibration).
    pub initial: Factors,
}

/// Largest |initial offset| [`CalibratorConfig::validate`] accepts, V.
pub const INITIAL_MAX_OFFSET_V: f64 = 10.0;
/// Largest initial amplitude ratio `t`, `t1` (and smallest, its inverse).
pub const INITIAL_MAX_RATIO: f64 = 64.0;
/// Largest initial mean(R²), V².
pub const INITIAL_MAX_MEAN_R_V2: f64 = 100.0;

impl Default for CalibratorConfig {
    fn default() -> Self {
        CalibratorConfig {
            window_len: 512,
            max_window_ticks: 32,
            smoothing_shift: 3,
            drift_shift: 6,
            refine_tol_log2: 11,
            reacquire_tol_log2: 8,
            conv_tol_log2: 15,
            anchor_decimation_log2: 3,
            anchor_slots_log2: 3,
            min_amplitude_v: 0.01,
            min_step_v: 0.2e-3,
            adc: Some(Adc::default()),
            phase_term: true,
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
        let range = |name: &str, v: u32, lo: u32, hi: u32| {
            if (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(ModelError::field(name, &format!("is {v}, must be in {lo}..={hi}")))
            }
        };
        range("window_len", self.window_len, 64, 1 << 20)?;
        range("max_window_ticks", self.max_window_ticks, 1, 256)?;
        range("smoothing_shift", self.smoothing_shift, 2, 8)?;
        range("drift_shift", self.drift_shift, 0, 16)?;
        if self.drift_shift != 0 && self.drift_shift < self.smoothing_shift + 2 {
            return Err(ModelError::field(
                "drift_shift",
                &format!(
                    "is {}, must be 0 (no drift loop) or at least smoothing_shift + 2 = {} (a faster loop is unstable)",
                    self.drift_shift,
                    self.smoothing_shift + 2
                ),
            ));
        }
        range("refine_tol_log2", self.refine_tol_log2, 4, 30)?;
        range("reacquire_tol_log2", self.reacquire_tol_log2, 2, 16)?;
        range("conv_tol_log2", self.conv_tol_log2, 15, 30)?;
        range("anchor_decimation_log2", self.anchor_decimation_log2, 0, 8)?;
        range("anchor_slots_log2", self.anchor_slots_log2, 0, 3)?;
        if !(self.min_amplitude_v.is_finite() && self.min_amplitude_v >= 0.0) {
            return Err(ModelError::field("min_amplitude_v", "must be >= 0"));
        }
        if !(self.min_step_v.is_finite() && self.min_step_v >= 0.0) {
            return Err(ModelError::field("min_step_v", "must be >= 0"));
        }
        if let Some(adc) = &self.adc {
            adc.validate()?;
        }
        if !self.initial.is_valid() {
            return Err(ModelError::field(
                "initial",
                &format!(
                    "factors must be finite, with t, t1, mean_r_v2 > 0 and |sin_alpha| <= {}",
                    factors::SIN_ALPHA_MAX
                ),
            ));
        }
        if !self.phase_term && self.initial.sin_alpha != 0.0 {
            return Err(ModelError::field(
                "initial.sin_alpha",
                &format!("is {}, must be 0 with phase_term = false (the paper's method)", self.initial.sin_alpha),
            ));
        }
        // Ranges beyond any AMR bridge a front end can digitise: a factory
        // calibration outside them is a unit or typing mistake (1e300, mV
        // for V), not a sensor.
        let f = &self.initial;
        for (name, v) in [("initial.offset1_v", f.offset1_v), ("initial.offset2_v", f.offset2_v)] {
            if v.abs() > INITIAL_MAX_OFFSET_V {
                return Err(ModelError::field(name, &format!("{v} V is beyond ±{INITIAL_MAX_OFFSET_V} V")));
            }
        }
        for (name, v) in [("initial.t", f.t), ("initial.t1", f.t1)] {
            if !(1.0 / INITIAL_MAX_RATIO..=INITIAL_MAX_RATIO).contains(&v) {
                return Err(ModelError::field(
                    name,
                    &format!("{v} is outside [1/{INITIAL_MAX_RATIO}, {INITIAL_MAX_RATIO}] (an amplitude ratio)"),
                ));
            }
        }
        if f.mean_r_v2 > INITIAL_MAX_MEAN_R_V2 {
            return Err(ModelError::field(
                "initial.mean_r_v2",
                &format!("{} V² is beyond {INITIAL_MAX_MEAN_R_V2} V² (a radius of 10 V)", f.mean_r_v2),
            ));
        }
        Ok(())
    }

    /// The solver's settings.
    pub fn solver_params(&self) -> SolverParams {
        SolverParams {
            gears: gears::GearParams {
                refine_tol_log2: self.refine_tol_log2,
                reacquire_tol_log2: self.reacquire_tol_log2,
                conv_tol_log2: self.conv_tol_log2,
                smoothing_shift: self.smoothing_shift,
            },
            drift_shift: (self.drift_shift > 0).then_some(self.drift_shift),
            phase_term: self.phase_term,
        }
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
    state: FactorState,
    regs: SectorRegs<f64>,
    sums: Sums,
    extremes: Extremes<f64>,
    noise: noise::NoiseMeter<f64, f64>,
    phase: PhaseMoments,
    last_used: Option<(f64, f64)>,
    seq: Sequencer<FactorState>,
}

impl Calibrator {
    /// A calibrator after reset.
    ///
    /// # Errors
    /// The first invalid field of `cfg`.
    pub fn new(cfg: CalibratorConfig) -> Result<Self, ModelError> {
        cfg.validate()?;
        Ok(Calibrator {
            solver: cfg.solver_params(),
            min_r2: cfg.min_amplitude_v * cfg.min_amplitude_v,
            active: ActiveFactors::new(cfg.initial),
            state: FactorState::initial(cfg.initial),
            regs: SectorRegs::new(cfg.anchor_decimation_log2, cfg.anchor_slots_log2),
            sums: Sums::default(),
            extremes: Extremes::default(),
            noise: noise::NoiseMeter::default(),
            phase: PhaseMoments::default(),
            last_used: None,
            seq: Sequencer::new(cfg.window_len, cfg.max_window_ticks),
            cfg,
        })
    }

    /// The settings it runs with.
    pub fn config(&self) -> &CalibratorConfig {
        &self.cfg
    }

    /// The factors in force.
    pub fn factors(&self) -> Factors {
        self.active.f
    }

    /// The factors and the drift loop in force.
    pub fn state(&self) -> FactorState {
        self.state
    }

    /// Number of accepted factor updates so far.
    pub fn updates(&self) -> u64 {
        self.seq.updates()
    }

    /// Acquisitions so far (1 from reset, plus one per re-acquisition).
    pub fn acquisitions(&self) -> u64 {
        self.seq.acquisitions()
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
            // 1.1: the state the closing window's last samples used.
            let window = self.state;
            // 1.2: the swap; the anchors follow the offsets unless emptied.
            if let Some(s) = tick.swap_in {
                let old = self.active;
                self.state = s;
                self.active = ActiveFactors::new(s.f);
                if !tick.restart {
                    let d1 = (old.f.offset1_v - s.f.offset1_v) * old.g1;
                    let d2 = (old.f.offset2_v - s.f.offset2_v) * old.g2 - old.k * d1;
                    self.regs.map_all(|(x, y)| (x + d1, y + d2));
                }
                // The radius jumps with the factors: no second difference across.
                self.noise.gap();
            }
            if tick.restart {
                self.regs.clear();
                self.phase.clear();
                self.last_used = None;
            }
            // 1.3: the offsets' ramp, unless HOLD (a rejected window).
            let ramp = [self.state.drift[0], self.state.drift[1]];
            if ramp != [0.0; 2] && !self.seq.holding() {
                self.state.f.offset1_v += ramp[0];
                self.state.f.offset2_v += ramp[1];
                self.active = ActiveFactors::new(self.state.f);
            }
            // The phase moments' last point, in the plane now in force.
            let active = self.active;
            self.phase.refactor(|a, b| {
                let c = compensate(a, b, &active);
                (c.vout1ca, c.vout2ca)
            });
            // 1.4, 1.5: solve the handed-over window, open the next.
            if let Some(covered) = tick.solve {
                let win = Window {
                    sums: &self.sums,
                    extremes: &self.extremes,
                    noise: &self.noise,
                    phase: self.phase.take_window(),
                    covered,
                    ticks: tick.window_ticks,
                };
                self.seq.set_pending(solve(&win, &window, &self.state, self.seq.gear(), &self.solver));
            }
            if tick.solve.is_some() || tick.restart {
                self.sums = Sums::default();
                self.extremes = Extremes::default();
                self.noise.restart();
            }
        }
        let c = compensate(v1, v2, &self.active);
        let saturated = self.cfg.adc.is_some_and(|a| a.is_saturated(v1) || a.is_saturated(v2));
        let r2 = c.vout1ca * c.vout1ca + c.vout2ca * c.vout2ca;
        let flags = if saturated {
            self.noise.gap();
            status::SATURATED
        } else if !r2.is_finite() || r2 < self.min_r2 {
            self.noise.gap();
            status::WEAK
        } else {
            let s = sector(c.vout1ca, c.vout2ca);
            self.seq.coverage.visit(s);
            let p = (c.vout1ca, c.vout2ca);
            self.noise.visit(p, r2, 0.25 * self.cfg.min_amplitude_v);
            if self.last_used.is_none_or(|q| (p.0 - q.0).abs() + (p.1 - q.1).abs() >= self.cfg.min_step_v) {
                self.last_used = Some(p);
                self.extremes.visit((v1, v2));
                accumulate(&mut self.regs, s, p, &mut self.sums);
                if self.cfg.phase_term {
                    self.phase.visit((v1, v2), p);
                }
            }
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
