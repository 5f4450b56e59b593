//! Co-simulation throughput, beside the fixed-point model in the same run:
//! samples per second of the Verilated RTL stepped from Rust one clock per
//! FFI call (the harness the tests use), of the same clock loop written in
//! C++ (the harness's floor), and of the model, for the default (folded,
//! 32 clocks a sample) and the parallel schedule (one sample a clock).
//! Goals: the Rust harness within 30% of the C++ loop; at least 0.5 M
//! samples/s for the folded default (issue 10).

use amrcomp_cosim::Hdl;
use amrcomp_eval::paper;
use amrcomp_model::fxp::FxCalibrator;
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

fn cosim(c: &mut Criterion) {
    let mut spec = paper::case_sensor(&paper::cases()[4], paper::F_ONLINE_HZ, 100_000);
    spec.noise_rms_v = 20e-6;
    let tr = spec.simulate().expect("valid").trace;
    for name in ["default", "parallel"] {
        let mut hdl = Hdl::new(name).expect("config built");
        let cfg = hdl.config().clone();
        let adc = cfg.adc();
        let codes: Vec<(i64, i64)> =
            tr.vout1.iter().zip(&tr.vout2).map(|(&a, &b)| (adc.code(a), adc.code(b))).collect();
        let mut g = c.benchmark_group(format!("cosim_{name}"));
        g.throughput(Throughput::Elements(codes.len() as u64));
        g.sample_size(10);
        g.bench_function("rtl_from_rust", |b| {
            b.iter(|| {
                let mut acc = 0u64;
                for &(x, y) in &codes {
                    // Present the pair until it is taken (every II clocks).
                    loop {
                        let cy = hdl.cycle(true, x, y, true);
                        if let Some(o) = cy.output {
                            acc ^= o.theta as u64;
                        }
                        if cy.consumed {
                            break;
                        }
                    }
                }
                black_box(acc)
            })
        });
        g.bench_function("rtl_cpp_loop", |b| b.iter(|| black_box(hdl.run_direct(&codes))));
        g.bench_function("model", |b| {
            b.iter(|| {
                let mut m = FxCalibrator::new(cfg.clone()).expect("valid");
                let mut acc = 0u64;
                for &(x, y) in &codes {
                    acc ^= m.step(x, y).theta as u64;
                }
                black_box(acc)
            })
        });
        g.finish();
    }
}

criterion_group!(benches, cosim);
criterion_main!(benches);
