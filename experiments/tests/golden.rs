//! Same seed, same report: a tiny run of every experiment, the detector's training
//! and evaluation, and the BTS3 evaluation, compared field by field with the
//! reports the code wrote when the fixtures in `tests/golden/` were made (see
//! `tests/golden/README.md`). Floats agree within 1e-9 relative; wall times are
//! not compared and paths only by file name.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_experiments::sim_options::SimOptions;
use gentlegrip_experiments::training::biotac_detector as detector;
use gentlegrip_experiments::{
    biotac_detector_grid, deformable_com, evals, gentle_grasping, multi_finger, no_progress,
};
use gentlegrip_lstm_slip_material::train::TrainSettings;
use serde_json::Value;
use std::path::{Path, PathBuf};

mod common;
#[path = "golden/compare.rs"]
mod compare;
use compare::{check_csv, check_json, scratch};

fn options(trials: u64, objects: &[&str], out: &Path) -> SimOptions {
    SimOptions {
        trials,
        seed: 1,
        objects: objects.iter().map(|s| s.to_string()).collect(),
        out: Some(out.to_path_buf()),
        pipelines: None,
        friction_gap_scale: 1.0,
        stribeck_speed_m_per_s: None,
        pipeline_overrides: Vec::new(),
    }
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn tiny_settings() -> TrainSettings {
    TrainSettings {
        autoencoder_epochs: 1,
        head_epochs: 1,
        batch: 32,
        learning_rate: 1e-3,
        seed: 1,
    }
}

#[test]
fn gentle_grasping_reports_as_before() {
    let out = scratch("gentle-grasping");
    gentle_grasping::run(
        &options(2, &["orange", "strawberry", "potato-chip"], &out),
        &no_progress,
    )
    .unwrap();
    check_json("gentle-grasping", &read_json(&out.join("report.json")));
    check_csv("gentle-grasping-objects", &out.join("objects.csv"));
    check_csv("gentle-grasping-trials", &out.join("trials.csv"));
    assert!(common::assert_no_non_finite(&out) >= 3);
}

#[test]
fn deformable_com_reports_as_before() {
    let out = scratch("deformable-com");
    deformable_com::run(&options(1, &["bottle-300ml-water"], &out), &no_progress).unwrap();
    check_json("deformable-com", &read_json(&out.join("report.json")));
    check_csv("deformable-com-objects", &out.join("objects.csv"));
    check_csv("deformable-com-trials", &out.join("trials.csv"));
    assert!(common::assert_no_non_finite(&out) >= 3);
}

#[test]
fn multi_finger_reports_as_before() {
    let out = scratch("multi-finger");
    // Through the experiment list, as a front end runs it, with the options as text.
    let e = gentlegrip_experiments::find("multi-finger").unwrap();
    let mut values = e.defaults();
    values
        .set_text("trials", "1")
        .unwrap()
        .set_text("objects", "soda-can")
        .unwrap()
        .set_text("out", out.to_str().unwrap())
        .unwrap();
    let report = e.run(&values, &no_progress).unwrap();
    check_json("multi-finger", &read_json(&out.join("report.json")));
    assert!(common::assert_no_non_finite(&out) >= 1);
    let typed = report
        .as_any()
        .downcast_ref::<multi_finger::Report>()
        .unwrap();
    assert_eq!(typed.files, report.files());
}

/// The grid, the training and the evaluation in one test: burn's initial weights
/// come from one generator per process, so two trainings at once would draw
/// each other's numbers.
#[test]
fn detector_grid_training_and_evaluation_report_as_before() {
    let out = scratch("biotac-detector-grid");
    biotac_detector_grid::run(
        &biotac_detector_grid::GridOptions {
            out: out.clone(),
            episodes: 1,
            seed: 1,
            every: 200,
            settings: tiny_settings(),
        },
        &no_progress,
    )
    .unwrap();
    check_json("biotac-detector-grid", &read_json(&out.join("grid.json")));

    let out = scratch("train-biotac-detector");
    let weights = out.join("detector.bpk");
    std::fs::create_dir_all(&out).unwrap();
    detector::train_detector(
        &detector::TrainOptions {
            out: weights.clone(),
            episodes: 1,
            seed: 1,
            window: 16,
            stride: 2,
            every: 100,
            settings: tiny_settings(),
        },
        &no_progress,
    )
    .unwrap();
    check_json(
        "train-biotac-detector",
        &read_json(&out.join("detector.metrics.json")),
    );

    // The committed detector on fresh episodes.
    let committed = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/biotac-detector.bpk");
    let e = detector::eval_detector(
        &detector::EvalOptions {
            weights: committed,
            episodes: 1,
            seed: 1000,
            every: 100,
        },
        &no_progress,
    )
    .unwrap();
    let eval = serde_json::json!({
        "architecture": e.architecture,
        "composition": e.composition,
        "scores": e.scores,
    });
    check_json("eval-biotac-detector", &eval);
}

#[test]
fn bts3_evaluation_reports_as_before() {
    let out = scratch("eval-bts3");
    std::fs::create_dir_all(&out).unwrap();
    let data = out.join("bts3.csv");
    compare::synthetic_bts3(&data);
    evals::bts3::run(
        &evals::bts3::Options {
            data,
            repeats: 1,
            trees: 5,
            out: Some(out.clone()),
        },
        &no_progress,
    )
    .unwrap();
    check_json("eval-bts3", &read_json(&out.join("report.json")));
}
