//! Throughput of the f64 reference: the online calibrator (samples per
//! second) and the paper's batch method on one cycle.

use amrcomp_model::{batch, paper, Calibrator, CalibratorConfig};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

fn calibrator(c: &mut Criterion) {
    let case = paper::cases()[4];
    let mut spec = paper::case_sensor(&case, paper::F_ONLINE_HZ, 100_000);
    spec.noise_rms_v = 20e-6;
    let tr = spec.simulate().expect("paper case 5 is valid").trace;
    let mut g = c.benchmark_group("f64");
    g.throughput(Throughput::Elements(tr.len() as u64));
    g.bench_function("online_calibrator", |b| {
        b.iter(|| {
            let mut cal = Calibrator::new(CalibratorConfig::default()).expect("default config is valid");
            let mut acc = 0.0;
            for (&v1, &v2) in tr.vout1.iter().zip(&tr.vout2) {
                acc += cal.step(v1, v2).theta_deg;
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
