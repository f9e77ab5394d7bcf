//! Paper 002's one-frame slip classifiers trained on every LSDS slip-detection
//! row (`gentlegrip train lsds-slip`), saved as the files the `forest_slip`
//! and `boosted_slip` detectors read. The authors' settings are
//! [`crate::evals::lsds::forest_params`] and
//! [`crate::evals::lsds::boosting_params`]; how well each generalises is
//! `gentlegrip eval lsds`'s blocked split.

use crate::error::{ExperimentError, Result};
use crate::evals::lsds::{RATE_FEATURES, boosting_params, forest_params};
use gentlegrip_boosting::GradientBoosting;
use gentlegrip_datasets::lsds::{FEATURES, SlipDetectionFile};
use gentlegrip_forest::RandomForest;
use gentlegrip_slip_classifier::{ClassifierModel, SlipClassifier};
use std::path::{Path, PathBuf};

/// Which model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    /// Random forest (40 trees, depth 20, 3 features per split, leaf 5, split 10).
    Forest,
    /// Gradient boosting (115 stages, depth 9, min split 450).
    Boosting,
}

/// Which features.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FeatureSet {
    /// All 13 (the authors').
    All,
    /// The 8 rate features ([`RATE_FEATURES`]).
    Rates,
}

impl FeatureSet {
    /// The columns of [`FEATURES`].
    pub fn columns(self) -> Vec<usize> {
        match self {
            FeatureSet::All => (0..FEATURES.len()).collect(),
            FeatureSet::Rates => RATE_FEATURES.to_vec(),
        }
    }
}

/// What to train.
#[derive(Debug, Clone)]
pub struct Options {
    /// The LSDS folder (holding `slip_detection/`) or its `slip_detection` folder.
    pub data: PathBuf,
    /// The model.
    pub model: Model,
    /// The features.
    pub features: FeatureSet,
    /// Seed of the bootstrap draws or the splitter.
    pub seed: u64,
    /// The file to write.
    pub out: PathBuf,
}

/// Train on every row of the three files and write the classifier.
pub fn train(opts: &Options) -> Result<(SlipClassifier, String)> {
    crate::outputs::ready_file(&opts.out)?;
    let files = SlipDetectionFile::load_all(&opts.data)?;
    let classifier = fit(&files, opts.model, opts.features, opts.seed)?;
    std::fs::write(&opts.out, classifier.to_json()).map_err(|e| {
        ExperimentError::io(&opts.out, format!("writing {}", opts.out.display()), e)
    })?;
    let accuracy = training_accuracy(&files, &classifier);
    let summary = format!(
        "{} on {} features, {}\n  training accuracy {:.2} % (of every row it was fitted on)\n  wrote {}\n",
        classifier.kind(),
        classifier.features().len(),
        classifier.trained_on(),
        100.0 * accuracy,
        opts.out.display()
    );
    Ok((classifier, summary))
}

/// Fit one classifier on every row of `files`.
pub fn fit(
    files: &[SlipDetectionFile],
    model: Model,
    features: FeatureSet,
    seed: u64,
) -> Result<SlipClassifier> {
    let cols = features.columns();
    let mut x = Vec::new();
    let mut y = Vec::new();
    for f in files {
        for row in &f.rows {
            x.push(cols.iter().map(|&c| row[c]).collect::<Vec<f64>>());
            y.push(usize::from(f.slip));
        }
    }
    let fit_error = |e: Box<dyn std::error::Error + Send + Sync>| ExperimentError::Fit {
        what: format!("{model:?} on LSDS"),
        source: e,
    };
    let fitted = match model {
        Model::Forest => ClassifierModel::RandomForest(
            RandomForest::fit(&x, &y, 2, &forest_params(seed))
                .map_err(|e| fit_error(Box::new(e)))?,
        ),
        Model::Boosting => ClassifierModel::GradientBoosting(
            GradientBoosting::fit(&x, &y, &boosting_params(seed))
                .map_err(|e| fit_error(Box::new(e)))?,
        ),
    };
    let names: Vec<&str> = cols.iter().map(|&c| FEATURES[c]).collect();
    let trained_on = format!(
        "LSDS slip_detection ({}), {} rows, the authors' settings, seed {seed}",
        files
            .iter()
            .map(|f| format!("{}: {} rows", relative(&f.path), f.rows.len()))
            .collect::<Vec<_>>()
            .join(", "),
        x.len()
    );
    SlipClassifier::new(&names, trained_on, fitted).map_err(|e| fit_error(Box::new(e)))
}

/// The last two components of a path (`Slip/bigmarker.csv`), for headers that
/// do not carry a machine's folders.
fn relative(path: &Path) -> String {
    let parts: Vec<String> = path
        .components()
        .rev()
        .take(2)
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    parts.into_iter().rev().collect::<Vec<_>>().join("/")
}

/// Share of `files`' rows the classifier calls right at P ≥ 0.5.
pub fn training_accuracy(files: &[SlipDetectionFile], classifier: &SlipClassifier) -> f64 {
    let (mut right, mut n) = (0usize, 0usize);
    for f in files {
        for row in &f.rows {
            let mut full = [0.0; 13];
            full.copy_from_slice(&row[..13]);
            right += usize::from((classifier.slip_probability(&full) >= 0.5) == f.slip);
            n += 1;
        }
    }
    right as f64 / n.max(1) as f64
}
