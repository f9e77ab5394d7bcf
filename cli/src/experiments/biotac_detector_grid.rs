//! `gentlegrip experiment biotac-detector-grid`: paper 004's Table 1 — the
//! detection module trained and tested for every window length l ∈ {16, 32, 48}
//! and sampling rate f ∈ {50, 33.3, 25} Hz (every 2nd, 3rd, 4th sample of the
//! 100 Hz BioTac), slip and material accuracy on the held-out 10 %, beside the
//! paper's figures.

use crate::training::biotac_detector::{TrainOptions, TrainSummary, train_detector};
use anyhow::{Context, Result};
use gentlegrip_lstm_slip_material::train::TrainSettings;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Window lengths l of Table 1.
pub const WINDOWS: [usize; 3] = [16, 32, 48];
/// Strides giving f = 50, 33.3, 25 Hz from 100 Hz.
pub const STRIDES: [usize; 3] = [2, 3, 4];
/// Table 1(a), slip detection accuracy, [l][f].
pub const PAPER_SLIP: [[f64; 3]; 3] = [
    [0.969, 0.960, 0.976],
    [0.986, 0.986, 0.974],
    [0.990, 0.990, 0.980],
];
/// Table 1(b), material detection accuracy, [l][f].
pub const PAPER_MATERIAL: [[f64; 3]; 3] = [
    [0.902, 0.907, 0.920],
    [0.945, 0.950, 0.972],
    [0.945, 0.972, 0.932],
];

/// What to run.
#[derive(Debug, Clone)]
pub struct GridOptions {
    /// Folder for each configuration's weights and the report.
    pub out: PathBuf,
    /// Simulated episodes per object.
    pub episodes: u64,
    /// Seed.
    pub seed: u64,
    /// A window every this many samples.
    pub every: usize,
    /// Optimiser settings for every cell.
    pub settings: TrainSettings,
    /// Progress bars.
    pub progress: bool,
}

/// One cell.
#[derive(Debug, Clone, Serialize)]
pub struct Cell {
    /// l.
    pub window: usize,
    /// f, Hz.
    pub rate_hz: f64,
    /// Held-out slip (contact event) accuracy.
    pub slip_accuracy: f64,
    /// Held-out material accuracy.
    pub material_accuracy: f64,
    /// The paper's slip accuracy.
    pub paper_slip: f64,
    /// The paper's material accuracy.
    pub paper_material: f64,
    /// The training run.
    pub run: TrainSummary,
}

/// The grid's result.
#[derive(Debug, Clone, Serialize)]
pub struct GridReport {
    /// Row-major over l, then f.
    pub cells: Vec<Cell>,
    /// Wall time, s.
    pub wall_s: f64,
    /// The report file.
    pub file: PathBuf,
}

/// Train and score every cell.
pub fn run(opts: &GridOptions) -> Result<GridReport> {
    crate::outputs::ready_dir(&opts.out)?;
    let started = Instant::now();
    let mut cells = Vec::new();
    for (a, &window) in WINDOWS.iter().enumerate() {
        for (b, &stride) in STRIDES.iter().enumerate() {
            let run = train_detector(&TrainOptions {
                out: opts.out.join(format!("detector-l{window}-s{stride}.bpk")),
                episodes: opts.episodes,
                seed: opts.seed,
                window,
                stride,
                every: opts.every,
                settings: opts.settings.clone(),
                progress: opts.progress,
            })?;
            cells.push(Cell {
                window,
                rate_hz: 100.0 / stride as f64,
                slip_accuracy: run.test_scores.event_accuracy,
                material_accuracy: run.test_scores.material_accuracy,
                paper_slip: PAPER_SLIP[a][b],
                paper_material: PAPER_MATERIAL[a][b],
                run,
            });
        }
    }
    let file = opts.out.join("grid.json");
    let report = GridReport {
        cells,
        wall_s: started.elapsed().as_secs_f64(),
        file: file.clone(),
    };
    std::fs::write(
        &file,
        serde_json::to_string_pretty(&report).context("cannot encode the grid")?,
    )
    .with_context(|| format!("cannot write {}", file.display()))?;
    Ok(report)
}

/// Table 1, ours beside the paper's.
pub fn text(r: &GridReport) -> String {
    let mut s = String::new();
    for (title, ours, paper) in [
        (
            "(a) slip detection (non-contact / contact / slip)",
            (|c: &Cell| c.slip_accuracy) as fn(&Cell) -> f64,
            (|c: &Cell| c.paper_slip) as fn(&Cell) -> f64,
        ),
        (
            "(b) material detection",
            |c: &Cell| c.material_accuracy,
            |c: &Cell| c.paper_material,
        ),
    ] {
        let _ = writeln!(s, "{title}: ours (paper), held-out 10 %");
        let _ = writeln!(
            s,
            "{:>6} {:>16} {:>16} {:>16}",
            "l \\ f", "50 Hz", "33.3 Hz", "25 Hz"
        );
        for row in r.cells.chunks(3) {
            let _ = write!(s, "{:>6}", row[0].window);
            for c in row {
                let _ = write!(s, " {:>7.1} ({:>5.1}) %", 100.0 * ours(c), 100.0 * paper(c));
            }
            let _ = writeln!(s);
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "{:.1} s wall; wrote {}", r.wall_s, r.file.display());
    s
}
