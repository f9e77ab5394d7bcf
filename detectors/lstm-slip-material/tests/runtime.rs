//! The runtime classifies a finger's latest window (every `stride`-th sample,
//! newest last) and never answers from a window it has moved past.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::{SensorSpec, TactileFrame};
use gentlegrip_lstm_slip_material::forward::{Inference, Weights};
use gentlegrip_lstm_slip_material::model::{Architecture, DetectorNet};
use gentlegrip_lstm_slip_material::runtime::{Runtime, features_of};

#[test]
fn classifies_the_latest_window_after_every_push() {
    let device = gentlegrip_burn::device();
    device.seed(7);
    let (window, stride) = (4, 2);
    let mut arch = Architecture::new(23, window, stride);
    arch.feature_mean = vec![100.0; 23];
    arch.feature_std = vec![20.0; 23];
    let net = DetectorNet::new(&arch, &device);
    let mut reference = Inference::new(&arch, &net).unwrap();
    let dir = std::env::temp_dir().join(format!("gentlegrip-runtime-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let weights = dir.join("det.bpk");
    gentlegrip_lstm_slip_material::files::save(&arch, net, &weights).unwrap();
    let (arch, net) = gentlegrip_lstm_slip_material::files::load(&weights).unwrap();
    let mut runtime = Runtime::new(std::sync::Arc::new(Weights::of(&arch, &net).unwrap()));
    runtime.start(1, 23).unwrap();

    let spec = SensorSpec::new("test", 1, 100.0).with_electrodes(19, 2, 2);
    let mut frame = TactileFrame::for_spec(&spec);
    let mut history: Vec<[f32; 23]> = Vec::new();
    for n in 0..12 {
        for (k, v) in frame
            .pressures
            .iter_mut()
            .chain(frame.temperatures.iter_mut())
            .chain(frame.electrodes.iter_mut())
            .enumerate()
        {
            *v = 100.0 + 30.0 * ((n * 5 + k * 3) % 7) as f64 - 90.0;
        }
        let mut sample = [0.0f32; 23];
        features_of(&frame, 0, &mut sample);
        history.push(sample);
        runtime.push(&frame);
        let span = window * stride;
        if history.len() < span {
            assert!(runtime.classify(0).is_none(), "no whole window after {n}");
            continue;
        }
        let newest = history.len() - 1;
        let want = reference
            .classify(|t, out| out.copy_from_slice(&history[newest - (window - 1 - t) * stride]));
        // Twice: the second answer is the kept one and must equal the first.
        assert_eq!(runtime.classify(0), Some(want), "after push {n}");
        assert_eq!(runtime.classify(0), Some(want), "again after push {n}");
    }
}
