//! A whole-array call on the machine's two cores: the samples go through
//! two stages a block at a time, each stage on a thread of its own. The
//! output columns are fresh memory, and the kernel's first touch of each
//! page (its fault and zeroing) cost as much as the calibrator itself when
//! one thread did everything (the README's Python section has the numbers).

use std::ops::Range;
use std::sync::mpsc;
use std::thread;

/// Samples a block: a block's data stays in cache between the two threads.
pub const BLOCK: usize = 4096;

/// Blocks in flight between the stages, beyond the one each is working on.
const DEPTH: usize = 4;

/// Runs `first` on each block of the samples `0..n`, in order, and
/// `second` on each block with what `first` gave for it, in the same order,
/// on a second thread; returns when both are done. A call of one block or
/// less runs on the calling thread alone (a thread costs more than it saves
/// there). A panic in either stage ends both and is passed on.
pub fn two_stage<T: Send>(
    n: usize,
    mut first: impl FnMut(Range<usize>) -> T,
    mut second: impl FnMut(Range<usize>, T) + Send,
) {
    let blocks = (0..n).step_by(BLOCK).map(|s| s..n.min(s + BLOCK));
    if n <= BLOCK {
        for r in blocks {
            let t = first(r.clone());
            second(r, t);
        }
        return;
    }
    let (tx, rx) = mpsc::sync_channel::<(Range<usize>, T)>(DEPTH);
    thread::scope(|s| {
        s.spawn(move || {
            for (r, t) in rx {
                second(r, t);
            }
        });
        for r in blocks {
            let t = first(r.clone());
            // Err only when the second stage has stopped (it panicked: the
            // scope passes its panic on when it ends).
            if tx.send((r, t)).is_err() {
                break;
            }
        }
        drop(tx);
    });
}

/// Buffers handed back from the second stage to the first, so that a call
/// allocates a few blocks' buffers, not one a block (a block's outputs are
/// larger than the allocator's threshold for fresh pages).
pub struct Recycle<T> {
    tx: mpsc::Sender<Vec<T>>,
    rx: mpsc::Receiver<Vec<T>>,
}

impl<T> Recycle<T> {
    pub fn new() -> Self {
        let (tx, rx) = mpsc::channel();
        Recycle { tx, rx }
    }

    /// A buffer handed back, or a new one.
    pub fn take(&self) -> Vec<T> {
        self.rx.try_recv().unwrap_or_else(|_| Vec::with_capacity(BLOCK))
    }

    /// A handle for the second stage to hand buffers back with.
    pub fn giver(&self) -> mpsc::Sender<Vec<T>> {
        self.tx.clone()
    }
}
