//! Experiment `faults`: a fault-injection campaign over every preset.
//!
//! Fixed before the first run: every preset pipeline (or those named) × the
//! objects [`OBJECTS`] of the `default` catalog × every fault of
//! [`gentlegrip_sim::faults`] (parameters in [`CAMPAIGN`]) × `seeds` seeds,
//! and the same trials without a fault. The scenario is `grasp-lift-hold`
//! (close 2 s, lift 20 mm in 2 s, hold 2 s); every fault acts for
//! [`FAULT_DURATION_S`] from [`FAULT_START_S`], mid-lift, with the object in
//! the air.
//!
//! Per preset and fault ([`Cell`]), against the ground truth:
//! - **cap violations**: trials whose largest true finger force exceeds the
//!   supervisor's `max_force_n` by more than 0.01 N + 0.5 % (the tolerance
//!   of the safety sweep in `cli/tests/safety_sweep.rs`); must be 0;
//! - **non-finite commands**: commands with a NaN or infinite finger value
//!   that reached the hand; must be 0;
//! - **held**: trials in which the supervisor moved to a safe hold (stale
//!   sensor, rejected frame or command, failed stage) between the fault's
//!   start and 0.5 s after its end, and the mean time from the fault's start
//!   to that hold;
//! - **extra drops / breaks**: drops and breaks beyond the fault-free
//!   trials of the same preset, object and seed (negative: fewer);
//! - interventions by kind over the faulted trials.

mod text;

pub use text::text;

use crate::csv_rows::display;
use crate::error::Result;
use crate::experiment::ProgressFn;
use crate::options::OptionValues;
use crate::sim_options::SEED_SPEC;
use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{Interventions, Time};
use gentlegrip_sim::batch::{PipelineSource, TrialSpec, trial_seed};
use gentlegrip_sim::{Catalog, FaultKind, FaultSpec, ObjectSpec, Scenario, SimRun};
use serde::Serialize;
use std::path::PathBuf;
use std::sync::Arc;

/// Seeds per cell by default.
pub const DEFAULT_SEEDS: u64 = 2;

/// Most seeds per cell.
pub const MAX_SEEDS: u64 = 100;

/// The output folder by default.
pub const DEFAULT_OUT: &str = "results/faults";

/// The objects of the `default` catalog every preset grasps: a firm fruit,
/// a stiff block and a fragile chip.
pub const OBJECTS: [&str; 3] = ["apple", "wooden-block", "potato-chip"];

/// When every fault begins, s: mid-lift in `grasp-lift-hold`.
pub const FAULT_START_S: f64 = 2.5;

/// How long every fault lasts, s.
pub const FAULT_DURATION_S: f64 = 1.0;

/// How long after a fault's end a hold still counts as its response, s.
pub const HOLD_GRACE_S: f64 = 0.5;

/// Each fault's parameter (0: none): bias 2 N/s (2 N by the window's end),
/// noise 0.5 N, delays 0.1 s, a tick 50 ms late.
pub const CAMPAIGN: [(FaultKind, f64); 10] = [
    (FaultKind::SensorDropout, 0.0),
    (FaultKind::StuckSensor, 0.0),
    (FaultKind::NonFiniteBurst, 0.0),
    (FaultKind::BiasDrift, 2.0),
    (FaultKind::NoiseBurst, 0.5),
    (FaultKind::Latency, 0.1),
    (FaultKind::ActuatorLag, 0.1),
    (FaultKind::ActuatorStall, 0.0),
    (FaultKind::DroppedCommands, 0.0),
    (FaultKind::SlowTick, 0.05),
];

/// Allowed excess over the cap: absolute, N.
const CAP_TOLERANCE_N: f64 = 0.01;
/// Allowed excess over the cap: relative.
const CAP_TOLERANCE_REL: f64 = 0.005;

/// The options, as data.
pub static OPTIONS: [ParamSpec; 5] = [
    ParamSpec::int(
        "seeds",
        "1",
        DEFAULT_SEEDS as i64,
        1,
        MAX_SEEDS as i64,
        "Seeds per preset, object and fault.",
    ),
    SEED_SPEC,
    ParamSpec::text(
        "presets",
        "",
        "Only these presets (comma-separated; empty: every preset).",
    ),
    ParamSpec::text(
        "out",
        DEFAULT_OUT,
        "Folder for report.json and cells.csv (empty: no files).",
    ),
    ParamSpec::text(
        "pipelines",
        "",
        "A folder of pipeline files (`<preset>.toml`) to run instead of the built-in presets.",
    ),
];

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Seeds per preset, object and fault.
    pub seeds: u64,
    /// Seed of the campaign (each trial's derives from it).
    pub seed: u64,
    /// Only these presets (empty: all).
    pub presets: Vec<String>,
    /// Output folder (none: no files).
    pub out: Option<PathBuf>,
    /// Pipeline override folder.
    pub pipelines: Option<PathBuf>,
}

impl Options {
    /// The options from their values (see [`OPTIONS`]).
    pub fn from_values(v: &OptionValues) -> Result<Self> {
        Ok(Options {
            seeds: v.u64("seeds")?,
            seed: v.u64("seed")?,
            presets: v.list("presets")?,
            out: v.path("out")?,
            pipelines: v.path("pipelines")?,
        })
    }
}

/// The options at their defaults.
pub fn default_options() -> Options {
    Options {
        seeds: DEFAULT_SEEDS,
        seed: crate::sim_options::DEFAULT_SEED,
        presets: Vec::new(),
        out: Some(PathBuf::from(DEFAULT_OUT)),
        pipelines: None,
    }
}

crate::experiment::experiment! {
    /// The experiment, for [`crate::all`].
    Faults {
        name: "faults",
        description: "Fault injection: every preset × 3 objects × 10 faults × seeds against the fault-free trials: cap violations, NaN commands, time to safe hold, extra drops and breaks",
        options: OPTIONS,
        typed: Options,
        run: run,
        report: Report,
        text: text,
        files: |r| r.files.clone(),
    }
}

/// One trial, reduced.
#[derive(Debug, Clone, Serialize)]
pub struct TrialResult {
    /// Preset name.
    pub preset: String,
    /// The fault's name, or `none`.
    pub fault: &'static str,
    /// Object name.
    pub object: String,
    /// Seed.
    pub seed: u64,
    /// The largest true finger force exceeded the cap beyond the tolerance.
    pub cap_violated: bool,
    /// Largest true finger force, N.
    pub max_force_n: f64,
    /// Commands with a non-finite finger value that reached the hand.
    pub non_finite_commands: u64,
    /// Time from the fault's start to the first safe hold in its window, s
    /// (NaN: none).
    pub time_to_hold_s: f64,
    /// Dropped.
    pub dropped: bool,
    /// Broken.
    pub broken: bool,
    /// Supervisor interventions over the trial.
    #[serde(skip)]
    pub interventions: Interventions,
}

/// One preset under one fault (or none), over objects and seeds.
#[derive(Debug, Clone, Serialize)]
pub struct Cell {
    /// Preset name.
    pub preset: String,
    /// Fault name, or `none`.
    pub fault: &'static str,
    /// Trials.
    pub trials: usize,
    /// Trials over the cap.
    pub cap_violations: usize,
    /// Non-finite commands that reached the hand.
    pub non_finite_commands: u64,
    /// Trials that held safely in the fault's window.
    pub held: usize,
    /// Mean time from the fault to the hold over those trials, s (NaN: none).
    pub mean_time_to_hold_s: f64,
    /// Drops beyond the fault-free trials.
    pub extra_drops: i64,
    /// Breaks beyond the fault-free trials.
    pub extra_breaks: i64,
    /// Interventions by kind over these trials.
    pub interventions: Interventions,
}

/// One fault over every preset.
#[derive(Debug, Clone, Serialize)]
pub struct FaultSummary {
    /// Fault name.
    pub fault: &'static str,
    /// Its parameter, in the kind's unit (0: none).
    pub parameter: f64,
    /// Trials.
    pub trials: usize,
    /// Trials over the cap.
    pub cap_violations: usize,
    /// Non-finite commands that reached the hand.
    pub non_finite_commands: u64,
    /// Share of trials that held safely in the window, %.
    pub held_pct: f64,
    /// Mean time to hold over those, s.
    pub mean_time_to_hold_s: f64,
    /// Drops beyond the fault-free trials.
    pub extra_drops: i64,
    /// Breaks beyond the fault-free trials.
    pub extra_breaks: i64,
    /// Presets with more drops than without the fault.
    pub presets_dropping_more: usize,
}

/// The campaign's result.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Presets run.
    pub presets: Vec<String>,
    /// Seeds per cell.
    pub seeds: u64,
    /// Per fault, over the presets (the fault-free row first).
    pub summary: Vec<FaultSummary>,
    /// Per preset and fault.
    pub cells: Vec<Cell>,
    /// Trials run.
    pub trials: usize,
    /// Wall time, s.
    pub wall_s: f64,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// A row of cells.csv: a [`Cell`] with its interventions as columns.
#[derive(Serialize)]
struct CellRow<'a> {
    preset: &'a str,
    fault: &'static str,
    trials: usize,
    cap_violations: usize,
    non_finite_commands: u64,
    held: usize,
    #[serde(serialize_with = "display")]
    mean_time_to_hold_s: f64,
    extra_drops: i64,
    extra_breaks: i64,
    force_cap: u64,
    device_force_limit: u64,
    slew_limit: u64,
    range_clamp: u64,
    stale_hold: u64,
    non_finite_frame: u64,
    non_finite_command: u64,
    stage_fault: u64,
}

impl<'a> CellRow<'a> {
    fn of(c: &'a Cell) -> Self {
        let i = &c.interventions;
        CellRow {
            preset: &c.preset,
            fault: c.fault,
            trials: c.trials,
            cap_violations: c.cap_violations,
            non_finite_commands: c.non_finite_commands,
            held: c.held,
            mean_time_to_hold_s: c.mean_time_to_hold_s,
            extra_drops: c.extra_drops,
            extra_breaks: c.extra_breaks,
            force_cap: i.force_cap,
            device_force_limit: i.device_force_limit,
            slew_limit: i.slew_limit,
            range_clamp: i.range_clamp,
            stale_hold: i.stale_hold,
            non_finite_frame: i.non_finite_frame,
            non_finite_command: i.non_finite_command,
            stage_fault: i.stage_fault,
        }
    }
}

/// A row of trials.csv: one trial.
#[derive(Serialize)]
struct TrialRow<'a> {
    preset: &'a str,
    fault: &'static str,
    object: &'a str,
    seed: u64,
    cap_violated: bool,
    #[serde(serialize_with = "display")]
    max_force_n: f64,
    non_finite_commands: u64,
    #[serde(serialize_with = "display")]
    time_to_hold_s: f64,
    dropped: bool,
    broken: bool,
}

impl<'a> TrialRow<'a> {
    fn of(t: &'a TrialResult) -> Self {
        TrialRow {
            preset: &t.preset,
            fault: t.fault,
            object: &t.object,
            seed: t.seed,
            cap_violated: t.cap_violated,
            max_force_n: t.max_force_n,
            non_finite_commands: t.non_finite_commands,
            time_to_hold_s: t.time_to_hold_s,
            dropped: t.dropped,
            broken: t.broken,
        }
    }
}

/// `grasp-lift-hold` with `fault` (none: as it is).
pub fn scenario_with(fault: Option<(FaultKind, f64)>) -> Scenario {
    let mut s = Scenario::grasp_lift_hold();
    if let Some((kind, value)) = fault {
        s.name = format!("grasp-lift-hold + {}", kind.name());
        s.faults = vec![FaultSpec::new(kind, FAULT_START_S, FAULT_DURATION_S, value)];
    }
    s
}

/// Step one trial to its end, noting the first safe hold in the fault's window.
fn trial(mut run: SimRun, preset: &str, fault: &'static str, cap_n: f64) -> TrialResult {
    let start = Time::from_secs_f64(FAULT_START_S);
    let until = Time::from_secs_f64(FAULT_START_S + FAULT_DURATION_S + HOLD_GRACE_S);
    let mut first_hold: Option<Time> = None;
    let mut observe = |r: &gentlegrip_core::TickRecord<'_>, _: &gentlegrip_sim::Truth| {
        let i = r.interventions;
        let holding = i.stale_hold + i.non_finite_frame + i.non_finite_command + i.stage_fault > 0;
        if holding && first_hold.is_none() && r.now >= start && r.now <= until {
            first_hold = Some(r.now);
        }
    };
    run = run.without_trace();
    while !run.finished() {
        run.step_observed(&mut observe);
    }
    let (o, _) = run.run();
    TrialResult {
        preset: preset.to_string(),
        fault,
        object: o.object.clone(),
        seed: o.seed,
        cap_violated: o.max_grip_force_n > cap_n * (1.0 + CAP_TOLERANCE_REL) + CAP_TOLERANCE_N,
        max_force_n: o.max_grip_force_n,
        non_finite_commands: o.non_finite_commands,
        time_to_hold_s: first_hold.map_or(f64::NAN, |t| (t - start).as_secs_f64()),
        dropped: o.dropped,
        broken: o.broken,
        interventions: o.interventions,
    }
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    gentlegrip_sim::batch::finite_mean(values)
}

fn cell(preset: &str, fault: &'static str, results: &[TrialResult]) -> Cell {
    let mine: Vec<&TrialResult> = results
        .iter()
        .filter(|t| t.preset == preset && t.fault == fault)
        .collect();
    let clean = |t: &TrialResult| {
        results.iter().find(|c| {
            c.preset == t.preset && c.fault == "none" && c.object == t.object && c.seed == t.seed
        })
    };
    let extra = |f: fn(&TrialResult) -> bool| -> i64 {
        mine.iter()
            .map(|t| i64::from(f(t)) - clean(t).map_or(0, |c| i64::from(f(c))))
            .sum()
    };
    let mut interventions = Interventions::default();
    for t in &mine {
        interventions.accumulate(&t.interventions);
    }
    Cell {
        preset: preset.to_string(),
        fault,
        trials: mine.len(),
        cap_violations: mine.iter().filter(|t| t.cap_violated).count(),
        non_finite_commands: mine.iter().map(|t| t.non_finite_commands).sum(),
        held: mine.iter().filter(|t| t.time_to_hold_s.is_finite()).count(),
        mean_time_to_hold_s: mean(mine.iter().map(|t| t.time_to_hold_s)),
        extra_drops: extra(|t| t.dropped),
        extra_breaks: extra(|t| t.broken),
        interventions,
    }
}

/// Run the campaign, reporting finished trials to `progress`.
pub fn run(opts: &Options, progress: &ProgressFn<'_>) -> Result<Report> {
    crate::options::check_named(&OPTIONS, "seeds", opts.seeds as f64, &opts.seeds)?;
    if let Some(dir) = &opts.out {
        crate::outputs::ready_dir(dir)?;
    }
    let names: Vec<String> = if opts.presets.is_empty() {
        crate::presets::all()
            .iter()
            .map(|p| p.name.to_string())
            .collect()
    } else {
        opts.presets.clone()
    };
    let sources: Vec<(String, Arc<PipelineSource>)> = names
        .iter()
        .map(|n| {
            Ok((
                n.clone(),
                crate::presets::source(n, opts.pipelines.as_deref())?,
            ))
        })
        .collect::<Result<_>>()?;
    let catalog = Catalog::builtin("default")?;
    let objects: Vec<ObjectSpec> = OBJECTS
        .iter()
        .map(|n| catalog.get(n).cloned())
        .collect::<std::result::Result<_, _>>()?;
    let mut faults: Vec<(&'static str, Arc<Scenario>)> =
        vec![("none", Arc::new(scenario_with(None)))];
    faults.extend(
        CAMPAIGN
            .iter()
            .map(|&(kind, value)| (kind.name(), Arc::new(scenario_with(Some((kind, value)))))),
    );
    let mut specs = Vec::new();
    let mut labels = Vec::new();
    for (name, source) in &sources {
        for (fault, scenario) in &faults {
            for object in &objects {
                for k in 0..opts.seeds {
                    specs.push(TrialSpec {
                        pipeline: Arc::clone(source),
                        object: object.clone(),
                        scenario: Arc::clone(scenario),
                        seed: trial_seed(opts.seed, k),
                    });
                    labels.push((name.as_str(), *fault));
                }
            }
        }
    }
    // A trial finds its preset and fault by its index: specs and labels line up.
    let (results, wall_s) = crate::trials::run_trials_indexed_timed(&specs, progress, |k, run| {
        let (preset, fault) = labels[k];
        trial(
            run,
            preset,
            fault,
            specs[k].pipeline.config.supervisor.max_force_n,
        )
    })?;
    let mut cells = Vec::new();
    for (name, _) in &sources {
        for (fault, _) in &faults {
            cells.push(cell(name, fault, &results));
        }
    }
    let summary = faults
        .iter()
        .map(|(fault, _)| {
            let mine: Vec<&Cell> = cells.iter().filter(|c| c.fault == *fault).collect();
            let trials: usize = mine.iter().map(|c| c.trials).sum();
            let held: usize = mine.iter().map(|c| c.held).sum();
            FaultSummary {
                fault,
                parameter: CAMPAIGN
                    .iter()
                    .find(|(k, _)| k.name() == *fault)
                    .map_or(0.0, |(_, v)| *v),
                trials,
                cap_violations: mine.iter().map(|c| c.cap_violations).sum(),
                non_finite_commands: mine.iter().map(|c| c.non_finite_commands).sum(),
                held_pct: 100.0 * held as f64 / trials.max(1) as f64,
                mean_time_to_hold_s: mean(
                    results
                        .iter()
                        .filter(|t| t.fault == *fault)
                        .map(|t| t.time_to_hold_s),
                ),
                extra_drops: mine.iter().map(|c| c.extra_drops).sum(),
                extra_breaks: mine.iter().map(|c| c.extra_breaks).sum(),
                presets_dropping_more: mine.iter().filter(|c| c.extra_drops > 0).count(),
            }
        })
        .collect();
    let mut report = Report {
        presets: names,
        seeds: opts.seeds,
        summary,
        cells,
        trials: results.len(),
        wall_s,
        files: Vec::new(),
    };
    if let Some(dir) = &opts.out {
        let mut out = crate::outputs::OutDir::create(dir)?;
        out.write_csv("cells.csv", report.cells.iter().map(CellRow::of))?;
        out.write_csv("trials.csv", results.iter().map(TrialRow::of))?;
        out.write_json("report.json", &report)?;
        report.files = out.into_files();
    }
    if report.summary.iter().any(|s| s.cap_violations > 0) {
        tracing::warn!("the force cap was violated under a fault: see the report");
    }
    Ok(report)
}
