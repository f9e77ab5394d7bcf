//! The run-experiment example runs paper 000's experiment from code, typed and by name.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

#[path = "../run_experiment.rs"]
mod run_experiment;

use gentlegrip_experiments::{ExperimentError, gentle_grasping};

#[test]
fn the_experiment_runs_from_code_and_both_ways_agree() {
    let typed = run_experiment::run_typed(1, &["orange"]).unwrap();
    assert_eq!(typed.trials_run, 3, "G1, G2, G3 once each");
    assert!(typed.files.is_empty(), "no output folder: no files");
    let text = gentle_grasping::text(&typed);
    assert!(
        text.contains("orange") && text.contains("Wilcoxon"),
        "{text}"
    );
    let named = run_experiment::run_named(
        "gentle-grasping",
        &[("trials", "1"), ("objects", "orange"), ("out", "")],
    )
    .unwrap();
    let by_name = named
        .as_any()
        .downcast_ref::<gentle_grasping::Report>()
        .unwrap();
    assert_eq!(
        by_name.rows[0].methods[0].f_g_n,
        typed.rows[0].methods[0].f_g_n
    );
    assert_eq!(
        named.to_json().unwrap()["rows"][0]["object"],
        serde_json::json!("orange")
    );
}

#[test]
fn a_bad_option_is_named_by_its_field() {
    let e = run_experiment::run_named("gentle-grasping", &[("trials", "0")]).unwrap_err();
    assert!(
        matches!(&e, ExperimentError::InvalidOption { option, .. } if option == "trials"),
        "{e:?}"
    );
    let e = run_experiment::run_named("gentle-grasping", &[("objects", "unicorn"), ("out", "")])
        .unwrap_err();
    assert!(e.to_string().contains("unicorn"), "{e}");
}
