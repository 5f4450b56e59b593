//! `amrcomp hdl-params`: the Verilog header of a pipeline configuration:
//! every width and constant of the RTL, computed by the model, so that no
//! width is typed twice. `hdl/rtl/amrcomp_top.v` includes it.

use std::path::PathBuf;

use amrcomp_model::fxp::hdl::header;
use clap::Args;

use crate::{load_pipeline_config, out_path};

#[derive(Args)]
pub struct HdlParamsArgs {
    /// Pipeline configuration TOML; the default if absent.
    #[arg(long, conflicts_with = "manifest")]
    config: Option<PathBuf>,
    /// Take the configuration from a golden-vector manifest.json instead.
    #[arg(long)]
    manifest: Option<PathBuf>,
    /// Write the header here instead of standard output.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Runs the command.
///
/// # Errors
/// A configuration that does not load or validate, or a failed write.
pub fn hdl_params(a: &HdlParamsArgs) -> anyhow::Result<()> {
    let cfg = match &a.manifest {
        Some(m) => {
            let text = std::fs::read_to_string(m)
                .map_err(|e| crate::InputError(format!("{}: cannot read: {e}", m.display())))?;
            let v: serde_json::Value =
                serde_json::from_str(&text).map_err(|e| crate::InputError(format!("{}: {e}", m.display())))?;
            let c: amrcomp_model::fxp::PipelineConfig = serde_json::from_value(v["config"].clone())
                .map_err(|e| crate::InputError(format!("{}: field `config`: {e}", m.display())))?;
            c.validate().map_err(|e| crate::InputError(format!("{}: {e}", m.display())))?;
            c
        }
        None => load_pipeline_config(a.config.as_deref())?,
    };
    let h = header(&cfg);
    match &a.out {
        Some(p) => {
            let inputs: Vec<&std::path::Path> = a.config.iter().chain(&a.manifest).map(PathBuf::as_path).collect();
            out_path::write_with(p, &inputs, |w| w.write_all(h.as_bytes()))?
        }
        None => crate::stdout::put(&h)?,
    }
    Ok(())
}
