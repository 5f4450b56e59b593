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

/// The kinds of settings file the commands take, each with the options
/// that take it: for the hint when one kind is given where another is
/// expected.
const KINDS: [(&str, &str); 3] = [
    ("calibrator settings (as examples/calibrator.toml)", "`run --config` with the default `--engine float`"),
    (
        "a fixed-point pipeline configuration (as `amrcomp config --default` prints)",
        "`run --engine fixed --config`, `golden --config`, `hdl-params --config`, `synth --config`",
    ),
    ("a sensor description (as examples/sensor.toml)", "`simulate --sensor`"),
];

/// Which of [`KINDS`] `text` parses as, if any.
fn kind_of(text: &str) -> Option<usize> {
    let is = [
        toml::from_str::<amrcomp_model::CalibratorConfig>(text).is_ok(),
        toml::from_str::<amrcomp_model::fxp::PipelineConfig>(text).is_ok(),
        toml::from_str::<amrcomp_model::SensorSpec>(text).is_ok(),
    ];
    is.iter().position(|&b| b)
}

/// [`load`] for one of the settings kinds (`0`: calibrator, `1`: pipeline,
/// `2`: sensor); a file that does not parse as that kind but does as
/// another says so, and names the options that take it.
///
/// # Errors
/// As [`load`], with the hint appended.
pub fn load_kind<T: DeserializeOwned>(path: &Path, kind: usize) -> Result<T, InputError> {
    load(path).map_err(|e| {
        let text = std::fs::read_to_string(path).unwrap_or_default();
        match kind_of(&text) {
            Some(k) if k != kind && !text.trim().is_empty() => InputError(format!(
                "{e}\n  this file looks like {}, which {} take; here {} is expected",
                KINDS[k].0, KINDS[k].1, KINDS[kind].0
            )),
            _ => e,
        }
    })
}
