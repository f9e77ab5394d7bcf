//! Tick latency of every preset pipeline, and the simulator's real-time factor.
//!
//! `tick/<preset>` times `Pipeline::tick` alone: the world is stepped between
//! ticks outside the timed region, so the number is what a hardware loop pays
//! per control cycle. `world/grasp-lift-hold` times whole simulated seconds.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use criterion::{Criterion, criterion_group, criterion_main};
use gentlegrip_core::PipelineConfig;
use gentlegrip_sim::{ObjectSpec, Scenario, SimRun};
use std::hint::black_box;
use std::time::{Duration, Instant};

fn new_run(path: &std::path::Path, hold_s: f64) -> SimRun {
    let config = PipelineConfig::load(path).expect("preset loads");
    SimRun::new(
        &config,
        ObjectSpec::default_apple(),
        Scenario::grasp_lift_hold().with_hold_s(hold_s),
        1,
    )
    .expect("preset attaches to the simulator")
    .without_trace()
}

/// Step `run` through `warmup` ticks, then return the time spent in the next
/// `iters` ticks alone (the world is stepped outside the timing).
fn time_ticks(mut run: SimRun, warmup: u64, iters: u64) -> Duration {
    let mut warm = 0;
    while warm < warmup {
        warm += u64::from(run.step());
    }
    let mut total = Duration::ZERO;
    let mut done = 0;
    while done < iters {
        if run.advance_world() {
            let t = Instant::now();
            run.tick();
            total += t.elapsed();
            done += 1;
        }
    }
    black_box(run.truth());
    total
}

fn tick_latency(c: &mut Criterion) {
    let mut group = c.benchmark_group("tick");
    for path in gentlegrip_experiments::presets::source_tree_paths() {
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        group.bench_function(&name, |b| {
            // A fresh, long run per sample (3000 s of hold, within the 3600 s a scenario may
            // last): warm up past the grasp, then time ticks.
            b.iter_custom(|iters| time_ticks(new_run(&path, 3000.0), 300, iters));
        });
    }
    group.finish();
}

fn world_real_time(c: &mut Criterion) {
    let path =
        gentlegrip_experiments::presets::source_tree_folder().join("baseline-constant-force.toml");
    let mut group = c.benchmark_group("world");
    group.sample_size(20);
    // One iteration = the whole 6 s grasp-lift-hold trial (6000 physics steps, 300 ticks).
    group.bench_function("grasp-lift-hold-6s", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let run = new_run(&path, 2.0);
                let t = Instant::now();
                black_box(run.run());
                total += t.elapsed();
            }
            total
        });
    });
    group.finish();
}

/// Bench-only estimator: field → force by the magnetic model's linear gains
/// (the real polynomial calibration arrives with paper 000's plugins). Built in
/// code, so it needs no parameters type.
#[derive(Default)]
struct LinearFieldForce {}

impl gentlegrip_core::Lifecycle for LinearFieldForce {}

impl gentlegrip_core::ContactEstimator for LinearFieldForce {
    fn provides(&self) -> Vec<gentlegrip_core::Provision> {
        vec![gentlegrip_core::Provision::ContactForce]
    }
    fn process(
        &mut self,
        _ctx: &gentlegrip_core::TickContext<'_>,
        frame: &gentlegrip_core::TactileFrame,
        est: &mut gentlegrip_core::Estimates,
    ) -> Result<(), gentlegrip_core::StageError> {
        let m = gentlegrip_magnetic::MagneticModel::default();
        let mut f = nalgebra::Vector3::zeros();
        for (k, b) in frame.taxels_of(0).iter().enumerate() {
            let d = b - m.rest_field_ut(k);
            f += nalgebra::Vector3::new(
                d.x / m.shear_gain_ut_per_n,
                d.y / m.shear_gain_ut_per_n,
                -d.z / m.normal_gain_ut_per_n,
            );
        }
        est.contacts[0].set_force(f, 0.05);
        Ok(())
    }
}

fn world_real_time_magnetic(c: &mut Criterion) {
    use gentlegrip_baseline::{ConstantForce, ForceToPosition};
    let mut group = c.benchmark_group("world");
    group.sample_size(20);
    // The magnetic 2×2 model at 100 Hz on finger 0, 1 kHz physics, 50 Hz control.
    group.bench_function("magnetic-grasp-lift-hold-6s", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let builder = gentlegrip_core::PipelineBuilder::new(
                    Box::new(gentlegrip_magnetic::SimMagnetic2x2::default()),
                    Box::new(ConstantForce {
                        force_n: 2.0,
                        ..ConstantForce::default()
                    }),
                    Box::new(ForceToPosition::default()),
                    Box::new(gentlegrip_sim::SimHand::from(
                        gentlegrip_sim::JawModel::default(),
                    )),
                )
                .estimator(Box::new(LinearFieldForce::default()));
                let run = SimRun::from_builder(
                    builder,
                    ObjectSpec::default_apple(),
                    Scenario::grasp_lift_hold(),
                    1,
                )
                .expect("attaches")
                .without_trace();
                let t = Instant::now();
                black_box(run.run());
                total += t.elapsed();
            }
            total
        });
    });
    group.finish();
}

/// Tick latency of paper 000's stages (calibration, Δfy/Δfz, force search G3,
/// admittance), built in code until their presets land.
fn tick_latency_paper000(c: &mut Criterion) {
    use gentlegrip_admittance::Admittance;
    use gentlegrip_force_ratio::ForceRatioDetector;
    use gentlegrip_force_search::{ForceSearch, ForceSearchParams, Method};
    use gentlegrip_polynomial_calibration::{Calibration, PolynomialCalibration};
    let cal = Calibration::load(
        &gentlegrip_experiments::presets::source_tree_folder()
            .join("calibration/magnetic-sim.json"),
    )
    .expect("committed calibration loads");
    let mut group = c.benchmark_group("tick");
    group.bench_function("paper000-g3-admittance", |b| {
        b.iter_custom(|iters| {
            let builder = gentlegrip_core::PipelineBuilder::new(
                Box::new(gentlegrip_magnetic::SimMagnetic2x2::default()),
                Box::new(ForceSearch::new(ForceSearchParams::new(Method::G3))),
                Box::new(Admittance::default()),
                Box::new(gentlegrip_sim::SimHand::from(
                    gentlegrip_sim::JawModel::default(),
                )),
            )
            .estimator(Box::new(PolynomialCalibration::with_calibration(
                cal.clone(),
                0.05,
            )))
            .detector(Box::new(ForceRatioDetector::default()));
            let scenario = Scenario::builtin("gentle-grasping")
                .expect("built in")
                .with_hold_s(3000.0);
            let run = SimRun::from_builder(builder, ObjectSpec::default_apple(), scenario, 1)
                .expect("attaches")
                .without_trace();
            time_ticks(run, 600, iters)
        });
    });
    group.finish();
}

criterion_group!(
    benches,
    tick_latency,
    tick_latency_paper000,
    world_real_time,
    world_real_time_magnetic
);
criterion_main!(benches);
