//! # gentlegrip-minimum-force-target
//!
//! The force rule of *how-firm-should-a-grasp-be* (paper 003, §III): squeeze
//! with the least force believed to hold the object, F_min(t), as the
//! force target `minimum_force`. Whoever estimates F_min writes
//! [`gentlegrip_core::ObjectBelief::min_grip_force_n`] — the Class Prior
//! baseline (`class_prior`, fixed per class) or the particle filter (refined
//! while gripping and lifting) — and this target tracks it:
//!
//! f_d(t) = max(F_floor, (1 + margin) · F_min(t)) while grasping, lifting and
//! holding; `fallback_force_n` while no estimate exists; open on release;
//! hold while idle.
//!
//! The paper commands F_min itself (margin 0, our default); the floor keeps
//! the pads in contact for objects so light that F_min falls below what the
//! force loop resolves against sensor noise. Parameters, units and defaults:
//! [`MinimumForceTarget`]. Real-time safe; no runtime state.

use gentlegrip_core::{
    BuildContext, Estimates, FingerSetpoint, ForceTarget, Lifecycle, ParamsError, Provision,
    Requirement, Setpoints, SlipEstimate, StageError, TargetParams, TickContext,
};

gentlegrip_core::params! {
    /// Parameters of the `minimum_force` target (paper 003's force rule); the
    /// stage holds no state, so its parameters are the stage.
    pub struct MinimumForceTarget {
        /// Fraction added to F_min (paper 003 commands F_min itself: 0).
        pub margin: f64 = 0.0 => float("1", 0.0, 10.0),
        /// Least force per finger ever asked for, to keep contact.
        pub floor_n: f64 = 0.1 => float("N", 0.0, 100.0),
        /// Force per finger while no F_min has been estimated.
        pub fallback_force_n: f64 = 3.0 => float("N", 0.0, 200.0),
    }
}

#[typetag::serde(name = "minimum_force")]
impl TargetParams for MinimumForceTarget {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn ForceTarget>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(self.clone()))
    }
}

impl Lifecycle for MinimumForceTarget {}

impl MinimumForceTarget {
    /// The force per finger for a believed least force (`None`: not estimated), N.
    pub fn force_for(&self, min_force_n: Option<f64>) -> f64 {
        match min_force_n {
            Some(f) if f.is_finite() => ((1.0 + self.margin) * f).max(self.floor_n),
            _ => self.fallback_force_n,
        }
    }
}

impl ForceTarget for MinimumForceTarget {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Estimate(Provision::MinimumGripForce)]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        estimates: &Estimates,
        _slip: &[SlipEstimate],
        out: &mut Setpoints,
    ) -> Result<(), StageError> {
        out.set_all(FingerSetpoint::in_phase(
            ctx.task.phase,
            FingerSetpoint::Force(self.force_for(estimates.belief.min_grip_force_n.get())),
        ));
        out.wrist_angle_rad = ctx.task.wrist_angle_rad;
        Ok(())
    }
}

gentlegrip_core::register_plugin!(MinimumForceTarget, kind: Target, name: "minimum_force",
    paper: "how-firm-should-a-grasp-be (§III: squeeze with the least force that holds, F_min(t))",
    equation: "f_d = max(F_floor, (1 + margin) F_min(t)); F_fallback until F_min is known",
    summary: "tracks the believed least holding force that an estimator writes",
    params: MinimumForceTarget::PARAMS);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_force_follows_the_estimate_with_floor_and_fallback() {
        let t = MinimumForceTarget {
            margin: 0.1,
            floor_n: 0.2,
            fallback_force_n: 3.0,
        };
        assert_eq!(t.force_for(None), 3.0);
        assert_eq!(t.force_for(Some(f64::NAN)), 3.0);
        assert!((t.force_for(Some(2.0)) - 2.2).abs() < 1e-12);
        assert_eq!(t.force_for(Some(0.01)), 0.2);
    }
}
