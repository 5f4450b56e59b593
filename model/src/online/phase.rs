//! The phase term's moments (beyond the paper): what a window tells of the
//! phase error α between the bridges, independent of the rotation speed.
//!
//! # The estimator
//! In the compensated plane a sensor with a residual phase error β traces
//! `u = cu + A·cos ψ`, `v = cv + B·sin(ψ + β)`. The cross product of two
//! consecutive usable points, `dA = u₀·v₁ − v₀·u₁`, is `A·B·cos β·dψ` plus
//! a term in the residual centre: a sum `Σ f·dA` is an integral over the
//! angle ψ however the samples are spread over it (a crawl, a stand-still
//! or a reversal changes the steps, not the integral). The window keeps
//!
//! ```text
//! U = Σ (u₀·v₁ + u₁·v₀)·dA,   V = Σ 2·v₀·v₁·dA,   D = Σ dA
//! ```
//!
//! and over whole cycles, with `K = A·B·cos β` (to all orders in the
//! centre, in the limit of small steps):
//!
//! ```text
//! U = 2πK·(A·B·sin β + 4·cu·cv),   V = 2πK·(B² + 4·cv²),   D = 2πK
//! ρ = (U − 4·cu·cv·D) / (V − 4·cv²·D) = (A / B)·sin β
//! ```
//!
//! Why the cross products `u₀·v₁ + u₁·v₀` and not the product at the
//! midpoint: on a segment of angle Δ the part of either term that turns
//! with 2ψ is weighed by exactly `sin Δ`, which telescopes to zero over a
//! cycle whatever the steps, so uneven steps cancel (the midpoint product
//! weighs it by `sin Δ·cos²(Δ/2)` and left 2·10⁻⁷ of `sin β` at steps of
//! 0.2°–1°; these leave 10⁻¹⁰).
//!
//! so `m12 = A·B·sin β = ρ·B²` with `B²` from the pair terms or the seed
//! ([`Moments::rho`]). The centre comes from the triples (or the seed); an
//! error in it enters only through the small correction terms.
//!
//! # Whole cycles
//! A window is not a whole number of cycles, and a part cycle would bias
//! the sums by up to half a cycle's worth. So they run between
//! *crossings*: segments where `v` changes sign at `u > 0` (in either
//! direction of rotation). The window hands the solver the sums up to its
//! last crossing; what follows is carried into the next window, which
//! starts there. The segment that crosses is cut at the crossing on its
//! chord (one division a cycle), so a span runs from crossing point to
//! crossing point: without the cut `ρ` was off by 1e-6 at 250 samples a
//! cycle on a clean circle, with it by 1e-11. A
//! span that went forward and came back counts nothing, as it should; a
//! window with no crossing hands zeros (the phase is then kept).

/// Sums of one window (or of the running span).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moments {
    /// `U = Σ (u₀·v₁ + u₁·v₀)·dA`, `V = Σ 2·v₀·v₁·dA` (V⁴), `D = Σ dA` (V²).
    pub uv: f64,
    pub vv: f64,
    pub da: f64,
}

/// The terms of the segment from `q` to `p`.
#[inline]
fn segment(q: (f64, f64), p: (f64, f64)) -> Moments {
    let da = q.0 * p.1 - q.1 * p.0;
    Moments { uv: (q.0 * p.1 + p.0 * q.1) * da, vv: 2.0 * q.1 * p.1 * da, da }
}

impl Moments {
    fn plus(self, o: Moments) -> Moments {
        Moments { uv: self.uv + o.uv, vv: self.vv + o.vv, da: self.da + o.da }
    }

    fn minus(self, o: Moments) -> Moments {
        Moments { uv: self.uv - o.uv, vv: self.vv - o.vv, da: self.da - o.da }
    }

    /// True when the sums hold at least half a cycle in a plane of mean
    /// square radius `r` (a whole cycle gives `|V| ≈ 2π·r²`).
    pub fn enough(&self, r: f64) -> bool {
        self.vv.abs() >= std::f64::consts::PI * r * r && self.da != 0.0
    }

    /// `ρ = (A / B)·sin β` about the centre `(cu, cv)`; `None` when the
    /// window holds less than half a cycle or the result is not finite.
    pub fn rho(&self, cu: f64, cv: f64, r: f64) -> Option<f64> {
        if !self.enough(r) {
            return None;
        }
        let rho = (self.uv - 4.0 * cu * cv * self.da) / (self.vv - 4.0 * cv * cv * self.da);
        rho.is_finite().then_some(rho)
    }
}

/// The running and handed-over moment sums.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseMoments {
    /// The last usable point: its raw voltages, so that it can be
    /// compensated again whenever the factors change, and its compensated
    /// value under the factors in force.
    prev: Option<((f64, f64), (f64, f64))>,
    /// A crossing has been seen since the last restart.
    started: bool,
    /// The sums since the window's start crossing.
    run: Moments,
    /// `run` at the window's last crossing.
    snap: Moments,
}

impl PhaseMoments {
    /// Adds the segment from the previous usable point to `p` (compensated;
    /// `raw` its voltages). A segment that crosses `v = 0` at `u > 0` is
    /// cut at the crossing `c` on its chord (`λ = v₀ / (v₀ − v₁)`), its
    /// first part closing the span and its second opening the next, so
    /// that every span runs from crossing point to crossing point.
    #[inline]
    pub fn visit(&mut self, raw: (f64, f64), p: (f64, f64)) {
        if let Some((_, q)) = self.prev {
            let crossing = (q.1 < 0.0) != (p.1 < 0.0);
            let cu = if crossing { q.0 + q.1 / (q.1 - p.1) * (p.0 - q.0) } else { 0.0 };
            if crossing && cu > 0.0 {
                let c = (cu, 0.0);
                if self.started {
                    self.run = self.run.plus(segment(q, c));
                    self.snap = self.run;
                    self.run = self.run.plus(segment(c, p));
                } else {
                    self.run = segment(c, p);
                    self.started = true;
                }
            } else {
                self.run = self.run.plus(segment(q, p));
            }
        }
        self.prev = Some((raw, p));
    }

    /// The window's sums up to its last crossing; the rest is carried into
    /// the next window.
    pub fn take_window(&mut self) -> Moments {
        let w = self.snap;
        self.run = self.run.minus(w);
        self.snap = Moments::default();
        w
    }

    /// Compensates the previous point again with new factors (`comp` maps
    /// raw voltages to the compensated plane), so that the next segment is
    /// measured in one plane.
    pub fn refactor(&mut self, comp: impl Fn(f64, f64) -> (f64, f64)) {
        if let Some((raw, _)) = self.prev {
            self.prev = Some((raw, comp(raw.0, raw.1)));
        }
    }

    /// Empties everything (an acquisition swap: the plane changed whole).
    pub fn clear(&mut self) {
        *self = PhaseMoments::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tilted ellipse sampled unevenly over 3.4 cycles, its window taken
    /// from the first crossing to the last: the residual phase comes out
    /// whatever the steps and the partial cycles at either end.
    #[test]
    fn uneven_sampling_and_part_cycles_give_the_phase() {
        for &(beta_deg, a, b) in &[(3.0_f64, 1.0, 1.0), (-5.0, 1.02, 0.97), (0.7, 0.99, 1.0)] {
            let beta = beta_deg.to_radians();
            let mut m = PhaseMoments::default();
            let mut psi = 0.4_f64;
            let mut k = 0u32;
            while psi < 0.4 + 3.4 * std::f64::consts::TAU {
                let p = (a * psi.cos(), b * (psi + beta).sin());
                m.visit(p, p);
                // Steps from 0.2° to 1° (360 to 1 800 samples a cycle), by
                // a cheap hash of k: the cross products cancel their
                // unevenness (the midpoint product left 2e-7 here).
                k = k.wrapping_mul(1_103_515_245).wrapping_add(12_345);
                psi += (0.2 + 0.8 * ((k >> 16) & 1023) as f64 / 1023.0).to_radians();
            }
            let w = m.take_window();
            let s = w.rho(0.0, 0.0, 1.0).unwrap() * b / a;
            assert!((s - beta.sin()).abs() < 1e-9, "β {beta_deg}°: {s} against {}", beta.sin());
        }
    }

    /// Off centre by 6 % and 4 % of the radius, with imbalance: the centre's
    /// corrections make the phase exact again.
    #[test]
    fn an_off_centre_ellipse_gives_the_phase_about_its_centre() {
        let (beta, a, b, cu, cv) = (4f64.to_radians(), 1.03, 0.98, 0.06, -0.04);
        let mut m = PhaseMoments::default();
        let mut psi = 0.3_f64;
        while psi < 0.3 + 2.7 * std::f64::consts::TAU {
            let p = (cu + a * psi.cos(), cv + b * (psi + beta).sin());
            m.visit(p, p);
            psi += 0.5f64.to_radians();
        }
        let w = m.take_window();
        let s = w.rho(cu, cv, 1.0).unwrap() * b / a;
        assert!((s - beta.sin()).abs() < 1e-7, "{s} against {}", beta.sin());
        let uncentred = w.rho(0.0, 0.0, 1.0).unwrap() * b / a;
        assert!((uncentred - beta.sin()).abs() > 1e-3, "the correction matters: {uncentred}");
    }

    /// Back and forth over a crossing counts nothing; a reversal that goes
    /// on to whole cycles backwards gives the same phase.
    #[test]
    fn reversals_cancel() {
        let beta = 2f64.to_radians();
        let pt = |psi: f64| (psi.cos(), (psi + beta).sin());
        let mut m = PhaseMoments::default();
        let mut psi = -1.0_f64;
        // Forward to the first crossing and a little past it, then back and
        // forth across it, then 2.2 cycles backwards.
        let mut path = vec![];
        while psi < 0.3 {
            path.push(psi);
            psi += 0.01;
        }
        for _ in 0..3 {
            while psi > -0.3 {
                path.push(psi);
                psi -= 0.01;
            }
            while psi < 0.3 {
                path.push(psi);
                psi += 0.01;
            }
        }
        while psi > 0.3 - 2.2 * std::f64::consts::TAU {
            path.push(psi);
            psi -= 0.013;
        }
        for &x in &path {
            m.visit(pt(x), pt(x));
        }
        let s = m.take_window().rho(0.0, 0.0, 1.0).unwrap();
        assert!((s - beta.sin()).abs() < 1e-9, "{s} against {}", beta.sin());
    }

    /// No crossing: nothing handed over; what follows the last crossing is
    /// the next window's.
    #[test]
    fn the_span_after_the_last_crossing_is_carried() {
        let mut m = PhaseMoments::default();
        let mut psi = 0.1_f64;
        while psi < 0.1 + 1.5 * std::f64::consts::TAU {
            let p = (psi.cos(), psi.sin());
            m.visit(p, p);
            psi += 0.01;
        }
        assert_eq!(m.take_window(), Moments::default(), "one crossing only: no whole cycle");
        while psi < 0.1 + 2.8 * std::f64::consts::TAU {
            let p = (psi.cos(), psi.sin());
            m.visit(p, p);
            psi += 0.01;
        }
        let w = m.take_window();
        // One whole cycle from the first crossing (ψ ≈ 2π) to the second (4π).
        assert!((w.vv - 2.0 * std::f64::consts::PI).abs() < 0.01, "{w:?}");
        assert!(w.uv.abs() < 1e-3, "{w:?}");
        assert_eq!(Moments { uv: 0.0, vv: 1.0, da: 1.0 }.rho(0.0, 0.0, 1.0), None);
    }
}
