//! # gentlegrip-core
//!
//! The small, stable heart of gentlegrip: time and units, message types, the
//! stage traits, the pipeline builder and its allocation-free tick, the safety
//! supervisor, a wait-free hand-off for off-tick workers, and the plugin registry.
//!
//! A pipeline is `sensor → estimators → detector → force target → controller →
//! supervisor → actuator`:
//!
//! | trait | reads | writes |
//! |---|---|---|
//! | [`TactileSensor`] | the device | [`TactileFrame`] |
//! | [`ContactEstimator`] | frame | [`Estimates`] (contacts, [`ObjectBelief`]) |
//! | [`SlipDetector`] | frame, estimates | [`SlipEstimate`] per finger |
//! | [`ForceTarget`] | estimates, slip | [`Setpoints`] |
//! | [`GripController`] | estimates, setpoints | [`ActuatorCommand`] |
//! | [`Supervisor`] (core, not a plugin) | command, contacts | the command sent |
//! | [`GripperActuator`] | the command sent | the device, [`GripperState`] |
//!
//! Units are SI and named in every field (`_n` newtons, `_m` metres, `_s`
//! seconds, `_pa` pascals, `_rad` radians); time is [`Time`], integer nanoseconds.
//! No burn and no threads here except [`handoff`] and the [`FixedRateRunner`]; the
//! only I/O is reading pipeline files and the files their stages name, at build
//! time ([`build`], [`read_capped`]), never in the tick.
//!
//! Plugins are two types each: plain parameters declared once with [`params!`]
//! (what a pipeline file holds, `Clone` data) and the runtime stage their params
//! trait's `build` makes (see [`build`]).

pub mod build;
pub mod electrode_grid;
pub mod error;
pub mod feed;
pub mod handoff;
pub mod msg;
pub mod params;
pub mod pipeline;
pub mod read_capped;
pub mod registry;
pub mod resources;
pub mod spec;
pub mod stage;
pub mod supervisor;
pub mod time;
pub mod toml_file;

pub use build::{
    ActuatorParams, Assets, BuildContext, ControllerParams, DetectorParams, EmbeddedFiles,
    EstimatorParams, FileBase, FileRef, ParamsError, SensorParams, TargetParams,
};
pub use electrode_grid::ElectrodeGrid;
pub use error::{ErrorKind, StageError};
pub use feed::{ContactFeed, FeedSample, FeedSampler, attach_feed};
pub use msg::*;
pub use pipeline::{
    BuildError, ConfigError, ConfigErrorKind, FixedRateRunner, FrameStatus, Pipeline,
    PipelineBuilder, PipelineConfig, RunnerReport, StageFault, StageNames, StageRole, StartOrder,
    StartOutcome, TickRecord,
};
pub use registry::{ParamSpec, ParamValue, PluginDescriptor, PluginKind};
pub use resources::Resources;
pub use spec::{
    CommandMode, ForceLimit, GripperSpec, ImageSpec, MAX_FINGERS, Provision, Requirement,
    SensorSpec, TaxelQuantity,
};
pub use stage::{
    ContactEstimator, ForceTarget, GripController, GripperActuator, Lifecycle, SlipDetector,
    StartContext, TactileSensor, TickContext,
};
pub use supervisor::{HoldReason, Interventions, Supervisor, SupervisorConfig};
pub use time::Time;

#[doc(hidden)]
pub use inventory;
#[doc(hidden)]
pub use serde;
#[doc(hidden)]
pub use typetag;
