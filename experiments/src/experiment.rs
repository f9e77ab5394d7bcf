//! The one shape every experiment has: a name, a line on what it reproduces, its
//! options as data, and a run that reports progress and returns a report that
//! serialises and prints.

use crate::error::Result;
use crate::options::OptionValues;
use gentlegrip_core::registry::ParamSpec;
use std::any::Any;
use std::path::PathBuf;

/// How far a run has come, passed to the caller's progress callback.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress<'a> {
    /// Steps done of `total`.
    pub done: u64,
    /// Steps of this stage.
    pub total: u64,
    /// The stage (`trials`, `simulating`, `training`); a new label or total starts a new stage.
    pub label: &'a str,
    /// A changing note on the stage (a training loss), or empty.
    pub detail: &'a str,
}

/// The progress callback a run reports to; called from worker threads.
pub type ProgressFn<'a> = dyn Fn(Progress<'_>) + Sync + 'a;

/// A progress callback that shows nothing.
pub fn no_progress(_: Progress<'_>) {}

/// What a run produced, as any experiment's report is seen through
/// [`Experiment::run`]; the typed report is inside ([`ExperimentReport::as_any`]).
pub trait ExperimentReport: std::fmt::Debug + Send + Sync {
    /// The report as JSON (what `report.json` holds).
    fn to_json(&self) -> Result<serde_json::Value>;
    /// The report as text: the tables, the paper's figures beside ours, the files written.
    fn text(&self) -> String;
    /// The files the run wrote, in order.
    fn files(&self) -> Vec<PathBuf>;
    /// The typed report, to downcast.
    fn as_any(&self) -> &dyn Any;
}

/// One experiment. Object-safe: [`crate::all`] lists every one as `&dyn Experiment`.
pub trait Experiment: Send + Sync {
    /// The name a caller picks it by (`gentle-grasping`).
    fn name(&self) -> &'static str;
    /// One line on what it reproduces.
    fn description(&self) -> &'static str;
    /// Its options: name, unit, default, range and doc of each.
    fn options(&self) -> &'static [ParamSpec];
    /// Run with `options` (from [`Experiment::defaults`], then set), reporting to `progress`.
    fn run(
        &self,
        options: &OptionValues,
        progress: &ProgressFn<'_>,
    ) -> Result<Box<dyn ExperimentReport>>;
    /// Every option at its default.
    fn defaults(&self) -> OptionValues {
        OptionValues::defaults(self.options())
    }
}

/// Serialise `report` to JSON for [`ExperimentReport::to_json`].
pub(crate) fn json_of(report: &impl serde::Serialize) -> Result<serde_json::Value> {
    serde_json::to_value(report).map_err(|e| crate::ExperimentError::encode("the report", e))
}

/// Declare an experiment: the unit struct [`crate::all`] lists, its [`Experiment`]
/// impl over the typed `options` type and `run` function, and the
/// [`ExperimentReport`] impl of its typed report (text from `text`, the written
/// files from `files`), so each experiment writes only what is its own.
macro_rules! experiment {
    (
        $(#[$doc:meta])*
        $ty:ident {
            name: $name:literal,
            description: $description:literal,
            options: $options:expr,
            typed: $typed:ty,
            run: $run:path,
            report: $report:ty,
            text: $text:path,
            files: $files:expr $(,)?
        }
    ) => {
        $(#[$doc])*
        pub struct $ty;

        impl $crate::experiment::Experiment for $ty {
            fn name(&self) -> &'static str {
                $name
            }
            fn description(&self) -> &'static str {
                $description
            }
            fn options(&self) -> &'static [gentlegrip_core::registry::ParamSpec] {
                &$options
            }
            fn run(
                &self,
                options: &$crate::options::OptionValues,
                progress: &$crate::experiment::ProgressFn<'_>,
            ) -> $crate::error::Result<Box<dyn $crate::experiment::ExperimentReport>> {
                Ok(Box::new($run(&<$typed>::from_values(options)?, progress)?))
            }
        }

        impl $crate::experiment::ExperimentReport for $report {
            fn to_json(&self) -> $crate::error::Result<serde_json::Value> {
                $crate::experiment::json_of(self)
            }
            fn text(&self) -> String {
                $text(self)
            }
            fn files(&self) -> Vec<std::path::PathBuf> {
                let files: fn(&$report) -> Vec<std::path::PathBuf> = $files;
                files(self)
            }
            fn as_any(&self) -> &dyn std::any::Any {
                self
            }
        }
    };
}

pub(crate) use experiment;
