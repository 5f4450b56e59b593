use amrcomp_model::sensor::{Drift, DriftModel};
use amrcomp_model::{CalibratorConfig, SensorSpec};
fn main() {
    let mut c = CalibratorConfig::default(); c.window_len = 1024; c.max_window_ticks = 5; c.smoothing_shift = 2; c.drift_shift = 10; c.refine_tol_log2 = 11; c.reacquire_tol_log2 = 11; c.conv_tol_log2 = 15; c.anchor_decimation_log2 = 0; c.anchor_slots_log2 = 3;
    let mut s = SensorSpec::simple(3e-3, -2e-3, 0.068, 0.060, 1e6 / 700.0, 1e6, 8000); s.drift = Some(Drift { model: DriftModel::Linear, tau_s: 0.0, offset1_v: 0.25e-3 * 8000.0 / 80000.0, offset2_v: 0.0, amplitude1_rel: 0.0, amplitude2_rel: 0.0 });
    let tr = s.simulate().unwrap().trace;
    let mut cal = amrcomp_model::Calibrator::new(c).unwrap();
    for (&a, &b) in tr.vout1.iter().zip(&tr.vout2) { cal.step(a, b); }
}
