//! The registry lists every plugin crate of the workspace, and each descriptor
//! agrees with its type (defaults, parameter names, typetag name).
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::registry::{self, PluginKind};
use gentlegrip_core::{
    ActuatorParams, ControllerParams, DetectorParams, EstimatorParams, SensorParams, TargetParams,
};
use std::collections::BTreeSet;
use std::path::Path;

// Link every plugin crate through the CLI library, as the binary does.
use gentlegrip_cli as _;

const ROLE_FOLDERS: [&str; 6] = [
    "sensors/",
    "estimators/",
    "detectors/",
    "controllers/",
    "actuators/",
    "sim",
];

fn workspace_plugin_crates() -> BTreeSet<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let manifest: toml::Table =
        toml::from_str(&std::fs::read_to_string(root.join("Cargo.toml")).unwrap()).unwrap();
    let members = manifest["workspace"]["members"].as_array().unwrap();
    members
        .iter()
        .filter_map(|m| m.as_str())
        .filter(|m| ROLE_FOLDERS.iter().any(|f| m.starts_with(f)))
        .map(|m| {
            let pkg: toml::Table =
                toml::from_str(&std::fs::read_to_string(root.join(m).join("Cargo.toml")).unwrap())
                    .unwrap();
            pkg["package"]["name"].as_str().unwrap().to_string()
        })
        .collect()
}

#[test]
fn every_plugin_crate_is_registered() {
    let crates = workspace_plugin_crates();
    assert!(crates.len() >= 3, "found plugin crates: {crates:?}");
    let registered: BTreeSet<String> = registry::plugins()
        .iter()
        .map(|d| d.crate_name.to_string())
        .collect();
    let missing: Vec<_> = crates.difference(&registered).collect();
    assert!(
        missing.is_empty(),
        "plugin crates with no registration in the CLI (add `use <crate> as _;` to cli/src/lib.rs): {missing:?}"
    );
}

#[test]
fn the_expected_plugins_are_listed() {
    let names: BTreeSet<_> = registry::plugins()
        .iter()
        .map(|d| (d.kind, d.type_name))
        .collect();
    for expected in [
        (PluginKind::Sensor, "sim_force_sensor"),
        (PluginKind::Estimator, "taxel_force"),
        (PluginKind::Target, "constant_force"),
        (PluginKind::Controller, "force_to_position"),
        (PluginKind::Actuator, "sim_parallel_jaw"),
        (PluginKind::Sensor, "sim_gelsight"),
        (PluginKind::Estimator, "marker_features"),
        (PluginKind::Detector, "forest_slip"),
        (PluginKind::Detector, "boosted_slip"),
    ] {
        assert!(
            names.contains(&expected),
            "missing {expected:?} in {names:?}"
        );
    }
}

#[test]
fn type_names_are_unique_per_kind() {
    let mut seen = BTreeSet::new();
    for d in registry::plugins() {
        assert!(
            seen.insert((d.kind, d.type_name)),
            "{} registered twice as {}",
            d.type_name,
            d.kind
        );
    }
}

#[test]
fn descriptors_agree_with_their_types() {
    for d in registry::plugins() {
        registry::check_descriptor(d).unwrap_or_else(|e| panic!("{e}"));
        // The descriptor's name is the typetag name: the defaults deserialize through the
        // role's params trait.
        let mut table: toml::Table = toml::from_str(&(d.default_config)().unwrap()).unwrap();
        table.insert("type".into(), toml::Value::String(d.type_name.into()));
        let text = toml::to_string(&table).unwrap();
        let ok = match d.kind {
            PluginKind::Sensor => toml::from_str::<Box<dyn SensorParams>>(&text).map(|_| ()),
            PluginKind::Estimator => toml::from_str::<Box<dyn EstimatorParams>>(&text).map(|_| ()),
            PluginKind::Detector => toml::from_str::<Box<dyn DetectorParams>>(&text).map(|_| ()),
            PluginKind::Target => toml::from_str::<Box<dyn TargetParams>>(&text).map(|_| ()),
            PluginKind::Controller => {
                toml::from_str::<Box<dyn ControllerParams>>(&text).map(|_| ())
            }
            PluginKind::Actuator => toml::from_str::<Box<dyn ActuatorParams>>(&text).map(|_| ()),
        };
        ok.unwrap_or_else(|e| {
            panic!(
                "{} `{}` does not deserialize from its defaults: {e}",
                d.kind, d.type_name
            )
        });
        assert!(
            !d.summary.is_empty() && !d.paper.is_empty() && !d.equation.is_empty(),
            "{}",
            d.type_name
        );
    }
}
