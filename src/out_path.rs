//! Output paths that never destroy data (docs/io.md, "Outputs").
//!
//! [`Output::create`] decides, before anything is computed, how a path is
//! written:
//! - `-`: standard output, directly;
//! - a FIFO or a character device (`/dev/null`, a terminal, `>(cmd)`):
//!   opened and written directly, never replaced;
//! - a regular file, or nothing yet: a temporary file in the target's own
//!   folder, renamed over the target by [`Output::commit`], so the target is
//!   either the old file or the whole new one; an existing file's permission
//!   bits (and, where allowed, owner) are kept; a file with more than one
//!   hard link is copied into in place after the temporary is complete, so
//!   that the links keep pointing at the new content;
//! - a symlink: followed to its final target, which is written as above; the
//!   link stays.
//!
//! An output that is the same file (device and inode) as one of the inputs
//! is refused with an [`InputError`] (exit 2) before anything is opened.
//! The temporary is removed when the [`Output`] is dropped without a commit
//! (an error anywhere), and on SIGINT or SIGTERM by a signal handler that
//! unlinks every live temporary and then dies of the same signal.

use std::ffi::CString;
use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::os::unix::ffi::OsStrExt;
use std::os::unix::fs::{FileTypeExt, MetadataExt, OpenOptionsExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicPtr, AtomicU32, Ordering};
use std::sync::Once;

use crate::InputError;

/// Buffer of every output writer, bytes.
const BUF_BYTES: usize = 1 << 16;

/// Symlinks followed before giving up (the kernel's own limit is 40).
const MAX_LINKS: usize = 40;

/// How an [`Output`] reaches its target.
enum Sink {
    /// Standard output.
    Stdout(BufWriter<io::Stdout>),
    /// A FIFO or character device, opened for writing.
    Direct(BufWriter<File>),
    /// A temporary file, renamed (or copied) over `target` at the commit.
    Replace { w: BufWriter<File>, tmp: PathBuf, target: PathBuf, old: Option<Box<std::fs::Metadata>>, slot: usize },
}

/// One output being written: a [`Write`] that reaches its target only at
/// [`Output::commit`] (for a regular file) or as it goes (stdout, FIFO,
/// character device).
pub struct Output {
    sink: Option<Sink>,
    shown: String,
}

/// Device and inode of an existing path, following symlinks.
fn id_of(path: &Path) -> Option<(u64, u64)> {
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

/// Device and inode of standard input, when it is a file (not a pipe or terminal).
fn stdin_id() -> Option<(u64, u64)> {
    // The file descriptor is borrowed, never closed: `ManuallyDrop` keeps
    // the `File` from closing descriptor 0.
    use std::os::fd::FromRawFd;
    // SAFETY: descriptor 0 is open for the life of the process or fstat
    // fails; the File is never dropped.
    let f = std::mem::ManuallyDrop::new(unsafe { File::from_raw_fd(0) });
    let m = f.metadata().ok()?;
    m.file_type().is_file().then(|| (m.dev(), m.ino()))
}

/// Refuses `out` when it is the same file as any of `inputs` (`-` meaning
/// standard input).
///
/// # Errors
/// [`InputError`] naming both paths.
pub fn check_not_input(out: &Path, inputs: &[&Path]) -> Result<(), InputError> {
    if out.as_os_str() == "-" {
        return Ok(());
    }
    let Some(o) = id_of(out) else { return Ok(()) };
    for &i in inputs {
        let id = if i.as_os_str() == "-" { stdin_id() } else { id_of(i) };
        if id == Some(o) {
            return Err(InputError(format!(
                "{}: the output is the same file as the input {} (same device and inode): refused, nothing written",
                out.display(),
                i.display()
            )));
        }
    }
    Ok(())
}

/// The final target of `path` after following every symlink (the target
/// need not exist).
fn resolve(path: &Path) -> io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let l = std::fs::read_link(&p)?;
                p = if l.is_absolute() { l } else { p.parent().unwrap_or(Path::new("")).join(l) };
            }
            _ => return Ok(p),
        }
    }
    Err(io::Error::other(format!("more than {MAX_LINKS} levels of symlinks")))
}

impl Output {
    /// Opens `path` for writing (see the module doc), after refusing it if
    /// it is one of `inputs`.
    ///
    /// # Errors
    /// [`InputError`] for an output that is an input, a folder, a block
    /// device or a socket; an I/O error (with the path) when the temporary
    /// or the node cannot be opened.
    pub fn create(path: &Path, inputs: &[&Path]) -> anyhow::Result<Output> {
        check_not_input(path, inputs)?;
        let shown = path.display().to_string();
        if path.as_os_str() == "-" {
            return Ok(Output { sink: Some(Sink::Stdout(BufWriter::with_capacity(BUF_BYTES, io::stdout()))), shown });
        }
        let target = resolve(path).map_err(|e| anyhow::anyhow!("{shown}: cannot follow the link: {e}"))?;
        let old = std::fs::metadata(&target).ok().map(Box::new);
        if let Some(m) = &old {
            let ft = m.file_type();
            if ft.is_fifo() || ft.is_char_device() {
                let f = OpenOptions::new()
                    .write(true)
                    .open(&target)
                    .map_err(|e| anyhow::anyhow!("{shown}: cannot open for writing: {e}"))?;
                return Ok(Output { sink: Some(Sink::Direct(BufWriter::with_capacity(BUF_BYTES, f))), shown });
            }
            if !ft.is_file() {
                let what = if ft.is_dir() {
                    "a folder"
                } else if ft.is_block_device() {
                    "a block device"
                } else {
                    "not a regular file, FIFO or character device"
                };
                return Err(InputError(format!("{shown}: is {what}: refused as an output")).into());
            }
        }
        let dir = target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
        let (file, tmp) = create_temporary(dir, &name)
            .map_err(|e| anyhow::Error::new(e).context(format!("{shown}: cannot write")))?;
        let slot = register_temporary(&tmp);
        Ok(Output {
            sink: Some(Sink::Replace { w: BufWriter::with_capacity(BUF_BYTES, file), tmp, target, old, slot }),
            shown,
        })
    }

    /// The path as the user gave it, for messages.
    pub fn shown(&self) -> &str {
        &self.shown
    }

    /// Whether the output is a regular file (written through a temporary),
    /// whose first bytes [`Output::rewrite_start`] can rewrite; not so for
    /// standard output, a FIFO or a device.
    pub fn can_rewrite_start(&self) -> bool {
        matches!(self.sink, Some(Sink::Replace { .. }))
    }

    /// Overwrites the first `bytes.len()` bytes written so far (a header
    /// whose counts are known only at the end), before the commit.
    ///
    /// # Errors
    /// I/O errors; `Unsupported` when [`Output::can_rewrite_start`] is false.
    pub fn rewrite_start(&mut self, bytes: &[u8]) -> io::Result<()> {
        use std::os::unix::fs::FileExt;
        match self.sink.as_mut().expect("not committed") {
            Sink::Replace { w, .. } => {
                w.flush()?;
                w.get_ref().write_all_at(bytes, 0)
            }
            _ => Err(io::Error::new(io::ErrorKind::Unsupported, "not a regular file: its start cannot be rewritten")),
        }
    }

    /// Flushes and, for a regular file, syncs the temporary and puts it in
    /// place of the target (mode and owner of the old file kept).
    ///
    /// # Errors
    /// I/O errors, with the path; the target is then left as it was.
    pub fn commit(mut self) -> anyhow::Result<()> {
        let sink = self.sink.take().expect("an Output is committed once");
        let shown = self.shown.clone();
        let res = match sink {
            Sink::Stdout(mut w) => w.flush(),
            Sink::Direct(mut w) => w.flush(),
            Sink::Replace { w, tmp, target, old, slot } => {
                let r = finish_replace(w, &tmp, &target, old.as_deref());
                if r.is_err() {
                    let _ = std::fs::remove_file(&tmp);
                }
                unregister_temporary(slot);
                r
            }
        };
        res.map_err(|e| anyhow::Error::new(e).context(format!("{shown}: cannot write")))
    }
}

/// Syncs the temporary, gives it the old file's mode and owner, and puts it
/// in place: by rename, or for a file with other hard links by copying it
/// into the old file.
fn finish_replace(w: BufWriter<File>, tmp: &Path, target: &Path, old: Option<&std::fs::Metadata>) -> io::Result<()> {
    let f = w.into_inner().map_err(|e| e.into_error())?;
    f.sync_all()?;
    if let Some(m) = old {
        if m.nlink() > 1 {
            // Keep the hard links: the old inode gets the new bytes. The
            // temporary is complete and synced before the old file is
            // truncated.
            drop(f);
            let mut src = File::open(tmp)?;
            let mut dst = OpenOptions::new().write(true).truncate(true).open(target)?;
            io::copy(&mut src, &mut dst)?;
            dst.sync_all()?;
            std::fs::remove_file(tmp)?;
            return Ok(());
        }
        // Only root (or the owner, for the group) may change these; a
        // refusal leaves the temporary owned by whoever runs the command.
        // Before the mode, since a change of owner clears set-id bits.
        let _ = std::os::unix::fs::fchown(&f, Some(m.uid()), Some(m.gid()));
        f.set_permissions(std::fs::Permissions::from_mode(m.mode() & 0o7777))?;
    }
    drop(f);
    std::fs::rename(tmp, target)
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self.sink.as_mut().expect("not committed") {
            Sink::Stdout(w) => w.write(buf),
            Sink::Direct(w) => w.write(buf),
            Sink::Replace { w, .. } => w.write(buf),
        }
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        match self.sink.as_mut().expect("not committed") {
            Sink::Stdout(w) => w.write_all(buf),
            Sink::Direct(w) => w.write_all(buf),
            Sink::Replace { w, .. } => w.write_all(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        // The temporary is flushed at the commit; flushing earlier would
        // only cost time.
        match self.sink.as_mut().expect("not committed") {
            Sink::Stdout(w) => w.flush(),
            Sink::Direct(w) => w.flush(),
            Sink::Replace { .. } => Ok(()),
        }
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        if let Some(Sink::Replace { tmp, slot, .. }) = self.sink.take() {
            let _ = std::fs::remove_file(&tmp);
            unregister_temporary(slot);
        }
    }
}

/// Creates `dir/.NAME.PID.K.tmp`, new (never an existing file), with mode
/// 0666 less the umask, as `File::create` would give the target.
fn create_temporary(dir: &Path, name: &str) -> io::Result<(File, PathBuf)> {
    static COUNTER: AtomicU32 = AtomicU32::new(0);
    loop {
        let k = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{name}.{}.{k}.tmp", std::process::id()));
        match OpenOptions::new().write(true).create_new(true).mode(0o666).open(&tmp) {
            Ok(f) => return Ok((f, tmp)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
}

/// Live temporaries, for the signal handler: C strings that are never freed
/// (a handler on another thread may be reading one while it is
/// unregistered; a few bytes per output file is the price).
const SLOTS: usize = 32;
static TEMPORARIES: [AtomicPtr<libc::c_char>; SLOTS] = [const { AtomicPtr::new(std::ptr::null_mut()) }; SLOTS];
/// Slot number meaning "not registered" (all slots busy).
const NO_SLOT: usize = usize::MAX;

/// Records `tmp` for the signal handler (installed at the first call).
/// Returns its slot, or [`NO_SLOT`] when more than [`SLOTS`] temporaries
/// are open at once (then only the drop removes it).
fn register_temporary(tmp: &Path) -> usize {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(install_handlers);
    let Ok(c) = CString::new(tmp.as_os_str().as_bytes()) else { return NO_SLOT };
    let p = c.into_raw();
    for (i, s) in TEMPORARIES.iter().enumerate() {
        if s.compare_exchange(std::ptr::null_mut(), p, Ordering::SeqCst, Ordering::SeqCst).is_ok() {
            return i;
        }
    }
    NO_SLOT
}

fn unregister_temporary(slot: usize) {
    if slot < SLOTS {
        TEMPORARIES[slot].store(std::ptr::null_mut(), Ordering::SeqCst);
    }
}

/// SIGINT/SIGTERM: unlink every live temporary (unlink is
/// async-signal-safe), then die of the signal with its default action.
extern "C" fn on_signal(sig: libc::c_int) {
    for s in &TEMPORARIES {
        let p = s.load(Ordering::SeqCst);
        if !p.is_null() {
            // SAFETY: registered pointers are valid C strings, never freed.
            unsafe { libc::unlink(p) };
        }
    }
    // SAFETY: resetting to the default action and re-raising are
    // async-signal-safe.
    unsafe {
        libc::signal(sig, libc::SIG_DFL);
        libc::raise(sig);
    }
}

fn install_handlers() {
    for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
        // SAFETY: a plain sigaction with a handler that only calls
        // async-signal-safe functions.
        unsafe {
            let mut sa: libc::sigaction = std::mem::zeroed();
            sa.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as usize;
            libc::sigemptyset(&mut sa.sa_mask);
            libc::sigaction(sig, &sa, std::ptr::null_mut());
        }
    }
}

/// Writes one whole output produced by `fill` (see [`Output`]).
///
/// # Errors
/// As [`Output::create`] and [`Output::commit`], and `fill`'s errors with the path.
pub fn write_with(
    path: &Path,
    inputs: &[&Path],
    fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> anyhow::Result<()> {
    let mut o = Output::create(path, inputs)?;
    fill(&mut o).map_err(|e| anyhow::Error::new(e).context(format!("{}: cannot write", o.shown())))?;
    o.commit()
}
