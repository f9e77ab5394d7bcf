//! # gentlegrip-baseline
//!
//! Baseline stages every method is compared against, and the smallest pair
//! that closes a loop in the simulator:
//!
//! - [`ConstantForce`] (`constant_force`, a [`ForceTarget`](gentlegrip_core::ForceTarget)): the same normal
//!   force on every finger whatever happens — paper 000's G1 baseline is this
//!   with 1 N.
//! - [`ForceToPosition`] (`force_to_position`, a [`GripController`](gentlegrip_core::GripController)): an
//!   integral force loop on a position-controlled gripper, p ← p + k (f_d − f) Δt,
//!   closing at a fixed speed until the finger touches.
//!
//! - [`CloseFully`] (`close_fully`, a [`ForceTarget`](gentlegrip_core::ForceTarget)): command every finger closed
//!   and let the gripper's own force limit stop it — paper 001's built-in adaptive
//!   grasp baseline.
//!
//! None detects slip nor estimates the object.

mod close_fully;
mod constant_force;
mod force_to_position;

pub use close_fully::CloseFully;
pub use constant_force::ConstantForce;
pub use force_to_position::ForceToPosition;
