//! ψ in burn: the image encoder, the CfC cell, the property heads.
//!
//! - **Encoder** (one for every jaw): input [n, 1, H, W] → 3 × 3 conv,
//!   stride 2, padding 1, ReLU → the same again → mean over the image → a
//!   linear layer → tanh: an embedding of `embedding` values per image.
//! - **Cell**: ncps's CfC (`gentlegrip-cfc`'s equations): z = [x, h], one
//!   backbone layer with LeCun's tanh, heads f₁ = tanh(·), f₂ = tanh(·),
//!   gate σ = sigmoid(t_a · Δt + t_b), h′ = f₁ (1 − σ) + σ f₂. Its input x
//!   is every jaw's latest image embedding, then every jaw's load F_load / 3 N.
//! - **Heads**: a regression of the standardised log-properties from h, and
//!   a contrastive score s(h, θ) = ⟨g(h), e(θ)⟩ / √k between a linear map of
//!   h and a two-layer embedding of the standardised θ.

use crate::arch::{Architecture, PROPERTIES};
use burn::module::Module;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{Linear, LinearConfig, PaddingConfig2d};
use burn::tensor::activation::{relu, sigmoid, tanh};
use burn::tensor::{Device, Tensor};
use gentlegrip_burn::burn;

/// Newtons per unit of the cell's load input.
pub const LOAD_SCALE_N: f32 = 3.0;

/// The image encoder.
#[derive(Module, Debug)]
pub struct Encoder {
    pub(crate) conv1: Conv2d,
    pub(crate) conv2: Conv2d,
    pub(crate) out: Linear,
}

/// The CfC cell.
#[derive(Module, Debug)]
pub struct Cell {
    pub(crate) backbone: Linear,
    pub(crate) ff1: Linear,
    pub(crate) ff2: Linear,
    pub(crate) time_a: Linear,
    pub(crate) time_b: Linear,
}

/// ψ: encoder, cell and heads.
#[derive(Module, Debug)]
pub struct Psi {
    pub(crate) encoder: Encoder,
    pub(crate) cell: Cell,
    pub(crate) regression: Linear,
    pub(crate) contrast_h: Linear,
    pub(crate) theta1: Linear,
    pub(crate) theta2: Linear,
}

fn conv(channels: [usize; 2], device: &Device) -> Conv2d {
    Conv2dConfig::new(channels, [3, 3])
        .with_stride([2, 2])
        .with_padding(PaddingConfig2d::Explicit(1, 1, 1, 1))
        .init(device)
}

impl Encoder {
    /// Images [n, 1, H, W] → embeddings [n, embedding].
    pub fn forward(&self, x: Tensor<4>) -> Tensor<2> {
        let y = relu(self.conv1.forward(x));
        let y = relu(self.conv2.forward(y));
        let [n, c, h, w] = y.dims();
        let pooled = y.reshape([n, c, h * w]).mean_dim(2).reshape([n, c]);
        tanh(self.out.forward(pooled))
    }
}

impl Cell {
    /// One step: inputs [b, in], state [b, units], Δt [b, 1] in seconds.
    pub fn forward(&self, x: Tensor<2>, h: Tensor<2>, dt: Tensor<2>) -> Tensor<2> {
        let z = Tensor::cat(vec![x, h], 1);
        let y = tanh(self.backbone.forward(z).mul_scalar(0.666)).mul_scalar(1.7159);
        let f1 = tanh(self.ff1.forward(y.clone()));
        let f2 = tanh(self.ff2.forward(y.clone()));
        let gate = sigmoid(self.time_a.forward(y.clone()) * dt + self.time_b.forward(y));
        f1.clone() - f1 * gate.clone() + gate * f2
    }
}

impl Psi {
    /// A fresh network of `arch` (check it first: [`Architecture::problem`]).
    pub fn new(arch: &Architecture, device: &Device) -> Self {
        let lin = |i, o| LinearConfig::new(i, o).init(device);
        let u = arch.units;
        Psi {
            encoder: Encoder {
                conv1: conv([1, arch.conv1], device),
                conv2: conv([arch.conv1, arch.conv2], device),
                out: lin(arch.conv2, arch.embedding),
            },
            cell: Cell {
                backbone: lin(arch.cell_inputs() + u, arch.backbone),
                ff1: lin(arch.backbone, u),
                ff2: lin(arch.backbone, u),
                time_a: lin(arch.backbone, u),
                time_b: lin(arch.backbone, u),
            },
            regression: lin(u, PROPERTIES),
            contrast_h: lin(u, arch.contrast),
            theta1: lin(PROPERTIES, arch.theta_hidden),
            theta2: lin(arch.theta_hidden, arch.contrast),
        }
    }

    /// Embeddings of images [n, 1, H, W] → [n, embedding].
    pub fn encoder_forward(&self, x: Tensor<4>) -> Tensor<2> {
        self.encoder.forward(x)
    }

    /// One cell step: inputs [b, in], state [b, units], Δt [b, 1] s.
    pub fn cell_forward(&self, x: Tensor<2>, h: Tensor<2>, dt: Tensor<2>) -> Tensor<2> {
        self.cell.forward(x, h, dt)
    }

    /// The standardised log-properties predicted from h: [b, 4].
    pub fn regress(&self, h: Tensor<2>) -> Tensor<2> {
        self.regression.forward(h)
    }

    /// The embedding e(θ) of standardised properties [b, 4] → [b, k].
    pub fn embed_theta(&self, theta: Tensor<2>) -> Tensor<2> {
        self.theta2.forward(relu(self.theta1.forward(theta)))
    }

    /// Scores s(hᵢ, θⱼ) for every pair: h [b, units], θ [b′, 4] → [b, b′].
    pub fn scores(&self, h: Tensor<2>, theta: Tensor<2>) -> Tensor<2> {
        let k = self.theta2.weight.val().dims()[1] as f32;
        let g = self.contrast_h.forward(h);
        g.matmul(self.embed_theta(theta).transpose())
            .mul_scalar(1.0 / k.sqrt())
    }
}
