//! The `vit_material` estimator: the model's softmax for a frame in contact,
//! nothing for a frame out of contact or a repeated one, no allocation per
//! tick, typed errors for a missing or broken model and a sensor without RGB.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_alloc_count::{CountingAllocator, counted};
use gentlegrip_core::{
    BuildContext, CommandMode, ContactEstimator, Estimates, EstimatorParams, FileBase, GripperSpec,
    GripperState, ImageSpec, ParamsError, Resources, SensorSpec, StartContext, TactileFrame,
    TaskContext, TickContext, Time,
};
use gentlegrip_vit::file::{Header, save};
use gentlegrip_vit::image::FrameResizer;
use gentlegrip_vit::{Vit, VitArchitecture, VitForward};
use gentlegrip_vit_material::VitMaterialParams;
use nalgebra::Vector3;
use std::path::PathBuf;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn tiny() -> VitArchitecture {
    VitArchitecture {
        image_size: 32,
        patch_size: 8,
        dim: 16,
        depth: 1,
        heads: 2,
        dim_head: 8,
        mlp_dim: 16,
        ..VitArchitecture::default()
    }
}

/// A fresh model saved as `name` (each test its own file: tests run at once).
fn saved(name: &str) -> (PathBuf, Vit) {
    let dir = std::env::temp_dir().join(format!("gentlegrip-vit-est-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let vit = Vit::new(&tiny(), &gentlegrip_burn::device()).unwrap();
    let header = Header {
        architecture: tiny(),
        labels: vec!["hard".into(), "deformable".into()],
    };
    save(&vit, &header, &path).unwrap();
    (path, vit)
}

fn spec(channels: usize) -> SensorSpec {
    SensorSpec::new("gel", 2, 25.0)
        .with_taxels(1, gentlegrip_core::TaxelQuantity::ForceN)
        .with_image(ImageSpec {
            width: 48,
            height: 36,
            channels,
        })
}

#[test]
fn a_frame_in_contact_gets_the_models_softmax_and_the_tick_allocates_nothing() {
    let (weights, vit) = saved("softmax.bpk");
    let params = VitMaterialParams {
        weights: weights.display().to_string(),
        ..VitMaterialParams::default()
    };
    let mut est = params
        .build(&BuildContext::new(&FileBase::WorkingDir))
        .unwrap();
    assert_eq!(est.class_labels(), vec!["hard", "deformable"]);
    let spec = spec(3);
    let gripper_spec = GripperSpec::stand_in(2, CommandMode::PositionM, 0.0, 0.1);
    est.start(&mut StartContext {
        sensor: &spec,
        gripper: &gripper_spec,
        control_period: Time::from_millis(20),
        resources: &mut Resources::new(),
    })
    .unwrap();
    let (task, gripper) = (TaskContext::default(), GripperState::new(2));
    let mut frame = TactileFrame::for_spec(&spec);
    for (i, b) in frame.image_of_mut(0).iter_mut().enumerate() {
        *b = ((i * 37) % 251) as u8;
    }
    let mut estimates = Estimates::new(2);
    estimates.belief.class_labels = est.class_labels();
    estimates.belief.class_probabilities = vec![0.0; 2];
    let tick = |est: &mut Box<dyn ContactEstimator>,
                estimates: &mut Estimates,
                frame: &TactileFrame,
                touching: bool| {
        estimates.contacts[0].set_force(
            Vector3::new(0.0, 0.0, if touching { 1.0 } else { 0.0 }),
            0.1,
        );
        let ctx = TickContext {
            now: Time::from_millis(40),
            period: Time::from_millis(20),
            frame_fresh: true,
            task: &task,
            gripper: &gripper,
            sensor: &spec,
            gripper_spec: &gripper_spec,
        };
        est.process(&ctx, frame, estimates).unwrap();
    };
    // Out of contact: nothing written.
    frame.image_sequence = 1;
    tick(&mut est, &mut estimates, &frame, false);
    assert_eq!(estimates.belief.class_probabilities, vec![0.0, 0.0]);
    // In contact: the softmax of the model's logits on the resized frame.
    frame.image_sequence = 2;
    tick(&mut est, &mut estimates, &frame, true);
    let resizer = FrameResizer::new(48, 36, 32).unwrap();
    let mut input = vec![0.0; resizer.input_len()];
    resizer.resize(frame.image_of(0), &mut input).unwrap();
    let mut logits = [0.0f32; 2];
    VitForward::of(&vit).forward(&input, &mut logits).unwrap();
    let p0 = 1.0 / (1.0 + f64::from(logits[1] - logits[0]).exp());
    let p = estimates.belief.class_probabilities.clone();
    assert!(
        (p[0] - p0).abs() < 1e-9 && (p[0] + p[1] - 1.0).abs() < 1e-12,
        "{p:?}"
    );
    // The same frame again: not classified again (probabilities kept).
    estimates.belief.class_probabilities = vec![0.25, 0.75];
    tick(&mut est, &mut estimates, &frame, true);
    assert_eq!(estimates.belief.class_probabilities, vec![0.25, 0.75]);
    let (allocs, _) = counted(|| {
        for k in 3..40 {
            frame.image_sequence = k;
            tick(&mut est, &mut estimates, &frame, true);
        }
    });
    assert_eq!(allocs, 0, "the tick allocated");
}

#[test]
fn missing_or_broken_models_and_a_grey_sensor_are_typed_errors() {
    let ctx = BuildContext::new(&FileBase::WorkingDir);
    let missing = VitMaterialParams {
        weights: "/nonexistent/vit.bpk".into(),
        ..VitMaterialParams::default()
    };
    let e = missing.build(&ctx).err().unwrap();
    assert!(e.to_string().contains("vit.json"), "{e}");
    let (weights, _) = saved("errors.bpk");
    let bytes = std::fs::read(&weights).unwrap();
    let truncated = weights.with_file_name("cut.bpk");
    std::fs::write(&truncated, &bytes[..bytes.len() / 3]).unwrap();
    std::fs::copy(
        weights.with_extension("json"),
        truncated.with_extension("json"),
    )
    .unwrap();
    let cut = VitMaterialParams {
        weights: truncated.display().to_string(),
        ..VitMaterialParams::default()
    };
    let e = cut.build(&ctx).err().unwrap();
    assert!(matches!(e, ParamsError::InvalidFile { .. }), "{e}");
    assert!(e.to_string().contains("cut.bpk"), "{e}");
    let ok = VitMaterialParams {
        weights: weights.display().to_string(),
        ..VitMaterialParams::default()
    };
    let mut est = ok.build(&ctx).unwrap();
    let grey = spec(1);
    let gripper_spec = GripperSpec::stand_in(2, CommandMode::PositionM, 0.0, 0.1);
    let started = est.start(&mut StartContext {
        sensor: &grey,
        gripper: &gripper_spec,
        control_period: Time::from_millis(20),
        resources: &mut Resources::new(),
    });
    assert!(started.is_err());
}
