use crate::error::StageError;
use crate::msg::{ActuatorCommand, Estimates, GripperState, Setpoints, SlipEstimate, TactileFrame};
use crate::pipeline::check::unmet;
use crate::pipeline::start::StartOrder;
use crate::pipeline::tick::Pipeline;
use crate::registry::PluginKind;
use crate::resources::Resources;
use crate::spec::{CommandMode, ForceLimit, GripperSpec, Provision, Requirement, SensorSpec};
use crate::stage::{
    ContactEstimator, ForceTarget, GripController, GripperActuator, SlipDetector, StartContext,
    TactileSensor,
};
use crate::supervisor::{Interventions, Supervisor, SupervisorConfig};
use crate::time::Time;
use std::fmt;

/// A stage's place in the tick, for messages and fault records.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StageRole {
    /// The tactile sensor.
    Sensor,
    /// The estimator at this index of the chain.
    Estimator(usize),
    /// The slip detector.
    Detector,
    /// The force target.
    Target,
    /// The controller.
    Controller,
    /// The gripper actuator.
    Actuator,
}

impl StageRole {
    /// The pipeline-file key of this stage (`estimators` for every estimator).
    pub fn config_key(self) -> &'static str {
        match self {
            StageRole::Sensor => "sensor",
            StageRole::Estimator(_) => "estimators",
            StageRole::Detector => "detector",
            StageRole::Target => "target",
            StageRole::Controller => "controller",
            StageRole::Actuator => "actuator",
        }
    }
}

impl fmt::Display for StageRole {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StageRole::Estimator(i) => write!(f, "estimators[{i}]"),
            other => f.write_str(other.config_key()),
        }
    }
}

/// Why a pipeline could not be built. Every message names the stages involved.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BuildError {
    /// The control rate is not a positive finite number or exceeds the gripper's.
    #[error("control rate {rate_hz} Hz is invalid: {why}")]
    InvalidRate {
        /// The rate asked for, Hz.
        rate_hz: f64,
        /// Why it is invalid.
        why: String,
    },
    /// The sensor covers more fingers than the gripper has, or none.
    #[error(
        "sensor `{sensor}` covers {sensor_fingers} finger(s) but gripper `{gripper}` has {gripper_fingers}; a sensor must cover 1 to {gripper_fingers} fingers"
    )]
    FingerMismatch {
        /// Sensor model.
        sensor: String,
        /// Fingers the sensor covers.
        sensor_fingers: usize,
        /// Gripper model.
        gripper: String,
        /// Fingers the gripper has.
        gripper_fingers: usize,
    },
    /// A stage needs something the sensor, gripper or earlier estimators do not give.
    #[error("{role} `{stage}` needs {requirement}, but {have}")]
    Unmet {
        /// Where the stage sits.
        role: StageRole,
        /// The stage's type name.
        stage: String,
        /// What it needs.
        requirement: String,
        /// What there is instead.
        have: String,
    },
    /// The controller cannot produce the gripper's command mode.
    #[error(
        "controller `{controller}` produces {modes}, but gripper `{gripper}` is commanded by {mode}"
    )]
    CommandMode {
        /// Controller type name.
        controller: String,
        /// What it produces.
        modes: String,
        /// Gripper model.
        gripper: String,
        /// What the gripper takes.
        mode: CommandMode,
    },
    /// A parameter of a stage (or of the supervisor) is outside its allowed range.
    #[error("{} `{stage}`: parameter `{key}` = {value} is out of range: allowed {range}", role.map_or("supervisor".to_string(), |r| r.to_string()))]
    OutOfRange {
        /// Where the stage sits (`None`: the supervisor).
        role: Option<StageRole>,
        /// The stage's type name, or "supervisor".
        stage: String,
        /// The parameter.
        key: String,
        /// The value set.
        value: f64,
        /// The allowed range with its unit.
        range: String,
    },
    /// A stage's start failed.
    #[error("{role} `{stage}` failed to start: {source}")]
    Start {
        /// Where the stage sits.
        role: StageRole,
        /// The stage's type name.
        stage: String,
        /// The stage's error.
        source: StageError,
    },
}

impl BuildError {
    /// The stage the error is about, if one.
    pub fn role(&self) -> Option<StageRole> {
        match self {
            BuildError::Unmet { role, .. } | BuildError::Start { role, .. } => Some(*role),
            BuildError::CommandMode { .. } => Some(StageRole::Controller),
            BuildError::FingerMismatch { .. } => Some(StageRole::Sensor),
            BuildError::OutOfRange { role, .. } => *role,
            BuildError::InvalidRate { .. } => None,
        }
    }
}

/// Assembles a [`Pipeline`] from stages, checks it, sizes every buffer and starts it.
pub struct PipelineBuilder {
    pub(crate) name: String,
    pub(crate) control_rate_hz: f64,
    pub(crate) sensor: Box<dyn TactileSensor>,
    pub(crate) estimators: Vec<Box<dyn ContactEstimator>>,
    pub(crate) detector: Option<Box<dyn SlipDetector>>,
    pub(crate) target: Box<dyn ForceTarget>,
    pub(crate) controller: Box<dyn GripController>,
    pub(crate) actuator: Box<dyn GripperActuator>,
    pub(crate) supervisor: SupervisorConfig,
}

impl PipelineBuilder {
    /// A pipeline of the four stages every grasp needs, at 50 Hz, with the default supervisor.
    pub fn new(
        sensor: Box<dyn TactileSensor>,
        target: Box<dyn ForceTarget>,
        controller: Box<dyn GripController>,
        actuator: Box<dyn GripperActuator>,
    ) -> Self {
        PipelineBuilder {
            name: "pipeline".into(),
            control_rate_hz: 50.0,
            sensor,
            estimators: Vec::new(),
            detector: None,
            target,
            controller,
            actuator,
            supervisor: SupervisorConfig::default(),
        }
    }
    /// Name for messages and records.
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }
    /// Control rate in hertz (default 50 Hz).
    pub fn control_rate_hz(mut self, rate_hz: f64) -> Self {
        self.control_rate_hz = rate_hz;
        self
    }
    /// Append an estimator to the chain.
    pub fn estimator(mut self, estimator: Box<dyn ContactEstimator>) -> Self {
        self.estimators.push(estimator);
        self
    }
    /// Set the slip detector (without one, every finger's slip state stays `Unknown`).
    pub fn detector(mut self, detector: Box<dyn SlipDetector>) -> Self {
        self.detector = Some(detector);
        self
    }
    /// Set the supervisor's limits.
    pub fn supervisor(mut self, config: SupervisorConfig) -> Self {
        self.supervisor = config;
        self
    }

    /// The actuator's type name and spec (what a host needs to wire it before building).
    pub fn actuator(&self) -> (&'static str, GripperSpec) {
        (self.actuator.typetag_name(), self.actuator.spec())
    }

    /// Check rates, finger counts, every requirement and the command mode, without
    /// starting anything. Returns the sensor's and gripper's specs.
    pub fn validate(&self) -> Result<(SensorSpec, GripperSpec), BuildError> {
        supervisor_ranges(&self.supervisor)?;
        let specs = validate_parts(
            self.control_rate_hz,
            self.sensor.as_ref(),
            &self.estimators,
            self.detector.as_deref(),
            self.target.as_ref(),
            self.controller.as_ref(),
            self.actuator.as_ref(),
        )?;
        safe_rate(self.control_rate_hz, &self.supervisor, &specs.1)?;
        Ok(specs)
    }

    /// Validate, allocate every buffer, start every stage (sensor and actuator first)
    /// and read the gripper's pose as the supervisor's first hold. Not real-time safe.
    pub fn build(mut self, resources: &mut Resources) -> Result<Pipeline, BuildError> {
        let (sensor_spec, gripper_spec) = self.validate()?;
        let period = Time::period_of_hz(self.control_rate_hz);
        let mut ctx = StartContext {
            sensor: &sensor_spec,
            gripper: &gripper_spec,
            control_period: period,
            resources,
        };
        let mut order = StartOrder::new(
            &mut *self.sensor,
            Some(&mut *self.actuator),
            &mut self.estimators,
            self.detector.as_deref_mut(),
            &mut *self.target,
            &mut *self.controller,
        );
        if let Some(e) = order.start(&mut ctx, |_, _| false).failure {
            return Err(e);
        }
        drop(order);

        let fingers = gripper_spec.fingers;
        let mut gripper_state = GripperState::new(fingers);
        self.actuator
            .read_state(Time::ZERO, &mut gripper_state)
            .map_err(|source| BuildError::Start {
                role: StageRole::Actuator,
                stage: self.actuator.typetag_name().to_string(),
                source,
            })?;
        let mode = gripper_spec.command_mode;
        let mut initial = ActuatorCommand::new(mode, fingers);
        if matches!(mode, CommandMode::PositionM | CommandMode::PositionCounts) {
            initial.fingers.copy_from_slice(&gripper_state.positions);
        }
        let mut estimates = Estimates::new(fingers);
        if let Some(labels) = self
            .estimators
            .iter()
            .map(|e| e.class_labels())
            .find(|l| !l.is_empty())
        {
            estimates.belief.class_probabilities = vec![0.0; labels.len()];
            estimates.belief.class_labels = labels;
        }
        Ok(Pipeline {
            name: self.name,
            period,
            frame: TactileFrame::for_spec(&sensor_spec),
            scratch: TactileFrame::for_spec(&sensor_spec),
            frame_accepted: false,
            started_at: None,
            gripper_state,
            estimates,
            slip: vec![SlipEstimate::default(); fingers],
            target_out: Setpoints::new(fingers),
            requested: initial.clone(),
            commanded: initial.clone(),
            supervisor: Supervisor::new(self.supervisor, initial),
            interventions: Interventions::default(),
            totals: Interventions::default(),
            fault: None,
            index: 0,
            sensor_spec,
            gripper_spec,
            sensor: self.sensor,
            estimators: self.estimators,
            detector: self.detector,
            target: self.target,
            controller: self.controller,
            actuator: self.actuator,
            stopped: false,
        })
    }
}

/// Refuse control rates at which the supervisor cannot keep its promises.
///
/// - The stale-sensor watchdog acts only when the pipeline ticks: a control period
///   longer than `stale_after_s` would let the gripper act on a dead sensor for
///   longer than the timeout promises.
/// - A gripper that does not enforce the force limit itself ([`ForceLimit::TickOnly`])
///   is capped only at ticks, and its driver states the slowest rate at which that holds.
pub(crate) fn safe_rate(
    rate: f64,
    supervisor: &SupervisorConfig,
    gripper: &GripperSpec,
) -> Result<(), BuildError> {
    let period_s = 1.0 / rate;
    if period_s > supervisor.stale_after_s {
        return Err(BuildError::InvalidRate {
            rate_hz: rate,
            why: format!(
                "its period ({period_s} s) is longer than the supervisor's stale-sensor timeout \
                 stale_after_s = {} s, so a dead sensor could go unnoticed for a whole period; \
                 use at least {} Hz or raise [supervisor] stale_after_s",
                supervisor.stale_after_s,
                1.0 / supervisor.stale_after_s
            ),
        });
    }
    if let ForceLimit::TickOnly {
        min_control_rate_hz,
    } = gripper.force_limit
        && rate < min_control_rate_hz
    {
        return Err(BuildError::InvalidRate {
            rate_hz: rate,
            why: format!(
                "gripper `{}` does not enforce the force cap itself, so only the supervisor's \
                 per-tick check holds it, which its driver states is safe from {min_control_rate_hz} Hz",
                gripper.model
            ),
        });
    }
    Ok(())
}

/// The builder's checks over borrowed stages; shared by [`PipelineBuilder::validate`]
/// and the config loader (which validates before it owns a builder). Both then check
/// [`safe_rate`] against their supervisor.
pub(crate) fn validate_parts(
    rate: f64,
    sensor: &dyn TactileSensor,
    estimators: &[Box<dyn ContactEstimator>],
    detector: Option<&dyn SlipDetector>,
    target: &dyn ForceTarget,
    controller: &dyn GripController,
    actuator: &dyn GripperActuator,
) -> Result<(SensorSpec, GripperSpec), BuildError> {
    let sensor_spec = sensor.spec();
    let gripper = actuator.spec();
    if !(rate.is_finite() && rate > 0.0) {
        return Err(BuildError::InvalidRate {
            rate_hz: rate,
            why: "it must be a positive number".into(),
        });
    }
    if rate > gripper.max_command_rate_hz {
        return Err(BuildError::InvalidRate {
            rate_hz: rate,
            why: format!(
                "gripper `{}` accepts at most {} Hz",
                gripper.model, gripper.max_command_rate_hz
            ),
        });
    }
    if sensor_spec.fingers == 0 || sensor_spec.fingers > gripper.fingers {
        return Err(BuildError::FingerMismatch {
            sensor: sensor_spec.model.clone(),
            sensor_fingers: sensor_spec.fingers,
            gripper: gripper.model.clone(),
            gripper_fingers: gripper.fingers,
        });
    }
    ranges(
        StageRole::Sensor,
        PluginKind::Sensor,
        sensor.typetag_name(),
        sensor,
    )?;
    for (i, e) in estimators.iter().enumerate() {
        ranges(
            StageRole::Estimator(i),
            PluginKind::Estimator,
            e.typetag_name(),
            e.as_ref(),
        )?;
    }
    if let Some(d) = detector {
        ranges(
            StageRole::Detector,
            PluginKind::Detector,
            d.typetag_name(),
            d,
        )?;
    }
    ranges(
        StageRole::Target,
        PluginKind::Target,
        target.typetag_name(),
        target,
    )?;
    ranges(
        StageRole::Controller,
        PluginKind::Controller,
        controller.typetag_name(),
        controller,
    )?;
    ranges(
        StageRole::Actuator,
        PluginKind::Actuator,
        actuator.typetag_name(),
        actuator,
    )?;
    let check = |role: StageRole, stage: &str, reqs: Vec<Requirement>, provided: &[Provision]| {
        for req in &reqs {
            if let Some(have) = unmet(req, &sensor_spec, &gripper, provided) {
                return Err(BuildError::Unmet {
                    role,
                    stage: stage.to_string(),
                    requirement: req.to_string(),
                    have,
                });
            }
        }
        Ok(())
    };
    let mut provided: Vec<Provision> = Vec::new();
    for (i, e) in estimators.iter().enumerate() {
        check(
            StageRole::Estimator(i),
            e.typetag_name(),
            e.requirements(),
            &provided,
        )?;
        provided.extend(e.provides());
    }
    if let Some(d) = detector {
        check(
            StageRole::Detector,
            d.typetag_name(),
            d.requirements(),
            &provided,
        )?;
    }
    check(
        StageRole::Target,
        target.typetag_name(),
        target.requirements(),
        &provided,
    )?;
    check(
        StageRole::Controller,
        controller.typetag_name(),
        controller.requirements(),
        &provided,
    )?;
    let modes = controller.command_modes();
    if !modes.contains(&gripper.command_mode) {
        return Err(BuildError::CommandMode {
            controller: controller.typetag_name().to_string(),
            modes: modes
                .iter()
                .map(|m| m.to_string())
                .collect::<Vec<_>>()
                .join(" or "),
            gripper: gripper.model.clone(),
            mode: gripper.command_mode,
        });
    }
    Ok((sensor_spec, gripper))
}

/// A stage's parameters against its registered ranges (stages built in code skip the
/// file loader's checks, so the builder repeats them). Unregistered stages pass.
fn ranges<T: serde::Serialize + ?Sized>(
    role: StageRole,
    kind: PluginKind,
    name: &str,
    stage: &T,
) -> Result<(), BuildError> {
    let Some(desc) = crate::registry::find(kind, name) else {
        return Ok(());
    };
    let Ok(toml::Value::Table(values)) = toml::Value::try_from(stage) else {
        return Ok(());
    };
    match crate::registry::out_of_range(desc.params, &values) {
        Some((p, value)) => Err(BuildError::OutOfRange {
            role: Some(role),
            stage: name.to_string(),
            key: p.name.to_string(),
            value,
            range: p.range_text(),
        }),
        None => Ok(()),
    }
}

/// The supervisor's limits against their ranges.
pub(crate) fn supervisor_ranges(config: &SupervisorConfig) -> Result<(), BuildError> {
    let Ok(toml::Value::Table(values)) = toml::Value::try_from(config) else {
        return Ok(());
    };
    match crate::registry::out_of_range(SupervisorConfig::PARAMS, &values) {
        Some((p, value)) => Err(BuildError::OutOfRange {
            role: None,
            stage: "supervisor".to_string(),
            key: p.name.to_string(),
            value,
            range: p.range_text(),
        }),
        None => Ok(()),
    }
}
