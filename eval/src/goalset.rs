//! Fixed, seeded selections of the goal families ([`crate::goals`]) and
//! their measurement with both engines: what `amrcomp paper` reports and
//! `docs/online-calibrator.md` quotes. (The property tests draw the same
//! families at random.)

use serde::Serialize;

use crate::goals::{self, Draw, Engine, Scored};
use crate::paper;
use amrcomp_model::fxp::PipelineConfig;
use amrcomp_model::sensor::SensorSpec;
use amrcomp_model::ModelError;

/// Both engines on one trace.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Pair {
    pub float: Scored,
    pub fixed: Scored,
}

impl Pair {
    fn of(spec: &SensorSpec, cfg: &PipelineConfig) -> Result<Pair, ModelError> {
        let sim = spec.simulate()?;
        let go = |e| -> Result<Scored, ModelError> {
            let (th, st, acq) = goals::run(&sim, cfg, e)?;
            Ok(goals::score(&sim, &th, &st, acq))
        };
        Ok(Pair { float: go(Engine::Float)?, fixed: go(Engine::Fixed)? })
    }

    fn both(&self) -> [&Scored; 2] {
        [&self.float, &self.fixed]
    }
}

/// Goal 1: one clean sensor.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CleanRow {
    pub samples_per_cycle: f64,
    pub ratio: f64,
    pub offsets: [f64; 2],
    pub limit_cycles: usize,
    pub run: Pair,
}

/// Goal 2: one noisy trace of varying speed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NoisyRow {
    pub noise_v: f64,
    pub mean_hz: f64,
    pub run: Pair,
}

/// Goal 3: one drift rate at one speed (f64 calibrator).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DriftRow {
    /// Offset drift per 80 000 samples, V.
    pub drift_v: f64,
    pub samples_per_cycle: f64,
    pub noise_v: f64,
    /// Second-half max error over the oracle's, f64 and fixed-point.
    pub float_ratio: f64,
    pub fixed_ratio: f64,
}

/// Goal 4: one step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StepRow {
    pub samples_per_cycle: f64,
    pub noise_v: f64,
    pub at: usize,
    /// Cycles after the step until it settled again (`None`: never).
    pub float_cycles: Option<usize>,
    pub fixed_cycles: Option<usize>,
    pub run: Pair,
}

/// Goal 5 over random valid configurations.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Honesty {
    /// Runs (configurations × traces × engines), those that ever set
    /// CONVERGED, and those with a dishonest sample.
    pub runs: usize,
    pub converged_runs: usize,
    pub coarse_runs: usize,
    pub dishonest_runs: usize,
}

/// Everything measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub clean: Vec<CleanRow>,
    pub noisy: Vec<NoisyRow>,
    pub drift: Vec<DriftRow>,
    pub steps: Vec<StepRow>,
    /// Stationary noisy traces: acquisitions of each (1 = none spurious).
    pub stationary_acquisitions: Vec<u64>,
    pub honesty: Honesty,
    /// First CONVERGED on the paper's noise-free cases, in cycles (f64, fixed).
    pub paper_converged_cycles: Vec<[Option<f64>; 2]>,
}

impl Summary {
    /// Every scored run of the goal families (not the drift table).
    pub fn runs(&self) -> impl Iterator<Item = &Scored> {
        self.clean
            .iter()
            .map(|r| &r.run)
            .chain(self.noisy.iter().map(|r| &r.run))
            .chain(self.steps.iter().map(|r| &r.run))
            .flat_map(|p| p.both())
    }
}

/// Runs every selection with `cfg` (the default configuration for the
/// report).
///
/// # Errors
/// An invalid configuration.
pub fn measure(cfg: &PipelineConfig) -> Result<Summary, ModelError> {
    let mut d = Draw::new(20261214);
    let mut clean = Vec::new();
    for i in 0..40 {
        let spc = (8f64.ln() + (4000f64 / 8.0).ln() * i as f64 / 39.0).exp() * if i % 2 == 0 { 1.0 } else { -1.0 };
        let (a1, ratio) = (d.range(0.04, 0.07), d.range(0.75, 1.25));
        let o = [d.range(-0.1, 0.1), d.range(-0.1, 0.1)];
        let n = ((30.0 * spc.abs()) as usize).max(12 * cfg.window_len as usize);
        let spec = goals::clean(a1, ratio, o, spc, d.range(0.0, 180.0), n);
        clean.push(CleanRow {
            samples_per_cycle: spc,
            ratio,
            offsets: o,
            limit_cycles: goals::clean_settle_limit(cfg, spc),
            run: Pair::of(&spec, cfg)?,
        });
    }
    let mut noisy = Vec::new();
    for k in 0..24 {
        let noise = [5e-6, 10e-6, 20e-6][k % 3];
        let f0 = d.range(300.0, 2300.0);
        let (a1, ratio) = (d.range(0.055, 0.075), d.range(0.75, 1.2));
        let o = [d.range(-0.1, 0.1), d.range(-0.1, 0.1)];
        let spec = goals::noisy_varying(a1, ratio, o, noise, f0, d.range(0.0, 180.0), k as u64);
        noisy.push(NoisyRow { noise_v: noise, mean_hz: f0, run: Pair::of(&spec, cfg)? });
    }
    let mut drift = Vec::new();
    for drift_v in [0.25e-3, 0.5e-3, 1e-3, 2e-3] {
        for spc in [400.0, 700.0, 1000.0, 2000.0, 4000.0] {
            let p = Pair::of(&goals::drifting(drift_v, 10e-6, spc, 80_000, 1), cfg)?;
            drift.push(DriftRow {
                drift_v,
                samples_per_cycle: spc,
                noise_v: 10e-6,
                float_ratio: p.float.half_ratio(),
                fixed_ratio: p.fixed.half_ratio(),
            });
        }
    }
    let mut steps = Vec::new();
    for (k, spc) in [300.0, 500.0, 700.0, 1000.0, 2000.0, 3000.0].into_iter().enumerate() {
        for noise in [10e-6, 20e-6] {
            let at = 80_000 + 137 * k;
            let step = if k % 2 == 0 { 2e-3 } else { -2e-3 };
            let run = Pair::of(&goals::stepping(spc, noise, step, at, 160_000, 17.0 * k as f64, k as u64), cfg)?;
            steps.push(StepRow {
                samples_per_cycle: spc,
                noise_v: noise,
                at,
                float_cycles: run.float.settled_after(at),
                fixed_cycles: run.fixed.settled_after(at),
                run,
            });
        }
    }
    let mut stationary_acquisitions = Vec::new();
    for (k, spc) in [300.0, 700.0, 1500.0, 4000.0].into_iter().enumerate() {
        let p = Pair::of(&goals::stepping(spc, 20e-6, 0.0, 0, 200_000, 10.0, k as u64), cfg)?;
        stationary_acquisitions.extend([p.float.acquisitions, p.fixed.acquisitions]);
    }
    let honesty = honesty(cfg, &mut d)?;
    let paper_converged_cycles = paper::cases()
        .iter()
        .map(|c| {
            let p = Pair::of(&paper::case_sensor(c, 1997.0, 40_000), cfg)?;
            Ok(p.both().map(|s| s.first_converged.map(|i| i as f64 / s.samples_per_cycle)))
        })
        .collect::<Result<_, ModelError>>()?;
    Ok(Summary { clean, noisy, drift, steps, stationary_acquisitions, honesty, paper_converged_cycles })
}

/// Goal 5: random valid variations of `base` on a clean, a noisy and a
/// drifting trace, both engines.
fn honesty(base: &PipelineConfig, d: &mut Draw) -> Result<Honesty, ModelError> {
    let mut h = Honesty { runs: 0, converged_runs: 0, coarse_runs: 0, dishonest_runs: 0 };
    let mut tried = 0;
    while h.runs < 24 * 3 * 2 && tried < 1000 {
        tried += 1;
        let pick = |d: &mut Draw, lo: u32, hi: u32| lo + (d.uniform() * (hi - lo + 1) as f64) as u32;
        let sh = pick(d, 2, 8);
        let dr = pick(d, 0, 16);
        let c = PipelineConfig {
            window_len: [512, 768, 1024, 2048, 4096][pick(d, 0, 4) as usize],
            max_window_ticks: pick(d, 1, 32),
            smoothing_shift: sh,
            drift_shift: if dr < sh + 2 { 0 } else { dr },
            refine_tol_log2: pick(d, 4, 30),
            reacquire_tol_log2: pick(d, 2, 16),
            conv_tol_log2: pick(d, 15, 30),
            anchor_decimation_log2: pick(d, 0, 8),
            anchor_slots_log2: pick(d, 0, 3),
            cordic_iterations: pick(d, 4, 32),
            angle_bits: pick(d, 10, 24),
            cordic_guard_bits: pick(d, 0, 8),
            min_step_lsb: pick(d, 0, 300),
            ..base.clone()
        };
        if c.validate().is_err() {
            continue;
        }
        let seed = h.runs as u64;
        let specs = [
            paper::case_sensor(&paper::cases()[h.runs % 5], 1997.0, 60_000),
            goals::noisy_varying(0.066, 0.85, [0.05, -0.03], 20e-6, 900.0, 40.0, seed),
            goals::drifting(0.25e-3, 0.0, 700.0, 80_000, seed),
        ];
        for spec in &specs {
            let p = Pair::of(spec, &c)?;
            for s in p.both() {
                h.runs += 1;
                h.converged_runs += (s.converged_samples > 0) as usize;
                h.dishonest_runs += (s.dishonest_samples > 0) as usize;
            }
            h.coarse_runs += c.coarse() as usize;
        }
    }
    Ok(h)
}
