//! LSDS (paper 002's authors' public GelSight Mini dataset): marker features
//! per camera frame.
//!
//! The slip-detection files (`slip_detection/{Grasp,NoSlip,Slip}/*.csv`) have
//! the columns `c, time` and the 13 features of [`FEATURES`]. `c` is the
//! frame number, and `time` is the interval since the previous row, in seconds
//! (read off the data: `libs/marker-tracker/tests/lsds_columns.rs`). A file's
//! folder is its class: `Grasp` and `NoSlip` hold no slip, `Slip` holds slip.

use crate::DatasetError;
use crate::csv_text::CsvText;
use gentlegrip_core::MarkerFeatures;
use std::path::{Path, PathBuf};

/// The 13 feature columns of a slip-detection file, in file order.
pub const FEATURES: [&str; 13] = [
    "vx",
    "vy",
    "V_net",
    "ent",
    "delta_entropy",
    "div",
    "delta_div",
    "curl",
    "delta_curl",
    "theta",
    "delta_theta",
    "area",
    "delta_area",
];

/// The class folders of the slip-detection set and whether each holds slip.
pub const CLASS_FOLDERS: [(&str, bool); 3] = [("Grasp", false), ("NoSlip", false), ("Slip", true)];

/// One slip-detection file: its rows' features, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct SlipDetectionFile {
    /// Where it was read from.
    pub path: PathBuf,
    /// The class folder it sits in (`Grasp`, `NoSlip`, `Slip`).
    pub folder: String,
    /// Whether its rows are slip.
    pub slip: bool,
    /// Frame numbers (`c`).
    pub frames: Vec<f64>,
    /// Each row's 13 features, in [`FEATURES`] order.
    pub rows: Vec<[f64; 13]>,
}

impl SlipDetectionFile {
    /// Parse a slip-detection CSV; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Vec<(f64, [f64; 13])>, DatasetError> {
        let csv = CsvText::new(text, origin);
        let expected: Vec<&str> = ["c", "time"].into_iter().chain(FEATURES).collect();
        crate::check_header(&csv.file, &csv.header, &expected)?;
        let mut rows: Vec<(f64, [f64; 13])> = Vec::new();
        for r in csv.rows() {
            let (row, fields) = r?;
            let mut values = [0.0; 15];
            for (k, (v, out)) in fields.iter().zip(values.iter_mut()).enumerate() {
                *out = csv.number(row, k, v)?;
            }
            check_order(&csv.file, row, values[0], rows.last().map(|r| r.0))?;
            let mut features = [0.0; 13];
            features.copy_from_slice(&values[2..]);
            rows.push((values[0], features));
        }
        let file = csv.file;
        if rows.is_empty() {
            return Err(DatasetError::Empty { file });
        }
        Ok(rows)
    }

    /// Read one file (at most [`DATA_FILE_MAX_BYTES`](gentlegrip_core::read_capped::DATA_FILE_MAX_BYTES)) of class folder `folder`.
    pub fn load(path: &Path, folder: &str, slip: bool) -> Result<Self, DatasetError> {
        let text = crate::read_data_file(path)?;
        let parsed = Self::parse(&text, &path.display().to_string())?;
        Ok(SlipDetectionFile {
            path: path.to_path_buf(),
            folder: folder.into(),
            slip,
            frames: parsed.iter().map(|(c, _)| *c).collect(),
            rows: parsed.into_iter().map(|(_, f)| f).collect(),
        })
    }

    /// Every `*.csv` under `root/slip_detection/{Grasp,NoSlip,Slip}` (or
    /// `root/{Grasp,…}` when `root` is the `slip_detection` folder itself), in
    /// folder then file-name order.
    pub fn load_all(root: &Path) -> Result<Vec<Self>, DatasetError> {
        let base = if root.join("slip_detection").is_dir() {
            root.join("slip_detection")
        } else {
            root.to_path_buf()
        };
        let mut out = Vec::new();
        for (folder, slip) in CLASS_FOLDERS {
            let dir = base.join(folder);
            let entries = std::fs::read_dir(&dir).map_err(|e| DatasetError::Io {
                file: dir.display().to_string(),
                why: format!("{e} (LSDS's slip_detection has Grasp, NoSlip and Slip folders)"),
            })?;
            let mut files: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("csv")))
                .collect();
            files.sort();
            if files.is_empty() {
                return Err(DatasetError::Empty {
                    file: dir.display().to_string(),
                });
            }
            for f in files {
                out.push(Self::load(&f, folder, slip)?);
            }
        }
        Ok(out)
    }
}

/// The 13 features of an LSDS slip-detection row (without `c` and `time`), in
/// the file's column order: vx, vy, V_net, ent, delta_entropy, div, delta_div,
/// curl, delta_curl, theta, delta_theta, area, delta_area. Velocities in
/// pixels/s as LSDS; `ent` and `theta` are ours, not LSDS's quantities (see
/// the crate docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LsdsRow(pub [f64; 13]);

impl LsdsRow {
    /// Column names, in order.
    pub const COLUMNS: [&'static str; 13] = FEATURES;

    /// The row of `f`, with velocities converted at `pixels_per_m` (image x
    /// right, y down: the pad's y, up, is negated).
    pub fn from_features(f: &MarkerFeatures, pixels_per_m: f64) -> Self {
        let (vx, vy) = (
            f.velocity_m_per_s.x * pixels_per_m,
            -f.velocity_m_per_s.y * pixels_per_m,
        );
        LsdsRow([
            vx,
            vy,
            vx.hypot(vy),
            f.entropy_bits,
            f.entropy_change_bits,
            f.divergence,
            f.divergence_rate_per_s,
            f.curl,
            f.curl_rate_per_s,
            f.rotation_rad,
            f.rotation_rate_rad_per_s,
            f.contact_fraction,
            f.contact_fraction_rate_per_s,
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header() -> String {
        format!("c,time,{}", FEATURES.join(","))
    }

    #[test]
    fn rows_parse_and_bad_files_name_the_place() {
        let ok = format!(
            "{}\n1,0.08,{}\n2,0.09,{}\n",
            header(),
            ["1"; 13].join(","),
            ["2"; 13].join(",")
        );
        let rows = SlipDetectionFile::parse(&ok, "t.csv").unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[1].0, 2.0);
        assert_eq!(rows[1].1[12], 2.0);
        let bad_header = ok.replace("V_net", "Vnet");
        assert!(matches!(
            SlipDetectionFile::parse(&bad_header, "t.csv"),
            Err(DatasetError::Header { column: 5, .. })
        ));
        let bad_value = ok.replace("2,0.09,2", "2,0.09,x");
        assert!(matches!(
            SlipDetectionFile::parse(&bad_value, "t.csv"),
            Err(DatasetError::NotANumber {
                row: 3,
                column: 3,
                ..
            })
        ));
        let short = format!("{}\n1,0.08,1\n", header());
        assert!(matches!(
            SlipDetectionFile::parse(&short, "t.csv"),
            Err(DatasetError::Width { row: 2, .. })
        ));
        assert!(matches!(
            SlipDetectionFile::parse(&header(), "t.csv"),
            Err(DatasetError::Empty { .. })
        ));
        let nan = ok.replace("2,0.09,2", "2,0.09,NaN");
        assert!(matches!(
            SlipDetectionFile::parse(&nan, "t.csv"),
            Err(DatasetError::NotANumber {
                row: 3,
                column: 3,
                ..
            })
        ));
        // Frames out of order (3 then 2), and a frame repeated (1 then 1).
        let unsorted = ok.replacen("\n1,0.08,", "\n3,0.08,", 1);
        let repeated = ok.replacen("\n2,0.09,", "\n1,0.09,", 1);
        for (bad, previous) in [(unsorted, 3.0), (repeated, 1.0)] {
            match SlipDetectionFile::parse(&bad, "t.csv") {
                Err(DatasetError::Order {
                    row: 3,
                    previous: p,
                    ..
                }) => assert_eq!(p, previous),
                other => panic!("{other:?}"),
            }
        }
    }

    fn severity_header() -> String {
        let mut cols = vec!["c".to_string(), "time".into()];
        cols.extend(SEVERITY_INPUTS.iter().map(|s| s.to_string()));
        cols.push(SEVERITY_TARGET.into());
        cols.join(",")
    }

    #[test]
    fn severity_runs_need_ground_truth_and_ordered_frames() {
        let row = |c: u32| format!("{c},0.04,{},3.5", ["0.5"; 13].join(","));
        let ok = format!("{}\n{}\n{}\n", severity_header(), row(1), row(2));
        let (x, y) = SeverityRun::parse(&ok, "v.csv").unwrap();
        assert_eq!((x.len(), y), (2, vec![3.5, 3.5]));
        let no_truth = ok.replace(",ground_truth", ",speed");
        match SeverityRun::parse(&no_truth, "v.csv") {
            Err(DatasetError::Header { expected, .. }) => assert_eq!(expected, "ground_truth"),
            other => panic!("{other:?}"),
        }
        let repeated = format!("{}\n{}\n{}\n", severity_header(), row(2), row(2));
        assert!(matches!(
            SeverityRun::parse(&repeated, "v.csv"),
            Err(DatasetError::Order { row: 3, .. })
        ));
        let missing = ok.replace("delta_div", "delta_dv");
        assert!(matches!(
            SeverityRun::parse(&missing, "v.csv"),
            Err(DatasetError::Header { .. })
        ));
    }
}

/// The severity files' input columns we read: the slip-detection features,
/// with `percent_contact` as the area (LSDS names it so in these files).
pub const SEVERITY_INPUTS: [&str; 13] = {
    let mut names = FEATURES;
    names[11] = "percent_contact";
    names
};

/// Both formats' frame-number column.
pub const FRAME: &str = "c";

/// `frame` must come after `previous`.
fn check_order(
    file: &str,
    row: usize,
    frame: f64,
    previous: Option<f64>,
) -> Result<(), DatasetError> {
    match previous {
        Some(p) if frame <= p => Err(DatasetError::Order {
            file: file.to_string(),
            row,
            frame,
            previous: p,
        }),
        _ => Ok(()),
    }
}

/// The severity files' target column: the slip velocity as stored (the
/// authors report its error in cm/s).
pub const SEVERITY_TARGET: &str = "ground_truth";

/// One slip-severity run (`slip_severity/v*.csv`): per row the 13 inputs of
/// [`SEVERITY_INPUTS`] and the slip velocity, columns found by name.
#[derive(Debug, Clone, PartialEq)]
pub struct SeverityRun {
    /// Where it was read from.
    pub path: PathBuf,
    /// Each row's inputs.
    pub inputs: Vec<[f64; 13]>,
    /// Each row's slip velocity (`ground_truth`).
    pub target: Vec<f64>,
}

impl SeverityRun {
    /// Parse a severity CSV; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<(Vec<[f64; 13]>, Vec<f64>), DatasetError> {
        let csv = CsvText::new(text, origin);
        let find = |name: &str| {
            csv.header
                .iter()
                .position(|h| *h == name)
                .ok_or_else(|| DatasetError::Header {
                    file: csv.file.clone(),
                    column: csv.header.len() + 1,
                    expected: name.into(),
                    found: "no such column".into(),
                })
        };
        let cols: Vec<usize> = SEVERITY_INPUTS
            .iter()
            .map(|n| find(n))
            .collect::<Result<_, _>>()?;
        let target_col = find(SEVERITY_TARGET)?;
        let frame_col = find(FRAME)?;
        let (mut inputs, mut target) = (Vec::new(), Vec::new());
        let mut previous = None;
        for r in csv.rows() {
            let (row, fields) = r?;
            let frame = csv.number(row, frame_col, fields[frame_col])?;
            check_order(&csv.file, row, frame, previous)?;
            previous = Some(frame);
            let mut x = [0.0; 13];
            for (o, &c) in x.iter_mut().zip(&cols) {
                *o = csv.number(row, c, fields[c])?;
            }
            inputs.push(x);
            target.push(csv.number(row, target_col, fields[target_col])?);
        }
        let file = csv.file;
        if inputs.is_empty() {
            return Err(DatasetError::Empty { file });
        }
        Ok((inputs, target))
    }

    /// Read one severity file (at most [`DATA_FILE_MAX_BYTES`](gentlegrip_core::read_capped::DATA_FILE_MAX_BYTES)).
    pub fn load(path: &Path) -> Result<Self, DatasetError> {
        let text = crate::read_data_file(path)?;
        let (inputs, target) = Self::parse(&text, &path.display().to_string())?;
        Ok(SeverityRun {
            path: path.to_path_buf(),
            inputs,
            target,
        })
    }
}
