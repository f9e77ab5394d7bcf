//! The stage traits of the tick.
//!
//! `sensor.read → estimators → detector → estimators' after-slip phase → force target →
//! controller → supervisor → actuator`.
//!
//! Every trait shares one [`Lifecycle`] with no-op defaults. Methods marked
//! **real-time safe** run inside the tick and must not allocate, block on a lock,
//! do I/O (other than the sensor read and actuator write) or format strings;
//! the zero-allocation test enforces the first of these for every preset.
//!
//! Stages are runtime objects: plugins build them from plain parameters (see
//! [`crate::build`]), so the traits here carry no serde.
//!
//! By construction a sensor cannot command: [`TactileSensor`] gets no access to
//! the actuator or to any command, and only the pipeline (after the supervisor)
//! calls [`GripperActuator::command`].

use crate::error::StageError;
use crate::msg::{
    ActuatorCommand, Estimates, GripperState, ReadStatus, Setpoints, SlipEstimate, TactileFrame,
    TaskContext,
};
use crate::resources::Resources;
use crate::spec::{CommandMode, GripperSpec, Provision, Requirement, SensorSpec};
use crate::time::Time;

/// What a stage may look at when it starts: the specs it is wired to and the host's resources.
pub struct StartContext<'a> {
    /// The pipeline's sensor.
    pub sensor: &'a SensorSpec,
    /// The pipeline's gripper.
    pub gripper: &'a GripperSpec,
    /// The pipeline's control period.
    pub control_period: Time,
    /// Values the host offers (simulator ports, buses, models).
    pub resources: &'a mut Resources,
}

/// The lifecycle every stage shares. All methods have no-op defaults.
pub trait Lifecycle {
    /// The stage's name in messages. A pipeline built from a file names each stage by
    /// its `type` instead; this default (the Rust type's own name) names stages a
    /// program builds itself.
    fn type_name(&self) -> &'static str {
        let full = std::any::type_name::<Self>();
        let path = full.split('<').next().unwrap_or(full);
        path.rsplit("::").next().unwrap_or(path)
    }
    /// Called once after the pipeline is built and before the first tick: open
    /// devices, take resources, size internal buffers. May allocate; not real-time safe.
    fn start(&mut self, _ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        Ok(())
    }
    /// Forget everything learned about the current object, for a new grasp. Real-time safe.
    fn reset(&mut self) {}
    /// Called once when the pipeline stops: release devices. Not real-time safe.
    fn stop(&mut self) {}
}

/// What every processing stage sees each tick besides its inputs.
#[derive(Clone, Copy)]
pub struct TickContext<'a> {
    /// The pipeline clock at this tick.
    pub now: Time,
    /// The control period (time since the previous tick in a fixed-rate loop).
    pub period: Time,
    /// Whether the frame is new this tick (`false`: the previous frame, repeated).
    pub frame_fresh: bool,
    /// What the application asks of the grasp.
    pub task: &'a TaskContext,
    /// The gripper's latest reported state.
    pub gripper: &'a GripperState,
    /// The sensor's spec.
    pub sensor: &'a SensorSpec,
    /// The gripper's spec.
    pub gripper_spec: &'a GripperSpec,
}

/// A tactile sensor: hardware driver or simulated model. Reads only; cannot command.
pub trait TactileSensor: Lifecycle + Send {
    /// What the sensor delivers; the builder sizes the frame from it. Called at build time.
    fn spec(&self) -> SensorSpec;
    /// Write the newest sample into `frame` (all buffers are pre-sized from [`Self::spec`]).
    /// Return [`ReadStatus::NoNewData`] and leave `frame` untouched if nothing new arrived.
    /// **Real-time safe.**
    fn read(&mut self, now: Time, frame: &mut TactileFrame) -> Result<ReadStatus, StageError>;
}

/// Raw frame → contact estimates and object beliefs (calibration, contact regions,
/// friction and weight, material). Estimators run in order; each sees what earlier
/// ones wrote.
pub trait ContactEstimator: Lifecycle + Send {
    /// What this estimator needs. Called at build time.
    fn requirements(&self) -> Vec<Requirement> {
        Vec::new()
    }
    /// What this estimator writes for later stages. Called at build time.
    fn provides(&self) -> Vec<Provision>;
    /// Labels of the object classes this estimator scores, if it provides
    /// [`Provision::ObjectClass`]; the builder sizes the belief's probabilities from them.
    fn class_labels(&self) -> Vec<String> {
        Vec::new()
    }
    /// Update `estimates` from the frame. **Real-time safe.**
    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        frame: &TactileFrame,
        estimates: &mut Estimates,
    ) -> Result<(), StageError>;
    /// Update the estimates that depend on this tick's slip decision (for example a
    /// friction coefficient measured at slip onset). Runs after the detector, in chain
    /// order, so the force target sees the result in the same tick. Default: nothing.
    /// **Real-time safe.**
    fn after_slip(
        &mut self,
        _ctx: &TickContext<'_>,
        _frame: &TactileFrame,
        _slip: &[SlipEstimate],
        _estimates: &mut Estimates,
    ) -> Result<(), StageError> {
        Ok(())
    }
}

/// Decides per finger whether the contact slips.
pub trait SlipDetector: Lifecycle + Send {
    /// What this detector needs. Called at build time.
    fn requirements(&self) -> Vec<Requirement> {
        Vec::new()
    }
    /// Write one [`SlipEstimate`] per finger into `slip`. **Real-time safe.**
    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        frame: &TactileFrame,
        estimates: &Estimates,
        slip: &mut [SlipEstimate],
    ) -> Result<(), StageError>;
}

/// Decides how firmly each finger should hold (force search, regulation, minimum force),
/// as [`Setpoints`]: a force, a position, open or hold per finger. The trait keeps the
/// design card's name; its output is named for what it carries.
pub trait ForceTarget: Lifecycle + Send {
    /// What this target needs. Called at build time.
    fn requirements(&self) -> Vec<Requirement> {
        Vec::new()
    }
    /// Write a setpoint per finger into `out`. **Real-time safe.**
    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        estimates: &Estimates,
        slip: &[SlipEstimate],
        out: &mut Setpoints,
    ) -> Result<(), StageError>;
}

/// Turns setpoints into gripper commands (admittance, PID, LQR, position pass-through).
pub trait GripController: Lifecycle + Send {
    /// What this controller needs. Called at build time.
    fn requirements(&self) -> Vec<Requirement> {
        Vec::new()
    }
    /// The command modes this controller can produce; the gripper's must be among them.
    fn command_modes(&self) -> &'static [CommandMode];
    /// Write a command in `out.mode` per finger. **Real-time safe.**
    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        estimates: &Estimates,
        target: &Setpoints,
        out: &mut ActuatorCommand,
    ) -> Result<(), StageError>;
}

/// A gripper: hardware driver or simulated model.
///
/// Every command carries the supervisor's force cap ([`ActuatorCommand::force_limit_n`])
/// and, for position modes, its speed limit ([`ActuatorCommand::speed_limit_per_s`]).
/// A driver whose device can limit force itself (a Robotiq force setting, a motor
/// current limit) maps both onto the device with every command and declares
/// [`crate::ForceLimit::Device`] in its spec; one that cannot declares
/// [`crate::ForceLimit::TickOnly`] with the slowest control rate at which the
/// supervisor's once-per-tick check is enough, and the builder refuses slower pipelines.
pub trait GripperActuator: Lifecycle + Send {
    /// What the gripper accepts, including who enforces the force cap. Called at build time.
    fn spec(&self) -> GripperSpec;
    /// Write the gripper's current state into `state`. **Real-time safe.**
    fn read_state(&mut self, now: Time, state: &mut GripperState) -> Result<(), StageError>;
    /// Send a command that the supervisor has already checked, with its force and
    /// speed limits. **Real-time safe.**
    fn command(&mut self, now: Time, command: &ActuatorCommand) -> Result<(), StageError>;
}
