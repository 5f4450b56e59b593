//! Status codes, the thread's last error message, and the guard that keeps
//! panics and null pointers from crossing the boundary.

use std::cell::RefCell;
use std::ffi::{c_char, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// What a call returns.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AmrcompStatus {
    /// Success.
    AmrcompOk = 0,
    /// A pointer argument was NULL.
    AmrcompErrNull = 1,
    /// The configuration text is not valid UTF-8, not TOML of the right
    /// kind, or a field is out of its range (the message names it).
    AmrcompErrConfig = 2,
    /// A Rust panic was caught (a bug: please report the message); the
    /// calibrator must be freed.
    AmrcompErrPanic = 3,
    /// A sample is not a finite number (the f64 calibrator's volts).
    AmrcompErrInput = 4,
    /// A trace cannot be opened or has a bad line (the message names the
    /// file and line).
    AmrcompErrTrace = 5,
}

thread_local! {
    static LAST: RefCell<CString> = RefCell::new(CString::default());
}

/// The message of this thread's last failed call, or an empty string. The
/// pointer stays valid until this thread's next call into the library.
#[no_mangle]
pub extern "C" fn amrcomp_last_error() -> *const c_char {
    LAST.with(|l| l.borrow().as_ptr())
}

pub(crate) fn set_last(msg: &str) {
    // A NUL inside the message would cut it: shown as a space instead.
    let c = CString::new(msg.replace('\0', " ")).unwrap_or_default();
    LAST.with(|l| *l.borrow_mut() = c);
}

/// An error of a call: its code and message.
pub(crate) struct Fail(pub AmrcompStatus, pub String);

pub(crate) fn null(what: &str) -> Fail {
    Fail(AmrcompStatus::AmrcompErrNull, format!("{what} is NULL"))
}

/// Runs `f`, turning its error or its panic into a status code and the
/// thread's message.
pub(crate) fn guard(f: impl FnOnce() -> Result<(), Fail>) -> AmrcompStatus {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => {
            set_last("");
            AmrcompStatus::AmrcompOk
        }
        Ok(Err(Fail(code, msg))) => {
            set_last(&msg);
            code
        }
        Err(p) => {
            let m = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            set_last(&format!("panic in amrcomp: {m}"));
            AmrcompStatus::AmrcompErrPanic
        }
    }
}

/// The configuration text at `toml` (NULL: `None`).
///
/// # Safety
/// `toml` is NULL or a NUL-terminated string.
pub(crate) unsafe fn config_text<'a>(toml: *const c_char) -> Result<Option<&'a str>, Fail> {
    if toml.is_null() {
        return Ok(None);
    }
    // SAFETY: the caller passes a NUL-terminated string.
    let s = unsafe { std::ffi::CStr::from_ptr(toml) };
    s.to_str().map(Some).map_err(|e| Fail(AmrcompStatus::AmrcompErrConfig, format!("configuration: not UTF-8 ({e})")))
}
