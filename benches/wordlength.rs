//! Word lengths against accuracy, and the speed of a sweep.
//!
//! Before timing, prints (stderr) the max and rms angle error after
//! convergence, against the truth and against the oracle (the excess), over
//! the default evaluation set (paper cases and the stress
//! set, 400 000 samples per trace) as each word-length field of the default
//! configuration shrinks alone, one step at a time, towards the narrow end of
//! `explore::default_knobs`; also written to target/wordlength.csv.
//! AMRCOMP_BENCH_SAMPLES sets the samples per trace.
//!
//! Timed: one point over the default set, and a 10-point sweep evaluated in
//! parallel (rayon) as `amrcomp explore` does, for the goal of a 100-point
//! sweep in under a minute (10 × the 10-point time).

use std::fmt::Write as _;

use amrcomp_explore::{self as explore, default_knobs, Prepared};
use amrcomp_model::fxp::PipelineConfig;
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rayon::prelude::*;

fn samples() -> usize {
    std::env::var("AMRCOMP_BENCH_SAMPLES").ok().and_then(|s| s.parse().ok()).unwrap_or(400_000)
}

/// The default configuration with `field` set to `value`, if valid.
fn with(field: &str, value: u32) -> Option<PipelineConfig> {
    let mut c = PipelineConfig::default();
    c.set_field(field, value).ok()?;
    c.validate().ok().map(|_| c)
}

fn shrink_table(p: &Prepared) {
    let def = PipelineConfig::default();
    let mut csv = String::from("field,value,max_deg,rms_deg,excess_max_deg,excess_rms_deg,settle_cycles,unsettled\n");
    for k in default_knobs() {
        let now = def.field(&k.field).expect("a knob is a config field");
        let narrower: Vec<u32> = k.values().into_iter().skip_while(|&v| v != now).collect();
        let rows: Vec<(u32, explore::Accuracy)> = narrower
            .par_iter()
            .filter_map(|&v| with(&k.field, v).map(|c| (v, explore::accuracy(&c, p).expect("valid config"))))
            .collect();
        for (v, a) in rows {
            eprintln!(
                "wordlength {:>18} = {v:>2}: max {:.5}°, rms {:.5}°, excess max {:.5}° rms {:.5}°, settled by cycle {}, {} never",
                k.field, a.max_deg, a.rms_deg, a.excess_max_deg, a.excess_rms_deg, a.settle_cycles, a.unsettled
            );
            let _ = writeln!(
                csv,
                "{},{v},{:.6},{:.6},{:.6},{:.6},{},{}",
                k.field, a.max_deg, a.rms_deg, a.excess_max_deg, a.excess_rms_deg, a.settle_cycles, a.unsettled
            );
        }
    }
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/wordlength.csv");
    if std::fs::write(&out, csv).is_ok() {
        eprintln!("wordlength: table in {}", out.display());
    }
}

fn wordlength(c: &mut Criterion) {
    let set = explore::default_set(samples());
    let p = explore::prepare(&set).expect("the default set is valid");
    shrink_table(&p);
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    let cfg = PipelineConfig::default();
    g.bench_function("one_point", |b| b.iter(|| black_box(explore::accuracy(&cfg, &p).expect("valid"))));
    let points: Vec<PipelineConfig> = (11..=20).filter_map(|n| with("cordic_iterations", n)).collect();
    g.bench_function("ten_points_parallel", |b| {
        b.iter(|| {
            let r: Vec<_> = points.par_iter().map(|c| explore::accuracy(c, &p).expect("valid")).collect();
            black_box(r)
        })
    });
    g.finish();
}

criterion_group!(benches, wordlength);
criterion_main!(benches);
