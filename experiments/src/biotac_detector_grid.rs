//! Experiment `biotac-detector-grid`: paper 004's Table 1 — the
//! detection module trained and tested for every window length l ∈ {16, 32, 48}
//! and sampling rate f ∈ {50, 33.3, 25} Hz (every 2nd, 3rd, 4th sample of the
//! 100 Hz BioTac), slip and material accuracy on the held-out 10 %, beside the
//! paper's figures.

use crate::error::Result;
use crate::experiment::ProgressFn;
use crate::options::{OptionValues, check_named};
use crate::sim_options::{DEFAULT_SEED, folder_needed};
use crate::training::biotac_data::MAX_EPISODES;
use crate::training::biotac_detector::{TrainOptions, TrainSummary, train_detector};
use gentlegrip_core::registry::ParamSpec;
use gentlegrip_lstm_slip_material::train::{
    MAX_BATCH, MAX_EPOCHS, MAX_LEARNING_RATE, TrainSettings,
};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Window lengths l of Table 1.
pub const WINDOWS: [usize; 3] = [16, 32, 48];
/// Strides giving f = 50, 33.3, 25 Hz from 100 Hz.
pub const STRIDES: [usize; 3] = [2, 3, 4];
/// Table 1(a), slip detection accuracy, `[l][f]`.
pub const PAPER_SLIP: [[f64; 3]; 3] = [
    [0.969, 0.960, 0.976],
    [0.986, 0.986, 0.974],
    [0.990, 0.990, 0.980],
];
/// Table 1(b), material detection accuracy, `[l][f]`.
pub const PAPER_MATERIAL: [[f64; 3]; 3] = [
    [0.902, 0.907, 0.920],
    [0.945, 0.950, 0.972],
    [0.945, 0.972, 0.932],
];

/// The output folder by default.
pub const DEFAULT_OUT: &str = "results/biotac-detector-grid";
/// Simulated episodes per object by default.
pub const DEFAULT_EPISODES: u64 = 3;
/// A window every this many sensor samples by default.
pub const DEFAULT_EVERY: usize = 10;
/// Encoder–decoder epochs by default (ours: 10; the paper: 20).
pub const DEFAULT_AUTOENCODER_EPOCHS: usize = 10;
/// Head epochs by default (ours: 20, as the paper).
pub const DEFAULT_HEAD_EPOCHS: usize = 20;
/// Windows per batch by default (ours: 32; the paper: 5).
pub const DEFAULT_BATCH: usize = 32;
/// Adam learning rate by default (ours: 1e-3; the paper: 1e-5).
pub const DEFAULT_LEARNING_RATE: f64 = 1e-3;

/// The options, as data.
pub static OPTIONS: [ParamSpec; 8] = [
    ParamSpec::text(
        "out",
        DEFAULT_OUT,
        "Folder for every cell's weights and grid.json.",
    ),
    ParamSpec::int(
        "episodes",
        "1",
        DEFAULT_EPISODES as i64,
        1,
        MAX_EPISODES as i64,
        "Simulated episodes per object (at most 100).",
    ),
    ParamSpec::int("seed", "1", DEFAULT_SEED as i64, 0, i64::MAX, "Seed."),
    ParamSpec::int(
        "every",
        "1",
        DEFAULT_EVERY as i64,
        1,
        i64::MAX,
        "Cut a window every this many sensor samples.",
    ),
    ParamSpec::int(
        "autoencoder_epochs",
        "1",
        DEFAULT_AUTOENCODER_EPOCHS as i64,
        0,
        MAX_EPOCHS as i64,
        "Encoder–decoder epochs (ours: 10; the paper: 20).",
    ),
    ParamSpec::int(
        "head_epochs",
        "1",
        DEFAULT_HEAD_EPOCHS as i64,
        0,
        MAX_EPOCHS as i64,
        "Head epochs (ours: 20, as the paper).",
    ),
    ParamSpec::int(
        "batch",
        "1",
        DEFAULT_BATCH as i64,
        1,
        MAX_BATCH as i64,
        "Windows per batch (ours: 32; the paper: 5).",
    ),
    ParamSpec::float(
        "learning_rate",
        "1",
        DEFAULT_LEARNING_RATE,
        0.0,
        MAX_LEARNING_RATE,
        "Adam learning rate, in (0, 1] (ours: 1e-3; the paper: 1e-5).",
    ),
];

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct GridOptions {
    /// Folder for each configuration's weights and the report.
    pub out: PathBuf,
    /// Simulated episodes per object, 1..=[`MAX_EPISODES`].
    pub episodes: u64,
    /// Seed of the episodes, the splits and the training.
    pub seed: u64,
    /// A window every this many samples (at least 1).
    pub every: usize,
    /// Optimiser settings for every cell ([`GridOptions::from_values`] and the
    /// defaults give them [`GridOptions::seed`]).
    pub settings: TrainSettings,
}

impl Default for GridOptions {
    fn default() -> Self {
        GridOptions {
            out: PathBuf::from(DEFAULT_OUT),
            episodes: DEFAULT_EPISODES,
            seed: DEFAULT_SEED,
            every: DEFAULT_EVERY,
            settings: TrainSettings {
                autoencoder_epochs: DEFAULT_AUTOENCODER_EPOCHS,
                head_epochs: DEFAULT_HEAD_EPOCHS,
                batch: DEFAULT_BATCH,
                learning_rate: DEFAULT_LEARNING_RATE,
                seed: DEFAULT_SEED,
            },
        }
    }
}

impl GridOptions {
    /// The options from their values (see [`OPTIONS`]).
    pub fn from_values(v: &OptionValues) -> Result<Self> {
        let seed = v.u64("seed")?;
        Ok(GridOptions {
            out: v.path("out")?.ok_or_else(|| folder_needed("out"))?,
            episodes: v.u64("episodes")?,
            seed,
            every: v.usize("every")?,
            settings: TrainSettings {
                autoencoder_epochs: v.usize("autoencoder_epochs")?,
                head_epochs: v.usize("head_epochs")?,
                batch: v.usize("batch")?,
                learning_rate: v.f64("learning_rate")?,
                seed,
            },
        })
    }
}

crate::experiment::experiment! {
    /// The experiment, for [`crate::all`].
    BiotacDetectorGrid {
        name: "biotac-detector-grid",
        description: "Paper 004 Table 1: the LSTM detector for l ∈ {16, 32, 48} × f ∈ {50, 33.3, 25} Hz",
        options: OPTIONS,
        typed: GridOptions,
        run: run,
        report: GridReport,
        text: text,
        files: |r| {
            let mut files: Vec<PathBuf> = r.cells.iter().map(|c| c.run.weights.clone()).collect();
            files.push(r.file.clone());
            files
        },
    }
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

/// Train and score every cell, reporting each cell's simulation and epochs to `progress`.
pub fn run(opts: &GridOptions, progress: &ProgressFn<'_>) -> Result<GridReport> {
    check_named(&OPTIONS, "episodes", opts.episodes as f64, &opts.episodes)?;
    check_named(&OPTIONS, "every", opts.every as f64, &opts.every)?;
    opts.settings.validate()?;
    crate::outputs::ready_dir(&opts.out)?;
    let started = Instant::now();
    let mut cells = Vec::new();
    for (a, &window) in WINDOWS.iter().enumerate() {
        for (b, &stride) in STRIDES.iter().enumerate() {
            let run = train_detector(
                &TrainOptions {
                    out: opts.out.join(format!("detector-l{window}-s{stride}.bpk")),
                    episodes: opts.episodes,
                    seed: opts.seed,
                    window,
                    stride,
                    every: opts.every,
                    settings: opts.settings.clone(),
                },
                progress,
            )?;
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
    crate::outputs::write_json(&file, &report)?;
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
