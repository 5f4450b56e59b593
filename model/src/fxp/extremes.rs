//! The seed estimate on integers: the conic through the four extreme
//! samples of a window ([`crate::control::extremes`] derives it), on ADC
//! codes, exact but for the four rounded divisions named below.
//!
//! With `x₁,y₁` the sample of largest bridge-1 code, `x₃,y₃` the smallest,
//! `x₂,y₂` the sample of largest bridge-2 code and `x₄,y₄` the smallest:
//!
//! ```text
//! sx = x₁ + x₃   sy = y₂ + y₄   p = x₁ − x₃   q = y₂ − y₄
//! ad = y₁ − y₃   as = y₁ + y₃ − sy   bd = x₂ − x₄   bs = x₂ + x₄ − sx
//! δ   = p·q − ad·bd
//! m11 = p²·δ − 2p·as·bd·bs            m12 = (as² + ad²)·δ + 2as²·ad·bd
//! m21 = (bs² + bd²)·δ + 2bs²·ad·bd    m22 = q²·δ − 2q·bs·ad·as
//! ρ   = div_round_u((m11 − m21)·2^RH, m22 − m12)          (ρ = A1²/A2², RH fractional bits)
//! o1  = div_round_s((sx·δ·2^RH + ad·(q·as·ρ − bd·bs·2^RH))·2^OF, δ·2^(RH+1))
//! o2  = div_round_s((sy·ρ·δ + bd·(p·bs·2^RH − ad·as·ρ))·2^OF, 2·ρ·δ)
//! cu  = 2·o1 − sx·2^OF          cv = 2·o2 − sy·2^OF       (doubled centre, OF fractional bits)
//! T   = ((p·2^OF)² + cu²)·2^(RH+1) + ρ·((a₁·2^OF − cv)² + (a₃·2^OF − cv)²),  a₁ = 2y₁ − sy, a₃ = 2y₃ − sy
//! A1² = sat_u(round_shr(T, 2·OF + RH + 3 − RF), r)
//! A2² = div_round_u(A1²·2^RH, ρ)
//! ```
//!
//! (`RH` = [`SEED_RHO_FRAC`]). The offsets are saturated to their format.
//! Rejected (`None`): a missing point, `p`, `q`, `δ`, `m11 − m21` or
//! `m22 − m12` not positive, any division flag, ρ, A1² or A2² zero.

use super::arith::{round_shr, sat_s, sat_u};
use super::config::{Formats, PipelineConfig, SEED_RHO_FRAC};
use super::divider::{div_round_s, div_round_u};
use crate::control::extremes::Extremes;

/// The seed `(o1, o2, A1², A2²)` in the factor registers' formats.
pub fn seed(e: &Extremes<i64>, cfg: &PipelineConfig, f: &Formats) -> Option<(i128, i128, i128, i128)> {
    let [p1, p2, p3, p4] = e.points()?;
    let w = |v: i64| v as i128;
    let (sx, sy) = (w(p1.0) + w(p3.0), w(p2.1) + w(p4.1));
    let (p, q) = (w(p1.0) - w(p3.0), w(p2.1) - w(p4.1));
    let (ad, as_) = (w(p1.1) - w(p3.1), w(p1.1) + w(p3.1) - sy);
    let (bd, bs) = (w(p2.0) - w(p4.0), w(p2.0) + w(p4.0) - sx);
    let dl = p * q - ad * bd;
    if p <= 0 || q <= 0 || dl <= 0 {
        return None;
    }
    let m11 = p * p * dl - 2 * p * as_ * bd * bs;
    let m12 = (as_ * as_ + ad * ad) * dl + 2 * as_ * as_ * ad * bd;
    let m21 = (bs * bs + bd * bd) * dl + 2 * bs * bs * ad * bd;
    let m22 = q * q * dl - 2 * q * bs * ad * as_;
    let (num, den) = (m11 - m21, m22 - m12);
    if num <= 0 || den <= 0 {
        return None;
    }
    let rh = SEED_RHO_FRAC;
    let rho = div_round_u((num as u128) << rh, den as u128, f.q_rho);
    if rho.failed() || rho.q == 0 {
        return None;
    }
    let r = rho.q as i128;
    let of = cfg.offset_frac_bits;
    let n1 = sx * dl * (1 << rh) + ad * (q * as_ * r - bd * bs * (1 << rh));
    let (o1, d1) = div_round_s(n1 << of, (dl as u128) << (rh + 1), f.offset);
    let n2 = sy * r * dl + bd * (p * bs * (1 << rh) - ad * as_ * r);
    let (o2, d2) = div_round_s(n2 << of, ((r * dl) as u128) << 1, f.offset);
    if d1.failed() || d2.failed() {
        return None;
    }
    let (o1, o2) = (sat_s(o1, f.offset).0, sat_s(o2, f.offset).0);
    let cu = 2 * o1 - (sx << of);
    let cv = 2 * o2 - (sy << of);
    let (a1, a3) = (2 * w(p1.1) - sy, 2 * w(p3.1) - sy);
    let pp = p << of;
    let y = (a1 << of) - cv;
    let z = (a3 << of) - cv;
    let t = (pp * pp + cu * cu) * (1 << (rh + 1)) + r * (y * y + z * z);
    let a1sq = sat_u(round_shr(t, 2 * of + rh + 3 - cfg.r_frac_bits), f.r).0;
    let a2 = div_round_u((a1sq as u128) << rh, rho.q, f.r);
    if a1sq == 0 || a2.failed() || a2.q == 0 {
        return None;
    }
    Some((o1, o2, a1sq, a2.q as i128))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_matches_the_f64_seed_to_the_rounding() {
        let cfg = PipelineConfig::default();
        let f = cfg.formats();
        let pt = |d: f64, o: (f64, f64), a: (f64, f64)| {
            let p = d.to_radians();
            ((o.0 + a.0 * p.cos()).round() as i64, (o.1 + a.1 * p.sin()).round() as i64)
        };
        for (o, a, ph) in [
            ((983.0, -655.0), (22282.0, 18000.0), [21.0, 70.0, 163.0, 295.0]),
            ((0.0, 0.0), (15000.0, 16000.0), [0.0, 90.0, 180.0, 270.0]),
        ] {
            let e = Extremes {
                x_max: Some(pt(ph[0], o, a)),
                y_max: Some(pt(ph[1], o, a)),
                x_min: Some(pt(ph[2], o, a)),
                y_min: Some(pt(ph[3], o, a)),
            };
            let fe = Extremes {
                x_max: e.x_max.map(|p| (p.0 as f64, p.1 as f64)),
                y_max: e.y_max.map(|p| (p.0 as f64, p.1 as f64)),
                x_min: e.x_min.map(|p| (p.0 as f64, p.1 as f64)),
                y_min: e.y_min.map(|p| (p.0 as f64, p.1 as f64)),
            };
            let (o1, o2, a1, a2) = seed(&e, &cfg, &f).unwrap();
            let (fo1, fo2, fa1, fa2) = crate::control::extremes::seed(&fe).unwrap();
            let sc = (1u64 << cfg.offset_frac_bits) as f64;
            let sr = (1u64 << cfg.r_frac_bits) as f64;
            assert!((o1 as f64 / sc - fo1).abs() <= 1.0 / sc, "{o1} {fo1}");
            assert!((o2 as f64 / sc - fo2).abs() <= 1.0 / sc, "{o2} {fo2}");
            assert!((a1 as f64 / sr / fa1 - 1.0).abs() < 1e-6, "{a1} {fa1}");
            assert!((a2 as f64 / sr / fa2 - 1.0).abs() < 1e-6, "{a2} {fa2}");
        }
    }
}
