// Per-window estimator noise with the true factors in force, K anchor slots.
use amrcomp_model::geometry::{pair_terms, triple_terms};
use amrcomp_model::online::accumulate::{lfsr_step, Sums};
use amrcomp_model::online::sector::sector;
use amrcomp_model::SensorSpec;
fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let (spc, noise, dec, k) = (a[0], a[1], a[2] as u32, a[3] as usize);
    let (o1, o2, a1, a2) = (3e-3, -2e-3, 0.068, 0.060);
    let mut s = SensorSpec::simple(o1, o2, a1, a2, 1e6 / spc, 1e6, 400_000);
    s.noise_rms_v = noise;
    s.seed = 5;
    let tr = s.simulate().unwrap().trace;
    let r = 0.5 * (a1 * a1 + a2 * a2);
    let (g1, g2) = (r.sqrt() / a1, r.sqrt() / a2);
    let mut regs: Vec<Vec<Option<(f64, f64)>>> = vec![vec![None; k]; 4];
    let mut lfsr: u16 = 0xACE1;
    let mut sums = Sums::default();
    let mut errs = vec![];
    let w = (1024.0f64).max(1.5 * spc) as usize;
    let mut cnt = 0usize;
    for i in 0..tr.vout1.len() {
        if i % w == 0 && i > 0 {
            let cu = sums.tri_num1 / sums.tri_den;
            let cv = sums.tri_num2 / sums.tri_den;
            let s1 = sums.pair_num7 / sums.pair_den7;
            let s2 = sums.pair_num8 / sums.pair_den8;
            errs.push([cu / r.sqrt(), cv / r.sqrt(), (s1 - r) / (2.0 * r), (s2 - r) / (2.0 * r)]);
            sums = Sums::default();
        }
        let p = ((tr.vout1[i] - o1) * g1, (tr.vout2[i] - o2) * g2);
        let sc = sector(p.0, p.1) as usize;
        cnt += 1;
        let j = cnt % k;
        let b = regs[(sc + 1) % 4][j];
        let c = regs[(sc + 2) % 4][j];
        if let (Some(b), Some(c)) = (b, c) {
            let (n1, n2, den) = triple_terms(p, b, c);
            let sg = if den < 0.0 { -1.0 } else { 1.0 };
            sums.tri_num1 += sg * n1; sums.tri_num2 += sg * n2; sums.tri_den += den.abs();
        }
        if let Some(b) = b {
            let (num, d7, d8) = pair_terms(p, b);
            sums.pair_num7 += if d7 < 0.0 { -num } else { num }; sums.pair_den7 += d7.abs();
            sums.pair_num8 += if d8 < 0.0 { -num } else { num }; sums.pair_den8 += d8.abs();
        }
        lfsr = lfsr_step(lfsr);
        let slot = ((lfsr >> 8) as usize) % k;
        let mask = (1u16 << dec) - 1;
        if regs[sc][slot].is_none() || lfsr & mask == 0 { regs[sc][slot] = Some(p); }
    }
    let n = errs.len() as f64;
    for q in 0..4 {
        let m = errs.iter().map(|e| e[q]).sum::<f64>() / n;
        let sd = (errs.iter().map(|e| (e[q] - m).powi(2)).sum::<f64>() / n).sqrt();
        print!("[{q}: m {m:.1e} sd {sd:.2e}] ");
    }
    println!();
}
