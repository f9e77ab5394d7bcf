//! # gentlegrip-baseline
//!
//! Two baseline stages every method is compared against, and the smallest pair
//! that closes a loop in the simulator:
//!
//! - [`ConstantForce`] (`constant_force`, a [`ForceTarget`]): the same normal
//!   force on every finger whatever happens — paper 000's G1 baseline is this
//!   with 1 N.
//! - [`ForceToPosition`] (`force_to_position`, a [`GripController`]): an
//!   integral force loop on a position-controlled gripper, p ← p + k (f_d − f) Δt,
//!   closing at a fixed speed until the finger touches.
//!
//! Neither detects slip nor estimates the object.

mod constant_force;
mod force_to_position;

pub use constant_force::ConstantForce;
pub use force_to_position::ForceToPosition;
