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
/// on the inference device with the losses.
pub fn train(
    arch: &mut Architecture,
    data: &Dataset,
    settings: &TrainSettings,
    progress: Progress<'_>,
) -> (DetectorNet, TrainReport) {
    let (mean, std) = data.normalisation();
    arch.feature_mean = mean;
    arch.feature_std = std;
    let device = gentlegrip_burn::training_device();
    device.seed(settings.seed);
    let mut net = DetectorNet::new(arch, &device);
    let mut report = TrainReport::default();
    let batch = settings.batch.max(1);

    let mut adam = AdamConfig::new().init();
    for epoch in 0..settings.autoencoder_epochs {
        let order = gentlegrip_burn::shuffled(data.len(), settings.seed ^ epoch as u64);
        let (mut sum, mut n) = (0.0f64, 0.0f64);
        for idx in order.chunks(batch) {
            let x = batch_tensor(data, arch, idx, &device);
            let h = net.encode(x.clone());
            let y = net.decode(h, data.window);
            let loss = (y - x).powi_scalar(2).mean();
            sum += f64::from(loss.clone().into_scalar::<f32>());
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
            sum += f64::from(loss.clone().into_scalar::<f32>());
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
    (net, report)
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
    /// Contact events, [truth][prediction].
    pub event_confusion: [[usize; EVENTS.len()]; EVENTS.len()],
    /// Materials, [truth][prediction].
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
