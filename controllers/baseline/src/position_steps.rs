use gentlegrip_core::{
    BuildContext, CommandMode, Estimates, FingerSetpoint, ForceTarget, Lifecycle, ParamsError,
    Provision, Requirement, Setpoints, SlipEstimate, StageError, TargetParams, TaskPhase,
    TickContext, Time,
};

gentlegrip_core::params! {
    /// A staircase of jaw positions from first touch: the data-collection
    /// protocol of paper 002 §4.2.1 (the object held still between the
    /// fingers; from the position where the sensor just touches it, the
    /// gripper closes `steps` times by `step_m`, `interval_s` apart).
    ///
    /// While grasping: until a finger touches, every finger is asked for
    /// `touch_force_n` (the force loop closes at its approach speed); at the
    /// first touch each finger's position p₀ is kept, and after k whole
    /// intervals the finger is sent to p₀ + min(k, steps)·step_m. Lifting and
    /// holding keep the last step; release opens; idle holds. The paper gives
    /// neither the step nor the touch force: both are ours and parameters.
    /// A gripper commanded in metres is required.
    pub struct PositionSteps {
        /// Closing per step, m (ours: 0.2 mm).
        pub step_m: f64 = 2e-4 => float("m", 0.0, 0.01),
        /// Steps after the first touch (the paper: 10).
        pub steps: usize = 10 => int("1", 1, 1000),
        /// Time between steps, s (the paper: 12 s).
        pub interval_s: f64 = 12.0 => float("s", 0.001, 3600.0),
        /// Force per finger asked for until the first touch, N (ours).
        pub touch_force_n: f64 = 0.05 => float("N", 0.0, 10.0),
    }
}

/// The `position_steps` target: its parameters and, from the first touch,
/// each finger's starting position.
#[derive(Debug, Clone, PartialEq)]
pub struct PositionStepsTarget {
    params: PositionSteps,
    /// When the first finger touched, and every finger's position then.
    start: Option<Time>,
    origin_m: Vec<f64>,
}

#[typetag::serde(name = "position_steps")]
impl TargetParams for PositionSteps {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn ForceTarget>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(PositionStepsTarget {
            params: self.clone(),
            start: None,
            origin_m: Vec::new(),
        }))
    }
}

impl Lifecycle for PositionStepsTarget {
    fn start(&mut self, ctx: &mut gentlegrip_core::StartContext<'_>) -> Result<(), StageError> {
        self.origin_m = vec![0.0; ctx.gripper.fingers];
        self.start = None;
        Ok(())
    }

    fn reset(&mut self) {
        self.start = None;
    }
}

impl PositionStepsTarget {
    /// Steps taken by `elapsed` since the first touch.
    pub fn steps_at(&self, elapsed: Time) -> usize {
        let k = elapsed.as_secs_f64() / self.params.interval_s;
        (k.floor() as usize).min(self.params.steps)
    }
}

impl ForceTarget for PositionStepsTarget {
    fn requirements(&self) -> Vec<Requirement> {
        vec![
            Requirement::Estimate(Provision::ContactForce),
            Requirement::CommandMode(CommandMode::PositionM),
        ]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        estimates: &Estimates,
        _slip: &[SlipEstimate],
        out: &mut Setpoints,
    ) -> Result<(), StageError> {
        out.wrist_angle_rad = ctx.task.wrist_angle_rad;
        let engaged = matches!(
            ctx.task.phase,
            TaskPhase::Grasp | TaskPhase::Lift | TaskPhase::Hold
        );
        if !engaged {
            // Idle or released: the next grasp starts its own staircase.
            self.start = None;
            out.set_all(FingerSetpoint::in_phase(
                ctx.task.phase,
                FingerSetpoint::Hold,
            ));
            return Ok(());
        }
        if self.start.is_none() && estimates.contacts.iter().any(|c| c.valid && c.in_contact) {
            self.start = Some(ctx.now);
            let n = self.origin_m.len().min(ctx.gripper.positions.len());
            self.origin_m[..n].copy_from_slice(&ctx.gripper.positions[..n]);
        }
        match self.start {
            None => out.set_all(FingerSetpoint::Force(self.params.touch_force_n)),
            Some(t0) => {
                let k = self.steps_at(ctx.now.saturating_sub(t0));
                let closing = k as f64 * self.params.step_m;
                for (s, p) in out.fingers.iter_mut().zip(&self.origin_m) {
                    *s = FingerSetpoint::Position(p + closing);
                }
            }
        }
        Ok(())
    }
}

gentlegrip_core::register_plugin!(PositionSteps, kind: Target, name: "position_steps",
    paper: "slip-aware-handling-gelsight-vit (§4.2.1: the ViT's data collection, ten position steps 12 s apart)",
    equation: "p = p₀ + min(⌊(t − t₀)/Δt⌋, N) · Δp from the first touch at t₀",
    summary: "closes in equal position steps from first touch, to record tactile frames",
    params: PositionSteps::PARAMS);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_staircase_counts_whole_intervals_and_stops_at_the_last_step() {
        let t = PositionStepsTarget {
            params: PositionSteps {
                steps: 3,
                interval_s: 2.0,
                ..Default::default()
            },
            start: None,
            origin_m: vec![0.0; 2],
        };
        assert_eq!(t.steps_at(Time::from_secs_f64(1.999)), 0);
        assert_eq!(t.steps_at(Time::from_secs_f64(2.0)), 1);
        assert_eq!(t.steps_at(Time::from_secs_f64(5.0)), 2);
        assert_eq!(t.steps_at(Time::from_secs_f64(100.0)), 3);
    }
}
