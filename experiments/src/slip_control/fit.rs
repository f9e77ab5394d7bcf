//! SINDy on the recorded runs, as the authors fitted (pysindy's STLSQ,
//! threshold 0.1, α 0.05; the degree-2 library without cross products).

use super::collect::Sample;
use crate::error::{ExperimentError, Result};
use gentlegrip_sindy::{SindyModel, Stlsq, finite_difference, paper002};
use gentlegrip_slip_lqr::STATE_NAMES;
use serde::Serialize;

/// Fit on several runs: derivatives by finite differences within each run,
/// then one regression over all samples.
pub fn fit(runs: &[Vec<Sample>]) -> Result<SindyModel> {
    let (mut x, mut u, mut dx) = (Vec::new(), Vec::new(), Vec::new());
    for run in runs {
        if run.len() < 3 {
            continue;
        }
        let t: Vec<f64> = run.iter().map(|s| s.t_s).collect();
        let xs: Vec<Vec<f64>> = run.iter().map(|s| s.x.to_vec()).collect();
        let d = finite_difference(&t, &xs).map_err(fit_error)?;
        x.extend(xs);
        u.extend(run.iter().map(|s| vec![s.u]));
        dx.extend(d);
    }
    SindyModel::fit_library(
        &x,
        &u,
        &dx,
        &STATE_NAMES,
        &[paper002::INPUT],
        false,
        &Stlsq::default(),
    )
    .map_err(fit_error)
}

fn fit_error(e: gentlegrip_sindy::SindyError) -> ExperimentError {
    ExperimentError::Fit {
        what: "SINDy on the simulated rod".into(),
        source: Box::new(e),
    }
}

/// One coefficient of the fitted model beside the paper's eq 3.3.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Coefficient {
    /// The equation (`dd'`).
    pub equation: String,
    /// The term (`c^2`).
    pub term: String,
    /// Ours, 0 when STLSQ dropped it.
    pub fitted: f64,
    /// Eq 3.3's, 0 when absent.
    pub paper: f64,
}

/// Every term that is non-zero in either model, equation by equation.
pub fn beside_paper(model: &SindyModel) -> Vec<Coefficient> {
    let paper = paper002::eq_3_3();
    let mut out = Vec::new();
    for (i, state) in model.states.iter().enumerate() {
        for (k, term) in model.terms.iter().enumerate() {
            let fitted = model.coefficients[(i, k)];
            let p = paper
                .terms
                .iter()
                .position(|t| t == term)
                .map_or(0.0, |j| paper.coefficients[(i, j)]);
            if fitted != 0.0 || p != 0.0 {
                out.push(Coefficient {
                    equation: format!("{state}'"),
                    term: term.clone(),
                    fitted,
                    paper: p,
                });
            }
        }
    }
    out
}
