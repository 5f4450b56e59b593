//! The seed on the machine: [`crate::fxp::extremes::seed`] step for step.

use super::asm::{Asm, Label, V};
use super::machine::Cond;
use super::ports::inp;
use super::program::lim;
use crate::fxp::config::{Formats, PipelineConfig, SEED_RHO_FRAC};

/// The seed `(o1, o2, A1², A2²)` into `est`; jumps to `bad` where the
/// model returns `None`.
pub fn seed(m: &mut Asm, est: [V; 4], cfg: &PipelineConfig, f: &Formats, bad: &mut Label) {
    let a = cfg.adc_bits;
    let (rh, of) = (SEED_RHO_FRAC, cfg.offset_frac_bits);
    m.scope(|m| {
        let vld = m.alloc(1);
        m.input(vld, inp::EVLD);
        let all = m.konst(15);
        m.scope(|m| {
            let t = m.alloc(1);
            m.sub(t, vld, all);
        });
        m.br(Cond::NotZero, bad);
        let e: Vec<V> = (0..8)
            .map(|i| {
                let v = m.alloc(lim(a));
                m.input(v, inp::EX + i);
                v
            })
            .collect();
        let (x1, y1, x2, y2, x3, y3, x4, y4) = (e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7]);
        let w = lim(a + 3);
        let nv = |m: &mut Asm| m.alloc(w);
        let (sx, sy, p, q) = (nv(m), nv(m), nv(m), nv(m));
        let (ad, as_, bd, bs) = (nv(m), nv(m), nv(m), nv(m));
        m.add(sx, x1, x3);
        m.add(sy, y2, y4);
        m.sub(p, x1, x3);
        m.sub(q, y2, y4);
        m.sub(ad, y1, y3);
        m.add(as_, y1, y3);
        m.sub(as_, as_, sy);
        m.sub(bd, x2, x4);
        m.add(bs, x2, x4);
        m.sub(bs, bs, sx);
        let (b1, b2) = (a + 1, a + 2); // |p|, |q|, |ad|, |bd| < 2^(a+1); |as|, |bs| < 2^(a+2)
        let l = m.l;
        let wide = |m: &mut Asm| m.alloc(l);
        let mulb = |m: &mut Asm, d: V, x: V, xb: u32, y: V, yb: u32| m.mul(d, x, lim(xb), y, lim(yb));
        let dl = wide(m);
        m.scope(|m| {
            let t = m.alloc(l);
            mulb(m, dl, p, b1, q, b1);
            mulb(m, t, ad, b1, bd, b1);
            m.sub(dl, dl, t);
        });
        m.tst(p);
        m.br(Cond::Le, bad);
        m.tst(q);
        m.br(Cond::Le, bad);
        m.tst(dl);
        m.br(Cond::Le, bad);
        let bdl = 2 * a + 3;
        // m11 = p²·δ − 2p·as·bd·bs, m12 = (as² + ad²)·δ + 2as²·ad·bd,
        // m21 = (bs² + bd²)·δ + 2bs²·ad·bd, m22 = q²·δ − 2q·bs·ad·as.
        let (num, den) = (wide(m), wide(m));
        m.scope(|m| {
            let (t, u, s) = (m.alloc(l), m.alloc(l), m.alloc(l));
            let (m11, m12) = (m.alloc(l), m.alloc(l));
            // m11
            mulb(m, t, p, b1, p, b1);
            mulb(m, m11, t, 2 * b1, dl, bdl);
            mulb(m, t, p, b1, as_, b2);
            mulb(m, u, bd, b1, bs, b2);
            mulb(m, s, t, b1 + b2, u, b1 + b2);
            m.add(s, s, s);
            m.sub(m11, m11, s);
            // m21
            let m21 = m12;
            mulb(m, t, bs, b2, bs, b2);
            mulb(m, u, bd, b1, bd, b1);
            m.add(u, t, u);
            mulb(m, m21, u, 2 * b2 + 1, dl, bdl);
            mulb(m, u, ad, b1, bd, b1);
            mulb(m, s, t, 2 * b2, u, 2 * b1);
            m.add(s, s, s);
            m.add(m21, m21, s);
            m.sub(num, m11, m21);
            // m22 − m12
            let m22 = m11;
            mulb(m, t, q, b1, q, b1);
            mulb(m, m22, t, 2 * b1, dl, bdl);
            mulb(m, t, q, b1, bs, b2);
            mulb(m, u, ad, b1, as_, b2);
            mulb(m, s, t, b1 + b2, u, b1 + b2);
            m.add(s, s, s);
            m.sub(m22, m22, s);
            let m12 = m21;
            mulb(m, t, as_, b2, as_, b2);
            mulb(m, u, ad, b1, ad, b1);
            m.add(u, t, u);
            mulb(m, m12, u, 2 * b2 + 1, dl, bdl);
            mulb(m, u, ad, b1, bd, b1);
            mulb(m, s, t, 2 * b2, u, 2 * b1);
            m.add(s, s, s);
            m.add(m12, m12, s);
            m.sub(den, m22, m12);
        });
        m.tst(num);
        m.br(Cond::Le, bad);
        m.tst(den);
        m.br(Cond::Le, bad);
        let rho = m.alloc(lim(f.q_rho));
        m.scope(|m| {
            let t = m.alloc(l);
            let mb = 4 * a + 10;
            m.shl(t, num, rh);
            m.div_round_u(rho, t.bits(mb + rh), den.bits(mb), f.q_rho, Some(&mut *bad));
        });
        m.tst(rho);
        m.br(Cond::Zero, bad);
        let br = f.q_rho;
        // n1 = sx·δ·2^RH + ad·(q·as·ρ − bd·bs·2^RH); o1 = div_round_s(n1·2^OF, δ·2^(RH+1)).
        // n2 = sy·ρ·δ + bd·(p·bs·2^RH − ad·as·ρ); o2 = div_round_s(n2·2^OF, 2·ρ·δ).
        let (o1, o2) = (m.alloc(lim(f.offset + 1)), m.alloc(lim(f.offset + 1)));
        m.scope(|m| {
            let (t, u, s, n) = (m.alloc(l), m.alloc(l), m.alloc(l), m.alloc(l));
            mulb(m, t, q, b1, as_, b2);
            mulb(m, u, t, b1 + b2, rho, br);
            mulb(m, t, bd, b1, bs, b2);
            m.shl(s, t, rh);
            m.sub(u, u, s);
            mulb(m, t, ad, b1, u, b1 + b2 + br.max(rh) + 1);
            mulb(m, u, sx, b1, dl, bdl);
            m.shl(s, u, rh);
            m.add(n, s, t);
            let nb = crate::fxp::hdl::solver_widths(cfg).seed_n + of;
            m.shl(t, n, of);
            m.shl(u, dl, rh + 1);
            m.div_round_s(o1, t.bits(nb), u.bits(bdl + rh + 1), f.offset, Some(&mut *bad));
            // n2
            mulb(m, t, p, b1, bs, b2);
            m.shl(s, t, rh);
            mulb(m, t, ad, b1, as_, b2);
            mulb(m, u, t, b1 + b2, rho, br);
            m.sub(s, s, u);
            mulb(m, t, bd, b1, s, b1 + b2 + br.max(rh) + 1);
            mulb(m, u, sy, b1, rho, br);
            mulb(m, s, u, b1 + br, dl, bdl);
            m.add(n, s, t);
            m.shl(t, n, of);
            mulb(m, u, rho, br, dl, bdl);
            m.add(u, u, u);
            m.div_round_s(o2, t.bits(nb), u.bits(br + bdl + 1), f.offset, Some(&mut *bad));
        });
        m.sat_s(est[0], o1, f.offset);
        m.sat_s(est[1], o2, f.offset);
        // cu = 2·o1 − sx·2^OF, cv = 2·o2 − sy·2^OF; a1 = 2y1 − sy, a3 = 2y3 − sy;
        // T = ((p·2^OF)² + cu²)·2^(RH+1) + ρ·((a1·2^OF − cv)² + (a3·2^OF − cv)²).
        m.scope(|m| {
            let eb = f.offset + 3;
            let (cu, cv, y, z) = (m.alloc(lim(eb)), m.alloc(lim(eb)), m.alloc(lim(eb)), m.alloc(lim(eb)));
            let (t, u, s) = (m.alloc(l), m.alloc(l), m.alloc(l));
            m.add(cu, est[0], est[0]);
            m.shl(t, sx, of);
            m.sub(cu, cu, t);
            m.add(cv, est[1], est[1]);
            m.shl(t, sy, of);
            m.sub(cv, cv, t);
            m.add(t, y1, y1);
            m.sub(t, t, sy);
            m.shl(u, t, of);
            m.sub(y, u, cv);
            m.add(t, y3, y3);
            m.sub(t, t, sy);
            m.shl(u, t, of);
            m.sub(z, u, cv);
            m.shl(t, p, of);
            mulb(m, s, t, b1 + of, t, b1 + of);
            mulb(m, u, cu, eb, cu, eb);
            m.add(s, s, u);
            m.shl(t, s, rh + 1);
            mulb(m, u, y, eb, y, eb);
            mulb(m, s, z, eb, z, eb);
            m.add(u, u, s);
            mulb(m, s, rho, br, u, 2 * eb + 1);
            m.add(t, t, s);
            m.round_shr(u, t, 2 * of + rh + 3 - cfg.r_frac_bits);
            m.sat_u(est[2], u, f.r);
        });
        m.tst(est[2]);
        m.br(Cond::Zero, bad);
        m.scope(|m| {
            let t = m.alloc(l);
            m.shl(t, est[2], rh);
            m.div_round_u(est[3], t.bits(f.r + rh), rho, f.r, Some(&mut *bad));
        });
        m.tst(est[3]);
        m.br(Cond::Zero, bad);
    });
}
