//! The simulated parallel-jaw gripper: its physical model and its [`GripperActuator`] plugin.

use gentlegrip_core::handoff::{Publisher, Subscriber};
use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    ActuatorCommand, CommandMode, ErrorKind, GripperActuator, GripperSpec, GripperState, Lifecycle,
    StageError, StartContext, Time,
};
use serde::{Deserialize, Serialize};
use std::sync::{Arc, OnceLock};

/// The physical model of a position-controlled parallel jaw (Schunk EGK-40-like, paper 000).
///
/// Each finger's position `p` (metres from fully open, closing positive)
/// follows its command as a first-order lag with time constant `lag_s`,
/// limited to `max_speed_m_per_s`; a finger stalls where its contact force
/// would exceed `max_force_n`. Pads are silicone domes (Hertz contact).
/// Defaults are assumptions of the order of the EGK 40's datasheet, not measurements.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JawModel {
    /// Distance between the pads when fully open, metres (default 0.10 m).
    pub open_width_m: f64,
    /// Travel of each finger, metres (default 0.05 m).
    pub stroke_m: f64,
    /// Finger speed limit, m/s (default 0.05 m/s).
    pub max_speed_m_per_s: f64,
    /// Position-loop time constant, seconds (default 0.02 s).
    pub lag_s: f64,
    /// Grip force at which a finger stalls, newtons (default 150 N).
    pub max_force_n: f64,
    /// Pad elastic modulus, pascals (default 1 MPa, silicone).
    pub pad_modulus_pa: f64,
    /// Pad Poisson ratio (default 0.48).
    pub pad_poisson_ratio: f64,
    /// Pad radius of curvature, metres (default 0.02 m).
    pub pad_radius_m: f64,
    /// Largest command rate the interface accepts, Hz (default 100 Hz).
    pub max_command_rate_hz: f64,
}

impl Default for JawModel {
    fn default() -> Self {
        JawModel {
            open_width_m: 0.10,
            stroke_m: 0.05,
            max_speed_m_per_s: 0.05,
            lag_s: 0.02,
            max_force_n: 150.0,
            pad_modulus_pa: 1.0e6,
            pad_poisson_ratio: 0.48,
            pad_radius_m: 0.02,
            max_command_rate_hz: 100.0,
        }
    }
}

impl JawModel {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::float(
            "open_width_m",
            "m",
            0.10,
            0.005,
            1.0,
            "pad distance fully open",
        ),
        ParamSpec::float("stroke_m", "m", 0.05, 0.001, 0.5, "travel per finger"),
        ParamSpec::float(
            "max_speed_m_per_s",
            "m/s",
            0.05,
            1e-4,
            2.0,
            "finger speed limit",
        ),
        ParamSpec::float("lag_s", "s", 0.02, 1e-4, 1.0, "position-loop time constant"),
        ParamSpec::float("max_force_n", "N", 150.0, 0.1, 2000.0, "stall force"),
        ParamSpec::float(
            "pad_modulus_pa",
            "Pa",
            1.0e6,
            1e3,
            1e12,
            "pad elastic modulus",
        ),
        ParamSpec::float(
            "pad_poisson_ratio",
            "1",
            0.48,
            0.0,
            0.4999,
            "pad Poisson ratio",
        ),
        ParamSpec::float(
            "pad_radius_m",
            "m",
            0.02,
            1e-4,
            f64::INFINITY,
            "pad radius of curvature",
        ),
        ParamSpec::float(
            "max_command_rate_hz",
            "Hz",
            100.0,
            1.0,
            10_000.0,
            "command rate limit",
        ),
    ];
}

/// What the world hands the jaw plugin: where to publish the model, and the plugin's ends.
pub struct JawLink {
    /// The world reads the plugin's model from here once the pipeline is built.
    pub model: Arc<OnceLock<JawModel>>,
    /// Commands to the world.
    pub commands: Publisher<ActuatorCommand>,
    /// The jaw's state from the world.
    pub state: Subscriber<GripperState>,
}

/// The [`GripperActuator`] plugin of the simulated parallel jaw. Its parameters
/// are the [`JawModel`]; at start it takes the world's [`JawLink`] from the resources.
#[derive(Default, Deserialize)]
#[serde(from = "JawModel")]
pub struct SimParallelJaw {
    model: JawModel,
    link: Option<(Publisher<ActuatorCommand>, Subscriber<GripperState>)>,
}

impl From<JawModel> for SimParallelJaw {
    fn from(model: JawModel) -> Self {
        SimParallelJaw { model, link: None }
    }
}

impl Serialize for SimParallelJaw {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.model.serialize(s)
    }
}

impl SimParallelJaw {
    /// The physical model.
    pub fn model(&self) -> &JawModel {
        &self.model
    }
}

const NOT_ATTACHED: StageError = StageError::new(
    ErrorKind::NotStarted,
    "simulated jaw not attached to a world",
);

impl Lifecycle for SimParallelJaw {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let link = ctx.resources.take::<JawLink>().ok_or(StageError::new(
            ErrorKind::MissingResource,
            "no simulated world is attached (run this pipeline with `gentlegrip run`)",
        ))?;
        let _ = link.model.set(self.model.clone());
        self.link = Some((link.commands, link.state));
        Ok(())
    }
}

#[typetag::serde(name = "sim_parallel_jaw")]
impl GripperActuator for SimParallelJaw {
    fn spec(&self) -> GripperSpec {
        GripperSpec {
            model: "simulated parallel jaw".into(),
            fingers: 2,
            command_mode: CommandMode::PositionM,
            command_min: 0.0,
            command_max: self.model.stroke_m,
            max_command_rate_hz: self.model.max_command_rate_hz,
            has_wrist: false,
            wrist_limit_rad: 0.0,
        }
    }

    fn read_state(&mut self, now: Time, state: &mut GripperState) -> Result<(), StageError> {
        let (_, sub) = self.link.as_mut().ok_or(NOT_ATTACHED)?;
        let latest = sub.latest(now);
        let s = &latest.item.value;
        state.stamp = latest.item.stamp;
        state.positions.copy_from_slice(&s.positions);
        state.forces_n.copy_from_slice(&s.forces_n);
        state.wrist_angle_rad = s.wrist_angle_rad;
        Ok(())
    }

    fn command(&mut self, now: Time, command: &ActuatorCommand) -> Result<(), StageError> {
        let (publisher, _) = self.link.as_mut().ok_or(NOT_ATTACHED)?;
        publisher.publish_with(now, |slot| slot.copy_from(command));
        Ok(())
    }
}

gentlegrip_core::register_plugin!(SimParallelJaw, kind: Actuator, name: "sim_parallel_jaw",
    paper: "simulator (paper 000's Schunk EGK-40 setup)",
    equation: "first-order position lag with speed limit; Hertz pads",
    summary: "simulated two-finger position-controlled parallel jaw",
    params: JawModel::PARAMS);
