//! # gentlegrip-datasets
//!
//! Loaders for recorded tactile data that no one here wrote. The files stay where
//! the user keeps them (for this project `../shared/data`) and are never copied
//! into the repository. Every loader returns a typed error naming the file, and
//! the row and column where it can.
//!
//! - [`bts3`]: BioTac SP grasps on a Shadow hand, palm down (BTS3): one row per
//!   grasp with the object, whether it slipped, and 3 fingers × 24 electrodes.
//! - [`lsds`]: GelSight Mini marker features per frame (paper 002's LSDS),
//!   slip-detection files by class folder.

pub mod bts3;
mod csv_text;
pub mod lsds;

/// Why a dataset file cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DatasetError {
    /// The file cannot be opened or read.
    #[error("{file}: cannot read: {why}")]
    Io {
        /// The file.
        file: String,
        /// The system's reason.
        why: String,
    },
    /// The header lacks a column the format needs (or has it in the wrong place).
    #[error("{file}: header column {column}: expected `{expected}`, found `{found}`")]
    Header {
        /// The file.
        file: String,
        /// 1-based column.
        column: usize,
        /// The name the format puts there.
        expected: String,
        /// What the file has (empty when the header is too short).
        found: String,
    },
    /// A row has too few or too many fields.
    #[error("{file}:{row}: {got} fields where the header has {expected}")]
    Width {
        /// The file.
        file: String,
        /// 1-based line.
        row: usize,
        /// Fields in the row.
        got: usize,
        /// Fields in the header.
        expected: usize,
    },
    /// A field that must be a number is not one (or is not finite).
    #[error("{file}:{row}: column {column} (`{name}`): `{value}` is not a finite number")]
    NotANumber {
        /// The file.
        file: String,
        /// 1-based line.
        row: usize,
        /// 1-based column.
        column: usize,
        /// The column's name.
        name: String,
        /// The field's text.
        value: String,
    },
    /// Frame numbers that do not strictly increase (rows out of order or repeated).
    #[error(
        "{file}:{row}: frame {frame} after frame {previous}: frames must strictly increase (unsorted or duplicate rows)"
    )]
    Order {
        /// The file.
        file: String,
        /// 1-based line.
        row: usize,
        /// This row's frame number.
        frame: f64,
        /// The previous row's.
        previous: f64,
    },
    /// A label is not one the format knows.
    #[error(
        "{file}:{row}: column {column} (`{name}`): unknown label `{value}` (expected {expected})"
    )]
    Label {
        /// The file.
        file: String,
        /// 1-based line.
        row: usize,
        /// 1-based column.
        column: usize,
        /// The column's name.
        name: String,
        /// The field's text.
        value: String,
        /// The labels allowed.
        expected: String,
    },
    /// The file holds no data rows.
    #[error("{file}: no data rows")]
    Empty {
        /// The file.
        file: String,
    },
}

/// Check that the header line `found` is exactly `expected`, naming the first
/// column that differs (or the first extra one).
pub(crate) fn check_header<S: AsRef<str>>(
    file: &str,
    found: &[&str],
    expected: &[S],
) -> Result<(), DatasetError> {
    for (c, want) in expected.iter().enumerate() {
        let got = found.get(c).copied().unwrap_or("");
        if got != want.as_ref() {
            return Err(DatasetError::Header {
                file: file.into(),
                column: c + 1,
                expected: want.as_ref().into(),
                found: got.into(),
            });
        }
    }
    if found.len() != expected.len() {
        return Err(DatasetError::Header {
            file: file.into(),
            column: expected.len() + 1,
            expected: "end of line".into(),
            found: found.get(expected.len()).copied().unwrap_or("").into(),
        });
    }
    Ok(())
}

/// A data file's text, read with the data-file cap
/// ([`gentlegrip_core::read_capped::DATA_FILE_MAX_BYTES`]).
pub(crate) fn read_data_file(path: &std::path::Path) -> Result<String, DatasetError> {
    gentlegrip_core::read_capped::read_text(path, gentlegrip_core::read_capped::DATA_FILE_MAX_BYTES)
        .map_err(|e| DatasetError::Io {
            file: path.display().to_string(),
            why: e.to_string(),
        })
}
