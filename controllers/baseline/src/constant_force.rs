use gentlegrip_core::{
    BuildContext, Estimates, FingerSetpoint, ForceTarget, Lifecycle, ParamsError, Setpoints,
    SlipEstimate, StageError, TargetParams, TickContext,
};

gentlegrip_core::params! {
    /// Ask every finger for `force_n` while grasping, lifting and holding; open on
    /// release; hold while idle. A stage without runtime state: its parameters are
    /// the stage.
    ///
    /// With `opposed_first_finger`, finger 0 faces all the others (finger A of a
    /// Robotiq-like gripper, a thumb) and is asked for the sum of their forces: the
    /// static balance F₀ = Σ Fᵢ that any grasp of a free object obeys, so the
    /// per-finger loops do not fight each other.
    pub struct ConstantForce {
        /// Normal force per finger (paper 000's G1: 1 N).
        pub force_n: f64 = 1.0 => float("N", 0.0, 200.0),
        /// Finger 0 opposes the others and gets the sum of their forces.
        pub opposed_first_finger: bool = false => flag,
    }
}

#[typetag::serde(name = "constant_force")]
impl TargetParams for ConstantForce {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn ForceTarget>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(self.clone()))
    }
}

impl Lifecycle for ConstantForce {}

impl ForceTarget for ConstantForce {
    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        _estimates: &Estimates,
        _slip: &[SlipEstimate],
        out: &mut Setpoints,
    ) -> Result<(), StageError> {
        let setpoint =
            FingerSetpoint::in_phase(ctx.task.phase, FingerSetpoint::Force(self.force_n));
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
