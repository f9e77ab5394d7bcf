//! One window of paper 004's detector through the allocation-free inference
//! (encoder LSTM over the window, then both heads), as the tick runs it per finger.
//! `lstm_window/23x64-l32` is the reference size (PyTorch 2.15, one
//! thread: 311 µs on this machine); `lstm_window/preset` the committed detector.
//! Each runs on the kernel the CPU offers (`Kernel::detect`, AVX2 + FMA here);
//! `…/portable` forces the build's baseline instruction set (SSE2 on x86-64).

use criterion::{Criterion, criterion_group, criterion_main};
use gentlegrip_lstm_slip_material::forward::{Inference, Kernel};
use gentlegrip_lstm_slip_material::model::{Architecture, DetectorNet};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let device = gentlegrip_burn::device();
    device.seed(1);
    let mut group = c.benchmark_group("lstm_window");
    let mut reference = Architecture::new(23, 32, 1);
    reference.hidden = 64;
    // BioTac-like raw values (counts) and a normalisation that maps them into
    // ±1, as a trained detector's does: saturated gates would be unrepresentative.
    reference.feature_mean = (0..23).map(|k| 2000.0 + 10.0 * k as f32).collect();
    reference.feature_std = vec![30.0; 23];
    let mean = reference.feature_mean.clone();
    let net = DetectorNet::new(&reference, &device);
    let preset =
        gentlegrip_experiments::presets::source_tree_folder().join("../models/biotac-detector.bpk");
    let runs = [
        ("23x64-l32", Inference::new(&reference, &net)),
        (
            "preset",
            gentlegrip_lstm_slip_material::files::load(&preset)
                .ok()
                .and_then(|(a, n)| Inference::new(&a, &n)),
        ),
    ];
    for (name, inference) in runs {
        let Some(mut inference) = inference else {
            eprintln!("skipped lstm_window/{name}: no network");
            continue;
        };
        let window: Vec<f32> = (0..32 * 23)
            .map(|i| mean[i % 23] + 30.0 * ((i / 23) as f32 * 0.4 + (i % 23) as f32).sin())
            .collect();
        let sample = |t: usize, out: &mut [f32]| {
            let t = t % 32;
            out.copy_from_slice(&window[t * 23..(t + 1) * 23]);
        };
        let detected = inference.kernel();
        group.bench_function(name, |b| b.iter(|| black_box(inference.classify(sample))));
        if detected != Kernel::Portable {
            inference.use_kernel(Kernel::Portable);
            group.bench_function(format!("{name}/portable"), |b| {
                b.iter(|| black_box(inference.classify(sample)))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
