//! Helpers the command-line tests share: run the binary, read its
//! standard error, write an input file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the release-built `amrcomp` with `args`.
pub fn amrcomp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_amrcomp")).args(args).output().expect("run amrcomp")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Asserts that `o` is a refusal (exit 2, no panic) whose standard error
/// holds every one of `words`. Not every test file refuses input.
#[allow(dead_code)]
pub fn refused(o: &Output, words: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    for w in words {
        assert!(e.contains(w), "`{w}` missing in: {e}");
    }
    assert!(!e.contains("panicked"), "{e}");
}
