//! One window of paper 004's detector through the allocation-free inference
//! (encoder LSTM over the window, then both heads), as the tick runs it per finger.
//! `lstm_window/23x64-l32` is the reference size (PyTorch 2.15, one
//! thread: 311 µs on this machine); `lstm_window/preset` the committed detector.

use criterion::{Criterion, criterion_group, criterion_main};
use gentlegrip_lstm_slip_material::forward::Inference;
use gentlegrip_lstm_slip_material::model::{Architecture, DetectorNet};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let device = gentlegrip_burn::device();
    device.seed(1);
    let mut group = c.benchmark_group("lstm_window");
    let mut reference = Architecture::new(23, 32, 1);
    reference.hidden = 64;
    let net = DetectorNet::new(&reference, &device);
    let preset = gentlegrip_cli::pipelines_dir().join("../models/biotac-detector.bpk");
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
        let sample: Vec<f32> = (0..23).map(|k| 2000.0 + 10.0 * k as f32).collect();
        group.bench_function(name, |b| {
            b.iter(|| black_box(inference.classify(|_, out| out.copy_from_slice(&sample))))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
