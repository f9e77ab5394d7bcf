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
/// Materials (eq 4), in the material head's output order (the names shared with
/// the force target through `gentlegrip-materials`).
pub const MATERIALS: [&str; 4] = gentlegrip_materials::NAMES;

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

    /// Whether the sizes are usable (see [`Architecture::validate`]).
    pub fn is_valid(&self) -> bool {
        self.validate().is_ok()
    }

    /// Check every size against its bound and the normalisation for finite,
    /// positive values; the error names the field and its allowed range. The
    /// bounds keep what a file can make the detector allocate small (network
    /// about 20 MB at most, history rings about 50 MB at most) instead of letting a
    /// typo like `window = 100000000` abort the process.
    pub fn validate(&self) -> Result<(), String> {
        let sizes = [
            ("features", self.features, MAX_FEATURES),
            ("window", self.window, MAX_WINDOW),
            ("stride", self.stride, MAX_STRIDE),
            ("hidden", self.hidden, MAX_HIDDEN),
            ("head_hidden[0]", self.head_hidden[0], MAX_HIDDEN),
            ("head_hidden[1]", self.head_hidden[1], MAX_HIDDEN),
        ];
        for (key, value, max) in sizes {
            if !(1..=max).contains(&value) {
                return Err(format!("`{key}` = {value} is outside 1..={max}"));
            }
        }
        let span = (self.window - 1) * self.stride + 1;
        if span > MAX_SPAN {
            return Err(format!(
                "`window` × `stride` spans {span} samples; at most {MAX_SPAN} (100 s of a 100 Hz sensor)"
            ));
        }
        for (key, v) in [
            ("feature_mean", &self.feature_mean),
            ("feature_std", &self.feature_std),
        ] {
            if v.len() != self.features {
                return Err(format!(
                    "`{key}` has {} values; `features` is {}",
                    v.len(),
                    self.features
                ));
            }
        }
        if let Some(k) = self.feature_mean.iter().position(|m| !m.is_finite()) {
            return Err(format!("`feature_mean[{k}]` is not finite"));
        }
        if let Some(k) = self
            .feature_std
            .iter()
            .position(|s| !(s.is_finite() && *s > 0.0))
        {
            return Err(format!(
                "`feature_std[{k}]` is not a finite positive number"
            ));
        }
        Ok(())
    }
}

/// Most input features per sample (BioTac: 23).
pub const MAX_FEATURES: usize = 256;
/// Longest window l, samples (Table 1: at most 48).
pub const MAX_WINDOW: usize = 512;
/// Largest stride, sensor samples per window step (100: 1 Hz from a 100 Hz sensor).
pub const MAX_STRIDE: usize = 100;
/// Most sensor samples one window spans, (l − 1) · stride + 1: the history each
/// finger keeps.
pub const MAX_SPAN: usize = 10_000;
/// Widest latent |h| and head layer (ours: 32 and 32, 16).
pub const MAX_HIDDEN: usize = 512;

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
