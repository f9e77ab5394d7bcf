//! CSV tables written from serde rows: one struct per table, its field names the
//! header, through the `csv` crate's writer, so a field holding a comma, a quote
//! or a line break (an object name from a user's catalog) is quoted and stays
//! one field.
//!
//! Numbers are written as Rust's `Display` writes them (`1`, `0.5`,
//! `0.00003516353926669979`), the tables' format since they were first
//! written: put `#[serde(serialize_with = "display")]` on every float field
//! (the `csv` crate's own float format would write `1.0` and `3.5e-5`). A
//! value that is not a number (NaN, ±inf: "none", "not measured") is an empty
//! cell, so no table holds a token a spreadsheet or a CSV reader chokes on.

use crate::error::{ExperimentError, Result};
use serde::{Serialize, Serializer};
use std::fmt::Display;
use std::io::Write;
use std::path::Path;

/// Serialise a value as its `Display` text, a non-finite number as an empty
/// cell: for `#[serde(serialize_with)]`.
pub fn display<T: Display, S: Serializer>(value: &T, s: S) -> Result<S::Ok, S::Error> {
    let text = value.to_string();
    match text.as_str() {
        "NaN" | "inf" | "-inf" => s.serialize_str(""),
        _ => s.serialize_str(&text),
    }
}

/// A CSV table written one row at a time to `W`; the header comes from the first
/// row's field names.
pub struct RowWriter<W: Write> {
    writer: csv::Writer<W>,
}

impl<W: Write> RowWriter<W> {
    /// A table written to `out`.
    pub fn new(out: W) -> Self {
        RowWriter {
            writer: csv::Writer::from_writer(out),
        }
    }

    /// Append one row (the header first, before the first row).
    pub fn row(&mut self, row: &impl Serialize) -> Result<(), csv::Error> {
        self.writer.serialize(row)
    }

    /// Write out everything buffered.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.writer.flush()
    }

    /// Flush and return the writer.
    pub fn into_inner(self) -> std::io::Result<W> {
        self.writer.into_inner().map_err(|e| e.into_error())
    }
}

/// The table of `rows` as text, header first (empty without rows).
pub fn to_text<R: Serialize>(rows: impl IntoIterator<Item = R>) -> Result<String> {
    let mut table = RowWriter::new(Vec::new());
    for r in rows {
        table
            .row(&r)
            .map_err(|e| ExperimentError::encode("a CSV table", e))?;
    }
    let bytes = table
        .into_inner()
        .map_err(|e| ExperimentError::encode("a CSV table", e))?;
    String::from_utf8(bytes).map_err(|e| ExperimentError::encode("a CSV table", e))
}

/// Write the table of `rows` to the file `path`.
pub fn write_file<R: Serialize>(path: &Path, rows: impl IntoIterator<Item = R>) -> Result<()> {
    let text = to_text(rows)?;
    std::fs::write(path, text)
        .map_err(|e| ExperimentError::io(path, format!("cannot write {}", path.display()), e))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
    use super::*;

    #[derive(Serialize)]
    struct Row<'a> {
        object: &'a str,
        #[serde(serialize_with = "display")]
        mass_kg: f64,
        lifted: bool,
    }

    #[test]
    fn awkward_fields_are_quoted_and_numbers_written_as_display_writes_them() {
        let name = "a,\"b\"\nc";
        let text = to_text([
            Row {
                object: name,
                mass_kg: 0.5,
                lifted: true,
            },
            Row {
                object: "x",
                mass_kg: 1.0,
                lifted: false,
            },
            Row {
                object: "y",
                mass_kg: 3.5e-5,
                lifted: false,
            },
            Row {
                object: "z",
                mass_kg: f64::NAN,
                lifted: false,
            },
            Row {
                object: "w",
                mass_kg: f64::NEG_INFINITY,
                lifted: false,
            },
        ])
        .unwrap();
        assert_eq!(
            text,
            "object,mass_kg,lifted\n\"a,\"\"b\"\"\nc\",0.5,true\nx,1,false\ny,0.000035,false\nz,,false\nw,,false\n"
        );
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
        assert_eq!(rows.len(), 5);
        assert_eq!(&rows[3][1], "", "no value: an empty cell");
        assert_eq!(&rows[0][0], name);
    }
}
