//! The f64 calibrator's phase term (docs/online-calibrator.md, "The phase
//! term"): from reset, on paper case 5 with a phase error α between the
//! bridges, scored against the oracle that knows the offsets, amplitudes
//! and α of each sample.

use amrcomp_eval::phase::{case5, half_max_deg, harmonic_trace};
use amrcomp_eval::{eval, goals, paper};
use amrcomp_model::sensor::Simulated;
use amrcomp_model::{status, Calibrator, CalibratorConfig};

fn sim(alpha_deg: f64) -> Simulated {
    case5(alpha_deg).simulate().expect("a valid sensor")
}

fn run(sim: &Simulated, phase_term: bool) -> (Vec<f64>, Vec<u16>, Calibrator) {
    amrcomp_eval::phase::run(sim, phase_term).expect("defaults")
}

/// α from −5° to +5°: settled and CONVERGED in the same cycle as without
/// α, within 1.25× the oracle + 0.0005° over the second half, CONVERGED
/// never dishonest, and α found to 0.001°.
#[test]
fn a_phase_error_settles_as_fast_as_none() {
    let (th, st, cal) = run(&sim(0.0), true);
    let none = goals::score(&sim(0.0), &th, &st, cal.acquisitions());
    let (settled, converged) = (none.settled_cycle.expect("settles"), none.first_converged.expect("converges"));
    let spc = none.samples_per_cycle;
    for alpha in [-5.0, -2.0, -0.3, 1.0, 5.0] {
        let sim = sim(alpha);
        let (th, st, cal) = run(&sim, true);
        let s = goals::score(&sim, &th, &st, cal.acquisitions());
        assert!(
            s.settled_cycle.is_some_and(|c| c <= settled),
            "α {alpha}°: settled at {:?}, without α {settled}",
            s.settled_cycle
        );
        let conv = s.first_converged.map(|i| (i as f64 / spc) as usize);
        assert!(
            conv.is_some_and(|c| c <= (converged as f64 / spc) as usize),
            "α {alpha}°: CONVERGED at cycle {conv:?}"
        );
        assert!(
            s.half_max_deg <= 1.25 * s.half_oracle_deg + 0.0005,
            "α {alpha}°: {} against {}",
            s.half_max_deg,
            s.half_oracle_deg
        );
        assert_eq!(s.dishonest_samples, 0, "α {alpha}°");
        let est = cal.factors().sin_alpha.asin().to_degrees();
        assert!((est - alpha).abs() < 1e-3, "α {alpha}°: found {est}°");
    }
}

/// Without the phase term the same sensor at α = 2° never settles (the
/// paper's method reads α as an imbalance): the test above measures the
/// phase term, not an easy case.
#[test]
fn without_the_phase_term_a_phase_error_never_settles() {
    let sim = sim(2.0);
    let (th, st, cal) = run(&sim, false);
    let s = goals::score(&sim, &th, &st, cal.acquisitions());
    assert_eq!(s.settled_cycle, None);
    assert!(s.half_max_deg > 100.0 * s.half_oracle_deg, "{}", s.half_max_deg);
    assert_eq!(cal.factors().sin_alpha, 0.0);
}

/// α = 0: the paper cases as accurate with the phase term as without (the
/// paper reproduction's 0.0015°).
#[test]
fn no_phase_error_costs_nothing() {
    for c in paper::cases() {
        let sim = paper::case_sensor(&c, paper::F_ONLINE_HZ, paper::ONLINE_SAMPLES).simulate().expect("valid");
        let (on, off) = (half_max_deg(&sim, &run(&sim, true).0), half_max_deg(&sim, &run(&sim, false).0));
        assert!(on <= 0.0015 && on <= 1.01 * off, "case {}: {on} with the phase term, {off} without", c.case);
    }
}

/// Beyond the accepted range (|α| > 15°): never CONVERGED, the windows
/// rejected as singular and the factors held.
#[test]
fn beyond_the_range_the_windows_are_singular() {
    let sim = sim(20.0);
    let (_, st, cal) = run(&sim, true);
    assert!(st.iter().all(|s| s & status::CONVERGED == 0));
    let last = *st.last().expect("samples");
    assert_eq!(last & (status::HOLD | status::SINGULAR), status::HOLD | status::SINGULAR, "{last:#06x}");
    assert_eq!(cal.updates(), 0);
}

/// A noisy trace at varying speed with reversals, α = 0.3° and a 0.2 %
/// third harmonic: the phase term takes the max error well under what true
/// offset-and-gain compensation gives (0.71–0.76× on seeds 1–5,
/// docs/online-calibrator.md; 1.31–1.40× without it).
#[test]
fn a_noisy_varying_trace_beats_offset_and_gain_compensation() {
    for seed in 1..=3 {
        let sim = harmonic_trace(seed).simulate().expect("valid");
        let g = half_max_deg(&sim, &eval::gain_oracle_theta(&sim.trace, &sim.truth));
        let m = half_max_deg(&sim, &run(&sim, true).0);
        assert!(m <= 0.8 * g, "seed {seed}: {m} against true offset-and-gain compensation's {g}");
    }
}

/// A clean tilted sensor without an ADC, at constant speeds whose samples
/// fall anywhere in the cycle (and which the step gate thins unevenly):
/// offsets, amplitudes and α come out to 1e-9, as the paper's factors do
/// without a phase error (tests/properties.rs).
#[test]
fn a_clean_tilted_sensor_is_recovered_exactly() {
    for (speed, alpha) in [(800.0, 2.0), (1234.5, -3.0), (3999.0, 0.5)] {
        let (o1, o2, a1, a2) = (1.5e-3, -2.5e-3, 0.04, 0.03);
        let mut s = amrcomp_model::sensor::SensorSpec::simple(o1, o2, a1, a2, speed, 1e6, 400_000);
        s.adc = None;
        s.alpha_deg = alpha;
        let sim = s.simulate().expect("valid");
        let (_, st, cal) = run(&sim, true);
        let f = cal.factors();
        let (e1, e2) = f.amplitudes_v();
        let e = [
            (f.offset1_v - o1).abs() / a1,
            (f.offset2_v - o2).abs() / a1,
            (e1 / a1 - 1.0).abs(),
            (e2 / a2 - 1.0).abs(),
            (f.sin_alpha - alpha.to_radians().sin()).abs(),
        ];
        assert!(e.iter().all(|&x| x <= 1e-9), "{speed} Hz, α {alpha}°: {e:?}");
        assert!(st.last().is_some_and(|s| s & status::CONVERGED != 0));
    }
}

/// The bridges' phase changes by 3° at once (the sensor replaced, say):
/// the phase's deviation starts a new acquisition, CONVERGED is dropped
/// within three ticks and is honest from then on, and the new α is found.
#[test]
fn a_phase_step_is_reacquired() {
    let (a, b) = (sim(0.0), sim(3.0));
    let n = 100_000;
    let truth: Vec<f64> = a.trace.theta_deg.as_deref().expect("θ")[..n]
        .iter()
        .chain(&b.trace.theta_deg.as_deref().expect("θ")[n..])
        .copied()
        .collect();
    let oracle: Vec<f64> = eval::oracle_theta(&a.trace, &a.truth)[..n]
        .iter()
        .chain(&eval::oracle_theta(&b.trace, &b.truth)[n..])
        .copied()
        .collect();
    let mut cal = Calibrator::new(CalibratorConfig::default()).expect("defaults");
    let v1 = a.trace.vout1[..n].iter().chain(&b.trace.vout1[n..]);
    let v2 = a.trace.vout2[..n].iter().chain(&b.trace.vout2[n..]);
    let out: Vec<_> = v1.zip(v2).map(|(&x, &y)| cal.step(x, y)).collect();
    assert_eq!(cal.acquisitions(), 2, "one acquisition from reset, one after the step");
    let cycles =
        amrcomp_eval::settle::cycle_errors(&truth, &out.iter().map(|o| o.theta_deg).collect::<Vec<_>>(), &oracle);
    // Until the first window after the step is solved CONVERGED stands on
    // the old factors (docs/online-calibrator.md, CONVERGED): it must drop
    // within three ticks, and be honest from then on (goal 5's bound).
    let dropped = (n..out.len()).find(|&i| out[i].status & status::CONVERGED == 0).expect("dropped");
    assert!(dropped - n <= 3 * 512, "CONVERGED dropped {} samples after the step", dropped - n);
    let mut k = 0;
    for (i, o) in out.iter().enumerate().skip(dropped) {
        while k + 1 < cycles.len() && cycles.start[k + 1] <= i {
            k += 1;
        }
        if o.status & status::CONVERGED != 0 {
            let e = amrcomp_model::metrics::wrap_err_deg(o.theta_deg, truth[i]).abs();
            let bound = goals::HONEST_RATIO * cycles.oracle_max_deg[k] + goals::HONEST_MARGIN_DEG;
            assert!(e <= bound, "sample {i}: CONVERGED at {e}° (bound {bound}°)");
        }
    }
    let est = cal.factors().sin_alpha.asin().to_degrees();
    assert!((est - 3.0).abs() < 1e-3, "found {est}°");
    assert!(out.last().is_some_and(|o| o.status & status::CONVERGED != 0));
}

/// Initial factors with a phase error: refused beyond the range, and
/// refused with the term off (which is the paper's method, no phase).
#[test]
fn settings_name_a_phase_they_refuse() {
    let with = |sin_alpha: f64, phase_term: bool| {
        let mut c = CalibratorConfig { phase_term, ..CalibratorConfig::default() };
        c.initial.sin_alpha = sin_alpha;
        c.validate().map_err(|e| e.to_string())
    };
    assert!(with(0.05, true).is_ok());
    assert!(with(0.3, true).unwrap_err().contains("sin_alpha"));
    let e = with(0.05, false).unwrap_err();
    assert!(e.contains("initial.sin_alpha") && e.contains("phase_term = false"), "{e}");
    assert!(with(0.0, false).is_ok());
}
