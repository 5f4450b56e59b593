//! Block test of `ucode_cpu` (the solver machine) against its model twin,
//! `fxp::ucode::machine::Machine`, running the default configuration's
//! program (the header's ROM) on the solver block test's draws: every
//! output port's limbs, the clock count from start to done, and the
//! machine's own clock count equal, draw by draw, starts back to back. The
//! test is the loader: before each start it writes the program's preloaded
//! registers (the window sums) and its held registers (the draw's B, as the
//! last update left them) through the load port, a limb a clock.

mod solver_draws;

use amrcomp_cosim::block::Block;
use amrcomp_model::fxp::solver::FxWindow;
use amrcomp_model::fxp::ucode::asm::V;
use amrcomp_model::fxp::ucode::machine::Machine;
use amrcomp_model::fxp::ucode::ports::out;
use amrcomp_model::fxp::ucode::{inputs, program::solver_program};
use amrcomp_model::fxp::PipelineConfig;
use proptest::prelude::*;
use solver_draws::{draw, make, Draw};

/// Runs one solve on the block; returns the limbs written to each output
/// port and the clocks from the start edge to done_o.
fn run_rtl(blk: &mut Block, ins: &[i128], loads: &[(u8, V)]) -> Result<(Vec<Vec<u16>>, u64), TestCaseError> {
    let mut outs = vec![Vec::new(); out::COUNT];
    for &(port, v) in loads {
        for i in 0..v.n {
            blk.set("ld_we_i", 1, 1);
            blk.set("ld_wa_i", i128::from(v.at + i), 8);
            blk.set("ld_wd_i", (ins[port as usize] >> (16 * u32::from(i)).min(127)) & 0xffff, 16);
            blk.clock();
        }
    }
    blk.set("ld_we_i", 0, 1);
    blk.set("start_i", 1, 1);
    blk.clock();
    blk.set("start_i", 0, 1);
    let mut clocks = 0u64;
    loop {
        let (p, l) = (blk.get("in_port_o") as usize, blk.get("in_limb_o") as u32);
        let v = ins.get(p).copied().unwrap_or(0);
        blk.set("in_data_i", (v >> (16 * l).min(127)) & 0xffff, 16);
        if blk.get("out_we_o") == 1 {
            let (p, l) = (blk.get("out_port_o") as usize, blk.get("out_limb_o") as usize);
            prop_assert!(p < out::COUNT, "ucode_cpu: output port {} out of range", p);
            if outs[p].len() <= l {
                outs[p].resize(l + 1, 0);
            }
            outs[p][l] = blk.get("out_data_o") as u16;
        }
        if blk.get("done_o") == 1 {
            break;
        }
        prop_assert!(clocks < 100_000, "ucode_cpu: no done_o after {} clocks", clocks);
        blk.clock();
        clocks += 1;
    }
    Ok((outs, clocks))
}

fn stream(draws: &[Draw]) -> Result<u64, TestCaseError> {
    let cfg = PipelineConfig::default();
    let prog = solver_program(&cfg);
    let mut blk = Block::new("ucode_cpu_cfg");
    blk.reset();
    let p = |n: &str| -> u32 {
        let h = amrcomp_model::fxp::hdl::header(&cfg);
        h.lines()
            .find_map(|l| l.strip_prefix(&format!("localparam integer {n} = "))?.split(';').next()?.parse().ok())
            .unwrap_or_else(|| panic!("header: no {n}"))
    };
    let widths: std::collections::HashMap<&str, u32> =
        ["OffsetW", "AdcBits", "AccTriNumW", "AccTriDenW", "AccPairNumW", "AccPairDenW", "NoiseSumW", "NoiseCountW"]
            .into_iter()
            .map(|n| (n, p(n)))
            .collect();
    let mut most = 0;
    for (i, d) in draws.iter().enumerate() {
        let cs = make(d, &|n| widths[n]);
        let win =
            FxWindow { sums: &cs.sums, extremes: &cs.ext, noise: &cs.noise, covered: cs.covered, ticks: cs.ticks };
        let ins = inputs(&win, &cs.w, &cs.b, cs.gear);
        let loads: Vec<(u8, V)> = prog.preloads.iter().chain(&prog.held).copied().collect();
        let mut m = Machine::new(&prog.code, ins.clone(), out::COUNT);
        m.preload(&loads);
        m.run(1_000_000);
        let (outs, clocks) = run_rtl(&mut blk, &ins, &loads)?;
        for (k, want) in m.outputs.iter().enumerate() {
            prop_assert_eq!(&outs[k], want, "ucode_cpu: output port {} at draw {}: {:?}", k, i, d);
        }
        prop_assert_eq!(clocks, m.clocks, "ucode_cpu: clocks at draw {}", i);
        most = most.max(clocks);
        blk.clock();
    }
    Ok(most)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3, ..ProptestConfig::default() })]
    #[test]
    fn ucode_cpu_follows_the_machine(draws in prop::collection::vec(draw(), 60..90)) {
        stream(&draws)?;
    }
}
