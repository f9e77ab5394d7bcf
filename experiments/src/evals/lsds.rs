//! The LSDS slip-detection evaluation (`gentlegrip eval lsds`): slip vs no
//! slip from paper 002's 13 GelSight marker features of one frame, on the
//! authors' public files (`slip_detection/{Grasp,NoSlip,Slip}`; Grasp and
//! NoSlip are no slip).
//!
//! Two splits:
//! - **random**: a seeded 25 % of all rows held out, the authors' split. It is
//!   leaky: neighbouring frames are nearly identical, so a test row's
//!   neighbours are in training;
//! - **blocked**: each file's first 80 % of rows train and its last 20 % test,
//!   so no frame is shared across the cut.
//!
//! Two models, with the authors' settings:
//! - a random forest (`gentlegrip-forest`: 40 trees, depth 20, 3 features per
//!   split, leaf 5, split 10, bootstrap);
//! - gradient-boosted trees (`gentlegrip-boosting`: 115 stages, depth 9, min
//!   split 450, learning rate 0.1), equal to scikit-learn's on fixtures.
//!
//! Both again on the **rate features** only ([`RATE_FEATURES`]: the mean
//! velocity and every `delta_` column), the features a static grasp keeps at
//! zero however firmly it presses. The level features (entropy, divergence,
//! curl, angle, area) grow with grip force as well as with slip. This subset
//! was chosen before it was run, from that argument and not from its score:
//! in the blocked split, the no-slip errors fall on the end of the Grasp
//! recording, pressed harder than any no-slip row in training.
//!
//! The reference figures were measured with scikit-learn 1.9.1 on the same
//! files ([`REFERENCE`]).

use crate::error::{ExperimentError, Result};
use crate::experiment::{Progress, ProgressFn};
use gentlegrip_boosting::{BoostingParams, GradientBoosting};
use gentlegrip_datasets::lsds::SlipDetectionFile;
use gentlegrip_forest::{ForestParams, RandomForest};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Reference accuracies (scikit-learn, the authors' settings, the same files):
/// (split, model, accuracy). The random-split figures are the (one
/// draw of the split); the blocked ones are deterministic given the files.
pub const REFERENCE: [(&str, &str, f64); 4] = [
    ("random", "random forest", 0.999),
    ("random", "gradient boosting", 1.0),
    ("blocked", "random forest", 0.896),
    ("blocked", "gradient boosting", 0.893),
];

/// The rate features' columns (of [`gentlegrip_datasets::lsds::FEATURES`]):
/// vx, vy, V_net, delta_entropy, delta_div, delta_curl, delta_theta, delta_area.
pub const RATE_FEATURES: [usize; 8] = [0, 1, 2, 4, 6, 8, 10, 12];

/// Share of rows held out by the random split.
pub const RANDOM_TEST_SHARE: f64 = 0.25;
/// Share of each file's rows that trains in the blocked split (its first rows).
pub const BLOCKED_TRAIN_SHARE: f64 = 0.8;

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The LSDS folder (holding `slip_detection/`) or its `slip_detection` folder.
    pub data: PathBuf,
    /// Seed of the random split and of the models.
    pub seed: u64,
    /// Folder for report.json (none: nothing written).
    pub out: Option<PathBuf>,
}

/// One file's test rows under one model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileScore {
    /// The class folder.
    pub folder: String,
    /// The file.
    pub file: PathBuf,
    /// Whether its rows are slip.
    pub slip: bool,
    /// Its rows in the test set.
    pub test_rows: usize,
    /// Those predicted slip.
    pub predicted_slip: usize,
    /// Those predicted right.
    pub correct: usize,
}

/// One model on one split.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelScore {
    /// The model.
    pub model: String,
    /// Accuracy over the test rows.
    pub accuracy: f64,
    /// The reference figure, where there is one.
    pub reference: Option<f64>,
    /// Per file: the confusion of its rows.
    pub files: Vec<FileScore>,
}

/// One split.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SplitScore {
    /// `random` or `blocked`.
    pub split: String,
    /// Rows that trained.
    pub train_rows: usize,
    /// Rows that tested.
    pub test_rows: usize,
    /// Both models.
    pub models: Vec<ModelScore>,
}

/// The evaluation's report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The folder read.
    pub data: PathBuf,
    /// The seed.
    pub seed: u64,
    /// Both splits.
    pub splits: Vec<SplitScore>,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// The authors' random-forest settings.
pub fn forest_params(seed: u64) -> ForestParams {
    ForestParams {
        trees: 40,
        max_features: Some(3),
        min_samples_leaf: 5,
        min_samples_split: 10,
        max_depth: Some(20),
        seed,
    }
}

/// The authors' gradient-boosting settings.
pub fn boosting_params(seed: u64) -> BoostingParams {
    BoostingParams {
        stages: 115,
        learning_rate: 0.1,
        max_depth: 9,
        min_samples_split: 450,
        min_samples_leaf: 1,
        seed,
    }
}

/// (file index, row index) of every row, split into train and test.
type Split = (Vec<(usize, usize)>, Vec<(usize, usize)>);

fn random_split(files: &[SlipDetectionFile], seed: u64) -> Split {
    let mut all: Vec<(usize, usize)> = files
        .iter()
        .enumerate()
        .flat_map(|(f, file)| (0..file.rows.len()).map(move |r| (f, r)))
        .collect();
    all.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    let test = (all.len() as f64 * RANDOM_TEST_SHARE).round() as usize;
    let train = all.split_off(test);
    (train, all)
}

fn blocked_split(files: &[SlipDetectionFile]) -> Split {
    let (mut train, mut test) = (Vec::new(), Vec::new());
    for (f, file) in files.iter().enumerate() {
        let cut = (file.rows.len() as f64 * BLOCKED_TRAIN_SHARE) as usize;
        train.extend((0..cut).map(|r| (f, r)));
        test.extend((cut..file.rows.len()).map(|r| (f, r)));
    }
    (train, test)
}

fn fit_error(what: String, e: impl std::error::Error + Send + Sync + 'static) -> ExperimentError {
    ExperimentError::Fit {
        what,
        source: Box::new(e),
    }
}

/// One model's score from its slip calls on the `test` rows, in their order.
fn model_score(
    files: &[SlipDetectionFile],
    split: &str,
    test: &[(usize, usize)],
    model: String,
    says_slip: impl Iterator<Item = bool>,
) -> ModelScore {
    let mut per_file: Vec<FileScore> = files
        .iter()
        .map(|f| FileScore {
            folder: f.folder.clone(),
            file: f.path.clone(),
            slip: f.slip,
            test_rows: 0,
            predicted_slip: 0,
            correct: 0,
        })
        .collect();
    for (&(f, _), slip) in test.iter().zip(says_slip) {
        let s = &mut per_file[f];
        s.test_rows += 1;
        s.predicted_slip += usize::from(slip);
        s.correct += usize::from(slip == files[f].slip);
    }
    let correct: usize = per_file.iter().map(|s| s.correct).sum();
    ModelScore {
        reference: REFERENCE
            .iter()
            .find(|(s, m, _)| *s == split && *m == model)
            .map(|r| r.2),
        model,
        accuracy: correct as f64 / test.len().max(1) as f64,
        files: per_file,
    }
}

/// Score both models, on all features and on the rates, on one split.
fn score(
    files: &[SlipDetectionFile],
    split: &str,
    (train, test): &Split,
    seed: u64,
) -> Result<SplitScore> {
    let rows = |set: &[(usize, usize)], cols: &[usize]| -> Vec<Vec<f64>> {
        set.iter()
            .map(|&(f, r)| cols.iter().map(|&c| files[f].rows[r][c]).collect())
            .collect()
    };
    let labels = |set: &[(usize, usize)]| -> Vec<usize> {
        set.iter()
            .map(|&(f, _)| usize::from(files[f].slip))
            .collect()
    };
    let all: Vec<usize> = (0..13).collect();
    let y = labels(train);
    let mut models = Vec::new();
    for (suffix, cols) in [("", all.as_slice()), (" (rates)", RATE_FEATURES.as_slice())] {
        let (x, x_test) = (rows(train, cols), rows(test, cols));
        let forest = RandomForest::fit(&x, &y, 2, &forest_params(seed))
            .map_err(|e| fit_error(format!("random forest{suffix}, {split} split"), e))?;
        let boosting = GradientBoosting::fit(&x, &y, &boosting_params(seed))
            .map_err(|e| fit_error(format!("gradient boosting{suffix}, {split} split"), e))?;
        let forest_says = x_test.iter().map(|r| forest.predict(r) == 1);
        models.push(model_score(
            files,
            split,
            test,
            format!("random forest{suffix}"),
            forest_says,
        ));
        let boosting_says = x_test.iter().map(|r| boosting.predict(r) == 1);
        models.push(model_score(
            files,
            split,
            test,
            format!("gradient boosting{suffix}"),
            boosting_says,
        ));
    }
    Ok(SplitScore {
        split: split.into(),
        train_rows: train.len(),
        test_rows: test.len(),
        models,
    })
}

/// Run the evaluation.
pub fn run(opts: &Options, progress: &ProgressFn<'_>) -> Result<Report> {
    if let Some(dir) = &opts.out {
        crate::outputs::ready_dir(dir)?;
    }
    let files = SlipDetectionFile::load_all(&opts.data)?;
    let splits: [(&str, Split); 2] = [
        ("random", random_split(&files, opts.seed)),
        ("blocked", blocked_split(&files)),
    ];
    let mut scores = Vec::new();
    for (k, (name, split)) in splits.iter().enumerate() {
        progress(Progress {
            done: k as u64,
            total: 2,
            label: "splits",
            detail: name,
        });
        scores.push(score(&files, name, split, opts.seed)?);
    }
    progress(Progress {
        done: 2,
        total: 2,
        label: "splits",
        detail: "",
    });
    let mut report = Report {
        data: opts.data.clone(),
        seed: opts.seed,
        splits: scores,
        files: Vec::new(),
    };
    if let Some(dir) = &opts.out {
        report.files = crate::outputs::report_only(dir, &report)?;
    }
    Ok(report)
}

/// The report as text: accuracy beside the reference, and where the errors are.
pub fn text(report: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "LSDS slip detection ({}), seed {}",
        report.data.display(),
        report.seed
    );
    for split in &report.splits {
        let _ = writeln!(
            s,
            "  {} split: {} rows train, {} test",
            split.split, split.train_rows, split.test_rows
        );
        for m in &split.models {
            let reference = m.reference.map_or(String::new(), |r| {
                format!("   (scikit-learn: {:.1} %)", 100.0 * r)
            });
            let _ = writeln!(
                s,
                "    {:<26} {:.1} %{reference}",
                m.model,
                100.0 * m.accuracy
            );
            for f in &m.files {
                let _ = writeln!(
                    s,
                    "      {:<7} {:>4} test rows, {:>4} predicted slip, {:>4} right",
                    f.folder, f.test_rows, f.predicted_slip, f.correct
                );
            }
        }
    }
    for f in &report.files {
        let _ = writeln!(s, "  wrote {}", f.display());
    }
    s
}
