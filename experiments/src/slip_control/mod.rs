//! Paper 002's gripper position control (§3) on the simulated rod
//! (`gentlegrip experiment slip-control`).
//!
//! Decided before the first run:
//! 1. **Data** (§3.1's three experiments) on the rod ([`rod::metal_rod`])
//!    with the `gelsight-slip-lqr` preset's sensor and estimators, the finger
//!    position scripted: (1) held at offsets of 0, −0.5, +0.5, −0.8, +1.0,
//!    −0.3, +0.3 mm from the squeeze for 1.5 s each, arm still; (2) changed by
//!    +0.2, −0.1, +0.3, −0.4, +0.1, −0.2, +0.25, −0.15 mm every 0.4 s (within
//!    ±1 mm), arm still; (3) as (2) while the arm rises at 10 mm/s. The state
//!    of eq 3.2 and u are recorded at every camera frame of finger 0.
//! 2. **SINDy** on the three runs as the authors fitted (STLSQ threshold 0.1,
//!    α 0.05, degree-2 library without cross products); coefficients beside
//!    eq 3.3; the LQR gain for Q = I, R = 0.01.
//! 3. **Tracking on the model**: eq 3.4 under feedback alone and under
//!    feedforward + feedback (the thesis's Figs 3.3 and 3.6), RMS error.
//! 4. **Tracking in the simulator**: `slip_lqr` with eq 3.4 and with the
//!    fitted model, each with and without feedforward, on the rod (close 3 s,
//!    lift 10 mm, hold); RMS of the severity estimate against the reference
//!    from the reference's start, the rod's true slip, whether it slid out.
//!
//! The friction between gel and rod is assumed (`friction`, default 0.7);
//! the note reports the sweep 0.4, 0.7, 1.0.

mod collect;
mod fit;
mod rod;
mod track;

pub use collect::{PositionScript, Sample, collect};
pub use fit::{Coefficient, beside_paper, fit};
pub use rod::{arm_rising, held_still, metal_rod, slip_control};
pub use track::{Series, SimEnd, in_the_simulator, on_the_model};

use crate::error::Result;
use crate::experiment::{Progress, ProgressFn};
use crate::options::OptionValues;
use crate::outputs::OutDir;
use crate::plot::{Figure, Panel, Series as Line};
use gentlegrip_core::registry::ParamSpec;
use gentlegrip_inversion::SmoothRamp;
use gentlegrip_sindy::paper002;
use gentlegrip_slip_lqr::{SlipLqrParams, SlipPlan};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// The output folder by default.
pub const DEFAULT_OUT: &str = "results/slip-control";

/// The options, as data.
pub static OPTIONS: [ParamSpec; 5] = [
    ParamSpec::float(
        "friction",
        "1",
        0.7,
        0.05,
        3.0,
        "Static friction of the gel on the rod (assumed; kinetic 0.85 of it).",
    ),
    ParamSpec::float(
        "collect_s",
        "s",
        12.0,
        3.0,
        600.0,
        "Length of each data run.",
    ),
    ParamSpec::float(
        "hold_s",
        "s",
        16.0,
        1.0,
        600.0,
        "Hold phase of the tracking runs.",
    ),
    ParamSpec::int("seed", "1", 1, 0, i64::MAX, "Seed of the simulator runs."),
    ParamSpec::text(
        "out",
        DEFAULT_OUT,
        "Folder for report.json, the fitted model and the plot.",
    ),
];

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// μ_s of the gel on the rod.
    pub friction: f64,
    /// Length of each data run, s.
    pub collect_s: f64,
    /// Hold phase of the tracking runs, s.
    pub hold_s: f64,
    /// Seed.
    pub seed: u64,
    /// Output folder (none: nothing written; the fitted model goes to a
    /// temporary file for the tracking runs).
    pub out: Option<PathBuf>,
}

impl Options {
    /// The options from their values (see [`OPTIONS`]).
    pub fn from_values(v: &OptionValues) -> Result<Self> {
        Ok(Options {
            friction: v.f64("friction")?,
            collect_s: v.f64("collect_s")?,
            hold_s: v.f64("hold_s")?,
            seed: v.u64("seed")?,
            out: v.path("out")?,
        })
    }
}

crate::experiment::experiment! {
    /// The experiment, for [`crate::all`].
    SlipControl {
        name: "slip-control",
        description: "Paper 002 §3: SINDy on the simulated rod, LQR and stable-inversion feedforward tracking a slip reference",
        options: OPTIONS,
        typed: Options,
        run: run,
        report: Report,
        text: text,
        files: |r| r.files.clone(),
    }
}

/// One data run's summary.
#[derive(Debug, Clone, Serialize)]
pub struct DataRun {
    /// Which of §3.1's experiments.
    pub name: &'static str,
    /// Camera frames recorded.
    pub samples: usize,
    /// Range of u.
    pub input_range: [f64; 2],
    /// Range of the severity estimate s.
    pub s_range: [f64; 2],
    /// Largest true slip speed, cm/s.
    pub max_true_slip_cm_per_s: f64,
}

/// One tracking run.
#[derive(Debug, Clone, Serialize)]
pub struct TrackingRun {
    /// Model and mode.
    pub name: String,
    /// RMS of output − reference from the reference's start.
    pub rms_error: f64,
    /// Mean true slip speed from the reference's start, cm/s (simulator only).
    pub mean_true_slip_cm_per_s: f64,
    /// How the simulator run ended (none on the model).
    pub end: Option<SimEnd>,
    /// Why it did not run (a design that failed), if so.
    pub skipped: Option<String>,
}

/// The report.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// The options' friction.
    pub friction: f64,
    /// The three data runs.
    pub data: Vec<DataRun>,
    /// The fitted equations.
    pub fitted_equations: String,
    /// Coefficients beside eq 3.3.
    pub coefficients: Vec<Coefficient>,
    /// The fitted model's LQR gain (Q = I, R = 0.01), or why there is none.
    pub fitted_gain: std::result::Result<Vec<f64>, String>,
    /// Tracking on eq 3.4 and in the simulator.
    pub tracking: Vec<TrackingRun>,
    /// Files written.
    pub files: Vec<PathBuf>,
}

fn range(v: impl Iterator<Item = f64>) -> [f64; 2] {
    v.filter(|x| x.is_finite())
        .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], x| {
            [lo.min(x), hi.max(x)]
        })
}

fn data_run(name: &'static str, s: &[Sample]) -> DataRun {
    DataRun {
        name,
        samples: s.len(),
        input_range: range(s.iter().map(|x| x.u)),
        s_range: range(s.iter().map(|x| x.x[0])),
        max_true_slip_cm_per_s: s
            .iter()
            .map(|x| 100.0 * x.true_slip_m_per_s.abs())
            .fold(0.0, f64::max),
    }
}

/// The three scripts of §3.1.
pub fn scripts() -> [(&'static str, PositionScript); 3] {
    let mm = |v: &[f64]| v.iter().map(|x| x * 1e-3).collect::<Vec<f64>>();
    let positions = PositionScript {
        offsets_m: mm(&[0.0, -0.5, 0.5, -0.8, 1.0, -0.3, 0.3]),
        step_s: 1.5,
        incremental: false,
        limit_m: 1e-3,
    };
    let increments = PositionScript {
        offsets_m: mm(&[0.2, -0.1, 0.3, -0.4, 0.1, -0.2, 0.25, -0.15]),
        step_s: 0.4,
        incremental: true,
        limit_m: 1e-3,
    };
    [
        ("1: positions, arm still", positions),
        ("2: increments, arm still", increments.clone()),
        ("3: increments, arm rising", increments),
    ]
}

/// Run the experiment.
pub fn run(opts: &Options, progress: &ProgressFn<'_>) -> Result<Report> {
    // The ranges the options declare, checked before anything runs (a data run
    // shorter than 3 s leaves the arm-rising script no time to rise).
    for (name, value) in [
        ("friction", opts.friction),
        ("collect_s", opts.collect_s),
        ("hold_s", opts.hold_s),
    ] {
        crate::options::check_named(&OPTIONS, name, value, &value)?;
    }
    let mut out = opts.out.as_deref().map(OutDir::create).transpose()?;
    let preset = crate::presets::get("gelsight-slip-lqr")?.config()?;
    let rod = metal_rod(opts.friction);
    let controller = SlipLqrParams {
        max_offset_m: 0.003,
        ..SlipLqrParams::default()
    };
    let total = 8;
    let step = |done: u64, detail: &str| {
        progress(Progress {
            done,
            total,
            label: "runs",
            detail,
        })
    };
    // 1. Data.
    let mut runs = Vec::new();
    let mut data = Vec::new();
    for (k, (name, script)) in scripts().into_iter().enumerate() {
        step(k as u64, name);
        let scenario = if k == 2 {
            arm_rising(opts.collect_s - 2.0)
        } else {
            held_still(opts.collect_s)
        };
        let samples = collect(
            &preset,
            &rod,
            &scenario,
            &script,
            controller.input_scale_m,
            opts.seed,
        )?;
        data.push(data_run(name, &samples));
        runs.push(samples);
    }
    // 2. SINDy.
    step(3, "SINDy");
    let model = fit(&runs)?;
    let coefficients = beside_paper(&model);
    let (a, b) = model.linear_part();
    let fitted_gain = gentlegrip_lqr::lqr(
        &a,
        &b,
        &nalgebra::DMatrix::identity(7, 7),
        &nalgebra::DMatrix::from_element(1, 1, 0.01),
    )
    .map(|k| k.iter().copied().collect())
    .map_err(|e| e.to_string());
    let model_text = serde_json::to_string_pretty(&model).unwrap_or_default();
    let model_path = match (&opts.out, out.as_mut()) {
        (Some(dir), Some(o)) => {
            o.write("sindy-sim.json", &model_text)?;
            dir.join("sindy-sim.json")
        }
        _ => {
            let path = std::env::temp_dir().join(format!(
                "gentlegrip-slip-control-{}-{}.json",
                std::process::id(),
                opts.seed
            ));
            std::fs::write(&path, &model_text).map_err(|e| {
                crate::ExperimentError::io(&path, format!("writing {}", path.display()), e)
            })?;
            path
        }
    };
    // 3. On the model.
    let reference = SmoothRamp {
        start_s: controller.reference_start_s,
        duration_s: controller.reference_duration_s,
        from: controller.reference_from,
        to: controller.reference_to,
    };
    let mut tracking = Vec::new();
    let mut lines: Vec<(String, Series)> = Vec::new();
    let (pa, pb) = paper002::eq_3_4();
    for feedforward in [false, true] {
        let plan = SlipPlan::design(
            &pa,
            &pb,
            controller.q_weight,
            controller.r_weight,
            reference,
            feedforward,
            controller.inverse_tail_s,
            controller.inverse_dt_s,
        )
        .map_err(|why| crate::ExperimentError::data("eq 3.4", why))?;
        let series = on_the_model(&plan, reference.start_s + reference.duration_s + 10.0);
        let name = format!("eq 3.4 model, {}", mode(feedforward));
        tracking.push(TrackingRun {
            name: name.clone(),
            rms_error: series.rms_error(reference.start_s),
            mean_true_slip_cm_per_s: f64::NAN,
            end: None,
            skipped: None,
        });
        lines.push((name, series));
    }
    // 4. In the simulator.
    let scenario = slip_control(opts.hold_s);
    let mut done = 4;
    for (label, model_name) in [
        ("paper eq 3.4", "paper".to_string()),
        ("fitted", model_path.display().to_string()),
    ] {
        for feedforward in [false, true] {
            step(done, label);
            done += 1;
            let name = format!("simulator, {label}, {}", mode(feedforward));
            let params = SlipLqrParams {
                model: model_name.clone(),
                feedforward,
                ..controller.clone()
            };
            match in_the_simulator(&preset, &params, &rod, &scenario, opts.seed) {
                Ok((series, end)) => {
                    tracking.push(TrackingRun {
                        name: name.clone(),
                        rms_error: series.rms_error(reference.start_s),
                        mean_true_slip_cm_per_s: series.mean_true_slip_cm_per_s(reference.start_s),
                        end: Some(end),
                        skipped: None,
                    });
                    lines.push((name, series));
                }
                Err(e) => tracking.push(TrackingRun {
                    name,
                    rms_error: f64::NAN,
                    mean_true_slip_cm_per_s: f64::NAN,
                    end: None,
                    skipped: Some(e.to_string()),
                }),
            }
        }
    }
    step(total, "");
    let mut report = Report {
        friction: opts.friction,
        data,
        fitted_equations: model.equations(),
        coefficients,
        fitted_gain,
        tracking,
        files: Vec::new(),
    };
    if let Some(mut o) = out {
        o.write_figure("tracking", &plot(&lines))?;
        o.write_json("report.json", &report)?;
        report.files = o.into_files();
    }
    Ok(report)
}

fn mode(feedforward: bool) -> &'static str {
    if feedforward {
        "feedforward + feedback"
    } else {
        "feedback alone"
    }
}

fn plot(lines: &[(String, Series)]) -> Figure {
    let panels: Vec<Panel<'_>> = lines
        .iter()
        .map(|(name, s)| {
            // At most ~1,500 points a line: the model runs are sampled every 2 ms.
            let every = (s.t_s.len() / 1500).max(1);
            let pts = |v: &[f64]| {
                s.t_s
                    .iter()
                    .copied()
                    .zip(v.iter().copied())
                    .step_by(every)
                    .collect()
            };
            let mut series = vec![
                Line {
                    name: "reference y_d",
                    color: "#222",
                    points: pts(&s.reference),
                },
                Line {
                    name: "slip estimate s",
                    color: "#c33",
                    points: pts(&s.output),
                },
            ];
            if !s.true_slip_cm_per_s.is_empty() {
                series.push(Line {
                    name: "true slip, cm/s",
                    color: "#36c",
                    points: pts(&s.true_slip_cm_per_s),
                });
            }
            Panel {
                title: name,
                y_label: "s (LSDS: cm/s)",
                series,
            }
        })
        .collect();
    crate::plot::lines(
        "Paper 002 §3: tracking a slip reference (Figs 3.3 and 3.6)",
        "time since engagement, s",
        &panels,
    )
}

/// The report as text.
pub fn text(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Paper 002 §3 on the simulated metal rod (μ_s {} assumed)",
        r.friction
    );
    let _ = writeln!(
        s,
        "\nData runs (state of eq 3.2 at every camera frame of finger 0):"
    );
    for d in &r.data {
        let _ = writeln!(
            s,
            "  {:<28} {:>4} frames  u {:>6.2} … {:>5.2}  s {:>5.2} … {:>5.2}  true slip ≤ {:.2} cm/s",
            d.name,
            d.samples,
            d.input_range[0],
            d.input_range[1],
            d.s_range[0],
            d.s_range[1],
            d.max_true_slip_cm_per_s
        );
    }
    let _ = writeln!(
        s,
        "\nSINDy on the three runs (no cross products, threshold 0.1):"
    );
    for line in r.fitted_equations.lines() {
        let _ = writeln!(s, "  {line}");
    }
    let _ = writeln!(
        s,
        "\n  {:<6} {:<6} {:>10} {:>10}",
        "eq", "term", "fitted", "eq 3.3"
    );
    for c in &r.coefficients {
        let _ = writeln!(
            s,
            "  {:<6} {:<6} {:>10.3} {:>10.3}",
            c.equation, c.term, c.fitted, c.paper
        );
    }
    match &r.fitted_gain {
        Ok(k) => {
            let k: Vec<String> = k.iter().map(|v| format!("{v:.2}")).collect();
            let _ = writeln!(
                s,
                "\n  LQR gain of the fitted model (Q = I, R = 0.01): [{}]",
                k.join(", ")
            );
        }
        Err(e) => {
            let _ = writeln!(s, "\n  no LQR gain for the fitted model: {e}");
        }
    }
    let _ = writeln!(
        s,
        "\nTracking the reference 0 → 10 in 2 s (RMS of s − y_d from the rise on):"
    );
    for t in &r.tracking {
        match (&t.skipped, &t.end) {
            (Some(why), _) => {
                let _ = writeln!(s, "  {:<48} not run: {why}", t.name);
            }
            (None, Some(e)) => {
                let _ = writeln!(
                    s,
                    "  {:<48} RMS {:>7.3}  true slip {:>6.3} cm/s  slid {:>5.1} mm{}  max grip {:.1} N  offset at its limit {:.0} %",
                    t.name,
                    t.rms_error,
                    t.mean_true_slip_cm_per_s,
                    1e3 * e.slid_m,
                    if e.dropped { " (slid out)" } else { "" },
                    e.max_grip_force_n,
                    100.0 * e.saturated_share
                );
            }
            (None, None) => {
                let _ = writeln!(s, "  {:<48} RMS {:>7.3}", t.name, t.rms_error);
            }
        }
    }
    for f in &r.files {
        let _ = writeln!(s, "  wrote {}", f.display());
    }
    s
}
