//! Desired outputs with their derivatives.

use crate::InversionError;

/// A desired output y_d(t) and its derivatives, t in seconds.
pub trait Reference {
    /// The highest derivative [`Self::derivatives`] can give.
    fn max_order(&self) -> usize;

    /// y_d(t), ẏ_d(t), … into `out` (`out.len()` ≤ [`Self::max_order`] + 1).
    fn derivatives(&self, t_s: f64, out: &mut [f64]);
}

/// A rise from `from` to `to` over `duration_s` starting at `start_s`, with a
/// sinusoidal acceleration ÿ = A sin(2πτ/T), A = 2π(to − from)/T²: velocity
/// and acceleration are zero at both ends. The authors' reference for §3.4
/// (`sinusodial_acc` in their script: 0 to 10 over 2 s after 1 s of rest).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothRamp {
    /// When the rise starts, s.
    pub start_s: f64,
    /// How long it takes, s (> 0).
    pub duration_s: f64,
    /// Value before the rise.
    pub from: f64,
    /// Value after it.
    pub to: f64,
}

impl SmoothRamp {
    /// The authors' reference: 0 → 10 over 2 s after 1 s.
    pub fn paper002() -> Self {
        SmoothRamp {
            start_s: 1.0,
            duration_s: 2.0,
            from: 0.0,
            to: 10.0,
        }
    }

    /// Checks the parameters are finite with a positive duration.
    pub fn validate(&self) -> Result<(), InversionError> {
        if ![self.start_s, self.duration_s, self.from, self.to]
            .iter()
            .all(|v| v.is_finite())
        {
            return Err(InversionError::NonFinite {
                what: "the ramp's parameters",
            });
        }
        if self.duration_s <= 0.0 {
            return Err(InversionError::Grid {
                what: format!("ramp duration {} s: must be positive", self.duration_s),
            });
        }
        Ok(())
    }
}

impl Reference for SmoothRamp {
    fn max_order(&self) -> usize {
        2
    }

    fn derivatives(&self, t_s: f64, out: &mut [f64]) {
        use std::f64::consts::TAU;
        let t = self.duration_s;
        let tau = t_s - self.start_s;
        let (y, v, acc) = if tau <= 0.0 {
            (self.from, 0.0, 0.0)
        } else if tau >= t {
            (self.to, 0.0, 0.0)
        } else {
            let amp = (self.to - self.from) * TAU / (t * t);
            let w = TAU * tau / t;
            (
                self.from + amp * t / TAU * tau - amp * t * t / (TAU * TAU) * w.sin(),
                amp * t / TAU * (1.0 - w.cos()),
                amp * w.sin(),
            )
        };
        for (o, value) in out.iter_mut().zip([y, v, acc]) {
            *o = value;
        }
    }
}
