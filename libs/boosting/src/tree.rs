//! A regression tree grown on residuals by least squares, with
//! scikit-learn's split rules.

use serde::{Deserialize, Serialize};

/// scikit-learn's smallest gap between two values a split may fall in.
const FEATURE_THRESHOLD: f64 = 1e-7;

/// How a tree grows.
pub(crate) struct Growth {
    pub max_depth: usize,
    pub min_samples_split: usize,
    pub min_samples_leaf: usize,
}

/// scikit-learn's largest draw of its tree generator, 2³¹ − 1.
pub(crate) const RAND_R_MAX: u32 = 0x7FFF_FFFF;

/// The order a tree visits features in at each node: scikit-learn's
/// splitter state (a xorshift32 generator and the feature array it permutes
/// in place, with the features known to be constant), so that ties between
/// features fall as they do there.
struct FeatureOrder {
    state: u32,
    features: Vec<usize>,
    constant: Vec<usize>,
}

impl FeatureOrder {
    fn new(features: usize, seed: u32) -> Self {
        FeatureOrder {
            state: seed,
            features: (0..features).collect(),
            constant: vec![0; features],
        }
    }

    /// A draw in `low..high` (scikit-learn's `rand_int` over `our_rand_r`).
    fn draw(&mut self, low: usize, high: usize) -> usize {
        if self.state == 0 {
            self.state = 1; // scikit-learn's DEFAULT_SEED
        }
        self.state ^= self.state << 13;
        self.state ^= self.state >> 17;
        self.state ^= self.state << 5;
        let r = self.state % (RAND_R_MAX + 1);
        low + r as usize % (high - low)
    }
}

/// A feature value as the trees see it: rounded to single precision, as
/// scikit-learn's trees store their input, so thresholds fall where its do.
fn as_tree_value(v: f64) -> f64 {
    f64::from(v as f32)
}

/// The rows by column (in tree precision), for sorting a node's samples by one feature.
pub(crate) struct Columns {
    columns: Vec<Vec<f64>>,
}

impl Columns {
    pub(crate) fn new(rows: &[Vec<f64>]) -> Self {
        let features = rows.first().map_or(0, Vec::len);
        Columns {
            columns: (0..features)
                .map(|f| rows.iter().map(|r| as_tree_value(r[f])).collect())
                .collect(),
        }
    }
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
    /// The `leaf`-th leaf.
    Leaf { leaf: usize },
}

/// A fitted regression tree; its leaves' values are set after growing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct RegressionTree {
    nodes: Vec<Node>,
    values: Vec<f64>,
}

impl RegressionTree {
    /// Grow on `target` with the splitter seeded by `seed`.
    pub(crate) fn grow(columns: &Columns, target: &[f64], growth: &Growth, seed: u32) -> Self {
        let mut tree = RegressionTree {
            nodes: Vec::new(),
            values: Vec::new(),
        };
        let mut sample: Vec<usize> = (0..target.len()).collect();
        let mut work = Work {
            features: FeatureOrder::new(columns.columns.len(), seed),
        };
        tree.grow_node(columns, target, growth, &mut sample, &mut work, 0, 0);
        tree
    }

    fn push_leaf(&mut self, target: &[f64], sample: &[usize]) -> usize {
        let mean = sample.iter().map(|&s| target[s]).sum::<f64>() / sample.len().max(1) as f64;
        self.values.push(mean);
        self.nodes.push(Node::Leaf {
            leaf: self.values.len() - 1,
        });
        self.nodes.len() - 1
    }

    // A node needs the data, the rules, its sample, the shared work space,
    // its depth and how many features its parent found constant.
    #[allow(clippy::too_many_arguments)]
    fn grow_node(
        &mut self,
        columns: &Columns,
        target: &[f64],
        growth: &Growth,
        sample: &mut [usize],
        work: &mut Work,
        depth: usize,
        known_constant: usize,
    ) -> usize {
        let n = sample.len();
        let (sum, sum_sq) = sample.iter().fold((0.0, 0.0), |(s, q), &i| {
            (s + target[i], q + target[i] * target[i])
        });
        let impurity = sum_sq / n as f64 - (sum / n as f64).powi(2);
        if depth >= growth.max_depth
            || n < growth.min_samples_split
            || n < 2 * growth.min_samples_leaf
            || impurity <= f64::EPSILON
        {
            return self.push_leaf(target, sample);
        }
        let (best, constant) =
            best_split(columns, target, growth, sample, work, sum, known_constant);
        let Some((feature, threshold)) = best else {
            return self.push_leaf(target, sample);
        };
        // scikit-learn's in-place partition (swapping from the end), so the
        // children's samples, and the order their sums are taken in, are its own.
        let column = &columns.columns[feature];
        let (mut k, mut end) = (0, sample.len());
        while k < end {
            if column[sample[k]] <= threshold {
                k += 1;
            } else {
                end -= 1;
                sample.swap(k, end);
            }
        }
        let me = self.nodes.len();
        self.nodes.push(Node::Leaf { leaf: 0 });
        let (l, r) = sample.split_at_mut(k);
        let left = self.grow_node(columns, target, growth, l, work, depth + 1, constant);
        let right = self.grow_node(columns, target, growth, r, work, depth + 1, constant);
        self.nodes[me] = Node::Split {
            feature,
            threshold,
            left,
            right,
        };
        me
    }

    pub(crate) fn leaf_count(&self) -> usize {
        self.values.len()
    }

    pub(crate) fn set_leaf_value(&mut self, leaf: usize, value: f64) {
        self.values[leaf] = value;
    }

    /// Checks a tree read from a file: splits read a feature below
    /// `features`, thresholds are not NaN, children are later nodes (so every
    /// path ends), leaves index finite values.
    pub(crate) fn validate(&self, features: usize) -> Result<(), String> {
        let n = self.nodes.len();
        if n == 0 {
            return Err("a tree without nodes".into());
        }
        if self.values.iter().any(|v| !v.is_finite()) {
            return Err("a leaf value is not finite".into());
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
                Node::Leaf { leaf } => {
                    if leaf >= self.values.len() {
                        return Err(format!(
                            "node {i} names leaf {leaf} of {}",
                            self.values.len()
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    pub(crate) fn leaf_value(&self, leaf: usize) -> f64 {
        self.values[leaf]
    }

    /// The leaf `row` falls into. Real-time safe.
    pub(crate) fn leaf_index(&self, row: &[f64]) -> usize {
        let mut i = 0;
        loop {
            match self.nodes[i] {
                Node::Split {
                    feature,
                    threshold,
                    left,
                    right,
                } => {
                    i = if as_tree_value(row[feature]) <= threshold {
                        left
                    } else {
                        right
                    }
                }
                Node::Leaf { leaf } => return leaf,
            }
        }
    }
}

/// A tree's scratch: the feature order.
struct Work {
    features: FeatureOrder,
}

/// The split of `sample` with the largest Friedman improvement, visiting
/// every feature in scikit-learn's order (the first best kept on ties);
/// `None` when no feature has two values far enough apart with both sides at
/// least `min_samples_leaf`. Also returns how many features are now known to
/// be constant in this node (its children's `known_constant`).
fn best_split(
    columns: &Columns,
    target: &[f64],
    growth: &Growth,
    sample: &mut [usize],
    work: &mut Work,
    sum: f64,
    known_constant: usize,
) -> (Option<(usize, f64)>, usize) {
    let n = sample.len();
    let p = columns.columns.len();
    let mut best: Option<(f64, usize, f64)> = None;
    let (mut found, mut drawn, mut total) = (0, 0, known_constant);
    let (mut f_i, mut visited) = (p, 0);
    while f_i > total && (visited < p || visited <= found + drawn) {
        visited += 1;
        let fo = &mut work.features;
        let mut f_j = fo.draw(drawn, f_i - found);
        if f_j < known_constant {
            fo.features.swap(drawn, f_j);
            drawn += 1;
            continue;
        }
        f_j += found;
        let f = fo.features[f_j];
        let column = &columns.columns[f];
        // Sorted in place, as scikit-learn does: the last feature's order is
        // the one the final partition starts from.
        sample.sort_by(|&a, &b| column[a].total_cmp(&column[b]));
        if column[sample[n - 1]] <= column[sample[0]] + FEATURE_THRESHOLD {
            fo.features.swap(f_j, total);
            found += 1;
            total += 1;
            continue;
        }
        f_i -= 1;
        fo.features.swap(f_i, f_j);
        // The left sum moves as scikit-learn's criterion moves it: forward
        // from the last candidate, or back from the end when that is nearer.
        let (mut pos, mut sum_left) = (0, 0.0);
        for k in 1..n {
            let (x0, x1) = (column[sample[k - 1]], column[sample[k]]);
            if x1 <= x0 + FEATURE_THRESHOLD {
                continue;
            }
            if k < growth.min_samples_leaf || n - k < growth.min_samples_leaf {
                continue;
            }
            if k - pos <= n - k {
                for &i in &sample[pos..k] {
                    sum_left += target[i];
                }
            } else {
                sum_left = sum;
                for &i in sample[k..].iter().rev() {
                    sum_left -= target[i];
                }
            }
            pos = k;
            let (wl, wr) = (k as f64, (n - k) as f64);
            let sum_right = sum - sum_left;
            let proxy = sum_left * sum_left / wl + sum_right * sum_right / wr;
            if best.is_none_or(|(b, _, _)| proxy > b) {
                let mut threshold = x0 / 2.0 + x1 / 2.0;
                if threshold == x1 || !threshold.is_finite() {
                    threshold = x0;
                }
                best = Some((proxy, f, threshold));
            }
        }
    }
    // Restore the parent's constants for the sibling; record this node's.
    let fo = &mut work.features;
    fo.features[..known_constant].copy_from_slice(&fo.constant[..known_constant]);
    let (from, to) = (known_constant, known_constant + found);
    let newly: Vec<usize> = fo.features[from..to].to_vec();
    fo.constant[from..to].copy_from_slice(&newly);
    (best.map(|(_, f, t)| (f, t)), total)
}
