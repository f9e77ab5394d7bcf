//! # gentlegrip-class-priors
//!
//! Class priors p(θ | c) of *how-firm-should-a-grasp-be* (paper 003, §III-B):
//! before touching an object the robot knows its class c (from vision), and
//! the class gives a distribution over the properties
//! θ = (E, m, μ, τ) — elastic modulus (Pa), mass (kg), friction coefficient
//! and interfacial shear strength (Pa) — that its particle filter starts from
//! and its Class Prior baseline averages.
//!
//! - [`LogNormal`]: each property's prior, given by the arithmetic mean and
//!   sd a measurement reports; positive and right-skewed.
//! - [`ClassPrior`]: the four property priors, independent (diagonal
//!   covariance: no source gives correlations for a few instances per class),
//!   plus width and radius of curvature for the simulator and the contact
//!   geometry; [`ClassPrior::mean_theta`], [`ClassPrior::sample_theta`],
//!   [`ClassPrior::ln_prior`].
//! - [`PriorCatalog`]: a named list, built in (`produce`) or read from TOML;
//!   every property carries its `source`, and a non-positive, NaN or
//!   unsourced value is refused with its file, line and key
//!   ([`PriorError`]).
//!
//! The paper measures its 52 classes (the Squash dataset) but prints no
//! per-class values; the built-in catalog's masses come from published
//! portion weights where those exist, and every other value says it is
//! assumed. Its header explains how a portion table becomes a mean and sd.

mod catalog;
mod class;
mod error;
mod log_normal;

pub use catalog::PriorCatalog;
pub use class::{ClassPrior, PropertyPrior, Theta};
pub use error::PriorError;
pub use log_normal::LogNormal;
