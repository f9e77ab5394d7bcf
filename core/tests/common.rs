//! Small in-test plugins that exercise the pipeline mechanics without any method crate.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs, dead_code)]
// Test plugins are their own parameters; runtime counters are skipped by serde.

use gentlegrip_core::*;
use serde::{Deserialize, Serialize};

/// Emits one taxel per finger with force (0, 0, `force_n`); NaN or an error at chosen reads;
/// stops producing new samples after `silent_after` reads.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScriptedSensor {
    pub fingers: usize,
    pub force_n: f64,
    pub nan_at: i64,
    pub fail_at: i64,
    pub silent_after: i64,
    #[serde(skip)]
    reads: i64,
}

impl Default for ScriptedSensor {
    fn default() -> Self {
        ScriptedSensor {
            fingers: 2,
            force_n: 1.0,
            nan_at: -1,
            fail_at: -1,
            silent_after: -1,
            reads: 0,
        }
    }
}

impl ScriptedSensor {
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::int("fingers", "1", 2, 1, 5, "fingers covered"),
        ParamSpec::float("force_n", "N", 1.0, -100.0, 100.0, "normal force reported"),
        ParamSpec::int(
            "nan_at",
            "1",
            -1,
            -1,
            i64::MAX,
            "read index that returns NaN",
        ),
        ParamSpec::int("fail_at", "1", -1, -1, i64::MAX, "read index that fails"),
        ParamSpec::int(
            "silent_after",
            "1",
            -1,
            -1,
            i64::MAX,
            "reads after which no new data comes",
        ),
    ];
}

impl Lifecycle for ScriptedSensor {}

// Test stages are their own parameters: building clones them.
#[typetag::serde(name = "test_scripted_sensor")]
impl SensorParams for ScriptedSensor {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn TactileSensor>, ParamsError> {
        Ok(Box::new(self.clone()))
    }
}
impl TactileSensor for ScriptedSensor {
    fn spec(&self) -> SensorSpec {
        SensorSpec::new("scripted", self.fingers, 100.0).with_taxels(1, TaxelQuantity::ForceN)
    }
    fn read(&mut self, now: Time, frame: &mut TactileFrame) -> Result<ReadStatus, StageError> {
        let i = self.reads;
        self.reads += 1;
        if i == self.fail_at {
            return Err(StageError::new(ErrorKind::Bus, "scripted bus failure"));
        }
        if self.silent_after >= 0 && i >= self.silent_after {
            return Ok(ReadStatus::NoNewData);
        }
        frame.stamp = now;
        frame.sequence = i as u64;
        let z = if i == self.nan_at {
            f64::NAN
        } else {
            self.force_n
        };
        for t in frame.taxels.iter_mut() {
            *t = nalgebra::Vector3::new(0.0, 0.0, z);
        }
        Ok(ReadStatus::Fresh)
    }
}
gentlegrip_core::register_plugin!(ScriptedSensor, kind: Sensor, name: "test_scripted_sensor",
    paper: "test", equation: "-", summary: "scripted test sensor", params: ScriptedSensor::PARAMS);

/// A sensor with markers only, to test incompatibility messages.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MarkerOnlySensor {}
impl Lifecycle for MarkerOnlySensor {}
// Test stages are their own parameters: building clones them.
#[typetag::serde(name = "test_marker_sensor")]
impl SensorParams for MarkerOnlySensor {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn TactileSensor>, ParamsError> {
        Ok(Box::new(self.clone()))
    }
}
impl TactileSensor for MarkerOnlySensor {
    fn spec(&self) -> SensorSpec {
        SensorSpec::new("marker-only", 2, 25.0).with_markers(63)
    }
    fn read(&mut self, _now: Time, _frame: &mut TactileFrame) -> Result<ReadStatus, StageError> {
        Ok(ReadStatus::NoNewData)
    }
}
gentlegrip_core::register_plugin!(MarkerOnlySensor, kind: Sensor, name: "test_marker_sensor",
    paper: "test", equation: "-", summary: "marker-only test sensor", params: &[]);

/// Contact force = the taxel vector; needs force taxels.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaxelForce {}
impl Lifecycle for TaxelForce {}
// Test stages are their own parameters: building clones them.
#[typetag::serde(name = "test_taxel_force")]
impl EstimatorParams for TaxelForce {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn ContactEstimator>, ParamsError> {
        Ok(Box::new(self.clone()))
    }
}
impl ContactEstimator for TaxelForce {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Taxels {
            quantity: Some(TaxelQuantity::ForceN),
            min_per_finger: 1,
        }]
    }
    fn provides(&self) -> Vec<Provision> {
        vec![Provision::ContactForce]
    }
    fn process(
        &mut self,
        _ctx: &TickContext<'_>,
        frame: &TactileFrame,
        est: &mut Estimates,
    ) -> Result<(), StageError> {
        for f in 0..frame.fingers() {
            est.contacts[f].set_force(frame.taxels_of(f)[0], 0.05);
        }
        Ok(())
    }
}
gentlegrip_core::register_plugin!(TaxelForce, kind: Estimator, name: "test_taxel_force",
    paper: "test", equation: "-", summary: "taxel = contact force", params: &[]);

/// Needs contact force from an estimator; flags slip when the normal force is below `min_n`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LowForceSlip {
    pub min_n: f64,
}
impl Default for LowForceSlip {
    fn default() -> Self {
        LowForceSlip { min_n: 0.5 }
    }
}
impl Lifecycle for LowForceSlip {}
// Test stages are their own parameters: building clones them.
#[typetag::serde(name = "test_low_force_slip")]
impl DetectorParams for LowForceSlip {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn SlipDetector>, ParamsError> {
        Ok(Box::new(self.clone()))
    }
}
impl SlipDetector for LowForceSlip {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Estimate(Provision::ContactForce)]
    }
    fn process(
        &mut self,
        _ctx: &TickContext<'_>,
        _f: &TactileFrame,
        est: &Estimates,
        slip: &mut [SlipEstimate],
    ) -> Result<(), StageError> {
        for (s, c) in slip.iter_mut().zip(&est.contacts) {
            s.state = if c.normal_n() < self.min_n {
                SlipState::Slipping
            } else {
                SlipState::Stable
            };
        }
        Ok(())
    }
}
gentlegrip_core::register_plugin!(LowForceSlip, kind: Detector, name: "test_low_force_slip",
    paper: "test", equation: "-", summary: "slip below a force", params: &[
        ParamSpec::float("min_n", "N", 0.5, 0.0, 10.0, "threshold")]);

/// Asks every finger for `force_n`, plus `step_n` per tick while slipping; fails at tick `fail_at`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StepTarget {
    pub force_n: f64,
    pub step_n: f64,
    pub fail_at: i64,
    /// Busy time per tick in microseconds (to provoke deadline misses).
    pub delay_us: i64,
    #[serde(skip)]
    ticks: i64,
}
impl Default for StepTarget {
    fn default() -> Self {
        StepTarget {
            force_n: 2.0,
            step_n: 0.1,
            fail_at: -1,
            delay_us: 0,
            ticks: 0,
        }
    }
}
impl Lifecycle for StepTarget {
    fn reset(&mut self) {
        self.ticks = 0;
    }
}
// Test stages are their own parameters: building clones them.
#[typetag::serde(name = "test_step_target")]
impl TargetParams for StepTarget {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn ForceTarget>, ParamsError> {
        Ok(Box::new(self.clone()))
    }
}
impl ForceTarget for StepTarget {
    fn process(
        &mut self,
        _ctx: &TickContext<'_>,
        _e: &Estimates,
        slip: &[SlipEstimate],
        out: &mut Setpoints,
    ) -> Result<(), StageError> {
        let t = self.ticks;
        self.ticks += 1;
        if self.delay_us > 0 {
            std::thread::sleep(std::time::Duration::from_micros(self.delay_us as u64));
        }
        if t == self.fail_at {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "scripted target failure",
            ));
        }
        for (o, s) in out.fingers.iter_mut().zip(slip) {
            let extra = if s.is_slipping() { self.step_n } else { 0.0 };
            *o = FingerSetpoint::Force(self.force_n + extra);
        }
        Ok(())
    }
}
gentlegrip_core::register_plugin!(StepTarget, kind: Target, name: "test_step_target",
    paper: "test", equation: "-", summary: "constant force", params: &[
        ParamSpec::float("force_n", "N", 2.0, 0.0, 50.0, "grip force"),
        ParamSpec::float("step_n", "N", 0.1, 0.0, 5.0, "slip step"),
        ParamSpec::int("fail_at", "1", -1, -1, i64::MAX, "tick that fails"),
        ParamSpec::int("delay_us", "us", 0, 0, 1_000_000, "busy time per tick")]);

/// Passes force setpoints through to a force-commanded gripper.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ForcePassThrough {}
impl Lifecycle for ForcePassThrough {}
// Test stages are their own parameters: building clones them.
#[typetag::serde(name = "test_force_pass_through")]
impl ControllerParams for ForcePassThrough {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn GripController>, ParamsError> {
        Ok(Box::new(self.clone()))
    }
}
impl GripController for ForcePassThrough {
    fn command_modes(&self) -> &'static [CommandMode] {
        &[CommandMode::ForceN]
    }
    fn process(
        &mut self,
        _ctx: &TickContext<'_>,
        _e: &Estimates,
        target: &Setpoints,
        out: &mut ActuatorCommand,
    ) -> Result<(), StageError> {
        for (o, t) in out.fingers.iter_mut().zip(&target.fingers) {
            match t {
                FingerSetpoint::Force(f) => *o = *f,
                FingerSetpoint::Open => *o = 0.0,
                FingerSetpoint::Hold | FingerSetpoint::Position(_) => {}
            }
        }
        Ok(())
    }
}
gentlegrip_core::register_plugin!(ForcePassThrough, kind: Controller, name: "test_force_pass_through",
    paper: "test", equation: "-", summary: "force pass-through", params: &[]);

/// A force-commanded gripper that remembers what it was sent, shared with the test via Resources.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RecordingGripper {
    pub fingers: usize,
    /// If set, the gripper enforces no force limit itself and is safe from this rate, Hz.
    pub min_control_rate_hz: Option<f64>,
    #[serde(skip)]
    pub sent: Option<std::sync::Arc<std::sync::Mutex<Vec<f64>>>>,
}
impl Default for RecordingGripper {
    fn default() -> Self {
        RecordingGripper {
            fingers: 2,
            min_control_rate_hz: None,
            sent: None,
        }
    }
}
/// The test's view of what the gripper received (last command only).
pub type Sent = std::sync::Arc<std::sync::Mutex<Vec<f64>>>;
impl Lifecycle for RecordingGripper {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        self.sent = ctx.resources.get::<Sent>().cloned();
        Ok(())
    }
}
// Test stages are their own parameters: building clones them.
#[typetag::serde(name = "test_recording_gripper")]
impl ActuatorParams for RecordingGripper {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn GripperActuator>, ParamsError> {
        Ok(Box::new(self.clone()))
    }
}
impl GripperActuator for RecordingGripper {
    fn spec(&self) -> GripperSpec {
        GripperSpec {
            model: "recording".into(),
            fingers: self.fingers,
            command_mode: CommandMode::ForceN,
            command_min: 0.0,
            command_max: 30.0,
            max_command_rate_hz: 1000.0,
            has_wrist: false,
            wrist_limit_rad: 0.0,
            force_limit: match self.min_control_rate_hz {
                Some(min_control_rate_hz) => ForceLimit::TickOnly {
                    min_control_rate_hz,
                },
                None => ForceLimit::Device { rate_hz: 1000.0 },
            },
        }
    }
    fn read_state(&mut self, now: Time, state: &mut GripperState) -> Result<(), StageError> {
        state.stamp = now;
        Ok(())
    }
    fn command(&mut self, _now: Time, command: &ActuatorCommand) -> Result<(), StageError> {
        if let Some(s) = &self.sent {
            // try_lock: a test-only sink must never block the tick.
            if let Ok(mut v) = s.try_lock() {
                v.clear();
                v.extend_from_slice(&command.fingers);
            }
        }
        Ok(())
    }
}
gentlegrip_core::register_plugin!(RecordingGripper, kind: Actuator, name: "test_recording_gripper",
    paper: "test", equation: "-", summary: "recording gripper", params: &[
        ParamSpec::int("fingers", "1", 2, 1, 5, "fingers")]);

pub const BASE: &str = r#"
name = "test"
control_rate_hz = 100.0

[sensor]
type = "test_scripted_sensor"

[[estimators]]
type = "test_taxel_force"

[detector]
type = "test_low_force_slip"

[target]
type = "test_step_target"

[controller]
type = "test_force_pass_through"

[actuator]
type = "test_recording_gripper"
"#;
