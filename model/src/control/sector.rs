//! Sector selection and rotation coverage.
//!
//! The compensated plane is cut into four quadrants centred on 0°, 90°,
//! 180° and 270° electrical, found from signs and |x| vs |y| (no atan2):
//!
//! | sector | condition                 | centre |
//! |--------|---------------------------|--------|
//! | 0      | x > 0 and \|x\| ≥ \|y\|     | 0°     |
//! | 1      | y > 0 and \|y\| > \|x\|     | 90°    |
//! | 2      | x ≤ 0 and \|x\| ≥ \|y\|     | 180°   |
//! | 3      | y ≤ 0 and \|y\| > \|x\|     | 270°   |
//!
//! (The point (0, 0) falls in sector 2; the estimator never sees it, since
//! it drops samples with a radius below the minimum amplitude.)
//!
//! Coverage: every move between neighbouring sectors steps an unwrapped
//! sector position by ±1 (0→1 is +1, 0→3 is −1). A jump across two sectors
//! is ambiguous (it happens when samples in between were skipped, or when
//! the input turns by more than 90° electrical per sample) and breaks the
//! count: a window with such a jump never counts as covering a cycle.
//! (Ignoring the jump instead would let a bridge stuck near zero, whose
//! samples go 0→1→2 and back 2→0 across the skipped weak centre, climb by
//! two sectors every half cycle.) Over a window the tracker keeps the
//! lowest and highest position reached, relative to the position at the
//! window's start. A window *covers a full electrical cycle* when
//! `max − min ≥ 5`: five boundary crossings in one sense span more than
//! 360°, while any motion confined to less than 360° (stand-still, a partial
//! sweep back and forth, a stuck bridge) can reach at most 4.

use num_traits::Signed;

/// Span of unwrapped sector positions that proves a full electrical cycle.
pub const FULL_CYCLE_SPAN: i32 = 5;

/// Sector (0..=3) of a point of the compensated plane.
///
/// ```
/// use amrcomp_model::control::sector::sector;
/// assert_eq!(sector(1.0, 0.2), 0);
/// assert_eq!(sector(0.2, 1.0), 1);
/// assert_eq!(sector(-1.0, 0.2), 2);
/// assert_eq!(sector(0.2, -1.0), 3);
/// assert_eq!(sector(-7i64, 7), 2);
/// ```
#[inline]
pub fn sector<T: Signed + PartialOrd + Copy>(x: T, y: T) -> u8 {
    if x.abs() >= y.abs() {
        if x > T::zero() {
            0
        } else {
            2
        }
    } else if y > T::zero() {
        1
    } else {
        3
    }
}

/// The unwrapped sector position tracker of one window.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Coverage {
    last: Option<u8>,
    pos: i32,
    min: i32,
    max: i32,
    broken: bool,
}

impl Coverage {
    /// Moves to sector `s`.
    #[inline]
    pub fn visit(&mut self, s: u8) {
        if let Some(l) = self.last {
            match (s + 4 - l) % 4 {
                1 => self.pos += 1,
                3 => self.pos -= 1,
                2 => self.broken = true,
                _ => {}
            }
            self.min = self.min.min(self.pos);
            self.max = self.max.max(self.pos);
        }
        self.last = Some(s);
    }

    /// Starts a new window: the span restarts from the current position,
    /// the last sector is kept so that a crossing at the boundary counts.
    pub fn restart(&mut self) {
        self.pos = 0;
        self.min = 0;
        self.max = 0;
        self.broken = false;
    }

    /// Span of positions reached in this window.
    pub fn span(&self) -> i32 {
        self.max - self.min
    }

    /// True when the window saw a jump across two sectors.
    pub fn broken(&self) -> bool {
        self.broken
    }

    /// True when the window covered a full electrical cycle without a jump.
    pub fn full_cycle(&self) -> bool {
        !self.broken && self.span() >= FULL_CYCLE_SPAN
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn span_of(deg: impl Iterator<Item = f64>) -> i32 {
        let mut c = Coverage::default();
        for d in deg {
            let p = d.to_radians();
            c.visit(sector(p.cos(), p.sin()));
        }
        c.span()
    }

    #[test]
    fn a_turn_and_a_quarter_in_either_sense_covers() {
        // Five crossings take at most a hair over 450°; from a sector centre, 406°.
        for start in (0..360).step_by(5) {
            let s0 = start as f64;
            assert!(span_of((0..=452).map(|d| s0 + d as f64)) >= FULL_CYCLE_SPAN, "start {start}");
            assert!(span_of((0..=452).map(|d| s0 - d as f64)) >= FULL_CYCLE_SPAN, "start {start}");
        }
        assert!(span_of((0..=406).map(|d| d as f64)) >= FULL_CYCLE_SPAN);
        assert!(span_of((0..=400).map(|d| d as f64)) < FULL_CYCLE_SPAN);
    }

    #[test]
    fn less_than_a_turn_never_covers_even_with_chatter() {
        for start in (0..360).step_by(7) {
            // Back and forth over 359°, with ±1° chatter at every step.
            let path = (0..3)
                .flat_map(|_| (0..359).chain((0..359).rev()))
                .flat_map(|d| [d as f64 - 1.0, d as f64 + 1.0, d as f64]);
            let s = span_of(path.map(|d| d + start as f64));
            assert!(s < FULL_CYCLE_SPAN, "start {start}: span {s}");
        }
    }

    #[test]
    fn jumps_across_two_sectors_break_the_window() {
        assert_eq!(span_of([0.0, 180.0, 0.0, 180.0].into_iter()), 0);
        // 0→1→2, jump back to 0, repeated: would climb without the rule.
        let mut c = Coverage::default();
        for _ in 0..10 {
            for d in [0.0f64, 60.0, 120.0, 170.0] {
                let p = d.to_radians();
                c.visit(sector(p.cos(), p.sin()));
            }
        }
        assert!(c.broken() && !c.full_cycle());
        c.restart();
        assert!(!c.broken());
    }
}
