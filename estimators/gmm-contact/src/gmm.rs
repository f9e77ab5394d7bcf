//! A one-dimensional Gaussian mixture fitted by expectation–maximisation with a
//! fixed number of components, a deterministic start and an iteration cap; no
//! allocation, so it can run inside a control tick.
//!
//! The iteration is scikit-learn's `GaussianMixture` (diagonal covariances, which
//! in one dimension are the variances) step for step: E-step, M-step with
//! `reg_covar` added to every variance, stop when the mean log-likelihood changes by
//! less than `tol`. Started from the same weights, means and variances it reaches
//! the same fit (tests/gmm_parity.rs, fixtures from scripts/gmm_fixtures.py).

/// Most samples one fit takes (an 8 × 5 image has 40).
pub const MAX_SAMPLES: usize = 64;

/// How the EM runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmSettings {
    /// Added to every variance (scikit-learn `reg_covar`, default 1e-6).
    pub reg_covar: f64,
    /// Stop when the mean log-likelihood changes by less (default 1e-3).
    pub tol: f64,
    /// Most EM iterations (default 100).
    pub max_iter: usize,
}

impl Default for EmSettings {
    fn default() -> Self {
        EmSettings {
            reg_covar: 1e-6,
            tol: 1e-3,
            max_iter: 100,
        }
    }
}

/// A fitted K-component mixture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mixture<const K: usize> {
    /// Component weights π_k (sum 1).
    pub weights: [f64; K],
    /// Component means μ_k.
    pub means: [f64; K],
    /// Component variances σ_k².
    pub variances: [f64; K],
    /// EM iterations run.
    pub iterations: usize,
    /// Whether the change fell below `tol` within `max_iter`.
    pub converged: bool,
    /// Mean log-likelihood at the last E-step.
    pub lower_bound: f64,
}

const LN_2PI: f64 = 1.837_877_066_409_345_5;

impl<const K: usize> Mixture<K> {
    /// The deterministic start: weights 1/K, means at the (k + ½)/K quantiles of the
    /// samples, every variance the samples' variance (plus `reg_covar`).
    /// `None` for no samples or more than [`MAX_SAMPLES`].
    pub fn quantile_start(x: &[f64], reg_covar: f64) -> Option<Self> {
        if x.is_empty() || x.len() > MAX_SAMPLES || K == 0 {
            return None;
        }
        let mut sorted = [0.0; MAX_SAMPLES];
        let sorted = &mut sorted[..x.len()];
        sorted.copy_from_slice(x);
        sorted.sort_unstable_by(f64::total_cmp);
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n + reg_covar;
        let means = std::array::from_fn(|k| {
            let q = (k as f64 + 0.5) / K as f64;
            sorted[((q * n) as usize).min(x.len() - 1)]
        });
        Some(Mixture {
            weights: [1.0 / K as f64; K],
            means,
            variances: [var; K],
            iterations: 0,
            converged: false,
            lower_bound: f64::NEG_INFINITY,
        })
    }

    /// The constants of log π_k N(x | μ_k, σ_k²) = a_k − b_k (x − μ_k)²:
    /// a_k = ln π_k − ½ ln(2π σ_k²) and b_k = 1 / (2 σ_k²).
    fn log_density_terms(&self) -> ([f64; K], [f64; K]) {
        (
            std::array::from_fn(|k| self.weights[k].ln() - 0.5 * (LN_2PI + self.variances[k].ln())),
            std::array::from_fn(|k| 0.5 / self.variances[k]),
        )
    }

    /// ln Σ_k π_k N(x | μ_k, σ_k²) and the posteriors P(k | x), from
    /// [`Self::log_density_terms`]; each exp serves the log-sum-exp and, normalised,
    /// the posterior. When every component is infinitely unlikely (a zero weight
    /// or variance) the log-likelihood is −∞ and the posteriors NaN, as
    /// scikit-learn's log-sum-exp gives.
    fn log_likelihood_and_posterior(
        &self,
        terms: &([f64; K], [f64; K]),
        x: f64,
    ) -> (f64, [f64; K]) {
        let (offset, half_precision) = terms;
        let w: [f64; K] =
            std::array::from_fn(|k| offset[k] - half_precision[k] * (x - self.means[k]).powi(2));
        let max = w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !max.is_finite() {
            return (max, [f64::NAN; K]);
        }
        let e = w.map(|v| (v - max).exp());
        let sum: f64 = e.iter().sum();
        (max + sum.ln(), e.map(|v| v / sum))
    }

    /// Posterior P(k | x) of every component. Real-time safe.
    pub fn posterior(&self, x: f64) -> [f64; K] {
        self.log_likelihood_and_posterior(&self.log_density_terms(), x)
            .1
    }

    /// Fit by EM from `start` on `x`. Real-time safe (no allocation); `None` for no
    /// samples, more than [`MAX_SAMPLES`], or a non-finite sample.
    pub fn fit(x: &[f64], start: Self, settings: &EmSettings) -> Option<Self> {
        if x.is_empty() || x.len() > MAX_SAMPLES || x.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let n = x.len() as f64;
        let mut m = start;
        let mut resp = [[0.0; K]; MAX_SAMPLES];
        let mut lower_bound = f64::NEG_INFINITY;
        m.converged = false;
        for iteration in 1..=settings.max_iter {
            let previous = lower_bound;
            // E-step, with the per-component constants once per iteration, not
            // per sample (the logs were most of a tick).
            let terms = m.log_density_terms();
            let mut total = 0.0;
            for (r, &xi) in resp.iter_mut().zip(x) {
                let (log_likelihood, posterior) = m.log_likelihood_and_posterior(&terms, xi);
                total += log_likelihood;
                *r = posterior;
            }
            // M-step (scikit-learn's diagonal-covariance formulas).
            let resp = &resp[..x.len()];
            for k in 0..K {
                let nk = resp.iter().map(|r| r[k]).sum::<f64>() + 10.0 * f64::EPSILON;
                let sx = resp.iter().zip(x).map(|(r, xi)| r[k] * xi).sum::<f64>();
                let sxx = resp
                    .iter()
                    .zip(x)
                    .map(|(r, xi)| r[k] * xi * xi)
                    .sum::<f64>();
                let mean = sx / nk;
                m.weights[k] = nk;
                m.means[k] = mean;
                m.variances[k] = sxx / nk - 2.0 * mean * sx / nk + mean * mean + settings.reg_covar;
            }
            let wsum: f64 = m.weights.iter().sum();
            m.weights.iter_mut().for_each(|w| *w /= wsum);
            lower_bound = total / n;
            m.iterations = iteration;
            if (lower_bound - previous).abs() < settings.tol {
                m.converged = true;
                break;
            }
        }
        m.lower_bound = lower_bound;
        Some(m)
    }

    /// Index of the component with the highest mean.
    pub fn highest(&self) -> usize {
        let mut best = 0;
        for k in 1..K {
            if self.means[k] > self.means[best] {
                best = k;
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separates_three_groups_and_ranks_them() {
        let mut x = [0.0; 40];
        for (i, v) in x.iter_mut().enumerate() {
            *v = match i % 8 {
                0 => 300.0 + i as f64,
                1 | 2 => 120.0 + (i % 5) as f64,
                _ => (i % 7) as f64,
            };
        }
        let start = Mixture::<3>::quantile_start(&x, 1e-6).unwrap();
        let m = Mixture::fit(&x, start, &EmSettings::default()).unwrap();
        assert!(m.converged);
        let c = m.highest();
        assert!(m.means[c] > 290.0, "{m:?}");
        assert!((m.weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!(m.posterior(320.0)[c] > 0.99);
        assert!(m.posterior(3.0)[c] < 1e-6);
    }

    #[test]
    fn bad_input_gives_none() {
        let s = Mixture::<3>::quantile_start(&[1.0, 2.0, 3.0], 1e-6).unwrap();
        assert!(Mixture::fit(&[], s, &EmSettings::default()).is_none());
        assert!(Mixture::fit(&[1.0, f64::NAN], s, &EmSettings::default()).is_none());
        assert!(Mixture::<3>::quantile_start(&[0.0; 65], 1e-6).is_none());
        // Identical samples: the variance floor keeps the fit finite.
        let flat = [5.0; 40];
        let s = Mixture::<3>::quantile_start(&flat, 1e-6).unwrap();
        let m = Mixture::fit(&flat, s, &EmSettings::default()).unwrap();
        assert!(m.variances.iter().all(|v| v.is_finite() && *v > 0.0));
    }
}
