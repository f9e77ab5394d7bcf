//! A recording as a folder of PNG frames, and writing one frame as a PNG.

use super::{CameraError, CameraFrame, GelSightCamera};
use gentlegrip_core::read_capped::read_bytes;
use gentlegrip_core::{ImageSpec, Time};
use std::fs::File;
use std::io::{BufWriter, Cursor};
use std::path::{Path, PathBuf};

/// Largest PNG file read, and largest decoded frame, in bytes (64 MiB): a
/// clear error instead of exhausting memory on a huge or hostile file.
pub const MAX_PNG_BYTES: u64 = 64 << 20;

/// The frames of a folder, `*.png` in file-name order (name them with
/// zero-padded numbers), stamped at `rate_hz` from 0. Grey, grey + alpha and
/// RGBA frames are turned into RGB (alpha dropped, grey repeated); 16-bit
/// frames keep their high byte. Every frame must have the first one's size.
#[derive(Debug)]
pub struct PngFolder {
    files: Vec<PathBuf>,
    next: usize,
    period: Time,
    spec: ImageSpec,
    scratch: Vec<u8>,
}

impl PngFolder {
    /// Open `folder`, list its frames and read the first one's size.
    pub fn open(folder: &Path, rate_hz: f64) -> Result<Self, CameraError> {
        let io = |source| CameraError::Io {
            path: folder.to_path_buf(),
            source,
        };
        let mut files: Vec<PathBuf> = std::fs::read_dir(folder)
            .map_err(io)?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("png")))
            .collect();
        files.sort();
        let first = files.first().ok_or_else(|| CameraError::Empty {
            path: folder.to_path_buf(),
        })?;
        let (width, height, _) = read_png(first, &mut Vec::new())?;
        let rate_hz = if rate_hz.is_finite() && rate_hz > 0.0 {
            rate_hz
        } else {
            return Err(CameraError::Format {
                path: folder.to_path_buf(),
                why: format!("frame rate {rate_hz} Hz is not positive"),
            });
        };
        Ok(PngFolder {
            files,
            next: 0,
            period: Time::period_of_hz(rate_hz),
            spec: ImageSpec {
                width,
                height,
                channels: 3,
            },
            scratch: Vec::new(),
        })
    }

    /// Frames in the folder.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// Whether the folder has no frame (never true for an opened folder).
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// Width of the frames, pixels.
    pub fn image_spec_width(&self) -> usize {
        self.spec.width
    }

    /// The frame files, in reading order.
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }
}

impl GelSightCamera for PngFolder {
    fn image_spec(&self) -> ImageSpec {
        self.spec
    }

    fn next_frame(&mut self, rgb: &mut [u8]) -> Result<Option<CameraFrame>, CameraError> {
        if rgb.len() != self.spec.bytes() {
            return Err(CameraError::Buffer {
                expected: self.spec.bytes(),
                got: rgb.len(),
            });
        }
        let Some(path) = self.files.get(self.next) else {
            return Ok(None);
        };
        let (w, h, channels) = read_png(path, &mut self.scratch)?;
        if (w, h) != (self.spec.width, self.spec.height) {
            return Err(CameraError::WrongSize {
                path: path.clone(),
                width: self.spec.width,
                height: self.spec.height,
                got_width: w,
                got_height: h,
            });
        }
        for (out, px) in rgb
            .chunks_exact_mut(3)
            .zip(self.scratch.chunks_exact(channels))
        {
            match channels {
                1 | 2 => out.fill(px[0]),
                _ => out.copy_from_slice(&px[..3]),
            }
        }
        let sequence = self.next as u64;
        self.next += 1;
        Ok(Some(CameraFrame {
            stamp: Time::from_nanos(self.period.as_nanos().saturating_mul(sequence)),
            sequence,
        }))
    }
}

/// Decode `path` into `pixels` as 8-bit samples; returns width, height and
/// channels per pixel (1 grey, 2 grey + alpha, 3 RGB, 4 RGBA).
fn read_png(path: &Path, pixels: &mut Vec<u8>) -> Result<(usize, usize, usize), CameraError> {
    let format = |why: String| CameraError::Format {
        path: path.to_path_buf(),
        why,
    };
    // Read with a cap first: a path to an endless device is an error, not a hang.
    let bytes = read_bytes(path, MAX_PNG_BYTES).map_err(|source| CameraError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mut decoder = png::Decoder::new_with_limits(
        Cursor::new(bytes),
        png::Limits {
            bytes: MAX_PNG_BYTES as usize,
        },
    );
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder
        .read_info()
        .map_err(|e| format(format!("not a PNG we can read: {e}")))?;
    let bytes = reader
        .output_buffer_size()
        .ok_or_else(|| format("frame too large".into()))?;
    pixels.resize(bytes, 0);
    let info = reader
        .next_frame(pixels)
        .map_err(|e| format(format!("cannot decode: {e}")))?;
    let channels = info.color_type.samples();
    pixels.truncate(info.width as usize * info.height as usize * channels);
    Ok((info.width as usize, info.height as usize, channels))
}

/// Write one RGB frame (`width × height × 3` bytes, row-major) to `path` as PNG.
pub fn write_png(path: &Path, width: usize, height: usize, rgb: &[u8]) -> Result<(), CameraError> {
    let io = |source| CameraError::Io {
        path: path.to_path_buf(),
        source,
    };
    if rgb.len() != width * height * 3 {
        return Err(CameraError::Buffer {
            expected: width * height * 3,
            got: rgb.len(),
        });
    }
    let format = |e: png::EncodingError| CameraError::Format {
        path: path.to_path_buf(),
        why: e.to_string(),
    };
    let dims = |v: usize| {
        u32::try_from(v).map_err(|_| CameraError::Format {
            path: path.to_path_buf(),
            why: format!("size {v} px does not fit a PNG"),
        })
    };
    let file = File::create(path).map_err(io)?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), dims(width)?, dims(height)?);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(format)?;
    writer.write_image_data(rgb).map_err(format)?;
    writer.finish().map_err(format)
}
