//! The `visuotactile_filter` estimator's refusals: no weights, weights for
//! another architecture, 0 particles, a sensor whose images do not fit ψ, a
//! class the catalog lacks — each a typed error, none a panic. (Its work in a
//! grasp is tested by `experiment firm-grasp`'s test and the zero-allocation
//! test of the `firm-grasp-visuotactile` preset.)
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::{
    BuildContext, ClassName, CommandMode, ContactEstimator, ErrorKind, Estimates, EstimatorParams,
    FileBase, GripperSpec, GripperState, ImageSpec, Resources, SensorSpec, StartContext,
    TactileFrame, TaskContext, TaskPhase, TaxelQuantity, TickContext, Time,
};
use gentlegrip_visuotactile_filter::VisuotactileFilterParams;
use std::path::PathBuf;

fn model() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/firm-grasp-psi.bpk")
}

fn params() -> VisuotactileFilterParams {
    VisuotactileFilterParams {
        weights: model().display().to_string(),
        ..VisuotactileFilterParams::default()
    }
}

fn build(p: &VisuotactileFilterParams) -> Result<Box<dyn ContactEstimator>, String> {
    p.build(&BuildContext::new(&FileBase::WorkingDir))
        .map_err(|e| e.to_string())
}

fn sensor(width: usize, height: usize) -> SensorSpec {
    SensorSpec::new("gel + load cell", 2, 250.0)
        .with_taxels(1, TaxelQuantity::ForceN)
        .with_image(ImageSpec {
            width,
            height,
            channels: 3,
        })
}

fn start(e: &mut dyn ContactEstimator, spec: &SensorSpec) -> Result<(), ErrorKind> {
    let gripper = GripperSpec::stand_in(2, CommandMode::PositionM, 0.0, 0.05);
    e.start(&mut StartContext {
        sensor: spec,
        gripper: &gripper,
        control_period: Time::from_millis(4),
        resources: &mut Resources::new(),
    })
    .map_err(|e| e.kind())
}

#[test]
fn bad_parameters_and_files_are_build_errors() {
    let e = build(&VisuotactileFilterParams::default()).err().unwrap();
    assert!(e.contains("train firm-grasp"), "{e}");
    let zero = VisuotactileFilterParams {
        particles: 0,
        ..params()
    };
    assert!(build(&zero).is_err());
    let missing = VisuotactileFilterParams {
        weights: "/nonexistent/psi.bpk".into(),
        ..params()
    };
    assert!(build(&missing).is_err());
    // The committed header with another architecture beside a copy of the weights.
    let dir = std::env::temp_dir().join(format!("gentlegrip-vt-filter-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(model(), dir.join("psi.bpk")).unwrap();
    let header = std::fs::read_to_string(model().with_extension("json")).unwrap();
    let other = header.replacen("\"units\": 32", "\"units\": 33", 1);
    assert_ne!(header, other, "the header names its units");
    std::fs::write(dir.join("psi.json"), other).unwrap();
    let e = build(&VisuotactileFilterParams {
        weights: dir.join("psi.bpk").display().to_string(),
        ..params()
    })
    .err()
    .unwrap();
    assert!(e.contains("architecture"), "{e}");
    let jaws = VisuotactileFilterParams {
        jaws: 3,
        ..params()
    };
    assert!(build(&jaws).err().unwrap().contains("jaws"));
}

#[test]
fn a_sensor_that_does_not_fit_and_an_unknown_class_are_stage_errors() {
    let mut e = build(&params()).unwrap();
    assert_eq!(
        start(e.as_mut(), &sensor(320, 240)),
        Err(ErrorKind::OutOfRange)
    );
    let spec = sensor(80, 60);
    start(e.as_mut(), &spec).unwrap();
    let frame = TactileFrame::for_spec(&spec);
    let gripper_spec = GripperSpec::stand_in(2, CommandMode::PositionM, 0.0, 0.05);
    let gripper = GripperState::new(2);
    let mut estimates = Estimates::new(2);
    let task = TaskContext {
        object_class: ClassName::new("durian"),
        ..TaskContext::in_phase(TaskPhase::Grasp)
    };
    let ctx = TickContext {
        now: Time::from_millis(4),
        period: Time::from_millis(4),
        frame_fresh: true,
        task: &task,
        gripper: &gripper,
        sensor: &spec,
        gripper_spec: &gripper_spec,
    };
    let err = e.process(&ctx, &frame, &mut estimates).unwrap_err();
    assert_eq!(err.kind(), ErrorKind::InvalidData);
    // A known class starts the filter: after one ψ step (5 ticks) it believes something.
    let task = TaskContext {
        object_class: ClassName::new("apple"),
        ..TaskContext::in_phase(TaskPhase::Grasp)
    };
    for k in 0..5 {
        let ctx = TickContext {
            now: Time::from_millis(4 * (k + 1)),
            task: &task,
            ..ctx
        };
        e.process(&ctx, &frame, &mut estimates).unwrap();
    }
    let f = estimates.belief.min_grip_force_n.get().unwrap();
    assert!(f.is_finite() && f > 0.0, "{f}");
    assert!(estimates.belief.elastic_modulus_pa.get().unwrap() > 0.0);
}
