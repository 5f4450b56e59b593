//! Block test of `ucode_div` (the solver machine's rounded divider) against
//! its model twin, `fxp::divider::div_round_u` of the magnitude with the
//! sign restored (the machine's `Divr`): exhaustive over small operands (one- and two-limb numerators) at
//! two-limb registers, and random at the default program's register sizes,
//! with every quotient width k the register holds, numerators of any limb
//! count (so quotients much narrower and much wider than k), zero and tiny
//! denominators, and numerators at the rounding's boundaries (2·num within
//! one of an odd multiple of den, any quotient below 2^k: where a flipped
//! low numerator bit changes the result), starts back to back.

use amrcomp_cosim::block::Block;
use amrcomp_model::fxp::divider::div_round_u;
use proptest::prelude::*;

/// One division's operands: the numerator of `na` limbs, the denominator
/// of `nb`, the quotient's `k`, signedness and the result's `n` limbs.
struct Div {
    num: i128,
    na: u32,
    den: u128,
    nb: u32,
    k: u32,
    signed: bool,
    n: u32,
}

/// One division: the numerator's `na` limbs (least significant first, its
/// sign first read from the top limb), the denominator's `nb` (most
/// significant first), `16·na + 1` steps, then `n` result limbs.
fn divide(blk: &mut Block, d: &Div) -> (i128, bool) {
    let Div { num, na, den, nb, k, signed, n } = *d;
    let limb = |v: i128, i: u32| (v >> (16 * i).min(127)) & 0xffff;
    blk.set("clr_i", 1, 1);
    blk.clock();
    blk.set("clr_i", 0, 1);
    blk.set("set_i", 1, 1);
    blk.set("sgn_i", i128::from(signed && num < 0), 1);
    blk.clock();
    blk.set("set_i", 0, 1);
    for i in 0..na.max(nb) {
        blk.set("xin_i", i128::from(i < na), 1);
        blk.set("xl_i", limb(num, i), 16);
        blk.set("yin_i", i128::from(i < nb), 1);
        blk.set("yl_i", limb(den as i128, nb.saturating_sub(1 + i)), 16);
        blk.clock();
    }
    blk.set("xin_i", 0, 1);
    blk.set("yin_i", 0, 1);
    blk.set("go_i", 1, 1);
    blk.set("steps_i", i128::from(16 * na + 1), 8);
    blk.set("k_i", i128::from(k), 7);
    blk.clock();
    blk.set("go_i", 0, 1);
    let mut waited = 0;
    while blk.get("done_o") == 0 {
        blk.clock();
        waited += 1;
        assert!(waited < 300, "ucode_div: no done_o");
    }
    let fail = blk.get("fail_o") == 1;
    let mut q = 0i128;
    for i in 0..n {
        q |= (blk.get("ql_o") as i128) << (16 * i);
        blk.set("qout_i", 1, 1);
        blk.clock();
        blk.set("qout_i", 0, 1);
    }
    (amrcomp_model::fxp::arith::wrap_s(q, 16 * n), fail)
}

fn want(num: i128, den: u128, k: u32, signed: bool) -> (i128, bool) {
    let o = div_round_u(if signed { num.unsigned_abs() } else { num as u128 }, den, k);
    let q = o.q as i128;
    (if signed && num < 0 { -q } else { q }, o.failed())
}

#[test]
fn ucode_div_small_exhaustive() {
    let mut blk = Block::new("ucode_div_small");
    blk.reset();
    let mut n = 0;
    for num in -32_767i128..32_768 {
        if num % 67 != 0 && num.abs() > 300 {
            continue;
        }
        for den in [0u128, 1, 2, 3, 5, 7, 16, 255, 256, 1000, 32_767] {
            for k in 0..8 {
                let signed = num < 0 || k % 2 == 0;
                if !signed && num < 0 {
                    continue;
                }
                for na in [1, 2] {
                    let got = divide(&mut blk, &Div { num, na, den, nb: 1, k, signed, n: 1 });
                    assert_eq!(got, want(num, den, k, signed), "{num} / {den}, k {k}, signed {signed}, {na} limbs");
                    n += 1;
                }
            }
        }
    }
    assert!(n > 10_000, "{n} divisions");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]
    #[test]
    fn ucode_div_cfg_follows_the_model(bits in 1u32..120, raw in any::<u128>(), dbits in 0u32..70, draw in any::<u128>(),
                                        kk in any::<u8>(), signed in any::<bool>(), neg in any::<bool>(),
                                        edge in 0u8..6, qraw in any::<u64>()) {
        let mut blk = Block::new("ucode_div_cfg");
        blk.reset();
        let (xw, yw, qw) = (blk.param("XW") as u32, blk.param("YW") as u32, blk.param("QW") as u32);
        let bits = bits.min(xw - 1);
        let den = if dbits == 0 { 0 } else { draw >> (128 - dbits.min(yw - 1)) };
        let k = u32::from(kk) % qw;
        let mut mag = (raw >> (128 - bits)) as i128;
        if edge >= 3 && den > 0 {
            // 2·mag = (2q + 1)·den − 1, + 0 or + 1: the rounding's boundary.
            let q = i128::from(qraw) & ((1i128 << k) - 1);
            let b = ((2 * q + 1) * den as i128 - 1) / 2 + i128::from(edge - 3);
            if b > 0 && b < (1i128 << (xw - 2)) {
                mag = b;
            }
        }
        let bits = 128 - mag.leading_zeros();
        let num = if signed && neg { -mag } else { mag };
        let na = (bits + 1).div_ceil(16).max(1);
        let nb = ((128 - den.leading_zeros()) + 1).div_ceil(16).max(1);
        let n = (k + 2).div_ceil(16);
        let got = divide(&mut blk, &Div { num, na, den, nb, k, signed, n });
        prop_assert_eq!(got, want(num, den, k, signed), "{} / {}, k {}, signed {}", num, den, k, signed);
        // Back to back on the same block.
        let got2 = divide(&mut blk, &Div { num: num >> 3, na, den: den | 1, nb, k, signed, n });
        prop_assert_eq!(got2, want(num >> 3, den | 1, k, signed));
    }
}

/// Quotients with one more bit, ⌊2·num / den⌋, all ones (q' = 2^(k+1) − 1:
/// the rounding carries out of the k + 1 bits, and the divider reads bit k
/// of the rounded value to fail the division), and one above and below it,
/// at every k the register holds, at both ends of q''s range of numerators:
/// a random draw lands there at one k in thousands.
#[test]
fn ucode_div_cfg_rounding_carry_out_at_every_k() {
    let mut blk = Block::new("ucode_div_cfg");
    blk.reset();
    let (xw, qw) = (blk.param("XW") as u32, blk.param("QW") as u32);
    let mut n = 0;
    for k in 0..qw {
        for qq in [(1i128 << (k + 1)) - 2, (1i128 << (k + 1)) - 1, 1i128 << (k + 1)] {
            for den in [1u128, 3, 0x1234_5679] {
                let d = den as i128;
                // 2·mag in [qq·den, (qq + 1)·den): ⌊2·mag / den⌋ = qq.
                for mag in [(qq * d + 1) / 2, (qq * d + d - 1) / 2] {
                    if mag >= 1i128 << (xw - 2) || 2 * mag < qq * d || 2 * mag >= (qq + 1) * d {
                        continue;
                    }
                    for (signed, neg) in [(false, false), (true, false), (true, true)] {
                        let num = if neg { -mag } else { mag };
                        let na = (128 - mag.leading_zeros() + 1).div_ceil(16).max(1);
                        let nb = ((128 - den.leading_zeros()) + 1).div_ceil(16).max(1);
                        let got = divide(&mut blk, &Div { num, na, den, nb, k, signed, n: (k + 2).div_ceil(16) });
                        assert_eq!(got, want(num, den, k, signed), "{num} / {den}, k {k}, signed {signed}");
                        n += 1;
                    }
                }
            }
        }
    }
    assert!(n > 600, "{n} divisions");
}
