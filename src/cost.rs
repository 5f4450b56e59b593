//! Silicon cost of a configuration from Yosys: generic `synth` cell count and
//! `synth_ice40 -dsp` LUT4, carry, flip-flop and DSP counts, cached by the
//! hash of the generated header and the RTL sources, so a rerun costs
//! nothing.

use std::path::{Path, PathBuf};
use std::process::Command;

use amrcomp_model::fxp::PipelineConfig;
use anyhow::Context;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// The counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Cost {
    pub cells: u64,
    pub lut4: u64,
    pub carry: u64,
    pub ff: u64,
    pub dsp: u64,
}

/// The RTL folder (`hdl/rtl` of this repository).
pub fn rtl_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("hdl/rtl")
}

fn sources() -> anyhow::Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(rtl_dir())
        .with_context(|| format!("{}: cannot list", rtl_dir().display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "v"))
        .collect();
    v.sort();
    Ok(v)
}

/// The cache key of a configuration: SHA-256 of its header and every RTL source.
pub fn key(cfg: &PipelineConfig) -> anyhow::Result<String> {
    let mut h = Sha256::new();
    h.update(amrcomp_model::fxp::hdl::header(cfg).as_bytes());
    for p in sources()? {
        h.update(std::fs::read(&p).with_context(|| format!("{}: cannot read", p.display()))?);
    }
    Ok(format!("{:x}", h.finalize())[..16].to_string())
}

fn count(stat: &str, cell: &str) -> u64 {
    stat.lines()
        .filter_map(|l| {
            let mut w = l.split_whitespace();
            match (w.next(), w.next()) {
                (Some(c), Some(n)) if c.starts_with(cell) => n.parse::<u64>().ok(),
                _ => None,
            }
        })
        .sum()
}

/// Why costs are unavailable on this machine, if they are.
pub fn unavailable() -> Option<String> {
    match Command::new("yosys").arg("-V").output() {
        Ok(o) if o.status.success() => None,
        _ => Some("yosys not found (apt-get install yosys)".into()),
    }
}

/// The cost of `cfg`, from `cache` when known, else from Yosys (minutes for
/// the default configuration).
///
/// # Errors
/// Yosys failing or its output unreadable.
pub fn cost(cfg: &PipelineConfig, cache: &Path) -> anyhow::Result<Cost> {
    let k = key(cfg)?;
    let file = cache.join(format!("{k}.json"));
    if let Ok(text) = std::fs::read_to_string(&file) {
        if let Ok(c) = serde_json::from_str::<Cost>(&text) {
            return Ok(c);
        }
    }
    let dir = cache.join(&k);
    std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    std::fs::write(dir.join("amrcomp_cfg.vh"), amrcomp_model::fxp::hdl::header(cfg))?;
    let read = format!(
        "read_verilog -sv -I{} {}",
        dir.display(),
        sources()?.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(" ")
    );
    let run = |script: &str, stat: &str| -> anyhow::Result<String> {
        let out = Command::new("yosys")
            .args(["-q", "-p", &format!("{read}; {script}; tee -q -o {} stat", dir.join(stat).display())])
            .output()
            .context("running yosys")?;
        if !out.status.success() {
            anyhow::bail!("yosys failed: {}", String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or(""));
        }
        Ok(std::fs::read_to_string(dir.join(stat))?)
    };
    let generic = run("synth -top amrcomp_top", "generic.stat")?;
    let ice = run("synth_ice40 -dsp -top amrcomp_top", "ice40.stat")?;
    // The last "Number of cells" is the whole hierarchy's.
    let cells = generic
        .lines()
        .rev()
        .filter(|l| l.contains("Number of cells:"))
        .find_map(|l| l.split_whitespace().next_back().and_then(|n| n.parse().ok()))
        .unwrap_or(0);
    let c = Cost {
        cells,
        lut4: count(&ice, "SB_LUT4"),
        carry: count(&ice, "SB_CARRY"),
        ff: count(&ice, "SB_DFF"),
        dsp: count(&ice, "SB_MAC16"),
    };
    std::fs::write(&file, serde_json::to_string(&c)?)?;
    Ok(c)
}
