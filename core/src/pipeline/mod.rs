//! The pipeline: builder, tick, record, configuration files and the fixed-rate runner.

mod builder;
mod check;
mod config;
mod record;
mod runner;
mod start;
mod tick;

pub use builder::{BuildError, PipelineBuilder, StageNames, StageRole};
pub use config::{ConfigError, ConfigErrorKind, PipelineConfig};
pub use record::{FrameStatus, StageFault, TickRecord};
pub use runner::{FixedRateRunner, RunnerReport};
pub use start::{StartOrder, StartOutcome};
pub use tick::Pipeline;
