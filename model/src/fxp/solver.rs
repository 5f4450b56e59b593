//! The fixed-point solver: the f64 solver's steps
//! ([`crate::online::solver`]) on integers, with one sequential divider and
//! one bit-serial square root.
//!
//! In order, with `W` the factors the window used and `B` the factors in
//! force while solving (formats in [`super::config::Formats`]):
//!
//! 1. reject `NO_COVERAGE` if not covered; reject `SINGULAR` if `Σ|den|`,
//!    `Σ|den7|` or `Σ|den8|` is 0, or `Σ sign7·num ≤ 0`, `Σ sign8·num ≤ 0`;
//! 2. `cu = div_round_s(Σ sign·num1 · 2^DF, Σ|den|)` (and `cv`), point·2^−DF,
//!    magnitude `q_centre` bits; `s1 = div_round_u(Σ sign7·num · 2^AF, Σ|den7|)`
//!    (and `s2`), point²·2^−AF, `q_axis` bits; any divider flag → `SINGULAR`;
//! 3. `o1 = sat(W.o1 + round_shift(cu·W.t, shift_offset), offset)`;
//!    `a1² = sat_u(round_shift(s1·W.t², shift_a2), r)` (and bridge 2);
//! 4. smoothing, unless this is the first update: `x ← B.x + round_shr(x − B.x, shift)`
//!    for o1, o2, a1², a2²;
//! 5. `mean_r = (a1² + a2² + 1) >> 1`; `q1 = div_round_u(a1² · 2^(2TF), mean_r)`
//!    (`q_ratio` bits); `t = isqrt(q1)` (TF fractional bits, floor);
//!    `g1 = div_round_u(2^(TF+GF), t)` (`q_gain` bits); same for bridge 2; a
//!    zero `mean_r` or `t`, or a flag, → `SINGULAR`;
//! 6. settled when `(o_est − B.o)² ≤ (B.R · 2^(2·OF)) >> (RF + 2·tol)` for both
//!    offsets and `|a²_est − B.a²| · 2^tol ≤ 2·B.R` for both amplitudes,
//!    never on the first update.

use super::accumulate::FxSums;
use super::arith::{round_shift, round_shr, sat_s, sat_u};
use super::config::{Formats, PipelineConfig};
use super::divider::{div_round_s, div_round_u};
use super::factors::FxFactors;
use super::sqrt::isqrt;
use crate::online::sequencer::{Reject, Solution};

/// Solves one window (steps 1–6).
pub fn solve(
    s: &FxSums,
    covered: bool,
    w: &FxFactors,
    b: &FxFactors,
    first: bool,
    cfg: &PipelineConfig,
    f: &Formats,
) -> Result<Solution<FxFactors>, Reject> {
    if !covered {
        return Err(Reject::NoCoverage);
    }
    if s.tri_den <= 0 || s.pair_den7 <= 0 || s.pair_den8 <= 0 || s.pair_num7 <= 0 || s.pair_num8 <= 0 {
        return Err(Reject::Singular);
    }
    let (df, af, tf, gf) = (cfg.div_frac_bits, cfg.axis_frac_bits, cfg.t_frac_bits, cfg.gain_frac_bits);
    let (cu, d1) = div_round_s(s.tri_num1 << df, s.tri_den as u128, f.q_centre);
    let (cv, d2) = div_round_s(s.tri_num2 << df, s.tri_den as u128, f.q_centre);
    let s1 = div_round_u((s.pair_num7 as u128) << af, s.pair_den7 as u128, f.q_axis);
    let s2 = div_round_u((s.pair_num8 as u128) << af, s.pair_den8 as u128, f.q_axis);
    if d1.failed() || d2.failed() || s1.failed() || s2.failed() || s1.q == 0 || s2.q == 0 {
        return Err(Reject::Singular);
    }
    let off = |o: i64, c: i128, t: u64| sat_s(o as i128 + round_shift(c * t as i128, f.shift_offset), f.offset).0;
    let amp = |sq: u128, t: u64| sat_u(round_shift((sq * t as u128 * t as u128) as i128, f.shift_a2), f.r).0;
    let e_o1 = off(w.offset1, cu, w.t);
    let e_o2 = off(w.offset2, cv, w.t1);
    let e_a1 = amp(s1.q, w.t);
    let e_a2 = amp(s2.q, w.t1);
    let smooth = |base: i128, est: i128| if first { est } else { base + round_shr(est - base, cfg.smoothing_shift) };
    let o1 = smooth(b.offset1 as i128, e_o1);
    let o2 = smooth(b.offset2 as i128, e_o2);
    let a1 = smooth(b.a1sq as i128, e_a1);
    let a2 = smooth(b.a2sq as i128, e_a2);
    let r = (a1 + a2 + 1) >> 1;
    if r <= 0 || a1 <= 0 || a2 <= 0 {
        return Err(Reject::Singular);
    }
    let gain = |a: i128| {
        let q = div_round_u((a as u128) << (2 * tf), r as u128, f.q_ratio);
        let t = isqrt(q.q, f.sqrt);
        let g = div_round_u(1u128 << (tf + gf), t, f.q_gain);
        (t, g, q.failed() || g.failed() || t == 0)
    };
    let (t1v, g1v, bad1) = gain(a1);
    let (t2v, g2v, bad2) = gain(a2);
    if bad1 || bad2 {
        return Err(Reject::Singular);
    }
    let factors = FxFactors {
        offset1: o1 as i64,
        offset2: o2 as i64,
        g1: g1v.q as u64,
        g2: g2v.q as u64,
        t: t1v as u64,
        t1: t2v as u64,
        a1sq: a1 as u64,
        a2sq: a2 as u64,
        mean_r: r as u64,
    };
    let tol = cfg.conv_tol_log2;
    let br = b.mean_r as i128;
    let off_ok = |e: i128, base: i64| {
        let d = e - base as i128;
        d * d <= (br << (2 * cfg.offset_frac_bits)) >> (cfg.r_frac_bits + 2 * tol)
    };
    let amp_ok = |e: i128, base: u64| (e - base as i128).abs() << tol <= 2 * br;
    let within_tol =
        !first && off_ok(e_o1, b.offset1) && off_ok(e_o2, b.offset2) && amp_ok(e_a1, b.a1sq) && amp_ok(e_a2, b.a2sq);
    Ok(Solution { update: Some(factors), next: crate::online::sequencer::Gear::Track, converged: within_tol })
}
