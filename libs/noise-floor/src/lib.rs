//! # gentlegrip-noise-floor
//!
//! The released-state noise floor of a force signal.
//!
//! Paper 000 (*gentle-grasping-magnetic-sensors*, Algorithm 1, §III-A) sets its
//! initial force and its slip-change threshold from the same measurement: the
//! largest |f| the tactile sensor reports over the first seconds with the gripper
//! open, n_i, plus a small margin (f_0 = n_i + 0.05 N, and α_s = f_0). The force
//! search (`force_search`, f_0) and the force-ratio detector (`force_ratio`, α_s)
//! each keep a [`ReleasedNoise`] fed with finger 0's normal force over the idle ticks;
//! [`ReleasedNoise::floor_or`] is the value both use, with their own fallback for a
//! pipeline that never sees a released phase.
//!
//! Plain numbers in (newtons, a tick length), a number out; no plugin here.

use gentlegrip_core::Time;

/// The largest absolute value of a signal over its first `window` of released ticks.
/// Real-time safe: no allocation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReleasedNoise {
    window: Time,
    seen: Time,
    max_abs: f64,
}

impl ReleasedNoise {
    /// A floor measured over the first `window_s` seconds of released ticks.
    pub fn new(window_s: f64) -> Self {
        ReleasedNoise {
            window: Time::from_secs_f64(window_s),
            ..ReleasedNoise::default()
        }
    }

    /// Record one released tick of length `period` with value `value` (newtons).
    /// Ticks after the window, and non-finite values, are ignored.
    pub fn observe(&mut self, value: f64, period: Time) {
        if self.seen < self.window && value.is_finite() {
            self.max_abs = self.max_abs.max(value.abs());
            self.seen = self.seen.saturating_add(period);
        }
    }

    /// n_i + `margin`, once any released tick was seen; `None` before.
    pub fn floor(&self, margin: f64) -> Option<f64> {
        (self.seen > Time::ZERO).then_some(self.max_abs + margin)
    }

    /// n_i + `margin_n` once any released tick was seen, else `fallback_n` (newtons):
    /// f_0 of Algorithm 1, and α_s = f_0 of §III-A.
    pub fn floor_or(&self, margin_n: f64, fallback_n: f64) -> f64 {
        self.floor(margin_n).unwrap_or(fallback_n)
    }

    /// Forget what was seen (a new trial).
    pub fn reset(&mut self) {
        self.seen = Time::ZERO;
        self.max_abs = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_floor_is_the_largest_magnitude_in_the_window_plus_the_margin() {
        let mut n = ReleasedNoise::new(0.04);
        assert_eq!(n.floor(0.05), None);
        let tick = Time::from_millis(20);
        for v in [0.01, -0.03, 0.02] {
            n.observe(v, tick);
        }
        // The third sample falls after the 40 ms window.
        assert!((n.floor(0.05).unwrap_or(0.0) - 0.08).abs() < 1e-12);
        n.observe(f64::NAN, tick);
        n.reset();
        assert_eq!(n.floor(0.05), None);
        n.observe(0.5, tick);
        assert!((n.floor(0.0).unwrap_or(0.0) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn before_any_released_tick_the_fallback_is_used() {
        let mut n = ReleasedNoise::new(1.0);
        assert_eq!(n.floor_or(0.05, 0.1), 0.1);
        n.observe(0.02, Time::from_millis(20));
        assert!((n.floor_or(0.05, 0.1) - 0.07).abs() < 1e-12);
    }
}
