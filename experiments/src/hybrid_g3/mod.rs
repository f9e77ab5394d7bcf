//! Experiment `hybrid-g3`: issue 19's hybrid, which no paper has — paper
//! 003's class prior and particle filter seeding paper 000's G3 force
//! search — on paper 000's 28 objects and protocol, against G3 alone.
//!
//! Fixed before the first run (the arms, [`ARMS`]):
//!
//! - **G3 (magnetic)**: `gentle-g3` as `experiment gentle-grasping` runs it
//!   (the 2×2 magnetic fingertip, taxel-mean forces, eq 1's admittance): the
//!   paper's reference.
//! - **G3 (load cell)**: G3 on the hybrid's sensing — a GelSight Mini and a
//!   three-axis load cell per jaw, paper 003's force servo — with the
//!   paper's f_0 from the released noise (`hybrid-g3-class-prior` with
//!   `target.f0_source = "released_noise"`). The hybrid differs from it only
//!   in where f_0 comes from, so this is the arm the hybrid is judged against.
//! - **G3 + prior**: f_0 (and so δf ∈ [f_0/5, f_0/2]) = eq 5's F_min with the
//!   class-average properties of the object's group (`hybrid-g3-class-prior`).
//! - **G3 + prior + filter**: the hybrid (`hybrid-g3-visuotactile`): f_0 =
//!   the filter's F̂_min while closing, frozen at the lift; F̂_min a floor
//!   under the search while the filter refines m, μ, τ.
//! - **Filter alone**: paper 003's own rule on the same sensing and filter,
//!   no search (the hybrid's preset with the `minimum_force` target): does
//!   G3's slip search add anything to the filter?
//!
//! The object's class is its group in paper 000 (fruit, food ingredient,
//! snack, meat, cup: `class` in the `gentle-grasping` catalog), and its prior
//! is the group's (`paper000-groups`, made by
//! `scripts/paper000_group_priors.py` from the same catalog: each object is
//! one of the 3–9 members its prior is made from). ψ was trained on produce
//! (`gentlegrip train firm-grasp`), not on these objects.
//!
//! Metrics per trial, from the simulator's ground truth ([`TrialMetrics`]):
//! success (lifted, held, not broken, not dropped), broken, dropped; the mean
//! true grip force per jaw over the final 4-s hold and the least force that
//! holds (eq 1 with the object's true properties); overload (their
//! difference, successful trials); squeeze work and excess impulse (as
//! `experiment firm-grasp`); the last commanded force against the true least
//! force (absolute percentage error). Pairs of arms are compared with the
//! two-sided Wilcoxon signed-rank test on their success rates, paired by object.

mod files;
mod text;

pub use text::text;

use crate::error::Result;
use crate::experiment::ProgressFn;
use crate::presets::Override;
use crate::sim_options::{sim_specs, start_of_last};
use gentlegrip_core::registry::ParamSpec;
use gentlegrip_sim::batch::{self, PipelineSource, finite_mean};
use gentlegrip_sim::stats::{Wilcoxon, wilcoxon_signed_rank};
use gentlegrip_sim::{Catalog, PhaseKind, Scenario, TraceRow, TrialOutcome};
use serde::Serialize;
use std::path::PathBuf;
use std::sync::Arc;

pub use crate::sim_options::SimOptions as Options;

/// Trials per object and arm by default (paper 000's 15).
pub const DEFAULT_TRIALS: u64 = 15;

/// The output folder by default.
pub const DEFAULT_OUT: &str = "results/hybrid-g3";

/// The options, as data.
pub static OPTIONS: [ParamSpec; 7] = sim_specs(
    DEFAULT_TRIALS,
    "Trials per object and arm (paper 000: 15); at most 10,000.",
    "Only these objects (comma-separated names of the `gentle-grasping` catalog).",
    DEFAULT_OUT,
    "Folder for objects.csv, trials.csv, report.json and the plots.",
);

/// The options at their defaults.
pub fn default_options() -> Options {
    Options::with_defaults(DEFAULT_TRIALS, DEFAULT_OUT)
}

crate::experiment::experiment! {
    /// The experiment, for [`crate::all`].
    HybridG3 {
        name: "hybrid-g3",
        description: "Issue 19's hybrid: paper 003's prior + filter seeding paper 000's G3 (f_0, δf) on paper 000's 28 objects, against G3 alone",
        options: OPTIONS,
        typed: Options,
        run: run,
        report: Report,
        text: text,
        files: |r| r.files.clone(),
    }
}

/// One arm: its name in the tables, its preset, and what is changed in it.
#[derive(Debug, Clone, Copy)]
pub struct Arm {
    /// Name in the tables.
    pub name: &'static str,
    /// The preset it runs.
    pub preset: &'static str,
    /// What differs from the preset.
    pub change: ArmChange,
    /// Whether its command is the jaw's force (false: the magnetic
    /// fingertip's taxel mean, a quarter of it), so its MAPE of F means something.
    pub commands_jaw_force: bool,
}

/// How an arm changes its preset before it is parsed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArmChange {
    /// The preset as it is.
    None,
    /// G3's f_0 from the released noise (the paper's), not from F̂_min.
    PaperF0,
    /// The `minimum_force` target (paper 003's rule) instead of the search.
    MinimumForceTarget,
}

/// The arms, in the order of the tables.
pub const ARMS: [Arm; 5] = [
    Arm {
        name: "G3 (magnetic)",
        preset: "gentle-g3",
        change: ArmChange::None,
        commands_jaw_force: false,
    },
    Arm {
        name: "G3 (load cell)",
        preset: "hybrid-g3-class-prior",
        change: ArmChange::PaperF0,
        commands_jaw_force: true,
    },
    Arm {
        name: "G3 + prior",
        preset: "hybrid-g3-class-prior",
        change: ArmChange::None,
        commands_jaw_force: true,
    },
    Arm {
        name: "G3 + prior + filter",
        preset: "hybrid-g3-visuotactile",
        change: ArmChange::None,
        commands_jaw_force: true,
    },
    Arm {
        name: "filter alone",
        preset: "hybrid-g3-visuotactile",
        change: ArmChange::MinimumForceTarget,
        commands_jaw_force: true,
    },
];

/// Index in [`ARMS`] of G3 on the magnetic fingertip.
pub const MAGNETIC_ARM: usize = 0;
/// Index in [`ARMS`] of the arm the hybrid is judged against: G3 on the same sensing.
pub const BASELINE_ARM: usize = 1;
/// Index in [`ARMS`] of G3 seeded by the class prior alone.
pub const PRIOR_ARM: usize = 2;
/// Index in [`ARMS`] of the hybrid.
pub const HYBRID_ARM: usize = 3;
/// Index in [`ARMS`] of the filter without the search.
pub const FILTER_ARM: usize = 4;

impl Arm {
    /// The overrides that make this arm from its preset.
    pub fn overrides(&self) -> Vec<Override> {
        match self.change {
            ArmChange::None => Vec::new(),
            ArmChange::PaperF0 => vec![(
                "target.f0_source",
                toml::Value::String("released_noise".into()),
            )],
            ArmChange::MinimumForceTarget => {
                let mut t = toml::Table::new();
                t.insert("type".into(), toml::Value::String("minimum_force".into()));
                t.insert("margin".into(), toml::Value::Float(0.0));
                t.insert("floor_n".into(), toml::Value::Float(0.1));
                t.insert("fallback_force_n".into(), toml::Value::Float(3.0));
                vec![("target", toml::Value::Table(t))]
            }
        }
    }

    /// The arm's pipeline under `opts` (its folder; its own overrides, then
    /// the options').
    pub fn source(&self, opts: &Options) -> Result<Arc<PipelineSource>> {
        let mut overrides = self.overrides();
        overrides.extend(opts.pipeline_overrides.iter().cloned());
        crate::presets::source_with(self.preset, opts.pipelines.as_deref(), &overrides)
    }
}

/// One trial, reduced to the experiment's metrics.
#[derive(Debug, Clone, Serialize)]
pub struct TrialMetrics {
    /// Index in [`ARMS`].
    #[serde(skip)]
    pub arm: usize,
    /// Object name.
    pub object: String,
    /// Lifted, held, not broken, not dropped.
    pub success: bool,
    /// Broke.
    pub broken: bool,
    /// Slid out.
    pub dropped: bool,
    /// Mean true grip force per jaw over the final hold, N.
    pub hold_force_n: f64,
    /// The least force per jaw that holds the object (eq 1, true properties), N.
    pub min_force_n: f64,
    /// Hold force minus the least force, N.
    pub overload_n: f64,
    /// Squeeze work, mJ.
    pub work_mj: f64,
    /// ∫ max(0, F − F_min) dt from the lift, N s.
    pub impulse_n_s: f64,
    /// The last finite commanded force per jaw, N (NaN if none).
    pub final_target_n: f64,
    /// Control ticks the slip detector flagged after the lift began.
    pub slip_ticks: u32,
}

impl TrialMetrics {
    /// The metrics of arm `arm`'s trial from its outcome and time series.
    pub fn of(arm: usize, outcome: &TrialOutcome, trace: &[TraceRow], lift_start_s: f64) -> Self {
        TrialMetrics {
            arm,
            object: outcome.object.clone(),
            success: outcome.success,
            broken: outcome.broken,
            dropped: outcome.dropped,
            hold_force_n: outcome.mean_hold_force_n,
            min_force_n: outcome.minimum_force_n,
            overload_n: outcome.overload_n,
            work_mj: outcome.squeeze_work_j * 1e3,
            impulse_n_s: outcome.excess_impulse_n_s,
            final_target_n: trace
                .iter()
                .rev()
                .map(|r| r.target_force_n)
                .find(|f| f.is_finite())
                .unwrap_or(f64::NAN),
            slip_ticks: trace
                .iter()
                .filter(|r| r.t_s >= lift_start_s && r.slip_flag)
                .count() as u32,
        }
    }

    /// |last command − F_min| / F_min, % (NaN without a command).
    pub fn force_ape_pct(&self) -> f64 {
        crate::firm_grasp::metrics::ape(self.final_target_n, self.min_force_n)
    }
}

/// One arm on one object.
#[derive(Debug, Clone, Serialize)]
pub struct Cell {
    /// Success rate, 0–1.
    pub success_rate: f64,
    /// Trials that broke the object.
    pub broken: usize,
    /// Trials that dropped it.
    pub dropped: usize,
    /// Mean hold force over successful trials, N (NaN: none succeeded).
    pub hold_force_n: f64,
}

/// One object's row.
#[derive(Debug, Clone, Serialize)]
pub struct ObjectRow {
    /// Paper 000's id (1-based, catalog order).
    pub id: usize,
    /// Name.
    pub object: String,
    /// Its class (group).
    pub class: String,
    /// The least force per jaw that holds it, N.
    pub min_force_n: f64,
    /// One cell per arm.
    pub arms: Vec<Cell>,
}

/// One arm over every object.
#[derive(Debug, Clone, Serialize)]
pub struct ArmSummary {
    /// The arm's name.
    pub arm: &'static str,
    /// Trials run.
    pub trials: usize,
    /// Share of successful trials, %.
    pub success_pct: f64,
    /// Objects lifted in at least one trial.
    pub objects_lifted: usize,
    /// Trials that broke an object.
    pub broken_trials: usize,
    /// Trials that dropped one.
    pub dropped_trials: usize,
    /// Mean hold force over successful trials, N (NaN: none succeeded).
    pub hold_force_n: f64,
    /// Mean overload over successful trials, N (NaN: none succeeded).
    pub overload_n: f64,
    /// Mean squeeze work, mJ.
    pub work_mj: f64,
    /// Mean excess impulse, N s.
    pub impulse_n_s: f64,
    /// Mean absolute percentage error of the last command against F_min, %
    /// (NaN for an arm that commands a taxel mean, or if a trial commanded no force).
    pub force_mape_pct: f64,
    /// Mean slip-flagged ticks per trial after the lift began.
    pub slip_ticks: f64,
}

/// A paired comparison of two arms' per-object success rates.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The first arm's name.
    pub a: &'static str,
    /// The second arm's name.
    pub b: &'static str,
    /// Objects the second lifts more often, less often.
    pub better_worse: (usize, usize),
    /// The test (none when every pair ties).
    pub wilcoxon: Option<Wilcoxon>,
}

/// The experiment's result.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Per object.
    pub rows: Vec<ObjectRow>,
    /// Per arm.
    pub summary: Vec<ArmSummary>,
    /// Paired comparisons: G3 + prior and the hybrid against G3 on the same
    /// sensing, the hybrid against G3 on the magnetic fingertip and against
    /// the filter alone.
    pub comparisons: Vec<Comparison>,
    /// Trials per object and arm.
    pub trials: u64,
    /// Wall time of the trials, s.
    pub wall_s: f64,
    /// Files written.
    pub files: Vec<PathBuf>,
}

fn cell(trials: &[&TrialMetrics]) -> Cell {
    let n = trials.len().max(1) as f64;
    Cell {
        success_rate: trials.iter().filter(|t| t.success).count() as f64 / n,
        broken: trials.iter().filter(|t| t.broken).count(),
        dropped: trials.iter().filter(|t| t.dropped).count(),
        hold_force_n: finite_mean(trials.iter().filter(|t| t.success).map(|t| t.hold_force_n)),
    }
}

fn summary(arm: usize, metrics: &[TrialMetrics], rows: &[ObjectRow]) -> ArmSummary {
    let mine: Vec<&TrialMetrics> = metrics.iter().filter(|t| t.arm == arm).collect();
    let ok = || mine.iter().filter(|t| t.success);
    let n = mine.len().max(1) as f64;
    ArmSummary {
        arm: ARMS[arm].name,
        trials: mine.len(),
        success_pct: 100.0 * ok().count() as f64 / n,
        objects_lifted: rows
            .iter()
            .filter(|r| r.arms[arm].success_rate > 0.0)
            .count(),
        broken_trials: mine.iter().filter(|t| t.broken).count(),
        dropped_trials: mine.iter().filter(|t| t.dropped).count(),
        hold_force_n: finite_mean(ok().map(|t| t.hold_force_n)),
        overload_n: finite_mean(ok().map(|t| t.overload_n)),
        work_mj: finite_mean(mine.iter().map(|t| t.work_mj)),
        impulse_n_s: finite_mean(mine.iter().map(|t| t.impulse_n_s)),
        force_mape_pct: if ARMS[arm].commands_jaw_force {
            crate::firm_grasp::metrics::all_finite_mean(mine.iter().map(|t| t.force_ape_pct()))
        } else {
            f64::NAN
        },
        slip_ticks: mine.iter().map(|t| f64::from(t.slip_ticks)).sum::<f64>() / n,
    }
}

fn compare(rows: &[ObjectRow], a: usize, b: usize) -> Comparison {
    let sa: Vec<f64> = rows.iter().map(|r| r.arms[a].success_rate).collect();
    let sb: Vec<f64> = rows.iter().map(|r| r.arms[b].success_rate).collect();
    Comparison {
        a: ARMS[a].name,
        b: ARMS[b].name,
        better_worse: (
            sa.iter().zip(&sb).filter(|(x, y)| y > x).count(),
            sa.iter().zip(&sb).filter(|(x, y)| y < x).count(),
        ),
        wilcoxon: wilcoxon_signed_rank(&sa, &sb),
    }
}

/// Run the experiment, reporting finished trials to `progress`.
pub fn run(opts: &Options, progress: &ProgressFn<'_>) -> Result<Report> {
    opts.check(&OPTIONS)?;
    let catalog = Catalog::builtin("gentle-grasping")?;
    let scenario = Scenario::builtin("gentle-grasping")?;
    let lift_start_s = start_of_last(&scenario, PhaseKind::Lift)?;
    let objects = opts.objects_of(&catalog)?;
    let sources = ARMS
        .iter()
        .map(|a| a.source(opts))
        .collect::<Result<Vec<_>>>()?;
    let specs = batch::grid(
        &sources,
        &objects,
        Arc::new(scenario),
        opts.trials,
        opts.seed,
    );
    let (results, wall_s) = crate::trials::run_trials_timed(&specs, progress, |outcome, trace| {
        TrialMetrics::of(0, &outcome, &trace, lift_start_s)
    })?;
    // Results come in `specs` order, the grid's arm × object × trial: a
    // trial's arm is its index over the trials of one arm.
    let per_arm = (objects.len() as u64 * opts.trials).max(1) as usize;
    let metrics: Vec<TrialMetrics> = results
        .into_iter()
        .enumerate()
        .map(|(i, m)| TrialMetrics {
            arm: i / per_arm,
            ..m
        })
        .collect();

    let rows: Vec<ObjectRow> = catalog
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| objects.iter().any(|x| x.name == o.name))
        .map(|(k, o)| {
            let of = |arm: usize| -> Vec<&TrialMetrics> {
                metrics
                    .iter()
                    .filter(|t| t.arm == arm && t.object == o.name)
                    .collect()
            };
            ObjectRow {
                id: k + 1,
                object: o.name.clone(),
                class: o.class.clone(),
                min_force_n: finite_mean(of(BASELINE_ARM).iter().map(|t| t.min_force_n)),
                arms: (0..ARMS.len()).map(|a| cell(&of(a))).collect(),
            }
        })
        .collect();
    let summary = (0..ARMS.len())
        .map(|a| summary(a, &metrics, &rows))
        .collect();
    let comparisons = vec![
        compare(&rows, BASELINE_ARM, PRIOR_ARM),
        compare(&rows, BASELINE_ARM, HYBRID_ARM),
        compare(&rows, MAGNETIC_ARM, HYBRID_ARM),
        compare(&rows, FILTER_ARM, HYBRID_ARM),
    ];
    let mut report = Report {
        rows,
        summary,
        comparisons,
        trials: opts.trials,
        wall_s,
        files: Vec::new(),
    };
    if let Some(dir) = &opts.out {
        report.files = files::write(dir, &report, &metrics)?;
    }
    Ok(report)
}
