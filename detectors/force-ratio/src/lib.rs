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
//! | `noise_window_s` | s | 4.0 | released period that measures the noise n_i (§III-A) |
//! | `noise_margin_n` | N | 0.05 | α_s = f_0 = n_i + 0.05 N (§III-A) |
//! | `min_delta_n` | N | 0.01 | the change floor when no released period was seen (ours) |
//!
//! **The change floor α_s.** The paper sets α_s = f_0 and reads it as "a change in
//! grasping force between t and t + 1 larger than f_0 indicates slip" (§III-A). So a
//! tick whose |Δf_y| and |Δf_z| are both below α_s is no decision (stable): without
//! this, sensor noise alone makes Δf_y/Δf_z negative on about half the ticks. The
//! detector measures n_i itself, exactly as the force search measures f_0: the largest
//! |f_z| over the first `noise_window_s` of the released (idle) phase. |Δf_z| below
//! the floor is floored at it (keeping its sign), so the ratio never divides by zero.
//!
//! Deviation, stated: the paper does not say how Δf_z ≈ 0 is handled; flooring the
//! denominator is ours, as is `min_delta_n` for pipelines that never see a released
//! phase (about 2.5 σ of the simulated fingertip's calibrated tick-to-tick noise).

use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    Estimates, Lifecycle, Provision, ReleasedNoise, Requirement, SlipDetector, SlipEstimate,
    SlipState, StageError, StartContext, TactileFrame, TaskPhase, TickContext,
};
use serde::{Deserialize, Serialize};

const MAX_FINGERS: usize = 5;

/// The Δf_y/Δf_z slip detector (`force_ratio`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ForceRatioDetector {
    /// o_s: slip when Δf_y/Δf_z falls below it (default 0).
    pub threshold: f64,
    /// Released period that measures the noise n_i, s (default 4 s).
    pub noise_window_s: f64,
    /// α_s = n_i + this margin, N (default 0.05 N).
    pub noise_margin_n: f64,
    /// The change floor when no released period was seen, N (default 0.01 N).
    pub min_delta_n: f64,
    #[serde(skip)]
    last: [Option<(f64, f64)>; MAX_FINGERS],
    #[serde(skip)]
    noise: ReleasedNoise,
}

impl Default for ForceRatioDetector {
    fn default() -> Self {
        ForceRatioDetector {
            threshold: 0.0,
            noise_window_s: 4.0,
            noise_margin_n: 0.05,
            min_delta_n: 0.01,
            last: [None; MAX_FINGERS],
            noise: ReleasedNoise::new(4.0),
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
            "noise_window_s",
            "s",
            4.0,
            0.0,
            60.0,
            "released period measuring the noise n_i",
        ),
        ParamSpec::float("noise_margin_n", "N", 0.05, 0.0, 10.0, "α_s = n_i + margin"),
        ParamSpec::float(
            "min_delta_n",
            "N",
            0.01,
            0.0,
            10.0,
            "change floor without a released period",
        ),
    ];

    /// α_s: the change floor in use, N (n_i + margin once a released period was seen).
    pub fn change_floor_n(&self) -> f64 {
        self.noise
            .floor(self.noise_margin_n)
            .unwrap_or(self.min_delta_n)
    }

    /// The ratio and the slip decision for one finger's change (Δf_y, Δf_z).
    /// Returns `None` when both changes are below the change floor α_s.
    pub fn judge(&self, d_fy: f64, d_fz: f64) -> Option<(f64, bool)> {
        let floor = self.change_floor_n();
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
    fn start(&mut self, _ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        self.noise = ReleasedNoise::new(self.noise_window_s);
        Ok(())
    }

    fn reset(&mut self) {
        self.last = [None; MAX_FINGERS];
        self.noise.reset();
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
        if let Some(c) = estimates
            .contacts
            .first()
            .filter(|c| c.valid && ctx.task.phase == TaskPhase::Idle)
        {
            self.noise.observe(c.normal_n(), ctx.period);
        }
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
    equation: "s_c = 1 if Δf_y/Δf_z < o_s (changes below α_s = f_0 ignored); α_d = |Δf_y/Δf_z|",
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
