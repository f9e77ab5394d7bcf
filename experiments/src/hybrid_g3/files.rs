//! The experiment's files: objects.csv, trials.csv, report.json and two bar charts.

use super::{ARMS, Report, TrialMetrics};
use crate::csv_rows::display;
use crate::error::Result;
use crate::outputs::OutDir;
use crate::plot::{BarGroup, bars};
use serde::Serialize;
use std::path::{Path, PathBuf};

const COLORS: [&str; 6] = [
    "#7f7f7f", "#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#000000",
];

/// A row of objects.csv: one arm on one object.
#[derive(Serialize)]
struct ObjectCsvRow<'a> {
    id: usize,
    object: &'a str,
    class: &'a str,
    arm: &'static str,
    #[serde(serialize_with = "display")]
    min_force_n: f64,
    #[serde(serialize_with = "display")]
    success_rate: f64,
    broken: usize,
    dropped: usize,
    #[serde(serialize_with = "display")]
    hold_force_n: f64,
}

/// A row of trials.csv: one trial.
#[derive(Serialize)]
struct TrialCsvRow<'a> {
    arm: &'static str,
    object: &'a str,
    success: bool,
    broken: bool,
    dropped: bool,
    #[serde(serialize_with = "display")]
    hold_force_n: f64,
    #[serde(serialize_with = "display")]
    min_force_n: f64,
    #[serde(serialize_with = "display")]
    overload_n: f64,
    #[serde(serialize_with = "display")]
    work_mj: f64,
    #[serde(serialize_with = "display")]
    impulse_n_s: f64,
    #[serde(serialize_with = "display")]
    final_target_n: f64,
    slip_ticks: u32,
}

/// Write the experiment's files into `dir`; returns them in order.
pub(super) fn write(dir: &Path, report: &Report, metrics: &[TrialMetrics]) -> Result<Vec<PathBuf>> {
    let mut out = OutDir::create(dir)?;
    out.write_csv(
        "objects.csv",
        report.rows.iter().flat_map(|r| {
            r.arms.iter().enumerate().map(|(a, c)| ObjectCsvRow {
                id: r.id,
                object: &r.object,
                class: &r.class,
                arm: ARMS[a].name,
                min_force_n: r.min_force_n,
                success_rate: c.success_rate,
                broken: c.broken,
                dropped: c.dropped,
                hold_force_n: c.hold_force_n,
            })
        }),
    )?;
    out.write_csv(
        "trials.csv",
        metrics.iter().map(|t| TrialCsvRow {
            arm: ARMS[t.arm].name,
            object: &t.object,
            success: t.success,
            broken: t.broken,
            dropped: t.dropped,
            hold_force_n: t.hold_force_n,
            min_force_n: t.min_force_n,
            overload_n: t.overload_n,
            work_mj: t.work_mj,
            impulse_n_s: t.impulse_n_s,
            final_target_n: t.final_target_n,
            slip_ticks: t.slip_ticks,
        }),
    )?;
    out.write_json("report.json", report)?;
    out.write_figure("success", &success_figure(report))?;
    out.write_figure("hold-force", &hold_force_figure(report))?;
    Ok(out.into_files())
}

fn arm_series() -> Vec<(&'static str, &'static str)> {
    ARMS.iter()
        .enumerate()
        .map(|(k, a)| (a.name, COLORS[k % COLORS.len()]))
        .collect()
}

/// Success rate per object and arm.
pub fn success_figure(r: &Report) -> crate::plot::Figure {
    let groups: Vec<BarGroup<'_>> = r
        .rows
        .iter()
        .map(|row| BarGroup {
            label: &row.object,
            values: row.arms.iter().map(|c| 100.0 * c.success_rate).collect(),
        })
        .collect();
    bars(
        "success per object: G3 alone and seeded by paper 003's prior and filter",
        "trials lifted and held (%)",
        &arm_series(),
        &groups,
    )
}

/// Mean true hold force per jaw of successful trials per object and arm
/// (every arm: G3 (magnetic) commands taxel means, but its true jaw force is
/// what is drawn), beside the least force that holds.
pub fn hold_force_figure(r: &Report) -> crate::plot::Figure {
    let mut series = arm_series();
    series.push(("least force that holds", COLORS[5]));
    let groups: Vec<BarGroup<'_>> = r
        .rows
        .iter()
        .map(|row| {
            let mut values: Vec<f64> = row.arms.iter().map(|c| c.hold_force_n).collect();
            values.push(row.min_force_n);
            BarGroup {
                label: &row.object,
                values,
            }
        })
        .collect();
    bars(
        "true grip force per jaw over the final hold (successful trials)",
        "N",
        &series,
        &groups,
    )
}
