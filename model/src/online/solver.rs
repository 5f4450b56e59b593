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
//!      `a2² = s2·W.t1²`.
//! 3. The levels ([`crate::control::gears`]): `dev` of `E` against `W`, `scatter` of
//!    `E` against the estimate `B.est` the factors in force came from, both
//!    relative to `W.R`; then the use of the window ([`gears::use_of`]).
//! 4. The new state:
//!    * [`Use::Whole`]: `E` itself, no drift;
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
//!    `t1 = sqrt(a2² / mean(R))`; reject when not finite and positive.
//! 6. CONVERGED from the swap on: [`gears::converged`].
//!
//! Estimating from the absolute values (step 2) rather than applying the
//! window's correction to the current factors matters: the result of window
//! `w` lands after window `w+1` has already been compensated with newer
//! factors, and a relative correction would be applied twice.

use super::accumulate::Sums;
use super::factors::Factors;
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
        Gear::Seed => seed(win.extremes).ok_or(Reject::Singular)?,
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
            (wf.offset1_v + cu * wf.t, wf.offset2_v + cv * wf.t1, s1 * wf.t * wf.t, s2 * wf.t1 * wf.t1)
        }
    };
    let x_w = [wf.offset1_v, wf.offset2_v, wf.a1sq(), wf.a2sq()];
    let x_b = [bf.offset1_v, bf.offset2_v, bf.a1sq(), bf.a2sq()];
    let x_e = [est.0, est.1, est.2, est.3];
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
            let mut x = [0.0; 4];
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
            (x, v, det)
        }
    };
    let r = 0.5 * (x[2] + x[3]);
    let f = Factors { offset1_v: x[0], offset2_v: x[1], t: (x[2] / r).sqrt(), t1: (x[3] / r).sqrt(), mean_r_v2: r };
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

/// The relative deviation of `e` from `w` (offsets over `√R`, squared
/// amplitudes over `2R`), whose level [`gears::level_of`] is taken.
fn deviation(e: &[f64; 4], w: &[f64; 4], r: f64) -> f64 {
    let o = (e[0] - w[0]).abs().max((e[1] - w[1]).abs()) / r.sqrt();
    let a = (e[2] - w[2]).abs().max((e[3] - w[3]).abs()) / (2.0 * r);
    o.max(a)
}
