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
//! | parameter | unit | default | source |
//! |---|---|---|---|
//! | `initial_force_n` | N | 1.0 | f_0, "manually set" (paper); ours |
//! | `material_step_n` | N | 0.3 | δf_m (paper gives none); ours |
//! | `slip_step_n` | N | 0.2 | δf_s = 0.2 (paper, its force unit) |
//! | `min_force_n` | N | 0.3 | f_d,min; ours |
//! | `max_force_n` | N | 4.0 | f_d,max; ours |
//! | `opposed_first_finger` | – | true | ours: finger 0 gets the others' sum |

use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    Estimates, FingerSetpoint, ForceTarget, Lifecycle, ObjectBelief, Setpoints, SlipEstimate,
    StageError, TaskPhase, TickContext,
};
use serde::{Deserialize, Serialize};

const MAX_FINGERS: usize = 5;

/// The four materials of paper 004 (§4.1.1) and their effect in eq 8.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Material {
    /// Paper: f_0.
    Paper,
    /// Foam: f_0 − δf_m.
    Foam,
    /// Plastic: f_0.
    Plastic,
    /// Metal: f_0 + δf_m.
    Metal,
}

impl Material {
    /// From a class label (`paper`, `foam`, `plastic`, `metal`, optionally with a
    /// `material_` prefix).
    pub fn from_label(label: &str) -> Option<Self> {
        match label.strip_prefix("material_").unwrap_or(label) {
            "paper" => Some(Material::Paper),
            "foam" => Some(Material::Foam),
            "plastic" => Some(Material::Plastic),
            "metal" => Some(Material::Metal),
            _ => None,
        }
    }

    /// The most probable material in the belief, if any label is a material.
    pub fn most_probable(belief: &ObjectBelief) -> Option<Self> {
        belief
            .class_labels
            .iter()
            .zip(&belief.class_probabilities)
            .filter_map(|(l, p)| Material::from_label(l).map(|m| (m, *p)))
            .filter(|(_, p)| p.is_finite())
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(m, _)| m)
    }

    /// Eq 8's change of f_0, in units of δf_m.
    pub fn step(self) -> f64 {
        match self {
            Material::Paper | Material::Plastic => 0.0,
            Material::Foam => -1.0,
            Material::Metal => 1.0,
        }
    }
}

/// The force target (`material_slip_update`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MaterialSlipUpdate {
    /// f_0, N (default 1 N).
    pub initial_force_n: f64,
    /// δf_m, N (default 0.3 N).
    pub material_step_n: f64,
    /// δf_s, N (default 0.2 N).
    pub slip_step_n: f64,
    /// f_d,min, N (default 0.3 N).
    pub min_force_n: f64,
    /// f_d,max, N (default 4 N).
    pub max_force_n: f64,
    /// Finger 0 opposes the others and is asked for their sum (default true).
    pub opposed_first_finger: bool,
    #[serde(skip)]
    state: [FingerState; MAX_FINGERS],
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct FingerState {
    slip_raise_n: f64,
    was_slipping: bool,
}

impl Default for MaterialSlipUpdate {
    fn default() -> Self {
        MaterialSlipUpdate {
            initial_force_n: 1.0,
            material_step_n: 0.3,
            slip_step_n: 0.2,
            min_force_n: 0.3,
            max_force_n: 4.0,
            opposed_first_finger: true,
            state: [FingerState::default(); MAX_FINGERS],
        }
    }
}

impl MaterialSlipUpdate {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::float("initial_force_n", "N", 1.0, 0.0, 100.0, "f_0"),
        ParamSpec::float("material_step_n", "N", 0.3, 0.0, 100.0, "δf_m (eq 8)"),
        ParamSpec::float("slip_step_n", "N", 0.2, 0.0, 100.0, "δf_s (eq 9)"),
        ParamSpec::float("min_force_n", "N", 0.3, 0.0, 100.0, "f_d,min"),
        ParamSpec::float("max_force_n", "N", 4.0, 0.0, 100.0, "f_d,max"),
        ParamSpec::flag(
            "opposed_first_finger",
            true,
            "finger 0 opposes the others and gets the sum of their forces",
        ),
    ];

    /// Eqs 8–9 and the clip for one finger. Real-time safe.
    pub fn desired_n(
        &self,
        material: Option<Material>,
        in_contact: bool,
        slip_raise_n: f64,
    ) -> f64 {
        let f0 = self.initial_force_n;
        let f_m = f0 + material.map_or(0.0, Material::step) * self.material_step_n;
        let f_s = if in_contact { f_m + slip_raise_n } else { f0 };
        f_s.clamp(self.min_force_n, self.max_force_n.max(self.min_force_n))
    }
}

impl Lifecycle for MaterialSlipUpdate {
    fn reset(&mut self) {
        self.state = [FingerState::default(); MAX_FINGERS];
    }
}

#[typetag::serde(name = "material_slip_update")]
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
        let material = Material::most_probable(&estimates.belief);
        let fingers = out.fingers.len().min(MAX_FINGERS);
        for i in 0..fingers {
            let in_contact = estimates
                .contacts
                .get(i)
                .is_some_and(|c| c.valid && c.in_contact);
            let slipping = in_contact && slip.get(i).is_some_and(SlipEstimate::is_slipping);
            let st = &mut self.state[i];
            if slipping && !st.was_slipping {
                st.slip_raise_n += self.slip_step_n;
            }
            st.was_slipping = slipping;
            let raise = st.slip_raise_n;
            out.fingers[i] = FingerSetpoint::Force(self.desired_n(material, in_contact, raise));
        }
        if self.opposed_first_finger && fingers > 1 {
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

gentlegrip_core::register_plugin!(MaterialSlipUpdate, kind: Target, name: "material_slip_update",
    paper: "multi-finger-biotac-force-control (§3.3, eqs 8-9; δf_s = 0.2)",
    equation: "f_d^m = f_0 + {0, −δf_m, 0, +δf_m}[material]; f_d = clip(f_d^m + Σ_slip events δf_s, f_min, f_max); f_0 before contact",
    summary: "desired grasp force from the detected material and slip events",
    params: MaterialSlipUpdate::PARAMS);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_8_sets_the_force_by_material_and_eq_9_adds_slip() {
        let t = MaterialSlipUpdate::default();
        assert_eq!(t.desired_n(Some(Material::Paper), true, 0.0), 1.0);
        assert_eq!(t.desired_n(Some(Material::Plastic), true, 0.0), 1.0);
        assert!((t.desired_n(Some(Material::Foam), true, 0.0) - 0.7).abs() < 1e-12);
        assert!((t.desired_n(Some(Material::Metal), true, 0.0) - 1.3).abs() < 1e-12);
        assert!((t.desired_n(Some(Material::Metal), true, 0.4) - 1.7).abs() < 1e-12);
        // Non-contact: f_0 whatever the material.
        assert_eq!(t.desired_n(Some(Material::Metal), false, 0.4), 1.0);
        // Clipped.
        assert_eq!(t.desired_n(None, true, 10.0), 4.0);
        let low = MaterialSlipUpdate {
            initial_force_n: 0.1,
            ..MaterialSlipUpdate::default()
        };
        assert_eq!(low.desired_n(Some(Material::Foam), true, 0.0), 0.3);
    }

    #[test]
    fn material_labels_and_the_most_probable_class() {
        assert_eq!(Material::from_label("material_foam"), Some(Material::Foam));
        assert_eq!(Material::from_label("metal"), Some(Material::Metal));
        assert_eq!(Material::from_label("soft"), None);
        let mut b = ObjectBelief::new(3);
        assert_eq!(Material::most_probable(&b), None);
        b.class_labels = vec!["paper".into(), "metal".into(), "hard".into()];
        b.class_probabilities = vec![0.2, 0.5, 0.9];
        assert_eq!(Material::most_probable(&b), Some(Material::Metal));
    }
}
