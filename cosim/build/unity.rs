//! Unity builds of Verilator's generated C++: one translation unit that
//! includes every generated file, so that `verilated.h` and the model's
//! headers are parsed once per library rather than once per file (a block
//! variant's eight files compiled in 1.3 s of CPU instead of 10 s). The
//! files Verilator marks `__Slow` (construction, the initial evaluation)
//! and the VCD tracing code go into a second unit compiled at `-O1`, as
//! Verilator's own makefiles build them at `OPT_SLOW`; the per-clock code
//! at the caller's level.

use std::path::{Path, PathBuf};

use super::fail;

/// Whether `f` is code Verilator runs rarely (its `OPT_SLOW` files).
fn is_slow(f: &Path) -> bool {
    f.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.contains("__Slow") || n.contains("__Trace"))
}

/// Writes `dir/<stem>.cpp` including `files` (absolute paths).
fn unit(dir: &Path, stem: &str, files: &[&PathBuf]) -> PathBuf {
    let mut text = String::new();
    for f in files {
        let abs = f.canonicalize().unwrap_or_else(|e| fail(&format!("{}: {e}", f.display())));
        text.push_str(&format!("#include \"{}\"\n", abs.display()));
    }
    let p = dir.join(format!("{stem}.cpp"));
    std::fs::write(&p, text).unwrap_or_else(|e| fail(&format!("{}: {e}", p.display())));
    p
}

/// Compiles `files` into the static library `lib` in OUT_DIR: the fast
/// files at `opt`, the slow ones at 1, each group as one unit written into
/// `dir`. `base` carries the includes, defines and flags of both.
pub fn compile(base: &cc::Build, dir: &Path, files: &[PathBuf], opt: u32, lib: &str) {
    let (slow, fast): (Vec<&PathBuf>, Vec<&PathBuf>) = files.iter().partition(|f| is_slow(f));
    let mut objects = Vec::new();
    if !slow.is_empty() {
        let mut b = base.clone();
        b.opt_level(1).cargo_metadata(false).file(unit(dir, "unity_slow", &slow));
        objects = b.compile_intermediates();
    }
    let mut b = base.clone();
    b.opt_level(opt).cargo_metadata(false).file(unit(dir, "unity_fast", &fast)).objects(objects);
    b.compile(lib);
}
