//! The simulated hands: their physical models and their [`GripperActuator`] plugins.
//!
//! Every hand closes its fingers along one axis: side-A fingers push the object
//! towards side B and vice versa (a parallel jaw has one finger per side; the
//! Robotiq-like gripper and the torque hand oppose finger A to fingers B and C).

use gentlegrip_core::handoff::{Publisher, Subscriber};
use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    ActuatorCommand, CommandMode, ErrorKind, ForceLimit, GripperActuator, GripperSpec,
    GripperState, Lifecycle, StageError, StartContext, Time,
};
use serde::{Deserialize, Serialize};
use std::sync::{Arc, OnceLock};

/// Most fingers a simulated hand has.
pub const MAX_FINGERS: usize = 5;

/// Every simulated hand enforces the commanded force limit inside each physics step
/// (see [`crate::World::step`]).
const SIMULATED_FORCE_LIMIT: ForceLimit = ForceLimit::Device {
    rate_hz: 1.0 / (crate::run::PHYSICS_STEP.as_nanos() as f64 * 1e-9),
};

/// Which side of the closing axis a finger presses from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// Pushes the object towards side B.
    A,
    /// Pushes the object towards side A.
    B,
}

/// How a finger moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FingerDrive {
    /// Follows a position command as a first-order lag with a speed limit; stalls
    /// where its contact force would exceed `stall_force_n`.
    Position {
        /// Time constant, s.
        lag_s: f64,
        /// Speed limit, m/s.
        max_speed_m_per_s: f64,
        /// Force at which the finger stops advancing, N.
        stall_force_n: f64,
    },
    /// A joint torque τ drives the fingertip through a lever L:
    /// m_f p̈ = τ / L − F − b ṗ.
    Torque {
        /// Lever from joint to fingertip, m.
        lever_m: f64,
        /// Effective fingertip mass, kg.
        finger_mass_kg: f64,
        /// Joint damping at the fingertip, N·s/m.
        damping_n_s_per_m: f64,
    },
}

/// Everything the world needs to simulate a hand.
#[derive(Debug, Clone, PartialEq)]
pub struct HandModel {
    /// Model name for messages.
    pub model: &'static str,
    /// Side of each finger; the length is the finger count.
    pub sides: Vec<Side>,
    /// Distance between the pads of the two sides when fully open, m.
    pub open_width_m: f64,
    /// Travel of each finger, m.
    pub stroke_m: f64,
    /// How fingers move.
    pub drive: FingerDrive,
    /// The command mode the hand takes.
    pub command_mode: CommandMode,
    /// Full-scale position in counts (for [`CommandMode::PositionCounts`]).
    pub counts_full_scale: f64,
    /// Pad elastic modulus, Pa.
    pub pad_modulus_pa: f64,
    /// Pad Poisson ratio.
    pub pad_poisson_ratio: f64,
    /// Pad radius of curvature, m.
    pub pad_radius_m: f64,
    /// Whether the wrist rotates on command, and how fast, rad/s (0: no wrist).
    pub wrist_speed_rad_per_s: f64,
}

impl HandModel {
    /// Number of fingers.
    pub fn fingers(&self) -> usize {
        self.sides.len()
    }
    /// A finger position in metres from a command value in the hand's position unit.
    pub fn position_from_command_m(&self, value: f64) -> f64 {
        match self.command_mode {
            CommandMode::PositionCounts => value / self.counts_full_scale * self.stroke_m,
            _ => value,
        }
    }
    /// A finger position in the hand's position unit from metres.
    pub fn position_to_unit(&self, p_m: f64) -> f64 {
        match self.command_mode {
            CommandMode::PositionCounts => p_m / self.stroke_m * self.counts_full_scale,
            _ => p_m,
        }
    }
}

/// What the world hands a simulated hand plugin: where to publish the model, and the plugin's ends.
pub struct HandLink {
    /// The world reads the plugin's model from here once the pipeline is built.
    pub model: Arc<OnceLock<HandModel>>,
    /// Commands to the world.
    pub commands: Publisher<ActuatorCommand>,
    /// The hand's state from the world.
    pub state: Subscriber<GripperState>,
}

/// The live connection of a simulated hand plugin, shared by all hand plugins.
#[derive(Default)]
struct HandPort {
    link: Option<(Publisher<ActuatorCommand>, Subscriber<GripperState>)>,
}

const NOT_ATTACHED: StageError = StageError::new(
    ErrorKind::NotStarted,
    "simulated hand not attached to a world",
);

impl HandPort {
    fn attach(&mut self, ctx: &mut StartContext<'_>, model: HandModel) -> Result<(), StageError> {
        let link = ctx.resources.take::<HandLink>().ok_or(StageError::new(
            ErrorKind::MissingResource,
            "no simulated world is attached (run this pipeline with `gentlegrip run`)",
        ))?;
        let _ = link.model.set(model);
        self.link = Some((link.commands, link.state));
        Ok(())
    }

    fn read_state(&mut self, now: Time, state: &mut GripperState) -> Result<(), StageError> {
        let (_, sub) = self.link.as_mut().ok_or(NOT_ATTACHED)?;
        let latest = sub.latest(now);
        let s = &latest.item.value;
        state.stamp = latest.item.stamp;
        state.positions.copy_from_slice(&s.positions);
        state.forces_n.copy_from_slice(&s.forces_n);
        state.wrist_angle_rad = s.wrist_angle_rad;
        state.grasp_rotation_rad = s.grasp_rotation_rad;
        state.force_limited = s.force_limited;
        Ok(())
    }

    fn command(&mut self, now: Time, command: &ActuatorCommand) -> Result<(), StageError> {
        let (publisher, _) = self.link.as_mut().ok_or(NOT_ATTACHED)?;
        publisher.publish_with(now, |slot| slot.copy_from(command));
        Ok(())
    }
}

/// Declares a hand plugin: the parameter struct (with `model()` and `spec()`) plus a
/// [`HandPort`], serialized as its parameters, under a typetag name.
macro_rules! hand_plugin {
    ($plugin:ident, $params:ty, $name:literal) => {
        #[doc = concat!("The `", $name, "` [`GripperActuator`] plugin; its parameters are [`", stringify!($params), "`].")]
        #[derive(Default)]
        pub struct $plugin {
            params: $params,
            port: HandPort,
        }

        impl From<$params> for $plugin {
            fn from(params: $params) -> Self {
                $plugin { params, port: HandPort::default() }
            }
        }

        impl<'de> Deserialize<'de> for $plugin {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                <$params>::deserialize(d).map(Self::from)
            }
        }

        impl Serialize for $plugin {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                self.params.serialize(s)
            }
        }

        impl $plugin {
            /// The parameters.
            pub fn params(&self) -> &$params {
                &self.params
            }
        }

        impl Lifecycle for $plugin {
            fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
                let model = self.params.model();
                self.port.attach(ctx, model)
            }
        }

        #[typetag::serde(name = $name)]
        impl GripperActuator for $plugin {
            fn spec(&self) -> GripperSpec {
                self.params.spec()
            }
            fn read_state(&mut self, now: Time, state: &mut GripperState) -> Result<(), StageError> {
                self.port.read_state(now, state)
            }
            fn command(&mut self, now: Time, command: &ActuatorCommand) -> Result<(), StageError> {
                self.port.command(now, command)
            }
        }
    };
}

/// Parameters of the simulated position-controlled parallel jaw (Schunk EGK-40-like, paper 000).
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

    /// The world's model of this jaw.
    pub fn model(&self) -> HandModel {
        HandModel {
            model: "simulated parallel jaw",
            sides: vec![Side::A, Side::B],
            open_width_m: self.open_width_m,
            stroke_m: self.stroke_m,
            drive: FingerDrive::Position {
                lag_s: self.lag_s,
                max_speed_m_per_s: self.max_speed_m_per_s,
                stall_force_n: self.max_force_n,
            },
            command_mode: CommandMode::PositionM,
            counts_full_scale: 1.0,
            pad_modulus_pa: self.pad_modulus_pa,
            pad_poisson_ratio: self.pad_poisson_ratio,
            pad_radius_m: self.pad_radius_m,
            wrist_speed_rad_per_s: 0.0,
        }
    }

    /// The gripper spec the hand's plugin declares.
    pub fn spec(&self) -> GripperSpec {
        GripperSpec {
            model: "simulated parallel jaw".into(),
            fingers: 2,
            command_mode: CommandMode::PositionM,
            command_min: 0.0,
            command_max: self.stroke_m,
            max_command_rate_hz: self.max_command_rate_hz,
            has_wrist: false,
            wrist_limit_rad: 0.0,
            force_limit: SIMULATED_FORCE_LIMIT,
        }
    }
}

hand_plugin!(SimParallelJaw, JawModel, "sim_parallel_jaw");

gentlegrip_core::register_plugin!(SimParallelJaw, kind: Actuator, name: "sim_parallel_jaw",
    paper: "simulator (paper 000's Schunk EGK-40 setup)",
    equation: "first-order position lag with speed limit; Hertz pads",
    summary: "simulated two-finger position-controlled parallel jaw",
    params: JawModel::PARAMS);

/// Parameters of the simulated Robotiq-3-finger-like gripper (paper 001): finger A
/// opposes fingers B and C; each finger takes a position in counts 0 (open) – 255
/// (closed) and stops closing at its built-in force limit (about 15 N in paper 001's
/// adaptive-grasp baseline). The arm's wrist rotates the grasp (Algorithm 2).
/// Geometry and speeds are assumptions of the order of the product's datasheet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotiqModel {
    /// Pad distance between finger A and fingers B/C when fully open, m (default 0.155 m).
    pub open_width_m: f64,
    /// Fingertip travel from 0 to 255 counts, m (default 0.075 m).
    pub stroke_m: f64,
    /// Finger speed limit, m/s (default 0.05 m/s).
    pub max_speed_m_per_s: f64,
    /// Position-loop time constant, s (default 0.03 s).
    pub lag_s: f64,
    /// Built-in force stop per finger, N (default 15 N, paper 001).
    pub force_stop_n: f64,
    /// Pad modulus (OptoForce silicone dome), Pa (default 1 MPa).
    pub pad_modulus_pa: f64,
    /// Pad Poisson ratio (default 0.48).
    pub pad_poisson_ratio: f64,
    /// Pad radius of curvature, m (default 0.01 m, an OptoForce dome).
    pub pad_radius_m: f64,
    /// Wrist rotation speed, rad/s (default 0.5 rad/s).
    pub wrist_speed_rad_per_s: f64,
    /// Largest command rate, Hz (default 100 Hz; paper 001 controls at 50 Hz).
    pub max_command_rate_hz: f64,
}

impl Default for RobotiqModel {
    fn default() -> Self {
        RobotiqModel {
            open_width_m: 0.155,
            stroke_m: 0.075,
            max_speed_m_per_s: 0.05,
            lag_s: 0.03,
            force_stop_n: 15.0,
            pad_modulus_pa: 1.0e6,
            pad_poisson_ratio: 0.48,
            pad_radius_m: 0.01,
            wrist_speed_rad_per_s: 0.5,
            max_command_rate_hz: 100.0,
        }
    }
}

impl RobotiqModel {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::float(
            "open_width_m",
            "m",
            0.155,
            0.01,
            1.0,
            "pad distance fully open",
        ),
        ParamSpec::float(
            "stroke_m",
            "m",
            0.075,
            0.001,
            0.5,
            "fingertip travel over 0–255 counts",
        ),
        ParamSpec::float(
            "max_speed_m_per_s",
            "m/s",
            0.05,
            1e-4,
            2.0,
            "finger speed limit",
        ),
        ParamSpec::float("lag_s", "s", 0.03, 1e-4, 1.0, "position-loop time constant"),
        ParamSpec::float(
            "force_stop_n",
            "N",
            15.0,
            0.1,
            500.0,
            "built-in force stop per finger",
        ),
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
            0.01,
            1e-4,
            f64::INFINITY,
            "pad radius of curvature",
        ),
        ParamSpec::float(
            "wrist_speed_rad_per_s",
            "rad/s",
            0.5,
            0.0,
            10.0,
            "wrist rotation speed",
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

    /// The world's model of this gripper.
    pub fn model(&self) -> HandModel {
        HandModel {
            model: "simulated Robotiq-like 3-finger gripper",
            sides: vec![Side::A, Side::B, Side::B],
            open_width_m: self.open_width_m,
            stroke_m: self.stroke_m,
            drive: FingerDrive::Position {
                lag_s: self.lag_s,
                max_speed_m_per_s: self.max_speed_m_per_s,
                stall_force_n: self.force_stop_n,
            },
            command_mode: CommandMode::PositionCounts,
            counts_full_scale: 255.0,
            pad_modulus_pa: self.pad_modulus_pa,
            pad_poisson_ratio: self.pad_poisson_ratio,
            pad_radius_m: self.pad_radius_m,
            wrist_speed_rad_per_s: self.wrist_speed_rad_per_s,
        }
    }

    /// The gripper spec the hand's plugin declares.
    pub fn spec(&self) -> GripperSpec {
        GripperSpec {
            model: "simulated Robotiq-like 3-finger gripper".into(),
            fingers: 3,
            command_mode: CommandMode::PositionCounts,
            command_min: 0.0,
            command_max: 255.0,
            max_command_rate_hz: self.max_command_rate_hz,
            has_wrist: true,
            wrist_limit_rad: std::f64::consts::PI,
            force_limit: SIMULATED_FORCE_LIMIT,
        }
    }
}

hand_plugin!(SimRobotiq3f, RobotiqModel, "sim_robotiq_3f");

gentlegrip_core::register_plugin!(SimRobotiq3f, kind: Actuator, name: "sim_robotiq_3f",
    paper: "simulator (kaboli-deformable-dynamic-com: Robotiq 3-finger, counts 0-255)",
    equation: "per-finger position in counts, first-order lag, built-in force stop; wrist rotation θ",
    summary: "simulated 3-finger position-controlled gripper with force stop and wrist",
    params: RobotiqModel::PARAMS);

/// Parameters of the simulated torque-controlled 3-finger hand (paper 004: thumb
/// opposing first and middle finger). Each joint torque τ drives its fingertip
/// through a lever: m_f p̈ = τ / L − F − b ṗ. Values are assumptions of the order
/// of a Shadow-hand finger.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TorqueHandModel {
    /// Pad distance between thumb and fingers when open, m (default 0.12 m).
    pub open_width_m: f64,
    /// Fingertip travel, m (default 0.06 m).
    pub stroke_m: f64,
    /// Lever from joint to fingertip, m (default 0.05 m).
    pub lever_m: f64,
    /// Effective fingertip mass, kg (default 0.03 kg).
    pub finger_mass_kg: f64,
    /// Damping at the fingertip, N·s/m (default 3 N·s/m).
    pub damping_n_s_per_m: f64,
    /// Largest joint torque magnitude, N·m (default 0.5 N·m).
    pub max_torque_nm: f64,
    /// Pad modulus (BioTac skin over fluid), Pa (default 0.3 MPa).
    pub pad_modulus_pa: f64,
    /// Pad Poisson ratio (default 0.48).
    pub pad_poisson_ratio: f64,
    /// Pad radius of curvature, m (default 0.008 m, a BioTac tip).
    pub pad_radius_m: f64,
    /// Largest command rate, Hz (default 500 Hz).
    pub max_command_rate_hz: f64,
}

impl Default for TorqueHandModel {
    fn default() -> Self {
        TorqueHandModel {
            open_width_m: 0.12,
            stroke_m: 0.06,
            lever_m: 0.05,
            finger_mass_kg: 0.03,
            damping_n_s_per_m: 3.0,
            max_torque_nm: 0.5,
            pad_modulus_pa: 3.0e5,
            pad_poisson_ratio: 0.48,
            pad_radius_m: 0.008,
            max_command_rate_hz: 500.0,
        }
    }
}

impl TorqueHandModel {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::float(
            "open_width_m",
            "m",
            0.12,
            0.01,
            1.0,
            "pad distance fully open",
        ),
        ParamSpec::float("stroke_m", "m", 0.06, 0.001, 0.5, "fingertip travel"),
        ParamSpec::float("lever_m", "m", 0.05, 0.001, 1.0, "joint-to-fingertip lever"),
        ParamSpec::float(
            "finger_mass_kg",
            "kg",
            0.03,
            1e-4,
            10.0,
            "effective fingertip mass",
        ),
        ParamSpec::float(
            "damping_n_s_per_m",
            "N·s/m",
            3.0,
            0.0,
            1e4,
            "fingertip damping",
        ),
        ParamSpec::float(
            "max_torque_nm",
            "N·m",
            0.5,
            0.0,
            100.0,
            "joint torque limit",
        ),
        ParamSpec::float(
            "pad_modulus_pa",
            "Pa",
            3.0e5,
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
            0.008,
            1e-4,
            f64::INFINITY,
            "pad radius of curvature",
        ),
        ParamSpec::float(
            "max_command_rate_hz",
            "Hz",
            500.0,
            1.0,
            10_000.0,
            "command rate limit",
        ),
    ];

    /// The world's model of this hand.
    pub fn model(&self) -> HandModel {
        HandModel {
            model: "simulated torque-controlled 3-finger hand",
            sides: vec![Side::A, Side::B, Side::B],
            open_width_m: self.open_width_m,
            stroke_m: self.stroke_m,
            drive: FingerDrive::Torque {
                lever_m: self.lever_m,
                finger_mass_kg: self.finger_mass_kg,
                damping_n_s_per_m: self.damping_n_s_per_m,
            },
            command_mode: CommandMode::TorqueNm,
            counts_full_scale: 1.0,
            pad_modulus_pa: self.pad_modulus_pa,
            pad_poisson_ratio: self.pad_poisson_ratio,
            pad_radius_m: self.pad_radius_m,
            wrist_speed_rad_per_s: 0.0,
        }
    }

    /// The gripper spec the hand's plugin declares.
    pub fn spec(&self) -> GripperSpec {
        GripperSpec {
            model: "simulated torque-controlled 3-finger hand".into(),
            fingers: 3,
            command_mode: CommandMode::TorqueNm,
            command_min: -self.max_torque_nm,
            command_max: self.max_torque_nm,
            max_command_rate_hz: self.max_command_rate_hz,
            has_wrist: false,
            wrist_limit_rad: 0.0,
            force_limit: SIMULATED_FORCE_LIMIT,
        }
    }
}

hand_plugin!(SimTorqueHand, TorqueHandModel, "sim_torque_hand");

gentlegrip_core::register_plugin!(SimTorqueHand, kind: Actuator, name: "sim_torque_hand",
    paper: "simulator (multi-finger-biotac-force-control: thumb, first and middle finger)",
    equation: "m_f p'' = tau / L - F - b p'",
    summary: "simulated torque-controlled 3-finger hand",
    params: TorqueHandModel::PARAMS);
