//! `gentlegrip check`: validate a pipeline file, start its stages as `run` does,
//! and print it resolved.

use gentlegrip_sim::{StartCheck, start_check};
use std::fmt::Write;

/// Load and check the pipeline `arg` (a file or a built-in preset's name), then
/// build and start its stages as `gentlegrip run` does and stop them
/// ([`start_check`]); return a report of the resolved pipeline with every default
/// filled in, and of what was started.
pub fn check(arg: &str) -> anyhow::Result<String> {
    let (config, label) = super::inputs::pipeline(arg)?;
    let resolved = toml::to_string(&config);
    let mut out = String::new();
    let (sensor, gripper) = config
        .into_builder(&gentlegrip_core::BuildContext::new(&config.files))?
        .specs();
    let _ = writeln!(out, "{label}: ok — pipeline `{}`", config.name);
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
    match start_check(&config)? {
        StartCheck::InWorld { object } => {
            let _ = writeln!(
                out,
                "  started       every stage, as `run` starts them, in a simulated world holding `{object}`; stopped again"
            );
        }
        StartCheck::WithoutWorld {
            started,
            not_started,
        } => {
            let names = |v: Vec<String>| {
                if v.is_empty() {
                    "none".to_string()
                } else {
                    v.join(", ")
                }
            };
            let _ = writeln!(
                out,
                "  started       {} (no simulated world: the actuator is not simulated); stopped again",
                names(
                    started
                        .iter()
                        .map(|(role, name)| format!("{role} `{name}`"))
                        .collect()
                )
            );
            for (role, name, why) in not_started {
                let _ = writeln!(out, "  not started   {role} `{name}`: {why}");
            }
        }
    }
    let _ = writeln!(out, "\nresolved (every default filled in):\n");
    match resolved {
        Ok(text) => out.push_str(&text),
        Err(e) => {
            let _ = writeln!(out, "(cannot print the resolved file: {e})");
        }
    }
    Ok(out)
}
