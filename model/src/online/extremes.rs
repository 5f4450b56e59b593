//! The extreme points of a window, and the seed estimate they give.
//!
//! Per window the calibrator keeps the raw sample (both bridges) at which
//! bridge 1 was largest and smallest and bridge 2 largest and smallest:
//! four points near 0°, 180°, 90° and 270° electrical of the Lissajous
//! ellipse. The seed estimate, used by the first window of an acquisition
//! ([`super::sequencer::Gear::Seed`]), takes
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
/// missing or the system is degenerate. (Prototype: the exact conic through
/// the four points, by Gaussian elimination.)
pub fn seed(e: &Extremes<f64>) -> Option<(f64, f64, f64, f64)> {
    let p = e.points()?;
    let c = (0.5 * (p[0].0 + p[2].0), 0.5 * (p[1].1 + p[3].1));
    let mut m = [[0.0f64; 5]; 4];
    for k in 0..4 {
        let (u, v) = (p[k].0 - c.0, p[k].1 - c.1);
        m[k] = [u * u, v * v, u, v, 1.0];
    }
    for col in 0..4 {
        let piv = (col..4).max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))?;
        m.swap(col, piv);
        if m[col][col] == 0.0 {
            return None;
        }
        for r in 0..4 {
            if r != col {
                let f = m[r][col] / m[col][col];
                for k in col..5 {
                    m[r][k] -= f * m[col][k];
                }
            }
        }
    }
    let (a, cc, d, ee) = (m[0][4] / m[0][0], m[1][4] / m[1][1], m[2][4] / m[2][2], m[3][4] / m[3][3]);
    let cx = -d / (2.0 * a);
    let cy = -ee / (2.0 * cc);
    let k = 1.0 + d * d / (4.0 * a) + ee * ee / (4.0 * cc);
    let (a1, a2) = (k / a, k / cc);
    (a1 > 0.0 && a2 > 0.0 && a1.is_finite() && a2.is_finite()).then_some((c.0 + cx, c.1 + cy, a1, a2))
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
    fn missing_points_give_no_seed() {
        let mut e = Extremes::default();
        e.visit((0.01, 0.0));
        assert!(seed(&e).is_none());
    }
}
