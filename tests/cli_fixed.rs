//! The fixed-point commands end to end: config, run --engine fixed, golden.

use std::path::Path;
use std::process::{Command, Output};

use amrcomp_model::fxp::PipelineConfig;
use sha2::{Digest, Sha256};

fn amrcomp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_amrcomp")).args(args).output().expect("run amrcomp")
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn trace(dir: &Path) -> String {
    trace_of(dir, "0.12")
}

/// Paper case 5 at 2 kHz for `seconds`, into DIR/t.csv.
fn trace_of(dir: &Path, seconds: &str) -> String {
    let t = dir.join("t.csv");
    let o = amrcomp(&[
        "simulate",
        "--paper-case",
        "5",
        "--speed-hz",
        "2000",
        "--duration-s",
        seconds,
        "--out",
        t.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    t.to_str().unwrap().to_string()
}

#[test]
fn config_default_round_trips() {
    let o = amrcomp(&["config", "--default"]);
    assert!(o.status.success());
    let c: PipelineConfig = toml::from_str(&String::from_utf8(o.stdout).unwrap()).unwrap();
    assert_eq!(c, PipelineConfig::default());
}

#[test]
fn config_check_names_field_and_bound() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("c.toml");
    std::fs::write(&p, "clocks_per_sample = 1\nwindow_len = 128\n").unwrap();
    let o = amrcomp(&["config", "--check", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = err(&o);
    assert!(e.contains("c.toml") && e.contains("window_len") && e.contains("clocks the solver takes"), "{e}");
    // Between the parallel schedule and the folded minimum.
    std::fs::write(&p, "clocks_per_sample = 8\n").unwrap();
    let o = amrcomp(&["config", "--check", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = err(&o);
    assert!(e.contains("clocks_per_sample") && e.contains("at least 30"), "{e}");
    std::fs::write(&p, "adc_bits = 30\n").unwrap();
    let e = err(&amrcomp(&["config", "--check", p.to_str().unwrap()]));
    assert!(e.contains("adc_bits") && e.contains("8..=24"), "{e}");
    std::fs::write(&p, "adc_bits = 14\ninitial_amplitude_lsb = 5570\nmin_amplitude_lsb = 819\n").unwrap();
    let o = amrcomp(&["config", "--check", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", err(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("acc_pair_num"));
}

#[test]
fn run_fixed_json_has_raw_factors() {
    let dir = tempfile::tempdir().unwrap();
    let t = trace(dir.path());
    let o = amrcomp(&["run", "--input", &t, "--engine", "fixed", "--json"]);
    assert!(o.status.success(), "{}", err(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["raw_factors"]["g1"].is_u64(), "{v}");
    assert!(v["error_deg"]["second_half"]["compensated"].as_f64().unwrap() < 0.0015, "{v}");
}

#[test]
fn golden_vectors_are_consistent_and_verify() {
    let dir = tempfile::tempdir().unwrap();
    let t = trace(dir.path());
    let out = dir.path().join("g");
    let o = amrcomp(&["golden", "--input", &t, "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", err(&o));
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["samples"], 120_000);
    for f in m["files"].as_array().unwrap() {
        let name = f["file"].as_str().unwrap();
        let text = std::fs::read_to_string(out.join(name)).unwrap();
        assert_eq!(format!("{:x}", Sha256::digest(text.as_bytes())), f["sha256"].as_str().unwrap(), "{name}");
        let digits = f["hex_digits"].as_u64().unwrap() as usize;
        assert_eq!(text.lines().count() as u64, f["lines"].as_u64().unwrap(), "{name}");
        assert!(text.lines().all(|l| l.len() == digits && l.chars().all(|c| c.is_ascii_hexdigit())), "{name}");
        let width: u64 = f["layout"]["fields"].as_array().unwrap().iter().map(|x| x["bits"].as_u64().unwrap()).sum();
        assert_eq!(width, f["width_bits"].as_u64().unwrap());
    }
    assert!(m["factor_updates"].as_u64().unwrap() > 50);
    let o = amrcomp(&["golden", "--verify", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), "PASS 120000");
    // One flipped digit is found and named.
    let p = out.join("expected.hex");
    let mut text = std::fs::read_to_string(&p).unwrap();
    let at = text.len() / 2;
    let line_start = text[..at].rfind('\n').unwrap() + 1;
    let sample = text[..line_start].lines().count();
    let c = text.as_bytes()[line_start + 6];
    let flipped = if c == b'0' { "1" } else { "0" };
    text.replace_range(line_start + 6..line_start + 7, flipped);
    std::fs::write(&p, text).unwrap();
    let o = amrcomp(&["golden", "--verify", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(err(&o).contains(&format!("sample {sample}:")), "{}", err(&o));
}

/// A vector set damaged in any way a file can be fails `--verify`, with the
/// file (and line) named: a deleted, emptied or edited factors.hex, a
/// manifest whose sample count or checksum disagrees, an empty set.
#[test]
fn golden_verify_refuses_damaged_sets() {
    let dir = tempfile::tempdir().unwrap();
    let t = trace_of(dir.path(), "0.03");
    let good = dir.path().join("good");
    assert!(amrcomp(&["golden", "--input", &t, "--out", good.to_str().unwrap()]).status.success());
    let case = |name: &str, damage: &dyn Fn(&Path)| -> Output {
        let d = dir.path().join(name);
        std::fs::create_dir_all(&d).unwrap();
        for f in ["stimulus.hex", "expected.hex", "factors.hex", "manifest.json"] {
            std::fs::copy(good.join(f), d.join(f)).unwrap();
        }
        damage(&d);
        amrcomp(&["golden", "--verify", d.to_str().unwrap()])
    };
    let edit = |p: &Path, f: &dyn Fn(String) -> String| {
        let s = std::fs::read_to_string(p).unwrap();
        std::fs::write(p, f(s)).unwrap();
    };
    let o = case("intact", &|_| {});
    assert!(o.status.success(), "{}", err(&o));

    let o = case("deleted", &|d| std::fs::remove_file(d.join("factors.hex")).unwrap());
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("factors.hex: cannot read"), "{}", err(&o));

    let o = case("emptied", &|d| std::fs::write(d.join("factors.hex"), "").unwrap());
    assert_eq!(o.status.code(), Some(1));
    assert!(err(&o).contains("factors.hex: SHA-256") && err(&o).contains("factors.hex: 0 lines"), "{}", err(&o));

    // One digit of the third factor set (an update's g1 field) changed.
    let o = case("edited", &|d| {
        edit(&d.join("factors.hex"), &|s| {
            let mut lines: Vec<String> = s.lines().map(String::from).collect();
            let l = &mut lines[2];
            let c = if l.as_bytes()[20] == b'0' { "1" } else { "0" };
            l.replace_range(20..21, c);
            lines.join("\n") + "\n"
        })
    });
    assert_eq!(o.status.code(), Some(1));
    assert!(err(&o).contains("factors.hex line 3:"), "{}", err(&o));

    // The manifest claims fewer samples than the files hold.
    let o = case("samples", &|d| {
        edit(&d.join("manifest.json"), &|s| s.replacen("\"samples\": 30000", "\"samples\": 100", 1))
    });
    assert_eq!(o.status.code(), Some(1));
    assert!(err(&o).contains("30000 lines for 100 samples"), "{}", err(&o));

    // expected.hex edited and its checksum in the manifest updated to match:
    // the model comparison still finds the sample.
    let o = case("resealed", &|d| {
        let p = d.join("expected.hex");
        let old = format!("{:x}", Sha256::digest(std::fs::read(&p).unwrap()));
        edit(&p, &|s| {
            let mut b = s.into_bytes();
            let at = 20 * 1000 + 5; // line 1000 (0-based), digit 5
            b[at] = if b[at] == b'0' { b'1' } else { b'0' };
            String::from_utf8(b).unwrap()
        });
        let new = format!("{:x}", Sha256::digest(std::fs::read(&p).unwrap()));
        edit(&d.join("manifest.json"), &|s| s.replace(&old, &new));
    });
    assert_eq!(o.status.code(), Some(1));
    assert!(err(&o).contains("sample 1000:") && !err(&o).contains("SHA-256"), "{}", err(&o));

    // An empty set verifies nothing.
    let o = case("empty", &|d| {
        for f in ["stimulus.hex", "expected.hex"] {
            std::fs::write(d.join(f), "").unwrap();
        }
        edit(&d.join("manifest.json"), &|s| s.replacen("\"samples\": 30000", "\"samples\": 0", 1));
    });
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("empty vector set"), "{}", err(&o));
}
