//! Resolving pipeline, `--catalog`, `--object` and `--scenario` arguments: a file
//! path or a built-in name.

use anyhow::{Result, bail};
use gentlegrip_core::PipelineConfig;
use gentlegrip_sim::{Catalog, MAX_SCENARIO_DURATION_S, Scenario};
use std::path::Path;

fn is_file_arg(arg: &str) -> bool {
    arg.ends_with(".toml") || Path::new(arg).exists()
}

/// A pipeline file, or a built-in preset by name (`gentle-g3`), with how messages
/// name it: built-in presets carry the files they name, so they run from any folder.
pub fn pipeline(arg: &str) -> Result<(PipelineConfig, String)> {
    if is_file_arg(arg) {
        return Ok((PipelineConfig::load(arg)?, arg.to_string()));
    }
    let Ok(preset) = gentlegrip_experiments::presets::get(arg) else {
        let known: Vec<&str> = gentlegrip_experiments::presets::all()
            .iter()
            .map(|p| p.name)
            .collect();
        bail!(
            "`{arg}` is neither a pipeline file (no such file) nor a built-in preset; the built-in presets: {}",
            known.join(", ")
        );
    };
    Ok((preset.config()?, preset.origin()))
}

/// A catalog file, or a built-in catalog by name.
pub fn catalog(arg: &str) -> Result<Catalog> {
    Ok(if is_file_arg(arg) {
        Catalog::load(arg)?
    } else {
        Catalog::builtin(arg)?
    })
}

/// A scenario file, or a built-in scenario by name.
pub fn scenario(arg: &str) -> Result<Scenario> {
    Ok(if is_file_arg(arg) {
        Scenario::load(arg)?
    } else {
        Scenario::builtin(arg)?
    })
}

/// `scenario` with its last hold lengthened to `--hold-s` seconds, refused when the
/// hold is not a positive finite duration or would make the scenario last longer
/// than [`MAX_SCENARIO_DURATION_S`] in all (the message gives the total and the maximum).
pub fn with_hold(scenario: Scenario, hold_s: f64) -> Result<Scenario> {
    if !(hold_s.is_finite() && hold_s > 0.0 && hold_s <= MAX_SCENARIO_DURATION_S) {
        bail!("--hold-s {hold_s} is outside (0, {MAX_SCENARIO_DURATION_S}] s");
    }
    let scenario = scenario.with_hold_s(hold_s);
    let total_s: f64 = scenario.phases.iter().map(|p| p.duration_s).sum();
    if total_s > MAX_SCENARIO_DURATION_S {
        let others_s = total_s - hold_s;
        bail!(
            "--hold-s {hold_s}: scenario `{}` would last {total_s} s in all ({others_s} s besides the hold); \
             a scenario may last at most {MAX_SCENARIO_DURATION_S} s, so the hold at most {} s",
            scenario.name,
            MAX_SCENARIO_DURATION_S - others_s
        );
    }
    Ok(scenario)
}
