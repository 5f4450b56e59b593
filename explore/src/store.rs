//! Results kept on disk under a content key, for runs spread over many
//! processes or machines (the sharded sweep's points, the target search's
//! evaluations): a file `DIR/KEY.json`, KEY a SHA-256 of everything the
//! result depends on; written under a name of its own and renamed into
//! place, so that a reader sees a whole result or none, and a file that
//! does not parse counts as missing.

use std::path::{Path, PathBuf};

use amrcomp_model::fxp::PipelineConfig;
use anyhow::Context;
use serde::de::DeserializeOwned;
use serde::Serialize;
use sha2::{Digest, Sha256};

/// What the keys of one kind of result share: `tag` (the kind), the
/// running executable itself (results of two builds never mix), and
/// `inputs` (e.g. the evaluation set as JSON and the flags).
///
/// # Errors
/// The executable unreadable.
pub fn fingerprint(tag: &str, inputs: &[&[u8]]) -> anyhow::Result<String> {
    let exe = std::env::current_exe().context("locating the running executable")?;
    let mut h = Sha256::new();
    h.update(tag.as_bytes());
    h.update(b"\n");
    h.update(std::fs::read(&exe).with_context(|| format!("{}: cannot read", exe.display()))?);
    for i in inputs {
        h.update((i.len() as u64).to_le_bytes());
        h.update(i);
    }
    Ok(format!("{:x}", h.finalize()))
}

/// The key of `cfg`'s result under `fingerprint`: its synthesis key (the
/// generated header and every RTL source) and its whole configuration
/// (fields the header does not carry included).
///
/// # Errors
/// The RTL sources unreadable.
pub fn key(fingerprint: &str, cfg: &PipelineConfig) -> anyhow::Result<String> {
    let mut h = Sha256::new();
    h.update(fingerprint.as_bytes());
    h.update(crate::cost::key(cfg)?.as_bytes());
    h.update(serde_json::to_string(cfg)?.as_bytes());
    Ok(format!("{:x}", h.finalize())[..32].to_string())
}

/// A folder of results of one kind.
#[derive(Clone, Debug)]
pub struct Store {
    pub dir: PathBuf,
    pub fingerprint: String,
}

impl Store {
    /// The result under `key`, if it is there and whole.
    pub fn load<T: DeserializeOwned>(&self, key: &str) -> Option<T> {
        load(&self.dir, key)
    }

    /// Keeps `value` under `key`.
    ///
    /// # Errors
    /// The folder or the file not writable.
    pub fn save<T: Serialize>(&self, key: &str, value: &T) -> anyhow::Result<()> {
        save(&self.dir, key, value)
    }
}

/// The result under `key` in `dir`, if it is there and whole.
pub fn load<T: DeserializeOwned>(dir: &Path, key: &str) -> Option<T> {
    serde_json::from_str(&std::fs::read_to_string(dir.join(format!("{key}.json"))).ok()?).ok()
}

/// Keeps `value` under `key` in `dir`, atomically.
///
/// # Errors
/// The folder or the file not writable.
pub fn save<T: Serialize>(dir: &Path, key: &str, value: &T) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    crate::cost::write_atomic(&dir.join(format!("{key}.json")), serde_json::to_string(value)?.as_bytes())
}
