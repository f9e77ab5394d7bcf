//! The ViT in burn: shifted-patch tokens, locality self-attention blocks, the
//! class token's head.

use crate::arch::VitArchitecture;
use crate::error::VitError;
use burn::module::{Module, Param};
use burn::nn::{Dropout, DropoutConfig, LayerNorm, LayerNormConfig, Linear, LinearConfig};
use burn::tensor::activation::{gelu, softmax};
use burn::tensor::ops::PadMode;
use burn::tensor::{Bool, Device, Distribution, Tensor, s};
use gentlegrip_burn::burn;

/// One pre-norm block: locality self-attention, then the MLP, each with a residual.
#[derive(Module, Debug)]
pub struct Block {
    pub(crate) attn_norm: LayerNorm,
    /// q, k, v of every head, no bias.
    pub(crate) qkv: Linear,
    /// The LSA temperature t: scores × exp(t), t₀ = ln d_h^−½. Shape [1].
    pub(crate) temperature: Param<Tensor<1>>,
    pub(crate) attn_out: Linear,
    pub(crate) ff_norm: LayerNorm,
    pub(crate) ff1: Linear,
    pub(crate) ff2: Linear,
    pub(crate) dropout: Dropout,
    pub(crate) heads: usize,
    pub(crate) dim_head: usize,
}

/// The vision transformer for small datasets (see the crate docs).
#[derive(Module, Debug)]
pub struct Vit {
    pub(crate) patch_norm: LayerNorm,
    pub(crate) patch_embed: Linear,
    /// [1, 1, dim].
    pub(crate) cls_token: Param<Tensor<3>>,
    /// [1, tokens, dim].
    pub(crate) positions: Param<Tensor<3>>,
    pub(crate) blocks: Vec<Block>,
    pub(crate) head_norm: LayerNorm,
    pub(crate) head: Linear,
    pub(crate) dropout: Dropout,
    pub(crate) image_size: usize,
    pub(crate) patch_size: usize,
    pub(crate) channels: usize,
}

impl Block {
    fn new(a: &VitArchitecture, device: &Device) -> Self {
        let inner = a.inner_dim();
        Block {
            attn_norm: LayerNormConfig::new(a.dim).init(device),
            qkv: LinearConfig::new(a.dim, 3 * inner)
                .with_bias(false)
                .init(device),
            temperature: Param::from_tensor(Tensor::from_floats(
                [(a.dim_head as f32).powf(-0.5).ln()],
                device,
            )),
            attn_out: LinearConfig::new(inner, a.dim).init(device),
            ff_norm: LayerNormConfig::new(a.dim).init(device),
            ff1: LinearConfig::new(a.dim, a.mlp_dim).init(device),
            ff2: LinearConfig::new(a.mlp_dim, a.dim).init(device),
            dropout: DropoutConfig::new(a.dropout).init(),
            heads: a.heads,
            dim_head: a.dim_head,
        }
    }

    /// Tokens [b, n, dim] → [b, n, dim].
    fn forward(&self, x: Tensor<3>) -> Tensor<3> {
        let x = self.attention(x.clone()) + x;
        let y = self.ff_norm.forward(x.clone());
        let y = self.dropout.forward(gelu(self.ff1.forward(y)));
        self.dropout.forward(self.ff2.forward(y)) + x
    }

    /// Locality self-attention: learned temperature, the diagonal masked.
    fn attention(&self, x: Tensor<3>) -> Tensor<3> {
        let [b, n, _] = x.dims();
        let (h, d) = (self.heads, self.dim_head);
        let qkv = self.qkv.forward(self.attn_norm.forward(x));
        let split = |k: usize| {
            qkv.clone()
                .slice(s![.., .., k * h * d..(k + 1) * h * d])
                .reshape([b, n, h, d])
                .swap_dims(1, 2)
        };
        let (q, k, v) = (split(0), split(1), split(2));
        let scale = self.temperature.val().exp().reshape([1, 1, 1, 1]);
        let dots = q.matmul(k.swap_dims(2, 3)) * scale;
        let diagonal: Tensor<4, Bool> = Tensor::<2>::eye(n, &dots.device())
            .equal_elem(1.0)
            .reshape([1, 1, n, n])
            .expand([b, h, n, n]);
        let attn = self
            .dropout
            .forward(softmax(dots.mask_fill(diagonal, f32::MIN), 3));
        let out = attn.matmul(v).swap_dims(1, 2).reshape([b, n, h * d]);
        self.dropout.forward(self.attn_out.forward(out))
    }
}

impl Vit {
    /// A freshly initialised network of `arch` (PyTorch's initial values for
    /// the class token and positions: standard normal).
    pub fn new(arch: &VitArchitecture, device: &Device) -> Result<Self, VitError> {
        if let Some(why) = arch.problem() {
            return Err(VitError::Architecture(why));
        }
        let normal = |shape: [usize; 3]| {
            Param::from_tensor(Tensor::random(
                shape,
                Distribution::Normal(0.0, 1.0),
                device,
            ))
        };
        Ok(Vit {
            patch_norm: LayerNormConfig::new(arch.patch_values()).init(device),
            patch_embed: LinearConfig::new(arch.patch_values(), arch.dim).init(device),
            cls_token: normal([1, 1, arch.dim]),
            positions: normal([1, arch.tokens(), arch.dim]),
            blocks: (0..arch.depth).map(|_| Block::new(arch, device)).collect(),
            head_norm: LayerNormConfig::new(arch.dim).init(device),
            head: LinearConfig::new(arch.dim, arch.classes).init(device),
            dropout: DropoutConfig::new(arch.dropout).init(),
            image_size: arch.image_size,
            patch_size: arch.patch_size,
            channels: arch.channels,
        })
    }

    /// Check an image's size against the model's.
    pub fn check_image(
        &self,
        width: usize,
        height: usize,
        channels: usize,
    ) -> Result<(), VitError> {
        if width == self.image_size && height == self.image_size && channels == self.channels {
            Ok(())
        } else {
            Err(VitError::ImageSize {
                width,
                height,
                channels,
                side: self.image_size,
                model_channels: self.channels,
            })
        }
    }

    /// Shifted-patch tokens of images [b, c, H, W] (values 0–1): [b, patches, dim].
    pub fn patch_tokens(&self, images: Tensor<4>) -> Tensor<3> {
        let [b, c, hh, ww] = images.dims();
        let zero = PadMode::Constant(0.0);
        // Padding (left, right, top, bottom) by one, then the original extent:
        // the image moved right, left, down and up by one pixel.
        let padded = images.clone().pad((1, 1, 1, 1), zero);
        let shifted = |rows: std::ops::Range<usize>, cols: std::ops::Range<usize>| {
            padded.clone().slice(s![.., .., rows, cols])
        };
        let stacked = Tensor::cat(
            vec![
                images,
                shifted(1..hh + 1, 0..ww),
                shifted(1..hh + 1, 2..ww + 2),
                shifted(0..hh, 1..ww + 1),
                shifted(2..hh + 2, 1..ww + 1),
            ],
            1,
        );
        let p = self.patch_size;
        let (gh, gw) = (hh / p, ww / p);
        // 'b c (h p1) (w p2) -> b (h w) (p1 p2 c)'
        let patches = stacked
            .reshape([b, 5 * c, gh, p, gw, p])
            .permute([0, 2, 4, 3, 5, 1])
            .reshape([b, gh * gw, p * p * 5 * c]);
        self.patch_embed.forward(self.patch_norm.forward(patches))
    }

    /// Logits [b, classes] of images [b, c, H, W] (check their size first:
    /// [`Vit::check_image`]).
    pub fn forward(&self, images: Tensor<4>) -> Tensor<2> {
        let tokens = self.patch_tokens(images);
        let [b, _, dim] = tokens.dims();
        let cls = self.cls_token.val().expand([b, 1, dim]);
        let x = Tensor::cat(vec![cls, tokens], 1) + self.positions.val();
        let mut x = self.dropout.forward(x);
        for block in &self.blocks {
            x = block.forward(x);
        }
        let first = x.slice(s![.., 0..1, ..]).reshape([b, dim]);
        self.head.forward(self.head_norm.forward(first))
    }
}
