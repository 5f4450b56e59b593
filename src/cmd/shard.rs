//! Sharded sweeps (`amrcomp explore --shard I/N`, `--merge`): which points a
//! shard evaluates, and the per-point results they leave for the merge
//! (docs/exploration.md, "Sweeps on many machines").
//!
//! A point's result is a file `OUT/points/KEY.json` ([`store`]), KEY a
//! SHA-256 of what the result depends on: the amrcomp executable itself (so
//! results of two different builds never mix), the evaluation set (every
//! trace's sensor description and length), the configuration (its
//! synthesis key and every field) and the flags that change the columns
//! (`--no-synth`, `--fmax`). A shard killed at any moment leaves whole
//! results or none, and a rerun of it (or of the whole sweep) evaluates only
//! the points whose file is missing.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use amrcomp_explore::cost::Cost;
use amrcomp_explore::store;
use amrcomp_explore::{Accuracy, EvalTrace};
use serde::{Deserialize, Serialize};

use crate::InputError;

/// Shard `index` of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: u32,
    pub count: u32,
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// `I/N` with 0 ≤ I < N.
    fn from_str(s: &str) -> Result<Shard, String> {
        let shape = || format!("`{s}`: expected I/N, shard I (from 0) of N, e.g. 0/4");
        let (i, n) = s.split_once('/').ok_or_else(shape)?;
        let (index, count): (u32, u32) =
            (i.trim().parse().map_err(|_| shape())?, n.trim().parse().map_err(|_| shape())?);
        if count == 0 || index >= count {
            return Err(format!("`{s}`: shard {index} of {count}: I must be in 0..N and N at least 1"));
        }
        Ok(Shard { index, count })
    }
}

/// The positions (into `keys`, the valid points' synthesis keys in sweep
/// order) that `shard` evaluates: the distinct configurations in order of
/// first appearance dealt round robin, every point of one configuration to
/// the same shard (so that no two shards synthesise the same key). The axes
/// vary in a fixed order, so dealing them out gives each shard a like mix of
/// narrow and wide points.
pub fn select(keys: &[String], shard: Shard) -> Vec<usize> {
    let mut order: BTreeMap<&str, usize> = BTreeMap::new();
    for k in keys {
        let n = order.len();
        order.entry(k.as_str()).or_insert(n);
    }
    (0..keys.len()).filter(|&i| order[keys[i].as_str()] % shard.count as usize == shard.index as usize).collect()
}

/// A point's result as a shard leaves it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PointResult {
    /// The sweep's fields of the point (a check against the merging sweep).
    pub fields: BTreeMap<String, u32>,
    pub config_hash: String,
    pub acc: Accuracy,
    pub cost: Option<Cost>,
    pub fmax_mhz: Option<f64>,
    pub sta_bound_mhz: Option<f64>,
    pub note: Option<String>,
    /// Seconds the point's accuracy took where it was evaluated.
    #[serde(default)]
    pub eval_secs: f64,
    /// Seconds its synthesis (or the cache's answer) took, when asked for.
    #[serde(default)]
    pub synth_secs: Option<f64>,
    /// Its counts came from the synthesis cache.
    #[serde(default)]
    pub synth_cached: bool,
}

/// What every point's key shares: the executable, the evaluation set and
/// the flags ([`store::fingerprint`]).
///
/// # Errors
/// The executable unreadable.
pub fn fingerprint(set: &[EvalTrace], no_synth: bool, fmax: bool) -> anyhow::Result<String> {
    store::fingerprint(
        "amrcomp explore point v1",
        &[serde_json::to_string(set)?.as_bytes(), &[u8::from(no_synth), u8::from(fmax)]],
    )
}

/// The folder of the per-point results below an output folder.
pub fn store(out: &Path) -> PathBuf {
    out.join("points")
}

/// The result stored under `key` in `dir`, if it is there and whole.
pub fn load(dir: &Path, key: &str) -> Option<PointResult> {
    store::load(dir, key)
}

/// Stores `r` under `key` in `dir`, atomically.
///
/// # Errors
/// The folder or the file not writable.
pub fn save(dir: &Path, key: &str, r: &PointResult) -> anyhow::Result<()> {
    store::save(dir, key, r)
}

/// Every point's result from the first of `dirs` (output folders of
/// shards) that holds it, in the order of `keys`; an [`InputError`] naming
/// the points no folder holds.
///
/// # Errors
/// Points missing.
pub fn gather(dirs: &[PathBuf], keys: &[String], numbers: &[usize]) -> anyhow::Result<Vec<PointResult>> {
    let stores: Vec<PathBuf> = dirs.iter().map(|d| store(d)).collect();
    let mut found = Vec::with_capacity(keys.len());
    let mut missing = Vec::new();
    for (k, n) in keys.iter().zip(numbers) {
        match stores.iter().find_map(|s| load(s, k)) {
            Some(r) => found.push(r),
            None => missing.push(n.to_string()),
        }
    }
    if !missing.is_empty() {
        let shown: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
        let more = if missing.len() > 10 { format!(" and {} more", missing.len() - 10) } else { String::new() };
        return Err(InputError(format!(
            "--merge: {} of {} points have no result in {} (points {}{more}): run their shards (again) first, with the same amrcomp executable, sweep and flags",
            missing.len(),
            keys.len(),
            shown.join(", "),
            missing[..missing.len().min(10)].join(", ")
        ))
        .into());
    }
    Ok(found)
}

/// What a shard did, left beside its points (`OUT/shards/I-of-N.json`)
/// for the merge's accounting.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ShardLog {
    pub index: u32,
    pub count: u32,
    /// The sweep's point numbers of the shard.
    pub points: Vec<usize>,
    /// Points evaluated by this run, and kept from an earlier one.
    pub evaluated: usize,
    pub kept: usize,
    /// Syntheses run, and counts found in the synthesis cache.
    pub synth_runs: usize,
    pub synth_cached: usize,
    pub wall_secs: f64,
    /// User and system time of the process and its children (Yosys,
    /// nextpnr).
    pub cpu_secs: f64,
}

/// The process's CPU seconds so far, its own and its waited-for children's.
pub fn cpu_secs() -> f64 {
    let secs = |who| {
        // SAFETY: getrusage writes the struct it is given and nothing else.
        let mut u: libc::rusage = unsafe { std::mem::zeroed() };
        if unsafe { libc::getrusage(who, &mut u) } != 0 {
            return 0.0;
        }
        let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
        tv(u.ru_utime) + tv(u.ru_stime)
    };
    secs(libc::RUSAGE_SELF) + secs(libc::RUSAGE_CHILDREN)
}

/// Keeps `log` in `out`'s `shards/`.
///
/// # Errors
/// The folder or the file not writable.
pub fn save_log(out: &Path, log: &ShardLog) -> anyhow::Result<()> {
    store::save(&out.join("shards"), &format!("{}-of-{}", log.index, log.count), log)
}

/// The merge's account of the shards in `dirs` and of the points:
/// markdown, also printed. `fields` and `results` are the sweep's valid
/// points in order.
pub fn accounting(dirs: &[PathBuf], numbers: &[usize], results: &[PointResult]) -> String {
    use std::fmt::Write as _;
    let mut logs: Vec<ShardLog> = dirs
        .iter()
        .filter_map(|d| std::fs::read_dir(d.join("shards")).ok())
        .flat_map(|rd| rd.flatten())
        .filter_map(|e| serde_json::from_str(&std::fs::read_to_string(e.path()).ok()?).ok())
        .collect();
    logs.sort_by_key(|l| (l.count, l.index));
    logs.dedup_by_key(|l| (l.count, l.index));
    let mut md = String::from("# Shards of the sweep\n\n");
    if logs.is_empty() {
        md.push_str("No shard logs in the merged folders (results written by unsharded runs).\n\n");
    } else {
        md.push_str("| shard | points | evaluated | kept | syntheses | synthesis cache hits | wall s | CPU s |\n|---|---|---|---|---|---|---|---|\n");
        for l in &logs {
            let _ = writeln!(
                md,
                "| {}/{} | {} | {} | {} | {} | {} | {:.1} | {:.1} |",
                l.index,
                l.count,
                l.points.len(),
                l.evaluated,
                l.kept,
                l.synth_runs,
                l.synth_cached,
                l.wall_secs,
                l.cpu_secs
            );
        }
        let cpu: f64 = logs.iter().map(|l| l.cpu_secs).sum();
        let wall = logs.iter().map(|l| l.wall_secs).fold(0.0, f64::max);
        let _ = writeln!(
            md,
            "\nTotal CPU time {cpu:.1} s; the longest shard {wall:.1} s of wall time (the sweep's wall time when every shard runs at once).\n"
        );
    }
    let eval = results.iter().map(|r| r.eval_secs).fold(0.0, |a, b| a + b);
    let synth = results.iter().filter(|r| !r.synth_cached).filter_map(|r| r.synth_secs).fold(0.0, |a, b| a + b);
    let hits = results.iter().filter(|r| r.synth_cached).count();
    let _ = writeln!(
        md,
        "Points: {} merged; accuracy {eval:.1} s in all, synthesis {synth:.1} s in all (points whose counts were synthesised), {hits} points' counts from the synthesis cache.\n",
        results.len()
    );
    let failed: Vec<String> = numbers
        .iter()
        .zip(results)
        .filter(|(_, r)| {
            let skipped = r.note.as_deref() == Some("skipped (--no-synth)");
            let clock = r.note.as_deref().is_some_and(|n| n.contains("fmax:") || n.contains("sta:"));
            (r.cost.is_none() && !skipped) || clock
        })
        .map(|(n, r)| format!("- point {n} {:?}: {}", r.fields, r.note.as_deref().unwrap_or("no counts")))
        .collect();
    if failed.is_empty() {
        md.push_str("No point failed.\n");
    } else {
        let _ = writeln!(md, "Points with a failed or missing column ({}):\n\n{}", failed.len(), failed.join("\n"));
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_split_the_configurations_and_keep_equal_ones_together() {
        let keys: Vec<String> = ["a", "b", "a", "c", "d", "b", "e"].iter().map(|s| s.to_string()).collect();
        let all: Vec<Vec<usize>> = (0..3).map(|i| select(&keys, Shard { index: i, count: 3 })).collect();
        assert_eq!(all, vec![vec![0, 2, 4], vec![1, 5, 6], vec![3]]);
        let one = select(&keys, Shard { index: 0, count: 1 });
        assert_eq!(one, (0..keys.len()).collect::<Vec<_>>());
    }

    #[test]
    fn shard_syntax() {
        assert_eq!("2/5".parse::<Shard>(), Ok(Shard { index: 2, count: 5 }));
        for bad in ["5/5", "0/0", "1", "a/2", "-1/2", "1/"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
