//! # gentlegrip-logistic
//!
//! Binary logistic regression, P(y = 1 | x) = σ(w·z + b), on features z
//! standardised with the training set's mean and standard deviation. The fit
//! minimises ½‖w‖² + C Σᵢ log-loss(yᵢ, pᵢ) (the intercept b unpenalised), the
//! objective of scikit-learn's `LogisticRegression` with its default L2 penalty,
//! by Newton's method: the objective is strictly convex, so a damped Newton step
//! with a Cholesky solve converges in a handful of iterations for the few dozen
//! features this is used with.
//!
//! Fitting allocates; [`LogisticModel::probability`] does not.
//!
//! | parameter | default | meaning |
//! |---|---|---|
//! | `c` | 1.0 | inverse L2 strength (scikit-learn's `C`) |
//! | `max_iterations` | 100 | Newton steps at most |
//! | `tolerance` | 1e-8 | stop when the gradient's largest component, over C n, is below it |

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Why a model cannot be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LogisticError {
    /// No samples, or no features.
    #[error("cannot fit on {samples} sample(s) of {features} feature(s)")]
    Empty {
        /// Samples given.
        samples: usize,
        /// Features per sample.
        features: usize,
    },
    /// The rows do not all have the same length, or labels and rows differ in number.
    #[error("sample {row} has {got} values where {expected} were expected")]
    Shape {
        /// The offending sample (or the label count, for a label mismatch).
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
    /// A parameter is out of range.
    #[error("{0}")]
    Parameter(&'static str),
    /// Newton's method did not reach the tolerance.
    #[error("no convergence after {iterations} Newton steps (gradient {gradient:e})")]
    NotConverged {
        /// Steps taken.
        iterations: usize,
        /// Largest gradient component at the end (unscaled).
        gradient: f64,
    },
}

/// How a model is fitted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LogisticParams {
    /// Inverse L2 strength C (> 0).
    pub c: f64,
    /// Newton steps at most.
    pub max_iterations: usize,
    /// Gradient tolerance: the largest component of the objective's gradient
    /// divided by C n (so it does not grow with the sample count).
    pub tolerance: f64,
}

impl Default for LogisticParams {
    fn default() -> Self {
        LogisticParams {
            c: 1.0,
            max_iterations: 100,
            tolerance: 1e-8,
        }
    }
}

/// A fitted model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogisticModel {
    /// Training means per feature.
    pub mean: Vec<f64>,
    /// Training standard deviations per feature (1 where a feature is constant).
    pub scale: Vec<f64>,
    /// Weights on the standardised features.
    pub weights: Vec<f64>,
    /// Intercept.
    pub intercept: f64,
    /// Newton steps taken.
    pub iterations: usize,
}

fn sigmoid(t: f64) -> f64 {
    if t >= 0.0 {
        1.0 / (1.0 + (-t).exp())
    } else {
        let e = t.exp();
        e / (1.0 + e)
    }
}

fn check(x: &[Vec<f64>], y: &[bool]) -> Result<usize, LogisticError> {
    let p = x.first().map_or(0, Vec::len);
    if x.is_empty() || p == 0 {
        return Err(LogisticError::Empty {
            samples: x.len(),
            features: p,
        });
    }
    if y.len() != x.len() {
        return Err(LogisticError::Shape {
            row: y.len(),
            got: y.len(),
            expected: x.len(),
        });
    }
    for (row, r) in x.iter().enumerate() {
        if r.len() != p {
            return Err(LogisticError::Shape {
                row,
                got: r.len(),
                expected: p,
            });
        }
        if let Some(feature) = r.iter().position(|v| !v.is_finite()) {
            return Err(LogisticError::NonFinite { row, feature });
        }
    }
    Ok(p)
}

impl LogisticModel {
    /// Fit on rows `x` with labels `y`.
    pub fn fit(x: &[Vec<f64>], y: &[bool], params: &LogisticParams) -> Result<Self, LogisticError> {
        let p = check(x, y)?;
        if !(params.c > 0.0 && params.c.is_finite()) {
            return Err(LogisticError::Parameter("C must be positive and finite"));
        }
        let n = x.len() as f64;
        let mut mean = vec![0.0; p];
        for r in x {
            for (m, v) in mean.iter_mut().zip(r) {
                *m += v / n;
            }
        }
        let mut scale = vec![0.0; p];
        for r in x {
            for ((s, v), m) in scale.iter_mut().zip(r).zip(&mean) {
                *s += (v - m).powi(2) / n;
            }
        }
        // A constant feature standardises to 0 whatever its scale.
        scale
            .iter_mut()
            .for_each(|s| *s = if *s > 0.0 { s.sqrt() } else { 1.0 });
        // Design matrix with a trailing column of ones for the intercept.
        let z = DMatrix::from_fn(x.len(), p + 1, |i, j| {
            if j == p {
                1.0
            } else {
                (x[i][j] - mean[j]) / scale[j]
            }
        });
        let target = DVector::from_iterator(y.len(), y.iter().map(|&v| f64::from(u8::from(v))));
        let mut theta = DVector::zeros(p + 1);
        let objective = |theta: &DVector<f64>| {
            let t = &z * theta;
            let loss: f64 = t
                .iter()
                .zip(target.iter())
                .map(|(t, y)| {
                    // log(1 + e^t) − y t, computed without overflow.
                    t.max(0.0) + (-t.abs()).exp().ln_1p() - y * t
                })
                .sum();
            0.5 * theta.rows(0, p).norm_squared() + params.c * loss
        };
        let mut current = objective(&theta);
        for iteration in 0..params.max_iterations {
            let probs = (&z * &theta).map(sigmoid);
            let mut gradient = z.tr_mul(&(&probs - &target)) * params.c;
            for j in 0..p {
                gradient[j] += theta[j];
            }
            let largest = gradient.amax();
            if largest < params.tolerance * params.c * n {
                return Ok(LogisticModel {
                    mean,
                    scale,
                    weights: theta.rows(0, p).iter().copied().collect(),
                    intercept: theta[p],
                    iterations: iteration,
                });
            }
            let w = probs.map(|q| params.c * q * (1.0 - q));
            let mut hessian =
                z.tr_mul(&DMatrix::from_fn(z.nrows(), p + 1, |i, j| w[i] * z[(i, j)]));
            for j in 0..p {
                hessian[(j, j)] += 1.0;
            }
            // The intercept's curvature vanishes when every sample is fitted
            // perfectly; a tiny ridge keeps the system solvable.
            hessian[(p, p)] += 1e-12;
            let Some(chol) = hessian.cholesky() else {
                return Err(LogisticError::NotConverged {
                    iterations: iteration,
                    gradient: largest,
                });
            };
            let step = chol.solve(&gradient);
            // Halve the step until the objective does not increase (Newton's full
            // step can overshoot far from the optimum).
            let mut size = 1.0;
            loop {
                let next = &theta - &step * size;
                let value = objective(&next);
                if value <= current || size < 1e-10 {
                    theta = next;
                    current = value;
                    break;
                }
                size *= 0.5;
            }
        }
        let probs = (&z * &theta).map(sigmoid);
        let mut gradient = z.tr_mul(&(&probs - &target)) * params.c;
        for j in 0..p {
            gradient[j] += theta[j];
        }
        Err(LogisticError::NotConverged {
            iterations: params.max_iterations,
            gradient: gradient.amax(),
        })
    }

    /// Features the model expects.
    pub fn features(&self) -> usize {
        self.weights.len()
    }

    /// P(y = 1 | row); `row` must have [`Self::features`] values (extra values are
    /// ignored, missing ones count as the training mean). Real-time safe.
    pub fn probability(&self, row: &[f64]) -> f64 {
        let t: f64 = row
            .iter()
            .zip(&self.mean)
            .zip(&self.scale)
            .zip(&self.weights)
            .map(|(((v, m), s), w)| w * (v - m) / s)
            .sum();
        sigmoid(t + self.intercept)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separates_a_linear_boundary_and_stays_finite() {
        let x: Vec<Vec<f64>> = (0..40).map(|i| vec![i as f64, 5.0]).collect();
        let y: Vec<bool> = (0..40).map(|i| i >= 20).collect();
        let m = LogisticModel::fit(&x, &y, &LogisticParams::default())
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(m.probability(&[35.0, 5.0]) > 0.9);
        assert!(m.probability(&[3.0, 5.0]) < 0.1);
        // The constant feature gets no weight.
        assert!(m.weights[1].abs() < 1e-12);
        assert!(m.weights.iter().all(|w| w.is_finite()));
    }

    #[test]
    fn bad_input_is_an_error() {
        let p = LogisticParams::default();
        assert!(matches!(
            LogisticModel::fit(&[], &[], &p),
            Err(LogisticError::Empty { .. })
        ));
        let x = vec![vec![1.0, 2.0], vec![1.0]];
        assert!(matches!(
            LogisticModel::fit(&x, &[true, false], &p),
            Err(LogisticError::Shape { row: 1, .. })
        ));
        let x = vec![vec![1.0], vec![f64::NAN]];
        assert!(matches!(
            LogisticModel::fit(&x, &[true, false], &p),
            Err(LogisticError::NonFinite { row: 1, feature: 0 })
        ));
        let x = vec![vec![1.0], vec![2.0]];
        assert!(matches!(
            LogisticModel::fit(&x, &[true], &p),
            Err(LogisticError::Shape { .. })
        ));
        let bad = LogisticParams { c: 0.0, ..p };
        assert!(matches!(
            LogisticModel::fit(&x, &[true, false], &bad),
            Err(LogisticError::Parameter(_))
        ));
    }
}
