use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    Estimates, FingerSetpoint, ForceTarget, Lifecycle, Setpoints, SlipEstimate, StageError,
    TaskPhase, TickContext,
};
use serde::{Deserialize, Serialize};

/// Ask every finger for `force_n` while grasping, lifting and holding; open on release;
/// hold while idle.
///
/// | parameter | unit | default | range |
/// |---|---|---|---|
/// | `force_n` | N | 1.0 | [0, 200] |
/// | `opposed_first_finger` | – | false | |
///
/// With `opposed_first_finger`, finger 0 faces all the others (finger A of a
/// Robotiq-like gripper, a thumb) and is asked for the sum of their forces: the
/// static balance F₀ = Σ Fᵢ that any grasp of a free object obeys, so the
/// per-finger loops do not fight each other.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ConstantForce {
    /// Normal force per finger, newtons (default 1 N, paper 000's G1).
    pub force_n: f64,
    /// Finger 0 opposes all others and gets their sum (default false).
    pub opposed_first_finger: bool,
}

impl Default for ConstantForce {
    fn default() -> Self {
        ConstantForce {
            force_n: 1.0,
            opposed_first_finger: false,
        }
    }
}

impl ConstantForce {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::float("force_n", "N", 1.0, 0.0, 200.0, "normal force per finger"),
        ParamSpec::flag(
            "opposed_first_finger",
            false,
            "finger 0 opposes the others and gets the sum of their forces",
        ),
    ];
}

impl Lifecycle for ConstantForce {}

#[typetag::serde(name = "constant_force")]
impl ForceTarget for ConstantForce {
    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        _estimates: &Estimates,
        _slip: &[SlipEstimate],
        out: &mut Setpoints,
    ) -> Result<(), StageError> {
        let setpoint = match ctx.task.phase {
            TaskPhase::Idle => FingerSetpoint::Hold,
            TaskPhase::Grasp | TaskPhase::Lift | TaskPhase::Hold => {
                FingerSetpoint::Force(self.force_n)
            }
            TaskPhase::Release => FingerSetpoint::Open,
        };
        out.set_all(setpoint);
        if self.opposed_first_finger
            && let FingerSetpoint::Force(f) = setpoint
            && let Some(first) = out.fingers.first_mut()
        {
            let others = ctx.gripper_spec.fingers.saturating_sub(1).max(1);
            *first = FingerSetpoint::Force(f * others as f64);
        }
        out.wrist_angle_rad = ctx.task.wrist_angle_rad;
        Ok(())
    }
}

gentlegrip_core::register_plugin!(ConstantForce, kind: Target, name: "constant_force",
    paper: "baseline (paper 000's G1: fixed 1 N, no re-grasping)",
    equation: "f_d = const",
    summary: "the same normal force on every finger",
    params: ConstantForce::PARAMS);
