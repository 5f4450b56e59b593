//! `amrcomp config`: the pipeline configuration, as TOML.

use std::path::PathBuf;

use amrcomp_model::fxp::PipelineConfig;
use clap::Args;

use crate::{load_pipeline_config, stdout};

#[derive(Args)]
pub struct ConfigArgs {
    /// Print the built-in default configuration.
    #[arg(long, conflicts_with = "check")]
    default: bool,
    /// Validate a configuration file and print it with its derived widths.
    #[arg(long)]
    check: Option<PathBuf>,
}

/// Runs the command.
///
/// # Errors
/// A configuration that does not load or validate ([`crate::InputError`]).
pub fn config(a: &ConfigArgs) -> anyhow::Result<()> {
    let cfg = match &a.check {
        Some(p) => load_pipeline_config(Some(p))?,
        None => PipelineConfig::default(),
    };
    let mut s =
        String::from("# amrcomp pipeline configuration (every field an integer; ranges in docs/fixed-point.md)\n");
    s += &toml::to_string(&cfg)?;
    if a.check.is_some() || !a.default {
        let f = cfg.formats();
        s += "\n# derived widths (bits), not read back:\n";
        for line in toml::to_string(&f)?.lines() {
            s += &format!("# {line}\n");
        }
        s += &format!("# solver_cycles = {}\n", cfg.solver_cycles());
        s += &format!("# cordic_per_clock = {}\n", cfg.cordic_per_clock());
        s += &format!("# latency_clocks = {}\n", cfg.latency_clocks());
    }
    stdout::put(&s)?;
    Ok(())
}
