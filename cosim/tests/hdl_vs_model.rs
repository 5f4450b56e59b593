//! The RTL against the bit-accurate model, bit for bit: random sensors,
//! speeds, noise, drift, stand-stills, random back-pressure and resets in
//! mid-window, on every configuration built. A failure names the
//! configuration, the first differing sample and signal, and the case's
//! seed (replay with PROPTEST_RNG_SEED and the printed inputs).

use amrcomp_cosim::{configs, Hdl};
use amrcomp_model::fxp::FxCalibrator;
use amrcomp_model::sensor::{Bridge, Drift, DriftModel, Segment, SensorSpec};
use amrcomp_model::Adc;
use proptest::prelude::*;

/// A random sensor trace as ADC codes of `cfg`.
fn codes(cfg: &amrcomp_model::fxp::PipelineConfig, p: &Case) -> Vec<(i64, i64)> {
    let adc = Adc { bits: cfg.adc_bits, full_scale_v: cfg.full_scale_uv as f64 * 1e-6 };
    let spec = SensorSpec {
        sample_rate_hz: 1e6,
        start_deg: p.start,
        bridge1: Bridge { offset_v: p.o1, amplitude_v: p.a1, harmonics: vec![] },
        bridge2: Bridge { offset_v: p.o2, amplitude_v: p.a1 * p.ratio, harmonics: vec![] },
        alpha_deg: 0.0,
        noise_rms_v: p.noise,
        seed: p.seed,
        // A linear drift, or a sudden change mid-trace (re-acquisition).
        drift: Some(match p.step {
            false => Drift {
                model: DriftModel::Linear,
                tau_s: 0.0,
                offset1_v: p.drift,
                offset2_v: -p.drift,
                amplitude1_rel: 0.002,
                amplitude2_rel: -0.001,
            },
            true => Drift {
                model: DriftModel::Step,
                tau_s: p.len as f64 * 0.6e-6,
                offset1_v: 2e-3,
                offset2_v: -2e-3,
                amplitude1_rel: 0.02,
                amplitude2_rel: 0.0,
            },
        }),
        rotation: vec![
            Segment::Constant { speed_hz: p.speed, duration_s: p.len as f64 * 0.4e-6 },
            Segment::Hold { duration_s: p.len as f64 * p.hold * 1e-6 },
            Segment::Ramp { from_hz: p.speed, to_hz: -p.speed, duration_s: p.len as f64 * (0.6 - p.hold) * 1e-6 },
        ],
        adc: None,
    };
    let tr = spec.simulate().expect("valid sensor").trace;
    tr.vout1.iter().zip(&tr.vout2).map(|(&a, &b)| (adc.code(a), adc.code(b))).collect()
}

#[derive(Clone, Debug)]
struct Case {
    o1: f64,
    o2: f64,
    a1: f64,
    ratio: f64,
    noise: f64,
    seed: u64,
    speed: f64,
    start: f64,
    drift: f64,
    step: bool,
    len: usize,
    gaps: u8,
    reset_at: Option<usize>,
    /// Fraction of the trace the rotor stands still after the first 40 %.
    hold: f64,
}

fn case() -> impl Strategy<Value = Case> {
    (
        (-4e-3f64..4e-3, -4e-3f64..4e-3, 0.045f64..0.085, 0.78f64..1.25, 0.0f64..40e-6, any::<u64>()),
        (
            600.0f64..4000.0,
            0.0f64..180.0,
            -3e-4f64..3e-4,
            any::<bool>(),
            20_000usize..60_000,
            0u8..4,
            prop::option::of(0usize..40_000),
        ),
    )
        .prop_map(|((o1, o2, a1, ratio, noise, seed), (speed, start, drift, step, len, gaps, reset_at))| Case {
            o1,
            o2,
            a1,
            ratio,
            noise,
            seed,
            speed,
            start,
            drift,
            step,
            len,
            gaps,
            reset_at,
            hold: 0.1,
        })
}

/// `compare`'s result: the outputs compared, the model's acquisitions and
/// factor updates, or the first difference.
type Compared = Result<(usize, u64, u64), String>;

/// Drives the HDL with back-pressure (pattern from `gaps` and the seed) and
/// a reset after sample `reset_at`; the model restarts at the same sample.
/// Returns the outputs compared, the model's acquisitions and factor updates.
fn compare(name: &str, c: &Case) -> Compared {
    let mut hdl = Hdl::new(name).ok_or("unknown config")?;
    let cfg = hdl.config().clone();
    let input = codes(&cfg, c);
    let mut model = FxCalibrator::new(cfg.clone()).map_err(|e| e.to_string())?;
    let mut expected = Vec::with_capacity(input.len());
    for (i, &(x, y)) in input.iter().enumerate() {
        if c.reset_at == Some(i) {
            model = FxCalibrator::new(cfg.clone()).map_err(|e| e.to_string())?;
        }
        expected.push(model.step(x, y));
    }
    let mut rng = c.seed | 1;
    let mut next = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        rng
    };
    let (mut sent, mut got) = (0usize, 0usize);
    let mut cycles = 0usize;
    while got < input.len() {
        cycles += 1;
        if cycles > 4 * cfg.clocks_per_sample as usize * input.len() + 1000 {
            return Err(format!("{name}: stalled at output {got} of {}", input.len()));
        }
        if c.reset_at == Some(sent) && got == sent {
            hdl.reset();
        }
        let in_valid =
            sent < input.len() && (c.gaps == 0 || next() % 4 != 0) && !(c.reset_at == Some(sent) && got < sent);
        let out_ready = c.gaps < 2 || next() % 5 != 0;
        let (x, y) = input.get(sent).copied().unwrap_or((0, 0));
        let cy = hdl.cycle(in_valid, x, y, out_ready);
        if cy.consumed {
            sent += 1;
        }
        if let Some(o) = cy.output {
            let e = &expected[got];
            let fields = [
                ("status", o.status as i64, e.status as i64),
                ("theta", o.theta as i64, e.theta as i64),
                ("vout1ca", o.xca, e.xca),
                ("vout2ca", o.yca, e.yca),
            ];
            if let Some((f, h, m)) = fields.iter().find(|(_, h, m)| h != m) {
                return Err(format!("{name}: sample {got}: {f} differs: rtl {h} model {m} (case seed {})", c.seed));
            }
            got += 1;
        }
    }
    let (hf, mf) = (hdl.factors(), model.factors());
    if (hf.offset1, hf.offset2, hf.g1, hf.g2, hf.t, hf.t1, hf.mean_r)
        != (mf.offset1, mf.offset2, mf.g1, mf.g2, mf.t, mf.t1, mf.mean_r)
    {
        return Err(format!("{name}: final factors differ: rtl {hf:?} model {mf:?}"));
    }
    Ok((got, model.acquisitions(), model.updates()))
}

/// `compare` on every configuration built, each on a thread of its own
/// (each Verilated model owns its context, so they run side by side), the
/// results in `configs()` order.
fn compare_all(c: &Case) -> Vec<(&'static str, Compared)> {
    std::thread::scope(|s| {
        let runs: Vec<_> = configs().into_iter().map(|name| (name, s.spawn(move || compare(name, c)))).collect();
        runs.into_iter()
            .map(|(name, h)| (name, h.join().unwrap_or_else(|_| Err(format!("{name}: panicked")))))
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    #[test]
    fn rtl_matches_model_on_every_config(c in case()) {
        for (_, r) in compare_all(&c) {
            prop_assert!(r.is_ok(), "{}", r.unwrap_err());
        }
    }
}

/// A sudden change mid-trace: every configuration re-acquires (the model
/// counts two acquisitions) and the RTL follows bit for bit, through the
/// seed, the refinement and tracking, with back-pressure.
#[test]
fn reacquisition_after_a_step_matches() {
    let c = Case {
        o1: 1.5e-3,
        o2: -2.5e-3,
        a1: 0.066,
        ratio: 0.9,
        noise: 10e-6,
        seed: 7,
        speed: 1700.0,
        start: 33.0,
        drift: 0.0,
        step: true,
        len: 60_000,
        gaps: 3,
        reset_at: None,
        hold: 0.1,
    };
    for (name, r) in compare_all(&c) {
        let (n, acq, _) = r.unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(n, c.len);
        // The range-end configurations are there for bit-exactness only:
        // their tolerances (e.g. ends_high's reacquire_tol_log2 = 16) are
        // not tuned for behaviour, so their acquisition count is the
        // model's, whatever it is.
        if !name.starts_with("ends_") {
            assert_eq!(acq, 2, "{name}: the step should start one re-acquisition");
        }
    }
}

#[test]
fn all_configs_are_built() {
    let mut c = configs();
    c.sort();
    assert_eq!(
        c,
        ["default", "ends_high", "ends_low", "ends_pipe", "narrow", "parallel", "pipelined", "tight", "wide"]
    );
}

/// The schedule of every configuration, with the input always valid and
/// the output always ready: a sample is taken every `clocks_per_sample`
/// clocks from the first, and each one's output fires
/// `latency_clocks` clocks after the clock that took it: within the
/// interval when folded, `cordic_stages` clocks at one sample a clock.
#[test]
fn schedule_follows_the_config() {
    for name in configs() {
        let mut hdl = Hdl::new(name).expect("built");
        let cfg = hdl.config().clone();
        let (ii, lat) = (cfg.clocks_per_sample as usize, cfg.latency_clocks() as usize);
        if ii == 1 {
            assert_eq!(lat, cfg.cordic_stages as usize, "{name}: latency at one sample a clock");
        } else {
            assert!(lat < ii, "{name}: latency {lat} reaches the interval {ii}");
        }
        let (mut taken, mut fired) = (Vec::new(), Vec::new());
        for c in 0..12 * ii + 40 {
            let cy = hdl.cycle(true, 1000 + c as i64, -700, true);
            if cy.consumed {
                taken.push(c);
            }
            if cy.output.is_some() {
                fired.push(c);
            }
        }
        let want: Vec<usize> = (0..taken.len()).map(|k| k * ii).collect();
        assert_eq!(taken, want, "{name}: clocks at which samples were taken");
        let n = fired.len();
        // At most the samples of the last `lat` clocks are still in flight.
        let in_flight = if ii == 1 { lat } else { 1 };
        assert!(n + in_flight >= taken.len() && n <= taken.len(), "{name}: {n} outputs for {} samples", taken.len());
        for (k, &f) in fired.iter().enumerate() {
            assert_eq!(f, taken[k] + lat, "{name}: output {k} fired at clock {f}, sample taken at {}", taken[k]);
        }
    }
}

/// `tight` has the shortest tick validation allows (one clock more than
/// `solver_cycles()`); streamed with no gaps, a tick is exactly that many
/// clocks, so an RTL solver slower than the formula lands its result a tick
/// late and the outputs differ. The trace acquires, tracks with a drift
/// (the longest path: the ramps' divisions) and re-acquires after a step.
#[test]
fn solver_fits_the_shortest_tick() {
    let cfg = amrcomp_cosim::config("tight").expect("built");
    assert_eq!(cfg.window_len as u64, cfg.solver_cycles() + 1, "tight.toml must sit at the bound");
    let c = Case {
        o1: -2.0e-3,
        o2: 1.0e-3,
        a1: 0.07,
        ratio: 1.1,
        noise: 10e-6,
        seed: 11,
        speed: 1200.0,
        start: 10.0,
        drift: 2e-4,
        step: true,
        len: 60_000,
        gaps: 0,
        reset_at: None,
        hold: 0.1,
    };
    let (n, acq, _) = compare("tight", &c).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((n, acq), (c.len, 2));
}

/// A long stand-still while tracking a drift: every configuration's window
/// is rejected for lack of coverage (HOLD), the offsets' ramps stop, and
/// the RTL follows the model through the hold and the restart of rotation.
#[test]
fn stand_still_stops_the_ramps() {
    let c = Case {
        o1: 1.0e-3,
        o2: 2.0e-3,
        a1: 0.06,
        ratio: 1.15,
        noise: 5e-6,
        seed: 3,
        speed: 2300.0,
        start: 120.0,
        drift: 3e-4,
        step: false,
        len: 180_000,
        gaps: 1,
        reset_at: None,
        hold: 0.45,
    };
    for (_, r) in compare_all(&c) {
        let (n, _, _) = r.unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(n, c.len);
    }
}

/// The low range end (64-sample windows of one tick, 8-bit codes, no
/// fractions, four CORDIC iterations, one anchor slot) only sees a full
/// cycle in a window above fs/64: at 50 samples a cycle it acquires and
/// updates, and the RTL follows bit for bit (not vacuous: the model must
/// have acquired). The third case's bridges differ threefold (A2 = 3·A1,
/// near the 8-bit ADC's full scale): the seed's ratio and the gains far
/// from 1 at the range end.
#[test]
fn low_range_end_at_high_speed_matches() {
    for (speed, gaps, a1, ratio) in [(20_000.0, 0, 0.066, 0.9), (30_000.0, 3, 0.066, 0.9), (20_000.0, 0, 0.03, 3.0)] {
        let c = Case {
            o1: 1.5e-3,
            o2: -2.5e-3,
            a1,
            ratio,
            noise: 0.0,
            seed: 11,
            speed,
            start: 10.0,
            drift: 0.0,
            step: false,
            len: 30_000,
            gaps,
            reset_at: Some(17_000),
            hold: 0.1,
        };
        let (n, _, updates) = compare("ends_low", &c).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(n, c.len);
        assert!(
            updates >= 10,
            "ends_low at {speed} Hz, ratio {ratio}: {updates} factor updates, the solver was hardly compared"
        );
    }
}

/// The solver's clock count, measured on the RTL: from the clock its start
/// is high to the clock its done is high, every solve takes at most
/// `PipelineConfig::solver_cycles()` clocks, and over a run with an
/// acquisition, a step and tracking with the drift loop the longest one
/// takes exactly that many (the formula is the RTL's, not a bound on it).
#[test]
fn solver_clock_count_is_the_formula() {
    let c = Case {
        o1: 1.5e-3,
        o2: -2.5e-3,
        a1: 0.066,
        ratio: 0.9,
        noise: 10e-6,
        seed: 5,
        speed: 1700.0,
        start: 33.0,
        drift: 2e-4,
        step: true,
        len: 60_000,
        gaps: 0,
        reset_at: None,
        hold: 0.1,
    };
    for name in ["default", "parallel", "narrow", "wide", "ends_high"] {
        let mut hdl = Hdl::new(name).expect("built");
        let cfg = hdl.config().clone();
        let input = codes(&cfg, &c);
        let want = cfg.solver_cycles();
        let (mut sent, mut clock, mut started) = (0usize, 0u64, None);
        let mut took = Vec::new();
        while sent < input.len() {
            let (x, y) = input[sent];
            let cy = hdl.cycle(true, x, y, true);
            if cy.solver_done {
                took.push(clock - started.take().expect("done without a start"));
            }
            if cy.solver_start {
                assert!(started.is_none(), "{name}: a start while the solver is busy");
                started = Some(clock);
            }
            sent += usize::from(cy.consumed);
            clock += 1;
        }
        assert!(took.len() >= 8, "{name}: {} solves", took.len());
        let longest = *took.iter().max().unwrap();
        if cfg.folded() {
            // The machine's clocks depend on the path and the data; the
            // bound is the program's longest path (block_ucode checks every
            // solve's clocks against the machine's own count).
            assert!(
                longest <= want,
                "{name}: the longest of {} solves took {longest} clocks, solver_cycles() bounds it at {want}",
                took.len()
            );
            eprintln!("{name}: the longest of {} solves took {longest} clocks (bound {want})", took.len());
        } else {
            assert_eq!(
                longest,
                want,
                "{name}: the longest of {} solves took {longest} clocks, solver_cycles() says {want}",
                took.len()
            );
        }
    }
}
