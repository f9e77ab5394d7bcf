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
//! - [`PositionSteps`] (`position_steps`, a [`ForceTarget`](gentlegrip_core::ForceTarget)): from the first
//!   touch, close in equal position steps at a fixed interval — paper 002's
//!   protocol for recording the ViT's training frames.
//!
//! None detects slip nor estimates the object.

mod close_fully;
mod constant_force;
mod force_to_position;
mod position_steps;

pub use close_fully::CloseFully;
pub use constant_force::ConstantForce;
pub use force_to_position::ForceToPosition;
pub use position_steps::{PositionSteps, PositionStepsTarget};
