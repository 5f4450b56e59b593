//! Block test of `regfile`, the solver's scratch register file (one write
//! port, two synchronous read ports whose outputs hold between reads),
//! against a plain memory: at 2-bit addresses and 5-bit words (port b's 3),
//! and at the solver's own (folded: 16 words of the wider of the seed's and
//! the sums' widths, port b the seed's or the denominators'). As the solver
//! does, no edge reads a word it writes (the memories carry `no_rw_check`;
//! an edge may write one word and read others), and a word is read only
//! once written (there is no reset). Port b returns a word's low `WidthB`
//! bits.

use amrcomp_cosim::block::Block;
use proptest::prelude::*;

/// One step: (write, read) selectors, the addresses (write, a, b) and the
/// written word's raw bits.
type RegDraw = (u8, u8, (u8, u8, u8), u128);

fn run(name: &str, steps: &[RegDraw]) -> Result<(), TestCaseError> {
    let mut b = Block::new(name);
    let (w, wb, aw) = (b.param("Width") as u32, b.param("WidthB") as u32, b.param("AddrW") as u32);
    let mut mem: Vec<Option<u128>> = vec![None; 1 << aw];
    let (mut ra_want, mut rb_want) = (None, None);
    for (k, &(wr, rd, (wa, ra, rb), raw)) in steps.iter().enumerate() {
        let addr = |a: u8| usize::from(a) % mem.len();
        let (wa, ra, rb) = (addr(wa), addr(ra), addr(rb));
        // A read only of written words; never a read of the word written at that edge.
        let re = rd % 3 == 0 && mem[ra].is_some() && mem[rb].is_some();
        let we = wr % 2 == 0 && !(re && (wa == ra || wa == rb));
        let wd = raw >> (128 - w);
        for (port, v, bits) in [
            ("we_i", u128::from(we), 1),
            ("wa_i", wa as u128, aw),
            ("wd_i", wd, w),
            ("re_i", u128::from(re), 1),
            ("ra_i", ra as u128, aw),
            ("rb_i", rb as u128, aw),
        ] {
            b.set(port, v as i128, bits);
        }
        b.clock();
        if we {
            mem[wa] = Some(wd);
        }
        if re {
            (ra_want, rb_want) = (mem[ra], mem[rb].map(|v| v & ((1u128 << wb) - 1)));
        }
        // The outputs hold between reads.
        if let Some(v) = ra_want {
            prop_assert_eq!(b.get("rda_o"), v, "{}: rda_o after step {}", name, k);
        }
        if let Some(v) = rb_want {
            prop_assert_eq!(b.get("rdb_o"), v, "{}: rdb_o after step {}", name, k);
        }
    }
    Ok(())
}

fn steps(n: usize) -> impl Strategy<Value = Vec<RegDraw>> {
    prop::collection::vec((any::<u8>(), any::<u8>(), any::<(u8, u8, u8)>(), any::<u128>()), 1..n)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn regfile_small_follows_a_memory(st in steps(200)) {
        run("regfile_small", &st)?;
    }

    #[test]
    fn regfile_configured_follows_a_memory(st in steps(600)) {
        run("regfile_cfg", &st)?;
    }
}
