//! The fixed-point primitives across widths: the sequential divider (one
//! quotient bit per step), the bit-serial square root and the CORDIC.

use amrcomp_model::fxp::cordic::CordicTable;
use amrcomp_model::fxp::divider::div_round_u;
use amrcomp_model::fxp::sqrt::isqrt;
use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

fn primitives(c: &mut Criterion) {
    let mut g = c.benchmark_group("divider");
    g.throughput(Throughput::Elements(1));
    for q in [16u32, 32, 48, 64] {
        let (num, den) = ((1u128 << (q + 20)) / 3 + 12345, (1u128 << 20) + 77);
        g.bench_with_input(BenchmarkId::from_parameter(q), &q, |b, &q| b.iter(|| black_box(div_round_u(num, den, q))));
    }
    g.finish();
    let mut g = c.benchmark_group("sqrt");
    g.throughput(Throughput::Elements(1));
    for r in [12u32, 21, 32, 48] {
        let x = (1u128 << (2 * r - 1)) + 987_654_321;
        g.bench_with_input(BenchmarkId::from_parameter(r), &r, |b, &r| b.iter(|| black_box(isqrt(x, r))));
    }
    g.finish();
    let mut g = c.benchmark_group("cordic");
    g.throughput(Throughput::Elements(1));
    for n in [12u32, 16, 20, 24, 28] {
        let t = CordicTable::new(n, 20, 7);
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| black_box(t.vector(black_box(1_234_567), black_box(-765_432))))
        });
    }
    g.finish();
}

criterion_group!(benches, primitives);
criterion_main!(benches);
