//! # gentlegrip-forest
//!
//! A random-forest classifier (Breiman 2001): each tree is a CART grown on a
//! bootstrap sample with the Gini impurity, trying a random subset of √p features
//! at every node; the forest averages the trees' leaf class frequencies.
//! Deterministic for its seed (each tree draws from its own ChaCha stream, so the
//! result does not depend on how many threads grow the trees).
//!
//! Training allocates; [`RandomForest::predict_proba`] does not, so a fitted forest
//! can classify inside a control tick.
//!
//! | parameter | default | meaning |
//! |---|---|---|
//! | `trees` | 300 | trees in the forest |
//! | `max_features` | √p | features tried per split |
//! | `min_samples_leaf` | 1 | smallest leaf |
//! | `min_samples_split` | 2 | smallest node that is split |
//! | `max_depth` | none | deepest tree |
//! | `seed` | 0 | bootstrap and feature draws |

mod tree;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
pub use tree::Tree;

/// Why a forest cannot be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ForestError {
    /// No samples, or no features.
    #[error("cannot fit a forest on {samples} sample(s) of {features} feature(s)")]
    Empty {
        /// Samples given.
        samples: usize,
        /// Features per sample.
        features: usize,
    },
    /// The rows do not all have the same length, or labels and rows differ in number.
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
    /// A label is not below the class count.
    #[error("sample {row} has label {label}, but there are only {classes} classes")]
    Label {
        /// The sample.
        row: usize,
        /// Its label.
        label: usize,
        /// Classes declared.
        classes: usize,
    },
}

/// How a forest is grown.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ForestParams {
    /// Trees (default 300).
    pub trees: usize,
    /// Features tried per split (default: √p, rounded).
    pub max_features: Option<usize>,
    /// Smallest number of samples in a leaf (default 1).
    pub min_samples_leaf: usize,
    /// Smallest number of samples a node needs to be split (default 2). Like
    /// `min_samples_leaf`, it counts a tree's bootstrap draws, repeats included
    /// (scikit-learn counts distinct samples).
    pub min_samples_split: usize,
    /// Deepest tree (default: unlimited).
    pub max_depth: Option<usize>,
    /// Seed of the bootstrap and feature draws (default 0).
    pub seed: u64,
}

impl Default for ForestParams {
    fn default() -> Self {
        ForestParams {
            trees: 300,
            max_features: None,
            min_samples_leaf: 1,
            min_samples_split: 2,
            max_depth: None,
            seed: 0,
        }
    }
}

/// A fitted random forest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RandomForest {
    classes: usize,
    features: usize,
    trees: Vec<Tree>,
}

impl RandomForest {
    /// Fit on `rows` (one feature vector per sample) with labels `labels` in
    /// `0..classes`.
    pub fn fit(
        rows: &[Vec<f64>],
        labels: &[usize],
        classes: usize,
        params: &ForestParams,
    ) -> Result<Self, ForestError> {
        let features = rows.first().map_or(0, Vec::len);
        if rows.is_empty() || features == 0 || params.trees == 0 {
            return Err(ForestError::Empty {
                samples: rows.len(),
                features,
            });
        }
        if labels.len() != rows.len() {
            return Err(ForestError::Shape {
                row: labels.len().min(rows.len()),
                got: labels.len(),
                expected: rows.len(),
            });
        }
        for (r, row) in rows.iter().enumerate() {
            if row.len() != features {
                return Err(ForestError::Shape {
                    row: r,
                    got: row.len(),
                    expected: features,
                });
            }
            if let Some(f) = row.iter().position(|v| !v.is_finite()) {
                return Err(ForestError::NonFinite { row: r, feature: f });
            }
            if labels[r] >= classes {
                return Err(ForestError::Label {
                    row: r,
                    label: labels[r],
                    classes,
                });
            }
        }
        let max_features = params
            .max_features
            .unwrap_or_else(|| (features as f64).sqrt().round() as usize)
            .clamp(1, features);
        let grow = tree::Growth {
            classes,
            max_features,
            min_samples_leaf: params.min_samples_leaf.max(1),
            min_samples_split: params.min_samples_split.max(2),
            max_depth: params.max_depth.unwrap_or(usize::MAX),
        };
        let trees = (0..params.trees)
            .into_par_iter()
            .map(|t| {
                let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
                rng.set_stream(t as u64);
                Tree::grow_bootstrapped(rows, labels, &grow, &mut rng)
            })
            .collect();
        Ok(RandomForest {
            classes,
            features,
            trees,
        })
    }

    /// Checks a forest read from a file (see [`Tree::validate`]): at least
    /// one tree, every tree over the forest's features and classes, so that
    /// prediction cannot index out of bounds or loop.
    pub fn validate(&self) -> Result<(), String> {
        if self.trees.is_empty() || self.classes == 0 || self.features == 0 {
            return Err(format!(
                "{} trees, {} classes, {} features: need at least one of each",
                self.trees.len(),
                self.classes,
                self.features
            ));
        }
        for (t, tree) in self.trees.iter().enumerate() {
            if tree.classes() != self.classes {
                return Err(format!(
                    "tree {t} has {} classes, the forest {}",
                    tree.classes(),
                    self.classes
                ));
            }
            tree.validate(self.features)
                .map_err(|e| format!("tree {t}: {e}"))?;
        }
        Ok(())
    }

    /// Number of classes.
    pub fn classes(&self) -> usize {
        self.classes
    }

    /// Features per sample.
    pub fn features(&self) -> usize {
        self.features
    }

    /// Class probabilities of `row` into `out` (length [`Self::classes`]): the mean of
    /// the trees' leaf class frequencies. Real-time safe: no allocation. A row of the
    /// wrong length, or an `out` of the wrong length, leaves `out` as NaN.
    pub fn predict_proba(&self, row: &[f64], out: &mut [f64]) {
        if row.len() != self.features || out.len() != self.classes {
            out.fill(f64::NAN);
            return;
        }
        out.fill(0.0);
        for t in &self.trees {
            for (o, p) in out.iter_mut().zip(t.leaf(row)) {
                *o += p;
            }
        }
        let n = self.trees.len() as f64;
        out.iter_mut().for_each(|o| *o /= n);
    }

    /// The most probable class of `row` (ties to the lower class).
    pub fn predict(&self, row: &[f64]) -> usize {
        let mut p = vec![0.0; self.classes];
        self.predict_proba(row, &mut p);
        argmax(&p)
    }
}

/// Index of the largest value (the first of equals; 0 for an empty slice).
pub fn argmax(values: &[f64]) -> usize {
    let mut best = 0;
    for (i, v) in values.iter().enumerate() {
        if *v > values[best] {
            best = i;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn xor_data() -> (Vec<Vec<f64>>, Vec<usize>) {
        let mut rows = Vec::new();
        let mut labels = Vec::new();
        for i in 0..20 {
            for j in 0..20 {
                let (x, y) = (i as f64 / 19.0, j as f64 / 19.0);
                rows.push(vec![x, y, 0.5]);
                labels.push(usize::from((x > 0.5) != (y > 0.5)));
            }
        }
        (rows, labels)
    }

    #[test]
    fn learns_xor_which_no_single_split_can() {
        let (rows, labels) = xor_data();
        let params = ForestParams {
            trees: 25,
            ..ForestParams::default()
        };
        let f = RandomForest::fit(&rows, &labels, 2, &params).unwrap();
        for (x, y, want) in [(0.2, 0.2, 0), (0.8, 0.2, 1), (0.2, 0.8, 1), (0.8, 0.8, 0)] {
            assert_eq!(f.predict(&[x, y, 0.5]), want, "({x}, {y})");
        }
        let mut p = [0.0; 2];
        f.predict_proba(&[0.9, 0.1, 0.5], &mut p);
        assert!((p[0] + p[1] - 1.0).abs() < 1e-12 && p[1] > 0.9, "{p:?}");
    }

    #[test]
    fn the_same_seed_grows_the_same_forest() {
        let (rows, labels) = xor_data();
        let params = ForestParams {
            trees: 10,
            seed: 7,
            ..ForestParams::default()
        };
        let a = RandomForest::fit(&rows, &labels, 2, &params).unwrap();
        let b = RandomForest::fit(&rows, &labels, 2, &params).unwrap();
        assert_eq!(a, b);
        let c = RandomForest::fit(&rows, &labels, 2, &ForestParams { seed: 8, ..params }).unwrap();
        assert_ne!(a, c);
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let p = ForestParams::default();
        assert!(matches!(
            RandomForest::fit(&[], &[], 2, &p),
            Err(ForestError::Empty { .. })
        ));
        assert!(matches!(
            RandomForest::fit(&[vec![1.0], vec![1.0, 2.0]], &[0, 1], 2, &p),
            Err(ForestError::Shape { row: 1, .. })
        ));
        assert!(matches!(
            RandomForest::fit(&[vec![f64::NAN]], &[0], 2, &p),
            Err(ForestError::NonFinite { row: 0, feature: 0 })
        ));
        assert!(matches!(
            RandomForest::fit(&[vec![1.0]], &[3], 2, &p),
            Err(ForestError::Label { label: 3, .. })
        ));
        let f = RandomForest::fit(&[vec![1.0], vec![2.0]], &[0, 1], 2, &p).unwrap();
        let mut out = [0.0; 2];
        f.predict_proba(&[1.0, 2.0], &mut out);
        assert!(out.iter().all(|v| v.is_nan()), "wrong row length");
    }
}
