//! `amrcomp_f64_*`: the f64 reference calibrator (`amrcomp_model::Calibrator`)
//! on bridge voltages.

use std::ffi::c_char;

use amrcomp_model::{Calibrator, CalibratorConfig, Factors, Output};

use crate::error::{config_text, guard, null, AmrcompStatus, Fail};

/// An f64 calibrator and the settings it was made with.
pub struct AmrcompF64 {
    cal: Calibrator,
    cfg: CalibratorConfig,
}

/// One sample's outputs: what `amrcomp run --out` writes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AmrcompF64Output {
    /// Compensated voltages (eq. 9, 10), V.
    pub vout1ca: f64,
    pub vout2ca: f64,
    /// Offset-only compensated voltages (eq. 5, 6), V.
    pub vout1c: f64,
    pub vout2c: f64,
    /// θ, degrees in [0, 180).
    pub theta_deg: f64,
    /// Status bits, as the fixed-point calibrator's.
    pub status: u16,
}

/// The factors in force.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AmrcompF64Factors {
    pub offset1_v: f64,
    pub offset2_v: f64,
    pub t: f64,
    pub t1: f64,
    pub mean_r_v2: f64,
    /// sin α of the phase term (0 with it off).
    pub sin_alpha: f64,
}

impl From<Output> for AmrcompF64Output {
    fn from(o: Output) -> Self {
        AmrcompF64Output {
            vout1ca: o.vout1ca,
            vout2ca: o.vout2ca,
            vout1c: o.vout1c,
            vout2c: o.vout2c,
            theta_deg: o.theta_deg,
            status: o.status,
        }
    }
}

impl From<Factors> for AmrcompF64Factors {
    fn from(f: Factors) -> Self {
        AmrcompF64Factors {
            offset1_v: f.offset1_v,
            offset2_v: f.offset2_v,
            t: f.t,
            t1: f.t1,
            mean_r_v2: f.mean_r_v2,
            sin_alpha: f.sin_alpha,
        }
    }
}

fn make(cfg: &CalibratorConfig) -> Result<Calibrator, Fail> {
    Calibrator::new(cfg.clone()).map_err(|e| Fail(AmrcompStatus::AmrcompErrConfig, format!("calibrator settings: {e}")))
}

fn finite(v1: f64, v2: f64, i: usize) -> Result<(), Fail> {
    if v1.is_finite() && v2.is_finite() {
        Ok(())
    } else {
        Err(Fail(AmrcompStatus::AmrcompErrInput, format!("sample {i}: vout1 {v1}, vout2 {v2}: not finite")))
    }
}

/// Makes a calibrator from `config_toml` (calibrator settings as
/// examples/calibrator.toml; NULL: the defaults) and stores it at `*out`
/// (NULL there on failure).
///
/// # Safety
/// `config_toml` is NULL or a NUL-terminated string; `out` points to a
/// writable pointer.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_f64_new(config_toml: *const c_char, out: *mut *mut AmrcompF64) -> AmrcompStatus {
    guard(|| {
        if out.is_null() {
            return Err(null("out"));
        }
        // SAFETY: `out` is writable (checked non-NULL; the caller's contract).
        unsafe { *out = std::ptr::null_mut() };
        // SAFETY: the caller's contract.
        let cfg: CalibratorConfig = match unsafe { config_text(config_toml) }? {
            Some(t) => toml::from_str(t)
                .map_err(|e| Fail(AmrcompStatus::AmrcompErrConfig, format!("calibrator settings: {}", e.message())))?,
            None => CalibratorConfig::default(),
        };
        let cal = make(&cfg)?;
        // SAFETY: as above.
        unsafe { *out = Box::into_raw(Box::new(AmrcompF64 { cal, cfg })) };
        Ok(())
    })
}

/// Releases a calibrator (NULL is ignored).
///
/// # Safety
/// `h` is NULL or a pointer from [`amrcomp_f64_new`] not yet freed.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_f64_free(h: *mut AmrcompF64) {
    if !h.is_null() {
        // SAFETY: made by Box::into_raw in amrcomp_f64_new, freed once.
        drop(unsafe { Box::from_raw(h) });
    }
}

/// # Safety
/// `h` is NULL or a live calibrator.
unsafe fn cal<'a>(h: *mut AmrcompF64) -> Result<&'a mut AmrcompF64, Fail> {
    // SAFETY: the caller's contract.
    unsafe { h.as_mut() }.ok_or_else(|| null("calibrator"))
}

/// Back to the state after construction, with the same settings.
///
/// # Safety
/// `h` is NULL or a live calibrator.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_f64_reset(h: *mut AmrcompF64) -> AmrcompStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let c = unsafe { cal(h) }?;
        c.cal = make(&c.cfg)?;
        Ok(())
    })
}

/// Consumes one sample (volts) and writes its outputs to `*out`; a
/// non-finite voltage is refused (`AMRCOMP_ERR_INPUT`) and changes nothing.
///
/// # Safety
/// `h` is NULL or a live calibrator; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_f64_step(
    h: *mut AmrcompF64,
    vout1: f64,
    vout2: f64,
    out: *mut AmrcompF64Output,
) -> AmrcompStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let c = unsafe { cal(h) }?;
        // SAFETY: the caller's contract.
        let o = unsafe { out.as_mut() }.ok_or_else(|| null("out"))?;
        finite(vout1, vout2, 0)?;
        *o = c.cal.step(vout1, vout2).into();
        Ok(())
    })
}

/// Consumes `n` samples in order, the outputs into `out[0..n]`. A block
/// holding a non-finite voltage is refused whole, before any sample is
/// taken (the message names the first).
///
/// # Safety
/// `h` is NULL or a live calibrator; `vout1`, `vout2` hold `n` values and
/// `out` room for `n` outputs (any may be NULL when `n` is 0).
#[no_mangle]
pub unsafe extern "C" fn amrcomp_f64_step_block(
    h: *mut AmrcompF64,
    vout1: *const f64,
    vout2: *const f64,
    n: usize,
    out: *mut AmrcompF64Output,
) -> AmrcompStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let c = unsafe { cal(h) }?;
        if n == 0 {
            return Ok(());
        }
        if vout1.is_null() || vout2.is_null() || out.is_null() {
            return Err(null(if vout1.is_null() {
                "vout1"
            } else if vout2.is_null() {
                "vout2"
            } else {
                "out"
            }));
        }
        // SAFETY: the caller's contract: n values each.
        let (v1, v2, os) = unsafe {
            (
                std::slice::from_raw_parts(vout1, n),
                std::slice::from_raw_parts(vout2, n),
                std::slice::from_raw_parts_mut(out, n),
            )
        };
        for (i, (&a, &b)) in v1.iter().zip(v2).enumerate() {
            finite(a, b, i)?;
        }
        for ((o, &a), &b) in os.iter_mut().zip(v1).zip(v2) {
            *o = c.cal.step(a, b).into();
        }
        Ok(())
    })
}

/// The factors in force, into `*out`.
///
/// # Safety
/// `h` is NULL or a live calibrator; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_f64_factors(h: *const AmrcompF64, out: *mut AmrcompF64Factors) -> AmrcompStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let c = unsafe { h.as_ref() }.ok_or_else(|| null("calibrator"))?;
        // SAFETY: the caller's contract.
        let o = unsafe { out.as_mut() }.ok_or_else(|| null("out"))?;
        *o = c.cal.factors().into();
        Ok(())
    })
}
