//! Reading GelSight frames from a real sensor or a recording, so the marker
//! tracker and the features run on real frames as on simulated ones.
//!
//! - [`GelSightCamera`]: the one trait a frame source implements.
//! - [`PngFolder`]: a folder of PNG frames (a recording), in file-name order.
//! - `V4l2Camera` (feature `v4l2`, Linux): a live GelSight Mini, or any UVC
//!   camera, through Video4Linux2 with the pure-Rust `linuxvideo` crate.
//! - [`write_png`]: one RGB frame to a PNG file (what `gentlegrip render` writes).
//!
//! A camera read blocks until a frame arrives and may allocate (decoding):
//! it belongs on its own thread, handing frames to the control tick through
//! `gentlegrip_core::handoff`, never in the tick itself.

mod png_folder;
#[cfg(all(feature = "v4l2", target_os = "linux"))]
mod v4l2;

pub use png_folder::{MAX_PNG_BYTES, PngFolder, write_png};
#[cfg(all(feature = "v4l2", target_os = "linux"))]
pub use v4l2::V4l2Camera;

use gentlegrip_core::{ErrorKind, ImageSpec, Time};
use std::path::PathBuf;

/// One frame's metadata.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CameraFrame {
    /// When the frame was taken, on the source's clock.
    pub stamp: Time,
    /// Frame counter from 0.
    pub sequence: u64,
}

/// A source of RGB frames of one size.
pub trait GelSightCamera: Send {
    /// Size of every frame (3 channels, RGB, 8 bits each).
    fn image_spec(&self) -> ImageSpec;
    /// Read the next frame into `rgb` (`image_spec().bytes()` long). `Ok(None)`
    /// when a recording has ended. Blocking; not real-time safe.
    fn next_frame(&mut self, rgb: &mut [u8]) -> Result<Option<CameraFrame>, CameraError>;
}

/// Why a frame could not be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CameraError {
    /// Reading a file or the device failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or device.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A file or frame in a format we do not read.
    #[error("{path}: {why}")]
    Format {
        /// The file or device.
        path: PathBuf,
        /// What is wrong with it.
        why: String,
    },
    /// A frame of another size than the source's first.
    #[error("{path}: frame of {got_width} × {got_height} where {width} × {height} was expected")]
    WrongSize {
        /// The file or device.
        path: PathBuf,
        /// Width expected, pixels.
        width: usize,
        /// Height expected, pixels.
        height: usize,
        /// Width found.
        got_width: usize,
        /// Height found.
        got_height: usize,
    },
    /// The output buffer's length is not the frame's.
    #[error("output buffer of {got} bytes where {expected} were expected")]
    Buffer {
        /// Bytes expected.
        expected: usize,
        /// Bytes given.
        got: usize,
    },
    /// A folder with no frame in it.
    #[error("{path}: no .png frame in this folder")]
    Empty {
        /// The folder.
        path: PathBuf,
    },
}

impl CameraError {
    /// What kind of failure this is, for a generic caller to act on.
    pub fn kind(&self) -> ErrorKind {
        match self {
            CameraError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
                ErrorKind::Disconnected
            }
            CameraError::Io { .. } => ErrorKind::Bus,
            CameraError::Format { .. } | CameraError::WrongSize { .. } => ErrorKind::InvalidData,
            CameraError::Buffer { .. } | CameraError::Empty { .. } => ErrorKind::OutOfRange,
        }
    }
}
