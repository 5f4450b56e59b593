//! The extreme points of a window, and the seed estimate they give.
//!
//! Per window the calibrator keeps the raw sample (both bridges) at which
//! bridge 1 was largest and smallest and bridge 2 largest and smallest:
//! four points near 0°, 180°, 90° and 270° electrical of the Lissajous
//! ellipse. The seed estimate, used by the first window of an acquisition
//! ([`crate::control::sequencer::Gear::Seed`]), takes
//!
//! 1. the centre from the midpoints of the extremes:
//!    `o1 = (x_max.x + x_min.x) / 2`, `o2 = (y_max.y + y_min.y) / 2`;
//! 2. the squared semi-axes from the paper's pair terms (eq. 7, 8) of the
//!    four neighbouring pairs of extreme points taken about that centre,
//!    area-weighted as the window sums are: `A1² = Σ sign(den7)·num / Σ|den7|`,
//!    `A2² = Σ sign(den8)·num / Σ|den8|`.
//!
//! The midpoints are off only to second order in the angle between an
//! extreme sample and the true peak, and those offsets cancel when the
//! peaks are sampled at the same phase (a sampling clock locked to the
//! rotation); the pair terms then take the amplitudes exactly from points
//! that are not at the peaks (plain `(max − min)/2` would be 7.6% short at
//! 8 samples a cycle). Unlike the triple and pair sums, the seed does not
//! depend on the factors the window was compensated with, so it is as good
//! after reset or after a step as it is later: it puts the first factors
//! near the sensor, and the triples then refine them in a plane where the
//! curve is nearly a circle (`docs/online-calibrator.md`).

/// The four extreme samples of a window, generic over the number type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extremes<T> {
    /// Samples with the largest and smallest bridge-1 value, and with the
    /// largest and smallest bridge-2 value (the first one on ties).
    pub x_max: Option<(T, T)>,
    pub x_min: Option<(T, T)>,
    pub y_max: Option<(T, T)>,
    pub y_min: Option<(T, T)>,
}

impl<T> Default for Extremes<T> {
    fn default() -> Self {
        Extremes { x_max: None, x_min: None, y_max: None, y_min: None }
    }
}

impl<T: Copy + PartialOrd> Extremes<T> {
    /// Takes in one usable sample.
    #[inline]
    pub fn visit(&mut self, p: (T, T)) {
        let upd = |r: &mut Option<(T, T)>, better: fn(&(T, T), &(T, T)) -> bool| {
            if r.is_none_or(|q| better(&p, &q)) {
                *r = Some(p);
            }
        };
        upd(&mut self.x_max, |p, q| p.0 > q.0);
        upd(&mut self.x_min, |p, q| p.0 < q.0);
        upd(&mut self.y_max, |p, q| p.1 > q.1);
        upd(&mut self.y_min, |p, q| p.1 < q.1);
    }

    /// The four points in order around the curve (0°, 90°, 180°, 270°),
    /// when all are present.
    pub fn points(&self) -> Option<[(T, T); 4]> {
        Some([self.x_max?, self.y_max?, self.x_min?, self.y_min?])
    }
}

/// The seed estimate in volts: `(o1, o2, A1², A2²)`, `None` when a point is
/// missing or the four points are degenerate.
///
/// The conic `A·u² + C·v² + D·u + E·v = 1` through the four points, in
/// closed form (`docs/online-calibrator.md` derives it): in coordinates
/// doubled about the midpoints of the extremes, `u = 2x − (x₁ + x₃)`,
/// `v = 2y − (y₂ + y₄)`, the points are `(p, a₁)`, `(b₂, q)`, `(−p, a₃)`,
/// `(b₄, −q)`; with `αd = a₁ − a₃`, `αs = a₁ + a₃`, `βd = b₂ − b₄`,
/// `βs = b₂ + b₄` and `Δ = 4pq − αd·βd`:
///
/// * the ratio `ρ = C/A = A1²/A2² = (M11 − M21) / (M22 − M12)` with
///   `M11 = 2p²Δ − 2p·αs·βd·βs`, `M12 = (αs² + αd²)·Δ/2 + αs²·αd·βd`,
///   `M21 = (βs² + βd²)·Δ/2 + βs²·αd·βd`, `M22 = 2q²Δ − 2q·βs·αd·αs`;
/// * the centre `cu = αd·(2q·αs·ρ − βd·βs) / (2Δ)`,
///   `cv = βd·(2p·βs − αd·αs·ρ) / (2ρΔ)`;
/// * the squared semi-axes from the two x-extremes:
///   `a² = ((p − cu)² + (p + cu)² + ρ·((a₁ − cv)² + (a₃ − cv)²)) / 2`, `b² = a²/ρ`;
///
/// and back to volts: `o1 = (x₁ + x₃ + cu)/2`, `o2 = (y₂ + y₄ + cv)/2`,
/// `A1² = a²/4`, `A2² = b²/4`.
pub fn seed(e: &Extremes<f64>) -> Option<(f64, f64, f64, f64)> {
    let [p1, p2, p3, p4] = e.points()?;
    let (sx, sy) = (p1.0 + p3.0, p2.1 + p4.1);
    let (p, q) = (p1.0 - p3.0, p2.1 - p4.1);
    let (a1, a3) = (2.0 * p1.1 - sy, 2.0 * p3.1 - sy);
    let (b2, b4) = (2.0 * p2.0 - sx, 2.0 * p4.0 - sx);
    let (ad, as_, bd, bs) = (a1 - a3, a1 + a3, b2 - b4, b2 + b4);
    let dl = 4.0 * p * q - ad * bd;
    let m11 = 2.0 * p * p * dl - 2.0 * p * as_ * bd * bs;
    let m12 = 0.5 * (as_ * as_ + ad * ad) * dl + as_ * as_ * ad * bd;
    let m21 = 0.5 * (bs * bs + bd * bd) * dl + bs * bs * ad * bd;
    let m22 = 2.0 * q * q * dl - 2.0 * q * bs * ad * as_;
    let rho = (m11 - m21) / (m22 - m12);
    if !(p > 0.0 && q > 0.0 && dl > 0.0 && rho > 0.0 && rho.is_finite()) {
        return None;
    }
    let cu = ad * (2.0 * q * as_ * rho - bd * bs) / (2.0 * dl);
    let cv = bd * (2.0 * p * bs - ad * as_ * rho) / (2.0 * rho * dl);
    let a2 = 0.5 * ((p - cu).powi(2) + (p + cu).powi(2) + rho * ((a1 - cv).powi(2) + (a3 - cv).powi(2)));
    let b2sq = a2 / rho;
    (a2 > 0.0 && a2.is_finite()).then_some((0.5 * (sx + cu), 0.5 * (sy + cv), 0.25 * a2, 0.25 * b2sq))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ellipse(n: usize, phase: f64) -> Extremes<f64> {
        let mut e = Extremes::default();
        for k in 0..n {
            let p = (phase + k as f64 * 360.0 / n as f64).to_radians();
            e.visit((0.003 + 0.07 * p.cos(), -0.002 + 0.055 * p.sin()));
        }
        e
    }

    #[test]
    fn seed_is_exact_on_a_clean_ellipse_even_at_eight_samples_a_cycle() {
        for phase in [0.0, 7.0, 13.0, 22.0] {
            let (o1, o2, a1, a2) = seed(&ellipse(8, phase)).unwrap();
            assert!((o1 - 0.003).abs() < 1e-15 && (o2 + 0.002).abs() < 1e-15, "{phase}: {o1} {o2}");
            assert!((a1 - 0.07 * 0.07).abs() < 1e-15 && (a2 - 0.055 * 0.055).abs() < 1e-15, "{phase}");
        }
    }

    #[test]
    fn seed_is_exact_whatever_the_phases() {
        // Four points at arbitrary angles near the extremes.
        let pt = |d: f64| {
            let p = d.to_radians();
            (0.003 + 0.07 * p.cos(), -0.002 + 0.055 * p.sin())
        };
        let e =
            Extremes { x_max: Some(pt(21.0)), y_max: Some(pt(70.0)), x_min: Some(pt(163.0)), y_min: Some(pt(295.0)) };
        let (o1, o2, a1, a2) = seed(&e).unwrap();
        assert!((o1 - 0.003).abs() < 1e-15 && (o2 + 0.002).abs() < 1e-15, "{o1} {o2}");
        assert!((a1 - 0.07 * 0.07).abs() < 1e-15 && (a2 - 0.055 * 0.055).abs() < 1e-15, "{a1} {a2}");
    }

    #[test]
    fn missing_points_give_no_seed() {
        let mut e = Extremes::default();
        e.visit((0.01, 0.0));
        assert!(seed(&e).is_none());
    }
}
