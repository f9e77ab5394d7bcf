//! Experiment `multi-finger`: paper 004 §4.3 — 8 objects × 10 trials,
//! each grasped by the thumb, first and middle finger of the simulated torque hand,
//! lifted, and disturbed by pushes and shakes; success = held (lifted, not dropped,
//! not broken). The paper: 95 % (76 of 80; three failures on the metal mug, one on
//! the chips can).
//!
//! Our disturbances jitter the `multi-finger-disturbance` scenario per trial (the
//! paper's user pushed and shook by hand): each push's force is scaled by U(0.5,
//! 1.5) and its sign drawn at random, and the shake speed is U(30, 70) mm/s. Two
//! pipelines run on the same trials: the paper's framework (`biotac-lstm-pid`:
//! material and slip detection update f_d) and the GMM + PID loop with a fixed
//! f_0 (`biotac-gmm-pid`), so the detection's contribution is measured.

use crate::error::Result;
use crate::experiment::ProgressFn;
use crate::outputs::OutDir;
use crate::sim_options::sim_specs;
use gentlegrip_core::registry::ParamSpec;
use gentlegrip_sim::batch::{TrialSpec, trial_seed};
use gentlegrip_sim::{Catalog, PhaseKind, Scenario, SlipScore, TraceRow};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub use crate::sim_options::SimOptions as Options;

/// Trials per object by default (the paper's 10).
pub const DEFAULT_TRIALS: u64 = 10;

/// The output folder by default.
pub const DEFAULT_OUT: &str = "results/multi-finger";

/// The options, as data.
pub static OPTIONS: [ParamSpec; 7] = sim_specs(
    DEFAULT_TRIALS,
    "Trials per object (the paper: 10); at most 10,000.",
    "Only these objects (comma-separated names of the `biotac-materials` catalog); the paper's eight by default.",
    DEFAULT_OUT,
    "Folder for report.json and the force plots.",
);

/// The options at their defaults.
pub fn default_options() -> Options {
    Options::with_defaults(DEFAULT_TRIALS, DEFAULT_OUT)
}

crate::experiment::experiment! {
    /// The experiment, for [`crate::all`].
    MultiFinger {
        name: "multi-finger",
        description: "Paper 004 §4.3: 8 objects × 10 trials pushed and shaken in the 3-finger torque hand",
        options: OPTIONS,
        typed: Options,
        run: run,
        report: Report,
        text: text,
        files: |r| r.files.clone(),
    }
}

/// The eight objects: two per material of catalog `biotac-materials`.
pub const OBJECTS: [&str; 8] = [
    "paper-cup",
    "cardboard-box",
    "sponge",
    "foam-block",
    "plastic-bottle",
    "plastic-box",
    "soda-can",
    "metal-tin",
];

/// The pipelines: (label, preset).
pub const PIPELINES: [(&str, &str); 2] = [
    ("LSTM detection + GMM + PID (paper 004)", "biotac-lstm-pid"),
    ("GMM + PID, fixed f_0 (no detection)", "biotac-gmm-pid"),
];

/// The paper's success: 76 of 80.
pub const PAPER_SUCCESS: (usize, usize) = (76, 80);

/// A trial's disturbance: the base scenario with jittered pushes and shake.
pub fn jittered(base: &Scenario, seed: u64) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut s = base.clone();
    let shake: f64 = rng.random_range(0.03..0.07);
    for p in &mut s.phases {
        if p.kind == PhaseKind::Push {
            let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            p.push_force_n = sign * p.push_force_n.abs() * rng.random_range(0.5..1.5);
        } else if p.kind == PhaseKind::Hold && p.lift_speed_m_per_s != 0.0 {
            p.lift_speed_m_per_s = p.lift_speed_m_per_s.signum() * shake;
        }
    }
    s
}

/// One object under one pipeline.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// Object.
    pub object: String,
    /// Its material.
    pub material: String,
    /// Trials held, per pipeline.
    pub held: [usize; 2],
    /// Trials dropped, per pipeline.
    pub dropped: [usize; 2],
    /// Trials run.
    pub trials: usize,
}

/// The experiment's result.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Per object.
    pub rows: Vec<Row>,
    /// Trials held per pipeline, of `trials`.
    pub held: [usize; 2],
    /// Trials per pipeline.
    pub trials: usize,
    /// Each pipeline's slip detector against the true stick→slip transitions.
    pub slip_scores: [SlipScore; 2],
    /// Each pipeline's mean first-contact peak and settled thumb force (1.5 s
    /// after first contact), N.
    pub first_contact_n: [(f64, f64); 2],
    /// Wall time, s.
    pub wall_s: f64,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// Run the experiment, reporting finished trials to `progress`.
pub fn run(opts: &Options, progress: &ProgressFn<'_>) -> Result<Report> {
    opts.check(&OPTIONS)?;
    let catalog = Catalog::builtin("biotac-materials")?;
    let names: Vec<String> = if opts.objects.is_empty() {
        OBJECTS.iter().map(|s| s.to_string()).collect()
    } else {
        opts.objects.clone()
    };
    let selection = Options {
        objects: names,
        ..opts.clone()
    };
    let objects = selection.objects_of(&catalog)?;
    let base = Scenario::builtin("multi-finger-disturbance")?;
    let sources = PIPELINES
        .iter()
        .map(|(_, p)| opts.pipeline(p))
        .collect::<Result<Vec<_>>>()?;
    let mut specs = Vec::new();
    for source in &sources {
        for o in &objects {
            for t in 0..opts.trials {
                let seed = trial_seed(opts.seed, t);
                specs.push(TrialSpec {
                    pipeline: Arc::clone(source),
                    object: o.clone(),
                    scenario: Arc::new(jittered(&base, seed ^ 0xD15)),
                    seed,
                });
            }
        }
    }
    let plot_seed = trial_seed(opts.seed, 0);
    let (results, wall_s) = crate::trials::run_trials_timed(&specs, progress, |outcome, trace| {
        let keep = outcome.seed == plot_seed && outcome.pipeline == PIPELINES[0].1;
        (outcome, keep.then_some(trace))
    })?;
    let mut rows: Vec<Row> = objects
        .iter()
        .map(|o| Row {
            object: o.name.clone(),
            material: o.class.clone(),
            held: [0; 2],
            dropped: [0; 2],
            trials: opts.trials as usize,
        })
        .collect();
    let mut traces: Vec<(String, Vec<TraceRow>)> = Vec::new();
    let mut slip_scores = [SlipScore::default(); 2];
    let mut peaks: [Vec<(f64, f64)>; 2] = [Vec::new(), Vec::new()];
    for (outcome, trace) in results {
        let k = PIPELINES
            .iter()
            .position(|(_, p)| *p == outcome.pipeline)
            .unwrap_or(0);
        slip_scores[k].add(&outcome.slip_score);
        peaks[k].push((
            outcome.first_contact_peak_n,
            outcome.first_contact_settled_n,
        ));
        if let Some(row) = rows.iter_mut().find(|r| r.object == outcome.object) {
            row.held[k] += usize::from(outcome.success);
            row.dropped[k] += usize::from(outcome.dropped);
        }
        if let Some(t) = trace {
            traces.push((outcome.object.clone(), t));
        }
    }
    let held = [0, 1].map(|k| rows.iter().map(|r| r.held[k]).sum());
    let mut report = Report {
        trials: rows.iter().map(|r| r.trials).sum(),
        rows,
        held,
        slip_scores,
        first_contact_n: peaks.map(|p| {
            (
                gentlegrip_sim::batch::finite_mean(p.iter().map(|x| x.0)),
                gentlegrip_sim::batch::finite_mean(p.iter().map(|x| x.1)),
            )
        }),
        wall_s,
        files: Vec::new(),
    };
    if let Some(dir) = &opts.out {
        report.files = write_files(dir, &report, &traces)?;
    }
    Ok(report)
}

fn write_files(
    dir: &Path,
    report: &Report,
    traces: &[(String, Vec<TraceRow>)],
) -> Result<Vec<PathBuf>> {
    use crate::plot::{Panel, Series, lines};
    let mut out = OutDir::create(dir)?;
    out.write_json("report.json", report)?;
    for (object, trace) in traces {
        let pts = |f: &dyn Fn(&TraceRow) -> f64| -> Vec<(f64, f64)> {
            trace.iter().map(|r| (r.t_s, f(r))).collect()
        };
        let panels = [
            Panel {
                title: "thumb: desired force f_d and GMM estimate f (eq 7)",
                y_label: "force [N]",
                series: vec![
                    Series {
                        name: "f_d (eqs 8-9)",
                        color: "#2ca02c",
                        points: pts(&|r| r.target_force_n),
                    },
                    Series {
                        name: "f thumb",
                        color: "#1f77b4",
                        points: pts(&|r| r.finger_normal_n[0]),
                    },
                    Series {
                        name: "f first finger",
                        color: "#ff7f0e",
                        points: pts(&|r| r.finger_normal_n[1]),
                    },
                    Series {
                        name: "slip detected",
                        color: "#d62728",
                        points: pts(&|r| if r.any_slip { 0.5 } else { 0.0 }),
                    },
                ],
            },
            Panel {
                title: "object and arm height",
                y_label: "height [mm]",
                series: vec![
                    Series {
                        name: "object",
                        color: "#9467bd",
                        points: pts(&|r| 1e3 * r.object_height_m),
                    },
                    Series {
                        name: "arm",
                        color: "#7f7f7f",
                        points: pts(&|r| 1e3 * r.arm_height_m),
                    },
                ],
            },
        ];
        out.write_figure(
            &format!("forces-{object}"),
            &lines(
                &format!("paper 004 §4.3: {object} pushed and shaken (biotac-lstm-pid, trial 0)"),
                "time [s]",
                &panels,
            ),
        )?;
    }
    Ok(out.into_files())
}

/// The report as text, the paper's success beside ours.
pub fn text(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<16} {:<9} {:>16} {:>16}",
        "object", "material", "LSTM+GMM+PID", "GMM+PID, f_0"
    );
    for row in &r.rows {
        let _ = writeln!(
            s,
            "{:<16} {:<9} {:>9}/{:<2} d{:<2} {:>9}/{:<2} d{:<2}",
            row.object,
            row.material,
            row.held[0],
            row.trials,
            row.dropped[0],
            row.held[1],
            row.trials,
            row.dropped[1]
        );
    }
    let pct = |k: usize| 100.0 * r.held[k] as f64 / r.trials.max(1) as f64;
    let _ = writeln!(
        s,
        "\nheld: {} {}/{} ({:.0} %); {} {}/{} ({:.0} %); paper 004: {}/{} (95 %)",
        PIPELINES[0].1,
        r.held[0],
        r.trials,
        pct(0),
        PIPELINES[1].1,
        r.held[1],
        r.trials,
        pct(1),
        PAPER_SUCCESS.0,
        PAPER_SUCCESS.1
    );
    let _ = writeln!(
        s,
        "slip detectors against the true stick→slip transitions (all trials):"
    );
    for (k, (_, name)) in PIPELINES.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {name}  {}",
            crate::text::slip_score(&r.slip_scores[k])
        );
    }
    let _ = writeln!(
        s,
        "first contact, true thumb force (mean over trials; the peak within {} s of touching):",
        gentlegrip_sim::FIRST_CONTACT_WINDOW.as_secs_f64()
    );
    for (k, (_, name)) in PIPELINES.iter().enumerate() {
        let (peak, settled) = r.first_contact_n[k];
        let _ = writeln!(s, "  {name}  {}", crate::text::first_contact(peak, settled));
    }
    let _ = writeln!(s, "{:.2} s wall", r.wall_s);
    for f in &r.files {
        let _ = writeln!(s, "wrote {}", f.display());
    }
    s
}
