//! Runs the self-checking testbench `hdl/tb/tb_golden.sv` under Verilator on
//! a folder of golden vectors, from the binary (what `scripts/tb` does from
//! the shell): the co-simulation check of a configuration the search found.

use std::path::{Path, PathBuf};
use std::process::Command;

use amrcomp_model::fxp::PipelineConfig;
use anyhow::Context;
use sha2::Digest;

fn hdl_dir() -> PathBuf {
    crate::cost::repo_dir().join("hdl")
}

/// Why the check cannot run on this machine, if it cannot.
pub fn unavailable() -> Option<String> {
    match Command::new(crate::cost::tool("verilator")).arg("--version").output() {
        Ok(o) if o.status.success() => None,
        _ => Some(format!("{} not found (apt-get install verilator)", crate::cost::tool("verilator"))),
    }
}

/// Builds the testbench for `cfg` under `cache` (once per configuration,
/// RTL and testbench: `CACHE/KEY/tb/`) and runs it on `vectors` (with
/// random input gaps): `samples` outputs and the `factor_lines` lines of
/// factors.hex (the reset value and each update). Returns the number of
/// samples that matched.
///
/// # Errors
/// Verilator failing to build, or the testbench reporting a mismatch.
pub fn check(
    cfg: &PipelineConfig,
    vectors: &Path,
    samples: usize,
    factor_lines: usize,
    cache: &Path,
) -> anyhow::Result<usize> {
    let work = cache.join(crate::cost::key(cfg)?).join("tb");
    let tb = hdl_dir().join("tb/tb_golden.sv");
    let opts = hdl_dir().join("tb/tb_build.vc");
    let read = |p: &Path| std::fs::read(p).with_context(|| format!("{}: cannot read", p.display()));
    // The testbench and the build's options: a binary built otherwise is rebuilt.
    let stamp = format!("{:x}\n", sha2::Sha256::digest([read(&tb)?, read(&opts)?].concat()));
    let bin = work.join("obj/tbsim");
    if !(bin.exists() && std::fs::read_to_string(work.join("tb.sha256")).is_ok_and(|s| s == stamp)) {
        build(cfg, &work, &tb, &opts)?;
        std::fs::write(work.join("tb.sha256"), stamp)?;
    }
    let run = Command::new(&bin)
        .arg(format!("+dir={}", vectors.display()))
        .arg(format!("+n={samples}"))
        .arg(format!("+nf={factor_lines}"))
        .arg("+gaps=1")
        .output()
        .context("running the testbench")?;
    let out = String::from_utf8_lossy(&run.stdout);
    match out.lines().find_map(|l| l.strip_prefix("PASS ")) {
        Some(n) => n.trim().parse().context("testbench PASS line"),
        None => {
            let first =
                out.lines().find(|l| l.starts_with("MISMATCH") || l.starts_with("FAIL")).unwrap_or("no PASS line");
            anyhow::bail!("co-simulation failed: {first}")
        }
    }
}

/// Verilates the testbench and the RTL for `cfg` into `work/obj/tbsim`, with
/// the options of `opts` (hdl/tb/tb_build.vc, shared with scripts/tb).
fn build(cfg: &PipelineConfig, work: &Path, tb: &Path, opts: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(work).with_context(|| format!("{}: cannot create", work.display()))?;
    std::fs::write(work.join("amrcomp_cfg.vh"), amrcomp_model::fxp::hdl::header(cfg))?;
    let rtl = crate::cost::sources()?;
    let build = Command::new(crate::cost::tool("verilator"))
        .arg("-f")
        .arg(opts)
        .arg("-j")
        .arg(std::thread::available_parallelism().map_or(1, |n| n.get()).to_string())
        .arg(format!("-I{}", work.display()))
        .arg("--Mdir")
        .arg(work.join("obj"))
        .arg(tb)
        .args(&rtl)
        .output()
        .context("running verilator")?;
    if !build.status.success() {
        let log = String::from_utf8_lossy(&build.stderr);
        anyhow::bail!("verilator build failed: {}", log.lines().find(|l| l.contains("%Error")).unwrap_or(""));
    }
    Ok(())
}
