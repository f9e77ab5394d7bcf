//! # gentlegrip-marker-tracker
//!
//! Marker tracking on optical tactile frames, simulated or from a camera (issue
//! 13; papers 002 and 003 sense through a GelSight Mini, whose gel carries a
//! 7 × 9 grid of dark markers).
//!
//! - [`GreyFrame`]: a borrowed 8-bit luma frame; [`luma_from_rgb`] converts an
//!   RGB frame in place of a camera's colour stream.
//! - [`MarkerTracker`]: detection and tracking.
//!   - **Detection.** A pixel is a marker pixel when it is at least
//!     `min_darkness` grey levels darker than the mean of its
//!     (2r + 1)² neighbourhood (a summed-area table, so the lighting's gradients
//!     and vignetting cancel). Marker pixels are grouped into 4-connected blobs;
//!     blobs smaller than `min_area_px` are dropped. Each blob's centroid is
//!     weighted by its pixels' darkness, which gives sub-pixel positions.
//!   - **Tracking.** Each marker of the reference frame (taken at no contact)
//!     takes the nearest blob within `match_radius_px` of where it last was.
//!     A blob two markers both take is a merged pair; a marker with no blob is
//!     lost. Both keep their last position and carry a [`MarkerState`], so
//!     features can leave them out.
//!   - **Allocation.** Every buffer is sized at construction and at the
//!     reference frame, so `track` allocates nothing (a counting-allocator
//!     test checks this).
//! - [`AffineField`]: the least-squares affine fit of the displacement field,
//!   with its divergence and curl (∂d_y/∂x − ∂d_x/∂y), both exact on affine
//!   fields.
//! - [`MarkerNeighbours`]: each marker's grid neighbours, and the means of the
//!   local divergence's and curl's magnitudes ([`LocalStrain`]), the thesis's
//!   "per marker, then net".
//! - [`ContactImage`]: the fraction of the frame in contact and the entropy of
//!   its difference from the reference, from the image alone.
//! - [`synthetic`]: frames of known markers, for tests and benchmarks.
//!
//! Settings, with units and defaults: [`TrackerConfig`].

mod config;
mod contact_image;
mod detect;
mod error;
mod field;
mod frame;
mod strain;
pub mod synthetic;
mod tracker;

pub use config::TrackerConfig;
pub use contact_image::{ContactImage, ContactImageConfig};
pub use detect::Blob;
pub use error::TrackError;
pub use field::AffineField;
pub use frame::{GreyFrame, luma_from_rgb};
pub use strain::{LocalStrain, MAX_NEIGHBOURS, MarkerNeighbours};
pub use tracker::{MarkerField, MarkerState, MarkerTracker, TrackSummary};
