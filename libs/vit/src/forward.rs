//! The ViT's forward pass without burn and without allocating: the trained
//! weights copied once into plain row-major arrays, every buffer sized at
//! construction, every linear layer one product over all tokens
//! ([`crate::gemm`], its kernel chosen at run time), so a control tick can
//! classify a frame. Numerics: burn's sums in another order, the exact GELU through an
//! erf within 1.5e-7 (Abramowitz & Stegun 7.1.26); equal to burn's forward to
//! float rounding (test: logits within 1e-4).

use crate::error::VitError;
use crate::gemm::{self, Kernel};
use crate::model::{Block, Vit};
use gentlegrip_burn::burn::nn::LayerNorm;
use gentlegrip_lstm_step::Dense;

/// y ← X W + b for `rows` rows of a copied linear layer, one product over
/// all of them.
fn linear_rows(dense: &Dense, kernel: Kernel, x: &[f32], rows: usize, y: &mut [f32]) {
    let n = dense.output();
    for row in y[..rows * n].chunks_exact_mut(n) {
        row.copy_from_slice(dense.bias());
    }
    gemm::accumulate(kernel, x, dense.weights(), y, rows, dense.input(), n);
}

/// LayerNorm's ε (burn's and PyTorch's default).
const EPSILON: f32 = 1e-5;

/// A copied LayerNorm: γ and β.
#[derive(Debug, Clone, PartialEq)]
struct Norm {
    gamma: Vec<f32>,
    beta: Vec<f32>,
}

impl Norm {
    fn of(n: &LayerNorm) -> Self {
        let v = |t: gentlegrip_burn::burn::tensor::Tensor<1>| {
            t.to_data().try_to_vec::<f32>().unwrap_or_default()
        };
        let gamma = v(n.gamma.val());
        let beta = n
            .beta
            .as_ref()
            .map_or_else(|| vec![0.0; gamma.len()], |b| v(b.val()));
        Norm { gamma, beta }
    }

    /// y ← LayerNorm(x), row by row.
    fn apply_rows(&self, x: &[f32], y: &mut [f32]) {
        let w = self.gamma.len();
        for (xr, yr) in x.chunks_exact(w).zip(y.chunks_exact_mut(w)) {
            self.apply(xr, yr);
        }
    }

    /// y ← LayerNorm(x), one row.
    fn apply(&self, x: &[f32], y: &mut [f32]) {
        let n = x.len() as f32;
        let mean = x.iter().sum::<f32>() / n;
        let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f32>() / n;
        let inv = 1.0 / (var + EPSILON).sqrt();
        for (((y, x), g), b) in y.iter_mut().zip(x).zip(&self.gamma).zip(&self.beta) {
            *y = (x - mean) * inv * g + b;
        }
    }
}

/// e^x to about 2 ulp, branch-free so the loops over it vectorise (libm's
/// `expf` is a call the compiler cannot vectorise: it was most of the time
/// of the softmax and the GELU).
#[inline(always)]
fn fast_exp(x: f32) -> f32 {
    gentlegrip_lstm_step::kernels::exp::<false>(x)
}

/// erf(x) within 1.5e-7 (Abramowitz & Stegun 7.1.26).
fn erf(x: f32) -> f32 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let poly = t
        * (0.254_829_6
            + t * (-0.284_496_74 + t * (1.421_413_7 + t * (-1.453_152_1 + t * 1.061_405_4))));
    let y = 1.0 - poly * fast_exp(-x * x);
    if x < 0.0 { -y } else { y }
}

/// The exact GELU, x Φ(x).
fn gelu(x: f32) -> f32 {
    0.5 * x * (1.0 + erf(x * std::f32::consts::FRAC_1_SQRT_2))
}

#[derive(Debug, Clone, PartialEq)]
struct PlainBlock {
    attn_norm: Norm,
    qkv: Dense,
    /// exp(t): the LSA scale.
    scale: f32,
    attn_out: Dense,
    ff_norm: Norm,
    ff1: Dense,
    ff2: Dense,
    heads: usize,
    dim_head: usize,
}

impl PlainBlock {
    fn of(b: &Block) -> Self {
        let t = b
            .temperature
            .val()
            .to_data()
            .try_to_vec::<f32>()
            .unwrap_or_default();
        PlainBlock {
            attn_norm: Norm::of(&b.attn_norm),
            qkv: Dense::of(&b.qkv),
            scale: t.first().copied().unwrap_or(0.0).exp(),
            attn_out: Dense::of(&b.attn_out),
            ff_norm: Norm::of(&b.ff_norm),
            ff1: Dense::of(&b.ff1),
            ff2: Dense::of(&b.ff2),
            heads: b.heads,
            dim_head: b.dim_head,
        }
    }
}

/// The buffers of one forward pass, sized once.
#[derive(Debug, Clone, PartialEq)]
struct Buffers {
    /// Every patch's shifted values, [patches][p² × 5c].
    patches: Vec<f32>,
    /// Their LayerNorm.
    patches_normed: Vec<f32>,
    /// Tokens [T][dim].
    x: Vec<f32>,
    /// The tokens' LayerNorm, [T][dim].
    normed: Vec<f32>,
    /// q, k, v of every token, [T][3 · inner].
    qkv: Vec<f32>,
    /// One head's queries [T][d_h], keys transposed [d_h][T], values [T][d_h].
    q: Vec<f32>,
    kt: Vec<f32>,
    v: Vec<f32>,
    /// One head's attention weights [T][T].
    probs: Vec<f32>,
    /// One head's output [T][d_h].
    o: Vec<f32>,
    /// Attention output [T][inner].
    attended: Vec<f32>,
    /// A projection back to the width, [T][dim].
    projected: Vec<f32>,
    /// The MLP's hidden values, [T][mlp].
    hidden: Vec<f32>,
}

/// The allocation-free forward over a [`Vit`]'s weights.
#[derive(Debug, Clone, PartialEq)]
pub struct VitForward {
    image_size: usize,
    patch_size: usize,
    channels: usize,
    dim: usize,
    classes: usize,
    patch_norm: Norm,
    patch_embed: Dense,
    cls_token: Vec<f32>,
    positions: Vec<f32>,
    blocks: Vec<PlainBlock>,
    head_norm: Norm,
    head: Dense,
    kernel: Kernel,
    buf: Buffers,
}

impl VitForward {
    /// Copy `vit`'s weights and size the buffers. Allocates.
    pub fn of(vit: &Vit) -> Self {
        let v3 = |t: gentlegrip_burn::burn::tensor::Tensor<3>| {
            t.to_data().try_to_vec::<f32>().unwrap_or_default()
        };
        let blocks: Vec<PlainBlock> = vit.blocks.iter().map(PlainBlock::of).collect();
        let dim = vit.patch_embed.weight.val().dims()[1];
        let patch_values = vit.patch_size * vit.patch_size * 5 * vit.channels;
        let side = vit.image_size / vit.patch_size;
        let tokens = side * side + 1;
        let inner = blocks.first().map_or(0, |b| b.heads * b.dim_head);
        let dim_head = blocks.first().map_or(0, |b| b.dim_head);
        let mlp = blocks.first().map_or(0, |b| b.ff1.output());
        let classes = vit.head.weight.val().dims()[1];
        VitForward {
            image_size: vit.image_size,
            patch_size: vit.patch_size,
            channels: vit.channels,
            dim,
            classes,
            patch_norm: Norm::of(&vit.patch_norm),
            patch_embed: Dense::of(&vit.patch_embed),
            cls_token: v3(vit.cls_token.val()),
            positions: v3(vit.positions.val()),
            blocks,
            head_norm: Norm::of(&vit.head_norm),
            head: Dense::of(&vit.head),
            kernel: Kernel::detect(),
            buf: Buffers {
                patches: vec![0.0; (tokens - 1) * patch_values],
                patches_normed: vec![0.0; (tokens - 1) * patch_values],
                x: vec![0.0; tokens * dim],
                normed: vec![0.0; tokens * dim],
                qkv: vec![0.0; tokens * 3 * inner],
                q: vec![0.0; tokens * dim_head],
                kt: vec![0.0; tokens * dim_head],
                v: vec![0.0; tokens * dim_head],
                probs: vec![0.0; tokens * tokens],
                o: vec![0.0; tokens * dim_head],
                attended: vec![0.0; tokens * inner],
                projected: vec![0.0; tokens * dim],
                hidden: vec![0.0; tokens * mlp],
            },
        }
    }

    /// The kernel the products run on.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Run the products on `kernel` instead of the detected one (a kernel
    /// this CPU lacks falls back to the portable one).
    pub fn set_kernel(&mut self, kernel: Kernel) {
        self.kernel = kernel;
    }

    /// Classes the logits have.
    pub fn classes(&self) -> usize {
        self.classes
    }

    /// Logits of one image, channel-major [c][H][W] with values 0–1, into
    /// `logits` ([`Self::classes`] values). A wrong image or logits length is
    /// an error. Real-time safe: no allocation.
    pub fn forward(&mut self, image: &[f32], logits: &mut [f32]) -> Result<(), VitError> {
        let (s, c) = (self.image_size, self.channels);
        if image.len() != c * s * s {
            return Err(VitError::ImageLength {
                len: image.len(),
                expected: c * s * s,
            });
        }
        if logits.len() != self.classes {
            return Err(VitError::LogitsLength {
                len: logits.len(),
                classes: self.classes,
            });
        }
        self.tokens(image);
        for k in 0..self.blocks.len() {
            self.block(k);
        }
        let d = self.dim;
        let b = &mut self.buf;
        self.head_norm.apply(&b.x[..d], &mut b.normed[..d]);
        linear_rows(&self.head, self.kernel, &b.normed[..d], 1, logits);
        Ok(())
    }

    /// The class token and each shifted patch's embedding, plus the positions.
    fn tokens(&mut self, image: &[f32]) {
        let (s, p, c, d) = (self.image_size, self.patch_size, self.channels, self.dim);
        let side = s / p;
        // The image and its four one-pixel shifts (right, left, down, up),
        // zero where a shift leaves a gap, as (row, column) offsets read.
        const SHIFTS: [(isize, isize); 5] = [(0, 0), (0, -1), (0, 1), (-1, 0), (1, 0)];
        let b = &mut self.buf;
        b.x[..d].copy_from_slice(&self.cls_token);
        for gy in 0..side {
            for gx in 0..side {
                // 'p1 p2 c' order: patch row, patch column, then the stacked channel.
                let values = p * p * 5 * c;
                let patch = &mut b.patches[(gy * side + gx) * values..][..values];
                let mut k = 0;
                for py in 0..p {
                    for px in 0..p {
                        let (y, x) = ((gy * p + py) as isize, (gx * p + px) as isize);
                        for (dy, dx) in SHIFTS {
                            let (sy, sx) = (y + dy, x + dx);
                            let inside =
                                (0..s as isize).contains(&sy) && (0..s as isize).contains(&sx);
                            for ch in 0..c {
                                patch[k] = if inside {
                                    image[(ch * s + sy as usize) * s + sx as usize]
                                } else {
                                    0.0
                                };
                                k += 1;
                            }
                        }
                    }
                }
            }
        }
        let patches = side * side;
        self.patch_norm
            .apply_rows(&b.patches, &mut b.patches_normed);
        linear_rows(
            &self.patch_embed,
            self.kernel,
            &b.patches_normed,
            patches,
            &mut b.x[d..],
        );
        for (x, pos) in b.x.iter_mut().zip(&self.positions) {
            *x += pos;
        }
    }

    /// One block: x ← x + LSA(x), then x ← x + MLP(x).
    fn block(&mut self, k: usize) {
        let blk = &self.blocks[k];
        let b = &mut self.buf;
        let d = self.dim;
        let t_count = b.x.len() / d;
        let (h, dh) = (blk.heads, blk.dim_head);
        let inner = h * dh;
        blk.attn_norm.apply_rows(&b.x, &mut b.normed);
        linear_rows(&blk.qkv, self.kernel, &b.normed, t_count, &mut b.qkv);
        let (tn, kernel) = (t_count, self.kernel);
        for head in 0..h {
            // This head's q, kᵀ and v, contiguous, so both products are GEMMs.
            for t in 0..tn {
                let row = &b.qkv[t * 3 * inner..][..3 * inner];
                b.q[t * dh..][..dh].copy_from_slice(&row[head * dh..][..dh]);
                b.v[t * dh..][..dh].copy_from_slice(&row[2 * inner + head * dh..][..dh]);
                for (e, kv) in row[inner + head * dh..][..dh].iter().enumerate() {
                    b.kt[e * tn + t] = *kv;
                }
            }
            b.probs[..tn * tn].fill(0.0);
            gemm::accumulate(kernel, &b.q, &b.kt, &mut b.probs, tn, dh, tn);
            for (i, row) in b.probs[..tn * tn].chunks_exact_mut(tn).enumerate() {
                // LSA: a token does not attend to itself.
                row[i] = f32::NEG_INFINITY;
                let mut max = f32::NEG_INFINITY;
                for v in row.iter_mut() {
                    *v *= blk.scale;
                    max = max.max(*v);
                }
                let mut sum = 0.0;
                for v in row.iter_mut() {
                    *v = fast_exp(*v - max);
                    sum += *v;
                }
                for v in row.iter_mut() {
                    *v /= sum;
                }
            }
            b.o[..tn * dh].fill(0.0);
            gemm::accumulate(kernel, &b.probs, &b.v, &mut b.o, tn, tn, dh);
            for t in 0..tn {
                b.attended[t * inner + head * dh..][..dh].copy_from_slice(&b.o[t * dh..][..dh]);
            }
        }
        linear_rows(
            &blk.attn_out,
            self.kernel,
            &b.attended,
            t_count,
            &mut b.projected,
        );
        for (x, r) in b.x.iter_mut().zip(&b.projected) {
            *x += r;
        }
        blk.ff_norm.apply_rows(&b.x, &mut b.normed);
        linear_rows(&blk.ff1, self.kernel, &b.normed, t_count, &mut b.hidden);
        for v in &mut b.hidden {
            *v = gelu(*v);
        }
        linear_rows(&blk.ff2, self.kernel, &b.hidden, t_count, &mut b.projected);
        for (x, r) in b.x.iter_mut().zip(&b.projected) {
            *x += r;
        }
    }
}
