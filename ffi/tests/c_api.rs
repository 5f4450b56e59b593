//! The C ABI from C: `ffi/examples/stream.c` is compiled against the static
//! library and the committed header, fed ADC codes, and its printed outputs
//! and factors must equal the Rust model's, sample for sample; it also
//! checks reset, a refused configuration and a NULL calibrator itself.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use amrcomp_model::{FxCalibrator, PipelineConfig};

/// The folder of this test's binary (target/<profile>/deps), where cargo
/// built libamrcomp_ffi.a for it.
fn deps_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test binary path");
    exe.parent().expect("target/<profile>/deps/<test>").to_path_buf()
}

/// Codes of a rotating, offset, imbalanced and slightly non-orthogonal
/// bridge pair (about 97 samples a cycle).
fn codes(n: usize) -> Vec<(i64, i64)> {
    (0..n)
        .map(|i| {
            let p = i as f64 * std::f64::consts::TAU / 97.3;
            ((20_000.0 * p.cos() + 310.0).round() as i64, (16_500.0 * (p + 0.004).sin() - 215.0).round() as i64)
        })
        .collect()
}

#[test]
fn a_c_program_gets_the_models_outputs_and_factors() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let lib = deps_dir().join("libamrcomp_ffi.a");
    assert!(lib.exists(), "{} not built", lib.display());
    let dir = tempfile::tempdir().unwrap();
    let exe = dir.path().join("stream");
    let cc = Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()))
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(&exe)
        .arg(format!("-I{}", root.join("include").display()))
        .arg(root.join("examples/stream.c"))
        .arg(&lib)
        .args(["-lpthread", "-ldl", "-lm"])
        .output()
        .expect("a C compiler (cc)");
    assert!(cc.status.success(), "cc: {}", String::from_utf8_lossy(&cc.stderr));

    let input = codes(20_000);
    let mut child = Command::new(&exe).stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().unwrap();
    let text: String = input.iter().map(|(x, y)| format!("{x} {y}\n")).collect();
    child.stdin.take().unwrap().write_all(text.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "stream.c failed: {:?}", out.status);
    let got = String::from_utf8(out.stdout).unwrap();

    let mut cal = FxCalibrator::new(PipelineConfig::default()).unwrap();
    let mut want = String::new();
    let mut updates = 0;
    for &(x, y) in &input {
        let o = cal.step(x, y);
        updates += usize::from(o.status & amrcomp_model::status::UPDATED != 0);
        want += &format!("{} {} {} {} {} {}\n", o.theta, o.xca, o.yca, o.xc, o.yc, o.status);
    }
    let f = cal.factors();
    want += &format!(
        "factors {} {} {} {} {} {} {} {} {}\n",
        f.offset1, f.offset2, f.g1, f.g2, f.t, f.t1, f.a1sq, f.a2sq, f.mean_r
    );
    assert!(updates > 3, "the trace updates the factors ({updates} updates)");
    if got != want {
        let first = got.lines().zip(want.lines()).position(|(a, b)| a != b);
        panic!("the C program's outputs differ from the model's, first at line {first:?}");
    }
}
