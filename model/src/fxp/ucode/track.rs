//! Steps 3–7 of the solve on the machine: the levels, the use of the
//! window, the tracking update (shifts, detectors, ramps, the amplitudes'
//! drift loop), the gains, the running mean and CONVERGED, the outputs and
//! the anchor move.

use super::asm::{Asm, Label, V};
use super::machine::{Cond, Instr};
use super::ports::{inp, kind, out};
use super::program::{lim, Inputs};
use super::small::{addk, bit_len, br_input, k1, max1, min1};
use crate::control::drift::{ab_shifts, FLOOR, K0, MARGIN, MAX_K, MAX_RUN, RAMP_FRAC, RUN};
use crate::control::gears::MAX_LEVEL;
use crate::fxp::config::{Formats, PipelineConfig};
use crate::fxp::factors::{FxFactors, FxState};

/// `lvl` = the largest `n` in 1..=31 for which `probe(n)` passes, else 0
/// (model: `levels::level`): each test is monotone in `n`, so a binary
/// search of five probes finds it (`probe` jumps to its label on a fail).
fn scan(m: &mut Asm, lvl: V, probe: impl Fn(&mut Asm, V, &mut Label)) {
    let z = m.zero;
    m.mov(lvl, z);
    m.scope(|m| {
        let (cand, step) = (m.alloc(1), m.alloc(1));
        m.ldi(step, 16);
        m.repeat(5, |m| {
            m.add(cand, lvl, step);
            let mut no = m.label();
            probe(m, cand, &mut no);
            m.mov(lvl, cand);
            m.place(no);
            m.shr(step, step, 1);
        });
    });
}

/// `d = base >> (n·mul + add)`, the shift in a register.
fn shr_by(m: &mut Asm, d: V, base: V, n: V, mul: u32, add: u32) {
    m.scope(|m| {
        let s = m.alloc(1);
        m.mov(s, n);
        if mul == 2 {
            m.add(s, s, s);
        }
        addk(m, s, s, add as i64);
        m.emit(Instr::Shrv { d: d.at, a: base.at, na: base.n, n: d.n, b: s.at });
    });
}

/// Jumps to `no` when `a > b` (`n` limbs for the difference).
fn br_gt(m: &mut Asm, a: V, b: V, n: u8, no: &mut Label) {
    m.scope(|m| {
        let t = m.alloc(n);
        m.sub(t, a, b);
    });
    m.br(Cond::Gt, no);
}

/// `d = (e − w)²` of an offset pair, `lim(2·offset + 2)` limbs.
fn dev_sq(m: &mut Asm, d: V, e: V, w: V, f: &Formats) {
    m.scope(|m| {
        let t = m.alloc(lim(f.offset + 1));
        m.sub(t, e, w);
        m.mul(d, t, lim(f.offset + 1), t, lim(f.offset + 1));
    });
}

/// The held registers ([`inp::HELD`]): B's A1², A2², v1..v4, level,
/// tracked, mean level, g1, g2 and the detectors' (sign, run, k), each of
/// its register's limbs.
pub fn held(m: &mut Asm, f: &Formats) -> Vec<(u8, V)> {
    let n = [lim(f.r), lim(f.r), lim(f.drift_o), lim(f.drift_o), lim(f.drift_a), lim(f.drift_a), 1, 1, 1];
    let n = n.into_iter().chain([lim(f.gain); 2]).chain([1; 6]);
    inp::HELD.iter().zip(n).map(|(&p, n)| (p, m.alloc(n))).collect()
}

/// The previous registers ([`inp::W_HELD`]): W's A1², A2² where this
/// solve's tick swapped the last update in.
pub fn prev(m: &mut Asm, f: &Formats) -> Vec<(u8, V)> {
    let n = [lim(f.r), lim(f.r)];
    inp::W_HELD.iter().zip(n).map(|(&p, n)| (p, m.alloc(n))).collect()
}

/// The held registers of W's A1², A2² (B's).
pub fn held_w(held: &[(u8, V)]) -> [V; 2] {
    [held[0].1, held[1].1]
}

/// After a reset (FRESH) the held registers get the initial state's
/// values: the factor registers' reset values (`FxState::initial`).
pub fn fresh_start(m: &mut Asm, held: &[(u8, V)], cfg: &PipelineConfig) {
    let init = super::b_ports(&FxState::initial(FxFactors::initial(cfg)));
    let mut warm = m.label();
    br_input(m, inp::FRESH, Cond::Zero, &mut warm);
    for &(p, h) in held {
        let x = init.iter().find(|&&(q, _)| q == p).map_or(0, |&(_, x)| x);
        if x == 0 {
            let z = m.zero;
            m.mov(h, z);
        } else {
            m.ldi(h, x);
        }
    }
    m.place(warm);
}

/// The offset level of `(e − w)` against `r` (model: `levels::offset_level`).
fn offset_level(m: &mut Asm, lvl: V, e: V, w: V, r: V, cfg: &PipelineConfig, f: &Formats) {
    let lb = lim(f.r + 2 * cfg.offset_frac_bits + 1);
    m.scope(|m| {
        let d2 = m.alloc(2 * lim(f.offset + 1));
        dev_sq(m, d2, e, w, f);
        let (base, bound) = (m.alloc(lb.max(d2.n)), m.alloc(lb.max(d2.n)));
        m.shl(base, r, 2 * cfg.offset_frac_bits);
        let n = bound.n;
        let rf = cfg.r_frac_bits;
        scan(m, lvl, |m, k, no| {
            shr_by(m, bound, base, k, 2, rf);
            br_gt(m, d2, bound, n, no);
        });
    });
}

/// The rest of the solve after the estimate `est` (o1, o2, A1², A2²).
pub fn rest(m: &mut Asm, ins: &Inputs, est: [V; 4], cfg: &PipelineConfig, f: &Formats, bad: &mut Label) {
    let w = ins.w;
    let (wo, wa, wr) = ([w[0], w[1]], [w[4], w[5]], w[6]);
    let of = cfg.offset_frac_bits;
    // B: o1, o2 through their ports (the ramps move them between solves);
    // A1², A2², v1..v4, level, tracked, mean level, g1, g2 and the
    // detectors are the held registers themselves, read only until the
    // update's end (whatever path this solve takes: `Run::held`), after a
    // reset first loaded with the initial state's values (the program's
    // start).
    let mut b: Vec<V> = Vec::new();
    for i in 0..2 {
        let v = m.alloc(lim(f.offset));
        m.input(v, inp::B + i);
        b.push(v);
    }
    b.extend(ins.held.iter().map(|&(_, h)| h));
    let (bx, bv, blvl, btrk, bmlv, bg) =
        ([b[0], b[1], b[2], b[3]], [b[4], b[5], b[6], b[7]], b[8], b[9], b[10], [b[11], b[12]]);
    let bdet: Vec<V> = b[13..19].to_vec();
    let xw = [wo[0], wo[1], wa[0], wa[1]];
    // 3. The deviation level.
    let dev = m.alloc(1);
    m.scope(|m| {
        let d2 = [m.alloc(2 * lim(f.offset + 1)), m.alloc(2 * lim(f.offset + 1))];
        let da = [m.alloc(lim(f.r + 1)), m.alloc(lim(f.r + 1))];
        for i in 0..2 {
            dev_sq(m, d2[i], est[i], wo[i], f);
            m.scope(|m| {
                let t = m.alloc(lim(f.r + 1));
                m.sub(t, est[2 + i], wa[i]);
                m.abs_into(da[i], t, None);
            });
        }
        let lb = lim(f.r + 2 * of + 1).max(d2[0].n);
        let (base, bound) = (m.alloc(lb), m.alloc(lb));
        m.shl(base, wr, 2 * of);
        let (a2, ab) = (m.alloc(lim(f.r + 1)), m.alloc(lim(f.r + 1)));
        m.add(a2, wr, wr);
        let rf = cfg.r_frac_bits;
        scan(m, dev, |m, k, no| {
            shr_by(m, bound, base, k, 2, rf);
            br_gt(m, d2[0], bound, lb, no);
            br_gt(m, d2[1], bound, lb, no);
            shr_by(m, ab, a2, k, 1, 0);
            br_gt(m, da[0], ab, ab.n, no);
            br_gt(m, da[1], ab, ab.n, no);
        });
    });
    // The use of the window (gears::use_of): 0 whole, 1 track, else re-acquire.
    let gp = cfg.gear_params();
    let tracking = m.alloc(1);
    let (mut whole, mut track, mut reacq, mut used) = (m.label(), m.label(), m.label(), m.label());
    m.scope(|m| {
        let t = m.alloc(1);
        m.tst(ins.gear);
        m.br(Cond::Zero, &mut whole);
        let one = m.one;
        m.sub(t, ins.gear, one);
        let mut gear_track = m.label();
        m.br(Cond::NotZero, &mut gear_track);
        // Refine: whole while dev < refine_tol and dev > level + 1.
        let c = k1(m, gp.refine_tol_log2 as i64);
        m.sub(t, dev, c);
        m.br(Cond::NotNeg, &mut track);
        addk(m, t, blvl, 1);
        m.sub(t, dev, t);
        m.br(Cond::Gt, &mut whole);
        m.br(Cond::Always, &mut track);
        m.place(gear_track);
        let c = k1(m, gp.reacquire_tol_log2 as i64);
        m.sub(t, dev, c);
        m.br(Cond::Neg, &mut reacq);
        m.br(Cond::Always, &mut track);
    });
    m.place(reacq);
    m.scope(|m| {
        let z = m.zero;
        m.output(out::NEXT, z);
        m.output(out::CONV, z);
        let v = k1(m, kind::REACQUIRE as i64);
        m.output(out::KIND, v);
    });
    m.emit(Instr::Halt);
    // The new registers x (in est's registers: each estimate is read for
    // the last time before its x is written), the drift registers v and
    // the detectors.
    let x = est;
    let v = [m.alloc(lim(f.drift_o)), m.alloc(lim(f.drift_o)), m.alloc(lim(f.drift_a)), m.alloc(lim(f.drift_a))];
    let det: Vec<V> = (0..6).map(|_| m.alloc(1)).collect();
    let noise = m.alloc(1);
    noise_level(m, noise, wr, cfg, f);
    m.place(whole);
    {
        let z = m.zero;
        for vi in v {
            m.mov(vi, z);
        }
        for d in &det {
            m.mov(*d, z);
        }
        m.mov(tracking, z);
    }
    m.br(Cond::Always, &mut used);
    m.place(track);
    noise_level(m, noise, wr, cfg, f);
    tracking_update(m, &TrackIn { est, xw, bx, bv, btrk, bdet: &bdet, noise, wr }, &x, &v, &det, cfg, f);
    let one = m.one;
    m.mov(tracking, one);
    m.place(used);
    tail(m, ins, &Tail { x, v, det: &det, dev, noise, tracking, btrk, bmlv, bo: [bx[0], bx[1]], bg }, cfg, f, bad);
}

/// The noise level of the window against W's mean(R) (model:
/// `levels::noise_level`): 31 without a count.
fn noise_level(m: &mut Asm, lvl: V, wr: V, cfg: &PipelineConfig, f: &Formats) {
    m.scope(|m| {
        let (sum, cnt) = (m.alloc(lim(f.noise_sum + 1)), m.alloc(lim(f.noise_count + 1)));
        m.input(sum, inp::NSUM);
        m.input(cnt, inp::NCNT);
        let (mut none, mut end) = (m.label(), m.label());
        m.tst(cnt);
        m.br(Cond::Zero, &mut none);
        let w = lim(f.noise_count + f.r + 3 + 2 * cfg.comp_frac_bits).max(sum.n).max(cnt.n + lim(f.r));
        let (p, base, bound) = (m.alloc(w), m.alloc(w), m.alloc(w));
        m.mul(p, cnt, lim(f.noise_count + 1), wr, lim(f.r));
        m.shl(base, p, 2 + 2 * cfg.comp_frac_bits);
        let rf = cfg.r_frac_bits;
        scan(m, lvl, |m, k, no| {
            shr_by(m, bound, base, k, 1, rf);
            br_gt(m, sum, bound, w, no);
        });
        m.br(Cond::Always, &mut end);
        m.place(none);
        m.ldi(lvl, MAX_LEVEL as i128);
        m.place(end);
    });
}

struct TrackIn<'a> {
    est: [V; 4],
    xw: [V; 4],
    bx: [V; 4],
    bv: [V; 4],
    btrk: V,
    bdet: &'a [V],
    noise: V,
    wr: V,
}

/// `d = round_log2(n)`: the count of `j ≥ 1` with `n² ≥ 2^(2j−1)`.
fn round_log2(m: &mut Asm, d: V, n: V, nbits: u32) {
    let z = m.zero;
    m.mov(d, z);
    m.scope(|m| {
        let n2 = m.alloc(2 * lim(nbits));
        m.mul(n2, n, lim(nbits), n, lim(nbits));
        let c = m.alloc(lim(2 * nbits + 2));
        m.ldi(c, 2);
        m.repeat((nbits + 1) as u16, |m| {
            let mut no = m.label();
            m.scope(|m| {
                let t = m.alloc(c.n);
                m.sub(t, n2, c);
            });
            m.br(Cond::Neg, &mut no);
            let one = m.one;
            m.add(d, d, one);
            m.place(no);
            m.add(c, c, c);
            m.add(c, c, c);
        });
    });
}

/// Step 4's tracking branch (model: `solver::solve`, `Use::Track`).
fn tracking_update(m: &mut Asm, t: &TrackIn, x: &[V; 4], v: &[V; 4], det: &[V], cfg: &PipelineConfig, f: &Formats) {
    let (ss, ds) = (cfg.smoothing_shift, cfg.drift_shift);
    // The ticks of a window: the RTL's port has 9 bits (n_i).
    let nbits = (32 - cfg.max_window_ticks.leading_zeros()).max(9);
    let l = m.l;
    m.scope(|m| {
        let n = m.alloc(lim(nbits));
        m.input(n, inp::TICKS);
        // Shifts::of: l = round_log2(n), sh = max(1, min(ss, bit_len(tracked + 1)) − l),
        // j = max(ds − l, max(1, ss − l) + 2).
        let (lg, sh, j) = (m.alloc(1), m.alloc(1), m.alloc(1));
        round_log2(m, lg, n, nbits);
        m.scope(|m| {
            let (u, bl) = (m.alloc(1), m.alloc(1));
            addk(m, u, t.btrk, 1);
            bit_len(m, bl, u, 9);
            let c = k1(m, ss as i64);
            min1(m, u, c, bl);
            m.sub(u, u, lg);
            let one = m.one;
            max1(m, sh, u, one);
            if ds > 0 {
                m.sub(u, c, lg);
                max1(m, u, u, one);
                addk(m, u, u, 2);
                let c2 = k1(m, ds as i64);
                m.sub(bl, c2, lg);
                let z = m.zero;
                max1(m, bl, bl, z);
                max1(m, j, bl, u);
            }
        });
        // The ab table: (a << 8) | b at index k, 0..=MAX_K + 1.
        let tab = m.alloc(if ds > 0 { (MAX_K + 2) as u8 } else { 0 });
        if ds > 0 {
            for k in 0..=MAX_K + 1 {
                let (a, b) = ab_shifts(k);
                m.ldi(tab.limb(k as u8), ((a << 8) | b) as i128);
            }
        }
        // The ramps' n·2^s: s ≤ j ≤ max(ds, ss + 2).
        let den_bits = nbits + ds.max(ss + 2) + 1;
        let nn = m.alloc(lim(nbits));
        let one = m.one;
        max1(m, nn, n, one);
        for i in 0..2 {
            let (e, nu) = (m.alloc(lim(f.offset + 1)), m.alloc(lim(f.offset + 1)));
            m.sub(e, t.est[i], t.xw[i]);
            m.sub(nu, t.est[i], t.bx[i]);
            let lev = m.alloc(1);
            offset_level(m, lev, t.est[i], t.xw[i], t.wr, cfg, f);
            let (sign, run, k) = (det[3 * i], det[3 * i + 1], det[3 * i + 2]);
            let (osign, orun, ok) = (t.bdet[3 * i], t.bdet[3 * i + 1], t.bdet[3 * i + 2]);
            detector_step(m, &DetIn { lev, e, noise: t.noise, sh, j, osign, orun, ok, tab }, sign, run, k, ds > 0);
            // gains: Some((min(a, sh), min(b, j))) when j and k > 0.
            let (mut slow, mut done) = (m.label(), m.label());
            let xs = m.alloc(l);
            if ds > 0 {
                m.tst(k);
                m.br(Cond::Zero, &mut slow);
                let (ga, gb) = (m.alloc(1), m.alloc(1));
                m.scope(|m| {
                    let e8 = m.alloc(1);
                    m.emit(Instr::Ldt { d: e8.at, a: tab.at, b: k.at });
                    m.shr(ga, e8, 8);
                    let ff = k1(m, 0xff);
                    m.and(gb, e8, ff);
                });
                min1(m, ga, ga, sh);
                min1(m, gb, gb, j);
                ramp(m, v[i], t.bv[i], nu, nn, gb, den_bits, f);
                m.scope(|m| {
                    let (p, q) = (m.alloc(l), m.alloc(1));
                    m.round_shrv(p, nu, ga);
                    m.add(xs, t.bx[i], p);
                    addk(m, q, gb, 1);
                    m.round_shrv(p, nu, q);
                    m.add(xs, xs, p);
                });
                m.br(Cond::Always, &mut done);
                m.place(slow);
                ramp(m, v[i], t.bv[i], e, nn, j, den_bits, f);
            } else {
                let z = m.zero;
                m.mov(v[i], z);
            }
            m.scope(|m| {
                let p = m.alloc(l);
                m.round_shrv(p, nu, sh);
                m.add(xs, t.bx[i], p);
            });
            m.place(done);
            m.mov(x[i], xs);
        }
        for i in 2..4 {
            m.scope(|m| {
                let (e, p) = (m.alloc(l), m.alloc(l));
                if ds > 0 {
                    m.sub(e, t.est[i], t.xw[i]);
                    m.add(e, t.bv[i], e);
                    m.sat_s(v[i], e, f.drift_a);
                } else {
                    let z = m.zero;
                    m.mov(v[i], z);
                }
                m.sub(e, t.est[i], t.bx[i]);
                m.round_shrv(p, e, sh);
                m.add(x[i], t.bx[i], p);
                if ds > 0 {
                    m.round_shr(p, v[i], ds);
                    m.add(x[i], x[i], p);
                }
            });
        }
    });
}

struct DetIn {
    lev: V,
    e: V,
    noise: V,
    sh: V,
    j: V,
    osign: V,
    orun: V,
    ok: V,
    tab: V,
}

/// `Detector::step` (control::drift) into (sign, run, k).
fn detector_step(m: &mut Asm, d: &DetIn, sign: V, run: V, k: V, has_j: bool) {
    m.scope(|m| {
        let t = m.alloc(1);
        let (mut below, mut set) = (m.label(), m.label());
        // above = lev + MARGIN <= noise && lev <= FLOOR
        addk(m, t, d.lev, MARGIN as i64);
        m.sub(t, t, d.noise);
        m.br(Cond::Gt, &mut below);
        let fl = k1(m, FLOOR as i64);
        m.sub(t, d.lev, fl);
        m.br(Cond::Gt, &mut below);
        // sg = e > 0 ? 1 : −1
        let sg = m.alloc(1);
        let (mut pos, mut sgd) = (m.label(), m.label());
        m.tst(d.e);
        m.br(Cond::Gt, &mut pos);
        m.ldi(sg, -1);
        m.br(Cond::Always, &mut sgd);
        m.place(pos);
        let one = m.one;
        m.mov(sg, one);
        m.place(sgd);
        let mut fresh = m.label();
        m.sub(t, sg, d.osign);
        m.br(Cond::NotZero, &mut fresh);
        addk(m, run, d.orun, 1);
        let mr = k1(m, MAX_RUN as i64);
        min1(m, run, run, mr);
        m.mov(sign, sg);
        m.br(Cond::Always, &mut set);
        m.place(fresh);
        m.mov(sign, sg);
        m.mov(run, one);
        m.br(Cond::Always, &mut set);
        m.place(below);
        let z = m.zero;
        m.mov(sign, z);
        m.mov(run, z);
        m.place(set);
        // k
        let z = m.zero;
        m.mov(k, z);
        let mut kd = m.label();
        m.tst(d.ok);
        m.br(Cond::Zero, &mut kd);
        if has_j {
            addk(m, k, d.ok, 1);
            let mut zero_k = m.label();
            let mk = k1(m, MAX_K as i64);
            m.sub(t, k, mk);
            m.br(Cond::Gt, &mut zero_k);
            let (a, b) = (m.alloc(1), m.alloc(1));
            let e8 = m.alloc(1);
            m.emit(Instr::Ldt { d: e8.at, a: d.tab.at, b: k.at });
            m.shr(a, e8, 8);
            let ff = k1(m, 0xff);
            m.and(b, e8, ff);
            // k = 0 when b >= j && a >= sh
            m.sub(t, b, d.j);
            m.br(Cond::Neg, &mut kd);
            m.sub(t, a, d.sh);
            m.br(Cond::Neg, &mut kd);
            m.place(zero_k);
            m.mov(k, z);
        }
        m.place(kd);
        if has_j {
            // k == 0 && self.k == 0 && run >= RUN → k = K0, run = 0
            let mut no = m.label();
            m.tst(k);
            m.br(Cond::NotZero, &mut no);
            m.tst(d.ok);
            m.br(Cond::NotZero, &mut no);
            let rr = k1(m, RUN as i64);
            m.sub(t, run, rr);
            m.br(Cond::Neg, &mut no);
            m.ldi(k, K0 as i128);
            m.mov(run, z);
            m.place(no);
        }
    });
}

/// `v = sat_s(r + div_round_s(num·2^RAMP_FRAC, n·2^s, drift_o).q, drift_o)`.
#[allow(clippy::too_many_arguments)]
fn ramp(m: &mut Asm, v: V, r: V, num: V, n: V, s: V, den_bits: u32, f: &Formats) {
    m.scope(|m| {
        let (a, den, q) =
            (m.alloc(lim(f.offset + 2 + RAMP_FRAC).max(r.n) + 1), m.alloc(lim(den_bits)), m.alloc(lim(f.drift_o + 1)));
        m.shl(a, num, RAMP_FRAC);
        m.emit(Instr::Shlv { d: den.at, a: n.at, na: n.n, n: den.n, b: s.at });
        m.div_round_s(q, a, den, f.drift_o, None);
        m.add(a, r, q);
        m.sat_s(v, a, f.drift_o);
    });
}

struct Tail<'a> {
    x: [V; 4],
    v: [V; 4],
    det: &'a [V],
    dev: V,
    noise: V,
    tracking: V,
    btrk: V,
    bmlv: V,
    bo: [V; 2],
    bg: [V; 2],
}

/// Steps 5–7 and the outputs.
fn tail(m: &mut Asm, ins: &Inputs, t: &Tail, cfg: &PipelineConfig, f: &Formats, bad: &mut Label) {
    let l = m.l;
    let of = cfg.offset_frac_bits;
    let tf = cfg.t_frac_bits;
    let o = [m.alloc(lim(f.offset)), m.alloc(lim(f.offset))];
    let a = [m.alloc(lim(f.r + 1)), m.alloc(lim(f.r + 1))];
    let r = m.alloc(lim(f.r + 1));
    m.sat_s(o[0], t.x[0], f.offset);
    m.sat_s(o[1], t.x[1], f.offset);
    m.sat_u(a[0], t.x[2], f.r);
    m.sat_u(a[1], t.x[3], f.r);
    m.add(r, a[0], a[1]);
    let one = m.one;
    m.add(r, r, one);
    m.shr(r, r, 1);
    for v in [r, a[0], a[1]] {
        m.tst(v);
        m.br(Cond::Le, bad);
    }
    let tt = [m.alloc(lim(f.sqrt)), m.alloc(lim(f.sqrt))];
    let g = [m.alloc(lim(f.q_gain + 1)), m.alloc(lim(f.q_gain + 1))];
    for i in 0..2 {
        m.scope(|m| {
            let (num, q) = (m.alloc(l), m.alloc(lim(f.q_ratio + 1)));
            m.shl(num, a[i], 2 * tf);
            m.div_round_u(q, num.bits(f.r + 2 * tf), r, f.q_ratio, Some(&mut *bad));
            m.isqrt(tt[i], q, f.sqrt);
            m.tst(tt[i]);
            m.br(Cond::Zero, bad);
            let c = m.alloc(lim(tf + cfg.gain_frac_bits + 1));
            m.ldi(c, 1i128 << (tf + cfg.gain_frac_bits));
            m.div_round_u(g[i], c, tt[i], f.q_gain, Some(&mut *bad));
        });
    }
    // mean_level, tracked, CONVERGED.
    let (mlv, trk, conv, nxt) = (m.alloc(1), m.alloc(1), m.alloc(1), m.alloc(1));
    let z = m.zero;
    m.mov(mlv, z);
    m.mov(trk, z);
    m.mov(conv, z);
    let one = m.one;
    m.mov(nxt, one);
    let mut fin = m.label();
    m.tst(t.tracking);
    m.br(Cond::Zero, &mut fin);
    m.scope(|m| {
        let (d, s, u) = (m.alloc(1), m.alloc(1), m.alloc(1));
        // m = prev + ((8·dev − prev) >> min(ss, bit_len(tracked)))
        m.shl(d, t.dev, 3);
        m.sub(d, d, t.bmlv);
        bit_len(m, s, t.btrk, 9);
        let c = k1(m, cfg.smoothing_shift as i64);
        min1(m, s, c, s);
        m.emit(Instr::Shrv { d: u.at, a: d.at, na: 1, n: 1, b: s.at });
        m.add(mlv, t.bmlv, u);
        // tracked + 1, at most 255
        addk(m, trk, t.btrk, 1);
        let c = k1(m, 255);
        min1(m, trk, trk, c);
        // need = min(conv_tol, noise); converged = mean ≥ 8·need
        let c = k1(m, cfg.conv_tol_log2 as i64);
        min1(m, s, c, t.noise);
        m.shl(d, s, 3);
        m.sub(d, mlv, d);
        let mut no = m.label();
        m.br(Cond::Neg, &mut no);
        let one = m.one;
        m.mov(conv, one);
        m.place(no);
        let two = k1(m, 2);
        m.mov(nxt, two);
    });
    m.place(fin);
    let _ = ins;
    // The anchor move: round_shr((B.o − o)·B.g, GS + ED).
    let gs = of + cfg.gain_frac_bits - cfg.comp_frac_bits + cfg.est_drop_bits;
    let dx = [m.alloc(lim(f.point)), m.alloc(lim(f.point))];
    for i in 0..2 {
        m.scope(|m| {
            let (d, p) = (m.alloc(lim(f.offset + 1)), m.alloc(l));
            m.sub(d, t.bo[i], o[i]);
            m.mul(p, d, lim(f.offset + 1), t.bg[i], lim(f.gain));
            m.round_shr(dx[i], p, gs);
        });
    }
    // Outputs.
    m.output(out::NEXT, nxt);
    m.output(out::CONV, conv);
    for (i, vv) in [o[0], o[1], g[0], g[1], tt[0], tt[1], a[0], a[1], r].into_iter().enumerate() {
        m.output(out::F + i as u8, vv);
    }
    m.output(out::V, t.v[0]);
    m.output(out::V + 1, t.v[1]);
    m.output(out::DX, dx[0]);
    m.output(out::DX + 1, dx[1]);
    // The state in force's W parts into the previous registers, then the
    // new state's held parts, in the order of inp::HELD (the swap after
    // this update puts the same values in force).
    for (&(_, p), h) in ins.prev.iter().zip(held_w(&ins.held)) {
        m.mov(p, h);
    }
    let new = [a[0], a[1], t.v[0], t.v[1], t.v[2], t.v[3], t.dev, trk, mlv, g[0], g[1]];
    let new = new.into_iter().chain(t.det.iter().copied());
    for (&(_, h), v) in ins.held.iter().zip(new) {
        m.mov(h, v);
    }
    m.scope(|m| {
        let k = k1(m, kind::UPDATE as i64);
        m.output(out::KIND, k);
    });
    m.emit(Instr::Halt);
}
