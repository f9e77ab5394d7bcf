use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    BuildContext, Estimates, FingerSetpoint, ForceTarget, Lifecycle, ParamsError, Setpoints,
    SlipEstimate, StageError, TargetParams, TickContext,
};
use serde::{Deserialize, Serialize};

/// The gripper's built-in adaptive grasp: command every finger fully closed while
/// grasping, lifting and holding, and let the gripper's own force limit stop each
/// finger on the object (the simulated Robotiq stops at about 15 N, paper 001's
/// first baseline). Opens on release; holds while idle.
///
/// A stage without parameters or runtime state: it is its own (empty) parameters.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CloseFully {}

impl CloseFully {
    /// Parameters (none).
    pub const PARAMS: &'static [ParamSpec] = &[];
}

#[typetag::serde(name = "close_fully")]
impl TargetParams for CloseFully {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn ForceTarget>, ParamsError> {
        Ok(Box::new(self.clone()))
    }
}

impl Lifecycle for CloseFully {}

impl ForceTarget for CloseFully {
    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        _estimates: &Estimates,
        _slip: &[SlipEstimate],
        out: &mut Setpoints,
    ) -> Result<(), StageError> {
        out.set_all(FingerSetpoint::in_phase(
            ctx.task.phase,
            FingerSetpoint::Position(ctx.gripper_spec.command_max),
        ));
        out.wrist_angle_rad = ctx.task.wrist_angle_rad;
        Ok(())
    }
}

gentlegrip_core::register_plugin!(CloseFully, kind: Target, name: "close_fully",
    paper: "baseline (paper 001's built-in adaptive grasp of the Robotiq gripper)",
    equation: "P_i = P_max; the gripper's force limit stops each finger",
    summary: "close every finger fully and let the gripper's force limit stop it",
    params: CloseFully::PARAMS);
