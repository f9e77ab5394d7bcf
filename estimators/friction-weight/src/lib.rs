//! # gentlegrip-friction-weight
//!
//! The object estimates of *kaboli-deformable-dynamic-com* (paper 001, §III-A,
//! Algorithm 1 lines 15–16 and 31), as the `friction_weight` estimator:
//!
//! - **World-frame forces.** Each finger's pad-frame force (x lateral, y along the
//!   pads, z = f_N normal) becomes a world-frame force (z up) from the finger's side
//!   of the grasp and the grasp rotation θ the gripper reports
//!   (`GripperState::grasp_rotation_rad`). With s_i = +1 for the finger that pushes
//!   along the closing axis (finger A of the 3-finger gripper) and −1 for the
//!   opposing ones, the force on the pad is
//!   f_z = s_i f_N sin θ + f_y cos θ,  f_x = −s_i f_N cos θ + f_y sin θ,  f_y,world = f_x,pad,
//!   so that |Σ_i f_z,i| is the object's weight in any stable grasp (paper 001 eqs 1, 3).
//! - **Friction coefficient at the first slip**: μ_i ← |f_T,i| / |f_N,i| for every
//!   finger in contact, when the tangential-increment test (the same
//!   [`TangentialIncrement`] as the `tangential_increment` detector, δ = 5 %,
//!   Δt = 300 ms) first fires; |W| ← |Σ f_z| at the same moment.
//! - **Weight in every stable state**: afterwards |W| ← |Σ f_z| on each tick where
//!   every finger touches, no finger slips (increment or friction cone |f_T|/|f_N| ≥ μ_i)
//!   and |Σ f_z| ≤ (1 + ε_W) |W|, with ε_W = 40 %.
//!
//! Results go to the object belief: `friction[i]` (dimensionless) and `weight_n` (N).
//!
//! | parameter | unit | default | source |
//! |---|---|---|---|
//! | `opposed_first_finger` | – | true | finger 0 opposes the others (Robotiq finger A) |
//! | `increment_fraction` | 1 | 0.05 | δ (§IV-B) |
//! | `window_s` | s | 0.3 | Δt (§IV-B) |
//! | `min_increase_n` | N | 0.05 | ours, as in the detector |
//! | `contact_threshold_n` | N | 0.05 | ours: no contact and no ratio at or below it |
//! | `weight_margin` | 1 | 0.4 | ε_W = 40 % (§IV-C) |
//!
//! Deviation, stated: Algorithm 1 also withholds the weight update while a finger is
//! at the normal bound f̄_N; that bound belongs to the controller, so this estimator
//! does not see it (at the bound the controller relaxes the finger within a tick).

use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    ContactEstimator, Estimates, Lifecycle, Provision, Requirement, StageError, StartContext,
    TactileFrame, TickContext,
};
use gentlegrip_tangential_increment::{TangentialIncrement, contact_ratio, outside_cone};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The world-frame force on a pad from its pad-frame force, its side `s` (+1 or −1)
/// and the grasp rotation `theta_rad`.
pub fn world_force(pad: Vector3<f64>, side: f64, theta_rad: f64) -> Vector3<f64> {
    let (sin_t, cos_t) = theta_rad.sin_cos();
    Vector3::new(
        -side * pad.z * cos_t + pad.y * sin_t,
        pad.x,
        side * pad.z * sin_t + pad.y * cos_t,
    )
}

/// The estimator (`friction_weight`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FrictionWeight {
    /// Finger 0 pushes against all the others (default true).
    pub opposed_first_finger: bool,
    /// δ of the first-slip test (default 0.05).
    pub increment_fraction: f64,
    /// Δt of the first-slip test, s (default 0.3 s).
    pub window_s: f64,
    /// Smallest increase that counts, N (default 0.05 N).
    pub min_increase_n: f64,
    /// No contact (and no ratio) at or below this normal force, N (default 0.05 N).
    pub contact_threshold_n: f64,
    /// ε_W (default 0.4).
    pub weight_margin: f64,
    #[serde(skip)]
    increments: TangentialIncrement,
}

impl Default for FrictionWeight {
    fn default() -> Self {
        FrictionWeight {
            opposed_first_finger: true,
            increment_fraction: 0.05,
            window_s: 0.3,
            min_increase_n: 0.05,
            contact_threshold_n: 0.05,
            weight_margin: 0.4,
            increments: TangentialIncrement::default(),
        }
    }
}

impl FrictionWeight {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::flag(
            "opposed_first_finger",
            true,
            "finger 0 pushes against the others",
        ),
        ParamSpec::float(
            "increment_fraction",
            "1",
            0.05,
            0.0,
            10.0,
            "δ of the first-slip test",
        ),
        ParamSpec::float(
            "window_s",
            "s",
            0.3,
            0.001,
            10.0,
            "Δt of the first-slip test",
        ),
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
        ParamSpec::float("weight_margin", "1", 0.4, 0.0, 10.0, "ε_W"),
    ];

    fn side(&self, finger: usize) -> f64 {
        if !self.opposed_first_finger || finger == 0 {
            1.0
        } else {
            -1.0
        }
    }
}

impl Lifecycle for FrictionWeight {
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

#[typetag::serde(name = "friction_weight")]
impl ContactEstimator for FrictionWeight {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Estimate(Provision::ContactForce)]
    }

    fn provides(&self) -> Vec<Provision> {
        vec![Provision::Friction, Provision::Weight]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        _frame: &TactileFrame,
        estimates: &mut Estimates,
    ) -> Result<(), StageError> {
        let theta = ctx.gripper.grasp_rotation_rad;
        let threshold = self.contact_threshold_n;
        let mut sum_fz = 0.0;
        let mut all_touch = !estimates.contacts.is_empty();
        for (i, c) in estimates.contacts.iter_mut().enumerate() {
            if !c.valid {
                all_touch = false;
                continue;
            }
            c.force_world_n = world_force(c.force_n, self.side(i), theta);
            sum_fz += c.force_world_n.z;
            all_touch &= c.normal_n() > threshold;
        }
        let weight = sum_fz.abs();
        let (fraction, floor) = (self.increment_fraction, self.min_increase_n);
        let mut any_increment = false;
        self.increments
            .update(&estimates.contacts, fraction, floor, |_, _, slip| {
                any_increment |= slip
            });
        let now = ctx.now;
        let belief = &mut estimates.belief;
        let contacts = &estimates.contacts;
        let known = belief.friction.iter().any(|mu| mu.known);
        if !known {
            if any_increment {
                for (mu, c) in belief.friction.iter_mut().zip(contacts) {
                    if let Some(r) = contact_ratio(c, threshold) {
                        mu.set(r, 0.0, now);
                    }
                }
                belief.weight_n.set(weight, 0.0, now);
            }
            return Ok(());
        }
        let cone_slip = contacts
            .iter()
            .zip(&belief.friction)
            .any(|(c, mu)| outside_cone(c, Some(mu), threshold));
        let within = belief
            .weight_n
            .get()
            .is_none_or(|w| weight <= (1.0 + self.weight_margin) * w);
        if all_touch && !any_increment && !cone_slip && within {
            belief.weight_n.set(weight, 0.0, now);
        }
        Ok(())
    }
}

gentlegrip_core::register_plugin!(FrictionWeight, kind: Estimator, name: "friction_weight",
    paper: "kaboli-deformable-dynamic-com (§III-A, Algorithm 1 lines 15-16, 31; ε_W = 40 %)",
    equation: "μ_i ← |f_T,i|/|f_N,i| at the first slip; |W| ← |Σ_i f_z,i| when stable",
    summary: "world-frame finger forces, friction coefficients and object weight",
    params: FrictionWeight::PARAMS);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upright_the_weight_is_the_sum_of_the_tangential_loads() {
        // Each pad carries 1 N of the object hanging on it (pad y = −1 N).
        let sum: f64 = [(1.0, 2.0), (-1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .map(|&(s, n)| world_force(Vector3::new(0.0, -1.0, n), s, 0.0).z)
            .sum();
        assert!((sum.abs() - 3.0).abs() < 1e-12);
    }

    #[test]
    fn rotated_the_normal_imbalance_carries_the_weights_axial_share() {
        // θ = 90°: the pads carry nothing along their surface; the lower side's
        // extra normal force W holds the object.
        let w = 2.0;
        let theta = std::f64::consts::FRAC_PI_2;
        let a = world_force(Vector3::new(0.0, 0.0, 1.0), 1.0, theta);
        let b = world_force(Vector3::new(0.0, 0.0, 1.0 + w), -1.0, theta);
        assert!(((a.z + b.z).abs() - w).abs() < 1e-12, "{} {}", a.z, b.z);
    }
}
