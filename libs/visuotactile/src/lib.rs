//! # gentlegrip-visuotactile
//!
//! The visuotactile model ψ of *how-firm-should-a-grasp-be* (paper 003, §IV,
//! Fig. 5): each jaw's tactile image is embedded by an image encoder, paired
//! with the jaw's load-cell force F_load, and run through a closed-form
//! continuous-time cell (CfC, as ncps defines it) whose state h^(t)
//! parameterises the likelihood a particle filter scores candidate
//! properties θ = (E, m, μ, τ) with.
//!
//! The paper's supplement (network sizes, loss details) is not available;
//! every size and choice here is ours and stated:
//! - [`Architecture`]: 40 × 30 inputs (an 80 × 60 frame's luma averaged
//!   2 × 2, less the untouched gel's: [`preprocess`]), two stride-2 3 × 3
//!   convolutions (8 and 16 channels), mean pooling, an 8-value tanh
//!   embedding per jaw; a CfC of 32 units over one 64-wide backbone layer
//!   (ncps's `default` mode); heads for a regression of the standardised
//!   log-properties and a contrastive score s(h, θ) = ⟨g(h), e(θ)⟩ / √k in a
//!   16-dimensional space ([`model`]).
//! - Loss (the paper's "hybrid contrastive-regression"): InfoNCE over a
//!   batch's sequences plus the regression's mean squared error, at every
//!   `score_every`-th step ([`train`]).
//! - Between camera frames the cell sees the latest embedding (a causal
//!   hold); the load enters every step, with the real Δt.
//! - Training in burn (the `flex` CPU backend); the loop runs
//!   [`PsiForward`], the same network without burn, allocation-free, equal
//!   to burn's forward to float rounding (test).
//!
//! Files ([`file`]): burn's weights and a JSON header (architecture and
//! scaling); weights for another architecture, a bad header or a missing
//! file are typed errors ([`PsiError`]).

pub mod arch;
mod error;
pub mod file;
pub mod forward;
pub mod model;
pub mod preprocess;
pub mod train;

pub use arch::{Architecture, PROPERTIES};
pub use error::PsiError;
pub use forward::{PsiForward, PsiState};
pub use model::Psi;
pub use train::{Scaling, Sequence, Settings, Trained};
