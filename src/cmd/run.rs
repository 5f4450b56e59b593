//! `amrcomp run`: streams a trace through the online calibrator.

use std::io::Write;
use std::path::{Path, PathBuf};

use amrcomp_eval::eval;
use amrcomp_model::fxp::{FxCalibrator, FxOutput, PipelineConfig};
use amrcomp_model::{status, Adc, Calibrator, CalibratorConfig};
use anyhow::Context;
use clap::{Args, ValueEnum};
use serde::Serialize;

use crate::out_path::Output;
use crate::progress::Progress;
use crate::run_cause::HoldCause;
use crate::run_score::Scorer;
use crate::run_score_thread::ScoreThread;
use crate::trace_io::{self, Sample, TraceReader};
use crate::{load_pipeline_config, toml_file, InputError};
use amrcomp::fmt_f64::{push_f64, push_u64};
use amrcomp::trace_blocks::Blocks;
use amrcomp::trace_npy;

/// Which implementation computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Engine {
    /// The f64 reference calibrator.
    Float,
    /// The bit-accurate fixed-point model (the RTL's golden reference).
    Fixed,
}

#[derive(Args)]
pub struct RunArgs {
    /// Trace: CSV (vout1,vout2 in volts, optional theta_deg), or NumPy `.npy` (by the extension; docs/io.md); `-` for standard input (CSV).
    #[arg(long)]
    input: PathBuf,
    #[arg(long, value_enum, default_value = "float")]
    engine: Engine,
    /// Settings TOML: for `float` the calibrator settings (`examples/calibrator.toml`),
    /// for `fixed` the pipeline configuration (`amrcomp config --default`); default built in.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
    /// Per-sample output: CSV theta_deg,vout1ca,vout2ca,status, or for a `.npy` path float64 of shape (N, 4), the same columns; `-` for standard output (CSV).
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Serialize)]
struct Summary {
    samples: usize,
    /// Samples with either bridge at or beyond the ADC's full scale
    /// (saturated, or would be): the fixed engine's configured ADC, the
    /// default one (±0.1 V, 16 bits) for the float engine.
    saturated_samples: u64,
    /// Samples whose compensated radius was below the minimum amplitude
    /// (status `weak`: not used for estimation or coverage).
    weak_samples: u64,
    /// Why the run ends holding its factors (`weak`, `no_coverage`,
    /// `singular`; src/run_cause.rs), when it does.
    #[serde(skip_serializing_if = "Option::is_none")]
    hold_cause: Option<&'static str>,
    updates: u64,
    offset_v: [f64; 2],
    t: [f64; 2],
    mean_r_v2: f64,
    /// The phase error α between the bridges, degrees (the float engine
    /// with its phase term on; the fixed-point pipeline has none yet).
    #[serde(skip_serializing_if = "Option::is_none")]
    alpha_deg: Option<f64>,
    converged_at_sample: Option<u64>,
    /// First sample of the electrical cycle from which the run stays settled
    /// (when the trace has theta_deg).
    #[serde(skip_serializing_if = "Option::is_none")]
    settled_at_sample: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    error_deg: Option<eval::Errors>,
    /// The fixed engine's factor registers, raw integers (formats in docs/fixed-point.md).
    #[serde(skip_serializing_if = "Option::is_none")]
    raw_factors: Option<amrcomp_model::fxp::FxFactors>,
}

/// The calibrator a run streams through.
enum Engine_ {
    Float(Box<Calibrator>),
    Fixed(Box<FxCalibrator>, Box<PipelineConfig>, Adc),
}

/// Share of saturated samples above which `run` warns on standard error.
const SATURATED_WARN: f64 = 1e-3;

impl Engine_ {
    /// The ADC whose full scale bounds the input.
    fn adc(&self) -> Adc {
        match self {
            Engine_::Float(_) => PipelineConfig::default().adc(),
            Engine_::Fixed(_, _, adc) => *adc,
        }
    }

    /// The outputs of a block of samples, in order, into `out` (cleared
    /// first); the fixed-point engine through [`FxCalibrator::step_block`]
    /// (its angles four at a time), `codes` and `fx` its scratch.
    fn step_block(
        &mut self,
        block: &[Sample],
        out: &mut Vec<amrcomp_model::Output>,
        codes: &mut Vec<(i64, i64)>,
        fx: &mut Vec<FxOutput>,
    ) {
        out.clear();
        match self {
            Engine_::Float(c) => out.extend(block.iter().map(|s| c.step(s.vout1, s.vout2))),
            Engine_::Fixed(c, cfg, adc) => {
                codes.clear();
                codes.extend(block.iter().map(|s| (adc.code(s.vout1), adc.code(s.vout2))));
                c.step_block(codes, fx);
                out.extend(fx.iter().map(|o| eval::fx_output_volts(cfg, o)));
            }
        }
    }
}

/// A `.npy` output that cannot be rewound, from an input of unknown length.
fn npy_needs_count(out: &str) -> InputError {
    InputError(format!(
        "{out}: a .npy output that is not a regular file needs the sample count in advance, which a CSV input does not give: write to a regular file, or read a .npy trace"
    ))
}

/// Runs the command: one pass over the trace, a block of samples at a time
/// (docs/io.md), the scores from [`Scorer`].
///
/// # Errors
/// Bad trace or config ([`InputError`]), an output that is an input, or a
/// failed write.
pub fn run(a: &RunArgs) -> anyhow::Result<()> {
    let min_amplitude: String;
    let mut engine = match a.engine {
        Engine::Float => {
            let cfg: CalibratorConfig = match &a.config {
                Some(p) => {
                    let c: CalibratorConfig = toml_file::load_kind(p, 0)?;
                    c.validate().map_err(|e| InputError(format!("{}: {e}", p.display())))?;
                    c
                }
                None => CalibratorConfig::default(),
            };
            min_amplitude = format!("min_amplitude_v = {} V", cfg.min_amplitude_v);
            Engine_::Float(Box::new(Calibrator::new(cfg).map_err(|e| InputError(e.to_string()))?))
        }
        Engine::Fixed => {
            let cfg = load_pipeline_config(a.config.as_deref())?;
            let cal = FxCalibrator::new(cfg.clone()).map_err(|e| InputError(e.to_string()))?;
            let adc = cfg.adc();
            min_amplitude = format!("min_amplitude_lsb = {}", cfg.min_amplitude_lsb);
            Engine_::Fixed(Box::new(cal), Box::new(cfg), adc)
        }
    };
    let inputs: Vec<&Path> = std::iter::once(a.input.as_path()).chain(a.config.as_deref()).collect();
    let npy_out = a.out.as_deref().is_some_and(trace_io::is_npy);
    if let Some(o) = a.out.as_deref().filter(|_| npy_out && !trace_io::is_npy(&a.input)) {
        // Refused before opening: opening a FIFO waits for its reader.
        if std::fs::metadata(o).is_ok_and(|m| !m.is_file()) {
            return Err(npy_needs_count(&o.display().to_string()).into());
        }
    }
    let mut out = a.out.as_deref().map(|p| Output::create(p, &inputs)).transpose()?;
    let adc = engine.adc();
    let rdr = TraceReader::open(&a.input, &adc)?;
    let scorer = if rdr.has_theta() {
        Some(Scorer::new(rdr.has_truth()).context("cannot create the scoring spool")?)
    } else {
        None
    };
    let write_err =
        |o: &Output, e: std::io::Error| anyhow::Error::new(e).context(format!("{}: cannot write", o.shown()));
    let known_len = rdr.len_hint();
    if let Some(o) = out.as_mut() {
        if npy_out {
            if known_len.is_none() && !o.can_rewrite_start() {
                return Err(npy_needs_count(o.shown()).into());
            }
            o.write_all(&trace_npy::header(known_len.unwrap_or(0), 4)).map_err(|e| write_err(o, e))?;
        } else {
            o.write_all(b"theta_deg,vout1ca,vout2ca,status\n").map_err(|e| write_err(o, e))?;
        }
    }
    let mut progress = Progress::new(known_len.unwrap_or(0), "run");
    let mut cause = HoldCause::default();
    let (mut samples, mut last, mut saturated) = (0usize, 0u16, 0u64);
    // Reading runs on threads of their own, a few blocks ahead (trace_blocks.rs).
    let mut blocks = Blocks::spawn(rdr).context("cannot start the reading thread")?;
    let mut buf = Vec::with_capacity(trace_io::BLOCK * 80);
    let (mut outs, mut codes, mut fx) = (Vec::new(), Vec::new(), Vec::new());
    // Scoring runs on a thread of its own too, a few blocks behind (run_score_thread.rs).
    let mut scoring = scorer.map(ScoreThread::spawn).transpose().context("cannot start the scoring thread")?;
    while let Some(block) = blocks.next_block()? {
        buf.clear();
        engine.step_block(&block, &mut outs, &mut codes, &mut fx);
        for (s, &o) in block.iter().zip(&outs) {
            saturated += u64::from(adc.is_saturated(s.vout1) || adc.is_saturated(s.vout2));
            if out.is_some() {
                if npy_out {
                    trace_npy::push_row(&mut buf, &[o.theta_deg, o.vout1ca, o.vout2ca, f64::from(o.status)]);
                } else {
                    for v in [o.theta_deg, o.vout1ca, o.vout2ca] {
                        push_f64(&mut buf, v);
                        buf.push(b',');
                    }
                    push_u64(&mut buf, u64::from(o.status));
                    buf.push(b'\n');
                }
            }
            last = o.status;
            cause.visit(o.status);
        }
        samples += block.len();
        if let Some(w) = out.as_mut() {
            w.write_all(&buf).map_err(|e| write_err(w, e))?;
        }
        progress.tick(samples as u64);
        match scoring.as_mut() {
            Some(st) => {
                if let Some((b, o)) =
                    st.push(block, std::mem::take(&mut outs)).context("cannot write the scoring spool")?
                {
                    blocks.recycle(b);
                    outs = o;
                }
            }
            None => blocks.recycle(block),
        }
    }
    if let (Some(o), true, None) = (out.as_mut(), npy_out, known_len) {
        o.rewrite_start(&trace_npy::header(samples as u64, 4)).map_err(|e| write_err(o, e))?;
    }
    progress.finish();
    let (f, updates, converged_at, raw_factors, phase) = match &engine {
        Engine_::Float(c) => (c.factors(), c.updates(), c.first_converged(), None, c.config().phase_term),
        Engine_::Fixed(c, cfg, _) => {
            let raw = c.factors();
            (raw.to_volts(cfg), c.updates(), c.first_converged(), Some(raw), false)
        }
    };
    let error_deg = match scoring {
        Some(st) => {
            let sc = st.finish().context("cannot write the scoring spool")?;
            sc.finish(converged_at).context("cannot read the scoring spool back")?
        }
        None => None,
    };
    if let Some(w) = out.take() {
        w.commit()?;
    }
    if saturated as f64 > SATURATED_WARN * samples as f64 {
        eprintln!(
            "amrcomp: warning: {}: {saturated} of {samples} samples ({:.2} %) at or beyond the ADC full scale ±{} V (is the trace in volts?)",
            a.input.display(),
            100.0 * saturated as f64 / samples as f64,
            adc.full_scale_v
        );
    }
    let s = Summary {
        samples,
        saturated_samples: saturated,
        weak_samples: cause.weak_samples,
        hold_cause: cause.cause(last),
        updates,
        offset_v: [f.offset1_v, f.offset2_v],
        t: [f.t, f.t1],
        mean_r_v2: f.mean_r_v2,
        alpha_deg: phase.then(|| f.sin_alpha.asin().to_degrees()),
        converged_at_sample: converged_at,
        settled_at_sample: error_deg.and_then(|e| e.settled_at_sample),
        error_deg,
        raw_factors,
    };
    // The summary goes to standard error when the per-sample CSV has standard output.
    let mut say: Box<dyn Write> = if a.out.as_deref() == Some(Path::new("-")) {
        Box::new(std::io::stderr())
    } else {
        Box::new(std::io::stdout().lock())
    };
    if a.json {
        writeln!(say, "{}", serde_json::to_string(&s)?)?;
        return Ok(());
    }
    writeln!(say, "samples       {}", s.samples)?;
    if s.saturated_samples > 0 {
        writeln!(
            say,
            "saturated     {} (at or beyond the ADC full scale ±{} V)",
            s.saturated_samples, adc.full_scale_v
        )?;
    }
    writeln!(say, "updates       {}", s.updates)?;
    writeln!(say, "offset_v      {:.4e} {:.4e}", s.offset_v[0], s.offset_v[1])?;
    writeln!(say, "t, t1         {:.6} {:.6}", s.t[0], s.t[1])?;
    writeln!(say, "mean_r_v2     {:.6e}", s.mean_r_v2)?;
    if let Some(a) = s.alpha_deg {
        writeln!(say, "alpha_deg     {a:.4}")?;
    }
    if let Some(r) = &s.raw_factors {
        writeln!(
            say,
            "raw factors   offset {} {}, g {} {}, t {} {}, A² {} {}, mean_r {}",
            r.offset1, r.offset2, r.g1, r.g2, r.t, r.t1, r.a1sq, r.a2sq, r.mean_r
        )?;
    }
    writeln!(say, "final status  {} ({})", last, status::describe(last))?;
    if let Some(c) = cause.describe(last, &min_amplitude) {
        writeln!(say, "hold cause    {c}")?;
    }
    match s.converged_at_sample {
        Some(c) => writeln!(say, "converged at  sample {c}")?,
        None => writeln!(say, "converged at  never")?,
    }
    if let Some(e) = &s.error_deg {
        match (e.settled_cycle, e.settled_at_sample) {
            (Some(c), Some(n)) => {
                writeln!(say, "settled at    sample {n} (electrical cycle {c}; against the {})", e.settle_reference)?
            }
            _ => writeln!(say, "settled at    never (against the {})", e.settle_reference)?,
        }
        writeln!(say, "max angle error (deg): uncompensated {:.5} (all samples)", e.uncompensated)?;
        let ranges = [
            ("after settling", e.after_settle),
            ("after cycle 4", e.after_cycle_4),
            ("second half", e.second_half),
            ("after CONVERGED", e.after_converged),
        ];
        for (what, r) in ranges {
            match r {
                Some(r) => writeln!(
                    say,
                    "  {what:<16} compensated {:.5}, offset-compensated {:.5}{}  (samples {}..)",
                    r.compensated,
                    r.offset_compensated,
                    r.oracle.map_or(String::new(), |o| format!(", oracle {o:.5}")),
                    r.from_sample
                )?,
                None => writeln!(say, "  {what:<16} -  (no such samples)")?,
            }
        }
    }
    Ok(())
}
