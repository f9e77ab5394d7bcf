//! Paper 002's ViT (issue 18's performance section): one 224 × 224 frame's
//! forward on one core through the allocation-free [`VitForward`], at the
//! paper's size (patch 32, width 128, depth 6, 16 heads of 64) with MLP
//! width 2048 (the authors' code) and 256; weights random (the time does not
//! depend on them). Compare with `scripts/vit_step_timing.py` (vit-pytorch
//! on PyTorch, one thread); goal: at least 2× faster.

use criterion::{Criterion, criterion_group, criterion_main};
use gentlegrip_vit::{Vit, VitArchitecture, VitForward};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let device = gentlegrip_burn::device();
    let mut group = c.benchmark_group("vit");
    group.sample_size(20);
    for mlp_dim in [2048, 256] {
        let arch = VitArchitecture {
            mlp_dim,
            dropout: 0.0,
            ..VitArchitecture::default()
        };
        let Ok(vit) = Vit::new(&arch, &device) else {
            continue;
        };
        let mut fwd = VitForward::of(&vit);
        let n = arch.channels * arch.image_size * arch.image_size;
        let image: Vec<f32> = (0..n).map(|i| ((i * 7919) % 256) as f32 / 255.0).collect();
        let mut logits = vec![0.0f32; fwd.classes()];
        group.bench_function(format!("forward-224-mlp{mlp_dim}"), |b| {
            b.iter(|| {
                let _ = fwd.forward(black_box(&image), &mut logits);
                black_box(logits[0])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
