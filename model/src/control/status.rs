//! Status bits of a calibrator output (the f64 [`crate::Output`] and the
//! fixed-point `FxOutput` alike; the RTL takes their positions from the
//! generated header).

/// The factors in force are settled: the last `conv_windows` accepted
/// windows all gave estimates within the convergence tolerance of the
/// factors then in force (the initial transient is over and the
/// smoothing has had time to settle).
pub const CONVERGED: u16 = 1 << 0;
/// This sample is the first to use newly swapped-in factors.
pub const UPDATED: u16 = 1 << 1;
/// The latest solved window was rejected; the factors in force are kept.
pub const HOLD: u16 = 1 << 2;
/// Reason for HOLD: that window did not cover a full electrical cycle
/// (stand-still, partial sweep, stuck bridge, too slow for the window).
pub const NO_COVERAGE: u16 = 1 << 3;
/// Reason for HOLD: that window's sums were degenerate.
pub const SINGULAR: u16 = 1 << 4;
/// This sample is saturated (at the ADC's full scale): not used for estimation.
pub const SATURATED: u16 = 1 << 5;
/// This sample's compensated radius is below the minimum amplitude: not used.
pub const WEAK: u16 = 1 << 6;
/// No window has been accepted yet: the factors in force are the initial ones.
pub const INITIAL: u16 = 1 << 7;
/// The calibrator is acquiring (from reset, or again after the sensor
/// changed): each window's estimate is taken whole.
pub const ACQUIRING: u16 = 1 << 8;
/// The configuration's angle output is coarser than CONVERGED can
/// vouch for (fixed-point model and RTL: the datapath's own error bound,
/// `PipelineConfig::angle_error_bound_deg`, exceeds 0.001°): CONVERGED is
/// never set. Constant for a configuration.
pub const COARSE: u16 = 1 << 9;

/// Names of the bits, lowest first, for reports.
pub const NAMES: [&str; 10] =
    ["converged", "updated", "hold", "no_coverage", "singular", "saturated", "weak", "initial", "acquiring", "coarse"];

/// The set bits as `name|name`, or `none`.
pub fn describe(s: u16) -> String {
    let v: Vec<&str> = NAMES.iter().enumerate().filter(|(i, _)| s & (1 << i) != 0).map(|(_, n)| *n).collect();
    if v.is_empty() {
        "none".into()
    } else {
        v.join("|")
    }
}
