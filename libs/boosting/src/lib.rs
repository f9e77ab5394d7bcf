//! # gentlegrip-boosting
//!
//! Gradient boosting for two classes (Friedman, "Greedy function
//! approximation: a gradient boosting machine", Ann. Statist. 2001), as
//! scikit-learn's `GradientBoostingClassifier` does it with its defaults
//! (log-loss, no subsampling, every feature tried at every split):
//!
//! 1. F₀ = log(p/(1 − p)) with p the training share of class 1.
//! 2. For each stage m: the residuals r = y − σ(F) are fitted by a regression
//!    tree grown by least squares (the split maximising S_l²/n_l + S_r²/n_r,
//!    S the residuals' sums: scikit-learn ≥ 1.4's `squared_error`; its older
//!    `friedman_mse` picks the same split but for ties and rounding).
//! 3. Each leaf's value becomes one Newton step for the log-loss,
//!    Σr / Σσ(1 − σ) over its samples.
//! 4. F += ν·tree, with ν the learning rate.
//!
//! P(class 1) = σ(F). Why our own code rather than a crate: the issue asks
//! for parity with scikit-learn on committed fixtures, and the split rules that
//! parity needs are not what any maintained Rust crate implements. They are:
//! - thresholds at midpoints between distinct values;
//! - nodes below `min_samples_split` kept as leaves;
//! - a node whose residuals are all equal kept as a leaf;
//! - the first best split kept on ties;
//! - feature values rounded to single precision inside the trees, as
//!   scikit-learn's trees store them.
//!
//! The code is ~250 lines on the same CART shape as `gentlegrip-forest`. Test:
//! probabilities equal scikit-learn's to 1e-9 on the committed fixture
//! (`scripts/boosting_fixtures.py`).
//!
//! Ties between equally good splits of two features (common in the first
//! stages, where the residuals take two values) go to the feature visited
//! first. The visiting order is scikit-learn's: its xorshift generator
//! permutes the features in place at each node, with the features known to be
//! constant. Given scikit-learn's per-tree seeds
//! ([`GradientBoosting::fit_with_splitter_seeds`]), the trees are its own.
//!
//! Fitting allocates; [`GradientBoosting::probability`] does not.
//!
//! | parameter | default | meaning |
//! |---|---|---|
//! | `stages` | 100 | boosting stages (trees) |
//! | `learning_rate` | 0.1 | shrinkage ν |
//! | `max_depth` | 3 | deepest tree |
//! | `min_samples_split` | 2 | smallest node that is split |
//! | `min_samples_leaf` | 1 | smallest leaf |
//! | `seed` | 0 | the feature order's seed (ties) |

mod tree;

use serde::{Deserialize, Serialize};
use tree::RegressionTree;

/// Why a model cannot be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BoostingError {
    /// No samples, no features or no stages.
    #[error(
        "cannot fit boosting on {samples} sample(s) of {features} feature(s) with {stages} stage(s)"
    )]
    Empty {
        /// Samples given.
        samples: usize,
        /// Features per sample.
        features: usize,
        /// Stages asked for.
        stages: usize,
    },
    /// Rows of different lengths, or labels and rows differing in number.
    #[error("sample {row} has {got} values where {expected} were expected")]
    Shape {
        /// The offending sample.
        row: usize,
        /// Its length.
        got: usize,
        /// The length expected.
        expected: usize,
    },
    /// A feature value is NaN or infinite.
    #[error("sample {row}, feature {feature} is not finite")]
    NonFinite {
        /// The sample.
        row: usize,
        /// The feature.
        feature: usize,
    },
    /// A label other than 0 or 1.
    #[error("sample {row} has label {label}; boosting here separates two classes, 0 and 1")]
    Label {
        /// The sample.
        row: usize,
        /// Its label.
        label: usize,
    },
    /// Every sample has the same label: there is nothing to separate.
    #[error("every sample has label {label}: two classes are needed")]
    OneClass {
        /// The one label.
        label: usize,
    },
    /// A setting out of range.
    #[error("{what}")]
    Setting {
        /// Which setting and why.
        what: &'static str,
    },
}

/// How the model is grown; the defaults are scikit-learn's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BoostingParams {
    /// Boosting stages (default 100).
    pub stages: usize,
    /// Shrinkage ν of each stage, in (0, 1] (default 0.1).
    pub learning_rate: f64,
    /// Deepest tree (default 3).
    pub max_depth: usize,
    /// Smallest node that is split (default 2).
    pub min_samples_split: usize,
    /// Smallest leaf (default 1).
    pub min_samples_leaf: usize,
    /// Seed of the order features are visited in, which decides ties
    /// between equally good splits of different features (default 0).
    pub seed: u64,
}

impl Default for BoostingParams {
    fn default() -> Self {
        BoostingParams {
            stages: 100,
            learning_rate: 0.1,
            max_depth: 3,
            min_samples_split: 2,
            min_samples_leaf: 1,
            seed: 0,
        }
    }
}

/// A fitted two-class gradient-boosting model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GradientBoosting {
    features: usize,
    initial: f64,
    learning_rate: f64,
    trees: Vec<RegressionTree>,
}

fn sigmoid(x: f64) -> f64 {
    if x >= 0.0 {
        1.0 / (1.0 + (-x).exp())
    } else {
        let e = x.exp();
        e / (1.0 + e)
    }
}

impl GradientBoosting {
    /// Fit on `rows` (one feature vector per sample) with labels 0 or 1.
    pub fn fit(
        rows: &[Vec<f64>],
        labels: &[usize],
        params: &BoostingParams,
    ) -> Result<Self, BoostingError> {
        // Each tree's splitter seed, drawn from the params' seed (splitmix64).
        let mut state = params.seed;
        let seeds: Vec<u32> = (0..params.stages)
            .map(|_| {
                state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
                let mut z = state;
                z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                ((z ^ (z >> 31)) % u64::from(tree::RAND_R_MAX)) as u32
            })
            .collect();
        Self::fit_with_splitter_seeds(rows, labels, params, &seeds)
    }

    /// Fit with each tree's splitter seeded by `seeds[m]` (one per stage): the
    /// seeds scikit-learn draws from its `random_state` (one
    /// `randint(0, 2³¹ − 1)` per stage), which gives its trees exactly,
    /// ties included. `params.seed` is not used.
    pub fn fit_with_splitter_seeds(
        rows: &[Vec<f64>],
        labels: &[usize],
        params: &BoostingParams,
        seeds: &[u32],
    ) -> Result<Self, BoostingError> {
        if seeds.len() != params.stages {
            return Err(BoostingError::Setting {
                what: "one splitter seed per stage is needed",
            });
        }
        let features = rows.first().map_or(0, Vec::len);
        if rows.is_empty() || features == 0 || params.stages == 0 {
            return Err(BoostingError::Empty {
                samples: rows.len(),
                features,
                stages: params.stages,
            });
        }
        if !(params.learning_rate > 0.0 && params.learning_rate <= 1.0) {
            return Err(BoostingError::Setting {
                what: "learning_rate must lie in (0, 1]",
            });
        }
        if params.max_depth == 0 {
            return Err(BoostingError::Setting {
                what: "max_depth must be at least 1",
            });
        }
        if labels.len() != rows.len() {
            return Err(BoostingError::Shape {
                row: labels.len().min(rows.len()),
                got: labels.len(),
                expected: rows.len(),
            });
        }
        for (r, row) in rows.iter().enumerate() {
            if row.len() != features {
                return Err(BoostingError::Shape {
                    row: r,
                    got: row.len(),
                    expected: features,
                });
            }
            if let Some(f) = row.iter().position(|v| !v.is_finite()) {
                return Err(BoostingError::NonFinite { row: r, feature: f });
            }
            if labels[r] > 1 {
                return Err(BoostingError::Label {
                    row: r,
                    label: labels[r],
                });
            }
        }
        let y: Vec<f64> = labels.iter().map(|&l| l as f64).collect();
        let p = y.iter().sum::<f64>() / y.len() as f64;
        if p == 0.0 || p == 1.0 {
            return Err(BoostingError::OneClass { label: labels[0] });
        }
        let initial = (p / (1.0 - p)).ln();
        let growth = tree::Growth {
            max_depth: params.max_depth,
            min_samples_split: params.min_samples_split.max(2),
            min_samples_leaf: params.min_samples_leaf.max(1),
        };
        let columns = tree::Columns::new(rows);
        let mut raw = vec![initial; rows.len()];
        let mut residual = vec![0.0; rows.len()];
        let mut trees = Vec::with_capacity(params.stages);
        for &seed in seeds {
            for ((r, &f), &t) in residual.iter_mut().zip(&raw).zip(&y) {
                *r = t - sigmoid(f);
            }
            let mut tree = RegressionTree::grow(&columns, &residual, &growth, seed);
            // Newton step per leaf: Σ r / Σ σ(1 − σ) over the leaf's samples.
            let leaves = tree.leaf_count();
            let (mut num, mut den) = (vec![0.0; leaves], vec![0.0; leaves]);
            let leaf_of: Vec<usize> = rows.iter().map(|row| tree.leaf_index(row)).collect();
            for (i, &leaf) in leaf_of.iter().enumerate() {
                let s = sigmoid(raw[i]);
                num[leaf] += residual[i];
                den[leaf] += s * (1.0 - s);
            }
            for leaf in 0..leaves {
                let value = if den[leaf].abs() < 1e-150 {
                    0.0
                } else {
                    num[leaf] / den[leaf]
                };
                tree.set_leaf_value(leaf, value);
            }
            for (i, &leaf) in leaf_of.iter().enumerate() {
                raw[i] += params.learning_rate * tree.leaf_value(leaf);
            }
            trees.push(tree);
        }
        Ok(GradientBoosting {
            features,
            initial,
            learning_rate: params.learning_rate,
            trees,
        })
    }

    /// Features per sample.
    pub fn features(&self) -> usize {
        self.features
    }

    /// Checks a model read from a file: features, initial score and learning
    /// rate finite and sensible, every tree valid (see the tree's checks), so
    /// that prediction cannot index out of bounds or loop.
    pub fn validate(&self) -> Result<(), String> {
        if self.features == 0 || self.trees.is_empty() {
            return Err(format!(
                "{} features and {} stages: need at least one of each",
                self.features,
                self.trees.len()
            ));
        }
        if !(self.initial.is_finite() && self.learning_rate.is_finite() && self.learning_rate > 0.0)
        {
            return Err(
                "the initial score is not finite or the learning rate not a positive number".into(),
            );
        }
        for (m, tree) in self.trees.iter().enumerate() {
            tree.validate(self.features)
                .map_err(|e| format!("stage {m}: {e}"))?;
        }
        Ok(())
    }

    /// Stages (trees).
    pub fn stages(&self) -> usize {
        self.trees.len()
    }

    /// The raw score F(row) (log-odds of class 1). Real-time safe.
    pub fn decision(&self, row: &[f64]) -> f64 {
        self.initial
            + self.learning_rate
                * self
                    .trees
                    .iter()
                    .map(|t| t.leaf_value(t.leaf_index(row)))
                    .sum::<f64>()
    }

    /// P(class 1 | row). `row` must have [`Self::features`] values. Real-time safe.
    pub fn probability(&self, row: &[f64]) -> f64 {
        sigmoid(self.decision(row))
    }

    /// The more probable class, 0 or 1 (1 when P > 0.5). Real-time safe.
    pub fn predict(&self, row: &[f64]) -> usize {
        usize::from(self.decision(row) > 0.0)
    }
}
