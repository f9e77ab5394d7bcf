//! # gentlegrip-taxel-force
//!
//! A [`ContactEstimator`] that turns calibrated 3-axis force taxels (newtons)
//! into one contact force per finger: the mean of the finger's taxels (paper 000,
//! §II-D: "the average feedback value of the tactile sensor points") or their sum
//! (a pad whose taxels share the load). A finger is in contact when its normal
//! force exceeds `contact_threshold_n`.
//!
//! Parameters, with units and defaults: [`TaxelForceEstimator`].

use gentlegrip_core::{
    BuildContext, ContactEstimator, Estimates, EstimatorParams, Lifecycle, ParamsError, Provision,
    Requirement, StageError, TactileFrame, TaxelQuantity, TickContext,
};
use serde::{Deserialize, Serialize};

/// How a finger's taxels combine into its contact force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Combine {
    /// Mean of the taxels (paper 000 §II-D).
    Mean,
    /// Sum of the taxels.
    Sum,
}

gentlegrip_core::params! {
    /// Contact force per finger from its force taxels. A stage without runtime
    /// state: its parameters are the stage.
    pub struct TaxelForceEstimator {
        /// How a finger's taxels combine: `"mean"` (paper 000 §II-D) or `"sum"`.
        pub combine: Combine = Combine::Mean => text("mean"),
        /// Normal force above which the finger is in contact.
        pub contact_threshold_n: f64 = 0.05 => float("N", 0.0, 100.0),
    }
}

#[typetag::serde(name = "taxel_force")]
impl EstimatorParams for TaxelForceEstimator {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn ContactEstimator>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(self.clone()))
    }
}

impl Lifecycle for TaxelForceEstimator {}

impl ContactEstimator for TaxelForceEstimator {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Taxels {
            quantity: Some(TaxelQuantity::ForceN),
            min_per_finger: 1,
        }]
    }

    fn provides(&self) -> Vec<Provision> {
        vec![Provision::ContactForce]
    }

    fn process(
        &mut self,
        _ctx: &TickContext<'_>,
        frame: &TactileFrame,
        estimates: &mut Estimates,
    ) -> Result<(), StageError> {
        for finger in 0..frame.fingers() {
            let taxels = frame.taxels_of(finger);
            let total = taxels.iter().fold(nalgebra::Vector3::zeros(), |a, b| a + b);
            let force = match self.combine {
                Combine::Mean => total / taxels.len() as f64,
                Combine::Sum => total,
            };
            estimates.contacts[finger].set_force(force, self.contact_threshold_n);
        }
        Ok(())
    }
}

gentlegrip_core::register_plugin!(TaxelForceEstimator, kind: Estimator, name: "taxel_force",
    paper: "gentle-grasping-magnetic-sensors (§II-D finger force = mean of taxels)",
    equation: "f_finger = mean_k f_k (or Σ_k f_k)",
    summary: "contact force per finger from calibrated force taxels",
    params: TaxelForceEstimator::PARAMS);
