//! Training and scoring of paper 002's slip severity (§2.3): the slip velocity from a window of marker
//! features, by an LSTM (3 layers × 30 hidden, window 5, dropout 0.2 between
//! layers, the last step's state through a linear layer) or an MLP (the
//! window flattened; 64 and 32 ReLU units, dropout 0.2: sizes ours, the
//! thesis gives none). Trained in burn on LSDS severity runs
//! (`slip_severity/v*.csv`), scored on another run: MAE, RMSE and R² after
//! the paper's 5-sample moving average of the predictions.
//!
//! - **Inputs.** The 13 slip-detection features as the severity files name
//!   them ([`gentlegrip_datasets::lsds::SEVERITY_INPUTS`]), standardised with
//!   the training runs' mean and deviation.
//! - **Target.** `ground_truth`, standardised the same way; its error is
//!   reported in its own unit (the authors report cm/s).
//! - **Windows.** Five consecutive rows ending at each row from the fifth on,
//!   within one run.
//! - **Settings (ours).** Adam, learning rate 1e-3, batch 16, 150 epochs,
//!   MSE loss.

use crate::SeverityError;
use burn::module::Module;
use burn::nn::{Dropout, DropoutConfig, Linear, LinearConfig, Lstm, LstmConfig, Relu};
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Tensor, TensorData};
use gentlegrip_burn::burn;
use gentlegrip_datasets::lsds::SeverityRun;
use serde::{Deserialize, Serialize};

/// Rows per window (the paper's 5).
pub const WINDOW: usize = 5;
/// Inputs per row.
pub const INPUTS: usize = 13;
/// The moving average applied to predictions before scoring (the paper's 5).
pub const SMOOTHING: usize = 5;

/// Which network.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// 3 × 30 LSTM.
    Lstm,
    /// 65 → 64 → 32 → 1 MLP.
    Mlp,
}

/// The 3-layer LSTM.
#[derive(Module, Debug)]
pub struct SeverityLstm {
    pub(crate) layers: Vec<Lstm>,
    dropout: Dropout,
    pub(crate) out: Linear,
}

/// The MLP.
#[derive(Module, Debug)]
pub struct SeverityMlp {
    l1: Linear,
    l2: Linear,
    l3: Linear,
    dropout: Dropout,
    relu: Relu,
}

impl SeverityLstm {
    /// A fresh network.
    pub fn new(device: &Device) -> Self {
        SeverityLstm {
            layers: vec![
                LstmConfig::new(INPUTS, 30, true).init(device),
                LstmConfig::new(30, 30, true).init(device),
                LstmConfig::new(30, 30, true).init(device),
            ],
            dropout: DropoutConfig::new(0.2).init(),
            out: LinearConfig::new(30, 1).init(device),
        }
    }

    /// Standardised windows [batch, 5, 13] → standardised velocity [batch, 1].
    pub fn forward(&self, x: Tensor<3>) -> Tensor<2> {
        let mut h = x;
        for (k, layer) in self.layers.iter().enumerate() {
            let (y, _) = layer.forward(h, None);
            h = if k + 1 < self.layers.len() {
                self.dropout.forward(y)
            } else {
                y
            };
        }
        let [b, l, w] = h.dims();
        self.out.forward(h.narrow(1, l - 1, 1).reshape([b, w]))
    }
}

impl SeverityMlp {
    /// A fresh network.
    pub fn new(device: &Device) -> Self {
        SeverityMlp {
            l1: LinearConfig::new(WINDOW * INPUTS, 64).init(device),
            l2: LinearConfig::new(64, 32).init(device),
            l3: LinearConfig::new(32, 1).init(device),
            dropout: DropoutConfig::new(0.2).init(),
            relu: Relu::new(),
        }
    }

    /// Standardised windows [batch, 5, 13] → standardised velocity [batch, 1].
    pub fn forward(&self, x: Tensor<3>) -> Tensor<2> {
        let [b, l, f] = x.dims();
        let x = x.reshape([b, l * f]);
        let x = self.dropout.forward(self.relu.forward(self.l1.forward(x)));
        let x = self.dropout.forward(self.relu.forward(self.l2.forward(x)));
        self.l3.forward(x)
    }
}

/// Training settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Which network.
    pub kind: Kind,
    /// Epochs (ours: 150).
    pub epochs: usize,
    /// Windows per batch (ours: 16).
    pub batch: usize,
    /// Adam's learning rate (ours: 1e-3).
    pub learning_rate: f64,
    /// Seed of the initial weights and the batches.
    pub seed: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            kind: Kind::Lstm,
            epochs: 150,
            batch: 16,
            learning_rate: 1e-3,
            seed: 0,
        }
    }
}

/// Standardisation of inputs and target, from the training runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scaling {
    /// Per-input mean.
    pub mean: Vec<f64>,
    /// Per-input standard deviation (1 where an input is constant).
    pub std: Vec<f64>,
    /// Target mean.
    pub target_mean: f64,
    /// Target standard deviation.
    pub target_std: f64,
}

/// Windows of one or more runs: inputs (standardised later) and targets.
pub struct Windows {
    /// Each window's rows, oldest first.
    pub x: Vec<[[f64; INPUTS]; WINDOW]>,
    /// Each window's target (its last row's).
    pub y: Vec<f64>,
}

/// The windows of `runs`: five consecutive rows ending at each row from the
/// fifth on, within one run.
pub fn windows(runs: &[SeverityRun]) -> Windows {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for run in runs {
        for end in WINDOW - 1..run.inputs.len() {
            let mut w = [[0.0; INPUTS]; WINDOW];
            w.copy_from_slice(&run.inputs[end + 1 - WINDOW..=end]);
            x.push(w);
            y.push(run.target[end]);
        }
    }
    Windows { x, y }
}

fn scaling(w: &Windows) -> Scaling {
    let n = (w.x.len() * WINDOW).max(1) as f64;
    let mut mean = vec![0.0; INPUTS];
    let mut sq = vec![0.0; INPUTS];
    for win in &w.x {
        for row in win {
            for (k, v) in row.iter().enumerate() {
                mean[k] += v / n;
                sq[k] += v * v / n;
            }
        }
    }
    let std = mean
        .iter()
        .zip(&sq)
        .map(|(m, s)| {
            let v = (s - m * m).max(0.0).sqrt();
            if v > 1e-12 { v } else { 1.0 }
        })
        .collect();
    let ny = w.y.len().max(1) as f64;
    let target_mean = w.y.iter().sum::<f64>() / ny;
    let var = w.y.iter().map(|v| (v - target_mean).powi(2)).sum::<f64>() / ny;
    Scaling {
        mean,
        std,
        target_mean,
        target_std: if var > 1e-24 { var.sqrt() } else { 1.0 },
    }
}

fn batch(w: &Windows, s: &Scaling, idx: &[usize], device: &Device) -> (Tensor<3>, Tensor<2>) {
    let mut v = Vec::with_capacity(idx.len() * WINDOW * INPUTS);
    for &i in idx {
        for row in &w.x[i] {
            for (k, x) in row.iter().enumerate() {
                v.push(((x - s.mean[k]) / s.std[k]) as f32);
            }
        }
    }
    let t: Vec<f32> = idx
        .iter()
        .map(|&i| ((w.y[i] - s.target_mean) / s.target_std) as f32)
        .collect();
    (
        Tensor::from_data(TensorData::new(v, [idx.len(), WINDOW, INPUTS]), device),
        Tensor::from_data(TensorData::new(t, [idx.len(), 1]), device),
    )
}

/// Scores after the moving average.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scores {
    /// Windows scored.
    pub windows: usize,
    /// Mean absolute error, the target's unit.
    pub mae: f64,
    /// Root mean square error.
    pub rmse: f64,
    /// Coefficient of determination.
    pub r2: f64,
}

/// MAE, RMSE and R² of `predicted` (smoothed by a trailing `SMOOTHING`-sample
/// mean) against `truth`.
pub fn scores(predicted: &[f64], truth: &[f64]) -> Scores {
    let smooth: Vec<f64> = (0..predicted.len())
        .map(|i| {
            let from = (i + 1).saturating_sub(SMOOTHING);
            predicted[from..=i].iter().sum::<f64>() / (i + 1 - from) as f64
        })
        .collect();
    let n = truth.len().max(1) as f64;
    let mae = smooth
        .iter()
        .zip(truth)
        .map(|(p, t)| (p - t).abs())
        .sum::<f64>()
        / n;
    let mse = smooth
        .iter()
        .zip(truth)
        .map(|(p, t)| (p - t).powi(2))
        .sum::<f64>()
        / n;
    let mean = truth.iter().sum::<f64>() / n;
    let var = truth.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / n;
    Scores {
        windows: truth.len(),
        mae,
        rmse: mse.sqrt(),
        r2: if var > 0.0 { 1.0 - mse / var } else { f64::NAN },
    }
}

/// A trained model with its scaling.
pub enum Trained {
    /// The LSTM (inference device).
    Lstm(Box<SeverityLstm>, Scaling),
    /// The MLP.
    Mlp(Box<SeverityMlp>, Scaling),
}

impl Trained {
    /// Predicted slip velocity for each window of `runs`, in the target's unit.
    pub fn predict(&self, runs: &[SeverityRun]) -> (Vec<f64>, Vec<f64>) {
        let w = windows(runs);
        let device = gentlegrip_burn::device();
        let scaling = match self {
            Trained::Lstm(_, s) | Trained::Mlp(_, s) => s,
        };
        let idx: Vec<usize> = (0..w.x.len()).collect();
        let mut out = Vec::with_capacity(idx.len());
        for chunk in idx.chunks(256) {
            let (x, _) = batch(&w, scaling, chunk, &device);
            let y = match self {
                Trained::Lstm(m, _) => m.forward(x),
                Trained::Mlp(m, _) => m.forward(x),
            };
            let v = y.to_data().try_to_vec::<f32>().unwrap_or_default();
            out.extend(
                v.iter()
                    .map(|p| f64::from(*p) * scaling.target_std + scaling.target_mean),
            );
        }
        (out, w.y)
    }
}

/// What the training loop reports: (epoch, epochs, mean loss).
pub type Progress<'a> = &'a dyn Fn(usize, usize, f64);

/// Train on `runs`.
pub fn train(
    runs: &[SeverityRun],
    settings: &Settings,
    progress: Progress<'_>,
) -> Result<Trained, SeverityError> {
    if settings.epochs == 0
        || settings.batch == 0
        || !(settings.learning_rate > 0.0 && settings.learning_rate.is_finite())
    {
        return Err(SeverityError::Settings);
    }
    let w = windows(runs);
    if w.x.len() < 2 {
        return Err(SeverityError::TooFewWindows { windows: w.x.len() });
    }
    let s = scaling(&w);
    let device = gentlegrip_burn::training_device();
    device.seed(settings.seed);
    macro_rules! fit {
        ($net:expr, $variant:ident) => {{
            let mut net = $net;
            let mut adam = AdamConfig::new().init();
            for epoch in 0..settings.epochs {
                let order = gentlegrip_burn::shuffled(w.x.len(), settings.seed ^ epoch as u64);
                let (mut sum, mut n) = (0.0f64, 0.0f64);
                for idx in order.chunks(settings.batch) {
                    let (x, t) = batch(&w, &s, idx, &device);
                    let loss = (net.forward(x) - t).powi_scalar(2).mean();
                    let value = loss
                        .clone()
                        .try_into_scalar::<f32>()
                        .map_or(f64::NAN, f64::from);
                    if !value.is_finite() {
                        return Err(SeverityError::NonFiniteLoss { epoch: epoch + 1 });
                    }
                    sum += value;
                    n += 1.0;
                    let grads = GradientsParams::from_grads(loss.backward(), &net);
                    net = adam.step(settings.learning_rate, net, grads);
                }
                progress(epoch + 1, settings.epochs, sum / n.max(1.0));
            }
            let net = net.valid();
            if let Some(tensor) = gentlegrip_burn::first_non_finite(&net) {
                return Err(SeverityError::NonFiniteWeights { tensor });
            }
            Trained::$variant(Box::new(net), s)
        }};
    }
    Ok(match settings.kind {
        Kind::Lstm => fit!(SeverityLstm::new(&device), Lstm),
        Kind::Mlp => fit!(SeverityMlp::new(&device), Mlp),
    })
}

/// What is saved beside the weights: the network kind and the scaling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// Which network.
    pub kind: Kind,
    /// The standardisation.
    pub scaling: Scaling,
}

/// The header file beside a weights file (`x.bpk` → `x.json`).
pub fn header_path(weights: &std::path::Path) -> std::path::PathBuf {
    weights.with_extension("json")
}

impl Trained {
    /// The kind and scaling.
    pub fn header(&self) -> Header {
        match self {
            Trained::Lstm(_, s) => Header {
                kind: Kind::Lstm,
                scaling: s.clone(),
            },
            Trained::Mlp(_, s) => Header {
                kind: Kind::Mlp,
                scaling: s.clone(),
            },
        }
    }

    /// Write the weights to `path` (burn's format) and the header beside it.
    pub fn save(&self, path: &std::path::Path) -> Result<(), crate::FileError> {
        match self {
            Trained::Lstm(m, _) => gentlegrip_burn::save((**m).clone(), path)?,
            Trained::Mlp(m, _) => gentlegrip_burn::save((**m).clone(), path)?,
        }
        let json =
            serde_json::to_string_pretty(&self.header()).map_err(|e| crate::FileError::Header {
                file: header_path(path).display().to_string(),
                why: e.to_string(),
            })?;
        std::fs::write(header_path(path), json).map_err(|e| crate::FileError::Header {
            file: header_path(path).display().to_string(),
            why: e.to_string(),
        })
    }

    /// Read a model [`Trained::save`] wrote.
    pub fn load(path: &std::path::Path) -> Result<Self, crate::FileError> {
        let hp = header_path(path);
        let header = gentlegrip_core::read_capped::read_bytes(
            &hp,
            gentlegrip_core::read_capped::CONFIG_FILE_MAX_BYTES,
        )
        .map_err(|e| crate::FileError::Header {
            file: hp.display().to_string(),
            why: e.to_string(),
        })?;
        let header = parse_header(&header).map_err(|why| crate::FileError::Header {
            file: hp.display().to_string(),
            why,
        })?;
        let device = gentlegrip_burn::device();
        Ok(match header.kind {
            Kind::Lstm => Trained::Lstm(
                Box::new(gentlegrip_burn::load(SeverityLstm::new(&device), path)?),
                header.scaling,
            ),
            Kind::Mlp => Trained::Mlp(
                Box::new(gentlegrip_burn::load(SeverityMlp::new(&device), path)?),
                header.scaling,
            ),
        })
    }

    /// A model from a header and the weights' bytes (`name` for messages):
    /// what a plugin loads through its build context.
    pub fn from_bytes(
        header: &Header,
        weights: Vec<u8>,
        name: &str,
    ) -> Result<Self, crate::FileError> {
        let device = gentlegrip_burn::device();
        Ok(match header.kind {
            Kind::Lstm => Trained::Lstm(
                Box::new(gentlegrip_burn::load_bytes(
                    SeverityLstm::new(&device),
                    weights,
                    name,
                )?),
                header.scaling.clone(),
            ),
            Kind::Mlp => Trained::Mlp(
                Box::new(gentlegrip_burn::load_bytes(
                    SeverityMlp::new(&device),
                    weights,
                    name,
                )?),
                header.scaling.clone(),
            ),
        })
    }
}

/// A header's JSON, checked: 13 finite means and positive deviations.
pub fn parse_header(bytes: &[u8]) -> Result<Header, String> {
    let header: Header = serde_json::from_slice(bytes).map_err(|e| e.to_string())?;
    let s = &header.scaling;
    if s.mean.len() != INPUTS
        || s.std.len() != INPUTS
        || !s.mean.iter().chain(&s.std).all(|v| v.is_finite())
        || !s.std.iter().all(|v| *v > 0.0)
        || !(s.target_std.is_finite() && s.target_std > 0.0 && s.target_mean.is_finite())
    {
        return Err(format!(
            "the scaling needs {INPUTS} finite means and positive deviations"
        ));
    }
    Ok(header)
}
