//! # gentlegrip-slip-classifier
//!
//! Paper 002's slip classifiers (*slip-aware-handling-gelsight-vit*, §2.2) as
//! files the control loop reads once: a random forest (`gentlegrip-forest`)
//! or gradient-boosted trees (`gentlegrip-boosting`) over a named subset of
//! the 13 LSDS marker features of one camera frame, giving P(slip).
//!
//! The file is JSON: a header ([`FORMAT`], the feature names in the model's
//! column order, what it was trained on) and the model. Reading checks
//! everything prediction relies on — known feature names without repeats,
//! their count equal to the model's, two classes, every tree's indices in
//! range and pointing forward — so a file from elsewhere can fail to load but
//! cannot make prediction panic or loop.

use gentlegrip_boosting::GradientBoosting;
use gentlegrip_datasets::lsds::FEATURES;
use gentlegrip_forest::RandomForest;
use serde::{Deserialize, Serialize};

/// The `format` field every file carries.
pub const FORMAT: &str = "gentlegrip-slip-classifier/1";

/// Why a file was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SlipClassifierError {
    /// Not JSON of this shape.
    #[error("not a slip-classifier file: {0}")]
    Parse(String),
    /// Another format or version.
    #[error("format `{found}`: this build reads `{FORMAT}`")]
    Format {
        /// The file's format field.
        found: String,
    },
    /// A feature name that is not an LSDS feature, or one named twice.
    #[error("feature `{name}`: {why}")]
    Feature {
        /// The name.
        name: String,
        /// Unknown or repeated.
        why: &'static str,
    },
    /// The header names a different number of features than the model reads.
    #[error("the header names {named} features, the model reads {model}")]
    FeatureCount {
        /// Names in the header.
        named: usize,
        /// The model's input width.
        model: usize,
    },
    /// The model itself is inconsistent.
    #[error("the model: {0}")]
    Model(String),
}

/// The fitted model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClassifierModel {
    /// A random forest over two classes (no slip, slip).
    RandomForest(RandomForest),
    /// Gradient-boosted trees; class 1 is slip.
    GradientBoosting(GradientBoosting),
}

/// A slip classifier file: header and model. Every way of making one
/// ([`Self::new`], [`Self::from_json`], serde) checks it, so a value of this
/// type always predicts without panicking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Unchecked")]
pub struct SlipClassifier {
    format: String,
    features: Vec<String>,
    trained_on: String,
    model: ClassifierModel,
    /// Each feature's column in [`FEATURES`], filled by the check.
    #[serde(skip)]
    columns: Vec<usize>,
}

/// The file as read, before its checks.
#[derive(Deserialize)]
struct Unchecked {
    format: String,
    features: Vec<String>,
    trained_on: String,
    model: ClassifierModel,
}

impl TryFrom<Unchecked> for SlipClassifier {
    type Error = SlipClassifierError;

    fn try_from(u: Unchecked) -> Result<Self, Self::Error> {
        let mut c = SlipClassifier {
            format: u.format,
            features: u.features,
            trained_on: u.trained_on,
            model: u.model,
            columns: Vec::new(),
        };
        c.check()?;
        Ok(c)
    }
}

impl SlipClassifier {
    /// A classifier over `features` (LSDS names), checked as a file would be.
    pub fn new(
        features: &[&str],
        trained_on: String,
        model: ClassifierModel,
    ) -> Result<Self, SlipClassifierError> {
        let mut c = SlipClassifier {
            format: FORMAT.into(),
            features: features.iter().map(|s| s.to_string()).collect(),
            trained_on,
            model,
            columns: Vec::new(),
        };
        c.check()?;
        Ok(c)
    }

    /// Read and check a file's text.
    pub fn from_json(text: &str) -> Result<Self, SlipClassifierError> {
        let unchecked: Unchecked =
            serde_json::from_str(text).map_err(|e| SlipClassifierError::Parse(e.to_string()))?;
        Self::try_from(unchecked)
    }

    /// The features the model reads, in its column order (LSDS names).
    pub fn features(&self) -> &[String] {
        &self.features
    }

    /// What it was trained on (files, rows, settings), for people.
    pub fn trained_on(&self) -> &str {
        &self.trained_on
    }

    /// The model.
    pub fn model(&self) -> &ClassifierModel {
        &self.model
    }

    /// The file's text.
    pub fn to_json(&self) -> String {
        // Plain data with string keys: serialisation cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }

    fn check(&mut self) -> Result<(), SlipClassifierError> {
        if self.format != FORMAT {
            return Err(SlipClassifierError::Format {
                found: self.format.clone(),
            });
        }
        let mut columns = Vec::with_capacity(self.features.len());
        for name in &self.features {
            let col = FEATURES.iter().position(|f| f == name).ok_or_else(|| {
                SlipClassifierError::Feature {
                    name: name.clone(),
                    why: "not one of the 13 LSDS features",
                }
            })?;
            if columns.contains(&col) {
                return Err(SlipClassifierError::Feature {
                    name: name.clone(),
                    why: "named twice",
                });
            }
            columns.push(col);
        }
        let model_features = match &self.model {
            ClassifierModel::RandomForest(f) => {
                f.validate().map_err(SlipClassifierError::Model)?;
                if f.classes() != 2 {
                    return Err(SlipClassifierError::Model(format!(
                        "{} classes: a slip classifier has two",
                        f.classes()
                    )));
                }
                f.features()
            }
            ClassifierModel::GradientBoosting(g) => {
                g.validate().map_err(SlipClassifierError::Model)?;
                g.features()
            }
        };
        if model_features != columns.len() {
            return Err(SlipClassifierError::FeatureCount {
                named: columns.len(),
                model: model_features,
            });
        }
        self.columns = columns;
        Ok(())
    }

    /// Each model input's column in the 13 LSDS features.
    pub fn columns(&self) -> &[usize] {
        &self.columns
    }

    /// The model's name for reports.
    pub fn kind(&self) -> &'static str {
        match self.model {
            ClassifierModel::RandomForest(_) => "random forest",
            ClassifierModel::GradientBoosting(_) => "gradient boosting",
        }
    }

    /// P(slip) for one frame's 13 LSDS features (in [`FEATURES`] order): the
    /// model's columns are picked from it. Real-time safe: no allocation for
    /// up to 13 inputs.
    pub fn slip_probability(&self, lsds_row: &[f64; 13]) -> f64 {
        let mut x = [0.0; 13];
        for (slot, &col) in x.iter_mut().zip(&self.columns) {
            *slot = lsds_row[col];
        }
        let x = &x[..self.columns.len()];
        match &self.model {
            ClassifierModel::RandomForest(f) => {
                let mut p = [0.0; 2];
                f.predict_proba(x, &mut p);
                p[1]
            }
            ClassifierModel::GradientBoosting(g) => g.probability(x),
        }
    }
}
