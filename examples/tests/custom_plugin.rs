//! The custom-plugin example is registered, loads from TOML and grasps in the simulator.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

#[path = "../custom_plugin.rs"]
mod custom_plugin;

use gentlegrip_core::registry::{self, PluginKind};

#[test]
fn the_downstream_plugin_is_registered() {
    let d = registry::find(PluginKind::Target, "example_ramp_force").expect("registered");
    registry::check_descriptor(d).unwrap();
}

#[test]
fn the_example_pipeline_lifts_the_apple() {
    let o = custom_plugin::run_example(2).unwrap();
    assert!(o.success, "{o:?}");
    // The ramp ends at 2.5 N, held within the controller's error.
    assert!((o.mean_hold_force_n - 2.5).abs() < 0.1, "{o:?}");
}

#[test]
fn out_of_range_parameter_of_the_downstream_plugin_is_reported() {
    let text = custom_plugin::PIPELINE.replace("ramp_s = 1.5", "ramp_s = 0.0");
    let e = gentlegrip_core::PipelineConfig::from_toml(&text, "example-ramp.toml")
        .err()
        .unwrap();
    assert_eq!(e.key, "target.ramp_s");
    assert!(e.to_string().contains("[0.001, 60] s"), "{e}");
}
