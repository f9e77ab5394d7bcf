//! # gentlegrip-slip-severity
//!
//! Paper 002's slip severity (*slip-aware-handling-gelsight-vit*, §2.3): the
//! slip velocity from a window of 5 frames of GelSight marker features.
//!
//! - [`train`]: the two networks in burn, as the thesis names them: an LSTM
//!   (3 layers × 30 hidden, dropout 0.2) and an MLP (its sizes are ours).
//!   Training on LSDS severity runs ([`gentlegrip_datasets::lsds::SeverityRun`])
//!   and scoring (MAE, RMSE, R² after the paper's 5-sample moving average).
//! - [`forward`]: the trained LSTM's forward over plain `f32` weights,
//!   allocation-free after construction, equal to burn's forward (test).
//!
//! Settings, with units and defaults: [`train::Settings`].

pub mod forward;
pub mod train;

/// Why a model could not be trained or run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SeverityError {
    /// Epochs, batch or learning rate not positive.
    #[error("epochs, batch and learning_rate must be positive")]
    Settings,
    /// Fewer than two windows of five rows in the training runs.
    #[error("{windows} window(s) of 5 rows: too few to train")]
    TooFewWindows {
        /// Windows found.
        windows: usize,
    },
    /// The loss became NaN or infinite.
    #[error("the training loss became NaN or infinite in epoch {epoch}")]
    NonFiniteLoss {
        /// The epoch (from 1).
        epoch: usize,
    },
    /// A trained weight is NaN or infinite.
    #[error("trained weights `{tensor}` are not finite")]
    NonFiniteWeights {
        /// The tensor.
        tensor: String,
    },
}

/// Why a model file could not be written or read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FileError {
    /// The weights file.
    #[error(transparent)]
    Weights(#[from] gentlegrip_burn::WeightsError),
    /// The header beside it (kind and scaling).
    #[error("{file}: {why}")]
    Header {
        /// The header file.
        file: String,
        /// What is wrong.
        why: String,
    },
}
