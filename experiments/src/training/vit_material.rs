//! Paper 002's ViT classifier (hard / deformable) trained and scored on
//! simulated GelSight frames: the library behind `gentlegrip train
//! vit-material` and `gentlegrip eval vit-material` (the network and its
//! training are `gentlegrip-vit`'s).
//!
//! The data, fixed before the first run:
//! - **Objects**: the 20 of catalog `vit-train` (10 hard, 10 deformable) and
//!   the 10 of `vit-unseen` (5 + 5, among them the paper's steel rod, PVC
//!   pipe, thread roll and Velcro roll); each object's `class` is its label.
//! - **Protocol** (§4.2.1): scenario `vit-press` — the object held still
//!   between the jaws; from first touch the `position_steps` target closes
//!   10 times by 0.1 mm (ours: the paper gives no step), 12 s apart.
//! - **Frames**: the finger-0 GelSight Mini frame (320 × 240, the sensor's
//!   default model and renderer) at `frames_per_step` instants evenly spread
//!   over each step's 12 s, steps 1–10 (the touch itself, step 0, shows the
//!   gel nearly untouched and is left out: ours); resized and centre-cropped
//!   to 224 × 224 as in the control loop. The paper recorded every frame of
//!   its runs; 2 frames a step (20 per object) keep the default CPU training
//!   inside 20 minutes on 2 cores.
//! - **Splits**: the training objects' frames split at random, a fifth held
//!   out: its accuracy is the paper's 92.4 % "validation on train objects",
//!   **leaky** (frames of one object on both sides). The unseen objects'
//!   frames are the honest test (paper: 77.4 %; the authors' notebook 74.8 %).

use crate::error::{ExperimentError, Result};
use crate::experiment::ProgressFn;
use gentlegrip_core::{PipelineConfig, Time};
use gentlegrip_gelsight::{GelRenderer, GelSightModel};
use gentlegrip_sim::batch::{PipelineSource, TrialSpec, run_trials_indexed, trial_seed};
use gentlegrip_sim::{Catalog, Scenario, SimRun};
use gentlegrip_vit::file::{Header, header_path, load, save};
use gentlegrip_vit::image::{FrameResizer, resized_bytes};
use gentlegrip_vit::train::{self, Sample, Settings};
use gentlegrip_vit::{Vit, VitArchitecture, VitForward};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The training objects' catalog.
pub const TRAIN_CATALOG: &str = "vit-train";
/// The unseen objects' catalog.
pub const UNSEEN_CATALOG: &str = "vit-unseen";
/// The data-collection scenario.
pub const SCENARIO: &str = "vit-press";
/// The labels, in the logits' order.
pub const LABELS: [&str; 2] = ["hard", "deformable"];
/// Steps recorded per object (the paper's ten).
pub const STEPS: usize = 10;
/// Seconds per step (the paper's 12 s).
pub const STEP_S: f64 = 12.0;
/// Closing per step, m (ours).
pub const STEP_M: f64 = 1e-4;
/// Share of the training objects' frames held out (the leaky split).
pub const HELD_OUT: f64 = 0.2;
/// The paper's figures: leaky validation, unseen objects, the authors' notebook.
pub const PAPER_ACCURACY_PCT: (f64, f64, f64) = (92.41, 77.4, 74.8);

/// What to simulate and train.
#[derive(Debug, Clone)]
pub struct Options {
    /// Frames per step and object (default 2).
    pub frames_per_step: usize,
    /// Runs per object (each its own seed: camera noise, trial variation).
    pub runs_per_object: usize,
    /// Seed of the runs, the split and the network.
    pub seed: u64,
    /// The network's sizes (the paper's by default).
    pub architecture: VitArchitecture,
    /// Training settings (the authors' by default).
    pub settings: Settings,
    /// The weights file to write (its `.json` header and `.metrics.json` beside it).
    pub out: PathBuf,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            frames_per_step: 2,
            runs_per_object: 1,
            seed: 1,
            architecture: VitArchitecture::default(),
            settings: Settings::default(),
            out: PathBuf::from("models/vit-material.bpk"),
        }
    }
}

/// One object's recorded frames.
#[derive(Debug, Clone)]
pub struct ObjectFrames {
    /// The object's name.
    pub object: String,
    /// Its label index.
    pub label: usize,
    /// The frames, 224 × 224 RGB bytes.
    pub frames: Vec<Vec<u8>>,
    /// The true grip force at each frame, N.
    pub forces_n: Vec<f64>,
}

/// Accuracy and confusion of a set of frames.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scores {
    /// Frames scored.
    pub frames: usize,
    /// Share classified right, %.
    pub accuracy_pct: f64,
    /// confusion[true][predicted], in the labels' order.
    pub confusion: [[usize; 2]; 2],
    /// Mean top probability (the confidence C), over the frames.
    pub mean_confidence: f64,
}

/// One unseen object's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObjectScore {
    /// The object.
    pub object: String,
    /// Its true label.
    pub label: String,
    /// Frames classified right, %.
    pub accuracy_pct: f64,
    /// Mean probability of its own class.
    pub mean_probability: f64,
}

/// What training produced.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Frames trained on.
    pub train_frames: usize,
    /// The leaky random-frame split's held-out frames (training objects).
    pub leaky_validation: Scores,
    /// The unseen objects' frames.
    pub unseen: Scores,
    /// Per unseen object.
    pub unseen_objects: Vec<ObjectScore>,
    /// Loss on the training frames after training (unaugmented).
    pub train_loss: f64,
    /// The paper's (leaky, unseen, notebook) accuracies, %.
    pub paper_accuracy_pct: (f64, f64, f64),
    /// The settings.
    pub settings: Settings,
    /// The sizes.
    pub architecture: VitArchitecture,
    /// Seconds simulating, training and scoring.
    pub wall_s: (f64, f64, f64),
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// The data pipeline: a GelSight with its load cell on each jaw (small
/// frames: the training frames are rendered apart at full size), the
/// position staircase.
fn data_pipeline() -> Result<PipelineConfig> {
    let text = format!(
        r#"name = "vit-material-data"
description = "paper 002 §4.2.1: ten position steps 12 s apart from first touch"
control_rate_hz = 50.0
[sensor]
type = "sim_gelsight"
width_px = 80
height_px = 60
load_cell_rate_hz = 50.0
markers = "true"
[[estimators]]
type = "taxel_force"
combine = "mean"
contact_threshold_n = 0.1
[target]
type = "position_steps"
step_m = {STEP_M}
steps = {STEPS}
interval_s = {STEP_S}
touch_force_n = 0.2
[controller]
type = "force_to_position"
gain_m_per_n_s = 0.002
approach_speed_m_per_s = 0.02
[actuator]
type = "sim_parallel_jaw"
max_command_rate_hz = 50.0
[supervisor]
max_force_n = 20.0
max_speed_m_per_s = 0.05
stale_after_s = 0.2
"#
    );
    Ok(PipelineConfig::from_toml(
        &text,
        "<vit-material data pipeline>",
    )?)
}

/// The label index of a catalog class.
fn label_of(class: &str, object: &str) -> Result<usize> {
    LABELS.iter().position(|l| *l == class).ok_or_else(|| {
        ExperimentError::data(
            "the ViT catalogs",
            format!("object `{object}` has class `{class}`, not one of {LABELS:?}"),
        )
    })
}

/// Record one run's frames: find the first touch, then render finger 0 at
/// the chosen instants of steps 1–10.
fn record(
    mut run: SimRun,
    frames_per_step: usize,
    seed: u64,
) -> std::result::Result<(Vec<Vec<u8>>, Vec<f64>), String> {
    let model = GelSightModel::default();
    let mut renderer = GelRenderer::new(&model, seed);
    let resizer =
        FrameResizer::new(model.width_px, model.height_px, 224).map_err(|e| e.to_string())?;
    let mut rgb = vec![0u8; renderer.frame_bytes()];
    let mut markers = vec![[0.0; 2]; model.markers_per_finger()];
    let mut touch: Option<Time> = None;
    let mut instants: Vec<Time> = Vec::new();
    let (mut frames, mut forces) = (Vec::new(), Vec::new());
    while !run.finished() {
        run.step();
        let truth = *run.truth();
        if touch.is_none() && truth.grip_force_n[0] > 0.0 {
            let t0 = truth.now;
            touch = Some(t0);
            // Instants j/n of the way through each step (the last just before
            // the next step), steps 1..=10.
            instants = (1..=STEPS)
                .flat_map(|k| {
                    (1..=frames_per_step).map(move |j| {
                        let into = STEP_S * (j as f64 / frames_per_step as f64) - 0.05;
                        t0 + Time::from_secs_f64(STEP_S * k as f64 + into)
                    })
                })
                .collect();
            instants.reverse();
        }
        while instants.last().is_some_and(|&t| truth.now >= t) {
            instants.pop();
            let contact = run.contacts().fingers[0];
            renderer
                .render(&contact, &mut rgb, &mut markers)
                .map_err(|e| e.to_string())?;
            frames.push(resized_bytes(&resizer, &rgb).map_err(|e| e.to_string())?);
            forces.push(truth.grip_force_n[0]);
        }
    }
    if touch.is_none() {
        return Err(format!("the jaws never touched `{}`", run.object().name));
    }
    if !instants.is_empty() {
        return Err(format!(
            "the scenario ended {} frames early on `{}`",
            instants.len(),
            run.object().name
        ));
    }
    Ok((frames, forces))
}

/// Simulate every object of `catalog`, `opts.runs_per_object` times.
pub fn simulate(
    catalog: &str,
    opts: &Options,
    progress: &ProgressFn<'_>,
) -> Result<Vec<ObjectFrames>> {
    if !(1..=12).contains(&opts.frames_per_step) || !(1..=20).contains(&opts.runs_per_object) {
        return Err(ExperimentError::invalid(
            "frames_per_step",
            "frames per step must be in 1..=12 and runs per object in 1..=20",
        ));
    }
    let catalog = Catalog::builtin(catalog)?;
    let scenario = Arc::new(Scenario::builtin(SCENARIO)?);
    let pipeline = Arc::new(PipelineSource {
        origin: "<vit-material data pipeline>".into(),
        config: data_pipeline()?,
    });
    let mut specs = Vec::new();
    let mut labels = Vec::new();
    for (i, object) in catalog.objects.iter().enumerate() {
        let label = label_of(&object.class, &object.name)?;
        for r in 0..opts.runs_per_object {
            labels.push((object.name.clone(), label));
            specs.push(TrialSpec {
                pipeline: Arc::clone(&pipeline),
                object: object.clone(),
                scenario: Arc::clone(&scenario),
                seed: trial_seed(opts.seed, (i * opts.runs_per_object + r) as u64),
            });
        }
    }
    let report = super::simulation_reporter(progress);
    report(0, specs.len());
    let fps = opts.frames_per_step;
    let runs = run_trials_indexed(&specs, &report, |i, run| record(run, fps, specs[i].seed))?;
    let mut out: Vec<ObjectFrames> = Vec::new();
    for ((name, label), run) in labels.into_iter().zip(runs) {
        let (frames, forces) =
            run.map_err(|why| ExperimentError::data("the simulated GelSight frames", why))?;
        match out.last_mut() {
            Some(o) if o.object == name => {
                o.frames.extend(frames);
                o.forces_n.extend(forces);
            }
            _ => out.push(ObjectFrames {
                object: name,
                label,
                frames,
                forces_n: forces,
            }),
        }
    }
    Ok(out)
}

/// Classify each frame: (predicted label, probabilities).
fn classify(fwd: &mut VitForward, frames: &[&[u8]]) -> Result<Vec<(usize, [f64; 2])>> {
    let side = 224;
    let px = side * side;
    let mut input = vec![0.0f32; 3 * px];
    let mut logits = [0.0f32; 2];
    frames
        .iter()
        .map(|rgb| {
            if rgb.len() != 3 * px {
                return Err(ExperimentError::data(
                    "a ViT frame",
                    format!("{} bytes, not 224 × 224 RGB", rgb.len()),
                ));
            }
            gentlegrip_vit::image::bytes_to_channel_major(rgb, &mut input);
            fwd.forward(&input, &mut logits)
                .map_err(|e| ExperimentError::data("the ViT", e.to_string()))?;
            let mut p = [0.0; 2];
            gentlegrip_vit::softmax(&logits, &mut p);
            Ok((usize::from(p[1] > p[0]), p))
        })
        .collect()
}

fn scores(truth: &[usize], predicted: &[(usize, [f64; 2])]) -> Scores {
    let mut confusion = [[0usize; 2]; 2];
    let mut confidence = 0.0;
    for (&t, (p, probs)) in truth.iter().zip(predicted) {
        confusion[t][*p] += 1;
        confidence += probs[0].max(probs[1]);
    }
    let n = truth.len().max(1) as f64;
    Scores {
        frames: truth.len(),
        accuracy_pct: 100.0 * (confusion[0][0] + confusion[1][1]) as f64 / n,
        confusion,
        mean_confidence: confidence / n,
    }
}

/// The random-frame split of the training objects: (fit, held out) sample indices.
fn leaky_split(n: usize, seed: u64) -> (Vec<usize>, Vec<usize>) {
    let order = gentlegrip_burn::shuffled(n, seed ^ 0x1EA4_5911);
    let held = ((n as f64 * HELD_OUT).round() as usize).clamp(1, n.saturating_sub(1).max(1));
    let (test, fit) = order.split_at(held);
    (fit.to_vec(), test.to_vec())
}

/// Score the unseen objects with `fwd`.
fn score_unseen(
    fwd: &mut VitForward,
    unseen: &[ObjectFrames],
) -> Result<(Scores, Vec<ObjectScore>)> {
    let mut truth = Vec::new();
    let mut predicted = Vec::new();
    let mut per_object = Vec::new();
    for o in unseen {
        let frames: Vec<&[u8]> = o.frames.iter().map(Vec::as_slice).collect();
        let p = classify(fwd, &frames)?;
        let right = p.iter().filter(|(l, _)| *l == o.label).count();
        per_object.push(ObjectScore {
            object: o.object.clone(),
            label: LABELS[o.label].to_string(),
            accuracy_pct: 100.0 * right as f64 / p.len().max(1) as f64,
            mean_probability: p.iter().map(|(_, q)| q[o.label]).sum::<f64>()
                / p.len().max(1) as f64,
        });
        truth.extend(std::iter::repeat_n(o.label, p.len()));
        predicted.extend(p);
    }
    Ok((scores(&truth, &predicted), per_object))
}

/// Simulate both catalogs, train on the training objects (less the leaky
/// hold-out), save, and score.
pub fn train_vit(opts: &Options, progress: &ProgressFn<'_>) -> Result<Report> {
    crate::outputs::ready_file(&opts.out)?;
    if let Some(why) = opts.architecture.problem() {
        return Err(ExperimentError::invalid("architecture", why));
    }
    if opts.architecture.classes != LABELS.len() || opts.architecture.image_size != 224 {
        return Err(ExperimentError::invalid(
            "architecture",
            "the frames are 224 × 224 and the classes hard and deformable",
        ));
    }
    let started = std::time::Instant::now();
    let seen = simulate(TRAIN_CATALOG, opts, progress)?;
    let unseen = simulate(UNSEEN_CATALOG, opts, progress)?;
    let simulated_s = started.elapsed().as_secs_f64();
    let samples: Vec<Sample> = seen
        .iter()
        .flat_map(|o| {
            o.frames.iter().map(|f| Sample {
                rgb: f.clone(),
                label: o.label,
            })
        })
        .collect();
    if samples.len() < 2 {
        return Err(ExperimentError::data(
            "the simulated GelSight frames",
            "fewer than two training frames: nothing to split",
        ));
    }
    let (fit_idx, held_idx) = leaky_split(samples.len(), opts.seed);
    let fit: Vec<Sample> = fit_idx.iter().map(|&i| samples[i].clone()).collect();
    let settings = Settings {
        seed: opts.seed,
        ..opts.settings.clone()
    };
    // Batches, not epochs, are the steps of this bar: an epoch takes minutes.
    let report_batch = super::epoch_reporter(progress);
    let fit_error = |e: gentlegrip_vit::VitError| ExperimentError::Fit {
        what: "the ViT".into(),
        source: Box::new(e),
    };
    let vit =
        train::train(&opts.architecture, &fit, &settings, &report_batch).map_err(fit_error)?;
    let trained_s = started.elapsed().as_secs_f64() - simulated_s;
    let header = Header {
        architecture: opts.architecture,
        labels: LABELS.iter().map(|s| s.to_string()).collect(),
    };
    save(&vit, &header, &opts.out).map_err(fit_error)?;
    let mut fwd = VitForward::of(&vit);
    let held_frames: Vec<&[u8]> = held_idx
        .iter()
        .map(|&i| samples[i].rgb.as_slice())
        .collect();
    let held_truth: Vec<usize> = held_idx.iter().map(|&i| samples[i].label).collect();
    let leaky = scores(&held_truth, &classify(&mut fwd, &held_frames)?);
    let (unseen_scores, unseen_objects) = score_unseen(&mut fwd, &unseen)?;
    let train_loss = train::loss(&vit, &opts.architecture, &fit).map_err(fit_error)?;
    let scored_s = started.elapsed().as_secs_f64() - simulated_s - trained_s;
    let metrics = opts.out.with_extension("metrics.json");
    let report = Report {
        train_frames: fit.len(),
        leaky_validation: leaky,
        unseen: unseen_scores,
        unseen_objects,
        train_loss,
        paper_accuracy_pct: PAPER_ACCURACY_PCT,
        settings,
        architecture: opts.architecture,
        wall_s: (simulated_s, trained_s, scored_s),
        files: vec![opts.out.clone(), header_path(&opts.out), metrics.clone()],
    };
    crate::outputs::write_json(&metrics, &report)?;
    Ok(report)
}

/// What `eval vit-material` reports: a saved model on fresh runs of the unseen objects.
#[derive(Debug, Clone, Serialize)]
pub struct EvalReport {
    /// The unseen objects' frames.
    pub unseen: Scores,
    /// Per unseen object.
    pub unseen_objects: Vec<ObjectScore>,
    /// The paper's (leaky, unseen, notebook) accuracies, %.
    pub paper_accuracy_pct: (f64, f64, f64),
}

/// Score the model at `weights` on the unseen objects, simulated with `opts`'s
/// seed and frames (a seed other than the training one gives fresh frames).
pub fn eval_vit(weights: &Path, opts: &Options, progress: &ProgressFn<'_>) -> Result<EvalReport> {
    let (vit, header): (Vit, Header) =
        load(weights).map_err(|e| ExperimentError::data("the ViT", e.to_string()))?;
    if header.labels != LABELS {
        return Err(ExperimentError::data(
            weights.display().to_string(),
            format!("labels {:?}, expected {LABELS:?}", header.labels),
        ));
    }
    let unseen = simulate(UNSEEN_CATALOG, opts, progress)?;
    let mut fwd = VitForward::of(&vit);
    let (unseen, unseen_objects) = score_unseen(&mut fwd, &unseen)?;
    Ok(EvalReport {
        unseen,
        unseen_objects,
        paper_accuracy_pct: PAPER_ACCURACY_PCT,
    })
}

/// The report as text: accuracies beside the paper's, the confusion matrix,
/// each unseen object.
pub fn text(unseen: &Scores, objects: &[ObjectScore], leaky: Option<&Scores>) -> String {
    use std::fmt::Write as _;
    let (p_leaky, p_unseen, p_notebook) = PAPER_ACCURACY_PCT;
    let mut s = String::new();
    if let Some(l) = leaky {
        let _ = writeln!(
            s,
            "random-frame split of the training objects (LEAKY: one object's frames on both sides): {:.1} % of {} frames (paper: {p_leaky} %)",
            l.accuracy_pct, l.frames
        );
    }
    let _ = writeln!(
        s,
        "unseen objects: {:.1} % of {} frames (paper: {p_unseen} %; the authors' notebook {p_notebook} %), mean confidence {:.3}",
        unseen.accuracy_pct, unseen.frames, unseen.mean_confidence
    );
    let c = unseen.confusion;
    let _ = writeln!(s, "  confusion (rows true, columns predicted):");
    let _ = writeln!(s, "                hard  deformable");
    let _ = writeln!(s, "    hard        {:>4}  {:>10}", c[0][0], c[0][1]);
    let _ = writeln!(s, "    deformable  {:>4}  {:>10}", c[1][0], c[1][1]);
    for o in objects {
        let _ = writeln!(
            s,
            "  {:<14} {:<10} {:>5.1} % right, mean p(own class) {:.3}",
            o.object, o.label, o.accuracy_pct, o.mean_probability
        );
    }
    s
}
