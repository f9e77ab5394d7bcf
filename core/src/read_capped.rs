//! Reading user files with a size cap.
//!
//! Every file a person hands gentlegrip (pipelines, catalogs, scenarios,
//! calibrations, weights, architecture JSON, recorded CSV data) is read through
//! here, so that a path to an endless device (`/dev/zero`, `/dev/urandom`) or a
//! huge file by mistake is an error after at most the cap, instead of filling
//! memory and never returning. The caps are per kind of file and sit far above
//! any real one (the largest file in the repository and its data today: a
//! 0.5 MB BTS3 CSV; the trained detector's weights: 88 KB).
//!
//! The errors are [`std::io::Error`]s of kind [`std::io::ErrorKind::FileTooLarge`]
//! carrying a [`TooLarge`], so each caller's existing I/O error, which names the
//! file, reports them unchanged.

use std::io::{self, Read};
use std::path::Path;

/// Cap of a text file written by hand or by a tool (pipeline, catalog, scenario,
/// calibration JSON, detector architecture JSON): 16 MiB, over a thousand times
/// the largest built-in one.
pub const CONFIG_FILE_MAX_BYTES: u64 = 16 * 1024 * 1024;

/// Cap of a recorded data file (calibration session CSV, BTS3 CSV): 256 MiB,
/// room for hours of 100 Hz multi-sensor recording as text.
pub const DATA_FILE_MAX_BYTES: u64 = 256 * 1024 * 1024;

/// Cap of a weights file: 256 MiB, above the largest network the detector's
/// architecture bounds allow (about 60 MB of f32 parameters).
pub const WEIGHTS_FILE_MAX_BYTES: u64 = 256 * 1024 * 1024;

/// A file holds more bytes than its kind may.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error(
    "larger than {} MiB, the most a file of this kind may hold (a device such as /dev/zero never ends)",
    limit_bytes / (1024 * 1024)
)]
pub struct TooLarge {
    /// The cap that was exceeded, bytes.
    pub limit_bytes: u64,
}

impl TooLarge {
    fn into_io(self) -> io::Error {
        io::Error::new(io::ErrorKind::FileTooLarge, self)
    }
}

/// Read everything from `reader`, or fail with [`TooLarge`] once more than
/// `limit_bytes` arrive (it reads at most `limit_bytes + 1` bytes).
pub fn read_capped(reader: impl Read, limit_bytes: u64) -> io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    reader
        .take(limit_bytes.saturating_add(1))
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit_bytes {
        return Err(TooLarge { limit_bytes }.into_io());
    }
    Ok(bytes)
}

/// The bytes of the file at `path`, at most `limit_bytes` of them. A regular
/// file known to be larger fails before any read.
pub fn read_bytes(path: &Path, limit_bytes: u64) -> io::Result<Vec<u8>> {
    let file = std::fs::File::open(path)?;
    if file
        .metadata()
        .is_ok_and(|m| m.is_file() && m.len() > limit_bytes)
    {
        return Err(TooLarge { limit_bytes }.into_io());
    }
    read_capped(file, limit_bytes)
}

/// The text of the file at `path` (UTF-8), at most `limit_bytes` bytes.
pub fn read_text(path: &Path, limit_bytes: u64) -> io::Result<String> {
    String::from_utf8(read_bytes(path, limit_bytes)?)
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidData, "not UTF-8 text"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_endless_reader_is_cut_at_the_cap() {
        let e = read_capped(io::repeat(0), 1024).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::FileTooLarge);
        let cap = e.get_ref().and_then(|i| i.downcast_ref::<TooLarge>());
        assert_eq!(cap, Some(&TooLarge { limit_bytes: 1024 }));
    }

    #[test]
    fn files_up_to_the_cap_are_read_whole() {
        assert_eq!(read_capped(&[7u8; 1024][..], 1024).unwrap().len(), 1024);
        assert!(read_capped(&[7u8; 1025][..], 1024).is_err());
        let dir = std::env::temp_dir().join(format!("gg-read-capped-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.toml");
        std::fs::write(&p, "name = \"x\"\n").unwrap();
        assert_eq!(read_text(&p, 64).unwrap(), "name = \"x\"\n");
        let e = read_text(&p, 4).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::FileTooLarge, "{e}");
        std::fs::write(&p, [0xff, 0xfe]).unwrap();
        assert_eq!(
            read_text(&p, 64).unwrap_err().kind(),
            io::ErrorKind::InvalidData
        );
    }
}
