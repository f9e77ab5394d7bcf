use crate::fit::Calibration;
use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    ContactEstimator, ErrorKind, Estimates, Lifecycle, Provision, Requirement, StageError,
    StartContext, TactileFrame, TaxelQuantity, TickContext,
};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Applies a saved per-taxel cubic calibration (`polynomial_calibration`): raw fields
/// (µT) to taxel forces (N), and the finger's force as the mean over its taxels
/// (paper 000 §II-D).
///
/// | parameter | unit | default | meaning |
/// |---|---|---|---|
/// | `file` | – | (required) | calibration JSON from `gentlegrip calibrate magnetic`, relative to the pipeline file |
/// | `contact_threshold_n` | N | 0.05 | normal force above which the finger touches |
///
/// The file is read when the pipeline file is loaded, so a missing or corrupt
/// calibration is reported at that line with the calibration's path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolynomialCalibration {
    /// The calibration file as written.
    pub file: String,
    /// Contact threshold on the normal force, N (default 0.05 N).
    pub contact_threshold_n: f64,
    #[serde(skip)]
    calibration: Option<Calibration>,
}

impl Default for PolynomialCalibration {
    fn default() -> Self {
        PolynomialCalibration {
            file: String::new(),
            contact_threshold_n: 0.05,
            calibration: None,
        }
    }
}

#[derive(Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Params {
    file: String,
    contact_threshold_n: f64,
}

impl Default for Params {
    fn default() -> Self {
        let d = PolynomialCalibration::default();
        Params {
            file: d.file,
            contact_threshold_n: d.contact_threshold_n,
        }
    }
}

impl<'de> Deserialize<'de> for PolynomialCalibration {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let p = Params::deserialize(d)?;
        let calibration = if p.file.is_empty() {
            None
        } else {
            let path = gentlegrip_core::toml_file::resolve_path(&p.file);
            Some(Calibration::load(&path).map_err(serde::de::Error::custom)?)
        };
        Ok(PolynomialCalibration {
            file: p.file,
            contact_threshold_n: p.contact_threshold_n,
            calibration,
        })
    }
}

impl PolynomialCalibration {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::text(
            "file",
            "",
            "calibration JSON (from `gentlegrip calibrate magnetic`)",
        ),
        ParamSpec::float(
            "contact_threshold_n",
            "N",
            0.05,
            0.0,
            100.0,
            "contact threshold on the normal force",
        ),
    ];

    /// A stage applying `calibration` directly (code-built pipelines, tests).
    pub fn with_calibration(calibration: Calibration, contact_threshold_n: f64) -> Self {
        PolynomialCalibration {
            file: String::new(),
            contact_threshold_n,
            calibration: Some(calibration),
        }
    }
}

impl Lifecycle for PolynomialCalibration {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let Some(cal) = &self.calibration else {
            return Err(StageError::new(
                ErrorKind::MissingResource,
                "no calibration: set `file` to a calibration from `gentlegrip calibrate magnetic`",
            ));
        };
        if cal.taxels.len() != ctx.sensor.taxels_per_finger {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "the calibration's taxel count differs from the sensor's",
            ));
        }
        Ok(())
    }
}

#[typetag::serde(name = "polynomial_calibration")]
impl ContactEstimator for PolynomialCalibration {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Taxels {
            quantity: Some(TaxelQuantity::MagneticFieldUt),
            min_per_finger: self.calibration.as_ref().map_or(1, |c| c.taxels.len()),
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
        let cal = self.calibration.as_ref().ok_or(StageError::new(
            ErrorKind::NotStarted,
            "no calibration loaded",
        ))?;
        for finger in 0..frame.fingers() {
            let mut sum = Vector3::zeros();
            let taxels = frame.taxels_of(finger);
            for (model, b) in cal.taxels.iter().zip(taxels) {
                let f = model.force_n([b.x, b.y, b.z]);
                sum += Vector3::new(f[0], f[1], f[2]);
            }
            let force = sum / cal.taxels.len().max(1) as f64;
            estimates.contacts[finger].set_force(force, self.contact_threshold_n);
        }
        Ok(())
    }
}

gentlegrip_core::register_plugin!(PolynomialCalibration, kind: Estimator, name: "polynomial_calibration",
    paper: "gentle-grasping-magnetic-sensors (§II-A calibration, §II-D finger force = taxel mean)",
    equation: "F_k = W_k · φ₃((B_k − μ_k)/σ_k); f = mean_k F_k",
    summary: "cubic polynomial calibration of magnetic taxels (fields µT → forces N)",
    params: PolynomialCalibration::PARAMS);
