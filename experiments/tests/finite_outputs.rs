//! No report or table an experiment writes holds NaN or an infinity (issue
//! 16, item 1): each experiment without a golden test runs a short mode
//! through the experiment list, as a front end runs it, and every CSV and JSON
//! file it writes is scanned ("no value" is an empty cell or `null`). The
//! golden tests scan the outputs of the experiments they run. Left out:
//! `biotac-detector-grid` (trains nine detectors; its report is a golden
//! test) and `friction-sensitivity` (18 settings × three papers: its report
//! is JSON, which cannot hold NaN once it parses).
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use gentlegrip_experiments::no_progress;

/// Each experiment's short mode: (name, options as text).
const SHORT: [(&str, &[(&str, &str)]); 6] = [
    (
        "gentle-grasping-ablations",
        &[("trials", "1"), ("objects", "orange,potato-chip")],
    ),
    ("firm-grasp", &[("objects", "3")]),
    ("hybrid-g3", &[("trials", "1"), ("objects", "orange,mug")]),
    (
        "vit-grasp",
        &[("trials", "1"), ("objects", "steel-rod,ripe-tomato")],
    ),
    ("faults", &[("seeds", "1"), ("presets", "gentle-g3")]),
    ("slip-control", &[("collect_s", "3"), ("hold_s", "1")]),
];

#[test]
fn short_runs_write_no_non_finite_value() {
    for (name, options) in SHORT {
        let e = gentlegrip_experiments::find(name).unwrap();
        let out =
            std::env::temp_dir().join(format!("gentlegrip-finite-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        let mut values = e.defaults();
        for (key, value) in options {
            values.set_text(key, value).unwrap();
        }
        values.set_text("out", out.to_str().unwrap()).unwrap();
        let report = e.run(&values, &no_progress).unwrap();
        assert!(!report.files().is_empty(), "{name} wrote nothing");
        let scanned = common::assert_no_non_finite(&out);
        assert!(scanned >= 1, "{name}: no CSV or JSON written");
        let _ = std::fs::remove_dir_all(&out);
    }
}

#[test]
fn an_option_outside_its_range_is_refused_before_anything_runs() {
    let e = gentlegrip_experiments::find("slip-control").unwrap();
    let mut values = e.defaults();
    values
        .set_text("collect_s", "2")
        .unwrap()
        .set_text("out", "")
        .unwrap();
    let message = e.run(&values, &no_progress).unwrap_err().to_string();
    assert!(message.contains("collect_s"), "{message}");
}
