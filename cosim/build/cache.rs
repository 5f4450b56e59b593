//! A content-addressed cache of the build's static libraries (a Verilated
//! configuration, a block variant, Verilator's runtime), shared by every
//! cargo profile of one target folder: `cargo clippy`, `cargo test` and
//! `cargo bench` each run this build script in their own `OUT_DIR`, and
//! without the cache each Verilated and compiled the whole RTL again.
//!
//! A library's key is the SHA-256 of everything it is built from: its name,
//! the files and texts the caller lists (RTL sources, the generated header,
//! the shim, the flags), `verilator --version`, and the compiler's target and
//! environment (`TARGET`, `CXX`, `CXXFLAGS`). The profile's debug-info flag
//! is not part of it: a library built with `-g` links the same code into a
//! build without. The cache lives in `<target>/cosim-cache/<key>/` (or
//! `$AMRCOMP_COSIM_CACHE`); entries are written to a temporary name and
//! renamed, so concurrent builds never see half a library.

use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// A library to link: its name, cache key, and how to build it on a miss.
struct Job<'a> {
    lib: String,
    key: String,
    build: Box<dyn FnOnce() + Send + 'a>,
}

pub struct Cache<'a> {
    dir: PathBuf,
    tool: String,
    jobs: Vec<Job<'a>>,
}

impl<'a> Cache<'a> {
    /// The cache beside `out` (`<target>/<profile>/build/<pkg>/out`).
    pub fn new(out: &Path, verilator_version: &str) -> Cache<'a> {
        let dir = match std::env::var_os("AMRCOMP_COSIM_CACHE") {
            Some(d) => PathBuf::from(d),
            None => out.ancestors().nth(4).unwrap_or(out).join("cosim-cache"),
        };
        println!("cargo:rerun-if-env-changed=AMRCOMP_COSIM_CACHE");
        let env: Vec<String> = ["TARGET", "CXX", "CXXFLAGS"]
            .iter()
            .map(|k| format!("{k}={}", std::env::var(k).unwrap_or_default()))
            .collect();
        Cache { dir, tool: format!("{verilator_version}\n{}", env.join("\n")), jobs: Vec::new() }
    }

    /// Adds the static library `lib`, built from `inputs`, to link: from
    /// the cache, or by `build` (which compiles `out/lib<lib>.a` with the
    /// `cc` crate, `cargo_metadata(false)`), then stored. Nothing is built
    /// before [`Cache::finish`].
    pub fn link(&mut self, lib: &str, inputs: &[&[u8]], build: impl FnOnce() + Send + 'a) {
        let mut h = Sha256::new();
        h.update(lib.as_bytes());
        h.update(self.tool.as_bytes());
        for i in inputs {
            h.update((i.len() as u64).to_le_bytes());
            h.update(i);
        }
        let key: String = h.finalize().iter().take(16).map(|b| format!("{b:02x}")).collect();
        self.jobs.push(Job { lib: lib.to_string(), key, build: Box::new(build) });
    }

    /// Builds the libraries the cache lacks on `NUM_JOBS` threads (cargo's
    /// `-j`; each Verilator run and compile is one process at a time, so
    /// two libraries at once use both cores of a 2-core machine), then
    /// prints every library's link lines in the order they were added.
    pub fn finish(self, out: &Path) {
        let threads = std::env::var("NUM_JOBS").ok().and_then(|n| n.parse().ok()).unwrap_or(1usize).max(1);
        let mut lines = Vec::new();
        let mut todo = Vec::new();
        for j in self.jobs {
            let file = format!("lib{}.a", j.lib);
            let entry = self.dir.join(&j.key);
            if entry.join(&file).is_file() {
                // A library of the same name left in OUT_DIR by an earlier
                // build would be found first on the search path.
                let _ = std::fs::remove_file(out.join(&file));
                lines.push((j.lib, entry));
            } else {
                lines.push((j.lib.clone(), out.to_path_buf()));
                todo.push((file, entry, j.build));
            }
        }
        let queue = std::sync::Mutex::new(todo.into_iter());
        std::thread::scope(|s| {
            for _ in 0..threads {
                s.spawn(|| loop {
                    let next = queue.lock().unwrap_or_else(|e| e.into_inner()).next();
                    let Some((file, entry, build)) = next else { break };
                    build();
                    // A cache that cannot be written costs speed, not correctness.
                    if std::fs::create_dir_all(&entry).is_ok() {
                        let tmp = entry.join(format!("{file}.{}.tmp", std::process::id()));
                        if std::fs::copy(out.join(&file), &tmp).is_ok()
                            && std::fs::rename(&tmp, entry.join(&file)).is_err()
                        {
                            let _ = std::fs::remove_file(&tmp);
                        }
                    }
                });
            }
        });
        for (lib, dir) in lines {
            println!("cargo:rustc-link-search=native={}", dir.display());
            println!("cargo:rustc-link-lib=static={lib}");
        }
    }
}

/// The contents of `files`, in order, for a key.
pub fn read_all(files: &[PathBuf]) -> Vec<u8> {
    let mut v = Vec::new();
    for f in files {
        v.extend_from_slice(f.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default().as_bytes());
        v.extend(std::fs::read(f).unwrap_or_else(|e| super::fail(&format!("{}: {e}", f.display()))));
    }
    v
}
