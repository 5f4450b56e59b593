//! Block tests of the window accumulators against their model twin:
//! `control::anchors::SectorRegs` (anchors, LFSR, store rule, the anchor
//! move, in `anchor_ctl`) and `fxp::accumulate::accumulate` (the exact
//! triple and pair terms, sign-folded into the seven sums), for both
//! schedules' modules: `accumulate_fold` (the folded one, its terms on the
//! shared multiplier over the sample's clocks) and `accumulate` (the
//! parallel one, every term in the sample's clock).
//!
//! The test plays the top's part: it drives a sample's step (`en_i` for one
//! clock, with clear/empty/move/use and the point). `accumulate`'s sums are
//! its outputs, checked after every edge: the model's from the step's own
//! edge on. `accumulate_fold` keeps its sums in a two-bank memory and lets
//! the solver's loader read the closed window's: the test plays the loader,
//! reading words 0..6 round and round in every clock with `cp_free_o`
//! (the step's own clock included), and each word read must be the model's
//! sum of the window closed at the last clear (0 before the first), while
//! the open window's accumulation goes on beside the reads; `cp_new_o` must
//! be high exactly in the clock after a clear's step. The test is also its
//! shared multiplier (`p_i` in clock t + 1 is `mul_a_o * mul_b_o` of clock
//! t).
//! Steps come FOLD_MIN_CLOCKS to FOLD_MIN_CLOCKS + 8 clocks apart (the
//! folded top's shortest sample period and more; the parallel module gets
//! the same streams). Run at small points (on a narrow multiplier for the
//! folded module: every wide operand split into a high and a low part) and
//! at the configured widths; points are random with the corners (±full
//! scale, 0, ±1) overweighted.

use amrcomp_cosim::block::Block;
use amrcomp_model::control::anchors::SectorRegs;
use amrcomp_model::fxp::accumulate::{accumulate, FxSums};
use amrcomp_model::fxp::arith::wrap_s;
use amrcomp_model::fxp::config::FOLD_MIN_CLOCKS;
use proptest::prelude::*;

/// What the top does at one sample's step.
#[derive(Clone, Copy, Debug)]
struct Step {
    clear: bool,
    empty: bool,
    /// An anchor move (by `d`), exclusive with `empty` as in the top.
    mv: bool,
    use_: bool,
    s: u8,
    /// The point and the move as (corner choice, raw value) pairs, fitted
    /// to the block's PointW by `coord`.
    p: ((u8, i64), (u8, i64)),
    d: ((u8, i64), (u8, i64)),
    /// Clocks from this step to the next beyond FOLD_MIN_CLOCKS.
    gap: u32,
}

/// A coordinate of `bits` bits: a corner (−full scale, full scale, 0, 1,
/// −1) for a choice below 5 (one time in four), else the raw value wrapped.
fn coord((c, raw): (u8, i64), bits: u32) -> i64 {
    let (lo, hi) = (-(1i64 << (bits - 1)), (1i64 << (bits - 1)) - 1);
    match c {
        0 => lo,
        1 => hi,
        2 => 0,
        3 => 1,
        4 => -1,
        _ => wrap_s(i128::from(raw), bits) as i64,
    }
}

/// The copy port's word `idx` in the model's sums: 0 tri_num1, 1 tri_num2,
/// 2 tri_den, 3 pair_num7, 4 pair_num8, 5 pair_den7, 6 pair_den8.
fn copy_word(s: &FxSums, idx: u128) -> i128 {
    match idx {
        0 => s.tri_num1,
        1 => s.tri_num2,
        2 => s.tri_den,
        3 => s.pair_num7,
        4 => s.pair_num8,
        5 => s.pair_den7,
        _ => s.pair_den8,
    }
}

const SUMS: [&str; 7] =
    ["tri_num1_o", "tri_num2_o", "tri_den_o", "pair_num7_o", "pair_den7_o", "pair_num8_o", "pair_den8_o"];

fn model_sums(s: &FxSums) -> [i128; 7] {
    [s.tri_num1, s.tri_num2, s.tri_den, s.pair_num7, s.pair_den7, s.pair_num8, s.pair_den8]
}

/// The RTL's sums, each read at its width (the numerators signed).
fn rtl_sums(b: &Block) -> [i128; 7] {
    let (tn, td, pn, pd) =
        (b.param("AccTriNumW"), b.param("AccTriDenW"), b.param("AccPairNumW"), b.param("AccPairDenW"));
    let w = [tn, tn, td, pn, pd, pn, pd];
    let signed = [true, true, false, true, false, true, false];
    let mut out = [0i128; 7];
    for i in 0..7 {
        out[i] = if signed[i] { b.get_signed(SUMS[i], w[i] as u32) } else { b.get(SUMS[i]) as i128 };
    }
    out
}

/// The loader the test plays: the next word to read and the closed
/// window's sums.
struct Loader {
    next: u128,
    closed: FxSums,
}

/// One clock; for the folded module with the multiplier's product of the
/// last clock on `p_i` (`prod` is `None` for the parallel one) and, with a
/// loader, a read of the closed bank when the port is free (its word
/// checked after the edge).
fn clock(b: &mut Block, prod: &mut Option<i128>, ld: &mut Option<Loader>) -> Result<(), TestCaseError> {
    let Some(prod) = prod else {
        b.clock();
        return Ok(());
    };
    let mw = b.param("MulW") as u32;
    b.set("p_i", *prod, 2 * mw);
    b.eval();
    let (a, m) = (b.get_signed("mul_a_o", mw), b.get_signed("mul_b_o", mw));
    let read = ld.as_mut().filter(|_| b.get("cp_free_o") == 1).map(|l| {
        let w = l.next;
        l.next = (w + 1) % 7;
        (w, copy_word(&l.closed, w))
    });
    b.set("cp_rd_i", i128::from(read.is_some()), 1);
    b.set("cp_w_i", read.map_or(0, |r| r.0 as i128), 3);
    b.clock();
    *prod = a * m;
    // The word read in that clock, after its edge.
    if let Some((w, want)) = read {
        let sw = b.param("AccTriNumW").max(b.param("AccPairNumW")) as u32;
        prop_assert_eq!(b.get_signed("cp_data_o", sw), want, "cp_data_o: word {}", w);
    }
    Ok(())
}

/// A stream of steps through block variant `name` (`folded`: an
/// `accumulate_fold`, else an `accumulate`).
fn run(name: &str, folded: bool, steps: &[Step]) -> Result<(), TestCaseError> {
    let mut b = Block::new(name);
    let pw = b.param("PointW") as u32;
    let mut regs = SectorRegs::<i64>::new(b.param("AnchorDecim") as u32, b.param("AnchorSlots") as u32);
    let mut sums = FxSums::default();
    let mut prod = folded.then_some(0i128);
    let mut ld = folded.then(|| Loader { next: 0, closed: FxSums::default() });
    // Folded, a last clear hands the last window over.
    let last = Step { clear: true, empty: false, mv: false, use_: false, ..steps[steps.len() - 1] };
    let all: Vec<Step> = if folded { steps.iter().copied().chain([last]).collect() } else { steps.to_vec() };
    b.reset();
    for (k, st) in all.iter().enumerate() {
        b.set("en_i", 1, 1);
        b.set("clear_i", i128::from(st.clear), 1);
        b.set("empty_i", i128::from(st.empty), 1);
        b.set("move_i", i128::from(st.mv), 1);
        let (dx, dy) = (coord(st.d.0, pw), coord(st.d.1, pw));
        let p = (coord(st.p.0, pw), coord(st.p.1, pw));
        b.set("dx_i", i128::from(dx), pw);
        b.set("dy_i", i128::from(dy), pw);
        b.set("use_i", i128::from(st.use_), 1);
        b.set("s_i", i128::from(st.s), 2);
        b.set("px_i", i128::from(p.0), pw);
        b.set("py_i", i128::from(p.1), pw);
        clock(&mut b, &mut prod, &mut ld).map_err(|e| ctx(e, name, k))?;
        b.set("en_i", 0, 1);
        // The model, in the top's order: the move, the empty, the clear, the sample.
        if st.mv {
            let w = |v: i64, d: i64| wrap_s(i128::from(v) + i128::from(d), pw) as i64;
            regs.map_all(|(x, y)| (w(x, dx), w(y, dy)));
        }
        if st.empty {
            regs.clear();
        }
        if st.clear {
            if let Some(l) = ld.as_mut() {
                l.closed = sums;
            }
            sums = FxSums::default();
        }
        if st.use_ {
            accumulate(&mut regs, st.s, p, &mut sums, false);
        }
        let after = model_sums(&sums);
        // After edge e of the step (e = 0: the step's own edge).
        for e in 0..FOLD_MIN_CLOCKS + st.gap {
            if e > 0 {
                clock(&mut b, &mut prod, &mut ld).map_err(|e| ctx(e, name, k))?;
            }
            if !folded {
                prop_assert_eq!(rtl_sums(&b), after, "{}: step {} ({:?}, p {:?}), edge {} after it", name, k, st, p, e);
            } else {
                prop_assert_eq!(
                    b.get("cp_new_o") == 1,
                    st.clear && e == 0,
                    "{}: step {}: cp_new_o at edge {}",
                    name,
                    k,
                    e
                );
            }
        }
    }
    Ok(())
}

/// A failure inside `clock`, with the block and the step.
fn ctx(e: TestCaseError, name: &str, k: usize) -> TestCaseError {
    TestCaseError::fail(format!("{name}: step {k}: {e}"))
}

fn steps(n: usize) -> impl Strategy<Value = Vec<Step>> {
    let c = || (0u8..20, any::<i64>());
    let step = (0u8..40, 0u8..60, 0u8..30, 0u8..10, 0u8..4, (c(), c()), (c(), c()), 0u32..9);
    prop::collection::vec(step, 1..n).prop_map(|v| {
        v.into_iter()
            .map(|(cl, em, mv, us, s, p, d, gap)| {
                let empty = em == 0;
                Step { clear: cl == 0, empty, mv: mv == 0 && !empty, use_: us != 0, s, p, d, gap }
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn accumulate_fold_small_matches_the_model(st in steps(400)) {
        run("acc_fold_small", true, &st)?;
    }

    #[test]
    fn accumulate_fold_configured_matches_the_model(st in steps(400)) {
        run("acc_fold_cfg", true, &st)?;
    }

    #[test]
    fn accumulate_parallel_small_matches_the_model(st in steps(400)) {
        run("acc_par_small", false, &st)?;
    }

    #[test]
    fn accumulate_parallel_configured_matches_the_model(st in steps(400)) {
        run("acc_par_cfg", false, &st)?;
    }
}
