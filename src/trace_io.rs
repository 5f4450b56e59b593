//! Trace CSV files: header, columns `vout1,vout2` in volts, optional
//! `theta_deg` (true magnetic angle, degrees, period 180°); other columns
//! are ignored, except that `amrcomp simulate` also writes the true
//! parameters of each sample (`true_offset1_v,true_offset2_v,
//! true_amplitude1_v,true_amplitude2_v`), which `amrcomp run` uses, when
//! all four are present, to score the oracle beside the calibrator.
//!
//! [`TraceReader`] reads one sample at a time (constant memory); `-` is
//! standard input.

use std::fs::File;
use std::io::{self, BufReader, Read, Write};
use std::path::Path;

use crate::InputError;

/// Columns of the true parameters: offsets, then amplitudes, bridge 1 first.
pub const TRUTH_COLUMNS: [&str; 4] = ["true_offset1_v", "true_offset2_v", "true_amplitude1_v", "true_amplitude2_v"];

/// Read buffer, bytes.
const BUF_BYTES: usize = 1 << 16;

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

/// A trace file read one sample at a time.
pub struct TraceReader {
    rdr: csv::Reader<Box<dyn Read>>,
    shown: String,
    width: usize,
    c1: usize,
    c2: usize,
    ct: Option<usize>,
    ctruth: Option<[usize; 4]>,
    rec: csv::StringRecord,
    samples: u64,
}

/// Opens `path` for reading, `-` meaning standard input.
///
/// # Errors
/// [`InputError`] naming the path.
pub fn open_input(path: &Path) -> Result<Box<dyn Read>, InputError> {
    if path.as_os_str() == "-" {
        return Ok(Box::new(BufReader::with_capacity(BUF_BYTES, io::stdin())));
    }
    let f = File::open(path).map_err(|e| InputError(format!("{}: cannot open: {e}", path.display())))?;
    Ok(Box::new(BufReader::with_capacity(BUF_BYTES, f)))
}

impl TraceReader {
    /// Opens a trace and checks its header: `vout1` and `vout2` present, no
    /// column name twice.
    ///
    /// # Errors
    /// [`InputError`] naming the file and line.
    pub fn open(path: &Path) -> Result<TraceReader, InputError> {
        let shown = if path.as_os_str() == "-" { "<stdin>".to_string() } else { path.display().to_string() };
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .trim(csv::Trim::All)
            .buffer_capacity(BUF_BYTES)
            .from_reader(open_input(path)?);
        let headers = rdr.headers().map_err(|e| InputError(format!("{shown}: line 1: {e}")))?.clone();
        if headers.is_empty() || headers.iter().all(str::is_empty) {
            return Err(InputError(format!("{shown}: empty file: expected a header with columns vout1,vout2")));
        }
        let joined = || headers.iter().collect::<Vec<_>>().join(",");
        for (i, h) in headers.iter().enumerate() {
            if !h.is_empty() && headers.iter().take(i).any(|g| g == h) {
                return Err(InputError(format!(
                    "{shown}: line 1: column `{h}` appears more than once (header is `{}`)",
                    joined()
                )));
            }
        }
        let col = |name: &str| headers.iter().position(|h| h == name);
        let need = |name: &str| {
            col(name).ok_or_else(|| {
                InputError(format!("{shown}: line 1: missing column `{name}` (header is `{}`)", joined()))
            })
        };
        let (c1, c2) = (need("vout1")?, need("vout2")?);
        let ct = col("theta_deg");
        let ctruth = match TRUTH_COLUMNS.map(col) {
            [Some(a), Some(b), Some(c), Some(d)] => Some([a, b, c, d]),
            _ => None,
        };
        Ok(TraceReader {
            rdr,
            shown,
            width: headers.len(),
            c1,
            c2,
            ct,
            ctruth,
            rec: csv::StringRecord::new(),
            samples: 0,
        })
    }

    /// Whether the samples carry the true angle.
    pub fn has_theta(&self) -> bool {
        self.ct.is_some()
    }

    /// Whether the samples carry the true offsets and amplitudes.
    pub fn has_truth(&self) -> bool {
        self.ctruth.is_some()
    }

    /// The next sample; `None` at the end of the file. Blank lines are
    /// skipped.
    ///
    /// # Errors
    /// [`InputError`] naming the file and line of a malformed row, a row
    /// with more fields than the header, a field that is not a finite
    /// number, or a file with no sample at all.
    pub fn next_sample(&mut self) -> Result<Option<Sample>, InputError> {
        let shown = &self.shown;
        loop {
            match self.rdr.read_record(&mut self.rec) {
                Ok(false) => {
                    if self.samples == 0 {
                        return Err(InputError(format!("{shown}: no samples after the header")));
                    }
                    return Ok(None);
                }
                Ok(true) => {}
                Err(e) => {
                    let line = e.position().map_or(0, |p| p.line());
                    return Err(InputError(format!("{shown}: line {line}: {e}")));
                }
            }
            if !self.rec.iter().all(str::is_empty) {
                break;
            }
        }
        let rec = &self.rec;
        let line = rec.position().map_or(0, |p| p.line());
        if rec.len() > self.width {
            return Err(InputError(format!(
                "{shown}: line {line}: {} fields, the header has {}",
                rec.len(),
                self.width
            )));
        }
        let field = |c: usize, name: &str| -> Result<f64, InputError> {
            let s = rec.get(c).ok_or_else(|| InputError(format!("{shown}: line {line}: missing field `{name}`")))?;
            let v: f64 = s
                .parse()
                .map_err(|_| InputError(format!("{shown}: line {line}: column `{name}`: `{s}` is not a number")))?;
            if !v.is_finite() {
                return Err(InputError(format!("{shown}: line {line}: column `{name}`: `{s}` is not a finite number")));
            }
            Ok(v)
        };
        let vout1 = field(self.c1, "vout1")?;
        let vout2 = field(self.c2, "vout2")?;
        let theta_deg = match self.ct {
            Some(c) => Some(field(c, "theta_deg")?.rem_euclid(180.0)),
            None => None,
        };
        let truth = match self.ctruth {
            Some(cs) => Some([
                field(cs[0], TRUTH_COLUMNS[0])?,
                field(cs[1], TRUTH_COLUMNS[1])?,
                field(cs[2], TRUTH_COLUMNS[2])?,
                field(cs[3], TRUTH_COLUMNS[3])?,
            ]),
            None => None,
        };
        self.samples += 1;
        Ok(Some(Sample { vout1, vout2, theta_deg, truth }))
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

/// Writes one sample as a CSV line, shortest round-trip decimal form, so
/// reading it back gives the same bits.
///
/// # Errors
/// I/O errors.
pub fn write_sample(w: &mut dyn Write, s: &Sample) -> io::Result<()> {
    write!(w, "{},{}", s.vout1, s.vout2)?;
    if let Some(th) = s.theta_deg {
        write!(w, ",{th}")?;
    }
    if let Some(t) = s.truth {
        write!(w, ",{},{},{},{}", t[0], t[1], t[2], t[3])?;
    }
    writeln!(w)
}
