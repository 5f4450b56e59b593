//! Bad input refused or reported (issue 12, items 5 and 7): repeated
//! columns and over-long rows, samples beyond the ADC's full scale,
//! simulation parameters that alias or overflow, and a settings file of the
//! wrong kind.

use std::path::Path;

mod common;
use common::{amrcomp, refused, stderr, write};

#[test]
fn repeated_column_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let t = write(dir.path(), "dup.csv", "vout1,vout2,vout1\n0.01,0.02,0.03\n");
    refused(
        &amrcomp(&["run", "--input", t.to_str().unwrap()]),
        &["dup.csv", "line 1", "`vout1` appears more than once"],
    );
    let v = dir.path().join("v");
    refused(&amrcomp(&["golden", "--input", t.to_str().unwrap(), "--out", v.to_str().unwrap()]), &["dup.csv"]);
}

#[test]
fn over_long_row_is_refused_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let t = write(dir.path(), "long.csv", "vout1,vout2\n0.01,0.02\n0.01,0.02\n0.01,0.02,0.5\n");
    refused(&amrcomp(&["run", "--input", t.to_str().unwrap()]), &["long.csv", "line 4", "3 fields, the header has 2"]);
}

#[test]
fn samples_beyond_full_scale_are_counted_and_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    // A trace in millivolts by mistake: 70 mV amplitude written as 70.
    let mut text = String::from("vout1,vout2\n");
    for i in 0..2000 {
        let p = i as f64 * 0.01;
        text.push_str(&format!("{},{}\n", 70.0 * p.cos(), 70.0 * p.sin()));
    }
    let t = write(dir.path(), "mv.csv", &text);
    for engine in ["float", "fixed"] {
        let o = amrcomp(&["run", "--input", t.to_str().unwrap(), "--engine", engine, "--json"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["saturated_samples"], 2000, "{v}");
        assert!(stderr(&o).contains("warning") && stderr(&o).contains("full scale"), "{}", stderr(&o));
        let o = amrcomp(&["run", "--input", t.to_str().unwrap(), "--engine", engine]);
        assert!(
            String::from_utf8_lossy(&o.stdout).contains("saturated     2000"),
            "{}",
            String::from_utf8_lossy(&o.stdout)
        );
    }
    // In range: counted as none, no warning.
    let t = write(dir.path(), "v.csv", "vout1,vout2\n0.07,0\n0,0.07\n-0.07,0\n0,-0.07\n");
    let o = amrcomp(&["run", "--input", t.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["saturated_samples"], 0);
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
}

#[test]
fn simulate_refuses_aliasing_and_overflowing_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.csv");
    let o = out.to_str().unwrap();
    let sim = |extra: &[&str]| {
        let mut a = vec!["simulate", "--paper-case", "1", "--out", o];
        a.extend_from_slice(extra);
        amrcomp(&a)
    };
    refused(&sim(&["--speed-hz", "1e308", "--duration-s", "0.001"]), &["speed_hz", "half the sample rate"]);
    refused(&sim(&["--speed-hz", "600000", "--duration-s", "0.001"]), &["speed_hz", "alias"]);
    // Finite parameters whose sum is not: an offset of 1e308 plus an amplitude of 1e308.
    refused(&sim(&["--offset1", "1e308", "--amplitude1", "1e308", "--no-adc"]), &["sample 0", "vout1", "overflow"]);
    assert!(!out.exists(), "a refused simulation wrote {o}");
    assert!(sim(&["--speed-hz", "400000", "--duration-s", "0.001"]).status.success());
}

#[test]
fn wrong_kind_of_settings_file_says_which_kind_it_is() {
    let dir = tempfile::tempdir().unwrap();
    let t = write(dir.path(), "t.csv", "vout1,vout2\n0.01,0.02\n");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cal = root.join("examples/calibrator.toml");
    let pipe = dir.path().join("pipe.toml");
    let o = amrcomp(&["config", "--default"]);
    std::fs::write(&pipe, &o.stdout).unwrap();
    let (ts, cs, ps) = (t.to_str().unwrap(), cal.to_str().unwrap(), pipe.to_str().unwrap());
    refused(
        &amrcomp(&["run", "--input", ts, "--engine", "fixed", "--config", cs]),
        &["calibrator settings", "--engine float"],
    );
    refused(&amrcomp(&["run", "--input", ts, "--config", ps]), &["pipeline configuration", "--engine fixed --config"]);
    let v = dir.path().join("v");
    refused(
        &amrcomp(&["golden", "--input", ts, "--config", cs, "--out", v.to_str().unwrap()]),
        &["calibrator settings"],
    );
    let sensor = root.join("examples/sensor.toml");
    refused(
        &amrcomp(&["run", "--input", ts, "--config", sensor.to_str().unwrap()]),
        &["sensor description", "simulate --sensor"],
    );
    refused(
        &amrcomp(&["simulate", "--sensor", ps, "--out", dir.path().join("x.csv").to_str().unwrap()]),
        &["pipeline configuration"],
    );
}

#[test]
fn initial_factors_out_of_range_are_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let t = write(dir.path(), "t.csv", "vout1,vout2\n0.01,0.02\n");
    let ok = "offset1_v = 0.001\noffset2_v = 0.0\nt = 1.0\nt1 = 1.0\nmean_r_v2 = 0.004624\n";
    let o = amrcomp(&[
        "run",
        "--input",
        t.to_str().unwrap(),
        "--config",
        write(dir.path(), "ok.toml", &format!("[initial]\n{ok}")).to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for (field, bad) in [
        ("initial.offset1_v", "offset1_v = 1e300"),
        ("initial.t", "t = 1e300"),
        ("initial.t1", "t1 = 0.001"),
        ("initial.mean_r_v2", "mean_r_v2 = 1e300"),
    ] {
        let key = bad.split(' ').next().unwrap();
        let body: String =
            ok.lines().map(|l| if l.starts_with(&format!("{key} ")) { bad } else { l }).collect::<Vec<_>>().join("\n");
        let c = write(dir.path(), "c.toml", &format!("[initial]\n{body}\n"));
        refused(
            &amrcomp(&["run", "--input", t.to_str().unwrap(), "--config", c.to_str().unwrap()]),
            &["c.toml", field],
        );
    }
}

/// A sensor of one constant speed, bridge 2 at `a2_v` volts.
fn constant_sensor(a2_v: f64, speed_hz: f64) -> String {
    format!(
        "sample_rate_hz = 1_000_000\nstart_deg = 10.0\nalpha_deg = 0.0\nnoise_rms_v = 20e-6\nseed = 1\n\
         [bridge1]\noffset_v = 3.0e-3\namplitude_v = 70.0e-3\nharmonics = []\n\
         [bridge2]\noffset_v = -2.0e-3\namplitude_v = {a2_v}\nharmonics = []\n\
         [adc]\nbits = 16\nfull_scale_v = 0.1\n\
         [[rotation]]\nkind = \"constant\"\nspeed_hz = {speed_hz}\nduration_s = 0.05\n"
    )
}

#[test]
fn a_weak_bridge_is_reported_as_the_cause_of_the_hold() {
    let dir = tempfile::tempdir().unwrap();
    // (bridge 2 amplitude, speed, the hold cause wanted): a 10:1 ratio
    // turning full cycles is weak; a stand-still is no coverage; a sound
    // sensor ends in no hold.
    for (a2, speed, want) in
        [(7.0e-3, 1000.0, Some("weak")), (52.5e-3, 0.0, Some("no_coverage")), (52.5e-3, 1000.0, None)]
    {
        let s = write(dir.path(), "s.toml", &constant_sensor(a2, speed));
        let t = dir.path().join("t.csv");
        let o = amrcomp(&["simulate", "--sensor", s.to_str().unwrap(), "--out", t.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
        for engine in ["float", "fixed"] {
            let o = amrcomp(&["run", "--input", t.to_str().unwrap(), "--engine", engine, "--json"]);
            assert!(o.status.success(), "{}", stderr(&o));
            let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
            assert_eq!(v["hold_cause"].as_str(), want, "{engine}, a2 {a2}, speed {speed}: {v}");
            assert_eq!(v["weak_samples"].as_u64().unwrap() > 0, want == Some("weak"), "{v}");
        }
        let o = amrcomp(&["run", "--input", t.to_str().unwrap()]);
        let text = String::from_utf8_lossy(&o.stdout);
        assert_eq!(text.contains("hold cause    weak signal"), want == Some("weak"), "{text}");
    }
}
