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
//!      ([`super::extremes::seed`]); reject when they are degenerate;
//!    * otherwise from the sums (the paper's estimator): reject when
//!      `Σ|den|`, `Σ|den7|` or `Σ|den8|` is zero; residual centre
//!      `cu = Σ sign·num1 / Σ|den|`, `cv = Σ sign·num2 / Σ|den|`, squared
//!      semi-axes `s1 = Σ sign7·num / Σ|den7|`, `s2 = Σ sign8·num / Σ|den8|`
//!      (reject unless both are > 0), mapped back through `W`:
//!      `o1 = W.o1 + cu·W.t`, `o2 = W.o2 + cv·W.t1`, `a1² = s1·W.t²`,
//!      `a2² = s2·W.t1²`.
//! 3. The deviation `d = max(|o − W.o| / √W.R, |a² − W.a²| / (2·W.R))`
//!    over both bridges: how far the window's own plane was from the
//!    estimate (an angle error of about `d/2` rad).
//! 4. The new state, by gear:
//!    * `Seed`: `E` whole; next gear `Refine`;
//!    * `Refine`: `E` whole; next gear `Track` once `d ≤ 2^−refine_tol_log2`
//!      or `d > B.d / 2` (the iteration no longer halves the deviation: it
//!      has reached the estimator's noise);
//!    * `Track`: when `d > 2^−reacquire_tol_log2`, no update and next gear
//!      `Seed` (re-acquisition: the sensor changed); otherwise, per factor
//!      `x ∈ {o1, o2, a1², a2²}`, the drift loop
//!      `v ← B.v + (x_E − W.x)·2^−drift_shift` and
//!      `x ← B.x + (x_E − B.x)·2^−smoothing_shift + v`.
//!      The drift term `v` integrates the deviation from the window's own
//!      factors, so a linear drift is followed without lag (the estimate is
//!      one and a half windows old when it is swapped in); it is zero in
//!      the acquisition gears.
//! 5. `mean(R) = (a1² + a2²) / 2`, `t = sqrt(a1² / mean(R))`,
//!    `t1 = sqrt(a2² / mean(R))`; reject when not finite and positive.
//! 6. CONVERGED from the swap on: see [`converged`].
//!
//! Estimating from the absolute values (step 2) rather than applying the
//! window's correction to the current factors matters: the result of window
//! `w` lands after window `w+1` has already been compensated with newer
//! factors, and a relative correction would be applied twice.

use super::accumulate::Sums;
use super::extremes::{seed, Extremes};
use super::factors::Factors;
use super::sequencer::Gear;

/// A solved window of the f64 calibrator.
pub type Solution = super::sequencer::Solution<FactorState>;
pub use super::sequencer::Reject;

/// The state the solver hands to the swap: the factors and the drift loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FactorState {
    pub f: Factors,
    /// Drift loop per window for o1, o2 (V) and a1², a2² (V²).
    pub drift: [f64; 4],
    /// Deviation `d` of the estimate these factors came from.
    pub dev: f64,
    /// Tracking updates since the last acquisition, saturated at 255.
    pub tracked: u32,
    /// The estimate these factors came from (o1, o2, a1², a2²).
    pub est: [f64; 4],
    /// Scatter of successive estimates (normalised as `dev`), smoothed.
    pub scatter: f64,
}

impl FactorState {
    /// The state after reset: the given factors, no drift, deviation ∞.
    pub fn initial(f: Factors) -> Self {
        FactorState { f, drift: [0.0; 4], dev: f64::INFINITY, tracked: 0, est: [f.offset1_v, f.offset2_v, f.a1sq(), f.a2sq()], scatter: 0.0 }
    }
}

/// Solver settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverParams {
    pub smoothing_shift: u32,
    /// `None`: no drift loop.
    pub drift_shift: Option<u32>,
    pub refine_tol: f64,
    pub reacquire_tol: f64,
    pub conv_tol: f64,
}

/// What a window holds for the solver.
pub struct Window<'a> {
    pub sums: &'a Sums,
    pub extremes: &'a Extremes<f64>,
    pub covered: bool,
}

/// Solves one window (steps 1–6 above).
pub fn solve(
    win: &Window,
    w: &FactorState,
    b: &FactorState,
    gear: Gear,
    conv_now: bool,
    p: &SolverParams,
) -> Result<Solution, Reject> {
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
    let dev = deviation(&x_e, &x_w, wf.mean_r_v2);
    // A refining window already within the tolerance is smoothed as in
    // tracking: its estimate is no better than the factors in force.
    let gear = if gear == Gear::Refine && (dev <= p.refine_tol || dev > 0.5 * b.dev) { Gear::Track } else { gear };
    let (x, drift, next) = match gear {
        Gear::Seed => (x_e, [0.0; 4], Gear::Refine),
        Gear::Refine => (x_e, [0.0; 4], Gear::Refine),
        Gear::Track => {
            if dev > p.reacquire_tol {
                return Ok(Solution { update: None, next: Gear::Seed, converged: false });
            }
            let shift = p.smoothing_shift.min(32 - (b.tracked + 1).leading_zeros());
            let k = (-(shift as f64)).exp2();
            let mut v = [0.0; 4];
            let mut x = [0.0; 4];
            for i in 0..4 {
                v[i] = match p.drift_shift {
                    Some(j) => b.drift[i] + (x_e[i] - x_w[i]) * (-(j as f64)).exp2(),
                    None => 0.0,
                };
                x[i] = x_b[i] + (x_e[i] - x_b[i]) * k + v[i];
            }
            (x, v, Gear::Track)
        }
    };
    let r = 0.5 * (x[2] + x[3]);
    let f = Factors { offset1_v: x[0], offset2_v: x[1], t: (x[2] / r).sqrt(), t1: (x[3] / r).sqrt(), mean_r_v2: r };
    if !f.is_valid() {
        return Err(Reject::Singular);
    }
    let tracked = if gear == Gear::Track { (b.tracked + 1).min(255) } else { 0 };
    let scatter = if gear == Gear::Track { b.scatter + (deviation(&x_e, &b.est, wf.mean_r_v2) - b.scatter) * 0.25 } else { 0.0 };
    let tol = p.conv_tol + 2.0 * scatter;
    let converged = gear == Gear::Track && dev <= if conv_now { 2.0 * tol } else { tol };
    Ok(Solution { update: Some(FactorState { f, drift, dev, tracked, est: x_e, scatter }), next, converged })
}

/// The deviation `d` of step 3.
fn deviation(e: &[f64; 4], w: &[f64; 4], r: f64) -> f64 {
    let o = (e[0] - w[0]).abs().max((e[1] - w[1]).abs()) / r.sqrt();
    let a = (e[2] - w[2]).abs().max((e[3] - w[3]).abs()) / (2.0 * r);
    o.max(a)
}
