//! Standard output as a pipe whose reader has gone (`amrcomp … | head`):
//! every command stops quietly with exit code 141, as a tool ended by
//! SIGPIPE does, and never panics (`print!` did: `amrcomp config | head`).

use std::os::fd::{FromRawFd, OwnedFd};
use std::process::{Command, Stdio};

/// Runs `amrcomp args` with standard output a pipe whose reading end is
/// closed before the command starts, so its first write fails
/// deterministically; returns the exit code and standard error.
fn closed_stdout(args: &[&str]) -> (Option<i32>, String) {
    // libc's pipe (std::io::pipe is newer than the crate's rust-version).
    let mut fds = [0 as libc::c_int; 2];
    // SAFETY: pipe writes two new descriptors into fds; each is owned once.
    assert_eq!(unsafe { libc::pipe(fds.as_mut_ptr()) }, 0, "a pipe");
    let (reader, writer) = unsafe { (OwnedFd::from_raw_fd(fds[0]), OwnedFd::from_raw_fd(fds[1])) };
    drop(reader);
    let out = Command::new(env!("CARGO_BIN_EXE_amrcomp"))
        .args(args)
        .stdout(Stdio::from(writer))
        .stderr(Stdio::piped())
        .output()
        .expect("amrcomp runs");
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn a_closed_pipe_ends_every_command_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("t.csv");
    let t = trace.to_str().unwrap();
    let st = Command::new(env!("CARGO_BIN_EXE_amrcomp"))
        .args(["simulate", "--paper-case", "5", "--speed-hz", "200", "--duration-s", "0.3", "--out", t])
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let vectors = dir.path().join("v");
    let v = vectors.to_str().unwrap();
    let gd = Command::new(env!("CARGO_BIN_EXE_amrcomp")).args(["golden", "--input", t, "--out", v]).output().unwrap();
    assert!(gd.status.success(), "{}", String::from_utf8_lossy(&gd.stderr));
    let cases: [&[&str]; 7] = [
        &["config"],
        &["hdl-params"],
        &["simulate", "--paper-case", "5", "--out", "-"],
        &["run", "--input", t, "--out", "-"],
        &["run", "--input", t],
        &["run", "--input", t, "--json"],
        &["golden", "--verify", v],
    ];
    for args in cases {
        let (code, err) = closed_stdout(args);
        assert_eq!(code, Some(141), "amrcomp {}: exit {code:?}, stderr: {err}", args.join(" "));
        assert!(err.is_empty(), "amrcomp {}: stderr: {err}", args.join(" "));
    }
}
