//! Silicon cost of a configuration from Yosys: generic `synth` cell count,
//! `synth_ice40 -dsp` LUT4, carry, flip-flop and DSP counts, and an ASIC
//! figure from the same generic netlist (Yosys's `stat -tech cmos`
//! transistor estimate of its gates, and NAND2 equivalents with the
//! flip-flops, which that estimate leaves out), cached by the hash of the
//! generated header and the RTL sources, so a rerun costs nothing.
//!
//! The cache may be shared by processes on many machines (a folder on a
//! shared file system, the shards of `amrcomp explore --shard`): every file
//! is written under a name of its own and renamed into place, and a
//! configuration is synthesised in a folder of its own that is renamed to
//! `KEY/` when complete, so a process killed at any point leaves no
//! half-written result, and two processes synthesising the same key both
//! finish with the same counts (the second rename finds the folder there
//! and drops its own).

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
    /// Block RAMs (SB_RAM40_4K, 4 kbit each; the UP5K has 30).
    pub bram: u64,
    /// `stat -tech cmos` of the generic `synth` netlist: CMOS transistors
    /// of its gates (multipliers as gates; flip-flops not counted).
    pub transistors: u64,
    /// NAND2 equivalents: `⌈transistors / 4⌉ + FF_GE ·` the generic
    /// netlist's flip-flops: a technology-independent relative ASIC area.
    pub asic_ge: u64,
}

/// NAND2 equivalents of one flip-flop with asynchronous reset in
/// [`Cost::asic_ge`] (standard-cell DFFs with reset are about 5.5–7).
pub const FF_GE: u64 = 6;

/// The program to run for an EDA tool: `name`, or the value of
/// `AMRCOMP_<NAME>` (upper case, `-` as `_`) when set, e.g.
/// `AMRCOMP_NEXTPNR_ICE40=/opt/bin/nextpnr-ice40`.
pub fn tool(name: &str) -> String {
    std::env::var(format!("AMRCOMP_{}", name.to_uppercase().replace('-', "_"))).unwrap_or_else(|_| name.to_string())
}

/// The repository's root: this crate is one folder below it.
pub fn repo_dir() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.parent().map_or_else(|| here.join(".."), Path::to_path_buf)
}

/// The RTL folder (`hdl/rtl` of this repository).
pub fn rtl_dir() -> PathBuf {
    repo_dir().join("hdl/rtl")
}

/// Every RTL source (`hdl/rtl/*.v`), sorted.
///
/// # Errors
/// The RTL folder unreadable.
pub fn sources() -> anyhow::Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(rtl_dir())
        .with_context(|| format!("{}: cannot list", rtl_dir().display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "v"))
        .collect();
    v.sort();
    Ok(v)
}

/// The Yosys command that reads every RTL source, with `dir` (holding
/// `amrcomp_cfg.vh`) on the include path.
///
/// # Errors
/// The RTL folder unreadable.
pub fn read_command(dir: &Path) -> anyhow::Result<String> {
    Ok(format!(
        "read_verilog -sv -I{} {}",
        dir.display(),
        sources()?.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(" ")
    ))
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
    match Command::new(tool("yosys")).arg("-V").output() {
        Ok(o) if o.status.success() => None,
        _ => Some(format!("{} not found (apt-get install yosys)", tool("yosys"))),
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
    let started = std::time::Instant::now();
    std::fs::create_dir_all(cache).with_context(|| format!("{}: cannot create", cache.display()))?;
    let dir = cache.join(format!("{k}.part-{}", unique_suffix()));
    std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    let c = match synthesise(cfg, &dir) {
        Ok(c) => c,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&dir);
            return Err(e);
        }
    };
    // The netlist folder first, then the counts that say it is there.
    publish(&dir, &cache.join(&k));
    write_atomic(&cache.join(format!("{k}.secs")), format!("{:.1}\n", started.elapsed().as_secs_f64()).as_bytes())?;
    write_atomic(&file, serde_json::to_string(&c)?.as_bytes())?;
    Ok(c)
}

/// Both syntheses of `cfg` in the folder `dir` (the header written there
/// first), and the counts.
fn synthesise(cfg: &PipelineConfig, dir: &Path) -> anyhow::Result<Cost> {
    std::fs::write(dir.join("amrcomp_cfg.vh"), amrcomp_model::fxp::hdl::header(cfg))?;
    let read = read_command(dir)?;
    let run = |script: &str, stat: &str, opts: &str| -> anyhow::Result<String> {
        let out = Command::new(tool("yosys"))
            .args(["-q", "-p", &format!("{read}; {script}; tee -q -o {} stat {opts}", dir.join(stat).display())])
            .output()
            .context("running yosys")?;
        if !out.status.success() {
            anyhow::bail!("yosys failed: {}", String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or(""));
        }
        Ok(std::fs::read_to_string(dir.join(stat))?)
    };
    let generic = run("synth -top amrcomp_top", "generic.stat", "-tech cmos")?;
    let ice = run(
        &format!("synth_ice40 -dsp -top amrcomp_top -json {}", dir.join("ice40.json").display()),
        "ice40.stat",
        "",
    )?;
    // The last section of a hierarchical stat is the whole design's.
    let whole = generic.rsplit("=== design hierarchy ===").next().unwrap_or(&generic);
    let transistors = whole
        .lines()
        .filter(|l| l.contains("Estimated number of transistors:"))
        .find_map(|l| l.split_whitespace().next_back().and_then(|n| n.trim_end_matches('+').parse::<u64>().ok()))
        .context("yosys stat -tech cmos printed no transistor estimate")?;
    let flops = count(whole, "$_DFF") + count(whole, "$_SDFF") + count(whole, "$_ALDFF") + count(whole, "$_DLATCH");
    // The last "Number of cells" is the whole hierarchy's.
    let cells = generic
        .lines()
        .rev()
        .filter(|l| l.contains("Number of cells:"))
        .find_map(|l| l.split_whitespace().next_back().and_then(|n| n.parse().ok()))
        .unwrap_or(0);
    Ok(Cost {
        cells,
        lut4: count(&ice, "SB_LUT4"),
        carry: count(&ice, "SB_CARRY"),
        ff: count(&ice, "SB_DFF"),
        dsp: count(&ice, "SB_MAC16"),
        bram: count(&ice, "SB_RAM40_4K"),
        transistors,
        asic_ge: transistors.div_ceil(4) + FF_GE * flops,
    })
}

/// Renames the finished folder `part` to `done`. When `done` is there
/// already without a netlist (made by the estimate or the testbench build,
/// which keep their own files in it), the files of `part` move into it, the
/// netlist last; when it has one, another process finished first, its
/// folder stays and `part` goes.
fn publish(part: &Path, done: &Path) {
    if std::fs::rename(part, done).is_ok() {
        return;
    }
    if !done.join("ice40.json").exists() {
        let mut names: Vec<std::ffi::OsString> =
            std::fs::read_dir(part).into_iter().flatten().flatten().map(|e| e.file_name()).collect();
        names.sort_by_key(|n| n == "ice40.json");
        for n in names {
            let _ = std::fs::rename(part.join(&n), done.join(&n));
        }
    }
    let _ = std::fs::remove_dir_all(part);
}

/// Whether the counts of `cfg` are in `cache` (a [`cost`] call returns at
/// once).
pub fn is_cached(cfg: &PipelineConfig, cache: &Path) -> bool {
    key(cfg).is_ok_and(|k| {
        std::fs::read_to_string(cache.join(format!("{k}.json"))).is_ok_and(|t| serde_json::from_str::<Cost>(&t).is_ok())
    })
}

/// Seconds the synthesis of `cfg` took where it ran (Yosys, both netlists),
/// if it is in `cache`: what `explore --emit-slurm` sizes a task's time by.
pub fn synth_secs(cfg: &PipelineConfig, cache: &Path) -> Option<f64> {
    let k = key(cfg).ok()?;
    std::fs::read_to_string(cache.join(format!("{k}.secs"))).ok()?.trim().parse().ok()
}

/// A name no other process or thread uses now: the process id, the time
/// and a counter.
pub fn unique_suffix() -> String {
    static N: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let t = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
    format!("{}-{t}-{}", std::process::id(), N.fetch_add(1, std::sync::atomic::Ordering::Relaxed))
}

/// Writes `bytes` to `path` through a file of its own in the same folder,
/// renamed over `path`: a reader sees the old file or the whole new one.
///
/// # Errors
/// The write or the rename failing, naming the path.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let name = path.file_name().map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{name}.{}", unique_suffix()));
    let r = std::fs::write(&tmp, bytes).and_then(|()| std::fs::rename(&tmp, path));
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    r.with_context(|| format!("{}: cannot write", path.display()))
}

/// The iCE40 part nextpnr places on: the largest with DSP blocks.
pub const FMAX_DEVICE: [&str; 4] = ["--up5k", "--package", "sg48", "UP5K-SG48"];

/// Why `--fmax` cannot run on this machine, if it cannot.
pub fn fmax_unavailable() -> Option<String> {
    match Command::new(tool("nextpnr-ice40")).arg("--version").output() {
        Ok(o) if o.status.success() => None,
        _ => Some(format!("{} not found (apt-get install nextpnr-ice40)", tool("nextpnr-ice40"))),
    }
}

/// The maximum clock frequency (MHz) nextpnr-ice40 reports for `cfg` placed
/// and routed on [`FMAX_DEVICE`], after [`cost`] (whose netlist it reads),
/// cached beside it. `Ok(Err(reason))` when nextpnr cannot place the design
/// (too large for the part, too many pins): the reason is its last error line.
///
/// # Errors
/// nextpnr not runnable, or the synthesis netlist missing.
pub fn fmax(cfg: &PipelineConfig, cache: &Path) -> anyhow::Result<Result<f64, String>> {
    let k = key(cfg)?;
    let file = cache.join(format!("{k}.fmax.json"));
    if let Ok(text) = std::fs::read_to_string(&file) {
        if let Ok(r) = serde_json::from_str::<Result<f64, String>>(&text) {
            return Ok(r);
        }
    }
    let netlist = cache.join(&k).join("ice40.json");
    if !netlist.exists() {
        // Synthesised before netlists were kept: synthesise again.
        let _ = std::fs::remove_file(cache.join(format!("{k}.json")));
        cost(cfg, cache)?;
    }
    let out = Command::new(tool("nextpnr-ice40"))
        .args(&FMAX_DEVICE[..3])
        .args(["--json", &netlist.display().to_string(), "--freq", "1", "--timing-allow-fail", "--seed", "1", "-q"])
        .output()
        .context("running nextpnr-ice40")?;
    let log = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    let r = match parse_fmax(&log) {
        Some(f) if out.status.success() => Ok(f),
        _ => Err(place_failure(&log).unwrap_or_else(|| format!("nextpnr-ice40 failed ({})", out.status))),
    };
    write_atomic(&file, serde_json::to_string(&r)?.as_bytes())?;
    Ok(r)
}

/// An upper bound on the clock frequency (MHz) from Yosys `sta` on the
/// cached iCE40 netlist of `cfg`, with the UltraPlus cell delays of Yosys'
/// `cells_sim.v`: the latest arrival time over cell delays alone, without
/// routing, and with SB_MAC16 blocks untimed (the library gives them no
/// arcs), so the true Fmax is lower. Cached as `KEY.sta.json`.
///
/// # Errors
/// No iCE40 netlist cached for `cfg` (synthesise it first), or Yosys failing.
pub fn sta_bound(cfg: &PipelineConfig, cache: &Path) -> anyhow::Result<f64> {
    let k = key(cfg)?;
    let file = cache.join(format!("{k}.sta.json"));
    if let Ok(Ok(v)) = std::fs::read_to_string(&file).map(|t| serde_json::from_str::<f64>(&t)) {
        return Ok(v);
    }
    let netlist = cache.join(&k).join("ice40.json");
    anyhow::ensure!(netlist.exists(), "no iCE40 netlist in {}", cache.join(&k).display());
    // A report of this process's own (two processes may time the same key).
    let report = cache.join(&k).join(format!("sta.{}.txt", unique_suffix()));
    let script = format!(
        "read_json {}; read_verilog -lib -specify -overwrite -D ICE40_U +/ice40/cells_sim.v; \
         hierarchy -top amrcomp_top; tee -q -o {} sta",
        netlist.display(),
        report.display()
    );
    let out = Command::new(tool("yosys")).args(["-q", "-p", &script]).output().context("running yosys sta")?;
    anyhow::ensure!(out.status.success(), "yosys sta failed");
    let text = std::fs::read_to_string(&report)?;
    let _ = std::fs::rename(&report, cache.join(&k).join("sta.txt"));
    let ps = parse_arrival(&text).context("yosys sta printed no latest arrival time")?;
    let mhz = 1e6 / ps;
    write_atomic(&file, serde_json::to_string(&mhz)?.as_bytes())?;
    Ok(mhz)
}

/// The "Latest arrival time in '...' is N:" of a Yosys `sta` report, ps.
fn parse_arrival(text: &str) -> Option<f64> {
    let l = text.lines().find(|l| l.starts_with("Latest arrival time"))?;
    l.rsplit(" is ").next()?.trim_end_matches(':').trim().parse().ok().filter(|&p: &f64| p > 0.0)
}

/// Why nextpnr did not place and route, from its last error line.
fn place_failure(log: &str) -> Option<String> {
    let l = log.lines().rfind(|l| l.contains("ERROR"))?;
    // "Unable to place cell '...', no BELs remaining to implement cell type 'X'"
    Some(if l.contains("no BELs remaining") {
        format!("does not fit the {}: no {} left", FMAX_DEVICE[3], l.rsplit('\'').nth(1).unwrap_or("cell"))
    } else {
        format!("nextpnr-ice40 ({}): {}", FMAX_DEVICE[3], l.trim())
    })
}

/// The lowest "Max frequency for clock" nextpnr printed (its final report
/// comes last, so the last line per clock wins).
fn parse_fmax(log: &str) -> Option<f64> {
    let mut last = std::collections::BTreeMap::new();
    for l in log.lines().filter(|l| l.contains("Max frequency for clock")) {
        let clock = l.split('\'').nth(1).unwrap_or("").to_string();
        let mhz = l.split(':').nth(2).and_then(|r| r.split_whitespace().next()).and_then(|n| n.parse::<f64>().ok());
        if let Some(m) = mhz {
            last.insert(clock, m);
        }
    }
    last.values().copied().reduce(f64::min)
}

#[cfg(test)]
mod tests {
    #[test]
    fn fmax_is_the_last_report_of_the_slowest_clock() {
        let log = "Info: Max frequency for clock 'clk_i$SB_IO_IN_$glb_clk': 20.10 MHz (PASS at 1.00 MHz)\n\
                   Info: Max frequency for clock 'clk_i$SB_IO_IN_$glb_clk': 24.73 MHz (PASS at 1.00 MHz)\n";
        assert_eq!(super::parse_fmax(log), Some(24.73));
        assert_eq!(super::parse_fmax("ERROR: no"), None);
        let e =
            "Info: x\nERROR: Unable to place cell 'u_x_DSP', no BELs remaining to implement cell type 'ICESTORM_DSP'";
        assert_eq!(super::place_failure(e).as_deref(), Some("does not fit the UP5K-SG48: no ICESTORM_DSP left"));
        assert_eq!(super::place_failure("Info: fine"), None);
        assert_eq!(
            super::parse_arrival("x\nLatest arrival time in 'amrcomp_top' is 39813:\n   39813 u"),
            Some(39813.0)
        );
        assert_eq!(super::parse_arrival("No timing paths found."), None);
    }
}
