//! `gentlegrip batch`: pipelines × objects × trials in parallel, with CSV, JSON and a summary table.

use crate::csv_table::CsvTable;
use crate::experiments::pm;
use anyhow::{Context, Result};
use gentlegrip_sim::batch::{self, PipelineSource, SummaryRow};
use gentlegrip_sim::{ObjectSpec, Scenario, TraceRow, TrialOutcome};
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write as _;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

/// What a batch produced.
pub struct BatchReport {
    /// Every trial, in grid order.
    pub outcomes: Vec<TrialOutcome>,
    /// Per pipeline and object.
    pub summary: Vec<SummaryRow>,
    /// Wall time, seconds.
    pub wall_s: f64,
}

/// A progress bar over `trials` trials (hidden unless `show`; indicatif also hides it
/// when stderr is not a terminal).
pub fn trial_bar(trials: usize, show: bool) -> ProgressBar {
    let bar = if show {
        ProgressBar::new(trials as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{spinner} trials {bar:40} {pos}/{len} ({eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// Run `specs` in parallel behind a progress bar (shown when `progress`), each
/// trial reduced by `reduce` on its worker; returns the results in `specs` order
/// and the wall time, s.
pub fn run_trials_timed<T: Send>(
    specs: &[batch::TrialSpec],
    progress: bool,
    reduce: impl Fn(TrialOutcome, Vec<TraceRow>) -> T + Sync,
) -> Result<(Vec<T>, f64)> {
    let bar = trial_bar(specs.len(), progress);
    let started = Instant::now();
    let results = batch::run_trials_map(specs, &|done, _| bar.set_position(done as u64), reduce);
    bar.finish_and_clear();
    Ok((results?, started.elapsed().as_secs_f64()))
}

/// Run every pipeline on every object `trials` times through `scenario`.
pub fn run(
    pipelines: &[&Path],
    objects: &[ObjectSpec],
    scenario: Scenario,
    trials: u64,
    seed: u64,
    progress: bool,
) -> Result<BatchReport> {
    let sources = pipelines
        .iter()
        .map(|p| PipelineSource::load(p).map(Arc::new))
        .collect::<Result<Vec<_>, _>>()?;
    let specs = batch::grid(&sources, objects, Arc::new(scenario), trials, seed);
    let (outcomes, wall_s) = run_trials_timed(&specs, progress, |outcome, _| outcome)?;
    let summary = batch::summarize(&outcomes);
    Ok(BatchReport {
        outcomes,
        summary,
        wall_s,
    })
}

/// The summary as a text table.
pub fn table(rows: &[SummaryRow]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<28} {:<16} {:>6} {:>7} {:>6} {:>7} {:>15} {:>15} {:>10}",
        "pipeline",
        "object",
        "trials",
        "success",
        "broken",
        "dropped",
        "f_g [N]",
        "t_g [s]",
        "overload"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{:<28} {:<16} {:>6} {:>6.0}% {:>6} {:>7} {:>15} {:>15} {:>10}",
            r.pipeline,
            r.object,
            r.trials,
            100.0 * r.success_rate,
            r.broken,
            r.dropped,
            pm((r.f_g_mean_n, r.f_g_sd_n), 3),
            pm((r.t_g_mean_s, r.t_g_sd_s), 2),
            if r.overload_mean_n.is_finite() {
                format!("{:+.3}", r.overload_mean_n)
            } else {
                "–".to_string()
            }
        );
    }
    s
}

/// Write `trials.csv`, `trials.json`, `summary.csv` and `summary.json` into `dir`.
pub fn write(dir: &Path, report: &BatchReport) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut csv = CsvTable::new(
        "pipeline,object,seed,success,lifted,broken,dropped,f_g_n,t_g_s,minimum_force_n,overload_n,max_grip_force_n,squeeze_work_j,excess_impulse_n_s,max_deformation_pct,slip_distance_m,interventions,faulted_ticks",
    )?;
    for o in &report.outcomes {
        csv.row(&[
            &o.pipeline,
            &o.object,
            &o.seed,
            &o.success,
            &o.lifted,
            &o.broken,
            &o.dropped,
            &o.mean_hold_force_n,
            &o.time_to_grip_s,
            &o.minimum_force_n,
            &o.overload_n,
            &o.max_grip_force_n,
            &o.squeeze_work_j,
            &o.excess_impulse_n_s,
            &o.max_deformation_pct,
            &o.slip_distance_m,
            &o.interventions.total(),
            &o.faulted_ticks,
        ])?;
    }
    let mut summary = CsvTable::new(
        "pipeline,object,trials,success_rate,broken,dropped,f_g_mean_n,f_g_sd_n,t_g_mean_s,t_g_sd_s,overload_mean_n,max_deformation_mean_pct",
    )?;
    for r in &report.summary {
        summary.row(&[
            &r.pipeline,
            &r.object,
            &r.trials,
            &r.success_rate,
            &r.broken,
            &r.dropped,
            &r.f_g_mean_n,
            &r.f_g_sd_n,
            &r.t_g_mean_s,
            &r.t_g_sd_s,
            &r.overload_mean_n,
            &r.max_deformation_mean_pct,
        ])?;
    }
    let files = [
        ("trials.csv", csv.finish()?),
        (
            "trials.json",
            serde_json::to_string_pretty(&report.outcomes)?,
        ),
        ("summary.csv", summary.finish()?),
        (
            "summary.json",
            serde_json::to_string_pretty(&report.summary)?,
        ),
    ];
    for (name, text) in files {
        let path = dir.join(name);
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}
