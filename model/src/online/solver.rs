//! The solver: turns one window into the next factor state.
//!
//! The sums were formed on the compensated samples `(vout1ca, vout2ca)` of
//! the window, i.e. under the factors `W` in force during that window; `B`
//! is the state in force while the solver runs. Steps, in this order (the
//! fixed-point model and the RTL follow it):
//!
//! 1. Reject the window (factors kept) when it did not cover a full
//!    electrical cycle.
//! 2. The estimate `E = (o1, o2, a1², a2²)`:
//!    * gear [`Gear::Seed`]: from the window's extreme points
//!      ([`crate::control::extremes::seed`]); reject when they are degenerate;
//!    * otherwise from the sums (the paper's estimator): reject when
//!      `Σ|den|`, `Σ|den7|` or `Σ|den8|` is zero; residual centre
//!      `cu = Σ sign·num1 / Σ|den|`, `cv = Σ sign·num2 / Σ|den|`, squared
//!      semi-axes `s1 = Σ sign7·num / Σ|den7|`, `s2 = Σ sign8·num / Σ|den8|`
//!      (reject unless both are > 0), mapped back through `W`:
//!      `o1 = W.o1 + cu·W.t`, `o2 = W.o2 + cv·W.t1`, `a1² = s1·W.t²`,
//!      `a2² = s2·W.t1²`;
//!    * with the phase term ([`SolverParams::phase_term`]), also
//!      `m12 = A·B·sin β` of the window's moments about `(cu, cv)`
//!      ([`super::phase`]; none: 0), and with `W`'s `s = sin α`,
//!      `c = cos α` the map back through `W` ([`map_back`]) becomes
//!      `o2 = W.o2 + W.t1·(c·cv + s·cu)`,
//!      `a2² = W.t1²·(c²·s2 + 2·c·s·m12 + s²·s1)`,
//!      `sin α_E = W.t1·(c·m12 + s·s1) / √(s1·a2²)` (bridge 2 of the
//!      plane's ellipse written back in the raw bridges);
//!    * the seed with the phase term ([`tilted_seed`]): the phase from the
//!      moments about the seed's centre, the seed again on the extremes
//!      sheared by that phase, three times. Without it the first
//!      refinement would work in a tilted, unbalanced plane (an
//!      axis-aligned conic through a tilted ellipse's extremes is off in
//!      its centre and long in both axes), where the triples'
//!      circumcentres are off to first order and tracking takes tens of
//!      cycles to recover.
//! 3. The levels ([`crate::control::gears`]): `dev` of `E` against `W`, `scatter` of
//!    `E` against the estimate `B.est` the factors in force came from, both
//!    relative to `W.R`; then the use of the window ([`gears::use_of`]).
//! 4. The new state:
//!    * [`Use::Whole`]: `E` itself, no drift;
//!    * `sin α` (the phase term) moves like a squared amplitude without
//!      its drift loop: `B.s + (s_E − B.s)·2^−sh` when tracking;
//!    * [`Use::Reacquire`]: no update;
//!    * [`Use::Track`], with the shifts `l`, `sh`, `j` of a window of `n`
//!      ticks ([`drift::Shifts`]):
//!      - offsets ([`drift`]): the detector steps on `e = x_E − W.x`; slow,
//!        `r ← B.r + e·2^−j / n`, `x ← B.x + (x_E − B.x)·2^−sh`; engaged
//!        with gains `(α, β)`, `ν = x_E − B.x`, `r ← B.r + ν·2^−β / n`,
//!        `x ← B.x + ν·2^−α + ν·2^−(β+1)`. The ramp `r` moves the offset
//!        at every tick, so a linear drift is followed without lag;
//!      - squared amplitudes: the drift loop
//!        `v ← B.v + (x_E − W.x)·2^−drift_shift`,
//!        `x ← B.x + (x_E − B.x)·2^−sh + v`.
//! 5. `mean(R) = (a1² + a2²) / 2`, `t = sqrt(a1² / mean(R))`,
//!    `t1 = sqrt(a2² / mean(R))`; reject when not finite and positive, or
//!    when `|sin α|` exceeds [`super::factors::SIN_ALPHA_MAX`].
//! 6. CONVERGED from the swap on: [`gears::converged`].
//!
//! Estimating from the absolute values (step 2) rather than applying the
//! window's correction to the current factors matters: the result of window
//! `w` lands after window `w+1` has already been compensated with newer
//! factors, and a relative correction would be applied twice.

use super::accumulate::Sums;
use super::factors::Factors;
use super::phase::Moments;
use crate::control::drift::{Detector, Shifts};
use crate::control::extremes::{seed, Extremes};
use crate::control::gears::{self, GearParams, Use};
use crate::control::sequencer::Gear;

/// A solved window of the f64 calibrator.
pub type Solution = crate::control::sequencer::Solution<FactorState>;
pub use crate::control::sequencer::Reject;

/// The state the solver hands to the swap: the factors, the drift loop and
/// what the gears need of the last estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FactorState {
    pub f: Factors,
    /// The offsets' ramps per tick (V) and the squared amplitudes' drift
    /// loop per window (V²): o1, o2, a1², a2².
    pub drift: [f64; 4],
    /// The offsets' drift detectors.
    pub detect: [Detector; 2],
    /// Running mean of the deviation levels since the acquisition ended,
    /// eighths of a level: what CONVERGED is judged on.
    pub mean_level: u32,
    /// Deviation level of the estimate these factors came from.
    pub level: u32,
    /// Tracking updates since the last acquisition, saturated at 255.
    pub tracked: u32,
}

impl FactorState {
    /// The state after reset: the given factors, no drift.
    pub fn initial(f: Factors) -> Self {
        FactorState { f, drift: [0.0; 4], detect: [Detector::default(); 2], mean_level: 0, level: 0, tracked: 0 }
    }
}

/// Solver settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverParams {
    pub gears: GearParams,
    /// `None`: no drift loop.
    pub drift_shift: Option<u32>,
    /// Estimate the phase error α (off: the paper's method exactly).
    pub phase_term: bool,
}

impl SolverParams {
    fn shifts(&self, tracked: u32, ticks: u32) -> Shifts {
        Shifts::of(self.gears.smoothing_shift, self.drift_shift.unwrap_or(0), tracked, ticks)
    }
}

/// What a window holds for the solver.
pub struct Window<'a> {
    pub sums: &'a Sums,
    pub extremes: &'a Extremes<f64>,
    pub noise: &'a crate::control::noise::NoiseMeter<f64, f64>,
    /// The phase moments up to the window's last crossing.
    pub phase: Moments,
    pub covered: bool,
    /// Ticks the window spans.
    pub ticks: u32,
}

/// Solves one window (steps 1–6 above).
pub fn solve(win: &Window, w: &FactorState, b: &FactorState, gear: Gear, p: &SolverParams) -> Result<Solution, Reject> {
    if !win.covered {
        return Err(Reject::NoCoverage);
    }
    let (wf, bf) = (&w.f, &b.f);
    let est = match gear {
        Gear::Seed => {
            let e = seed(win.extremes).ok_or(Reject::Singular)?;
            if p.phase_term {
                tilted_seed(win.extremes, e, &win.phase, wf).ok_or(Reject::Singular)?
            } else {
                (e.0, e.1, e.2, e.3, wf.sin_alpha)
            }
        }
        Gear::Refine | Gear::Track => {
            let s = win.sums;
            if !(s.tri_den > 0.0 && s.pair_den7 > 0.0 && s.pair_den8 > 0.0) {
                return Err(Reject::Singular);
            }
            let cu = s.tri_num1 / s.tri_den;
            let cv = s.tri_num2 / s.tri_den;
            let s1 = s.pair_num7 / s.pair_den7;
            let s2 = s.pair_num8 / s.pair_den8;
            if !(s1 > 0.0 && s2 > 0.0 && cu.is_finite() && cv.is_finite() && s1.is_finite() && s2.is_finite()) {
                return Err(Reject::Singular);
            }
            if p.phase_term {
                let m12 = win.phase.rho(cu, cv, wf.mean_r_v2).map_or(0.0, |rho| rho * s2);
                map_back(wf, cu, cv, s1, s2, m12)
            } else {
                (wf.offset1_v + cu * wf.t, wf.offset2_v + cv * wf.t1, s1 * wf.t * wf.t, s2 * wf.t1 * wf.t1, 0.0)
            }
        }
    };
    let x_w = [wf.offset1_v, wf.offset2_v, wf.a1sq(), wf.a2sq(), wf.sin_alpha];
    let x_b = [bf.offset1_v, bf.offset2_v, bf.a1sq(), bf.a2sq(), bf.sin_alpha];
    let x_e = [est.0, est.1, est.2, est.3, est.4];
    let dev = gears::level_of(deviation(&x_e, &x_w, wf.mean_r_v2));
    let u = gears::use_of(gear, dev, b.level, &p.gears);
    let noise = win.noise.level(wf.mean_r_v2);
    let p2 = |n: u32| (-(n as f64)).exp2();
    let (x, drift, detect) = match u {
        Use::Reacquire => return Ok(Solution { update: None, next: Gear::Seed, converged: false }),
        Use::Whole => (x_e, [0.0; 4], [Detector::default(); 2]),
        Use::Track => {
            let sh = p.shifts(b.tracked, win.ticks);
            let n = win.ticks.max(1) as f64;
            let mut v = [0.0; 4];
            let mut x = [0.0; 5];
            let mut det = b.detect;
            for i in 0..2 {
                let (e, nu) = (x_e[i] - x_w[i], x_e[i] - x_b[i]);
                let lev = gears::level_of(e.abs() / wf.mean_r_v2.sqrt());
                det[i] = b.detect[i].step(lev, e > 0.0, noise, &sh);
                (v[i], x[i]) = match (det[i].gains(&sh), sh.j) {
                    (Some((a, bb)), _) => (b.drift[i] + nu * p2(bb) / n, x_b[i] + nu * p2(a) + nu * p2(bb + 1)),
                    (None, Some(j)) => (b.drift[i] + e * p2(j) / n, x_b[i] + nu * p2(sh.sh)),
                    (None, None) => (0.0, x_b[i] + nu * p2(sh.sh)),
                };
            }
            for i in 2..4 {
                v[i] = match p.drift_shift {
                    Some(j) => b.drift[i] + (x_e[i] - x_w[i]) * p2(j),
                    None => 0.0,
                };
                x[i] = x_b[i] + (x_e[i] - x_b[i]) * p2(sh.sh) + v[i];
            }
            x[4] = x_b[4] + (x_e[4] - x_b[4]) * p2(sh.sh);
            (x, v, det)
        }
    };
    let r = 0.5 * (x[2] + x[3]);
    let f = Factors {
        offset1_v: x[0],
        offset2_v: x[1],
        t: (x[2] / r).sqrt(),
        t1: (x[3] / r).sqrt(),
        mean_r_v2: r,
        sin_alpha: x[4],
    };
    if !f.is_valid() {
        return Err(Reject::Singular);
    }
    let tracking = u == Use::Track;
    let mean_level =
        if tracking { gears::mean_level(b.mean_level, dev, p.gears.smoothing_shift, b.tracked) } else { 0 };
    let state = FactorState {
        f,
        drift,
        detect,
        mean_level,
        level: dev,
        tracked: if tracking { (b.tracked + 1).min(255) } else { 0 },
    };
    let need = p.gears.conv_tol_log2.min(noise);
    let converged = tracking && mean_level >= 8 * need;
    Ok(Solution { update: Some(state), next: gears::next_gear(gear, u), converged })
}

/// The seed of a tilted ellipse (step 2): `sin α` from the moments' `ρ`
/// about the seed's centre, then the seed again on the extremes sheared by
/// `y − k·x` with `k = (A2/A1)·sin α`, which makes a tilted ellipse
/// axis-aligned (`y − k·x` keeps bridge 2's `sin φ` part, `A2·cos α`, and
/// the seed is exact on any four points of an axis-aligned ellipse), and
/// unsheared: `o2 = o2' + k·o1`, `A2² = A2'² + k²·A1²`. Twice more, each
/// time with the phase from the better centre. `e` is the unsheared seed;
/// without enough moments it is kept with `W`'s `sin α`.
fn tilted_seed(
    ext: &Extremes<f64>,
    e: (f64, f64, f64, f64),
    m: &Moments,
    w: &Factors,
) -> Option<(f64, f64, f64, f64, f64)> {
    let (sa, ca) = (w.sin_alpha, w.cos_alpha());
    let mut est = (e.0, e.1, e.2, e.3, sa);
    for _ in 0..3 {
        let (o1, o2, a1, a2, _) = est;
        // The centre in the window's plane, and ρ about it.
        let cu = (o1 - w.offset1_v) / w.t;
        let cv = ((o2 - w.offset2_v) / w.t1 - sa * cu) / ca;
        let Some(rho) = m.rho(cu, cv, w.mean_r_v2) else {
            return Some((e.0, e.1, e.2, e.3, sa));
        };
        // The axes in the plane, and the phase by the map back.
        let s1 = a1 / (w.t * w.t);
        let s2 = (a2 / (w.t1 * w.t1) - sa * sa * s1) / (ca * ca + 2.0 * ca * sa * rho);
        let sin = w.t1 * (ca * rho * s2 + sa * s1) / (s1 * a2).sqrt();
        let k = sin * (a2 / a1).sqrt();
        let sheared = Extremes {
            x_max: ext.x_max.map(|(x, y)| (x, y - k * x)),
            x_min: ext.x_min.map(|(x, y)| (x, y - k * x)),
            y_max: ext.y_max.map(|(x, y)| (x, y - k * x)),
            y_min: ext.y_min.map(|(x, y)| (x, y - k * x)),
        };
        let (o1, o2s, a1, a2s) = seed(&sheared)?;
        est = (o1, o2s + k * o1, a1, a2s + k * k * a1, sin);
    }
    est.4.is_finite().then_some(est)
}

/// The ellipse of the window's plane (residual centre `(cu, cv)`, squared
/// axes `s1`, `s2`, `m12 = A·B·sin β`) mapped back to the raw bridges
/// through the factors `w` it was compensated with (step 2):
/// `(o1, o2, a1², a2², sin α)`.
fn map_back(w: &Factors, cu: f64, cv: f64, s1: f64, s2: f64, m12: f64) -> (f64, f64, f64, f64, f64) {
    let (sa, ca) = (w.sin_alpha, w.cos_alpha());
    let a2sq = w.t1 * w.t1 * (ca * ca * s2 + 2.0 * ca * sa * m12 + sa * sa * s1);
    (
        w.offset1_v + cu * w.t,
        w.offset2_v + w.t1 * (ca * cv + sa * cu),
        s1 * w.t * w.t,
        a2sq,
        w.t1 * (ca * m12 + sa * s1) / (s1 * a2sq).sqrt(),
    )
}

/// The relative deviation of `e` from `w` (offsets over `√R`, squared
/// amplitudes over `2R`, `sin α` as it is: each about the electrical angle
/// error in radians it makes), whose level [`gears::level_of`] is taken.
fn deviation(e: &[f64; 5], w: &[f64; 5], r: f64) -> f64 {
    let o = (e[0] - w[0]).abs().max((e[1] - w[1]).abs()) / r.sqrt();
    let a = (e[2] - w[2]).abs().max((e[3] - w[3]).abs()) / (2.0 * r);
    o.max(a).max((e[4] - w[4]).abs())
}
