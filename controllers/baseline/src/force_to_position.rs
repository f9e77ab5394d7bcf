use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    ActuatorCommand, CommandMode, Estimates, FingerSetpoint, GripController, Lifecycle, Provision,
    Requirement, Setpoints, StageError, TickContext,
};
use serde::{Deserialize, Serialize};

/// Integral force control on a position-commanded gripper, in metres or counts.
///
/// For a finger with a force setpoint f_d:
/// - not touching: p ← p + v_approach Δt (close at a fixed speed);
/// - touching: p ← p + k (f_d − f) Δt, with f the estimated normal force.
///
/// Fingers without a sensor (a gripper with one sensorised finger, as in
/// paper 000) use the mean force of the sensed fingers: a symmetric grasp.
/// Position setpoints pass through; `Open` goes to the open end; `Hold` keeps
/// the last command. A wrist angle the target asks for passes through. Stable while k · (contact stiffness) · Δt < 2; with the
/// defaults and a 50 Hz loop that holds up to a contact stiffness of 50 kN/m.
///
/// | parameter | unit | default | range |
/// |---|---|---|---|
/// | `gain_m_per_n_s` | m/(N·s) | 0.002 | [0, 1] |
/// | `approach_speed_m_per_s` | m/s | 0.02 | [0, 1] |
/// | `gain_counts_per_n_s` | counts/(N·s) | 5 | [0, 1e4] |
/// | `approach_speed_counts_per_s` | counts/s | 100 | [0, 1e5] |
///
/// The `_m` pair applies to grippers commanded in metres, the `_counts` pair to
/// grippers commanded in counts (a Robotiq-like 0–255 finger: with 75 mm of travel,
/// 5 counts/(N·s) ≈ 1.5 mm/(N·s) and 100 counts/s ≈ 29 mm/s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ForceToPosition {
    /// Position rate per newton of force error, m/(N·s) (default 0.002).
    pub gain_m_per_n_s: f64,
    /// Closing speed before contact, m/s (default 0.02 m/s).
    pub approach_speed_m_per_s: f64,
    /// Position rate per newton of force error for count grippers, counts/(N·s) (default 5).
    pub gain_counts_per_n_s: f64,
    /// Closing speed before contact for count grippers, counts/s (default 100).
    pub approach_speed_counts_per_s: f64,
}

impl Default for ForceToPosition {
    fn default() -> Self {
        ForceToPosition {
            gain_m_per_n_s: 0.002,
            approach_speed_m_per_s: 0.02,
            gain_counts_per_n_s: 5.0,
            approach_speed_counts_per_s: 100.0,
        }
    }
}

impl ForceToPosition {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::float(
            "gain_m_per_n_s",
            "m/(N·s)",
            0.002,
            0.0,
            1.0,
            "integral gain",
        ),
        ParamSpec::float(
            "approach_speed_m_per_s",
            "m/s",
            0.02,
            0.0,
            1.0,
            "closing speed before contact",
        ),
        ParamSpec::float(
            "gain_counts_per_n_s",
            "counts/(N·s)",
            5.0,
            0.0,
            1.0e4,
            "integral gain (count grippers)",
        ),
        ParamSpec::float(
            "approach_speed_counts_per_s",
            "counts/s",
            100.0,
            0.0,
            1.0e5,
            "closing speed before contact (count grippers)",
        ),
    ];
}

impl Lifecycle for ForceToPosition {}

#[typetag::serde(name = "force_to_position")]
impl GripController for ForceToPosition {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Estimate(Provision::ContactForce)]
    }

    fn command_modes(&self) -> &'static [CommandMode] {
        &[CommandMode::PositionM, CommandMode::PositionCounts]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        estimates: &Estimates,
        target: &Setpoints,
        out: &mut ActuatorCommand,
    ) -> Result<(), StageError> {
        let dt = ctx.period.as_secs_f64();
        let (gain, approach) = if out.mode == CommandMode::PositionCounts {
            (self.gain_counts_per_n_s, self.approach_speed_counts_per_s)
        } else {
            (self.gain_m_per_n_s, self.approach_speed_m_per_s)
        };
        let (mut sum, mut n, mut touching) = (0.0, 0_usize, false);
        for c in estimates.contacts.iter().filter(|c| c.valid) {
            sum += c.normal_n();
            n += 1;
            touching |= c.in_contact;
        }
        let shared = if n > 0 {
            Some((sum / n as f64, touching))
        } else {
            None
        };
        for (i, value) in out.fingers.iter_mut().enumerate() {
            let own = estimates
                .contacts
                .get(i)
                .filter(|c| c.valid)
                .map(|c| (c.normal_n(), c.in_contact));
            match target.fingers[i] {
                FingerSetpoint::Hold => {}
                FingerSetpoint::Open => *value = ctx.gripper_spec.command_min,
                FingerSetpoint::Position(p) => *value = p,
                FingerSetpoint::Force(f_d) => match own.or(shared) {
                    Some((f, true)) => *value += gain * (f_d - f) * dt,
                    _ => *value += approach * dt,
                },
            }
        }
        out.wrist_angle_rad = target.wrist_angle_rad;
        Ok(())
    }
}

gentlegrip_core::register_plugin!(ForceToPosition, kind: Controller, name: "force_to_position",
    paper: "baseline",
    equation: "p ← p + k (f_d − f) Δt in contact, p ← p + v Δt before",
    summary: "integral force loop on a position-controlled gripper",
    params: ForceToPosition::PARAMS);
