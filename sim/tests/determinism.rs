//! Same seed → identical traces; another seed → different sensor noise.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::PipelineConfig;
use gentlegrip_sim::{Catalog, Scenario, SimRun, TraceRow};

// The pipeline's plugins.
use gentlegrip_baseline as _;
use gentlegrip_taxel_force as _;

const PIPELINE: &str = r#"
name = "det"
[sensor]
type = "sim_force_sensor"
noise_n = 0.02
[[estimators]]
type = "taxel_force"
[target]
type = "constant_force"
force_n = 2.0
[controller]
type = "force_to_position"
[actuator]
type = "sim_parallel_jaw"
"#;

fn trace(seed: u64, scenario: &str) -> Vec<TraceRow> {
    let config = PipelineConfig::from_toml(PIPELINE, "det.toml").unwrap();
    let apple = Catalog::builtin("default")
        .unwrap()
        .get("apple")
        .unwrap()
        .clone();
    let run = SimRun::new(&config, apple, Scenario::builtin(scenario).unwrap(), seed).unwrap();
    run.run().1
}

#[test]
fn same_seed_same_trace() {
    for scenario in ["grasp-lift-hold", "pour-and-push"] {
        let a = trace(11, scenario);
        let b = trace(11, scenario);
        assert!(!a.is_empty());
        // Compared as text: absent fingers read NaN, and NaN ≠ NaN.
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "{scenario}");
    }
}

#[test]
fn another_seed_other_noise() {
    let a = trace(11, "grasp-lift-hold");
    let b = trace(12, "grasp-lift-hold");
    let differing = a
        .iter()
        .zip(&b)
        .filter(|(x, y)| x.measured_force_n != y.measured_force_n)
        .count();
    assert!(
        differing > a.len() / 2,
        "{differing} of {} rows differ",
        a.len()
    );
}
