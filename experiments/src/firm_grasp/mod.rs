//! Paper 003's Table 1 in the simulator (`experiment firm-grasp`): many
//! produce instances drawn from the class priors, each grasped and lifted by
//! every approach, scored by the least holding force and what it cost.
//!
//! Fixed before the first run: N instances (default 5,000), each of a class
//! drawn uniformly from the prior catalog and its properties and size from
//! that class's priors ([`gentlegrip_sim::sample_instance`]); the scenario
//! `firm-grasp` (approach, grip 1.5 s, lift 20 mm, hold 2 s); the approaches
//! are the presets in [`APPROACHES`], every one on the same instances with
//! the same seeds. The metrics are defined in [`metrics`].

pub mod metrics;
mod plots;
mod text;

use crate::error::{ExperimentError, Result};
use crate::experiment::{Progress, ProgressFn};
use crate::options::OptionValues;
use crate::sim_options::SEED_SPEC;
use gentlegrip_class_priors::PriorCatalog;
use gentlegrip_core::registry::ParamSpec;
use gentlegrip_sim::batch::{TrialSpec, run_trials_with, trial_seed};
use gentlegrip_sim::{JawModel, ObjectSpec, Scenario, check_catalog, sample_instance};
use metrics::{BeliefSample, Grasp, Row};
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Instances by default (the paper's Table 1 size).
pub const DEFAULT_OBJECTS: u64 = 5_000;

/// Most instances in one run.
pub const MAX_OBJECTS: u64 = 100_000;

/// The output folder by default.
pub const DEFAULT_OUT: &str = "results/firm-grasp";

/// The approaches: (Table 1's name, preset).
pub const APPROACHES: [(&str, &str); 3] = [
    ("Naïve", "firm-grasp-naive"),
    ("Class Prior", "firm-grasp-class-prior"),
    ("Ours", "firm-grasp-visuotactile"),
];

/// The scenario every grasp plays.
pub const SCENARIO: &str = "firm-grasp";

/// The options, as data.
pub static OPTIONS: [ParamSpec; 5] = [
    ParamSpec::int(
        "objects",
        "1",
        DEFAULT_OBJECTS as i64,
        1,
        MAX_OBJECTS as i64,
        "Produce instances drawn from the class priors; every approach grasps each once.",
    ),
    SEED_SPEC,
    ParamSpec::text(
        "catalog",
        "produce",
        "The class-prior catalog: a built-in name (`produce`) or a TOML file.",
    ),
    ParamSpec::text(
        "out",
        DEFAULT_OUT,
        "Folder for report.json, grasps.csv and the plots (empty: no files).",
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
    /// Instances.
    pub objects: u64,
    /// Seed of the draw and of every trial.
    pub seed: u64,
    /// The class-prior catalog: built-in name or file.
    pub catalog: String,
    /// Output folder (none: no files).
    pub out: Option<PathBuf>,
    /// Pipeline override folder.
    pub pipelines: Option<PathBuf>,
}

impl Options {
    /// The options from their values (see [`OPTIONS`]).
    pub fn from_values(v: &OptionValues) -> Result<Self> {
        Ok(Options {
            objects: v.u64("objects")?,
            seed: v.u64("seed")?,
            catalog: v.text("catalog")?.to_string(),
            out: v.path("out")?,
            pipelines: v.path("pipelines")?,
        })
    }
}

crate::experiment::experiment! {
    /// The experiment, for [`crate::all`].
    FirmGrasp {
        name: "firm-grasp",
        description: "Paper 003's Table 1: least holding force, overload, work, impulse and success of Naïve, Class Prior and ψ + particle filter on produce drawn from class priors",
        options: OPTIONS,
        typed: Options,
        run: run,
        report: Report,
        text: text::text,
        files: |r| r.files.clone(),
    }
}

/// The experiment's result.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Instances grasped by each approach.
    pub objects: usize,
    /// The prior catalog's name.
    pub catalog: String,
    /// Table 1: one row per approach, in [`APPROACHES`] order.
    pub rows: Vec<Row>,
    /// The first instance's belief, tick by tick, per approach (the plots' traces).
    #[serde(skip)]
    pub example: Vec<(String, Vec<BeliefSample>)>,
    /// The first instance.
    pub example_object: String,
    /// Every grasp (also in grasps.csv).
    #[serde(skip)]
    pub grasps: Vec<Grasp>,
    /// Wall time, s.
    pub wall_s: f64,
    /// Files written.
    pub files: Vec<PathBuf>,
}

fn load_catalog(arg: &str) -> Result<PriorCatalog> {
    let catalog = if arg.ends_with(".toml") || Path::new(arg).exists() {
        PriorCatalog::load(arg)?
    } else {
        PriorCatalog::builtin(arg)?
    };
    check_catalog(&catalog)?;
    Ok(catalog)
}

/// Clearance each open pad keeps from a drawn instance, m: an instance wider
/// than the simulated jaw's opening less twice this is drawn again (the
/// paper's robot grasps only produce that fits its gripper).
pub const PAD_CLEARANCE_M: f64 = 0.005;

/// The widest instance drawn: the simulated jaw's opening less a clearance
/// on each side, m.
pub fn max_width_m() -> f64 {
    JawModel::default().open_width_m - 2.0 * PAD_CLEARANCE_M
}

/// Draws of one instance before the experiment gives up on its class.
const MAX_DRAWS: usize = 1_000;

/// `n` instances: a class drawn uniformly, then its properties and size from
/// its priors, drawn again while wider than `max_width_m`.
pub fn draw_objects(
    catalog: &PriorCatalog,
    n: usize,
    max_width_m: f64,
    seed: u64,
) -> Result<Vec<ObjectSpec>> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|i| {
            let class = &catalog.classes[rng.random_range(0..catalog.classes.len())];
            (0..MAX_DRAWS)
                .map(|_| sample_instance(class, i, &mut rng))
                .find(|o| o.width_m <= max_width_m)
                .ok_or_else(|| {
                    ExperimentError::data(
                        format!("prior catalog `{}`", catalog.name),
                        format!(
                            "class `{}`: no instance in {MAX_DRAWS} draws fits the jaw ({max_width_m} m)",
                            class.name
                        ),
                    )
                })
        })
        .collect()
}

/// Run every approach on the same instances, reporting finished grasps to `progress`.
pub fn run(opts: &Options, progress: &ProgressFn<'_>) -> Result<Report> {
    crate::options::check_named(&OPTIONS, "objects", opts.objects as f64, &opts.objects)?;
    if opts.pipelines.as_deref() == Some(Path::new("")) {
        return Err(crate::sim_options::folder_needed("pipelines"));
    }
    let catalog = load_catalog(&opts.catalog)?;
    if let Some(dir) = &opts.out {
        crate::outputs::ready_dir(dir)?;
    }
    let start = std::time::Instant::now();
    let n = usize::try_from(opts.objects).unwrap_or(usize::MAX);
    let objects = draw_objects(&catalog, n, max_width_m(), opts.seed)?;
    let scenario = Arc::new(Scenario::builtin(SCENARIO)?);
    let example_object = objects
        .first()
        .map(|o| o.name.clone())
        .ok_or_else(|| ExperimentError::invalid("objects", "must be at least 1"))?;
    let mut grasps = Vec::with_capacity(n * APPROACHES.len());
    let mut example = Vec::new();
    for (label, preset) in APPROACHES {
        let pipeline = crate::presets::source(preset, opts.pipelines.as_deref())?;
        let specs: Vec<TrialSpec> = objects
            .iter()
            .enumerate()
            .map(|(i, o)| TrialSpec {
                pipeline: Arc::clone(&pipeline),
                object: o.clone(),
                scenario: Arc::clone(&scenario),
                seed: trial_seed(opts.seed, i as u64),
            })
            .collect();
        let report = |done: usize, total: usize| {
            progress(Progress {
                done: done as u64,
                total: total as u64,
                label,
                detail: "",
            });
        };
        report(0, specs.len());
        let results = run_trials_with(&specs, &report, |run| grasp(label, run, &example_object))?;
        for (g, trace) in results {
            if let Some(trace) = trace {
                example.push((label.to_string(), trace));
            }
            grasps.push(g);
        }
    }
    let rows = APPROACHES
        .iter()
        .map(|(label, _)| {
            let mine: Vec<&Grasp> = grasps.iter().filter(|g| g.approach == *label).collect();
            Row::of(label, &mine)
        })
        .collect();
    let mut report = Report {
        objects: n,
        catalog: catalog.name.clone(),
        rows,
        example,
        example_object,
        grasps,
        wall_s: start.elapsed().as_secs_f64(),
        files: Vec::new(),
    };
    if let Some(dir) = &opts.out {
        report.files = write(dir, &report)?;
    }
    Ok(report)
}

/// One grasp: step the run, keep the last tick's belief (and every tick's
/// for the example instance), then score it.
fn grasp(
    approach: &str,
    run: gentlegrip_sim::SimRun,
    example: &str,
) -> (Grasp, Option<Vec<BeliefSample>>) {
    let mut run = run.without_trace();
    let object = run.object().clone();
    let keep = object.name == example;
    let mut trace = Vec::new();
    let mut last = BeliefSample::default();
    while !run.finished() {
        run.step_observed(&mut |r, truth| {
            last = BeliefSample::of(r, truth.grip_force_n[0]);
            if keep {
                trace.push(last);
            }
        });
    }
    let (outcome, _) = run.run();
    (
        Grasp::of(approach, &object, &outcome, last),
        keep.then_some(trace),
    )
}

fn write(dir: &Path, report: &Report) -> Result<Vec<PathBuf>> {
    let mut out = crate::outputs::OutDir::create(dir)?;
    out.write_json("report.json", report)?;
    out.write_csv("grasps.csv", report.grasps.iter().map(metrics::CsvRow::of))?;
    out.write_figure("fig-force-trace", &plots::trace(report))?;
    out.write_figure("fig-excess-force", &plots::excess(report))?;
    Ok(out.into_files())
}
