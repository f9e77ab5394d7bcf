//! # gentlegrip-tangential-increment
//!
//! Slip detection of *kaboli-deformable-dynamic-com* (paper 001, §III-B, Algorithm 1
//! lines 6–7 and 25):
//!
//! 1. **Tangential increment** (before the friction coefficient is known): finger i
//!    slips when its tangential force grows by more than δ within Δt,
//!    |f_T,i(t)| − |f_T,i(t − Δt)| ≥ δ · |f_T,i(t − Δt)|, with δ = 5 % and Δt = 300 ms.
//! 2. **Friction cone** (once μ_i is known, from the object belief that the
//!    `friction_weight` estimator fills at the first slip): finger i slips when
//!    |f_T,i| / |f_N,i| ≥ μ_i.
//!
//! The slip estimate's `metric` is the force ratio |f_T|/|f_N| (0 without contact)
//! and its `severity` the relative increment over Δt.
//!
//! | parameter | unit | default | source |
//! |---|---|---|---|
//! | `increment_fraction` | 1 | 0.05 | δ = 5 % (§IV-B) |
//! | `window_s` | s | 0.3 | Δt = 300 ms (§IV-B) |
//! | `min_increase_n` | N | 0.05 | ours: smallest increase that counts |
//! | `contact_threshold_n` | N | 0.05 | ours: below it a finger has no contact and no ratio |
//!
//! Deviations, stated: a relative increment is undefined at zero load and noise makes
//! it huge at tiny loads, so an increase must also exceed `min_increase_n` (about six
//! σ of the filtered simulated OptoForce noise). A finger whose normal force is at or
//! below `contact_threshold_n` (including zero or negative readings) reports no
//! contact: no ratio is formed, so nothing divides by zero.

use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    BeliefValue, ContactEstimate, ErrorKind, Estimates, Lifecycle, Provision, Requirement,
    SlipDetector, SlipEstimate, SlipState, StageError, StartContext, TactileFrame, TickContext,
};
use serde::{Deserialize, Serialize};

/// |f_T| / |f_N| when the finger presses (f_N above `threshold_n`); `None` otherwise.
/// Never divides by zero or by a negative reading.
pub fn force_ratio(tangential_n: f64, normal_n: f64, threshold_n: f64) -> Option<f64> {
    (normal_n.is_finite() && tangential_n.is_finite() && normal_n > threshold_n.max(0.0))
        .then(|| tangential_n.abs() / normal_n)
}

/// |f_T| / |f_N| of a contact estimate written this tick, when it presses (see
/// [`force_ratio`]); `None` for an invalid estimate or no contact.
pub fn contact_ratio(c: &ContactEstimate, threshold_n: f64) -> Option<f64> {
    c.valid
        .then(|| force_ratio(c.tangential_n(), c.normal_n(), threshold_n))
        .flatten()
}

/// The friction-cone slip test (Algorithm 1 line 25): |f_T|/|f_N| ≥ μ_i, once μ_i is known.
pub fn outside_cone(c: &ContactEstimate, mu: Option<&BeliefValue>, threshold_n: f64) -> bool {
    matches!(
        (contact_ratio(c, threshold_n), mu.and_then(BeliefValue::get)),
        (Some(r), Some(m)) if r >= m
    )
}

/// The Δt-window increment test for every finger: one ring of past |f_T| per finger.
/// Built once (sized from the control period); real-time safe per tick.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TangentialIncrement {
    rings: Vec<Vec<f64>>,
    next: usize,
    filled: usize,
}

impl TangentialIncrement {
    /// Rings for `fingers` fingers holding `window_s` of ticks at `period_s`.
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

    /// Push this tick's |f_T| per finger (missing fingers count as 0) and return, per
    /// finger through `out`, the relative increment over the window and whether it
    /// counts as slip: Δ ≥ max(δ · |f_T(t − Δt)|, `min_increase_n`). Before the window
    /// has filled, nothing is slip.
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

    /// Forget the history.
    pub fn reset(&mut self) {
        self.rings.iter_mut().for_each(|r| r.fill(0.0));
        self.next = 0;
        self.filled = 0;
    }
}

/// The detector (`tangential_increment`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TangentialIncrementDetector {
    /// δ, the relative increase that signals slip (default 0.05).
    pub increment_fraction: f64,
    /// Δt, s (default 0.3 s).
    pub window_s: f64,
    /// Smallest absolute increase that counts, N (default 0.05 N).
    pub min_increase_n: f64,
    /// Normal force at or below which a finger has no contact, N (default 0.05 N).
    pub contact_threshold_n: f64,
    #[serde(skip)]
    increments: TangentialIncrement,
}

impl Default for TangentialIncrementDetector {
    fn default() -> Self {
        TangentialIncrementDetector {
            increment_fraction: 0.05,
            window_s: 0.3,
            min_increase_n: 0.05,
            contact_threshold_n: 0.05,
            increments: TangentialIncrement::default(),
        }
    }
}

impl TangentialIncrementDetector {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::float(
            "increment_fraction",
            "1",
            0.05,
            0.0,
            10.0,
            "δ: relative increase of |f_T| that signals slip",
        ),
        ParamSpec::float("window_s", "s", 0.3, 0.001, 10.0, "Δt of the increment"),
        ParamSpec::float(
            "min_increase_n",
            "N",
            0.05,
            0.0,
            100.0,
            "smallest increase that counts",
        ),
        ParamSpec::float(
            "contact_threshold_n",
            "N",
            0.05,
            0.0,
            100.0,
            "no contact at or below this normal force",
        ),
    ];
}

impl Lifecycle for TangentialIncrementDetector {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        self.increments = TangentialIncrement::new(
            ctx.sensor.fingers,
            self.window_s,
            ctx.control_period.as_secs_f64(),
        )?;
        Ok(())
    }

    fn reset(&mut self) {
        self.increments.reset();
    }
}

#[typetag::serde(name = "tangential_increment")]
impl SlipDetector for TangentialIncrementDetector {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Estimate(Provision::ContactForce)]
    }

    fn process(
        &mut self,
        _ctx: &TickContext<'_>,
        _frame: &TactileFrame,
        estimates: &Estimates,
        slip: &mut [SlipEstimate],
    ) -> Result<(), StageError> {
        let threshold = self.contact_threshold_n;
        let contacts = &estimates.contacts;
        let friction = &estimates.belief.friction;
        self.increments.update(
            contacts,
            self.increment_fraction,
            self.min_increase_n,
            |i, relative, increment_slip| {
                let Some(out) = slip.get_mut(i) else {
                    return;
                };
                let Some(c) = contacts.get(i) else {
                    return;
                };
                let Some(ratio) = contact_ratio(c, threshold) else {
                    *out = SlipEstimate {
                        state: SlipState::NoContact,
                        metric: 0.0,
                        severity: 0.0,
                        confidence: 1.0,
                    };
                    return;
                };
                let cone_slip = outside_cone(c, friction.get(i), threshold);
                *out = SlipEstimate {
                    state: if increment_slip || cone_slip {
                        SlipState::Slipping
                    } else {
                        SlipState::Stable
                    },
                    metric: ratio,
                    severity: relative.max(0.0),
                    confidence: 1.0,
                };
            },
        );
        Ok(())
    }
}

gentlegrip_core::register_plugin!(TangentialIncrementDetector, kind: Detector,
    name: "tangential_increment",
    paper: "kaboli-deformable-dynamic-com (§III-B, Algorithm 1 lines 6-7, 25; δ = 5 %, Δt = 300 ms)",
    equation: "slip if |f_T(t)| − |f_T(t−Δt)| ≥ δ |f_T(t−Δt)|, or |f_T|/|f_N| ≥ μ_i once μ_i is known",
    summary: "slip from the growth of tangential force, then from the friction cone",
    params: TangentialIncrementDetector::PARAMS);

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
    fn zero_or_negative_normal_force_forms_no_ratio() {
        assert_eq!(force_ratio(1.0, 0.0, 0.05), None);
        assert_eq!(force_ratio(1.0, -2.0, 0.05), None);
        assert_eq!(force_ratio(1.0, f64::NAN, 0.05), None);
        assert_eq!(force_ratio(1.0, 0.04, 0.05), None);
        assert_eq!(force_ratio(1.0, 2.0, 0.05), Some(0.5));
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
}
