//! The paper's closed forms, split into numerator and denominator so that
//! callers decide what to do with small denominators.

/// A point of the Lissajous curve, (vout1, vout2) in volts.
pub type Point = (f64, f64);

/// Circumcentre terms of the triple (a, b, c), eq. (3) and (4):
/// returns `(num1, num2, den)` with `off1 = num1 / den`, `off2 = num2 / den`,
/// `den = 2·(C·E − D·F)` (twice the signed doubled area of the triangle, so
/// it is zero exactly when the points are collinear).
///
/// ```
/// use amrcomp_model::geometry::triple_terms;
/// // Three points on the circle of radius 1 around (0.5, -0.25).
/// let (n1, n2, d) = triple_terms((1.5, -0.25), (0.5, 0.75), (-0.5, -0.25));
/// assert!((n1 / d - 0.5).abs() < 1e-12 && (n2 / d + 0.25).abs() < 1e-12);
/// ```
#[inline]
pub fn triple_terms(a: Point, b: Point, c: Point) -> (f64, f64, f64) {
    let ra = a.0 * a.0 + a.1 * a.1;
    let ta = b.0 * b.0 + b.1 * b.1 - ra; // A
    let tb = c.0 * c.0 + c.1 * c.1 - ra; // B
    let tc = c.1 - a.1; // C
    let td = b.1 - a.1; // D
    let te = b.0 - a.0; // E
    let tf = c.0 - a.0; // F
    (ta * tc - tb * td, tb * te - ta * tf, 2.0 * (tc * te - td * tf))
}

/// Pair terms of eq. (7) and (8) for two offset-compensated points a, b:
/// returns `(num, den7, den8)` with `t²·mean(R) = num / den7` and
/// `t1²·mean(R) = num / den8`, where
/// `num = (x_b·y_a)² − (x_a·y_b)²`, `den7 = y_a² − y_b²`, `den8 = x_b² − x_a²`.
/// On a centred axis-aligned ellipse with semi-axes A1, A2 the two quotients
/// are exactly A1² and A2², whatever mean(R) is.
///
/// ```
/// use amrcomp_model::geometry::pair_terms;
/// let p = |deg: f64| (2.0 * deg.to_radians().cos(), 3.0 * deg.to_radians().sin());
/// let (n, d7, d8) = pair_terms(p(10.0), p(100.0));
/// assert!((n / d7 - 4.0).abs() < 1e-12 && (n / d8 - 9.0).abs() < 1e-12);
/// ```
#[inline]
pub fn pair_terms(a: Point, b: Point) -> (f64, f64, f64) {
    let p = b.0 * a.1;
    let q = a.0 * b.1;
    (p * p - q * q, a.1 * a.1 - b.1 * b.1, b.0 * b.0 - a.0 * a.0)
}
