//! Running an experiment's trials in parallel, reporting each finished trial.

use crate::error::Result;
use crate::experiment::{Progress, ProgressFn};
use gentlegrip_sim::batch::{self, TrialSpec};
use gentlegrip_sim::{TraceRow, TrialOutcome};
use std::time::Instant;

/// Run `specs` in parallel on rayon's pool (sized by the caller), each trial
/// reduced by `reduce` on its worker, reporting finished trials to `progress`
/// as the stage `trials`; returns the results in `specs` order and the wall time, s.
pub fn run_trials_timed<T: Send>(
    specs: &[TrialSpec],
    progress: &ProgressFn<'_>,
    reduce: impl Fn(TrialOutcome, Vec<TraceRow>) -> T + Sync,
) -> Result<(Vec<T>, f64)> {
    let started = Instant::now();
    let report = |done: usize, total: usize| {
        progress(Progress {
            done: done as u64,
            total: total as u64,
            label: "trials",
            detail: "",
        });
    };
    report(0, specs.len());
    let results = batch::run_trials_map(specs, &report, reduce)?;
    Ok((results, started.elapsed().as_secs_f64()))
}
