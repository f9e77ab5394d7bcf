//! BTS3: BioTac SP grasps on a Shadow hand, palm down.
//!
//! Layout (CSV with a header): `object`, `slipped` (0 = the grasp held, 1 = the
//! object slipped), then 24 electrode values of each of three fingers in the
//! order first finger (`ff_biotac_1…24`), middle finger (`mf_biotac_1…24`) and
//! thumb (`th_biotac_1…24`): 74 columns, one row per grasp. Electrode values are
//! the sensor's raw 12-bit readings (counts).

use crate::DatasetError;
use crate::csv_text::CsvText;
use std::path::Path;

/// Fingers per grasp.
pub const FINGERS: usize = 3;
/// Electrodes per BioTac SP.
pub const ELECTRODES: usize = 24;
/// Column-name prefixes of the fingers, in file order.
pub const FINGER_PREFIXES: [&str; FINGERS] = ["ff", "mf", "th"];

/// One grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    /// Object name.
    pub object: String,
    /// Whether the object slipped.
    pub slipped: bool,
    /// Electrode values per finger (first, middle, thumb), counts.
    pub electrodes: [[f64; ELECTRODES]; FINGERS],
}

/// A loaded BTS3 file.
#[derive(Debug, Clone, PartialEq)]
pub struct Bts3 {
    /// Where it came from.
    pub origin: String,
    /// The grasps, in file order.
    pub grasps: Vec<Grasp>,
}

/// The header the format requires.
pub fn header() -> Vec<String> {
    let mut h = vec!["object".to_string(), "slipped".to_string()];
    for p in FINGER_PREFIXES {
        for e in 1..=ELECTRODES {
            h.push(format!("{p}_biotac_{e}"));
        }
    }
    h
}

/// A small synthetic BTS3 file's text, for tests and examples that need one
/// without the recorded data: 120 grasps of 10 objects, every third one slipping,
/// on which half of the thumb's electrodes drop by 900 counts.
pub fn synthetic_text() -> String {
    let mut s = header().join(",");
    for g in 0..120 {
        let slipped = g % 3 == 0;
        s.push_str(&format!("\nobj{},{}", g % 10, u8::from(slipped)));
        for k in 0..FINGERS * ELECTRODES {
            let drop = if slipped && (48..60).contains(&k) {
                900
            } else {
                0
            };
            s.push_str(&format!(",{}", 2000 + (k * 7 + g * 13) % 300 - drop));
        }
    }
    s
}

impl Bts3 {
    /// Read a BTS3 CSV file (at most [`DATA_FILE_MAX_BYTES`](gentlegrip_core::read_capped::DATA_FILE_MAX_BYTES)).
    pub fn load(path: &Path) -> Result<Self, DatasetError> {
        Self::parse(&Self::load_text(path)?, &path.display().to_string())
    }

    /// The text of a BTS3 CSV file (at most [`DATA_FILE_MAX_BYTES`](gentlegrip_core::read_capped::DATA_FILE_MAX_BYTES)), for a caller
    /// that needs the bytes as well as the grasps ([`Self::parse`] them).
    pub fn load_text(path: &Path) -> Result<String, DatasetError> {
        crate::read_data_file(path)
    }

    /// Parse BTS3 CSV text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self, DatasetError> {
        let csv = CsvText::new(text, origin);
        crate::check_header(&csv.file, &csv.header, &header())?;
        let mut grasps = Vec::new();
        for r in csv.rows() {
            let (row, fields) = r?;
            let slipped = match fields[1] {
                "0" => false,
                "1" => true,
                other => {
                    return Err(DatasetError::Label {
                        file: csv.file.clone(),
                        row,
                        column: 2,
                        name: "slipped".into(),
                        value: other.into(),
                        expected: "0 or 1".into(),
                    });
                }
            };
            let mut electrodes = [[0.0; ELECTRODES]; FINGERS];
            for (k, v) in fields[2..].iter().enumerate() {
                electrodes[k / ELECTRODES][k % ELECTRODES] = csv.number(row, k + 2, v)?;
            }
            grasps.push(Grasp {
                object: fields[0].to_string(),
                slipped,
                electrodes,
            });
        }
        let file = csv.file;
        if grasps.is_empty() {
            return Err(DatasetError::Empty { file });
        }
        Ok(Bts3 {
            origin: file,
            grasps,
        })
    }

    /// The distinct object names, sorted.
    pub fn objects(&self) -> Vec<String> {
        let mut o: Vec<String> = self.grasps.iter().map(|g| g.object.clone()).collect();
        o.sort();
        o.dedup();
        o
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_synthetic_file_parses() {
        let d = super::Bts3::parse(&super::synthetic_text(), "synthetic").unwrap();
        assert_eq!(d.grasps.len(), 120);
    }

    use super::*;

    fn row(object: &str, slipped: &str, value: &str) -> String {
        let mut r = vec![object.to_string(), slipped.to_string()];
        r.extend((0..FINGERS * ELECTRODES).map(|k| {
            if k == 30 {
                value.to_string()
            } else {
                (2000 + k).to_string()
            }
        }));
        r.join(",")
    }

    fn file(rows: &[String]) -> String {
        let mut s = header().join(",");
        for r in rows {
            s.push('\n');
            s.push_str(r);
        }
        s
    }

    #[test]
    fn reads_the_layout() {
        let d = Bts3::parse(
            &file(&[row("apple", "0", "2030"), row("coke", "1", "17")]),
            "t.csv",
        )
        .unwrap();
        assert_eq!(d.grasps.len(), 2);
        assert!(!d.grasps[0].slipped && d.grasps[1].slipped);
        // Value 31 of the electrode block is the middle finger's 7th electrode.
        assert_eq!(d.grasps[1].electrodes[1][6], 17.0);
        assert_eq!(d.grasps[0].electrodes[2][23], 2071.0);
        assert_eq!(d.objects(), ["apple", "coke"]);
    }

    #[test]
    fn a_missing_column_names_the_file_and_column() {
        let text = file(&[row("apple", "0", "1")]).replacen(",mf_biotac_3", "", 1);
        let e = Bts3::parse(&text, "t.csv").unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv: header column 29: expected `mf_biotac_3`, found `mf_biotac_4`"
        );
    }

    #[test]
    fn a_non_numeric_value_names_row_and_column() {
        let e =
            Bts3::parse(&file(&[row("a", "0", "1"), row("b", "0", "x2")]), "t.csv").unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv:3: column 33 (`mf_biotac_7`): `x2` is not a finite number"
        );
        let e = Bts3::parse(&file(&[row("a", "0", "NaN")]), "t.csv").unwrap_err();
        assert!(matches!(e, DatasetError::NotANumber { row: 2, .. }), "{e}");
    }

    #[test]
    fn an_unknown_label_or_a_short_row_is_an_error() {
        let e = Bts3::parse(&file(&[row("a", "maybe", "1")]), "t.csv").unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv:2: column 2 (`slipped`): unknown label `maybe` (expected 0 or 1)"
        );
        let short = file(&["a,0,1,2".to_string()]);
        assert!(matches!(
            Bts3::parse(&short, "t.csv").unwrap_err(),
            DatasetError::Width { row: 2, got: 4, .. }
        ));
        assert!(matches!(
            Bts3::parse(&header().join(","), "t.csv").unwrap_err(),
            DatasetError::Empty { .. }
        ));
        assert!(matches!(
            Bts3::load(Path::new("/nonexistent/bts3.csv")).unwrap_err(),
            DatasetError::Io { .. }
        ));
    }
}
