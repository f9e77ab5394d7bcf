//! Paper 003's visuotactile model ψ trained on simulated grasps: the library
//! behind `gentlegrip train firm-grasp` (the network and its training are
//! `gentlegrip-visuotactile`'s).
//!
//! The data, fixed before the first run (all ours; the paper's 200k
//! sequences come from a simulator and protocol it describes only briefly):
//! - **Objects**: half drawn from the class priors (a class uniformly, then
//!   its instance, as `experiment firm-grasp` draws), half with E, m, μ and τ
//!   from a Latin hypercube, log-uniform over the catalog's range (every
//!   class's ±2 σ), on a size drawn from a random class — the paper's
//!   "supplemented by Latin hypercube sampling".
//! - **Grasp**: scenario `firm-grasp`; each sequence squeezes with its own
//!   constant force per jaw, log-uniform in [0.3, 4] N, through the same servo
//!   the presets use, so the data spans the forces the filter will command.
//! - **Sensing**: the simulated GelSight Mini on each jaw with its load cell at
//!   250 Hz (`sim_gelsight`, `load_cell_rate_hz = 250`), the loop at 250 Hz;
//!   each 25 fps frame rendered at 80 × 60 (a quarter of the Mini's 320 × 240
//!   stream each way: rendering is most of the cost) and its luma averaged
//!   2 × 2 to 40 × 30, less the jaw's first (untouched) frame. The cell steps every 20 ms (50 Hz) on the mean
//!   load of its five loop ticks: backpropagating through 1,250 steps a
//!   sequence does not fit the CPU budget (deviation: the paper runs ψ at the
//!   loop's 250 Hz).
//! - **Split**: the last fifth of the sequences is held out; the report
//!   (printed, and written beside the weights as `<name>.metrics.json`) gives
//!   its loss and the regression head's MAPE per property at the last step.

use crate::error::{ExperimentError, Result};
use crate::experiment::ProgressFn;
use gentlegrip_class_priors::{PriorCatalog, Theta};
use gentlegrip_core::PipelineConfig;
use gentlegrip_sim::batch::{PipelineSource, TrialSpec, run_trials_with, trial_seed};
use gentlegrip_sim::{ObjectSpec, Scenario, SimRun, check_catalog};
use gentlegrip_visuotactile::preprocess::{against_reference, block_luma};
use gentlegrip_visuotactile::train::{self, Sequence, Settings, Trained};
use gentlegrip_visuotactile::{Architecture, PROPERTIES};
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use std::path::PathBuf;
use std::sync::Arc;

/// Sequences by default: CPU-feasible (with 30 epochs about 20 minutes of
/// simulation and training on 2 cores), against the paper's 200k.
pub const DEFAULT_SEQUENCES: usize = 1_000;

/// Most sequences in one run: they are held in memory (about 1.2 MB each).
pub const MAX_SEQUENCES: usize = 4_000;

/// The squeeze force range of the data, N per jaw.
pub const FORCE_RANGE_N: (f64, f64) = (0.3, 4.0);

/// What to train.
#[derive(Debug, Clone)]
pub struct Options {
    /// Simulated sequences (training and held out).
    pub sequences: usize,
    /// Seed of the objects, forces, trials and the network.
    pub seed: u64,
    /// The class-prior catalog (built in).
    pub catalog: String,
    /// Training settings.
    pub settings: Settings,
    /// The weights file to write (its `.json` header beside it).
    pub out: PathBuf,
}

/// What training produced.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Sequences trained on.
    pub train_sequences: usize,
    /// Sequences held out.
    pub held_out_sequences: usize,
    /// Steps per sequence.
    pub steps: usize,
    /// Mean loss on the training sequences after training.
    pub train_loss: f64,
    /// Mean loss on the held-out sequences.
    pub held_out_loss: f64,
    /// The regression head's MAPE per property (E, m, μ, τ) on the held-out
    /// sequences at their last step, %.
    pub held_out_mape_pct: [f64; PROPERTIES],
    /// The same for predicting the training set's median (a floor to beat), %.
    pub median_mape_pct: [f64; PROPERTIES],
    /// Seconds simulating and seconds training.
    pub wall_s: (f64, f64),
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// The data pipeline: GelSight + load cell on each jaw, a constant force.
fn data_pipeline(force_n: f64) -> Result<PipelineConfig> {
    let text = format!(
        r#"name = "firm-grasp-data"
description = "paper 003's training grasps: a constant squeeze, GelSight and load cell per jaw"
control_rate_hz = 250.0
[sensor]
type = "sim_gelsight"
width_px = 80
height_px = 60
load_cell_rate_hz = 250.0
markers = "true"
[[estimators]]
type = "taxel_force"
combine = "mean"
contact_threshold_n = 0.05
[target]
type = "constant_force"
force_n = {force_n}
[controller]
type = "force_to_position"
gain_m_per_n_s = 0.002
approach_speed_m_per_s = 0.02
[actuator]
type = "sim_parallel_jaw"
max_command_rate_hz = 250.0
[supervisor]
max_force_n = 20.0
max_speed_m_per_s = 0.05
stale_after_s = 0.1
"#
    );
    Ok(PipelineConfig::from_toml(
        &text,
        "<firm-grasp training pipeline>",
    )?)
}

/// Per property, the log-uniform range of the Latin hypercube: every class's
/// ±2 σ.
fn property_ranges(catalog: &PriorCatalog) -> [(f64, f64); PROPERTIES] {
    std::array::from_fn(|k| {
        catalog
            .classes
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), c| {
                let d = c.theta_priors()[k];
                (lo.min(d.at_z(-2.0)), hi.max(d.at_z(2.0)))
            })
    })
}

/// `n` training objects: even indices from the priors, odd ones from the
/// Latin hypercube (properties only; size from the class drawn).
pub fn draw_objects(catalog: &PriorCatalog, n: usize, seed: u64) -> Result<Vec<ObjectSpec>> {
    let max_width = crate::firm_grasp::max_width_m();
    let mut objects = crate::firm_grasp::draw_objects(catalog, n, max_width, seed)?;
    let ranges = property_ranges(catalog);
    let cube: Vec<usize> = (1..n).step_by(2).collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x1A7E_C0BE);
    let m = cube.len();
    let strata: Vec<Vec<usize>> = (0..PROPERTIES)
        .map(|_| {
            let mut p: Vec<usize> = (0..m).collect();
            for i in (1..m).rev() {
                p.swap(i, rng.random_range(0..=i));
            }
            p
        })
        .collect();
    for (row, &i) in cube.iter().enumerate() {
        let mut theta = [0.0; PROPERTIES];
        for (k, t) in theta.iter_mut().enumerate() {
            let (lo, hi) = ranges[k];
            let (lo, hi) = (lo + 10.0 * f64::from(k == 3), hi + 10.0 * f64::from(k == 3));
            let u = (strata[k][row] as f64 + rng.random::<f64>()) / m as f64;
            *t = lo * (hi / lo).powf(u) - 10.0 * f64::from(k == 3);
        }
        let t = Theta::from_array(theta);
        let o = &mut objects[i];
        let kinetic_ratio = o.friction_kinetic / o.friction_static;
        o.elastic_modulus_pa = t.elastic_modulus_pa;
        o.mass_kg = t.mass_kg;
        o.friction_static = t.friction;
        o.friction_kinetic = t.friction * kinetic_ratio;
        o.shear_strength_pa = t.shear_strength_pa.max(0.0);
        o.name = format!("hypercube-{i}");
        o.check().map_err(|(key, why)| {
            ExperimentError::data("the Latin hypercube", format!("{key}: {why}"))
        })?;
    }
    Ok(objects)
}

/// Record one grasp as a training sequence at the cell's step: the loads of
/// the loop ticks in each step averaged, each new image at the step its tick
/// falls in.
fn record(mut run: SimRun, arch: &Architecture) -> std::result::Result<Sequence, String> {
    let (jaws, px) = (arch.jaws, arch.image_pixels());
    let o = run.object();
    let mut seq = Sequence {
        dt_s: Vec::new(),
        loads_n: Vec::new(),
        image_steps: Vec::new(),
        images: Vec::new(),
        theta: [
            o.elastic_modulus_pa,
            o.mass_kg,
            o.friction_static,
            o.shear_strength_pa,
        ],
    };
    let period_ns = run.pipeline().period().as_nanos();
    let step_ns = arch.step_ms as u64 * 1_000_000;
    if period_ns == 0 || !step_ns.is_multiple_of(period_ns) {
        return Err(format!(
            "the cell's step ({} ms) is not a multiple of the loop's period ({period_ns} ns)",
            arch.step_ms
        ));
    }
    let ticks_per_step = (step_ns / period_ns) as usize;
    let mut reference: Vec<Vec<f32>> = vec![Vec::new(); jaws];
    let mut grey = vec![0.0f32; px];
    let mut sums = vec![0.0f32; jaws];
    let (mut last_image, mut tick) = (None, 0usize);
    let mut failure = None;
    let (w, h) = (
        arch.image_width * arch.downsample,
        arch.image_height * arch.downsample,
    );
    while !run.finished() && failure.is_none() {
        run.step_observed(&mut |r, _| {
            for (j, s) in sums.iter_mut().enumerate() {
                *s += r.frame.taxels_of(j).first().map_or(0.0, |f| f.z) as f32;
            }
            if last_image != Some(r.frame.image_sequence) {
                last_image = Some(r.frame.image_sequence);
                seq.image_steps.push(tick / ticks_per_step);
                for (j, reference) in reference.iter_mut().enumerate() {
                    if let Err(e) = block_luma(arch, r.frame.image_of(j), w, h, &mut grey) {
                        failure = Some(e.to_string());
                        return;
                    }
                    if reference.is_empty() {
                        *reference = grey.clone();
                    }
                    let _ = against_reference(&mut grey, reference);
                    seq.images.extend_from_slice(&grey);
                }
            }
            tick += 1;
            if tick.is_multiple_of(ticks_per_step) {
                seq.dt_s.push(arch.step_ms as f32 * 1e-3);
                for s in &mut sums {
                    seq.loads_n.push(*s / ticks_per_step as f32);
                    *s = 0.0;
                }
            }
        });
    }
    // An image after the last whole step has no step to enter.
    let steps = seq.dt_s.len();
    while seq.image_steps.last().is_some_and(|&s| s >= steps) {
        seq.image_steps.pop();
        seq.images.truncate(seq.image_steps.len() * jaws * px);
    }
    match failure {
        Some(why) => Err(why),
        None => Ok(seq),
    }
}

/// Simulate `opts.sequences` grasps, reporting them to `progress`.
pub fn simulate(
    opts: &Options,
    arch: &Architecture,
    progress: &ProgressFn<'_>,
) -> Result<Vec<Sequence>> {
    if !(2..=MAX_SEQUENCES).contains(&opts.sequences) {
        return Err(ExperimentError::invalid(
            "sequences",
            format!("{} is outside 2..={MAX_SEQUENCES}", opts.sequences),
        ));
    }
    let catalog = PriorCatalog::builtin(&opts.catalog)?;
    check_catalog(&catalog)?;
    let objects = draw_objects(&catalog, opts.sequences, opts.seed)?;
    let scenario = Arc::new(Scenario::builtin(crate::firm_grasp::SCENARIO)?);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(opts.seed ^ 0xF0_4CE5);
    let (lo, hi) = FORCE_RANGE_N;
    let specs = objects
        .into_iter()
        .enumerate()
        .map(|(i, object)| {
            let force = lo * (hi / lo).powf(rng.random::<f64>());
            Ok(TrialSpec {
                pipeline: Arc::new(PipelineSource {
                    origin: "<firm-grasp training pipeline>".into(),
                    config: data_pipeline(force)?,
                }),
                object,
                scenario: Arc::clone(&scenario),
                seed: trial_seed(opts.seed, i as u64),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let report = super::simulation_reporter(progress);
    report(0, specs.len());
    run_trials_with(&specs, &report, |run| record(run, arch))?
        .into_iter()
        .collect::<std::result::Result<Vec<_>, String>>()
        .map_err(|why| ExperimentError::data("the simulated GelSight frames", why))
}

fn mape(pred: &[[f64; PROPERTIES]], truth: &[[f64; PROPERTIES]]) -> [f64; PROPERTIES] {
    std::array::from_fn(|k| {
        let v: Vec<f64> = pred
            .iter()
            .zip(truth)
            .map(|(p, t)| crate::firm_grasp::metrics::ape(p[k], t[k]))
            .filter(|x| x.is_finite())
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    })
}

/// The regression head's θ at the last step of each sequence.
fn final_regressions(trained: &Trained, sequences: &[Sequence]) -> Result<Vec<[f64; PROPERTIES]>> {
    let psi_error =
        |e: gentlegrip_visuotactile::PsiError| ExperimentError::data("ψ", e.to_string());
    let fwd = gentlegrip_visuotactile::PsiForward::of(&trained.psi, &trained.architecture)
        .map_err(psi_error)?;
    let mut state = fwd.state();
    sequences
        .iter()
        .map(|q| {
            fwd.replay(q, &mut state).map_err(psi_error)?;
            let mut z = [0.0f32; PROPERTIES];
            fwd.regress(&state, &mut z);
            Ok(trained.scaling.properties(&z))
        })
        .collect()
}

/// Simulate, train, save, and score on the held-out sequences.
pub fn train_psi(opts: &Options, progress: &ProgressFn<'_>) -> Result<Report> {
    crate::outputs::ready_file(&opts.out)?;
    let arch = Architecture::default();
    let started = std::time::Instant::now();
    let sequences = simulate(opts, &arch, progress)?;
    let simulated_s = started.elapsed().as_secs_f64();
    let held = (sequences.len() / 5).max(1);
    let (fit, test) = sequences.split_at(sequences.len() - held);
    let report_epoch = super::epoch_reporter(progress);
    let settings = Settings {
        seed: opts.seed,
        ..opts.settings.clone()
    };
    let fit_error = |e: gentlegrip_visuotactile::PsiError| ExperimentError::Fit {
        what: "ψ".into(),
        source: Box::new(e),
    };
    let trained = train::train(&arch, fit, &settings, &report_epoch).map_err(fit_error)?;
    let trained_s = started.elapsed().as_secs_f64() - simulated_s;
    trained.save(&opts.out).map_err(fit_error)?;
    let truth: Vec<[f64; PROPERTIES]> = test.iter().map(|q| q.theta).collect();
    let predicted = final_regressions(&trained, test)?;
    let mut sorted: Vec<[f64; PROPERTIES]> = fit.iter().map(|q| q.theta).collect();
    let median: [f64; PROPERTIES] = std::array::from_fn(|k| {
        sorted.sort_by(|a, b| a[k].total_cmp(&b[k]));
        sorted[sorted.len() / 2][k]
    });
    let metrics = opts.out.with_extension("metrics.json");
    let report = Report {
        train_sequences: fit.len(),
        held_out_sequences: test.len(),
        steps: sequences[0].dt_s.len(),
        train_loss: train::loss(&trained, fit, &settings).map_err(fit_error)?,
        held_out_loss: train::loss(&trained, test, &settings).map_err(fit_error)?,
        held_out_mape_pct: mape(&predicted, &truth),
        median_mape_pct: mape(&vec![median; truth.len()], &truth),
        wall_s: (simulated_s, trained_s),
        files: vec![
            opts.out.clone(),
            gentlegrip_visuotactile::file::header_path(&opts.out),
            metrics.clone(),
        ],
    };
    crate::outputs::write_json(&metrics, &report)?;
    Ok(report)
}
