//! The scoring of `amrcomp run` on a thread of its own: the main thread
//! steps the calibrator and writes the outputs, and hands each block of
//! samples with its outputs over; this thread scores them in order
//! ([`Scorer::push`], three `atan2` and a spool record a sample) and hands
//! the two vectors back to be refilled. The scores are the same numbers:
//! one scorer sees every sample in order, as before. At most [`DEPTH`]
//! blocks wait.

use std::io;
use std::sync::mpsc::{self, Receiver, SyncSender};
use std::thread::JoinHandle;

use amrcomp_model::Output;

use crate::run_score::Scorer;
use crate::trace_io::Sample;

/// Blocks handed over and not yet scored.
const DEPTH: usize = 4;

/// A block of samples and their outputs.
pub type Scored = (Vec<Sample>, Vec<Output>);

/// The scoring thread.
pub struct ScoreThread {
    tx: SyncSender<Scored>,
    back: Receiver<Scored>,
    /// `None` once its error was taken.
    thread: Option<JoinHandle<io::Result<Scorer>>>,
}

impl ScoreThread {
    /// Starts scoring on a new thread.
    ///
    /// # Errors
    /// The thread cannot be started.
    pub fn spawn(mut sc: Scorer) -> io::Result<ScoreThread> {
        let (tx, rx) = mpsc::sync_channel::<Scored>(DEPTH);
        let (back_tx, back) = mpsc::sync_channel::<Scored>(DEPTH + 2);
        let body = move || {
            for (samples, outs) in rx {
                for (s, o) in samples.iter().zip(&outs) {
                    sc.push(s, o)?;
                }
                // The caller may have stopped taking vectors back; they are dropped then.
                let _ = back_tx.try_send((samples, outs));
            }
            Ok(sc)
        };
        let thread = std::thread::Builder::new().name("amrcomp-score".into()).spawn(body)?;
        Ok(ScoreThread { tx, back, thread: Some(thread) })
    }

    /// Hands a block and its outputs over; the vectors of a block already
    /// scored, if one is back, to be refilled.
    ///
    /// # Errors
    /// The spool could not be written (the thread has stopped).
    pub fn push(&mut self, samples: Vec<Sample>, outs: Vec<Output>) -> io::Result<Option<Scored>> {
        if self.tx.send((samples, outs)).is_err() {
            // The thread stopped on an error: wait for it and report it.
            return Err(self.thread.take().map_or_else(|| io::Error::other("the scoring thread stopped"), stopped));
        }
        Ok(self.back.try_recv().ok())
    }

    /// Waits for every block to be scored; the scorer.
    ///
    /// # Errors
    /// The spool could not be written.
    pub fn finish(self) -> io::Result<Scorer> {
        drop(self.tx);
        match self.thread.map(JoinHandle::join) {
            Some(Ok(r)) => r,
            Some(Err(p)) => std::panic::resume_unwind(p),
            None => Err(io::Error::other("the scoring thread stopped")),
        }
    }
}

/// The error a stopped scoring thread returned.
fn stopped(t: JoinHandle<io::Result<Scorer>>) -> io::Error {
    match t.join() {
        Ok(Err(e)) => e,
        Ok(Ok(_)) => io::Error::other("the scoring thread stopped"),
        Err(p) => std::panic::resume_unwind(p),
    }
}
