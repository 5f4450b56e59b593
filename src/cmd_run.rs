//! `amrcomp run`: streams a trace through the online calibrator.

use std::io::Write;
use std::path::{Path, PathBuf};

use amrcomp_model::{eval, status, CalibratorConfig};
use clap::{Args, ValueEnum};
use serde::Serialize;

use crate::out_path::Output;
use crate::{load_pipeline_config, toml_file, trace_io, InputError};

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
    /// Trace CSV: vout1,vout2 in volts, optional theta_deg; `-` for standard input.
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
    /// Per-sample CSV: theta_deg,vout1ca,vout2ca,status; `-` for standard output.
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Serialize)]
struct Summary {
    samples: usize,
    updates: u64,
    offset_v: [f64; 2],
    t: [f64; 2],
    mean_r_v2: f64,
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

/// Runs the command.
///
/// # Errors
/// Bad trace or config ([`InputError`]), or a failed write.
pub fn run(a: &RunArgs) -> anyhow::Result<()> {
    let inputs: Vec<&Path> = std::iter::once(a.input.as_path()).chain(a.config.as_deref()).collect();
    let mut out = a.out.as_deref().map(|p| Output::create(p, &inputs)).transpose()?;
    let ((run, raw_factors), tr, truth) = match a.engine {
        Engine::Float => {
            let cfg: CalibratorConfig = match &a.config {
                Some(p) => {
                    let c: CalibratorConfig = toml_file::load(p)?;
                    c.validate().map_err(|e| InputError(format!("{}: {e}", p.display())))?;
                    c
                }
                None => CalibratorConfig::default(),
            };
            let (tr, truth) = trace_io::read_trace(&a.input)?;
            ((eval::run(&tr, &cfg).map_err(|e| InputError(e.to_string()))?, None), tr, truth)
        }
        Engine::Fixed => {
            let cfg = load_pipeline_config(a.config.as_deref())?;
            let (tr, truth) = trace_io::read_trace(&a.input)?;
            let fx = eval::run_fixed(&tr, &cfg).map_err(|e| InputError(e.to_string()))?;
            ((fx.run, Some(fx.raw_factors)), tr, truth)
        }
    };
    if let Some(mut w) = out.take() {
        let res = (|| -> std::io::Result<()> {
            writeln!(w, "theta_deg,vout1ca,vout2ca,status")?;
            for o in &run.outputs {
                writeln!(w, "{},{},{},{}", o.theta_deg, o.vout1ca, o.vout2ca, o.status)?;
            }
            Ok(())
        })();
        res.map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", w.shown()))?;
        w.commit()?;
    }
    let f = run.factors;
    let error_deg = eval::errors(&tr, &run, truth.as_ref());
    let s = Summary {
        samples: tr.len(),
        updates: run.updates,
        offset_v: [f.offset1_v, f.offset2_v],
        t: [f.t, f.t1],
        mean_r_v2: f.mean_r_v2,
        converged_at_sample: run.converged_at,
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
    writeln!(say, "updates       {}", s.updates)?;
    writeln!(say, "offset_v      {:.4e} {:.4e}", s.offset_v[0], s.offset_v[1])?;
    writeln!(say, "t, t1         {:.6} {:.6}", s.t[0], s.t[1])?;
    writeln!(say, "mean_r_v2     {:.6e}", s.mean_r_v2)?;
    if let Some(r) = &s.raw_factors {
        writeln!(
            say,
            "raw factors   offset {} {}, g {} {}, t {} {}, A² {} {}, mean_r {}",
            r.offset1, r.offset2, r.g1, r.g2, r.t, r.t1, r.a1sq, r.a2sq, r.mean_r
        )?;
    }
    let last = run.outputs.last().map_or(0, |o| o.status);
    writeln!(say, "final status  {} ({})", last, status::describe(last))?;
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
