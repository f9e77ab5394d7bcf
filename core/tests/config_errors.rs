//! Every kind of bad pipeline file gives an error naming file, line:column and key.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use common::BASE;
use gentlegrip_core::*;

fn error_of(text: &str) -> ConfigError {
    match PipelineConfig::from_toml(text, "bad.toml") {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e,
    }
}

/// 1-based line of the first line containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .expect("needle present")
        + 1
}

#[test]
fn the_base_file_is_valid() {
    PipelineConfig::from_toml(BASE, "ok.toml").unwrap();
}

#[test]
fn malformed_toml_names_the_position() {
    let text = BASE.replace("control_rate_hz = 100.0", "control_rate_hz = = 100.0");
    let e = error_of(&text);
    assert!(matches!(*e.kind, ConfigErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.line, line_of(&text, "control_rate_hz"));
    assert!(e.column > 1);
    assert!(e.to_string().starts_with("bad.toml:"), "{e}");
}

#[test]
fn unknown_type_lists_the_known_ones() {
    let text = BASE.replace("test_low_force_slip", "test_no_such_detector");
    let e = error_of(&text);
    let msg = e.to_string();
    assert_eq!(e.key, "detector.type");
    assert_eq!(e.line, line_of(&text, "test_no_such_detector"));
    assert!(
        msg.contains("unknown slip detector type `test_no_such_detector`"),
        "{msg}"
    );
    assert!(
        msg.contains("test_low_force_slip"),
        "known types listed: {msg}"
    );
}

#[test]
fn unknown_estimator_type_is_indexed() {
    let text = BASE.replace("test_taxel_force", "nope");
    let e = error_of(&text);
    assert_eq!(e.key, "estimators[0].type");
    assert!(e.to_string().contains("test_taxel_force"), "{e}");
}

#[test]
fn missing_stage_is_named() {
    let text = BASE.replace("[target]\ntype = \"test_step_target\"\n", "");
    let e = error_of(&text);
    assert!(e.to_string().contains("missing field `target`"), "{e}");
    assert!(e.line >= 1);
}

#[test]
fn missing_type_field_lists_known_types() {
    let text = BASE.replace(
        "[target]\ntype = \"test_step_target\"",
        "[target]\nforce_n = 1.0",
    );
    let e = error_of(&text);
    let msg = e.to_string();
    assert!(msg.contains("missing field `type`"), "{msg}");
    assert!(msg.contains("test_step_target"), "{msg}");
    assert_eq!(e.key, "target");
    assert_eq!(e.line, line_of(&text, "[target]"));
}

#[test]
fn misspelt_parameter_is_rejected() {
    let text = BASE.replace(
        "type = \"test_step_target\"",
        "type = \"test_step_target\"\nforce_nn = 3.0",
    );
    let e = error_of(&text);
    let msg = e.to_string();
    assert!(msg.contains("force_nn"), "{msg}");
    assert!(e.line > 0, "{msg}");
}

#[test]
fn wrong_value_type_is_located() {
    let text = BASE.replace(
        "type = \"test_step_target\"",
        "type = \"test_step_target\"\nforce_n = \"lots\"",
    );
    let e = error_of(&text);
    assert_eq!(e.key, "target.force_n", "{e}");
    assert_eq!(e.line, line_of(&text, "force_n = \"lots\""), "{e}");
}

#[test]
fn out_of_range_parameter_gives_range_and_unit() {
    let text = BASE.replace(
        "type = \"test_step_target\"",
        "type = \"test_step_target\"\nforce_n = 75.0",
    );
    let e = error_of(&text);
    let msg = e.to_string();
    assert_eq!(e.key, "target.force_n");
    assert_eq!(e.line, line_of(&text, "force_n = 75.0"));
    assert!(
        msg.contains("75 is out of range: allowed [0, 50] N"),
        "{msg}"
    );
}

#[test]
fn out_of_range_supervisor_limit() {
    // A zero cap used to pass and the run then reported NaN.
    let text = format!("{BASE}\n[supervisor]\nmax_force_n = 0.0\n");
    let e = error_of(&text);
    assert_eq!(e.key, "supervisor.max_force_n");
    assert!(e.to_string().contains("[0.001, 500] N"), "{e}");
}

#[test]
fn out_of_range_control_rate() {
    let text = BASE.replace("control_rate_hz = 100.0", "control_rate_hz = 0.0");
    let e = error_of(&text);
    assert_eq!(e.key, "control_rate_hz");
    assert_eq!(e.line, line_of(&text, "control_rate_hz"));
}

#[test]
fn incompatible_stages_name_both_sides() {
    let text = BASE.replace(
        "type = \"test_scripted_sensor\"",
        "type = \"test_marker_sensor\"",
    );
    let e = error_of(&text);
    let msg = e.to_string();
    assert!(
        matches!(*e.kind, ConfigErrorKind::Build(BuildError::Unmet { .. })),
        "{msg}"
    );
    assert_eq!(e.key, "estimators[0]");
    assert!(msg.contains("test_taxel_force"), "{msg}");
    assert!(msg.contains("marker-only"), "{msg}");
    assert!(msg.contains("force [N]"), "{msg}");
}

#[test]
fn detector_without_its_estimate_is_refused() {
    let text = BASE.replace("[[estimators]]\ntype = \"test_taxel_force\"\n", "");
    let e = error_of(&text);
    let msg = e.to_string();
    assert_eq!(e.key, "detector");
    assert!(
        msg.contains("an earlier estimator providing contact force"),
        "{msg}"
    );
}

#[test]
fn controller_mode_mismatch_is_refused() {
    let text = BASE.replace(
        "type = \"test_recording_gripper\"",
        "type = \"test_recording_gripper\"\nfingers = 1",
    );
    // Sensor has 2 fingers, gripper 1.
    let e = error_of(&text);
    assert!(
        matches!(
            *e.kind,
            ConfigErrorKind::Build(BuildError::FingerMismatch { .. })
        ),
        "{e}"
    );
}

#[test]
fn missing_file_is_an_io_error() {
    let e = PipelineConfig::load("/nonexistent/pipeline.toml")
        .err()
        .unwrap();
    assert!(matches!(*e.kind, ConfigErrorKind::Io(_)));
    assert!(e.to_string().contains("/nonexistent/pipeline.toml"));
}

#[test]
fn misspelt_supervisor_limit_is_located() {
    let text = format!("{BASE}\n[supervisor]\nmax_forse_n = 3.0\n");
    let e = error_of(&text);
    assert_eq!(e.key, "supervisor.max_forse_n");
    assert!(
        e.to_string().contains("max_force_n"),
        "lists the real names: {e}"
    );
}

#[test]
fn show_messages() {
    // Not an assertion of wording beyond the other tests: prints what a user sees (`--nocapture`).
    for (what, text) in [
        (
            "syntax",
            BASE.replace("control_rate_hz = 100.0", "control_rate_hz = = 100.0"),
        ),
        (
            "unknown type",
            BASE.replace("test_low_force_slip", "test_nope"),
        ),
        (
            "range",
            BASE.replace(
                "type = \"test_step_target\"",
                "type = \"test_step_target\"\nforce_n = 75.0",
            ),
        ),
        (
            "typo",
            BASE.replace(
                "type = \"test_step_target\"",
                "type = \"test_step_target\"\nforce_nn = 3.0",
            ),
        ),
        (
            "incompatible",
            BASE.replace(
                "type = \"test_scripted_sensor\"",
                "type = \"test_marker_sensor\"",
            ),
        ),
    ] {
        let e = error_of(&text);
        assert!(e.line > 0, "{what}: {e}");
        println!("{what}: {e}");
    }
}
