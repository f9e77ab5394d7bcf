use crate::features::{FEATURES, cubic_features};
use nalgebra::{DMatrix, DVector};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One calibration sample: a taxel's field and the reference force on it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Taxel index.
    pub taxel: usize,
    /// Field reading, µT.
    pub field_ut: [f64; 3],
    /// Reference force, N.
    pub force_n: [f64; 3],
}

/// What is wrong with a calibration session or file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CalibrationError {
    /// A taxel has too few samples to fit 20 coefficients per axis on 80 % of them.
    #[error(
        "{origin}: taxel {taxel} has {have} sample(s); at least {need} are needed (20 features, 80/20 split)"
    )]
    TooFewSamples {
        /// File or other origin.
        origin: String,
        /// Taxel index.
        taxel: usize,
        /// Samples present.
        have: usize,
        /// Samples needed.
        need: usize,
    },
    /// A value is NaN or infinite.
    #[error("{origin}: row {row}: non-finite value")]
    NonFinite {
        /// File or other origin.
        origin: String,
        /// 1-based row (data rows after the header).
        row: usize,
    },
    /// The design matrix is rank deficient (the presses do not excite every feature).
    #[error(
        "{origin}: taxel {taxel}: the design matrix is singular (rank {rank} of {FEATURES}); press and shear the dome in more directions"
    )]
    Singular {
        /// File or other origin.
        origin: String,
        /// Taxel index.
        taxel: usize,
        /// Numerical rank found.
        rank: usize,
    },
    /// A session or calibration file is malformed.
    #[error("{origin}: {why}")]
    Malformed {
        /// File or other origin.
        origin: String,
        /// What is wrong (row and column where known).
        why: String,
    },
    /// A calibration file's coefficient or standardisation is NaN or infinite, or a scale is not positive.
    #[error(
        "{origin}: key `{key}` is {value}; a calibration needs finite values (and positive scales)"
    )]
    NonFiniteCoefficient {
        /// The file.
        origin: String,
        /// Where in the file (`taxels[1].weights[2][7]`).
        key: String,
        /// The value found.
        value: f64,
    },
    /// A calibration file's polynomial gives a NaN or infinite force inside the
    /// field range it was fitted on.
    #[error(
        "{origin}: taxel {taxel} gives a non-finite force for the field {field_ut:?} µT (mean ± {CHECK_SPAN_SD} standard deviations of its training fields); the coefficients are unusable"
    )]
    NonFiniteForce {
        /// The file.
        origin: String,
        /// Taxel index.
        taxel: usize,
        /// The field it fails at, µT.
        field_ut: [f64; 3],
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
}

impl CalibrationError {
    /// The file or other origin the error names.
    pub fn origin(&self) -> &str {
        match self {
            CalibrationError::TooFewSamples { origin, .. }
            | CalibrationError::NonFinite { origin, .. }
            | CalibrationError::Singular { origin, .. }
            | CalibrationError::Malformed { origin, .. }
            | CalibrationError::NonFiniteCoefficient { origin, .. }
            | CalibrationError::NonFiniteForce { origin, .. } => origin,
            CalibrationError::Io { path, .. } => path,
        }
    }

    /// What is wrong, without the leading origin: for a host that names the file
    /// itself (the pipeline build step names the resolved path).
    pub fn reason(&self) -> String {
        let full = self.to_string();
        match full
            .strip_prefix(self.origin())
            .and_then(|rest| rest.strip_prefix(": "))
        {
            Some(rest) => rest.to_string(),
            None => full,
        }
    }
}

/// One taxel's fitted model: standardisation and 3 × 20 coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaxelModel {
    /// Train-set mean of the field per axis, µT.
    pub mean_ut: [f64; 3],
    /// Train-set standard deviation of the field per axis, µT.
    pub scale_ut: [f64; 3],
    /// Coefficients per output axis (Fx, Fy, Fz) over [`cubic_features`].
    pub weights: [[f64; FEATURES]; 3],
}

impl TaxelModel {
    /// Force (N) for a field (µT). Real-time safe.
    pub fn force_n(&self, field_ut: [f64; 3]) -> [f64; 3] {
        let mut v = [0.0; 3];
        for i in 0..3 {
            v[i] = (field_ut[i] - self.mean_ut[i]) / self.scale_ut[i];
        }
        let phi = cubic_features(v);
        self.weights
            .map(|w| w.iter().zip(&phi).map(|(a, b)| a * b).sum())
    }
}

/// Test-split scores per axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AxisScores {
    /// Root-mean-square error per axis (Fx, Fy, Fz), N.
    pub rmse_n: [f64; 3],
    /// Coefficient of determination per axis.
    pub r2: [f64; 3],
}

/// A fitted calibration for every taxel of a fingertip.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    /// Format tag.
    pub format: String,
    /// Seed of the train/test split.
    pub seed: u64,
    /// Samples used for training and testing.
    pub train_samples: usize,
    /// Samples held out.
    pub test_samples: usize,
    /// Per taxel.
    pub taxels: Vec<TaxelModel>,
    /// Test scores over all taxels.
    pub test: AxisScores,
}

pub(crate) const FORMAT: &str = "gentlegrip-polynomial-calibration/1";

/// How far out a loaded calibration is tried, in standard deviations of its
/// training fields per axis: every corner, edge and face centre of the box
/// mean ± 3 sd (and the mean) must give a finite force.
pub const CHECK_SPAN_SD: f64 = 3.0;

/// Least-squares fit per taxel on a seeded 80/20 split; scores on the held-out 20 %.
pub fn fit(
    samples: &[Sample],
    taxels: usize,
    seed: u64,
    origin: &str,
) -> Result<Calibration, CalibrationError> {
    for (row, s) in samples.iter().enumerate() {
        if !(s.field_ut.iter().chain(&s.force_n).all(|x| x.is_finite())) {
            return Err(CalibrationError::NonFinite {
                origin: origin.into(),
                row: row + 1,
            });
        }
        if s.taxel >= taxels {
            return Err(CalibrationError::Malformed {
                origin: origin.into(),
                why: format!("row {}: taxel {} outside 0..{taxels}", row + 1, s.taxel),
            });
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut models = Vec::with_capacity(taxels);
    let (mut test_pred, mut test_true) = (Vec::new(), Vec::new());
    let (mut n_train, mut n_test) = (0, 0);
    for taxel in 0..taxels {
        let mut rows: Vec<&Sample> = samples.iter().filter(|s| s.taxel == taxel).collect();
        // 80 % of the rows must exceed the 20 coefficients comfortably.
        let need = 2 * FEATURES * 5 / 4 + 1;
        if rows.len() < need {
            return Err(CalibrationError::TooFewSamples {
                origin: origin.into(),
                taxel,
                have: rows.len(),
                need,
            });
        }
        rows.shuffle(&mut rng);
        let cut = rows.len() * 4 / 5;
        let (train, test) = rows.split_at(cut);
        let mut mean = [0.0; 3];
        let mut scale = [0.0; 3];
        for i in 0..3 {
            mean[i] = train.iter().map(|s| s.field_ut[i]).sum::<f64>() / train.len() as f64;
            let var = train
                .iter()
                .map(|s| (s.field_ut[i] - mean[i]).powi(2))
                .sum::<f64>()
                / train.len() as f64;
            scale[i] = if var > 0.0 { var.sqrt() } else { 1.0 };
        }
        let design = DMatrix::from_fn(train.len(), FEATURES, |r, c| {
            let v = [0, 1, 2].map(|i| (train[r].field_ut[i] - mean[i]) / scale[i]);
            cubic_features(v)[c]
        });
        let svd = design.svd(true, true);
        let max_sv = svd.singular_values.max();
        let rank = svd
            .singular_values
            .iter()
            .filter(|&&s| s > 1e-10 * max_sv)
            .count();
        if rank < FEATURES {
            return Err(CalibrationError::Singular {
                origin: origin.into(),
                taxel,
                rank,
            });
        }
        let mut weights = [[0.0; FEATURES]; 3];
        for (axis, w) in weights.iter_mut().enumerate() {
            let target = DVector::from_iterator(train.len(), train.iter().map(|s| s.force_n[axis]));
            let solution =
                svd.solve(&target, 1e-12)
                    .map_err(|why| CalibrationError::Malformed {
                        origin: origin.into(),
                        why: format!("taxel {taxel}: least squares failed: {why}"),
                    })?;
            w.copy_from_slice(solution.as_slice());
        }
        let model = TaxelModel {
            mean_ut: mean,
            scale_ut: scale,
            weights,
        };
        for s in test {
            test_pred.push(model.force_n(s.field_ut));
            test_true.push(s.force_n);
        }
        n_train += train.len();
        n_test += test.len();
        models.push(model);
    }
    Ok(Calibration {
        format: FORMAT.into(),
        seed,
        train_samples: n_train,
        test_samples: n_test,
        taxels: models,
        test: scores(&test_pred, &test_true),
    })
}

fn scores(pred: &[[f64; 3]], truth: &[[f64; 3]]) -> AxisScores {
    let mut rmse_n = [0.0; 3];
    let mut r2 = [0.0; 3];
    let n = truth.len().max(1) as f64;
    for axis in 0..3 {
        let mean = truth.iter().map(|t| t[axis]).sum::<f64>() / n;
        let ss_res: f64 = pred
            .iter()
            .zip(truth)
            .map(|(p, t)| (p[axis] - t[axis]).powi(2))
            .sum();
        let ss_tot: f64 = truth.iter().map(|t| (t[axis] - mean).powi(2)).sum();
        rmse_n[axis] = (ss_res / n).sqrt();
        r2[axis] = if ss_tot > 0.0 {
            1.0 - ss_res / ss_tot
        } else {
            f64::NAN
        };
    }
    AxisScores { rmse_n, r2 }
}

impl Calibration {
    /// Write as JSON.
    pub fn save(&self, path: &Path) -> Result<(), CalibrationError> {
        let text = serde_json::to_string_pretty(self).map_err(|e| CalibrationError::Malformed {
            origin: path.display().to_string(),
            why: e.to_string(),
        })?;
        std::fs::write(path, text).map_err(|source| CalibrationError::Io {
            path: path.display().to_string(),
            source,
        })
    }

    /// Read a calibration written by [`Calibration::save`]; a corrupt or foreign file is an error naming it.
    pub fn load(path: &Path) -> Result<Self, CalibrationError> {
        let origin = path.display().to_string();
        let text = gentlegrip_core::read_capped::read_text(
            path,
            gentlegrip_core::read_capped::CONFIG_FILE_MAX_BYTES,
        )
        .map_err(|source| CalibrationError::Io {
            path: origin.clone(),
            source,
        })?;
        Self::from_json(&text, &origin)
    }

    /// Parse calibration JSON; `origin` names it in messages.
    pub fn from_json(text: &str, origin: &str) -> Result<Self, CalibrationError> {
        let cal: Calibration =
            serde_json::from_str(text).map_err(|e| CalibrationError::Malformed {
                origin: origin.into(),
                why: format!("not a calibration file: {e}"),
            })?;
        if cal.format != FORMAT {
            return Err(CalibrationError::Malformed {
                origin: origin.into(),
                why: format!("format `{}`, expected `{FORMAT}`", cal.format),
            });
        }
        if cal.taxels.is_empty() {
            return Err(CalibrationError::Malformed {
                origin: origin.into(),
                why: "no taxels".into(),
            });
        }
        cal.check_usable(origin)?;
        Ok(cal)
    }

    /// Every value finite, every scale positive, and every taxel's force finite
    /// over its own calibrated range (the box [`CHECK_SPAN_SD`] standard deviations
    /// around its training mean): huge coefficients are finite yet overflow to
    /// infinite forces, which would reach the controller as a valid estimate.
    fn check_usable(&self, origin: &str) -> Result<(), CalibrationError> {
        for (k, t) in self.taxels.iter().enumerate() {
            let named = [
                ("mean_ut", t.mean_ut.as_slice()),
                ("scale_ut", t.scale_ut.as_slice()),
            ]
            .into_iter()
            .flat_map(|(name, v)| {
                v.iter()
                    .enumerate()
                    .map(move |(i, x)| (format!("{name}[{i}]"), *x, name == "scale_ut"))
            })
            .chain(t.weights.iter().enumerate().flat_map(|(axis, w)| {
                w.iter()
                    .enumerate()
                    .map(move |(i, x)| (format!("weights[{axis}][{i}]"), *x, false))
            }));
            for (key, value, positive) in named {
                if !value.is_finite() || (positive && value <= 0.0) {
                    return Err(CalibrationError::NonFiniteCoefficient {
                        origin: origin.into(),
                        key: format!("taxels[{k}].{key}"),
                        value,
                    });
                }
            }
            for corner in 0..27 {
                let step = [corner % 3, corner / 3 % 3, corner / 9].map(|d| d as f64 - 1.0);
                let field_ut: [f64; 3] =
                    std::array::from_fn(|i| t.mean_ut[i] + CHECK_SPAN_SD * step[i] * t.scale_ut[i]);
                if !t.force_n(field_ut).iter().all(|f| f.is_finite()) {
                    return Err(CalibrationError::NonFiniteForce {
                        origin: origin.into(),
                        taxel: k,
                        field_ut,
                    });
                }
            }
        }
        Ok(())
    }
}

/// Read a calibration session CSV: header `taxel,bx_ut,by_ut,bz_ut,fx_n,fy_n,fz_n`, one sample per row.
pub fn read_session_csv(text: &str, origin: &str) -> Result<Vec<Sample>, CalibrationError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let header = "taxel,bx_ut,by_ut,bz_ut,fx_n,fy_n,fz_n";
    match lines.next() {
        Some((_, h)) if h.trim() == header => {}
        _ => {
            return Err(CalibrationError::Malformed {
                origin: origin.into(),
                why: format!("line 1: expected the header `{header}`"),
            });
        }
    }
    let mut out = Vec::new();
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != 7 {
            return Err(CalibrationError::Malformed {
                origin: origin.into(),
                why: format!("line {}: {} column(s), expected 7", i + 1, cells.len()),
            });
        }
        let num = |c: usize| {
            cells[c]
                .parse::<f64>()
                .map_err(|_| CalibrationError::Malformed {
                    origin: origin.into(),
                    why: format!(
                        "line {}, column {}: `{}` is not a number",
                        i + 1,
                        c + 1,
                        cells[c]
                    ),
                })
        };
        let taxel = cells[0]
            .parse::<usize>()
            .map_err(|_| CalibrationError::Malformed {
                origin: origin.into(),
                why: format!(
                    "line {}, column 1: `{}` is not a taxel index",
                    i + 1,
                    cells[0]
                ),
            })?;
        out.push(Sample {
            taxel,
            field_ut: [num(1)?, num(2)?, num(3)?],
            force_n: [num(4)?, num(5)?, num(6)?],
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smooth, invertible synthetic map from force to field, with its samples.
    fn synthetic(n: usize) -> Vec<Sample> {
        let mut out = Vec::new();
        for taxel in 0..2 {
            for i in 0..n {
                let t = i as f64 / n as f64;
                let f = [0.5 * (7.0 * t).sin(), 0.5 * (11.0 * t).cos(), 3.0 * t];
                let b = [
                    150.0 * f[0] + 5.0 * f[0] * f[2],
                    150.0 * f[1],
                    -4000.0 - 250.0 * f[2] / (1.0 + f[2] / 6.0),
                ];
                out.push(Sample {
                    taxel,
                    field_ut: b,
                    force_n: f,
                });
            }
        }
        out
    }

    #[test]
    fn fits_a_smooth_map_and_scores_it() {
        let cal = fit(&synthetic(300), 2, 1, "test").unwrap();
        assert_eq!(cal.taxels.len(), 2);
        assert_eq!(cal.train_samples + cal.test_samples, 600);
        for axis in 0..3 {
            assert!(cal.test.r2[axis] > 0.99, "{:?}", cal.test);
        }
        let again = fit(&synthetic(300), 2, 1, "test").unwrap();
        assert_eq!(cal, again, "the seeded split repeats");
    }

    #[test]
    fn too_few_samples_nan_and_singular_are_errors() {
        let e = fit(&synthetic(20), 2, 1, "s.csv").unwrap_err();
        assert!(
            matches!(e, CalibrationError::TooFewSamples { taxel: 0, .. }),
            "{e}"
        );
        let mut bad = synthetic(300);
        bad[7].field_ut[1] = f64::NAN;
        assert!(
            fit(&bad, 2, 1, "s.csv")
                .unwrap_err()
                .to_string()
                .contains("row 8")
        );
        // Every press along z only: shear features never vary.
        let flat: Vec<Sample> = (0..200)
            .map(|i| Sample {
                taxel: 0,
                field_ut: [0.0, 0.0, -4000.0 - i as f64],
                force_n: [0.0, 0.0, i as f64 / 50.0],
            })
            .collect();
        assert!(matches!(
            fit(&flat, 1, 1, "s.csv").unwrap_err(),
            CalibrationError::Singular { .. }
        ));
    }

    #[test]
    fn save_load_round_trip_and_corrupt_files() {
        let cal = fit(&synthetic(300), 2, 1, "test").unwrap();
        let dir = std::env::temp_dir().join(format!("gg-cal-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("cal.json");
        cal.save(&p).unwrap();
        assert_eq!(Calibration::load(&p).unwrap(), cal);
        std::fs::write(&p, "{\"format\": 3").unwrap();
        let e = Calibration::load(&p).unwrap_err().to_string();
        assert!(
            e.contains("cal.json") && e.contains("not a calibration file"),
            "{e}"
        );
        let e = Calibration::from_json("{\"format\": 3", "cal.json").unwrap_err();
        assert!(e.reason().starts_with("not a calibration file"), "{e}");
        let e = Calibration::load(&dir.join("missing.json"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing.json"), "{e}");
    }

    #[test]
    fn coefficients_that_overflow_or_are_not_finite_are_refused_at_load() {
        let cal = fit(&synthetic(300), 2, 1, "test").unwrap();
        // Finite, so JSON carries it, yet the cubic terms overflow to ±inf.
        let mut huge = cal.clone();
        huge.taxels[1].weights[2][19] = 1e307;
        let text = serde_json::to_string(&huge).unwrap();
        let e = Calibration::from_json(&text, "cal.json").unwrap_err();
        assert!(
            matches!(e, CalibrationError::NonFiniteForce { taxel: 1, .. }),
            "{e}"
        );
        assert!(e.to_string().starts_with("cal.json: taxel 1"), "{e}");
        // JSON cannot spell NaN (it parses as no number at all), so the value
        // checks meet a zero scale from a file and a NaN only from code.
        let mut zero = cal.clone();
        zero.taxels[0].scale_ut[2] = 0.0;
        let text = serde_json::to_string(&zero).unwrap();
        let e = Calibration::from_json(&text, "cal.json").unwrap_err();
        assert!(
            matches!(&e, CalibrationError::NonFiniteCoefficient { key, .. } if key == "taxels[0].scale_ut[2]"),
            "{e}"
        );
        let mut nan = cal.clone();
        nan.taxels[0].weights[1][3] = f64::NAN;
        let e = nan.check_usable("cal.json").unwrap_err();
        assert!(
            matches!(&e, CalibrationError::NonFiniteCoefficient { key, .. } if key == "taxels[0].weights[1][3]"),
            "{e}"
        );
        assert!(cal.check_usable("cal.json").is_ok());
    }

    #[test]
    fn session_csv_errors_name_line_and_column() {
        let ok = "taxel,bx_ut,by_ut,bz_ut,fx_n,fy_n,fz_n\n0,1,2,3,0.1,0.2,0.3\n";
        assert_eq!(read_session_csv(ok, "s.csv").unwrap().len(), 1);
        let e = read_session_csv(
            "taxel,bx_ut,by_ut,bz_ut,fx_n,fy_n,fz_n\n0,1,x,3,0.1,0.2,0.3\n",
            "s.csv",
        )
        .unwrap_err();
        assert!(e.to_string().contains("line 2, column 3"), "{e}");
        assert!(read_session_csv("a,b\n", "s.csv").is_err());
    }
}
