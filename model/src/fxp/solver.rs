//! The fixed-point solver: the f64 solver's steps
//! (`online::solver`) on integers, with one sequential divider, one
//! bit-serial square root and exact products.
//!
//! In order, with `W` the state the window used and `B` the state in force
//! while solving (formats in [`super::config::Formats`]):
//!
//! 1. reject `NO_COVERAGE` if not covered;
//! 2. the estimate `E = (o1, o2, A1², A2²)`:
//!    * gear `Seed`: [`super::extremes::seed`] (`SINGULAR` if it fails);
//!    * otherwise: reject `SINGULAR` if `Σ|den|`, `Σ|den7|` or `Σ|den8|` is
//!      0, or `Σ sign7·num ≤ 0`, `Σ sign8·num ≤ 0`;
//!      `cu = div_round_s(Σ sign·num1 · 2^DF, Σ|den|)` (and `cv`), point·2^−DF,
//!      magnitude `q_centre` bits; `s1 = div_round_u(Σ sign7·num · 2^AF, Σ|den7|)`
//!      (and `s2`), point²·2^−AF, `q_axis` bits; any divider flag or a zero
//!      `s` → `SINGULAR`; `o1 = sat(W.o1 + round_shift(cu·W.t, shift_offset), offset)`,
//!      `A1² = sat_u(round_shift(s1·W.t², shift_a2), r)` (and bridge 2);
//! 3. `dev` = [`super::levels::deviation_level`] of `E` against `W` with
//!    `W.mean_r`; the use of the window by [`gears::use_of`];
//! 4. the new registers:
//!    * whole: `x = E`, drift accumulators 0;
//!    * re-acquire: no update, next gear `Seed`;
//!    * track, with the shifts `sh`, `j` of a window of `n` ticks
//!      ([`Shifts`]) and `ν = x_E − B.x`, `e = x_E − W.x`:
//!      - per offset: the detector steps on [`offset_level`]`(e, W.mean_r)`,
//!        the sign of `e` and the window's noise level; engaged with gains
//!        `(α, β)`: `r = sat(B.r + div_round_s(ν·2^16, n·2^β))`,
//!        `x = B.x + round_shr(ν, α) + round_shr(ν, β + 1)`; slow:
//!        `r = sat(B.r + div_round_s(e·2^16, n·2^j))`,
//!        `x = B.x + round_shr(ν, sh)`; no drift loop: `r = 0`, the same
//!        `x` (`r` is signed `drift_o` bits, offset LSB·2^−16; the quotient
//!        has at most `drift_o` bits, so the divider never overflows);
//!      - per squared amplitude: `v = sat(B.v + e)` (`drift_a` bits; 0
//!        without a drift loop),
//!        `x = B.x + round_shr(ν, sh) + round_shr(v, drift_shift)`;
//!
//!    then `o = sat(x, offset)`, `A² = sat_u(x, r)`;
//! 5. `mean_r = (A1² + A2² + 1) >> 1`; `q1 = div_round_u(A1² · 2^(2TF), mean_r)`
//!    (`q_ratio` bits); `t = isqrt(q1)` (TF fractional bits, floor);
//!    `g1 = div_round_u(2^(TF+GF), t)` (`q_gain` bits); same for bridge 2; a
//!    zero `mean_r`, `A²` or `t`, or a flag, → `SINGULAR`;
//! 6. tracking: `mean_level` by [`gears::mean_level`], `tracked + 1`
//!    (saturated at 255); otherwise both 0;
//! 7. CONVERGED when tracking and `mean_level ≥ 8·min(conv_tol_log2,
//!    noise level)` ([`super::levels::noise_level`] of the window, `W.mean_r`).

use super::accumulate::FxSums;
use super::arith::{round_shift, round_shr, sat_s, sat_u};
use super::config::{Formats, PipelineConfig};
use super::divider::{div_round_s, div_round_u};
use super::factors::{FxFactors, FxState};
use super::levels::{deviation_level, noise_level, offset_level};
use super::noise::FxNoiseMeter;
use super::sqrt::isqrt;
use crate::control::drift::{Detector, Shifts, RAMP_FRAC};
use crate::control::extremes::Extremes;
use crate::control::gears::{self, Use};
use crate::control::sequencer::{Gear, Reject, Solution};

/// What a window holds for the solver.
pub struct FxWindow<'a> {
    pub sums: &'a FxSums,
    pub extremes: &'a Extremes<i64>,
    pub noise: &'a FxNoiseMeter,
    pub covered: bool,
    /// Ticks the window spans.
    pub ticks: u32,
}

/// The estimate of step 2 from the sums, through the window's factors.
fn estimate(s: &FxSums, w: &FxFactors, cfg: &PipelineConfig, f: &Formats) -> Result<[i128; 4], Reject> {
    if s.tri_den <= 0 || s.pair_den7 <= 0 || s.pair_den8 <= 0 || s.pair_num7 <= 0 || s.pair_num8 <= 0 {
        return Err(Reject::Singular);
    }
    let (df, af) = (cfg.div_frac_bits, cfg.axis_frac_bits);
    let (cu, d1) = div_round_s(s.tri_num1 << df, s.tri_den as u128, f.q_centre);
    let (cv, d2) = div_round_s(s.tri_num2 << df, s.tri_den as u128, f.q_centre);
    let s1 = div_round_u((s.pair_num7 as u128) << af, s.pair_den7 as u128, f.q_axis);
    let s2 = div_round_u((s.pair_num8 as u128) << af, s.pair_den8 as u128, f.q_axis);
    if d1.failed() || d2.failed() || s1.failed() || s2.failed() || s1.q == 0 || s2.q == 0 {
        return Err(Reject::Singular);
    }
    let off = |o: i64, c: i128, t: u64| sat_s(o as i128 + round_shift(c * t as i128, f.shift_offset), f.offset).0;
    let amp = |sq: u128, t: u64| sat_u(round_shift((sq * t as u128 * t as u128) as i128, f.shift_a2), f.r).0;
    Ok([off(w.offset1, cu, w.t), off(w.offset2, cv, w.t1), amp(s1.q, w.t), amp(s2.q, w.t1)])
}

/// The registers as (o1, o2, A1², A2²).
fn regs(f: &FxFactors) -> [i128; 4] {
    [f.offset1 as i128, f.offset2 as i128, f.a1sq as i128, f.a2sq as i128]
}

/// Solves one window (steps 1–7).
pub fn solve(
    win: &FxWindow,
    w: &FxState,
    b: &FxState,
    gear: Gear,
    cfg: &PipelineConfig,
    f: &Formats,
) -> Result<Solution<FxState>, Reject> {
    if !win.covered {
        return Err(Reject::NoCoverage);
    }
    let est = match gear {
        Gear::Seed => {
            let (o1, o2, a1, a2) = super::extremes::seed(win.extremes, cfg, f).ok_or(Reject::Singular)?;
            [o1, o2, a1, a2]
        }
        Gear::Refine | Gear::Track => estimate(win.sums, &w.f, cfg, f)?,
    };
    let (xw, xb) = (regs(&w.f), regs(&b.f));
    let dev = deviation_level(&est, &xw, w.f.mean_r, cfg);
    let gp = cfg.gear_params();
    let u = gears::use_of(gear, dev, b.level, &gp);
    let noise = noise_level(win.noise.sum.unsigned_abs(), u64::from(win.noise.count), w.f.mean_r, cfg);
    let (x, drift, detect) = match u {
        Use::Reacquire => return Ok(Solution { update: None, next: Gear::Seed, converged: false }),
        Use::Whole => (est, [0i64; 4], [Detector::default(); 2]),
        Use::Track => {
            let sh = Shifts::of(cfg.smoothing_shift, cfg.drift_shift, b.tracked, win.ticks);
            let n = win.ticks.max(1) as u128;
            let d = cfg.drift_shift;
            let mut x = [0i128; 4];
            let mut v = [0i64; 4];
            let mut det = b.detect;
            let ramp = |r: i64, num: i128, s: u32| {
                let (q, _) = div_round_s(num << RAMP_FRAC, n << s, f.drift_o);
                sat_s(r as i128 + q, f.drift_o).0 as i64
            };
            for i in 0..2 {
                let (e, nu) = (est[i] - xw[i], est[i] - xb[i]);
                det[i] = b.detect[i].step(offset_level(e, w.f.mean_r, cfg), e > 0, noise, &sh);
                (v[i], x[i]) = match (det[i].gains(&sh), sh.j) {
                    (Some((a, bb)), _) => (ramp(b.drift[i], nu, bb), xb[i] + round_shr(nu, a) + round_shr(nu, bb + 1)),
                    (None, Some(j)) => (ramp(b.drift[i], e, j), xb[i] + round_shr(nu, sh.sh)),
                    (None, None) => (0, xb[i] + round_shr(nu, sh.sh)),
                };
            }
            for i in 2..4 {
                let vi = if d > 0 { sat_s(b.drift[i] as i128 + (est[i] - xw[i]), f.drift_a).0 } else { 0 };
                v[i] = vi as i64;
                x[i] = xb[i] + round_shr(est[i] - xb[i], sh.sh) + if d > 0 { round_shr(vi, d) } else { 0 };
            }
            (x, v, det)
        }
    };
    let (o1, o2) = (sat_s(x[0], f.offset).0, sat_s(x[1], f.offset).0);
    let (a1, a2) = (sat_u(x[2], f.r).0, sat_u(x[3], f.r).0);
    let r = (a1 + a2 + 1) >> 1;
    if r <= 0 || a1 <= 0 || a2 <= 0 {
        return Err(Reject::Singular);
    }
    let tf = cfg.t_frac_bits;
    let gain = |a: i128| {
        let q = div_round_u((a as u128) << (2 * tf), r as u128, f.q_ratio);
        let t = isqrt(q.q, f.sqrt);
        let g = div_round_u(1u128 << (tf + cfg.gain_frac_bits), t, f.q_gain);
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
    let tracking = u == Use::Track;
    let mean_level = if tracking { gears::mean_level(b.mean_level, dev, cfg.smoothing_shift, b.tracked) } else { 0 };
    let state = FxState {
        f: factors,
        drift,
        frac: [0; 2],
        detect,
        level: dev,
        tracked: if tracking { (b.tracked + 1).min(255) } else { 0 },
        mean_level,
    };
    let need = cfg.conv_tol_log2.min(noise);
    let converged = tracking && mean_level >= 8 * need;
    Ok(Solution { update: Some(state), next: gears::next_gear(gear, u), converged })
}
