//! A trace read on threads of its own, while the caller computes on the
//! blocks already read, so reading and calibrating overlap.
//!
//! * A CSV trace is cut into pieces of whole lines on one thread
//!   ([`CsvReader::next_piece`]) and the pieces are parsed side by side on
//!   [`workers`] threads; the blocks come back to the caller in file order
//!   (each numbered, put back in order here), and the first error in the
//!   file is the one reported.
//! * Any other trace (`.npy`, or a CSV trace the csv crate's reader reads
//!   from some line on) is read a block at a time on the one thread.
//!
//! Memory stays bounded: at most [`IN_FLIGHT`] blocks are read ahead of
//! the caller (a token is taken for each and given back when the caller
//! has it), and the caller hands the used blocks back to be refilled.

use std::collections::BTreeMap;
use std::sync::mpsc::{self, Receiver, SyncSender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use crate::field_cache::ColumnCaches;
use crate::trace_csv::{no_samples, CsvReader, Piece};
use crate::trace_io::{Sample, TraceReader, BLOCK};
use crate::InputError;

/// Blocks read ahead of the caller.
pub const IN_FLIGHT: usize = 8;

type Numbered = (u64, Result<Vec<Sample>, InputError>);

/// Parsing threads for a CSV trace: the cores there are, at most four.
pub fn workers() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, 4)
}

/// The blocks of a trace, read ahead on threads of their own.
pub struct Blocks {
    rx: Receiver<Numbered>,
    tokens: SyncSender<()>,
    early: BTreeMap<u64, Result<Vec<Sample>, InputError>>,
    next: u64,
    delivered: u64,
    /// A CSV trace's name, for "no samples" when no piece had one.
    csv_shown: Option<String>,
    pool: Arc<Mutex<Vec<Vec<Sample>>>>,
    threads: Vec<JoinHandle<()>>,
}

/// Takes a block from the pool, or a new one.
fn take(pool: &Mutex<Vec<Vec<Sample>>>) -> Vec<Sample> {
    let mut b = pool.lock().map_or(None, |mut p| p.pop()).unwrap_or_else(|| Vec::with_capacity(BLOCK));
    b.clear();
    b
}

impl Blocks {
    /// Starts reading `rdr` on new threads.
    ///
    /// # Errors
    /// A thread cannot be started.
    pub fn spawn(rdr: TraceReader) -> std::io::Result<Blocks> {
        let (tx, rx) = mpsc::sync_channel::<Numbered>(IN_FLIGHT);
        let (tokens, tokens_rx) = mpsc::sync_channel::<()>(IN_FLIGHT);
        for _ in 0..IN_FLIGHT {
            tokens.send(()).expect("the channel holds IN_FLIGHT tokens");
        }
        let pool = Arc::new(Mutex::new(Vec::new()));
        let mut threads = Vec::new();
        let csv_shown = match rdr.into_csv() {
            Ok(csv) => {
                let shown = csv.shown().to_string();
                threads = spawn_csv(csv, &tx, tokens_rx, &pool)?;
                Some(shown)
            }
            Err(mut rdr) => {
                let pool = Arc::clone(&pool);
                let body = move || {
                    for seq in 0.. {
                        if tokens_rx.recv().is_err() {
                            return;
                        }
                        let mut b = take(&pool);
                        match rdr.read_block(&mut b) {
                            Ok(()) if b.is_empty() => return,
                            Ok(()) => {
                                if tx.send((seq, Ok(b))).is_err() {
                                    return;
                                }
                            }
                            Err(e) => {
                                let _ = tx.send((seq, Err(e)));
                                return;
                            }
                        }
                    }
                };
                threads.push(std::thread::Builder::new().name("amrcomp-read".into()).spawn(body)?);
                None
            }
        };
        Ok(Blocks { rx, tokens, early: BTreeMap::new(), next: 0, delivered: 0, csv_shown, pool, threads })
    }

    /// The next block, in file order; `None` after the last.
    ///
    /// # Errors
    /// The reader's [`InputError`], the first in the file.
    pub fn next_block(&mut self) -> Result<Option<Vec<Sample>>, InputError> {
        loop {
            if let Some(r) = self.early.remove(&self.next) {
                self.next += 1;
                let _ = self.tokens.send(());
                let b = r?;
                self.delivered += b.len() as u64;
                return Ok(Some(b));
            }
            match self.rx.recv() {
                Ok((seq, r)) => {
                    self.early.insert(seq, r);
                }
                Err(_) => {
                    // Every thread has ended; a panic there is a bug, passed on.
                    for t in self.threads.drain(..) {
                        if let Err(p) = t.join() {
                            std::panic::resume_unwind(p);
                        }
                    }
                    assert!(self.early.is_empty(), "a block is missing before block {}", self.next);
                    return match &self.csv_shown {
                        Some(shown) if self.delivered == 0 => Err(no_samples(shown)),
                        _ => Ok(None),
                    };
                }
            }
        }
    }

    /// Hands a used block back to be refilled.
    pub fn recycle(&self, b: Vec<Sample>) {
        if let Ok(mut p) = self.pool.lock() {
            if p.len() < IN_FLIGHT {
                p.push(b);
            }
        }
    }
}

/// The cutting thread and the parsing threads of a CSV trace.
fn spawn_csv(
    mut csv: Box<CsvReader>,
    tx: &SyncSender<Numbered>,
    tokens: Receiver<()>,
    pool: &Arc<Mutex<Vec<Vec<Sample>>>>,
) -> std::io::Result<Vec<JoinHandle<()>>> {
    let n = workers();
    let (jobs_tx, jobs_rx) = mpsc::sync_channel::<(u64, Vec<u8>, u64)>(n);
    let jobs_rx = Arc::new(Mutex::new(jobs_rx));
    let mut threads = Vec::with_capacity(n + 1);
    for i in 0..n {
        let (jobs, tx, pool, parser) = (Arc::clone(&jobs_rx), tx.clone(), Arc::clone(pool), csv.parser());
        let body = move || {
            let mut cache = ColumnCaches::default();
            loop {
                let job = jobs.lock().map_or(None, |j| j.recv().ok());
                let Some((seq, bytes, first)) = job else { return };
                let mut b = take(&pool);
                let r = parser.parse(&bytes, first, &mut b, &mut cache).map(|()| b);
                if tx.send((seq, r)).is_err() {
                    return;
                }
            }
        };
        threads.push(std::thread::Builder::new().name(format!("amrcomp-parse-{i}")).spawn(body)?);
    }
    let tx = tx.clone();
    let body = move || {
        for seq in 0.. {
            if tokens.recv().is_err() {
                return;
            }
            let sent = match csv.next_piece(BLOCK) {
                Ok(Piece::Lines(bytes, first)) => jobs_tx.send((seq, bytes, first)).is_ok(),
                Ok(Piece::Samples(s)) => tx.send((seq, Ok(s))).is_ok(),
                Ok(Piece::End) => return,
                Err(e) => {
                    let _ = tx.send((seq, Err(e)));
                    return;
                }
            };
            if !sent {
                return;
            }
        }
    };
    threads.push(std::thread::Builder::new().name("amrcomp-read".into()).spawn(body)?);
    Ok(threads)
}

#[cfg(test)]
mod tests {
    use std::fmt::Write;

    use super::Blocks;
    use crate::trace_io::TraceReader;

    /// Every vout1 of the file at `text`, in the order the blocks gave
    /// them, through the threads; or the error's message.
    fn through_blocks(text: &str) -> Result<Vec<f64>, String> {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let path = dir.path().join("t.csv");
        std::fs::write(&path, text).expect("write the trace");
        let shown = path.display().to_string();
        let msg = |e: crate::InputError| e.0.replace(&shown, "t.csv");
        let rdr = TraceReader::open(&path, &amrcomp_model::Adc::default()).map_err(msg)?;
        let mut blocks = Blocks::spawn(rdr).expect("threads start");
        let mut got = Vec::new();
        while let Some(b) = blocks.next_block().map_err(msg)? {
            got.extend(b.iter().map(|s| s.vout1));
            blocks.recycle(b);
        }
        Ok(got)
    }

    /// 150 000 lines (about 2 MB: eight pieces, parsed side by side) come
    /// back in file order, across a switch to the csv crate's reader (a
    /// quoted field) and back to no switch at all.
    #[test]
    fn pieces_come_back_in_file_order() {
        for quote_at in [None, Some(90_000)] {
            let mut text = String::from("vout1,vout2\n");
            for i in 0..150_000u32 {
                if Some(i) == quote_at {
                    let _ = writeln!(text, "\"{i}\",0.5");
                } else {
                    let _ = writeln!(text, "{i},0.5");
                }
            }
            let got = through_blocks(&text).expect("a sound trace");
            assert_eq!(got.len(), 150_000);
            assert!(got.iter().enumerate().all(|(i, &v)| v == i as f64), "out of order (quote at {quote_at:?})");
        }
    }

    /// Of two bad lines in different pieces, the first in the file is the
    /// one named, whichever thread finished first; a file of blank lines
    /// over several pieces has no samples.
    #[test]
    fn the_first_error_in_the_file_is_the_one_reported() {
        let mut text = String::from("vout1,vout2\n");
        for i in 2..150_000u32 {
            text.push_str(if i == 70_000 {
                "1,x\n"
            } else if i == 140_000 {
                "1,2,3\n"
            } else {
                "1,2\n"
            });
        }
        assert_eq!(through_blocks(&text), Err("t.csv: line 70000: column `vout2`: `x` is not a number".into()));
        let blank = format!("vout1,vout2\n{}", " ,\n".repeat(300_000));
        assert_eq!(through_blocks(&blank), Err("t.csv: no samples after the header".into()));
    }
}
