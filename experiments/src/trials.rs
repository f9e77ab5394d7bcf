//! Running an experiment's trials in parallel, reporting each finished trial.

use crate::error::Result;
use crate::experiment::{Progress, ProgressFn};
use gentlegrip_sim::batch::{self, TrialSpec};
use gentlegrip_sim::{SimRun, TraceRow, TrialOutcome};
use std::time::Instant;

/// Run `specs` in parallel on rayon's pool (sized by the caller), each trial
/// reduced by `reduce` on its worker, reporting finished trials to `progress`
/// as the stage `trials`; returns the results in `specs` order and the wall time, s.
pub fn run_trials_timed<T: Send>(
    specs: &[TrialSpec],
    progress: &ProgressFn<'_>,
    reduce: impl Fn(TrialOutcome, Vec<TraceRow>) -> T + Sync,
) -> Result<(Vec<T>, f64)> {
    timed(specs, progress, |report| {
        batch::run_trials_map(specs, report, reduce)
    })
}

/// [`run_trials_timed`] for trials that step their own [`SimRun`] (observing
/// each tick), each told its index in `specs`.
pub fn run_trials_indexed_timed<T: Send>(
    specs: &[TrialSpec],
    progress: &ProgressFn<'_>,
    trial: impl Fn(usize, SimRun) -> T + Sync,
) -> Result<(Vec<T>, f64)> {
    timed(specs, progress, |report| {
        batch::run_trials_indexed(specs, report, trial)
    })
}

/// Run `batch` with a reporter of finished trials as the stage `trials`; the
/// results and the wall time, s.
fn timed<T>(
    specs: &[TrialSpec],
    progress: &ProgressFn<'_>,
    batch: impl FnOnce(
        &(dyn Fn(usize, usize) + Sync),
    ) -> std::result::Result<Vec<T>, gentlegrip_sim::SimError>,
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
    let results = batch(&report)?;
    Ok((results, started.elapsed().as_secs_f64()))
}
