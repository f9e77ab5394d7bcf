//! # gentlegrip-slip-tests
//!
//! The two slip tests of *kaboli-deformable-dynamic-com* (paper 001, §III-B,
//! Algorithm 1 lines 6–7 and 25), shared by the plugins that implement the paper:
//! the `tangential_increment` detector runs both, the `friction_weight` estimator
//! measures μ_i with the force ratio, and the `kaboli_regulation` target applies the
//! friction cone in its control loop.
//!
//! - [`TangentialIncrement`] (before μ_i is known): finger i slips when its
//!   tangential force grows by more than δ within Δt,
//!   |f_T,i(t)| − |f_T,i(t − Δt)| ≥ δ · |f_T,i(t − Δt)|.
//! - [`outside_cone`] (once μ_i is known): finger i slips when |f_T,i| / |f_N,i| ≥ μ_i,
//!   with the ratio from [`force_ratio`] / [`contact_ratio`].
//!
//! Deviations, stated: a relative increment is undefined at zero load and noise makes
//! it huge at tiny loads, so an increase must also exceed an absolute floor
//! (`min_increase_n`). A finger whose normal force is at or below a contact
//! threshold (including zero or negative readings) forms no ratio, so nothing
//! divides by zero. A library: it registers no plugins.

mod increment;
mod ratio;

pub use increment::TangentialIncrement;
pub use ratio::{contact_ratio, force_ratio, outside_cone};
