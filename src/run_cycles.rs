//! The per-cycle maxima of `amrcomp run`'s scoring in bounded memory: the
//! settle time of [`amrcomp_eval::settle::CycleErrors`] without holding a
//! number per cycle in memory (docs/io.md, "Streaming").
//!
//! Each closed electrical cycle is one 24-byte record (first sample, max
//! error of the run, max error of the oracle) in an unlinked temporary file,
//! so that a trace of 100 M samples at 8 samples a cycle costs 300 MB of
//! spool, not of memory. At the end:
//! - without an oracle, the reference of every cycle is the median of the
//!   run's maxima over the cycles that start in the second half of the
//!   trace (`tail[len / 2]` of the sorted values, as the in-memory scoring
//!   takes it). It is found exactly by a radix selection: four passes over
//!   those records, each counting one 16-bit digit of the values' total-order
//!   keys (512 KB of counters);
//! - the settled cycle is the first of the trailing run of cycles within the
//!   bound ([`CycleErrors::settled_cycle`]), found in one forward pass: a
//!   failing cycle forgets the candidate, a passing one with none becomes it.

use std::fs::File;
use std::io::{self, BufReader, BufWriter, Read, Seek, Write};

use amrcomp_eval::settle::{SETTLE_MARGIN_DEG, SETTLE_RATIO};

/// Spool buffer, bytes.
const BUF_BYTES: usize = 1 << 16;
/// Bytes of one cycle record.
const REC: u64 = 24;

/// One cycle: first sample, max |error| of the run, of the oracle (degrees).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cycle {
    pub start: usize,
    pub max_deg: f64,
    pub oracle_max_deg: f64,
}

/// The cycles of one run, spooled; see the module doc.
pub struct Cycles {
    spool: BufWriter<File>,
    /// Cycles written to the spool.
    closed: usize,
    /// The open (last) cycle, if any.
    open: Option<Cycle>,
    /// First sample of cycle 4, once it opens.
    fifth: Option<usize>,
}

/// What the scoring needs of the cycles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settle {
    /// The settled cycle and its first sample.
    pub settled: Option<(usize, usize)>,
    /// First sample of cycle 4 (the fifth), if the run has one.
    pub fifth_start: Option<usize>,
}

/// The total-order key of `v` ([`f64::total_cmp`]'s order as `u64` order).
fn key(v: f64) -> u64 {
    let b = v.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | 1 << 63
    }
}

impl Cycles {
    /// An empty spool.
    ///
    /// # Errors
    /// The temporary file cannot be created.
    pub fn new() -> io::Result<Cycles> {
        Ok(Cycles {
            spool: BufWriter::with_capacity(BUF_BYTES, tempfile::tempfile()?),
            closed: 0,
            open: None,
            fifth: None,
        })
    }

    /// Cycles opened so far.
    pub fn len(&self) -> usize {
        self.closed + usize::from(self.open.is_some())
    }

    /// Opens the next cycle at sample `start`, closing the one before.
    ///
    /// # Errors
    /// The spool cannot be written.
    pub fn open(&mut self, start: usize) -> io::Result<()> {
        if let Some(c) = self.open.take() {
            self.write(&c)?;
        }
        if self.closed == 4 {
            self.fifth = Some(start);
        }
        self.open = Some(Cycle { start, max_deg: 0.0, oracle_max_deg: 0.0 });
        Ok(())
    }

    /// Folds one sample's errors into the open cycle (a no-op before the
    /// first [`Cycles::open`]).
    #[inline]
    pub fn visit(&mut self, err_deg: f64, oracle_err_deg: f64) {
        if let Some(c) = self.open.as_mut() {
            c.max_deg = c.max_deg.max(err_deg);
            c.oracle_max_deg = c.oracle_max_deg.max(oracle_err_deg);
        }
    }

    fn write(&mut self, c: &Cycle) -> io::Result<()> {
        self.spool.write_all(&(c.start as u64).to_le_bytes())?;
        self.spool.write_all(&c.max_deg.to_le_bytes())?;
        self.spool.write_all(&c.oracle_max_deg.to_le_bytes())?;
        self.closed += 1;
        Ok(())
    }

    /// The settled cycle against the oracle (`has_oracle`) or, without one,
    /// against the median of the second half (`n` samples in all).
    ///
    /// # Errors
    /// The spool cannot be read back.
    pub fn finish(mut self, n: usize, has_oracle: bool) -> io::Result<Settle> {
        if let Some(c) = self.open.take() {
            self.write(&c)?;
        }
        let fifth_start = self.fifth;
        let len = self.closed;
        let mut f = self.spool.into_inner().map_err(|e| e.into_error())?;
        let median = if has_oracle {
            None
        } else {
            // The first cycle starting at or after n / 2 (starts rise).
            let mut half = len;
            Self::scan(&mut f, 0, |k, c| {
                if half == len && c.start >= n / 2 {
                    half = k;
                }
            })?;
            Some(Self::select(&mut f, half, len)?)
        };
        let mut settled: Option<(usize, usize)> = None;
        Self::scan(&mut f, 0, |k, c| {
            let reference = median.unwrap_or(c.oracle_max_deg);
            if c.max_deg <= SETTLE_RATIO * reference + SETTLE_MARGIN_DEG {
                settled = settled.or(Some((k, c.start)));
            } else {
                settled = None;
            }
        })?;
        Ok(Settle { settled, fifth_start })
    }

    /// Calls `each(k, cycle)` for the records from `from` on.
    fn scan(f: &mut File, from: usize, mut each: impl FnMut(usize, &Cycle)) -> io::Result<()> {
        let end = f.seek(io::SeekFrom::End(0))?;
        f.seek(io::SeekFrom::Start(from as u64 * REC))?;
        let mut r = BufReader::with_capacity(BUF_BYTES, &mut *f);
        let mut b = [0u8; REC as usize];
        for k in from..(end / REC) as usize {
            r.read_exact(&mut b)?;
            let w = |i: usize| <[u8; 8]>::try_from(&b[8 * i..8 * i + 8]).expect("8 bytes");
            let c = Cycle {
                start: u64::from_le_bytes(w(0)) as usize,
                max_deg: f64::from_le_bytes(w(1)),
                oracle_max_deg: f64::from_le_bytes(w(2)),
            };
            each(k, &c);
        }
        Ok(())
    }

    /// The `((to − from) / 2)`-th smallest run maximum (total order) of
    /// records `from..to`, 0 when there is none (the in-memory scoring's
    /// empty tail).
    fn select(f: &mut File, from: usize, to: usize) -> io::Result<f64> {
        if from >= to {
            return Ok(0.0);
        }
        let mut rank = ((to - from) / 2) as u64;
        // The key's digits fixed so far, and their mask.
        let (mut prefix, mut mask) = (0u64, 0u64);
        let mut counts = vec![0u64; 1 << 16];
        for shift in [48u32, 32, 16, 0] {
            counts.iter_mut().for_each(|c| *c = 0);
            Self::scan(f, from, |k, c| {
                let q = key(c.max_deg);
                if k < to && q & mask == prefix {
                    counts[((q >> shift) & 0xffff) as usize] += 1;
                }
            })?;
            let mut digit = 0;
            for (d, &c) in counts.iter().enumerate() {
                if rank < c {
                    digit = d as u64;
                    break;
                }
                rank -= c;
            }
            prefix |= digit << shift;
            mask |= 0xffff << shift;
        }
        let bits = if prefix >> 63 == 1 { prefix & !(1 << 63) } else { !prefix };
        Ok(f64::from_bits(bits))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use amrcomp_eval::settle::CycleErrors;

    /// A deterministic stream of values with ties and a spread of scales.
    fn values(seed: u64, n: usize) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let m = (s >> 40) % 64;
                if m < 8 {
                    0.0
                } else {
                    (m as f64) * 10f64.powi(((s >> 20) % 5) as i32 - 4)
                }
            })
            .collect()
    }

    /// The in-memory scoring's answer: the steady-state median as
    /// src/run_score.rs took it before the spool, and `settled()`.
    fn in_memory(c: &CycleErrors, n: usize, has_oracle: bool) -> Option<usize> {
        let mut c = c.clone();
        if !has_oracle {
            let half = c.start.partition_point(|&s| s < n / 2);
            let mut tail: Vec<f64> = c.max_deg[half..].to_vec();
            tail.sort_by(f64::total_cmp);
            let med = tail.get(tail.len() / 2).copied().unwrap_or(0.0);
            c.oracle_max_deg.iter_mut().for_each(|v| *v = med);
        }
        c.settled()
    }

    #[test]
    fn settle_and_median_match_the_in_memory_scoring() {
        for (seed, len) in [(1u64, 1usize), (2, 2), (3, 7), (4, 64), (5, 1000), (6, 4097)] {
            let (maxes, oracles) = (values(seed, len), values(seed + 100, len));
            let start: Vec<usize> = (0..len).map(|k| 3 * k + (k % 2)).collect();
            // n / 2 on a cycle's first sample, so the half's bound is tested.
            let last = start[len - 1];
            let n = if 2 * start[len / 2] > last { 2 * start[len / 2] } else { last + 2 };
            let c = CycleErrors { start: start.clone(), max_deg: maxes.clone(), oracle_max_deg: oracles.clone() };
            for has_oracle in [true, false] {
                let mut s = Cycles::new().unwrap();
                for k in 0..len {
                    s.open(start[k]).unwrap();
                    s.visit(maxes[k], oracles[k]);
                }
                let got = s.finish(n, has_oracle).unwrap();
                let want = in_memory(&c, n, has_oracle);
                assert_eq!(got.settled.map(|x| x.0), want, "seed {seed}, {len} cycles, oracle {has_oracle}");
                assert_eq!(got.settled.map(|x| x.1), want.map(|k| start[k]));
                assert_eq!(got.fifth_start, start.get(4).copied());
            }
        }
    }

    #[test]
    fn select_is_the_sorted_middle() {
        for (seed, len) in [(11u64, 1usize), (12, 2), (13, 3), (14, 100), (15, 5001)] {
            let v = values(seed, len);
            let mut s = Cycles::new().unwrap();
            for (k, &x) in v.iter().enumerate() {
                s.open(k).unwrap();
                s.visit(x, 0.0);
            }
            let last = s.open.take().unwrap();
            s.write(&last).unwrap();
            let mut f = s.spool.into_inner().unwrap();
            for from in [0, len / 3, len / 2] {
                let mut sorted = v[from..].to_vec();
                sorted.sort_by(f64::total_cmp);
                let got = Cycles::select(&mut f, from, len).unwrap();
                assert_eq!(got.to_bits(), sorted[sorted.len() / 2].to_bits(), "seed {seed}, from {from}");
            }
        }
    }
}
