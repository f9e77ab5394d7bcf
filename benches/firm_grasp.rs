//! Paper 003's per-step estimation work (issue 19's budgets):
//!
//! - `firm_grasp/cfc-step-23x64`: one CfC step at the reference size
//!   (23 inputs, 64 units, ncps's default backbone of 128), weights random;
//!   compare with `scripts/ncps_step_timing.py` (ncps on PyTorch, one thread);
//! - `firm_grasp/filter-step-{256,1024}`: one particle-filter step over
//!   θ = (E, m, μ, τ) with a Gaussian likelihood on the load, resampling
//!   when the effective size falls below N/2 with a log-normal jitter, then
//!   F_min as the weighted mean and 90 % quantile of eq 5 over the particles.
//!
//! - `firm_grasp/psi-encode-40x30`: ψ's image encoder on one jaw's 40 × 30
//!   input (the committed model);
//! - `firm_grasp/visuotactile-filter-psi-step-{256,1024}`: the
//!   `visuotactile_filter` estimator over five 250 Hz ticks (one ψ step:
//!   two images encoded, the cell, the filter with every particle scored,
//!   F_min's quantile).
//!
//! Goal: CfC step + filter step ≤ 1 ms per 250 Hz step with 1,024 particles.

use criterion::{Criterion, criterion_group, criterion_main};
use gentlegrip_cfc::{Cfc, CfcMode};
use gentlegrip_lstm_step::Dense;
use gentlegrip_minimum_force::{ContactGeometry, GRAVITY_M_PER_S2, HoldProblem};
use gentlegrip_particle_filter::ParticleFilter;
use std::hint::black_box;

/// A reproducible pseudo-random stream in [−1, 1).
fn stream(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        2.0 * (((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
}

fn dense(input: usize, output: usize, next: &mut impl FnMut() -> f64) -> Option<Dense> {
    let scale = (6.0 / (input + output) as f64).sqrt();
    let w = (0..input * output)
        .map(|_| (scale * next()) as f32)
        .collect();
    let b = (0..output).map(|_| (0.1 * next()) as f32).collect();
    Dense::new(input, output, w, b)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("firm_grasp");
    let mut next = stream(1);
    let (inputs, units, backbone) = (23, 64, 128);
    let layers = (
        dense(inputs + units, backbone, &mut next),
        dense(backbone, units, &mut next),
        dense(backbone, units, &mut next),
        dense(backbone, units, &mut next),
        dense(backbone, units, &mut next),
    );
    if let (Some(b0), Some(f1), Some(f2), Some(ta), Some(tb)) = layers
        && let Ok(cfc) = Cfc::new(inputs, units, CfcMode::Default, vec![b0], f1, f2, ta, tb)
    {
        let mut state = cfc.state();
        let x: Vec<f32> = (0..inputs).map(|_| next() as f32).collect();
        group.bench_function("cfc-step-23x64", |b| {
            b.iter(|| {
                cfc.step(black_box(&x), 0.004, &mut state);
                black_box(state.h()[0])
            })
        });
    }
    let Ok(geometry) = ContactGeometry::new(1e6, 0.02) else {
        return;
    };
    for n in [256usize, 1024] {
        // θ = (E, m, μ, τ) spread log-normally about a 0.2 kg, 1 MPa object.
        let mut draw = stream(n as u64);
        let prior: Vec<[f64; 4]> = (0..n)
            .map(|_| {
                [
                    1e6 * (0.5 * draw()).exp(),
                    0.2 * (0.3 * draw()).exp(),
                    0.5 * (0.2 * draw()).exp(),
                    1e3 * (0.5 * draw()).exp(),
                ]
            })
            .collect();
        let Ok(mut filter) = ParticleFilter::new(prior, 7) else {
            continue;
        };
        let load = 0.25 * GRAVITY_M_PER_S2;
        let min_force = move |t: &[f64; 4]| {
            let g = ContactGeometry::new(t[0], 0.02).unwrap_or(geometry);
            HoldProblem {
                geometry: g,
                friction: t[2],
                shear_strength_pa: t[3],
                load_n: t[1] * GRAVITY_M_PER_S2,
                jaws: 2,
            }
            .minimum_force_n()
            .unwrap_or(f64::INFINITY)
        };
        group.bench_function(format!("filter-step-{n}"), |b| {
            b.iter(|| {
                let _ = filter.step(
                    |t| -0.5 * ((t[1] * GRAVITY_M_PER_S2 - load) / 0.1).powi(2),
                    0.1,
                    0.5,
                    |t, rng| {
                        use rand::RngExt;
                        for v in t.iter_mut() {
                            *v *= (0.02 * (rng.random::<f64>() - 0.5)).exp();
                        }
                    },
                );
                let mean = filter.mean(min_force);
                black_box((mean, filter.quantile(min_force, 0.9)))
            })
        });
    }
    psi(&mut group);
    group.finish();
}

/// The committed ψ and the estimator that runs it.
fn psi(group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>) {
    use gentlegrip_core::{
        BuildContext, ClassName, CommandMode, Estimates, EstimatorParams, FileBase, GripperSpec,
        GripperState, ImageSpec, Resources, SensorSpec, StartContext, TactileFrame, TaskContext,
        TaskPhase, TaxelQuantity, TickContext, Time,
    };
    let weights =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/firm-grasp-psi.bpk");
    let Ok(trained) = gentlegrip_visuotactile::Trained::load(&weights) else {
        return;
    };
    let Ok(fwd) = gentlegrip_visuotactile::PsiForward::of(&trained.psi, &trained.architecture)
    else {
        return;
    };
    let mut state = fwd.state();
    let mut next = stream(9);
    let image: Vec<f32> = (0..trained.architecture.image_pixels())
        .map(|_| next() as f32)
        .collect();
    group.bench_function("psi-encode-40x30", |b| {
        b.iter(|| {
            let _ = fwd.encode(0, black_box(&image), &mut state);
            black_box(state.input()[0])
        })
    });
    let spec = SensorSpec::new("gel + load cell", 2, 250.0)
        .with_taxels(1, TaxelQuantity::ForceN)
        .with_image(ImageSpec {
            width: 80,
            height: 60,
            channels: 3,
        });
    let gripper_spec = GripperSpec::stand_in(2, CommandMode::PositionM, 0.0, 0.05);
    let gripper = GripperState::new(2);
    let mut frame = TactileFrame::for_spec(&spec);
    for (i, b) in frame.images.iter_mut().enumerate() {
        *b = (120.0 + 40.0 * stream(i as u64)()) as u8;
    }
    let task = TaskContext {
        object_class: ClassName::new("apple"),
        ..TaskContext::in_phase(TaskPhase::Lift)
    };
    for n in [256usize, 1024] {
        let params = gentlegrip_visuotactile_filter::VisuotactileFilterParams {
            weights: weights.display().to_string(),
            particles: n,
            ..Default::default()
        };
        let Ok(mut e) = params.build(&BuildContext::new(&FileBase::WorkingDir)) else {
            continue;
        };
        if e.start(&mut StartContext {
            sensor: &spec,
            gripper: &gripper_spec,
            control_period: Time::from_millis(4),
            resources: &mut Resources::new(),
        })
        .is_err()
        {
            continue;
        }
        let mut estimates = Estimates::new(2);
        let mut tick = 0u64;
        group.bench_function(format!("visuotactile-filter-psi-step-{n}"), |b| {
            b.iter(|| {
                for _ in 0..5 {
                    tick += 1;
                    // A new image every tenth tick, as the camera gives them.
                    frame.image_sequence = tick / 10;
                    let ctx = TickContext {
                        now: Time::from_millis(4 * tick),
                        period: Time::from_millis(4),
                        frame_fresh: true,
                        task: &task,
                        gripper: &gripper,
                        sensor: &spec,
                        gripper_spec: &gripper_spec,
                    };
                    let _ = e.process(&ctx, &frame, &mut estimates);
                }
                black_box(estimates.belief.min_grip_force_n.value)
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
