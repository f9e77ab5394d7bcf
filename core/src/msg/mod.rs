//! Message types passed between stages in the tick.
//!
//! Every buffer here is sized once from the sensor's and gripper's specs at build
//! time and reused each cycle; the pipeline clears the per-tick fields before the
//! stages that write them run, so nothing stale leaks from one tick into the next.

mod command;
mod contact;
mod estimate;
mod features;
mod frame;
mod task;

pub use command::{ActuatorCommand, FingerSetpoint, GripperState, Setpoints};
pub use contact::{ContactState, FingerContact};
pub use estimate::{
    BeliefValue, ContactEstimate, Estimates, ObjectBelief, SlipEstimate, SlipState,
};
pub use features::{MarkerFeatures, SlipSeverity};
pub use frame::{MarkerSample, ReadStatus, TactileFrame};
pub use task::{ClassName, TaskContext, TaskPhase};
