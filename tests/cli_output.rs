//! Output paths (docs/io.md): nothing is lost at the output path. Every
//! node is created by the test under its own temporary folder; the only
//! system node touched is `/dev/null`, written through `--out /dev/null`.

use std::ffi::CString;
use std::os::unix::ffi::OsStrExt;
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_amrcomp"))
}

fn amrcomp(args: &[&str]) -> Output {
    bin().args(args).output().expect("run amrcomp")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A short simulated trace (paper case 1 at 2 kHz, 1 MHz: 5 000 samples).
fn trace(dir: &Path) -> PathBuf {
    let p = dir.join("in.csv");
    let o = amrcomp(&["simulate", "--paper-case", "1", "--speed-hz", "2000", "--duration-s", "0.005", "--out", s(&p)]);
    assert!(o.status.success(), "{}", stderr(&o));
    p
}

/// The per-sample CSV of `run` on `input`, written to a fresh regular file.
fn reference_out(dir: &Path, input: &Path) -> Vec<u8> {
    let p = dir.join("reference-out.csv");
    let o = amrcomp(&["run", "--input", s(input), "--out", s(&p)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let b = std::fs::read(&p).unwrap();
    std::fs::remove_file(&p).unwrap();
    b
}

/// Names in `dir` that look like our temporaries.
fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

fn refused_as_input(o: &Output) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("same file as the input"), "{e}");
}

#[test]
fn output_that_is_the_input_is_refused_through_any_path() {
    let dir = tempfile::tempdir().unwrap();
    let input = trace(dir.path());
    let before = std::fs::read(&input).unwrap();
    // The same path, another spelling, a symlink and a hard link.
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    let spelled = sub.join("..").join("in.csv");
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink(&input, &link).unwrap();
    let hard = dir.path().join("hard.csv");
    std::fs::hard_link(&input, &hard).unwrap();
    for out in [&input, &spelled, &link, &hard] {
        for engine in ["float", "fixed"] {
            refused_as_input(&amrcomp(&["run", "--input", s(&input), "--engine", engine, "--out", s(out)]));
        }
    }
    // Standard input that is the output file.
    let o = bin()
        .args(["run", "--input", "-", "--out", s(&hard)])
        .stdin(std::fs::File::open(&input).unwrap())
        .output()
        .unwrap();
    refused_as_input(&o);
    // A config file as the output.
    let cfg = dir.path().join("cal.toml");
    std::fs::write(&cfg, "").unwrap();
    refused_as_input(&amrcomp(&["run", "--input", s(&input), "--config", s(&cfg), "--out", s(&cfg)]));
    assert_eq!(std::fs::read_to_string(&cfg).unwrap(), "");
    // A vector file that is the trace.
    let vec = dir.path().join("vec");
    std::fs::create_dir(&vec).unwrap();
    std::fs::hard_link(&input, vec.join("expected.hex")).unwrap();
    refused_as_input(&amrcomp(&["golden", "--input", s(&input), "--out", s(&vec)]));
    // The sensor description as simulate's output.
    let sensor = dir.path().join("sensor.toml");
    std::fs::copy(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/sensor.toml"), &sensor).unwrap();
    let sbefore = std::fs::read(&sensor).unwrap();
    refused_as_input(&amrcomp(&["simulate", "--sensor", s(&sensor), "--out", s(&sensor)]));
    assert_eq!(std::fs::read(&sensor).unwrap(), sbefore);
    assert_eq!(std::fs::read(&input).unwrap(), before, "the input changed");
    assert!(temporaries(dir.path()).is_empty());
}

#[test]
fn regular_file_is_replaced_keeping_its_mode() {
    let dir = tempfile::tempdir().unwrap();
    let input = trace(dir.path());
    let want = reference_out(dir.path(), &input);
    let out = dir.path().join("out.csv");
    std::fs::write(&out, "old\n").unwrap();
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o640)).unwrap();
    let o = amrcomp(&["run", "--input", s(&input), "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(&out).unwrap(), want);
    assert_eq!(std::fs::metadata(&out).unwrap().permissions().mode() & 0o7777, 0o640);
    assert!(temporaries(dir.path()).is_empty());
}

#[test]
fn hard_links_keep_pointing_at_the_new_content() {
    let dir = tempfile::tempdir().unwrap();
    let input = trace(dir.path());
    let want = reference_out(dir.path(), &input);
    let out = dir.path().join("out.csv");
    std::fs::write(&out, "old\n").unwrap();
    let other = dir.path().join("other-name.csv");
    std::fs::hard_link(&out, &other).unwrap();
    let ino = std::fs::metadata(&out).unwrap().ino();
    let o = amrcomp(&["run", "--input", s(&input), "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(&other).unwrap(), want, "the other link still has the old content");
    assert_eq!(std::fs::metadata(&out).unwrap().ino(), ino);
    assert!(temporaries(dir.path()).is_empty());
}

#[test]
fn symlink_is_followed_and_kept() {
    let dir = tempfile::tempdir().unwrap();
    let input = trace(dir.path());
    let want = reference_out(dir.path(), &input);
    let real = dir.path().join("sub");
    std::fs::create_dir(&real).unwrap();
    let target = real.join("target.csv");
    std::fs::write(&target, "old\n").unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink("sub/target.csv", &link).unwrap();
    // A chain: link2 → link.csv → sub/target.csv.
    let link2 = dir.path().join("link2.csv");
    std::os::unix::fs::symlink("link.csv", &link2).unwrap();
    let o = amrcomp(&["run", "--input", s(&input), "--out", s(&link2)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert!(std::fs::symlink_metadata(&link2).unwrap().file_type().is_symlink());
    assert_eq!(std::fs::read(&target).unwrap(), want);
    // A dangling link: the target is created.
    std::fs::remove_file(&target).unwrap();
    let o = amrcomp(&["run", "--input", s(&input), "--out", s(&link)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(std::fs::read(&target).unwrap(), want);
    assert!(temporaries(dir.path()).is_empty() && temporaries(&real).is_empty());
}

fn mkfifo(p: &Path) {
    let c = CString::new(p.as_os_str().as_bytes()).unwrap();
    // SAFETY: a valid C string; mkfifo only creates the node.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0, "mkfifo {}", p.display());
}

#[test]
fn fifo_is_written_directly_and_stays_a_fifo() {
    let dir = tempfile::tempdir().unwrap();
    let input = trace(dir.path());
    let want = reference_out(dir.path(), &input);
    let fifo = dir.path().join("pipe");
    mkfifo(&fifo);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let o = amrcomp(&["run", "--input", s(&input), "--out", s(&fifo)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(reader.join().unwrap(), want);
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    // A simulated trace to a FIFO.
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let o =
        amrcomp(&["simulate", "--paper-case", "1", "--speed-hz", "2000", "--duration-s", "0.005", "--out", s(&fifo)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(reader.join().unwrap(), std::fs::read(&input).unwrap());
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    assert!(temporaries(dir.path()).is_empty());
}

#[test]
fn dev_null_stays_a_character_device() {
    let dir = tempfile::tempdir().unwrap();
    let input = trace(dir.path());
    let o = amrcomp(&["run", "--input", s(&input), "--out", "/dev/null"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m = std::fs::symlink_metadata("/dev/null").unwrap();
    assert!(m.file_type().is_char_device(), "/dev/null is no longer a character device");
    assert!(temporaries(Path::new("/dev")).is_empty());
}

#[test]
fn dash_is_standard_input_and_output() {
    let dir = tempfile::tempdir().unwrap();
    let input = trace(dir.path());
    let want = reference_out(dir.path(), &input);
    let summary = amrcomp(&["run", "--input", s(&input)]);
    // The per-sample CSV on stdout, the summary then on stderr.
    let o =
        bin().args(["run", "--input", "-", "--out", "-"]).stdin(std::fs::File::open(&input).unwrap()).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(o.stdout, want);
    assert_eq!(o.stderr, summary.stdout);
    // simulate to stdout is the same trace as to a file.
    let o = amrcomp(&["simulate", "--paper-case", "1", "--speed-hz", "2000", "--duration-s", "0.005", "--out", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(o.stdout, std::fs::read(&input).unwrap());
    // golden from stdin gives the vectors it gives from the file.
    let (a, b) = (dir.path().join("va"), dir.path().join("vb"));
    assert!(amrcomp(&["golden", "--input", s(&input), "--out", s(&a)]).status.success());
    let o = bin()
        .args(["golden", "--input", "-", "--out", s(&b)])
        .stdin(std::fs::File::open(&input).unwrap())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["stimulus.hex", "expected.hex", "factors.hex", "manifest.json"] {
        assert_eq!(std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap(), "{f}");
    }
}

#[test]
fn failed_run_leaves_no_temporary_and_the_old_file() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("bad.csv");
    // The bad line comes after many good ones, once the output is open.
    let mut text = String::from("vout1,vout2\n");
    for _ in 0..10_000 {
        text.push_str("0.01,0.02\n");
    }
    text.push_str("0.01,abc\n");
    std::fs::write(&input, text).unwrap();
    let out = dir.path().join("out.csv");
    std::fs::write(&out, "precious\n").unwrap();
    for engine in ["float", "fixed"] {
        let o = amrcomp(&["run", "--input", s(&input), "--engine", engine, "--out", s(&out)]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious\n");
        assert!(temporaries(dir.path()).is_empty(), "{:?}", temporaries(dir.path()));
    }
    let vec = dir.path().join("vec");
    let o = amrcomp(&["golden", "--input", s(&input), "--out", s(&vec)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(temporaries(&vec).is_empty(), "{:?}", temporaries(&vec));
}

#[test]
fn sigterm_and_sigint_remove_the_temporary() {
    for sig in [libc::SIGTERM, libc::SIGINT] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("big.csv");
        std::fs::write(&out, "precious\n").unwrap();
        // 100 M samples: far longer than the test waits.
        let mut child = bin()
            .args(["simulate", "--paper-case", "1", "--speed-hz", "2000", "--duration-s", "100", "--out", s(&out)])
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let t0 = Instant::now();
        while temporaries(dir.path()).is_empty() {
            assert!(t0.elapsed() < Duration::from_secs(30), "no temporary appeared");
            std::thread::sleep(Duration::from_millis(20));
        }
        // Let it write a little.
        std::thread::sleep(Duration::from_millis(200));
        // SAFETY: signalling our own child.
        assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, sig) }, 0);
        let status = child.wait().unwrap();
        assert!(!status.success());
        assert_eq!(temporaries(dir.path()), Vec::<String>::new(), "signal {sig} left the temporary");
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious\n");
    }
}

#[test]
fn folder_and_block_like_nodes_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let input = trace(dir.path());
    let o = amrcomp(&["run", "--input", s(&input), "--out", s(dir.path())]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is a folder"), "{}", stderr(&o));
    let o = amrcomp(&["golden", "--input", s(&input), "--out", "-"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn progress_off_a_terminal_is_plain_lines_on_stderr() {
    // 300 000 samples, a line at every check (each 65 536 samples) with a
    // zero interval; stderr is a pipe here, not a terminal.
    let o = bin()
        .args(["simulate", "--paper-case", "1", "--speed-hz", "2000", "--duration-s", "0.3", "--out", "-"])
        .env("AMRCOMP_PROGRESS_PERIOD_S", "0")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    let lines: Vec<&str> = e.lines().filter(|l| l.starts_with("amrcomp: simulate: ")).collect();
    assert_eq!(lines.len(), 4, "{e}");
    assert!(lines[0].contains("65536 of 300000 samples"), "{e}");
    assert!(!e.contains('\r') && !e.contains('\u{1b}'), "terminal control characters off a terminal: {e:?}");
    // Nothing of it on stdout: the trace is intact.
    let out = String::from_utf8(o.stdout).unwrap();
    assert_eq!(out.lines().count(), 300_001);
    assert!(!out.contains("amrcomp"));
    // The default interval (5 s) prints nothing for a short run.
    let o = amrcomp(&["simulate", "--paper-case", "1", "--speed-hz", "2000", "--duration-s", "0.3", "--out", "-"]);
    assert!(!stderr(&o).contains("amrcomp: simulate:"), "{}", stderr(&o));
}
