//! The bit-accurate fixed-point model of the calibrator pipeline: the
//! golden reference for the Verilog.
//!
//! Same algorithm and the same order of events as the f64 calibrator
//! ([`Calibrator`](crate::Calibrator), whose [`Sequencer`] and gear rules both use), on
//! integers whose every width comes from one [`PipelineConfig`]. Per sample:
//!
//! 1. tick boundary (if any): close, swap (and on a swap the noise meter's
//!    run breaks; on an acquisition swap the anchors are emptied and the
//!    step gate forgets its last point), solve, clear — exactly as
//!    [`Calibrator`](crate::Calibrator) documents;
//! 2. [`compensate::offset_sub`] then [`compensate::gain_mul`] with the
//!    active factors;
//! 3. usable test: not saturated (a code at the ADC's min or max) and
//!    `xca² + yca² ≥ (min_amplitude_lsb · 2^CF)²`; an unusable sample breaks
//!    the noise meter's run;
//! 4. for a usable sample: the sector of (xca, yca), coverage, the noise
//!    meter ([`noise`]); then the step gate: if the sample lies at least
//!    `min_step_lsb · 2^CF` (|Δxca| + |Δyca|) from the last one that passed
//!    (or none passed since the last acquisition swap), it passes: the
//!    extremes take the raw codes and [`accumulate::accumulate`] the point
//!    `round_sat_shr(xca, ED)`;
//! 5. θ = [`cordic::CordicTable::vector`] of (xca, yca).
//!
//! The rounding and saturation steps are the named functions of
//! [`arith`]; `docs/fixed-point.md` has the formats and the error budget.

pub mod accumulate;
pub mod arith;
pub mod compensate;
pub mod config;
mod config_field;
pub mod cordic;
pub mod divider;
pub mod extremes;
pub mod factors;
pub mod gate;
pub mod hdl;
pub mod hexwords;
pub mod layout;
pub mod levels;
pub mod noise;
pub mod solver;
pub mod sqrt;
pub mod ucode;

use accumulate::{accumulate, FxSums};
use arith::{round_sat_shr, round_shr, wrap_s, RoundSat64};
use compensate::{gain_mul, offset_sub};
pub use config::{Formats, PipelineConfig};
use cordic::CordicTable;
pub use factors::{FxFactors, FxState};
use noise::FxNoiseMeter;
use solver::FxWindow;

use crate::control::anchors::SectorRegs;
use crate::control::extremes::Extremes;
use crate::control::sector::sector;
use crate::control::sequencer::Sequencer;
use crate::error::ModelError;
use crate::status;

/// Every output of the pipeline for one sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FxOutput {
    /// θ code, unsigned `angle_bits`: `2^angle_bits` = 180°.
    pub theta: u32,
    /// Compensated signals, signed LSB·2^−CF (`Formats::comp` bits).
    pub xca: i64,
    pub yca: i64,
    /// Offset-compensated signals, signed LSB·2^−OF (`Formats::xc` bits).
    pub xc: i64,
    pub yc: i64,
    /// Status bits ([`crate::status`]).
    pub status: u16,
}

/// The fixed-point calibrator.
#[derive(Clone, Debug)]
pub struct FxCalibrator {
    cfg: PipelineConfig,
    f: Formats,
    cordic: CordicTable,
    gain_shift: u32,
    min_r2: i128,
    min_step: i64,
    noise_step: i64,
    code_min: i64,
    code_max: i64,
    narrow: bool,
    /// gain_mul and the points' rounding on 64-bit words, where every
    /// value fits (`RoundSat64`: inputs below 2^62).
    gain64: Option<RoundSat64>,
    point64: Option<RoundSat64>,
    state: FxState,
    regs: SectorRegs<i64>,
    sums: FxSums,
    extremes: Extremes<i64>,
    noise: FxNoiseMeter,
    gate: gate::StepGate,
    seq: Sequencer<FxState>,
}

impl FxCalibrator {
    /// A calibrator after reset, with the neutral initial factors
    /// ([`FxFactors::initial`]).
    ///
    /// # Errors
    /// The first invalid field of `cfg`.
    pub fn new(cfg: PipelineConfig) -> Result<Self, ModelError> {
        let init = FxFactors::initial(&cfg);
        Self::with_factors(cfg, init)
    }

    /// A calibrator after reset whose factor registers start at `init`
    /// (for instance factory calibration values).
    ///
    /// # Errors
    /// The first invalid field of `cfg`, or a factor outside its format.
    pub fn with_factors(cfg: PipelineConfig, init: FxFactors) -> Result<Self, ModelError> {
        cfg.validate()?;
        init.check(&cfg)?;
        let f = cfg.formats();
        let cf = cfg.comp_frac_bits;
        let m = (cfg.min_amplitude_lsb as i128) << cf;
        let mut seq = Sequencer::new(cfg.window_len, cfg.max_window_ticks);
        if cfg.coarse() {
            seq.set_coarse();
        }
        Ok(FxCalibrator {
            cordic: CordicTable::new(cfg.cordic_iterations, cfg.angle_bits, cfg.cordic_guard_bits),
            gain_shift: cfg.offset_frac_bits + cfg.gain_frac_bits - cf,
            min_r2: m * m,
            min_step: (cfg.min_step_lsb as i64) << cf,
            noise_step: ((cfg.min_amplitude_lsb as i64) << cf) >> 2,
            code_min: -(1i64 << (cfg.adc_bits - 1)),
            code_max: (1i64 << (cfg.adc_bits - 1)) - 1,
            narrow: f.tri_num <= 63,
            // xc·g < 2^(xc + gain − 1); xca < 2^(comp − 1).
            gain64: RoundSat64::new(cfg.offset_frac_bits + cfg.gain_frac_bits - cf, f.comp)
                .filter(|_| f.xc + f.gain <= 62),
            point64: RoundSat64::new(cfg.est_drop_bits, f.point).filter(|_| f.comp <= 62),
            state: FxState::initial(init),
            regs: SectorRegs::new(cfg.anchor_decimation_log2, cfg.anchor_slots_log2),
            sums: FxSums::default(),
            extremes: Extremes::default(),
            noise: FxNoiseMeter::default(),
            gate: gate::StepGate::default(),
            seq,
            f,
            cfg,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &PipelineConfig {
        &self.cfg
    }

    /// The factor registers in force.
    pub fn factors(&self) -> FxFactors {
        self.state.f
    }

    /// The factor registers and the loop state in force.
    pub fn state(&self) -> FxState {
        self.state
    }

    /// The sums of the open window.
    pub fn sums(&self) -> &FxSums {
        &self.sums
    }

    /// The derived widths.
    pub fn formats(&self) -> &Formats {
        &self.f
    }

    /// Accepted factor updates so far.
    pub fn updates(&self) -> u64 {
        self.seq.updates()
    }

    /// Acquisitions so far (1 from reset, plus one per re-acquisition).
    pub fn acquisitions(&self) -> u64 {
        self.seq.acquisitions()
    }

    /// First sample flagged converged.
    pub fn first_converged(&self) -> Option<u64> {
        self.seq.first_converged()
    }

    /// Consumes one sample: two ADC codes (values outside the ADC's range
    /// are saturated to it first).
    #[inline]
    pub fn step(&mut self, x: i64, y: i64) -> FxOutput {
        let o = self.step_front(x, y);
        FxOutput { theta: self.cordic.vector(o.xca, o.yca), ..o }
    }

    /// Consumes the samples of `codes` in order, their outputs into `out`
    /// (cleared first): each output is [`FxCalibrator::step`]'s, bit for
    /// bit. The angle is all that is left of a sample once the state has
    /// taken it, so the CORDICs of four samples run in lockstep
    /// ([`CordicTable::vector_lanes`]): the same results; a CORDIC lane
    /// about three times as fast as one alone, the whole step 1.1–1.25×
    /// in three criterion runs of four (the fourth a slow minute)
    /// (docs/io.md, "Measured after the parallel reader").
    pub fn step_block(&mut self, codes: &[(i64, i64)], out: &mut Vec<FxOutput>) {
        const LANES: usize = 4;
        out.clear();
        for part in codes.chunks(LANES) {
            let start = out.len();
            out.extend(part.iter().map(|&(x, y)| self.step_front(x, y)));
            match <&mut [FxOutput; LANES]>::try_from(&mut out[start..]) {
                Ok(o) => {
                    let t = self.cordic.vector_lanes(o.each_ref().map(|o| (o.xca, o.yca)), self.f.comp);
                    for (o, t) in o.iter_mut().zip(t) {
                        o.theta = t;
                    }
                }
                Err(_) => {
                    for o in &mut out[start..] {
                        o.theta = self.cordic.vector(o.xca, o.yca);
                    }
                }
            }
        }
    }

    /// [`FxCalibrator::step`] up to the angle: every output but `theta` (0).
    #[inline]
    fn step_front(&mut self, x: i64, y: i64) -> FxOutput {
        if let Some(tick) = self.seq.begin_sample() {
            let window = self.state;
            if let Some(s) = tick.swap_in {
                let old = self.state.f;
                self.state = s;
                self.noise.gap();
                if !tick.restart {
                    // The anchor move: round_shr((o_old − o_new)·g_old, GS + ED),
                    // added modulo 2^point (the RTL keeps it as one register).
                    let sh = self.gain_shift + self.cfg.est_drop_bits;
                    let pw = self.f.point;
                    let d = |o: i64, n: i64, g: u64| wrap_s(round_shr((o - n) as i128 * g as i128, sh), pw);
                    let (dx, dy) = (d(old.offset1, s.f.offset1, old.g1), d(old.offset2, s.f.offset2, old.g2));
                    self.regs.map_all(|(x, y)| (wrap_s(x as i128 + dx, pw) as i64, wrap_s(y as i128 + dy, pw) as i64));
                }
            }
            if tick.restart {
                self.regs.clear();
                self.gate.forget();
            }
            // The ramp (unless HOLD).
            if !self.seq.holding() {
                self.state.ramp(self.f.offset);
            }
            if let Some(covered) = tick.solve {
                let win = FxWindow {
                    sums: &self.sums,
                    extremes: &self.extremes,
                    noise: &self.noise,
                    covered,
                    ticks: tick.window_ticks,
                };
                let out = solver::solve(&win, &window, &self.state, self.seq.gear(), &self.cfg, &self.f);
                self.seq.set_pending(out);
            }
            if tick.solve.is_some() || tick.restart {
                self.sums = FxSums::default();
                self.extremes = Extremes::default();
                self.noise.restart();
            }
        }
        let x = x.clamp(self.code_min, self.code_max);
        let y = y.clamp(self.code_min, self.code_max);
        let a = &self.state.f;
        let of = self.cfg.offset_frac_bits;
        let xc = offset_sub(x, a.offset1, of);
        let yc = offset_sub(y, a.offset2, of);
        let (xca, yca) = match self.gain64 {
            Some(r) => (r.apply(xc * a.g1 as i64), r.apply(yc * a.g2 as i64)),
            None => (gain_mul(xc, a.g1, self.gain_shift, &self.f), gain_mul(yc, a.g2, self.gain_shift, &self.f)),
        };
        let saturated = x == self.code_min || x == self.code_max || y == self.code_min || y == self.code_max;
        let r2 = xca as i128 * xca as i128 + yca as i128 * yca as i128;
        let flags = if saturated {
            self.noise.gap();
            status::SATURATED
        } else if r2 < self.min_r2 {
            self.noise.gap();
            status::WEAK
        } else {
            let s = sector(xca, yca);
            self.seq.coverage.visit(s);
            self.noise.visit((xca, yca), r2, self.noise_step);
            if self.gate.pass((xca, yca), self.min_step) {
                self.extremes.visit((x, y));
                let ed = self.cfg.est_drop_bits;
                let p = match self.point64 {
                    Some(r) => (r.apply(xca), r.apply(yca)),
                    None => (
                        round_sat_shr(xca as i128, ed, self.f.point) as i64,
                        round_sat_shr(yca as i128, ed, self.f.point) as i64,
                    ),
                };
                accumulate(&mut self.regs, s, p, &mut self.sums, self.narrow);
            }
            0
        };
        FxOutput { theta: 0, xca, yca, xc, yc, status: self.seq.end_sample(flags) }
    }
}
