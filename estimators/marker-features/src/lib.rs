//! # gentlegrip-marker-features
//!
//! The marker features paper 002 (*slip-aware-handling-gelsight-vit*, §2.2
//! and §3.1) classifies slip and grades its severity from, computed per
//! finger from an optical tactile sensor's markers and image
//! ([`gentlegrip_core::MarkerFeatures`]). Estimator `marker_features`.
//!
//! The reference for the image features is the first frame after `start`,
//! which must be taken out of contact (as the markers' own reference is).
//!
//! ## Features and LSDS's columns
//!
//! LSDS is the paper's authors' public dataset of GelSight Mini marker
//! features (`../shared/data/lsds`). What its columns hold was read off the
//! data (`libs/marker-tracker/tests/lsds_columns.rs`); the thesis defines
//! only some. Per column, ours:
//!
//! | LSDS | ours | how |
//! |---|---|---|
//! | `time` | `frame_interval_s` | the interval since the previous frame (LSDS: 0.08–0.1 s, not a clock) |
//! | `vx`, `vy` | `velocity_m_per_s` | mean over markers tracked in both frames of Δd/Δt (thesis eq 2.1); LSDS is in pixels/s, [`LsdsRow`] converts |
//! | `V_net` | `net_velocity_m_per_s` | \|(vx, vy)\|, as LSDS |
//! | `div` | `divergence` | mean over markers of \|∂d_x/∂x + ∂d_y/∂y\| of the local affine fit over each marker and its grid neighbours: the thesis's "per marker, then net"; LSDS stores only non-negative values |
//! | `curl` | `curl` | the same with ∂d_y/∂x − ∂d_x/∂y (the definition; the thesis's printed eq 2.3 is not a curl) |
//! | `theta` | `rotation_rad` | not defined by the authors; ours is the magnitude of the rotation of the whole field's affine fit. LSDS's values (0–5, non-negative) are of another scale: not the same quantity |
//! | `area` / `percent_contact` | `contact_fraction` | fraction of the frame's 8 × 8 blocks differing from the reference by more than 6 grey levels on average |
//! | `ent` | `entropy_bits` | not defined by the authors, and LSDS's scale (30–2,700) is not an 8-bit Shannon entropy; ours is the entropy of \|I − I_ref\|: not the same quantity |
//! | `delta_div`, `delta_curl`, `delta_theta`, `delta_area` | `*_rate_per_s` | change since the previous frame over the interval, as LSDS |
//! | `delta_entropy` | `entropy_change_bits` | change since the previous frame, not divided (as LSDS) |
//!
//! Divergence and curl are strains (length per length), so they are the same
//! in pixels and metres. The severity files' `dx`, `dy`, `dnet` are not
//! identified and not produced.
//!
//! Parameters, with units and defaults: [`MarkerFeaturesParams`].

mod estimator;
mod lsds;

pub use estimator::{MarkerFeaturesEstimator, MarkerFeaturesParams};
pub use lsds::LsdsRow;

gentlegrip_core::register_plugin!(MarkerFeaturesParams, kind: Estimator, name: "marker_features",
    paper: "slip-aware-handling-gelsight-vit (§2.2 slip features, eq 2.1; §3.1 state variables)",
    equation: "v = mean_k Δd_k/Δt; div, curl = mean_k |local ∇·d|, |local ∇×d|; area = blocks with mean |I − I_ref| > τ; rates = Δ/Δt",
    summary: "LSDS-style marker features per finger from an optical tactile sensor",
    params: MarkerFeaturesParams::PARAMS);
