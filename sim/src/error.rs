//! Errors of the simulator's inputs (objects, scenarios) and setup.

use gentlegrip_core::ConfigError;

/// What is wrong with a simulation input or setup.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// An object's property is missing, not finite or out of its physical range.
    #[error("{origin}: object `{object}`: key `{key}`: {why}")]
    InvalidObject {
        /// File or other origin of the object.
        origin: String,
        /// Object name.
        object: String,
        /// The offending key.
        key: String,
        /// What is wrong, with the allowed range.
        why: String,
    },
    /// A scenario is malformed.
    #[error("{origin}: scenario `{scenario}`: {why}")]
    InvalidScenario {
        /// File or other origin.
        origin: String,
        /// Scenario name.
        scenario: String,
        /// What is wrong.
        why: String,
    },
    /// The pipeline file or its build failed.
    #[error(transparent)]
    Pipeline(#[from] ConfigError),
    /// The pipeline's actuator is not one the simulator can drive.
    #[error(
        "the pipeline's actuator `{0}` is not a simulated gripper: use `sim_parallel_jaw` to run in the simulator"
    )]
    NotSimulated(String),
}
