//! # gentlegrip-vit
//!
//! The vision transformer of *slip-aware-handling-gelsight-vit* (paper 002,
//! §4): a ViT for small datasets, classifying a GelSight frame as a hard or
//! a deformable object. Its two departures from the plain ViT (Lee, Lee and
//! Song, "Vision Transformer for Small-Size Datasets", 2021, as the authors'
//! code takes it from vit-pytorch's `vit_for_small_dataset`):
//!
//! - **Shifted-patch tokenisation (SPT)**: the image and four copies shifted
//!   by one pixel (right, left, down, up; the gap zero-filled) are stacked on
//!   the channels, cut into p × p patches, each patch flattened (row, column,
//!   channel), layer-normalised and mapped linearly to the model width.
//! - **Locality self-attention (LSA)**: the attention scores q·kᵀ are scaled
//!   by a learned temperature exp(t) (t starts at ln d_h^−½) instead of the
//!   fixed 1/√d_h, and each token's score with itself is masked out before
//!   the softmax.
//!
//! Then a class token and learned positions, `depth` pre-norm blocks (LSA,
//! then LayerNorm → Linear → GELU → Linear, each with a residual), and the
//! class token's LayerNorm → Linear to the logits.
//!
//! Parameters ([`VitArchitecture`], defaults the paper's): input 224 × 224
//! RGB, patch 32 (49 tokens), width 128, depth 6, 16 heads of width 64, MLP
//! width 2048, dropout 0.1, 2 classes (the text says 3, the authors' code
//! 2: hard, deformable).
//!
//! [`VitForward`] runs the trained network without burn and without
//! allocating, for the control tick.
//!
//! [`Vit::from_torch_state`] imports a PyTorch `state_dict` of vit-pytorch's
//! model; the parity test (`tests/parity.rs`) checks our forward against
//! vit-pytorch's on committed fixtures (`scripts/vit_fixtures.py`).

mod arch;
mod error;
pub mod file;
mod forward;
pub mod gemm;
pub mod image;
mod lanes;
mod model;
mod patch_embedding;
mod torch;
pub mod train;

pub use arch::VitArchitecture;
pub use error::VitError;
pub use forward::{VitForward, softmax};
pub use model::Vit;
pub use torch::TorchTensor;
