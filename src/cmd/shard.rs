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
