//! `gentlegrip batch`: pipelines × objects × trials in parallel, with CSV, JSON and a summary table.

use anyhow::{Context, Result};
use gentlegrip_experiments::csv_rows::{self, RowWriter, display};
use gentlegrip_experiments::text::pm;
use gentlegrip_sim::batch::{self, Grid, PipelineSource, Summarizer, SummaryRow};
use gentlegrip_sim::{ObjectSpec, Scenario, TrialOutcome};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// What a batch produced. The trials themselves went to the output files as
/// they finished; only the summary is kept.
pub struct BatchReport {
    /// Trials run.
    pub trials: usize,
    /// Per pipeline and object.
    pub summary: Vec<SummaryRow>,
    /// Wall time, seconds.
    pub wall_s: f64,
}

/// A progress bar over `trials` trials (hidden unless `show`; indicatif also hides it
/// when stderr is not a terminal).
pub fn trial_bar(trials: usize, show: bool) -> ProgressBar {
    let bar = if show {
        ProgressBar::new(trials as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{spinner} trials {bar:40} {pos}/{len} ({eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// Run every pipeline on every object `trials` times (1..=[`batch::MAX_TRIALS`])
/// through `scenario`. With `out`, each trial's row goes into `trials.csv` and
/// `trials.json` there as its round ends and the summary files follow at the
/// end ([`write_summary`]): a batch holds a round of trials at a time, however
/// many it runs.
pub fn run(
    pipelines: &[&Path],
    objects: &[ObjectSpec],
    scenario: Scenario,
    trials: u64,
    seed: u64,
    progress: bool,
    out: Option<&Path>,
) -> Result<BatchReport> {
    batch::check_trials(trials)?;
    let sources = pipelines
        .iter()
        .map(|p| PipelineSource::load(p).map(Arc::new))
        .collect::<Result<Vec<_>, _>>()?;
    let grid = Grid::new(&sources, objects, Arc::new(scenario), trials, seed)?;
    let mut files = out.map(TrialFiles::create).transpose()?;
    let mut summary = Summarizer::default();
    let mut count = 0;
    let bar = trial_bar(grid.len(), progress);
    let started = Instant::now();
    let ran = batch::run_grid(
        &grid,
        &|done, _| bar.set_position(done as u64),
        |outcome, _| outcome,
        |outcome: TrialOutcome| -> Result<()> {
            summary.add(&outcome);
            count += 1;
            files.as_mut().map_or(Ok(()), |f| f.push(&outcome))
        },
    );
    bar.finish_and_clear();
    close_after(files, ran)?;
    let report = BatchReport {
        trials: count,
        summary: summary.rows(),
        wall_s: started.elapsed().as_secs_f64(),
    };
    if let Some(dir) = out {
        write_summary(dir, &report)?;
    }
    Ok(report)
}

/// Finish the trial files whether or not the batch `ran` to its end, so that a
/// batch that fails mid-run still leaves a closed `trials.json` of the trials it
/// finished; the batch's own error comes first.
fn close_after(files: Option<TrialFiles>, ran: Result<()>) -> Result<()> {
    let closed = files.map_or(Ok(()), TrialFiles::finish);
    ran.and(closed)
}

/// A row of `trials.csv`: one trial's outcome.
#[derive(Serialize)]
struct TrialCsvRow<'a> {
    pipeline: &'a str,
    object: &'a str,
    seed: u64,
    success: bool,
    lifted: bool,
    broken: bool,
    dropped: bool,
    #[serde(serialize_with = "display")]
    f_g_n: f64,
    #[serde(serialize_with = "display")]
    t_g_s: f64,
    #[serde(serialize_with = "display")]
    minimum_force_n: f64,
    #[serde(serialize_with = "display")]
    overload_n: f64,
    #[serde(serialize_with = "display")]
    max_grip_force_n: f64,
    #[serde(serialize_with = "display")]
    squeeze_work_j: f64,
    #[serde(serialize_with = "display")]
    excess_impulse_n_s: f64,
    #[serde(serialize_with = "display")]
    max_deformation_pct: f64,
    #[serde(serialize_with = "display")]
    slip_distance_m: f64,
    interventions: u64,
    faulted_ticks: u64,
}

impl<'a> TrialCsvRow<'a> {
    fn of(o: &'a TrialOutcome) -> Self {
        TrialCsvRow {
            pipeline: &o.pipeline,
            object: &o.object,
            seed: o.seed,
            success: o.success,
            lifted: o.lifted,
            broken: o.broken,
            dropped: o.dropped,
            f_g_n: o.mean_hold_force_n,
            t_g_s: o.time_to_grip_s,
            minimum_force_n: o.minimum_force_n,
            overload_n: o.overload_n,
            max_grip_force_n: o.max_grip_force_n,
            squeeze_work_j: o.squeeze_work_j,
            excess_impulse_n_s: o.excess_impulse_n_s,
            max_deformation_pct: o.max_deformation_pct,
            slip_distance_m: o.slip_distance_m,
            interventions: o.interventions.total(),
            faulted_ticks: o.faulted_ticks,
        }
    }
}

/// A row of `summary.csv`: one pipeline on one object.
#[derive(Serialize)]
struct SummaryCsvRow<'a> {
    pipeline: &'a str,
    object: &'a str,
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
    overload_mean_n: f64,
    #[serde(serialize_with = "display")]
    max_deformation_mean_pct: f64,
}

/// `trials.csv` and `trials.json`, written one trial at a time.
struct TrialFiles {
    csv: RowWriter<BufWriter<File>>,
    json: JsonArray<BufWriter<File>>,
    paths: [PathBuf; 2],
}

impl TrialFiles {
    /// Create `dir` and both files in it, before any trial runs.
    fn create(dir: &Path) -> Result<Self> {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let paths = [dir.join("trials.csv"), dir.join("trials.json")];
        let open = |p: &Path| {
            File::create(p)
                .map(BufWriter::new)
                .with_context(|| format!("cannot write {}", p.display()))
        };
        let csv = RowWriter::new(open(&paths[0])?);
        let json = JsonArray::new(open(&paths[1])?);
        Ok(TrialFiles { csv, json, paths })
    }

    /// Append one trial to both files.
    fn push(&mut self, o: &TrialOutcome) -> Result<()> {
        self.csv
            .row(&TrialCsvRow::of(o))
            .with_context(|| format!("cannot write {}", self.paths[0].display()))?;
        self.json
            .push(o)
            .with_context(|| format!("cannot write {}", self.paths[1].display()))
    }

    /// Close the JSON array and flush both files.
    fn finish(self) -> Result<()> {
        let [csv_path, json_path] = self.paths;
        let mut csv = self.csv;
        csv.flush()
            .with_context(|| format!("cannot write {}", csv_path.display()))?;
        self.json
            .finish()
            .and_then(|mut w| w.flush())
            .with_context(|| format!("cannot write {}", json_path.display()))
    }
}

/// A pretty-printed JSON array written one element at a time: byte for byte what
/// `serde_json::to_string_pretty` writes for the whole array, without holding it.
struct JsonArray<W: Write> {
    out: W,
    empty: bool,
}

impl<W: Write> JsonArray<W> {
    fn new(out: W) -> Self {
        JsonArray { out, empty: true }
    }

    /// Append `value`, indented one level as an element of the array.
    fn push(&mut self, value: &impl Serialize) -> std::io::Result<()> {
        let text = serde_json::to_string_pretty(value)?;
        self.out
            .write_all(if self.empty { b"[\n" } else { b",\n" })?;
        self.empty = false;
        // serde_json escapes newlines inside strings, so every line break here is
        // its own formatting and indenting each line nests the element.
        for (i, line) in text.lines().enumerate() {
            if i > 0 {
                self.out.write_all(b"\n")?;
            }
            self.out.write_all(b"  ")?;
            self.out.write_all(line.as_bytes())?;
        }
        Ok(())
    }

    /// Close the array; returns the writer.
    fn finish(mut self) -> std::io::Result<W> {
        self.out
            .write_all(if self.empty { b"[]" } else { b"\n]" })?;
        Ok(self.out)
    }
}

/// The summary as a text table.
pub fn table(rows: &[SummaryRow]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<28} {:<16} {:>6} {:>7} {:>6} {:>7} {:>15} {:>15} {:>10}",
        "pipeline",
        "object",
        "trials",
        "success",
        "broken",
        "dropped",
        "f_g [N]",
        "t_g [s]",
        "overload"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{:<28} {:<16} {:>6} {:>6.0}% {:>6} {:>7} {:>15} {:>15} {:>10}",
            r.pipeline,
            r.object,
            r.trials,
            100.0 * r.success_rate,
            r.broken,
            r.dropped,
            pm((r.f_g_mean_n, r.f_g_sd_n), 3),
            pm((r.t_g_mean_s, r.t_g_sd_s), 2),
            if r.overload_mean_n.is_finite() {
                format!("{:+.3}", r.overload_mean_n)
            } else {
                "–".to_string()
            }
        );
    }
    s
}

/// Write `summary.csv` and `summary.json` into `dir` (created by [`run`], which
/// wrote `trials.csv` and `trials.json` there as the trials ran).
pub fn write_summary(dir: &Path, report: &BatchReport) -> Result<()> {
    let summary = csv_rows::to_text(report.summary.iter().map(|r| SummaryCsvRow {
        pipeline: &r.pipeline,
        object: &r.object,
        trials: r.trials,
        success_rate: r.success_rate,
        broken: r.broken,
        dropped: r.dropped,
        f_g_mean_n: r.f_g_mean_n,
        f_g_sd_n: r.f_g_sd_n,
        t_g_mean_s: r.t_g_mean_s,
        t_g_sd_s: r.t_g_sd_s,
        overload_mean_n: r.overload_mean_n,
        max_deformation_mean_pct: r.max_deformation_mean_pct,
    }))?;
    let files = [
        ("summary.csv", summary),
        (
            "summary.json",
            serde_json::to_string_pretty(&report.summary)?,
        ),
    ];
    for (name, text) in files {
        let path = dir.join(name);
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_batch_that_fails_mid_run_still_closes_its_trial_files() {
        let dir =
            std::env::temp_dir().join(format!("gentlegrip-batch-close-{}", std::process::id()));
        let mut files = TrialFiles::create(&dir).unwrap();
        files.push(&TrialOutcome::default()).unwrap();
        let e = close_after(Some(files), Err(anyhow::anyhow!("trial 2 failed"))).unwrap_err();
        assert_eq!(e.to_string(), "trial 2 failed");
        let text = std::fs::read_to_string(dir.join("trials.json")).unwrap();
        let trials: Vec<serde_json::Value> = serde_json::from_str(&text).unwrap();
        assert_eq!(trials.len(), 1);
        let csv = std::fs::read_to_string(dir.join("trials.csv")).unwrap();
        assert_eq!(csv.lines().count(), 2, "{csv}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_streamed_json_array_is_the_whole_arrays_text() {
        let mut a = TrialOutcome {
            object: "a \"quoted\"\nname".into(),
            pipeline: "p".into(),
            seed: 3,
            time_to_grip_s: 0.25,
            ..TrialOutcome::default()
        };
        let mut all = Vec::new();
        for n in 0..3 {
            let mut streamed = JsonArray::new(Vec::new());
            for o in &all {
                streamed.push(o).unwrap();
            }
            let bytes = streamed.finish().unwrap();
            let whole = serde_json::to_string_pretty(&all).unwrap();
            assert_eq!(String::from_utf8(bytes).unwrap(), whole, "{n} elements");
            all.push(a.clone());
            a.seed += 1;
        }
    }
}
