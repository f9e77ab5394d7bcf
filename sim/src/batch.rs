//! Many trials at once: pipelines × objects × repetitions, in parallel on all cores.

use crate::error::SimError;
use crate::object::ObjectSpec;
use crate::run::{SimRun, TraceRow, TrialOutcome};
use crate::scenario::Scenario;
use gentlegrip_core::PipelineConfig;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Most repetitions per pipeline and object in one batch or experiment: 10,000.
/// That pins a success rate to within 1 % (95 %); more belongs in separate runs
/// with other seeds. The memory of a batch does not grow with it ([`run_grid`]).
pub const MAX_TRIALS: u64 = 10_000;

/// Trials per worker thread in each round of [`run_grid`]: enough that one slow
/// trial rarely idles the other workers, few enough that a round's results are
/// small.
pub const TRIALS_PER_THREAD_PER_ROUND: usize = 8;

/// A parsed pipeline and where it came from. Trials never share a pipeline (stages
/// hold state): each builds its own from this config, without reading any file again.
#[derive(Debug, Clone)]
pub struct PipelineSource {
    /// File name or other origin, for messages.
    pub origin: String,
    /// The parsed, checked pipeline.
    pub config: PipelineConfig,
}

impl PipelineSource {
    /// Read a pipeline file and check it once, so a bad file fails before any trial runs.
    pub fn load(path: &std::path::Path) -> Result<Self, SimError> {
        Ok(PipelineSource {
            origin: path.display().to_string(),
            config: PipelineConfig::load(path)?,
        })
    }
}

/// One trial to run.
#[derive(Debug, Clone)]
pub struct TrialSpec {
    /// The pipeline.
    pub pipeline: Arc<PipelineSource>,
    /// The object.
    pub object: ObjectSpec,
    /// The scenario.
    pub scenario: Arc<Scenario>,
    /// The trial's seed.
    pub seed: u64,
}

/// The seed of repetition `trial` of a batch seeded `base` (SplitMix64 of both),
/// so repetitions differ and a batch is reproducible from its seed.
pub fn trial_seed(base: u64, trial: u64) -> u64 {
    let mut z = base ^ trial.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Every pipeline × object × repetition of a batch, in that order (repetitions
/// innermost), seeds from [`trial_seed`]. Each trial is made when asked for, so a
/// batch never holds all of them.
#[derive(Debug, Clone)]
pub struct Grid {
    pipelines: Vec<Arc<PipelineSource>>,
    objects: Vec<ObjectSpec>,
    scenario: Arc<Scenario>,
    trials: u64,
    seed: u64,
}

impl Grid {
    /// The grid of `trials` repetitions (1..=[`MAX_TRIALS`]) of every pipeline on
    /// every object; checked before any trial runs.
    pub fn new(
        pipelines: &[Arc<PipelineSource>],
        objects: &[ObjectSpec],
        scenario: Arc<Scenario>,
        trials: u64,
        seed: u64,
    ) -> Result<Self, SimError> {
        check_trials(trials)?;
        Ok(Grid {
            pipelines: pipelines.to_vec(),
            objects: objects.to_vec(),
            scenario,
            trials,
            seed,
        })
    }

    /// Trials in the grid.
    pub fn len(&self) -> usize {
        let trials = usize::try_from(self.trials).unwrap_or(usize::MAX);
        self.pipelines
            .len()
            .saturating_mul(self.objects.len())
            .saturating_mul(trials)
    }

    /// Whether it has no trial (no pipeline or no object).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Trial `i` in grid order (`i < len()`).
    pub fn spec(&self, i: usize) -> TrialSpec {
        let trials = usize::try_from(self.trials).unwrap_or(usize::MAX).max(1);
        let per_pipeline = trials * self.objects.len().max(1);
        TrialSpec {
            pipeline: Arc::clone(&self.pipelines[i / per_pipeline]),
            object: self.objects[i % per_pipeline / trials].clone(),
            scenario: Arc::clone(&self.scenario),
            seed: trial_seed(self.seed, (i % trials) as u64),
        }
    }
}

/// Refuse a repetition count outside 1..=[`MAX_TRIALS`].
pub fn check_trials(trials: u64) -> Result<(), SimError> {
    if (1..=MAX_TRIALS).contains(&trials) {
        Ok(())
    } else {
        Err(SimError::TooManyTrials(trials))
    }
}

/// Every pipeline × object × repetition, seeds from [`trial_seed`] (the trials of a
/// [`Grid`], all at once: for experiments that keep every trial's result anyway).
pub fn grid(
    pipelines: &[Arc<PipelineSource>],
    objects: &[ObjectSpec],
    scenario: Arc<Scenario>,
    trials: u64,
    seed: u64,
) -> Vec<TrialSpec> {
    let grid = Grid {
        pipelines: pipelines.to_vec(),
        objects: objects.to_vec(),
        scenario,
        trials,
        seed,
    };
    (0..grid.len()).map(|i| grid.spec(i)).collect()
}

/// Run all trials in parallel (rayon's pool: all cores unless configured);
/// results come back in the order of `specs`. `progress(done, total)` is called
/// after each trial from whichever thread finished it.
pub fn run_trials(
    specs: &[TrialSpec],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<(TrialOutcome, Vec<TraceRow>)>, SimError> {
    run_trials_map(specs, progress, |outcome, trace| (outcome, trace))
}

/// [`run_trials`], reducing each trial with `reduce(outcome, trace)` on its worker
/// as soon as it ends, so a large batch never holds every time series at once.
pub fn run_trials_map<T: Send>(
    specs: &[TrialSpec],
    progress: &(dyn Fn(usize, usize) + Sync),
    reduce: impl Fn(TrialOutcome, Vec<TraceRow>) -> T + Sync,
) -> Result<Vec<T>, SimError> {
    run_counted(specs, &AtomicUsize::new(0), specs.len(), progress, &reduce)
}

/// Run every trial of `grid` in parallel, reduce each with `reduce` on its worker,
/// and hand the results to `sink` in grid order, one round of
/// [`TRIALS_PER_THREAD_PER_ROUND`] × threads trials at a time: the memory held
/// grows with the worker threads, not with the trials. `progress(done, total)` as
/// in [`run_trials`]. The first error (a trial's or the sink's) stops the batch.
pub fn run_grid<T: Send, E: From<SimError>>(
    grid: &Grid,
    progress: &(dyn Fn(usize, usize) + Sync),
    reduce: impl Fn(TrialOutcome, Vec<TraceRow>) -> T + Sync,
    mut sink: impl FnMut(T) -> Result<(), E>,
) -> Result<(), E> {
    let round = rayon::current_num_threads().max(1) * TRIALS_PER_THREAD_PER_ROUND;
    let (done, total) = (AtomicUsize::new(0), grid.len());
    let mut start = 0;
    while start < total {
        let end = total.min(start + round);
        let specs: Vec<TrialSpec> = (start..end).map(|i| grid.spec(i)).collect();
        for result in run_counted(&specs, &done, total, progress, &reduce)? {
            sink(result)?;
        }
        start = end;
    }
    Ok(())
}

/// [`run_trials_map`] counting finished trials in `done` out of `total`.
fn run_counted<T: Send>(
    specs: &[TrialSpec],
    done: &AtomicUsize,
    total: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
    reduce: &(impl Fn(TrialOutcome, Vec<TraceRow>) -> T + Sync),
) -> Result<Vec<T>, SimError> {
    run_each(specs, done, total, progress, &|_, run: SimRun| {
        let (outcome, trace) = run.run();
        reduce(outcome, trace)
    })
}

/// Run `specs` in parallel, each trial's [`SimRun`] handed to `trial` (which
/// steps it, observing what it needs, and reduces it), reporting
/// `progress(done, total)` as trials finish; results in `specs` order.
pub fn run_trials_with<T: Send>(
    specs: &[TrialSpec],
    progress: &(dyn Fn(usize, usize) + Sync),
    trial: impl Fn(SimRun) -> T + Sync,
) -> Result<Vec<T>, SimError> {
    run_each(
        specs,
        &AtomicUsize::new(0),
        specs.len(),
        progress,
        &|_, run| trial(run),
    )
}

/// [`run_trials_with`], the trial also told its index in `specs` (to find
/// what the caller knows about it).
pub fn run_trials_indexed<T: Send>(
    specs: &[TrialSpec],
    progress: &(dyn Fn(usize, usize) + Sync),
    trial: impl Fn(usize, SimRun) -> T + Sync,
) -> Result<Vec<T>, SimError> {
    run_each(specs, &AtomicUsize::new(0), specs.len(), progress, &trial)
}

fn run_each<T: Send>(
    specs: &[TrialSpec],
    done: &AtomicUsize,
    total: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
    trial: &(impl Fn(usize, SimRun) -> T + Sync),
) -> Result<Vec<T>, SimError> {
    specs
        .par_iter()
        .enumerate()
        .map(|(k, spec)| {
            let run = SimRun::new(
                &spec.pipeline.config,
                spec.object.clone(),
                (*spec.scenario).clone(),
                spec.seed,
            )?;
            let result = trial(k, run);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            Ok(result)
        })
        .collect()
}

/// Mean and sample standard deviation (NaN for empty input; sd 0 for one value).
pub fn mean_sd(values: &[f64]) -> (f64, f64) {
    let n = values.len();
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    if n == 1 {
        return (mean, 0.0);
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    (mean, var.sqrt())
}

/// The mean of the finite values among `values` (NaN if there is none).
pub fn finite_mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values
        .filter(|v| v.is_finite())
        .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 { f64::NAN } else { sum / n as f64 }
}

/// Per pipeline and object: the aggregate of its repetitions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummaryRow {
    /// Pipeline name.
    pub pipeline: String,
    /// Object name.
    pub object: String,
    /// Repetitions.
    pub trials: usize,
    /// Share of successful trials, in [0, 1].
    pub success_rate: f64,
    /// Trials in which the object broke.
    pub broken: usize,
    /// Trials in which the object slid out.
    pub dropped: usize,
    /// f_g over successful trials: mean, N.
    pub f_g_mean_n: f64,
    /// f_g over successful trials: sample standard deviation, N.
    pub f_g_sd_n: f64,
    /// t_g over successful trials: mean, s.
    pub t_g_mean_s: f64,
    /// t_g over successful trials: sample standard deviation, s.
    pub t_g_sd_s: f64,
    /// Mean overload over successful trials, N.
    pub overload_mean_n: f64,
    /// Mean of the largest deformation, percent of width.
    pub max_deformation_mean_pct: f64,
}

/// Aggregate outcomes by (pipeline, object), in first-seen order.
pub fn summarize(outcomes: &[TrialOutcome]) -> Vec<SummaryRow> {
    let mut s = Summarizer::default();
    for o in outcomes {
        s.add(o);
    }
    s.rows()
}

/// Mean and sample standard deviation of values seen one at a time: the sum in
/// arrival order (so the mean is [`mean_sd`]'s) and Welford's running squared
/// deviation for the spread (equal to [`mean_sd`]'s to rounding).
#[derive(Debug, Clone, Copy, Default)]
struct Running {
    n: usize,
    sum: f64,
    mean: f64,
    m2: f64,
}

impl Running {
    fn add(&mut self, v: f64) {
        self.n += 1;
        self.sum += v;
        let delta = v - self.mean;
        self.mean += delta / self.n as f64;
        self.m2 += delta * (v - self.mean);
    }

    fn mean_sd(&self) -> (f64, f64) {
        match self.n {
            0 => (f64::NAN, f64::NAN),
            1 => (self.sum, 0.0),
            n => (self.sum / n as f64, (self.m2 / (n - 1) as f64).sqrt()),
        }
    }
}

/// One (pipeline, object) group's running totals.
#[derive(Debug, Clone, Default)]
struct Group {
    pipeline: String,
    object: String,
    trials: usize,
    successes: usize,
    broken: usize,
    dropped: usize,
    f_g: Running,
    t_g: Running,
    overload: Running,
    deformation: Running,
}

/// [`summarize`] one outcome at a time: holds running totals per pipeline and
/// object, never the outcomes, so a batch's summary costs the same memory for
/// ten trials or ten thousand.
#[derive(Debug, Clone, Default)]
pub struct Summarizer {
    groups: Vec<Group>,
    index: HashMap<(String, String), usize>,
}

impl Summarizer {
    /// Count `o` into its (pipeline, object) group.
    pub fn add(&mut self, o: &TrialOutcome) {
        let key = (o.pipeline.clone(), o.object.clone());
        let next = self.groups.len();
        let i = *self.index.entry(key).or_insert(next);
        if i == next {
            self.groups.push(Group {
                pipeline: o.pipeline.clone(),
                object: o.object.clone(),
                ..Group::default()
            });
        }
        let g = &mut self.groups[i];
        g.trials += 1;
        g.broken += usize::from(o.broken);
        g.dropped += usize::from(o.dropped);
        g.deformation.add(o.max_deformation_pct);
        if o.success {
            g.successes += 1;
            g.f_g.add(o.mean_hold_force_n);
            if o.time_to_grip_s.is_finite() {
                g.t_g.add(o.time_to_grip_s);
            }
            g.overload.add(o.overload_n);
        }
    }

    /// The summary rows, groups in first-seen order.
    pub fn rows(&self) -> Vec<SummaryRow> {
        self.groups
            .iter()
            .map(|g| {
                let (f_g_mean_n, f_g_sd_n) = g.f_g.mean_sd();
                let (t_g_mean_s, t_g_sd_s) = g.t_g.mean_sd();
                SummaryRow {
                    pipeline: g.pipeline.clone(),
                    object: g.object.clone(),
                    trials: g.trials,
                    success_rate: g.successes as f64 / g.trials.max(1) as f64,
                    broken: g.broken,
                    dropped: g.dropped,
                    f_g_mean_n,
                    f_g_sd_n,
                    t_g_mean_s,
                    t_g_sd_s,
                    overload_mean_n: g.overload.mean_sd().0,
                    max_deformation_mean_pct: g.deformation.mean_sd().0,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics() {
        let (m, s) = mean_sd(&[1.0, 2.0, 3.0]);
        assert_eq!(m, 2.0);
        assert!((s - 1.0).abs() < 1e-12);
        assert!(mean_sd(&[]).0.is_nan());
    }

    #[test]
    fn running_statistics_match_the_two_pass_ones() {
        let values = [0.3, 1.7, 2.2, 9.5, -4.0, 0.3];
        let mut r = Running::default();
        for (k, v) in values.iter().enumerate() {
            r.add(*v);
            let (m, s) = mean_sd(&values[..=k]);
            let (rm, rs) = r.mean_sd();
            assert_eq!(rm, m);
            assert!((rs - s).abs() < 1e-12, "{rs} vs {s}");
        }
        assert!(Running::default().mean_sd().1.is_nan());
    }

    #[test]
    fn trial_counts_are_bounded() {
        assert!(check_trials(1).is_ok() && check_trials(MAX_TRIALS).is_ok());
        for bad in [0, MAX_TRIALS + 1, 100_000_000] {
            let e = check_trials(bad).unwrap_err().to_string();
            assert!(e.contains(&bad.to_string()) && e.contains("10000"), "{e}");
        }
    }

    #[test]
    fn seeds_differ_and_repeat() {
        assert_ne!(trial_seed(1, 0), trial_seed(1, 1));
        assert_eq!(trial_seed(5, 3), trial_seed(5, 3));
    }
}
