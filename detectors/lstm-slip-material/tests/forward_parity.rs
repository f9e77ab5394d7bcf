//! The allocation-free inference equals burn's forward of the same network, on
//! every kernel this CPU runs and for hidden widths on and off the vector block.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_burn::burn::tensor::activation::softmax;
use gentlegrip_burn::burn::tensor::{Tensor, TensorData};
use gentlegrip_lstm_slip_material::forward::{Inference, Kernel};
use gentlegrip_lstm_slip_material::model::{Architecture, DetectorNet};

fn check(window: usize, hidden: usize, seed: u64) {
    let device = gentlegrip_burn::device();
    device.seed(seed);
    let mut arch = Architecture::new(23, window, 2);
    arch.hidden = hidden;
    arch.feature_mean = (0..23).map(|k| 100.0 * k as f32).collect();
    arch.feature_std = (0..23).map(|k| 10.0 + k as f32).collect();
    let net = DetectorNet::new(&arch, &device);
    let mut kernels = vec![Kernel::Portable];
    if Kernel::detect() != Kernel::Portable {
        kernels.push(Kernel::detect());
    } else {
        eprintln!("only the portable kernel runs on this CPU");
    }
    for kernel in kernels {
        let mut inference = Inference::new(&arch, &net).unwrap();
        assert_eq!(inference.use_kernel(kernel), kernel);
        for w in 0..4 {
            let raw: Vec<f32> = (0..window * 23)
                .map(|i| {
                    let (t, k) = (i / 23, i % 23);
                    100.0 * k as f32
                        + (10.0 + k as f32) * ((t * 7 + k * 3 + w * 11) % 13) as f32 / 6.0
                })
                .collect();
            let norm: Vec<f32> = raw
                .iter()
                .enumerate()
                .map(|(i, x)| (x - arch.feature_mean[i % 23]) / arch.feature_std[i % 23])
                .collect();
            let x = Tensor::<3>::from_data(TensorData::new(norm, [1, window, 23]), &device);
            let h = net.encode(x);
            let latent = h.clone().to_data().try_to_vec::<f32>().unwrap();
            let events = softmax(net.slip.forward(h.clone()), 1)
                .to_data()
                .try_to_vec::<f32>()
                .unwrap();
            let materials = softmax(net.material.forward(h), 1)
                .to_data()
                .try_to_vec::<f32>()
                .unwrap();
            let ours = inference.classify(|t, out| out.copy_from_slice(&raw[t * 23..(t + 1) * 23]));
            let close = |a: &[f32], b: &[f32]| a.iter().zip(b).all(|(a, b)| (a - b).abs() < 1e-5);
            // The latent first: random heads map most latents to near-uniform
            // probabilities, so the outputs alone would hide an encoder error.
            assert!(
                close(inference.latent(), &latent),
                "{kernel:?} H={hidden} window {w}: latent {:?} vs {latent:?}",
                inference.latent()
            );
            assert!(
                close(&ours.events, &events),
                "{kernel:?} H={hidden} window {w}: events {:?} vs {events:?}",
                ours.events
            );
            assert!(
                close(&ours.materials, &materials),
                "{kernel:?} H={hidden} window {w}: materials {:?} vs {materials:?}",
                ours.materials
            );
        }
    }
}

#[test]
fn plain_forward_matches_burn() {
    check(16, 32, 3);
}

#[test]
fn matches_burn_at_the_reference_size() {
    check(32, 64, 4);
}

#[test]
fn matches_burn_off_the_vector_block() {
    check(8, 10, 5);
}
