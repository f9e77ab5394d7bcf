//! Sequentially thresholded least squares, and the derivatives it fits.

use crate::SindyError;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// pysindy's `STLSQ`: ridge regression on the terms still in the model,
/// coefficients below `threshold` dropped, repeated until the support stops
/// changing (at most `max_iter` rounds), then an unregularised least-squares
/// refit on the support (`unbias`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Stlsq {
    /// Smallest coefficient kept (default 0.1).
    pub threshold: f64,
    /// Ridge weight α on ‖ξ‖² (default 0.05).
    pub alpha: f64,
    /// Most thresholding rounds (default 20).
    pub max_iter: usize,
    /// Refit the support without the ridge term (default true).
    pub unbias: bool,
}

impl Default for Stlsq {
    fn default() -> Self {
        Stlsq {
            threshold: 0.1,
            alpha: 0.05,
            max_iter: 20,
            unbias: true,
        }
    }
}

/// Least squares of `y` on the columns `cols` of `theta`, with ridge `alpha`
/// (0: ordinary least squares by SVD).
fn regress(
    theta: &DMatrix<f64>,
    y: &DVector<f64>,
    cols: &[usize],
    alpha: f64,
) -> Result<DVector<f64>, SindyError> {
    let x = theta.select_columns(cols);
    if alpha > 0.0 {
        // scikit-learn's ridge_regression (Cholesky of XᵀX + αI).
        let mut a = x.transpose() * &x;
        for i in 0..cols.len() {
            a[(i, i)] += alpha;
        }
        let b = x.transpose() * y;
        a.cholesky()
            .map(|c| c.solve(&b))
            .ok_or(SindyError::Singular)
    } else {
        x.svd(true, true)
            .solve(y, 1e-12)
            .map_err(|_| SindyError::Singular)
    }
}

impl Stlsq {
    /// Ξ (targets × terms) for Θ (samples × terms) and Ẋ (samples × targets).
    pub fn fit(&self, theta: &DMatrix<f64>, y: &DMatrix<f64>) -> Result<DMatrix<f64>, SindyError> {
        if !(self.threshold >= 0.0 && self.alpha >= 0.0) {
            return Err(SindyError::Setting {
                what: "threshold and alpha must be non-negative",
            });
        }
        let (terms, targets) = (theta.ncols(), y.ncols());
        let mut xi = DMatrix::zeros(targets, terms);
        for i in 0..targets {
            let yi = y.column(i).into_owned();
            let mut support: Vec<usize> = (0..terms).collect();
            let mut coef = DVector::zeros(terms);
            for _ in 0..self.max_iter {
                if support.is_empty() {
                    break;
                }
                let fitted = regress(theta, &yi, &support, self.alpha)?;
                coef.fill(0.0);
                let mut kept = Vec::with_capacity(support.len());
                for (&k, &c) in support.iter().zip(fitted.iter()) {
                    if c.abs() >= self.threshold {
                        coef[k] = c;
                        kept.push(k);
                    }
                }
                let unchanged = kept.len() == support.len();
                support = kept;
                if unchanged {
                    break;
                }
            }
            // pysindy's support after thresholding: |ξ| > 1e-14.
            support.retain(|&k| coef[k].abs() > 1e-14);
            if self.unbias && !support.is_empty() {
                let refit = regress(theta, &yi, &support, 0.0)?;
                coef.fill(0.0);
                for (&k, &c) in support.iter().zip(refit.iter()) {
                    coef[k] = c;
                }
            }
            xi.row_mut(i).copy_from(&coef.transpose());
        }
        Ok(xi)
    }
}

/// Derivatives of the series `x` (one vector per sample) at times `t`, by the
/// three-point Lagrange formula: central inside, one-sided at both ends;
/// second order on any increasing grid.
pub fn finite_difference(t: &[f64], x: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, SindyError> {
    let n = t.len();
    if n < 3 || x.len() != n {
        return Err(SindyError::Shape {
            what: format!(
                "{n} times and {} samples: at least 3 of each, as many",
                x.len()
            ),
        });
    }
    if let Some(k) =
        (1..n).find(|&k| t[k].partial_cmp(&t[k - 1]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(SindyError::Time { sample: k });
    }
    let dims = x[0].len();
    if let Some(k) = x
        .iter()
        .position(|v| v.len() != dims || v.iter().any(|a| !a.is_finite()))
    {
        return Err(SindyError::NonFinite { sample: k });
    }
    // The derivative at t[at] of the parabola through samples i, i+1, i+2.
    let three = |i: usize, at: usize| {
        let (t0, t1, t2, s) = (t[i], t[i + 1], t[i + 2], t[at]);
        let w0 = (2.0 * s - t1 - t2) / ((t0 - t1) * (t0 - t2));
        let w1 = (2.0 * s - t0 - t2) / ((t1 - t0) * (t1 - t2));
        let w2 = (2.0 * s - t0 - t1) / ((t2 - t0) * (t2 - t1));
        (0..dims)
            .map(|d| w0 * x[i][d] + w1 * x[i + 1][d] + w2 * x[i + 2][d])
            .collect::<Vec<f64>>()
    };
    Ok((0..n)
        .map(|k| match k {
            0 => three(0, 0),
            _ if k == n - 1 => three(n - 3, n - 1),
            _ => three(k - 1, k),
        })
        .collect())
}
