//! # gentlegrip-sim
//!
//! The simulated grasp world: the default hardware every pipeline runs on.
//!
//! - [`hertz`]: sphere-on-flat Hertz contact and the tangential capacity μF + τA.
//! - [`World`]: grip-and-lift physics of one object in a parallel jaw, at 1 kHz,
//!   with stick, gross slip, drops and breakage, and full ground truth ([`Truth`]).
//! - The rig: [`SimForceSensor`] (`sim_force_sensor`) and [`SimParallelJaw`]
//!   (`sim_parallel_jaw`), the pipeline plugins that read and drive the world
//!   through wait-free hand-offs.
//! - [`Scenario`]: timed phases (grasp, lift, hold, release) with arm motion.
//! - [`SimRun`]: a world, a pipeline and a scenario stepped together, scored
//!   into a [`TrialOutcome`] with a time series.
//!
//! Deterministic for a seed: the only randomness is the sensor noise, drawn from
//! a ChaCha stream seeded from the trial seed; the wall clock is never read.

pub mod batch;
mod catalog;
mod error;
mod force_sensor;
pub mod hertz;
mod jaw;
mod object;
mod run;
mod scenario;
mod world;

pub use catalog::Catalog;
pub use error::SimError;
pub use force_sensor::SimForceSensor;
pub use jaw::{JawLink, JawModel, SimParallelJaw};
pub use object::ObjectSpec;
pub use run::{PHYSICS_STEP, SimRun, TraceRow, TrialOutcome};
pub use scenario::{Phase, PhaseKind, Scenario};
pub use world::{Drive, GRAVITY_M_PER_S2, Truth, World, WorldHandles, WorldPorts};
