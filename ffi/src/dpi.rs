//! The functions SystemVerilog's DPI-C calls beside `amrcomp_fx_*`
//! (`hdl/dpi/amrcomp_dpi_pkg.sv`): the fixed-point step and factors with
//! every field through an `int64_t *` (a `longint` output), and a trace
//! reader that gives the configuration's ADC codes, sample by sample.

use std::ffi::{c_char, CStr};
use std::path::Path;

use amrcomp::trace_io::TraceReader;
use amrcomp_model::Adc;

use crate::error::{config_text, guard, null, AmrcompStatus, Fail};
use crate::fixed::{cal, config, AmrcompFx};

/// A trace being read, and the ADC that turns its volts into codes.
pub struct AmrcompTrace {
    rdr: TraceReader,
    adc: Adc,
}

/// # Safety
/// Each pointer is NULL or writable.
unsafe fn put(p: *mut i64, v: i64, what: &str) -> Result<(), Fail> {
    // SAFETY: the caller's contract.
    *unsafe { p.as_mut() }.ok_or_else(|| null(what))? = v;
    Ok(())
}

/// [`crate::amrcomp_fx_step`] with each output through a pointer: θ code,
/// xca, yca (the RTL's `out_theta_o`, `out_xca_o`, `out_yca_o`, signed) and
/// the status bits.
///
/// # Safety
/// `h` is NULL or a live calibrator; the outputs are NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_fx_step_dpi(
    h: *mut AmrcompFx,
    x: i64,
    y: i64,
    theta: *mut i64,
    xca: *mut i64,
    yca: *mut i64,
    status: *mut i64,
) -> AmrcompStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let c = unsafe { cal(h) }?;
        if theta.is_null() || xca.is_null() || yca.is_null() || status.is_null() {
            return Err(null("an output"));
        }
        let o = c.cal.step(x, y);
        // SAFETY: checked non-NULL; the caller's contract.
        unsafe {
            put(theta, i64::from(o.theta), "theta")?;
            put(xca, o.xca, "xca")?;
            put(yca, o.yca, "yca")?;
            put(status, i64::from(o.status), "status")
        }
    })
}

/// [`crate::amrcomp_fx_factors`] with each register through a pointer, in
/// the RTL's order: offset1, offset2, g1, g2, t, t1, mean(R) (then A1², A2²,
/// which the RTL does not output).
///
/// # Safety
/// `h` is NULL or a live calibrator; the outputs are NULL or writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn amrcomp_fx_factors_dpi(
    h: *mut AmrcompFx,
    offset1: *mut i64,
    offset2: *mut i64,
    g1: *mut i64,
    g2: *mut i64,
    t: *mut i64,
    t1: *mut i64,
    mean_r: *mut i64,
    a1sq: *mut i64,
    a2sq: *mut i64,
) -> AmrcompStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let f = unsafe { cal(h) }?.cal.factors();
        let u = |v: u64| i64::try_from(v).unwrap_or(i64::MAX);
        // SAFETY: the caller's contract (each checked non-NULL by put).
        unsafe {
            put(offset1, f.offset1, "offset1")?;
            put(offset2, f.offset2, "offset2")?;
            put(g1, u(f.g1), "g1")?;
            put(g2, u(f.g2), "g2")?;
            put(t, u(f.t), "t")?;
            put(t1, u(f.t1), "t1")?;
            put(mean_r, u(f.mean_r), "mean_r")?;
            put(a1sq, u(f.a1sq), "a1sq")?;
            put(a2sq, u(f.a2sq), "a2sq")
        }
    })
}

/// Opens the trace at `path` (CSV or `.npy`, as `amrcomp run --input`
/// takes; `-` is standard input) for the ADC of `config_toml` (a pipeline
/// configuration; NULL or empty: the default) and stores the reader at
/// `*out` (NULL there on failure).
///
/// # Safety
/// `path` is a NUL-terminated string; `config_toml` is NULL or one; `out`
/// points to a writable pointer.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_trace_open(
    path: *const c_char,
    config_toml: *const c_char,
    out: *mut *mut AmrcompTrace,
) -> AmrcompStatus {
    guard(|| {
        if out.is_null() {
            return Err(null("out"));
        }
        // SAFETY: `out` is writable (checked non-NULL; the caller's contract).
        unsafe { *out = std::ptr::null_mut() };
        if path.is_null() {
            return Err(null("path"));
        }
        // SAFETY: the caller passes a NUL-terminated string.
        let p = unsafe { CStr::from_ptr(path) }
            .to_str()
            .map_err(|e| Fail(AmrcompStatus::AmrcompErrTrace, format!("trace path: not UTF-8 ({e})")))?;
        // SAFETY: the caller's contract.
        let adc = config(unsafe { config_text(config_toml) }?)?.adc();
        let rdr = TraceReader::open(Path::new(p), &adc).map_err(|e| Fail(AmrcompStatus::AmrcompErrTrace, e.0))?;
        // SAFETY: as above.
        unsafe { *out = Box::into_raw(Box::new(AmrcompTrace { rdr, adc })) };
        Ok(())
    })
}

/// The next sample's ADC codes into `*x`, `*y` and 1 into `*more`, or 0
/// into `*more` at the end of the trace; a bad line is `AMRCOMP_ERR_TRACE`
/// with its file and line in the message.
///
/// # Safety
/// `h` is NULL or a live reader; the outputs are NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_trace_next(
    h: *mut AmrcompTrace,
    x: *mut i64,
    y: *mut i64,
    more: *mut i64,
) -> AmrcompStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let t = unsafe { h.as_mut() }.ok_or_else(|| null("trace"))?;
        if x.is_null() || y.is_null() || more.is_null() {
            return Err(null("an output"));
        }
        let s = t.rdr.next_sample().map_err(|e| Fail(AmrcompStatus::AmrcompErrTrace, e.0))?;
        // SAFETY: checked non-NULL; the caller's contract.
        unsafe {
            match s {
                Some(s) => {
                    put(x, t.adc.code(s.vout1), "x")?;
                    put(y, t.adc.code(s.vout2), "y")?;
                    put(more, 1, "more")
                }
                None => put(more, 0, "more"),
            }
        }
    })
}

/// Closes a trace (NULL is ignored).
///
/// # Safety
/// `h` is NULL or a pointer from [`amrcomp_trace_open`] not yet freed.
#[no_mangle]
pub unsafe extern "C" fn amrcomp_trace_free(h: *mut AmrcompTrace) {
    if !h.is_null() {
        // SAFETY: made by Box::into_raw in amrcomp_trace_open, freed once.
        drop(unsafe { Box::from_raw(h) });
    }
}
