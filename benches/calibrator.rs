//! Throughput, in samples per second, of the f64 calibrator and of the
//! bit-accurate fixed-point model on the same trace in the same run (goal:
//! the fixed-point model at least half as fast as the f64 one), and of the
//! paper's batch method on one cycle.

use amrcomp_eval::paper;
use amrcomp_model::fxp::{FxCalibrator, PipelineConfig};
use amrcomp_model::{batch, Calibrator};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

fn calibrator(c: &mut Criterion) {
    let case = paper::cases()[4];
    let mut spec = paper::case_sensor(&case, paper::F_ONLINE_HZ, 100_000);
    spec.noise_rms_v = 20e-6;
    let tr = spec.simulate().expect("paper case 5 is valid").trace;
    let pc = PipelineConfig::default();
    let adc = pc.adc();
    let codes: Vec<(i64, i64)> = tr.vout1.iter().zip(&tr.vout2).map(|(&a, &b)| (adc.code(a), adc.code(b))).collect();
    let mut g = c.benchmark_group("calibrator");
    g.throughput(Throughput::Elements(tr.len() as u64));
    g.bench_function("f64", |b| {
        b.iter(|| {
            let mut cal = Calibrator::new(pc.calibrator_config()).expect("default config is valid");
            let mut acc = 0.0;
            for (&v1, &v2) in tr.vout1.iter().zip(&tr.vout2) {
                acc += cal.step(v1, v2).theta_deg;
            }
            black_box(acc)
        })
    });
    g.bench_function("fixed_point", |b| {
        b.iter(|| {
            let mut cal = FxCalibrator::new(pc.clone()).expect("default config is valid");
            let mut acc = 0u64;
            for &(x, y) in &codes {
                acc += cal.step(x, y).theta as u64;
            }
            black_box(acc)
        })
    });
    let cyc = paper::case_sensor(&case, paper::F_ELEC_HZ, paper::CYCLE).simulate().expect("valid").trace;
    g.throughput(Throughput::Elements(cyc.len() as u64));
    g.bench_function("batch_one_cycle", |b| b.iter(|| black_box(batch::estimate(&cyc.vout1, &cyc.vout2))));
    g.finish();
}

criterion_group!(benches, calibrator);
criterion_main!(benches);
