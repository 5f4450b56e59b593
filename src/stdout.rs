//! Standard output for the commands' own text (summaries, configurations,
//! headers): written through a result rather than `print!`, which panics
//! when the reader has gone (`amrcomp config | head -1`). A closed pipe
//! is [`is_broken_pipe`]: `main` then stops quietly with exit code 141,
//! what a shell reports for a tool ended by SIGPIPE, after the command's
//! own clean-up (a temporary file is removed as on any error).

use std::io::{self, Write};

/// Writes `s` to standard output and flushes it.
///
/// # Errors
/// Standard output cannot be written (a closed pipe: [`is_broken_pipe`]).
pub fn put(s: &str) -> io::Result<()> {
    let mut o = io::stdout().lock();
    o.write_all(s.as_bytes())?;
    o.flush()
}

/// [`put`] with a line end.
///
/// # Errors
/// As [`put`].
pub fn line(s: &str) -> io::Result<()> {
    put(&format!("{s}\n"))
}

/// Whether an error, or any error it was made from, is a write to a pipe
/// whose reader has gone.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.downcast_ref::<io::Error>().is_some_and(|io| io.kind() == io::ErrorKind::BrokenPipe))
}
