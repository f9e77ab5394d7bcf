//! `gentlegrip experiment deformable-com`: paper 001's experiments (§IV, Figs 2–7).
//!
//! The paper's protocol, on the simulated Robotiq-like 3-finger gripper with an
//! OptoForce per finger (333 Hz, 15 Hz low-pass, control at 50 Hz):
//!
//! - the 10 objects of catalog `deformable-com` (Fig 1-C);
//! - three strategies: the gripper's built-in adaptive grasp (close until the 15 N
//!   force stop, preset `kaboli-builtin`), minimum-force grasping (Algorithm 1's
//!   initialisation only, `kaboli-minimum-force`) and Algorithm 1 (`kaboli-alg1`);
//! - two disturbances: weight increased by pouring (`deformable-com-pour`) and
//!   rotation by ±2π/3 twice (`deformable-com-rotate`);
//! - per trial: held or not (lifted, not broken, not dropped), drops, slip events
//!   (rising edges of the pipeline's slip flag after the lift starts, and of the
//!   simulator's true gross slip), and the maximum deformation from the finger
//!   positions — the original width minus the pad separation of P1 against
//!   (P2 + P3)/2 — in mm and in % of the width (Fig 7);
//! - Fig 5: finger A's normal and tangential force while Algorithm 1 rotates the
//!   300 mL water bottle;
//! - Fig 6: Algorithm 2 (and Algorithm 1 for comparison) on the plastic jar while
//!   600 g of rice is poured in (`deformable-com-heavy-pour`), with the paper's
//!   equilibrium condition eq 3, |f_N2 + f_N3 − f_N1| = |W| sin θ, checked at the end.
//!
//! The paper sets f_Nε ∈ [0.2, 0.5] N and f̄_N ∈ [2, 5] N "according to each target
//! object's stiffness" without giving the values. We map each object's elastic
//! modulus, log-linearly between the catalog's softest and stiffest object, onto
//! those ranges ([`object_bounds`]): the softest object gets 0.2 N / 2 N, the
//! stiffest 0.5 N / 5 N. No other parameter differs from the presets.

use crate::csv_table::CsvTable;
use anyhow::{Context, Result, bail};
use gentlegrip_sim::batch::{PipelineSource, TrialSpec, mean_sd, trial_seed};
use gentlegrip_sim::{Catalog, ObjectSpec, PhaseKind, Scenario, TraceRow, TrialOutcome};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The three strategies of §IV-A–C: (label, preset).
pub const STRATEGIES: [(&str, &str); 3] = [
    ("built-in", "kaboli-builtin"),
    ("minimum force", "kaboli-minimum-force"),
    ("Algorithm 1", "kaboli-alg1"),
];

/// The two disturbances: (label, built-in scenario).
pub const DISTURBANCES: [(&str, &str); 2] = [
    ("pour", "deformable-com-pour"),
    ("rotate", "deformable-com-rotate"),
];

/// Fig 5's object (rotated by Algorithm 1).
pub const FIG5_OBJECT: &str = "bottle-300ml-water";

/// Fig 6's object (Algorithm 2 under continuous pouring) and its scenario.
pub const FIG6: (&str, &str) = ("plastic-jar", "deformable-com-heavy-pour");

/// The heavy-object runs: (label, preset).
pub const HEAVY_STRATEGIES: [(&str, &str); 2] = [
    ("Algorithm 1", "kaboli-alg1"),
    ("Algorithm 2", "kaboli-alg2"),
];

/// f_Nε range, N (§IV-B).
pub const CONTACT_FORCE_RANGE_N: (f64, f64) = (0.2, 0.5);

/// f̄_N range, N (§IV-C).
pub const NORMAL_BOUND_RANGE_N: (f64, f64) = (2.0, 5.0);

/// Relative speed above which the simulator's truth counts gross slip, m/s.
const GROSS_SLIP_M_PER_S: f64 = 1e-3;

pub use super::Options;

/// The per-object thresholds the paper chose by stiffness.
#[derive(Debug, Clone, Serialize)]
pub struct ObjectBounds {
    /// Object name.
    pub object: String,
    /// Its elastic modulus, Pa.
    pub modulus_pa: f64,
    /// f_Nε, N.
    pub contact_force_n: f64,
    /// f̄_N, N.
    pub normal_bound_n: f64,
}

/// f_Nε and f̄_N for every object of `catalog`: log-linear in the elastic modulus
/// between the softest (lower ends) and the stiffest object (upper ends).
pub fn object_bounds(catalog: &[ObjectSpec]) -> Vec<ObjectBounds> {
    let logs: Vec<f64> = catalog.iter().map(|o| o.elastic_modulus_pa.ln()).collect();
    let lo = logs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lerp = |(a, b): (f64, f64), s: f64| a + (b - a) * s;
    catalog
        .iter()
        .zip(&logs)
        .map(|(o, &l)| {
            let s = if hi > lo { (l - lo) / (hi - lo) } else { 0.5 };
            ObjectBounds {
                object: o.name.clone(),
                modulus_pa: o.elastic_modulus_pa,
                contact_force_n: lerp(CONTACT_FORCE_RANGE_N, s),
                normal_bound_n: lerp(NORMAL_BOUND_RANGE_N, s),
            }
        })
        .collect()
}

/// `source` with the object's f_Nε and f̄_N written into its `kaboli_regulation`
/// target; other targets (the built-in grasp) are returned unchanged.
pub fn with_object_bounds(source: &PipelineSource, b: &ObjectBounds) -> Result<PipelineSource> {
    let mut table: toml::Table = source
        .text
        .parse()
        .with_context(|| format!("cannot parse {}", source.origin))?;
    let Some(target) = table.get_mut("target").and_then(toml::Value::as_table_mut) else {
        bail!("{} has no [target] table", source.origin);
    };
    if target.get("type").and_then(toml::Value::as_str) != Some("kaboli_regulation") {
        return Ok(source.clone());
    }
    target.insert("contact_force_n".into(), b.contact_force_n.into());
    target.insert("normal_bound_n".into(), b.normal_bound_n.into());
    Ok(PipelineSource {
        origin: format!(
            "{} (f_Nε {:.2} N, f̄_N {:.2} N for {})",
            source.origin, b.contact_force_n, b.normal_bound_n, b.object
        ),
        text: toml::to_string(&table).context("cannot encode the pipeline")?,
        base_dir: source.base_dir.clone(),
    })
}

/// One trial, reduced to the paper's measures.
#[derive(Debug, Clone, Serialize)]
pub struct TrialMetrics {
    /// Index into [`STRATEGIES`] (or [`HEAVY_STRATEGIES`] for the heavy runs).
    pub strategy: usize,
    /// Index into [`DISTURBANCES`].
    pub disturbance: usize,
    /// Object name.
    pub object: String,
    /// Lifted, not broken, not dropped.
    pub held: bool,
    /// Slid out of the grasp.
    pub dropped: bool,
    /// Pressed above its break force.
    pub broken: bool,
    /// Rising edges of the pipeline's slip flag (any finger) after the lift began.
    pub detected_slips: u32,
    /// Rising edges of true gross slip (relative speed > 1 mm/s) after the lift began.
    pub true_slips: u32,
    /// Gross-slip distance over the trial, mm.
    pub slip_distance_mm: f64,
    /// Width minus the smallest pad separation, mm (Fig 7-A).
    pub max_deformation_mm: f64,
    /// The same in % of the width (Fig 7-B).
    pub max_deformation_pct: f64,
    /// Permanent (plastic) indentation left, mm.
    pub permanent_mm: f64,
    /// Largest true finger force, N.
    pub max_force_n: f64,
    /// Mass at the end, kg.
    pub final_mass_kg: f64,
}

fn rising_edges(flags: impl Iterator<Item = bool>) -> u32 {
    let mut last = false;
    let mut n = 0;
    for f in flags {
        n += u32::from(f && !last);
        last = f;
    }
    n
}

/// The paper's measures of one trial.
pub fn trial_metrics(
    strategy: usize,
    disturbance: usize,
    width_m: f64,
    outcome: &TrialOutcome,
    trace: &[TraceRow],
    lift_start_s: f64,
) -> TrialMetrics {
    let after_lift = || trace.iter().filter(move |r| r.t_s >= lift_start_s);
    // Only while the pads touch the object: after a drop the fingers close on nothing.
    let deformation_m = trace
        .iter()
        .filter(|r| r.true_force_n > 0.0)
        .map(|r| width_m - r.pad_separation_m)
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max);
    TrialMetrics {
        strategy,
        disturbance,
        object: outcome.object.clone(),
        held: outcome.success,
        dropped: outcome.dropped,
        broken: outcome.broken,
        detected_slips: rising_edges(after_lift().map(|r| r.any_slip)),
        true_slips: rising_edges(
            after_lift().map(|r| r.slip_velocity_m_per_s.abs() > GROSS_SLIP_M_PER_S),
        ),
        slip_distance_mm: 1e3 * outcome.slip_distance_m,
        max_deformation_mm: 1e3 * deformation_m,
        max_deformation_pct: 100.0 * deformation_m / width_m,
        permanent_mm: 1e3 * outcome.permanent_indentation_m,
        max_force_n: outcome.max_grip_force_n,
        final_mass_kg: outcome.final_mass_kg,
    }
}

/// One strategy on one object under one disturbance.
#[derive(Debug, Clone, Serialize)]
pub struct CellStats {
    /// Trials run.
    pub trials: usize,
    /// Trials that held the object.
    pub held: usize,
    /// Trials that dropped it.
    pub dropped: usize,
    /// Trials that broke it.
    pub broken: usize,
    /// Mean detected slip events per trial.
    pub detected_slips: f64,
    /// Mean true slip events per trial.
    pub true_slips: f64,
    /// Mean of the trials' maximum deformation, mm.
    pub max_deformation_mm: f64,
    /// Mean of the trials' maximum deformation, % of the width.
    pub max_deformation_pct: f64,
    /// Mean permanent indentation, mm.
    pub permanent_mm: f64,
}

fn cell_stats(trials: &[&TrialMetrics]) -> CellStats {
    let n = trials.len().max(1) as f64;
    let mean = |f: fn(&TrialMetrics) -> f64| trials.iter().map(|t| f(t)).sum::<f64>() / n;
    CellStats {
        trials: trials.len(),
        held: trials.iter().filter(|t| t.held).count(),
        dropped: trials.iter().filter(|t| t.dropped).count(),
        broken: trials.iter().filter(|t| t.broken).count(),
        detected_slips: mean(|t| f64::from(t.detected_slips)),
        true_slips: mean(|t| f64::from(t.true_slips)),
        max_deformation_mm: mean(|t| t.max_deformation_mm),
        max_deformation_pct: mean(|t| t.max_deformation_pct),
        permanent_mm: mean(|t| t.permanent_mm),
    }
}

/// One object's row: its thresholds and every strategy × disturbance.
#[derive(Debug, Clone, Serialize)]
pub struct ObjectRow {
    /// The thresholds used.
    pub bounds: ObjectBounds,
    /// Width, mm.
    pub width_mm: f64,
    /// Normal force finger A needs to hold the final weight upright by static
    /// friction, m g / (2 μ) (finger A carries half of the grip), per disturbance, N.
    pub finger_a_need_n: [f64; 2],
    /// `cells[disturbance][strategy]`.
    pub cells: [[CellStats; 3]; 2],
}

/// One strategy under one disturbance, over all objects.
#[derive(Debug, Clone, Serialize)]
pub struct StrategySummary {
    /// Strategy label.
    pub strategy: &'static str,
    /// Disturbance label.
    pub disturbance: &'static str,
    /// Trials that held the object, of `trials`.
    pub held: usize,
    /// Trials run.
    pub trials: usize,
    /// Objects held in every trial.
    pub objects_always_held: usize,
    /// Trials that dropped the object.
    pub dropped: usize,
    /// Trials that broke it.
    pub broken: usize,
    /// Mean detected slip events per trial.
    pub detected_slips: f64,
    /// Mean true slip events per trial.
    pub true_slips: f64,
    /// Mean maximum deformation, % of the width.
    pub max_deformation_pct: f64,
    /// Mean permanent indentation, mm.
    pub permanent_mm: f64,
}

/// One heavy-jar run (Fig 6).
#[derive(Debug, Clone, Serialize)]
pub struct HeavyRun {
    /// Strategy label.
    pub strategy: &'static str,
    /// The trial's measures.
    pub metrics: TrialMetrics,
    /// Final grasp rotation θ, rad.
    pub final_rotation_rad: f64,
    /// Final mass, kg.
    pub final_mass_kg: f64,
    /// Mean |f_N2 + f_N3 − f_N1| over the final second, N (eq 3's left side).
    pub normal_imbalance_n: f64,
    /// |W| sin θ at the end, N (eq 3's right side, true mass).
    pub weight_normal_share_n: f64,
}

/// The experiment's result.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Per object.
    pub rows: Vec<ObjectRow>,
    /// Per strategy and disturbance.
    pub summary: Vec<StrategySummary>,
    /// Fig 6's runs.
    pub heavy: Vec<HeavyRun>,
    /// Trials run.
    pub trials_run: usize,
    /// Wall time of all trials, s.
    pub wall_s: f64,
    /// Files written.
    pub files: Vec<PathBuf>,
}

fn load_preset(name: &str) -> Result<Arc<PipelineSource>> {
    let path = crate::pipelines_dir().join(format!("{name}.toml"));
    PipelineSource::load(&path)
        .map(Arc::new)
        .with_context(|| format!("cannot load the preset {}", path.display()))
}

fn lift_start_s(scenario: &Scenario, name: &str) -> Result<f64> {
    Ok(scenario
        .start_of_last(PhaseKind::Lift)
        .with_context(|| format!("scenario `{name}` has no lift phase"))?
        .as_secs_f64())
}

/// Eq 3's two sides over the final second of a heavy-jar trace.
fn equilibrium(trace: &[TraceRow]) -> (f64, f64, f64, f64) {
    let Some(last) = trace.last() else {
        return (f64::NAN, f64::NAN, f64::NAN, f64::NAN);
    };
    let tail: Vec<f64> = trace
        .iter()
        .filter(|r| r.t_s >= last.t_s - 1.0)
        .map(|r| (r.finger_normal_n[1] + r.finger_normal_n[2] - r.finger_normal_n[0]).abs())
        .filter(|v| v.is_finite())
        .collect();
    let share = last.mass_kg * gentlegrip_sim::GRAVITY_M_PER_S2 * last.rotation_rad.sin().abs();
    (last.rotation_rad, last.mass_kg, mean_sd(&tail).0, share)
}

/// Run the experiment.
pub fn run(opts: &Options) -> Result<Report> {
    let catalog = Catalog::builtin("deformable-com")?;
    let bounds = object_bounds(&catalog.objects);
    let objects = opts.objects_of(&catalog)?;
    let bounds_of = |name: &str| {
        bounds
            .iter()
            .find(|b| b.object == name)
            .context("object not in the catalog")
    };
    let presets = STRATEGIES
        .iter()
        .map(|(_, p)| load_preset(p))
        .collect::<Result<Vec<_>>>()?;
    let scenarios = DISTURBANCES
        .iter()
        .map(|(_, s)| Scenario::builtin(s).map(Arc::new))
        .collect::<Result<Vec<_>, _>>()?;
    let lift_starts = DISTURBANCES
        .iter()
        .zip(&scenarios)
        .map(|((_, name), s)| lift_start_s(s, name))
        .collect::<Result<Vec<_>>>()?;

    // (strategy, disturbance) of every spec, in order.
    let mut specs = Vec::new();
    let mut keys = Vec::new();
    for (d, scenario) in scenarios.iter().enumerate() {
        for (k, preset) in presets.iter().enumerate() {
            for o in &objects {
                let source = Arc::new(with_object_bounds(preset, bounds_of(&o.name)?)?);
                for t in 0..opts.trials {
                    specs.push(TrialSpec {
                        pipeline: Arc::clone(&source),
                        object: o.clone(),
                        scenario: Arc::clone(scenario),
                        seed: trial_seed(opts.seed, t),
                    });
                    keys.push((k, d, o.width_m));
                }
            }
        }
    }
    let heavy_object = catalog.get(FIG6.0)?.clone();
    let heavy_scenario = Arc::new(Scenario::builtin(FIG6.1)?);
    let heavy_lift_s = lift_start_s(&heavy_scenario, FIG6.1)?;
    let main_count = specs.len();
    for (k, (_, preset)) in HEAVY_STRATEGIES.iter().enumerate() {
        let source = Arc::new(with_object_bounds(
            &*load_preset(preset)?,
            bounds_of(FIG6.0)?,
        )?);
        specs.push(TrialSpec {
            pipeline: source,
            object: heavy_object.clone(),
            scenario: Arc::clone(&heavy_scenario),
            seed: trial_seed(opts.seed, 0),
        });
        keys.push((k, 0, heavy_object.width_m));
    }
    let fig5_seed = trial_seed(opts.seed, 0);

    // Trials reduce to their measures on the worker; Fig 5's and Fig 6's traces are kept.
    let (results, wall_s) =
        crate::commands::batch::run_trials_timed(&specs, opts.progress, |outcome, trace| {
            (outcome, trace)
        })?;

    let mut metrics = Vec::with_capacity(main_count);
    let mut fig5: Option<Vec<TraceRow>> = None;
    let mut heavy = Vec::new();
    let mut heavy_traces = Vec::new();
    // Results come back in the order of the specs.
    for (i, (outcome, trace)) in results.into_iter().enumerate() {
        let (k, d, width_m) = keys[i];
        if i >= main_count {
            let m = trial_metrics(k, 0, width_m, &outcome, &trace, heavy_lift_s);
            let (theta, mass, imbalance, share) = equilibrium(&trace);
            heavy.push(HeavyRun {
                strategy: HEAVY_STRATEGIES[k].0,
                metrics: m,
                final_rotation_rad: theta,
                final_mass_kg: mass,
                normal_imbalance_n: imbalance,
                weight_normal_share_n: share,
            });
            heavy_traces.push((HEAVY_STRATEGIES[k].0, trace));
            continue;
        }
        let m = trial_metrics(k, d, width_m, &outcome, &trace, lift_starts[d]);
        if k == 2
            && DISTURBANCES[d].0 == "rotate"
            && outcome.object == FIG5_OBJECT
            && outcome.seed == fig5_seed
        {
            fig5 = Some(trace);
        }
        metrics.push(m);
    }

    let rows: Vec<ObjectRow> = objects
        .iter()
        .map(|o| -> Result<ObjectRow> {
            let cell = |d: usize, k: usize| {
                cell_stats(
                    &metrics
                        .iter()
                        .filter(|t| t.disturbance == d && t.strategy == k && t.object == o.name)
                        .collect::<Vec<_>>(),
                )
            };
            let need = |d: usize| {
                let mass = metrics
                    .iter()
                    .filter(|t| t.disturbance == d && t.object == o.name)
                    .map(|t| t.final_mass_kg)
                    .fold(o.mass_kg, f64::max);
                mass * gentlegrip_sim::GRAVITY_M_PER_S2 / (2.0 * o.friction_static)
            };
            Ok(ObjectRow {
                bounds: bounds_of(&o.name)?.clone(),
                width_mm: 1e3 * o.width_m,
                finger_a_need_n: [need(0), need(1)],
                cells: [
                    [cell(0, 0), cell(0, 1), cell(0, 2)],
                    [cell(1, 0), cell(1, 1), cell(1, 2)],
                ],
            })
        })
        .collect::<Result<_>>()?;

    let mut summary = Vec::new();
    for (d, (disturbance, _)) in DISTURBANCES.iter().enumerate() {
        for (k, (strategy, _)) in STRATEGIES.iter().enumerate() {
            let all: Vec<&TrialMetrics> = metrics
                .iter()
                .filter(|t| t.disturbance == d && t.strategy == k)
                .collect();
            let s = cell_stats(&all);
            summary.push(StrategySummary {
                strategy,
                disturbance,
                held: s.held,
                trials: s.trials,
                objects_always_held: rows
                    .iter()
                    .filter(|r| r.cells[d][k].held == r.cells[d][k].trials)
                    .count(),
                dropped: s.dropped,
                broken: s.broken,
                detected_slips: s.detected_slips,
                true_slips: s.true_slips,
                max_deformation_pct: s.max_deformation_pct,
                permanent_mm: s.permanent_mm,
            });
        }
    }

    let mut report = Report {
        rows,
        summary,
        heavy,
        trials_run: metrics.len() + heavy_traces.len(),
        wall_s,
        files: Vec::new(),
    };
    if let Some(dir) = &opts.out {
        report.files = write_files(dir, &report, &metrics, fig5.as_deref(), &heavy_traces)?;
    }
    Ok(report)
}

fn write_files(
    dir: &Path,
    report: &Report,
    metrics: &[TrialMetrics],
    fig5: Option<&[TraceRow]>,
    heavy: &[(&str, Vec<TraceRow>)],
) -> Result<Vec<PathBuf>> {
    let mut out = super::OutDir::create(dir)?;
    let mut csv = CsvTable::new(
        "object,contact_force_n,normal_bound_n,disturbance,strategy,trials,held,dropped,broken,detected_slips,true_slips,max_deformation_mm,max_deformation_pct,permanent_mm",
    )?;
    for r in &report.rows {
        for (d, per) in r.cells.iter().enumerate() {
            for (k, c) in per.iter().enumerate() {
                csv.row(&[
                    &r.bounds.object,
                    &r.bounds.contact_force_n,
                    &r.bounds.normal_bound_n,
                    &DISTURBANCES[d].0,
                    &STRATEGIES[k].0,
                    &c.trials,
                    &c.held,
                    &c.dropped,
                    &c.broken,
                    &c.detected_slips,
                    &c.true_slips,
                    &c.max_deformation_mm,
                    &c.max_deformation_pct,
                    &c.permanent_mm,
                ])?;
            }
        }
    }
    out.write("objects.csv", csv.finish()?)?;
    let mut trials = CsvTable::new(
        "disturbance,strategy,object,held,dropped,broken,detected_slips,true_slips,slip_distance_mm,max_deformation_mm,max_deformation_pct,permanent_mm,max_force_n",
    )?;
    for t in metrics {
        trials.row(&[
            &DISTURBANCES[t.disturbance].0,
            &STRATEGIES[t.strategy].0,
            &t.object,
            &t.held,
            &t.dropped,
            &t.broken,
            &t.detected_slips,
            &t.true_slips,
            &t.slip_distance_mm,
            &t.max_deformation_mm,
            &t.max_deformation_pct,
            &t.permanent_mm,
            &t.max_force_n,
        ])?;
    }
    out.write("trials.csv", trials.finish()?)?;
    out.write(
        "report.json",
        serde_json::to_string_pretty(report).context("cannot encode the report")?,
    )?;
    if let Some(trace) = fig5 {
        out.write(
            &format!("fig5-{FIG5_OBJECT}.svg"),
            force_figure(
                &format!("paper 001 Fig 5 reproduction: Algorithm 1 rotating {FIG5_OBJECT}"),
                "finger A",
                0,
                trace,
            ),
        )?;
    }
    for (label, trace) in heavy {
        let slug = label.to_lowercase().replace(' ', "");
        out.write(
            &format!("fig6-{}-{slug}.svg", FIG6.0),
            force_figure(
                &format!(
                    "paper 001 Fig 6 reproduction: {label} on {} while rice is poured in",
                    FIG6.0
                ),
                "finger B",
                1,
                trace,
            ),
        )?;
    }
    for (name, unit, pick) in [
        (
            "fig7a-deformation-mm.svg",
            "max deformation [mm]",
            (|c: &CellStats| c.max_deformation_mm) as fn(&CellStats) -> f64,
        ),
        (
            "fig7b-deformation-pct.svg",
            "max deformation [% of width]",
            |c: &CellStats| c.max_deformation_pct,
        ),
    ] {
        out.write(name, deformation_figure(report, unit, pick))?;
    }
    Ok(out.into_files())
}

/// One finger's normal and tangential force, and the grasp rotation and mass, over a trial.
pub fn force_figure(title: &str, finger_name: &str, finger: usize, trace: &[TraceRow]) -> String {
    use crate::plot::{Panel, Series, svg};
    let pts = |f: &dyn Fn(&TraceRow) -> f64| -> Vec<(f64, f64)> {
        trace.iter().map(|r| (r.t_s, f(r))).collect()
    };
    let force_title = format!("{finger_name}: sensor-frame forces (15 Hz low-pass)");
    let panels = [
        Panel {
            title: &force_title,
            y_label: "force [N]",
            series: vec![
                Series {
                    name: "|f_N| (normal)",
                    color: "#1f77b4",
                    points: pts(&|r| r.finger_normal_n[finger]),
                },
                Series {
                    name: "|f_T| (tangential)",
                    color: "#ff7f0e",
                    points: pts(&|r| r.finger_tangential_n[finger]),
                },
                Series {
                    name: "slip flag (any finger)",
                    color: "#d62728",
                    points: pts(&|r| if r.any_slip { 0.5 } else { 0.0 }),
                },
            ],
        },
        Panel {
            title: "grasp rotation θ and object mass",
            y_label: "θ [rad], mass [kg]",
            series: vec![
                Series {
                    name: "θ (arm + wrist)",
                    color: "#2ca02c",
                    points: pts(&|r| r.rotation_rad),
                },
                Series {
                    name: "mass",
                    color: "#9467bd",
                    points: pts(&|r| r.mass_kg),
                },
            ],
        },
    ];
    svg(title, "time [s]", &panels)
}

/// Fig 7: mean maximum deformation per object, every strategy, both disturbances.
fn deformation_figure(report: &Report, unit: &str, pick: fn(&CellStats) -> f64) -> String {
    use crate::plot::{BarGroup, bars};
    // Dark for pouring, light for rotation; red built-in, grey minimum force, blue Algorithm 1.
    const COLORS: [&str; 6] = [
        "#d62728", "#7f7f7f", "#1f77b4", "#ff9896", "#c7c7c7", "#aec7e8",
    ];
    let names: Vec<String> = DISTURBANCES
        .iter()
        .flat_map(|(d, _)| STRATEGIES.iter().map(move |(s, _)| format!("{s}, {d}")))
        .collect();
    let series: Vec<(&str, &str)> = names
        .iter()
        .enumerate()
        .map(|(j, n)| (n.as_str(), COLORS[j % COLORS.len()]))
        .collect();
    let groups: Vec<BarGroup<'_>> = report
        .rows
        .iter()
        .map(|r| BarGroup {
            label: &r.bounds.object,
            values: r.cells.iter().flatten().map(pick).collect(),
        })
        .collect();
    bars(
        "paper 001 Fig 7 reproduction: maximum deformation from the finger positions",
        unit,
        &series,
        &groups,
    )
}

fn summary_of<'a>(report: &'a Report, strategy: &str, d: &str) -> Option<&'a StrategySummary> {
    report
        .summary
        .iter()
        .find(|s| s.strategy == strategy && s.disturbance == d)
}

/// The report as text: per-object tables, the summary, Fig 6 and the paper's findings beside ours.
pub fn text(report: &Report) -> String {
    let mut s = String::new();
    for (d, (disturbance, scenario)) in DISTURBANCES.iter().enumerate() {
        let _ = writeln!(
            s,
            "{disturbance} ({scenario}): held/trials, drops, slip events detected/true, max deformation mm (% of width)"
        );
        let _ = writeln!(
            s,
            "(f_Nε, f̄_N: the thresholds by stiffness; need: finger A's normal force to hold the final weight upright, m g / 2μ, N)"
        );
        let _ = write!(
            s,
            "{:<20} {:>5} {:>5} {:>5}",
            "object", "f_Nε", "f̄_N", "need"
        );
        for (name, _) in STRATEGIES {
            let _ = write!(s, " | {name:<32}");
        }
        let _ = writeln!(s);
        for r in &report.rows {
            let _ = write!(
                s,
                "{:<20} {:>5.2} {:>5.2} {:>5.2}",
                r.bounds.object,
                r.bounds.contact_force_n,
                r.bounds.normal_bound_n,
                r.finger_a_need_n[d]
            );
            for c in &r.cells[d] {
                let _ = write!(
                    s,
                    " | {:>2}/{:<2} d{:<2} {:>4.1}/{:<4.1} {:>5.1} ({:>4.1}%)",
                    c.held,
                    c.trials,
                    c.dropped,
                    c.detected_slips,
                    c.true_slips,
                    c.max_deformation_mm,
                    c.max_deformation_pct
                );
            }
            let _ = writeln!(s);
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(
        s,
        "{:<14} {:<7} {:>9} {:>13} {:>7} {:>7} {:>15} {:>11} {:>10}",
        "strategy",
        "dist.",
        "held",
        "always held",
        "drops",
        "broken",
        "slips det/true",
        "max def %",
        "dent mm"
    );
    for m in &report.summary {
        let _ = writeln!(
            s,
            "{:<14} {:<7} {:>5}/{:<3} {:>10}/{:<2} {:>7} {:>7} {:>7.1}/{:<7.1} {:>10.1} {:>10.2}",
            m.strategy,
            m.disturbance,
            m.held,
            m.trials,
            m.objects_always_held,
            report.rows.len(),
            m.dropped,
            m.broken,
            m.detected_slips,
            m.true_slips,
            m.max_deformation_pct,
            m.permanent_mm
        );
    }
    let _ = writeln!(
        s,
        "\nFig 6: {} under continuous pouring ({})",
        FIG6.0, FIG6.1
    );
    for h in &report.heavy {
        let _ = writeln!(
            s,
            "  {:<12} {} (dropped {}), final θ {:.2} rad, final mass {:.2} kg, max deformation {:.1} mm; eq 3: |f_N2 + f_N3 − f_N1| = {:.2} N vs |W| sin θ = {:.2} N",
            h.strategy,
            if h.metrics.held { "held" } else { "lost" },
            h.metrics.dropped,
            h.final_rotation_rad,
            h.final_mass_kg,
            h.metrics.max_deformation_mm,
            h.normal_imbalance_n,
            h.weight_normal_share_n
        );
    }
    for (d, (disturbance, _)) in DISTURBANCES.iter().enumerate() {
        let over: Vec<&str> = report
            .rows
            .iter()
            .filter(|r| r.finger_a_need_n[d] > r.bounds.normal_bound_n)
            .map(|r| r.bounds.object.as_str())
            .collect();
        let _ = writeln!(
            s,
            "{disturbance}: {} object(s) need more than f̄_N on finger A ({}); rule 2 opens before the cone rule can close far enough",
            over.len(),
            over.join(", ")
        );
    }
    let line = |strategy: &str, d: &str| {
        summary_of(report, strategy, d).map_or("–".to_string(), |m| {
            format!(
                "{d}: held {}/{}, {} dropped, max deformation {:.1} %",
                m.held, m.trials, m.dropped, m.max_deformation_pct
            )
        })
    };
    let _ = writeln!(
        s,
        "\npaper 001 finding                                   | this run"
    );
    for (strategy, finding) in [
        (
            "built-in",
            "built-in grasp holds everything, deforms it heavily",
        ),
        (
            "minimum force",
            "minimum force: small deformation, objects slide out",
        ),
        (
            "Algorithm 1",
            "Algorithm 1 holds with small deformation          ",
        ),
    ] {
        let _ = writeln!(
            s,
            "{finding} | {}; {}",
            line(strategy, "pour"),
            line(strategy, "rotate")
        );
    }
    let heavy = |label: &str| {
        report
            .heavy
            .iter()
            .find(|h| h.strategy == label)
            .map_or("–".to_string(), |h| {
                format!(
                    "{label} {} at θ {:.2} rad",
                    if h.metrics.held { "held" } else { "lost" },
                    h.final_rotation_rad
                )
            })
    };
    let _ = writeln!(
        s,
        "Algorithm 2 holds the heavy jar by rotating         | {}; {}",
        heavy("Algorithm 2"),
        heavy("Algorithm 1")
    );
    let _ = writeln!(
        s,
        "{} trials in {:.2} s wall",
        report.trials_run, report.wall_s
    );
    for f in &report.files {
        let _ = writeln!(s, "wrote {}", f.display());
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_span_the_papers_ranges_by_stiffness() {
        let catalog = Catalog::builtin("deformable-com").unwrap();
        let b = object_bounds(&catalog.objects);
        let by = |name: &str| b.iter().find(|x| x.object == name).unwrap();
        let soft = catalog
            .objects
            .iter()
            .min_by(|a, b| a.elastic_modulus_pa.total_cmp(&b.elastic_modulus_pa))
            .unwrap();
        let stiff = catalog
            .objects
            .iter()
            .max_by(|a, b| a.elastic_modulus_pa.total_cmp(&b.elastic_modulus_pa))
            .unwrap();
        assert_eq!(by(&soft.name).normal_bound_n, 2.0);
        assert_eq!(by(&soft.name).contact_force_n, 0.2);
        assert!((by(&stiff.name).normal_bound_n - 5.0).abs() < 1e-12);
        assert!((by(&stiff.name).contact_force_n - 0.5).abs() < 1e-12);
        // Stiffer never gets a lower bound.
        for x in &b {
            for y in &b {
                if x.modulus_pa < y.modulus_pa {
                    assert!(x.normal_bound_n < y.normal_bound_n);
                }
            }
        }
    }

    #[test]
    fn slip_events_count_rising_edges() {
        let flags = [false, true, true, false, true, false, false, true];
        assert_eq!(rising_edges(flags.into_iter()), 3);
        assert_eq!(rising_edges([true, true].into_iter()), 1);
        assert_eq!(rising_edges(std::iter::empty()), 0);
    }

    #[test]
    fn deformation_is_width_minus_the_smallest_pad_separation() {
        let row = |t: f64, sep_mm: f64, slipping: bool| TraceRow {
            t_s: t,
            pad_separation_m: sep_mm * 1e-3,
            slip_velocity_m_per_s: if slipping { -0.01 } else { 0.0 },
            true_force_n: 1.0,
            ..TraceRow::default()
        };
        // After a drop the fingers close on nothing: not a deformation.
        let dropped = TraceRow {
            true_force_n: 0.0,
            ..row(5.0, 10.0, false)
        };
        let trace = [
            row(0.0, 150.0, false),
            row(1.0, 62.0, false),
            row(2.0, 60.0, true),
            row(3.0, 61.0, false),
            row(4.0, 64.0, true),
            dropped,
        ];
        let outcome = TrialOutcome {
            object: "x".into(),
            success: true,
            ..TrialOutcome::default()
        };
        let m = trial_metrics(2, 1, 0.065, &outcome, &trace, 1.5);
        assert!(
            (m.max_deformation_mm - 5.0).abs() < 1e-9,
            "{}",
            m.max_deformation_mm
        );
        assert!((m.max_deformation_pct - 100.0 * 5.0 / 65.0).abs() < 1e-9);
        assert_eq!(m.true_slips, 2);
    }
}
