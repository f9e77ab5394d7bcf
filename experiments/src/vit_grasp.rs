//! Experiment `vit-grasp`: paper 002's ViT and confidence rule (§4.4)
//! grasping the 10 unseen objects (`vit-unseen`: 5 hard, 5 deformable)
//! against a fixed strong grip and a fixed light grip.
//!
//! Fixed before the first run (the arms, [`ARMS`]; the rule's thresholds and
//! forces in the preset, docs/design-notes.md "ViT grasp"):
//!
//! - **ViT + confidence rule**: `vit-confidence-gelsight` — hard with C >
//!   0.9 → 6 N, hard with 0.7 < C ≤ 0.9 → 2.5 N, otherwise and for
//!   deformable objects below C_high → 1 N, deformable with C > 0.9 →
//!   2.5 N; 1 N until the first frame in contact is classified.
//! - **fixed strong**: the same pipeline with `constant_force` at G_strong
//!   (6 N) and no classifier.
//! - **fixed light**: `constant_force` at G_light (2.5 N), no classifier.
//!
//! Scenario `vit-grasp` (pre-grasp 3 mm from the object, close 2 s, lift
//! 20 mm, hold 2 s). Metrics per
//! trial from the simulator's ground truth: success (lifted, held, not
//! broken, not dropped), broken, dropped, dented (a permanent indentation of
//! more than 10 µm: a yielded object, which success does not count), the
//! mean true grip force over the hold, overload (hold force minus the least
//! force that holds, successful trials), and the last commanded force (what
//! the rule chose).

use crate::error::Result;
use crate::experiment::ProgressFn;
use crate::presets::Override;
use crate::sim_options::sim_specs;
use crate::text::num;
use gentlegrip_core::registry::ParamSpec;
use gentlegrip_sim::batch::{self, PipelineSource, finite_mean};
use gentlegrip_sim::{Catalog, Scenario, TraceRow, TrialOutcome};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::Arc;

pub use crate::sim_options::SimOptions as Options;

/// Trials per object and arm by default.
pub const DEFAULT_TRIALS: u64 = 10;
/// The output folder by default.
pub const DEFAULT_OUT: &str = "results/vit-grasp";
/// The objects' catalog.
pub const CATALOG: &str = "vit-unseen";
/// The scenario.
pub const SCENARIO: &str = "vit-grasp";
/// The preset of the ViT arm, which the fixed arms change.
pub const PRESET: &str = "vit-confidence-gelsight";
/// A permanent indentation above this counts as a dent, m.
pub const DENT_M: f64 = 1e-5;

/// The options, as data.
pub static OPTIONS: [ParamSpec; 7] = sim_specs(
    DEFAULT_TRIALS,
    "Trials per object and arm; at most 10,000.",
    "Only these objects (comma-separated names of the `vit-unseen` catalog).",
    DEFAULT_OUT,
    "Folder for trials.csv and report.json.",
);

/// The options at their defaults.
pub fn default_options() -> Options {
    Options::with_defaults(DEFAULT_TRIALS, DEFAULT_OUT)
}

crate::experiment::experiment! {
    /// The experiment, for [`crate::all`].
    VitGrasp {
        name: "vit-grasp",
        description: "Paper 002 §4.4: the ViT's class and confidence choosing the grip on the 10 unseen objects, against a fixed strong and a fixed light grip",
        options: OPTIONS,
        typed: Options,
        run: run,
        report: Report,
        text: text,
        files: |r| r.files.clone(),
    }
}

/// One arm: its name and, for a fixed grip, the force per jaw.
#[derive(Debug, Clone, Copy)]
pub struct Arm {
    /// Name in the tables.
    pub name: &'static str,
    /// None: the preset's confidence rule; Some(f): `constant_force` at f N.
    pub fixed_force_n: Option<f64>,
}

/// The arms, in the order of the tables.
pub const ARMS: [Arm; 3] = [
    Arm {
        name: "ViT + confidence rule",
        fixed_force_n: None,
    },
    Arm {
        name: "fixed strong (6 N)",
        fixed_force_n: Some(6.0),
    },
    Arm {
        name: "fixed light (2.5 N)",
        fixed_force_n: Some(2.5),
    },
];

impl Arm {
    /// The overrides that make this arm from the preset: a fixed grip swaps
    /// the target and drops the classifier (the load cell's force estimator stays).
    pub fn overrides(&self) -> Vec<Override> {
        let Some(f) = self.fixed_force_n else {
            return Vec::new();
        };
        let table = |pairs: &[(&str, toml::Value)]| {
            toml::Value::Table(
                pairs
                    .iter()
                    .map(|(k, v)| (k.to_string(), v.clone()))
                    .collect(),
            )
        };
        let s = |v: &str| toml::Value::String(v.into());
        vec![
            (
                "target",
                table(&[
                    ("type", s("constant_force")),
                    ("force_n", toml::Value::Float(f)),
                ]),
            ),
            (
                "estimators",
                toml::Value::Array(vec![table(&[
                    ("type", s("taxel_force")),
                    ("combine", s("mean")),
                    ("contact_threshold_n", toml::Value::Float(0.1)),
                ])]),
            ),
        ]
    }

    /// The arm's pipeline under `opts`.
    pub fn source(&self, opts: &Options) -> Result<Arc<PipelineSource>> {
        let mut overrides = self.overrides();
        // A fixed arm has its own target: the options' target keys (the
        // rule's thresholds and forces) are the ViT arm's alone.
        let fixed = self.fixed_force_n.is_some();
        overrides.extend(
            opts.pipeline_overrides
                .iter()
                .filter(|(key, _)| !(fixed && key.starts_with("target")))
                .cloned(),
        );
        crate::presets::source_with(PRESET, opts.pipelines.as_deref(), &overrides)
    }
}

/// One trial, reduced to the experiment's metrics.
#[derive(Debug, Clone, Serialize)]
pub struct TrialMetrics {
    /// The arm's name.
    pub arm: &'static str,
    /// Object name.
    pub object: String,
    /// Its class (`hard`, `deformable`).
    pub class: String,
    /// Lifted, held, not broken, not dropped.
    pub success: bool,
    /// Broke.
    pub broken: bool,
    /// Slid out.
    pub dropped: bool,
    /// Permanently indented by more than [`DENT_M`].
    pub dented: bool,
    /// Mean true grip force per jaw over the final hold, N.
    pub hold_force_n: f64,
    /// Hold force minus the least force that holds, N.
    pub overload_n: f64,
    /// The last finite commanded force per jaw, N (NaN if none).
    pub final_target_n: f64,
}

impl TrialMetrics {
    fn of(outcome: &TrialOutcome, trace: &[TraceRow], class: &str) -> Self {
        TrialMetrics {
            arm: "",
            object: outcome.object.clone(),
            class: class.to_string(),
            success: outcome.success,
            broken: outcome.broken,
            dropped: outcome.dropped,
            dented: outcome.permanent_indentation_m > DENT_M,
            hold_force_n: outcome.mean_hold_force_n,
            overload_n: outcome.overload_n,
            final_target_n: trace
                .iter()
                .rev()
                .map(|r| r.target_force_n)
                .find(|f| f.is_finite())
                .unwrap_or(f64::NAN),
        }
    }
}

/// One arm over a set of trials.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// The arm.
    pub arm: &'static str,
    /// Which objects: `all`, `hard` or `deformable`.
    pub objects: &'static str,
    /// Trials.
    pub trials: usize,
    /// Successful trials, %.
    pub success_pct: f64,
    /// Trials that broke the object.
    pub broken: usize,
    /// Trials that dropped it.
    pub dropped: usize,
    /// Trials that dented it.
    pub dented: usize,
    /// Successful trials that did not dent it either, %.
    pub intact_success_pct: f64,
    /// Mean hold force, successful trials, N.
    pub hold_force_n: f64,
    /// Mean overload, successful trials, N.
    pub overload_n: f64,
}

/// What the rule chose on one object (the ViT arm).
#[derive(Debug, Clone, Serialize)]
pub struct Choice {
    /// The object.
    pub object: String,
    /// Its class.
    pub class: String,
    /// Mean last commanded force per jaw, N.
    pub final_target_n: f64,
    /// Trials ending on G_strong, G_light, G_low.
    pub strong_light_low: (usize, usize, usize),
    /// The arms' success rates on it, in [`ARMS`] order, %.
    pub success_pct: Vec<f64>,
}

/// The experiment's result.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Per arm, over all objects and per class.
    pub summary: Vec<Summary>,
    /// Per object: the rule's choice and every arm's success.
    pub choices: Vec<Choice>,
    /// Trials per object and arm.
    pub trials: u64,
    /// Wall time of the trials, s.
    pub wall_s: f64,
    /// Files written.
    pub files: Vec<PathBuf>,
}

fn summarise(arm: &'static str, objects: &'static str, t: &[&TrialMetrics]) -> Summary {
    let n = t.len().max(1) as f64;
    let ok = || t.iter().filter(|m| m.success);
    Summary {
        arm,
        objects,
        trials: t.len(),
        success_pct: 100.0 * ok().count() as f64 / n,
        broken: t.iter().filter(|m| m.broken).count(),
        dropped: t.iter().filter(|m| m.dropped).count(),
        dented: t.iter().filter(|m| m.dented).count(),
        intact_success_pct: 100.0 * ok().filter(|m| !m.dented).count() as f64 / n,
        hold_force_n: finite_mean(ok().map(|m| m.hold_force_n)),
        overload_n: finite_mean(ok().map(|m| m.overload_n)),
    }
}

/// Run the experiment, reporting finished trials to `progress`.
pub fn run(opts: &Options, progress: &ProgressFn<'_>) -> Result<Report> {
    opts.check(&OPTIONS)?;
    let catalog = Catalog::builtin(CATALOG)?;
    let scenario = Scenario::builtin(SCENARIO)?;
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
    let class_of = |name: &str| {
        objects
            .iter()
            .find(|o| o.name == name)
            .map_or(String::new(), |o| o.class.clone())
    };
    let (results, wall_s) = crate::trials::run_trials_timed(&specs, progress, |outcome, trace| {
        let class = class_of(&outcome.object);
        TrialMetrics::of(&outcome, &trace, &class)
    })?;
    // The grid's order: arm × object × trial.
    let per_arm = (objects.len() as u64 * opts.trials).max(1) as usize;
    let metrics: Vec<TrialMetrics> = results
        .into_iter()
        .enumerate()
        .map(|(i, m)| TrialMetrics {
            arm: ARMS[(i / per_arm).min(ARMS.len() - 1)].name,
            ..m
        })
        .collect();
    let mut summary = Vec::new();
    for arm in &ARMS {
        for class in ["all", "hard", "deformable"] {
            let t: Vec<&TrialMetrics> = metrics
                .iter()
                .filter(|m| m.arm == arm.name && (class == "all" || m.class == class))
                .collect();
            summary.push(summarise(arm.name, class, &t));
        }
    }
    // The levels as the ViT arm's pipeline sets them (its folder, its overrides).
    let rule = serde_json::to_value(&sources[0].config.target)
        .map_err(|e| crate::error::ExperimentError::data(PRESET, e.to_string()))?;
    let strong = rule_force(&rule, "strong_force_n");
    let light = rule_force(&rule, "light_force_n");
    let level = |f: f64| -> usize {
        if (f - strong).abs() < 1e-9 {
            0
        } else if (f - light).abs() < 1e-9 {
            1
        } else {
            2
        }
    };
    let choices = objects
        .iter()
        .map(|o| {
            let of = |arm: &str| -> Vec<&TrialMetrics> {
                metrics
                    .iter()
                    .filter(|m| m.arm == arm && m.object == o.name)
                    .collect()
            };
            let vit = of(ARMS[0].name);
            let mut counts = (0, 0, 0);
            for m in &vit {
                match level(m.final_target_n) {
                    0 => counts.0 += 1,
                    1 => counts.1 += 1,
                    _ => counts.2 += 1,
                }
            }
            Choice {
                object: o.name.clone(),
                class: o.class.clone(),
                final_target_n: finite_mean(vit.iter().map(|m| m.final_target_n)),
                strong_light_low: counts,
                success_pct: ARMS
                    .iter()
                    .map(|a| {
                        let t = of(a.name);
                        100.0 * t.iter().filter(|m| m.success).count() as f64
                            / t.len().max(1) as f64
                    })
                    .collect(),
            }
        })
        .collect();
    let mut report = Report {
        summary,
        choices,
        trials: opts.trials,
        wall_s,
        files: Vec::new(),
    };
    if let Some(dir) = &opts.out {
        let mut out = crate::outputs::OutDir::create(dir)?;
        out.write_csv("trials.csv", metrics.iter().map(TrialCsvRow::of))?;
        out.write_json("report.json", &report)?;
        report.files = out.into_files();
    }
    Ok(report)
}

/// A force of the ViT arm's `confidence_force` target, N (NaN if absent).
fn rule_force(target: &serde_json::Value, key: &str) -> f64 {
    target
        .get(key)
        .and_then(serde_json::Value::as_f64)
        .unwrap_or(f64::NAN)
}

/// A row of trials.csv (non-finite numbers as empty cells).
#[derive(Serialize)]
struct TrialCsvRow<'a> {
    arm: &'static str,
    object: &'a str,
    class: &'a str,
    success: bool,
    broken: bool,
    dropped: bool,
    dented: bool,
    #[serde(serialize_with = "crate::csv_rows::display")]
    hold_force_n: f64,
    #[serde(serialize_with = "crate::csv_rows::display")]
    overload_n: f64,
    #[serde(serialize_with = "crate::csv_rows::display")]
    final_target_n: f64,
}

impl<'a> TrialCsvRow<'a> {
    fn of(m: &'a TrialMetrics) -> Self {
        TrialCsvRow {
            arm: m.arm,
            object: &m.object,
            class: &m.class,
            success: m.success,
            broken: m.broken,
            dropped: m.dropped,
            dented: m.dented,
            hold_force_n: m.hold_force_n,
            overload_n: m.overload_n,
            final_target_n: m.final_target_n,
        }
    }
}

/// The summary per arm and class, then each object's choice and success.
pub fn text(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Paper 002 §4.4 on the 10 unseen objects × {} trials (scenario `{SCENARIO}`), true forces per jaw",
        r.trials
    );
    let _ = writeln!(
        s,
        "{:<22} {:<10} | {:>7} {:>6} {:>7} {:>6} {:>7} | {:>6} {:>8}",
        "arm", "objects", "success", "broken", "dropped", "dented", "intact", "hold F", "overload"
    );
    for a in &r.summary {
        let _ = writeln!(
            s,
            "{:<22} {:<10} | {:>6}% {:>6} {:>7} {:>6} {:>6}% | {:>6} {:>8}",
            a.arm,
            a.objects,
            num(a.success_pct, 1),
            a.broken,
            a.dropped,
            a.dented,
            num(a.intact_success_pct, 1),
            num(a.hold_force_n, 2),
            num(a.overload_n, 2)
        );
    }
    let _ = writeln!(
        s,
        "per object: the rule's last force (trials ending strong / light / low) and each arm's success %"
    );
    for c in &r.choices {
        let rates: Vec<String> = c.success_pct.iter().map(|p| num(*p, 0)).collect();
        let _ = writeln!(
            s,
            "  {:<14} {:<10} {:>5} N ({}/{}/{})   success {}",
            c.object,
            c.class,
            num(c.final_target_n, 2),
            c.strong_light_low.0,
            c.strong_light_low.1,
            c.strong_light_low.2,
            rates.join(" / ")
        );
    }
    let _ = writeln!(s, "wall time {:.1} s", r.wall_s);
    s
}
