//! The experiment's files: objects.csv, trials.csv, report.json and the Fig 9 plots.

use super::{FIG9_OBJECTS, METHODS, Report, TrialMetrics};
use crate::csv_rows::display;
use crate::error::Result;
use crate::outputs::OutDir;
use gentlegrip_sim::TraceRow;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// A row of objects.csv: one method on one object.
#[derive(Serialize)]
struct ObjectCsvRow<'a> {
    id: usize,
    object: &'a str,
    fragile: bool,
    method: &'static str,
    trials: usize,
    #[serde(serialize_with = "display")]
    success_rate: f64,
    broken: usize,
    dropped: usize,
    #[serde(serialize_with = "display")]
    f_g_mean_n: f64,
    #[serde(serialize_with = "display")]
    f_g_sd_n: f64,
    #[serde(serialize_with = "display")]
    t_g_mean_s: f64,
    #[serde(serialize_with = "display")]
    t_g_sd_s: f64,
    #[serde(serialize_with = "display")]
    slip_ticks: f64,
}

/// A row of trials.csv: one trial.
#[derive(Serialize)]
struct TrialCsvRow<'a> {
    method: &'static str,
    object: &'a str,
    success: bool,
    broken: bool,
    dropped: bool,
    #[serde(serialize_with = "display")]
    f_g_n: f64,
    #[serde(serialize_with = "display")]
    t_g_s: f64,
    slip_ticks: u32,
    #[serde(serialize_with = "display")]
    true_f_g_n: f64,
}

/// Write the experiment's files into `dir`; returns them in order.
pub(super) fn write(
    dir: &Path,
    report: &Report,
    metrics: &[TrialMetrics],
    fig9: &[(String, usize, Vec<TraceRow>)],
) -> Result<Vec<PathBuf>> {
    let mut out = OutDir::create(dir)?;
    out.write_csv(
        "objects.csv",
        report.rows.iter().flat_map(|r| {
            r.methods.iter().enumerate().map(|(m, s)| ObjectCsvRow {
                id: r.id,
                object: &r.object,
                fragile: r.fragile,
                method: METHODS[m],
                trials: s.trials,
                success_rate: s.success_rate,
                broken: s.broken,
                dropped: s.dropped,
                f_g_mean_n: s.f_g_n.0,
                f_g_sd_n: s.f_g_n.1,
                t_g_mean_s: s.t_g_s.0,
                t_g_sd_s: s.t_g_s.1,
                slip_ticks: s.slip_ticks,
            })
        }),
    )?;
    out.write_csv(
        "trials.csv",
        metrics.iter().map(|t| TrialCsvRow {
            method: METHODS[t.method],
            object: &t.object,
            success: t.success,
            broken: t.broken,
            dropped: t.dropped,
            f_g_n: t.f_g_n,
            t_g_s: t.t_g_s,
            slip_ticks: t.slip_ticks,
            true_f_g_n: t.true_f_g_n,
        }),
    )?;
    out.write_json("report.json", report)?;
    for object in FIG9_OBJECTS {
        let traces: Vec<(usize, &[TraceRow])> = fig9
            .iter()
            .filter(|(o, _, _)| o == object)
            .map(|(_, m, t)| (*m, t.as_slice()))
            .collect();
        if !traces.is_empty() {
            out.write_figure(&format!("fig9-{object}"), &fig9_figure(object, &traces))?;
        }
    }
    Ok(out.into_files())
}

/// The paper's Fig 9 for one object: f̂_d, f_y and f_z over time, one panel per method.
pub fn fig9_figure(object: &str, traces: &[(usize, &[TraceRow])]) -> crate::plot::Figure {
    use crate::plot::{Panel, Series, lines};
    let titles: Vec<String> = traces
        .iter()
        .map(|(m, _)| format!("{} on {object}: fingertip forces (taxel mean)", METHODS[*m]))
        .collect();
    let panels: Vec<Panel<'_>> = traces
        .iter()
        .zip(&titles)
        .map(|((_, trace), title)| {
            let pts = |f: fn(&TraceRow) -> f64| -> Vec<(f64, f64)> {
                trace.iter().map(|r| (r.t_s, f(r))).collect()
            };
            Panel {
                title,
                y_label: "force [N]",
                series: vec![
                    Series {
                        name: "f_d (desired)",
                        color: "#2ca02c",
                        points: pts(|r| r.target_force_n),
                    },
                    Series {
                        name: "f_z (normal)",
                        color: "#1f77b4",
                        points: pts(|r| r.measured_force_n),
                    },
                    Series {
                        name: "f_y (lift load)",
                        color: "#ff7f0e",
                        points: pts(|r| r.measured_load_n),
                    },
                ],
            }
        })
        .collect();
    lines(
        &format!("paper 000 Fig 9 reproduction: {object}"),
        "time [s]",
        &panels,
    )
}
