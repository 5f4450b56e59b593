//! Trace files, chosen by the extension: `.npy` is a NumPy array
//! ([`crate::trace_npy`]), anything else (and `-`, standard input) a CSV
//! with a header ([`crate::trace_csv`]): columns `vout1,vout2` in volts,
//! optional `theta_deg` (true magnetic angle, degrees, period 180°); other
//! columns are ignored, except that `amrcomp simulate` also writes the true
//! parameters of each sample (`true_offset1_v,true_offset2_v,
//! true_amplitude1_v,true_amplitude2_v`), which `amrcomp run` uses, when
//! all four are present, to score the oracle beside the calibrator.
//!
//! [`TraceReader`] reads a block of samples at a time (constant memory).

use std::fs::File;
use std::io::{self, BufReader, Read};
use std::path::Path;

use amrcomp_model::Adc;

use crate::fmt_f64::push_f64;
use crate::trace_csv::CsvReader;
use crate::trace_npy::NpyReader;
use crate::InputError;

/// Columns of the true parameters: offsets, then amplitudes, bridge 1 first.
pub const TRUTH_COLUMNS: [&str; 4] = ["true_offset1_v", "true_offset2_v", "true_amplitude1_v", "true_amplitude2_v"];

/// Read buffer, bytes.
const BUF_BYTES: usize = 1 << 16;

/// Samples per block.
pub const BLOCK: usize = 4096;

/// One sample of a trace file.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    pub vout1: f64,
    pub vout2: f64,
    /// True θ, degrees in [0, 180), when the file has `theta_deg`.
    pub theta_deg: Option<f64>,
    /// True offsets and amplitudes ([`TRUTH_COLUMNS`] order), when the file has all four.
    pub truth: Option<[f64; 4]>,
}

enum Source {
    Csv(Box<CsvReader>),
    Npy(NpyReader),
}

/// A trace file read a block (or a sample) at a time.
pub struct TraceReader {
    src: Source,
    buf: Vec<Sample>,
    pos: usize,
}

/// Opens `path` for reading, `-` meaning standard input.
///
/// # Errors
/// [`InputError`] naming the path.
pub fn open_input(path: &Path) -> Result<Box<dyn Read + Send>, InputError> {
    if path.as_os_str() == "-" {
        return Ok(Box::new(BufReader::with_capacity(BUF_BYTES, io::stdin())));
    }
    let f = File::open(path).map_err(|e| InputError(format!("{}: cannot open: {e}", path.display())))?;
    Ok(Box::new(BufReader::with_capacity(BUF_BYTES, f)))
}

/// Whether `path` names a NumPy `.npy` file (by its extension, any case).
pub fn is_npy(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("npy"))
}

impl TraceReader {
    /// Opens a trace and checks its header (see [`crate::trace_csv`] and
    /// [`crate::trace_npy`]); `adc` turns a `.npy` file's int16 codes into
    /// volts.
    ///
    /// # Errors
    /// [`InputError`] naming the file and what is wrong.
    pub fn open(path: &Path, adc: &Adc) -> Result<TraceReader, InputError> {
        let shown = if path.as_os_str() == "-" { "<stdin>".to_string() } else { path.display().to_string() };
        let input = open_input(path)?;
        let src = if is_npy(path) {
            Source::Npy(NpyReader::open(input, shown, adc)?)
        } else {
            Source::Csv(Box::new(CsvReader::open(input, shown)?))
        };
        Ok(TraceReader { src, buf: Vec::with_capacity(BLOCK), pos: 0 })
    }

    /// The CSV reader of a CSV trace none of whose samples was taken yet,
    /// else the trace as it was.
    ///
    /// # Errors
    /// `self`, when it is not such a trace.
    pub fn into_csv(self) -> Result<Box<CsvReader>, Box<TraceReader>> {
        match self.src {
            Source::Csv(r) if self.buf.is_empty() => Ok(r),
            src => Err(Box::new(TraceReader { src, ..self })),
        }
    }

    /// Whether the samples carry the true angle.
    pub fn has_theta(&self) -> bool {
        match &self.src {
            Source::Csv(r) => r.has_theta(),
            Source::Npy(r) => r.has_theta(),
        }
    }

    /// Whether the samples carry the true offsets and amplitudes.
    pub fn has_truth(&self) -> bool {
        match &self.src {
            Source::Csv(r) => r.has_truth(),
            Source::Npy(r) => r.has_truth(),
        }
    }

    /// The number of samples, when the file says it in advance (`.npy`).
    pub fn len_hint(&self) -> Option<u64> {
        match &self.src {
            Source::Csv(_) => None,
            Source::Npy(r) => Some(r.rows()),
        }
    }

    /// Replaces the content of `out` by the next samples (at most
    /// [`BLOCK`]); empty at the end of the file.
    ///
    /// # Errors
    /// [`InputError`] naming the file and the line or sample at fault, or
    /// a file with no sample at all.
    pub fn read_block(&mut self, out: &mut Vec<Sample>) -> Result<(), InputError> {
        out.clear();
        // Samples taken into the one-at-a-time buffer come first.
        if self.pos < self.buf.len() {
            out.extend_from_slice(&self.buf[self.pos..]);
            self.pos = self.buf.len();
            return Ok(());
        }
        match &mut self.src {
            Source::Csv(r) => r.read_block(out, BLOCK),
            Source::Npy(r) => r.read_block(out, BLOCK),
        }
    }

    /// The next sample; `None` at the end of the file.
    ///
    /// # Errors
    /// As [`TraceReader::read_block`].
    pub fn next_sample(&mut self) -> Result<Option<Sample>, InputError> {
        if self.pos == self.buf.len() {
            let mut b = std::mem::take(&mut self.buf);
            b.clear();
            self.pos = 0;
            let r = match &mut self.src {
                Source::Csv(r) => r.read_block(&mut b, BLOCK),
                Source::Npy(r) => r.read_block(&mut b, BLOCK),
            };
            self.buf = b;
            r?;
            if self.buf.is_empty() {
                return Ok(None);
            }
        }
        self.pos += 1;
        Ok(Some(self.buf[self.pos - 1]))
    }
}

/// The header line of a trace file with these columns.
pub fn header(theta: bool, truth: bool) -> String {
    let mut h = String::from("vout1,vout2");
    if theta {
        h.push_str(",theta_deg");
    }
    if truth {
        h.push(',');
        h.push_str(&TRUTH_COLUMNS.join(","));
    }
    h.push('\n');
    h
}

/// Appends one sample as a CSV line, shortest round-trip decimal form
/// (as `format!("{}")` writes it), so reading it back gives the same bits.
pub fn push_sample(line: &mut Vec<u8>, s: &Sample) {
    push_f64(line, s.vout1);
    line.push(b',');
    push_f64(line, s.vout2);
    if let Some(th) = s.theta_deg {
        line.push(b',');
        push_f64(line, th);
    }
    if let Some(t) = s.truth {
        for v in t {
            line.push(b',');
            push_f64(line, v);
        }
    }
    line.push(b'\n');
}
