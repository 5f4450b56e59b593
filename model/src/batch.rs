//! The paper's method exactly as written, in batch over one recorded cycle.
//!
//! Input: `N` samples (N even, N ≥ 8) spread uniformly over one electrical
//! cycle (or a whole number of cycles).
//!
//! * **Offsets (eq. 3–6).** Triple `i` is the samples `(i, i + ⌊N/3⌋,
//!   i + ⌊2N/3⌋)` (indices mod N), for every `i` in `0..N`: three points about
//!   120° apart, so their triangle is large. Triple `i + N/2` is the point
//!   reflection of triple `i` through the curve's centre, so the bias of a
//!   circumcentre on an ellipse (which is not the ellipse's centre) cancels
//!   pairwise in the mean: exact on noise-free data. The offsets are the plain
//!   mean of the per-triple circumcentres (eq. 5, 6). A triple whose
//!   denominator `|2·(CE − DF)|` is below `1e-3·r²` (r² = the largest
//!   squared radius seen) is skipped and counted; with 120° spacing that only
//!   happens on degenerate input.
//! * **Amplitudes (eq. 7–10).** `R = vout1c² + vout2c²` is averaged over the
//!   N compensated samples. Pair `i` is `(i, i + ⌊N/4⌋)`, about 90° apart.
//!   `t_i² = num / (mean(R)·den7)` and `t1_i² = num / (mean(R)·den8)`; a pair
//!   is skipped for `t` when `|den7| < mean(R)/4` (and for `t1` when
//!   `|den8| < mean(R)/4`), which happens when the two points have nearly equal
//!   |vout2| (resp. |vout1|) and the quotient is 0/0 on a circle; a pair giving
//!   a non-positive square is skipped too. The skip rule is symmetric under a
//!   quarter-cycle shift, so it removes no angle preferentially. `t` and `t1`
//!   are the means of the square roots (eq. 9, 10).

use crate::error::ModelError;
use crate::geometry::{pair_terms, triple_terms};

/// Factors of the batch method and how many terms each used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BatchFactors {
    pub offset1_v: f64,
    pub offset2_v: f64,
    /// mean(t) of eq. (9): vout1ca = vout1c / t.
    pub t: f64,
    /// mean(t1) of eq. (10): vout2ca = vout2c / t1.
    pub t1: f64,
    /// mean(R), V².
    pub mean_r_v2: f64,
    pub triples_used: usize,
    pub triples_skipped: usize,
    pub pairs_used_t: usize,
    pub pairs_used_t1: usize,
}

impl BatchFactors {
    /// Offset-compensated point (eq. 5, 6).
    pub fn offset_only(&self, v1: f64, v2: f64) -> (f64, f64) {
        (v1 - self.offset1_v, v2 - self.offset2_v)
    }
    /// Fully compensated point (eq. 9, 10).
    pub fn compensate(&self, v1: f64, v2: f64) -> (f64, f64) {
        ((v1 - self.offset1_v) / self.t, (v2 - self.offset2_v) / self.t1)
    }
}

/// Runs the paper's method on one cycle of samples.
///
/// # Errors
/// [`ModelError::Degenerate`] when N is odd or below 8, when every triple or
/// every pair was skipped.
pub fn estimate(vout1: &[f64], vout2: &[f64]) -> Result<BatchFactors, ModelError> {
    let n = vout1.len().min(vout2.len());
    if n < 8 || n % 2 != 0 {
        return Err(ModelError::Degenerate(format!("batch method needs an even N >= 8 samples, got {n}")));
    }
    let p = |i: usize| (vout1[i % n], vout2[i % n]);
    let r2max = (0..n).map(|i| vout1[i] * vout1[i] + vout2[i] * vout2[i]).fold(0.0, f64::max);
    let (d1, d2) = (n / 3, 2 * n / 3);
    let (mut s1, mut s2, mut used, mut skipped) = (0.0, 0.0, 0usize, 0usize);
    for i in 0..n {
        let (n1, n2, den) = triple_terms(p(i), p(i + d1), p(i + d2));
        if den.abs() < 1e-3 * r2max || !den.is_finite() {
            skipped += 1;
            continue;
        }
        s1 += n1 / den;
        s2 += n2 / den;
        used += 1;
    }
    if used == 0 {
        return Err(ModelError::Degenerate("batch method: every triple is collinear".into()));
    }
    let (o1, o2) = (s1 / used as f64, s2 / used as f64);
    let c = |i: usize| (vout1[i % n] - o1, vout2[i % n] - o2);
    let mean_r = (0..n).map(|i| c(i).0 * c(i).0 + c(i).1 * c(i).1).sum::<f64>() / n as f64;
    let q = n / 4;
    let (mut st, mut nt, mut st1, mut nt1) = (0.0, 0usize, 0.0, 0usize);
    for i in 0..n {
        let (num, den7, den8) = pair_terms(c(i), c(i + q));
        if den7.abs() >= 0.25 * mean_r {
            let t2 = num / (mean_r * den7);
            if t2 > 0.0 {
                st += t2.sqrt();
                nt += 1;
            }
        }
        if den8.abs() >= 0.25 * mean_r {
            let t2 = num / (mean_r * den8);
            if t2 > 0.0 {
                st1 += t2.sqrt();
                nt1 += 1;
            }
        }
    }
    if nt == 0 || nt1 == 0 {
        return Err(ModelError::Degenerate("batch method: no usable pair for t or t1".into()));
    }
    Ok(BatchFactors {
        offset1_v: o1,
        offset2_v: o2,
        t: st / nt as f64,
        t1: st1 / nt1 as f64,
        mean_r_v2: mean_r,
        triples_used: used,
        triples_skipped: skipped,
        pairs_used_t: nt,
        pairs_used_t1: nt1,
    })
}
