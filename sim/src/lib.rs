//! # gentlegrip-sim
//!
//! The simulated grasp world: the default hardware every pipeline runs on.
//!
//! - [`hertz`]: sphere-on-flat Hertz contact and the tangential capacity μF + τA.
//! - [`World`]: grip-and-lift physics of one object in a 2- or 3-finger hand, at 1 kHz,
//!   with compliant pads, stick–slip, gross slip, drops and breakage, and full ground truth ([`Truth`]).
//! - The rig: [`SimForceSensor`] (`sim_force_sensor`) and the hands
//!   [`JawModel`] (`sim_parallel_jaw`), [`RobotiqModel`] (`sim_robotiq_3f`)
//!   and [`TorqueHandModel`] (`sim_torque_hand`) building a [`SimHand`], the pipeline plugins that read and
//!   drive the world through wait-free hand-offs.
//! - [`friction`]: each pad's shear degree of freedom and its dynamic friction
//!   (LuGre with Mindlin's stiffness), and [`SupportModel`], the compliant table.
//! - [`slip_score`]: a slip detector scored against the true stick→slip transitions.
//! - [`Scenario`]: timed phases (grasp, lift, hold, release) with arm motion.
//! - [`SimRun`]: a world, a pipeline and a scenario stepped together, scored
//!   into a [`TrialOutcome`] with a time series.
//! - [`start_check`]: build and start a pipeline's stages as a trial would, then
//!   stop them (the start-time half of `gentlegrip check`).
//!
//! Deterministic for a seed: the only randomness is the sensor noise and the
//! trial's variation ([`TrialVariation`]: pad friction and placement), drawn from
//! ChaCha streams seeded from the trial seed; the wall clock is never read.

pub mod batch;
mod catalog;
mod check;
pub mod classes;
mod error;
pub mod faults;
mod files;
mod force_sensor;
pub mod friction;
mod hand;
pub mod hertz;
mod object;
pub mod relaxation;
mod run;
mod scenario;
pub mod slip_score;
pub mod slosh;
pub mod stats;
mod support;
mod variation;
mod world;

pub use catalog::Catalog;
pub use check::{StartCheck, start_check};
pub use classes::{check_catalog, class_average_instance, sample_instance};
pub use error::SimError;
pub use faults::{FaultKind, FaultSpec};
pub use force_sensor::{SimForceSensor, SimForceSensorParams};
pub use hand::{
    FingerDrive, HandLink, HandModel, JawModel, RobotiqModel, Side, SimHand, TorqueHandModel,
};
pub use object::{
    DEFAULT_STRIBECK_SPEED_M_PER_S, DEFAULT_THERMAL_EFFUSIVITY, ObjectSpec, PhysicalRange,
};
pub use run::{
    FIRST_CONTACT_WINDOW, PHYSICS_STEP, SIMULATED_HANDS, SimRun, TRACE_FINGERS, TRACE_MAX_ROWS,
    TickObserver, TraceRow, TrialOutcome,
};
pub use scenario::{MAX_SCENARIO_DURATION_S, Phase, PhaseKind, Scenario};
pub use slip_score::{SlipScore, SlipScorer};
pub use support::SupportModel;
pub use variation::TrialVariation;
pub use world::{Drive, GRAVITY_M_PER_S2, Truth, World, WorldHandles, WorldPorts, links};
