//! Training ψ on simulated grasps with the hybrid contrastive-regression loss.
//!
//! At every `score_every`-th step of each sequence (and its last), with h the
//! cell's state and z the sequence's standardised log-properties:
//! - **contrastive**: the cross-entropy of picking the sequence's own θ among
//!   the batch's by the scores s(h, θⱼ) (InfoNCE);
//! - **regression**: the mean squared error of the regression head against z.
//!
//! Loss = mean over scored steps of contrastive + `regression_weight` ·
//! regression. Adam; images are encoded once per batch and held between
//! camera frames (a causal hold: an embedding stays until the next frame).

use crate::arch::{Architecture, PROPERTIES};
use crate::error::PsiError;
use crate::model::{LOAD_SCALE_N, Psi};
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::activation::log_softmax;
use burn::tensor::{Device, Tensor, TensorData};
use gentlegrip_burn::burn;
use serde::{Deserialize, Serialize};

/// Added to τ before its logarithm, Pa: τ may be 0 (no adhesion).
pub const TAU_OFFSET_PA: f64 = 10.0;

/// One simulated grasp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sequence {
    /// Seconds each step spans (the cell's step, 20 ms by default).
    pub dt_s: Vec<f32>,
    /// Each step's load per jaw, N, step-major (steps × jaws).
    pub loads_n: Vec<f32>,
    /// The steps at which a new image arrives, ascending.
    pub image_steps: Vec<usize>,
    /// Encoder inputs, image-major then jaw then pixel.
    pub images: Vec<f32>,
    /// The true θ = (E Pa, m kg, μ, τ Pa).
    pub theta: [f64; PROPERTIES],
}

/// θ ↔ standardised log-properties z, from the training set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scaling {
    /// Mean of ln(θ + offset) per property.
    pub mean: [f64; PROPERTIES],
    /// Standard deviation of ln(θ + offset) per property (1 where constant).
    pub sd: [f64; PROPERTIES],
}

fn offset(k: usize) -> f64 {
    if k == 3 { TAU_OFFSET_PA } else { 0.0 }
}

impl Scaling {
    /// From the properties of the training sequences.
    pub fn fit(thetas: &[[f64; PROPERTIES]]) -> Self {
        let n = thetas.len().max(1) as f64;
        let mut mean = [0.0; PROPERTIES];
        let mut sq = [0.0; PROPERTIES];
        for t in thetas {
            for k in 0..PROPERTIES {
                let v = (t[k] + offset(k)).ln();
                mean[k] += v / n;
                sq[k] += v * v / n;
            }
        }
        let sd = std::array::from_fn(|k| {
            let v = (sq[k] - mean[k] * mean[k]).max(0.0).sqrt();
            if v > 1e-9 { v } else { 1.0 }
        });
        Scaling { mean, sd }
    }

    /// z of θ.
    pub fn standardise(&self, theta: &[f64; PROPERTIES]) -> [f32; PROPERTIES] {
        std::array::from_fn(|k| (((theta[k] + offset(k)).ln() - self.mean[k]) / self.sd[k]) as f32)
    }

    /// θ of z.
    pub fn properties(&self, z: &[f32; PROPERTIES]) -> [f64; PROPERTIES] {
        std::array::from_fn(|k| {
            ((f64::from(z[k]) * self.sd[k] + self.mean[k]).exp() - offset(k)).max(0.0)
        })
    }

    /// Finite means, positive deviations.
    pub fn is_valid(&self) -> bool {
        self.mean.iter().all(|v| v.is_finite()) && self.sd.iter().all(|v| v.is_finite() && *v > 0.0)
    }
}

/// Training settings (all ours).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Passes over the sequences.
    pub epochs: usize,
    /// Sequences per batch (the contrastive loss compares within a batch).
    pub batch: usize,
    /// Adam's learning rate.
    pub learning_rate: f64,
    /// Score every this many steps (and the last).
    pub score_every: usize,
    /// Weight of the regression loss against the contrastive one.
    pub regression_weight: f64,
    /// Seed of the initial weights and the batches.
    pub seed: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            epochs: 30,
            batch: 16,
            learning_rate: 2e-3,
            score_every: 25,
            regression_weight: 1.0,
            seed: 0,
        }
    }
}

/// A trained ψ with its sizes and scaling (inference device).
#[derive(Debug, Clone)]
pub struct Trained {
    /// The network.
    pub psi: Psi,
    /// Its sizes.
    pub architecture: Architecture,
    /// θ's standardisation.
    pub scaling: Scaling,
}

/// What the training loop reports: (epoch, epochs, mean loss).
pub type Progress<'a> = &'a dyn Fn(usize, usize, f64);

fn check(arch: &Architecture, sequences: &[Sequence], s: &Settings) -> Result<(), PsiError> {
    if let Some(why) = arch.problem() {
        return Err(PsiError::Architecture(why));
    }
    if s.epochs == 0 || s.batch == 0 || s.score_every == 0 {
        return Err(PsiError::Settings(
            "epochs, batch and score_every must be ≥ 1".into(),
        ));
    }
    let rate_ok = s.learning_rate.is_finite() && s.learning_rate > 0.0;
    let weight_ok = s.regression_weight.is_finite() && s.regression_weight >= 0.0;
    if !(rate_ok && weight_ok) {
        return Err(PsiError::Settings(
            "the learning rate must be > 0 and the regression weight ≥ 0".into(),
        ));
    }
    let Some(first) = sequences.first() else {
        return Err(PsiError::Data("no sequence".into()));
    };
    let steps = first.dt_s.len();
    for (i, q) in sequences.iter().enumerate() {
        let problem = if q.dt_s.len() != steps || steps == 0 {
            Some(format!("{} steps, the first has {steps}", q.dt_s.len()))
        } else if q.loads_n.len() != steps * arch.jaws {
            Some(format!(
                "{} loads for {steps} steps and {} jaws",
                q.loads_n.len(),
                arch.jaws
            ))
        } else if q.image_steps != first.image_steps {
            Some("another image schedule than the first's".into())
        } else if !q.image_steps.windows(2).all(|w| w[0] < w[1])
            || q.image_steps.last().is_some_and(|&s| s >= steps)
        {
            Some("image steps not increasing or past the last step".into())
        } else if q.images.len() != q.image_steps.len() * arch.jaws * arch.image_pixels() {
            Some(format!(
                "{} image values for {} images",
                q.images.len(),
                q.image_steps.len()
            ))
        } else if !q.theta.iter().all(|v| v.is_finite() && *v >= 0.0) {
            Some(format!("properties {:?} not finite and ≥ 0", q.theta))
        } else if !q
            .dt_s
            .iter()
            .chain(&q.loads_n)
            .chain(&q.images)
            .all(|v| v.is_finite())
            || !q.dt_s.iter().all(|&d| d > 0.0)
        {
            Some("a non-finite value or a time step ≤ 0".into())
        } else {
            None
        };
        if let Some(why) = problem {
            return Err(PsiError::Data(format!("sequence {i}: {why}")));
        }
    }
    Ok(())
}

/// The scored steps of a sequence of `steps` steps.
fn scored(steps: usize, every: usize) -> impl Fn(usize) -> bool {
    move |t| (t + 1) % every == 0 || t + 1 == steps
}

/// Run ψ over a batch and return (loss, number of scored steps).
fn batch_loss(
    psi: &Psi,
    arch: &Architecture,
    scaling: &Scaling,
    batch: &[&Sequence],
    s: &Settings,
    device: &Device,
) -> Tensor<1> {
    let (b, j) = (batch.len(), arch.jaws);
    let steps = batch[0].dt_s.len();
    let frames = batch[0].image_steps.len();
    let cat = |f: &dyn Fn(&Sequence) -> &[f32]| -> Vec<f32> {
        batch.iter().flat_map(|q| f(q).iter().copied()).collect()
    };
    let dt = Tensor::<3>::from_data(TensorData::new(cat(&|q| &q.dt_s), [b, steps, 1]), device);
    let loads =
        Tensor::<3>::from_data(TensorData::new(cat(&|q| &q.loads_n), [b, steps, j]), device)
            .mul_scalar(1.0 / LOAD_SCALE_N);
    let embeddings = (frames > 0).then(|| {
        let images = Tensor::<4>::from_data(
            TensorData::new(
                cat(&|q| &q.images),
                [b * frames * j, 1, arch.image_height, arch.image_width],
            ),
            device,
        );
        psi.encoder
            .forward(images)
            .reshape([b, frames, j * arch.embedding])
    });
    let z: Vec<f32> = batch
        .iter()
        .flat_map(|q| scaling.standardise(&q.theta))
        .collect();
    let z = Tensor::<2>::from_data(TensorData::new(z, [b, PROPERTIES]), device);
    let mut eye = vec![0.0f32; b * b];
    (0..b).for_each(|i| eye[i * b + i] = 1.0);
    let eye = Tensor::<2>::from_data(TensorData::new(eye, [b, b]), device);
    let zero_embedding = Tensor::<2>::zeros([b, j * arch.embedding], device);
    let mut h = Tensor::<2>::zeros([b, arch.units], device);
    let mut frame = 0usize;
    let mut current = zero_embedding;
    let mut total = Tensor::<1>::zeros([1], device);
    let mut count = 0usize;
    let scored = scored(steps, s.score_every);
    for t in 0..steps {
        if frame < frames && batch[0].image_steps[frame] == t {
            if let Some(e) = &embeddings {
                current = e
                    .clone()
                    .narrow(1, frame, 1)
                    .reshape([b, j * arch.embedding]);
            }
            frame += 1;
        }
        let load = loads.clone().narrow(1, t, 1).reshape([b, j]);
        let x = Tensor::cat(vec![current.clone(), load], 1);
        h = psi
            .cell
            .forward(x, h, dt.clone().narrow(1, t, 1).reshape([b, 1]));
        if scored(t) {
            let regression = (psi.regress(h.clone()) - z.clone()).powi_scalar(2).mean();
            let picked = log_softmax(psi.scores(h.clone(), z.clone()), 1) * eye.clone();
            let contrastive = picked.sum().mul_scalar(-1.0 / b as f32);
            total = total + contrastive + regression.mul_scalar(s.regression_weight as f32);
            count += 1;
        }
    }
    total.mul_scalar(1.0 / count.max(1) as f32)
}

/// Train ψ of `arch` on `sequences`.
pub fn train(
    arch: &Architecture,
    sequences: &[Sequence],
    settings: &Settings,
    progress: Progress<'_>,
) -> Result<Trained, PsiError> {
    check(arch, sequences, settings)?;
    let scaling = Scaling::fit(&sequences.iter().map(|q| q.theta).collect::<Vec<_>>());
    let device = gentlegrip_burn::training_device();
    device.seed(settings.seed);
    let mut psi = Psi::new(arch, &device);
    let mut adam = AdamConfig::new().init();
    for epoch in 0..settings.epochs {
        let order = gentlegrip_burn::shuffled(sequences.len(), settings.seed ^ epoch as u64);
        let (mut sum, mut n) = (0.0f64, 0.0f64);
        for idx in order.chunks(settings.batch) {
            let batch: Vec<&Sequence> = idx.iter().map(|&i| &sequences[i]).collect();
            let loss = batch_loss(&psi, arch, &scaling, &batch, settings, &device);
            let value = loss
                .clone()
                .try_into_scalar::<f32>()
                .map_or(f64::NAN, f64::from);
            if !value.is_finite() {
                return Err(PsiError::NonFiniteLoss { epoch: epoch + 1 });
            }
            sum += value;
            n += 1.0;
            let grads = GradientsParams::from_grads(loss.backward(), &psi);
            psi = adam.step(settings.learning_rate, psi, grads);
        }
        progress(epoch + 1, settings.epochs, sum / n.max(1.0));
    }
    let psi = psi.valid();
    if let Some(tensor) = gentlegrip_burn::first_non_finite(&psi) {
        return Err(PsiError::Data(format!(
            "training left a non-finite weight in {tensor}"
        )));
    }
    Ok(Trained {
        psi,
        architecture: *arch,
        scaling,
    })
}

/// The mean loss of `trained` over `sequences` (inference device).
pub fn loss(
    trained: &Trained,
    sequences: &[Sequence],
    settings: &Settings,
) -> Result<f64, PsiError> {
    check(&trained.architecture, sequences, settings)?;
    let device = gentlegrip_burn::device();
    let mut sum = 0.0;
    let mut n = 0.0;
    for chunk in sequences.chunks(settings.batch) {
        let batch: Vec<&Sequence> = chunk.iter().collect();
        let l = batch_loss(
            &trained.psi,
            &trained.architecture,
            &trained.scaling,
            &batch,
            settings,
            &device,
        );
        sum += l.try_into_scalar::<f32>().map_or(f64::NAN, f64::from);
        n += 1.0;
    }
    Ok(sum / n)
}
