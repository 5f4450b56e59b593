//! Block test of `solver` (the solver FSM of the parallel schedule, on the
//! divider, the square root and the multiplier) against its model twin,
//! `fxp::solver::solve`, at the default configuration's widths.
//!
//! The test plays the top's part: it presents a window (the seven sums, the
//! four extreme samples, the noise sums, coverage, gear, ticks), the state
//! W the window used and the state B in force, pulses `start_i`, holds every
//! input until `done_o`, and checks the outcome (update, reject, no
//! coverage, re-acquisition), the next gear, CONVERGED and every register of
//! the new state, the detectors packed, and the anchor move.
//!
//! Draws: W and B are states the model's calibrator reached on the paper's
//! cases (from reset, through acquisition and tracking), B at or after W,
//! each offset sometimes moved. The sums are made from a chosen estimate:
//! an offset step and an amplitude ratio against W, log-uniform over the
//! deviation levels (so every use of the window, every detector path and
//! both ramps occur), on denominators of any size, with the rounding of
//! the numerator random; one draw in eight takes raw sums (the singular
//! tests, signs, zeros). The extreme samples are those of a stretch of the
//! case's trace (the seed's conic), four points of an ellipse of drawn
//! offsets and amplitudes (imbalances up to 2^9.5, where the seed's
//! divisions fail), or raw codes.
//!
//! Starts come back to back (the next start on the clock after `done_o`)
//! and without a reset between draws.

mod solver_draws;

use amrcomp_cosim::block::Block;
use amrcomp_model::control::sequencer::{Reject, Solution};
use amrcomp_model::fxp::arith::{round_shr, wrap_s};
use amrcomp_model::fxp::solver::{solve, FxWindow};
use amrcomp_model::fxp::{FxState, PipelineConfig};
use proptest::prelude::*;
use solver_draws::{det_bits, draw, gear_code, make, Case, Draw};

/// The model's outcome of a case.
type Outcome = Result<Solution<FxState>, Reject>;

/// Presents a case, starts the solver, waits for done_o and checks
/// everything against `solve`; returns the model's outcome.
fn run(blk: &mut Block, cs: &Case) -> Result<Outcome, TestCaseError> {
    let cfg = PipelineConfig::default();
    let f = cfg.formats();
    let names = [
        "OffsetW",
        "RW",
        "GainW",
        "TW",
        "DriftOW",
        "DriftAW",
        "AdcBits",
        "AccTriNumW",
        "AccTriDenW",
        "AccPairNumW",
        "AccPairDenW",
        "NoiseSumW",
        "NoiseCountW",
        "DetectW",
        "GainShift",
        "EstDrop",
    ];
    let pv: std::collections::HashMap<&str, u32> = names.iter().map(|&n| (n, blk.param(n) as u32)).collect();
    let p = |n: &str| pv[n];
    let (ob, rw, gw, tw) = (p("OffsetW"), p("RW"), p("GainW"), p("TW"));
    let (dow, daw, ab) = (p("DriftOW"), p("DriftAW"), p("AdcBits"));
    let s = &cs.sums;
    blk.set("covered_i", i128::from(cs.covered), 1);
    blk.set("gear_i", gear_code(cs.gear) as i128, 2);
    for (port, v, bits) in [
        ("tri_num1_i", s.tri_num1, p("AccTriNumW")),
        ("tri_num2_i", s.tri_num2, p("AccTriNumW")),
        ("tri_den_i", s.tri_den, p("AccTriDenW")),
        ("pair_num7_i", s.pair_num7, p("AccPairNumW")),
        ("pair_den7_i", s.pair_den7, p("AccPairDenW")),
        ("pair_num8_i", s.pair_num8, p("AccPairNumW")),
        ("pair_den8_i", s.pair_den8, p("AccPairDenW")),
    ] {
        blk.set(port, v, bits);
    }
    let pts = cs.ext.points();
    blk.set("evld_i", if pts.is_some() { 0b1111 } else { 0 }, 4);
    for (k, &(x, y)) in pts.unwrap_or([(0, 0); 4]).iter().enumerate() {
        blk.set(&format!("ex{}_i", k + 1), i128::from(x), ab);
        blk.set(&format!("ey{}_i", k + 1), i128::from(y), ab);
    }
    blk.set("nsum_i", cs.noise.sum, p("NoiseSumW"));
    blk.set("ncnt_i", i128::from(cs.noise.count), p("NoiseCountW"));
    let (w, b) = (&cs.w.f, &cs.b);
    for (port, v, bits) in [
        ("w_o1_i", i128::from(w.offset1), ob),
        ("w_o2_i", i128::from(w.offset2), ob),
        ("w_t_i", i128::from(w.t), tw),
        ("w_t1_i", i128::from(w.t1), tw),
        ("w_a1_i", i128::from(w.a1sq), rw),
        ("w_a2_i", i128::from(w.a2sq), rw),
        ("w_r_i", i128::from(w.mean_r), rw),
        ("b_o1_i", i128::from(b.f.offset1), ob),
        ("b_o2_i", i128::from(b.f.offset2), ob),
        ("b_a1_i", i128::from(b.f.a1sq), rw),
        ("b_a2_i", i128::from(b.f.a2sq), rw),
        ("b_v1_i", i128::from(b.drift[0]), dow),
        ("b_v2_i", i128::from(b.drift[1]), dow),
        ("b_v3_i", i128::from(b.drift[2]), daw),
        ("b_v4_i", i128::from(b.drift[3]), daw),
        ("b_lvl_i", i128::from(b.level), 5),
        ("b_trk_i", i128::from(b.tracked), 8),
        ("b_mlv_i", i128::from(b.mean_level), 8),
        ("b_g1_i", i128::from(b.f.g1), gw),
        ("b_g2_i", i128::from(b.f.g2), gw),
        ("b_det1_i", det_bits(&b.detect[0]) as i128, p("DetectW")),
        ("b_det2_i", det_bits(&b.detect[1]) as i128, p("DetectW")),
        ("n_i", i128::from(cs.ticks), 9),
    ] {
        blk.set(port, v, bits);
    }
    blk.set("start_i", 1, 1);
    blk.clock();
    blk.set("start_i", 0, 1);
    let mut clocks = 1;
    while blk.get("done_o") == 0 {
        prop_assert!(clocks < 20_000, "solver: no done_o after {} clocks", clocks);
        blk.clock();
        clocks += 1;
    }
    let win = FxWindow { sums: s, extremes: &cs.ext, noise: &cs.noise, covered: cs.covered, ticks: cs.ticks };
    let want = solve(&win, &cs.w, b, cs.gear, &cfg, &f);
    let (upd, rej, noc) = (blk.get("update_o"), blk.get("reject_o"), blk.get("nocov_o"));
    match &want {
        Err(r) => {
            prop_assert_eq!((upd, rej, noc), (0, 1, u128::from(*r == Reject::NoCoverage)), "solver: reject {:?}", r);
        }
        Ok(sol) => {
            prop_assert_eq!((rej, blk.get("next_o")), (0, gear_code(sol.next)), "solver: next gear");
            match sol.update {
                None => prop_assert_eq!(upd, 0, "solver: re-acquisition updates"),
                Some(n) => {
                    prop_assert_eq!(upd, 1, "solver: no update");
                    prop_assert_eq!(blk.get("conv_o"), u128::from(sol.converged), "solver: CONVERGED");
                    let sg = |port: &str, bits| blk.get_signed(port, bits);
                    let ug = |port: &str| blk.get(port) as i128;
                    let gs = p("GainShift") + p("EstDrop");
                    let mv =
                        |o: i64, no: i64, g: u64| wrap_s(round_shr(i128::from(o - no) * i128::from(g), gs), f.point);
                    let got = [
                        sg("o1_o", ob),
                        sg("o2_o", ob),
                        ug("g1_o"),
                        ug("g2_o"),
                        ug("t_o"),
                        ug("t1_o"),
                        ug("a1_o"),
                        ug("a2_o"),
                        ug("r_o"),
                        sg("v1_o", dow),
                        sg("v2_o", dow),
                        sg("v3_o", daw),
                        sg("v4_o", daw),
                        ug("lvl_o"),
                        ug("trk_o"),
                        ug("mlv_o"),
                        ug("det1_o"),
                        ug("det2_o"),
                        sg("dx_o", f.point),
                        sg("dy_o", f.point),
                    ];
                    let nf = &n.f;
                    let exp = [
                        i128::from(nf.offset1),
                        i128::from(nf.offset2),
                        i128::from(nf.g1),
                        i128::from(nf.g2),
                        i128::from(nf.t),
                        i128::from(nf.t1),
                        i128::from(nf.a1sq),
                        i128::from(nf.a2sq),
                        i128::from(nf.mean_r),
                        i128::from(n.drift[0]),
                        i128::from(n.drift[1]),
                        i128::from(n.drift[2]),
                        i128::from(n.drift[3]),
                        i128::from(n.level),
                        i128::from(n.tracked),
                        i128::from(n.mean_level),
                        det_bits(&n.detect[0]) as i128,
                        det_bits(&n.detect[1]) as i128,
                        mv(b.f.offset1, nf.offset1, b.f.g1),
                        mv(b.f.offset2, nf.offset2, b.f.g2),
                    ];
                    const NAMES: [&str; 20] = [
                        "o1", "o2", "g1", "g2", "t", "t1", "a1", "a2", "r", "v1", "v2", "v3", "v4", "lvl", "trk",
                        "mlv", "det1", "det2", "dx", "dy",
                    ];
                    for k in 0..20 {
                        prop_assert_eq!(
                            got[k],
                            exp[k],
                            "solver: {}_o ({:?} gear, {} ticks)",
                            NAMES[k],
                            cs.gear,
                            cs.ticks
                        );
                    }
                }
            }
        }
    }
    blk.clock();
    Ok(want)
}

/// Which outcomes a run of draws reached: (reject, re-acquisition,
/// whole, track, converged, engaged detector) counts.
fn stream(name: &str, draws: &[Draw]) -> Result<[u32; 6], TestCaseError> {
    let mut blk = Block::new(name);
    blk.reset();
    let mut seen = [0u32; 6];
    for (i, d) in draws.iter().enumerate() {
        let cs = make(d, &|n| blk.param(n) as u32);
        let outcome = run(&mut blk, &cs).map_err(|e| {
            TestCaseError::fail(format!(
                "{e}\n  at draw {i}: {d:?}\n  {:?}\n  gear {:?}, covered {}, ticks {}\n  W {:?}\n  B {:?}",
                cs.sums, cs.gear, cs.covered, cs.ticks, cs.w, cs.b
            ))
        })?;
        match outcome {
            Err(_) => seen[0] += 1,
            Ok(s) => match s.update {
                None => seen[1] += 1,
                Some(n) => {
                    seen[if n.tracked > 0 { 3 } else { 2 }] += 1;
                    seen[4] += u32::from(s.converged);
                    seen[5] += u32::from(n.detect.iter().any(|d| d.k > 0));
                }
            },
        }
    }
    Ok(seen)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]
    #[test]
    fn solver_parallel_follows_the_model(draws in prop::collection::vec(draw(), 150..200)) {
        stream("solver_par", &draws)?;
    }
}

/// The draws reach every outcome (else the random test would pass without
/// testing them): a fixed seed's stream, with its counts.
#[test]
fn solver_draws_reach_every_outcome() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(Config::default(), rng);
    let draws: Vec<Draw> = (0..600).map(|_| draw().new_tree(&mut runner).expect("draw").current()).collect();
    let seen = stream("solver_par", &draws).expect("the solver follows the model");
    eprintln!("solver outcomes (reject, re-acquire, whole, track, converged, engaged): {seen:?}");
    assert!(seen.iter().all(|&n| n > 0), "an outcome never drawn: {seen:?}");
}
