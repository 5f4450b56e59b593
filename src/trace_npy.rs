//! NumPy `.npy` traces, streamed: the header is read with `npyz`, then the
//! rows in blocks of raw bytes, so a trace of any length is read in
//! constant memory (docs/io.md, "NumPy traces").
//!
//! An input is a 2-D array in C order of one of:
//! - `int16` ADC codes, shape (N, 2): vout1, vout2 as codes of the engine's
//!   ADC (volts = code × LSB);
//! - `float64` volts, shape (N, 2): vout1, vout2; (N, 3): vout1, vout2,
//!   theta_deg; (N, 7): the seven columns `amrcomp simulate` writes (the
//!   CSV's order: vout1, vout2, theta_deg, then [`TRUTH_COLUMNS`]).
//!
//! Either byte order is read. Outputs are `float64`, little-endian, C order;
//! when the row count is not known when the header is written, the header
//! is written with room for any count and rewritten at the end
//! ([`header`] is the same length for every count).

use std::io::{self, Read};

use amrcomp_model::Adc;
use npyz::{DType, Endianness, Order, TypeChar, WriterBuilder};

use crate::trace_io::{Sample, TRUTH_COLUMNS};
use crate::InputError;

/// The layouts an input may have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Layout {
    Codes,
    Volts { cols: usize },
}

/// A `.npy` trace being read.
pub struct NpyReader {
    r: Box<dyn Read + Send>,
    shown: String,
    layout: Layout,
    big_endian: bool,
    rows: u64,
    done: u64,
    lsb_v: f64,
    bytes: Vec<u8>,
}

/// The length in bytes of every header [`header`] writes.
pub const HEADER_BYTES: usize = 128;

/// Rows per raw read.
const BLOCK_ROWS: usize = 4096;

fn bad(shown: &str, what: impl std::fmt::Display) -> InputError {
    InputError(format!("{shown}: {what}"))
}

/// Reads into `buf` until it is full or the input ends; the bytes read.
fn fill(r: &mut dyn Read, buf: &mut [u8]) -> io::Result<usize> {
    let mut n = 0;
    while n < buf.len() {
        match r.read(&mut buf[n..]) {
            Ok(0) => break,
            Ok(k) => n += k,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(n)
}

impl NpyReader {
    /// Reads and checks the header (see the module doc); `adc` turns
    /// int16 codes into volts.
    ///
    /// # Errors
    /// [`InputError`] naming `shown` and what is wrong: not an `.npy`
    /// file, a truncated header, a dtype or shape other than those above,
    /// Fortran order, no rows.
    pub fn open(mut input: Box<dyn Read + Send>, shown: String, adc: &Adc) -> Result<NpyReader, InputError> {
        let h = npyz::NpyHeader::from_reader(&mut input).map_err(|e| match e.kind() {
            io::ErrorKind::UnexpectedEof => bad(&shown, "not a NumPy .npy file: it ends inside the header"),
            _ => bad(&shown, format_args!("not a readable NumPy .npy file: {e}")),
        })?;
        let dtype = h.dtype();
        let shape = h.shape().to_vec();
        let shape_s = format!("({})", shape.iter().map(u64::to_string).collect::<Vec<_>>().join(", "));
        let expected = "expected int16 ADC codes of shape (N, 2) or float64 volts of shape (N, 2), (N, 3) with theta_deg, or (N, 7) as `amrcomp simulate` writes";
        let ts = match &dtype {
            DType::Plain(ts) => ts.clone(),
            _ => return Err(bad(&shown, format_args!("dtype `{}` is a structured type: {expected}", dtype.descr()))),
        };
        let layout = match (ts.type_char(), ts.size_field()) {
            (TypeChar::Int, 2) => Layout::Codes,
            (TypeChar::Float, 8) => Layout::Volts { cols: 0 },
            _ => return Err(bad(&shown, format_args!("dtype `{ts}`: {expected}"))),
        };
        let layout = match (layout, shape.as_slice()) {
            (Layout::Codes, [_, 2]) => Layout::Codes,
            (Layout::Volts { .. }, [_, c @ (2 | 3 | 7)]) => Layout::Volts { cols: *c as usize },
            _ => return Err(bad(&shown, format_args!("dtype `{ts}`, shape {shape_s}: {expected}"))),
        };
        if h.order() == Order::Fortran {
            return Err(bad(
                &shown,
                format_args!(
                    "shape {shape_s} in Fortran (column-major) order cannot be streamed by rows: save it in C order (numpy.ascontiguousarray)"
                ),
            ));
        }
        if layout == Layout::Codes && adc.bits > 16 {
            return Err(bad(&shown, format_args!("int16 codes, but the ADC has {} bits", adc.bits)));
        }
        let rows = shape[0];
        if rows == 0 {
            return Err(bad(&shown, "no samples (shape has 0 rows)"));
        }
        Ok(NpyReader {
            r: input,
            shown,
            layout,
            big_endian: ts.endianness() == Endianness::Big,
            rows,
            done: 0,
            lsb_v: adc.lsb_v(),
            bytes: Vec::new(),
        })
    }

    /// Bytes of one row.
    fn row_bytes(&self) -> usize {
        match self.layout {
            Layout::Codes => 4,
            Layout::Volts { cols } => 8 * cols,
        }
    }

    /// The number of samples the header declares.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Whether the samples carry the true angle.
    pub fn has_theta(&self) -> bool {
        matches!(self.layout, Layout::Volts { cols: 3 | 7 })
    }

    /// Whether the samples carry the true offsets and amplitudes.
    pub fn has_truth(&self) -> bool {
        self.layout == Layout::Volts { cols: 7 }
    }

    /// Appends up to `max` samples to `out`; none after the last row.
    ///
    /// # Errors
    /// [`InputError`] naming the file: data shorter than the header
    /// declares (how many whole rows there are), data after the last row,
    /// a value that is not finite (its row and column), a read error.
    pub fn read_block(&mut self, out: &mut Vec<Sample>, max: usize) -> Result<(), InputError> {
        let want = (self.rows - self.done).min(max.min(BLOCK_ROWS) as u64) as usize;
        let rb = self.row_bytes();
        if want == 0 {
            return self.check_end();
        }
        self.bytes.resize(want * rb, 0);
        let got = fill(&mut self.r, &mut self.bytes).map_err(|e| bad(&self.shown, format_args!("cannot read: {e}")))?;
        if got < self.bytes.len() {
            let whole = self.done + (got / rb) as u64;
            return Err(bad(
                &self.shown,
                format_args!(
                    "truncated: the header declares {} samples, the data ends after {whole}{}",
                    self.rows,
                    if got % rb != 0 { format!(" and {} bytes of the next", got % rb) } else { String::new() }
                ),
            ));
        }
        let be = self.big_endian;
        match self.layout {
            Layout::Codes => {
                let lsb = self.lsb_v;
                for r in self.bytes.chunks_exact(4) {
                    let c = |k: usize| {
                        let b = [r[k], r[k + 1]];
                        f64::from(if be { i16::from_be_bytes(b) } else { i16::from_le_bytes(b) })
                    };
                    out.push(Sample { vout1: c(0) * lsb, vout2: c(2) * lsb, theta_deg: None, truth: None });
                }
            }
            Layout::Volts { cols } => {
                for (i, r) in self.bytes.chunks_exact(rb).enumerate() {
                    let mut v = [0f64; 7];
                    for (k, x) in v.iter_mut().take(cols).enumerate() {
                        let b: [u8; 8] = r[8 * k..8 * k + 8].try_into().expect("8 bytes");
                        *x = if be { f64::from_be_bytes(b) } else { f64::from_le_bytes(b) };
                    }
                    if let Some(k) = v[..cols].iter().position(|x| !x.is_finite()) {
                        let name =
                            ["vout1", "vout2", "theta_deg"].get(k).copied().unwrap_or_else(|| TRUTH_COLUMNS[k - 3]);
                        return Err(bad(
                            &self.shown,
                            format_args!(
                                "sample {} (row {}), column {k} (`{name}`): {} is not a finite number",
                                self.done + i as u64,
                                self.done + i as u64,
                                v[k]
                            ),
                        ));
                    }
                    out.push(Sample {
                        vout1: v[0],
                        vout2: v[1],
                        theta_deg: (cols >= 3).then(|| amrcomp_model::metrics::rem_euclid_180(v[2])),
                        truth: (cols == 7).then(|| [v[3], v[4], v[5], v[6]]),
                    });
                }
            }
        }
        self.done += want as u64;
        Ok(())
    }

    /// At the last row: refuses data after it.
    fn check_end(&mut self) -> Result<(), InputError> {
        let mut one = [0u8; 1];
        match fill(&mut self.r, &mut one) {
            Ok(0) => Ok(()),
            Ok(_) => Err(bad(
                &self.shown,
                format_args!(
                    "data after the {} samples the header declares (a header that lost rows, or a file appended to)",
                    self.rows
                ),
            )),
            Err(e) => Err(bad(&self.shown, format_args!("cannot read: {e}"))),
        }
    }
}

/// The header of a float64, little-endian, C-order array of shape
/// (`rows`, `cols`): always [`HEADER_BYTES`] long, so a header written
/// before the count is known can be rewritten in place. `rows × cols` must
/// fit a u64 (a file's element count always does).
pub fn header(rows: u64, cols: u64) -> Vec<u8> {
    let mut h = Vec::with_capacity(HEADER_BYTES);
    npyz::WriteOptions::new_header_only()
        .dtype(DType::Plain("<f8".parse().expect("a valid type string")))
        .shape(&[rows, cols])
        .writer(&mut h)
        .write_header_only()
        .expect("writing to a Vec");
    debug_assert_eq!(h.len(), HEADER_BYTES);
    h
}

/// Appends one row of float64 values, little-endian.
#[inline]
pub fn push_row(out: &mut Vec<u8>, row: &[f64]) {
    for v in row {
        out.extend_from_slice(&v.to_le_bytes());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_has_one_length_for_every_count() {
        // Up to the largest count whose element count (rows × 8 columns)
        // fits a u64, beyond any file: npyz multiplies the shape out.
        for rows in [0, 1, 9, 10, 12_345, 1 << 40, u64::MAX / 8] {
            for cols in [2, 3, 4, 7] {
                assert_eq!(header(rows, cols).len(), HEADER_BYTES, "{rows} × {cols}");
            }
        }
    }
}
