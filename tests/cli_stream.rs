//! `amrcomp run` streams the trace and scores it in bounded memory
//! (src/run_score.rs); its summary must be the in-memory scoring's,
//! `amrcomp_eval::eval`, bit for bit, for both engines and every kind of
//! trace (with the truth, with the true angle only, with neither).

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

use amrcomp_eval::eval;
use amrcomp_model::sensor::{Segment, Simulated};
use amrcomp_model::{CalibratorConfig, SensorSpec};
use serde_json::Value;

/// Writes `sim` as a trace CSV with the columns asked for, in the
/// shortest round-trip form `simulate` uses.
fn write_csv(path: &Path, sim: &Simulated, theta: bool, truth: bool) {
    let mut s = String::from("vout1,vout2");
    if theta {
        s.push_str(",theta_deg");
    }
    if truth {
        s.push_str(",true_offset1_v,true_offset2_v,true_amplitude1_v,true_amplitude2_v");
    }
    s.push('\n');
    let (tr, t) = (&sim.trace, &sim.truth);
    for i in 0..tr.len() {
        write!(s, "{},{}", tr.vout1[i], tr.vout2[i]).unwrap();
        if theta {
            write!(s, ",{}", tr.theta_deg.as_ref().unwrap()[i]).unwrap();
        }
        if truth {
            write!(s, ",{},{},{},{}", t.offset1_v[i], t.offset2_v[i], t.amplitude1_v[i], t.amplitude2_v[i]).unwrap();
        }
        s.push('\n');
    }
    std::fs::write(path, s).unwrap();
}

/// The JSON summary as text (serde_json's own float parser may be one ulp
/// off, so the comparison is of the printed text) and parsed.
fn cli_json(path: &Path, engine: &str) -> (String, Value) {
    let o = Command::new(env!("CARGO_BIN_EXE_amrcomp"))
        .args(["run", "--input", path.to_str().unwrap(), "--engine", engine, "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let v = serde_json::from_str(&text).unwrap();
    (text, v)
}

/// A noisy sensor with a reversal, a stand-still and a partial sweep, so
/// that cycles are uneven and CONVERGED comes late.
fn uneven() -> SensorSpec {
    let mut s = SensorSpec::simple(0.004, -0.003, 0.07, 0.055, 500.0, 200_000.0, 60_000);
    s.noise_rms_v = 2e-5;
    s.seed = 7;
    s.rotation = vec![
        Segment::Constant { speed_hz: 500.0, duration_s: 0.1 },
        Segment::Ramp { from_hz: 500.0, to_hz: -300.0, duration_s: 0.05 },
        Segment::Hold { duration_s: 0.01 },
        Segment::Sweep { from_deg: 10.0, to_deg: 120.0, period_s: 0.01, duration_s: 0.03 },
        Segment::Constant { speed_hz: 800.0, duration_s: 0.1 },
    ];
    s
}

#[test]
fn streamed_scores_are_the_in_memory_scores() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("paper case 2", amrcomp_eval::paper::case_sensor(&amrcomp_eval::paper::cases()[1], 2000.0, 40_000)),
        ("uneven", uneven()),
    ];
    for (name, spec) in cases {
        let sim = spec.simulate().unwrap();
        let float = eval::run(&sim.trace, &CalibratorConfig::default()).unwrap();
        let fixed = eval::run_fixed(&sim.trace, &Default::default()).unwrap();
        for (theta, truth) in [(true, true), (true, false), (false, false)] {
            let p = dir.path().join("t.csv");
            write_csv(&p, &sim, theta, truth);
            let tr =
                if theta { sim.trace.clone() } else { amrcomp_model::Trace { theta_deg: None, ..sim.trace.clone() } };
            let t = truth.then_some(&sim.truth);
            for (engine, run) in [("float", &float), ("fixed", &fixed.run)] {
                let (text, got) = cli_json(&p, engine);
                let want = eval::errors(&tr, run, t);
                let what = format!("{name}, theta {theta}, truth {truth}, engine {engine}");
                match want {
                    Some(e) => {
                        let w = format!("\"error_deg\":{}", serde_json::to_string(&e).unwrap());
                        assert!(text.contains(&w), "{what}: the CLI printed\n{text}\nthe in-memory scoring gives\n{w}");
                    }
                    None => assert!(got.get("error_deg").is_none(), "{what}: {text}"),
                }
                assert_eq!(got["converged_at_sample"], serde_json::to_value(run.converged_at).unwrap(), "{what}");
                assert_eq!(got["samples"], tr.len(), "{what}");
            }
        }
    }
}
