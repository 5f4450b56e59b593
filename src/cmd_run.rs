//! `amrcomp run`: streams a trace through the online calibrator.

use std::path::PathBuf;

use amrcomp_model::{eval, metrics, status, CalibratorConfig};
use clap::{Args, ValueEnum};
use serde::Serialize;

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
    /// Trace CSV: vout1,vout2 in volts, optional theta_deg.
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
    /// Per-sample CSV: theta_deg,vout1ca,vout2ca,status.
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Serialize)]
struct ErrorsOut {
    uncompensated: f64,
    offset_compensated: Option<f64>,
    compensated: Option<f64>,
    compensated_rms: Option<f64>,
    /// The oracle (true factors of each sample) over the same samples as
    /// `compensated`, when the trace carries the true parameters.
    #[serde(skip_serializing_if = "Option::is_none")]
    oracle: Option<f64>,
    /// Where the errors after compensation are taken from.
    note: String,
}

#[derive(Serialize)]
struct Summary {
    samples: usize,
    updates: u64,
    offset_v: [f64; 2],
    t: [f64; 2],
    mean_r_v2: f64,
    converged_at_sample: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    error_deg: Option<ErrorsOut>,
    /// The fixed engine's factor registers, raw integers (formats in docs/fixed-point.md).
    #[serde(skip_serializing_if = "Option::is_none")]
    raw_factors: Option<amrcomp_model::fxp::FxFactors>,
}

/// Runs the command.
///
/// # Errors
/// Bad trace or config ([`InputError`]), or a failed write.
pub fn run(a: &RunArgs) -> anyhow::Result<()> {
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
    if let Some(path) = &a.out {
        trace_io::write_atomically(path, |w| {
            writeln!(w, "theta_deg,vout1ca,vout2ca,status")?;
            for o in &run.outputs {
                writeln!(w, "{},{},{},{}", o.theta_deg, o.vout1ca, o.vout2ca, o.status)?;
            }
            Ok(())
        })?;
    }
    let f = run.factors;
    let error_deg = eval::errors(&tr, &run).map(|e| {
        let conv = run.converged_at.is_some();
        ErrorsOut {
            uncompensated: e.uncompensated,
            offset_compensated: conv.then_some(e.offset_compensated),
            compensated: conv.then_some(e.compensated),
            compensated_rms: conv.then_some(e.compensated_rms),
            oracle: truth.as_ref().filter(|_| conv).map(|t| {
                let th = eval::oracle_theta(&tr, t);
                metrics::max_abs_err_deg(&th, tr.theta_deg.as_deref().unwrap_or(&[]), e.from_sample)
            }),
            note: match run.converged_at {
                Some(c) => {
                    format!("uncompensated over all samples; the others over samples {c}.. (from first convergence)")
                }
                None => "the calibrator never reported convergence: no error after compensation".into(),
            },
        }
    });
    let s = Summary {
        samples: tr.len(),
        updates: run.updates,
        offset_v: [f.offset1_v, f.offset2_v],
        t: [f.t, f.t1],
        mean_r_v2: f.mean_r_v2,
        converged_at_sample: run.converged_at,
        error_deg,
        raw_factors,
    };
    if a.json {
        println!("{}", serde_json::to_string(&s)?);
        return Ok(());
    }
    println!("samples       {}", s.samples);
    println!("updates       {}", s.updates);
    println!("offset_v      {:.4e} {:.4e}", s.offset_v[0], s.offset_v[1]);
    println!("t, t1         {:.6} {:.6}", s.t[0], s.t[1]);
    println!("mean_r_v2     {:.6e}", s.mean_r_v2);
    if let Some(r) = &s.raw_factors {
        println!(
            "raw factors   offset {} {}, g {} {}, t {} {}, A² {} {}, mean_r {}",
            r.offset1, r.offset2, r.g1, r.g2, r.t, r.t1, r.a1sq, r.a2sq, r.mean_r
        );
    }
    let last = run.outputs.last().map_or(0, |o| o.status);
    println!("final status  {} ({})", last, status::describe(last));
    match s.converged_at_sample {
        Some(c) => println!("converged at  sample {c}"),
        None => println!("converged at  never"),
    }
    if let Some(e) = &s.error_deg {
        let f = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.5}"));
        println!(
            "max angle error (deg): uncompensated {:.5}, offset-compensated {}, compensated {}{}",
            e.uncompensated,
            f(e.offset_compensated),
            f(e.compensated),
            e.oracle.map_or(String::new(), |o| format!(", oracle {o:.5}"))
        );
        println!("  ({})", e.note);
    }
    Ok(())
}
