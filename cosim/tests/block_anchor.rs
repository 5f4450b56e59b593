//! Block test of `anchor_ctl`, the control of the sector anchors that both
//! accumulators hold (the LFSR and the slot it picks, the indices of the
//! sample's sector and the next two, the valid bits and their emptying, the
//! store rule, the move register), against its model twin
//! `control::anchors::SectorRegs`, on its own: at small widths (two
//! slots a sector, every second LFSR state replacing a valid anchor) and at
//! the configured ones.
//!
//! The test plays an accumulator: at each step it drives en/empty/use/move,
//! the sector and the move, checks the combinational outputs before the
//! edge (the indices and valid bits of a sample that feeds the estimator,
//! the store decision, the move register before and after the move), then
//! clocks. The model stores a point unique to the step, so that a store is
//! seen as a change of its registers.

use amrcomp_cosim::block::Block;
use amrcomp_model::control::anchors::SectorRegs;
use amrcomp_model::fxp::arith::wrap_s;
use proptest::prelude::*;

/// One step: (en, empty, use, move, sector) selectors and the move.
type AnchorDraw = (u8, u8, u8, u8, u8, i64, i64);

fn run(name: &str, steps: &[AnchorDraw]) -> Result<(), TestCaseError> {
    let mut b = Block::new(name);
    b.reset();
    let (pw, slots) = (b.param("PointW") as u32, b.param("AnchorSlots") as u32);
    let mut regs = SectorRegs::<usize>::new(b.param("AnchorDecim") as u32, slots);
    let wrap = |v: i64| wrap_s(i128::from(v), pw) as i64;
    let (mut mx, mut my) = (0i64, 0i64);
    for (k, &(en, em, us, mv, s, dx, dy)) in steps.iter().enumerate() {
        let (en, empty, use_, mv, s) = (en != 0, em == 0, us != 0, mv == 0, s % 4);
        let (dx, dy) = (wrap(dx), wrap(dy));
        for (port, v, w) in [
            ("en_i", i64::from(en), 1),
            ("empty_i", i64::from(empty), 1),
            ("use_i", i64::from(use_), 1),
            ("move_i", i64::from(mv), 1),
            ("s_i", i64::from(s), 2),
            ("dx_i", dx, pw),
            ("dy_i", dy, pw),
        ] {
            b.set(port, i128::from(v), w);
        }
        b.eval();
        let next = if mv { (wrap(mx + dx), wrap(my + dy)) } else { (mx, my) };
        let got = |p: &str| b.get_signed(p, pw) as i64;
        prop_assert_eq!((got("mq_x_o"), got("mq_y_o")), (mx, my), "{}: the move register at step {}", name, k);
        prop_assert_eq!((got("mx_o"), got("my_o")), next, "{}: the sample's move at step {}", name, k);
        if en && empty {
            regs.clear();
        }
        let mut stored = false;
        if en && use_ {
            regs.next_slot();
            let idx = |sec: u8| (u128::from(sec % 4) << slots) | regs.slot() as u128;
            let (nb, nc) = regs.anchors(s);
            let idxs = (b.get("i0_o"), b.get("i1_o"), b.get("i2_o"));
            prop_assert_eq!(idxs, (idx(s), idx(s + 1), idx(s + 2)), "{}: indices at step {}", name, k);
            let vld = (b.get("b_vld_o") == 1, b.get("c_vld_o") == 1);
            prop_assert_eq!(vld, (nb.is_some(), nc.is_some()), "{}: valid bits at step {}", name, k);
            let before = regs;
            regs.store(s, (k, k));
            stored = regs != before;
        }
        // store_o is the sample's decision (en_i marks the sample); never
        // without use_i.
        if en && use_ {
            prop_assert_eq!(b.get("store_o") == 1, stored, "{}: store at step {}", name, k);
        } else if !use_ {
            prop_assert_eq!(b.get("store_o"), 0, "{}: a store without use_i at step {}", name, k);
        }
        b.clock();
        if en {
            (mx, my) = next;
        }
    }
    Ok(())
}

/// Streams of steps: mostly samples that feed the estimator (so that the
/// slots fill and the store rule decides), some empties and moves, clocks
/// without a sample; moves of any size (wrapping the move register).
fn steps(n: usize) -> impl Strategy<Value = Vec<AnchorDraw>> {
    prop::collection::vec((0u8..6, 0u8..80, 0u8..5, 0u8..12, any::<u8>(), any::<i64>(), any::<i64>()), 1..n)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn anchor_ctl_small_follows_the_model(st in steps(400)) {
        run("anchor_small", &st)?;
    }

    #[test]
    fn anchor_ctl_configured_follows_the_model(st in steps(1500)) {
        run("anchor_cfg", &st)?;
    }
}
