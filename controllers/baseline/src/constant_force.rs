use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    Estimates, FingerSetpoint, ForceCommand, ForceTarget, Lifecycle, SlipEstimate, StageError,
    TaskPhase, TickContext,
};
use serde::{Deserialize, Serialize};

/// Ask every finger for `force_n` while grasping, lifting and holding; open on release;
/// hold while idle.
///
/// | parameter | unit | default | range |
/// |---|---|---|---|
/// | `force_n` | N | 1.0 | [0, 200] |
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ConstantForce {
    /// Normal force per finger, newtons (default 1 N, paper 000's G1).
    pub force_n: f64,
}

impl Default for ConstantForce {
    fn default() -> Self {
        ConstantForce { force_n: 1.0 }
    }
}

impl ConstantForce {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[ParamSpec::float(
        "force_n",
        "N",
        1.0,
        0.0,
        200.0,
        "normal force per finger",
    )];
}

impl Lifecycle for ConstantForce {}

#[typetag::serde(name = "constant_force")]
impl ForceTarget for ConstantForce {
    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        _estimates: &Estimates,
        _slip: &[SlipEstimate],
        out: &mut ForceCommand,
    ) -> Result<(), StageError> {
        let setpoint = match ctx.task.phase {
            TaskPhase::Idle => FingerSetpoint::Hold,
            TaskPhase::Grasp | TaskPhase::Lift | TaskPhase::Hold => {
                FingerSetpoint::Force(self.force_n)
            }
            TaskPhase::Release => FingerSetpoint::Open,
        };
        out.set_all(setpoint);
        out.wrist_angle_rad = ctx.task.wrist_angle_rad;
        Ok(())
    }
}

gentlegrip_core::register_plugin!(ConstantForce, kind: Target, name: "constant_force",
    paper: "baseline (paper 000's G1: fixed 1 N, no re-grasping)",
    equation: "f_d = const",
    summary: "the same normal force on every finger",
    params: ConstantForce::PARAMS);
