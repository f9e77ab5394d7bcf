//! Training of paper 004 §4.1.1: first the encoder–decoder alone on the
//! reconstruction loss (eq 2, no labels), then the slip and material heads on the
//! latents of the trained encoder (cross-entropy, the encoder frozen), both with
//! Adam. Deterministic for its seed (burn's initialisation is seeded through the
//! device's generator; the batches are shuffled by a seeded permutation).

use crate::forward::Inference;
use crate::model::{Architecture, DetectorNet, EVENTS, Heads, MATERIALS};
use burn::module::Module;
use burn::nn::loss::CrossEntropyLossConfig;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Int, Tensor, TensorData};
use gentlegrip_burn::burn;
use serde::Serialize;

/// Labelled windows of raw features.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Dataset {
    /// Samples per window.
    pub window: usize,
    /// Features per sample.
    pub features: usize,
    /// `len × window × features` raw values, window after window.
    pub values: Vec<f32>,
    /// Contact event per window (index into [`EVENTS`]).
    pub events: Vec<usize>,
    /// Material per window (index into [`MATERIALS`]).
    pub materials: Vec<usize>,
}

impl Dataset {
    /// An empty dataset of windows of `window × features`.
    pub fn new(window: usize, features: usize) -> Self {
        Dataset {
            window,
            features,
            ..Dataset::default()
        }
    }

    /// Windows held.
    pub fn len(&self) -> usize {
        self.events.len()
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.events.is_empty()
    }

    /// Append one window (`window × features` values).
    pub fn push(&mut self, values: &[f32], event: usize, material: usize) {
        self.values.extend_from_slice(values);
        self.events.push(event);
        self.materials.push(material);
    }

    /// Window `i`'s values.
    pub fn window_values(&self, i: usize) -> &[f32] {
        let n = self.window * self.features;
        &self.values[i * n..(i + 1) * n]
    }

    /// Per-feature mean and standard deviation over every sample (std floored at 1e-3).
    pub fn normalisation(&self) -> (Vec<f32>, Vec<f32>) {
        let f = self.features;
        let samples = (self.values.len() / f.max(1)).max(1) as f64;
        let mut mean = vec![0.0f64; f];
        let mut sq = vec![0.0f64; f];
        for chunk in self.values.chunks_exact(f) {
            for k in 0..f {
                mean[k] += f64::from(chunk[k]);
                sq[k] += f64::from(chunk[k]).powi(2);
            }
        }
        let mean: Vec<f64> = mean.iter().map(|m| m / samples).collect();
        let std = sq
            .iter()
            .zip(&mean)
            .map(|(s, m)| ((s / samples - m * m).max(0.0).sqrt().max(1e-3)) as f32)
            .collect();
        (mean.iter().map(|m| *m as f32).collect(), std)
    }
}

/// How to train.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainSettings {
    /// Epochs of the encoder–decoder (paper: 20).
    pub autoencoder_epochs: usize,
    /// Epochs of the heads (paper: 20).
    pub head_epochs: usize,
    /// Windows per batch (paper: 5).
    pub batch: usize,
    /// Adam learning rate (paper: 1e-5).
    pub learning_rate: f64,
    /// Seed of the shuffles and the initial weights.
    pub seed: u64,
}

/// Largest Adam learning rate accepted (past 1 a step overshoots any weight scale).
pub const MAX_LEARNING_RATE: f64 = 1.0;
/// Most windows per batch.
pub const MAX_BATCH: usize = 1024;
/// Most epochs per stage.
pub const MAX_EPOCHS: usize = 10_000;

impl TrainSettings {
    /// Check every setting against its range before any work: a NaN, infinite,
    /// zero or negative learning rate trains a network of NaN (or nothing) that
    /// would still be saved and run.
    pub fn validate(&self) -> Result<(), TrainError> {
        let lr = self.learning_rate;
        if !(lr.is_finite() && lr > 0.0 && lr <= MAX_LEARNING_RATE) {
            return Err(TrainError::Setting {
                key: "learning_rate",
                value: lr.to_string(),
                allowed: format!("a finite number in (0, {MAX_LEARNING_RATE}]"),
            });
        }
        if !(1..=MAX_BATCH).contains(&self.batch) {
            return Err(TrainError::Setting {
                key: "batch",
                value: self.batch.to_string(),
                allowed: format!("1..={MAX_BATCH} windows"),
            });
        }
        for (key, epochs) in [
            ("autoencoder_epochs", self.autoencoder_epochs),
            ("head_epochs", self.head_epochs),
        ] {
            if epochs > MAX_EPOCHS {
                return Err(TrainError::Setting {
                    key,
                    value: epochs.to_string(),
                    allowed: format!("0..={MAX_EPOCHS}"),
                });
            }
        }
        Ok(())
    }
}

/// Why training did not produce a network.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrainError {
    /// A setting is outside its range (checked before any work).
    #[error("training setting `{key}` = {value} is outside its range: {allowed}")]
    Setting {
        /// The setting.
        key: &'static str,
        /// The value given.
        value: String,
        /// The allowed range.
        allowed: String,
    },
    /// The architecture is out of bounds or does not fit the data.
    #[error("detector architecture: {0}")]
    Architecture(String),
    /// A training window holds a NaN or an infinity.
    #[error("training window {window} holds a NaN or infinite value")]
    NonFiniteData {
        /// 0-based window index.
        window: usize,
    },
    /// The loss became NaN or infinite: the weights are lost, so training stops
    /// rather than save them.
    #[error(
        "the {stage} loss became {loss} in epoch {epoch} (a learning rate too high, or non-finite data); training stopped"
    )]
    NonFiniteLoss {
        /// The stage: `encoder-decoder` or `heads`.
        stage: &'static str,
        /// 1-based epoch of the stage.
        epoch: usize,
        /// The loss of the batch that went non-finite.
        loss: f64,
    },
    /// A weight of the trained network is NaN or infinite (a last optimiser step
    /// that diverged leaves no loss to see it): training stops rather than save it.
    #[error(
        "the trained network's tensor `{tensor}` holds a NaN or infinite value; training stopped"
    )]
    NonFiniteWeights {
        /// The tensor's path in the network (`slip.l3.weight`).
        tensor: String,
    },
}

/// The network itself, or the error that stops training when a weight is not finite.
fn finite_weights(net: DetectorNet) -> Result<DetectorNet, TrainError> {
    match gentlegrip_burn::first_non_finite(&net) {
        Some(tensor) => Err(TrainError::NonFiniteWeights { tensor }),
        None => Ok(net),
    }
}

/// A batch's loss as a number, or the error that stops training when it is not finite.
fn finite_loss(loss: Tensor<1>, stage: &'static str, epoch: usize) -> Result<f64, TrainError> {
    let value = loss.try_into_scalar::<f32>().map_or(f64::NAN, f64::from);
    if value.is_finite() {
        Ok(value)
    } else {
        Err(TrainError::NonFiniteLoss {
            stage,
            epoch: epoch + 1,
            loss: value,
        })
    }
}

impl Default for TrainSettings {
    fn default() -> Self {
        TrainSettings {
            autoencoder_epochs: 20,
            head_epochs: 20,
            batch: 5,
            learning_rate: 1e-5,
            seed: 0,
        }
    }
}

/// Losses per epoch.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TrainReport {
    /// Mean reconstruction loss (eq 2, per value) per encoder–decoder epoch.
    pub reconstruction: Vec<f64>,
    /// Mean cross-entropy (slip + material) per head epoch.
    pub classification: Vec<f64>,
}

/// What the training loop reports as it goes: (stage, epoch, epochs, mean loss).
pub type Progress<'a> = &'a mut dyn FnMut(&str, usize, usize, f64);

fn batch_tensor(ds: &Dataset, arch: &Architecture, idx: &[usize], device: &Device) -> Tensor<3> {
    let (l, f) = (ds.window, ds.features);
    let mut v = Vec::with_capacity(idx.len() * l * f);
    for &i in idx {
        for (k, x) in ds.window_values(i).iter().enumerate() {
            let j = k % f;
            v.push((x - arch.feature_mean[j]) / arch.feature_std[j]);
        }
    }
    Tensor::from_data(TensorData::new(v, [idx.len(), l, f]), device)
}

fn labels(values: &[usize], idx: &[usize], device: &Device) -> Tensor<1, Int> {
    let v: Vec<i64> = idx.iter().map(|&i| values[i] as i64).collect();
    Tensor::from_data(TensorData::new(v, [idx.len()]), device)
}

/// Train a network for `arch` (its normalisation is set from `data`) and return it
/// on the inference device with the losses. The settings and the architecture's
/// sizes are checked before any work; a loss that turns NaN or infinite stops
/// training with [`TrainError::NonFiniteLoss`], and a trained weight that is NaN
/// or infinite with [`TrainError::NonFiniteWeights`].
pub fn train(
    arch: &mut Architecture,
    data: &Dataset,
    settings: &TrainSettings,
    progress: Progress<'_>,
) -> Result<(DetectorNet, TrainReport), TrainError> {
    settings.validate()?;
    if (data.window, data.features) != (arch.window, arch.features) {
        return Err(TrainError::Architecture(format!(
            "windows of {} × {} values for a network of {} × {}",
            data.window, data.features, arch.window, arch.features
        )));
    }
    if let Some(k) = data.values.iter().position(|v| !v.is_finite()) {
        return Err(TrainError::NonFiniteData {
            window: k / (data.window * data.features).max(1),
        });
    }
    let (mean, std) = data.normalisation();
    arch.feature_mean = mean;
    arch.feature_std = std;
    arch.validate().map_err(TrainError::Architecture)?;
    let device = gentlegrip_burn::training_device();
    device.seed(settings.seed);
    let mut net = DetectorNet::new(arch, &device);
    let mut report = TrainReport::default();
    let batch = settings.batch;

    let mut adam = AdamConfig::new().init();
    for epoch in 0..settings.autoencoder_epochs {
        let order = gentlegrip_burn::shuffled(data.len(), settings.seed ^ epoch as u64);
        let (mut sum, mut n) = (0.0f64, 0.0f64);
        for idx in order.chunks(batch) {
            let x = batch_tensor(data, arch, idx, &device);
            let h = net.encode(x.clone());
            let y = net.decode(h, data.window);
            let loss = (y - x).powi_scalar(2).mean();
            sum += finite_loss(loss.clone(), "encoder-decoder", epoch)?;
            n += 1.0;
            let grads = GradientsParams::from_grads(loss.backward(), &net);
            net = adam.step(settings.learning_rate, net, grads);
        }
        report.reconstruction.push(sum / n.max(1.0));
        progress(
            "encoder-decoder",
            epoch + 1,
            settings.autoencoder_epochs,
            sum / n.max(1.0),
        );
    }

    // The paper's second stage: the trained encoder computes every window's latent
    // once, and the heads learn on those (the encoder stays as it is).
    let autoencoder = net.valid();
    let plain = gentlegrip_burn::device();
    let hidden = arch.hidden;
    let mut latents = Vec::with_capacity(data.len() * hidden);
    let all: Vec<usize> = (0..data.len()).collect();
    for idx in all.chunks(256) {
        let x = batch_tensor(data, arch, idx, &plain);
        let h = autoencoder
            .encode(x)
            .to_data()
            .try_to_vec::<f32>()
            .unwrap_or_default();
        latents.extend_from_slice(&h);
    }
    let latent_batch = |idx: &[usize]| -> Tensor<2> {
        let mut v = Vec::with_capacity(idx.len() * hidden);
        for &i in idx {
            v.extend_from_slice(&latents[i * hidden..(i + 1) * hidden]);
        }
        Tensor::from_data(TensorData::new(v, [idx.len(), hidden]), &device)
    };
    let ce = CrossEntropyLossConfig::new().init(&device);
    let mut heads = Heads::new(arch, &device);
    let mut adam = AdamConfig::new().init();
    for epoch in 0..settings.head_epochs {
        let order = gentlegrip_burn::shuffled(data.len(), settings.seed ^ (1000 + epoch as u64));
        let (mut sum, mut n) = (0.0f64, 0.0f64);
        for idx in order.chunks(batch) {
            let h = latent_batch(idx);
            let loss = ce.forward(
                heads.slip.forward(h.clone()),
                labels(&data.events, idx, &device),
            ) + ce.forward(
                heads.material.forward(h),
                labels(&data.materials, idx, &device),
            );
            sum += finite_loss(loss.clone(), "heads", epoch)?;
            n += 1.0;
            let grads = GradientsParams::from_grads(loss.backward(), &heads);
            heads = adam.step(settings.learning_rate, heads, grads);
        }
        report.classification.push(sum / n.max(1.0));
        progress("heads", epoch + 1, settings.head_epochs, sum / n.max(1.0));
    }
    let heads = heads.valid();
    let net = DetectorNet {
        slip: heads.slip,
        material: heads.material,
        ..autoencoder
    };
    // Each loss is read before its step, so the last step's result is checked here.
    Ok((finite_weights(net)?, report))
}

/// Accuracy and confusion matrices (rows: truth, columns: prediction).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Evaluation {
    /// Windows scored.
    pub windows: usize,
    /// Contact-event accuracy.
    pub event_accuracy: f64,
    /// Material accuracy.
    pub material_accuracy: f64,
    /// Contact events, \[truth\]\[prediction\].
    pub event_confusion: [[usize; EVENTS.len()]; EVENTS.len()],
    /// Materials, \[truth\]\[prediction\].
    pub material_confusion: [[usize; MATERIALS.len()]; MATERIALS.len()],
}

fn argmax(v: &[f32]) -> usize {
    let mut best = 0;
    for (i, x) in v.iter().enumerate() {
        if *x > v[best] {
            best = i;
        }
    }
    best
}

/// Score `data` with the allocation-free inference (the detector's own forward).
pub fn evaluate(inference: &mut Inference, data: &Dataset) -> Evaluation {
    let mut e = Evaluation {
        windows: data.len(),
        ..Evaluation::default()
    };
    let f = data.features;
    for i in 0..data.len() {
        let w = data.window_values(i);
        let c = inference.classify(|t, out| out.copy_from_slice(&w[t * f..(t + 1) * f]));
        let (ev, mat) = (argmax(&c.events), argmax(&c.materials));
        e.event_confusion[data.events[i]][ev] += 1;
        e.material_confusion[data.materials[i]][mat] += 1;
    }
    let n = data.len().max(1) as f64;
    e.event_accuracy = (0..EVENTS.len())
        .map(|k| e.event_confusion[k][k])
        .sum::<usize>() as f64
        / n;
    e.material_accuracy = (0..MATERIALS.len())
        .map(|k| e.material_confusion[k][k])
        .sum::<usize>() as f64
        / n;
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::module::Param;

    /// Four windows of 4 samples × 2 features, two of each class.
    fn tiny() -> (Architecture, Dataset) {
        let mut arch = Architecture::new(2, 4, 1);
        arch.hidden = 4;
        arch.head_hidden = [4, 4];
        let mut data = Dataset::new(4, 2);
        for w in 0..4 {
            let values: Vec<f32> = (0..8).map(|i| (i * (w + 1)) as f32).collect();
            data.push(&values, w % 2, w % 2);
        }
        (arch, data)
    }

    #[test]
    fn bad_settings_are_refused_before_any_work() {
        let (mut arch, data) = tiny();
        for (lr, batch) in [
            (f64::NAN, 5),
            (f64::INFINITY, 5),
            (0.0, 5),
            (-1e-3, 5),
            (1e-3, 0),
        ] {
            let settings = TrainSettings {
                learning_rate: lr,
                batch,
                ..TrainSettings::default()
            };
            let mut epochs_run = 0;
            let e = train(&mut arch, &data, &settings, &mut |_, _, _, _| {
                epochs_run += 1
            })
            .err()
            .unwrap_or_else(|| panic!("lr {lr}, batch {batch} trained"));
            assert!(matches!(e, TrainError::Setting { .. }), "{e}");
            assert_eq!(epochs_run, 0, "lr {lr}: no epoch may run");
        }
        let e = TrainSettings {
            learning_rate: f64::NAN,
            ..TrainSettings::default()
        }
        .validate()
        .unwrap_err();
        assert!(
            e.to_string().contains("learning_rate") && e.to_string().contains("NaN"),
            "{e}"
        );
    }

    #[test]
    fn non_finite_data_and_losses_stop_training() {
        let (mut arch, mut data) = tiny();
        data.values[13] = f32::NAN;
        let settings = TrainSettings {
            autoencoder_epochs: 1,
            head_epochs: 1,
            ..TrainSettings::default()
        };
        let e = train(&mut arch, &data, &settings, &mut |_, _, _, _| {})
            .err()
            .unwrap_or_else(|| panic!("trained on a NaN"));
        assert_eq!(e, TrainError::NonFiniteData { window: 1 });
        // A loss that went NaN names its stage and 1-based epoch.
        let device = gentlegrip_burn::device();
        let nan = Tensor::<1>::from_data(TensorData::new(vec![f32::NAN], [1]), &device);
        let e = finite_loss(nan, "heads", 2).unwrap_err();
        assert!(
            matches!(
                e,
                TrainError::NonFiniteLoss {
                    stage: "heads",
                    epoch: 3,
                    ..
                }
            ),
            "{e}"
        );
        let one = Tensor::<1>::from_data(TensorData::new(vec![1.5f32], [1]), &device);
        assert_eq!(finite_loss(one, "heads", 0), Ok(1.5));
    }

    #[test]
    fn a_trained_network_with_a_nan_weight_is_refused_naming_the_tensor() {
        let (arch, _) = tiny();
        let device = gentlegrip_burn::device();
        let net = DetectorNet::new(&arch, &device);
        assert!(finite_weights(net.clone()).is_ok());
        let mut poisoned = net;
        let w = poisoned.slip.l3.weight.val();
        let mut values = w.to_data().try_to_vec::<f32>().unwrap();
        values[0] = f32::NAN;
        poisoned.slip.l3.weight = Param::from_tensor(Tensor::from_data(
            TensorData::new(values, w.shape()),
            &device,
        ));
        let e = finite_weights(poisoned).unwrap_err();
        assert_eq!(
            e,
            TrainError::NonFiniteWeights {
                tensor: "slip.l3.weight".into()
            }
        );
        assert!(e.to_string().contains("slip.l3.weight"), "{e}");
    }

    #[test]
    fn a_tiny_network_trains() {
        let (mut arch, data) = tiny();
        let settings = TrainSettings {
            autoencoder_epochs: 1,
            head_epochs: 1,
            batch: 2,
            learning_rate: 1e-3,
            seed: 1,
        };
        let (_, report) = train(&mut arch, &data, &settings, &mut |_, _, _, _| {}).unwrap();
        assert_eq!(report.reconstruction.len(), 1);
        assert!(report.classification[0].is_finite());
    }
}
