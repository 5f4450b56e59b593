//! CSV traces read at byte level, a bounded block at a time.
//!
//! Two paths give the same samples, values and messages:
//! * **lines split here** (the common case): the file is read in 256 KiB
//!   chunks; a run of whole lines with no quote and no lone `\r` (a
//!   `\r\n` ending is a line end) is a [`Piece::Lines`], whose lines are
//!   split at the commas, and only the columns needed parsed
//!   ([`crate::csv_number`]) by a [`LineParser`], on this thread or on
//!   others ([`crate::trace_blocks`] parses pieces side by side and puts
//!   them back in file order);
//! * **the csv crate's reader** (`csv::ByteRecord`) for everything a plain
//!   split would get wrong: from the first line that holds a quote or a
//!   lone `\r` on (the rest of the file, with its line numbers carried on),
//!   or the whole file when its first line is empty or is not a plain
//!   header.
//!
//! The header is always read by the csv crate (with `Trim::Headers`, as
//! before), so its rules (a byte-order mark, trimmed names) are the csv
//! crate's. A line is a record, and a record whose fields are all blank is
//! skipped, on both paths.

use std::io::{self, Cursor, Read};
use std::sync::Arc;

use crate::csv_number::{blank, parse_number};
use crate::field_cache::ColumnCaches;
use crate::trace_io::{Sample, TRUTH_COLUMNS};
use crate::InputError;

/// Read size of the line path, bytes (a longer line grows the buffer).
const CHUNK: usize = 1 << 18;

/// Read buffer of the csv crate's reader, bytes.
const BUF_BYTES: usize = 1 << 16;

/// The input on the line path: `buf[pos..]` not yet taken.
struct Lines {
    input: Box<dyn Read + Send>,
    buf: Vec<u8>,
    pos: usize,
    eof: bool,
    /// The number of the last line taken (the header is line 1).
    line: u64,
    /// Bytes read at a time.
    chunk: usize,
}

impl Lines {
    /// Keeps what is not taken and reads one more chunk after it.
    fn fill(&mut self) -> io::Result<()> {
        self.buf.drain(..self.pos);
        self.pos = 0;
        let len = self.buf.len();
        self.buf.resize(len + self.chunk, 0);
        let n = loop {
            match self.input.read(&mut self.buf[len..]) {
                Ok(n) => break n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => {
                    self.buf.truncate(len);
                    return Err(e);
                }
            }
        };
        self.buf.truncate(len + n);
        self.eof = n == 0;
        Ok(())
    }

    /// The bytes of the run of plain lines at `pos` (whole lines, no quote,
    /// no `\r` but before a `\n`): its length, 0 when the next line is
    /// not plain; `None` when more bytes must be read to know.
    fn plain_run(&self) -> Option<usize> {
        let rest = &self.buf[self.pos..];
        let Some(last_nl) = memchr::memrchr(b'\n', rest) else {
            // No whole line yet; at the end of the file, the last line.
            return if !self.eof {
                None
            } else if memchr::memchr2(b'"', b'\r', rest).is_some() {
                Some(0)
            } else {
                Some(rest.len())
            };
        };
        let special =
            memchr::memchr2_iter(b'"', b'\r', rest).find(|&j| !(rest[j] == b'\r' && rest.get(j + 1) == Some(&b'\n')));
        match special {
            // A run ends before the line of the first quote or lone \r. (A
            // \r that ends the buffer, perhaps half of a \r\n, has a \n
            // before it, at `last_nl`: the run ends there, and the next call
            // reads on.)
            Some(j) => Some(memchr::memrchr(b'\n', &rest[..j]).map_or(0, |i| i + 1)),
            None if self.eof => Some(rest.len()),
            None => Some(last_nl + 1),
        }
    }
}

/// What a CSV trace yields next, in file order.
pub enum Piece {
    /// Whole plain lines and the number of the first, for a [`LineParser`].
    Lines(Vec<u8>, u64),
    /// Samples the csv crate's reader parsed (at most the block asked for).
    Samples(Vec<Sample>),
    /// The end of the file.
    End,
}

enum Mode {
    Lines(Lines),
    /// The csv crate's reader; its line numbers follow the `base` lines
    /// read before it started.
    Csv {
        rdr: csv::Reader<Box<dyn Read + Send>>,
        rec: csv::ByteRecord,
        base: u64,
    },
    /// Between the two, for the moment of the switch.
    Switching,
}

/// The header's width and the columns a sample is made of.
struct Columns {
    width: usize,
    c1: usize,
    c2: usize,
    ct: Option<usize>,
    ctruth: Option<[usize; 4]>,
}

/// Parses the plain lines of a [`Piece::Lines`] into samples; cheap to
/// clone, one per parsing thread.
#[derive(Clone)]
pub struct LineParser {
    cols: Arc<Columns>,
    shown: Arc<str>,
}

/// A CSV trace being read.
pub struct CsvReader {
    mode: Mode,
    parser: LineParser,
    /// Samples parsed and not yet handed out (the line path, one piece).
    pending: Vec<Sample>,
    taken: usize,
    samples: u64,
    /// The fields this thread has parsed (the csv crate's path, the line
    /// path when it is read here).
    cache: ColumnCaches,
}

fn csv_builder() -> csv::ReaderBuilder {
    let mut b = csv::ReaderBuilder::new();
    b.flexible(true).buffer_capacity(BUF_BYTES);
    b
}

/// The error of a file with a header and no sample.
pub fn no_samples(shown: &str) -> InputError {
    InputError(format!("{shown}: no samples after the header"))
}

impl CsvReader {
    /// Reads and checks the header: `vout1` and `vout2` present, no column
    /// name twice.
    ///
    /// # Errors
    /// [`InputError`] naming `shown` and the line.
    pub fn open(input: Box<dyn Read + Send>, shown: String) -> Result<CsvReader, InputError> {
        Self::open_chunked(input, shown, CHUNK)
    }

    /// [`CsvReader::open`], reading `chunk` bytes at a time (the tests
    /// cut lines and pieces everywhere with small ones).
    fn open_chunked(input: Box<dyn Read + Send>, shown: String, chunk: usize) -> Result<CsvReader, InputError> {
        let mut l = Lines { input, buf: Vec::with_capacity(chunk), pos: 0, eof: false, line: 1, chunk };
        let cannot = |e: io::Error| InputError(format!("{shown}: line 1: cannot read: {e}"));
        // The first line, if it is plain and not empty.
        let first = loop {
            let rest = &l.buf[l.pos..];
            match memchr::memchr3(b'\n', b'"', b'\r', rest) {
                Some(i) if rest[i] == b'\n' => break (i > 0).then_some((i, i + 1)),
                Some(i) if rest[i] == b'\r' && rest.get(i + 1) == Some(&b'\n') => break (i > 0).then_some((i, i + 2)),
                Some(i) if rest[i] == b'\r' && i + 1 == rest.len() && !l.eof => l.fill().map_err(cannot)?,
                Some(_) => break None,
                None if !l.eof => l.fill().map_err(cannot)?,
                None => break (!rest.is_empty()).then_some((rest.len(), rest.len())),
            }
        };
        let (headers, mode) = match first {
            // A plain first line: the header alone to the csv crate, the rest split here.
            Some((end, next)) => {
                let headers = {
                    let mut rdr = csv_builder().has_headers(true).trim(csv::Trim::Headers).from_reader(&l.buf[..end]);
                    rdr.headers().map_err(|e| InputError(format!("{shown}: line 1: {e}")))?.clone()
                };
                l.pos = next;
                (headers, Mode::Lines(l))
            }
            // An empty first line, a quote or a lone \r in it: the csv crate reads it all.
            None => {
                let rest: Box<dyn Read + Send> = Box::new(Cursor::new(l.buf).chain(l.input));
                let mut rdr = csv_builder().has_headers(true).trim(csv::Trim::Headers).from_reader(rest);
                let headers = rdr.headers().map_err(|e| InputError(format!("{shown}: line 1: {e}")))?.clone();
                (headers, Mode::Csv { rdr, rec: csv::ByteRecord::new(), base: 0 })
            }
        };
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
        let cols = Arc::new(Columns { width: headers.len(), c1, c2, ct, ctruth });
        let parser = LineParser { cols, shown: shown.into() };
        Ok(CsvReader { mode, parser, pending: Vec::new(), taken: 0, samples: 0, cache: ColumnCaches::default() })
    }

    /// Whether the samples carry the true angle.
    pub fn has_theta(&self) -> bool {
        self.parser.cols.ct.is_some()
    }

    /// Whether the samples carry the true offsets and amplitudes.
    pub fn has_truth(&self) -> bool {
        self.parser.cols.ctruth.is_some()
    }

    /// The name the messages give the file.
    pub fn shown(&self) -> &str {
        &self.parser.shown
    }

    /// The parser of this file's [`Piece::Lines`].
    pub fn parser(&self) -> LineParser {
        self.parser.clone()
    }

    /// The next piece of the file; on the csv crate's path, at most `max`
    /// samples. Samples handed out by [`CsvReader::read_block`] and not
    /// taken are not in it: use one or the other.
    ///
    /// # Errors
    /// [`InputError`] naming the file and line of a read failure or (on
    /// the csv crate's path) of a malformed row.
    pub fn next_piece(&mut self, max: usize) -> Result<Piece, InputError> {
        loop {
            match &mut self.mode {
                Mode::Lines(l) => match l.plain_run() {
                    None => {
                        let at = l.line + 1;
                        let shown = &self.parser.shown;
                        l.fill().map_err(|e| InputError(format!("{shown}: line {at}: cannot read: {e}")))?;
                    }
                    Some(0) if l.pos == l.buf.len() => return Ok(Piece::End),
                    Some(0) => {
                        // A quote or a lone \r: the csv crate's reader from this line on.
                        let Mode::Lines(l) = std::mem::replace(&mut self.mode, Mode::Switching) else {
                            unreachable!("matched above")
                        };
                        let rest: Box<dyn Read + Send> = Box::new(Cursor::new(l.buf[l.pos..].to_vec()).chain(l.input));
                        let rdr = csv_builder().has_headers(false).from_reader(rest);
                        self.mode = Mode::Csv { rdr, rec: csv::ByteRecord::new(), base: l.line };
                    }
                    Some(n) => {
                        let bytes = l.buf[l.pos..l.pos + n].to_vec();
                        let first = l.line + 1;
                        l.pos += n;
                        l.line += memchr::memchr_iter(b'\n', &bytes).count() as u64;
                        return Ok(Piece::Lines(bytes, first));
                    }
                },
                Mode::Csv { rdr, rec, base } => {
                    let mut out = Vec::new();
                    while out.len() < max {
                        let shown = &self.parser.shown;
                        match rdr.read_byte_record(rec) {
                            Ok(false) => break,
                            Ok(true) => {}
                            Err(e) => {
                                let line = e.position().map_or(0, |p| *base + p.line());
                                return Err(InputError(format!("{shown}: line {line}: {e}")));
                            }
                        }
                        if rec.iter().all(blank) {
                            continue;
                        }
                        let line = *base + rec.position().map_or(0, csv::Position::line);
                        out.push(self.parser.cols.sample(&mut self.cache, shown, line, rec.len(), |c| rec.get(c))?);
                    }
                    return Ok(if out.is_empty() { Piece::End } else { Piece::Samples(out) });
                }
                Mode::Switching => unreachable!("the switch completes before the next read"),
            }
        }
    }

    /// Appends up to `max` samples to `out`; none at the end of the file.
    /// Blank lines are skipped.
    ///
    /// # Errors
    /// [`InputError`] naming the file and line of a malformed row, a row
    /// with more fields than the header, a field that is not a finite
    /// number, or a file with no sample at all.
    pub fn read_block(&mut self, out: &mut Vec<Sample>, max: usize) -> Result<(), InputError> {
        let start = out.len();
        while out.len() - start < max {
            if self.taken < self.pending.len() {
                let n = (max - (out.len() - start)).min(self.pending.len() - self.taken);
                out.extend_from_slice(&self.pending[self.taken..self.taken + n]);
                self.taken += n;
                continue;
            }
            match self.next_piece(max - (out.len() - start))? {
                Piece::Lines(bytes, first) => {
                    self.pending.clear();
                    self.taken = 0;
                    self.parser.parse(&bytes, first, &mut self.pending, &mut self.cache)?;
                }
                Piece::Samples(s) => out.extend_from_slice(&s),
                Piece::End => break,
            }
        }
        self.samples += (out.len() - start) as u64;
        if self.samples == 0 {
            return Err(no_samples(&self.parser.shown));
        }
        Ok(())
    }
}

impl LineParser {
    /// Appends the samples of `bytes`, whole plain lines the first of which
    /// is line `first`; blank lines are skipped.
    ///
    /// # Errors
    /// [`InputError`] naming the file and line of a row with more fields
    /// than the header, a missing field, or a field that is not a finite
    /// number.
    pub fn parse(
        &self,
        bytes: &[u8],
        first: u64,
        out: &mut Vec<Sample>,
        cache: &mut ColumnCaches,
    ) -> Result<(), InputError> {
        let mut bounds: Vec<(usize, usize)> = Vec::with_capacity(self.cols.width + 1);
        let mut line_no = first;
        let mut start = 0;
        while start < bytes.len() {
            let end = memchr::memchr(b'\n', &bytes[start..]).map_or(bytes.len(), |i| start + i);
            let mut line = &bytes[start..end];
            if let [rest @ .., b'\r'] = line {
                line = rest;
            }
            split_commas(line, &mut bounds);
            if !bounds.iter().all(|&(a, b)| blank(&line[a..b])) {
                out.push(
                    self.cols.sample(cache, &self.shown, line_no, bounds.len(), |c| {
                        bounds.get(c).map(|&(a, b)| &line[a..b])
                    })?,
                );
            }
            start = end + 1;
            line_no += 1;
        }
        Ok(())
    }
}

/// The fields of `line`, as (start, end) pairs, into `bounds` (cleared):
/// eight bytes at a time, a comma found by an exact zero-byte test of the
/// word XOR `,,,,,,,,` (no borrow from one byte to the next, so a `-`
/// after a comma is not taken for one); a line is short, and a
/// `memchr_iter` per line cost more in its setting up than in its search.
#[inline]
fn split_commas(line: &[u8], bounds: &mut Vec<(usize, usize)>) {
    const LOW7: u64 = 0x7f7f_7f7f_7f7f_7f7f;
    bounds.clear();
    let mut s = 0;
    let mut i = 0;
    while let Some(c) = line.get(i..i + 8) {
        let x = u64::from_le_bytes(c.try_into().expect("8 bytes")) ^ 0x2c2c_2c2c_2c2c_2c2c;
        // A byte's top bit is set exactly where x's byte is zero.
        let mut m = !(((x & LOW7) + LOW7) | x) & !LOW7;
        while m != 0 {
            let j = i + (m.trailing_zeros() / 8) as usize;
            bounds.push((s, j));
            s = j + 1;
            m &= m - 1;
        }
        i += 8;
    }
    for (j, &b) in line.iter().enumerate().skip(i) {
        if b == b',' {
            bounds.push((s, j));
            s = j + 1;
        }
    }
    bounds.push((s, line.len()));
}

impl Columns {
    /// The sample of line `line`, `n` fields, field `c` given by `get`.
    #[inline]
    fn sample<'a>(
        &self,
        cache: &mut ColumnCaches,
        shown: &str,
        line: u64,
        n: usize,
        get: impl Fn(usize) -> Option<&'a [u8]>,
    ) -> Result<Sample, InputError> {
        if n > self.width {
            return Err(InputError(format!("{shown}: line {line}: {n} fields, the header has {}", self.width)));
        }
        let mut field = |slot: usize, c: usize, name: &str| -> Result<f64, InputError> {
            let b = get(c).ok_or_else(|| InputError(format!("{shown}: line {line}: missing field `{name}`")))?;
            match cache.get_or_parse(slot, b, parse_number) {
                Some(v) if v.is_finite() => Ok(v),
                r => {
                    let s = String::from_utf8_lossy(b);
                    let s = s.trim();
                    let what = if r.is_some() { "is not a finite number" } else { "is not a number" };
                    Err(InputError(format!("{shown}: line {line}: column `{name}`: `{s}` {what}")))
                }
            }
        };
        let vout1 = field(0, self.c1, "vout1")?;
        let vout2 = field(1, self.c2, "vout2")?;
        let theta_deg = match self.ct {
            Some(c) => Some(amrcomp_model::metrics::rem_euclid_180(field(2, c, "theta_deg")?)),
            None => None,
        };
        let truth = match self.ctruth {
            Some(cs) => Some([
                field(3, cs[0], TRUTH_COLUMNS[0])?,
                field(4, cs[1], TRUTH_COLUMNS[1])?,
                field(5, cs[2], TRUTH_COLUMNS[2])?,
                field(6, cs[3], TRUTH_COLUMNS[3])?,
            ]),
            None => None,
        };
        Ok(Sample { vout1, vout2, theta_deg, truth })
    }
}

#[cfg(test)]
mod tests {
    use std::io::Cursor;

    use super::CsvReader;

    /// All samples of `text` read `chunk` bytes at a time (blocks of 5),
    /// as bits; or the error's message.
    fn read_all(text: &[u8], chunk: usize) -> Result<Vec<[u64; 7]>, String> {
        let input = Box::new(Cursor::new(text.to_vec()));
        let mut r = CsvReader::open_chunked(input, "t.csv".into(), chunk).map_err(|e| e.0)?;
        let mut out = Vec::new();
        loop {
            let before = out.len();
            r.read_block(&mut out, 5).map_err(|e| e.0)?;
            if out.len() == before {
                let bits = |v: Option<f64>| v.map_or(u64::MAX, f64::to_bits);
                return Ok(out
                    .iter()
                    .map(|s| {
                        let t = s.truth.map(|t| t.map(Some)).unwrap_or([None; 4]);
                        [s.vout1, s.vout2]
                            .map(|v| bits(Some(v)))
                            .into_iter()
                            .chain([bits(s.theta_deg)])
                            .chain(t.map(bits))
                            .collect::<Vec<_>>()
                            .try_into()
                            .expect("seven")
                    })
                    .collect());
            }
        }
    }

    /// A message without its line number: the csv crate numbers a record
    /// from where the previous one ended, before its `\n` on a `\r\n` line
    /// (`lines_are_numbered_as_in_the_file` checks the line path's numbers).
    fn unnumbered(m: String) -> String {
        match m.split_once(": line ") {
            Some((file, rest)) => format!("{file}: line _{}", rest.trim_start_matches(|c: char| c.is_ascii_digit())),
            None => m,
        }
    }

    /// Random bodies of numbers, blanks, empty and extra fields, `\n`,
    /// `\r\n` and lone `\r` endings, quoted fields and bad numbers, read on
    /// the line path with chunks from one byte up: the same samples, or the
    /// same message, as the csv crate's reader gives the whole file (a
    /// quoted header name sends a file there from its first line).
    #[test]
    fn lines_read_as_the_csv_crate_reads_them() {
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move |n: u64| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x % n
        };
        let fields = [
            "0.5",
            "-1.25e-3",
            "7",
            " 2 ",
            "",
            "0.07370605468750001",
            "179.28",
            "0.0048",
            "1e400",
            "abc",
            "\"1.5\"",
            "\u{a0}3",
        ];
        let ends = ["\n", "\n", "\n", "\n", "\r\n", "\r\n", "\r", "\n\n", ""];
        let headers = [
            ("vout1", ",vout2"),
            ("vout1", ",vout2,theta_deg"),
            ("vout1", ",vout2,theta_deg,true_offset1_v,true_offset2_v,true_amplitude1_v,true_amplitude2_v"),
            ("x", ",vout2,vout1"),
        ];
        let mut compared = [0usize; 2];
        for case in 0..3000 {
            let (first, rest) = headers[case % headers.len()];
            let width = rest.matches(',').count() + 1;
            let mut body = String::new();
            for _ in 0..next(12) {
                let n = match next(10) {
                    0 => width + 1,
                    1 => width - 1,
                    _ => width,
                };
                let line: Vec<&str> = (0..n)
                    .map(|_| {
                        if next(8) == 0 {
                            fields[next(fields.len() as u64) as usize]
                        } else {
                            fields[next(4) as usize]
                        }
                    })
                    .collect();
                body.push_str(&line.join(","));
                body.push_str(ends[next(ends.len() as u64) as usize]);
            }
            let reference = read_all(format!("\"{first}\"{rest}\n{body}").as_bytes(), 1 << 16).map_err(unnumbered);
            compared[usize::from(reference.is_ok())] += 1;
            for chunk in [1, 2, 3, 7, 64, 1 << 18] {
                let got = read_all(format!("{first}{rest}\n{body}").as_bytes(), chunk).map_err(unnumbered);
                assert_eq!(got, reference, "chunk {chunk}, file:\n{first}{rest}\n{body:?}");
            }
        }
        // Both kinds were compared, many times.
        assert!(compared.iter().all(|&n| n > 300), "errors, samples: {compared:?}");
    }

    /// A header line ending in `\r\n`, a header alone, an empty file, a
    /// blank first line: as the csv crate reads them.
    #[test]
    fn first_lines_read_as_the_csv_crate_reads_them() {
        for (plain, quoted) in [
            ("vout1,vout2\r\n1,2\r\n", "\"vout1\",vout2\r\n1,2\r\n"),
            ("vout1,vout2", "\"vout1\",vout2"),
            ("vout1,vout2\n", "\"vout1\",vout2\n"),
            ("vout1,vout2\n\n \n,\n", "\"vout1\",vout2\n\n \n,\n"),
            ("vout1,vout2\r", "\"vout1\",vout2\r"),
            ("vout1,vout2\r3,4\n", "\"vout1\",vout2\r3,4\n"),
        ] {
            for chunk in [1, 2, 5, 1 << 18] {
                assert_eq!(
                    read_all(plain.as_bytes(), chunk),
                    read_all(quoted.as_bytes(), 1 << 16),
                    "{plain:?}, chunk {chunk}"
                );
            }
        }
        assert_eq!(read_all(b"", 4), Err("t.csv: empty file: expected a header with columns vout1,vout2".into()));
        assert_eq!(read_all(b"\nvout1,vout2\n1,2\n", 4).map(|s| s.len()), Ok(1));
    }

    /// A message names the line of the file, empty lines and `\r\n` ends
    /// counted as an editor counts them, wherever the chunks cut (the csv
    /// crate's reader would say line 3 for the first file: it numbers a
    /// record from where the previous one ended).
    #[test]
    fn lines_are_numbered_as_in_the_file() {
        for chunk in [1, 3, 1 << 18] {
            let got = read_all(b"vout1,vout2\n1,2\n\n\r\n \n1,x\n", chunk);
            assert_eq!(got, Err("t.csv: line 6: column `vout2`: `x` is not a number".into()));
        }
        let mut x = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..200 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let bad = 2 + (x % 300) as usize;
            let mut text = String::from("vout1,vout2\n");
            for line in 2..=bad {
                text.push_str(if line == bad {
                    "1,2,3"
                } else {
                    ["0.5,1", "", " , ", "7,-1e-3"][(x >> (line % 60)) as usize % 4]
                });
                text.push_str(if (x >> (line % 50)) & 1 == 0 { "\n" } else { "\r\n" });
            }
            text.push_str("1,2\n");
            let want = Err(format!("t.csv: line {bad}: 3 fields, the header has 2"));
            for chunk in [1, 2, 7, 100, 1 << 18] {
                assert_eq!(read_all(text.as_bytes(), chunk).map(|s| s.len()), want, "chunk {chunk}:\n{text:?}");
            }
        }
    }
}
