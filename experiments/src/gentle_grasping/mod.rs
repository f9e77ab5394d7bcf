//! Experiment `gentle-grasping`: paper 000's grasping experiment (§III-C).
//!
//! The paper's protocol: 28 everyday objects (catalog `gentle-grasping`, in the
//! paper's id order), 15 trials each, with G1 (fixed 1 N), G2 (fixed step δf = f_0/5)
//! and G3 (dynamic step, eq 5) on a parallel gripper lifting at 1 mm/s (scenario
//! `gentle-grasping`). The paper's metrics, computed from the fingertip's reading
//! as the paper does (§III-C):
//!
//! - s_r: share of trials that lift the object without breaking or dropping it
//!   (scored against the simulator's ground truth);
//! - f_g: the mean sensor normal force f_z (taxel mean, N) over the final 4-s hold
//!   of a successful trial;
//! - t_g: the time from the start of the lift (f̂_d = f_0) until f_z first comes
//!   within 5 % of f_g, seconds (our reading of "the time from f_0 to f_g during
//!   lifting").
//!
//! G2 and G3 are compared with the two-sided Wilcoxon signed-rank test over objects,
//! on the per-object success rate and on the per-object mean t_g (objects where
//! both methods succeeded at least once), as in the paper's Fig 10.

pub mod ablations;
mod files;
mod text;

pub use files::fig9_figure;
pub use text::text;

use crate::error::Result;
use crate::experiment::ProgressFn;
use crate::sim_options::{sim_specs, start_of_last};
use gentlegrip_core::registry::ParamSpec;
use gentlegrip_sim::batch::{self, finite_mean, mean_sd, trial_seed};
use gentlegrip_sim::stats::{Wilcoxon, wilcoxon_signed_rank};
use gentlegrip_sim::{Catalog, PhaseKind, Scenario, SlipScore, TraceRow, TrialOutcome};
use serde::Serialize;
use std::path::PathBuf;
use std::sync::Arc;

pub use crate::sim_options::SimOptions as Options;

/// Trials per object and method by default (the paper's 15).
pub const DEFAULT_TRIALS: u64 = 15;

/// The output folder by default.
pub const DEFAULT_OUT: &str = "results/gentle-grasping";

/// The options, as data.
pub static OPTIONS: [ParamSpec; 7] = sim_specs(
    DEFAULT_TRIALS,
    "Trials per object and method (the paper: 15); at most 10,000.",
    "Only these objects (comma-separated names of the `gentle-grasping` catalog).",
    DEFAULT_OUT,
    "Folder for objects.csv, trials.csv, report.json and the Fig 9 plots.",
);

/// The options at their defaults.
pub fn default_options() -> Options {
    Options::with_defaults(DEFAULT_TRIALS, DEFAULT_OUT)
}

crate::experiment::experiment! {
    /// The experiment, for [`crate::all`].
    GentleGrasping {
        name: "gentle-grasping",
        description: "Paper 000: 28 objects × 15 trials × G1/G2/G3, s_r, f_g, t_g, Wilcoxon, Fig 9",
        options: OPTIONS,
        typed: Options,
        run: run,
        report: Report,
        text: text,
        files: |r| r.files.clone(),
    }
}

/// The three methods, in the order of the paper's tables.
pub const METHODS: [&str; 3] = ["G1", "G2", "G3"];

/// The objects of the paper's Fig 9 (force traces of G2 and G3).
pub const FIG9_OBJECTS: [&str; 4] = ["orange", "potato-chip", "cake", "fish"];

/// The paper's Fig 10 p-values (Wilcoxon, G2 vs G3): success rate, t_g.
pub const PAPER_P_VALUES: (f64, f64) = (0.00032, 0.00020);

/// Ids of the objects the paper reports G1 destroying (§III-D1: banana, tofu,
/// potato chip, fish).
pub const PAPER_G1_BROKEN_IDS: [usize; 4] = [9, 11, 17, 21];

/// Band around f_g that ends t_g.
const T_G_BAND: f64 = 0.05;

/// One trial, reduced to the paper's metrics.
#[derive(Debug, Clone, Serialize)]
pub struct TrialMetrics {
    /// 0, 1, 2 for G1, G2, G3.
    #[serde(skip)]
    pub method: usize,
    /// Object name.
    pub object: String,
    /// Lifted, not broken, not dropped.
    pub success: bool,
    /// Broke.
    pub broken: bool,
    /// Slid out.
    pub dropped: bool,
    /// f_g: mean sensor f_z over the final hold, N (NaN unless successful).
    pub f_g_n: f64,
    /// t_g: lift start to f_z within 5 % of f_g, s (NaN unless successful).
    pub t_g_s: f64,
    /// Control ticks the slip detector flagged after the lift began.
    pub slip_ticks: u32,
    /// Mean true grip force over the final hold, N.
    pub true_f_g_n: f64,
    /// The slip detector against the true stick→slip transitions.
    #[serde(skip)]
    pub slip_score: SlipScore,
    /// The largest true force in the 1.5 s after first contact (`FIRST_CONTACT_WINDOW`), N.
    pub first_contact_peak_n: f64,
    /// The true force 1.5 s after first contact, N.
    pub first_contact_settled_n: f64,
}

/// One method on one object.
#[derive(Debug, Clone, Serialize)]
pub struct MethodStats {
    /// Trials run.
    pub trials: usize,
    /// s_r, 0–1.
    pub success_rate: f64,
    /// Trials that broke the object.
    pub broken: usize,
    /// Trials that dropped it.
    pub dropped: usize,
    /// f_g over successful trials: mean, sd (N, taxel mean).
    pub f_g_n: (f64, f64),
    /// t_g over successful trials: mean, sd (s).
    pub t_g_s: (f64, f64),
    /// Mean slip-flagged ticks per trial after the lift began.
    pub slip_ticks: f64,
}

/// One object's row of the table.
#[derive(Debug, Clone, Serialize)]
pub struct ObjectRow {
    /// The paper's id (1-based, catalog order).
    pub id: usize,
    /// Name.
    pub object: String,
    /// Whether the catalog gives it a break force.
    pub fragile: bool,
    /// G1, G2, G3.
    pub methods: [MethodStats; 3],
}

/// One method over all objects.
#[derive(Debug, Clone, Serialize)]
pub struct MethodSummary {
    /// "G1", "G2" or "G3".
    pub method: &'static str,
    /// Mean of the per-object success rates, 0–1.
    pub mean_success_rate: f64,
    /// Objects lifted in at least one trial.
    pub objects_with_success: usize,
    /// Fragile objects broken in at least one trial, by id.
    pub fragile_broken_ids: Vec<usize>,
    /// Trials that broke an object.
    pub broken_trials: usize,
    /// Mean f_g over successful trials, N.
    pub mean_f_g_n: f64,
    /// Mean f_g over successful trials on objects without a yield force, N: what
    /// a force target reaches when the object can push back with any force.
    pub mean_f_g_no_yield_n: f64,
    /// Mean f_g over successful trials on objects with a yield force, N: past
    /// yield a catalog object flows (perfectly plastic), so the reading stops
    /// at the taxel-mean equivalent of its yield force.
    pub mean_f_g_yielding_n: f64,
    /// Mean t_g over successful trials, s.
    pub mean_t_g_s: f64,
    /// The slip detector against the true stick→slip transitions, over all trials.
    pub slip_score: SlipScore,
    /// Mean first-contact force peak (1.5 s after first contact), N (true force).
    pub first_contact_peak_n: f64,
    /// Mean force 1.5 s after first contact, N (true force).
    pub first_contact_settled_n: f64,
}

/// The experiment's result.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Per object.
    pub rows: Vec<ObjectRow>,
    /// Per method.
    pub summary: Vec<MethodSummary>,
    /// Wilcoxon G2 vs G3 on per-object success rates.
    pub wilcoxon_success: Option<Wilcoxon>,
    /// Wilcoxon G2 vs G3 on per-object mean t_g.
    pub wilcoxon_t_g: Option<Wilcoxon>,
    /// Objects entering the t_g test.
    pub t_g_pairs: usize,
    /// Trials run.
    pub trials_run: usize,
    /// Wall time of the trials, s.
    pub wall_s: f64,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// The paper's metrics of one trial from its outcome and time series.
pub fn trial_metrics(
    method: usize,
    outcome: &TrialOutcome,
    trace: &[TraceRow],
    lift_start_s: f64,
    hold_start_s: f64,
) -> TrialMetrics {
    let hold: Vec<f64> = trace
        .iter()
        .filter(|r| r.t_s >= hold_start_s && r.measured_force_n.is_finite())
        .map(|r| r.measured_force_n)
        .collect();
    let (f_g, t_g) = if outcome.success && !hold.is_empty() {
        let f_g = hold.iter().sum::<f64>() / hold.len() as f64;
        let t_g = trace
            .iter()
            .filter(|r| r.t_s >= lift_start_s)
            .find(|r| r.measured_force_n >= (1.0 - T_G_BAND) * f_g)
            .map_or(f64::NAN, |r| r.t_s - lift_start_s);
        (f_g, t_g)
    } else {
        (f64::NAN, f64::NAN)
    };
    TrialMetrics {
        method,
        object: outcome.object.clone(),
        success: outcome.success,
        broken: outcome.broken,
        dropped: outcome.dropped,
        f_g_n: f_g,
        t_g_s: t_g,
        slip_ticks: trace
            .iter()
            .filter(|r| r.t_s >= lift_start_s && r.slip_flag)
            .count() as u32,
        true_f_g_n: outcome.mean_hold_force_n,
        slip_score: outcome.slip_score,
        first_contact_peak_n: outcome.first_contact_peak_n,
        first_contact_settled_n: outcome.first_contact_settled_n,
    }
}

fn method_stats(trials: &[&TrialMetrics]) -> MethodStats {
    let ok: Vec<&&TrialMetrics> = trials.iter().filter(|t| t.success).collect();
    let n = trials.len().max(1) as f64;
    MethodStats {
        trials: trials.len(),
        success_rate: ok.len() as f64 / n,
        broken: trials.iter().filter(|t| t.broken).count(),
        dropped: trials.iter().filter(|t| t.dropped).count(),
        f_g_n: mean_sd(&ok.iter().map(|t| t.f_g_n).collect::<Vec<_>>()),
        t_g_s: mean_sd(
            &ok.iter()
                .map(|t| t.t_g_s)
                .filter(|v| v.is_finite())
                .collect::<Vec<_>>(),
        ),
        slip_ticks: trials.iter().map(|t| f64::from(t.slip_ticks)).sum::<f64>() / n,
    }
}

/// Run the experiment, reporting finished trials to `progress`.
pub fn run(opts: &Options, progress: &ProgressFn<'_>) -> Result<Report> {
    opts.check(&OPTIONS)?;
    let catalog = Catalog::builtin("gentle-grasping")?;
    let scenario = Scenario::builtin("gentle-grasping")?;
    let lift_start_s = start_of_last(&scenario, PhaseKind::Lift)?;
    let hold_start_s = start_of_last(&scenario, PhaseKind::Hold)?;
    let objects = opts.objects_of(&catalog)?;
    let sources = METHODS
        .iter()
        .map(|m| opts.pipeline(&format!("gentle-{}", m.to_lowercase())))
        .collect::<Result<Vec<_>>>()?;
    let specs = batch::grid(
        &sources,
        &objects,
        Arc::new(scenario),
        opts.trials,
        opts.seed,
    );
    let fig9_seed = trial_seed(opts.seed, 0);

    // Each trial is reduced to its metrics on its worker; only Fig 9's traces are kept.
    let (results, wall_s) = crate::trials::run_trials_timed(&specs, progress, |outcome, trace| {
        let method = METHODS
            .iter()
            .position(|m| outcome.pipeline == format!("gentle-{}", m.to_lowercase()))
            .unwrap_or(0);
        let metrics = trial_metrics(method, &outcome, &trace, lift_start_s, hold_start_s);
        let keep = method > 0
            && outcome.seed == fig9_seed
            && FIG9_OBJECTS.contains(&outcome.object.as_str());
        (metrics, keep.then_some(trace))
    })?;

    let mut metrics = Vec::with_capacity(results.len());
    let mut fig9: Vec<(String, usize, Vec<TraceRow>)> = Vec::new();
    for (m, trace) in results {
        if let Some(trace) = trace {
            fig9.push((m.object.clone(), m.method, trace));
        }
        metrics.push(m);
    }

    let rows: Vec<ObjectRow> = catalog
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| objects.iter().any(|x| x.name == o.name))
        .map(|(k, o)| {
            let of = |m: usize| -> Vec<&TrialMetrics> {
                metrics
                    .iter()
                    .filter(|t| t.method == m && t.object == o.name)
                    .collect()
            };
            ObjectRow {
                id: k + 1,
                object: o.name.clone(),
                fragile: o.break_force_n.is_some(),
                methods: [
                    method_stats(&of(0)),
                    method_stats(&of(1)),
                    method_stats(&of(2)),
                ],
            }
        })
        .collect();

    let yields = |name: &str| {
        catalog
            .objects
            .iter()
            .any(|o| o.name == name && o.yield_force_n.is_some())
    };
    let summary = (0..3)
        .map(|m| MethodSummary {
            method: METHODS[m],
            mean_success_rate: finite_mean(rows.iter().map(|r| r.methods[m].success_rate)),
            objects_with_success: rows
                .iter()
                .filter(|r| r.methods[m].success_rate > 0.0)
                .count(),
            fragile_broken_ids: rows
                .iter()
                .filter(|r| r.fragile && r.methods[m].broken > 0)
                .map(|r| r.id)
                .collect(),
            broken_trials: rows.iter().map(|r| r.methods[m].broken).sum(),
            mean_f_g_n: finite_mean(
                metrics
                    .iter()
                    .filter(|t| t.method == m && t.success)
                    .map(|t| t.f_g_n),
            ),
            mean_f_g_no_yield_n: finite_mean(
                metrics
                    .iter()
                    .filter(|t| t.method == m && t.success && !yields(&t.object))
                    .map(|t| t.f_g_n),
            ),
            mean_f_g_yielding_n: finite_mean(
                metrics
                    .iter()
                    .filter(|t| t.method == m && t.success && yields(&t.object))
                    .map(|t| t.f_g_n),
            ),
            mean_t_g_s: finite_mean(
                metrics
                    .iter()
                    .filter(|t| t.method == m && t.success)
                    .map(|t| t.t_g_s),
            ),
            slip_score: metrics
                .iter()
                .filter(|t| t.method == m)
                .map(|t| &t.slip_score)
                .sum(),
            first_contact_peak_n: finite_mean(
                metrics
                    .iter()
                    .filter(|t| t.method == m)
                    .map(|t| t.first_contact_peak_n),
            ),
            first_contact_settled_n: finite_mean(
                metrics
                    .iter()
                    .filter(|t| t.method == m)
                    .map(|t| t.first_contact_settled_n),
            ),
        })
        .collect();

    let sr2: Vec<f64> = rows.iter().map(|r| r.methods[1].success_rate).collect();
    let sr3: Vec<f64> = rows.iter().map(|r| r.methods[2].success_rate).collect();
    let (tg2, tg3): (Vec<f64>, Vec<f64>) = rows
        .iter()
        .map(|r| (r.methods[1].t_g_s.0, r.methods[2].t_g_s.0))
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .unzip();

    let mut report = Report {
        wilcoxon_success: wilcoxon_signed_rank(&sr2, &sr3),
        wilcoxon_t_g: wilcoxon_signed_rank(&tg2, &tg3),
        t_g_pairs: tg2.len(),
        rows,
        summary,
        trials_run: metrics.len(),
        wall_s,
        files: Vec::new(),
    };
    if let Some(dir) = &opts.out {
        report.files = files::write(dir, &report, &metrics, &fig9)?;
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(t: f64, fz: f64) -> TraceRow {
        TraceRow {
            t_s: t,
            measured_force_n: fz,
            ..TraceRow::default()
        }
    }

    #[test]
    fn f_g_is_the_hold_mean_and_t_g_runs_from_the_lift_to_the_band() {
        let trace: Vec<TraceRow> = (0..200)
            .map(|k| {
                let t = k as f64 * 0.1;
                row(
                    t,
                    if t < 5.0 {
                        0.1
                    } else {
                        0.1 + (t - 5.0).min(4.0) * 0.1
                    },
                )
            })
            .collect();
        let outcome = TrialOutcome {
            object: "x".into(),
            pipeline: "gentle-g3".into(),
            seed: 1,
            lifted: true,
            broken: false,
            dropped: false,
            success: true,
            max_grip_force_n: 0.0,
            mean_hold_force_n: 0.0,
            time_to_grip_s: 0.0,
            minimum_force_n: 0.0,
            overload_n: 0.0,
            squeeze_work_j: 0.0,
            excess_impulse_n_s: 0.0,
            max_indentation_m: 0.0,
            permanent_indentation_m: 0.0,
            max_deformation_pct: 0.0,
            slip_distance_m: 0.0,
            final_height_m: 0.0,
            final_mass_kg: 0.0,
            friction_static: 0.5,
            interventions: Default::default(),
            faulted_ticks: 0,
            non_finite_commands: 0,
            slip_score: Default::default(),
            first_contact_peak_n: f64::NAN,
            first_contact_settled_n: f64::NAN,
            ticks: 0,
            sim_time_s: 0.0,
        };
        let m = trial_metrics(2, &outcome, &trace, 5.0, 15.0);
        assert!((m.f_g_n - 0.5).abs() < 1e-9, "{}", m.f_g_n);
        // f_z reaches 0.95 × 0.5 = 0.475 N at t = 8.75 s; the first sample at or above is 8.8 s.
        assert!((m.t_g_s - 3.8).abs() < 1e-9, "{}", m.t_g_s);
        let failed = TrialOutcome {
            success: false,
            ..outcome
        };
        assert!(trial_metrics(2, &failed, &trace, 5.0, 15.0).f_g_n.is_nan());
    }
}
