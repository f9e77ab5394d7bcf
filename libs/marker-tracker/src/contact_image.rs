//! What a frame shows of the contact as a picture, against the no-contact
//! reference: the fraction of the frame in contact and the entropy of the
//! difference. Both work on grey frames of any source.
//!
//! - **Contact fraction.** The frame is cut into `block_px` squares; a block is
//!   in contact when the mean absolute difference of its pixels from the
//!   reference exceeds `threshold` grey levels. Averaging over a block keeps
//!   camera noise (a few grey levels per pixel) and single moved markers from
//!   counting; the contact's shading changes whole blocks. The fraction is
//!   blocks in contact over all blocks (LSDS `area`, a fraction of the frame).
//! - **Entropy.** The Shannon entropy, in bits, of the histogram of per-pixel
//!   absolute differences |I − I_ref| (256 bins): near the noise's own entropy at
//!   no contact, rising as the contact spreads the differences. LSDS's `ent`
//!   column is not defined by its authors and its scale (tens to thousands)
//!   is not a Shannon entropy of 8-bit values, so ours is not that column.

use crate::error::TrackError;
use crate::frame::GreyFrame;

/// Settings of [`ContactImage`], with units and defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactImageConfig {
    /// Side of the square blocks the contact is judged on, pixels (default 8).
    pub block_px: usize,
    /// Mean absolute difference above which a block is in contact, grey levels (default 6).
    pub threshold: f64,
}

impl Default for ContactImageConfig {
    fn default() -> Self {
        ContactImageConfig {
            block_px: 8,
            threshold: 6.0,
        }
    }
}

/// A frame's contact measures.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactImage {
    /// Fraction of the frame's blocks in contact, in [0, 1].
    pub fraction: f64,
    /// Shannon entropy of |I − I_ref|, bits, in [0, 8].
    pub entropy_bits: f64,
}

impl ContactImage {
    /// Measure `frame` against `reference` (same size). Allocation-free.
    pub fn measure(
        reference: &GreyFrame<'_>,
        frame: &GreyFrame<'_>,
        cfg: &ContactImageConfig,
    ) -> Result<ContactImage, TrackError> {
        let (w, h) = (reference.width(), reference.height());
        if frame.width() != w || frame.height() != h {
            return Err(TrackError::WrongSize {
                width: w,
                height: h,
                expected: w * h,
                got: frame.width() * frame.height(),
            });
        }
        let (r, f) = (reference.pixels(), frame.pixels());
        let mut histogram = [0u32; 256];
        for (a, b) in r.iter().zip(f) {
            histogram[a.abs_diff(*b) as usize] += 1;
        }
        let n = (w * h) as f64;
        let entropy_bits = histogram
            .iter()
            .filter(|&&c| c > 0)
            .map(|&c| {
                let p = c as f64 / n;
                -p * p.log2()
            })
            .sum();
        let b = cfg.block_px.max(1);
        let (mut blocks, mut touching) = (0usize, 0usize);
        for by in (0..h).step_by(b) {
            for bx in (0..w).step_by(b) {
                let (x1, y1) = ((bx + b).min(w), (by + b).min(h));
                let mut sum = 0u64;
                for y in by..y1 {
                    let row = y * w;
                    for x in bx..x1 {
                        sum += u64::from(r[row + x].abs_diff(f[row + x]));
                    }
                }
                let mean = sum as f64 / ((x1 - bx) * (y1 - by)) as f64;
                blocks += 1;
                touching += usize::from(mean > cfg.threshold);
            }
        }
        Ok(ContactImage {
            fraction: touching as f64 / blocks as f64,
            entropy_bits,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_changed_quarter_is_a_quarter_and_raises_the_entropy() {
        let (w, h) = (64, 32);
        let reference = vec![100u8; w * h];
        let mut frame = reference.clone();
        // The left half of the top half changes by 40 levels with a ramp.
        for y in 0..h / 2 {
            for x in 0..w / 2 {
                frame[y * w + x] = 140 + (x % 7) as u8;
            }
        }
        let cfg = ContactImageConfig::default();
        let r = GreyFrame::new(w, h, &reference).unwrap();
        let same = ContactImage::measure(&r, &r, &cfg).unwrap();
        assert_eq!(same, ContactImage::default());
        let f = GreyFrame::new(w, h, &frame).unwrap();
        let m = ContactImage::measure(&r, &f, &cfg).unwrap();
        assert!((m.fraction - 0.25).abs() < 1e-12, "{m:?}");
        assert!(m.entropy_bits > 1.0, "{m:?}");
        let other = vec![0u8; 10 * 10];
        let o = GreyFrame::new(10, 10, &other).unwrap();
        assert!(matches!(
            ContactImage::measure(&r, &o, &cfg),
            Err(TrackError::WrongSize { .. })
        ));
    }
}
