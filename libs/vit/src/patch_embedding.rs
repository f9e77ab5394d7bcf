//! Shifted-patch tokenisation folded into one product per patch, for the
//! allocation-free forward.
//!
//! SPT's features of a p × p patch are the image and its four one-pixel
//! shifts (right, left, down, up) over the patch: 5 · p² · c values, every
//! one a pixel of the (p + 2) × (p + 2) window around the patch (or a zero
//! where a shift leaves the image). Its LayerNorm then linear map is
//!
//!   e = b + W (γ ⊙ (v − μ)/σ + β) = (b + W β) + (1/σ) · W_γ (v − μ),
//!   W_γ = W diag(γ),
//!
//! and W_γ (v − μ) sums, for each window value less μ, the columns of every
//! feature that reads it (a zero a shift let in reads as 0 − μ, as it does
//! in the features). The window is centred before the product, so a flat
//! patch (σ → 0, 1/σ up to 316) multiplies no cancellation error. So e needs one product of the window, (p + 2)² · c values
//! (3,468 at p = 32, c = 3), with a folded matrix, instead of one of the
//! 15,360 features: 4.4 times fewer multiply–adds, the same function. μ and
//! σ come from the window too, each value counted as often as features read
//! it. This is arithmetic on the trained weights, not another network: the
//! parity test holds the forward to burn's (and vit-pytorch's) logits.

use crate::gemm::{self, Kernel, Operands, PackedWeights};
use crate::lanes;

/// The image and its four shifts as (row, column) offsets of the pixel a
/// shifted copy reads (right, left, down, up; vit-pytorch's order).
pub(crate) const SHIFTS: [(isize, isize); 5] = [(0, 0), (0, -1), (0, 1), (-1, 0), (1, 0)];

/// LayerNorm's ε (burn's and PyTorch's default).
pub(crate) const EPSILON: f32 = 1e-5;

/// SPT's LayerNorm and linear map folded over each patch's window.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PatchEmbedding {
    patch: usize,
    channels: usize,
    /// Σ over the features reading each window value of γ_f · W_f,
    /// [(p + 2)² c][dim], packed.
    folded: PackedWeights,
    /// How many features read each window value, [(p + 2)² c].
    reads: Vec<f32>,
    /// b + W β, [dim].
    offset: Vec<f32>,
    /// Features of a patch, 5 p² c.
    features: f32,
}

impl PatchEmbedding {
    /// Fold a patch LayerNorm (γ, β over the 5 p² c features) and linear map
    /// (W [features][dim] row-major, b [dim]). Allocates. Values missing
    /// from a short slice count as zeros (a model built or loaded by this
    /// crate has every one).
    pub(crate) fn fold(
        patch: usize,
        channels: usize,
        gamma: &[f32],
        beta: &[f32],
        w: &[f32],
        bias: &[f32],
    ) -> Self {
        let (p, c, dim) = (patch, channels, bias.len());
        let features = 5 * p * p * c;
        let side = p + 2;
        let window = side * side * c;
        // Sums in f64: β W adds up 15,360 products.
        let mut folded = vec![0.0f64; window * dim];
        let mut reads = vec![0.0f32; window];
        let mut offset: Vec<f64> = bias.iter().map(|&b| f64::from(b)).collect();
        let mut f = 0;
        for py in 0..p {
            for px in 0..p {
                for (dy, dx) in SHIFTS {
                    let wy = (py as isize + dy + 1) as usize;
                    let wx = (px as isize + dx + 1) as usize;
                    for ch in 0..c {
                        let q = (wy * side + wx) * c + ch;
                        reads[q] += 1.0;
                        let (g, b) = (
                            f64::from(gamma.get(f).copied().unwrap_or(0.0)),
                            f64::from(beta.get(f).copied().unwrap_or(0.0)),
                        );
                        let row = w.get(f * dim..(f + 1) * dim).unwrap_or(&[]);
                        for (j, &wv) in row.iter().enumerate() {
                            let wv = f64::from(wv);
                            folded[q * dim + j] += g * wv;
                            offset[j] += b * wv;
                        }
                        f += 1;
                    }
                }
            }
        }
        let folded: Vec<f32> = folded.iter().map(|&v| v as f32).collect();
        PatchEmbedding {
            patch,
            channels,
            folded: PackedWeights::of(&folded, window, dim),
            reads,
            offset: offset.iter().map(|&v| v as f32).collect(),
            features: features as f32,
        }
    }

    /// Values of a patch's window, (p + 2)² c.
    pub(crate) fn window(&self) -> usize {
        (self.patch + 2) * (self.patch + 2) * self.channels
    }

    /// Copy patch (gy, gx)'s window out of a channel-major [c][s][s] image
    /// into `window` (row, column, channel order; zero outside the image).
    pub(crate) fn gather(&self, image: &[f32], s: usize, gy: usize, gx: usize, window: &mut [f32]) {
        let (p, c) = (self.patch, self.channels);
        let side = p + 2;
        // The window's columns inside the image, and the first one's x.
        let x_first = (gx * p).saturating_sub(1);
        let wx_first = x_first + 1 - gx * p;
        let wx_end = side.min(s + 1 - gx * p);
        for (wy, out) in window.chunks_exact_mut(side * c).take(side).enumerate() {
            out.fill(0.0);
            let Some(y) = (gy * p + wy).checked_sub(1).filter(|&y| y < s) else {
                continue;
            };
            let cols = wx_end.saturating_sub(wx_first);
            for ch in 0..c {
                let start = (ch * s + y) * s + x_first;
                let Some(src) = image.get(start..start + cols) else {
                    continue;
                };
                for (o, v) in out[wx_first * c + ch..].iter_mut().step_by(c).zip(src) {
                    *o = *v;
                }
            }
        }
    }

    /// Centre a patch's window on its features' mean, in place, and return
    /// 1/σ of the features (each window value counted as often as features
    /// read it).
    pub(crate) fn normalise(&self, window: &mut [f32]) -> f32 {
        let n = self.features;
        let mean = lanes::dot(window, &self.reads, |v, r| v * r) / n;
        for v in window.iter_mut() {
            *v -= mean;
        }
        let var = lanes::dot(window, &self.reads, |v, r| r * v * v) / n;
        1.0 / (var + EPSILON).sqrt()
    }

    /// Embeddings of `inv_sigma.len()` centred windows ([patches][window],
    /// from [`Self::normalise`]) into `tokens` ([patches][dim]). Real-time
    /// safe.
    pub(crate) fn embed(
        &self,
        kernel: Kernel,
        windows: &[f32],
        inv_sigma: &[f32],
        tokens: &mut [f32],
    ) {
        let dim = self.offset.len();
        let patches = inv_sigma.len();
        tokens[..patches * dim].fill(0.0);
        gemm::accumulate(
            kernel,
            Operands {
                x: windows,
                x_stride: self.window(),
                w: &self.folded,
                y: tokens,
                y_stride: dim,
                rows: patches,
            },
        );
        for (row, &inv) in tokens.chunks_exact_mut(dim).zip(inv_sigma) {
            for (e, o) in row.iter_mut().zip(&self.offset) {
                *e = o + inv * *e;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The folded embedding equals LayerNorm over the five shifted copies
    /// then the linear map, computed the plain way, on a small patch.
    /// Patch 3, 2 channels, width 4.
    const P: usize = 3;
    const C: usize = 2;
    const DIM: usize = 4;

    /// Deterministic values in [-d, 1 - d).
    fn val(i: usize, m: usize, d: f32) -> f32 {
        ((i * m) % 23) as f32 / 23.0 - d
    }

    /// A LayerNorm (γ, β) and linear map (W, b) of arbitrary values, and
    /// their fold.
    struct Fixture {
        beta: Vec<f32>,
        gamma: Vec<f32>,
        w: Vec<f32>,
        bias: Vec<f32>,
        emb: PatchEmbedding,
    }

    fn fixture() -> Fixture {
        let features = 5 * P * P * C;
        let gamma: Vec<f32> = (0..features).map(|i| 1.0 + val(i, 7, 0.5)).collect();
        let beta: Vec<f32> = (0..features).map(|i| val(i, 5, 0.5)).collect();
        let w: Vec<f32> = (0..features * DIM).map(|i| val(i, 11, 0.5)).collect();
        let bias: Vec<f32> = (0..DIM).map(|i| val(i, 3, 0.2)).collect();
        let emb = PatchEmbedding::fold(P, C, &gamma, &beta, &w, &bias);
        Fixture {
            beta,
            gamma,
            w,
            bias,
            emb,
        }
    }

    #[test]
    fn the_fold_equals_layer_norm_then_the_linear_map() {
        let (p, c, dim, s) = (P, C, DIM, 6);
        let features = 5 * p * p * c;
        let Fixture {
            gamma,
            beta,
            w,
            bias,
            emb,
        } = fixture();
        let image: Vec<f32> = (0..c * s * s).map(|i| val(i, 13, 0.0)).collect();
        for (gy, gx) in [(0, 0), (1, 0), (1, 1)] {
            // The plain way: the 5 p² c features, LayerNorm, W.
            let mut v = Vec::with_capacity(features);
            for py in 0..p {
                for px in 0..p {
                    for (dy, dx) in SHIFTS {
                        let (y, x) = ((gy * p + py) as isize + dy, (gx * p + px) as isize + dx);
                        for ch in 0..c {
                            let inside =
                                (0..s as isize).contains(&y) && (0..s as isize).contains(&x);
                            v.push(if inside {
                                image[(ch * s + y as usize) * s + x as usize]
                            } else {
                                0.0
                            });
                        }
                    }
                }
            }
            let mean = v.iter().sum::<f32>() / features as f32;
            let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f32>() / features as f32;
            let inv = 1.0 / (var + EPSILON).sqrt();
            let want: Vec<f32> = (0..dim)
                .map(|j| {
                    bias[j]
                        + (0..features)
                            .map(|f| ((v[f] - mean) * inv * gamma[f] + beta[f]) * w[f * dim + j])
                            .sum::<f32>()
                })
                .collect();
            let mut window = vec![0.0; emb.window()];
            emb.gather(&image, s, gy, gx, &mut window);
            let inv_sigma = [emb.normalise(&mut window)];
            assert!(
                (inv_sigma[0] - inv).abs() < 1e-4 * inv,
                "{inv_sigma:?} vs {inv}"
            );
            for kernel in [Kernel::Portable, Kernel::detect()] {
                let mut got = vec![0.0; dim];
                emb.embed(kernel, &window, &inv_sigma, &mut got);
                for (g, e) in got.iter().zip(&want) {
                    assert!(
                        (g - e).abs() < 1e-4,
                        "patch ({gy}, {gx}): {got:?} vs {want:?}"
                    );
                }
            }
        }
    }

    /// A flat patch has σ = 0 (1/σ ≈ 316): its embedding is b + Wβ, with
    /// no cancellation error blown up by the scale.
    #[test]
    fn a_flat_patch_embeds_to_the_bias_and_beta_term() {
        let (c, dim, s) = (C, DIM, 9);
        let features = 5 * P * P * C;
        let Fixture {
            beta, w, bias, emb, ..
        } = fixture();
        let image = vec![0.3f32; c * s * s];
        let mut window = vec![0.0; emb.window()];
        // Patch (1, 1): its window and every shift stay inside the image.
        emb.gather(&image, s, 1, 1, &mut window);
        let inv_sigma = [emb.normalise(&mut window)];
        assert!(inv_sigma[0] > 300.0, "{inv_sigma:?}");
        let mut got = vec![0.0; dim];
        emb.embed(Kernel::detect(), &window, &inv_sigma, &mut got);
        for (j, g) in got.iter().enumerate() {
            let want = bias[j] + (0..features).map(|f| beta[f] * w[f * dim + j]).sum::<f32>();
            assert!((g - want).abs() < 1e-4, "{j}: {g} vs {want}");
        }
    }
}
