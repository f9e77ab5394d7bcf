//! The allocation-free inference equals burn's forward of the same network.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_burn::burn::tensor::activation::softmax;
use gentlegrip_burn::burn::tensor::{Tensor, TensorData};
use gentlegrip_lstm_slip_material::forward::Inference;
use gentlegrip_lstm_slip_material::model::{Architecture, DetectorNet};

#[test]
fn plain_forward_matches_burn() {
    let device = gentlegrip_burn::device();
    device.seed(3);
    let mut arch = Architecture::new(23, 16, 2);
    arch.feature_mean = (0..23).map(|k| 100.0 * k as f32).collect();
    arch.feature_std = (0..23).map(|k| 10.0 + k as f32).collect();
    let net = DetectorNet::new(&arch, &device);
    let mut inference = Inference::new(&arch, &net).unwrap();
    for w in 0..4 {
        let raw: Vec<f32> = (0..16 * 23)
            .map(|i| {
                let (t, k) = (i / 23, i % 23);
                100.0 * k as f32 + (10.0 + k as f32) * ((t * 7 + k * 3 + w * 11) % 13) as f32 / 6.0
            })
            .collect();
        let norm: Vec<f32> = raw
            .iter()
            .enumerate()
            .map(|(i, x)| (x - arch.feature_mean[i % 23]) / arch.feature_std[i % 23])
            .collect();
        let x = Tensor::<3>::from_data(TensorData::new(norm, [1, 16, 23]), &device);
        let h = net.encode(x);
        let events = softmax(net.slip.forward(h.clone()), 1)
            .to_data()
            .try_to_vec::<f32>()
            .unwrap();
        let materials = softmax(net.material.forward(h), 1)
            .to_data()
            .try_to_vec::<f32>()
            .unwrap();
        let ours = inference.classify(|t, out| out.copy_from_slice(&raw[t * 23..(t + 1) * 23]));
        for (a, b) in ours.events.iter().zip(&events) {
            assert!(
                (a - b).abs() < 1e-5,
                "window {w}: events {:?} vs {events:?}",
                ours.events
            );
        }
        for (a, b) in ours.materials.iter().zip(&materials) {
            assert!(
                (a - b).abs() < 1e-5,
                "window {w}: materials {:?} vs {materials:?}",
                ours.materials
            );
        }
    }
}
