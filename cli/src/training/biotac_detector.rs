//! `gentlegrip train biotac-detector`, `gentlegrip eval biotac-detector` and
//! `gentlegrip experiment biotac-detector-grid`: paper 004's online detection
//! module trained on simulated BioTac episodes ([`super::biotac_data`]).

use super::biotac_data::{self, FEATURES, Windowing};
use anyhow::{Context, Result, bail};
use gentlegrip_lstm_slip_material::files;
use gentlegrip_lstm_slip_material::forward::Inference;
use gentlegrip_lstm_slip_material::model::{Architecture, EVENTS, MATERIALS};
use gentlegrip_lstm_slip_material::train::{self, Dataset, Evaluation, TrainReport, TrainSettings};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Share of the windows held out for testing (paper: 10 %).
pub const TEST_SHARE: f64 = 0.1;

/// What to train.
#[derive(Debug, Clone)]
pub struct TrainOptions {
    /// Where the weights go (`.bpk`; `.json` and `.metrics.json` beside it).
    pub out: PathBuf,
    /// Episodes per object.
    pub episodes: u64,
    /// Seed of the episodes, the split and the training.
    pub seed: u64,
    /// Window length l, samples.
    pub window: usize,
    /// Sensor samples per window step (100 Hz / f).
    pub stride: usize,
    /// A window is cut every this many sensor samples.
    pub every: usize,
    /// Optimiser settings.
    pub settings: TrainSettings,
    /// Show progress bars.
    pub progress: bool,
}

/// Class counts of a dataset.
#[derive(Debug, Clone, Serialize)]
pub struct Composition {
    /// Windows.
    pub windows: usize,
    /// Per contact event.
    pub events: [usize; EVENTS.len()],
    /// Per material.
    pub materials: [usize; MATERIALS.len()],
}

fn composition(d: &Dataset) -> Composition {
    let mut c = Composition {
        windows: d.len(),
        events: [0; EVENTS.len()],
        materials: [0; MATERIALS.len()],
    };
    for i in 0..d.len() {
        c.events[d.events[i]] += 1;
        c.materials[d.materials[i]] += 1;
    }
    c
}

/// What a training run produced.
#[derive(Debug, Clone, Serialize)]
pub struct TrainSummary {
    /// The weights file.
    pub weights: PathBuf,
    /// l, stride and sizes.
    pub window: usize,
    /// Samples per step.
    pub stride: usize,
    /// The optimiser settings.
    pub settings: TrainSettings,
    /// Training windows.
    pub train: Composition,
    /// Test windows.
    pub test: Composition,
    /// Losses per epoch.
    pub losses: TrainReport,
    /// On the training windows.
    pub train_scores: Evaluation,
    /// On the held-out 10 %.
    pub test_scores: Evaluation,
    /// Wall time, s.
    pub wall_s: f64,
}

fn bar(len: u64, show: bool, what: &str) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::new(len);
    if let Ok(style) = ProgressStyle::with_template(
        "{msg:>16} [{bar:30}] {pos}/{len} {elapsed_precise} (eta {eta})",
    ) {
        b.set_style(style.progress_chars("=> "));
    }
    b.set_message(what.to_string());
    b
}

/// Split windows at random into (train, test) with `share` in test.
pub fn split(d: &Dataset, share: f64, seed: u64) -> (Dataset, Dataset) {
    let order = gentlegrip_burn::shuffled(d.len(), seed);
    let k = (share * d.len() as f64).round() as usize;
    let mut test = Dataset::new(d.window, d.features);
    let mut train = Dataset::new(d.window, d.features);
    for (n, &i) in order.iter().enumerate() {
        let target = if n < k { &mut test } else { &mut train };
        target.push(d.window_values(i), d.events[i], d.materials[i]);
    }
    (train, test)
}

fn simulate(episodes: u64, seed: u64, cut: Windowing, progress: bool) -> Result<Dataset> {
    if !(1..=biotac_data::MAX_EPISODES).contains(&episodes) {
        bail!(
            "--episodes {episodes} is outside 1..={}",
            biotac_data::MAX_EPISODES
        );
    }
    let b = bar(12 * episodes, progress, "simulating");
    let data = biotac_data::build(episodes, seed, cut, &|n| b.set_position(n))?;
    b.finish_and_clear();
    Ok(data)
}

/// Build the dataset, train, save, score.
pub fn train_detector(opts: &TrainOptions) -> Result<TrainSummary> {
    if opts.every == 0 {
        bail!("--every must be at least 1");
    }
    // Everything the command line sets is checked before the episodes are simulated.
    Architecture::new(FEATURES, opts.window, opts.stride)
        .validate()
        .map_err(|why| {
            anyhow::anyhow!("--window {} --stride {}: {why}", opts.window, opts.stride)
        })?;
    opts.settings.validate()?;
    let started = Instant::now();
    let cut = Windowing {
        window: opts.window,
        stride: opts.stride,
        every: opts.every,
    };
    let data = simulate(opts.episodes, opts.seed, cut, opts.progress)?;
    tracing::info!(
        "simulated {} windows in {:.1} s",
        data.len(),
        started.elapsed().as_secs_f64()
    );
    let (train_set, test_set) = split(&data, TEST_SHARE, opts.seed);
    let mut arch = Architecture::new(FEATURES, opts.window, opts.stride);
    let s = &opts.settings;
    let b = bar(
        (s.autoencoder_epochs + s.head_epochs) as u64,
        opts.progress,
        "training",
    );
    let trained = train::train(&mut arch, &train_set, s, &mut |stage, _, _, loss| {
        b.set_message(format!("{stage} {loss:.4}"));
        b.inc(1);
    });
    b.finish_and_clear();
    let (net, losses) = trained.with_context(|| {
        format!(
            "training for {} failed; nothing was written",
            opts.out.display()
        )
    })?;
    let mut inference =
        Inference::new(&arch, &net).context("the trained encoder has no forget gate")?;
    files::save(&arch, net, &opts.out)?;
    let summary = TrainSummary {
        weights: opts.out.clone(),
        window: opts.window,
        stride: opts.stride,
        settings: s.clone(),
        train: composition(&train_set),
        test: composition(&test_set),
        losses,
        train_scores: train::evaluate(&mut inference, &train_set),
        test_scores: train::evaluate(&mut inference, &test_set),
        wall_s: started.elapsed().as_secs_f64(),
    };
    let metrics = opts.out.with_extension("metrics.json");
    std::fs::write(
        &metrics,
        serde_json::to_string_pretty(&summary).context("cannot encode the metrics")?,
    )
    .with_context(|| format!("cannot write {}", metrics.display()))?;
    Ok(summary)
}

/// Score trained weights on fresh simulated episodes (seeds the training never used).
pub fn eval_detector(
    weights: &Path,
    episodes: u64,
    seed: u64,
    every: usize,
    progress: bool,
) -> Result<(Architecture, Composition, Evaluation)> {
    let (arch, net) = files::load(weights)?;
    let mut inference =
        Inference::new(&arch, &net).context("the trained encoder has no forget gate")?;
    let cut = Windowing {
        window: arch.window,
        stride: arch.stride,
        every: every.max(1),
    };
    let data = simulate(episodes, seed, cut, progress)?;
    let scores = train::evaluate(&mut inference, &data);
    Ok((arch, composition(&data), scores))
}

fn matrix<const N: usize>(s: &mut String, names: &[&str; N], m: &[[usize; N]; N]) {
    let _ = write!(s, "{:>14}", "truth \\ pred");
    for n in names {
        let _ = write!(s, " {n:>11}");
    }
    let _ = writeln!(s);
    for (name, row) in names.iter().zip(m) {
        let _ = write!(s, "{name:>14}");
        for v in row {
            let _ = write!(s, " {v:>11}");
        }
        let _ = writeln!(s);
    }
}

/// Accuracy and both confusion matrices as text.
pub fn evaluation_text(title: &str, c: &Composition, e: &Evaluation) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{title}: {} windows (events {:?}, materials {:?})",
        c.windows, c.events, c.materials
    );
    let _ = writeln!(
        s,
        "  contact event accuracy {:.1} %, material accuracy {:.1} %",
        100.0 * e.event_accuracy,
        100.0 * e.material_accuracy
    );
    matrix(&mut s, &EVENTS, &e.event_confusion);
    matrix(&mut s, &MATERIALS, &e.material_confusion);
    s
}

/// A training run as text.
pub fn train_text(t: &TrainSummary) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "trained l = {}, f = {:.1} Hz, {} + {} epochs, batch {}, learning rate {:e}",
        t.window,
        100.0 / t.stride as f64,
        t.settings.autoencoder_epochs,
        t.settings.head_epochs,
        t.settings.batch,
        t.settings.learning_rate
    );
    let last = |v: &[f64]| v.last().copied().unwrap_or(f64::NAN);
    let first = |v: &[f64]| v.first().copied().unwrap_or(f64::NAN);
    let _ = writeln!(
        s,
        "reconstruction loss {:.4} → {:.4}; classification loss {:.4} → {:.4}",
        first(&t.losses.reconstruction),
        last(&t.losses.reconstruction),
        first(&t.losses.classification),
        last(&t.losses.classification)
    );
    s.push_str(&evaluation_text(
        "training windows",
        &t.train,
        &t.train_scores,
    ));
    s.push_str(&evaluation_text("held-out 10 %", &t.test, &t.test_scores));
    let _ = writeln!(s, "wrote {} ({:.1} s)", t.weights.display(), t.wall_s);
    s
}
