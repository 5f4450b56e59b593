//! `amrcomp`: the command line of the AMR online-compensation project.
//!
//! Exit codes: 0 success, 2 bad input (file, line or field named), 1 any
//! other failure, 141 (quietly) when standard output is a pipe whose reader
//! has gone.

mod cmd;
mod goals_report;
mod out_path;
mod out_room;
mod plots;
mod progress;
mod run_cause;
mod run_cycles;
mod run_score;
mod run_score_thread;
mod stdout;
mod toml_file;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use amrcomp::{trace_io, InputError};

#[derive(Parser)]
#[command(name = "amrcomp", version, about = "Online digital compensation of AMR angle sensors")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Reproduce the paper's Tables II, III, IV, VI and Figs. 5, 6.
    Paper {
        /// Folder for report.md and the SVG figures.
        #[arg(long, default_value = "paper-report")]
        out: PathBuf,
        /// Print the results as JSON instead of tables.
        #[arg(long)]
        json: bool,
    },
    /// Stream a trace through the online calibrator.
    Run(cmd::run::RunArgs),
    /// Write a simulated sensor trace.
    Simulate(cmd::simulate::SimulateArgs),
    /// Write golden test vectors of the fixed-point pipeline for an RTL testbench.
    Golden(cmd::golden::GoldenArgs),
    /// Print the fixed-point pipeline configuration (TOML).
    Config(cmd::config::ConfigArgs),
    /// Emit the Verilog header (widths, constants, CORDIC table) of a configuration.
    HdlParams(cmd::hdl_params::HdlParamsArgs),
    /// Sweep word lengths (accuracy and Yosys cost per point), or search for the cheapest configuration under a target error.
    Explore(cmd::explore::ExploreArgs),
    /// Synthesise one configuration with Yosys and print its cell counts.
    Synth {
        /// Pipeline configuration TOML; the default if absent.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Cache folder (results keyed by the header and RTL hash).
        #[arg(long, default_value = "target/explore-cache")]
        cache: PathBuf,
        /// Print the fast area estimate the target-error search ranks by
        /// (word-level Yosys netlist priced in LUT4 equivalents) instead.
        #[arg(long)]
        estimate: bool,
    },
}

/// `amrcomp synth`: the Yosys counts of one configuration.
fn synth(config: Option<&std::path::Path>, cache: &std::path::Path, estimate: bool) -> anyhow::Result<()> {
    let cfg = load_pipeline_config(config)?;
    if let Some(why) = amrcomp_explore::cost::unavailable() {
        anyhow::bail!("{why}");
    }
    let name = config.map_or("default".to_string(), |p| p.display().to_string());
    if estimate {
        let e = amrcomp_explore::estimate::estimate(&cfg, cache)?;
        stdout::line(&format!(
            "config {name}: estimate {} LUT4 equivalents (multipliers in LUTs), {} flip-flops",
            e.lut4, e.ff
        ))?;
        return Ok(());
    }
    let c = amrcomp_explore::cost::cost(&cfg, cache)?;
    stdout::line(&format!(
        "config {}: synth cells {}; synth_ice40 -dsp: LUT4 {}, carry {}, flip-flops {}, DSP {}, block RAM {}; ASIC: {} NAND2 equivalents ({} gate transistors)",
        name, c.cells, c.lut4, c.carry, c.ff, c.dsp, c.bram, c.asic_ge, c.transistors
    ))?;
    Ok(())
}

/// Loads and validates a pipeline configuration, or the default.
///
/// # Errors
/// [`InputError`] naming the file, line and field.
pub fn load_pipeline_config(path: Option<&std::path::Path>) -> Result<amrcomp_model::fxp::PipelineConfig, InputError> {
    match path {
        Some(p) => {
            let c: amrcomp_model::fxp::PipelineConfig = toml_file::load_kind(p, 1)?;
            c.validate().map_err(|e| InputError(format!("{}: {e}", p.display())))?;
            Ok(c)
        }
        None => Ok(amrcomp_model::fxp::PipelineConfig::default()),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let res = match cli.cmd {
        Cmd::Paper { out, json } => cmd::paper::paper(&out, json),
        Cmd::Run(a) => cmd::run::run(&a),
        Cmd::Simulate(a) => cmd::simulate::simulate(&a),
        Cmd::Golden(a) => cmd::golden::golden(&a),
        Cmd::Config(a) => cmd::config::config(&a),
        Cmd::HdlParams(a) => cmd::hdl_params::hdl_params(&a),
        // The search (`--target-error`) builds on the sweep's parts, not the
        // other way round.
        Cmd::Explore(a) => match a.target_error {
            Some(t) => cmd::search::target_search(&a, t),
            None => cmd::explore::explore(&a),
        },
        Cmd::Synth { config, cache, estimate } => synth(config.as_deref(), &cache, estimate),
    };
    match res {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of standard output has gone (`amrcomp config | head`):
        // stop quietly, as a tool ended by SIGPIPE would.
        Err(e) if stdout::is_broken_pipe(&e) => ExitCode::from(141),
        Err(e) => {
            eprintln!("amrcomp: error: {e:#}");
            if e.downcast_ref::<InputError>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
