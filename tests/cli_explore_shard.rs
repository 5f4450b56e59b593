//! `amrcomp explore --shard I/N`, `--merge` and `--emit-slurm`: shards
//! merged give the unsharded run's files byte for byte, a missing shard is
//! named, a rerun finishes only what is missing (docs/exploration.md).

use std::path::Path;
use std::process::{Command, Output};

fn amrcomp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_amrcomp")).args(args).output().expect("run amrcomp")
}

fn ok(o: Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    err
}

const FILES: [&str; 7] =
    ["results.csv", "results.json", "pareto.csv", "pareto.svg", "pareto_asic.csv", "pareto_asic.svg", "report.md"];

/// Six points of the paper cases, short traces, no synthesis.
fn sweep(dir: &Path) -> String {
    let p = dir.join("s.toml");
    std::fs::write(
        &p,
        "[vary]\nest_drop_bits = [2, 3, 4]\nangle_bits = [20, 24]\n[evaluation]\nsamples = 60000\nstress = false\n",
    )
    .unwrap();
    p.to_str().unwrap().to_string()
}

fn run(s: &str, out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["explore", "--sweep", s, "--out", out.to_str().unwrap(), "--no-synth"];
    args.extend_from_slice(extra);
    ok(amrcomp(&args))
}

fn points(dir: &Path) -> usize {
    std::fs::read_dir(dir.join("points")).map_or(0, |d| d.filter(|e| e.is_ok()).count())
}

#[test]
fn shards_merged_are_the_unsharded_run_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let s = sweep(dir.path());
    let (whole, shared, merged) = (dir.path().join("whole"), dir.path().join("shared"), dir.path().join("merged"));
    run(&s, &whole, &[]);
    // Three shards into one shared folder; the first two shards alone
    // cannot be merged, and the message names what is missing.
    let e = run(&s, &shared, &["--shard", "0/3"]);
    assert!(e.contains("shard 0/3: 2 of 6 points (2 evaluated now)"), "{e}");
    run(&s, &shared, &["--shard", "1/3"]);
    assert_eq!(points(&shared), 4);
    assert!(!shared.join("results.csv").exists(), "a shard writes only its points");
    let o = amrcomp(
        &["explore", "--sweep", &s, "--out", merged.to_str().unwrap(), "--no-synth", "--merge"]
            .into_iter()
            .chain([shared.to_str().unwrap()])
            .collect::<Vec<_>>(),
    );
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("2 of 6 points have no result") && e.contains("(points 2, 5)"), "{e}");
    assert!(!merged.join("results.csv").exists());
    run(&s, &shared, &["--shard", "2/3"]);
    run(&s, &merged, &["--merge", shared.to_str().unwrap()]);
    for f in FILES {
        let (a, b) = (std::fs::read(whole.join(f)).unwrap(), std::fs::read(merged.join(f)).unwrap());
        assert!(a == b, "{f} differs between the unsharded run and the merge");
    }
    // The merge's accounting: a row a shard, the totals, no failed point.
    let md = std::fs::read_to_string(merged.join("shards.md")).unwrap();
    for want in [
        "| 0/3 | 2 | 2 | 0 |",
        "| 1/3 | 2 | 2 | 0 |",
        "| 2/3 | 2 | 2 | 0 |",
        "Total CPU time",
        "Points: 6 merged",
        "No point failed.",
    ] {
        assert!(md.contains(want), "{want}: {md}");
    }
    // The merge reads the shards' folders as given: two folders will do.
    let (left, right, merged2) = (dir.path().join("l"), dir.path().join("r"), dir.path().join("m2"));
    run(&s, &left, &["--shard", "0/2"]);
    run(&s, &right, &["--shard", "1/2"]);
    run(&s, &merged2, &["--merge", left.to_str().unwrap(), right.to_str().unwrap()]);
    assert_eq!(std::fs::read(merged2.join("results.csv")).unwrap(), std::fs::read(whole.join("results.csv")).unwrap());
}

#[test]
fn a_rerun_evaluates_only_what_is_missing() {
    let dir = tempfile::tempdir().unwrap();
    let s = sweep(dir.path());
    let out = dir.path().join("o");
    run(&s, &out, &["--shard", "0/2"]);
    let first: Vec<_> = std::fs::read_dir(out.join("points")).unwrap().map(|e| e.unwrap().path()).collect();
    assert_eq!(first.len(), 3);
    // A shard killed after one point: the others' files are gone.
    for p in &first[1..] {
        std::fs::remove_file(p).unwrap();
    }
    // A half-written file left by a crash is not a result: evaluated again.
    std::fs::write(&first[0], "{\"fields\":").unwrap();
    let e = run(&s, &out, &["--shard", "0/2"]);
    assert!(e.contains("(3 evaluated now)"), "{e}");
    let e = run(&s, &out, &["--shard", "0/2"]);
    assert!(e.contains("3 of 3 points already evaluated") && e.contains("(0 evaluated now)"), "{e}");
    // The unsharded run in the same folder evaluates the other shard's
    // three and writes the results.
    let e = run(&s, &out, &[]);
    assert!(e.contains("3 of 6 points already evaluated"), "{e}");
    assert!(out.join("results.csv").exists());
    // Another evaluation set (shorter traces) keeps nothing of the first.
    std::fs::write(&s, std::fs::read_to_string(&s).unwrap().replace("samples = 60000", "samples = 50000")).unwrap();
    let e = run(&s, &out, &["--shard", "0/2"]);
    assert!(e.contains("(3 evaluated now)") && !e.contains("already"), "{e}");
    // No temporary file is left in the store.
    assert!(std::fs::read_dir(out.join("points")).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .starts_with('.')));
}

#[test]
fn bad_shards_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let s = sweep(dir.path());
    for (bad, want) in
        [("3/3", "I must be in 0..N"), ("0/0", "N at least 1"), ("a/2", "expected I/N"), ("1", "expected I/N")]
    {
        let o = amrcomp(&["explore", "--sweep", &s, "--out", dir.path().join("x").to_str().unwrap(), "--shard", bad]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{bad}: {e}");
        assert!(e.contains("--shard") && e.contains(want), "{bad}: {e}");
    }
}

#[test]
fn slurm_scripts_run_each_shard_and_the_merge_after_them() {
    let dir = tempfile::tempdir().unwrap();
    let s = sweep(dir.path());
    let (out, jobs) = (dir.path().join("o"), dir.path().join("jobs"));
    let e = run(&s, &out, &["--emit-slurm", jobs.to_str().unwrap(), "--shards", "5"]);
    assert!(e.contains("5 shards of 6 points"), "{e}");
    let shards = std::fs::read_to_string(jobs.join("shards.sbatch")).unwrap();
    for want in [
        "#SBATCH --array=0-4",
        "--shard \"$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT\"",
        " --no-synth",
        "#SBATCH --time=",
        "#SBATCH --mem=",
    ] {
        assert!(shards.contains(want), "{want}: {shards}");
    }
    assert!(shards.contains(&format!("--out {}", out.display())), "{shards}");
    let merge = std::fs::read_to_string(jobs.join("merge.sbatch")).unwrap();
    assert!(merge.contains(&format!("--merge {}", out.display())), "{merge}");
    let submit = std::fs::read_to_string(jobs.join("submit.sh")).unwrap();
    assert!(submit.contains("--dependency=afterok:"), "{submit}");
    // Nothing is evaluated by the emission.
    assert!(!out.exists());
    // The array's tasks, run by hand as Slurm would, and the merge.
    for i in 0..5 {
        let o = Command::new("bash")
            .arg(jobs.join("shards.sbatch"))
            .env("SLURM_ARRAY_TASK_ID", i.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", "5")
            .output()
            .unwrap();
        ok(o);
    }
    ok(Command::new("bash").arg(jobs.join("merge.sbatch")).output().unwrap());
    let whole = dir.path().join("whole");
    run(&s, &whole, &[]);
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), std::fs::read(whole.join("results.csv")).unwrap());
}

#[test]
fn search_shards_leave_the_floors_and_the_search_then_gives_the_same_result() {
    let dir = tempfile::tempdir().unwrap();
    let s = dir.path().join("q.toml");
    std::fs::write(
        &s,
        "[vary]\nangle_bits = { from = 14, to = 20 }\ncordic_iterations = { from = 12, to = 20 }\n[evaluation]\nsamples = 40000\nstress = false\n",
    )
    .unwrap();
    let search = |out: &Path, extra: &[&str]| {
        let mut args = vec![
            "explore",
            "--target-error",
            "0.02",
            "--metric",
            "excess",
            "--sweep",
            s.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--no-cosim",
        ];
        args.extend_from_slice(extra);
        // Without Yosys: no area estimate, no synthesis (seconds, not minutes).
        let o = Command::new(env!("CARGO_BIN_EXE_amrcomp"))
            .args(&args)
            .env("AMRCOMP_YOSYS", "/nonexistent/yosys")
            .output()
            .expect("run amrcomp");
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(o.status.success(), "{err}");
        (String::from_utf8_lossy(&o.stdout).into_owned(), err)
    };
    let (alone, shared) = (dir.path().join("alone"), dir.path().join("shared"));
    let (want, _) = search(&alone, &[]);
    let (out0, e0) = search(&shared, &["--shard", "0/2"]);
    let (out1, e1) = search(&shared, &["--shard", "1/2"]);
    assert!(out0.is_empty() && out1.is_empty(), "a shard prints no configuration");
    assert!(e0.contains("search shard 0/2: the floors of angle_bits evaluated"), "{e0}");
    assert!(e1.contains("search shard 1/2: the floors of cordic_iterations evaluated"), "{e1}");
    assert!(!shared.join("trail.csv").exists());
    let (got, _) = search(&shared, &[]);
    assert_eq!(got, want);
    for f in ["trail.csv", "search.md", "config.toml"] {
        assert_eq!(std::fs::read(shared.join(f)).unwrap(), std::fs::read(alone.join(f)).unwrap(), "{f}");
    }
    // A second shard run finds its floors kept: nothing evaluated again.
    let (_, e) = search(&shared, &["--shard", "0/2"]);
    assert!(e.contains("(0 evaluations made)"), "{e}");
}

#[test]
fn the_merge_reports_points_whose_synthesis_failed() {
    let dir = tempfile::tempdir().unwrap();
    let s = sweep(dir.path());
    let (sh, m) = (dir.path().join("sh"), dir.path().join("m"));
    let with_missing_yosys = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_amrcomp"))
            .args(["explore", "--sweep", &s])
            .args(args)
            .env("AMRCOMP_YOSYS", "/nonexistent/yosys")
            .output()
            .unwrap();
        ok(o)
    };
    let e = with_missing_yosys(&["--out", sh.to_str().unwrap(), "--shard", "0/1"]);
    assert!(e.contains("point 0: accuracy") && e.contains("point 5: accuracy"), "each point logged with its time: {e}");
    let e = with_missing_yosys(&["--out", m.to_str().unwrap(), "--merge", sh.to_str().unwrap()]);
    assert!(e.contains("Points with a failed or missing column (6)"), "{e}");
    assert!(e.contains("- point 3 {\"angle_bits\": 24, \"est_drop_bits\": 2}: /nonexistent/yosys not found"), "{e}");
}
