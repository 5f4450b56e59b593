//! The factor registers of the fixed-point pipeline, and their conversions
//! to volts and to `fixed` types.

use fixed::types::extra::{LeEqU64, Unsigned};
use fixed::{FixedI64, FixedU64};
use serde::Serialize;

use super::arith::{sat_s, smax, smin, umax};
use super::config::PipelineConfig;
use crate::control::drift::{Detector, RAMP_FRAC};
use crate::error::ModelError;
use crate::Factors;

/// Raw factor registers. Formats: offsets signed LSB·2^−OF; gains g = 1/t
/// unsigned 2.GF; t, t1 unsigned 2.TF; A1², A2², mean(R) unsigned
/// LSB²·2^−RF.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct FxFactors {
    pub offset1: i64,
    pub offset2: i64,
    pub g1: u64,
    pub g2: u64,
    pub t: u64,
    pub t1: u64,
    pub a1sq: u64,
    pub a2sq: u64,
    pub mean_r: u64,
}

/// Everything the solver hands to the swap: the factor registers, the
/// drift loop and what the gears keep (the fixed-point twin of
/// `online::solver::FactorState`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct FxState {
    pub f: FxFactors,
    /// The offsets' ramps per tick, signed `Formats::drift_o` bits in
    /// offset LSB·2^−16 ([`crate::control::drift::RAMP_FRAC`]), and the squared amplitudes' drift-loop
    /// accumulators (the sums of `x_E − W.x` since the acquisition, signed
    /// `Formats::drift_a` bits in register units, applied per window as
    /// `round_shr(v, drift_shift)`): o1, o2, A1², A2².
    pub drift: [i64; 4],
    /// The offsets' fraction registers below the offset LSB, unsigned
    /// `RAMP_FRAC` bits (0 after a swap).
    pub frac: [u32; 2],
    /// The offsets' drift detectors ([`crate::control::drift`]).
    pub detect: [Detector; 2],
    /// Deviation level of the estimate the factors came from (5 bits).
    pub level: u32,
    /// Tracking updates since the acquisition, saturated at 255 (8 bits).
    pub tracked: u32,
    /// Running mean of the deviation levels, eighths (8 bits).
    pub mean_level: u32,
}

impl FxState {
    /// The state after reset: `f`, no drift, level 0.
    pub fn initial(f: FxFactors) -> Self {
        FxState {
            f,
            drift: [0; 4],
            frac: [0; 2],
            detect: [Detector::default(); 2],
            level: 0,
            tracked: 0,
            mean_level: 0,
        }
    }

    /// One tick of the offsets' ramps (the calibrator's, unless HOLD; the
    /// RTL's `factor_regs`): `(o·2^RAMP_FRAC + frac) + v`, saturated to
    /// `offset_bits + RAMP_FRAC` bits, split back into the offset and its
    /// fraction.
    pub fn ramp(&mut self, offset_bits: u32) {
        for (i, o) in [&mut self.f.offset1, &mut self.f.offset2].into_iter().enumerate() {
            let ext = ((*o as i128) << RAMP_FRAC) + self.frac[i] as i128 + self.drift[i] as i128;
            let ext = sat_s(ext, offset_bits + RAMP_FRAC).0;
            *o = (ext >> RAMP_FRAC) as i64;
            self.frac[i] = (ext & ((1 << RAMP_FRAC) - 1)) as u32;
        }
    }
}

impl FxFactors {
    /// The factors after reset: no offset, t = t1 = g1 = g2 = 1,
    /// A1² = A2² = mean(R) = initial_amplitude².
    pub fn initial(cfg: &PipelineConfig) -> Self {
        let a = cfg.initial_amplitude_lsb as u64;
        let r = (a * a) << cfg.r_frac_bits;
        FxFactors {
            offset1: 0,
            offset2: 0,
            g1: 1 << cfg.gain_frac_bits,
            g2: 1 << cfg.gain_frac_bits,
            t: 1 << cfg.t_frac_bits,
            t1: 1 << cfg.t_frac_bits,
            a1sq: r,
            a2sq: r,
            mean_r: r,
        }
    }

    /// Checks every register against its format.
    ///
    /// # Errors
    /// [`ModelError::Field`] naming the register.
    pub fn check(&self, cfg: &PipelineConfig) -> Result<(), ModelError> {
        let f = cfg.formats();
        let s_ok = |v: i64, b: u32| (v as i128) >= smin(b) && (v as i128) <= smax(b);
        let u_ok = |v: u64, b: u32| (v as i128) <= umax(b);
        let checks = [
            ("offset1", s_ok(self.offset1, f.offset)),
            ("offset2", s_ok(self.offset2, f.offset)),
            ("g1", u_ok(self.g1, f.gain)),
            ("g2", u_ok(self.g2, f.gain)),
            ("t", u_ok(self.t, f.t)),
            ("t1", u_ok(self.t1, f.t)),
            ("a1sq", u_ok(self.a1sq, f.r)),
            ("a2sq", u_ok(self.a2sq, f.r)),
            ("mean_r", u_ok(self.mean_r, f.r)),
        ];
        match checks.iter().find(|c| !c.1) {
            Some((name, _)) => Err(ModelError::field(name, "outside its register format")),
            None => Ok(()),
        }
    }

    /// The same factors in volts (exact conversions of the integers).
    pub fn to_volts(&self, cfg: &PipelineConfig) -> Factors {
        let lsb = cfg.lsb_v();
        let p = |v: i64, f: u32| v as f64 * (-(f as f64)).exp2();
        Factors {
            offset1_v: p(self.offset1, cfg.offset_frac_bits) * lsb,
            offset2_v: p(self.offset2, cfg.offset_frac_bits) * lsb,
            t: p(self.t as i64, cfg.t_frac_bits),
            t1: p(self.t1 as i64, cfg.t_frac_bits),
            mean_r_v2: p(self.mean_r as i64, cfg.r_frac_bits) * lsb * lsb,
            // The fixed-point pipeline has no phase term yet.
            sin_alpha: 0.0,
        }
    }

    /// Offset `i` (1 or 2) as a `fixed` number of ADC LSBs, when `F` is
    /// the configured `offset_frac_bits`.
    ///
    /// # Errors
    /// [`ModelError::Field`] when `F` differs from the configuration.
    pub fn offset_fixed<F: LeEqU64>(&self, cfg: &PipelineConfig, i: u8) -> Result<FixedI64<F>, ModelError> {
        check_frac::<F>("offset_frac_bits", cfg.offset_frac_bits)?;
        Ok(FixedI64::from_bits(if i == 1 { self.offset1 } else { self.offset2 }))
    }

    /// Sets the offsets from `fixed` numbers of ADC LSBs (for instance
    /// factory values), when `F` is the configured `offset_frac_bits`.
    ///
    /// # Errors
    /// [`ModelError::Field`] when `F` differs or a value is outside the
    /// offset format.
    pub fn set_offsets_fixed<F: LeEqU64>(
        &mut self,
        cfg: &PipelineConfig,
        o1: FixedI64<F>,
        o2: FixedI64<F>,
    ) -> Result<(), ModelError> {
        check_frac::<F>("offset_frac_bits", cfg.offset_frac_bits)?;
        let mut n = *self;
        n.offset1 = o1.to_bits();
        n.offset2 = o2.to_bits();
        n.check(cfg)?;
        *self = n;
        Ok(())
    }

    /// Gain `g_i` (1 or 2) as a `fixed` number, when `F` is the configured
    /// `gain_frac_bits`.
    ///
    /// # Errors
    /// [`ModelError::Field`] when `F` differs from the configuration.
    pub fn gain_fixed<F: LeEqU64>(&self, cfg: &PipelineConfig, i: u8) -> Result<FixedU64<F>, ModelError> {
        check_frac::<F>("gain_frac_bits", cfg.gain_frac_bits)?;
        Ok(FixedU64::from_bits(if i == 1 { self.g1 } else { self.g2 }))
    }
}

/// Checks that a `fixed` type's fractional bits match a config field.
///
/// # Errors
/// [`ModelError::Field`] naming the field.
pub fn check_frac<F: Unsigned>(field: &str, bits: u32) -> Result<(), ModelError> {
    if F::U32 == bits {
        Ok(())
    } else {
        Err(ModelError::field(field, &format!("is {bits}, the fixed type has {} fractional bits", F::U32)))
    }
}

/// A θ code as a `fixed` fraction of 180° (`F` must be `angle_bits`).
///
/// # Errors
/// [`ModelError::Field`] when `F` differs from `angle_bits`.
pub fn theta_fixed<F: LeEqU64>(cfg: &PipelineConfig, code: u32) -> Result<FixedU64<F>, ModelError> {
    check_frac::<F>("angle_bits", cfg.angle_bits)?;
    Ok(FixedU64::from_bits(code as u64))
}

/// A θ code in degrees.
pub fn theta_code_deg(cfg: &PipelineConfig, code: u32) -> f64 {
    code as f64 * 180.0 / (1u64 << cfg.angle_bits) as f64
}
