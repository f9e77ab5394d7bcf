use gentlegrip_core::{
    ActuatorCommand, BuildContext, CommandMode, ControllerParams, Estimates, FingerSetpoint,
    GripController, Lifecycle, ParamsError, Provision, Requirement, Setpoints, StageError,
    TickContext,
};

gentlegrip_core::params! {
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
    /// |---|---|---|---|
    ///
    /// The `_m` pair applies to grippers commanded in metres, the `_counts` pair to
    /// grippers commanded in counts (a Robotiq-like 0–255 finger: with 75 mm of travel,
    /// 5 counts/(N·s) ≈ 1.5 mm/(N·s) and 100 counts/s ≈ 29 mm/s).
    ///
    /// A stage without runtime state: its parameters are the stage.
    pub struct ForceToPosition {
        /// Position rate per newton of force error (integral gain).
        pub gain_m_per_n_s: f64 = 0.002 => float("m/(N·s)", 0.0, 1.0),
        /// Closing speed before contact.
        pub approach_speed_m_per_s: f64 = 0.02 => float("m/s", 0.0, 1.0),
        /// Position rate per newton of force error for count grippers.
        pub gain_counts_per_n_s: f64 = 5.0 => float("counts/(N·s)", 0.0, 1.0e4),
        /// Closing speed before contact for count grippers.
        pub approach_speed_counts_per_s: f64 = 100.0 => float("counts/s", 0.0, 1.0e5),
    }
}

#[typetag::serde(name = "force_to_position")]
impl ControllerParams for ForceToPosition {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn GripController>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(self.clone()))
    }
}

impl Lifecycle for ForceToPosition {}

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
