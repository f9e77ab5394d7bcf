//! The network's sizes, saved beside its weights and checked on load.

use serde::{Deserialize, Serialize};

/// Properties ψ scores and regresses: θ = (E, m, μ, τ).
pub const PROPERTIES: usize = 4;

/// The sizes of ψ (all ours: the paper's supplement with its sizes is not
/// available).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Architecture {
    /// Jaws, each with a tactile image and a load cell.
    pub jaws: usize,
    /// Width of the encoder's input image, px (the camera frame's luma,
    /// averaged over `downsample` × `downsample` blocks).
    pub image_width: usize,
    /// Height of the encoder's input image, px.
    pub image_height: usize,
    /// Camera pixels per input pixel along each axis.
    pub downsample: usize,
    /// Channels of the first 3 × 3, stride-2 convolution.
    pub conv1: usize,
    /// Channels of the second.
    pub conv2: usize,
    /// Image embedding per jaw.
    pub embedding: usize,
    /// CfC hidden units.
    pub units: usize,
    /// Width of the CfC's one backbone layer.
    pub backbone: usize,
    /// Width of the contrastive space the hidden state and θ are mapped into.
    pub contrast: usize,
    /// Width of the θ embedding's hidden layer.
    pub theta_hidden: usize,
    /// The cell's step, ms: a multiple of the loop's period; the loads of
    /// the loop ticks in between are averaged into each step.
    pub step_ms: usize,
}

impl Default for Architecture {
    /// 2 jaws, 40 × 30 inputs (80 × 60 frames averaged 2 × 2), 8 and 16
    /// channels, an 8-value embedding per jaw, 32 units over a 64-wide
    /// backbone, a 16-dimensional contrastive space, a 20 ms step (50 Hz).
    fn default() -> Self {
        Architecture {
            jaws: 2,
            image_width: 40,
            image_height: 30,
            downsample: 2,
            conv1: 8,
            conv2: 16,
            embedding: 8,
            units: 32,
            backbone: 64,
            contrast: 16,
            theta_hidden: 32,
            step_ms: 20,
        }
    }
}

/// Output size of a 3 × 3 convolution with stride 2 and padding 1.
pub(crate) fn conv_out(n: usize) -> usize {
    (n + 2 - 3) / 2 + 1
}

impl Architecture {
    /// The CfC's inputs per step: every jaw's embedding, then every jaw's load.
    pub fn cell_inputs(&self) -> usize {
        self.jaws * (self.embedding + 1)
    }

    /// Pixels of one encoder input.
    pub fn image_pixels(&self) -> usize {
        self.image_width * self.image_height
    }

    /// (height, width) after the first and the second convolution.
    pub fn conv_sizes(&self) -> [(usize, usize); 2] {
        let a = (conv_out(self.image_height), conv_out(self.image_width));
        [a, (conv_out(a.0), conv_out(a.1))]
    }

    /// Why these sizes make no network, if they do not.
    pub fn problem(&self) -> Option<String> {
        let sizes = [
            ("jaws", self.jaws, 1, 8),
            ("image_width", self.image_width, 4, 1024),
            ("image_height", self.image_height, 4, 1024),
            ("downsample", self.downsample, 1, 64),
            ("conv1", self.conv1, 1, 256),
            ("conv2", self.conv2, 1, 256),
            ("embedding", self.embedding, 1, 256),
            ("units", self.units, 1, 1024),
            ("backbone", self.backbone, 1, 4096),
            ("contrast", self.contrast, 1, 1024),
            ("theta_hidden", self.theta_hidden, 1, 4096),
            ("step_ms", self.step_ms, 1, 1000),
        ];
        sizes
            .iter()
            .find(|(_, v, lo, hi)| !(lo..=hi).contains(&v))
            .map(|(name, v, lo, hi)| format!("{name} = {v} is outside {lo}..={hi}"))
    }
}
