//! `amrcomp explore`: outputs, and bad sweep files named by field.

use std::process::{Command, Output};

fn amrcomp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_amrcomp")).args(args).output().expect("run amrcomp")
}

fn sweep(dir: &std::path::Path, text: &str) -> String {
    let p = dir.join("s.toml");
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn sweep_writes_every_output_and_lists_rejected_points() {
    let dir = tempfile::tempdir().unwrap();
    let s = sweep(
        dir.path(),
        "[vary]\nest_drop_bits = [2, 4]\nwindow_len = [128, 1024]\n[evaluation]\nsamples = 120000\nstress = false\n",
    );
    let out = dir.path().join("x");
    let o = amrcomp(&["explore", "--sweep", &s, "--out", out.to_str().unwrap(), "--no-synth"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["results.csv", "results.json", "pareto.csv", "pareto.svg", "report.md"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert!(csv.contains("skipped (--no-synth)"));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("2 rejected") && report.contains("window_len"), "{report}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(v["rejected"].as_array().unwrap().len(), 2);
    let e = v["points"][0]["max_deg"].as_f64().unwrap();
    assert!(e > 0.0 && e < 0.002, "paper cases only: {e}");
}

#[test]
fn bad_sweeps_name_the_field() {
    let dir = tempfile::tempdir().unwrap();
    for (text, want) in [
        ("[vary]\nbogus_bits = [1]\n", "bogus_bits"),
        ("[vary]\nest_drop_bits = { from = 5, to = 2 }\n", "est_drop_bits: empty range"),
        ("[vary]\n", "names no field"),
        ("[vary]\nest_drop_bits = [1]\n[base]\nnope = 3\n", "nope"),
    ] {
        let s = sweep(dir.path(), text);
        let o = amrcomp(&["explore", "--sweep", &s, "--out", dir.path().join("y").to_str().unwrap(), "--no-synth"]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{text}: {e}");
        assert!(e.contains("s.toml") && e.contains(want), "{text}: {e}");
    }
}
