//! The ADC of the sensor front end: signed two's-complement codes,
//! round-half-away-from-zero of `v / full_scale · 2^(bits−1)`, then
//! saturation to `[−2^(bits−1), 2^(bits−1) − 1]`.

use serde::{Deserialize, Serialize};

use crate::error::ModelError;

/// A signed ADC. Default: 16 bits, ±0.1 V (code = round(v / 0.1 · 2^15), saturated).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Adc {
    /// Word length, 2..=32.
    pub bits: u32,
    /// Full scale, V: code −2^(bits−1) stands for −full_scale_v.
    pub full_scale_v: f64,
}

impl Default for Adc {
    fn default() -> Self {
        Adc { bits: 16, full_scale_v: 0.1 }
    }
}

impl Adc {
    /// Checks the fields.
    ///
    /// # Errors
    /// [`ModelError::Field`] naming `adc.bits` or `adc.full_scale_v`.
    pub fn validate(&self) -> Result<(), ModelError> {
        if !(2..=32).contains(&self.bits) {
            return Err(ModelError::field("adc.bits", "must be in 2..=32"));
        }
        if !(self.full_scale_v.is_finite() && self.full_scale_v > 0.0) {
            return Err(ModelError::field("adc.full_scale_v", "must be > 0"));
        }
        Ok(())
    }

    /// Largest code, `2^(bits−1) − 1`.
    pub fn max_code(&self) -> i64 {
        (1i64 << (self.bits - 1)) - 1
    }

    /// Smallest code, `−2^(bits−1)`.
    pub fn min_code(&self) -> i64 {
        -(1i64 << (self.bits - 1))
    }

    /// Volts per code.
    pub fn lsb_v(&self) -> f64 {
        self.full_scale_v / (1i64 << (self.bits - 1)) as f64
    }

    /// The code of a voltage: round half away from zero, then saturate.
    /// NaN maps to 0.
    ///
    /// ```
    /// use amrcomp_model::Adc;
    /// let adc = Adc::default();
    /// assert_eq!(adc.code(0.05), 16384);
    /// assert_eq!(adc.code(1.0), 32767);
    /// assert_eq!(adc.code(-1.0), -32768);
    /// ```
    pub fn code(&self, v: f64) -> i64 {
        let x = (v / self.lsb_v()).round();
        if x.is_nan() {
            return 0;
        }
        (x.clamp(self.min_code() as f64, self.max_code() as f64)) as i64
    }

    /// The voltage a code stands for.
    pub fn volts(&self, code: i64) -> f64 {
        code as f64 * self.lsb_v()
    }

    /// True when a voltage lies at or beyond the largest or smallest code,
    /// i.e. the converter saturated (or would have) on it.
    pub fn is_saturated(&self, v: f64) -> bool {
        let c = v / self.lsb_v();
        c >= self.max_code() as f64 - 0.5 || c <= self.min_code() as f64 + 0.5
    }
}
