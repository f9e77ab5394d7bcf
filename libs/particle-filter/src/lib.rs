//! # gentlegrip-particle-filter
//!
//! A particle filter over a static parameter vector θ ∈ ℝᴰ, as paper 003
//! (*how-firm-should-a-grasp-be*, eqs 3–4) runs one over an object's
//! properties θ = (E, m, μ, τ): particles drawn from a prior, weights
//! multiplied by a likelihood at every loop step, resampled when they
//! degenerate, and jittered after resampling because θ does not move on its
//! own (otherwise resampling only copies particles and the cloud collapses).
//!
//! - **Weights** are kept as logarithms and normalised by their log-sum-exp,
//!   so likelihoods of 1e-300 neither underflow nor overflow.
//! - **Tempering.** [`ParticleFilter::update`] multiplies by L^β. A
//!   likelihood computed from a model whose state already summarises the
//!   whole history (paper 003's ψ) would otherwise count the same evidence
//!   at every step; β < 1 is the guard (the caller chooses it).
//! - **Resampling** is systematic (one uniform draw, N evenly spaced
//!   pointers through the cumulative weights) when the effective sample size
//!   1/Σwᵢ² falls below a fraction of N ([`ParticleFilter::step`]; ½ by
//!   convention).
//! - **Estimates**: the weighted mean of any function of θ and its weighted
//!   quantile.
//!
//! Every buffer is sized at construction; `update`, `step`, `resample`,
//! `rejuvenate`, `mean` and `quantile` allocate nothing (test), so the filter
//! can run in a control tick.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Why a filter cannot be built or an update was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FilterError {
    /// No particles.
    #[error("a particle filter needs at least one particle")]
    NoParticles,
    /// A particle with a NaN or infinite coordinate.
    #[error("particle {index} is not finite")]
    NonFinite {
        /// Which particle.
        index: usize,
    },
    /// Every particle got zero (or NaN) likelihood: the update was not applied.
    #[error("no particle explains the measurement (all likelihoods zero or NaN): update refused")]
    Degenerate,
    /// A tempering exponent or threshold outside its range.
    #[error("{what} = {value}: must be in {range}")]
    Setting {
        /// Which setting.
        what: &'static str,
        /// The value.
        value: f64,
        /// Its range.
        range: &'static str,
    },
}

/// The filter: particles, their log-weights and the buffers resampling uses.
#[derive(Debug, Clone)]
pub struct ParticleFilter<const D: usize> {
    particles: Vec<[f64; D]>,
    log_weights: Vec<f64>,
    /// Scratch for resampling (the new particles) and quantiles.
    spare: Vec<[f64; D]>,
    pairs: Vec<(f64, f64)>,
    rng: ChaCha8Rng,
}

impl<const D: usize> ParticleFilter<D> {
    /// A filter over `particles` (e.g. draws from a prior), equally weighted;
    /// `seed` drives resampling and rejuvenation. Allocates.
    pub fn new(particles: Vec<[f64; D]>, seed: u64) -> Result<Self, FilterError> {
        if particles.is_empty() {
            return Err(FilterError::NoParticles);
        }
        if let Some(index) = particles
            .iter()
            .position(|p| p.iter().any(|v| !v.is_finite()))
        {
            return Err(FilterError::NonFinite { index });
        }
        let n = particles.len();
        Ok(ParticleFilter {
            log_weights: vec![-(n as f64).ln(); n],
            spare: particles.clone(),
            pairs: vec![(0.0, 0.0); n],
            particles,
            rng: ChaCha8Rng::seed_from_u64(seed),
        })
    }

    /// Number of particles N.
    pub fn len(&self) -> usize {
        self.particles.len()
    }

    /// Whether there are no particles (never, for a filter built here).
    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }

    /// The particles.
    pub fn particles(&self) -> &[[f64; D]] {
        &self.particles
    }

    /// Particle `i`'s normalised weight.
    pub fn weight(&self, i: usize) -> f64 {
        self.log_weights.get(i).map_or(0.0, |w| w.exp())
    }

    /// Multiply every weight by exp(β · `log_likelihood(θ)`) and normalise.
    /// If every particle's likelihood is zero or NaN the weights stay as they
    /// were and the update is refused. Real-time safe.
    pub fn update(
        &mut self,
        mut log_likelihood: impl FnMut(&[f64; D]) -> f64,
        temper: f64,
    ) -> Result<(), FilterError> {
        if !(temper.is_finite() && temper > 0.0 && temper <= 1.0) {
            return Err(FilterError::Setting {
                what: "tempering exponent β",
                value: temper,
                range: "(0, 1]",
            });
        }
        let mut top = f64::NEG_INFINITY;
        for (slot, p) in self.pairs.iter_mut().zip(&self.particles) {
            let l = log_likelihood(p);
            // NaN counts as impossible; +∞ is clamped to the largest finite value.
            let l = if l.is_nan() {
                f64::NEG_INFINITY
            } else {
                l.min(f64::MAX)
            };
            slot.0 = l * temper;
        }
        for ((slot, _), w) in self.pairs.iter().zip(&self.log_weights) {
            top = top.max(slot + w);
        }
        if !top.is_finite() {
            return Err(FilterError::Degenerate);
        }
        let mut sum = 0.0;
        for ((slot, _), w) in self.pairs.iter().zip(self.log_weights.iter_mut()) {
            *w += slot;
            sum += (*w - top).exp();
        }
        let norm = top + sum.ln();
        self.log_weights.iter_mut().for_each(|w| *w -= norm);
        Ok(())
    }

    /// Draw every particle anew with `draw` (e.g. from a new prior) and weight
    /// them equally. Real-time safe if `draw` is.
    pub fn reset(&mut self, mut draw: impl FnMut(&mut [f64; D], &mut ChaCha8Rng)) {
        for p in &mut self.particles {
            draw(p, &mut self.rng);
        }
        let n = self.particles.len();
        self.log_weights.fill(-(n as f64).ln());
    }

    /// The effective sample size 1 / Σ wᵢ², in [1, N].
    pub fn effective_sample_size(&self) -> f64 {
        1.0 / self
            .log_weights
            .iter()
            .map(|w| (2.0 * w).exp())
            .sum::<f64>()
    }

    /// Systematic resampling: N pointers u₀ + k/N, u₀ ~ U[0, 1/N), through
    /// the cumulative weights; then equal weights. Real-time safe.
    pub fn resample(&mut self) {
        let n = self.particles.len();
        let step = 1.0 / n as f64;
        let u = self.rng.random::<f64>();
        // The last particle with weight, where rounding may leave the pointers.
        let last = self
            .log_weights
            .iter()
            .rposition(|w| *w > f64::NEG_INFINITY)
            .unwrap_or(n - 1);
        let mut cumulative = 0.0;
        let mut i = 0;
        for k in 0..n {
            // Each pointer from k, not by repeated addition, so rounding cannot drift.
            let pointer = (k as f64 + u) * step;
            while i < last && cumulative + self.log_weights[i].exp() < pointer {
                cumulative += self.log_weights[i].exp();
                i += 1;
            }
            self.spare[k] = self.particles[i];
        }
        std::mem::swap(&mut self.particles, &mut self.spare);
        self.log_weights.fill(-(n as f64).ln());
    }

    /// Move every particle by `jitter(θ, rng)` (e.g. a small log-normal step
    /// within the prior's support). Real-time safe if `jitter` is.
    pub fn rejuvenate(&mut self, mut jitter: impl FnMut(&mut [f64; D], &mut ChaCha8Rng)) {
        for p in &mut self.particles {
            jitter(p, &mut self.rng);
        }
    }

    /// One loop step: [`Self::update`], then, if the effective sample size
    /// fell below `resample_below` · N, [`Self::resample`] and
    /// [`Self::rejuvenate`]. Returns whether it resampled. Real-time safe.
    pub fn step(
        &mut self,
        log_likelihood: impl FnMut(&[f64; D]) -> f64,
        temper: f64,
        resample_below: f64,
        jitter: impl FnMut(&mut [f64; D], &mut ChaCha8Rng),
    ) -> Result<bool, FilterError> {
        if !(resample_below.is_finite() && (0.0..=1.0).contains(&resample_below)) {
            return Err(FilterError::Setting {
                what: "resampling threshold",
                value: resample_below,
                range: "[0, 1]",
            });
        }
        self.update(log_likelihood, temper)?;
        let resampled = self.effective_sample_size() < resample_below * self.len() as f64;
        if resampled {
            self.resample();
            self.rejuvenate(jitter);
        }
        Ok(resampled)
    }

    /// The weighted mean of `f(θ)`. Real-time safe.
    pub fn mean(&self, f: impl Fn(&[f64; D]) -> f64) -> f64 {
        self.particles
            .iter()
            .zip(&self.log_weights)
            .filter(|(_, w)| **w > f64::NEG_INFINITY)
            .map(|(p, w)| w.exp() * f(p))
            .sum()
    }

    /// The weighted `q`-quantile of `f(θ)` (q in [0, 1]: the smallest value
    /// whose cumulative weight reaches q). Real-time safe: sorts a buffer
    /// made at construction.
    pub fn quantile(&mut self, f: impl Fn(&[f64; D]) -> f64, q: f64) -> f64 {
        for ((slot, p), w) in self
            .pairs
            .iter_mut()
            .zip(&self.particles)
            .zip(&self.log_weights)
        {
            *slot = (f(p), w.exp());
        }
        self.quantile_of_pairs(q)
    }

    /// The weighted `q`-quantile of `values`, one per particle in particle
    /// order (a caller that computed f(θ) once for several statistics); NaN
    /// if there are not N of them. Real-time safe.
    pub fn quantile_of(&mut self, values: &[f64], q: f64) -> f64 {
        if values.len() != self.particles.len() {
            return f64::NAN;
        }
        for ((slot, v), w) in self.pairs.iter_mut().zip(values).zip(&self.log_weights) {
            *slot = (*v, w.exp());
        }
        self.quantile_of_pairs(q)
    }

    /// The quantile of the (value, weight) pairs just written.
    fn quantile_of_pairs(&mut self, q: f64) -> f64 {
        let q = if q.is_nan() { 0.5 } else { q.clamp(0.0, 1.0) };
        self.pairs.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let mut cumulative = 0.0;
        for &(v, w) in self.pairs.iter().filter(|(_, w)| *w > 0.0) {
            cumulative += w;
            if cumulative >= q - 1e-12 {
                return v;
            }
        }
        self.pairs.last().map_or(f64::NAN, |p| p.0)
    }
}
