//! CSV traces read at byte level: one reused `csv::ByteRecord`, fields
//! parsed from bytes with `fast-float2` (no UTF-8 check, no allocation per
//! row), and the columns not needed left unparsed. A field `fast-float2`
//! refuses is tried once more with std's parser after a Unicode trim, as
//! the reader before it did, so every file it accepted is still accepted
//! with the same values (both parsers round correctly) and every message
//! is the same.

use std::io::Read;

use crate::trace_io::{Sample, TRUTH_COLUMNS};
use crate::InputError;

/// Read buffer, bytes.
const BUF_BYTES: usize = 1 << 16;

/// A CSV trace being read.
pub struct CsvReader {
    rdr: csv::Reader<Box<dyn Read + Send>>,
    shown: String,
    width: usize,
    c1: usize,
    c2: usize,
    ct: Option<usize>,
    ctruth: Option<[usize; 4]>,
    rec: csv::ByteRecord,
    samples: u64,
}

/// A field's number: the plain decimals a trace is made of by
/// [`plain_decimal`], else `fast-float2` on the ASCII-trimmed bytes, else
/// std's parser on the Unicode-trimmed text.
#[inline]
pub fn parse_number(b: &[u8]) -> Option<f64> {
    let t = b.trim_ascii();
    if let Some(v) = plain_decimal(t) {
        return Some(v);
    }
    match fast_float2::parse::<f64, _>(t) {
        Ok(v) => Some(v),
        Err(_) => std::str::from_utf8(b).ok()?.trim().parse().ok(),
    }
}

/// Reads the digits of `b` from `i` into `m` (m·10 + d for each), eight at a
/// time where it can (no chain of one multiply per digit); the index of
/// the first byte that is not a digit.
#[inline]
fn digit_run(b: &[u8], mut i: usize, m: &mut u64) -> usize {
    while let Some(c) = b.get(i..i + 8) {
        let w = u64::from_le_bytes(c.try_into().expect("8 bytes"));
        // Eight ASCII digits: every byte 0x30..=0x39.
        if (w & 0xf0f0_f0f0_f0f0_f0f0) | ((w.wrapping_add(0x0606_0606_0606_0606) & 0xf0f0_f0f0_f0f0_f0f0) >> 4)
            != 0x3333_3333_3333_3333
        {
            break;
        }
        let mut v = w - 0x3030_3030_3030_3030;
        v = (v * 10) + (v >> 8);
        v = ((v & 0x00ff_00ff_00ff_00ff).wrapping_mul(6_553_601)) >> 16;
        v = ((v & 0x0000_ffff_0000_ffff).wrapping_mul(42_949_672_960_001)) >> 32;
        *m = m.wrapping_mul(100_000_000).wrapping_add(v);
        i += 8;
    }
    while let Some(&c) = b.get(i) {
        let d = c.wrapping_sub(b'0');
        if d >= 10 {
            break;
        }
        *m = m.wrapping_mul(10).wrapping_add(u64::from(d));
        i += 1;
    }
    i
}

/// Powers of ten that f64 holds exactly.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20,
    1e21, 1e22,
];

/// `[-]D[.D]` (digits on both sides of a point, no exponent) whose digits
/// make an integer m ≤ 2^53 with at most 22 of them after the point: then
/// m and 10^k are exact in f64 and one IEEE division rounds m / 10^k
/// correctly (Clinger's fast path), the value every correct parser gives.
/// `None` for anything else, left to the full parsers.
#[inline]
fn plain_decimal(b: &[u8]) -> Option<f64> {
    let (neg, digits) = match b.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, b),
    };
    // At most 19 digits (and a point): m < 10^19 cannot overflow a u64.
    let n = digits.len();
    if n > 20 {
        return None;
    }
    let mut m: u64 = 0;
    let mut i = digit_run(digits, 0, &mut m);
    let int_digits = i;
    let frac_digits = if i < n {
        if digits[i] != b'.' {
            return None;
        }
        let j = digit_run(digits, i + 1, &mut m);
        if j != n {
            return None;
        }
        i = j;
        j - int_digits - 1
    } else {
        0
    };
    if int_digits == 0 || (i > int_digits && frac_digits == 0) || int_digits + frac_digits > 19 {
        return None;
    }
    if m > 1 << 53 || frac_digits >= POW10.len() {
        return None;
    }
    let v = m as f64 / POW10[frac_digits];
    Some(if neg { -v } else { v })
}

/// A field that is empty once trimmed (as `csv::Trim::All` trims a `StringRecord`).
#[inline]
fn blank(b: &[u8]) -> bool {
    b.iter().all(u8::is_ascii_whitespace)
        || (!b.is_ascii() && std::str::from_utf8(b).is_ok_and(|s| s.trim().is_empty()))
}

impl CsvReader {
    /// Reads and checks the header: `vout1` and `vout2` present, no column
    /// name twice.
    ///
    /// # Errors
    /// [`InputError`] naming `shown` and the line.
    pub fn open(input: Box<dyn Read + Send>, shown: String) -> Result<CsvReader, InputError> {
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .trim(csv::Trim::Headers)
            .buffer_capacity(BUF_BYTES)
            .from_reader(input);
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
        Ok(CsvReader { rdr, shown, width: headers.len(), c1, c2, ct, ctruth, rec: csv::ByteRecord::new(), samples: 0 })
    }

    /// Whether the samples carry the true angle.
    pub fn has_theta(&self) -> bool {
        self.ct.is_some()
    }

    /// Whether the samples carry the true offsets and amplitudes.
    pub fn has_truth(&self) -> bool {
        self.ctruth.is_some()
    }

    /// Appends up to `max` samples to `out`; none at the end of the file.
    /// Blank lines are skipped.
    ///
    /// # Errors
    /// [`InputError`] naming the file and line of a malformed row, a row
    /// with more fields than the header, a field that is not a finite
    /// number, or a file with no sample at all.
    pub fn read_block(&mut self, out: &mut Vec<Sample>, max: usize) -> Result<(), InputError> {
        for _ in 0..max {
            match self.next_sample()? {
                Some(s) => out.push(s),
                None => break,
            }
        }
        Ok(())
    }

    #[inline]
    fn next_sample(&mut self) -> Result<Option<Sample>, InputError> {
        let shown = &self.shown;
        loop {
            match self.rdr.read_byte_record(&mut self.rec) {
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
            if !self.rec.iter().all(blank) {
                break;
            }
        }
        let rec = &self.rec;
        let line = || rec.position().map_or(0, |p| p.line());
        if rec.len() > self.width {
            return Err(InputError(format!(
                "{shown}: line {}: {} fields, the header has {}",
                line(),
                rec.len(),
                self.width
            )));
        }
        let field = |c: usize, name: &str| -> Result<f64, InputError> {
            let b =
                rec.get(c).ok_or_else(|| InputError(format!("{shown}: line {}: missing field `{name}`", line())))?;
            match parse_number(b) {
                Some(v) if v.is_finite() => Ok(v),
                r => {
                    let s = String::from_utf8_lossy(b);
                    let s = s.trim();
                    let what = if r.is_some() { "is not a finite number" } else { "is not a number" };
                    Err(InputError(format!("{shown}: line {}: column `{name}`: `{s}` {what}", line())))
                }
            }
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

#[cfg(test)]
mod tests {
    use super::parse_number;

    /// Every spelling either parser might treat differently: where std
    /// accepts, the value is the same bits; where std refuses, so does the
    /// reader.
    #[test]
    fn parses_as_std_does() {
        let cases = [
            "0",
            "-0",
            "+0",
            "1",
            "1.",
            ".5",
            "-.5",
            "+1.5",
            "1e5",
            "1E5",
            "1e+5",
            "1e-5",
            "1.e5",
            ".e5",
            "e5",
            "1e",
            "1e+",
            "+",
            "-",
            "",
            ".",
            "0x10",
            "1_0",
            "1,0",
            "1d5",
            "inf",
            "-inf",
            "+inf",
            "INF",
            "Infinity",
            "infinity",
            "infin",
            "nan",
            "NaN",
            "-nan",
            "+nan",
            "nan(1)",
            " 1",
            "1 ",
            " 1 ",
            "\t1\t",
            "1\u{a0}",
            "\u{a0}1",
            "1.2.3",
            "--1",
            "1e5.5",
            "0.07370605468750001",
            "1e400",
            "1e-400",
            "4.9e-324",
            "179.99999999999997",
            "00012",
            "1e0000000000000000000000005",
            "١",
            "0.1f",
            "1f64",
        ];
        for s in cases {
            same_as_std(s);
        }
    }

    fn same_as_std(s: &str) {
        // NaN compares as NaN, whatever its sign bit.
        let key = |v: Option<f64>| v.map(|v| if v.is_nan() { u64::MAX } else { v.to_bits() });
        let std: Option<f64> = s.trim().parse().ok();
        let ours = parse_number(s.as_bytes());
        assert_eq!(key(ours), key(std), "`{s}`: ours {ours:?}, std {std:?}");
    }

    /// Random decimals of every length around the fast path's limits (2^53,
    /// 22 digits after the point), and the shortest forms of random values.
    #[test]
    fn random_decimals_parse_as_std_does() {
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            x.wrapping_mul(0x9e37_79b9_7f4a_7c15)
        };
        for _ in 0..200_000 {
            let r = next();
            let int_len = (r % 6) as usize;
            let frac_len = ((r >> 8) % 26) as usize;
            let mut s = String::new();
            if r >> 20 & 1 == 1 {
                s.push('-');
            }
            for k in 0..int_len + frac_len {
                if k == int_len {
                    s.push('.');
                }
                s.push(char::from(b'0' + (next() % 10) as u8));
            }
            same_as_std(&s);
            same_as_std(&format!("{}", f64::from_bits(next() >> 2) * 1e-300));
            same_as_std(&format!("{}", (next() as f64) / (next() as f64)));
            same_as_std(&format!("{}", 9007199254740992u64 + (next() % 5)));
        }
    }
}
