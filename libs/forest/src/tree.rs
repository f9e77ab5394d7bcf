//! One CART classification tree (Gini impurity, random feature subsets).

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// How a tree grows.
pub(crate) struct Growth {
    pub classes: usize,
    pub max_features: usize,
    pub min_samples_leaf: usize,
    pub min_samples_split: usize,
    pub max_depth: usize,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
enum Node {
    /// Go left when `row[feature] <= threshold`.
    Split {
        feature: usize,
        threshold: f64,
        left: usize,
        right: usize,
    },
    /// Class frequencies at the leaf start at `offset` in the tree's leaf table.
    Leaf { offset: usize },
}

/// A fitted classification tree.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tree {
    nodes: Vec<Node>,
    classes: usize,
    /// Class frequencies of every leaf, `classes` values each.
    leaves: Vec<f64>,
}

fn gini(counts: &[f64], n: f64) -> f64 {
    if n <= 0.0 {
        return 0.0;
    }
    1.0 - counts.iter().map(|c| (c / n) * (c / n)).sum::<f64>()
}

impl Tree {
    /// Grow a tree on a bootstrap sample (n draws with replacement) of the rows.
    pub(crate) fn grow_bootstrapped(
        rows: &[Vec<f64>],
        labels: &[usize],
        growth: &Growth,
        rng: &mut ChaCha8Rng,
    ) -> Tree {
        let n = rows.len();
        let mut sample: Vec<usize> = (0..n).map(|_| rng.random_range(0..n)).collect();
        let mut tree = Tree {
            nodes: Vec::new(),
            classes: growth.classes,
            leaves: Vec::new(),
        };
        let mut features: Vec<usize> = (0..rows[0].len()).collect();
        tree.grow(rows, labels, growth, rng, &mut sample, &mut features, 0);
        tree
    }

    /// Class frequencies at the leaf `row` falls into. Real-time safe.
    pub fn leaf(&self, row: &[f64]) -> &[f64] {
        let mut i = 0;
        loop {
            match self.nodes[i] {
                Node::Split {
                    feature,
                    threshold,
                    left,
                    right,
                } => {
                    i = if row[feature] <= threshold {
                        left
                    } else {
                        right
                    }
                }
                Node::Leaf { offset } => return &self.leaves[offset..offset + self.classes],
            }
        }
    }

    /// Checks a tree read from a file: every split reads a feature below
    /// `features` with a threshold that is not NaN and points forward (so
    /// every path ends), and every leaf's frequencies lie in the table.
    pub fn validate(&self, features: usize) -> Result<(), String> {
        let n = self.nodes.len();
        if n == 0 {
            return Err("a tree without nodes".into());
        }
        if self.leaves.iter().any(|v| !(0.0..=1.0).contains(v)) {
            return Err("a leaf frequency is not a share in [0, 1]".into());
        }
        for (i, node) in self.nodes.iter().enumerate() {
            match *node {
                Node::Split {
                    feature,
                    threshold,
                    left,
                    right,
                } => {
                    if feature >= features || threshold.is_nan() {
                        return Err(format!(
                            "node {i} splits on feature {feature} (of {features}) at {threshold}"
                        ));
                    }
                    if left <= i || right <= i || left >= n || right >= n {
                        return Err(format!(
                            "node {i}'s children {left} and {right} are not later nodes of {n}"
                        ));
                    }
                }
                Node::Leaf { offset } => {
                    if offset
                        .checked_add(self.classes)
                        .is_none_or(|end| end > self.leaves.len())
                    {
                        return Err(format!("leaf {i}'s frequencies lie outside the table"));
                    }
                }
            }
        }
        Ok(())
    }

    /// Number of classes the leaves hold.
    pub fn classes(&self) -> usize {
        self.classes
    }

    fn push_leaf(&mut self, labels: &[usize], sample: &[usize]) -> usize {
        let offset = self.leaves.len();
        self.leaves.resize(offset + self.classes, 0.0);
        for &s in sample {
            self.leaves[offset + labels[s]] += 1.0;
        }
        let n = sample.len().max(1) as f64;
        self.leaves[offset..].iter_mut().for_each(|c| *c /= n);
        self.nodes.push(Node::Leaf { offset });
        self.nodes.len() - 1
    }

    // A tree node needs the data, the growth rules, the draw and its own sample.
    #[allow(clippy::too_many_arguments)]
    fn grow(
        &mut self,
        rows: &[Vec<f64>],
        labels: &[usize],
        growth: &Growth,
        rng: &mut ChaCha8Rng,
        sample: &mut [usize],
        features: &mut [usize],
        depth: usize,
    ) -> usize {
        let first = labels[sample[0]];
        let pure = sample.iter().all(|&s| labels[s] == first);
        if pure
            || depth >= growth.max_depth
            || sample.len() < growth.min_samples_split
            || sample.len() < 2 * growth.min_samples_leaf
        {
            return self.push_leaf(labels, sample);
        }
        let Some((feature, threshold)) = best_split(rows, labels, growth, rng, sample, features)
        else {
            return self.push_leaf(labels, sample);
        };
        // Partition the sample in place: left part ≤ threshold.
        let mut k = 0;
        for i in 0..sample.len() {
            if rows[sample[i]][feature] <= threshold {
                sample.swap(i, k);
                k += 1;
            }
        }
        let me = self.nodes.len();
        self.nodes.push(Node::Leaf { offset: 0 });
        let (l, r) = sample.split_at_mut(k);
        let left = self.grow(rows, labels, growth, rng, l, features, depth + 1);
        let right = self.grow(rows, labels, growth, rng, r, features, depth + 1);
        self.nodes[me] = Node::Split {
            feature,
            threshold,
            left,
            right,
        };
        me
    }
}

/// The Gini-best (feature, threshold) among `max_features` features drawn without
/// replacement (more are tried, as scikit-learn does, while none has split), or
/// `None` when no feature separates the sample with both sides large enough.
fn best_split(
    rows: &[Vec<f64>],
    labels: &[usize],
    growth: &Growth,
    rng: &mut ChaCha8Rng,
    sample: &[usize],
    features: &mut [usize],
) -> Option<(usize, f64)> {
    let n = sample.len() as f64;
    let mut total = vec![0.0; growth.classes];
    for &s in sample {
        total[labels[s]] += 1.0;
    }
    let parent = gini(&total, n);
    let mut best: Option<(f64, usize, f64)> = None;
    let mut order: Vec<usize> = sample.to_vec();
    let mut left = vec![0.0; growth.classes];
    let p = features.len();
    for tried in 0..p {
        if tried >= growth.max_features && best.is_some() {
            break;
        }
        // Partial Fisher–Yates: the next feature not yet tried.
        let j = rng.random_range(tried..p);
        features.swap(tried, j);
        let f = features[tried];
        order.sort_by(|&a, &b| rows[a][f].total_cmp(&rows[b][f]));
        left.fill(0.0);
        for k in 0..order.len() - 1 {
            left[labels[order[k]]] += 1.0;
            let (x, next) = (rows[order[k]][f], rows[order[k + 1]][f]);
            let nl = (k + 1) as f64;
            if x == next
                || (k + 1) < growth.min_samples_leaf
                || order.len() - (k + 1) < growth.min_samples_leaf
            {
                continue;
            }
            let nr = n - nl;
            let right: f64 = total
                .iter()
                .zip(&left)
                .map(|(t, l)| {
                    let r = t - l;
                    (r / nr) * (r / nr)
                })
                .sum();
            let impurity = nl / n * gini(&left, nl) + nr / n * (1.0 - right);
            if impurity < parent - 1e-12 && best.is_none_or(|(b, _, _)| impurity < b) {
                best = Some((impurity, f, 0.5 * (x + next)));
            }
        }
    }
    best.map(|(_, f, t)| (f, t))
}
