//! The step gate (RTL: `hdl/rtl/step_gate.v`): a usable sample feeds the
//! estimator only once it lies at least `min_step` (|Δx| + |Δy|, compensated
//! units) from the last sample that did, so that near-identical points do
//! not form degenerate triples. A restart (an acquisition swap) forgets that
//! point; the next usable sample then passes.

/// The gate's state: the last point that passed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepGate {
    last: Option<(i64, i64)>,
}

impl StepGate {
    /// Forgets the last point (before this tick's sample).
    pub fn forget(&mut self) {
        self.last = None;
    }

    /// Takes in a usable sample `p`: whether it passes (and becomes the last
    /// point).
    pub fn pass(&mut self, p: (i64, i64), min_step: i64) -> bool {
        let pass = self.last.is_none_or(|q| (p.0 - q.0).abs() + (p.1 - q.1).abs() >= min_step);
        if pass {
            self.last = Some(p);
        }
        pass
    }
}
