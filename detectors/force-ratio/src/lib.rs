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
//! Parameters, with units and defaults: [`ForceRatioParams`].
//!
//! **The change floor α_s.** The paper sets α_s = f_0 and reads it as "a change in
//! grasping force between t and t + 1 larger than f_0 indicates slip" (§III-A). So a
//! tick whose |Δf_y| and |Δf_z| are both below α_s is no decision (stable): without
//! this, sensor noise alone makes Δf_y/Δf_z negative on about half the ticks. The
//! detector measures n_i itself with the force search's floor
//! ([`gentlegrip_noise_floor::ReleasedNoise`]): the largest |f_z| of finger 0 over the
//! first `noise_window_s` of the released (idle) phase. |Δf_z| below the floor is
//! floored at it (keeping its sign), so the ratio never divides by zero.
//!
//! Deviation, stated: the paper does not say how Δf_z ≈ 0 is handled; flooring the
//! denominator is ours, as is `min_delta_n` for pipelines that never see a released
//! phase (about 2.5 σ of the simulated fingertip's calibrated tick-to-tick noise).

use gentlegrip_core::{
    BuildContext, DetectorParams, Estimates, Lifecycle, MAX_FINGERS, ParamsError, Provision,
    Requirement, SlipDetector, SlipEstimate, SlipState, StageError, StartContext, TactileFrame,
    TaskPhase, TickContext,
};
use gentlegrip_noise_floor::ReleasedNoise;

gentlegrip_core::params! {
    /// Parameters of [`ForceRatioDetector`] (`force_ratio`), paper 000 §II-C and §III-A.
    pub struct ForceRatioParams {
        /// o_s: slip when Δf_y/Δf_z falls below it ("approaching zero" in the paper).
        pub threshold: f64 = 0.0 => float("1", -100.0, 100.0),
        /// Released period that measures the noise n_i (§III-A).
        pub noise_window_s: f64 = 4.0 => float("s", 0.0, 60.0),
        /// α_s = n_i + this margin (§III-A: f_0 = n_i + 0.05 N).
        pub noise_margin_n: f64 = 0.05 => float("N", 0.0, 10.0),
        /// The change floor when no released period was seen (ours).
        pub min_delta_n: f64 = 0.01 => float("N", 0.0, 10.0),
    }
}

/// The Δf_y/Δf_z slip detector (`force_ratio`): its parameters plus each finger's
/// last (f_y, f_z) and the released-noise floor it measures.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceRatioDetector {
    params: ForceRatioParams,
    last: [Option<(f64, f64)>; MAX_FINGERS],
    noise: ReleasedNoise,
}

impl Default for ForceRatioDetector {
    /// The detector with the paper's parameters.
    fn default() -> Self {
        ForceRatioDetector::new(ForceRatioParams::default())
    }
}

#[typetag::serde(name = "force_ratio")]
impl DetectorParams for ForceRatioParams {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn SlipDetector>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(ForceRatioDetector::new(self.clone())))
    }
}

impl ForceRatioDetector {
    /// A detector with these parameters (what `build` makes).
    pub fn new(params: ForceRatioParams) -> Self {
        ForceRatioDetector {
            noise: ReleasedNoise::new(params.noise_window_s),
            last: [None; MAX_FINGERS],
            params,
        }
    }

    /// The parameters it was built with.
    pub fn params(&self) -> &ForceRatioParams {
        &self.params
    }

    /// α_s: the change floor in use, N (n_i + margin once a released period was seen).
    pub fn change_floor_n(&self) -> f64 {
        self.noise
            .floor_or(self.params.noise_margin_n, self.params.min_delta_n)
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
        Some((ratio, ratio < self.params.threshold))
    }
}

impl Lifecycle for ForceRatioDetector {
    fn start(&mut self, _ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        self.noise.reset();
        Ok(())
    }

    fn reset(&mut self) {
        self.last = [None; MAX_FINGERS];
        self.noise.reset();
    }
}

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
        // The builder refuses more than MAX_FINGERS fingers: `take` keeps the
        // indexing into `last` in bounds without ever dropping a finger.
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

gentlegrip_core::register_plugin!(ForceRatioParams, kind: Detector, name: "force_ratio",
    paper: "gentle-grasping-magnetic-sensors (§II-C, eq 2)",
    equation: "s_c = 1 if Δf_y/Δf_z < o_s (changes below α_s = f_0 ignored); α_d = |Δf_y/Δf_z|",
    summary: "slip from the ratio of tangential to normal force changes",
    params: ForceRatioParams::PARAMS);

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
    fn build_checks_the_ranges() {
        let files = gentlegrip_core::FileBase::WorkingDir;
        let ctx = BuildContext::new(&files);
        assert!(ForceRatioParams::default().build(&ctx).is_ok());
        let far = ForceRatioParams {
            threshold: 500.0,
            ..ForceRatioParams::default()
        };
        assert!(matches!(far.build(&ctx), Err(ParamsError::OutOfRange(_))));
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
