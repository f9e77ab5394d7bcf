//! # gentlegrip-visuotactile-filter
//!
//! The material estimation of *how-firm-should-a-grasp-be* (paper 003, eqs
//! 3–4, Fig. 5) as the estimator `visuotactile_filter`:
//!
//! 1. When the object's class is known (the task context's, from vision), N
//!    particles θⱼ = (E, m, μ, τ) are drawn from its class prior p(θ | c)
//!    (`gentlegrip-class-priors`).
//! 2. From the first tick the class is known (before contact too, as over
//!    ψ's training grasps), each new camera frame of each jaw is encoded by
//!    ψ's image encoder
//!    (the frame's luma averaged to ψ's input, less the jaw's first frame of
//!    the grasp); the jaws' load-cell forces are averaged over the loop ticks
//!    of one ψ step, and ψ's cell steps with the real Δt
//!    (`gentlegrip-visuotactile`).
//! 3. At each ψ step every particle's weight is multiplied by
//!    exp(β · s(h, θⱼ)), s the contrastive score (ψ's log-likelihood up to a
//!    constant). **Guard against counting evidence again** (ours): h already
//!    summarises the history, so the full score is not added at every step;
//!    with β = `temper` (default 0.02 at ψ's 50 Hz) a second of grasp adds
//!    one score's worth of evidence.
//! 4. **Phases** (the paper: E is refined while gripping, m, μ, τ while
//!    lifting): while the task is in `Grasp`, a particle is scored with its
//!    own E and the class's medians of m, μ, τ, so only E moves; from `Lift`
//!    on, with all four.
//! 5. When the effective sample size falls below `resample_below` · N:
//!    systematic resampling, then rejuvenation (θ is static): every property
//!    multiplied by e^(σz), z standard normal, σ = `jitter` (τ shifted by
//!    10 Pa first, so a zero τ can move), kept within the prior's ±4 σ; a
//!    property the prior fixes stays fixed.
//! 6. F_min from the particles: eq 5 per particle (the class's mean radius
//!    against the pad, two jaws), its weighted `force_quantile` written as
//!    the least holding force, the weighted means of E, m, μ, τ as the
//!    beliefs.
//!
//! Parameters, units and defaults: [`VisuotactileFilterParams`]. A weights
//! file for another architecture, a sensor whose images do not fit ψ, a
//! class the catalog lacks, 0 particles: typed errors.

mod estimator;

pub use estimator::{VisuotactileFilter, VisuotactileFilterParams};
