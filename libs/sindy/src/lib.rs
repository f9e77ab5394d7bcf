//! # gentlegrip-sindy
//!
//! Sparse identification of nonlinear dynamics (Brunton, Proctor & Kutz, PNAS
//! 2016) as paper 002 (*slip-aware-handling-gelsight-vit*, §3) uses it
//! through pysindy: ẋ = Θ(x, u)·Ξᵀ, with Θ a library of candidate terms and Ξ
//! sparse.
//!
//! - [`PolynomialLibrary`]: the constant, every variable, and every product of
//!   two (degree 2), over the states and then the inputs, in pysindy's order
//!   (`1, a, b, u, a², a b, a u, b², b u, u²`).
//! - [`finite_difference`]: second-order derivatives (three-point Lagrange: central
//!   inside, one-sided at the ends; pysindy's `FiniteDifference(order=2)` on a
//!   uniform grid).
//! - [`Stlsq`]: sequentially thresholded ridge regression, pysindy's `STLSQ`
//!   (threshold 0.1, α 0.05, at most 20 rounds, then an unregularised
//!   least-squares refit on the support).
//! - [`SindyModel`]: a fitted or written model. It gives ẋ for a state and
//!   input, prints its equations, and linearises at the origin (A, B).
//! - [`paper002`]: the paper's own models, eq 3.3 (nonlinear) and eq 3.4 (its
//!   linear part as printed), which disagree in three coefficients.
//!
//! Test: coefficients equal pysindy 2.1's on the committed fixture
//! (`scripts/sindy_fixtures.py`) to 1e-8.

mod library;
pub mod paper002;
mod stlsq;

pub use library::PolynomialLibrary;
pub use stlsq::{Stlsq, finite_difference};

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Why a model cannot be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SindyError {
    /// Fewer than three samples, or series of different lengths.
    #[error("{what}")]
    Shape {
        /// What is wrong.
        what: String,
    },
    /// Sample times that do not increase.
    #[error("sample times must increase (sample {sample})")]
    Time {
        /// The first sample whose time is not after the previous one.
        sample: usize,
    },
    /// A value is NaN or infinite.
    #[error("sample {sample} is not finite")]
    NonFinite {
        /// The sample.
        sample: usize,
    },
    /// A setting out of range.
    #[error("{what}")]
    Setting {
        /// Which and why.
        what: &'static str,
    },
    /// The regression's normal equations are singular.
    #[error("the library's columns are linearly dependent: no unique fit")]
    Singular,
}

/// A SINDy model: ẋ_i = Σ_k Ξ_ik θ_k(x, u).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SindyModel {
    /// State names, in order.
    pub states: Vec<String>,
    /// Input names, in order.
    pub inputs: Vec<String>,
    /// The library's term names (see [`PolynomialLibrary::names`]).
    pub terms: Vec<String>,
    /// Ξ: one row per state, one column per term.
    pub coefficients: DMatrix<f64>,
    /// Whether the library has the cross products (absent in a file: yes).
    #[serde(default = "with_interactions")]
    pub interactions: bool,
}

fn with_interactions() -> bool {
    true
}

impl SindyModel {
    /// Read a model from JSON (as serde writes a [`SindyModel`]) and check it:
    /// the terms must be the degree-2 library over its states then inputs, in
    /// [`PolynomialLibrary::names`]' order (which [`Self::derivative`] and
    /// [`Self::linear_part`] rely on), one coefficient row per state, every
    /// coefficient finite.
    pub fn from_json(text: &str) -> Result<Self, SindyError> {
        let model: SindyModel = serde_json::from_str(text).map_err(|e| SindyError::Shape {
            what: format!("not a SINDy model (JSON): {e}"),
        })?;
        model.check()?;
        Ok(model)
    }

    /// The checks of [`Self::from_json`].
    pub fn check(&self) -> Result<(), SindyError> {
        let names: Vec<&str> = self
            .states
            .iter()
            .chain(&self.inputs)
            .map(String::as_str)
            .collect();
        if self.states.is_empty() {
            return Err(SindyError::Shape {
                what: "a model without states".into(),
            });
        }
        let want = self.library().term_names(&names);
        if self.terms != want {
            return Err(SindyError::Shape {
                what: format!(
                    "terms {:?}: need the degree-2 library{} over {names:?} ({} terms, `1` first)",
                    self.terms,
                    if self.interactions {
                        ""
                    } else {
                        " without interactions"
                    },
                    want.len()
                ),
            });
        }
        if self.coefficients.shape() != (self.states.len(), want.len()) {
            return Err(SindyError::Shape {
                what: format!(
                    "coefficients {:?}: need {} × {} (one row per state, one column per term)",
                    self.coefficients.shape(),
                    self.states.len(),
                    want.len()
                ),
            });
        }
        if let Some(k) = self.coefficients.iter().position(|v| !v.is_finite()) {
            return Err(SindyError::Shape {
                what: format!("coefficient {k} (column-major) is not finite"),
            });
        }
        Ok(())
    }

    /// The library the model's terms come from.
    pub fn library(&self) -> PolynomialLibrary {
        PolynomialLibrary::with_interactions(
            self.states.len() + self.inputs.len(),
            self.interactions,
        )
    }

    /// Fit on sample times `t` (s), states `x` (one vector per sample) and inputs
    /// `u` (one vector per sample, possibly empty), with derivatives from
    /// [`finite_difference`], over the full degree-2 library.
    pub fn fit(
        t: &[f64],
        x: &[Vec<f64>],
        u: &[Vec<f64>],
        states: &[&str],
        inputs: &[&str],
        optimizer: &Stlsq,
    ) -> Result<Self, SindyError> {
        let x_dot = finite_difference(t, x)?;
        Self::fit_with_derivatives(x, u, &x_dot, states, inputs, optimizer)
    }

    /// Fit with derivatives given, over the full degree-2 library.
    pub fn fit_with_derivatives(
        x: &[Vec<f64>],
        u: &[Vec<f64>],
        x_dot: &[Vec<f64>],
        states: &[&str],
        inputs: &[&str],
        optimizer: &Stlsq,
    ) -> Result<Self, SindyError> {
        Self::fit_library(x, u, x_dot, states, inputs, true, optimizer)
    }

    /// Fit with derivatives given, over the degree-2 library with or without
    /// its cross products.
    pub fn fit_library(
        x: &[Vec<f64>],
        u: &[Vec<f64>],
        x_dot: &[Vec<f64>],
        states: &[&str],
        inputs: &[&str],
        interactions: bool,
        optimizer: &Stlsq,
    ) -> Result<Self, SindyError> {
        let n = x.len();
        if u.len() != n || x_dot.len() != n {
            return Err(SindyError::Shape {
                what: format!(
                    "{n} states, {} inputs and {} derivatives: one of each per sample",
                    u.len(),
                    x_dot.len()
                ),
            });
        }
        let vars = states.len() + inputs.len();
        let library = PolynomialLibrary::with_interactions(vars, interactions);
        let mut theta = DMatrix::zeros(n, library.len());
        let mut z = vec![0.0; vars];
        let mut row = vec![0.0; library.len()];
        for k in 0..n {
            if x[k].len() != states.len() || u[k].len() != inputs.len() {
                return Err(SindyError::Shape {
                    what: format!("sample {k} has the wrong number of states or inputs"),
                });
            }
            z[..states.len()].copy_from_slice(&x[k]);
            z[states.len()..].copy_from_slice(&u[k]);
            if z.iter().chain(&x_dot[k]).any(|v| !v.is_finite()) {
                return Err(SindyError::NonFinite { sample: k });
            }
            library.evaluate(&z, &mut row);
            theta
                .row_mut(k)
                .copy_from(&DVector::from_row_slice(&row).transpose());
        }
        let y = DMatrix::from_fn(n, states.len(), |k, i| x_dot[k][i]);
        let coefficients = optimizer.fit(&theta, &y)?;
        let names: Vec<&str> = states.iter().chain(inputs).copied().collect();
        Ok(SindyModel {
            states: states.iter().map(|s| s.to_string()).collect(),
            inputs: inputs.iter().map(|s| s.to_string()).collect(),
            terms: library.term_names(&names),
            coefficients,
            interactions,
        })
    }

    /// ẋ at state `x` and input `u`, into `out`; `scratch` holds the terms
    /// ([`Self::terms`]`.len()` values). Allocation-free.
    pub fn derivative(&self, x: &[f64], u: &[f64], scratch: &mut [f64], out: &mut [f64]) {
        let n = self.states.len();
        self.library()
            .evaluate_with(|i| if i < n { x[i] } else { u[i - n] }, scratch);
        for (i, o) in out.iter_mut().enumerate() {
            *o = self
                .coefficients
                .row(i)
                .iter()
                .zip(scratch.iter())
                .map(|(c, t)| c * t)
                .sum();
        }
    }

    /// The linear part at the origin: A (states × states) and B (states × inputs),
    /// the coefficients of the first-degree terms.
    pub fn linear_part(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let (n, m) = (self.states.len(), self.inputs.len());
        // Terms 1..=n are the states, n+1..=n+m the inputs (after the constant).
        let a = DMatrix::from_fn(n, n, |i, j| self.coefficients[(i, 1 + j)]);
        let b = DMatrix::from_fn(n, m, |i, j| self.coefficients[(i, 1 + n + j)]);
        (a, b)
    }

    /// The equations, one per state, with the non-zero terms (3 decimals).
    pub fn equations(&self) -> String {
        let mut s = String::new();
        for (i, name) in self.states.iter().enumerate() {
            let terms: Vec<String> = self
                .terms
                .iter()
                .zip(self.coefficients.row(i).iter())
                .filter(|(_, c)| **c != 0.0)
                .map(|(t, c)| {
                    if t == "1" {
                        format!("{c:.3}")
                    } else {
                        format!("{c:.3} {t}")
                    }
                })
                .collect();
            let rhs = if terms.is_empty() {
                "0".to_string()
            } else {
                terms.join(" + ")
            };
            s.push_str(&format!("({name})' = {rhs}\n"));
        }
        s
    }
}
