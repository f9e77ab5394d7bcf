//! The ViT's forward pass without burn and without allocating: the trained
//! weights copied once into packed arrays ([`crate::gemm::PackedWeights`]),
//! every buffer sized at construction, every linear layer one product over
//! all tokens ([`crate::gemm`], its kernel chosen at run time), the patch
//! LayerNorm and embedding folded into one product over each patch's window
//! ([`crate::patch_embedding`]), so a control tick can classify a frame.
//! Numerics: burn's sums in another order, the exact GELU through an erf
//! within 1.5e-7 (Abramowitz & Stegun 7.1.26); equal to burn's forward to
//! float rounding (test: logits within 1e-4).

use crate::error::VitError;
use crate::gemm::{self, Kernel, Operands, PackedWeights};
use crate::lanes;
use crate::model::{Block, Vit};
use crate::patch_embedding::{EPSILON, PatchEmbedding};
use gentlegrip_burn::burn::nn::LayerNorm;
use gentlegrip_lstm_step::Dense;

/// A linear layer packed for the products.
#[derive(Debug, Clone, PartialEq)]
struct PackedDense {
    w: PackedWeights,
    b: Vec<f32>,
}

impl PackedDense {
    fn of(d: &Dense) -> Self {
        Self::columns(d, 0..d.output())
    }

    /// Columns `cols` of a copied linear layer.
    fn columns(d: &Dense, cols: std::ops::Range<usize>) -> Self {
        let (n, w) = (d.output(), d.weights());
        let mut packed = PackedWeights::zeros(d.input(), cols.len());
        packed.fill(|i, j| w.get(i * n + cols.start + j).copied().unwrap_or(0.0));
        PackedDense {
            w: packed,
            b: d.bias().get(cols).unwrap_or(&[]).to_vec(),
        }
    }

    fn output(&self) -> usize {
        self.b.len()
    }

    /// y ← X W + b for `rows` rows, one product over all of them.
    fn apply(&self, kernel: Kernel, x: &[f32], rows: usize, y: &mut [f32]) {
        self.apply_strided(kernel, x, rows, y, self.output());
    }

    /// y ← X W + b with y's rows `y_stride` apart (q and the keys and
    /// values are written into one row per token).
    fn apply_strided(
        &self,
        kernel: Kernel,
        x: &[f32],
        rows: usize,
        y: &mut [f32],
        y_stride: usize,
    ) {
        let n = self.output();
        for r in 0..rows {
            if let Some(row) = y.get_mut(r * y_stride..r * y_stride + n) {
                row.copy_from_slice(&self.b);
            }
        }
        gemm::accumulate(
            kernel,
            Operands {
                x,
                x_stride: self.w.k(),
                w: &self.w,
                y,
                y_stride,
                rows,
            },
        );
    }
}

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
        let mean = lanes::fold(x, 0.0, |a, b| a + b) / n;
        let var = lanes::fold_map(x, 0.0, |v| (v - mean) * (v - mean), |a, b| a + b) / n;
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
fn fast_exp<const FMA: bool>(x: f32) -> f32 {
    gentlegrip_lstm_step::kernels::exp::<FMA>(x)
}

/// erf(x) within 1.5e-7 (Abramowitz & Stegun 7.1.26).
#[inline(always)]
fn erf<const FMA: bool>(x: f32) -> f32 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let poly = t
        * (0.254_829_6
            + t * (-0.284_496_74 + t * (1.421_413_7 + t * (-1.453_152_1 + t * 1.061_405_4))));
    let y = 1.0 - poly * fast_exp::<FMA>(-x * x);
    if x < 0.0 { -y } else { y }
}

/// The exact GELU, x Φ(x), over every value.
#[inline(always)]
fn gelu_all<const FMA: bool>(values: &mut [f32]) {
    for v in values {
        *v = 0.5 * *v * (1.0 + erf::<FMA>(*v * std::f32::consts::FRAC_1_SQRT_2));
    }
}

/// Each row of `rows` [r][n] scaled by `scale`, row i's column i masked
/// (LSA: a token does not attend to itself), then softmax.
#[inline(always)]
fn masked_softmax_rows<const FMA: bool>(rows: &mut [f32], n: usize, scale: f32) {
    for (i, row) in rows.chunks_exact_mut(n).enumerate() {
        row[i] = f32::NEG_INFINITY;
        let max = lanes::fold(row, f32::NEG_INFINITY, f32::max) * scale;
        // The scale is positive (an exponential), so it commutes with max.
        for v in row.iter_mut() {
            *v = fast_exp::<FMA>(*v * scale - max);
        }
        let inv = 1.0 / lanes::fold(row, 0.0, |a, b| a + b);
        for v in row.iter_mut() {
            *v *= inv;
        }
    }
}

/// The element-wise passes compiled for AVX2 + FMA, so their loops run 8
/// lanes wide rather than a default build's 4.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    /// # Safety
    /// The CPU has AVX2 and FMA.
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn gelu_all(values: &mut [f32]) {
        super::gelu_all::<true>(values);
    }

    /// # Safety
    /// The CPU has AVX2 and FMA.
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn masked_softmax_rows(rows: &mut [f32], n: usize, scale: f32) {
        super::masked_softmax_rows::<true>(rows, n, scale);
    }
}

/// Whether `kernel` is AVX2 + FMA on a CPU that has them.
fn runs_avx2(kernel: Kernel) -> bool {
    kernel == Kernel::Avx2Fma && kernel.supported()
}

/// GELU over every value on `kernel`.
fn gelu(kernel: Kernel, values: &mut [f32]) {
    #[cfg(target_arch = "x86_64")]
    if runs_avx2(kernel) {
        // SAFETY: checked just above.
        return unsafe { avx2::gelu_all(values) };
    }
    let _ = kernel;
    gelu_all::<false>(values);
}

/// The masked, scaled softmax of each row on `kernel`.
fn masked_softmax(kernel: Kernel, rows: &mut [f32], n: usize, scale: f32) {
    #[cfg(target_arch = "x86_64")]
    if runs_avx2(kernel) {
        // SAFETY: checked just above.
        return unsafe { avx2::masked_softmax_rows(rows, n, scale) };
    }
    let _ = kernel;
    masked_softmax_rows::<false>(rows, n, scale);
}

#[derive(Debug, Clone, PartialEq)]
struct PlainBlock {
    attn_norm: Norm,
    /// The queries' columns of the q, k, v map, and the keys' and values'.
    q: PackedDense,
    kv: PackedDense,
    /// exp(t): the LSA scale.
    scale: f32,
    attn_out: PackedDense,
    ff_norm: Norm,
    ff1: PackedDense,
    ff2: PackedDense,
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
        // burn's q, k, v map split by columns: the last block needs keys and
        // values of every token but the query of the class token alone.
        let qkv = Dense::of(&b.qkv);
        let inner = b.heads * b.dim_head;
        let q = PackedDense::columns(&qkv, 0..inner);
        let kv = PackedDense::columns(&qkv, inner..3 * inner);
        PlainBlock {
            attn_norm: Norm::of(&b.attn_norm),
            q,
            kv,
            scale: t.first().copied().unwrap_or(0.0).exp(),
            attn_out: PackedDense::of(&Dense::of(&b.attn_out)),
            ff_norm: Norm::of(&b.ff_norm),
            ff1: PackedDense::of(&Dense::of(&b.ff1)),
            ff2: PackedDense::of(&Dense::of(&b.ff2)),
            heads: b.heads,
            dim_head: b.dim_head,
        }
    }
}

/// The buffers of one forward pass, sized once.
#[derive(Debug, Clone, PartialEq)]
struct Buffers {
    /// Every patch's window, [patches][(p + 2)² c].
    windows: Vec<f32>,
    /// Each patch's features' 1/σ.
    inv_sigma: Vec<f32>,
    /// Tokens [T][dim].
    x: Vec<f32>,
    /// The tokens' LayerNorm, [T][dim].
    normed: Vec<f32>,
    /// q, k, v of every token, [T][3 · inner].
    qkv: Vec<f32>,
    /// One head's keys transposed [d_h][T] and values [T][d_h], packed.
    keys: PackedWeights,
    values: PackedWeights,
    /// One head's attention weights [T][T].
    probs: Vec<f32>,
    /// Attention output [T][inner].
    attended: Vec<f32>,
    /// A projection back to the width, [T][dim].
    projected: Vec<f32>,
    /// The MLP's hidden values, [T][mlp].
    hidden: Vec<f32>,
}

/// Class probabilities of `logits` (softmax, in f64, shifted by the largest
/// logit so no exponential overflows) into `out` (as many values; extra ones
/// on either side are left alone). Real-time safe.
pub fn softmax(logits: &[f32], out: &mut [f64]) {
    let top = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let mut sum = 0.0;
    for (o, &l) in out.iter_mut().zip(logits) {
        *o = f64::from(l - top).exp();
        sum += *o;
    }
    out.iter_mut().take(logits.len()).for_each(|o| *o /= sum);
}

/// The allocation-free forward over a [`Vit`]'s weights.
#[derive(Debug, Clone, PartialEq)]
pub struct VitForward {
    image_size: usize,
    patch_size: usize,
    channels: usize,
    dim: usize,
    classes: usize,
    patch_embedding: PatchEmbedding,
    cls_token: Vec<f32>,
    positions: Vec<f32>,
    blocks: Vec<PlainBlock>,
    head_norm: Norm,
    head: PackedDense,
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
        let side = vit.image_size / vit.patch_size;
        let tokens = side * side + 1;
        let inner = blocks.first().map_or(0, |b| b.heads * b.dim_head);
        let dim_head = blocks.first().map_or(0, |b| b.dim_head);
        let mlp = blocks.first().map_or(0, |b| b.ff1.output());
        let classes = vit.head.weight.val().dims()[1];
        let (norm, embed) = (Norm::of(&vit.patch_norm), Dense::of(&vit.patch_embed));
        let patch_embedding = PatchEmbedding::fold(
            vit.patch_size,
            vit.channels,
            &norm.gamma,
            &norm.beta,
            embed.weights(),
            embed.bias(),
        );
        let window = patch_embedding.window();
        VitForward {
            image_size: vit.image_size,
            patch_size: vit.patch_size,
            channels: vit.channels,
            dim,
            classes,
            patch_embedding,
            cls_token: v3(vit.cls_token.val()),
            positions: v3(vit.positions.val()),
            blocks,
            head_norm: Norm::of(&vit.head_norm),
            head: PackedDense::of(&Dense::of(&vit.head)),
            kernel: Kernel::detect(),
            buf: Buffers {
                windows: vec![0.0; (tokens - 1) * window],
                inv_sigma: vec![0.0; tokens - 1],
                x: vec![0.0; tokens * dim],
                normed: vec![0.0; tokens * dim],
                qkv: vec![0.0; tokens * 3 * inner],
                keys: PackedWeights::zeros(dim_head, tokens),
                values: PackedWeights::zeros(tokens, dim_head),
                probs: vec![0.0; tokens * tokens],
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
        self.head.apply(self.kernel, &b.normed[..d], 1, logits);
        Ok(())
    }

    /// The class token and each patch's embedding, plus the positions.
    fn tokens(&mut self, image: &[f32]) {
        let (s, p, d) = (self.image_size, self.patch_size, self.dim);
        let side = s / p;
        let emb = &self.patch_embedding;
        let window = emb.window();
        let b = &mut self.buf;
        b.x[..d].copy_from_slice(&self.cls_token);
        for gy in 0..side {
            for gx in 0..side {
                let patch = gy * side + gx;
                let w = &mut b.windows[patch * window..][..window];
                emb.gather(image, s, gy, gx, w);
                b.inv_sigma[patch] = emb.normalise(w);
            }
        }
        emb.embed(self.kernel, &b.windows, &b.inv_sigma, &mut b.x[d..]);
        for (x, pos) in b.x.iter_mut().zip(&self.positions) {
            *x += pos;
        }
    }

    /// One block: x ← x + LSA(x), then x ← x + MLP(x). The last block
    /// updates the class token alone: the head reads nothing else, so the
    /// other tokens' queries, attention rows and MLP would be thrown away
    /// (43.6 M of the network's 441.5 M multiply–adds at the paper's size).
    fn block(&mut self, k: usize) {
        let blk = &self.blocks[k];
        let b = &mut self.buf;
        let d = self.dim;
        let tn = b.x.len() / d;
        let rows = if k + 1 == self.blocks.len() { 1 } else { tn };
        let (h, dh) = (blk.heads, blk.dim_head);
        let inner = h * dh;
        let kernel = self.kernel;
        blk.attn_norm.apply_rows(&b.x, &mut b.normed);
        blk.q
            .apply_strided(kernel, &b.normed, rows, &mut b.qkv, 3 * inner);
        blk.kv
            .apply_strided(kernel, &b.normed, tn, &mut b.qkv[inner..], 3 * inner);
        b.attended[..rows * inner].fill(0.0);
        for head in 0..h {
            // This head's kᵀ and v packed straight out of the q, k, v rows;
            // its q read in place (stride 3 · inner).
            let qkv = &b.qkv;
            b.keys.fill_transposed(&qkv[inner + head * dh..], 3 * inner);
            b.values.fill_rows(&qkv[2 * inner + head * dh..], 3 * inner);
            let probs = &mut b.probs[..rows * tn];
            probs.fill(0.0);
            gemm::accumulate(
                kernel,
                Operands {
                    x: &qkv[head * dh..],
                    x_stride: 3 * inner,
                    w: &b.keys,
                    y: probs,
                    y_stride: tn,
                    rows,
                },
            );
            masked_softmax(kernel, probs, tn, blk.scale);
            gemm::accumulate(
                kernel,
                Operands {
                    x: probs,
                    x_stride: tn,
                    w: &b.values,
                    y: &mut b.attended[head * dh..],
                    y_stride: inner,
                    rows,
                },
            );
        }
        let (x, projected) = (&mut b.x[..rows * d], &mut b.projected[..rows * d]);
        blk.attn_out.apply(kernel, &b.attended, rows, projected);
        for (x, r) in x.iter_mut().zip(projected.iter()) {
            *x += r;
        }
        let normed = &mut b.normed[..rows * d];
        blk.ff_norm.apply_rows(x, normed);
        let hidden = &mut b.hidden[..rows * blk.ff1.output()];
        blk.ff1.apply(kernel, normed, rows, hidden);
        gelu(kernel, hidden);
        blk.ff2.apply(kernel, hidden, rows, projected);
        for (x, r) in x.iter_mut().zip(projected.iter()) {
            *x += r;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn softmax_sums_to_one_and_keeps_the_order() {
        let mut p = [0.0; 2];
        softmax(&[2.0, 0.0], &mut p);
        assert!((p[0] + p[1] - 1.0).abs() < 1e-12);
        assert!((p[0] - 1.0 / (1.0 + (-2.0f64).exp())).abs() < 1e-6);
        softmax(&[1000.0, -1000.0], &mut p);
        assert!(p.iter().all(|v| v.is_finite()));
    }
}
