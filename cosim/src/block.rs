//! Single RTL modules Verilated on their own (`build/blocks.rs`), driven
//! port by port from Rust for the block tests: each module against its
//! model twin, exhaustive at small widths and at random at the default
//! configuration's widths.

use std::ffi::{c_int, c_void};

/// One built variant: a module with its parameters and port names.
pub struct BlockVt {
    pub name: &'static str,
    pub module: &'static str,
    pub params: &'static [(&'static str, i64)],
    pub ports: &'static [&'static str],
    pub(crate) new: unsafe extern "C" fn() -> *mut c_void,
    pub(crate) free: unsafe extern "C" fn(*mut c_void),
    pub(crate) eval: unsafe extern "C" fn(*mut c_void),
    pub(crate) set: unsafe extern "C" fn(*mut c_void, c_int, *const u32) -> c_int,
    pub(crate) get: unsafe extern "C" fn(*mut c_void, c_int, *mut u32) -> c_int,
}

/// A Verilated instance of one block variant.
pub struct Block {
    vt: &'static BlockVt,
    inst: *mut c_void,
}

impl Block {
    /// A fresh instance of the variant `name` (see [`crate::BLOCKS`]).
    ///
    /// # Panics
    /// An unknown variant: the names are the build's, fixed in the tests.
    pub fn new(name: &str) -> Block {
        let vt = crate::BLOCKS.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no block variant {name}"));
        // SAFETY: the shim allocates an instance owned by this Block until drop.
        Block { vt, inst: unsafe { (vt.new)() } }
    }

    /// A parameter the variant was built with.
    ///
    /// # Panics
    /// A parameter the variant does not set.
    pub fn param(&self, name: &str) -> i64 {
        self.vt.params.iter().find(|p| p.0 == name).unwrap_or_else(|| panic!("{}: no parameter {name}", self.vt.name)).1
    }

    fn port(&self, name: &str) -> c_int {
        let i = self.vt.ports.iter().position(|p| *p == name);
        i.unwrap_or_else(|| panic!("{} ({}): no port {name}", self.vt.name, self.vt.module)) as c_int
    }

    /// Drives an input with the low `bits` bits of `v` (two's complement for
    /// a negative value).
    pub fn set(&mut self, name: &str, v: i128, bits: u32) {
        let m = if bits >= 128 { v as u128 } else { (v as u128) & ((1u128 << bits) - 1) };
        let w = [m as u32, (m >> 32) as u32, (m >> 64) as u32, (m >> 96) as u32];
        // SAFETY: four words, as the shim reads; the port index is the build's.
        unsafe { (self.vt.set)(self.inst, self.port(name), w.as_ptr()) };
    }

    /// A port's value, zero-extended.
    pub fn get(&self, name: &str) -> u128 {
        let mut w = [0u32; 4];
        // SAFETY: four words, as the shim writes.
        unsafe { (self.vt.get)(self.inst, self.port(name), w.as_mut_ptr()) };
        w.iter().rev().fold(0u128, |a, &x| (a << 32) | u128::from(x))
    }

    /// A port's value read as a signed `bits`-bit number.
    pub fn get_signed(&self, name: &str, bits: u32) -> i128 {
        let v = self.get(name) as i128;
        (v << (128 - bits)) >> (128 - bits)
    }

    /// Settles the combinational logic.
    pub fn eval(&mut self) {
        // SAFETY: a live instance.
        unsafe { (self.vt.eval)(self.inst) };
    }

    /// One clock of `clk_i`: the inputs as set settle, then the rising edge.
    pub fn clock(&mut self) {
        self.set("clk_i", 0, 1);
        self.eval();
        self.set("clk_i", 1, 1);
        self.eval();
    }

    /// An asynchronous reset pulse (`rst_ni` high, low, then high) between
    /// clocks. It starts high: a new instance's inputs are 0, and without a
    /// falling edge `always @(negedge rst_ni)` never resets (the registers
    /// would keep Verilator's zeros, not their reset values: the anchor
    /// LFSR's seed 0xACE1, found by the accumulate_fold block test).
    pub fn reset(&mut self) {
        self.set("clk_i", 0, 1);
        self.set("rst_ni", 1, 1);
        self.eval();
        self.set("rst_ni", 0, 1);
        self.eval();
        self.set("rst_ni", 1, 1);
        self.eval();
    }
}

impl Drop for Block {
    fn drop(&mut self) {
        // SAFETY: the instance is freed once, here.
        unsafe { (self.vt.free)(self.inst) };
    }
}
