//! `gentlegrip check`: validate a pipeline file and print it resolved.

use gentlegrip_core::{ConfigError, PipelineConfig};
use std::fmt::Write;
use std::path::Path;

/// Load and check `path`; return a report of the resolved pipeline with every default filled in.
pub fn check(path: &Path) -> Result<String, ConfigError> {
    let config = PipelineConfig::load(path)?;
    let mut out = String::new();
    let sensor = config.sensor.spec();
    let gripper = config.actuator.spec();
    let _ = writeln!(out, "{}: ok — pipeline `{}`", path.display(), config.name);
    let _ = writeln!(out, "  control rate  {} Hz", config.control_rate_hz);
    let _ = writeln!(
        out,
        "  sensor        {} ({}): {} finger(s) at {} Hz, {} taxel(s) [{}], {} electrode(s), {} marker(s){}",
        config.sensor.typetag_name(),
        sensor.model,
        sensor.fingers,
        sensor.sample_rate_hz,
        sensor.taxels_per_finger,
        sensor.taxel_quantity,
        sensor.electrodes_per_finger,
        sensor.markers_per_finger,
        if sensor.image.is_some() {
            ", image"
        } else {
            ""
        }
    );
    for (i, e) in config.estimators.iter().enumerate() {
        let _ = writeln!(out, "  estimator {i}   {}", e.typetag_name());
    }
    let _ = writeln!(
        out,
        "  detector      {}",
        config
            .detector
            .as_ref()
            .map_or("(none)", |d| d.typetag_name())
    );
    let _ = writeln!(out, "  target        {}", config.target.typetag_name());
    let _ = writeln!(out, "  controller    {}", config.controller.typetag_name());
    let _ = writeln!(
        out,
        "  actuator      {} ({}): {} finger(s), {} in [{}, {}]{}",
        config.actuator.typetag_name(),
        gripper.model,
        gripper.fingers,
        gripper.command_mode,
        gripper.command_min,
        gripper.command_max,
        if gripper.has_wrist { ", wrist" } else { "" }
    );
    let _ = writeln!(out, "\nresolved (every default filled in):\n");
    match toml::to_string(&config) {
        Ok(text) => out.push_str(&text),
        Err(e) => {
            let _ = writeln!(out, "(cannot print the resolved file: {e})");
        }
    }
    Ok(out)
}
