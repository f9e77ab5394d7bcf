//! The allocation-free forward equals burn's (and so vit-pytorch's) and
//! allocates nothing; wrong buffers are typed errors.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_alloc_count::{CountingAllocator, counted};
use gentlegrip_burn::burn::tensor::{Tensor, TensorData};
use gentlegrip_vit::{Vit, VitArchitecture, VitError, VitForward};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// A mid-size network: 16 tokens of 16 × 16 patches, 4 heads.
fn mid() -> VitArchitecture {
    VitArchitecture {
        image_size: 64,
        patch_size: 16,
        channels: 3,
        dim: 32,
        depth: 2,
        heads: 4,
        dim_head: 16,
        mlp_dim: 64,
        classes: 2,
        dropout: 0.0,
    }
}

#[test]
fn the_plain_forward_equals_burns_and_allocates_nothing() {
    let arch = mid();
    let device = gentlegrip_burn::device();
    let vit = Vit::new(&arch, &device).unwrap();
    let n = arch.channels * arch.image_size * arch.image_size;
    // A smooth image with an edge, values 0–1.
    let image: Vec<f32> = (0..n)
        .map(|i| {
            let (y, x) = ((i / arch.image_size) % arch.image_size, i % arch.image_size);
            (0.5 + 0.4 * ((x as f32) * 0.3).sin() * ((y as f32) * 0.2).cos()).clamp(0.0, 1.0)
                * if x > 40 { 0.5 } else { 1.0 }
        })
        .collect();
    let burn_logits = vit
        .forward(Tensor::<4>::from_data(
            TensorData::new(
                image.clone(),
                [1, arch.channels, arch.image_size, arch.image_size],
            ),
            &device,
        ))
        .into_data()
        .try_to_vec::<f32>()
        .unwrap();
    let mut fwd = VitForward::of(&vit);
    let mut logits = vec![0.0f32; fwd.classes()];
    let (allocs, _) = counted(|| fwd.forward(&image, &mut logits).unwrap());
    assert_eq!(allocs, 0, "the forward allocated");
    let d = logits
        .iter()
        .zip(&burn_logits)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f32::max);
    eprintln!("plain vs burn: largest logit difference {d:e} ({logits:?} vs {burn_logits:?})");
    assert!(d < 1e-4, "{logits:?} vs {burn_logits:?}");
    // Every kernel gives the same logits.
    let mut portable = VitForward::of(&vit);
    portable.set_kernel(gentlegrip_vit::gemm::Kernel::Portable);
    let mut plain = vec![0.0f32; fwd.classes()];
    portable.forward(&image, &mut plain).unwrap();
    let d = plain
        .iter()
        .zip(&logits)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f32::max);
    assert!(
        d < 1e-5,
        "{:?} and the portable kernel differ by {d}",
        fwd.kernel()
    );
    // Wrong buffers.
    assert!(matches!(
        fwd.forward(&image[1..], &mut logits),
        Err(VitError::ImageLength { .. })
    ));
    let mut three = [0.0f32; 3];
    let e = fwd.forward(&image, &mut three).unwrap_err();
    assert!(e.to_string().contains("3 logits"), "{e}");
}
