//! Whether an output fits the file system it is written to, checked before
//! anything is computed where the size is cheap to know: `simulate` knows
//! its sample count in advance, so a `.npy` trace's size is exact (header
//! plus 56 bytes a sample) and a CSV trace's has an exact lower bound (the
//! shortest line is seven one-digit fields, six commas and a newline: 14
//! bytes). An output that cannot fit is refused (exit 2) naming the path,
//! the bytes it needs and the bytes free; one that may fit is written, and
//! a disk that fills up anyway fails the write (the temporary is removed).
//! Standard output, FIFOs and devices are not checked.

use std::ffi::CString;
use std::os::unix::ffi::OsStrExt;
use std::path::Path;

use crate::InputError;

/// Bytes free to an unprivileged writer on the file system that would hold
/// `path` (a regular file or a new one); `None` for `-`, a FIFO, a device,
/// or a file system that cannot be asked.
pub fn free_bytes(path: &Path) -> Option<u64> {
    if path.as_os_str() == "-" {
        return None;
    }
    let dir = match std::fs::metadata(path) {
        Ok(m) if !m.is_file() => return None,
        // An existing file (through any symlinks): its own folder.
        Ok(_) => std::fs::canonicalize(path).ok()?.parent()?.to_path_buf(),
        Err(_) => match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => Path::new(".").to_path_buf(),
        },
    };
    let c = CString::new(dir.as_os_str().as_bytes()).ok()?;
    let mut st: libc::statvfs = unsafe { std::mem::zeroed() };
    // SAFETY: `c` is a valid C string and `st` a writable statvfs.
    if unsafe { libc::statvfs(c.as_ptr(), &mut st) } != 0 {
        return None;
    }
    Some((st.f_bavail as u64).saturating_mul(st.f_frsize as u64))
}

/// Refuses `path` when `needed` bytes (at least) cannot fit in `free`.
///
/// # Errors
/// [`InputError`] naming the path, what it holds and both sizes.
pub fn check(path: &Path, needed: u64, free: Option<u64>, what: &str) -> Result<(), InputError> {
    match free {
        Some(f) if needed > f => Err(InputError(format!(
            "{}: {what} needs at least {needed} bytes, and its file system has {f} bytes free",
            path.display()
        ))),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_folder_of_a_new_file_is_asked_and_a_too_big_output_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("new.npy");
        let free = free_bytes(&p).expect("a temporary folder's file system answers");
        assert!(free > 0);
        assert!(check(&p, free, Some(free), "the trace").is_ok());
        let e = check(&p, free + 1, Some(free), "the trace").unwrap_err().0;
        assert!(e.contains("new.npy") && e.contains(&format!("{}", free + 1)), "{e}");
        assert!(check(&p, u64::MAX, None, "the trace").is_ok());
        assert_eq!(free_bytes(Path::new("-")), None);
        assert_eq!(free_bytes(Path::new("/dev/null")), None);
    }
}
