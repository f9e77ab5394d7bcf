//! The CSV layout every loader here reads: a header line, then one data row
//! per line, comma-separated, blank lines skipped, fields trimmed.

use crate::DatasetError;

/// A CSV text split into its header and its data lines.
pub(crate) struct CsvText<'a> {
    /// The file, for messages.
    pub file: String,
    /// The header's fields (empty for an empty text).
    pub header: Vec<&'a str>,
    lines: Vec<(usize, &'a str)>,
}

impl<'a> CsvText<'a> {
    /// Split `text`; `origin` names it in errors.
    pub(crate) fn new(text: &'a str, origin: &str) -> Self {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
            .map(|(i, l)| (i + 1, l));
        let header = lines
            .next()
            .map(|(_, l)| l.split(',').map(str::trim).collect())
            .unwrap_or_default();
        CsvText {
            file: origin.to_string(),
            header,
            lines: lines.collect(),
        }
    }

    /// Each data row as (1-based line, fields), refused when its width is not
    /// the header's.
    pub(crate) fn rows(
        &self,
    ) -> impl Iterator<Item = Result<(usize, Vec<&'a str>), DatasetError>> + '_ {
        self.lines.iter().map(|&(row, line)| {
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() == self.header.len() {
                Ok((row, fields))
            } else {
                Err(DatasetError::Width {
                    file: self.file.clone(),
                    row,
                    got: fields.len(),
                    expected: self.header.len(),
                })
            }
        })
    }

    /// Field `column` (0-based) of `row` as a finite number.
    pub(crate) fn number(
        &self,
        row: usize,
        column: usize,
        value: &str,
    ) -> Result<f64, DatasetError> {
        value
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| DatasetError::NotANumber {
                file: self.file.clone(),
                row,
                column: column + 1,
                name: self.header.get(column).copied().unwrap_or("").into(),
                value: value.into(),
            })
    }
}
