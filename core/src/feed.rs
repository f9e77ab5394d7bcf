//! The link between a simulated (or reference) world and the sensor models that read it.

use crate::handoff::Subscriber;
use crate::msg::ContactState;

/// The physical contact state stream a sensor model turns into readings.
///
/// A world (the simulator, a replay of a recorded session) publishes
/// [`ContactState`]s; the host puts the subscribing end into the pipeline's
/// [`crate::Resources`], and a simulated [`crate::TactileSensor`] takes it in
/// `start`. Sensor crates depend only on this type, never on the simulator.
pub struct ContactFeed {
    /// Newest contact state, published by the world every physics step.
    pub contacts: Subscriber<ContactState>,
    /// Seed for the sensor model's noise stream, derived from the trial seed,
    /// so the same seed gives the same readings.
    pub noise_seed: u64,
}
