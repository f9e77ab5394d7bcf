//! Errors a stage reports in the tick, with a kind a generic caller can act on.

use std::fmt;

/// What went wrong, in terms a generic caller can act on (embedded-hal style).
///
/// Non-exhaustive: match with a wildcard arm. The pipeline reacts to every kind
/// the same way (the supervisor holds the last safe command and counts the
/// fault); a hardware runner may additionally reconnect on [`ErrorKind::Disconnected`]
/// or back off on [`ErrorKind::Bus`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The device is not reachable (cable, power, USB or network gone).
    Disconnected,
    /// Data arrived but is too old to act on.
    Stale,
    /// A value is outside the range the stage accepts.
    OutOfRange,
    /// A bus-level failure (I²C NACK, Modbus exception, CRC error, serial framing).
    Bus,
    /// Data is malformed or physically impossible (NaN, wrong length, bad checksum).
    InvalidData,
    /// A device did not answer in time.
    Timeout,
    /// A resource the stage needs at start (a port, a calibration, a model) is missing.
    MissingResource,
    /// The stage was used before `start` or after `stop`.
    NotStarted,
    /// Anything else.
    Other,
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            ErrorKind::Disconnected => "disconnected",
            ErrorKind::Stale => "stale data",
            ErrorKind::OutOfRange => "out of range",
            ErrorKind::Bus => "bus error",
            ErrorKind::InvalidData => "invalid data",
            ErrorKind::Timeout => "timeout",
            ErrorKind::MissingResource => "missing resource",
            ErrorKind::NotStarted => "not started",
            ErrorKind::Other => "other error",
        };
        f.write_str(s)
    }
}

/// The error every stage returns: a kind plus a fixed message.
///
/// The message is `&'static str` so that constructing and returning an error
/// inside the tick never allocates. Use [`StageError::new`] in real-time code;
/// the rich context (file names, values) belongs to build-time errors
/// ([`crate::BuildError`], [`crate::ConfigError`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{kind}: {message}")]
pub struct StageError {
    kind: ErrorKind,
    message: &'static str,
}

impl StageError {
    /// An error of `kind` with a fixed explanation. Real-time safe.
    pub const fn new(kind: ErrorKind, message: &'static str) -> Self {
        StageError { kind, message }
    }
    /// What went wrong, for a generic caller to act on.
    pub const fn kind(&self) -> ErrorKind {
        self.kind
    }
    /// The fixed explanation.
    pub const fn message(&self) -> &'static str {
        self.message
    }
}
