use crate::fit::Calibration;
use gentlegrip_core::{
    BuildContext, ContactEstimator, ErrorKind, Estimates, EstimatorParams, Lifecycle, ParamsError,
    Provision, Requirement, StageError, StartContext, TactileFrame, TaxelQuantity, TickContext,
};
use nalgebra::Vector3;
use std::sync::Arc;

gentlegrip_core::params! {
    /// Parameters of [`PolynomialCalibration`] (`polynomial_calibration`), paper 000
    /// §II-A (calibration) and §II-D (finger force = taxel mean).
    pub struct PolynomialCalibrationParams {
        /// Calibration JSON from `gentlegrip calibrate magnetic`, relative to the
        /// pipeline file (required: the empty default builds nothing).
        pub file: String = String::new() => text(""),
        /// Normal force above which the finger touches.
        pub contact_threshold_n: f64 = 0.05 => float("N", 0.0, 100.0),
    }
}

#[typetag::serde(name = "polynomial_calibration")]
impl EstimatorParams for PolynomialCalibrationParams {
    /// Reads and checks the calibration through the build context's cache, so every
    /// pipeline built from the same file in this process shares one parsed copy; a
    /// missing or corrupt file is an error naming it.
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ContactEstimator>, ParamsError> {
        self.check_ranges()?;
        if self.file.is_empty() {
            return Err(StageError::new(
                ErrorKind::MissingResource,
                "no calibration: set `file` to a calibration from `gentlegrip calibrate magnetic`",
            )
            .into());
        }
        let calibration = ctx.load(
            &self.file,
            gentlegrip_core::read_capped::CONFIG_FILE_MAX_BYTES,
            |bytes| parse_calibration(bytes, &self.file),
        )?;
        Ok(Box::new(PolynomialCalibration::new(
            self.clone(),
            calibration,
        )))
    }
}

/// The calibration file `written`'s bytes as a checked [`Calibration`]; the error
/// leaves the file's name out, as the build context adds the resolved path.
fn parse_calibration(bytes: &[u8], written: &str) -> Result<Calibration, String> {
    let text = std::str::from_utf8(bytes).map_err(|_| "not UTF-8 text".to_string())?;
    Calibration::from_json(text, written).map_err(|e| e.reason())
}

/// Applies a per-taxel cubic calibration (`polynomial_calibration`): raw fields
/// (µT) to taxel forces (N), and the finger's force as the mean over its taxels
/// (paper 000 §II-D). The runtime stage: its parameters plus the loaded
/// calibration, shared read-only with every stage built from the same file.
#[derive(Debug, Clone, PartialEq)]
pub struct PolynomialCalibration {
    params: PolynomialCalibrationParams,
    calibration: Arc<Calibration>,
}

impl PolynomialCalibration {
    /// A stage applying `calibration` under `params` (what `build` makes; `params.file`
    /// only names where the calibration came from).
    pub fn new(params: PolynomialCalibrationParams, calibration: Arc<Calibration>) -> Self {
        PolynomialCalibration {
            params,
            calibration,
        }
    }

    /// A stage applying `calibration` directly (code-built pipelines, tests).
    pub fn with_calibration(calibration: Calibration, contact_threshold_n: f64) -> Self {
        PolynomialCalibration::new(
            PolynomialCalibrationParams {
                contact_threshold_n,
                ..PolynomialCalibrationParams::default()
            },
            Arc::new(calibration),
        )
    }

    /// The parameters it was built with.
    pub fn params(&self) -> &PolynomialCalibrationParams {
        &self.params
    }

    /// The calibration it applies.
    pub fn calibration(&self) -> &Arc<Calibration> {
        &self.calibration
    }
}

impl Lifecycle for PolynomialCalibration {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        if self.calibration.taxels.len() != ctx.sensor.taxels_per_finger {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "the calibration's taxel count differs from the sensor's",
            ));
        }
        Ok(())
    }
}

impl ContactEstimator for PolynomialCalibration {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Taxels {
            quantity: Some(TaxelQuantity::MagneticFieldUt),
            min_per_finger: self.calibration.taxels.len(),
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
        let cal = &*self.calibration;
        for finger in 0..frame.fingers() {
            let mut sum = Vector3::zeros();
            let taxels = frame.taxels_of(finger);
            for (model, b) in cal.taxels.iter().zip(taxels) {
                let f = model.force_n([b.x, b.y, b.z]);
                sum += Vector3::new(f[0], f[1], f[2]);
            }
            let force = sum / cal.taxels.len().max(1) as f64;
            estimates.contacts[finger].set_force(force, self.params.contact_threshold_n);
        }
        Ok(())
    }
}

gentlegrip_core::register_plugin!(PolynomialCalibrationParams, kind: Estimator, name: "polynomial_calibration",
    paper: "gentle-grasping-magnetic-sensors (§II-A calibration, §II-D finger force = taxel mean)",
    equation: "F_k = W_k · φ₃((B_k − μ_k)/σ_k); f = mean_k F_k",
    summary: "cubic polynomial calibration of magnetic taxels (fields µT → forces N)",
    params: PolynomialCalibrationParams::PARAMS);

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
    use super::*;
    use crate::features::FEATURES;
    use crate::fit::{AxisScores, FORMAT, TaxelModel};
    use gentlegrip_core::{Assets, FileBase};

    /// A one-taxel calibration that reads every field as zero force.
    fn zero_calibration() -> Calibration {
        Calibration {
            format: FORMAT.into(),
            seed: 1,
            train_samples: 80,
            test_samples: 20,
            taxels: vec![TaxelModel {
                mean_ut: [0.0; 3],
                scale_ut: [1.0; 3],
                weights: [[0.0; FEATURES]; 3],
            }],
            test: AxisScores {
                rmse_n: [0.0; 3],
                r2: [1.0; 3],
            },
        }
    }

    #[test]
    fn build_reads_the_file_once_and_names_it_when_it_is_wrong() {
        let dir = std::env::temp_dir().join(format!("gg-polycal-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        zero_calibration().save(&dir.join("cal.json")).unwrap();
        std::fs::write(dir.join("bad.json"), "{\"format\": 3").unwrap();
        let base = FileBase::Dir(dir.clone());
        let assets = Assets::new();
        let ctx = BuildContext {
            assets: &assets,
            ..BuildContext::new(&base)
        };
        let params = PolynomialCalibrationParams {
            file: "cal.json".into(),
            ..PolynomialCalibrationParams::default()
        };
        params.build(&ctx).unwrap();
        params.build(&ctx).unwrap();
        assert_eq!(assets.len(), 1, "both stages share one parsed calibration");

        let e = PolynomialCalibrationParams::default()
            .build(&ctx)
            .err()
            .unwrap();
        assert!(
            matches!(&e, ParamsError::Stage(s) if s.kind() == ErrorKind::MissingResource),
            "{e}"
        );
        let bad = PolynomialCalibrationParams {
            file: "bad.json".into(),
            ..params
        };
        let e = bad.build(&ctx).err().unwrap().to_string();
        assert_eq!(e.matches("bad.json").count(), 1, "{e}");
        assert!(e.contains("not a calibration file"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
