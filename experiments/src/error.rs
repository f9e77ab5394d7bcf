//! The one error every experiment, training and evaluation returns.

use gentlegrip_core::ConfigError;
use gentlegrip_datasets::DatasetError;
use gentlegrip_lstm_slip_material::files::DetectorFileError;
use gentlegrip_lstm_slip_material::train::TrainError;
use gentlegrip_sim::SimError;
use std::path::PathBuf;

/// Why an experiment, a training or an evaluation did not produce its report.
///
/// Messages name options by their field name (`trials`), never by a command-line
/// flag: a program that takes options its own way maps [`ExperimentError::InvalidOption`]
/// to its own spelling (the `gentlegrip` binary prints `--trials`).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// An option has a value outside its range, of the wrong kind, or is not an
    /// option of this experiment; checked before any work.
    #[error("{option} {why}")]
    InvalidOption {
        /// The option's field name (`trials`, `learning_rate`).
        option: String,
        /// What is wrong, starting with the value given where there is one
        /// (`100000000 is outside 1..=10000`).
        why: String,
    },
    /// A file or folder cannot be created, read or written.
    #[error("{what}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What failed, naming the path (`output folder results/x is not writable`).
        what: String,
        /// The system's reason.
        #[source]
        source: std::io::Error,
    },
    /// A simulator input (object, catalog, scenario) or a trial's setup failed.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A stage failed to start or to run (the simulated BioTac of the training episodes).
    #[error(transparent)]
    Stage(#[from] gentlegrip_core::StageError),
    /// A pipeline file (a preset or one from the override folder) does not load.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A class-prior catalog does not load or lacks a class.
    #[error(transparent)]
    Priors(#[from] gentlegrip_class_priors::PriorError),
    /// A recorded dataset file cannot be read.
    #[error(transparent)]
    Dataset(#[from] DatasetError),
    /// Data that loads but cannot be used: a file of one class, a catalog object
    /// without a material, a dataset grown too large, a scenario without a lift.
    #[error("{origin}: {why}")]
    Data {
        /// The file, catalog, scenario or model the data came from.
        origin: String,
        /// What is wrong with it.
        why: String,
    },
    /// A model (forest, logistic regression) failed to fit.
    #[error("{what}")]
    Fit {
        /// Which fit (`random split, seed 3`).
        what: String,
        /// The model's own error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The detector's training settings or architecture are out of range.
    #[error(transparent)]
    Train(#[from] TrainError),
    /// Training started but did not produce a network; nothing was written.
    #[error("training for {} failed; nothing was written", weights.display())]
    TrainingFailed {
        /// The weights file that was not written.
        weights: PathBuf,
        /// Why training stopped.
        #[source]
        source: TrainError,
    },
    /// A detector weights or architecture file does not load.
    #[error(transparent)]
    Detector(#[from] DetectorFileError),
    /// A report or table could not be encoded (JSON, CSV).
    #[error("cannot encode {what}: {why}")]
    Encode {
        /// What was being encoded.
        what: String,
        /// The encoder's reason.
        why: String,
    },
    /// No preset pipeline has this name.
    #[error("unknown preset `{name}`; known: {known}")]
    UnknownPreset {
        /// The name asked for.
        name: String,
        /// The presets built in, comma-separated.
        known: String,
    },
}

impl ExperimentError {
    /// An [`ExperimentError::InvalidOption`].
    pub fn invalid(option: impl Into<String>, why: impl Into<String>) -> Self {
        ExperimentError::InvalidOption {
            option: option.into(),
            why: why.into(),
        }
    }

    /// An [`ExperimentError::Io`] on `path`.
    pub fn io(path: impl Into<PathBuf>, what: impl Into<String>, source: std::io::Error) -> Self {
        ExperimentError::Io {
            path: path.into(),
            what: what.into(),
            source,
        }
    }

    /// An [`ExperimentError::Data`].
    pub fn data(origin: impl Into<String>, why: impl Into<String>) -> Self {
        ExperimentError::Data {
            origin: origin.into(),
            why: why.into(),
        }
    }

    /// An [`ExperimentError::Encode`].
    pub fn encode(what: impl Into<String>, why: impl std::fmt::Display) -> Self {
        ExperimentError::Encode {
            what: what.into(),
            why: why.to_string(),
        }
    }
}

/// Results of this crate.
pub type Result<T, E = ExperimentError> = std::result::Result<T, E>;
