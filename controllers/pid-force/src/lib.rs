//! # gentlegrip-pid-force
//!
//! The grasping force controller of *multi-finger-biotac-force-control* (paper 004,
//! §3.3, Algorithm 1) as the controller `pid_force`, for torque-commanded hands.
//!
//! Per finger and tick:
//! - **not in contact** (Algorithm 1: "position controller"): a PD law drives the
//!   fingertip towards the closed end of its stroke at `approach_speed_m_per_s`,
//!   τ = K_v (v_approach − v) with v from the reported positions, so each finger
//!   closes until it touches the object;
//! - **in contact**: Δf = f_d − f with f the estimated normal force, and
//!   τ = τ_ff + K_p Δf + K_i ∫Δf dt + K_d dΔf/dt, where τ_ff = f_d · lever is the
//!   torque that holds f_d statically (ours: it makes the PID trim an offset
//!   instead of building the whole torque in its integral);
//! - the integral is clamped to ±`integral_limit_nm` (anti-windup) and reset when
//!   contact is lost.
//!
//! The paper uses a PID and gives no gains; ours (for the fingertip lever and
//! mass of the simulated Shadow-like hand: 5 cm, 30 g), with units and defaults:
//! [`PidForceParams`]. Real-time safe.

use gentlegrip_core::{
    ActuatorCommand, BuildContext, CommandMode, ControllerParams, Estimates, FingerSetpoint,
    GripController, Lifecycle, MAX_FINGERS, ParamsError, Provision, Requirement, Setpoints,
    StageError, StartContext, TickContext,
};

gentlegrip_core::params! {
    /// Parameters of [`PidForce`] (`pid_force`), paper 004 Algorithm 1 (gains ours).
    pub struct PidForceParams {
        /// K_p: torque per newton of force error.
        pub kp_nm_per_n: f64 = 0.01 => float("N·m/N", 0.0, 10.0),
        /// K_i: torque per newton-second of integrated force error.
        pub ki_nm_per_n_s: f64 = 0.2 => float("N·m/(N·s)", 0.0, 100.0),
        /// K_d: torque per newton per second of force-error change.
        pub kd_nm_s_per_n: f64 = 0.0 => float("N·m·s/N", 0.0, 10.0),
        /// Joint-to-fingertip lever for the static feedforward τ_ff = f_d · lever (0 turns it off).
        pub lever_m: f64 = 0.05 => float("m", 0.0, 1.0),
        /// Largest |K_i ∫Δf dt| (anti-windup clamp).
        pub integral_limit_nm: f64 = 0.2 => float("N·m", 0.0, 100.0),
        /// Closing speed before contact.
        pub approach_speed_m_per_s: f64 = 0.03 => float("m/s", 0.0, 1.0),
        /// K_v: torque per m/s of approach-speed error.
        pub approach_gain_nm_s_per_m: f64 = 0.5 => float("N·m·s/m", 0.0, 100.0),
    }
}

/// The controller (`pid_force`): the parameters and each finger's integral,
/// last force error and last position.
#[derive(Debug, Clone, PartialEq)]
pub struct PidForce {
    params: PidForceParams,
    state: [FingerState; MAX_FINGERS],
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct FingerState {
    integral_nm: f64,
    last_error_n: Option<f64>,
    last_position_m: Option<f64>,
}

impl PidForce {
    /// A controller with these parameters and no history (what `build` makes).
    pub fn new(params: PidForceParams) -> Self {
        PidForce {
            params,
            state: [FingerState::default(); MAX_FINGERS],
        }
    }
}

#[typetag::serde(name = "pid_force")]
impl ControllerParams for PidForceParams {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn GripController>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(PidForce::new(self.clone())))
    }
}

impl Lifecycle for PidForce {
    fn start(&mut self, _ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        self.reset();
        Ok(())
    }

    fn reset(&mut self) {
        self.state = [FingerState::default(); MAX_FINGERS];
    }
}

impl GripController for PidForce {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Estimate(Provision::ContactForce)]
    }

    fn command_modes(&self) -> &'static [CommandMode] {
        &[CommandMode::TorqueNm]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        estimates: &Estimates,
        target: &Setpoints,
        out: &mut ActuatorCommand,
    ) -> Result<(), StageError> {
        let dt = ctx.period.as_secs_f64().max(1e-9);
        let p = &self.params;
        // The builder refuses more than MAX_FINGERS fingers: `min` never truncates.
        let fingers = out.fingers.len().min(MAX_FINGERS);
        for i in 0..fingers {
            let st = &mut self.state[i];
            let position = ctx.gripper.positions.get(i).copied().unwrap_or(f64::NAN);
            let speed = match st.last_position_m {
                Some(p) if position.is_finite() => (position - p) / dt,
                _ => 0.0,
            };
            st.last_position_m = position.is_finite().then_some(position);
            let contact = estimates
                .contacts
                .get(i)
                .filter(|c| c.valid && c.in_contact);
            out.fingers[i] = match (target.fingers[i], contact) {
                (FingerSetpoint::Open, _) => {
                    *st = FingerState {
                        last_position_m: st.last_position_m,
                        ..FingerState::default()
                    };
                    -p.approach_gain_nm_s_per_m * (p.approach_speed_m_per_s + speed)
                }
                (FingerSetpoint::Hold, _) | (FingerSetpoint::Position(_), _) => out.fingers[i],
                (FingerSetpoint::Force(_), None) => {
                    st.integral_nm = 0.0;
                    st.last_error_n = None;
                    p.approach_gain_nm_s_per_m * (p.approach_speed_m_per_s - speed)
                }
                (FingerSetpoint::Force(f_d), Some(c)) => {
                    let error = f_d - c.normal_n();
                    st.integral_nm = (st.integral_nm + p.ki_nm_per_n_s * error * dt)
                        .clamp(-p.integral_limit_nm, p.integral_limit_nm);
                    let derivative = st.last_error_n.map_or(0.0, |e| (error - e) / dt);
                    st.last_error_n = Some(error);
                    f_d * p.lever_m
                        + p.kp_nm_per_n * error
                        + st.integral_nm
                        + p.kd_nm_s_per_n * derivative
                }
            };
        }
        out.wrist_angle_rad = target.wrist_angle_rad;
        Ok(())
    }
}

gentlegrip_core::register_plugin!(PidForceParams, kind: Controller, name: "pid_force",
    paper: "multi-finger-biotac-force-control (§3.3, Algorithm 1: position control until contact, then PID force control)",
    equation: "τ = f_d L + K_p Δf + K_i ∫Δf dt + K_d dΔf/dt, Δf = f_d − f; before contact τ = K_v (v_a − v)",
    summary: "per-finger PID force control to joint torque",
    params: PidForceParams::PARAMS);

#[cfg(test)]
mod tests {
    use super::*;
    use gentlegrip_core::{GripperSpec, GripperState, SensorSpec, TaskContext, TaskPhase, Time};
    use nalgebra::Vector3;

    fn tick(pid: &mut PidForce, position_m: f64, force_n: Option<f64>, f_d: f64) -> f64 {
        let task = TaskContext::in_phase(TaskPhase::Grasp);
        let mut gripper = GripperState::new(1);
        gripper.positions[0] = position_m;
        let sensor = SensorSpec::new("test", 1, 100.0);
        let spec = GripperSpec {
            model: "test".into(),
            fingers: 1,
            command_mode: CommandMode::TorqueNm,
            command_min: -0.5,
            command_max: 0.5,
            max_command_rate_hz: 500.0,
            has_wrist: false,
            wrist_limit_rad: 0.0,
            force_limit: gentlegrip_core::ForceLimit::Device { rate_hz: 1000.0 },
        };
        let ctx = TickContext {
            now: Time::ZERO,
            period: Time::from_millis(10),
            frame_fresh: true,
            task: &task,
            gripper: &gripper,
            sensor: &sensor,
            gripper_spec: &spec,
        };
        let mut e = Estimates::new(1);
        if let Some(f) = force_n {
            e.contacts[0].set_force(Vector3::new(0.0, 0.0, f), 0.2);
        }
        let mut target = Setpoints::new(1);
        target.fingers[0] = FingerSetpoint::Force(f_d);
        let mut out = ActuatorCommand::new(CommandMode::TorqueNm, 1);
        pid.process(&ctx, &e, &target, &mut out).unwrap();
        out.fingers[0]
    }

    #[test]
    fn before_contact_it_closes_at_the_approach_speed() {
        let mut pid = PidForce::new(PidForceParams::default());
        // At rest: full approach torque K_v v_a; moving at v_a: none.
        let t0 = tick(&mut pid, 0.0, None, 1.0);
        assert!((t0 - 0.5 * 0.03).abs() < 1e-12, "{t0}");
        let t1 = tick(&mut pid, 0.0003, None, 1.0);
        assert!(t1.abs() < 1e-12, "{t1}");
    }

    #[test]
    fn in_contact_it_holds_f_d_statically_and_integrates_the_error_with_a_clamp() {
        let mut pid = PidForce::new(PidForceParams::default());
        // At the target force: just the feedforward f_d · L.
        let t = tick(&mut pid, 0.02, Some(1.0), 1.0);
        assert!((t - 0.05).abs() < 1e-12, "{t}");
        // Too little force: more torque, growing with the integral.
        let a = tick(&mut pid, 0.02, Some(0.5), 1.0);
        let b = tick(&mut pid, 0.02, Some(0.5), 1.0);
        assert!(a > 0.05 && b > a, "{a} {b}");
        // A persistent 0.75 N shortfall: the integral stops at its clamp.
        for _ in 0..10_000 {
            tick(&mut pid, 0.02, Some(0.25), 1.0);
        }
        let saturated = tick(&mut pid, 0.02, Some(0.25), 1.0);
        assert!(
            (saturated - (0.05 + 0.01 * 0.75 + 0.2)).abs() < 1e-9,
            "{saturated}"
        );
        // Losing contact resets the integral.
        tick(&mut pid, 0.02, None, 1.0);
        let again = tick(&mut pid, 0.02, Some(1.0), 1.0);
        assert!((again - 0.05).abs() < 1e-12, "{again}");
    }
}
