//! # gentlegrip-marker-slip-classifier
//!
//! Paper 002's slip detection (*slip-aware-handling-gelsight-vit*, §2.2) in
//! the control loop: per finger and camera frame, a classifier trained on the
//! authors' LSDS recordings (`gentlegrip train lsds-slip`) reads the frame's
//! marker features and gives P(slip).
//!
//! - `forest_slip`: a random forest (40 trees, depth 20, 3 features per
//!   split, leaf 5, split 10, bootstrap: the authors' settings).
//! - `boosted_slip`: gradient-boosted trees (115 stages, depth 9, min split
//!   450, learning rate 0.1).
//!
//! Both read a [`gentlegrip_slip_classifier::SlipClassifier`] file once at
//! build (shared between stages that name the same file). The committed
//! files in `models/` were trained on all 4,581 LSDS rows, on all 13
//! features (`*-all.json`, the authors') or on the 8 rate features
//! (`*-rates.json`, which generalise across time in `gentlegrip eval lsds`'s
//! blocked split: 99.5 % against 89.6 % and 89.3 %).
//!
//! - **Input.** `Estimates::marker_features` from an earlier
//!   `marker_features` estimator, converted to LSDS's columns and units
//!   (velocities at `pixels_per_m`).
//! - **Output.** Each finger's [`SlipEstimate`]: `Slipping` when
//!   P ≥ `slip_probability`, else `Stable`; `NoContact` when the frame shows
//!   no contact; `Unknown` before the first frame. `metric` = P(slip),
//!   `confidence` = max(P, 1 − P) (the vote or probability share behind the
//!   call), `severity` is not graded (1 when slipping, else 0).
//! - **Real time.** Prediction walks the trees without allocating, once per
//!   new camera frame; between frames the last estimate is repeated.
//!
//! Parameters, with units and defaults: [`ForestSlipParams`],
//! [`BoostedSlipParams`].

use gentlegrip_core::read_capped::WEIGHTS_FILE_MAX_BYTES;
use gentlegrip_core::{
    BuildContext, DetectorParams, ErrorKind, Estimates, Lifecycle, ParamsError, Provision,
    Requirement, SlipDetector, SlipEstimate, SlipState, StageError, StartContext, TactileFrame,
    TickContext, Time,
};
use gentlegrip_datasets::lsds::LsdsRow;
use gentlegrip_slip_classifier::{ClassifierModel, SlipClassifier};
use std::sync::Arc;

gentlegrip_core::params! {
    /// Parameters of the random-forest detector (`forest_slip`).
    pub struct ForestSlipParams {
        /// The classifier file (`gentlegrip train lsds-slip --model forest`),
        /// relative to the pipeline file.
        pub model: String = String::new() => text(""),
        /// P(slip) at and above which a finger is slipping (the classifiers'
        /// own decision rule: 0.5).
        pub slip_probability: f64 = 0.5 => float("probability", 0.0, 1.0),
        /// Image pixels per metre of the sensor (GelSight Mini: 320 px over 18.6 mm).
        pub pixels_per_m: f64 = 17_204.3 => float("px/m", 1.0, 1e8),
    }
}

gentlegrip_core::params! {
    /// Parameters of the gradient-boosting detector (`boosted_slip`).
    pub struct BoostedSlipParams {
        /// The classifier file (`gentlegrip train lsds-slip --model boosting`),
        /// relative to the pipeline file.
        pub model: String = String::new() => text(""),
        /// P(slip) at and above which a finger is slipping (the classifiers'
        /// own decision rule: 0.5).
        pub slip_probability: f64 = 0.5 => float("probability", 0.0, 1.0),
        /// Image pixels per metre of the sensor (GelSight Mini: 320 px over 18.6 mm).
        pub pixels_per_m: f64 = 17_204.3 => float("px/m", 1.0, 1e8),
    }
}

/// Either detector: the shared classifier and each finger's last call.
#[derive(Debug, Clone)]
pub struct MarkerSlipClassifier {
    classifier: Arc<SlipClassifier>,
    slip_probability: f64,
    pixels_per_m: f64,
    fingers: Vec<FingerState>,
}

#[derive(Debug, Clone, Copy, Default)]
struct FingerState {
    stamp: Option<Time>,
    last: SlipEstimate,
}

/// Which model a plugin accepts.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Expect {
    Forest,
    Boosting,
}

fn build(
    ctx: &BuildContext<'_>,
    model: &str,
    expect: Expect,
    slip_probability: f64,
    pixels_per_m: f64,
) -> Result<Box<dyn SlipDetector>, ParamsError> {
    let command = match expect {
        Expect::Forest => "forest",
        Expect::Boosting => "boosting",
    };
    if model.is_empty() {
        return Err(ParamsError::Invalid(format!(
            "`model` names no file: train one with `gentlegrip train lsds-slip --model {command}` \
             or use models/lsds-slip-{command}-rates.json"
        )));
    }
    // The file is read once per build and shared; which detector may run it
    // is checked here, after the (possibly cached) load.
    let classifier: Arc<SlipClassifier> = ctx.load(model, WEIGHTS_FILE_MAX_BYTES, |bytes| {
        let text = std::str::from_utf8(bytes).map_err(|e| format!("not UTF-8 text: {e}"))?;
        SlipClassifier::from_json(text).map_err(|e| e.to_string())
    })?;
    match (classifier.model(), expect) {
        (ClassifierModel::RandomForest(_), Expect::Forest)
        | (ClassifierModel::GradientBoosting(_), Expect::Boosting) => {}
        _ => {
            return Err(ParamsError::InvalidFile {
                path: ctx.resolve(model)?.to_string(),
                why: format!(
                    "the file holds {}; this detector runs {command} models",
                    classifier.kind()
                ),
            });
        }
    }
    Ok(Box::new(MarkerSlipClassifier {
        classifier,
        slip_probability,
        pixels_per_m,
        fingers: Vec::new(),
    }))
}

#[typetag::serde(name = "forest_slip")]
impl DetectorParams for ForestSlipParams {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn SlipDetector>, ParamsError> {
        self.check_ranges()?;
        build(
            ctx,
            &self.model,
            Expect::Forest,
            self.slip_probability,
            self.pixels_per_m,
        )
    }
}

#[typetag::serde(name = "boosted_slip")]
impl DetectorParams for BoostedSlipParams {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn SlipDetector>, ParamsError> {
        self.check_ranges()?;
        build(
            ctx,
            &self.model,
            Expect::Boosting,
            self.slip_probability,
            self.pixels_per_m,
        )
    }
}

impl MarkerSlipClassifier {
    /// The classifier in use.
    pub fn classifier(&self) -> &SlipClassifier {
        &self.classifier
    }
}

impl Lifecycle for MarkerSlipClassifier {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        self.fingers = vec![FingerState::default(); ctx.sensor.fingers];
        Ok(())
    }

    fn reset(&mut self) {
        self.fingers.fill(FingerState::default());
    }
}

impl SlipDetector for MarkerSlipClassifier {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Estimate(Provision::MarkerFeatures)]
    }

    fn process(
        &mut self,
        _ctx: &TickContext<'_>,
        _frame: &TactileFrame,
        estimates: &Estimates,
        slip: &mut [SlipEstimate],
    ) -> Result<(), StageError> {
        if self.fingers.is_empty() {
            return Err(StageError::new(
                ErrorKind::NotStarted,
                "detector not started",
            ));
        }
        for ((finger, features), out) in self
            .fingers
            .iter_mut()
            .zip(&estimates.marker_features)
            .zip(slip.iter_mut())
        {
            if features.valid && finger.stamp != Some(features.stamp) {
                finger.stamp = Some(features.stamp);
                finger.last = if features.contact_fraction <= 0.0 {
                    SlipEstimate {
                        state: SlipState::NoContact,
                        ..SlipEstimate::default()
                    }
                } else {
                    let row = LsdsRow::from_features(features, self.pixels_per_m).0;
                    let p = self.classifier.slip_probability(&row);
                    let slipping = p >= self.slip_probability;
                    SlipEstimate {
                        state: if slipping {
                            SlipState::Slipping
                        } else {
                            SlipState::Stable
                        },
                        metric: p,
                        severity: if slipping { 1.0 } else { 0.0 },
                        confidence: p.max(1.0 - p),
                    }
                };
            }
            *out = finger.last;
        }
        Ok(())
    }
}

gentlegrip_core::register_plugin!(ForestSlipParams, kind: Detector, name: "forest_slip",
    paper: "slip-aware-handling-gelsight-vit (§2.2: random-forest slip detection from marker features)",
    equation: "P(slip) = mean over 40 trees of the leaf's slip share, on one frame's LSDS features; slipping when P ≥ 0.5",
    summary: "slip from one GelSight frame's marker features by paper 002's random forest (trained on LSDS)",
    params: ForestSlipParams::PARAMS);

gentlegrip_core::register_plugin!(BoostedSlipParams, kind: Detector, name: "boosted_slip",
    paper: "slip-aware-handling-gelsight-vit (§2.2: gradient-boosted slip detection from marker features)",
    equation: "P(slip) = σ(F₀ + 0.1 Σ₁¹¹⁵ tree_m(x)) on one frame's LSDS features; slipping when P ≥ 0.5",
    summary: "slip from one GelSight frame's marker features by paper 002's gradient-boosted trees (trained on LSDS)",
    params: BoostedSlipParams::PARAMS);
