//! From a camera frame to the encoder's input: luma, averaged over blocks,
//! less the untouched gel's, scaled. Allocation-free.

use crate::arch::Architecture;
use crate::error::PsiError;

/// Grey levels per unit of encoder input: a contact darkens or brightens the
/// gel by tens of levels, so inputs are of order one.
pub const LEVELS_PER_UNIT: f32 = 64.0;

/// The frame's luma (ITU-R BT.601 weights) averaged over `downsample`²
/// blocks into `out` (`image_width` × `image_height`, row-major). The frame
/// (`width` × `height` RGB) must be exactly `downsample` times the input.
pub fn block_luma(
    arch: &Architecture,
    rgb: &[u8],
    width: usize,
    height: usize,
    out: &mut [f32],
) -> Result<(), PsiError> {
    let (d, w, h) = (arch.downsample, arch.image_width, arch.image_height);
    if width != w * d || height != h * d {
        return Err(PsiError::Size {
            what: "camera frame (pixels)",
            got: width * height,
            want: w * d * h * d,
        });
    }
    if rgb.len() != width * height * 3 {
        return Err(PsiError::Size {
            what: "camera frame (bytes)",
            got: rgb.len(),
            want: width * height * 3,
        });
    }
    if out.len() != w * h {
        return Err(PsiError::Size {
            what: "encoder input",
            got: out.len(),
            want: w * h,
        });
    }
    out.fill(0.0);
    for y in 0..height {
        let row = &rgb[y * width * 3..(y + 1) * width * 3];
        let o = &mut out[(y / d) * w..(y / d + 1) * w];
        for (x, px) in row.chunks_exact(3).enumerate() {
            o[x / d] +=
                0.299 * f32::from(px[0]) + 0.587 * f32::from(px[1]) + 0.114 * f32::from(px[2]);
        }
    }
    let n = (d * d) as f32;
    out.iter_mut().for_each(|v| *v /= n);
    Ok(())
}

/// The encoder's input in place: `grey` (from [`block_luma`]) less the
/// untouched gel's `reference`, in units of [`LEVELS_PER_UNIT`].
pub fn against_reference(grey: &mut [f32], reference: &[f32]) -> Result<(), PsiError> {
    if grey.len() != reference.len() {
        return Err(PsiError::Size {
            what: "reference image",
            got: reference.len(),
            want: grey.len(),
        });
    }
    for (g, r) in grey.iter_mut().zip(reference) {
        *g = (*g - r) / LEVELS_PER_UNIT;
    }
    Ok(())
}
