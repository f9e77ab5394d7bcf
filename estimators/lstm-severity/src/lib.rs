//! # gentlegrip-lstm-severity
//!
//! Paper 002's slip severity (*slip-aware-handling-gelsight-vit*, §2.3) in
//! the control loop (estimator `lstm_severity`): per finger, the trained LSTM
//! (`gentlegrip train lsds-severity`) reads the last 5 camera frames' marker
//! features and estimates the slip velocity v. It is an estimator, not a
//! detector, because paper 002's slip controller feeds v back as the state s
//! (§3.2), and controllers read estimates; a force target that wants a slip
//! call can threshold it.
//!
//! - **Input.** The features come from an earlier `marker_features` estimator
//!   (`Estimates::marker_features`), in LSDS's column order and units
//!   (velocities converted at `pixels_per_m`).
//! - **Output.** Each finger's [`SlipSeverity`] in `Estimates::slip_severity`:
//!   - `velocity` = max(0, v), in the model's target unit (LSDS: cm/s);
//!   - `severity` = min(1, v / `full_severity_velocity`);
//!   - not written (invalid) until five frames have come, while the frame
//!     shows no contact, or when the network's output is not finite.
//! - **Real time.** The forward runs only when a new camera frame's features
//!   arrive, and allocates nothing (`LstmForward`, equal to burn's); between
//!   frames the last estimate is repeated with its frame's stamp.
//!
//! Parameters, with units and defaults: [`LstmSeverityParams`].

use gentlegrip_core::read_capped::{CONFIG_FILE_MAX_BYTES, WEIGHTS_FILE_MAX_BYTES};
use gentlegrip_core::{
    BuildContext, ContactEstimator, ErrorKind, Estimates, EstimatorParams, Lifecycle, ParamsError,
    Provision, Requirement, SlipSeverity, StageError, StartContext, TactileFrame, TickContext,
    Time,
};
use gentlegrip_datasets::lsds::LsdsRow;
use gentlegrip_slip_severity::forward::LstmForward;
use gentlegrip_slip_severity::train::{INPUTS, Kind, Trained, WINDOW, header_path, parse_header};
use std::path::Path;
use std::sync::Arc;

gentlegrip_core::params! {
    /// Parameters of [`LstmSeverity`] (`lstm_severity`).
    pub struct LstmSeverityParams {
        /// The trained LSTM's weights (`gentlegrip train lsds-severity`; its
        /// `.json` header beside it), relative to the pipeline file.
        pub weights: String = String::new() => text(""),
        /// Slip velocity that counts as full severity (1), same unit (our assumption).
        pub full_severity_velocity: f64 = 10.0 => float("target unit (LSDS: cm/s)", 1e-6, 1e4),
        /// Image pixels per metre of the sensor (GelSight Mini: 320 px over 18.6 mm).
        pub pixels_per_m: f64 = 17_204.3 => float("px/m", 1.0, 1e8),
    }
}

/// The estimator: parameters, the shared forward, and each finger's last frames.
#[derive(Debug, Clone)]
pub struct LstmSeverity {
    params: LstmSeverityParams,
    forward: LstmForward,
    fingers: Vec<History>,
}

/// One finger's last five feature rows.
#[derive(Debug, Clone, Default)]
struct History {
    rows: [[f64; INPUTS]; WINDOW],
    filled: usize,
    stamp: Option<Time>,
    last: SlipSeverity,
}

impl History {
    fn push(&mut self, row: [f64; INPUTS]) {
        self.rows.rotate_left(1);
        self.rows[WINDOW - 1] = row;
        self.filled = (self.filled + 1).min(WINDOW);
    }
}

/// No weights named.
const NO_WEIGHTS: &str =
    "`weights` names no file: train a model with `gentlegrip train lsds-severity`";

#[typetag::serde(name = "lstm_severity")]
impl EstimatorParams for LstmSeverityParams {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ContactEstimator>, ParamsError> {
        self.check_ranges()?;
        if self.weights.is_empty() {
            return Err(ParamsError::Invalid(NO_WEIGHTS.into()));
        }
        let header_written = header_path(Path::new(&self.weights));
        let header = ctx.load(
            &header_written.to_string_lossy(),
            CONFIG_FILE_MAX_BYTES,
            parse_header,
        )?;
        if header.kind != Kind::Lstm {
            return Err(ParamsError::Invalid(
                "the model is an MLP; the control loop runs the LSTM (train with --kind lstm)"
                    .into(),
            ));
        }
        let name = ctx.resolve(&self.weights)?.to_string();
        let forward: Arc<LstmForward> = ctx.load(
            &self.weights,
            WEIGHTS_FILE_MAX_BYTES,
            |bytes| match Trained::from_bytes(&header, bytes.to_vec(), &name) {
                Ok(Trained::Lstm(net, scaling)) => LstmForward::of(&net, &scaling)
                    .ok_or_else(|| "not the severity LSTM's shape".to_string()),
                Ok(Trained::Mlp(..)) => Err("the weights are an MLP's".into()),
                Err(e) => Err(e.to_string()),
            },
        )?;
        Ok(Box::new(LstmSeverity {
            params: self.clone(),
            forward: (*forward).clone(),
            fingers: Vec::new(),
        }))
    }
}

impl Lifecycle for LstmSeverity {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        self.fingers = vec![History::default(); ctx.sensor.fingers];
        Ok(())
    }

    fn reset(&mut self) {
        self.fingers.fill(History::default());
    }
}

impl ContactEstimator for LstmSeverity {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Estimate(Provision::MarkerFeatures)]
    }

    fn provides(&self) -> Vec<Provision> {
        vec![Provision::SlipSeverity]
    }

    fn process(
        &mut self,
        _ctx: &TickContext<'_>,
        _frame: &TactileFrame,
        estimates: &mut Estimates,
    ) -> Result<(), StageError> {
        if self.fingers.is_empty() {
            return Err(StageError::new(
                ErrorKind::NotStarted,
                "estimator not started",
            ));
        }
        let p = &self.params;
        for ((history, features), out) in self
            .fingers
            .iter_mut()
            .zip(&estimates.marker_features)
            .zip(estimates.slip_severity.iter_mut())
        {
            if features.valid && history.stamp != Some(features.stamp) {
                history.stamp = Some(features.stamp);
                history.push(LsdsRow::from_features(features, p.pixels_per_m).0);
                history.last = if features.contact_fraction <= 0.0 || history.filled < WINDOW {
                    SlipSeverity::default()
                } else {
                    let v = self.forward.predict(&history.rows);
                    if v.is_finite() {
                        let v = v.max(0.0);
                        SlipSeverity {
                            valid: true,
                            stamp: features.stamp,
                            velocity: v,
                            severity: (v / p.full_severity_velocity).min(1.0),
                        }
                    } else {
                        // Non-finite features: no estimate, rather than "no slip".
                        SlipSeverity::default()
                    }
                };
            }
            *out = history.last;
        }
        Ok(())
    }
}

gentlegrip_core::register_plugin!(LstmSeverityParams, kind: Estimator, name: "lstm_severity",
    paper: "slip-aware-handling-gelsight-vit (§2.3: LSTM slip severity from marker features)",
    equation: "v = max(0, LSTM₃ₓ₃₀(last 5 frames of the 13 LSDS features)); severity = min(1, v / v_full)",
    summary: "slip velocity and severity from GelSight marker features by paper 002's LSTM",
    params: LstmSeverityParams::PARAMS);
