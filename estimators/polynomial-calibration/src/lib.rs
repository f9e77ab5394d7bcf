//! # gentlegrip-polynomial-calibration
//!
//! The calibration of *gentle-grasping-magnetic-sensors* (paper 000, §II-A): for each
//! taxel, polynomial features up to degree 3 of the magnetic field (Bx, By, Bz) and a
//! least-squares linear fit to the reference force (Fx, Fy, Fz), on a seeded random
//! 80 %/20 % train/test split. The finger's force is the mean over its taxels (§II-D).
//!
//! - [`fit`] turns calibration samples into a [`Calibration`] with per-axis RMSE and
//!   R² on the test split; [`Calibration::save`] / [`Calibration::load`] use JSON.
//! - [`PolynomialCalibration`] (`polynomial_calibration`) is the
//!   [`gentlegrip_core::ContactEstimator`] that applies a saved calibration in the tick.
//!   Its parameters, with units and defaults: [`PolynomialCalibrationParams`]; building
//!   them reads the calibration file once per process (through the build context's
//!   cache), so every trial's pipeline shares one parsed calibration and a missing or
//!   corrupt file is reported at the estimator's table, with the file's path.
//!
//! Deviation from the paper, stated: inputs are standardised (train mean and
//! standard deviation per axis) before the cubic features, so the least-squares
//! problem stays well conditioned with fields of thousands of µT; this rescales the
//! basis and leaves the fitted function class the same.

mod estimator;
mod features;
mod fit;

pub use estimator::{PolynomialCalibration, PolynomialCalibrationParams};
pub use features::{FEATURES, cubic_features};
pub use fit::{
    AxisScores, Calibration, CalibrationError, Sample, TaxelModel, fit, read_session_csv,
};
