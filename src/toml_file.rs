//! Reading TOML description files with errors that name the file, line and field.

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::InputError;

/// Parses a TOML file into `T`.
///
/// # Errors
/// [`InputError`] naming the file and, from the TOML parser, the line,
/// column and field of the problem.
pub fn load<T: DeserializeOwned>(path: &Path) -> Result<T, InputError> {
    let text =
        std::fs::read_to_string(path).map_err(|e| InputError(format!("{}: cannot read: {e}", path.display())))?;
    toml::from_str(&text).map_err(|e| {
        let line =
            e.span().map(|s| text.as_bytes()[..s.start.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1);
        match line {
            Some(l) => InputError(format!("{}: line {l}: {}", path.display(), e.message())),
            None => InputError(format!("{}: {}", path.display(), e.message())),
        }
    })
}
