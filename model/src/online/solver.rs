//! The solver: turns one window's sums into new factors.
//!
//! The sums were formed on the compensated samples `(vout1ca, vout2ca)` of
//! the window, i.e. under the factors `W` in force during that window. In
//! that plane the curve is nearly a circle, so any triple's circumcentre is
//! (nearly) its centre and any pair's eq. (7)/(8) quotients are (nearly) its
//! squared semi-axes, whatever angles the samples came from. Steps, in this
//! order (the fixed-point model and the RTL follow it):
//!
//! 1. Reject the window (factors kept) when it did not cover a full
//!    electrical cycle, or when `Σ|den|`, `Σ|den7|` or `Σ|den8|` is zero.
//! 2. Four divisions: residual centre `cu = Σ sign·num1 / Σ|den|`,
//!    `cv = Σ sign·num2 / Σ|den|`; squared semi-axes `s1 = Σ sign7·num / Σ|den7|`,
//!    `s2 = Σ sign8·num / Σ|den8|`. Reject when `s1 ≤ 0` or `s2 ≤ 0`.
//! 3. Absolute estimates, mapped back through `W`:
//!    `o1 = W.o1 + cu·W.t`, `o2 = W.o2 + cv·W.t1`, `a1² = s1·W.t²`, `a2² = s2·W.t1²`.
//! 4. Smoothing towards the estimates from the factors `B` in force while
//!    the solver runs (the next window's): `x ← B.x + (est − B.x)·2^−shift`
//!    for o1, o2, a1², a2²; the first update after reset takes the estimate
//!    whole (shift 0), since the initial factors are a guess.
//! 5. `mean(R) = (a1² + a2²) / 2`, `t = sqrt(a1² / mean(R))`,
//!    `t1 = sqrt(a2² / mean(R))`.
//! 6. `within_tol` when every estimate is within the tolerance of `B`:
//!    `|o_est − B.o| ≤ tol·sqrt(B.R)` and `|a²_est − B.a²| ≤ 2·tol·B.R`,
//!    `tol = 2^−conv_tol_log2` (an angle error of about tol/2 rad). The
//!    calibrator counts such windows to decide convergence.

use super::accumulate::Sums;
use super::factors::Factors;

/// A solved window of the f64 calibrator.
pub type Solution = super::sequencer::Solution<Factors>;
pub use super::sequencer::Reject;

/// Solver settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverParams {
    pub smoothing_shift: u32,
    pub conv_tol: f64,
}

/// Solves one window (steps 1–6 above).
pub fn solve(
    sums: &Sums,
    covered: bool,
    w: &Factors,
    b: &Factors,
    first: bool,
    p: &SolverParams,
) -> Result<Solution, Reject> {
    if !covered {
        return Err(Reject::NoCoverage);
    }
    if !(sums.tri_den > 0.0 && sums.pair_den7 > 0.0 && sums.pair_den8 > 0.0) {
        return Err(Reject::Singular);
    }
    let cu = sums.tri_num1 / sums.tri_den;
    let cv = sums.tri_num2 / sums.tri_den;
    let s1 = sums.pair_num7 / sums.pair_den7;
    let s2 = sums.pair_num8 / sums.pair_den8;
    if !(s1 > 0.0 && s2 > 0.0 && cu.is_finite() && cv.is_finite() && s1.is_finite() && s2.is_finite()) {
        return Err(Reject::Singular);
    }
    let o1 = w.offset1_v + cu * w.t;
    let o2 = w.offset2_v + cv * w.t1;
    let a1 = s1 * w.t * w.t;
    let a2 = s2 * w.t1 * w.t1;
    let k = if first { 1.0 } else { (-(p.smoothing_shift as f64)).exp2() };
    let (b1, b2) = (b.a1sq(), b.a2sq());
    let n_o1 = b.offset1_v + (o1 - b.offset1_v) * k;
    let n_o2 = b.offset2_v + (o2 - b.offset2_v) * k;
    let n_a1 = b1 + (a1 - b1) * k;
    let n_a2 = b2 + (a2 - b2) * k;
    let r = 0.5 * (n_a1 + n_a2);
    let factors =
        Factors { offset1_v: n_o1, offset2_v: n_o2, t: (n_a1 / r).sqrt(), t1: (n_a2 / r).sqrt(), mean_r_v2: r };
    if !factors.is_valid() {
        return Err(Reject::Singular);
    }
    let tol_o = p.conv_tol * b.mean_r_v2.sqrt();
    let tol_a = 2.0 * p.conv_tol * b.mean_r_v2;
    let within_tol = !first
        && (o1 - b.offset1_v).abs() <= tol_o
        && (o2 - b.offset2_v).abs() <= tol_o
        && (a1 - b1).abs() <= tol_a
        && (a2 - b2).abs() <= tol_a;
    Ok(Solution { factors, within_tol })
}
