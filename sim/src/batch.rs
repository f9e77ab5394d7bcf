//! Many trials at once: pipelines × objects × repetitions, in parallel on all cores.

use crate::error::SimError;
use crate::object::ObjectSpec;
use crate::run::{SimRun, TraceRow, TrialOutcome};
use crate::scenario::Scenario;
use gentlegrip_core::PipelineConfig;
use rayon::prelude::*;
use serde::Serialize;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A pipeline file's text and where it came from (parsed afresh per trial:
/// stages hold state, so trials never share a pipeline).
#[derive(Debug, Clone)]
pub struct PipelineSource {
    /// File name or other origin, for messages.
    pub origin: String,
    /// The TOML text.
    pub text: String,
    /// The folder relative paths in the text (calibration files) resolve against.
    pub base_dir: Option<std::path::PathBuf>,
}

impl PipelineSource {
    /// Read a pipeline file and check it once, so a bad file fails before any trial runs.
    pub fn load(path: &std::path::Path) -> Result<Self, SimError> {
        let origin = path.display().to_string();
        PipelineConfig::load(path)?;
        let text = std::fs::read_to_string(path).map_err(|e| {
            SimError::File(gentlegrip_core::toml_file::FileError {
                origin: origin.clone(),
                line: 0,
                column: 0,
                key: String::new(),
                message: format!("cannot read file: {e}"),
            })
        })?;
        Ok(PipelineSource {
            origin,
            text,
            base_dir: path.parent().map(std::path::Path::to_path_buf),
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

/// Every pipeline × object × repetition, seeds from [`trial_seed`].
pub fn grid(
    pipelines: &[Arc<PipelineSource>],
    objects: &[ObjectSpec],
    scenario: Arc<Scenario>,
    trials: u64,
    seed: u64,
) -> Vec<TrialSpec> {
    let mut specs = Vec::new();
    for p in pipelines {
        for o in objects {
            for t in 0..trials {
                specs.push(TrialSpec {
                    pipeline: Arc::clone(p),
                    object: o.clone(),
                    scenario: Arc::clone(&scenario),
                    seed: trial_seed(seed, t),
                });
            }
        }
    }
    specs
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
    let done = AtomicUsize::new(0);
    let total = specs.len();
    specs
        .par_iter()
        .map(|spec| {
            let source = &spec.pipeline;
            let config =
                gentlegrip_core::toml_file::with_base_dir(source.base_dir.as_deref(), || {
                    PipelineConfig::from_toml(&source.text, &source.origin)
                })?;
            let run = SimRun::new(
                config,
                spec.object.clone(),
                (*spec.scenario).clone(),
                spec.seed,
            )?;
            let (outcome, trace) = run.run();
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            Ok(reduce(outcome, trace))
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
    let mut keys: Vec<(&str, &str)> = Vec::new();
    for o in outcomes {
        let k = (o.pipeline.as_str(), o.object.as_str());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(p, obj)| {
            let group: Vec<&TrialOutcome> = outcomes
                .iter()
                .filter(|o| o.pipeline == p && o.object == obj)
                .collect();
            let ok: Vec<&&TrialOutcome> = group.iter().filter(|o| o.success).collect();
            let f_g: Vec<f64> = ok.iter().map(|o| o.mean_hold_force_n).collect();
            let t_g: Vec<f64> = ok
                .iter()
                .map(|o| o.time_to_grip_s)
                .filter(|t| t.is_finite())
                .collect();
            let over: Vec<f64> = ok.iter().map(|o| o.overload_n).collect();
            let deform: Vec<f64> = group.iter().map(|o| o.max_deformation_pct).collect();
            let (f_g_mean_n, f_g_sd_n) = mean_sd(&f_g);
            let (t_g_mean_s, t_g_sd_s) = mean_sd(&t_g);
            SummaryRow {
                pipeline: p.to_string(),
                object: obj.to_string(),
                trials: group.len(),
                success_rate: ok.len() as f64 / group.len().max(1) as f64,
                broken: group.iter().filter(|o| o.broken).count(),
                dropped: group.iter().filter(|o| o.dropped).count(),
                f_g_mean_n,
                f_g_sd_n,
                t_g_mean_s,
                t_g_sd_s,
                overload_mean_n: mean_sd(&over).0,
                max_deformation_mean_pct: mean_sd(&deform).0,
            }
        })
        .collect()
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
    fn seeds_differ_and_repeat() {
        assert_ne!(trial_seed(1, 0), trial_seed(1, 1));
        assert_eq!(trial_seed(5, 3), trial_seed(5, 3));
    }
}
