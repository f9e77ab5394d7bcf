//! # gentlegrip-magnetic
//!
//! The magnetic tactile fingertip of *gentle-grasping-magnetic-sensors* (paper 000,
//! §II-A): four MLX90393 Hall sensors in a 2×2 grid under resin domes holding
//! cylindrical magnets, covered by a cast silicone skin. Each taxel reports the
//! 3-axis magnetic flux density (µT) of its magnet, which moves as force deforms
//! the dome. A per-taxel cubic polynomial calibration (estimators, issue 4) turns
//! fields into forces.
//!
//! This crate holds:
//! - [`MagneticModel`]: the transduction from a taxel's force to its field, with the
//!   flaws that make the paper's methods necessary — a saturating normal response,
//!   a normal-to-shear cross-talk from the silicone skin that calibration on bare
//!   domes does not see, slow relaxation of the silicone on unloading, Gaussian
//!   noise and the sensor's quantisation;
//! - [`SimMagnetic2x2`] (`sim_magnetic_2x2`), the [`gentlegrip_core::TactileSensor`]
//!   that reads the simulator's contact state through this model at 100 Hz; the
//!   model is its parameters (with units and defaults: [`MagneticModel`]), and
//!   building it adds the runtime state;
//! - [`calibration_session`], which presses and shears bare domes against a reference
//!   force sensor (paper 000 §II-A's UR3e procedure) to produce calibration data.
//!
//! The hardware driver (MLX90393 over embedded-hal I²C) comes in a later issue and
//! will fill the same [`gentlegrip_core::TactileFrame`] layout: 4 taxels per finger,
//! [`gentlegrip_core::TaxelQuantity::MagneticFieldUt`].

mod calibration;
mod model;
mod sensor;

pub use calibration::{CalibrationSample, MAX_PRESSES, SessionError, calibration_session};
pub use model::{MagneticModel, TAXELS, TaxelState};
pub use sensor::SimMagnetic2x2;
