//! Throughput, in samples per second, of reading a trace and of `amrcomp
//! run` end to end, over a generated file (paper case 5, 20 µV noise, with
//! θ and the true parameters, as `amrcomp simulate` writes it, so `run`
//! scores it; and the volts alone, which `run` does not score), as CSV and
//! as `.npy`; and of the two calibrator cores on the same samples in the
//! same run, so their ratio is measured (issue 12: `run` on CSV ≥ 5 M
//! samples/s, `.npy` ≥ 0.7× the f64 core, the fixed-point core ≥ 0.75× the
//! f64 core).
//!
//! `AMRCOMP_BENCH_SAMPLES` sets the trace length (default 1 000 000).

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

use amrcomp::trace_io::{self, Sample, TraceReader};
use amrcomp::trace_npy;
use amrcomp_eval::paper;
use amrcomp_model::fxp::{FxCalibrator, PipelineConfig};
use amrcomp_model::Calibrator;
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

/// The trace, in memory and in both files.
fn trace(dir: &Path, n: usize) -> Vec<Sample> {
    let case = paper::cases()[4];
    let mut spec = paper::case_sensor(&case, paper::F_ONLINE_HZ, n);
    spec.noise_rms_v = 20e-6;
    let samples: Vec<Sample> = spec
        .stream()
        .expect("paper case 5 is valid")
        .map(|x| Sample {
            vout1: x.vout1,
            vout2: x.vout2,
            theta_deg: Some(x.theta_deg),
            truth: Some([x.offset1_v, x.offset2_v, x.amplitude1_v, x.amplitude2_v]),
        })
        .collect();
    let mut csv = trace_io::header(true, true).into_bytes();
    let mut npy = trace_npy::header(samples.len() as u64, 7);
    for s in &samples {
        trace_io::push_sample(&mut csv, s);
        let t = s.truth.expect("written above");
        trace_npy::push_row(&mut npy, &[s.vout1, s.vout2, s.theta_deg.expect("written above"), t[0], t[1], t[2], t[3]]);
    }
    // The same volts alone (no θ: `run` scores nothing), as CSV and (N, 2) `.npy`.
    let mut csv2 = trace_io::header(false, false).into_bytes();
    let mut npy2 = trace_npy::header(samples.len() as u64, 2);
    for s in &samples {
        trace_io::push_sample(&mut csv2, &Sample { theta_deg: None, truth: None, ..*s });
        trace_npy::push_row(&mut npy2, &[s.vout1, s.vout2]);
    }
    for (name, bytes) in [("t.csv", csv), ("t.npy", npy), ("v.csv", csv2), ("v.npy", npy2)] {
        std::fs::File::create(dir.join(name)).and_then(|mut f| f.write_all(&bytes)).expect("write the trace");
    }
    samples
}

fn read_all(path: &Path, adc: &amrcomp_model::Adc) -> f64 {
    let mut r = TraceReader::open(path, adc).expect("the generated trace opens");
    let mut b = Vec::new();
    let mut acc = 0.0;
    loop {
        r.read_block(&mut b).expect("the generated trace reads");
        if b.is_empty() {
            return acc;
        }
        acc += b.iter().map(|s| s.vout1).sum::<f64>();
    }
}

fn run(path: &Path, engine: &str) {
    let st = Command::new(env!("CARGO_BIN_EXE_amrcomp"))
        .args(["run", "--engine", engine, "--input"])
        .arg(path)
        .stdout(Stdio::null())
        .status()
        .expect("run amrcomp");
    assert!(st.success());
}

fn trace_io(c: &mut Criterion) {
    let n: usize = std::env::var("AMRCOMP_BENCH_SAMPLES").ok().and_then(|v| v.parse().ok()).unwrap_or(1_000_000);
    let dir = tempfile::tempdir().expect("a temporary folder");
    let samples = trace(dir.path(), n);
    let (csv, npy) = (dir.path().join("t.csv"), dir.path().join("t.npy"));
    let pc = PipelineConfig::default();
    let adc = pc.adc();
    let codes: Vec<(i64, i64)> = samples.iter().map(|s| (adc.code(s.vout1), adc.code(s.vout2))).collect();

    let mut g = c.benchmark_group("trace_io");
    g.sample_size(10);
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("core_f64", |b| {
        b.iter(|| {
            let mut cal = Calibrator::new(pc.calibrator_config()).expect("default config is valid");
            let mut acc = 0.0;
            for s in &samples {
                acc += cal.step(s.vout1, s.vout2).theta_deg;
            }
            black_box(acc)
        })
    });
    g.bench_function("core_fixed_point", |b| {
        b.iter(|| {
            let mut cal = FxCalibrator::new(pc.clone()).expect("default config is valid");
            let mut acc = 0u64;
            for &(x, y) in &codes {
                acc += cal.step(x, y).theta as u64;
            }
            black_box(acc)
        })
    });
    g.bench_function("core_fixed_point_block", |b| {
        let mut out = Vec::with_capacity(trace_io::BLOCK);
        b.iter(|| {
            let mut cal = FxCalibrator::new(pc.clone()).expect("default config is valid");
            let mut acc = 0u64;
            for block in codes.chunks(trace_io::BLOCK) {
                cal.step_block(block, &mut out);
                acc += out.iter().map(|o| u64::from(o.theta)).sum::<u64>();
            }
            black_box(acc)
        })
    });
    g.bench_function("parse_csv", |b| b.iter(|| black_box(read_all(&csv, &adc))));
    g.bench_function("parse_npy", |b| b.iter(|| black_box(read_all(&npy, &adc))));
    g.bench_function("run_float_csv", |b| b.iter(|| run(&csv, "float")));
    g.bench_function("run_float_npy", |b| b.iter(|| run(&npy, "float")));
    g.bench_function("run_fixed_npy", |b| b.iter(|| run(&npy, "fixed")));
    let (csv2, npy2) = (dir.path().join("v.csv"), dir.path().join("v.npy"));
    g.bench_function("run_float_csv_volts_only", |b| b.iter(|| run(&csv2, "float")));
    g.bench_function("run_float_npy_volts_only", |b| b.iter(|| run(&npy2, "float")));
    g.bench_function("run_fixed_npy_volts_only", |b| b.iter(|| run(&npy2, "fixed")));
    g.finish();
}

criterion_group!(benches, trace_io);
criterion_main!(benches);
