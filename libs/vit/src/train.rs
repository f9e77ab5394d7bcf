//! Training the ViT: cross-entropy on labelled frames, the authors' settings
//! as the defaults (Adam at 3e-5, the rate × 0.7 after every epoch, batches
//! of 32, random resized crops and horizontal flips; vit-pytorch's recipe,
//! which the authors' notebook follows). Adam's ε is burn's default (1e-5),
//! not PyTorch's 1e-8.

use crate::arch::VitArchitecture;
use crate::error::VitError;
use crate::image::random_resized_crop;
use crate::model::Vit;
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::activation::log_softmax;
use burn::tensor::{Tensor, TensorData};
use gentlegrip_burn::burn;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// One labelled frame, already at the model's size: `side × side` RGB,
/// row-major, 3 bytes a pixel ([`crate::image::resized_bytes`] makes it).
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// The image.
    pub rgb: Vec<u8>,
    /// Its class, `0..classes`.
    pub label: usize,
}

/// Training settings; defaults the authors'.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// Passes over the samples (the paper reports 10).
    pub epochs: usize,
    /// Samples per batch (32).
    pub batch: usize,
    /// Adam's initial learning rate (3e-5).
    pub learning_rate: f64,
    /// Factor on the rate after each epoch (0.7: PyTorch's `StepLR(1, 0.7)`).
    pub decay_per_epoch: f64,
    /// Random resized crops and horizontal flips (on).
    pub augment: bool,
    /// Seed of the initial weights, the batches and the augmentation.
    pub seed: u64,
    /// Where the training computes (the CPU; a GPU with the `wgpu` feature).
    /// The trained model comes back on the CPU either way.
    #[serde(default)]
    pub backend: gentlegrip_burn::Backend,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            epochs: 10,
            batch: 32,
            learning_rate: 3e-5,
            decay_per_epoch: 0.7,
            augment: true,
            seed: 0,
            backend: gentlegrip_burn::Backend::Cpu,
        }
    }
}

impl Settings {
    /// Why these settings cannot train, if they cannot.
    pub fn problem(&self) -> Option<String> {
        if self.epochs == 0 || self.batch == 0 {
            return Some("epochs and batch must be ≥ 1".into());
        }
        if !(self.learning_rate.is_finite() && self.learning_rate > 0.0) {
            return Some(format!("learning rate {} is not > 0", self.learning_rate));
        }
        if !(self.decay_per_epoch.is_finite()
            && self.decay_per_epoch > 0.0
            && self.decay_per_epoch <= 1.0)
        {
            return Some(format!(
                "decay per epoch {} is outside (0, 1]",
                self.decay_per_epoch
            ));
        }
        None
    }
}

/// What the loop reports after each batch: (batches done, batches in all,
/// mean loss of the epoch so far).
pub type BatchProgress<'a> = &'a dyn Fn(usize, usize, f64);

fn check(arch: &VitArchitecture, samples: &[Sample], s: &Settings) -> Result<(), VitError> {
    if let Some(why) = arch.problem() {
        return Err(VitError::Architecture(why));
    }
    if let Some(why) = s.problem() {
        return Err(VitError::Training(why));
    }
    if arch.channels != 3 {
        return Err(VitError::Training(format!(
            "training takes RGB frames; the architecture has {} channels",
            arch.channels
        )));
    }
    if samples.is_empty() {
        return Err(VitError::Training("no sample".into()));
    }
    let bytes = arch.image_size * arch.image_size * 3;
    for (i, q) in samples.iter().enumerate() {
        if q.rgb.len() != bytes {
            return Err(VitError::Training(format!(
                "sample {i}: {} bytes, a {side} × {side} RGB image has {bytes}",
                q.rgb.len(),
                side = arch.image_size
            )));
        }
        if q.label >= arch.classes {
            return Err(VitError::Training(format!(
                "sample {i}: label {} of a {}-class model",
                q.label, arch.classes
            )));
        }
    }
    Ok(())
}

/// The batch's images [b, 3, side, side] (augmented or plain) and its one-hot labels.
fn batch_tensors(
    arch: &VitArchitecture,
    batch: &[&Sample],
    augment: Option<&mut rand_chacha::ChaCha8Rng>,
    device: &burn::tensor::Device,
) -> Result<(Tensor<4>, Tensor<2>), VitError> {
    let side = arch.image_size;
    let n = 3 * side * side;
    let mut images = vec![0.0f32; batch.len() * n];
    let mut onehot = vec![0.0f32; batch.len() * arch.classes];
    match augment {
        Some(rng) => {
            for (k, q) in batch.iter().enumerate() {
                let flip = rng.random_bool(0.5);
                random_resized_crop(&q.rgb, side, flip, rng, &mut images[k * n..(k + 1) * n])?;
            }
        }
        None => {
            for (k, q) in batch.iter().enumerate() {
                crate::image::bytes_to_channel_major(&q.rgb, &mut images[k * n..(k + 1) * n]);
            }
        }
    }
    for (k, q) in batch.iter().enumerate() {
        onehot[k * arch.classes + q.label] = 1.0;
    }
    let b = batch.len();
    Ok((
        Tensor::<4>::from_data(TensorData::new(images, [b, 3, side, side]), device),
        Tensor::<2>::from_data(TensorData::new(onehot, [b, arch.classes]), device),
    ))
}

/// Mean cross-entropy of logits against one-hot labels.
fn cross_entropy(logits: Tensor<2>, onehot: Tensor<2>) -> Tensor<1> {
    let b = logits.dims()[0];
    (log_softmax(logits, 1) * onehot)
        .sum()
        .mul_scalar(-1.0 / b.max(1) as f32)
}

/// Train a ViT of `arch` on `samples`, reporting each batch to `progress`.
pub fn train(
    arch: &VitArchitecture,
    samples: &[Sample],
    settings: &Settings,
    progress: BatchProgress<'_>,
) -> Result<Vit, VitError> {
    check(arch, samples, settings)?;
    let device = gentlegrip_burn::training_device_on(settings.backend)
        .map_err(|e| VitError::Training(e.to_string()))?;
    device.seed(settings.seed);
    let mut vit = Vit::new(arch, &device)?;
    let mut adam = AdamConfig::new().init();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(settings.seed ^ 0x5EED_A06E);
    let per_epoch = samples.len().div_ceil(settings.batch);
    let total = per_epoch * settings.epochs;
    let mut rate = settings.learning_rate;
    let mut done = 0usize;
    for epoch in 0..settings.epochs {
        let order = gentlegrip_burn::shuffled(samples.len(), settings.seed ^ epoch as u64);
        let (mut sum, mut n) = (0.0f64, 0.0f64);
        for idx in order.chunks(settings.batch) {
            let batch: Vec<&Sample> = idx.iter().map(|&i| &samples[i]).collect();
            let (images, onehot) =
                batch_tensors(arch, &batch, settings.augment.then_some(&mut rng), &device)?;
            let loss = cross_entropy(vit.forward(images), onehot);
            let value = loss
                .clone()
                .try_into_scalar::<f32>()
                .map_or(f64::NAN, f64::from);
            if !value.is_finite() {
                return Err(VitError::Training(format!(
                    "the loss became non-finite in epoch {}",
                    epoch + 1
                )));
            }
            sum += value;
            n += 1.0;
            let grads = GradientsParams::from_grads(loss.backward(), &vit);
            vit = adam.step(rate, vit, grads);
            done += 1;
            progress(done, total, sum / n);
        }
        rate *= settings.decay_per_epoch;
    }
    // Back to the CPU: the scoring, the saving and the plain forward all
    // read it there.
    let vit = vit.valid().to_device(&gentlegrip_burn::device());
    if let Some(tensor) = gentlegrip_burn::first_non_finite(&vit) {
        return Err(VitError::Training(format!(
            "training left a non-finite weight in {tensor}"
        )));
    }
    Ok(vit)
}

/// Mean cross-entropy of `vit` (inference device) over `samples`, unaugmented.
pub fn loss(vit: &Vit, arch: &VitArchitecture, samples: &[Sample]) -> Result<f64, VitError> {
    let s = Settings::default();
    check(arch, samples, &s)?;
    let device = gentlegrip_burn::device();
    let (mut sum, mut n) = (0.0, 0.0);
    for chunk in samples.chunks(s.batch) {
        let batch: Vec<&Sample> = chunk.iter().collect();
        let (images, onehot) = batch_tensors(arch, &batch, None, &device)?;
        let l = cross_entropy(vit.forward(images), onehot);
        sum += l.try_into_scalar::<f32>().map_or(f64::NAN, f64::from) * chunk.len() as f64;
        n += chunk.len() as f64;
    }
    Ok(sum / n)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> VitArchitecture {
        VitArchitecture {
            image_size: 16,
            patch_size: 8,
            channels: 3,
            dim: 16,
            depth: 1,
            heads: 2,
            dim_head: 8,
            mlp_dim: 16,
            classes: 2,
            dropout: 0.0,
        }
    }

    /// Class 0: a bright left half; class 1: a bright right half.
    fn samples(n: usize) -> Vec<Sample> {
        (0..n)
            .map(|k| {
                let label = k % 2;
                let rgb = (0..16 * 16)
                    .flat_map(|i| {
                        let left = i % 16 < 8;
                        let v = if left == (label == 0) { 220 } else { 30 };
                        [v, v, ((k * 7) % 40) as u8]
                    })
                    .collect();
                Sample { rgb, label }
            })
            .collect()
    }

    fn settings(backend: gentlegrip_burn::Backend) -> Settings {
        Settings {
            epochs: 30,
            batch: 8,
            learning_rate: 3e-3,
            decay_per_epoch: 1.0,
            augment: false,
            seed: 1,
            backend,
        }
    }

    /// Train the tiny network on `backend`; the loss (on the CPU, where the
    /// trained model comes back) falls by more than half.
    fn training_lowers_the_loss_on(backend: gentlegrip_burn::Backend) {
        let (arch, data) = (tiny(), samples(16));
        let untrained = Vit::new(&arch, &gentlegrip_burn::device()).unwrap();
        let before = loss(&untrained, &arch, &data).unwrap();
        let vit = train(&arch, &data, &settings(backend), &|_, _, _| {}).unwrap();
        let after = loss(&vit, &arch, &data).unwrap();
        assert!(after < 0.5 * before, "{backend:?}: loss {before} → {after}");
        // And the allocation-free forward reads the model it came back as.
        let mut fwd = crate::VitForward::of(&vit);
        let mut logits = [0.0f32; 2];
        let mut chw = vec![0.0f32; data[0].rgb.len()];
        crate::image::bytes_to_channel_major(&data[0].rgb, &mut chw);
        fwd.forward(&chw, &mut logits).unwrap();
        assert!(logits[0] > logits[1], "sample 0 is class 0: {logits:?}");
    }

    #[test]
    fn training_lowers_the_loss_and_bad_data_is_named() {
        training_lowers_the_loss_on(gentlegrip_burn::Backend::Cpu);
        let (arch, data) = (tiny(), samples(16));
        let s = settings(gentlegrip_burn::Backend::Cpu);

        let mut bad = data.clone();
        bad[3].label = 2;
        let e = train(&arch, &bad, &s, &|_, _, _| {}).unwrap_err();
        assert!(e.to_string().contains("sample 3"), "{e}");
        bad[3] = Sample {
            rgb: vec![0; 5],
            label: 0,
        };
        assert!(train(&arch, &bad, &s, &|_, _, _| {}).is_err());
        let none = Settings { epochs: 0, ..s };
        assert!(matches!(
            train(&arch, &data, &none, &|_, _, _| {}),
            Err(VitError::Training(_))
        ));
    }

    #[cfg(not(feature = "wgpu"))]
    #[test]
    fn the_gpu_backend_without_its_feature_is_a_named_error() {
        let (arch, data) = (tiny(), samples(16));
        let s = settings(gentlegrip_burn::Backend::Gpu);
        let e = train(&arch, &data, &s, &|_, _, _| {}).unwrap_err();
        assert!(e.to_string().contains("`wgpu` feature"), "{e}");
    }

    /// With the `wgpu` feature: the same training on the GPU (on a machine
    /// without one, wgpu's software Vulkan, Mesa's lavapipe, serves; with
    /// neither, the test says so and passes).
    #[cfg(feature = "wgpu")]
    #[test]
    fn training_on_the_gpu_lowers_the_loss() {
        match gentlegrip_burn::training_device_on(gentlegrip_burn::Backend::Gpu) {
            Err(e) => eprintln!("skipped: {e}"),
            Ok(_) => training_lowers_the_loss_on(gentlegrip_burn::Backend::Gpu),
        }
    }
}
