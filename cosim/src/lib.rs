//! Co-simulation of the amrcomp RTL (`hdl/rtl/`) under Verilator, driven
//! from Rust, for the bit-for-bit comparison with the fixed-point model.
//!
//! `build.rs` Verilates the RTL once per configuration in `configs/` and
//! links a small C++ shim, and single modules for the block tests
//! ([`block`]); [`Hdl`] wraps one
//! instance, which owns its own `VerilatedContext`, so instances can run in
//! parallel threads. Set `AMRCOMP_VCD=DIR` to dump a VCD of every instance
//! into `DIR/<config>-<n>.vcd`.

use std::ffi::{c_char, c_int, c_void, CString};
use std::sync::atomic::{AtomicUsize, Ordering};

use amrcomp_model::fxp::{Formats, FxFactors, FxOutput, PipelineConfig};

#[repr(C)]
#[derive(Default)]
struct RawOut {
    in_ready: u8,
    out_fire: u8,
    sol_start: u8,
    sol_done: u8,
    status: u16,
    theta: u64,
    xca: u64,
    yca: u64,
}

#[repr(C)]
#[derive(Default)]
struct RawFactors {
    offset1: u64,
    offset2: u64,
    g1: u64,
    g2: u64,
    t: u64,
    t1: u64,
    mean_r: u64,
}

struct Vtable {
    name: &'static str,
    toml: &'static str,
    new: unsafe extern "C" fn() -> *mut c_void,
    free: unsafe extern "C" fn(*mut c_void),
    trace: unsafe extern "C" fn(*mut c_void, *const c_char) -> c_int,
    reset: unsafe extern "C" fn(*mut c_void),
    cycle: unsafe extern "C" fn(*mut c_void, c_int, i64, i64, c_int, *mut RawOut),
    factors: unsafe extern "C" fn(*mut c_void, *mut RawFactors),
    run_direct: unsafe extern "C" fn(*mut c_void, *const i64, u64) -> u64,
}

pub mod block;
use block::BlockVt;

include!(concat!(env!("OUT_DIR"), "/bindings.rs"));

/// The configurations this crate was built for.
pub fn configs() -> Vec<&'static str> {
    VTABLES.iter().map(|v| v.name).collect()
}

/// A configuration's pipeline settings.
///
/// # Panics
/// Never for a name from [`configs`]: each was validated by the build.
pub fn config(name: &str) -> Option<PipelineConfig> {
    VTABLES.iter().find(|v| v.name == name).map(|v| toml::from_str(v.toml).expect("validated by build.rs"))
}

/// What one clock gave.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cycle {
    /// The input was consumed (in_valid and in_ready at the edge).
    pub consumed: bool,
    /// An output was taken (out_valid and out_ready at the edge).
    pub output: Option<FxOutput>,
    /// The solver's start_i was high in this clock (it starts at the edge).
    pub solver_start: bool,
    /// The solver's done_o was high in this clock.
    pub solver_done: bool,
}

static SERIAL: AtomicUsize = AtomicUsize::new(0);

/// One Verilated instance of the top.
pub struct Hdl {
    vt: &'static Vtable,
    inst: *mut c_void,
    cfg: PipelineConfig,
    /// Derived once: the output widths and the input code mask.
    f: Formats,
    mask: u64,
}

// The instance is only touched through &mut self; each owns its context.
unsafe impl Send for Hdl {}

fn sext(v: u64, bits: u32) -> i64 {
    let s = 64 - bits;
    ((v << s) as i64) >> s
}

impl Hdl {
    /// A fresh instance after reset, or `None` for an unknown configuration.
    pub fn new(name: &str) -> Option<Self> {
        let vt = VTABLES.iter().find(|v| v.name == name)?;
        let cfg = config(name)?;
        // SAFETY: the shim allocates and returns a valid instance.
        let inst = unsafe { (vt.new)() };
        let (f, mask) = (cfg.formats(), (1u64 << cfg.adc_bits) - 1);
        let h = Hdl { vt, inst, cfg, f, mask };
        if let Ok(dir) = std::env::var("AMRCOMP_VCD") {
            let n = SERIAL.fetch_add(1, Ordering::Relaxed);
            let _ = std::fs::create_dir_all(&dir);
            if let Ok(p) = CString::new(format!("{dir}/{name}-{n}.vcd")) {
                // SAFETY: valid instance and NUL-terminated path.
                unsafe { (vt.trace)(h.inst, p.as_ptr()) };
            }
        }
        Some(h)
    }

    /// The configuration.
    pub fn config(&self) -> &PipelineConfig {
        &self.cfg
    }

    /// Pulses the asynchronous reset.
    pub fn reset(&mut self) {
        // SAFETY: valid instance.
        unsafe { (self.vt.reset)(self.inst) }
    }

    /// One clock with the given input handshake signals.
    #[inline]
    pub fn cycle(&mut self, in_valid: bool, x: i64, y: i64, out_ready: bool) -> Cycle {
        let mut o = RawOut::default();
        let mask = self.mask;
        // SAFETY: valid instance and output struct.
        unsafe {
            (self.vt.cycle)(
                self.inst,
                in_valid as c_int,
                (x as u64 & mask) as i64,
                (y as u64 & mask) as i64,
                out_ready as c_int,
                &mut o,
            )
        };
        let f = &self.f;
        Cycle {
            consumed: in_valid && o.in_ready != 0,
            output: (o.out_fire != 0).then(|| FxOutput {
                theta: o.theta as u32,
                xca: sext(o.xca, f.comp),
                yca: sext(o.yca, f.comp),
                xc: 0,
                yc: 0,
                status: o.status,
            }),
            solver_start: o.sol_start != 0,
            solver_done: o.sol_done != 0,
        }
    }

    /// Streams `codes` through the clock loop written in C++ (no call
    /// across the FFI per cycle), input always valid and output always
    /// ready; returns the XOR of the θ outputs. For benchmarking the
    /// harness against itself.
    pub fn run_direct(&mut self, codes: &[(i64, i64)]) -> u64 {
        let mask = self.mask as i64;
        let flat: Vec<i64> = codes.iter().flat_map(|&(x, y)| [x & mask, y & mask]).collect();
        // SAFETY: valid instance; `flat` holds 2·len values.
        unsafe { (self.vt.run_direct)(self.inst, flat.as_ptr(), codes.len() as u64) }
    }

    /// The factor registers in force (the g, t and offset registers and
    /// mean(R); A1², A2² are internal and reported as 0).
    pub fn factors(&self) -> FxFactors {
        let mut r = RawFactors::default();
        // SAFETY: valid instance and output struct.
        unsafe { (self.vt.factors)(self.inst, &mut r) };
        let f = &self.f;
        FxFactors {
            offset1: sext(r.offset1, f.offset),
            offset2: sext(r.offset2, f.offset),
            g1: r.g1,
            g2: r.g2,
            t: r.t,
            t1: r.t1,
            a1sq: 0,
            a2sq: 0,
            mean_r: r.mean_r,
        }
    }
}

impl Drop for Hdl {
    fn drop(&mut self) {
        // SAFETY: the instance was allocated by the shim and is freed once.
        unsafe { (self.vt.free)(self.inst) }
    }
}
