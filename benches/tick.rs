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
        config,
        ObjectSpec::default_apple(),
        Scenario::grasp_lift_hold().with_hold_s(hold_s),
        1,
    )
    .expect("preset attaches to the simulator")
    .without_trace()
}

fn tick_latency(c: &mut Criterion) {
    let mut group = c.benchmark_group("tick");
    for path in gentlegrip_cli::presets().expect("pipelines/ readable") {
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        group.bench_function(&name, |b| {
            b.iter_custom(|iters| {
                // A fresh, long run: warm-up past the grasp, then time `iters` ticks.
                let mut run = new_run(&path, 1.0e5);
                let mut warm = 0;
                while warm < 300 {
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
            });
        });
    }
    group.finish();
}

fn world_real_time(c: &mut Criterion) {
    let path = gentlegrip_cli::pipelines_dir().join("baseline-constant-force.toml");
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

criterion_group!(benches, tick_latency, world_real_time);
criterion_main!(benches);
