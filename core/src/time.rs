//! The one time type of the workspace: monotonic integer nanoseconds.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::{Add, AddAssign, Sub};

/// A point on, or a span of, the monotonic clock, in integer nanoseconds.
///
/// Every timestamp in gentlegrip is a `Time`: sensor sample stamps, tick times,
/// ages, periods. Points count from an arbitrary epoch (the start of a simulation
/// or of a hardware runner); a difference of two points is a span of the same type.
/// Integer nanoseconds keep long runs exact (no drift from summing `f64` periods)
/// and make simulations bit-for-bit repeatable.
///
/// All operations are real-time safe (no allocation, no system calls).
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
#[serde(transparent)]
pub struct Time(u64);

impl Time {
    /// The epoch (zero nanoseconds).
    pub const ZERO: Time = Time(0);
    /// The largest representable time (about 584 years).
    pub const MAX: Time = Time(u64::MAX);

    /// From integer nanoseconds.
    pub const fn from_nanos(ns: u64) -> Self {
        Time(ns)
    }
    /// From integer microseconds.
    pub const fn from_micros(us: u64) -> Self {
        Time(us.saturating_mul(1_000))
    }
    /// From integer milliseconds.
    pub const fn from_millis(ms: u64) -> Self {
        Time(ms.saturating_mul(1_000_000))
    }
    /// From seconds; negative and NaN become zero, values beyond [`Time::MAX`] saturate.
    pub fn from_secs_f64(s: f64) -> Self {
        if s.is_nan() || s <= 0.0 {
            Time(0)
        } else {
            // `as` saturates for floats out of range.
            Time((s * 1e9).round() as u64)
        }
    }
    /// The period of a rate in hertz, rounded to the nanosecond; zero or invalid rates give [`Time::MAX`].
    pub fn period_of_hz(rate_hz: f64) -> Self {
        if rate_hz.is_finite() && rate_hz > 0.0 {
            Time::from_secs_f64(1.0 / rate_hz)
        } else {
            Time::MAX
        }
    }
    /// Integer nanoseconds.
    pub const fn as_nanos(self) -> u64 {
        self.0
    }
    /// Seconds as `f64`.
    pub fn as_secs_f64(self) -> f64 {
        self.0 as f64 * 1e-9
    }
    /// `self - earlier`, or zero if `earlier` is later.
    pub const fn saturating_sub(self, earlier: Time) -> Time {
        Time(self.0.saturating_sub(earlier.0))
    }
    /// `self + span`, saturating at [`Time::MAX`].
    pub const fn saturating_add(self, span: Time) -> Time {
        Time(self.0.saturating_add(span.0))
    }
}

impl Add for Time {
    type Output = Time;
    fn add(self, rhs: Time) -> Time {
        self.saturating_add(rhs)
    }
}

impl AddAssign for Time {
    fn add_assign(&mut self, rhs: Time) {
        *self = self.saturating_add(rhs);
    }
}

impl Sub for Time {
    type Output = Time;
    /// Saturating: a later point minus an earlier one; never underflows.
    fn sub(self, rhs: Time) -> Time {
        self.saturating_sub(rhs)
    }
}

impl fmt::Display for Time {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:.6} s", self.as_secs_f64())
    }
}

impl From<std::time::Duration> for Time {
    fn from(d: std::time::Duration) -> Self {
        Time(u64::try_from(d.as_nanos()).unwrap_or(u64::MAX))
    }
}

impl From<Time> for std::time::Duration {
    fn from(t: Time) -> Self {
        std::time::Duration::from_nanos(t.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_round_trip() {
        assert_eq!(Time::from_millis(20).as_nanos(), 20_000_000);
        assert_eq!(Time::from_secs_f64(0.02), Time::from_millis(20));
        assert_eq!(Time::period_of_hz(50.0), Time::from_millis(20));
        assert_eq!(Time::period_of_hz(0.0), Time::MAX);
        assert_eq!(Time::from_secs_f64(-1.0), Time::ZERO);
        assert_eq!(Time::from_secs_f64(f64::NAN), Time::ZERO);
        assert!((Time::from_micros(1500).as_secs_f64() - 0.0015).abs() < 1e-15);
    }

    #[test]
    fn arithmetic_saturates() {
        assert_eq!(Time::from_millis(1) - Time::from_millis(2), Time::ZERO);
        assert_eq!(Time::MAX + Time::from_millis(1), Time::MAX);
    }
}
