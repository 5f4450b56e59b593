//! A trace read on a thread of its own: blocks of samples are parsed on
//! that thread while the caller computes on the previous ones, so reading
//! and calibrating overlap on two cores. Memory stays bounded: at most
//! [`DEPTH`] blocks wait in the channel, and the caller hands the used
//! blocks back to be refilled.

use std::sync::mpsc::{self, Receiver, Sender, SyncSender};
use std::thread::JoinHandle;

use crate::trace_io::{Sample, TraceReader, BLOCK};
use crate::InputError;

/// Blocks parsed ahead of the caller.
pub const DEPTH: usize = 4;

/// The blocks of a trace, parsed ahead on a thread.
pub struct Blocks {
    rx: Receiver<Result<Vec<Sample>, InputError>>,
    back: Sender<Vec<Sample>>,
    thread: Option<JoinHandle<()>>,
}

impl Blocks {
    /// Starts reading `rdr` on a new thread.
    ///
    /// # Errors
    /// The thread cannot be started.
    pub fn spawn(mut rdr: TraceReader) -> std::io::Result<Blocks> {
        let (tx, rx): (SyncSender<Result<Vec<Sample>, InputError>>, _) = mpsc::sync_channel(DEPTH);
        let (back, back_rx) = mpsc::channel::<Vec<Sample>>();
        let body = move || loop {
            let mut b = back_rx.try_recv().unwrap_or_else(|_| Vec::with_capacity(BLOCK));
            match rdr.read_block(&mut b) {
                Ok(()) if b.is_empty() => return,
                Ok(()) => {
                    if tx.send(Ok(b)).is_err() {
                        return;
                    }
                }
                Err(e) => {
                    let _ = tx.send(Err(e));
                    return;
                }
            }
        };
        let thread = std::thread::Builder::new().name("amrcomp-read".into()).spawn(body)?;
        Ok(Blocks { rx, back, thread: Some(thread) })
    }

    /// The next block, in file order; `None` after the last.
    ///
    /// # Errors
    /// The reader's [`InputError`].
    pub fn next_block(&mut self) -> Result<Option<Vec<Sample>>, InputError> {
        match self.rx.recv() {
            Ok(r) => r.map(Some),
            Err(_) => {
                // The reader has ended; a panic there is a bug, passed on.
                if let Some(t) = self.thread.take() {
                    if let Err(p) = t.join() {
                        std::panic::resume_unwind(p);
                    }
                }
                Ok(None)
            }
        }
    }

    /// Hands a used block back to be refilled.
    pub fn recycle(&self, b: Vec<Sample>) {
        let _ = self.back.send(b);
    }
}
