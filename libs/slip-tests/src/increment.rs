//! The tangential-increment test of paper 001 (§III-B, Algorithm 1 lines 6–7 and
//! 12–13): slip when |f_T| grows by δ within Δt.

use gentlegrip_core::{ContactEstimate, ErrorKind, StageError};

/// The Δt-window increment test for every finger: one ring of past |f_T| per finger.
/// Built once (sized from the control period); real-time safe per tick.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TangentialIncrement {
    rings: Vec<Vec<f64>>,
    next: usize,
    filled: usize,
}

impl TangentialIncrement {
    /// Rings for `fingers` fingers holding `window_s` (s) of ticks at `period_s` (s).
    /// Allocates; call when the stage starts.
    pub fn new(fingers: usize, window_s: f64, period_s: f64) -> Result<Self, StageError> {
        if !(period_s > 0.0 && window_s > 0.0) {
            return Err(StageError::new(
                ErrorKind::OutOfRange,
                "the increment window and the control period must be positive",
            ));
        }
        let n = ((window_s / period_s).round() as usize).max(1);
        Ok(TangentialIncrement {
            rings: vec![vec![0.0; n]; fingers],
            next: 0,
            filled: 0,
        })
    }

    /// Push this tick's |f_T| per finger (missing fingers, invalid estimates and
    /// fingers out of contact count as 0 N) and return, per finger through `out`, the
    /// relative increment over the window and whether it counts as slip:
    /// Δ ≥ max(`fraction` · |f_T(t − Δt)|, `min_increase_n`) (N). Before the window has
    /// filled, nothing is slip.
    pub fn update(
        &mut self,
        contacts: &[ContactEstimate],
        fraction: f64,
        min_increase_n: f64,
        mut out: impl FnMut(usize, f64, bool),
    ) {
        let Some(len) = self.rings.first().map(Vec::len) else {
            return;
        };
        let full = self.filled == len;
        for (i, ring) in self.rings.iter_mut().enumerate() {
            let now = contacts
                .get(i)
                .filter(|c| c.valid && c.in_contact)
                .map_or(0.0, ContactEstimate::tangential_n);
            let then = ring[self.next];
            ring[self.next] = now;
            let rise = now - then;
            let relative = if then > 0.0 { rise / then } else { 0.0 };
            let slip = full && rise >= (fraction * then).max(min_increase_n);
            out(i, relative, slip);
        }
        self.next = (self.next + 1) % len;
        self.filled = (self.filled + 1).min(len);
    }

    /// Forget the history. Real-time safe.
    pub fn reset(&mut self) {
        self.rings.iter_mut().for_each(|r| r.fill(0.0));
        self.next = 0;
        self.filled = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn contact(ft: f64, fn_: f64) -> ContactEstimate {
        let mut c = ContactEstimate::default();
        c.set_force(Vector3::new(0.0, ft, fn_), 0.05);
        c
    }

    #[test]
    fn a_five_percent_rise_within_the_window_is_slip() {
        let mut inc = TangentialIncrement::new(1, 0.3, 0.02).unwrap();
        let mut seen = Vec::new();
        // 15 ticks at 1.0 N fill the window; then 1.04 N (4 %) is not slip, 1.06 N is.
        for k in 0..17 {
            let ft = match k {
                15 => 1.04,
                16 => 1.06,
                _ => 1.0,
            };
            inc.update(&[contact(ft, 3.0)], 0.05, 0.05, |_, _, s| seen.push(s));
        }
        assert!(!seen[..16].iter().any(|&s| s), "{seen:?}");
        assert!(seen[16]);
    }

    #[test]
    fn tiny_loads_need_the_absolute_floor() {
        let mut inc = TangentialIncrement::new(1, 0.1, 0.02).unwrap();
        let mut last = false;
        for k in 0..10 {
            let ft = if k < 5 { 0.01 } else { 0.03 }; // +200 %, but only 20 mN
            inc.update(&[contact(ft, 3.0)], 0.05, 0.05, |_, _, s| last = s);
        }
        assert!(!last);
    }

    #[test]
    fn a_reset_empties_the_window() {
        let mut inc = TangentialIncrement::new(1, 0.04, 0.02).unwrap();
        let mut last = false;
        for ft in [1.0, 1.0, 2.0] {
            inc.update(&[contact(ft, 3.0)], 0.05, 0.05, |_, _, s| last = s);
        }
        assert!(last, "a doubling after a full window is slip");
        inc.reset();
        inc.update(&[contact(2.0, 3.0)], 0.05, 0.05, |_, _, s| last = s);
        assert!(!last, "no slip before the window fills again");
    }

    #[test]
    fn a_window_or_period_that_is_not_positive_is_refused() {
        assert!(TangentialIncrement::new(3, 0.0, 0.02).is_err());
        assert!(TangentialIncrement::new(3, 0.3, 0.0).is_err());
        assert!(TangentialIncrement::new(3, f64::NAN, 0.02).is_err());
    }
}
