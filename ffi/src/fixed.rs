//! `amrcomp_fx_*`: the fixed-point calibrator (`amrcomp_model::FxCalibrator`)
//! on ADC codes, whose every output is the RTL's, bit for bit.

use std::ffi::c_char;

use amrcomp_model::{FxCalibrator, FxFactors, FxOutput, PipelineConfig};

use crate::error::{config_text, guard, null, AmrcompStatus, Fail};

/// A fixed-point calibrator and the configuration it was made with.
pub struct AmrcompFx {
    pub(crate) cal: FxCalibrator,
    cfg: PipelineConfig,
}

/// One sample's outputs (the RTL's `theta_o`, `xca_o`, `yca_o`, `status_o`,
/// and the offset-compensated signals), as `expected.hex` holds them.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AmrcompFxOutput {
    /// θ code, unsigned `angle_bits`: 2^angle_bits is 180°.
    pub theta: u32,
    /// Compensated signals, signed LSB·2^−comp_frac_bits.
    pub xca: i64,
    pub yca: i64,
    /// Offset-compensated signals, signed LSB·2^−offset_frac_bits.
    pub xc: i64,
    pub yc: i64,
    /// Status bits (CONVERGED = bit 0, …: `amrcomp hdl-params` lists them).
    pub status: u16,
}

/// The factor registers in force (as `factors.hex` holds them).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AmrcompFxFactors {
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

impl From<FxOutput> for AmrcompFxOutput {
    fn from(o: FxOutput) -> Self {
        AmrcompFxOutput { theta: o.theta, xca: o.xca, yca: o.yca, xc: o.xc, yc: o.yc, status: o.status }
    }
}

impl From<FxFactors> for AmrcompFxFactors {
    fn from(f: FxFactors) -> Self {
        AmrcompFxFactors {
            offset1: f.offset1,
            offset2: f.offset2,
            g1: f.g1,
            g2: f.g2,
            t: f.t,
            t1: f.t1,
            a1sq: f.a1sq,
            a2sq: f.a2sq,
            mean_r: f.mean_r,
        }
    }
}

pub(crate) fn config(text: Option<&str>) -> Result<PipelineConfig, Fail> {
    let bad = |m: String| Fail(AmrcompStatus::AmrcompErrConfig, m);
    let cfg: PipelineConfig = match text {
        Some(t) => toml::from_str(t).map_err(|e| bad(format!("pipeline configuration: {}", e.message())))?,
        None => PipelineConfig::default(),
    };
    cfg.validate().map_err(|e| bad(format!("pipeline configuration: {e}")))?;
    Ok(cfg)
}

/// Makes a calibrator after reset from `config_toml` (a pipeline
/// configuration as `amrcomp config --default` prints; NULL: the default)
/// and stores it at `*out` (NULL there on failure).
///
/// # Safety
/// `config_toml` is NULL or a NUL-terminated string; `out` points to a
/// writable pointer.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_fx_new(config_toml: *const c_char, out: *mut *mut AmrcompFx) -> AmrcompStatus {
    guard(|| {
        if out.is_null() {
            return Err(null("out"));
        }
        // SAFETY: `out` is writable (checked non-NULL; the caller's contract).
        unsafe { *out = std::ptr::null_mut() };
        // SAFETY: the caller's contract.
        let cfg = config(unsafe { config_text(config_toml) }?)?;
        let cal = FxCalibrator::new(cfg.clone())
            .map_err(|e| Fail(AmrcompStatus::AmrcompErrConfig, format!("pipeline configuration: {e}")))?;
        // SAFETY: as above.
        unsafe { *out = Box::into_raw(Box::new(AmrcompFx { cal, cfg })) };
        Ok(())
    })
}

/// Releases a calibrator (NULL is ignored).
///
/// # Safety
/// `h` is NULL or a pointer from [`amrcomp_fx_new`] not yet freed.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_fx_free(h: *mut AmrcompFx) {
    if !h.is_null() {
        // SAFETY: made by Box::into_raw in amrcomp_fx_new, freed once.
        drop(unsafe { Box::from_raw(h) });
    }
}

/// # Safety
/// `h` is NULL or a live calibrator.
pub(crate) unsafe fn cal<'a>(h: *mut AmrcompFx) -> Result<&'a mut AmrcompFx, Fail> {
    // SAFETY: the caller's contract.
    unsafe { h.as_mut() }.ok_or_else(|| null("calibrator"))
}

/// Back to the state after reset (the initial factors, empty windows), with
/// the same configuration: what the RTL's `rst_ni` does.
///
/// # Safety
/// `h` is NULL or a live calibrator.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_fx_reset(h: *mut AmrcompFx) -> AmrcompStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let c = unsafe { cal(h) }?;
        c.cal = FxCalibrator::new(c.cfg.clone())
            .map_err(|e| Fail(AmrcompStatus::AmrcompErrConfig, format!("pipeline configuration: {e}")))?;
        Ok(())
    })
}

/// Consumes one sample (two ADC codes; codes beyond the ADC's range are
/// saturated to it, as the model does) and writes its outputs to `*out`.
///
/// # Safety
/// `h` is NULL or a live calibrator; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_fx_step(
    h: *mut AmrcompFx,
    x: i64,
    y: i64,
    out: *mut AmrcompFxOutput,
) -> AmrcompStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let c = unsafe { cal(h) }?;
        // SAFETY: the caller's contract.
        let o = unsafe { out.as_mut() }.ok_or_else(|| null("out"))?;
        *o = c.cal.step(x, y).into();
        Ok(())
    })
}

/// Consumes `n` samples (`x[i]`, `y[i]`) in order, the outputs into
/// `out[0..n]`: the same outputs as `n` calls of [`amrcomp_fx_step`].
///
/// # Safety
/// `h` is NULL or a live calibrator; `x`, `y` hold `n` values and `out`
/// room for `n` outputs (any may be NULL when `n` is 0).
#[no_mangle]
pub unsafe extern "C" fn amrcomp_fx_step_block(
    h: *mut AmrcompFx,
    x: *const i64,
    y: *const i64,
    n: usize,
    out: *mut AmrcompFxOutput,
) -> AmrcompStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let c = unsafe { cal(h) }?;
        if n == 0 {
            return Ok(());
        }
        if x.is_null() || y.is_null() || out.is_null() {
            return Err(null(if x.is_null() {
                "x"
            } else if y.is_null() {
                "y"
            } else {
                "out"
            }));
        }
        // SAFETY: the caller's contract: n values each.
        let (xs, ys, os) = unsafe {
            (std::slice::from_raw_parts(x, n), std::slice::from_raw_parts(y, n), std::slice::from_raw_parts_mut(out, n))
        };
        let codes: Vec<(i64, i64)> = xs.iter().copied().zip(ys.iter().copied()).collect();
        let mut got = Vec::with_capacity(n);
        c.cal.step_block(&codes, &mut got);
        for (o, g) in os.iter_mut().zip(got) {
            *o = g.into();
        }
        Ok(())
    })
}

/// The factor registers in force, into `*out`.
///
/// # Safety
/// `h` is NULL or a live calibrator; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_fx_factors(h: *const AmrcompFx, out: *mut AmrcompFxFactors) -> AmrcompStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let c = unsafe { h.as_ref() }.ok_or_else(|| null("calibrator"))?;
        // SAFETY: the caller's contract.
        let o = unsafe { out.as_mut() }.ok_or_else(|| null("out"))?;
        *o = c.cal.factors().into();
        Ok(())
    })
}
