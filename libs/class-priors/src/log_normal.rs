//! The positive, right-skewed family of every property prior.

use rand::RngExt;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

/// ln √(2π).
const LN_SQRT_2PI: f64 = 0.918_938_533_204_672_8;

/// A log-normal distribution given by its arithmetic mean and standard
/// deviation (the numbers a measurement reports), in the unit of the property
/// it describes: ln X ~ N(μ_ln, σ_ln²) with σ_ln² = ln(1 + sd²/mean²) and
/// μ_ln = ln mean − σ_ln²/2.
///
/// Why log-normal: every property here is positive and a class holds few
/// instances, so the prior must be positive and allow the occasional instance
/// far above the class mean (a soft fruit three times softer, a large one
/// twice as heavy). `sd = 0` is a fixed value; `mean = 0, sd = 0` a fixed zero
/// (a contact without adhesion).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LogNormal {
    /// Arithmetic mean, > 0 (or 0 with `sd = 0`).
    pub mean: f64,
    /// Arithmetic standard deviation, ≥ 0.
    pub sd: f64,
}

impl LogNormal {
    /// Why these numbers describe no log-normal, if they do not.
    pub fn problem(&self) -> Option<String> {
        let LogNormal { mean, sd } = *self;
        if !(mean.is_finite() && sd.is_finite()) {
            return Some(format!("mean {mean} and sd {sd} must be finite"));
        }
        if sd < 0.0 {
            return Some(format!("sd {sd} must be ≥ 0"));
        }
        if mean < 0.0 || (mean == 0.0 && sd > 0.0) {
            return Some(format!(
                "mean {mean} must be > 0 (a fixed zero is mean = 0, sd = 0)"
            ));
        }
        if mean > 0.0 && !self.sigma_ln().is_finite() {
            return Some(format!("sd/mean = {} is too large", sd / mean));
        }
        None
    }

    /// σ_ln, the standard deviation of ln X.
    pub fn sigma_ln(&self) -> f64 {
        if self.mean > 0.0 {
            (self.sd / self.mean).powi(2).ln_1p().sqrt()
        } else {
            0.0
        }
    }

    /// μ_ln, the mean of ln X (−∞ for a fixed zero).
    pub fn mu_ln(&self) -> f64 {
        self.mean.ln() - 0.5 * self.sigma_ln().powi(2)
    }

    /// The median, e^{μ_ln}.
    pub fn median(&self) -> f64 {
        if self.mean > 0.0 {
            self.mu_ln().exp()
        } else {
            0.0
        }
    }

    /// The value `z` standard deviations of ln X from μ_ln: e^{μ_ln + z σ_ln}.
    pub fn at_z(&self, z: f64) -> f64 {
        if self.mean > 0.0 {
            (self.mu_ln() + z * self.sigma_ln()).exp()
        } else {
            0.0
        }
    }

    /// One draw.
    pub fn sample(&self, rng: &mut (impl rand::Rng + ?Sized)) -> f64 {
        let z: f64 = rng.sample(StandardNormal);
        self.at_z(z)
    }

    /// One draw within `z_limit` standard deviations of ln X (a normal truncated
    /// in log space, by rejection; clamped after 64 misses, which a limit ≥ 1
    /// makes vanishingly rare).
    pub fn sample_within(&self, rng: &mut (impl rand::Rng + ?Sized), z_limit: f64) -> f64 {
        let z_limit = z_limit.abs();
        for _ in 0..64 {
            let z: f64 = rng.sample(StandardNormal);
            if z.abs() <= z_limit {
                return self.at_z(z);
            }
        }
        self.median()
    }

    /// ln p(x). A fixed value has density +0 at itself (a point mass: the
    /// property takes no part in a comparison of densities) and −∞ elsewhere.
    pub fn ln_pdf(&self, x: f64) -> f64 {
        let sigma = self.sigma_ln();
        if sigma == 0.0 {
            return if x == self.mean {
                0.0
            } else {
                f64::NEG_INFINITY
            };
        }
        if !(x > 0.0 && x.is_finite()) {
            return f64::NEG_INFINITY;
        }
        let z = (x.ln() - self.mu_ln()) / sigma;
        -0.5 * z * z - x.ln() - sigma.ln() - LN_SQRT_2PI
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn draws_have_the_stated_mean_and_sd() {
        let d = LogNormal {
            mean: 3e6,
            sd: 1.5e6,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| d.sample(&mut rng)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        assert!((mean / 3e6 - 1.0).abs() < 0.01, "{mean}");
        assert!((var.sqrt() / 1.5e6 - 1.0).abs() < 0.03, "{}", var.sqrt());
        assert!(xs.iter().all(|&x| x > 0.0));
    }

    #[test]
    fn density_integrates_to_one_and_peaks_below_the_median() {
        let d = LogNormal {
            mean: 0.2,
            sd: 0.05,
        };
        // Trapezoid over [1e-4, 2] on a fine grid.
        let (a, b, n) = (1e-4, 2.0, 200_000);
        let h = (b - a) / n as f64;
        let integral: f64 = (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n { 0.5 } else { 1.0 };
                w * d.ln_pdf(a + h * i as f64).exp()
            })
            .sum::<f64>()
            * h;
        assert!((integral - 1.0).abs() < 1e-6, "{integral}");
        let mode = (d.mu_ln() - d.sigma_ln().powi(2)).exp();
        assert!(mode < d.median() && d.median() < d.mean);
        assert!(d.ln_pdf(mode) > d.ln_pdf(d.median()));
    }

    #[test]
    fn truncated_draws_stay_within_the_limit() {
        let d = LogNormal { mean: 1.0, sd: 0.8 };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let (lo, hi) = (d.at_z(-1.0), d.at_z(1.0));
        let xs: Vec<f64> = (0..10_000)
            .map(|_| d.sample_within(&mut rng, 1.0))
            .collect();
        assert!(xs.iter().all(|&x| (lo..=hi).contains(&x)));
        // Both tails of the band are reached.
        assert!(xs.iter().any(|&x| x < d.at_z(-0.9)) && xs.iter().any(|&x| x > d.at_z(0.9)));
    }

    #[test]
    fn fixed_values_and_bad_numbers() {
        let zero = LogNormal { mean: 0.0, sd: 0.0 };
        assert!(zero.problem().is_none());
        assert_eq!(
            zero.sample(&mut rand_chacha::ChaCha8Rng::seed_from_u64(1)),
            0.0
        );
        assert_eq!(zero.ln_pdf(0.0), 0.0);
        assert_eq!(zero.ln_pdf(1.0), f64::NEG_INFINITY);
        let fixed = LogNormal { mean: 0.5, sd: 0.0 };
        assert_eq!(fixed.median(), 0.5);
        for bad in [
            LogNormal {
                mean: -1.0,
                sd: 0.1,
            },
            LogNormal { mean: 0.0, sd: 0.1 },
            LogNormal {
                mean: f64::NAN,
                sd: 0.1,
            },
            LogNormal {
                mean: 1.0,
                sd: -0.1,
            },
            LogNormal {
                mean: 1.0,
                sd: f64::INFINITY,
            },
            LogNormal {
                mean: 1e-300,
                sd: 1e300,
            },
        ] {
            assert!(bad.problem().is_some(), "{bad:?}");
        }
    }
}
