//! Builds the RTL under Verilator for each configuration in `configs/`:
//! generates the configuration's Verilog header (`amrcomp_model::fxp::hdl`),
//! runs `verilator --cc`, and compiles the generated C++ with Verilator's
//! runtime and the `csrc/shim.cpp` extern "C" shim using the `cc` crate.
//! (The `verilated`/`verilator` crates do not build against Verilator 5.006;
//! this is the hand-rolled equivalent.)

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

#[path = "build/blocks.rs"]
mod blocks;
#[path = "build/cache.rs"]
mod cache;
#[path = "build/unity.rs"]
mod unity;

/// The files of `dir` whose extension is `ext`, sorted (a build that does
/// not depend on the order the file system lists them in).
fn files_with_ext(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| fail(&format!("{}: {e}", dir.display())))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == ext))
        .collect();
    v.sort();
    v
}

fn fail(msg: &str) -> ! {
    eprintln!("amrcomp-cosim: {msg}");
    std::process::exit(1);
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| fail("no CARGO_MANIFEST_DIR")));
    let out = PathBuf::from(std::env::var("OUT_DIR").unwrap_or_else(|_| fail("no OUT_DIR")));
    let rtl = root.join("../hdl/rtl");
    let verilator = std::env::var("VERILATOR").unwrap_or_else(|_| "verilator".into());
    let version = Command::new(&verilator)
        .arg("--version")
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
        .unwrap_or_else(|| {
            fail("verilator not found: install the Debian package `verilator` (apt-get install verilator)")
        });
    let vroot = Command::new(&verilator)
        .arg("--getenv")
        .arg("VERILATOR_ROOT")
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "/usr/share/verilator".into());
    let vinc = Path::new(&vroot).join("include");
    println!("cargo:rerun-if-changed={}", rtl.display());
    println!("cargo:rerun-if-changed={}", root.join("csrc").display());
    println!("cargo:rerun-if-changed={}", root.join("configs").display());
    println!("cargo:rerun-if-changed={}", root.join("build").display());
    println!("cargo:rerun-if-env-changed=VERILATOR");
    let sources = files_with_ext(&rtl, "v");
    let configs = files_with_ext(&root.join("configs"), "toml");
    // What every library is built from besides its own inputs: this script
    // (its flags) and the C++ shims.
    let mut common = cache::read_all(&[
        root.join("build.rs"),
        root.join("build/blocks.rs"),
        root.join("build/cache.rs"),
        root.join("build/unity.rs"),
    ]);
    common.extend(cache::read_all(&files_with_ext(&root.join("csrc"), "cpp")));
    common.extend(cache::read_all(&files_with_ext(&root.join("csrc"), "h")));
    let rtl_text = cache::read_all(&sources);
    let csrc = root.join("csrc");
    let mut cache = cache::Cache::new(&out, &version);

    let mut build = cc::Build::new();
    build.cpp(true).std("c++17").warnings(false).include(&vinc).include(vinc.join("vltstd"));
    build.define("VM_TRACE", "1").define("VM_TRACE_VCD", "1").flag_if_supported("-faligned-new");
    build.flag_if_supported("-fcf-protection=none").flag_if_supported("-Wno-unused-parameter");
    for f in ["verilated.cpp", "verilated_threads.cpp", "verilated_vcd_c.cpp"] {
        build.file(vinc.join(f));
    }
    let mut bindings = String::new();
    let mut names = Vec::new();
    for c in &configs {
        let name = c.file_stem().and_then(|s| s.to_str()).unwrap_or_else(|| fail("bad config name")).to_string();
        let text = std::fs::read_to_string(c).unwrap_or_else(|e| fail(&format!("{}: {e}", c.display())));
        let cfg: amrcomp_model::fxp::PipelineConfig =
            toml::from_str(&text).unwrap_or_else(|e| fail(&format!("{}: {e}", c.display())));
        if let Err(e) = cfg.validate() {
            fail(&format!("{}: {e}", c.display()));
        }
        let dir = out.join(&name);
        let header = amrcomp_model::fxp::hdl::header(&cfg);
        let prefix = format!("V{name}");
        let lib = format!("amrcomp_cosim_{name}");
        let key: [&[u8]; 3] = [&common, &rtl_text, header.as_bytes()];
        let (verilator, vinc, root, sources, name2, header2) =
            (&verilator, &vinc, &root, &sources, name.clone(), header.clone());
        cache.link(&lib.clone(), &key, move || {
            verilate_config(verilator, vinc, root, &dir, &header2, &prefix, &name2, sources, &lib)
        });
        let _ = writeln!(
            bindings,
            "extern \"C\" {{\n    fn amrcomp_{name}_new() -> *mut c_void;\n    fn amrcomp_{name}_free(s: *mut c_void);\n    \
             fn amrcomp_{name}_trace(s: *mut c_void, path: *const c_char) -> c_int;\n    fn amrcomp_{name}_reset(s: *mut c_void);\n    \
             fn amrcomp_{name}_cycle(s: *mut c_void, v: c_int, x: i64, y: i64, r: c_int, o: *mut RawOut);\n    \
             fn amrcomp_{name}_factors(s: *mut c_void, f: *mut RawFactors);\n    \
             fn amrcomp_{name}_run_direct(s: *mut c_void, xy: *const i64, n: u64) -> u64;\n}}\n\
             const VT_{up}: Vtable = Vtable {{ name: {name:?}, toml: {text:?}, new: amrcomp_{name}_new, free: amrcomp_{name}_free, \
             trace: amrcomp_{name}_trace, reset: amrcomp_{name}_reset, cycle: amrcomp_{name}_cycle, factors: amrcomp_{name}_factors, \
             run_direct: amrcomp_{name}_run_direct }};",
            up = name.to_uppercase()
        );
        names.push(name);
    }
    cache.link("amrcomp_verilated", &[&common], move || {
        build.opt_level(2).cargo_metadata(false).compile("amrcomp_verilated")
    });
    let default_header = amrcomp_model::fxp::hdl::header(&amrcomp_model::fxp::PipelineConfig::default());
    let ctx = blocks::Ctx { rtl: &rtl, csrc: &csrc, out: &out, verilator: &verilator, vinc: &vinc };
    bindings.push_str(&blocks::build(&ctx, &mut cache, &[&common, &rtl_text], &default_header));
    cache.finish(&out);
    println!("cargo:rustc-link-lib=stdc++");
    println!("cargo:rustc-link-lib=pthread");
    let table: Vec<String> = names.iter().map(|n| format!("VT_{}", n.to_uppercase())).collect();
    let _ = writeln!(bindings, "const VTABLES: &[Vtable] = &[{}];", table.join(", "));
    std::fs::write(out.join("bindings.rs"), bindings).unwrap_or_else(|e| fail(&format!("bindings: {e}")));
}

/// Verilates configuration `name` (its header `header`) into `dir/obj` and
/// compiles it with the shim into the static library `lib`.
#[allow(clippy::too_many_arguments)]
fn verilate_config(
    verilator: &str,
    vinc: &Path,
    root: &Path,
    dir: &Path,
    header: &str,
    prefix: &str,
    name: &str,
    sources: &[PathBuf],
    lib: &str,
) {
    let obj = dir.join("obj");
    // Start from an empty folder: Verilator names its C++ files by a
    // hash of their contents, so files of an earlier build would be
    // compiled beside the new ones.
    if obj.exists() {
        std::fs::remove_dir_all(&obj).unwrap_or_else(|e| fail(&format!("{}: {e}", obj.display())));
    }
    std::fs::create_dir_all(&obj).unwrap_or_else(|e| fail(&format!("{}: {e}", obj.display())));
    std::fs::write(dir.join("amrcomp_cfg.vh"), header).unwrap_or_else(|e| fail(&format!("header: {e}")));
    let st = Command::new(verilator)
        .args(["--cc", "-O3", "--trace", "-Wno-fatal", "--top-module", "amrcomp_top", "--prefix", prefix, "--Mdir"])
        .arg(&obj)
        .arg(format!("-I{}", dir.display()))
        .args(sources)
        .status()
        .unwrap_or_else(|e| fail(&format!("running verilator: {e}")));
    if !st.success() {
        fail(&format!("verilator failed on configuration {name}"));
    }
    let mut cpps = files_with_ext(&obj, "cpp");
    cpps.push(root.join("csrc/shim.cpp"));
    let mut b = cc::Build::new();
    b.cpp(true).std("c++17").warnings(false).include(vinc).include(vinc.join("vltstd")).include(&obj);
    b.define("VM_TRACE", "1").define("VM_TRACE_VCD", "1").flag_if_supported("-faligned-new");
    b.define("AMRCOMP_CFG", name).define("AMRCOMP_TOP", prefix);
    unity::compile(&b, dir, &cpps, 3, lib);
}
