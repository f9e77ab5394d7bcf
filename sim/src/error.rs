//! Errors of the simulator's inputs (objects, catalogs, scenarios) and setup.

use gentlegrip_core::ConfigError;
use gentlegrip_core::toml_file::FileError;

/// What is wrong with a simulation input or setup.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A catalog or scenario file is malformed or has a value out of range
    /// (names the file, line:column and key).
    #[error(transparent)]
    File(#[from] FileError),
    /// An object built in code has a property out of its physical range.
    #[error("{origin}: object `{object}`: key `{key}`: {why}")]
    InvalidObject {
        /// Where the object came from.
        origin: String,
        /// Object name.
        object: String,
        /// The offending key.
        key: String,
        /// What is wrong, with the allowed range.
        why: String,
    },
    /// A scenario built in code has a value out of range.
    #[error("scenario `{scenario}`: key `{key}`: {why}")]
    InvalidScenario {
        /// Scenario name.
        scenario: String,
        /// The offending key path.
        key: String,
        /// What is wrong, with the allowed range.
        why: String,
    },
    /// A name (object, catalog, scenario) that is not known.
    #[error("unknown {what} `{name}`; known: {known}")]
    Unknown {
        /// What kind of thing.
        what: &'static str,
        /// The name asked for.
        name: String,
        /// The known names.
        known: String,
    },
    /// The pipeline file or its build failed.
    #[error(transparent)]
    Pipeline(#[from] ConfigError),
    /// A pipeline built in code failed to build.
    #[error(transparent)]
    Build(#[from] gentlegrip_core::BuildError),
    /// A batch's repetitions per pipeline and object are outside 1..=[`crate::batch::MAX_TRIALS`].
    #[error("{0} trials per pipeline and object is outside 1..={max}", max = crate::batch::MAX_TRIALS)]
    TooManyTrials(u64),
    /// The pipeline's actuator is not one the simulator can drive.
    #[error(
        "the pipeline's actuator `{0}` is not a simulated gripper: use `sim_parallel_jaw` to run in the simulator"
    )]
    NotSimulated(String),
}
