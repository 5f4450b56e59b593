//! The command line, end to end: bad input gives a clear error naming the
//! file and line, exit code 2, no panic, and leaves existing outputs alone.

mod common;
use common::{amrcomp, stderr, write};

/// Runs `amrcomp run` on a CSV text; checks exit 2, the file name, the
/// expected words and that nothing panicked.
fn bad_csv(text: &str, expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let input = write(dir.path(), "bad.csv", text);
    let out = dir.path().join("out.csv");
    std::fs::write(&out, "precious\n").unwrap();
    let o = amrcomp(&["run", "--input", input.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "stderr: {e}");
    assert!(e.contains("bad.csv"), "no file name in: {e}");
    for w in expect {
        assert!(e.contains(w), "`{w}` missing in: {e}");
    }
    assert!(!e.contains("panicked"), "{e}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious\n", "existing output was touched");
}

#[test]
fn missing_column() {
    bad_csv("vout1,theta_deg\n0.01,3\n", &["line 1", "missing column `vout2`"]);
}

#[test]
fn not_a_number() {
    bad_csv("vout1,vout2\n0.01,0.02\n0.01,abc\n", &["line 3", "`abc` is not a number"]);
}

#[test]
fn nan_and_inf() {
    bad_csv("vout1,vout2\n0.01,0.02\nNaN,0.02\n", &["line 3", "not a finite number"]);
    bad_csv("vout1,vout2\n0.01,0.02\n0.01,0.02\n0.01,inf\n", &["line 4", "not a finite number"]);
}

#[test]
fn empty_file_and_header_only() {
    bad_csv("", &["empty file"]);
    bad_csv("vout1,vout2\n", &["no samples"]);
}

#[test]
fn short_row() {
    bad_csv("vout1,vout2,theta_deg\n0.01,0.02,3\n0.01\n", &["line 3", "missing field"]);
}

#[test]
fn missing_file() {
    let o = amrcomp(&["run", "--input", "/nonexistent/bad.csv"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/nonexistent/bad.csv"));
}

#[test]
fn bad_sensor_description_names_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "s.toml", "sample_rate_hz = 1e6\n[bridge1]\namplitude_v = 0.07\nbogus = 1\n");
    let o =
        amrcomp(&["simulate", "--sensor", s.to_str().unwrap(), "--out", dir.path().join("t.csv").to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("s.toml") && e.contains("line 4") && e.contains("bogus"), "{e}");
    let s = write(
        dir.path(),
        "r.toml",
        "sample_rate_hz = 1e6\n[bridge1]\namplitude_v = 0.07\n[bridge2]\namplitude_v = -1\n[[rotation]]\nkind = \"hold\"\nduration_s = 0.01\n",
    );
    let o =
        amrcomp(&["simulate", "--sensor", s.to_str().unwrap(), "--out", dir.path().join("t.csv").to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("bridge2.amplitude_v"), "{e}");
}

#[test]
fn bad_calibrator_config_names_field() {
    let dir = tempfile::tempdir().unwrap();
    let c = write(dir.path(), "c.toml", "window_len = 8\n");
    let t = write(dir.path(), "t.csv", "vout1,vout2\n0.01,0.02\n");
    let o = amrcomp(&["run", "--input", t.to_str().unwrap(), "--config", c.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("c.toml") && e.contains("window_len"), "{e}");
}

/// simulate → run → JSON with the documented keys; the examples parse.
#[test]
fn simulate_then_run_json() {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("t.csv");
    let o = amrcomp(&[
        "simulate",
        "--paper-case",
        "2",
        "--speed-hz",
        "1997",
        "--duration-s",
        "0.2",
        "--out",
        t.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("o.csv");
    let o = amrcomp(&[
        "run",
        "--input",
        t.to_str().unwrap(),
        "--json",
        "--out",
        out.to_str().unwrap(),
        "--config",
        "examples/calibrator.toml",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in
        ["samples", "updates", "offset_v", "t", "mean_r_v2", "error_deg", "settled_at_sample", "converged_at_sample"]
    {
        assert!(v.get(k).is_some(), "missing {k} in {v}");
    }
    assert_eq!(v["samples"], 200_000);
    let e = &v["error_deg"];
    let e3 = e["second_half"]["compensated"].as_f64().unwrap();
    let e1 = e["uncompensated"].as_f64().unwrap();
    assert!(e3 < e1 / 100.0, "{v}");
    // Scored from reset, against the oracle the simulated trace carries.
    assert_eq!(e["settle_reference"], "oracle");
    assert!(e["second_half"]["oracle"].as_f64().unwrap() <= e3);
    assert!(v["settled_at_sample"].as_u64().unwrap() < 20_000, "{v}");
    assert!(e["after_cycle_4"]["from_sample"].as_u64().unwrap() < 2_100, "{v}");
    let csv = std::fs::read_to_string(&out).unwrap();
    assert!(csv.starts_with("theta_deg,vout1ca,vout2ca,status\n"));
    assert_eq!(csv.lines().count(), 200_001);
    let o = amrcomp(&[
        "simulate",
        "--sensor",
        "examples/sensor.toml",
        "--duration-s",
        "0.01",
        "--speed-hz",
        "100",
        "--out",
        t.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn paper_json_has_tables() {
    let dir = tempfile::tempdir().unwrap();
    let o = amrcomp(&["paper", "--json", "--out", dir.path().to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let cases = v["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 5);
    for k in [
        "case",
        "offset_before_v",
        "offset_after_v",
        "amplitude_before_v",
        "amplitude_after_v",
        "error1_deg",
        "error2_deg",
        "error3_deg",
    ] {
        assert!(cases[0].get(k).is_some(), "missing {k}");
    }
    assert!(v["table6"].is_object());
    for f in ["report.md", "fig5_spectrum.svg", "fig6_lissajous.svg"] {
        assert!(dir.path().join(f).exists(), "{f} not written");
    }
}

mod corrupted {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

        /// One field of a valid trace replaced by junk: exit 2, and the
        /// message names the file, the line and the column.
        #[test]
        fn any_bad_field_is_named(rows in 1usize..40, at in 0usize..40, col in 0usize..3,
                                  junk in prop::sample::select(vec!["abc", "NaN", "inf", "-inf", "1e999", "", "0x10", "1.2.3"])) {
            let at = at % rows;
            let names = ["vout1", "vout2", "theta_deg"];
            let mut text = String::from("vout1,vout2,theta_deg\n");
            for r in 0..rows {
                let mut f = [format!("{}", 0.01 * r as f64), "-0.02".to_string(), format!("{r}")];
                if r == at {
                    f[col] = junk.to_string();
                }
                text.push_str(&f.join(","));
                text.push('\n');
            }
            let dir = tempfile::tempdir().unwrap();
            let input = write(dir.path(), "junk.csv", &text);
            let o = amrcomp(&["run", "--input", input.to_str().unwrap()]);
            let e = stderr(&o);
            prop_assert_eq!(o.status.code(), Some(2), "{}", e);
            let line = format!("line {}", at + 2);
            prop_assert!(e.contains("junk.csv") && e.contains(&line) && e.contains(names[col]), "{}", e);
            prop_assert!(!e.contains("panicked"), "{}", e);
        }
    }
}
