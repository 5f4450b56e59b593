//! A fast area estimate of a configuration for the `--target-error` search:
//! Yosys elaborates the RTL to word-level cells (`proc; flatten; opt;
//! wreduce`, 7 s for the folded default, no technology mapping) and each cell is priced
//! in iCE40 LUT4 equivalents from its port widths (docs/exploration.md has
//! the price list). It ranks candidates; the result of a search is then
//! costed by the real `synth_ice40` run of [`crate::cost`].

use std::path::Path;
use std::process::Command;

use amrcomp_model::fxp::PipelineConfig;
use anyhow::Context;
use serde::{Deserialize, Serialize};

/// The estimate: LUT4 equivalents with every multiplier in LUTs, and flip-flops.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Estimate {
    pub lut4: u64,
    pub ff: u64,
}

fn param(cell: &serde_json::Value, name: &str) -> u64 {
    // Yosys writes parameters as binary strings (or numbers for small ones).
    match cell.get("parameters").and_then(|p| p.get(name)) {
        Some(serde_json::Value::String(s)) => u64::from_str_radix(s, 2).unwrap_or(0),
        Some(serde_json::Value::Number(n)) => n.as_u64().unwrap_or(0),
        _ => 0,
    }
}

/// Price of one word-level cell: (LUT4 equivalents, flip-flops).
fn price(cell: &serde_json::Value) -> (u64, u64) {
    let ty = cell.get("type").and_then(|t| t.as_str()).unwrap_or("");
    let (a, b, y, w) = (param(cell, "A_WIDTH"), param(cell, "B_WIDTH"), param(cell, "Y_WIDTH"), param(cell, "WIDTH"));
    match ty {
        // One LUT (and one carry) per bit of a ripple adder.
        "$add" | "$sub" | "$neg" => (y, 0),
        // An array multiplier: one LUT per partial-product bit.
        "$mul" => (a * b, 0),
        // Magnitude comparisons use a carry chain over the operands.
        "$lt" | "$le" | "$gt" | "$ge" => (a.max(b), 0),
        // Equality: two bit pairs per LUT4, then a reduction.
        "$eq" | "$ne" => (a.max(b).div_ceil(2) + a.max(b).div_ceil(8), 0),
        "$mux" => (w, 0),
        "$pmux" => (w * param(cell, "S_WIDTH"), 0),
        // A shifter by a variable amount: one mux level per bit of the amount.
        "$shl" | "$shr" | "$sshl" | "$sshr" | "$shift" | "$shiftx" => (y * b.max(1), 0),
        "$and" | "$or" | "$xor" | "$xnor" => (y.div_ceil(2), 0),
        "$reduce_and" | "$reduce_or" | "$reduce_xor" | "$reduce_bool" | "$logic_not" => (a.div_ceil(3), 0),
        "$logic_and" | "$logic_or" => (1, 0),
        "$not" | "$pos" => (0, 0),
        t if t.contains("dff") => (0, w),
        _ => (y.max(1), 0),
    }
}

/// The estimate of `cfg`, cached in `cache` under the same key as [`crate::cost`].
///
/// # Errors
/// Yosys missing or failing, or its netlist unreadable.
pub fn estimate(cfg: &PipelineConfig, cache: &Path) -> anyhow::Result<Estimate> {
    let k = crate::cost::key(cfg)?;
    let file = cache.join(format!("{k}.est.json"));
    if let Ok(text) = std::fs::read_to_string(&file) {
        if let Ok(e) = serde_json::from_str::<Estimate>(&text) {
            return Ok(e);
        }
    }
    let dir = cache.join(&k);
    std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    std::fs::write(dir.join("amrcomp_cfg.vh"), amrcomp_model::fxp::hdl::header(cfg))?;
    let netlist = dir.join("coarse.json");
    let script = format!(
        "{}; hierarchy -top amrcomp_top; proc; flatten; opt -fast; wreduce; opt_clean; write_json {}",
        crate::cost::read_command(&dir)?,
        netlist.display()
    );
    let out = Command::new(crate::cost::tool("yosys")).args(["-q", "-p", &script]).output().context("running yosys")?;
    if !out.status.success() {
        anyhow::bail!("yosys failed: {}", String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or(""));
    }
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(&netlist).with_context(|| format!("{}: cannot read", netlist.display()))?,
    )
    .with_context(|| format!("{}: not a Yosys netlist", netlist.display()))?;
    let cells = json
        .pointer("/modules/amrcomp_top/cells")
        .and_then(|c| c.as_object())
        .with_context(|| format!("{}: no amrcomp_top cells", netlist.display()))?;
    let (lut4, ff) = cells.values().map(price).fold((0, 0), |(l, f), (a, b)| (l + a, f + b));
    let e = Estimate { lut4, ff };
    std::fs::write(&file, serde_json::to_string(&e)?)?;
    let _ = std::fs::remove_file(&netlist);
    Ok(e)
}
