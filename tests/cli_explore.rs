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
        "[base]\nclocks_per_sample = 1\n[vary]\nest_drop_bits = [2, 4]\nwindow_len = [128, 1024]\n[evaluation]\nsamples = 120000\nstress = false\n",
    );
    let out = dir.path().join("x");
    // Off a terminal, plain progress lines (every step at a period of 0 s).
    let o = amrcomp_env(
        &["explore", "--sweep", &s, "--out", out.to_str().unwrap(), "--no-synth"],
        ("AMRCOMP_PROGRESS_PERIOD_S", "0"),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("amrcomp: explore: 1 of 2 points (50 %)") && err.contains("2 of 2 points (100 %)"), "{err}");
    for f in
        ["results.csv", "results.json", "pareto.csv", "pareto.svg", "pareto_asic.csv", "pareto_asic.svg", "report.md"]
    {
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
    // The excess over the oracle leaves out the harmonics both see.
    let x = v["points"][0]["excess_max_deg"].as_f64().unwrap();
    assert!(x > 0.0 && x < e, "excess {x} against max {e}");
}

#[test]
fn bad_sweeps_name_the_field() {
    let dir = tempfile::tempdir().unwrap();
    for (text, want) in [
        ("[vary]\nbogus_bits = [1]\n", "bogus_bits"),
        ("[vary]\nest_drop_bits = { from = 5, to = 2 }\n", "est_drop_bits: empty range"),
        ("[vary]\n", "names no field"),
        ("[vary]\nest_drop_bits = [1]\n[base]\nnope = 3\n", "nope"),
        // Issue 12: shapes, unknown range keys, sizes before allocation, the right field.
        ("[vary]\nest_drop_bits = { from = 1, to = 3, stride = 2 }\n", "unknown key `stride` in a range"),
        ("[vary]\nest_drop_bits = \"abc\"\n", "expected a list of integers"),
        ("[vary]\nest_drop_bits = { from = 1 }\n", "a range needs `to`"),
        ("[vary]\nest_drop_bits = [1, -2]\n", "element 1: -2 is not in"),
        ("[vary]\nest_drop_bits = { from = 0, to = 4000000000 }\n", "4000000001 values, more than --max-points 10000"),
        (
            "[vary]\nest_drop_bits = { from = 0, to = 199 }\ncordic_iterations = { from = 0, to = 99 }\n",
            "20000 points (100 cordic_iterations × 200 est_drop_bits), more than --max-points 10000",
        ),
        ("[vary]\nest_drop_bits = [1]\n[evaluation]\nsamples = 1000000000000\n", "evaluation.samples"),
    ] {
        let s = sweep(dir.path(), text);
        let o = amrcomp(&["explore", "--sweep", &s, "--out", dir.path().join("y").to_str().unwrap(), "--no-synth"]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{text}: {e}");
        assert!(e.contains("s.toml") && e.contains(want), "{text}: {e}");
    }
}

fn amrcomp_env(args: &[&str], env: (&str, &str)) -> Output {
    Command::new(env!("CARGO_BIN_EXE_amrcomp")).args(args).env(env.0, env.1).output().expect("run amrcomp")
}

#[test]
#[cfg_attr(not(feature = "hdl-tests"), ignore = "runs Yosys and Verilator: cargo test --features hdl-tests")]
fn missing_tools_leave_the_accuracy_sweep_running_and_say_why() {
    let dir = tempfile::tempdir().unwrap();
    let s = sweep(dir.path(), "[vary]\nest_drop_bits = [2, 4]\n[evaluation]\nsamples = 120000\nstress = false\n");
    let out = dir.path().join("x");
    let o = amrcomp_env(
        &["explore", "--sweep", &s, "--out", out.to_str().unwrap()],
        ("AMRCOMP_YOSYS", "/nonexistent/yosys"),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert!(csv.lines().skip(1).all(|l| l.ends_with("/nonexistent/yosys not found (apt-get install yosys)")), "{csv}");

    // nextpnr missing: the synthesis counts (here from a seeded cache) stay,
    // the Fmax column is empty and the note says why.
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let cache = dir.path().join("cache");
    std::fs::create_dir_all(&cache).unwrap();
    for p in v["points"].as_array().unwrap() {
        let key = p["config_hash"].as_str().unwrap();
        std::fs::write(
            cache.join(format!("{key}.json")),
            r#"{"cells":10,"lut4":7,"carry":3,"ff":2,"dsp":1,"bram":0,"transistors":40,"asic_ge":22}"#,
        )
        .unwrap();
    }
    let o = amrcomp_env(
        &["explore", "--sweep", &s, "--out", out.to_str().unwrap(), "--fmax", "--cache", cache.to_str().unwrap()],
        ("AMRCOMP_NEXTPNR_ICE40", "/nonexistent/nextpnr-ice40"),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    for l in csv.lines().skip(1) {
        assert!(l.contains(",10,7,3,2,1,0,40,22,,,32,,,fmax: /nonexistent/nextpnr-ice40 not found"), "{l}");
        assert!(l.contains("; sta: no iCE40 netlist in"), "{l}");
    }
}

/// Every line of a printed configuration: a comment or `field = integer`.
fn is_config_toml(text: &str) -> bool {
    text.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#')).all(|l| {
        let mut kv = l.split(" = ");
        matches!((kv.next(), kv.next().map(|v| v.parse::<u64>())), (Some(_), Some(Ok(_))))
    })
}

#[test]
#[cfg_attr(not(feature = "hdl-tests"), ignore = "runs Yosys and Verilator: cargo test --features hdl-tests")]
fn target_search_prints_only_a_verified_config_that_meets_the_target() {
    use amrcomp_explore as explore;
    let dir = tempfile::tempdir().unwrap();
    let s = sweep(
        dir.path(),
        "[vary]\ncordic_iterations = { from = 8, to = 20 }\nangle_bits = [12, 20]\n\
         [evaluation]\nsamples = 120000\nstress = false\n",
    );
    let out = dir.path().join("search");
    let o =
        amrcomp(&["explore", "--target-error", "0.01", "--sweep", &s, "--out", out.to_str().unwrap(), "--no-synth"]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(is_config_toml(&stdout), "stdout holds only the config: {stdout}");
    let cfg: amrcomp_model::fxp::PipelineConfig = toml::from_str(&stdout).unwrap();
    cfg.validate().unwrap();
    assert_eq!(std::fs::read_to_string(out.join("config.toml")).unwrap(), stdout);
    assert!((8..=20).contains(&cfg.cordic_iterations) && (12..=20).contains(&cfg.angle_bits));
    assert!(cfg.cordic_iterations < 20 || cfg.angle_bits < 20, "a 0.01° target leaves room to narrow: {cfg:?}");
    // Fields not searched keep their defaults.
    let d = amrcomp_model::fxp::PipelineConfig::default();
    assert_eq!((cfg.comp_frac_bits, cfg.window_len), (d.comp_frac_bits, d.window_len));
    // The result meets the target on the search set, scored independently.
    let mut set = explore::default_set(120_000);
    set.retain(|t| t.name.starts_with("paper-case"));
    let a = explore::accuracy(&cfg, &explore::prepare(&set).unwrap()).unwrap();
    // (Errors over the second half of each trace; a 0.01° target allows an
    // angle coarser than the oracle-relative settle bound, which is asked
    // for only with --max-settle-cycles.)
    assert!(a.max_deg <= 0.01, "{a:?}");
    // Each field stopped where one step narrower missed the target (on the
    // search set, or in the full evaluation), or at the end of its range.
    let trail = std::fs::read_to_string(out.join("trail.csv")).unwrap();
    for (field, v, end) in [("cordic_iterations", cfg.cordic_iterations, 8), ("angle_bits", cfg.angle_bits, 12)] {
        let missed = trail.lines().any(|l| {
            let c: Vec<&str> = l.split(',').collect();
            c.len() > 9 && c[2] == field && c[3].parse::<u32>().is_ok_and(|x| x < v) && c[9] == "false"
        });
        let widened = trail.lines().any(|l| l.contains(&format!(",widen,{field},{v},")));
        assert!(v == end || missed || widened, "{field} = {v}: nothing narrower was refused\n{trail}");
    }
    let trail = std::fs::read_to_string(out.join("trail.csv")).unwrap();
    assert!(trail.starts_with("eval,phase,field,value,max_deg") && trail.lines().count() > 5, "{trail}");
    let md = std::fs::read_to_string(out.join("search.md")).unwrap();
    assert!(md.contains("Co-simulation: RTL matched the model on all"), "{md}");
}

#[test]
#[cfg_attr(not(feature = "hdl-tests"), ignore = "runs Yosys and Verilator: cargo test --features hdl-tests")]
fn target_search_rejects_bad_input_and_says_when_no_config_exists() {
    let dir = tempfile::tempdir().unwrap();
    let o_dir = dir.path().join("z");
    let out = o_dir.to_str().unwrap();
    let o = amrcomp_env(
        &["explore", "--target-error", "0.01", "--out", out],
        ("AMRCOMP_VERILATOR", "/nonexistent/verilator"),
    );
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("/nonexistent/verilator not found") && e.contains("--no-cosim") && o.stdout.is_empty(), "{e}");
    let o = amrcomp(&["explore", "--target-error=-1", "--out", out]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--target-error"));
    let s = sweep(dir.path(), "[vary]\nwindow_len = [128, 256]\n");
    let o = amrcomp(&["explore", "--target-error", "0.01", "--sweep", &s, "--out", out]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("s.toml: vary.window_len: not a word length"), "{e}");
    let s = sweep(dir.path(), "[vary]\nangle_bits = [12, 20]\n[evaluation]\nsamples = 120000\nstress = false\n");
    let o = amrcomp(&["explore", "--target-error", "0.000001", "--sweep", &s, "--out", out, "--no-synth"]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("even the wide start misses the target") && o.stdout.is_empty(), "{e}");
}

#[test]
fn target_search_without_yosys_still_finds_a_config_and_says_what_is_missing() {
    let dir = tempfile::tempdir().unwrap();
    let s = sweep(
        dir.path(),
        "[vary]\nangle_bits = { from = 10, to = 20 }\n[evaluation]\nsamples = 120000\nstress = false\n",
    );
    let out = dir.path().join("s");
    let o = amrcomp_env(
        &[
            "explore",
            "--target-error",
            "0.02",
            "--metric",
            "excess",
            "--sweep",
            &s,
            "--out",
            out.to_str().unwrap(),
            "--no-cosim",
        ],
        ("AMRCOMP_YOSYS", "/nonexistent/yosys"),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let cfg: amrcomp_model::fxp::PipelineConfig = toml::from_str(&String::from_utf8_lossy(&o.stdout)).unwrap();
    assert!((10..20).contains(&cfg.angle_bits), "{}", cfg.angle_bits);
    let md = std::fs::read_to_string(out.join("search.md")).unwrap();
    assert!(md.contains("Synthesis of the result: /nonexistent/yosys not found"), "{md}");
    assert!(md.contains("Co-simulation: skipped (--no-cosim)"), "{md}");
    assert!(md.starts_with("# Target-error search: excess_max_deg ≤ 0.02°"), "{md}");
}

#[test]
#[cfg_attr(not(feature = "hdl-tests"), ignore = "runs Yosys and Verilator: cargo test --features hdl-tests")]
fn the_example_sweep_files_run() {
    let root = env!("CARGO_MANIFEST_DIR");
    let dir = tempfile::tempdir().unwrap();
    for (file, points) in [("sweep.toml", 12), ("sweep-sensor.toml", 15)] {
        let out = dir.path().join(file);
        let s = format!("{root}/examples/{file}");
        let o = amrcomp(&["explore", "--sweep", &s, "--out", out.to_str().unwrap(), "--no-synth"]);
        assert!(o.status.success(), "{file}: {}", String::from_utf8_lossy(&o.stderr));
        let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
        assert_eq!(csv.lines().count(), points + 1, "{file}: {csv}");
    }
    // The search's example set loads (an unreachable target stops after the
    // wide start's evaluation).
    let s = format!("{root}/examples/search-paper.toml");
    let o = amrcomp(&["explore", "--target-error", "0.0001", "--sweep", &s, "--out", dir.path().to_str().unwrap()]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.code() == Some(1) && e.contains("even the wide start misses"), "{e}");
}

/// `--sample-rate` fixes the schedule to the most folded one that reaches the
/// rate at `--clock-mhz`, says so in search.md, and refuses a rate the clock
/// cannot take, a schedule also set in the sweep and a rate without a clock.
#[test]
fn target_search_takes_a_required_sample_rate() {
    let dir = tempfile::tempdir().unwrap();
    let s = sweep(dir.path(), "[vary]\nangle_bits = [12, 20]\n[evaluation]\nsamples = 120000\nstress = false\n");
    let out = dir.path().join("r");
    let o = amrcomp(&[
        "explore",
        "--target-error",
        "0.05",
        "--sweep",
        &s,
        "--out",
        out.to_str().unwrap(),
        "--sample-rate",
        "1e6",
        "--clock-mhz",
        "40",
        "--no-synth",
        "--no-cosim",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let cfg: amrcomp_model::fxp::PipelineConfig = toml::from_str(&String::from_utf8_lossy(&o.stdout)).unwrap();
    assert_eq!(cfg.clocks_per_sample, 40);
    let md = std::fs::read_to_string(out.join("search.md")).unwrap();
    assert!(md.contains("Schedule: 1000000 samples/s at 40 MHz: clocks_per_sample = 40 (1.0000 M samples/s"), "{md}");
    assert!(md.contains("Clock: not checked (pass --fmax"), "{md}");
    let out = out.to_str().unwrap();
    let run = |extra: &[&str], sweep: &str| {
        let mut args = vec!["explore", "--target-error", "0.05", "--sweep", sweep, "--out", out, "--no-cosim"];
        args.extend_from_slice(extra);
        let o = amrcomp(&args);
        (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned(), o.stdout.is_empty())
    };
    let (code, e, quiet) = run(&["--sample-rate", "5e7", "--clock-mhz", "40"], &s);
    assert!(code == Some(2) && quiet && e.contains("--sample-rate: 50000000 samples/s need a clock"), "{e}");
    let s2 = sweep(dir.path(), "[vary]\nangle_bits = [12, 20]\n[base]\nclocks_per_sample = 1\n");
    let (code, e, _) = run(&["--sample-rate", "1e6", "--clock-mhz", "40"], &s2);
    assert!(code == Some(2) && e.contains("base.clocks_per_sample: the schedule is set by --sample-rate"), "{e}");
    let (code, e, _) = run(&["--sample-rate", "1e6"], &s);
    assert!(code == Some(2) && e.contains("--clock-mhz"), "{e}");
}
