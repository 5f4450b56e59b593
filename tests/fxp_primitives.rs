//! The fixed-point primitives against independent oracles: the `fixed`
//! crate where its types can be instantiated, exact integer arithmetic
//! elsewhere. Bounds are those derived in docs/fixed-point.md.

use amrcomp_model::fxp::arith::{round_sat_shr, round_shift, round_shr, sat_s, sat_u, smax, smin, RoundSat64};
use amrcomp_model::fxp::cordic::CordicTable;
use amrcomp_model::fxp::divider::{div_round_s, div_round_u, div_u};
use amrcomp_model::fxp::sqrt::isqrt;
use amrcomp_model::fxp::PipelineConfig;
use fixed::types::extra::{U1, U12, U16, U2, U28, U3, U4, U40, U7, U8};
use fixed::{FixedI128, FixedI64, FixedU64};
use proptest::prelude::*;

/// `round_shr` is "add one half, then floor", as `fixed` computes it.
macro_rules! round_vs_fixed {
    ($x:expr, $($u:ty => $s:expr),*) => {$(
        let f = FixedI64::<$u>::from_bits($x);
        let half = FixedI64::<$u>::from_num(0.5);
        let want = (f + half).floor().to_num::<i64>() as i128;
        prop_assert_eq!(round_shr($x as i128, $s), want, "x {} s {}", $x, $s);
    )*};
}

fn cfg() -> ProptestConfig {
    ProptestConfig { cases: 512, ..ProptestConfig::default() }
}

proptest! {
    #![proptest_config(cfg())]

    /// The 64-bit round-and-saturate step is `round_sat_shr` for every
    /// input below 2^62, every shift and width it accepts; the ends of the
    /// input range are drawn as often as the rest.
    #[test]
    fn round_sat_64_is_round_sat_shr(x in prop_oneof![
            -(1i64 << 62) + 1..(1i64 << 62),
            Just((1i64 << 62) - 1), Just(-(1i64 << 62) + 1), -70i64..70],
        s in 0u32..=62, bits in 1u32..=63) {
        let r = RoundSat64::new(s, bits).expect("within its range");
        prop_assert_eq!(i128::from(r.apply(x)), round_sat_shr(i128::from(x), s, bits), "x {} s {} bits {}", x, s, bits);
    }

    #[test]
    fn round_shr_matches_fixed(x in -(1i64 << 60)..(1i64 << 60)) {
        round_vs_fixed!(x, U1 => 1, U2 => 2, U3 => 3, U4 => 4, U7 => 7, U8 => 8, U12 => 12, U16 => 16);
    }

    #[test]
    fn round_shift_is_exact_left_and_rounded_right(x in -(1i64 << 40)..(1i64 << 40), s in -20i32..40) {
        let got = round_shift(x as i128, s);
        if s <= 0 {
            prop_assert_eq!(got, (x as i128) << (-s));
        } else {
            // Exact rational: floor(x / 2^s + 1/2).
            let d = 1i128 << s;
            prop_assert_eq!(got, (2 * x as i128 + d).div_euclid(2 * d));
        }
    }

    #[test]
    fn saturation_clamps_to_the_word(x in any::<i64>(), bits in 2u32..63) {
        let (v, clipped) = sat_s(x as i128, bits);
        prop_assert_eq!(v, (x as i128).clamp(smin(bits), smax(bits)));
        prop_assert_eq!(clipped, v != x as i128);
        let (u, uc) = sat_u(x as i128, bits);
        prop_assert_eq!(u, (x as i128).clamp(0, (1i128 << bits) - 1));
        prop_assert_eq!(uc, u != x as i128);
    }

    /// The default gain multiply, against `fixed`: xc (LSB·2^−8) times
    /// g (2^−20) is exact in I100F28; the output rounds half up to 2^−6.
    #[test]
    fn gain_mul_matches_fixed(xc in -(1i64 << 24)..(1i64 << 24), g in 0u64..(1 << 22)) {
        let c = PipelineConfig::default();
        let f = c.formats();
        let got = amrcomp_model::fxp::compensate::gain_mul(xc, g, 8 + 20 - 6, &f);
        assert_eq!((c.offset_frac_bits, c.gain_frac_bits, c.comp_frac_bits), (8, 20, 6));
        let p = FixedI128::<U28>::from_num(FixedI64::<U8>::from_bits(xc)) * FixedI128::<U28>::from_num(FixedU64::<fixed::types::extra::U20>::from_bits(g));
        let want = (p * 64 + FixedI128::<U28>::from_num(0.5)).floor().to_num::<i128>();
        prop_assert_eq!(got as i128, want.clamp(smin(f.comp), smax(f.comp)));
    }

    /// The restoring divider equals exact integer division whenever the
    /// quotient fits, and flags overflow exactly when it does not.
    #[test]
    fn divider_is_exact(num in any::<u64>(), den in any::<u64>(), qbits in 1u32..64, wide in 0u32..40) {
        let num = (num as u128) << wide;
        let d = div_u(num, den as u128, qbits);
        if den == 0 {
            prop_assert!(d.by_zero && d.q == (1u128 << qbits) - 1);
        } else if num / den as u128 >= 1u128 << qbits {
            prop_assert!(d.overflow && d.q == (1u128 << qbits) - 1);
        } else {
            prop_assert!(!d.failed());
            prop_assert_eq!(d.q, num / den as u128);
        }
    }

    /// Rounded division: |q − num/den| ≤ 1/2, ties up; signed is symmetric.
    #[test]
    fn rounded_division(num in any::<i64>(), den in 1u64..u64::MAX, qbits in 1u32..66) {
        let (n, dd) = (num.unsigned_abs() as u128, den as u128);
        let want = (2 * n + dd) / (2 * dd);
        let d = div_round_u(n, dd, qbits);
        if want < 1u128 << qbits {
            prop_assert_eq!(d.q, want);
            let (s, _) = div_round_s(num as i128, dd, qbits);
            prop_assert_eq!(s, if num < 0 { -(want as i128) } else { want as i128 });
        } else {
            prop_assert!(d.overflow);
        }
    }

    /// The bit-serial root is floor(sqrt), as std and `fixed` compute it.
    #[test]
    fn sqrt_is_floor(x in any::<u64>(), extra in 0u32..30) {
        let x = (x as u128) << extra;
        let bits = (128 - x.leading_zeros()).div_ceil(2).max(1);
        let r = isqrt(x, bits);
        prop_assert_eq!(r, x.isqrt());
        // fixed's sqrt rounds down too: t = sqrt(q) with q in 2^−40, t in 2^−20.
        let q = (x as u64) >> 23;
        let t = FixedU64::<U40>::from_bits(q).sqrt().to_bits() >> 20;
        prop_assert_eq!(isqrt(q as u128, 21) as u64, t);
    }

    /// CORDIC angle error within the bound of docs/fixed-point.md:
    /// 1/2 (output rounding) + n·2^−(g+1) (table) + atan(2^−(n−1))·2^a/2π
    /// (residual) + 2n·2^−g/(|v|)·2^a/2π (shift truncation), in LSB.
    #[test]
    fn cordic_error_bound(x in -(1i64 << 22)..(1i64 << 22), y in -(1i64 << 22)..(1i64 << 22),
                          n in 8u32..32, g in 0u32..8, a in 8u32..28) {
        let r = ((x as f64).hypot(y as f64)).max(1.0);
        prop_assume!(r >= 64.0);
        let t = CordicTable::new(n, a, g);
        let code = t.vector(x, y) as f64;
        let turn = (1u64 << a) as f64;
        let exact = ((y as f64).atan2(x as f64) / std::f64::consts::TAU * turn).rem_euclid(turn);
        let mut d = (code - exact).abs();
        d = d.min(turn - d);
        let lsb = turn / std::f64::consts::TAU;
        let bound = 0.5 + n as f64 * 0.5 * (-(g as f64)).exp2()
            + (2f64).powi(-(n as i32 - 1)).atan() * lsb
            + 2.0 * n as f64 * (-(g as f64)).exp2() / r * lsb
            + 1e-9 * turn;
        prop_assert!(d <= bound, "x {} y {} n {} g {} a {}: error {} LSB > bound {}", x, y, n, g, a, d, bound);
    }
}

/// The default config's CORDIC: within 1.5 LSB over the usable radii.
#[test]
fn default_cordic_within_one_and_a_half_lsb() {
    let c = PipelineConfig::default();
    let t = CordicTable::new(c.cordic_iterations, c.angle_bits, c.cordic_guard_bits);
    let turn = (1u64 << c.angle_bits) as f64;
    let r = (c.min_amplitude_lsb << c.comp_frac_bits) as f64;
    let mut worst = 0.0f64;
    for k in 0..200_000u32 {
        let ph = k as f64 * 0.000_031_415_9;
        let (x, y) = ((r * ph.cos()).round() as i64, (r * ph.sin()).round() as i64);
        let exact = ((y as f64).atan2(x as f64) / std::f64::consts::TAU * turn).rem_euclid(turn);
        let mut d = (t.vector(x, y) as f64 - exact).abs();
        d = d.min(turn - d);
        worst = worst.max(d);
    }
    assert!(worst <= 1.5, "worst {worst} LSB");
}
