//! # gentlegrip-force-ratio
//!
//! The slip metric of *gentle-grasping-magnetic-sensors* (paper 000, §II-C, eq 2):
//! with f_y the tangential force along the lift direction and f_z the normal force
//! of a finger, between consecutive control ticks
//!
//! s_c = 1 when Δf_y / Δf_z < o_s, else 0,
//!
//! and α_d = |Δf_y / Δf_z| is exposed as the slip estimate's `metric` for the force
//! search (eq 5). While lifting, the load on the pad grows faster than the normal
//! force (ratio large and positive); when the object slips, the load it hangs on
//! the pad falls (Δf_y < 0) and the ratio turns negative.
//!
//! Sign convention: f_y here is the load the object hangs on the pad, which is
//! −y in gentlegrip's pad frame (the object pulls the pad down).
//!
//! | parameter | unit | default | meaning |
//! |---|---|---|---|
//! | `threshold` | 1 | 0.0 | o_s, "approaching zero" in the paper |
//! | `min_delta_n` | N | 0.01 | noise floor of the differences (our guard, see below) |
//!
//! Deviation, stated: the paper does not say how Δf_z ≈ 0 is handled. Here a
//! difference smaller than `min_delta_n` counts as no change: when both are below
//! it the finger is judged stable, and |Δf_z| is floored at `min_delta_n` (keeping
//! its sign) so the ratio never divides by zero. The default is about 2.5 σ of the
//! simulated fingertip's calibrated tick-to-tick noise.

use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    Estimates, Lifecycle, Provision, Requirement, SlipDetector, SlipEstimate, SlipState,
    StageError, TactileFrame, TickContext,
};
use serde::{Deserialize, Serialize};

const MAX_FINGERS: usize = 5;

/// The Δf_y/Δf_z slip detector (`force_ratio`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ForceRatioDetector {
    /// o_s: slip when Δf_y/Δf_z falls below it (default 0).
    pub threshold: f64,
    /// Differences below this are no change, N (default 0.01 N).
    pub min_delta_n: f64,
    #[serde(skip)]
    last: [Option<(f64, f64)>; MAX_FINGERS],
}

impl Default for ForceRatioDetector {
    fn default() -> Self {
        ForceRatioDetector {
            threshold: 0.0,
            min_delta_n: 0.01,
            last: [None; MAX_FINGERS],
        }
    }
}

impl ForceRatioDetector {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::float(
            "threshold",
            "1",
            0.0,
            -100.0,
            100.0,
            "o_s: slip when Δf_y/Δf_z < o_s",
        ),
        ParamSpec::float(
            "min_delta_n",
            "N",
            0.01,
            0.0,
            10.0,
            "noise floor of the force differences",
        ),
    ];

    /// The ratio and the slip decision for one finger's change (Δf_y, Δf_z).
    /// Returns `None` when both changes are below the noise floor.
    pub fn judge(&self, d_fy: f64, d_fz: f64) -> Option<(f64, bool)> {
        let floor = self.min_delta_n;
        if d_fy.abs() < floor && d_fz.abs() < floor {
            return None;
        }
        let denominator = if d_fz.abs() < floor.max(1e-12) {
            floor.max(1e-12).copysign(d_fz)
        } else {
            d_fz
        };
        let ratio = d_fy / denominator;
        Some((ratio, ratio < self.threshold))
    }
}

impl Lifecycle for ForceRatioDetector {
    fn reset(&mut self) {
        self.last = [None; MAX_FINGERS];
    }
}

#[typetag::serde(name = "force_ratio")]
impl SlipDetector for ForceRatioDetector {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Estimate(Provision::ContactForce)]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        _frame: &TactileFrame,
        estimates: &Estimates,
        slip: &mut [SlipEstimate],
    ) -> Result<(), StageError> {
        for (i, (c, out)) in estimates
            .contacts
            .iter()
            .zip(slip.iter_mut())
            .enumerate()
            .take(MAX_FINGERS)
        {
            if !c.valid {
                continue;
            }
            let (fy, fz) = (-c.force_n.y, c.force_n.z);
            if !c.in_contact {
                self.last[i] = Some((fy, fz));
                *out = SlipEstimate {
                    state: SlipState::NoContact,
                    metric: 0.0,
                    severity: 0.0,
                    confidence: 1.0,
                };
                continue;
            }
            let previous = self.last[i];
            if ctx.frame_fresh || previous.is_none() {
                self.last[i] = Some((fy, fz));
            }
            *out = match previous
                .filter(|_| ctx.frame_fresh)
                .and_then(|(py, pz)| self.judge(fy - py, fz - pz))
            {
                Some((ratio, slipping)) => SlipEstimate {
                    state: if slipping {
                        SlipState::Slipping
                    } else {
                        SlipState::Stable
                    },
                    metric: ratio.abs(),
                    severity: if slipping { 1.0 } else { 0.0 },
                    confidence: 1.0,
                },
                None => SlipEstimate {
                    state: SlipState::Stable,
                    metric: 0.0,
                    severity: 0.0,
                    confidence: 1.0,
                },
            };
        }
        Ok(())
    }
}

gentlegrip_core::register_plugin!(ForceRatioDetector, kind: Detector, name: "force_ratio",
    paper: "gentle-grasping-magnetic-sensors (§II-C, eq 2)",
    equation: "s_c = 1 if Δf_y/Δf_z < o_s; α_d = |Δf_y/Δf_z|",
    summary: "slip from the ratio of tangential to normal force changes",
    params: ForceRatioDetector::PARAMS);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn load_falling_is_slip_and_growing_is_not() {
        let d = ForceRatioDetector::default();
        assert_eq!(
            d.judge(0.05, 0.01),
            Some((5.0, false)),
            "lifting: load grows faster"
        );
        let (r, s) = d.judge(-0.05, 0.01).unwrap();
        assert!(s && r < 0.0, "slipping: the load falls");
    }

    #[test]
    fn tiny_changes_are_no_decision_and_never_divide_by_zero() {
        let d = ForceRatioDetector::default();
        assert_eq!(d.judge(0.001, 0.0), None);
        let (r, s) = d.judge(-0.05, 0.0).unwrap();
        assert!(r.is_finite() && s);
        let (r, _) = d.judge(0.05, -0.0).unwrap();
        assert!(r.is_finite());
    }
}
