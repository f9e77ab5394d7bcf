//! Every size-like argument has a stated bound checked before any work, and
//! non-finite training settings are refused: each of these once ran out of
//! memory, hung, or trained a model of NaN.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;
use common::{gentlegrip, preset};

/// The command fails, naming every needle in its error.
fn refused(args: &[&str], needles: &[&str]) {
    let o = gentlegrip(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{args:?} succeeded");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
    }
}

#[test]
fn batch_trials_and_threads_are_bounded() {
    let p = preset("baseline-constant-force.toml");
    // 10^8 trials once took 7.8 GB in 20 s; 100,000 threads hung.
    refused(
        &["batch", "--pipeline", &p, "--trials", "100000000"],
        &["--trials", "100000000", "10000"],
    );
    refused(
        &[
            "batch",
            "--pipeline",
            &p,
            "--trials",
            "1",
            "--threads",
            "100000",
        ],
        &["--threads 100000", "256"],
    );
    refused(
        &["experiment", "multi-finger", "--trials", "100000000"],
        &["--trials", "10000"],
    );
}

#[test]
fn bts3_repeats_and_trees_are_bounded_before_the_data_is_read() {
    for (flag, value) in [("--trees", "1000000000"), ("--repeats", "1000000000")] {
        refused(
            &["eval", "bts3", "--data", "/nonexistent.csv", flag, value],
            &[value, "10000", "1000"],
        );
    }
}

#[test]
fn calibration_presses_are_bounded() {
    // 10^8 presses once aborted allocating 224 GB.
    refused(
        &["calibrate", "magnetic", "--presses", "100000000"],
        &["100000000 presses", "10000"],
    );
}

#[test]
fn training_refuses_bad_settings_before_simulating() {
    let dir = std::env::temp_dir().join(format!("gentlegrip-bounds-{}", std::process::id()));
    let out = dir.join("nan.bpk");
    let o = out.to_str().unwrap();
    // A NaN learning rate once trained and wrote a model of NaN.
    for lr in ["NaN", "inf", "0", "-1e-3"] {
        let arg = format!("--learning-rate={lr}");
        refused(
            &["train", "biotac-detector", "--out", o, &arg],
            &["learning_rate"],
        );
    }
    refused(
        &[
            "train",
            "biotac-detector",
            "--out",
            o,
            "--window",
            "100000000",
        ],
        &["`window` = 100000000", "1..=512"],
    );
    refused(
        &[
            "train",
            "biotac-detector",
            "--out",
            o,
            "--episodes",
            "1000000",
        ],
        &["--episodes 1000000"],
    );
    assert!(!out.exists(), "nothing may be written");
}

#[test]
fn run_hold_is_bounded_by_what_the_scenario_leaves() {
    let p = preset("baseline-constant-force.toml");
    // `--hold-s 3600` once passed the hold's own bound and was then refused by the
    // scenario's total with a message about its phases, naming no flag.
    refused(
        &["run", &p, "--hold-s", "3600"],
        &[
            "--hold-s 3600",
            "3604 s in all",
            "at most 3600 s",
            "at most 3596 s",
        ],
    );
    refused(
        &["run", &p, "--hold-s", "NaN"],
        &["--hold-s NaN", "(0, 3600] s"],
    );
}
