//! # gentlegrip-material-slip-update
//!
//! The desired-force update of *multi-finger-biotac-force-control* (paper 004,
//! §3.3, eqs 8–9) as the force target `material_slip_update`.
//!
//! Per finger and tick:
//! - **eq 8, material**: f_d^m = f_0 for paper and plastic, f_0 − δf_m for foam
//!   (light, high friction), f_0 + δf_m for metal (heavy, slippery); the material is
//!   the most probable class in the object belief (`material_*` labels written by
//!   a material detector); none known: f_0;
//! - **eq 9, contact event**: non-contact: f_0 (the controller approaches);
//!   contact: f_d^m; slip: f_d^m + δf_s. We read eq 9's increase as persistent —
//!   every detected slip *event* (a finger's slip flag rising) adds δf_s for the rest
//!   of the grasp — so the grip stays raised after the slip it stopped, and the
//!   increase does not depend on the control rate;
//! - **clip** to [f_d,min, f_d,max].
//!
//! With `opposed_first_finger` (default true: the thumb of the 3-finger hand faces
//! the first and middle finger), finger 0 is asked for the sum of the others'
//! desired forces, since at equilibrium it carries them both; equal targets on all
//! three would push the thumb to its end stop.
//!
//! The contact event comes from the slip detector (slipping or not) and the contact
//! estimate (in contact or not); without a detector there are no slip events.
//!
//! Parameters, with units and defaults: [`MaterialSlipUpdateParams`]. From the
//! paper: δf_s = 0.2 (in its force unit); f_0 is "manually set" there, and δf_m,
//! f_d,min, f_d,max and `opposed_first_finger` are ours. The material names are
//! shared with the material estimator through `gentlegrip-materials`.

use gentlegrip_core::{
    BuildContext, Estimates, FingerSetpoint, ForceTarget, Lifecycle, MAX_FINGERS, ObjectBelief,
    ParamsError, Setpoints, SlipEstimate, StageError, TargetParams, TaskPhase, TickContext,
};
pub use gentlegrip_materials::Material;

/// Eq 8's change of f_0 for `material`, in units of δf_m: 0 for paper and
/// plastic, −1 for foam (light, high friction), +1 for metal (heavy, slippery).
pub fn material_step(material: Material) -> f64 {
    match material {
        Material::Paper | Material::Plastic => 0.0,
        Material::Foam => -1.0,
        Material::Metal => 1.0,
    }
}

/// The most probable material in the belief, if any class label is a material.
pub fn most_probable_material(belief: &ObjectBelief) -> Option<Material> {
    gentlegrip_materials::most_probable(&belief.class_labels, &belief.class_probabilities)
}

gentlegrip_core::params! {
    /// Parameters of [`MaterialSlipUpdate`] (`material_slip_update`), paper 004 eqs 8–9.
    pub struct MaterialSlipUpdateParams {
        /// f_0: the desired force before contact and for paper and plastic.
        pub initial_force_n: f64 = 1.0 => float("N", 0.0, 100.0),
        /// δf_m: eq 8's change of f_0 for foam (−) and metal (+).
        pub material_step_n: f64 = 0.3 => float("N", 0.0, 100.0),
        /// δf_s: eq 9's raise per slip event.
        pub slip_step_n: f64 = 0.2 => float("N", 0.0, 100.0),
        /// f_d,min: lower clip of the desired force.
        pub min_force_n: f64 = 0.3 => float("N", 0.0, 100.0),
        /// f_d,max: upper clip of the desired force.
        pub max_force_n: f64 = 4.0 => float("N", 0.0, 100.0),
        /// Finger 0 opposes the others and is asked for the sum of their forces.
        pub opposed_first_finger: bool = true => flag,
    }
}

impl MaterialSlipUpdateParams {
    /// Eqs 8–9 and the clip for one finger. Real-time safe.
    pub fn desired_n(
        &self,
        material: Option<Material>,
        in_contact: bool,
        slip_raise_n: f64,
    ) -> f64 {
        let f0 = self.initial_force_n;
        let f_m = f0 + material.map_or(0.0, material_step) * self.material_step_n;
        let f_s = if in_contact { f_m + slip_raise_n } else { f0 };
        f_s.clamp(self.min_force_n, self.max_force_n.max(self.min_force_n))
    }
}

/// The force target (`material_slip_update`): the parameters and each finger's
/// accumulated slip raise.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialSlipUpdate {
    params: MaterialSlipUpdateParams,
    state: [FingerState; MAX_FINGERS],
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct FingerState {
    slip_raise_n: f64,
    was_slipping: bool,
}

impl MaterialSlipUpdate {
    /// A force target with these parameters and no slip events yet (what `build` makes).
    pub fn new(params: MaterialSlipUpdateParams) -> Self {
        MaterialSlipUpdate {
            params,
            state: [FingerState::default(); MAX_FINGERS],
        }
    }
}

#[typetag::serde(name = "material_slip_update")]
impl TargetParams for MaterialSlipUpdateParams {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn ForceTarget>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(MaterialSlipUpdate::new(self.clone())))
    }
}

impl Lifecycle for MaterialSlipUpdate {
    fn reset(&mut self) {
        self.state = [FingerState::default(); MAX_FINGERS];
    }
}

impl ForceTarget for MaterialSlipUpdate {
    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        estimates: &Estimates,
        slip: &[SlipEstimate],
        out: &mut Setpoints,
    ) -> Result<(), StageError> {
        if matches!(ctx.task.phase, TaskPhase::Idle | TaskPhase::Release) {
            self.reset();
            out.set_all(FingerSetpoint::Open);
            return Ok(());
        }
        let material = most_probable_material(&estimates.belief);
        let p = &self.params;
        // The builder refuses more than MAX_FINGERS fingers: `min` never truncates.
        let fingers = out.fingers.len().min(MAX_FINGERS);
        for i in 0..fingers {
            let in_contact = estimates
                .contacts
                .get(i)
                .is_some_and(|c| c.valid && c.in_contact);
            let slipping = in_contact && slip.get(i).is_some_and(SlipEstimate::is_slipping);
            let st = &mut self.state[i];
            if slipping && !st.was_slipping {
                st.slip_raise_n += p.slip_step_n;
            }
            st.was_slipping = slipping;
            let raise = st.slip_raise_n;
            out.fingers[i] = FingerSetpoint::Force(p.desired_n(material, in_contact, raise));
        }
        if p.opposed_first_finger && fingers > 1 {
            let others: f64 = out.fingers[1..fingers]
                .iter()
                .map(|f| match f {
                    FingerSetpoint::Force(v) => *v,
                    _ => 0.0,
                })
                .sum();
            out.fingers[0] = FingerSetpoint::Force(others);
        }
        out.wrist_angle_rad = None;
        Ok(())
    }
}

gentlegrip_core::register_plugin!(MaterialSlipUpdateParams, kind: Target, name: "material_slip_update",
    paper: "multi-finger-biotac-force-control (§3.3, eqs 8-9; δf_s = 0.2)",
    equation: "f_d^m = f_0 + {0, −δf_m, 0, +δf_m}[material]; f_d = clip(f_d^m + Σ_slip events δf_s, f_min, f_max); f_0 before contact",
    summary: "desired grasp force from the detected material and slip events",
    params: MaterialSlipUpdateParams::PARAMS);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_8_sets_the_force_by_material_and_eq_9_adds_slip() {
        let t = MaterialSlipUpdateParams::default();
        assert_eq!(t.desired_n(Some(Material::Paper), true, 0.0), 1.0);
        assert_eq!(t.desired_n(Some(Material::Plastic), true, 0.0), 1.0);
        assert!((t.desired_n(Some(Material::Foam), true, 0.0) - 0.7).abs() < 1e-12);
        assert!((t.desired_n(Some(Material::Metal), true, 0.0) - 1.3).abs() < 1e-12);
        assert!((t.desired_n(Some(Material::Metal), true, 0.4) - 1.7).abs() < 1e-12);
        // Non-contact: f_0 whatever the material.
        assert_eq!(t.desired_n(Some(Material::Metal), false, 0.4), 1.0);
        // Clipped.
        assert_eq!(t.desired_n(None, true, 10.0), 4.0);
        let low = MaterialSlipUpdateParams {
            initial_force_n: 0.1,
            ..MaterialSlipUpdateParams::default()
        };
        assert_eq!(low.desired_n(Some(Material::Foam), true, 0.0), 0.3);
    }

    #[test]
    fn the_most_probable_material_of_the_belief() {
        let mut b = ObjectBelief::new(3);
        assert_eq!(most_probable_material(&b), None);
        b.class_labels = vec!["paper".into(), "metal".into(), "hard".into()];
        b.class_probabilities = vec![0.2, 0.5, 0.9];
        assert_eq!(most_probable_material(&b), Some(Material::Metal));
    }
}
