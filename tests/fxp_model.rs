//! The fixed-point model against the f64 calibrator, within the bounds of
//! the error budget in docs/fixed-point.md, and its robustness: no overflow
//! and no panic for any input stream and any valid configuration (this
//! file runs with overflow checks on, in the test profile).

use amrcomp_eval::eval;
use amrcomp_model::fxp::compensate::{gain_mul, offset_sub};
use amrcomp_model::fxp::cordic::CordicTable;
use amrcomp_model::fxp::{FxCalibrator, FxFactors, PipelineConfig};
use amrcomp_model::metrics::theta_deg;
use amrcomp_model::{status, SensorSpec};
use proptest::prelude::*;

fn cfg(cases: u32) -> ProptestConfig {
    ProptestConfig { cases, ..ProptestConfig::default() }
}

/// Any valid configuration: every field drawn from its range, then
/// validated (invalid combinations are rejected and redrawn).
fn any_config() -> impl Strategy<Value = PipelineConfig> {
    (
        (10u32..=20, 0u32..=12, 0u32..=6, 12u32..=26, 12u32..=26, 0u32..=6, 0u32..=6),
        (6u32..=20, 0u32..=10, 8u32..=28, 0u32..=6, 10u32..=24),
        (64u32..=2048, 1u32..=32, 2u32..=6, 0u32..=12, 4u32..=16, 2u32..=12, 15u32..=24, 0u32..=5, 0u32..=3),
    )
        .prop_map(|((adc, of, cf, gf, tf, rf, ed), (df, af, ni, cg, ab), (w, mt, sh, dr, rt, ra, tol, dec, sl))| {
            let half = 1u32 << (adc - 1);
            PipelineConfig {
                adc_bits: adc,
                offset_frac_bits: of,
                comp_frac_bits: cf,
                gain_frac_bits: gf,
                t_frac_bits: tf,
                r_frac_bits: rf,
                est_drop_bits: ed.min(cf + 8),
                div_frac_bits: df,
                axis_frac_bits: af,
                cordic_iterations: ni,
                cordic_guard_bits: cg,
                angle_bits: ab,
                window_len: w,
                max_window_ticks: mt,
                smoothing_shift: sh,
                drift_shift: if dr < sh + 2 { 0 } else { dr },
                refine_tol_log2: rt,
                reacquire_tol_log2: ra,
                conv_tol_log2: tol,
                anchor_decimation_log2: dec,
                anchor_slots_log2: sl,
                min_amplitude_lsb: half / 8,
                initial_amplitude_lsb: half * 2 / 3,
                ..PipelineConfig::default()
            }
        })
        .prop_filter("valid", |c| c.validate().is_ok())
}

/// Streams that stress the datapath: full-scale saturated codes, constant
/// input, alternating extremes, random codes, a near-full-scale circle.
fn stream(kind: u8, adc: u32, n: usize, seed: u64) -> Vec<(i64, i64)> {
    let max = (1i64 << (adc - 1)) - 1;
    let min = -(1i64 << (adc - 1));
    let mut s = seed | 1;
    let mut rnd = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        s
    };
    (0..n)
        .map(|i| match kind {
            0 => (max, min),
            1 => (max - 1, -(max - 1)),
            2 => {
                if i % 2 == 0 {
                    (max - 1, max - 1)
                } else {
                    (min + 1, min + 1)
                }
            }
            3 => ((rnd() as i64).rem_euclid(max - min + 1) + min, (rnd() as i64).rem_euclid(max - min + 1) + min),
            _ => {
                let ph = i as f64 * 0.0123;
                (((max - 1) as f64 * ph.cos()) as i64, ((max - 1) as f64 * ph.sin()) as i64)
            }
        })
        .collect()
}

/// The error budget of θ against the f64 datapath with the same factors,
/// in θ LSB, at compensated radius `r` (ADC LSB): output rounding 1/2,
/// table rounding n·2^−(g+1), residual angle atan(2^−(n−1)), rounding of
/// vout1ca/vout2ca to 2^−CF (at most √2·2^−(CF+1) LSB across the vector),
/// and the CORDIC's shift truncation (2n units of 2^−(CF+g) LSB).
fn theta_bound_lsb(c: &PipelineConfig, r: f64) -> f64 {
    let per_rad = (1u64 << c.angle_bits) as f64 / std::f64::consts::TAU;
    let (n, g, cf) = (c.cordic_iterations as f64, c.cordic_guard_bits as f64, c.comp_frac_bits as f64);
    0.5 + n * (-(g + 1.0)).exp2()
        + (2f64).powf(-(n - 1.0)).atan() * per_rad
        + (std::f64::consts::SQRT_2 * (-(cf + 1.0)).exp2() / r) * per_rad
        + (2.0 * n * (-(cf + g)).exp2() / r) * per_rad
}

proptest! {
    #![proptest_config(cfg(40))]

    /// No panic, no overflow (checked arithmetic in this profile), every
    /// accumulator within its derived width after every sample, every factor
    /// register within its format.
    /// The model's angle-error bound is this file's budget formula, on
    /// any configuration, at its nominal amplitude.
    #[test]
    fn angle_error_bound_is_the_budget_any_config(c in any_config()) {
        let lsb_deg = 180.0 / (1u64 << c.angle_bits) as f64;
        let ours = theta_bound_lsb(&c, f64::from(c.initial_amplitude_lsb));
        let model = c.angle_error_bound_deg() / lsb_deg;
        prop_assert!((model - ours).abs() <= 1e-9 * ours, "model {model} LSB, the budget {ours} LSB");
    }

    #[test]
    fn any_stream_any_config_stays_in_range(c in any_config(), kind in 0u8..5, seed: u64) {
        let mut cal = FxCalibrator::new(c.clone()).unwrap();
        let f = *cal.formats();
        for (x, y) in stream(kind, c.adc_bits, 6000, seed) {
            let o = cal.step(x, y);
            prop_assert!(cal.sums().fits(&f), "sums {:?} exceed {:?}", cal.sums(), f);
            prop_assert!(o.theta < (1u32 << c.angle_bits));
            prop_assert!(cal.factors().check(&c).is_ok());
        }
    }

    /// `step_block` (four angles in lockstep, on 32-bit words where they
    /// fit) gives `step`'s outputs bit for bit, whatever the block length,
    /// for any configuration (32- and 64-bit CORDIC words both drawn) and
    /// stream (full scale and saturated ones among them).
    #[test]
    fn step_block_is_step_bit_for_bit(c in any_config(), kind in 0u8..5, seed: u64, len in 1usize..14) {
        let (mut one, mut blk) = (FxCalibrator::new(c.clone()).unwrap(), FxCalibrator::new(c.clone()).unwrap());
        let codes = stream(kind, c.adc_bits, 6000, seed);
        let mut out = Vec::new();
        for part in codes.chunks(len) {
            blk.step_block(part, &mut out);
            prop_assert_eq!(out.len(), part.len());
            for (&(x, y), b) in part.iter().zip(&out) {
                prop_assert_eq!(one.step(x, y), *b);
            }
        }
    }

    /// θ of the fixed datapath within the derived bound of the f64 datapath
    /// given the same (exactly representable) factors, for compensated
    /// radii from the minimum amplitude up to full scale; the bound is below
    /// 2 LSB for the default configuration (docs/fixed-point.md).
    #[test]
    fn theta_within_two_lsb_of_f64(phase in 0.0f64..std::f64::consts::TAU, r in 4200.0f64..30000.0,
                                   o1 in -2000i64..2000, o2 in -2000i64..2000, g1 in 0.8f64..1.25, g2 in 0.8f64..1.25) {
        let c = PipelineConfig::default();
        let f = c.formats();
        let g1 = (g1 * (1u64 << c.gain_frac_bits) as f64) as u64;
        let g2 = (g2 * (1u64 << c.gain_frac_bits) as f64) as u64;
        let (o1, o2) = (o1 << c.offset_frac_bits, o2 << c.offset_frac_bits);
        let x = (r * phase.cos()).round() as i64 + (o1 >> c.offset_frac_bits);
        let y = (r * phase.sin()).round() as i64 + (o2 >> c.offset_frac_bits);
        let sh = c.offset_frac_bits + c.gain_frac_bits - c.comp_frac_bits;
        let xca = gain_mul(offset_sub(x, o1, c.offset_frac_bits), g1, sh, &f);
        let yca = gain_mul(offset_sub(y, o2, c.offset_frac_bits), g2, sh, &f);
        let code = CordicTable::new(c.cordic_iterations, c.angle_bits, c.cordic_guard_bits).vector(xca, yca) as f64;
        let gf = (1u64 << c.gain_frac_bits) as f64;
        let of = (1u64 << c.offset_frac_bits) as f64;
        let xf = (x as f64 - o1 as f64 / of) * g1 as f64 / gf;
        let yf = (y as f64 - o2 as f64 / of) * g2 as f64 / gf;
        let turn = (1u64 << c.angle_bits) as f64;
        let want = theta_deg(xf, yf) / 180.0 * turn;
        let mut d = (code - want).abs();
        d = d.min(turn - d);
        let bound = theta_bound_lsb(&c, (xf.hypot(yf)).max(1.0));
        prop_assert!(bound <= 2.0);
        prop_assert!(d <= bound, "θ differs by {} LSB, bound {}", d, bound);
    }
}

proptest! {
    #![proptest_config(cfg(12))]

    /// On the same quantised (and noisy) trace the fixed model's final
    /// factors stay within the documented bound of the f64 calibrator's:
    /// 3.5·σ_q with σ_q = 2^(ED−CF)/√12 the rms rounding of the estimator
    /// points, and at least 0.25 LSB (docs/fixed-point.md), for offsets and
    /// amplitudes, with the point resolution drawn from its useful range.
    #[test]
    fn factors_close_to_f64(a1 in 0.04f64..0.09, ratio in 0.8f64..1.2, o1 in -5e-3f64..5e-3, o2 in -5e-3f64..5e-3,
                            speed in 1200.0f64..3500.0, reverse: bool, start in 0.0f64..180.0,
                            noise in 0.0f64..20e-6, seed: u64, cf in 2u32..=8, drop in 0u32..=4) {
        let c = PipelineConfig { comp_frac_bits: cf, est_drop_bits: drop + cf - 2, ..PipelineConfig::default() };
        prop_assume!(c.validate().is_ok());
        let sigma_q = (2f64).powi(c.est_drop_bits as i32 - c.comp_frac_bits as i32) / 12f64.sqrt();
        let bound = (3.5 * sigma_q).max(0.25);
        let speed = if reverse { -speed } else { speed };
        let mut s = SensorSpec::simple(o1, o2, a1, a1 * ratio, speed, 1e6, 300_000);
        s.start_deg = start;
        s.noise_rms_v = noise;
        s.seed = seed;
        let tr = s.simulate().unwrap().trace;
        let fl = eval::run(&tr, &c.calibrator_config()).unwrap();
        let fx = eval::run_fixed(&tr, &c).unwrap();
        let lsb = c.lsb_v();
        let (ff, xf) = (fl.factors, fx.run.factors);
        let (fa1, fa2) = ff.amplitudes_v();
        let (xa1, xa2) = xf.amplitudes_v();
        for (what, d) in [("offset1", ff.offset1_v - xf.offset1_v), ("offset2", ff.offset2_v - xf.offset2_v),
                          ("A1", fa1 - xa1), ("A2", fa2 - xa2)] {
            prop_assert!((d / lsb).abs() <= bound, "{} differs by {} LSB (bound {})", what, d / lsb, bound);
        }
        prop_assert!(fx.run.converged_at.is_some());
    }
}

/// The accumulator bound at extreme inputs: gains at their maximum push
/// every compensated value to the saturation limit, the points swing
/// between three corners (never a full cycle, so the window runs its full
/// `window_len · max_window_ticks` samples), and every sum stays inside
/// its derived width; all-maximum codes are saturated and add nothing.
/// `PipelineConfig::angle_error_bound_deg` is the sum of the error
/// budget's rows (docs/fixed-point.md, "Error budget"): 1.02 θ LSB at the
/// nominal amplitude r = 22 282, 1.71 at the minimum 3 277 (the table's
/// rows rounded to 0.01 each), and on any configuration the number this
/// file's own formula gives (the proptest above); a term changed or
/// dropped, even the smallest (0.04 LSB), fails one of them.
#[test]
fn angle_error_bound_is_the_budget() {
    let lsb_deg = 180.0 / f64::from(1u32 << 20);
    for (r, want) in [(22_282, 1.02), (3_277, 1.71)] {
        let c = PipelineConfig { initial_amplitude_lsb: r, ..PipelineConfig::default() };
        let got = c.angle_error_bound_deg() / lsb_deg;
        assert!((got - want).abs() < 0.015, "r = {r}: {got} LSB, the table {want}");
    }
}

#[test]
fn accumulators_hold_whole_windows_of_extreme_input() {
    let c = PipelineConfig { window_len: 512, max_window_ticks: 256, ..PipelineConfig::default() };
    let f = c.formats();
    let mut init = FxFactors::initial(&c);
    init.g1 = (1 << f.gain) - 1;
    init.g2 = (1 << f.gain) - 1;
    let mut cal = FxCalibrator::with_factors(c.clone(), init).unwrap();
    let m = (1i64 << (c.adc_bits - 1)) - 2;
    let corners = [(m, m / 3), (m / 3, m), (-m, m / 3), (-m, -m / 3), (-m, m / 3), (m / 3, m)];
    let mut peak = [0i128; 2];
    for i in 0..(512 * 256 * 2) {
        let (x, y) = corners[i % corners.len()];
        let o = cal.step(x, y);
        assert_eq!(o.status & status::UPDATED, 0);
        let s = cal.sums();
        assert!(s.fits(&f), "sample {i}: {s:?}");
        peak[0] = peak[0].max(s.pair_num7.abs()).max(s.pair_num8.abs());
        peak[1] = peak[1].max(s.tri_num1.abs()).max(s.tri_num2.abs());
    }
    // The bound is used, not just respected: within 8 bits of the top.
    assert!(peak[0] > 1i128 << (f.acc_pair_num - 9), "pair peak {}", peak[0]);
    let mut cal = FxCalibrator::new(c.clone()).unwrap();
    let full = 1i64 << (c.adc_bits - 1);
    for _ in 0..(512 * 256) {
        let o = cal.step(full - 1, -full);
        assert!(o.status & status::SATURATED != 0);
    }
    assert_eq!(*cal.sums(), Default::default());
}

/// A code at either end of the ADC range, on either bridge alone, is
/// SATURATED (killed the cargo-mutants mutant that made y's test need both
/// ends at once); one LSB inside is not.
#[test]
fn each_range_end_of_each_bridge_saturates() {
    let c = PipelineConfig::default();
    let full = 1i64 << (c.adc_bits - 1);
    let m = full / 2;
    for (x, y, sat) in
        [(-full, m, true), (full - 1, m, true), (m, -full, true), (m, full - 1, true), (-full + 1, full - 2, false)]
    {
        let mut cal = FxCalibrator::new(c.clone()).unwrap();
        let o = cal.step(x, y);
        assert_eq!(o.status & status::SATURATED != 0, sat, "({x}, {y})");
    }
}

/// `FxSums::fits` refuses each sum one past its accumulator width, at both
/// signs, and accepts it at the limit.
#[test]
fn sums_one_past_their_width_do_not_fit() {
    use amrcomp_model::fxp::accumulate::FxSums;
    let f = PipelineConfig::default().formats();
    let widths =
        [f.acc_tri_num, f.acc_tri_num, f.acc_tri_den, f.acc_pair_num, f.acc_pair_den, f.acc_pair_num, f.acc_pair_den];
    for (i, &w) in widths.iter().enumerate() {
        let max = (1i128 << (w - 1)) - 1;
        for (v, fits) in [(max, true), (-max - 1, true), (max + 1, false), (-max - 2, false)] {
            let mut s = FxSums::default();
            let field = [
                &mut s.tri_num1,
                &mut s.tri_num2,
                &mut s.tri_den,
                &mut s.pair_num7,
                &mut s.pair_den7,
                &mut s.pair_num8,
                &mut s.pair_den8,
            ];
            *field.into_iter().nth(i).unwrap() = v;
            assert_eq!(s.fits(&f), fits, "sum {i} = {v} in {w} bits");
        }
    }
}

/// The fixed model meets the accuracy target on the paper's cases too,
/// over a fixed range (the second half: never empty, whatever the model
/// reports), and settles.
#[test]
fn paper_cases_within_target() {
    let c = PipelineConfig::default();
    for case in amrcomp_eval::paper::cases() {
        let sim = amrcomp_eval::paper::case_sensor(&case, 2000.0, 300_000).simulate().unwrap();
        let fx = eval::run_fixed(&sim.trace, &c).unwrap();
        let e = eval::errors(&sim.trace, &fx.run, Some(&sim.truth)).unwrap();
        let h = e.second_half.expect("the second half is never empty");
        assert!(h.compensated <= 0.0015, "case {}: {}", case.case, h.compensated);
        assert!(e.settled_cycle.is_some_and(|k| k <= 10), "case {}: settled {:?}", case.case, e.settled_cycle);
    }
}

/// The interface formats convert to and from `fixed` types, and a type of
/// the wrong width is refused with the field's name.
#[test]
fn interface_formats_convert_to_fixed() {
    use fixed::types::extra::{U20, U6, U8};
    let c = PipelineConfig::default();
    let mut f = FxFactors::initial(&c);
    let o = fixed::FixedI64::<U8>::from_num(-12.375);
    f.set_offsets_fixed(&c, o, fixed::FixedI64::<U8>::from_num(3.5)).unwrap();
    assert_eq!(f.offset1, -12 * 256 - 96);
    assert_eq!(f.offset_fixed::<U8>(&c, 1).unwrap(), o);
    assert_eq!(f.gain_fixed::<U20>(&c, 2).unwrap(), fixed::FixedU64::<U20>::from_num(1));
    let e = f.offset_fixed::<U6>(&c, 1).unwrap_err().to_string();
    assert!(e.contains("offset_frac_bits"), "{e}");
    let th = amrcomp_model::fxp::factors::theta_fixed::<U20>(&c, 1 << 19).unwrap();
    assert_eq!(th, fixed::FixedU64::<U20>::from_num(0.5));
    assert_eq!(amrcomp_model::fxp::factors::theta_code_deg(&c, 1 << 19), 90.0);
}

/// The pipelined CORDIC at one sample a clock: ⌈n / S⌉ iterations a stage
/// and a latency of S clocks; more stages than iterations, or stages on a
/// folded schedule, refused naming the field.
#[test]
fn pipelined_cordic_stages() {
    let d = PipelineConfig::default();
    for s in 1..=d.cordic_iterations {
        let c = PipelineConfig { clocks_per_sample: 1, cordic_stages: s, ..d.clone() };
        c.validate().unwrap();
        assert_eq!((c.cordic_per_clock(), c.latency_clocks()), (d.cordic_iterations.div_ceil(s), s));
    }
    for c in [
        PipelineConfig { clocks_per_sample: 1, cordic_stages: d.cordic_iterations + 1, ..d.clone() },
        PipelineConfig { clocks_per_sample: 1, cordic_stages: 0, ..d.clone() },
        PipelineConfig { cordic_stages: 2, ..d.clone() },
    ] {
        let e = c.validate().expect_err("invalid stages");
        assert!(e.to_string().contains("cordic_stages"), "{e}");
    }
}

/// `--sample-rate`'s schedule: the most folded valid `clocks_per_sample`
/// whose throughput at the clock still reaches the rate; one sample a clock
/// below the folded minimum; a rate above the clock or not a number refused.
#[test]
fn schedule_for_a_sample_rate() {
    use amrcomp_model::fxp::config::{clocks_per_sample_for, FOLD_MAX_CLOCKS, FOLD_MIN_CLOCKS};
    let f = clocks_per_sample_for;
    assert_eq!(f(1e6, 32e6), Ok(32));
    assert_eq!(f(1e6, 30e6), Ok(FOLD_MIN_CLOCKS));
    assert_eq!(f(1e6, 29.999e6), Ok(1));
    assert_eq!(f(1e6, 1e6), Ok(1));
    assert_eq!(f(1e3, 48e6), Ok(FOLD_MAX_CLOCKS));
    assert_eq!(f(48e6 / 45.0, 48e6), Ok(45));
    for (rate, clock) in [(2e6, 1e6), (f64::NAN, 1e6), (1e6, 0.0), (-1.0, 1e6), (1e6, f64::INFINITY)] {
        assert!(f(rate, clock).is_err(), "{rate} {clock}");
    }
    // Every rate from 1 to 64 samples a clock gets a valid schedule that reaches it.
    for k in 1..=640u32 {
        let (rate, clock) = (1e6, 1e6 * k as f64 / 10.0);
        if clock < rate {
            continue;
        }
        let ii = f(rate, clock).unwrap();
        let c = PipelineConfig { clocks_per_sample: ii, ..PipelineConfig::default() };
        assert!(c.validate().is_ok() && clock / ii as f64 >= rate, "{k}: {ii}");
        // The next valid schedule, more folded, is out of range or misses the rate.
        let next = if ii == 1 { FOLD_MIN_CLOCKS } else { ii + 1 };
        assert!(next > FOLD_MAX_CLOCKS || clock / (next as f64) < rate, "{k}: {ii} is not the most folded");
    }
}

/// The folded CORDIC's schedule: `k = cordic_per_clock` iterations a clock,
/// loaded at the step edge, finish an edge before the next sample can be
/// taken, with the fewest iterations a clock that do; schedules between the
/// parallel one and the folded minimum are refused, naming the field.
#[test]
fn folded_cordic_fits_the_interval() {
    use amrcomp_model::fxp::config::{FOLD_MIN_CLOCKS, FOLD_STEP_EDGES};
    for n in 4..=32u32 {
        for ii in 1..=64u32 {
            let c = PipelineConfig { cordic_iterations: n, clocks_per_sample: ii, ..PipelineConfig::default() };
            if (2..FOLD_MIN_CLOCKS).contains(&ii) {
                let e = c.validate().expect_err("a schedule below the folded minimum");
                assert!(e.to_string().contains("clocks_per_sample"), "{e}");
                continue;
            }
            let (k, lat) = (c.cordic_per_clock(), c.latency_clocks());
            if ii == 1 {
                assert_eq!((k, lat), (n, 1));
                continue;
            }
            let edges = n.div_ceil(k);
            assert_eq!(lat, 1 + FOLD_STEP_EDGES + edges, "n {n} ii {ii}");
            assert!(FOLD_STEP_EDGES + edges < ii, "n {n} ii {ii}: k {k} latency {lat}");
            assert!(k == 1 || FOLD_STEP_EDGES + n.div_ceil(k - 1) >= ii, "n {n} ii {ii}: k {k} is more than needed");
        }
    }
}

/// The solver's clock budget of the default on both schedules (the numbers
/// docs/fixed-point.md and docs/hdl.md quote): 511 clocks at one sample a
/// clock (the estimator path, measured on the RTL by `cosim`'s `tight`);
/// folded, the machine's program (`fxp::ucode`): its worst-case path, 4 872
/// clocks, after 5 edges to the clear's step, at most 46 of loading the
/// sums' 34 limbs and 3 of starting and ending.
/// The loader's worst case, by hand at 32 clocks a sample: it reads from
/// clock 2 after the clear's step, not at the clear's sample's passes 4, 5,
/// 12, 16, 17, 20, 23, nor at the next sample's (clocks 36, 37, 44, ...), and
/// the last limb is written at the edge after its read.
#[test]
fn fold_load_edges_by_hand() {
    let cfg = PipelineConfig::default();
    assert_eq!(cfg.clocks_per_sample, 32);
    // 1 limb: read in clock 2. 3: clocks 2, 3, 6. 34: the free clocks 2-3,
    // 6-11, 13-15, 18-19, 21-22, 24-35, 38-43 (33 of them) and 45.
    for (limbs, edges) in [(0, 2), (1, 3), (3, 7), (34, 46)] {
        assert_eq!(cfg.fold_load_edges(limbs), edges, "{limbs} limbs");
    }
    // At 64 clocks a sample no second sample falls inside 34 reads.
    let slow = PipelineConfig { clocks_per_sample: 64, ..PipelineConfig::default() };
    assert_eq!(slow.fold_load_edges(34), 43);
}

#[test]
fn solver_budget_of_the_default() {
    let folded = PipelineConfig::default();
    let parallel = PipelineConfig { clocks_per_sample: 1, ..PipelineConfig::default() };
    assert_eq!(folded.clocks_per_sample, 32);
    assert_eq!(parallel.solver_cycles(), 511);
    let prog = amrcomp_model::fxp::ucode::program::solver_program(&folded);
    assert_eq!(prog.worst_clocks, 4925);
    let limbs = prog.preload_limbs();
    assert_eq!(limbs, 34);
    assert_eq!(folded.solver_cycles(), 5 + folded.fold_load_edges(limbs) + 3 + 4925);
    assert_eq!(folded.solver_cycles(), 4979);
    assert!(folded.solver_cycles() < u64::from(folded.window_len * folded.clocks_per_sample));
    assert!(folded.validate().is_ok() && parallel.validate().is_ok());
}

/// The lockstep CORDIC ([`CordicTable::vector_lanes`]) gives `vector`'s
/// angle for inputs at the ends of their range, for every input width and
/// guard, on both sides of the 32-bit words' bound (comp + guard ≤ 30):
/// the corners (±full scale on both axes) are where the words grow most.
#[test]
fn lockstep_cordic_at_the_range_ends() {
    for guard in 0..=8u32 {
        for comp in 8..=32u32 {
            let t = CordicTable::new(24, 20, guard);
            let (hi, lo) = ((1i64 << (comp - 1)) - 1, -(1i64 << (comp - 1)));
            let ends = [hi, lo, 0, 1, -1, hi / 3, lo / 5];
            for x in ends {
                let v = ends.map(|y| (x, y));
                let (a, b) = ([v[0], v[1], v[2], v[3]], [v[4], v[5], v[6], v[0]]);
                for lanes in [a, b] {
                    let want = lanes.map(|(x, y)| t.vector(x, y));
                    assert_eq!(t.vector_lanes(lanes, comp), want, "comp {comp}, guard {guard}, inputs {lanes:?}");
                }
            }
        }
    }
}
