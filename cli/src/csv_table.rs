//! The one way the CLI writes CSV: through a CSV writer, so a field holding a
//! comma, a quote or a line break (an object name from a user's catalog) is
//! quoted and stays one field.

use anyhow::{Context, Result};
use std::fmt::Display;
use std::io::Write;

/// A CSV table, header first, built in memory (the default) or streamed to a writer.
pub struct CsvTable<W: Write = Vec<u8>> {
    writer: csv::Writer<W>,
}

impl CsvTable {
    /// An in-memory table whose header is `columns`, comma-separated (names hold no commas).
    pub fn new(columns: &str) -> Result<Self> {
        CsvTable::to_writer(Vec::new(), columns)
    }

    /// The table as text.
    pub fn finish(self) -> Result<String> {
        let bytes = self
            .writer
            .into_inner()
            .map_err(|e| anyhow::anyhow!("cannot finish a CSV table: {}", e.error()))?;
        String::from_utf8(bytes).context("a CSV table is not UTF-8")
    }
}

impl<W: Write> CsvTable<W> {
    /// A table written to `out` as rows arrive, header `columns` first.
    pub fn to_writer(out: W, columns: &str) -> Result<Self> {
        let mut table = CsvTable {
            writer: csv::Writer::from_writer(out),
        };
        table
            .writer
            .write_record(columns.split(','))
            .context("cannot write a CSV header")?;
        Ok(table)
    }

    /// Append one row: each value as `Display` prints it.
    pub fn row(&mut self, fields: &[&dyn Display]) -> Result<()> {
        self.writer
            .write_record(fields.iter().map(|f| f.to_string()))
            .context("cannot write a CSV row")
    }

    /// Write out everything buffered.
    pub fn flush(&mut self) -> Result<()> {
        self.writer.flush().context("cannot write a CSV table")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn awkward_fields_are_quoted_and_read_back_whole() {
        let name = "a,\"b\"\nc";
        let mut t = CsvTable::new("object,mass_kg").unwrap();
        t.row(&[&name, &0.5]).unwrap();
        let text = t.finish().unwrap();
        assert_eq!(text, "object,mass_kg\n\"a,\"\"b\"\"\nc\",0.5\n");
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
        assert_eq!(rows.len(), 1);
        assert_eq!(&rows[0][0], name);
    }
}
