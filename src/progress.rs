//! Progress of a long stream on standard error: an indicatif bar when
//! standard error is a terminal, otherwise one plain line every
//! [`PLAIN_PERIOD`] (none for a run shorter than that; the environment's
//! `AMRCOMP_PROGRESS_PERIOD_S` sets another interval), so a log or a CI
//! job shows that a long run is alive without filling up with bar frames.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// Interval of the plain progress lines, unless `AMRCOMP_PROGRESS_PERIOD_S`
/// (seconds, may be fractional) says otherwise.
pub const PLAIN_PERIOD: Duration = Duration::from_secs(5);

/// The interval of the plain lines: [`PLAIN_PERIOD`] or the environment's.
fn plain_period() -> Duration {
    std::env::var("AMRCOMP_PROGRESS_PERIOD_S")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s >= 0.0)
        .map_or(PLAIN_PERIOD, Duration::from_secs_f64)
}

/// Samples between two looks at the clock.
const CHECK_EVERY: u64 = 1 << 16;

/// The progress of one stream of samples.
pub struct Progress {
    bar: Option<ProgressBar>,
    what: &'static str,
    len: u64,
    start: Instant,
    last: Instant,
    next_check: u64,
    period: Duration,
}

impl Progress {
    /// Progress over `len` samples (0: unknown, e.g. standard input).
    pub fn new(len: u64, what: &'static str) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = if len > 0 { ProgressBar::new(len) } else { ProgressBar::no_length() };
            let template = if len > 0 {
                format!("{{elapsed}} [{{bar:40}}] {{pos}}/{{len}} samples {what}")
            } else {
                format!("{{elapsed}} {{pos}} samples {what}")
            };
            b.set_style(ProgressStyle::with_template(&template).unwrap_or(ProgressStyle::default_bar()));
            b
        });
        let now = Instant::now();
        Progress { bar, what, len, start: now, last: now, next_check: CHECK_EVERY, period: plain_period() }
    }

    /// `done` samples so far; cheap between checks.
    #[inline]
    pub fn tick(&mut self, done: u64) {
        if done < self.next_check {
            return;
        }
        self.next_check = done + CHECK_EVERY;
        if let Some(b) = &self.bar {
            b.set_position(done);
            return;
        }
        let now = Instant::now();
        if now.duration_since(self.last) < self.period {
            return;
        }
        self.last = now;
        let secs = now.duration_since(self.start).as_secs_f64();
        let rate = done as f64 / secs / 1e6;
        if self.len > 0 {
            let pct = 100.0 * done as f64 / self.len as f64;
            eprintln!("amrcomp: {}: {done} of {} samples ({pct:.0} %), {rate:.2} M samples/s", self.what, self.len);
        } else {
            eprintln!("amrcomp: {}: {done} samples, {rate:.2} M samples/s", self.what);
        }
    }

    /// Removes the bar (the plain lines need no end).
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// The progress of a count of steps done from several threads (the
/// exploration's points and syntheses): an indicatif bar on a terminal,
/// otherwise a plain line at most every [`PLAIN_PERIOD`], as [`Progress`].
pub struct Steps {
    bar: Option<ProgressBar>,
    what: &'static str,
    len: u64,
    done: AtomicU64,
    start: Instant,
    last: Mutex<Instant>,
    period: Duration,
}

impl Steps {
    /// Progress over `len` steps named `what` ("points").
    pub fn new(len: usize, what: &'static str) -> Steps {
        let len = len as u64;
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = ProgressBar::new(len);
            let template = format!("{{elapsed}} [{{bar:40}}] {{pos}}/{{len}} {what}");
            b.set_style(ProgressStyle::with_template(&template).unwrap_or(ProgressStyle::default_bar()));
            b
        });
        let now = Instant::now();
        Steps { bar, what, len, done: AtomicU64::new(0), start: now, last: Mutex::new(now), period: plain_period() }
    }

    /// One more step done (nothing to show for a count of none).
    pub fn inc(&self) {
        if self.len == 0 {
            return;
        }
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(b) = &self.bar {
            b.inc(1);
            return;
        }
        let now = Instant::now();
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        if now.duration_since(*last) < self.period {
            return;
        }
        *last = now;
        let secs = now.duration_since(self.start).as_secs_f64();
        let pct = 100.0 * done as f64 / self.len.max(1) as f64;
        eprintln!("amrcomp: explore: {done} of {} {} ({pct:.0} %), {secs:.0} s", self.len, self.what);
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
