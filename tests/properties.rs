//! Property tests of the f64 reference: recovery on noise-free data, angle
//! wrapping, and factors that never move without a full rotation.

use amrcomp_eval::eval;
use amrcomp_model::metrics::{theta_deg, wrap_err_deg};
use amrcomp_model::sensor::Segment;
use amrcomp_model::{batch, status, Adc, Calibrator, CalibratorConfig, Factors, SensorSpec};
use proptest::prelude::*;

/// Noise-free, unquantised sensor with random offsets (up to 10% of A1),
/// amplitudes 40..90 mV and imbalance up to ±25%.
fn clean_sensor() -> impl Strategy<Value = (f64, f64, f64, f64, f64)> {
    (0.04f64..0.09, 0.75f64..1.25, -0.1f64..0.1, -0.1f64..0.1, 0.0f64..180.0)
        .prop_map(|(a1, r, o1, o2, start)| (o1 * a1, o2 * a1, a1, a1 * r, start))
}

fn rel_errors(f: (f64, f64, f64, f64), o1: f64, o2: f64, a1: f64, a2: f64) -> f64 {
    let e = [(f.0 - o1).abs() / a1, (f.1 - o2).abs() / a1, (f.2 / a1 - 1.0).abs(), (f.3 / a2 - 1.0).abs()];
    e.iter().copied().fold(0.0, f64::max)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// The paper's batch method on one uniformly sampled cycle recovers the
    /// offsets (relative to A1) and the amplitudes A1 = t·sqrt(mean R),
    /// A2 = t1·sqrt(mean R) to 1e-9.
    #[test]
    fn batch_recovers_clean_sensor((o1, o2, a1, a2, start) in clean_sensor(), half in 12usize..1000) {
        let n = 2 * half;
        let mut s = SensorSpec::simple(o1, o2, a1, a2, 1.0, n as f64, n);
        s.adc = None;
        s.start_deg = start;
        let tr = s.simulate().unwrap().trace;
        let f = batch::estimate(&tr.vout1, &tr.vout2).unwrap();
        let r = f.mean_r_v2.sqrt();
        let e = rel_errors((f.offset1_v, f.offset2_v, f.t * r, f.t1 * r), o1, o2, a1, a2);
        prop_assert!(e <= 1e-9, "relative error {e:e}");
    }

    /// The online calibrator, from its default initial factors, recovers the
    /// same to 1e-9 at any constant speed in either direction: the paper's
    /// method (the phase term off; with it, below).
    #[test]
    fn calibrator_recovers_clean_sensor((o1, o2, a1, a2, start) in clean_sensor(), speed in 800.0f64..4000.0, reverse: bool) {
        let speed = if reverse { -speed } else { speed };
        let mut s = SensorSpec::simple(o1, o2, a1, a2, speed, 1e6, 400_000);
        s.adc = None;
        s.start_deg = start;
        let tr = s.simulate().unwrap().trace;
        let run = eval::run(&tr, &CalibratorConfig { phase_term: false, ..CalibratorConfig::default() }).unwrap();
        let f = run.factors;
        let (e1, e2) = f.amplitudes_v();
        let e = rel_errors((f.offset1_v, f.offset2_v, e1, e2), o1, o2, a1, a2);
        prop_assert!(e <= 1e-9, "relative error {e:e} after {} updates", run.updates);
        prop_assert!(run.converged_at.is_some());
    }

    /// The same with a phase error α between the bridges (the phase term,
    /// on by default): offsets, amplitudes and sin α to 1e-8. Not 1e-9: the
    /// moments' spans are cut at a crossing on the segment's chord, not on
    /// the arc, which leaves up to 3.5e-9 of sin α (measured at 258 samples
    /// a cycle; 1e-11 to 3e-10 at most speeds).
    #[test]
    fn calibrator_recovers_a_clean_tilted_sensor(
        (o1, o2, a1, a2, start) in clean_sensor(), alpha in -5.0f64..5.0, speed in 800.0f64..4000.0, reverse: bool,
    ) {
        let speed = if reverse { -speed } else { speed };
        let mut s = SensorSpec::simple(o1, o2, a1, a2, speed, 1e6, 400_000);
        s.adc = None;
        s.start_deg = start;
        s.alpha_deg = alpha;
        let tr = s.simulate().unwrap().trace;
        let run = eval::run(&tr, &CalibratorConfig::default()).unwrap();
        let f = run.factors;
        let (e1, e2) = f.amplitudes_v();
        let e = rel_errors((f.offset1_v, f.offset2_v, e1, e2), o1, o2, a1, a2).max((f.sin_alpha - alpha.to_radians().sin()).abs());
        prop_assert!(e <= 1e-8, "error {e:e} after {} updates", run.updates);
        prop_assert!(run.converged_at.is_some());
    }

    /// θ of an ideal pair is the angle itself, and errors wrap to [−90, 90).
    #[test]
    fn angle_wraps_across_0_and_180(theta in 0.0f64..180.0, d in -89.0f64..89.0) {
        let phi = 2.0 * theta.to_radians();
        let t = theta_deg(phi.cos(), phi.sin());
        prop_assert!(wrap_err_deg(t, theta).abs() < 1e-9);
        prop_assert!((0.0..180.0).contains(&t));
        let moved = (theta + d).rem_euclid(180.0);
        prop_assert!((wrap_err_deg(moved, theta) - d).abs() < 1e-9);
        prop_assert!((wrap_err_deg(theta, moved) + d).abs() < 1e-9);
    }

    /// Stand-still, partial sweeps (less than one electrical cycle) and a
    /// stuck bridge never change the factors, and the status says why.
    #[test]
    fn no_rotation_keeps_factors(
        kind in 0u8..3,
        at in 0.0f64..180.0,
        span in 1.0f64..175.0,
        period in 0.0005f64..0.02,
        noise in 0.0f64..50e-6,
        seed: u64,
        stuck in -0.05f64..0.05,
    ) {
        let mut s = SensorSpec::simple(2e-3, -1e-3, 68e-3, 60e-3, 0.0, 1e6, 0);
        s.noise_rms_v = noise;
        s.seed = seed;
        s.adc = Some(Adc::default());
        s.rotation = match kind {
            0 => vec![Segment::Hold { duration_s: 0.05 }],
            _ => vec![Segment::Sweep { from_deg: at, to_deg: at + span, period_s: period, duration_s: 0.05 }],
        };
        s.start_deg = at;
        let mut tr = s.simulate().unwrap().trace;
        if kind == 2 {
            // A stuck bridge 2 while the magnet turns freely.
            let mut r = SensorSpec::simple(2e-3, -1e-3, 68e-3, 60e-3, 2000.0, 1e6, 50_000);
            r.noise_rms_v = noise;
            r.seed = seed;
            tr = r.simulate().unwrap().trace;
            tr.vout2.iter_mut().for_each(|v| *v = stuck);
        }
        let cfg = CalibratorConfig::default();
        let mut cal = Calibrator::new(cfg.clone()).unwrap();
        let mut last = 0;
        for (&a, &b) in tr.vout1.iter().zip(&tr.vout2) {
            last = cal.step(a, b).status;
        }
        prop_assert_eq!(cal.factors(), cfg.initial);
        prop_assert_eq!(cal.updates(), 0);
        prop_assert!(last & status::INITIAL != 0);
        prop_assert!(last & status::HOLD != 0 && last & status::NO_COVERAGE != 0, "status {}", status::describe(last));
    }
}

/// A converged calibrator keeps its factors exactly through a stand-still
/// once the window that saw no rotation is rejected (HOLD): the offsets'
/// ramps extrapolate a drift only while windows are accepted.
#[test]
fn stand_still_after_convergence_keeps_factors() {
    let mut s = SensorSpec::simple(2e-3, -1e-3, 68e-3, 60e-3, 1997.0, 1e6, 0);
    s.noise_rms_v = 20e-6;
    s.rotation = vec![Segment::Constant { speed_hz: 1997.0, duration_s: 0.2 }, Segment::Hold { duration_s: 0.1 }];
    let tr = s.simulate().unwrap().trace;
    let cfg = CalibratorConfig::default();
    let tick = cfg.window_len as usize;
    let limit = 200_000 + (cfg.max_window_ticks as usize + 2) * tick;
    let mut cal = Calibrator::new(cfg).unwrap();
    let mut before: Option<Factors> = None;
    for (i, (&a, &b)) in tr.vout1.iter().zip(&tr.vout2).enumerate() {
        let o = cal.step(a, b);
        // The first window without rotation is rejected at most
        // max_window_ticks + 2 ticks into the hold; from then on nothing moves.
        if before.is_none() && o.status & status::HOLD != 0 {
            assert!(i > 200_000, "HOLD at sample {i} before the stand-still");
            assert!(i <= limit, "no HOLD within a window of the stand-still (sample {i})");
            before = Some(cal.factors());
        }
        if let Some(f) = before {
            assert_eq!(cal.factors(), f, "factors changed at sample {i}");
            assert_eq!(o.status & status::UPDATED, 0);
        }
    }
    assert!(before.is_some());
}

/// Samples at the ADC's full scale are flagged and never used: a bridge
/// driven far past full scale leaves the factors alone; peaks that are only
/// clipped still calibrate from the samples in range.
#[test]
fn saturated_codes_are_flagged_and_not_used() {
    let run_amp = |amp: f64| {
        let s = SensorSpec::simple(3e-3, -2e-3, amp, amp * 0.9, 1997.0, 1e6, 300_000);
        let tr = s.simulate().unwrap().trace;
        eval::run(&tr, &CalibratorConfig::default()).unwrap()
    };
    let hard = run_amp(0.15);
    assert_eq!(hard.updates, 0);
    assert_eq!(hard.factors, CalibratorConfig::default().initial);
    assert!(hard.outputs.iter().filter(|o| o.status & status::SATURATED != 0).count() > 290_000);
    let clipped = run_amp(0.11);
    assert!(clipped.outputs.iter().any(|o| o.status & status::SATURATED != 0));
    let f = clipped.factors;
    let (a1, a2) = f.amplitudes_v();
    assert!((f.offset1_v - 3e-3).abs() < 1e-6 && (f.offset2_v + 2e-3).abs() < 1e-6, "{f:?}");
    assert!(((a1 / a2) * 0.9 - 1.0).abs() < 1e-4, "{f:?}");
}

/// Constant input, alternating extremes and a dead sensor (noise only):
/// the factors stay as they were and the status says why.
#[test]
fn degenerate_streams_keep_factors() {
    let streams: Vec<(&str, Vec<(f64, f64)>)> = vec![
        ("constant", vec![(0.03, -0.02); 50_000]),
        ("alternating extremes", (0..50_000).map(|i| if i % 2 == 0 { (0.1, 0.1) } else { (-0.1, -0.1) }).collect()),
        (
            "dead",
            (0..50_000u64)
                .map(|i| (1e-4 * ((i * 7919 % 13) as f64 - 6.0), 1e-4 * ((i * 104_729 % 11) as f64 - 5.0)))
                .collect(),
        ),
    ];
    for (name, s) in streams {
        let cfg = CalibratorConfig::default();
        let mut cal = Calibrator::new(cfg.clone()).unwrap();
        let mut seen = 0;
        for (a, b) in s {
            seen |= cal.step(a, b).status;
        }
        assert_eq!(cal.factors(), cfg.initial, "{name}");
        assert_eq!(cal.updates(), 0, "{name}");
        assert!(
            seen & status::HOLD != 0 || seen & (status::WEAK | status::SATURATED) != 0,
            "{name}: {}",
            status::describe(seen)
        );
    }
}
