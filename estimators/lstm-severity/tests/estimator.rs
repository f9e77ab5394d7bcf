//! The `lstm_severity` estimator: a trained model's velocity from the last
//! five frames' features, nothing before, no allocation per tick, typed build errors.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_alloc_count::{CountingAllocator, counted};
use gentlegrip_core::{
    BuildContext, CommandMode, Estimates, EstimatorParams, FileBase, GripperSpec, GripperState,
    ImageSpec, MarkerFeatures, ParamsError, Resources, SensorSpec, StartContext, TactileFrame,
    TaskContext, TickContext, Time,
};
use gentlegrip_datasets::lsds::{LsdsRow, SeverityRun};
use gentlegrip_lstm_severity::LstmSeverityParams;
use gentlegrip_slip_severity::forward::LstmForward;
use gentlegrip_slip_severity::train::{Kind, Settings, Trained, train};
use nalgebra::Vector2;
use std::path::PathBuf;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn run(rows: usize) -> SeverityRun {
    let inputs = (0..rows)
        .map(|i| {
            let mut x = [0.0; 13];
            x[2] = (i % 9) as f64;
            x[11] = 0.1;
            x
        })
        .collect();
    let target = (0..rows).map(|i| (i % 9) as f64 * 0.5).collect();
    SeverityRun {
        path: PathBuf::from("synthetic"),
        inputs,
        target,
    }
}

fn saved(kind: Kind, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gentlegrip-severity-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let settings = Settings {
        kind,
        epochs: 2,
        ..Settings::default()
    };
    train(&[run(40)], &settings, &|_, _, _| {})
        .unwrap()
        .save(&path)
        .unwrap();
    path
}

fn features(k: u64) -> MarkerFeatures {
    MarkerFeatures {
        valid: true,
        stamp: Time::from_millis(40 * k),
        frame_interval_s: 0.04,
        tracked_markers: 63,
        velocity_m_per_s: Vector2::new(0.0, -1e-4 * (k % 9) as f64),
        net_velocity_m_per_s: 1e-4 * (k % 9) as f64,
        contact_fraction: 0.1,
        ..MarkerFeatures::default()
    }
}

#[test]
fn five_frames_give_the_models_velocity_and_the_tick_allocates_nothing() {
    let weights = saved(Kind::Lstm, "lstm.bpk");
    let params = LstmSeverityParams {
        weights: weights.display().to_string(),
        ..LstmSeverityParams::default()
    };
    let mut estimator = params
        .build(&BuildContext::new(&FileBase::WorkingDir))
        .unwrap();
    let spec = SensorSpec::new("gel", 1, 25.0)
        .with_markers(63)
        .with_image(ImageSpec {
            width: 4,
            height: 4,
            channels: 3,
        });
    let gripper_spec = GripperSpec::stand_in(1, CommandMode::ForceN, 0.0, 1.0);
    estimator
        .start(&mut StartContext {
            sensor: &spec,
            gripper: &gripper_spec,
            control_period: Time::from_millis(20),
            resources: &mut Resources::new(),
        })
        .unwrap();
    let (task, gripper, frame) = (
        TaskContext::default(),
        GripperState::new(1),
        TactileFrame::for_spec(&spec),
    );
    let mut estimates = Estimates::new(1);
    let mut tick = |k: u64, estimates: &mut Estimates| {
        estimates.marker_features[0] = features(k);
        let ctx = TickContext {
            now: Time::from_millis(40 * k),
            period: Time::from_millis(20),
            frame_fresh: true,
            task: &task,
            gripper: &gripper,
            sensor: &spec,
            gripper_spec: &gripper_spec,
        };
        estimator.process(&ctx, &frame, estimates).unwrap();
    };
    for k in 0..4 {
        tick(k, &mut estimates);
        assert!(!estimates.slip_severity[0].valid, "frame {k}");
    }
    tick(4, &mut estimates);
    let out = estimates.slip_severity[0];
    let Trained::Lstm(net, scaling) = Trained::load(&weights).unwrap() else {
        unreachable!()
    };
    let mut reference = LstmForward::of(&net, &scaling).unwrap();
    let mut rows = [[0.0; 13]; 5];
    for (k, r) in rows.iter_mut().enumerate() {
        *r = LsdsRow::from_features(&features(k as u64), 17_204.3).0;
    }
    let want = reference.predict(&rows).max(0.0);
    assert!(out.valid && out.stamp == Time::from_millis(160));
    assert!(
        (out.velocity - want).abs() < 1e-12,
        "{} vs {want}",
        out.velocity
    );
    assert!((0.0..=1.0).contains(&out.severity));
    assert!((out.severity - (want / 10.0).min(1.0)).abs() < 1e-12);
    let (allocs, bytes) = counted(|| {
        for k in 5..500 {
            tick(k, &mut estimates);
        }
    });
    assert_eq!((allocs, bytes), (0, 0));
}

#[test]
fn missing_or_unsuitable_weights_are_build_errors() {
    let ctx_files = FileBase::WorkingDir;
    let ctx = BuildContext::new(&ctx_files);
    let none = LstmSeverityParams::default().build(&ctx);
    assert!(matches!(none, Err(ParamsError::Invalid(_))));
    let missing = LstmSeverityParams {
        weights: "/nonexistent/severity.bpk".into(),
        ..LstmSeverityParams::default()
    }
    .build(&ctx);
    assert!(missing.is_err());
    let mlp = saved(Kind::Mlp, "mlp.bpk");
    let refused = LstmSeverityParams {
        weights: mlp.display().to_string(),
        ..LstmSeverityParams::default()
    }
    .build(&ctx);
    assert!(matches!(refused, Err(ParamsError::Invalid(_))));
}
