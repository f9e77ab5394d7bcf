//! The experiment's files: objects.csv, trials.csv, report.json and the Fig 5–7 plots.

use super::{CellStats, DISTURBANCES, FIG5_OBJECT, FIG6, Report, STRATEGIES, TrialMetrics};
use crate::csv_rows::display;
use crate::error::Result;
use crate::outputs::OutDir;
use gentlegrip_sim::TraceRow;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// A row of objects.csv: one strategy on one object under one disturbance.
#[derive(Serialize)]
struct ObjectCsvRow<'a> {
    object: &'a str,
    #[serde(serialize_with = "display")]
    contact_force_n: f64,
    #[serde(serialize_with = "display")]
    normal_bound_n: f64,
    disturbance: &'static str,
    strategy: &'static str,
    trials: usize,
    held: usize,
    dropped: usize,
    broken: usize,
    #[serde(serialize_with = "display")]
    detected_slips: f64,
    #[serde(serialize_with = "display")]
    true_slips: f64,
    #[serde(serialize_with = "display")]
    max_deformation_mm: f64,
    #[serde(serialize_with = "display")]
    max_deformation_pct: f64,
    #[serde(serialize_with = "display")]
    permanent_mm: f64,
}

/// A row of trials.csv: one trial.
#[derive(Serialize)]
struct TrialCsvRow<'a> {
    disturbance: &'static str,
    strategy: &'static str,
    object: &'a str,
    held: bool,
    dropped: bool,
    broken: bool,
    detected_slips: u32,
    true_slips: u32,
    #[serde(serialize_with = "display")]
    slip_distance_mm: f64,
    #[serde(serialize_with = "display")]
    max_deformation_mm: f64,
    #[serde(serialize_with = "display")]
    max_deformation_pct: f64,
    #[serde(serialize_with = "display")]
    permanent_mm: f64,
    #[serde(serialize_with = "display")]
    max_force_n: f64,
}

/// Write the experiment's files into `dir`; returns them in order.
pub(super) fn write(
    dir: &Path,
    report: &Report,
    metrics: &[TrialMetrics],
    fig5: Option<&[TraceRow]>,
    heavy: &[(&str, Vec<TraceRow>)],
) -> Result<Vec<PathBuf>> {
    let mut out = OutDir::create(dir)?;
    out.write_csv(
        "objects.csv",
        report.rows.iter().flat_map(|r| {
            r.cells.iter().enumerate().flat_map(move |(d, per)| {
                per.iter().enumerate().map(move |(k, c)| ObjectCsvRow {
                    object: &r.bounds.object,
                    contact_force_n: r.bounds.contact_force_n,
                    normal_bound_n: r.bounds.normal_bound_n,
                    disturbance: DISTURBANCES[d].0,
                    strategy: STRATEGIES[k].0,
                    trials: c.trials,
                    held: c.held,
                    dropped: c.dropped,
                    broken: c.broken,
                    detected_slips: c.detected_slips,
                    true_slips: c.true_slips,
                    max_deformation_mm: c.max_deformation_mm,
                    max_deformation_pct: c.max_deformation_pct,
                    permanent_mm: c.permanent_mm,
                })
            })
        }),
    )?;
    out.write_csv(
        "trials.csv",
        metrics.iter().map(|t| TrialCsvRow {
            disturbance: DISTURBANCES[t.disturbance].0,
            strategy: STRATEGIES[t.strategy].0,
            object: &t.object,
            held: t.held,
            dropped: t.dropped,
            broken: t.broken,
            detected_slips: t.detected_slips,
            true_slips: t.true_slips,
            slip_distance_mm: t.slip_distance_mm,
            max_deformation_mm: t.max_deformation_mm,
            max_deformation_pct: t.max_deformation_pct,
            permanent_mm: t.permanent_mm,
            max_force_n: t.max_force_n,
        }),
    )?;
    out.write_json("report.json", report)?;
    if let Some(trace) = fig5 {
        out.write_figure(
            &format!("fig5-{FIG5_OBJECT}"),
            &force_figure(
                &format!("paper 001 Fig 5 reproduction: Algorithm 1 rotating {FIG5_OBJECT}"),
                "finger A",
                0,
                trace,
            ),
        )?;
    }
    for (label, trace) in heavy {
        let slug = label.to_lowercase().replace(' ', "");
        out.write_figure(
            &format!("fig6-{}-{slug}", FIG6.0),
            &force_figure(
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
            "fig7a-deformation-mm",
            "max deformation [mm]",
            (|c: &CellStats| c.max_deformation_mm) as fn(&CellStats) -> f64,
        ),
        (
            "fig7b-deformation-pct",
            "max deformation [% of width]",
            |c: &CellStats| c.max_deformation_pct,
        ),
    ] {
        out.write_figure(name, &deformation_figure(report, unit, pick))?;
    }
    Ok(out.into_files())
}

/// One finger's normal and tangential force, and the grasp rotation and mass, over a trial.
pub fn force_figure(
    title: &str,
    finger_name: &str,
    finger: usize,
    trace: &[TraceRow],
) -> crate::plot::Figure {
    use crate::plot::{Panel, Series, lines};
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
    lines(title, "time [s]", &panels)
}

/// Fig 7: mean maximum deformation per object, every strategy, both disturbances.
fn deformation_figure(
    report: &Report,
    unit: &str,
    pick: fn(&CellStats) -> f64,
) -> crate::plot::Figure {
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
