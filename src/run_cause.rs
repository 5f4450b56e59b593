//! Why a run ends holding its factors, for the summary: the status word
//! says `no_coverage` when a window did not visit every sector, but the
//! coverage check only counts samples whose compensated radius is above
//! the minimum amplitude. When a bridge is much weaker than the other (a
//! 10:1 amplitude ratio) the samples near its peaks are `weak` and skipped,
//! so the window never covers a cycle although the rotor turns: the cause
//! is the weak signal, not the motion. [`HoldCause`] counts the weak
//! samples since the last factor update and names `weak` as the cause when
//! they are at least [`WEAK_SHARE`] of them.

use amrcomp_model::status;

/// Share of weak samples since the last update from which a
/// `no_coverage` hold is reported as caused by the weak signal. A window
/// that skips a whole sector's arc loses a few per cent of a cycle; noise
/// near the minimum radius makes a few isolated samples weak.
pub const WEAK_SHARE: f64 = 0.01;

/// Weak-sample counts over a run; see the module doc.
#[derive(Default)]
pub struct HoldCause {
    pub weak_samples: u64,
    weak_since_update: u64,
    since_update: u64,
}

impl HoldCause {
    /// One output sample's status word.
    #[inline]
    pub fn visit(&mut self, st: u16) {
        if st & status::UPDATED != 0 {
            self.weak_since_update = 0;
            self.since_update = 0;
        }
        let weak = u64::from(st & status::WEAK != 0);
        self.weak_samples += weak;
        self.weak_since_update += weak;
        self.since_update += 1;
    }

    /// The cause of the hold in the final status `last`: `weak`,
    /// `no_coverage` or `singular`; `None` when the run does not end in a
    /// hold.
    pub fn cause(&self, last: u16) -> Option<&'static str> {
        if last & status::HOLD == 0 {
            return None;
        }
        if last & status::NO_COVERAGE != 0 {
            let share = self.weak_since_update as f64 / self.since_update.max(1) as f64;
            return Some(if share >= WEAK_SHARE { "weak" } else { "no_coverage" });
        }
        Some(if last & status::SINGULAR != 0 { "singular" } else { "hold" })
    }

    /// The summary's line for the cause, if the run ends in a hold.
    pub fn describe(&self, last: u16, min_amplitude: &str) -> Option<String> {
        let c = self.cause(last)?;
        Some(match c {
            "weak" => format!(
                "weak signal: {} of the {} samples since the last update ({:.1} %) have a compensated radius below \
                 {min_amplitude} and are not counted for coverage (is one bridge much weaker than the other?)",
                self.weak_since_update,
                self.since_update,
                100.0 * self.weak_since_update as f64 / self.since_update.max(1) as f64
            ),
            "no_coverage" => "no_coverage: the last window did not see a full electrical cycle".to_string(),
            "singular" => "singular: the last window's sums were degenerate".to_string(),
            other => other.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NOCOV: u16 = status::HOLD | status::NO_COVERAGE;

    fn run(statuses: &[(u16, usize)]) -> HoldCause {
        let mut h = HoldCause::default();
        for &(s, n) in statuses {
            (0..n).for_each(|_| h.visit(s));
        }
        h
    }

    #[test]
    fn weak_share_since_the_last_update_names_the_cause() {
        // 1 % weak since the update: weak; just below: no_coverage.
        assert_eq!(run(&[(NOCOV, 99), (NOCOV | status::WEAK, 1)]).cause(NOCOV), Some("weak"));
        assert_eq!(run(&[(NOCOV, 100), (NOCOV | status::WEAK, 1)]).cause(NOCOV), Some("no_coverage"));
        // Weak samples before the last update do not count.
        let h = run(&[(NOCOV | status::WEAK, 50), (status::UPDATED, 1), (NOCOV, 99)]);
        assert_eq!((h.cause(NOCOV), h.weak_samples), (Some("no_coverage"), 50));
        // The update sample itself opens the count.
        assert_eq!(run(&[(status::UPDATED | status::WEAK, 1), (NOCOV, 99)]).cause(NOCOV), Some("weak"));
        assert_eq!(
            run(&[(status::HOLD | status::SINGULAR, 3)]).cause(status::HOLD | status::SINGULAR),
            Some("singular")
        );
        assert_eq!(run(&[(status::WEAK, 3)]).cause(status::CONVERGED), None);
    }
}
