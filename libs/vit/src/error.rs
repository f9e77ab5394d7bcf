//! What can go wrong building, loading or feeding a ViT.

/// Why a ViT cannot be built, loaded or run on an input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VitError {
    /// The sizes make no network.
    #[error("ViT architecture: {0}")]
    Architecture(String),
    /// An input image of another size than the model's.
    #[error(
        "a {width} × {height} × {channels} image, the model takes {side} × {side} × {model_channels}"
    )]
    ImageSize {
        /// The image's width, px.
        width: usize,
        /// Its height, px.
        height: usize,
        /// Its channels.
        channels: usize,
        /// The model's side, px.
        side: usize,
        /// The model's channels.
        model_channels: usize,
    },
    /// A plain image buffer of another length than the model's c × H × W.
    #[error("an image of {len} values, the model takes {expected} (c × H × W)")]
    ImageLength {
        /// Values given.
        len: usize,
        /// Values the model takes.
        expected: usize,
    },
    /// A camera frame of another length than its stated size's RGB bytes.
    #[error("a frame of {len} bytes, a {width} × {height} RGB frame has {}", width * height * 3)]
    FrameLength {
        /// Bytes given.
        len: usize,
        /// The frame's width, px.
        width: usize,
        /// Its height, px.
        height: usize,
    },
    /// Training settings or data that cannot train a network.
    #[error("ViT training: {0}")]
    Training(String),
    /// A weights file or its header that cannot be read or does not fit.
    #[error("{file}: {why}")]
    File {
        /// The file.
        file: String,
        /// What is wrong.
        why: String,
    },
    /// A logits buffer of another length than the model's classes.
    #[error("{len} logits asked of a {classes}-class model")]
    LogitsLength {
        /// Values given.
        len: usize,
        /// The model's classes.
        classes: usize,
    },
    /// Imported weights that do not fit the architecture (missing, misshapen).
    #[error("{origin}: tensor `{tensor}`: {why}")]
    Weights {
        /// Where they come from.
        origin: String,
        /// The tensor's name (PyTorch's).
        tensor: String,
        /// What is wrong.
        why: String,
    },
}
