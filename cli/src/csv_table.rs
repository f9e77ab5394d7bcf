//! The one way the CLI writes CSV: through a CSV writer, so a field holding a
//! comma, a quote or a line break (an object name from a user's catalog) is
//! quoted and stays one field.

use anyhow::{Context, Result};
use std::fmt::Display;

/// A CSV table built in memory, header first.
pub struct CsvTable {
    writer: csv::Writer<Vec<u8>>,
}

impl CsvTable {
    /// A table whose header is `columns`, comma-separated (names hold no commas).
    pub fn new(columns: &str) -> Result<Self> {
        let mut table = CsvTable {
            writer: csv::Writer::from_writer(Vec::new()),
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

    /// The table as text.
    pub fn finish(self) -> Result<String> {
        let bytes = self
            .writer
            .into_inner()
            .map_err(|e| anyhow::anyhow!("cannot finish a CSV table: {}", e.error()))?;
        String::from_utf8(bytes).context("a CSV table is not UTF-8")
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
