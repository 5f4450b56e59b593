//! `amrcomp hdl-params`: the Verilog header of a pipeline configuration:
//! every width and constant of the RTL, computed by the model, so that no
//! width is typed twice. `hdl/rtl/amrcomp_top.v` includes it.

use std::path::PathBuf;

use amrcomp_model::fxp::hdl::header;
use clap::Args;

use crate::{load_pipeline_config, trace_io};

#[derive(Args)]
pub struct HdlParamsArgs {
    /// Pipeline configuration TOML; the default if absent.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Write the header here instead of standard output.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Runs the command.
///
/// # Errors
/// A configuration that does not load or validate, or a failed write.
pub fn hdl_params(a: &HdlParamsArgs) -> anyhow::Result<()> {
    let cfg = load_pipeline_config(a.config.as_deref())?;
    let h = header(&cfg);
    match &a.out {
        Some(p) => trace_io::write_atomically(p, |w| w.write_all(h.as_bytes()))?,
        None => print!("{h}"),
    }
    Ok(())
}
