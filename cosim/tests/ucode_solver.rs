//! The microcoded solver (`fxp::ucode`) against `fxp::solver::solve` and
//! the swap's anchor move, on the block test's draws (`solver_draws`):
//! every outcome, every register of the new state, the anchor move, and
//! the clocks within the program's worst case; the held registers (B's
//! parts the machine keeps from one solve to the next) hold the new state
//! after an update and are left as they were otherwise, and the previous
//! registers then hold what the held ones held; and each draw twice more:
//! without a swap at its tick (W's A1², A2² B's), and as the first solve
//! after a reset (FRESH, B and W's A1², A2² the initial state, the held
//! registers holding the draw's B). No RTL: the machine is the model's; the
//! widths come from the generated header.

mod solver_draws;

use std::collections::HashMap;

use amrcomp_cosim::{config, configs};
use amrcomp_model::fxp::arith::{round_shr, wrap_s};
use amrcomp_model::fxp::factors::{FxFactors, FxState};
use amrcomp_model::fxp::hdl::header;
use amrcomp_model::fxp::solver::{solve, FxWindow};
use amrcomp_model::fxp::ucode::ports::inp;
use amrcomp_model::fxp::ucode::{b_ports, program::solver_program, run, run_from, Start};
use amrcomp_model::fxp::PipelineConfig;
use proptest::prelude::*;
use solver_draws::{corpus, corpus_of, draw, make_at, Corpus, Draw};

/// The header's integer parameters by name.
fn params(cfg: &PipelineConfig) -> HashMap<String, u32> {
    header(cfg)
        .lines()
        .filter_map(|l| {
            let rest = l.strip_prefix("localparam integer ")?;
            let (name, v) = rest.split_once(" = ")?;
            let v = v.split(';').next()?.trim().parse().ok()?;
            Some((name.to_string(), v))
        })
        .collect()
}

/// Runs the draws at `cfg` (its corpus `c`); returns the outcomes reached
/// (reject, re-acquire, whole, track, converged, engaged) and the most
/// clocks of a run.
fn check(draws: &[Draw], cfg: &PipelineConfig, c: &Corpus) -> Result<([u32; 6], u64), TestCaseError> {
    let cfg = cfg.clone();
    let f = cfg.formats();
    let pv = params(&cfg);
    let p = |n: &str| pv[n];
    let prog = solver_program(&cfg);
    let gs = p("GainShift") + p("EstDrop");
    let mut seen = [0u32; 6];
    let mut most = 0;
    for (i, d) in draws.iter().enumerate() {
        let cs = make_at(d, &cfg, c, &p);
        let win =
            FxWindow { sums: &cs.sums, extremes: &cs.ext, noise: &cs.noise, covered: cs.covered, ticks: cs.ticks };
        let want = solve(&win, &cs.w, &cs.b, cs.gear, &cfg, &f);
        let got = run(&prog, &cfg, &win, &cs.w, &cs.b, cs.gear);
        let ctx = || {
            format!(
                "draw {i}: {d:?}\n  {:?}\n  gear {:?}, ticks {}\n  W {:?}\n  B {:?}",
                cs.sums, cs.gear, cs.ticks, cs.w, cs.b
            )
        };
        prop_assert_eq!(&got.outcome, &want, "{}", ctx());
        prop_assert!(got.clocks <= prog.worst_clocks, "{} clocks, worst case {}", got.clocks, prog.worst_clocks);
        let held = |s: &FxState| -> Vec<i128> {
            b_ports(s).into_iter().filter(|(p, _)| inp::HELD.contains(p)).map(|(_, x)| x).collect()
        };
        let w_of = |s: &FxState| [s.f.a1sq, s.f.a2sq].map(i128::from).to_vec();
        let (kept, prev) = match &want {
            Ok(s) if s.update.is_some() => (held(s.update.as_ref().expect("an update")), w_of(&cs.b)),
            _ => (held(&cs.b), w_of(&cs.w)),
        };
        prop_assert_eq!(&got.held, &kept, "held registers, {}", ctx());
        prop_assert_eq!(&got.prev, &prev, "previous registers, {}", ctx());
        // W's held parts those of `s`.
        let w_with = |s: &FxState| {
            let mut w = cs.w;
            (w.f.a1sq, w.f.a2sq) = (s.f.a1sq, s.f.a2sq);
            w
        };
        let wb = w_with(&cs.b);
        let same = run_from(&prog, &cfg, &win, &wb, &cs.b, cs.gear, Start::Held);
        prop_assert_eq!(&same.outcome, &solve(&win, &wb, &cs.b, cs.gear, &cfg, &f), "no swap at the tick, {}", ctx());
        let init = FxState::initial(FxFactors::initial(&cfg));
        let wi = w_with(&init);
        let fresh = run_from(&prog, &cfg, &win, &wi, &init, cs.gear, Start::Fresh(&cs.b));
        prop_assert_eq!(&fresh.outcome, &solve(&win, &wi, &init, cs.gear, &cfg, &f), "after a reset, {}", ctx());
        for c in [same.clocks, fresh.clocks] {
            prop_assert!(c <= prog.worst_clocks, "{} clocks, worst case {}", c, prog.worst_clocks);
        }
        most = most.max(got.clocks);
        match want {
            Err(_) => seen[0] += 1,
            Ok(s) => match s.update {
                None => seen[1] += 1,
                Some(n) => {
                    let mv = |o: i64, no: i64, g: u64| {
                        wrap_s(round_shr(i128::from(o - no) * i128::from(g), gs), f.point) as i64
                    };
                    let exp = (mv(cs.b.f.offset1, n.f.offset1, cs.b.f.g1), mv(cs.b.f.offset2, n.f.offset2, cs.b.f.g2));
                    prop_assert_eq!(got.anchor_move, Some(exp), "anchor move, {}", ctx());
                    seen[if n.tracked > 0 { 3 } else { 2 }] += 1;
                    seen[4] += u32::from(s.converged);
                    seen[5] += u32::from(n.detect.iter().any(|d| d.k > 0));
                }
            },
        }
    }
    Ok((seen, most))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]
    #[test]
    fn ucode_follows_the_model(draws in prop::collection::vec(draw(), 150..200)) {
        check(&draws, &PipelineConfig::default(), corpus())?;
    }
}

/// Every co-simulated configuration (its own corpus and widths), on a
/// fixed seed's draws: the program is written per configuration.
#[test]
fn ucode_follows_the_model_on_every_config() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[11; 32]);
    let mut runner = TestRunner::new_with_rng(Config::default(), rng);
    let draws: Vec<Draw> = (0..400).map(|_| draw().new_tree(&mut runner).expect("draw").current()).collect();
    for name in configs() {
        let cfg = config(name).expect("built");
        let p = solver_program(&cfg);
        eprintln!("{name}: {} limbs a wide value, {} registers", p.limbs, p.registers);
        let (seen, most) = check(&draws, &cfg, &corpus_of(&cfg)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let prog = solver_program(&cfg);
        eprintln!(
            "{name}: {} instructions, worst case {} clocks (tick {}), longest run {most}; outcomes {seen:?}",
            prog.code.len(),
            prog.worst_clocks,
            u64::from(cfg.window_len) * u64::from(cfg.clocks_per_sample)
        );
    }
}

/// A configuration whose products' operands round up to more limbs than
/// its widest value (so the program is written with wider values; before
/// that, `validate()` panicked on it): the program still follows the model.
#[test]
fn ucode_follows_the_model_where_products_widen_the_values() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let cfg = PipelineConfig {
        adc_bits: 10,
        offset_frac_bits: 5,
        comp_frac_bits: 4,
        gain_frac_bits: 13,
        t_frac_bits: 15,
        r_frac_bits: 5,
        est_drop_bits: 3,
        div_frac_bits: 20,
        axis_frac_bits: 8,
        cordic_iterations: 28,
        cordic_guard_bits: 2,
        angle_bits: 20,
        window_len: 1092,
        max_window_ticks: 9,
        smoothing_shift: 6,
        drift_shift: 8,
        refine_tol_log2: 4,
        reacquire_tol_log2: 8,
        conv_tol_log2: 21,
        anchor_decimation_log2: 5,
        anchor_slots_log2: 0,
        min_amplitude_lsb: 64,
        initial_amplitude_lsb: 341,
        ..PipelineConfig::default()
    };
    cfg.validate().expect("a valid configuration");
    let prog = solver_program(&cfg);
    assert!(prog.widened > 0, "the configuration no longer widens: {} limbs", prog.limbs);
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[13; 32]);
    let mut runner = TestRunner::new_with_rng(Config::default(), rng);
    let draws: Vec<Draw> = (0..300).map(|_| draw().new_tree(&mut runner).expect("draw").current()).collect();
    let (seen, _) = check(&draws, &cfg, &corpus_of(&cfg)).expect("the widened program follows the model");
    eprintln!("widened by {}: {} limbs; outcomes {seen:?}", prog.widened, prog.limbs);
}

/// The draws reach every outcome, and the program's clocks stay within its
/// worst case (printed with the longest run seen).
#[test]
fn ucode_draws_reach_every_outcome() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(Config::default(), rng);
    let draws: Vec<Draw> = (0..600).map(|_| draw().new_tree(&mut runner).expect("draw").current()).collect();
    let (seen, most) = check(&draws, &PipelineConfig::default(), corpus()).expect("the program follows the model");
    let prog = solver_program(&PipelineConfig::default());
    eprintln!(
        "ucode: {} instructions, worst case {} clocks, longest run {most}; outcomes {seen:?}",
        prog.code.len(),
        prog.worst_clocks
    );
    assert!(seen.iter().all(|&n| n > 0), "an outcome never drawn: {seen:?}");
}
