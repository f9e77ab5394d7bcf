//! A live camera through Video4Linux2 (feature `v4l2`, Linux only), with the
//! pure-Rust `linuxvideo` crate: the GelSight Mini is a UVC camera.

use super::{CameraError, CameraFrame, GelSightCamera};
use gentlegrip_core::{ImageSpec, Time};
use linuxvideo::Device;
use linuxvideo::format::{PixFormat, PixelFormat};
use linuxvideo::stream::ReadStream;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A V4L2 capture device streaming YUYV frames of one size, turned into RGB
/// (BT.601, full range). The device must offer YUYV at the size asked for
/// (the GelSight Mini offers several sizes; pick one with `v4l2-ctl
/// --list-formats-ext`); another size is refused rather than rescaled.
pub struct V4l2Camera {
    path: PathBuf,
    stream: ReadStream,
    spec: ImageSpec,
    started: Instant,
    sequence: u64,
}

impl V4l2Camera {
    /// Open `device` (e.g. `/dev/video0`) for `width × height` YUYV frames.
    pub fn open(device: &Path, width: usize, height: usize) -> Result<Self, CameraError> {
        let io = |source| CameraError::Io {
            path: device.to_path_buf(),
            source,
        };
        let dim = |v: usize| u32::try_from(v).unwrap_or(u32::MAX);
        let capture = Device::open(device)
            .map_err(io)?
            .video_capture(PixFormat::new(dim(width), dim(height), PixelFormat::YUYV))
            .map_err(io)?;
        let f = capture.format();
        if f.pixel_format() != PixelFormat::YUYV {
            return Err(CameraError::Format {
                path: device.to_path_buf(),
                why: format!("the device offers {:?}, not YUYV", f.pixel_format()),
            });
        }
        let (w, h) = (f.width() as usize, f.height() as usize);
        if (w, h) != (width, height) {
            return Err(CameraError::WrongSize {
                path: device.to_path_buf(),
                width,
                height,
                got_width: w,
                got_height: h,
            });
        }
        let stream = capture.into_stream().map_err(io)?;
        Ok(V4l2Camera {
            path: device.to_path_buf(),
            stream,
            spec: ImageSpec {
                width,
                height,
                channels: 3,
            },
            started: Instant::now(),
            sequence: 0,
        })
    }
}

impl GelSightCamera for V4l2Camera {
    fn image_spec(&self) -> ImageSpec {
        self.spec
    }

    fn next_frame(&mut self, rgb: &mut [u8]) -> Result<Option<CameraFrame>, CameraError> {
        let expected = self.spec.bytes();
        if rgb.len() != expected {
            return Err(CameraError::Buffer {
                expected,
                got: rgb.len(),
            });
        }
        let pixels = self.spec.width * self.spec.height;
        let filled = self
            .stream
            .dequeue(|buf| {
                if buf.len() < 2 * pixels {
                    return Ok(false);
                }
                yuyv_to_rgb(&buf[..2 * pixels], rgb);
                Ok(true)
            })
            .map_err(|source| CameraError::Io {
                path: self.path.clone(),
                source,
            })?;
        if !filled {
            return Err(CameraError::Format {
                path: self.path.clone(),
                why: "a frame shorter than its size".into(),
            });
        }
        let stamp = Time::from_secs_f64(self.started.elapsed().as_secs_f64());
        let sequence = self.sequence;
        self.sequence += 1;
        Ok(Some(CameraFrame { stamp, sequence }))
    }
}

/// YUYV (Y0 U Y1 V per two pixels) to RGB, BT.601 full range.
fn yuyv_to_rgb(yuyv: &[u8], rgb: &mut [u8]) {
    for (quad, out) in yuyv.chunks_exact(4).zip(rgb.chunks_exact_mut(6)) {
        let (u, v) = (f32::from(quad[1]) - 128.0, f32::from(quad[3]) - 128.0);
        for (k, y) in [quad[0], quad[2]].into_iter().enumerate() {
            let y = f32::from(y);
            let px = [
                y + 1.402 * v,
                y - 0.344_136 * u - 0.714_136 * v,
                y + 1.772 * u,
            ];
            for (o, c) in out[3 * k..3 * k + 3].iter_mut().zip(px) {
                *o = c.round().clamp(0.0, 255.0) as u8;
            }
        }
    }
}
