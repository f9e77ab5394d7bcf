//! The network of paper 004 §3.1 in burn: an LSTM encoder whose last hidden state
//! is the latent h, an LSTM decoder that rebuilds the sequence from h (eq 2), and
//! two heads of three fully connected layers (ReLU, ReLU, softmax) for the contact
//! event (eq 3) and the material (eq 4).
//!
//! Deviation, stated: eq 1 has peephole terms (W_c c); burn's LSTM, like PyTorch's,
//! has none, so the cell state reaches the gates only through h.

use burn::module::Module;
use burn::nn::{Linear, LinearConfig, Lstm, LstmConfig, Relu};
use burn::tensor::{Device, Tensor};
use gentlegrip_burn::burn;
use serde::{Deserialize, Serialize};

/// Contact events (eq 3), in the slip head's output order.
pub const EVENTS: [&str; 3] = ["non-contact", "contact", "slip"];
/// Materials (eq 4), in the material head's output order.
pub const MATERIALS: [&str; 4] = ["paper", "foam", "plastic", "metal"];

/// The architecture and the input it expects; saved beside the weights.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Architecture {
    /// Features per sample (BioTac: 23 = Pdc, Pac, Tdc, Tac, E1…E19).
    pub features: usize,
    /// Window length l, samples.
    pub window: usize,
    /// Sensor samples per window step (1 / f: 2 → 50 Hz from a 100 Hz BioTac).
    pub stride: usize,
    /// Latent size |h| (ours: 32).
    pub hidden: usize,
    /// Widths of the heads' first two layers (ours: 32, 16).
    pub head_hidden: [usize; 2],
    /// Per-feature mean of the training data, subtracted before the network.
    pub feature_mean: Vec<f32>,
    /// Per-feature standard deviation of the training data, divided by.
    pub feature_std: Vec<f32>,
}

impl Architecture {
    /// An architecture with unit normalisation (set it from the training data).
    pub fn new(features: usize, window: usize, stride: usize) -> Self {
        Architecture {
            features,
            window,
            stride,
            hidden: 32,
            head_hidden: [32, 16],
            feature_mean: vec![0.0; features],
            feature_std: vec![1.0; features],
        }
    }

    /// Whether the sizes are usable.
    pub fn is_valid(&self) -> bool {
        self.features > 0
            && self.window > 0
            && self.stride > 0
            && self.hidden > 0
            && self.head_hidden.iter().all(|&h| h > 0)
            && self.feature_mean.len() == self.features
            && self.feature_std.len() == self.features
            && self.feature_std.iter().all(|s| s.is_finite() && *s > 0.0)
            && self.feature_mean.iter().all(|m| m.is_finite())
    }
}

/// Three fully connected layers: ReLU, ReLU, then logits (softmax in the loss).
#[derive(Module, Debug)]
pub struct Head {
    /// First layer.
    pub l1: Linear,
    /// Second layer.
    pub l2: Linear,
    /// Output layer (logits).
    pub l3: Linear,
    relu: Relu,
}

impl Head {
    fn new(input: usize, hidden: [usize; 2], classes: usize, device: &Device) -> Self {
        Head {
            l1: LinearConfig::new(input, hidden[0]).init(device),
            l2: LinearConfig::new(hidden[0], hidden[1]).init(device),
            l3: LinearConfig::new(hidden[1], classes).init(device),
            relu: Relu::new(),
        }
    }

    /// Logits of `h` ([batch, |h|] → [batch, classes]).
    pub fn forward(&self, h: Tensor<2>) -> Tensor<2> {
        let x = self.relu.forward(self.l1.forward(h));
        let x = self.relu.forward(self.l2.forward(x));
        self.l3.forward(x)
    }
}

/// The two classifier heads alone: trained on latents once the encoder is fixed.
#[derive(Module, Debug)]
pub struct Heads {
    /// Slip classifier f^s.
    pub slip: Head,
    /// Material classifier f^m.
    pub material: Head,
}

impl Heads {
    /// Fresh heads for `arch`.
    pub fn new(arch: &Architecture, device: &Device) -> Self {
        Heads {
            slip: Head::new(arch.hidden, arch.head_hidden, EVENTS.len(), device),
            material: Head::new(arch.hidden, arch.head_hidden, MATERIALS.len(), device),
        }
    }
}

/// The detection network.
#[derive(Module, Debug)]
pub struct DetectorNet {
    /// Encoder E.
    pub encoder: Lstm,
    /// Decoder D.
    pub decoder: Lstm,
    /// Decoder output to features.
    pub reconstruct: Linear,
    /// Slip classifier f^s.
    pub slip: Head,
    /// Material classifier f^m.
    pub material: Head,
}

impl DetectorNet {
    /// A freshly initialised network for `arch`.
    pub fn new(arch: &Architecture, device: &Device) -> Self {
        DetectorNet {
            encoder: LstmConfig::new(arch.features, arch.hidden, true).init(device),
            decoder: LstmConfig::new(arch.hidden, arch.hidden, true).init(device),
            reconstruct: LinearConfig::new(arch.hidden, arch.features).init(device),
            slip: Head::new(arch.hidden, arch.head_hidden, EVENTS.len(), device),
            material: Head::new(arch.hidden, arch.head_hidden, MATERIALS.len(), device),
        }
    }

    /// Latent h of normalised windows ([batch, l, features] → [batch, |h|]).
    pub fn encode(&self, x: Tensor<3>) -> Tensor<2> {
        let (_, state) = self.encoder.forward(x, None);
        state.hidden
    }

    /// The decoder's reconstruction of a window of `len` samples from h.
    pub fn decode(&self, h: Tensor<2>, len: usize) -> Tensor<3> {
        let input = h.unsqueeze_dim::<3>(1).repeat_dim(1, len);
        let (y, _) = self.decoder.forward(input, None);
        self.reconstruct.forward(y)
    }
}
