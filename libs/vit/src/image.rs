//! From a camera frame to the network's input: bilinear resampling of an RGB
//! frame (row-major, 3 bytes a pixel) onto the model's square, channel-major
//! grid with values 0–1.
//!
//! - [`FrameResizer`]: the paper's preprocessing, as torchvision's
//!   `Resize(side)` then `CenterCrop(side)` does it — the shorter side scaled
//!   to `side`, the longer cropped about the centre (a 320 × 240 GelSight
//!   Mini frame: scaled by 224/240 to 298.7 × 224, the middle 224 columns
//!   kept). The sample tables are built once; [`FrameResizer::resize`]
//!   allocates nothing, so it can run in the control tick.
//! - [`random_resized_crop`]: the training augmentation (torchvision's
//!   `RandomResizedCrop` with its defaults: area 8–100 %, aspect 3/4–4/3,
//!   ten tries then the centre) and an optional horizontal flip.
//!
//! Sampling is at pixel centres (`align_corners = False`), edges clamped
//! to the image. Not torchvision to the letter (docs/design-notes.md): it
//! truncates the resized width and rounds the crop's start (≈ 0.3 px apart
//! from ours on a 320 × 240 frame) and antialiases a downscale; its random
//! crop clamps at the crop's edges, ours at the image's.

use crate::error::VitError;
use rand::{Rng, RngExt};

/// One output coordinate's two source indices and the weight of the second.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Tap {
    lo: usize,
    hi: usize,
    w: f32,
}

/// Taps of `out` samples covering `[start, start + extent)` of a source axis of `len` pixels.
fn taps(out: usize, start: f64, extent: f64, len: usize) -> impl Iterator<Item = Tap> {
    let scale = extent / out as f64;
    let last = len.saturating_sub(1) as f64;
    (0..out).map(move |i| {
        let x = (start + (i as f64 + 0.5) * scale - 0.5).clamp(0.0, last);
        let lo = x.floor();
        Tap {
            lo: lo as usize,
            hi: (lo as usize + 1).min(len.saturating_sub(1)),
            w: (x - lo) as f32,
        }
    })
}

/// Resample the window of `rgb` given by the column and row taps into `out`
/// (channel-major, `cols.len()` wide), values 0–1.
fn resample(rgb: &[u8], width: usize, cols: &[Tap], rows: &[Tap], flip: bool, out: &mut [f32]) {
    let (w, h) = (cols.len(), rows.len());
    let px = |x: usize, y: usize, c: usize| f32::from(rgb[(y * width + x) * 3 + c]);
    for (y, r) in rows.iter().enumerate() {
        for (x, col) in cols.iter().enumerate() {
            let ox = if flip { w - 1 - x } else { x };
            for c in 0..3 {
                let top = px(col.lo, r.lo, c) * (1.0 - col.w) + px(col.hi, r.lo, c) * col.w;
                let bottom = px(col.lo, r.hi, c) * (1.0 - col.w) + px(col.hi, r.hi, c) * col.w;
                out[(c * h + y) * w + ox] = (top * (1.0 - r.w) + bottom * r.w) / 255.0;
            }
        }
    }
}

/// The paper's preprocessing of frames of one size (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct FrameResizer {
    width: usize,
    height: usize,
    side: usize,
    cols: Vec<Tap>,
    rows: Vec<Tap>,
}

impl FrameResizer {
    /// For `width` × `height` RGB frames onto a `side` × `side` input. Allocates.
    pub fn new(width: usize, height: usize, side: usize) -> Result<Self, VitError> {
        if width == 0 || height == 0 || side == 0 || width > 1 << 14 || height > 1 << 14 {
            return Err(VitError::Architecture(format!(
                "cannot resize a {width} × {height} frame to {side} × {side}"
            )));
        }
        // Resize(side): the shorter side becomes `side`; then the centred
        // `side` × `side` window of the resized image, in source pixels.
        let short = width.min(height) as f64;
        let window = short; // the crop spans `side` resized pixels = the short side
        let x0 = 0.5 * (width as f64 - window);
        let y0 = 0.5 * (height as f64 - window);
        Ok(FrameResizer {
            width,
            height,
            side,
            cols: taps(side, x0, window, width).collect(),
            rows: taps(side, y0, window, height).collect(),
        })
    }

    /// Values of one input image: 3 × side².
    pub fn input_len(&self) -> usize {
        3 * self.side * self.side
    }

    /// The frame size this resizer takes, (width, height) px.
    pub fn frame_size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// Resize and crop `rgb` (row-major, 3 bytes a pixel) into `out`
    /// (channel-major, values 0–1). Wrong lengths are errors. Real-time
    /// safe: no allocation.
    pub fn resize(&self, rgb: &[u8], out: &mut [f32]) -> Result<(), VitError> {
        if rgb.len() != self.width * self.height * 3 {
            return Err(VitError::FrameLength {
                len: rgb.len(),
                width: self.width,
                height: self.height,
            });
        }
        if out.len() != self.input_len() {
            return Err(VitError::ImageLength {
                len: out.len(),
                expected: self.input_len(),
            });
        }
        resample(rgb, self.width, &self.cols, &self.rows, false, out);
        Ok(())
    }
}

/// torchvision's `RandomResizedCrop(side)` (area 8–100 % of the image,
/// aspect ratio 3/4–4/3 drawn log-uniformly, ten tries, else the largest
/// centred window in range) of a square `side` × `side` RGB image (row-major,
/// 3 bytes a pixel), flipped left–right when `flip`, into `out`
/// (channel-major, values 0–1, `3 × side²`). Allocates its two tap tables.
pub fn random_resized_crop(
    rgb: &[u8],
    side: usize,
    flip: bool,
    rng: &mut impl Rng,
    out: &mut [f32],
) -> Result<(), VitError> {
    if rgb.len() != side * side * 3 {
        return Err(VitError::FrameLength {
            len: rgb.len(),
            width: side,
            height: side,
        });
    }
    if out.len() != 3 * side * side {
        return Err(VitError::ImageLength {
            len: out.len(),
            expected: 3 * side * side,
        });
    }
    let s = side as f64;
    let area = s * s;
    let (lo, hi) = ((3.0f64 / 4.0).ln(), (4.0f64 / 3.0).ln());
    let mut window = None;
    for _ in 0..10 {
        let target = area * rng.random_range(0.08..=1.0);
        let ratio = rng.random_range(lo..=hi).exp();
        let (w, h) = (
            (target * ratio).sqrt().round(),
            (target / ratio).sqrt().round(),
        );
        if w >= 1.0 && h >= 1.0 && w <= s && h <= s {
            let x0 = rng.random_range(0.0..=s - w).floor();
            let y0 = rng.random_range(0.0..=s - h).floor();
            window = Some((x0, y0, w, h));
            break;
        }
    }
    // A square image always fits its centre: the fallback of torchvision.
    let (x0, y0, w, h) = window.unwrap_or((0.0, 0.0, s, s));
    let cols: Vec<Tap> = taps(side, x0, w, side).collect();
    let rows: Vec<Tap> = taps(side, y0, h, side).collect();
    resample(rgb, side, &cols, &rows, flip, out);
    Ok(())
}

/// The frame's centred square resized to `side` as bytes (row-major RGB):
/// how the training set stores frames, so an epoch's augmentation starts
/// from the paper's 224 × 224 image. Allocates the result.
pub fn resized_bytes(resizer: &FrameResizer, rgb: &[u8]) -> Result<Vec<u8>, VitError> {
    let mut chw = vec![0.0f32; resizer.input_len()];
    resizer.resize(rgb, &mut chw)?;
    let mut out = vec![0u8; chw.len()];
    channel_major_to_bytes(&chw, &mut out);
    Ok(out)
}

/// Row-major RGB bytes (`rgb`, 3 per pixel) into the network's input:
/// channel-major [3][pixels] values 0–1 (`out`, as long as `rgb`; extra
/// values on either side are left alone). Real-time safe.
pub fn bytes_to_channel_major(rgb: &[u8], out: &mut [f32]) {
    let n = rgb.len().min(out.len()) / 3;
    for (i, px) in rgb.chunks_exact(3).take(n).enumerate() {
        for (c, &v) in px.iter().enumerate() {
            out[c * n + i] = f32::from(v) / 255.0;
        }
    }
}

/// The inverse of [`bytes_to_channel_major`], rounded to the nearest byte
/// and clamped to 0–255.
pub fn channel_major_to_bytes(chw: &[f32], out: &mut [u8]) {
    let n = chw.len().min(out.len()) / 3;
    for (i, px) in out.chunks_exact_mut(3).take(n).enumerate() {
        for (c, v) in px.iter_mut().enumerate() {
            *v = (chw[c * n + i] * 255.0).round().clamp(0.0, 255.0) as u8;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn frame(w: usize, h: usize) -> Vec<u8> {
        (0..w * h)
            .flat_map(|i| {
                let (x, y) = (i % w, i / w);
                [(x % 256) as u8, (y % 256) as u8, ((x + y) % 256) as u8]
            })
            .collect()
    }

    #[test]
    fn resizing_to_the_same_square_is_the_identity_and_a_wide_frame_keeps_its_centre() {
        let f = frame(8, 8);
        let r = FrameResizer::new(8, 8, 8).unwrap();
        let mut out = vec![0.0; r.input_len()];
        r.resize(&f, &mut out).unwrap();
        for y in 0..8 {
            for x in 0..8 {
                assert!((out[y * 8 + x] - x as f32 / 255.0).abs() < 1e-6);
                assert!((out[64 + y * 8 + x] - y as f32 / 255.0).abs() < 1e-6);
            }
        }
        // 16 × 8 onto 8: no scaling, the middle 8 columns (4..12).
        let wide = frame(16, 8);
        let r = FrameResizer::new(16, 8, 8).unwrap();
        r.resize(&wide, &mut out).unwrap();
        assert!((out[0] - 4.0 / 255.0).abs() < 1e-6);
        assert!((out[7] - 11.0 / 255.0).abs() < 1e-6);
        // 320 × 240 onto 224: the first output column samples near x = 40.
        let big = frame(320, 240);
        let r = FrameResizer::new(320, 240, 224).unwrap();
        let mut out = vec![0.0; r.input_len()];
        r.resize(&big, &mut out).unwrap();
        let x_first = out[0] * 255.0;
        assert!((x_first - 40.0).abs() < 0.6, "{x_first}");
    }

    #[test]
    fn wrong_lengths_are_errors() {
        let r = FrameResizer::new(320, 240, 224).unwrap();
        let mut out = vec![0.0; r.input_len()];
        assert!(matches!(
            r.resize(&[0; 10], &mut out),
            Err(VitError::FrameLength { len: 10, .. })
        ));
        assert!(matches!(
            r.resize(&frame(320, 240), &mut out[..5]),
            Err(VitError::ImageLength { len: 5, .. })
        ));
        assert!(FrameResizer::new(0, 240, 224).is_err());
    }

    #[test]
    fn a_random_crop_stays_in_range_and_a_flip_mirrors() {
        let side = 16;
        let img = frame(side, side);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut a = vec![0.0; 3 * side * side];
        for _ in 0..20 {
            random_resized_crop(&img, side, false, &mut rng, &mut a).unwrap();
            assert!(a.iter().all(|v| (0.0..=1.0).contains(v)));
            // Column values (channel 0 = x) do not decrease left to right.
            assert!((1..side).all(|x| a[x] >= a[x - 1] - 1e-6));
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let mut b = vec![0.0; 3 * side * side];
        random_resized_crop(&img, side, true, &mut rng, &mut b).unwrap();
        assert!((1..side).all(|x| b[x] <= b[x - 1] + 1e-6));
    }

    #[test]
    fn bytes_and_channel_major_values_round_trip() {
        let rgb: Vec<u8> = (0..4 * 3).map(|i| (i * 20) as u8).collect();
        let mut chw = vec![0.0f32; 12];
        bytes_to_channel_major(&rgb, &mut chw);
        // Pixel 1's green is byte 4, channel 1's second value.
        assert!((chw[4 + 1] - 80.0 / 255.0).abs() < 1e-7);
        let mut back = vec![0u8; 12];
        channel_major_to_bytes(&chw, &mut back);
        assert_eq!(back, rgb);
    }
}
