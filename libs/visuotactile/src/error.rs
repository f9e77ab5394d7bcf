//! Why ψ cannot be trained, saved, loaded or run on an input.

/// Why ψ cannot be trained, saved, loaded or run on an input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PsiError {
    /// Sizes that make no network.
    #[error("architecture: {0}")]
    Architecture(String),
    /// An image or buffer of the wrong size.
    #[error("{what} holds {got} values, {want} expected")]
    Size {
        /// Which buffer.
        what: &'static str,
        /// Values given.
        got: usize,
        /// Values expected.
        want: usize,
    },
    /// Training data that cannot be used.
    #[error("training data: {0}")]
    Data(String),
    /// Training settings out of range.
    #[error("training settings: {0}")]
    Settings(String),
    /// The loss became NaN or infinite.
    #[error("the loss is not finite at epoch {epoch}: lower the learning rate")]
    NonFiniteLoss {
        /// The epoch (from 1).
        epoch: usize,
    },
    /// A weights or header file that does not load.
    #[error(transparent)]
    Weights(#[from] gentlegrip_burn::WeightsError),
    /// The header beside the weights does not load or does not fit them.
    #[error("{file}: {why}")]
    Header {
        /// The header file.
        file: String,
        /// What is wrong.
        why: String,
    },
}
