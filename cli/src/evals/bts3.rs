//! `gentlegrip eval bts3`: grasp stability (slipped vs held) from the BioTac SP
//! electrodes of a Shadow hand's three fingers (the BTS3 file, one row per grasp).
//!
//! Two splits, each repeated with seeds 0, 1, …:
//! - **random**: stratified 80/20 of the grasps (the slipped share is kept in both parts);
//! - **objects out**: a seeded 20 % of the objects (rounded) is held out whole, so
//!   the test objects were never touched in training.
//!
//! Two models, on the same splits:
//! - **reference**: a random forest on the 72 raw electrode values (the model
//!   behind the reference figures: scikit-learn's RF on this file gave 92.6 %
//!   random and 89.2 % objects out, its SVM 94.1 % random);
//! - **ours**: the same forest on each finger's electrode *pattern* — the 24 values
//!   z-scored within the finger — plus the finger's mean and spread (78 features).
//!   Raw electrode values carry each object's size and stiffness (how far the skin
//!   is pressed overall); the pattern carries where on the fingertip the load sits
//!   and how it is distributed, which is what distinguishes a grasp about to slip
//!   and transfers to unseen objects.

use anyhow::{Context, Result, bail};
use gentlegrip_datasets::bts3::{Bts3, ELECTRODES, FINGERS, Grasp};
use gentlegrip_forest::{ForestParams, RandomForest};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The reference figures given with the file (scikit-learn): random split RF, SVM;
/// objects-out RF.
pub const REFERENCE: [(&str, &str, f64); 3] = [
    ("random", "random forest", 0.926),
    ("random", "SVM", 0.941),
    ("objects out", "random forest", 0.892),
];

/// Share of the grasps (random) or objects (objects out) held out.
pub const TEST_SHARE: f64 = 0.2;

/// What to run.
#[derive(Debug, Clone)]
pub struct Options {
    /// The BTS3 CSV file.
    pub data: PathBuf,
    /// Repetitions of each split (seeds 0, 1, …).
    pub repeats: u64,
    /// Trees per forest.
    pub trees: usize,
    /// Where to write report.json (none: no file).
    pub out: Option<PathBuf>,
    /// Show a progress bar.
    pub progress: bool,
}

/// The features of one grasp.
pub trait Features {
    /// Feature vector of `g`.
    fn of(g: &Grasp) -> Vec<f64>;
}

/// The 72 raw electrode values.
pub struct RawElectrodes;

impl Features for RawElectrodes {
    fn of(g: &Grasp) -> Vec<f64> {
        g.electrodes.iter().flatten().copied().collect()
    }
}

/// Per finger: the 24 electrodes z-scored within the finger, then their mean and
/// standard deviation (counts).
pub struct ElectrodePattern;

impl Features for ElectrodePattern {
    fn of(g: &Grasp) -> Vec<f64> {
        let mut v = Vec::with_capacity(FINGERS * (ELECTRODES + 2));
        for e in &g.electrodes {
            let n = ELECTRODES as f64;
            let mean = e.iter().sum::<f64>() / n;
            let sd = (e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
            // A finger whose electrodes all read the same has no pattern.
            v.extend(
                e.iter()
                    .map(|x| if sd > 0.0 { (x - mean) / sd } else { 0.0 }),
            );
            v.push(mean);
            v.push(sd);
        }
        v
    }
}

/// Indices of a stratified random split: (train, test), `share` of each class in test.
pub fn stratified_split(labels: &[bool], share: f64, seed: u64) -> (Vec<usize>, Vec<usize>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut train, mut test) = (Vec::new(), Vec::new());
    for class in [false, true] {
        let mut idx: Vec<usize> = (0..labels.len()).filter(|&i| labels[i] == class).collect();
        idx.shuffle(&mut rng);
        let k = (share * idx.len() as f64).round() as usize;
        test.extend_from_slice(&idx[..k]);
        train.extend_from_slice(&idx[k..]);
    }
    train.sort_unstable();
    test.sort_unstable();
    (train, test)
}

/// Indices of a leave-objects-out split and the held-out objects: a seeded
/// `share` of the distinct objects (rounded, at least one) goes to test.
pub fn objects_out_split(
    objects: &[&str],
    share: f64,
    seed: u64,
) -> (Vec<usize>, Vec<usize>, Vec<String>) {
    let mut names: Vec<&str> = objects.to_vec();
    names.sort_unstable();
    names.dedup();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    names.shuffle(&mut rng);
    let k = ((share * names.len() as f64).round() as usize).clamp(1, names.len());
    let held: Vec<String> = names[..k].iter().map(|s| s.to_string()).collect();
    let (test, train): (Vec<usize>, Vec<usize>) =
        (0..objects.len()).partition(|&i| held.iter().any(|h| h == objects[i]));
    (train, test, held)
}

/// Accuracy of a forest fitted on `train` and scored on `test`.
fn score(
    rows: &[Vec<f64>],
    labels: &[usize],
    train: &[usize],
    test: &[usize],
    params: &ForestParams,
) -> Result<f64> {
    let x: Vec<Vec<f64>> = train.iter().map(|&i| rows[i].clone()).collect();
    let y: Vec<usize> = train.iter().map(|&i| labels[i]).collect();
    let forest = RandomForest::fit(&x, &y, 2, params)?;
    let hits = test
        .iter()
        .filter(|&&i| forest.predict(&rows[i]) == labels[i])
        .count();
    Ok(hits as f64 / test.len().max(1) as f64)
}

/// One model on one split kind over the repeats.
#[derive(Debug, Clone, Serialize)]
pub struct SplitResult {
    /// "random" or "objects out".
    pub split: &'static str,
    /// "reference" (raw electrodes) or "ours" (electrode pattern).
    pub model: &'static str,
    /// Accuracy per repeat (seed 0, 1, …).
    pub accuracies: Vec<f64>,
    /// Mean accuracy.
    pub mean: f64,
    /// Standard deviation over the repeats.
    pub sd: f64,
}

/// The evaluation's result.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// The file.
    pub data: String,
    /// Grasps in it.
    pub grasps: usize,
    /// Grasps that slipped.
    pub slipped: usize,
    /// Distinct objects.
    pub objects: usize,
    /// Objects held out per objects-out repeat.
    pub held_out: Vec<Vec<String>>,
    /// Per split and model.
    pub results: Vec<SplitResult>,
    /// Trees per forest.
    pub trees: usize,
    /// Wall time, s.
    pub wall_s: f64,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// Run the evaluation.
pub fn run(opts: &Options) -> Result<Report> {
    if opts.repeats == 0 || opts.trees == 0 {
        bail!("--repeats and --trees must be at least 1");
    }
    let data = Bts3::load(&opts.data)?;
    let labels: Vec<usize> = data.grasps.iter().map(|g| usize::from(g.slipped)).collect();
    let slipped: Vec<bool> = data.grasps.iter().map(|g| g.slipped).collect();
    let objects: Vec<&str> = data.grasps.iter().map(|g| g.object.as_str()).collect();
    let raw: Vec<Vec<f64>> = data.grasps.iter().map(RawElectrodes::of).collect();
    let pattern: Vec<Vec<f64>> = data.grasps.iter().map(ElectrodePattern::of).collect();
    let models: [(&'static str, &Vec<Vec<f64>>); 2] = [("reference", &raw), ("ours", &pattern)];

    let bar = crate::commands::batch::trial_bar((4 * opts.repeats) as usize, opts.progress);
    let started = Instant::now();
    let mut results = Vec::new();
    let mut held_out = Vec::new();
    for split in ["random", "objects out"] {
        let mut per_model = [Vec::new(), Vec::new()];
        for seed in 0..opts.repeats {
            let (train, test) = if split == "random" {
                stratified_split(&slipped, TEST_SHARE, seed)
            } else {
                let (train, test, held) = objects_out_split(&objects, TEST_SHARE, seed);
                held_out.push(held);
                (train, test)
            };
            let params = ForestParams {
                trees: opts.trees,
                seed,
                ..ForestParams::default()
            };
            for (k, (_, rows)) in models.iter().enumerate() {
                per_model[k].push(score(rows, &labels, &train, &test, &params)?);
                bar.inc(1);
            }
        }
        for (k, (model, _)) in models.iter().enumerate() {
            let (mean, sd) = gentlegrip_sim::batch::mean_sd(&per_model[k]);
            results.push(SplitResult {
                split,
                model,
                accuracies: per_model[k].clone(),
                mean,
                sd,
            });
        }
    }
    bar.finish_and_clear();
    let mut report = Report {
        data: data.origin.clone(),
        grasps: data.grasps.len(),
        slipped: slipped.iter().filter(|s| **s).count(),
        objects: data.objects().len(),
        held_out,
        results,
        trees: opts.trees,
        wall_s: started.elapsed().as_secs_f64(),
        files: Vec::new(),
    };
    if let Some(dir) = &opts.out {
        report.files = write_files(dir, &report)?;
    }
    Ok(report)
}

fn write_files(dir: &Path, report: &Report) -> Result<Vec<PathBuf>> {
    let mut out = crate::experiments::OutDir::create(dir)?;
    out.write(
        "report.json",
        serde_json::to_string_pretty(report).context("cannot encode the report")?,
    )?;
    Ok(out.into_files())
}

/// The report as text, with the reference figures beside ours.
pub fn text(report: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: {} grasps ({} slipped) of {} objects; random forest of {} trees; {} repeat(s) per split",
        report.data,
        report.grasps,
        report.slipped,
        report.objects,
        report.trees,
        report.results.first().map_or(0, |r| r.accuracies.len())
    );
    let _ = writeln!(
        s,
        "\n{:<12} {:<42} {:>16} {:>10}",
        "split", "model", "accuracy", "reference"
    );
    for r in &report.results {
        let name = match r.model {
            "reference" => "random forest, raw electrodes (reference)",
            _ => "random forest, electrode pattern (ours)",
        };
        let reference = REFERENCE
            .iter()
            .find(|(split, model, _)| *split == r.split && *model == "random forest")
            .map_or("–".to_string(), |(_, _, a)| format!("{:.1} %", 100.0 * a));
        let lo = r.accuracies.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = r
            .accuracies
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let _ = writeln!(
            s,
            "{:<12} {:<42} {:>7.1} ± {:>4.1} % {:>10}   (seeds: {:.1}–{:.1} %)",
            r.split,
            name,
            100.0 * r.mean,
            100.0 * r.sd,
            reference,
            100.0 * lo,
            100.0 * hi
        );
    }
    let _ = writeln!(
        s,
        "(reference: scikit-learn on the same file, one split each; its SVM: {:.1} % random)",
        100.0 * REFERENCE[1].2
    );
    if let Some(first) = report.held_out.first() {
        let _ = writeln!(s, "objects held out with seed 0: {}", first.join(", "));
    }
    let _ = writeln!(s, "{:.2} s wall", report.wall_s);
    for f in &report.files {
        let _ = writeln!(s, "wrote {}", f.display());
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stratified_split_keeps_the_class_shares() {
        let labels: Vec<bool> = (0..100).map(|i| i % 4 == 0).collect();
        let (train, test) = stratified_split(&labels, 0.2, 3);
        assert_eq!(train.len() + test.len(), 100);
        assert_eq!(test.len(), 20);
        assert_eq!(test.iter().filter(|&&i| labels[i]).count(), 5);
        assert!(test.iter().all(|i| !train.contains(i)));
        assert_ne!(test, stratified_split(&labels, 0.2, 4).1, "seeded");
    }

    #[test]
    fn objects_out_never_shares_an_object() {
        let objects: Vec<&str> = ["a", "b", "c", "d", "e", "a", "b", "c", "d", "e"].to_vec();
        let (train, test, held) = objects_out_split(&objects, 0.2, 1);
        assert_eq!(held.len(), 1);
        assert_eq!(test.len(), 2);
        for &i in &train {
            assert!(!held.iter().any(|h| h == objects[i]));
        }
        for &i in &test {
            assert!(held.iter().any(|h| h == objects[i]));
        }
    }

    #[test]
    fn the_pattern_ignores_a_uniform_offset() {
        let mut g = Grasp {
            object: "x".into(),
            slipped: false,
            electrodes: [[0.0; ELECTRODES]; FINGERS],
        };
        for (f, e) in g.electrodes.iter_mut().enumerate() {
            for (k, v) in e.iter_mut().enumerate() {
                *v = 2000.0 + (k * (f + 1)) as f64;
            }
        }
        let a = ElectrodePattern::of(&g);
        g.electrodes.iter_mut().flatten().for_each(|v| *v += 300.0);
        let b = ElectrodePattern::of(&g);
        assert_eq!(a.len(), 78);
        for f in 0..FINGERS {
            let base = f * (ELECTRODES + 2);
            for k in 0..ELECTRODES {
                assert!((a[base + k] - b[base + k]).abs() < 1e-9);
            }
            assert!((b[base + ELECTRODES] - a[base + ELECTRODES] - 300.0).abs() < 1e-9);
        }
    }
}
