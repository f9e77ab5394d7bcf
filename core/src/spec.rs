//! What a sensor delivers, what a gripper accepts, and what a stage needs.
//!
//! Specs are declared by sensors and grippers and read by the builder, which sizes
//! every buffer from them and checks each stage's [`Requirement`]s before anything runs.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Most fingers a sensor or gripper may have. Stages keep per-finger state in fixed
/// arrays of this size (no allocation in the tick); the builder refuses a sensor or
/// gripper with more, so no stage needs its own check.
pub const MAX_FINGERS: usize = 5;

/// The physical quantity a 3-axis taxel reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TaxelQuantity {
    /// Force in newtons, already calibrated (for example an OptoForce sensor, paper 001).
    ForceN,
    /// Raw magnetic flux density in microtesla (for example an MLX90393 Hall taxel, paper 000).
    MagneticFieldUt,
    /// Raw, uncalibrated device counts.
    Counts,
}

impl fmt::Display for TaxelQuantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            TaxelQuantity::ForceN => "force [N]",
            TaxelQuantity::MagneticFieldUt => "magnetic field [µT]",
            TaxelQuantity::Counts => "raw counts",
        })
    }
}

/// Size of a camera image carried per finger (GelSight-style sensors).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ImageSpec {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Channels per pixel (1 grey, 3 RGB), one byte each.
    pub channels: usize,
}

impl ImageSpec {
    /// Bytes per image.
    pub fn bytes(&self) -> usize {
        self.width * self.height * self.channels
    }
}

/// Everything a tactile sensor delivers per frame, per finger.
///
/// A sensor fills only the channels it has; the others have length zero. The
/// frame's buffers are allocated once from this spec.
///
/// | sensor (paper) | taxels | electrodes | pressures | temperatures | markers | image |
/// |---|---|---|---|---|---|---|
/// | 2×2 MLX90393 fingertip (000) | 4, µT | | | | | |
/// | OptoForce 3-axis (001) | 1, N | | | | | |
/// | BioTac (004) | | 19 | 2 (Pdc, Pac) | 2 (Tdc, Tac) | | |
/// | GelSight Mini (002, 003) | | | | | n | w×h×3 |
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensorSpec {
    /// Human-readable model name, for messages.
    pub model: String,
    /// Number of fingers the sensor covers (one sensing pad per finger).
    pub fingers: usize,
    /// Sample rate in hertz.
    pub sample_rate_hz: f64,
    /// 3-axis taxels per finger.
    pub taxels_per_finger: usize,
    /// What the taxels measure.
    pub taxel_quantity: TaxelQuantity,
    /// Impedance electrodes per finger (BioTac: 19), in the device's units.
    pub electrodes_per_finger: usize,
    /// Pressure channels per finger (BioTac: Pdc, Pac), in the device's units.
    pub pressures_per_finger: usize,
    /// Temperature channels per finger (BioTac: Tdc, Tac), in the device's units.
    pub temperatures_per_finger: usize,
    /// Tracked gel markers per finger (GelSight).
    pub markers_per_finger: usize,
    /// Camera image per finger, if any.
    pub image: Option<ImageSpec>,
    /// Where the electrodes sit on an image grid, if the sensor declares it.
    pub electrode_grid: Option<crate::ElectrodeGrid>,
}

impl SensorSpec {
    /// A spec with `fingers` fingers at `sample_rate_hz` and no channels; fill the channels after.
    pub fn new(model: impl Into<String>, fingers: usize, sample_rate_hz: f64) -> Self {
        SensorSpec {
            model: model.into(),
            fingers,
            sample_rate_hz,
            taxels_per_finger: 0,
            taxel_quantity: TaxelQuantity::ForceN,
            electrodes_per_finger: 0,
            pressures_per_finger: 0,
            temperatures_per_finger: 0,
            markers_per_finger: 0,
            image: None,
            electrode_grid: None,
        }
    }
    /// With `n` 3-axis taxels per finger measuring `quantity`.
    pub fn with_taxels(mut self, n: usize, quantity: TaxelQuantity) -> Self {
        self.taxels_per_finger = n;
        self.taxel_quantity = quantity;
        self
    }
    /// With electrode, pressure and temperature channels per finger.
    pub fn with_electrodes(
        mut self,
        electrodes: usize,
        pressures: usize,
        temperatures: usize,
    ) -> Self {
        self.electrodes_per_finger = electrodes;
        self.pressures_per_finger = pressures;
        self.temperatures_per_finger = temperatures;
        self
    }
    /// With the electrodes laid out on `grid` (its pixel count per electrode must
    /// match the electrodes per finger for [`Requirement::ElectrodeGrid`] to hold).
    pub fn with_electrode_grid(mut self, grid: crate::ElectrodeGrid) -> Self {
        self.electrode_grid = Some(grid);
        self
    }
    /// With `n` tracked markers per finger.
    pub fn with_markers(mut self, n: usize) -> Self {
        self.markers_per_finger = n;
        self
    }
    /// With a camera image per finger.
    pub fn with_image(mut self, image: ImageSpec) -> Self {
        self.image = Some(image);
        self
    }
}

/// How a gripper is commanded; one mode per gripper, declared in its [`GripperSpec`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CommandMode {
    /// Finger position in metres from fully open, closing positive (parallel jaw, paper 000).
    PositionM,
    /// Finger position in device counts, 0 = open (Robotiq 3-finger: 0–255, paper 001).
    PositionCounts,
    /// Normal force per finger in newtons.
    ForceN,
    /// Joint torque per finger in newton-metres, closing positive (paper 004).
    TorqueNm,
}

impl fmt::Display for CommandMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            CommandMode::PositionM => "position [m]",
            CommandMode::PositionCounts => "position [counts]",
            CommandMode::ForceN => "force [N]",
            CommandMode::TorqueNm => "joint torque [N·m]",
        })
    }
}

/// What a gripper accepts and reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GripperSpec {
    /// Human-readable model name, for messages.
    pub model: String,
    /// Number of independently commanded fingers (2, 3 or 5).
    pub fingers: usize,
    /// The command mode the gripper takes.
    pub command_mode: CommandMode,
    /// Smallest accepted command per finger, in the mode's unit (fully open for positions).
    pub command_min: f64,
    /// Largest accepted command per finger, in the mode's unit (fully closed for positions).
    pub command_max: f64,
    /// Control rate the gripper's interface sustains, in hertz.
    pub max_command_rate_hz: f64,
    /// Whether the gripper (or the arm holding it) accepts a wrist rotation command.
    pub has_wrist: bool,
    /// Largest wrist rotation magnitude in radians (paper 001 Algorithm 2 rotates up to π/2).
    pub wrist_limit_rad: f64,
    /// Who enforces the supervisor's force cap between control ticks.
    pub force_limit: ForceLimit,
}

impl GripperSpec {
    /// A stand-in gripper for tests and examples: `fingers` fingers commanded in
    /// `mode` over [`command_min`, `command_max`], a 100 Hz interface, no wrist,
    /// and the force limit enforced by the device at 1 kHz.
    ///
    /// [`command_min`]: GripperSpec::command_min
    /// [`command_max`]: GripperSpec::command_max
    pub fn stand_in(fingers: usize, mode: CommandMode, command_min: f64, command_max: f64) -> Self {
        GripperSpec {
            model: "stand-in".into(),
            fingers,
            command_mode: mode,
            command_min,
            command_max,
            max_command_rate_hz: 100.0,
            has_wrist: false,
            wrist_limit_rad: 0.0,
            force_limit: ForceLimit::Device { rate_hz: 1000.0 },
        }
    }

    /// The same gripper with a wrist that turns up to `limit_rad` either way.
    pub fn with_wrist(mut self, limit_rad: f64) -> Self {
        self.has_wrist = true;
        self.wrist_limit_rad = limit_rad;
        self
    }
}

/// How a gripper keeps its contact force under [`crate::ActuatorCommand::force_limit_n`]
/// between two control ticks.
///
/// The supervisor caps every command, but it runs only once per tick: a position
/// gripper that keeps closing until the next tick can squeeze far past the cap at
/// low control rates. A gripper that enforces the limit in its own servo loop (the
/// Robotiq 3-finger's force setting, a Schunk EGK's current limit, the simulated
/// hands' 1 kHz step) keeps the cap at every rate; one that cannot must be ticked
/// fast enough for the supervisor's per-tick check to act in time, and the builder
/// refuses slower control rates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForceLimit {
    /// The device enforces the commanded force limit itself, in a loop at `rate_hz`.
    Device {
        /// Rate of the device's own force-limiting loop, Hz.
        rate_hz: f64,
    },
    /// Only the supervisor's per-tick check caps the force. The driver states the
    /// lowest control rate at which that check keeps the force within its tolerance
    /// (from the gripper's closing speed and the stiffest contact it expects).
    TickOnly {
        /// Lowest safe control rate, Hz; the builder rejects slower pipelines.
        min_control_rate_hz: f64,
    },
}

/// One thing a stage needs from the sensor, the gripper or an earlier stage.
///
/// The builder checks every requirement before anything runs and names both
/// sides when one is not met.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Requirement {
    /// At least `min_per_finger` 3-axis taxels per finger, measuring `quantity` if given.
    Taxels {
        /// Required quantity, or any.
        quantity: Option<TaxelQuantity>,
        /// Minimum taxels per finger.
        min_per_finger: usize,
    },
    /// At least this many electrodes per finger.
    Electrodes(usize),
    /// At least this many tracked markers per finger.
    Markers(usize),
    /// A camera image per finger.
    Image,
    /// A valid electrode grid covering every electrode (paper 004's tactile image).
    ElectrodeGrid,
    /// Exactly this many fingers (sensor and gripper alike).
    Fingers(usize),
    /// At least this many fingers.
    MinFingers(usize),
    /// A gripper taking this command mode.
    CommandMode(CommandMode),
    /// A wrist rotation axis.
    Wrist,
    /// An earlier estimator that provides this.
    Estimate(Provision),
    /// A slip detector in the pipeline (an estimator whose after-slip phase reads its decision).
    SlipDetector,
}

/// Something an estimator writes for later stages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Provision {
    /// Per-finger contact force (3-axis, newtons) and the in-contact flag.
    ContactForce,
    /// Per-finger contact location on the pad (metres).
    ContactLocation,
    /// Per-finger friction coefficient μ.
    Friction,
    /// Object weight (newtons).
    Weight,
    /// Object class probabilities (material, hardness, produce class).
    ObjectClass,
    /// Elastic modulus and shear strength of the object.
    MaterialProperties,
    /// Per-finger marker features of an optical tactile sensor (paper 002's LSDS features).
    MarkerFeatures,
    /// Per-finger slip velocity and severity from marker features (paper 002's LSTM).
    SlipSeverity,
    /// The least grip force per finger believed to hold the object (paper 003's
    /// F_min, [`crate::ObjectBelief::min_grip_force_n`]).
    MinimumGripForce,
}

impl fmt::Display for Provision {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Provision::ContactForce => "contact force",
            Provision::ContactLocation => "contact location",
            Provision::Friction => "friction coefficient",
            Provision::Weight => "object weight",
            Provision::ObjectClass => "object class",
            Provision::MaterialProperties => "material properties",
            Provision::MarkerFeatures => "marker features",
            Provision::SlipSeverity => "slip severity",
            Provision::MinimumGripForce => "minimum grip force",
        })
    }
}

impl fmt::Display for Requirement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Requirement::Taxels {
                quantity: Some(q),
                min_per_finger,
            } => write!(
                f,
                "at least {min_per_finger} taxel(s) per finger measuring {q}"
            ),
            Requirement::Taxels {
                quantity: None,
                min_per_finger,
            } => write!(f, "at least {min_per_finger} 3-axis taxel(s) per finger"),
            Requirement::Electrodes(n) => write!(f, "at least {n} electrode(s) per finger"),
            Requirement::Markers(n) => write!(f, "at least {n} tracked marker(s) per finger"),
            Requirement::Image => f.write_str("a camera image per finger"),
            Requirement::ElectrodeGrid => f.write_str("electrodes laid out on an image grid"),
            Requirement::Fingers(n) => write!(f, "exactly {n} fingers"),
            Requirement::MinFingers(n) => write!(f, "at least {n} fingers"),
            Requirement::CommandMode(m) => write!(f, "a gripper commanded by {m}"),
            Requirement::Wrist => f.write_str("a wrist rotation axis"),
            Requirement::Estimate(p) => write!(f, "an earlier estimator providing {p}"),
            Requirement::SlipDetector => f.write_str("a slip detector"),
        }
    }
}
