//! The scoring of `amrcomp run` in bounded memory: the same numbers as
//! [`amrcomp_eval::eval::errors`] on the whole trace, bit for bit, from
//! one sample at a time (docs/io.md, "Streaming").
//!
//! While the trace streams, [`Scorer::push`] keeps what needs no knowledge
//! of the end: the uncompensated max error, and the electrical cycles
//! (first sample, max error of the run and of the oracle in each) for the
//! settle time, spooled to disk by [`crate::run_cycles`]. The ranges
//! scored from a point known only at the end (the settled cycle, the second
//! half) are computed by a second pass over a spool: an unlinked temporary
//! file (in `$TMPDIR`, gone when the process ends, however it ends) that
//! holds, per sample, the signed error of the compensated θ and the
//! absolute errors of the offset-compensated θ and of the oracle's θ, each
//! against the true θ (24 bytes a sample), as the in-memory scoring
//! computes them. Each range's rms is summed in sample order, as the
//! in-memory scoring does.

use std::fs::File;
use std::io::{self, BufReader, BufWriter, Read, Seek, Write};

use amrcomp_eval::eval::{Errors, RangeErrors};
use amrcomp_model::metrics::{theta_deg, wrap_err_deg};
use amrcomp_model::Output;

use crate::run_cycles::Cycles;
use crate::trace_io::Sample;

/// Spool buffer, bytes.
const BUF_BYTES: usize = 1 << 16;

/// Bytes a sample in the spool: three f64.
const SPOOL_BYTES: usize = 24;

/// Streams the scoring of one run; see the module doc.
pub struct Scorer {
    has_oracle: bool,
    spool: BufWriter<File>,
    n: usize,
    uncompensated: f64,
    prev_theta: f64,
    travel: f64,
    cycles: Cycles,
}

/// Max and rms of one range, accumulated in sample order.
struct RangeAcc {
    from: usize,
    comp: f64,
    sq: f64,
    oc: f64,
    oracle: f64,
}

impl RangeAcc {
    fn new(from: Option<usize>, n: usize) -> Option<RangeAcc> {
        from.filter(|&f| f < n).map(|from| RangeAcc { from, comp: 0.0, sq: 0.0, oc: 0.0, oracle: 0.0 })
    }

    /// Sample `i`'s errors: compensated (signed), offset-compensated and
    /// oracle (absolute).
    #[inline]
    fn push(&mut self, i: usize, rec: &[f64; 3]) {
        if i < self.from {
            return;
        }
        let [e, oc, oracle] = *rec;
        self.comp = self.comp.max(e.abs());
        self.sq += e.powi(2);
        self.oc = self.oc.max(oc);
        self.oracle = self.oracle.max(oracle);
    }

    fn result(&self, n: usize, has_oracle: bool) -> RangeErrors {
        RangeErrors {
            from_sample: self.from,
            compensated: self.comp,
            compensated_rms: (self.sq / (n - self.from) as f64).sqrt(),
            offset_compensated: self.oc,
            oracle: has_oracle.then_some(self.oracle),
        }
    }
}

impl Scorer {
    /// A scorer for a trace with the true angle; `has_oracle` when its
    /// samples carry the true offsets and amplitudes too.
    ///
    /// # Errors
    /// The spool cannot be created.
    pub fn new(has_oracle: bool) -> io::Result<Scorer> {
        let spool = BufWriter::with_capacity(BUF_BYTES, tempfile::tempfile()?);
        Ok(Scorer { has_oracle, spool, n: 0, uncompensated: 0.0, prev_theta: 0.0, travel: 0.0, cycles: Cycles::new()? })
    }

    /// One sample (with its true angle) and the calibrator's output for it.
    ///
    /// # Errors
    /// The spool cannot be written.
    #[inline]
    pub fn push(&mut self, s: &Sample, o: &Output) -> io::Result<()> {
        let truth = s.theta_deg.unwrap_or(0.0);
        let raw = theta_deg(s.vout1, s.vout2);
        self.uncompensated = self.uncompensated.max(wrap_err_deg(raw, truth).abs());
        let oc = theta_deg(o.vout1c, o.vout2c);
        let oracle = match (self.has_oracle, s.truth) {
            (true, Some(t)) => theta_deg((s.vout1 - t[0]) / t[2], (s.vout2 - t[1]) / t[3]),
            _ => o.theta_deg,
        };
        // Cycles as settle::cycle_starts counts them.
        if self.n == 0 {
            self.cycles.open(0)?;
        } else {
            self.travel += (2.0 * wrap_err_deg(truth, self.prev_theta)).abs();
            if self.travel >= 360.0 * self.cycles.len() as f64 {
                self.cycles.open(self.n)?;
            }
        }
        self.prev_theta = truth;
        let e = wrap_err_deg(o.theta_deg, truth);
        let e_oracle = wrap_err_deg(oracle, truth).abs();
        self.cycles.visit(e.abs(), e_oracle);
        let mut rec = [0u8; SPOOL_BYTES];
        for (k, v) in [e, wrap_err_deg(oc, truth).abs(), e_oracle].into_iter().enumerate() {
            rec[8 * k..8 * k + 8].copy_from_slice(&v.to_le_bytes());
        }
        self.spool.write_all(&rec)?;
        self.n += 1;
        Ok(())
    }

    /// The scores, as [`amrcomp_eval::eval::errors`] gives them, after the
    /// second pass over the spool. `None` for a run of no sample.
    ///
    /// # Errors
    /// The spool cannot be read back.
    pub fn finish(self, converged_at: Option<u64>) -> io::Result<Option<Errors>> {
        let n = self.n;
        if n == 0 {
            return Ok(None);
        }
        // Without an oracle, each cycle is scored against the run's own
        // steady state (the median of the second half's cycles).
        let reference = if self.has_oracle { "oracle" } else { "steady state" };
        let settle = self.cycles.finish(n, self.has_oracle)?;
        let settled_cycle = settle.settled.map(|s| s.0);
        let settled_at = settle.settled.map(|s| s.1);
        let mut ranges = [
            RangeAcc::new(settled_at, n),
            RangeAcc::new(settle.fifth_start, n),
            RangeAcc::new(Some(n / 2), n),
            RangeAcc::new(converged_at.map(|c| c as usize), n),
        ];
        let first = ranges.iter().flatten().map(|r| r.from).min().unwrap_or(n);
        let mut f = self.spool.into_inner().map_err(|e| e.into_error())?;
        f.seek(io::SeekFrom::Start((first * SPOOL_BYTES) as u64))?;
        let mut r = BufReader::with_capacity(BUF_BYTES, f);
        let mut b = [0u8; SPOOL_BYTES];
        for i in first..n {
            r.read_exact(&mut b)?;
            let v = |k: usize| f64::from_le_bytes(b[8 * k..8 * k + 8].try_into().expect("8 bytes"));
            let rec = [v(0), v(1), v(2)];
            for acc in ranges.iter_mut().flatten() {
                acc.push(i, &rec);
            }
        }
        let [after_settle, after_cycle_4, second_half, after_converged] =
            ranges.map(|r| r.map(|r| r.result(n, self.has_oracle)));
        Ok(Some(Errors {
            uncompensated: self.uncompensated,
            settled_cycle,
            settled_at_sample: settled_at,
            settle_reference: reference,
            after_settle,
            after_cycle_4,
            second_half,
            after_converged,
        }))
    }
}
