//! The microcoded solver (`fxp::ucode`) against `fxp::solver::solve` and
//! the swap's anchor move, on the block test's draws (`solver_draws`):
//! every outcome, every register of the new state, the anchor move, and
//! the clocks within the program's worst case. No RTL: the machine is the
//! model's; the widths come from the generated header.

mod solver_draws;

use std::collections::HashMap;

use amrcomp_cosim::{config, configs};
use amrcomp_model::fxp::arith::{round_shr, wrap_s};
use amrcomp_model::fxp::hdl::header;
use amrcomp_model::fxp::solver::{solve, FxWindow};
use amrcomp_model::fxp::ucode::{program::solver_program, run};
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
