//! Paper 002's slip severity on LSDS runs: the library behind `gentlegrip
//! train lsds-severity` and `gentlegrip eval lsds-severity` (the networks and
//! their training are `gentlegrip-slip-severity`'s). Any run file in the LSDS
//! severity format works; the paper trains on some runs and tests on another.

use crate::error::{ExperimentError, Result};
use crate::experiment::ProgressFn;
use gentlegrip_datasets::lsds::SeverityRun;
use gentlegrip_slip_severity::train::{self, Kind, Scores, Settings, Trained};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// What to train.
#[derive(Debug, Clone)]
pub struct TrainOptions {
    /// The training runs.
    pub runs: Vec<PathBuf>,
    /// Network and optimiser settings.
    pub settings: Settings,
    /// The weights file to write (`.json` header beside it).
    pub out: PathBuf,
}

/// What training produced.
#[derive(Debug, Clone, Serialize)]
pub struct TrainReport {
    /// The network.
    pub kind: Kind,
    /// Windows trained on.
    pub windows: usize,
    /// Scores on the training runs (after the 5-sample moving average).
    pub train_scores: Scores,
    /// Files written.
    pub files: Vec<PathBuf>,
}

fn load_runs(paths: &[PathBuf]) -> Result<Vec<SeverityRun>> {
    if paths.is_empty() {
        return Err(ExperimentError::invalid(
            "runs",
            "name at least one run file",
        ));
    }
    Ok(paths
        .iter()
        .map(|p| SeverityRun::load(p))
        .collect::<std::result::Result<_, _>>()?)
}

fn fit_error(what: &str, e: impl std::error::Error + Send + Sync + 'static) -> ExperimentError {
    ExperimentError::Fit {
        what: what.to_string(),
        source: Box::new(e),
    }
}

/// Train, save, and score on the training runs.
pub fn train_severity(opts: &TrainOptions, progress: &ProgressFn<'_>) -> Result<TrainReport> {
    crate::outputs::ready_file(&opts.out)?;
    let runs = load_runs(&opts.runs)?;
    let report_epoch = super::epoch_reporter(progress);
    let model =
        train::train(&runs, &opts.settings, &report_epoch).map_err(|e| fit_error("severity", e))?;
    model
        .save(&opts.out)
        .map_err(|e| fit_error("saving the severity model", e))?;
    let (p, t) = model.predict(&runs);
    Ok(TrainReport {
        kind: opts.settings.kind,
        windows: t.len(),
        train_scores: train::scores(&p, &t),
        files: vec![opts.out.clone(), train::header_path(&opts.out)],
    })
}

/// Score a saved model on `runs`.
pub fn eval_severity(model: &Path, runs: &[PathBuf]) -> Result<Scores> {
    let model = Trained::load(model).map_err(|e| fit_error("loading the severity model", e))?;
    let runs = load_runs(runs)?;
    let (p, t) = model.predict(&runs);
    Ok(train::scores(&p, &t))
}
